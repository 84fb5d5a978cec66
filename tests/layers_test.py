#!/usr/bin/env python3
"""The layers of the tree (docs/design.md "Layers"), checked on the sources and the binaries.

- common/ includes nothing of master/ or worker/; its pure core (cppn, ribbon, sim, util)
  includes neither the schema nor a third-party transport.
- master/ includes nothing of worker/, and worker/ nothing of master/.
- The protocol's pure state machines (the dispatcher's core and its verification rules, the
  worker's session) include neither a socket library nor spdlog.
- Only worker/sim/ includes ODE, and ribo-master is not linked against libode.
- Nothing outside bench/ includes the benchmarks' code.

Usage: layers_test.py SOURCE_DIR BINARY_DIR
"""
import os
import re
import subprocess
import sys
import tempfile
import unittest

SOURCE = os.path.abspath(sys.argv[1]) if len(sys.argv) > 1 else "."
BINARY = os.path.abspath(sys.argv[2]) if len(sys.argv) > 2 else "build"

INCLUDE = re.compile(r'^\s*#\s*include\s*([<"])([^">]+)[">]', re.MULTILINE)

# Directory prefix of the including file -> include prefixes it must not use.
FORBIDDEN = [
    ("common/", ("master/", "worker/", "bench/")),
    ("master/", ("worker/", "bench/")),
    ("worker/", ("master/", "bench/")),
    ("tests/", ("bench/",)),
    ("common/cppn/", ("ribo/v1/", "common/proto/", "common/net/", "zmq", "spdlog/", "google/")),
    ("common/ribbon/", ("ribo/v1/", "common/proto/", "common/net/", "zmq", "spdlog/", "google/")),
    ("common/sim/", ("ribo/v1/", "common/proto/", "common/net/", "zmq", "spdlog/", "google/")),
    ("common/util/", ("ribo/v1/", "common/proto/", "common/net/", "zmq", "spdlog/", "google/")),
    # The protocol's pure state machines; their shells own the sockets and the log.
    ("master/cluster/dispatcher_core.", ("zmq", "spdlog/", "common/cli/write_log")),
    ("master/cluster/verification.", ("zmq", "spdlog/", "common/cli/write_log")),
    ("worker/serve/session.", ("zmq", "spdlog/", "common/cli/write_log")),
]
ODE_ALLOWED = ("worker/sim/",)


def violations(root):
    """Every include that breaks a layer rule, as 'file: #include x (why)'."""
    found = []
    for top in ("common", "master", "worker", "tests"):
        for directory, _, files in os.walk(os.path.join(root, top)):
            for name in sorted(files):
                if not name.endswith((".h", ".cc")):
                    continue
                path = os.path.join(directory, name)
                rel = os.path.relpath(path, root).replace(os.sep, "/")
                with open(path, encoding="utf-8") as source:
                    text = source.read()
                for _, included in INCLUDE.findall(text):
                    for where, banned in FORBIDDEN:
                        if rel.startswith(where) and included.startswith(banned):
                            found.append(f"{rel}: #include {included} ({where} may not)")
                    if included.startswith("ode/") and not rel.startswith(ODE_ALLOWED):
                        found.append(f"{rel}: #include {included} (only worker/sim/ uses ODE)")
    return sorted(found)


def needed_libraries(binary):
    """The DT_NEEDED entries of an ELF file."""
    out = subprocess.run(["readelf", "-d", binary], capture_output=True, text=True, check=True)
    return re.findall(r"\(NEEDED\)\s+Shared library: \[([^\]]+)\]", out.stdout)


class Layers(unittest.TestCase):
    def test_sources_keep_their_layers(self):
        self.assertEqual(violations(SOURCE), [])

    def test_the_checker_sees_a_crossing(self):
        # A planted master -> worker include, an ODE include outside worker/sim/ and a test's
        # include of a benchmark are found, so an empty list above means something.
        with tempfile.TemporaryDirectory() as root:
            os.makedirs(os.path.join(root, "master", "sweep"))
            os.makedirs(os.path.join(root, "common", "ribbon"))
            with open(os.path.join(root, "master", "sweep", "plan.cc"), "w") as f:
                f.write('#include "common/proto/convert.h"\n#include "worker/job/evaluate_job.h"\n')
            with open(os.path.join(root, "common", "ribbon", "x.h"), "w") as f:
                f.write("#include <ode/ode.h>\n  #  include \"ribo/v1/ribo.pb.h\"\n")
            os.makedirs(os.path.join(root, "tests", "worker"))
            with open(os.path.join(root, "tests", "worker", "x_test.cc"), "w") as f:
                f.write('#include "bench/pattern_set.h"\n')
            self.assertEqual(violations(root), [
                "common/ribbon/x.h: #include ode/ode.h (only worker/sim/ uses ODE)",
                "common/ribbon/x.h: #include ribo/v1/ribo.pb.h (common/ribbon/ may not)",
                "master/sweep/plan.cc: #include worker/job/evaluate_job.h (master/ may not)",
                "tests/worker/x_test.cc: #include bench/pattern_set.h (tests/ may not)",
            ])

    def test_master_is_not_linked_against_ode(self):
        master = os.path.join(BINARY, "master", "ribo-master")
        if not os.path.exists(master):
            self.skipTest("no ribo-master in this build (RIBO_BUILD_MASTER=OFF)")
        needed = needed_libraries(master)
        self.assertTrue(any(lib.startswith("libprotobuf") for lib in needed), needed)
        self.assertFalse([lib for lib in needed if lib.startswith("libode")], needed)

    def test_worker_is_linked_against_ode(self):
        # The same check on the program that must have ODE: the NEEDED parsing works.
        needed = needed_libraries(os.path.join(BINARY, "worker", "ribo-worker"))
        self.assertTrue([lib for lib in needed if lib.startswith("libode")], needed)


if __name__ == "__main__":
    unittest.main(argv=sys.argv[:1])
