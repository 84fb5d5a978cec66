#!/usr/bin/env python3
"""deploy/tools/search-summary.py on a report written here: the tables it prints.

Usage: search_summary_test.py SOURCE_DIR
"""
import json
import os
import subprocess
import sys
import tempfile
import unittest

SOURCE = os.path.abspath(sys.argv[1]) if len(sys.argv) > 1 else "."
TOOL = os.path.join(SOURCE, "deploy", "tools", "search-summary.py")


def run(final, first_viable, rejected):
    r = {"final_best_fitness": final, "fold_collision_share": [1.0, rejected]}
    if first_viable is not None:
        r["first_viable_generation"] = str(first_viable)  # JSON prints uint64 as a string.
    return r


REPORT = {"treatments": [
    {"name": "plain", "runs": [run(0.0, None, 1.0), run(4.0, 3, 0.5), run(8.0, 9, 0.3)]},
    {"name": "grid",
     "runs": [run(2.0, 0, 0.9), run(2.0, 1, 0.7)],
     "search": {"mode": "MAP-Elites", "final_archive_size": {"mean": 3.5},
                "grid": [{"fitness": 2.0}, {}, {"fitness": -1.5}, {"fitness": 0.5}]}},
]}


class SearchSummary(unittest.TestCase):
    def run_tool(self, report, *args):
        with tempfile.TemporaryDirectory() as out:
            if report is not None:
                os.mkdir(os.path.join(out, "report"))
                with open(os.path.join(out, "report", "report.json"), "w") as file:
                    json.dump(report, file)
            return subprocess.run([sys.executable, TOOL, out, *args], capture_output=True,
                                  text=True, check=False)

    def test_a_row_per_treatment_and_per_grid(self):
        done = self.run_tool(REPORT, "--runs")
        self.assertEqual(done.returncode, 0, done.stderr)
        lines = done.stdout.splitlines()
        # Finals 0, 4, 8: mean 4, sd 4; one run never viable; first viable 3 and 9; the viable
        # runs' mean 6; rejected last 1.0, 0.5, 0.3: median 50%.
        self.assertIn("| plain | 4.0 (4.0) | 4.0 | 1 | 6 (3-9) | 6.0 | 50% |  |", lines)
        self.assertIn("| grid | 2.0 (0.0) | 2.0 | 0 | 0.5 (0-1) | 2.0 | 80% | 3.5 |", lines)
        # A cell without a fitness field holds 0 (protobuf's JSON leaves out zeros).
        self.assertIn("| grid | 4 | 2 | 1 | 1 |", lines)
        self.assertIn("plain: 0.00 4.00 8.00", lines)

    def test_a_sweep_without_a_report_is_an_error(self):
        done = self.run_tool(None)
        self.assertNotEqual(done.returncode, 0)
        self.assertIn("ribo-master report", done.stderr)


if __name__ == "__main__":
    unittest.main(argv=sys.argv[:1])
