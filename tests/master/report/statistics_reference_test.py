#!/usr/bin/env python3
"""The report's statistics against SciPy, to 1e-9, on fixed samples: heavy ties, zero-inflated
samples, equal samples, n = 2 and samples without spread. Usage: statistics_reference_test.py
REFERENCE_BINARY. Needs Debian's python3-scipy (a test package).

By design the two differ in one place: SciPy's t-tests give NaN for samples without spread,
where the report gives nothing ("not testable"); the test checks that the binary says none
there. SciPy has no TOST, Holm or A12: those are checked against their formulas on SciPy's t
distribution and U statistic. Quantiles of t are SciPy's survival function inverted to the last
bit: SciPy's own t.ppf is off by about 1e-8 at some degrees of freedom (at 39, t.sf of
t.ppf(0.975) is 0.0250000004)."""
import subprocess
import sys

import numpy as np
from scipy import optimize, stats

TOLERANCE = 1e-9

CASES = {
    "normal-ish": ([31.2, 28.4, 35.1, 30.0, 29.7, 33.3, 27.9, 32.6, 34.0, 30.8],
                   [24.1, 26.3, 22.8, 25.5, 27.0, 23.9, 24.7, 26.8], 2.0),
    "heavy ties (the 150 x10 attractor)": ([15.2295] * 7 + [12.1, 15.2295, 9.8, 17.3],
                                           [15.2295] * 5 + [20.1, 18.7, 15.2295, 22.4], 1.5),
    "zero-inflated": ([0.0] * 6 + [3.2, 5.1, 0.0, 7.7, 1.4, 0.0],
                      [0.0] * 2 + [4.4, 6.3, 8.1, 2.2, 5.5, 0.0, 9.0, 3.3], 3.0),
    "equal samples": ([1.0, 2.0, 3.0, 4.0], [1.0, 2.0, 3.0, 4.0], 0.5),
    "n = 2": ([10.0, 12.5], [7.5, 8.0], 1.0),
    "small, no ties (exact U)": ([3.1, 4.7, 2.2, 5.9, 4.0], [1.3, 0.4, 2.8, 1.9, 3.5, 0.7], 1.0),
    "one sample without spread": ([5.0, 5.0, 5.0, 5.0], [4.0, 6.5, 5.5, 3.9, 4.4], 1.0),
    "both without spread": ([5.0, 5.0, 5.0], [5.0, 5.0, 5.0], 1.0),
    "one run": ([5.0], [4.0, 6.5, 5.5], 1.0),
    "forty runs": (list(np.round(np.linspace(10, 40, 40) ** 1.1 % 37, 6)),
                   list(np.round(np.linspace(12, 30, 40) ** 1.2 % 29, 6)), 4.0),
}


def t_quantile(upper, df):
    """t with P(T >= t) = upper, by SciPy's survival function."""
    return optimize.brentq(lambda t: stats.t.sf(t, df) - upper, -1e3, 1e3, xtol=1e-15, rtol=1e-15)


def run(binary, a, b, margin):
    text = " ".join(map(repr, a)) + "\n" + " ".join(map(repr, b)) + "\n" + repr(margin) + "\n"
    out = subprocess.run([binary], input=text, capture_output=True, text=True, check=True).stdout
    values = {}
    for line in out.splitlines():
        name, value = line.split()
        values[name] = None if value == "none" else float(value)
    return values


def holm(p):
    order = sorted(range(len(p)), key=lambda i: p[i])
    adjusted, running = [0.0] * len(p), 0.0
    for rank, i in enumerate(order):
        running = max(running, min(1.0, (len(p) - rank) * p[i]))
        adjusted[i] = running
    return adjusted


def main():
    binary = sys.argv[1]
    failures = []

    def check(case, name, ours, theirs):
        if theirs is None or (isinstance(theirs, float) and np.isnan(theirs)):
            if ours is not None:
                failures.append(f"{case}: {name}: SciPy gives none, the report {ours}")
            return
        if ours is None:
            failures.append(f"{case}: {name}: the report gives none, SciPy {theirs}")
            return
        if abs(ours - theirs) > TOLERANCE * max(1.0, abs(theirs)):
            failures.append(f"{case}: {name}: {ours!r} against SciPy's {theirs!r}")

    for case, (a, b, margin) in CASES.items():
        ours = run(binary, a, b, margin)
        x, y = np.array(a), np.array(b)
        testable = len(a) > 1 and len(b) > 1 and (np.var(x) > 0 or np.var(y) > 0)
        student = stats.ttest_ind(x, y, equal_var=True) if testable else None
        welch = stats.ttest_ind(x, y, equal_var=False) if testable else None
        check(case, "student_p", ours.get("student_p"), student.pvalue if student else None)
        check(case, "welch_p", ours.get("welch_p"), welch.pvalue if welch else None)
        welch_se = welch_df = None
        if testable:
            va, vb = np.var(x, ddof=1) / len(x), np.var(y, ddof=1) / len(y)
            welch_se = np.sqrt(va + vb)
            welch_df = (va + vb) ** 2 / (va ** 2 / (len(x) - 1) + vb ** 2 / (len(y) - 1))
            check(case, "welch_df", ours.get("welch_df"), welch_df)
            diff = x.mean() - y.mean()
            half = t_quantile(0.025, welch_df) * welch_se
            check(case, "ci_low", ours.get("ci_low"), diff - half)
            check(case, "ci_high", ours.get("ci_high"), diff + half)
            check(case, "tost_p_lower", ours.get("tost_p_lower"),
                  stats.t.sf((diff + margin) / welch_se, welch_df))
            check(case, "tost_p_upper", ours.get("tost_p_upper"),
                  stats.t.sf((margin - diff) / welch_se, welch_df))
            check(case, "tost_p", ours.get("tost_p"),
                  max(stats.t.sf((diff + margin) / welch_se, welch_df),
                      stats.t.sf((margin - diff) / welch_se, welch_df)))
        else:
            check(case, "ci_low", ours.get("ci_low"), None)
            check(case, "tost_p", ours.get("tost_p"), None)
        # The error bars of Fig. 5 and 7: the 95% interval of a's mean.
        check(case, "mean_half_width", ours.get("mean_half_width"),
              t_quantile(0.025, len(a) - 1) * stats.sem(x) if len(a) > 1 else None)
        mwu = stats.mannwhitneyu(x, y, alternative="two-sided")
        check(case, "mwu_u", ours.get("mwu_u"), float(mwu.statistic))
        check(case, "mwu_p", ours.get("mwu_p"), float(mwu.pvalue))
        check(case, "a12", ours.get("a12"), float(mwu.statistic) / (len(a) * len(b)))
        family = [p for p in (student.pvalue if student else None,
                              welch.pvalue if welch else None, float(mwu.pvalue)) if p is not None]
        for i, adjusted in enumerate(holm(family)):
            check(case, f"holm_{i}", ours.get(f"holm_{i}"), adjusted)
        print(f"{case}: checked", "(exact U)" if ours.get("mwu_exact") else "(normal U)")
    if failures:
        print("\n".join(failures))
        sys.exit(1)
    print(f"every statistic within {TOLERANCE} of SciPy on {len(CASES)} cases")


if __name__ == "__main__":
    main()
