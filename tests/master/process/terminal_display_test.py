#!/usr/bin/python3
"""What `ribo-master run` prints on a terminal and elsewhere, with a real master and local
worker on a small sweep.

On a terminal: the progress block (a line a treatment and one for the sweep) and no line a
run-generation, which go to --log-file, or to the terminal with --verbose. Elsewhere (a pipe):
today's lines, a run-generation each, and the one-line progress.

    terminal_display_test.py RIBO_MASTER
"""
import os
import pty
import select
import subprocess
import sys
import tempfile
import unittest

MASTER = os.path.abspath(sys.argv[1])
SWEEP = """name: "display"
base_seed: 3
generations: 3
runs_per_treatment: 2
defaults { neat { population_size: 6 } }
treatment { name: "60x10" ribbon { segments: 60 motor_spacing: 10 } }
treatment { name: "60x30" ribbon { segments: 60 motor_spacing: 30 } }
"""
GENERATION_LINE = "/run-00 generation 0: best"


class TerminalDisplay(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.TemporaryDirectory(prefix="ribo-display-")
        self.sweep = os.path.join(self.dir.name, "display.txtpb")
        with open(self.sweep, "w") as f:
            f.write(SWEEP)

    def tearDown(self):
        self.dir.cleanup()

    def run_master(self, *extra, terminal):
        """The master's stderr as read from a pseudo-terminal or a pipe, and its exit status."""
        out = os.path.join(self.dir.name, "out-" + str(len(os.listdir(self.dir.name))))
        command = [MASTER, "run", self.sweep, "--out", out, "--local-workers", "1", *extra]
        if not terminal:
            done = subprocess.run(command, capture_output=True, text=True, timeout=300)
            return done.stderr, done.returncode
        parent, child = pty.openpty()
        process = subprocess.Popen(command, stdin=subprocess.DEVNULL, stdout=child, stderr=child)
        os.close(child)
        seen = b""
        while True:
            ready, _, _ = select.select([parent], [], [], 300)
            if not ready:
                process.kill()
                self.fail("the master printed nothing for 300 s")
            try:
                chunk = os.read(parent, 65536)
            except OSError:  # The other side closed: the master has exited.
                break
            if not chunk:
                break
            seen += chunk
        os.close(parent)
        return seen.decode(errors="replace"), process.wait(timeout=60)

    def test_a_terminal_shows_the_block_and_no_line_a_generation(self):
        log = os.path.join(self.dir.name, "master.log")
        seen, status = self.run_master("--log-file", log, terminal=True)
        self.assertEqual(status, 0, seen)
        self.assertNotIn(GENERATION_LINE, seen)
        self.assertIn("2/2 runs done", seen)  # A treatment's line.
        self.assertRegex(seen, r"all +\d/4 runs, \d+/12 run-generations \| [\d.]+ eval/s")
        self.assertIn("\x1b[J", seen)  # Redrawn in place.
        # The last block stays on the screen, above the lines printed after it.
        self.assertLess(seen.rfind("\x1b[J"), seen.rfind("4/4 runs, 12/12 run-generations"))
        self.assertIn(GENERATION_LINE, open(log).read())

    def test_verbose_prints_them_on_the_terminal_too(self):
        seen, status = self.run_master("--verbose", terminal=True)
        self.assertEqual(status, 0, seen)
        self.assertIn(GENERATION_LINE, seen)
        self.assertIn("60x30: final best", seen)

    def test_elsewhere_the_output_is_todays(self):
        seen, status = self.run_master(terminal=False)
        self.assertEqual(status, 0, seen)
        self.assertIn(GENERATION_LINE, seen)
        self.assertRegex(seen, r"runs \d/4 \[[^\]]*\] \| [\d.]+ eval/s \| \d+ workers \| best ")
        self.assertNotIn("\x1b[", seen)
        self.assertNotIn("run-generations |", seen)


if __name__ == "__main__":
    unittest.main(argv=sys.argv[:1])
