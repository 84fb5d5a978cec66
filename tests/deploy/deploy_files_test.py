#!/usr/bin/env python3
"""The deploy files that cannot run here (container, Kubernetes, systemd) and the Slurm scripts,
parsed and checked against the real binaries: every --flag they pass is one the binary accepts,
ports, volumes and key mounts agree, the container runs as the user Kubernetes expects, the
runtime images install every shared library the binaries link, and the worker-only image is
built without the master.

Usage: deploy_files_test.py SOURCE_DIR BUILD_DIR
"""
import os
import re
import shlex
import shutil
import subprocess
import sys
import tempfile
import unittest

import yaml

SOURCE = os.path.abspath(sys.argv[1]) if len(sys.argv) > 1 else "."
BUILD = os.path.abspath(sys.argv[2]) if len(sys.argv) > 2 else "build"
MASTER = os.path.join(BUILD, "master", "ribo-master")
WORKER = os.path.join(BUILD, "worker", "ribo-worker")
FLAG = re.compile(r"(?<![\w-])(--[a-z][a-z0-9-]*)")


def read(relative):
    with open(os.path.join(SOURCE, relative), encoding="utf-8") as f:
        return f.read()


def help_flags(*argv):
    out = subprocess.run(list(argv) + ["--help"], capture_output=True, text=True, check=True)
    return set(FLAG.findall(out.stdout))


def flags(tokens):
    return {t.split("=", 1)[0] for t in tokens if t.startswith("--") and len(t) > 2}


def value_of(tokens, flag):
    i = tokens.index(flag)
    return tokens[i + 1]


K8S = {d["kind"]: d for d in yaml.safe_load_all(read("deploy/k8s/ribo.yaml")) if d}
MASTER_RUN = help_flags(MASTER, "run")
MASTER_RESUME = help_flags(MASTER, "resume")
WORKER_FLAGS = help_flags(WORKER)


class Kubernetes(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.by_kind = K8S
        job = cls.by_kind["Job"]["spec"]["template"]
        cls.job_pod = job
        cls.master = job["spec"]["containers"][0]
        worker = cls.by_kind["Deployment"]["spec"]["template"]
        cls.worker_pod = worker
        cls.worker = worker["spec"]["containers"][0]
        cls.master_tokens = cls.master["args"]
        cls.worker_tokens = cls.worker["args"]

    def test_every_kind_is_there(self):
        self.assertEqual(set(self.by_kind),
                         {"ConfigMap", "PersistentVolumeClaim", "Job", "Service", "Deployment"})

    def test_both_run_the_same_image(self):
        self.assertEqual(self.master["image"], self.worker["image"])

    def test_master_runs_or_resumes_with_flags_run_accepts(self):
        self.assertEqual(self.master["command"], ["ribo-master"])
        self.assertEqual(self.master_tokens[0], "run")
        used = flags(self.master_tokens)
        self.assertIn("--bind", used)
        self.assertIn("--resume-if-exists", used)
        self.assertLessEqual(used, MASTER_RUN)

    def test_probes_and_metrics_are_on_the_metrics_port(self):
        ports = {p["name"]: p["containerPort"] for p in self.master["ports"]}
        self.assertEqual(value_of(self.master_tokens, "--metrics-bind"),
                         "0.0.0.0:%d" % ports["metrics"])
        self.assertIn("--curve-secret", self.master_tokens)  # Else only loopback is allowed.
        self.assertEqual(self.master["livenessProbe"]["httpGet"],
                         {"path": "/healthz", "port": "metrics"})
        self.assertEqual(self.master["readinessProbe"]["httpGet"],
                         {"path": "/readyz", "port": "metrics"})
        annotations = self.job_pod["metadata"]["annotations"]
        self.assertEqual(int(annotations["prometheus.io/port"]), ports["metrics"])
        service_ports = {p["name"]: p for p in self.by_kind["Service"]["spec"]["ports"]}
        self.assertEqual(service_ports["metrics"]["targetPort"], "metrics")

    def test_worker_metrics_and_probe_are_on_its_metrics_port(self):
        ports = {p["name"]: p["containerPort"] for p in self.worker["ports"]}
        self.assertEqual(value_of(self.worker_tokens, "--metrics-bind"),
                         "0.0.0.0:%d" % ports["metrics"])
        self.assertIn("--curve-secret", self.worker_tokens)  # Else only loopback is allowed.
        self.assertEqual(self.worker["livenessProbe"]["httpGet"],
                         {"path": "/healthz", "port": "metrics"})
        annotations = self.worker_pod["metadata"]["annotations"]
        self.assertEqual(int(annotations["prometheus.io/port"]), ports["metrics"])

    def test_job_fails_at_once_on_bad_input_and_ignores_evictions(self):
        job = self.by_kind["Job"]["spec"]
        self.assertEqual(self.job_pod["spec"]["restartPolicy"], "Never")
        rules = job["podFailurePolicy"]["rules"]
        fail = [r for r in rules if r["action"] == "FailJob"]
        self.assertEqual(len(fail), 1)
        self.assertEqual(fail[0]["onExitCodes"],
                         {"containerName": self.master["name"], "operator": "In", "values": [2]})
        ignore = [r for r in rules if r["action"] == "Ignore"]
        self.assertEqual(ignore[0]["onPodConditions"], [{"type": "DisruptionTarget"}])

    def test_worker_flags_are_accepted(self):
        self.assertEqual(self.worker["command"], ["ribo-worker"])
        self.assertLessEqual(flags(self.worker_tokens), WORKER_FLAGS)

    def test_ports_agree(self):
        port = self.master["ports"][0]
        bind = value_of(self.master_tokens, "--bind")
        self.assertEqual(bind, "tcp://0.0.0.0:%d" % port["containerPort"])
        service = self.by_kind["Service"]
        self.assertEqual(service["spec"]["ports"][0]["targetPort"], port["name"])
        self.assertLessEqual(service["spec"]["selector"].items(),
                             self.job_pod["metadata"]["labels"].items())
        connect = value_of(self.worker_tokens, "--connect")
        self.assertEqual(connect, "tcp://%s:%d" % (service["metadata"]["name"],
                                                   service["spec"]["ports"][0]["port"]))

    def mounts(self, pod, container):
        volumes = {v["name"]: v for v in pod["spec"]["volumes"]}
        return {m["mountPath"]: volumes[m["name"]] for m in container["volumeMounts"]}

    def file_in(self, mounts, path):
        """The volume holding `path` and the path inside it."""
        for mount, volume in mounts.items():
            if path.startswith(mount + "/"):
                return volume, path[len(mount) + 1:]
        self.fail("%s is on no volume" % path)

    def test_output_is_on_the_persistent_volume_and_the_sweep_in_the_config_map(self):
        mounts = self.mounts(self.job_pod, self.master)
        volume, _ = self.file_in(mounts, value_of(self.master_tokens, "--out"))
        self.assertEqual(volume["persistentVolumeClaim"]["claimName"],
                         self.by_kind["PersistentVolumeClaim"]["metadata"]["name"])
        sweep = self.master_tokens[self.master_tokens.index("run") + 1]
        volume, key = self.file_in(mounts, sweep)
        self.assertEqual(volume["configMap"]["name"],
                         self.by_kind["ConfigMap"]["metadata"]["name"])
        self.assertIn(key, self.by_kind["ConfigMap"]["data"])

    def check_secret(self, pod, container, tokens, flag, directory=False):
        volume, inside = self.file_in(self.mounts(pod, container), value_of(tokens, flag))
        self.assertIn("secret", volume, flag)
        paths = [item["path"] for item in volume["secret"]["items"]]
        if directory:
            self.assertTrue(any(p.startswith(inside + "/") and p.endswith(".pub") for p in paths))
        else:
            self.assertIn(inside, paths, flag)

    def test_keys_come_from_secrets(self):
        self.check_secret(self.job_pod, self.master, self.master_tokens, "--curve-secret")
        self.check_secret(self.job_pod, self.master, self.master_tokens, "--authorized-keys",
                          directory=True)
        self.check_secret(self.worker_pod, self.worker, self.worker_tokens, "--curve-secret")
        self.check_secret(self.worker_pod, self.worker, self.worker_tokens, "--master-key")

    def test_pods_run_as_the_images_user(self):
        uid = Dockerfile.final_user()
        for pod in (self.job_pod, self.worker_pod):
            context = pod["spec"]["securityContext"]
            self.assertTrue(context["runAsNonRoot"])
            self.assertEqual(str(context["runAsUser"]), uid)

    def test_the_sweep_in_the_config_map_is_the_quick_sweep(self):
        self.assertEqual(self.by_kind["ConfigMap"]["data"]["sweep.txtpb"],
                         read("deploy/sweeps/quick.txtpb"))


class Dockerfile(unittest.TestCase):
    @staticmethod
    def instructions():
        text = read("deploy/container/Dockerfile").replace("\\\n", " ")
        lines = [l.strip() for l in text.splitlines() if l.strip() and not l.startswith("#")]
        return [(l.split(None, 1)[0].upper(), l.split(None, 1)[1]) for l in lines]

    @classmethod
    def stages(cls):
        stages = []
        for op, rest in cls.instructions():
            if op == "FROM":
                stages.append([])
            stages[-1].append((op, rest))
        return stages

    @classmethod
    def stage(cls, name):
        """The stage `FROM IMAGE AS name`."""
        for stage in cls.stages():
            words = stage[0][1].split()
            if len(words) == 3 and words[1].upper() == "AS" and words[2] == name:
                return stage
        raise AssertionError("no stage %s in the Dockerfile" % name)

    @staticmethod
    def runs(stage):
        return " ".join(rest for op, rest in stage if op == "RUN")

    @staticmethod
    def copies(stage):
        """(sources, destination) of each COPY, without its --from."""
        out = []
        for op, rest in stage:
            if op == "COPY":
                words = [w for w in rest.split() if not w.startswith("--")]
                out.append((words[:-1], words[-1]))
        return out

    @classmethod
    def final_user(cls, stage=None):
        users = [rest for op, rest in (stage or cls.stages()[-1]) if op == "USER"]
        return users[-1].split(":")[0]

    def test_multi_stage_on_debian_12(self):
        stages = self.stages()
        self.assertGreaterEqual(len(stages), 2)
        named = set()
        for stage in stages:
            words = stage[0][1].split()
            if words[0] not in named:
                self.assertRegex(words[0], r"^debian:12(-slim)?$")
            if len(words) == 3:
                named.add(words[2])

    def packages(self, name):
        """The packages stage `name` and the stages it starts from install from the list,
        by running their selections on the real deploy/debian-packages.txt."""
        stage = self.stage(name)
        parent = stage[0][1].split()[0]
        inherited = [] if parent.startswith("debian:") else self.packages(parent)
        selects = re.findall(r"(awk '[^']*' /tmp/debian-packages.txt)", self.runs(stage))
        listed = os.path.join(SOURCE, "deploy/debian-packages.txt")
        own = []
        for select in selects:
            select = select.replace("/tmp/debian-packages.txt", shlex.quote(listed))
            own += subprocess.run(["bash", "-c", select], capture_output=True, text=True,
                                  check=True).stdout.split()
        self.assertFalse([p for p in own if p.startswith("#")])
        return inherited + own

    def test_runs_as_a_non_root_user(self):
        self.assertNotIn(self.final_user(), ("0", "root"))

    def test_final_image_holds_both_binaries(self):
        copies = " ".join(rest for op, rest in self.stages()[-1] if op == "COPY")
        self.assertIn("/out/ribo-master", copies)
        self.assertIn("/out/ribo-worker", copies)

    def test_final_image_holds_what_the_master_finds_beside_itself(self):
        # The layout of `cmake --install`: ribo-worker, report-viewer.js, claims/ beside it.
        where = {}
        for sources, destination in self.copies(self.stages()[-1]):
            for source in sources:
                where[os.path.basename(source)] = destination.rstrip("/")
        bin_dir = where["ribo-master"]
        self.assertEqual(where["ribo-worker"], bin_dir)
        self.assertEqual(where["report-viewer.js"], bin_dir)
        self.assertEqual(where["ribosomal-robots.txtpb"], bin_dir + "/claims")

    def test_the_full_build_has_the_master(self):
        self.assertNotIn("RIBO_BUILD_MASTER=OFF", self.runs(self.stage("build")))

    def test_worker_target_is_built_without_the_master(self):
        build = self.stage("build-worker")
        runs = self.runs(build)
        self.assertIn("-DRIBO_BUILD_MASTER=OFF", runs)
        self.assertIn("--target ribo-worker", runs)
        self.assertNotIn("master", runs.replace("RIBO_BUILD_MASTER", ""))
        # Its packages, from the real list: the compiler and libraries, no nodejs or npm.
        packages = self.packages("build-worker")
        self.assertIn("libode-dev", packages)
        self.assertIn("cmake", packages)
        for pkg in ("nodejs", "npm", "chromium", "libgtest-dev"):
            self.assertNotIn(pkg, packages)

    def test_the_full_build_installs_what_building_needs_alone(self):
        packages = self.packages("build")
        for pkg in ("libode-dev", "cmake", "nodejs", "npm", "libgoogle-perftools-dev"):
            self.assertIn(pkg, packages)
        # The tests' and the report's packages (Chromium's desktop libraries with it) stay out.
        for pkg in ("chromium", "clang", "libgtest-dev", "gnuplot-nox", "python3-yaml"):
            self.assertNotIn(pkg, packages)

    def test_the_master_reuses_the_workers_build(self):
        copies = [rest for op, rest in self.stage("build") if op == "COPY"]
        self.assertTrue(any(c.startswith("--from=build-worker /build ") for c in copies), copies)

    def test_npm_gets_the_ca_bundle_as_a_secret(self):
        runs = self.runs(self.stage("build"))
        self.assertIn("--mount=type=secret,id=ca-certificates", runs)
        self.assertIn("NODE_EXTRA_CA_CERTS=/run/secrets/ca-certificates", runs)

    def test_worker_image_holds_the_worker_alone(self):
        worker = self.stage("worker")
        self.assertRegex(worker[0][1], r"^debian:12-slim\b")
        copies = " ".join(rest for op, rest in worker if op == "COPY")
        self.assertIn("--from=build-worker /out/ribo-worker", copies)
        self.assertNotIn("ribo-master", copies)
        self.assertEqual(self.final_user(worker), self.final_user())
        cmd = [rest for op, rest in worker if op == "CMD"]
        self.assertEqual(cmd, ['["ribo-worker", "--help"]'])

    def test_exposes_the_masters_port(self):
        exposed = [rest for op, rest in self.stages()[-1] if op == "EXPOSE"]
        port = K8S["Job"]["spec"]["template"]["spec"]["containers"][0]["ports"][0]
        self.assertEqual(exposed, [str(port["containerPort"])])

    def test_runtime_packages_provide_every_linked_library(self):
        self.check_runtime_packages(self.stages()[-1], (MASTER, WORKER))

    def test_worker_runtime_packages_provide_every_library_it_links(self):
        self.check_runtime_packages(self.stage("worker"), (WORKER,))

    def check_runtime_packages(self, stage, binaries):
        runs = self.runs(stage)
        installed = set(re.search(r"--no-install-recommends ([^&]*)", runs).group(1).split())
        for pkg in installed:
            status = subprocess.run(["dpkg-query", "-W", "-f=${Status}", pkg],
                                    capture_output=True, text=True)
            self.assertIn("install ok installed", status.stdout, "%s: no such package" % pkg)
        # What apt installs with them: their dependencies, recursively.
        listing = subprocess.run(
            ["dpkg-query", "-W", "-f=${Package}\t${Depends},${Pre-Depends}\n"],
            capture_output=True, text=True, check=True).stdout
        depends = {}
        for line in listing.splitlines():
            name, _, deps = line.partition("\t")
            depends[name] = [d.strip().split()[0].split(":")[0] for d in re.split(r"[,|]", deps)
                             if d.strip()]
        closure, todo = set(), list(installed)
        while todo:
            pkg = todo.pop()
            if pkg not in closure:
                closure.add(pkg)
                todo += depends.get(pkg, [])
        libraries = set()
        for binary in binaries:
            ldd = subprocess.run(["ldd", binary], capture_output=True, text=True, check=True)
            libraries |= set(re.findall(r"=> (/\S+)", ldd.stdout))
        # Their packages, in one dpkg call (a path may be known with or without /usr).
        candidates = {lib: [lib, os.path.realpath(lib), "/usr" + lib] for lib in libraries}
        found = subprocess.run(["dpkg", "-S"] + sorted({c for cs in candidates.values() for c in cs}),
                               capture_output=True, text=True).stdout
        owners = {}
        for line in found.splitlines():
            pkg, _, path = line.partition(": ")
            owners[path.strip()] = pkg.split(":")[0].split(",")[0]
        for lib, paths in sorted(candidates.items()):
            owner = next((owners[p] for p in paths if p in owners), None)
            self.assertIsNotNone(owner, lib)
            priority = subprocess.run(["dpkg-query", "-W", "-f=${Priority}", owner],
                                      capture_output=True, text=True).stdout
            self.assertTrue(owner in closure or priority == "required",
                            "%s (%s) is not installed in the runtime image" % (lib, owner))


class Systemd(unittest.TestCase):
    UNIT = "deploy/systemd/ribo-worker@.service"

    def exec_start(self):
        line = re.search(r"^ExecStart=(.*)$", read(self.UNIT), re.M).group(1)
        return shlex.split(line)

    def test_flags_are_accepted(self):
        argv = self.exec_start()
        self.assertEqual(os.path.basename(argv[0]), "ribo-worker")
        self.assertLessEqual(flags(argv), WORKER_FLAGS)

    def test_key_credentials_are_loaded(self):
        text = read(self.UNIT)
        argv = self.exec_start()
        for flag in ("--curve-secret", "--master-key"):
            name = value_of(argv, flag)
            self.assertTrue(name.startswith("%d/"), flag)
            self.assertRegex(text, r"(?m)^LoadCredential=%s:/" % re.escape(name[3:]))

    def test_systemd_analyze_verifies_it(self):
        if not shutil.which("systemd-analyze"):
            self.skipTest("no systemd-analyze")
        with tempfile.TemporaryDirectory() as tmp:
            # The installed path of the binary, here the built one.
            text = read(self.UNIT).replace("/usr/local/bin/ribo-worker", WORKER)
            path = os.path.join(tmp, "ribo-worker@.service")
            with open(path, "w", encoding="utf-8") as f:
                f.write(text)
            result = subprocess.run(["systemd-analyze", "verify", path], capture_output=True,
                                    text=True, cwd=tmp)
            self.assertEqual(result.returncode, 0, result.stdout + result.stderr)


class Slurm(unittest.TestCase):
    SCRIPTS = ("deploy/slurm/ribo-sweep.sbatch", "deploy/slurm/ribo-sweeps.sbatch",
               "deploy/slurm/install-slurm.sh")

    def test_scripts_parse(self):
        for script in self.SCRIPTS:
            result = subprocess.run(["bash", "-n", os.path.join(SOURCE, script)],
                                    capture_output=True, text=True)
            self.assertEqual(result.returncode, 0, script + ": " + result.stderr)

    def array(self, name):
        text = read("deploy/slurm/ribo-sweep.sbatch")
        return re.search(r"^%s=\((.*?)\)$" % name, text, re.M | re.S).group(1)

    def test_flags_are_accepted(self):
        self.assertLessEqual(set(FLAG.findall(self.array("master_args"))),
                             MASTER_RUN & MASTER_RESUME)
        self.assertLessEqual(set(FLAG.findall(self.array("worker_args"))), WORKER_FLAGS)
        self.assertIn("--out", help_flags(MASTER, "keygen"))

    def test_sbatch_directives_are_known(self):
        known = {"--job-name", "--ntasks", "--cpus-per-task", "--time", "--requeue",
                 "--open-mode", "--signal", "--output", "--array"}
        for script in self.SCRIPTS[:2]:
            directives = re.findall(r"^#SBATCH (--[a-z-]+)", read(script), re.M)
            self.assertTrue(directives)
            self.assertLessEqual(set(directives), known, script)


class CiEntryPoint(unittest.TestCase):
    """.ci/run runs the README's test command with CI=true unless the CI service set CI."""

    def run_ci(self, env):
        with tempfile.TemporaryDirectory() as tmp:
            os.makedirs(os.path.join(tmp, ".ci"))
            os.makedirs(os.path.join(tmp, "deploy", "local"))
            shutil.copy(os.path.join(SOURCE, ".ci", "run"), os.path.join(tmp, ".ci", "run"))
            # A stand-in for the test command that reports what it was given.
            with open(os.path.join(tmp, "deploy", "local", "test.sh"), "w", encoding="utf-8") as f:
                f.write('echo "test.sh CI=${CI:-unset}"\n')
            result = subprocess.run(["bash", os.path.join(tmp, ".ci", "run")], env=env,
                                    capture_output=True, text=True, check=True)
            return result.stdout.strip()

    def test_sets_ci_when_unset(self):
        env = {k: v for k, v in os.environ.items() if k != "CI"}
        self.assertEqual(self.run_ci(env), "test.sh CI=true")

    def test_keeps_the_services_value(self):
        self.assertEqual(self.run_ci(dict(os.environ, CI="false")), "test.sh CI=false")

    def test_readme_names_the_same_command(self):
        self.assertIn("bash deploy/local/test.sh", read("README.md"))
        self.assertRegex(read(".ci/run"), r"(?m)^exec bash deploy/local/test.sh$")


if __name__ == "__main__":
    unittest.main(argv=sys.argv[:1], verbosity=2)
