#!/usr/bin/env python3
"""How each treatment of a sweep left the zero plateau, from its report (ribo-master report DIR).

Reads DIR/report/report.json. Prints two Markdown tables: one row per treatment, then one row per
MAP-Elites grid. The first table gives, per treatment:
- the final best fitness: mean (sd) and median over runs;
- the runs never viable (no design passed the fold check);
- the first viable generation: median (range) over the viable runs;
- the mean final best of the viable runs alone;
- the median over runs of the share rejected in the last generation;
- the archive at the end (novelty: behaviours, MAP-Elites: cells), the mean over runs.
The second counts the cells of each grid (the best elite of all runs in a cell) by fitness:
above 0 (a walker), exactly 0 (a design that did not walk), below 0 (walks backwards).

    deploy/tools/search-summary.py ~/ribo-runs/search [--runs]

--runs adds each treatment's final bests, sorted, one line each.
"""
import argparse
import json
import os
import statistics
import sys


def spread(values, digits=1):
    if not values:
        return "-"
    median = statistics.median(values)
    return f"{median:g} ({min(values)}-{max(values)})" if digits == 0 else f"{median:.{digits}f}"


def treatment_row(t):
    runs = t.get("runs", [])
    finals = [r.get("final_best_fitness", 0.0) for r in runs]
    viable = [r for r in runs if "first_viable_generation" in r]
    first = [int(r["first_viable_generation"]) for r in viable]
    rejected = [r["fold_collision_share"][-1] for r in runs if r.get("fold_collision_share")]
    archive = t.get("search", {}).get("final_archive_size", {}).get("mean")
    mean = statistics.mean(finals) if finals else 0.0
    sd = statistics.stdev(finals) if len(finals) > 1 else 0.0
    viable_mean = statistics.mean(r.get("final_best_fitness", 0.0) for r in viable) if viable else None
    cells = [
        t["name"],
        f"{mean:.1f} ({sd:.1f})",
        f"{statistics.median(finals):.1f}" if finals else "-",
        str(len(runs) - len(viable)),
        spread(first, digits=0),
        f"{viable_mean:.1f}" if viable_mean is not None else "-",
        f"{100 * statistics.median(rejected):.0f}%" if rejected else "-",
        f"{archive:.1f}" if archive is not None else "",
    ]
    return "| " + " | ".join(cells) + " |"


def grid_row(t):
    fitness = [cell.get("fitness", 0.0) for cell in t["search"].get("grid", [])]
    walkers = sum(f > 0 for f in fitness)
    still = sum(f == 0 for f in fitness)
    backwards = sum(f < 0 for f in fitness)
    return f"| {t['name']} | {len(fitness)} | {walkers} | {still} | {backwards} |"


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("dir", help="the sweep's output directory, with report/report.json")
    parser.add_argument("--runs", action="store_true", help="also list each run's final best")
    args = parser.parse_args()
    path = os.path.join(args.dir, "report", "report.json")
    try:
        with open(path) as file:
            report = json.load(file)
    except (OSError, ValueError) as error:
        sys.exit(f"{path}: {error} (run `ribo-master report {args.dir}` first)")
    treatments = report.get("treatments", [])
    if not treatments:
        sys.exit(f"{path}: no treatments")

    print("| treatment | final best | median | runs never viable | first viable generation | "
          "mean of the viable runs | rejected in the last generation | archive at the end |")
    print("| --- | --- | --- | --- | --- | --- | --- | --- |")
    for t in treatments:
        print(treatment_row(t))
    grids = [t for t in treatments if t.get("search", {}).get("mode") == "MAP-Elites"]
    if grids:
        print()
        print("| grid | cells filled | above 0 | 0 | below 0 |")
        print("| --- | --- | --- | --- | --- |")
        for t in grids:
            print(grid_row(t))
    if args.runs:
        print()
        for t in treatments:
            finals = sorted(r.get("final_best_fitness", 0.0) for r in t.get("runs", []))
            print(t["name"] + ": " + " ".join(f"{f:.2f}" for f in finals))


if __name__ == "__main__":
    main()
