#!/usr/bin/python3
"""The commands of README.md and docs/guide/tutorial.md, run as written, in document order.

Each document's ```sh blocks (and the README's ```python block) run in a scratch directory of
their own that looks like the repository's root: `build` is the build tree, `deploy` a copy of
deploy/ whose quick sweep is shrunk to 2 runs of 2 generations of 6 robots, so that the whole
takes a minute or two. Every command must exit 0, and what the text says a command shows is
checked against what it printed or wrote.

    docs_commands_test.py SOURCE_DIR BUILD_DIR
"""
import os
import re
import shutil
import subprocess
import sys
import tempfile
import unittest

SOURCE, BUILD = (os.path.abspath(a) for a in sys.argv[1:3])

# Commands the test does not run, and why; every other command of a block runs.
NOT_RUN = {
    "bash deploy/local/run.sh": "installs and builds first; this suite runs in that build",
    "bash deploy/local/test.sh": "the command that runs this test",
    "(cd build && cpack) && sudo apt install ./build/ribo_*.deb":
        "installs system-wide; tests/deploy/package_test.sh builds and checks the package",
}

QUICK_SHRUNK = {"generations": "2", "runs_per_treatment": "2", "population_size": "6"}


def blocks(path, language):
    """The blocks of `language` in a markdown file, each as its list of commands (a line, or
    lines joined where one ends in a backslash), with the line each block starts on."""
    text = open(path, encoding="utf-8").read()
    found = []
    for match in re.finditer(r"^```" + language + r"\n(.*?)^```", text, re.S | re.M):
        commands, pending = [], ""
        for line in match.group(1).splitlines():
            pending += line
            if line.endswith("\\"):
                pending = pending[:-1]
                continue
            if pending.strip():
                commands.append(pending.strip())
            pending = ""
        found.append((text.count("\n", 0, match.start()) + 1, commands))
    return found


def without_comment(command):
    return re.sub(r"\s+#.*$", "", command)


class Scratch:
    """A directory that looks like the repository's root for the documents' commands."""

    def __init__(self):
        self.root = tempfile.mkdtemp(prefix="ribo-docs-")
        os.symlink(BUILD, os.path.join(self.root, "build"))
        os.symlink(os.path.join(SOURCE, "python"), os.path.join(self.root, "python"))
        shutil.copytree(os.path.join(SOURCE, "deploy"), os.path.join(self.root, "deploy"),
                        symlinks=True)
        quick = os.path.join(self.root, "deploy", "sweeps", "quick.txtpb")
        text = open(quick, encoding="utf-8").read()
        for field, value in QUICK_SHRUNK.items():
            text, n = re.subn(r"\b" + field + r": \d+", field + ": " + value, text)
            assert n == 1, f"quick.txtpb has no one {field} to shrink"
        open(quick, "w", encoding="utf-8").write(text)
        self.outputs = {}

    def run(self, command, what):
        env = dict(os.environ, RIBO_PYTHON_PROTO=os.path.join(BUILD, "python"))
        done = subprocess.run(["bash", "-c", command], cwd=self.root, env=env, text=True,
                              capture_output=True, timeout=600)
        if done.returncode != 0:
            raise AssertionError(f"{what}: `{command}` exited {done.returncode}:\n"
                                 f"{done.stdout[-2000:]}\n{done.stderr[-3000:]}")
        self.outputs[without_comment(command)] = done.stdout + done.stderr
        return done.stdout

    def path(self, *parts):
        return os.path.join(self.root, *parts)

    def remove(self):
        shutil.rmtree(self.root, ignore_errors=True)


class DocumentCommands(unittest.TestCase):
    def run_document(self, name, languages=("sh",)):
        scratch = Scratch()
        self.addCleanup(scratch.remove)
        ran = 0
        for language in languages:
            for line, commands in blocks(os.path.join(SOURCE, name), language):
                if language == "python":
                    scratch.run("/usr/bin/python3 - <<'EOF'\n" + "\n".join(commands) + "\nEOF",
                                f"{name}:{line}")
                    ran += 1
                    continue
                for command in commands:
                    if without_comment(command) in NOT_RUN:
                        continue
                    scratch.run(command, f"{name}:{line}")
                    ran += 1
        self.assertGreater(ran, 3, f"{name}: found no commands to run")
        return scratch

    def test_the_readme(self):
        scratch = self.run_document("README.md", ("sh", "python"))
        page = open(scratch.path("out", "quick", "report", "index.html"), encoding="utf-8").read()
        # "Its first line gives the best treatment, the budget ... and how many claims it checked."
        self.assertRegex(page, r'<p class="summary">Best: [^<]*Budget: 2 generations of 6 robots, '
                               r'2 runs a treatment; the paper\'s: 500 generations[^<]*Claims: 2 of '
                               r'\d+ checked')
        self.assertIn("deploy/claims/ribosomal-robots.txtpb", page)
        self.assertTrue(os.path.exists(scratch.path("out", "quick", "results.sqlite")))

    def test_the_tutorial(self):
        scratch = self.run_document("docs/guide/tutorial.md")
        tutorial = open(os.path.join(SOURCE, "docs/guide/tutorial.md"), encoding="utf-8").read()
        # "the same runs, longer": resume --generations 30 ran the runs to 30 generations.
        csv = open(scratch.path("out", "quick", "runs", "60x10", "run-00.csv")).read().splitlines()
        self.assertEqual(len(csv), 1 + 30)
        # The rescores the text names, and the section the report then draws.
        for name in ("model", "unpushed"):
            self.assertTrue(os.path.exists(scratch.path("out", "quick", "rescore", name + ".csv")))
        page = open(scratch.path("out", "quick", "report", "index.html"), encoding="utf-8").read()
        self.assertIn("Physics checks", page)
        # The example genome walks; the second pattern is one the fold check rejects, as the text
        # says, naming the pair.
        outputs = [v for k, v in scratch.outputs.items() if k.startswith("build/worker/ribo-worker eval")]
        self.assertEqual(len(outputs), 2)
        self.assertIn('"status":"OK"', outputs[0])
        self.assertIn('"status":"FOLD_COLLISION"', outputs[1])
        self.assertIn('"reason":"segments 2 and 23 overlap"', outputs[1])
        self.assertIn("`FOLD_COLLISION` with \"segments 2 and 23 overlap\"", tutorial)
        for written in ("walk.json", "robot.stl", "robot.gcode"):
            self.assertGreater(os.path.getsize(scratch.path(written)), 0, written)


if __name__ == "__main__":
    unittest.main(argv=sys.argv[:1])
