#!/usr/bin/env python3
"""Held travel of a sweep's robots under two rescores, robot by robot.

Pairs the `motors-held` rows of DIR/rescore/NAME.csv and DIR/rescore/AGAINST.csv (`ribo-master
rescore --name`) by treatment and run, and prints per treatment, as a Markdown table: the mean
travel of the centre of mass with the motors held under each, the mean and largest paired
difference, its 90% confidence interval, and the two one-sided tests' p that the difference lies
within +-MARGIN metres. Equivalent at the 5% level when that p is below 0.05 (the interval
inside the margin). Against `GROUND_ONLY`, where no part can push another, it says whether a
reading's contacts move robots whose motors are held (docs/results.md, "Robots that walk by
their motors"). Needs python3-scipy.

    deploy/tools/held-travel.py ~/ribo-runs/physics-factorial model --against ground-only
"""
import argparse
import collections
import csv
import math
import os
import sys

from scipy import stats


def held_travel(path):
    """(treatment, run) -> travel_m of the motors-held check, treatments in file order."""
    rows = collections.OrderedDict()
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            if row["check"] == "motors-held":
                rows[(row["treatment"], int(row["run"]))] = float(row["travel_m"])
    return rows


def paired(differences, margin):
    """Mean, largest |d|, 90% CI and TOST p of paired differences within +-margin."""
    n = len(differences)
    mean = sum(differences) / n
    largest = max(abs(d) for d in differences)
    if n < 2:
        return mean, largest, None, None, None
    sd = math.sqrt(sum((d - mean) ** 2 for d in differences) / (n - 1))
    if sd == 0:
        p = 0.0 if abs(mean) < margin else 1.0
        return mean, largest, mean, mean, p
    se = sd / math.sqrt(n)
    lower_p = stats.t.sf((mean + margin) / se, n - 1)  # H0: difference <= -margin.
    upper_p = stats.t.cdf((mean - margin) / se, n - 1)  # H0: difference >= +margin.
    half = stats.t.ppf(0.95, n - 1) * se
    return mean, largest, mean - half, mean + half, max(lower_p, upper_p)


def number(x, digits=3):
    if x is None:
        return ""
    return f"{0.0 if round(x, digits) == 0 else x:.{digits}f}"  # No "-0.000".


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("dir", help="the sweep's output directory")
    parser.add_argument("name", nargs="?", default="model", help="the rescore to test (default model)")
    parser.add_argument("--against", default="ground-only", help="the rescore to pair it with")
    parser.add_argument("--margin", type=float, default=0.3, help="equivalence margin in metres")
    args = parser.parse_args()
    paths = [os.path.join(args.dir, "rescore", n + ".csv") for n in (args.name, args.against)]
    for path in paths:
        if not os.path.exists(path):
            sys.exit(f"held-travel: {path}: no such rescore (ribo-master rescore {args.dir} --name ...)")
    mine, theirs = (held_travel(p) for p in paths)
    by_treatment = collections.OrderedDict()
    for key, travel in mine.items():
        if key in theirs:
            by_treatment.setdefault(key[0], []).append((travel, theirs[key]))
    if not by_treatment:
        sys.exit(f"held-travel: {paths[0]} and {paths[1]} share no robot")
    print(f"| treatment | robots | held travel, {args.name} (m) | {args.against} (m) | mean difference "
          f"| largest difference | 90% CI | p within {args.margin:g} m | verdict |")
    print("| --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    for treatment, pairs in by_treatment.items():
        differences = [a - b for a, b in pairs]
        mean, largest, low, high, p = paired(differences, args.margin)
        verdict = "too few robots" if p is None else (
            "equivalent" if p < 0.05 else "not shown equivalent")
        interval = "" if low is None else f"[{number(low)}, {number(high)}]"
        print(f"| {treatment} | {len(pairs)} | {number(sum(a for a, _ in pairs) / len(pairs))} "
              f"| {number(sum(b for _, b in pairs) / len(pairs))} | {number(mean)} | {number(largest)} "
              f"| {interval} | {'' if p is None else f'{p:.2g}'} | {verdict} |")


if __name__ == "__main__":
    main()
