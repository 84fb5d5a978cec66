#!/usr/bin/env python3
"""deploy/tools/held-travel.py on two rescores written here: the paired difference, its
interval and the two one-sided tests against SciPy's one-sample t-test, the verdicts, and clear
errors for a missing rescore.

Usage: held_travel_test.py SOURCE_DIR
"""
import os
import subprocess
import sys
import tempfile
import unittest

from scipy import stats

SOURCE = os.path.abspath(sys.argv[1]) if len(sys.argv) > 1 else "."
TOOL = os.path.join(SOURCE, "deploy", "tools", "held-travel.py")
HEADER = "treatment,run,check,ode_seed,generations,finished,status,fitness,travel_m,start_overlaps,segments,motors\n"

# Per treatment, each robot's held travel under the two rescores: "pushed" travels metres more
# under its model than with ground contacts only; "still" is the same within millimetres.
PUSHED = [(4.0, 0.5), (9.0, 1.0), (2.5, 0.2), (7.0, 0.9)]
STILL = [(0.500, 0.501), (1.200, 1.198), (0.000, 0.000), (0.800, 0.803), (2.000, 2.001)]


def rescore(rows):
    text = HEADER
    for treatment, run, travel in rows:
        text += f"{treatment},{run},as-evolved,0,10,1,OK,5.0,5.0,3,60,1\n"
        text += f"{treatment},{run},motors-held,0,10,1,OK,0.0,{travel!r},3,60,1\n"
    return text


class HeldTravel(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.mkdtemp()
        os.makedirs(os.path.join(self.dir, "rescore"))
        model = [("pushed", i, a) for i, (a, _) in enumerate(PUSHED)] + \
                [("still", i, a) for i, (a, _) in enumerate(STILL)]
        ground = [("pushed", i, b) for i, (_, b) in enumerate(PUSHED)] + \
                 [("still", i, b) for i, (_, b) in enumerate(STILL)] + [("other", 0, 1.0)]
        for name, rows in (("model", model), ("ground-only", ground)):
            with open(os.path.join(self.dir, "rescore", name + ".csv"), "w") as f:
                f.write(rescore(rows))

    def run_tool(self, *args):
        return subprocess.run([sys.executable, TOOL, self.dir, *args], capture_output=True,
                              text=True, check=False)

    def rows(self, out):
        lines = [line for line in out.splitlines() if line.startswith("| ") and "---" not in line]
        return {cells[0]: cells for cells in
                ([c.strip() for c in line.strip("|").split("|")] for line in lines[1:])}

    def test_the_pushed_robots_are_not_equivalent_and_the_still_ones_are(self):
        result = self.run_tool()
        self.assertEqual(result.returncode, 0, result.stderr)
        rows = self.rows(result.stdout)
        self.assertEqual(list(rows), ["pushed", "still"])  # "other" has no pair.
        self.assertEqual(rows["pushed"][-1], "not shown equivalent")
        self.assertEqual(rows["still"][-1], "equivalent")
        self.assertEqual(rows["pushed"][1], "4")
        self.assertEqual(rows["pushed"][2], "5.625")  # Mean held travel under the model.
        self.assertEqual(rows["pushed"][4], "4.975")  # Mean of the differences.
        self.assertEqual(rows["pushed"][5], "8.000")  # The largest.

    def test_the_tests_are_scipys(self):
        rows = self.rows(self.run_tool("--margin", "0.01").stdout)
        d = [a - b for a, b in STILL]
        lower = stats.ttest_1samp(d, -0.01, alternative="greater").pvalue
        upper = stats.ttest_1samp(d, 0.01, alternative="less").pvalue
        self.assertEqual(rows["still"][7], f"{max(lower, upper):.2g}")
        interval = stats.t.interval(0.90, len(d) - 1, loc=sum(d) / len(d), scale=stats.sem(d))
        self.assertEqual(rows["still"][6], f"[{interval[0]:.3f}, {interval[1]:.3f}]")

    def test_a_missing_rescore_is_named(self):
        result = self.run_tool("model", "--against", "overlaps-ignored")
        self.assertNotEqual(result.returncode, 0)
        self.assertIn("overlaps-ignored.csv: no such rescore", result.stderr)


if __name__ == "__main__":
    unittest.main(argv=sys.argv[:1])
