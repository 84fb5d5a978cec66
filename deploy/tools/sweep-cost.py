#!/usr/bin/env python3
"""The cost of a sweep per treatment, from its database (DIR/results.sqlite) or its log.

Each generation records its cache hits and lookups and S, the seconds the workers spent
simulating its robots (cache misses): in the database's generation table, or at the end of its
log line (`| cache H/L hits, S worker s`, ribo-master --log-file). Prints, per treatment, worker
seconds per run-generation, the cache's hit rate, milliseconds per simulated robot, and the
core-hours of RUNS runs of GENERATIONS generations at that rate, as a Markdown table.
Generations without a recorded cost (a database made by `ribo-master export`) are left out.

    deploy/tools/sweep-cost.py out/repro [--runs 40] [--generations 500]
    deploy/tools/sweep-cost.py out/repro.log
"""
import argparse
import collections
import os
import re
import sqlite3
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
    database = os.path.join(args.log, "results.sqlite") if os.path.isdir(args.log) else args.log
    if database.endswith(".sqlite"):
        db = sqlite3.connect(f"file:{database}?mode=ro", uri=True)
        for treatment, worker_s, n, hit, looked in db.execute(
                "SELECT treatment, sum(worker_seconds), count(*), sum(cache_hits), "
                "sum(cache_lookups) FROM generation WHERE worker_seconds IS NOT NULL "
                "GROUP BY treatment ORDER BY min(rowid)"):
            seconds[treatment], rows[treatment] = worker_s, n
            hits[treatment], lookups[treatment] = hit, looked
    else:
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
        sys.exit(f"{args.log}: no generations with worker seconds")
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
