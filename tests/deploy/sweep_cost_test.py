#!/usr/bin/env python3
"""deploy/tools/sweep-cost.py on a log and on a database written here: the per-treatment table
it prints, the same from both.

Usage: sweep_cost_test.py SOURCE_DIR
"""
import os
import sqlite3
import subprocess
import sys
import tempfile
import unittest

SOURCE = os.path.abspath(sys.argv[1]) if len(sys.argv) > 1 else "."
TOOL = os.path.join(SOURCE, "deploy", "tools", "sweep-cost.py")

LOG = """\
2026-12-15 15:45:08.637 [master] info: 60x10/run-00 generation 0: best 7.6 mean 0.3 species 2 fold collisions 90% best CPPN 0 hidden 4 links, 60 segments | cache 0/100 hits, 1.5 worker s
2026-12-15 15:45:09.206 [master] info: 60x10/run-01 generation 0: best 16.6 mean 0.4 species 2 fold collisions 90% best CPPN 0 hidden 4 links, 60 segments | cache 50/100 hits, 0.5 worker s
2026-12-15 15:45:09.300 [master] info: worker vm:1 joined (credit 2); 1 workers
2026-12-15 15:45:09.562 [master] info: 300x30/run-00 generation 0: best 0.0 mean 0.0 species 2 fold collisions 100% best CPPN 0 hidden 4 links, 300 segments | cache 100/100 hits, 0.0 worker s
"""


class SweepCost(unittest.TestCase):
    def run_tool(self, text, *args):
        with tempfile.NamedTemporaryFile("w", suffix=".log", delete=False) as log:
            log.write(text)
        try:
            return subprocess.run([sys.executable, TOOL, log.name, *args], capture_output=True,
                                  text=True, check=False)
        finally:
            os.unlink(log.name)

    def test_table_per_treatment(self):
        done = self.run_tool(LOG, "--runs", "2", "--generations", "3600")
        self.assertEqual(done.returncode, 0, done.stderr)
        rows = [line for line in done.stdout.splitlines() if line.startswith("| 60x10")]
        # 2 worker s over 2 run-generations; 50 of 200 hits; 2 s over 150 simulated robots;
        # 1 s x 2 runs x 3600 generations = 2 core-hours.
        self.assertEqual(rows, ["| 60x10 | 1.00 | 25% | 13.3 | 2.0 |"])
        self.assertIn("| 300x30 | 0.00 | 100% | - | 0.0 |", done.stdout)
        self.assertIn("| all | | | | 2.0 |", done.stdout)

    def test_a_database_gives_the_logs_table(self):
        with tempfile.TemporaryDirectory() as sweep:
            db = sqlite3.connect(os.path.join(sweep, "results.sqlite"))
            db.execute("CREATE TABLE generation (treatment TEXT, run INTEGER, generation INTEGER, "
                       "cache_lookups INTEGER, cache_hits INTEGER, worker_seconds REAL)")
            db.executemany("INSERT INTO generation VALUES (?, ?, ?, ?, ?, ?)", [
                ("60x10", 0, 0, 100, 0, 1.5), ("60x10", 1, 0, 100, 50, 0.5),
                ("300x30", 0, 0, 100, 100, 0.0),
                ("300x30", 0, 1, None, None, None)])  # Exported: no cost recorded.
            db.commit()
            db.close()
            done = subprocess.run([sys.executable, TOOL, sweep, "--runs", "2", "--generations",
                                   "3600"], capture_output=True, text=True, check=False)
        self.assertEqual(done.returncode, 0, done.stderr)
        self.assertEqual(done.stdout, self.run_tool(LOG, "--runs", "2", "--generations",
                                                    "3600").stdout)

    def test_a_log_without_generations_is_an_error(self):
        done = self.run_tool("nothing here\n")
        self.assertNotEqual(done.returncode, 0)
        self.assertIn("no generations", done.stderr)


if __name__ == "__main__":
    unittest.main(argv=sys.argv[:1])
