#!/usr/bin/env python3
"""The cost of a sweep per treatment, from its log (ribo-master --log-file).

Each generation's line ends `| cache H/L hits, S worker s`: S is the seconds the workers spent
simulating that generation's robots (cache misses). Prints, per treatment, worker seconds per
run-generation, the cache's hit rate, milliseconds per simulated robot, and the core-hours of
RUNS runs of GENERATIONS generations at that rate, as a Markdown table.

    deploy/tools/sweep-cost.py out/repro.log [--runs 40] [--generations 500]
"""
import argparse
import collections
import re
import sys

LINE = re.compile(r"\] info: (\S+)/run-\d+ generation \d+: .*\| cache (\d+)/(\d+) hits, (\S+) worker s")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("log")
    parser.add_argument("--runs", type=int, default=40)
    parser.add_argument("--generations", type=int, default=500)
    args = parser.parse_args()
    seconds = collections.defaultdict(float)
    rows = collections.Counter()
    hits = collections.Counter()
    lookups = collections.Counter()
    with open(args.log, errors="replace") as log:
        for line in log:
            match = LINE.search(line)
            if not match:
                continue
            treatment, hit, looked, worker_s = match.groups()
            seconds[treatment] += float(worker_s)
            rows[treatment] += 1
            hits[treatment] += int(hit)
            lookups[treatment] += int(looked)
    if not rows:
        sys.exit(f"{args.log}: no generation lines with worker seconds")
    print(f"| treatment | worker s per run-generation | cache hits | ms per simulated robot | "
          f"core-hours at {args.runs} runs x {args.generations} generations |")
    print("| --- | --- | --- | --- | --- |")
    total = 0.0
    for treatment in rows:
        per = seconds[treatment] / rows[treatment]
        misses = lookups[treatment] - hits[treatment]
        ms = f"{1000 * seconds[treatment] / misses:.1f}" if misses else "-"
        share = f"{100 * hits[treatment] / lookups[treatment]:.0f}%" if lookups[treatment] else "-"
        core_hours = per * args.runs * args.generations / 3600
        total += core_hours
        print(f"| {treatment} | {per:.2f} | {share} | {ms} | {core_hours:.1f} |")
    print(f"| all | | | | {total:.1f} |")


if __name__ == "__main__":
    main()
