#!/usr/bin/python3
"""A sweep split across two masters by treatments, reported together, gives the statistics of
the unsplit sweep's report: `ribo-master report PART-A PART-B --out DIR` against `ribo-master
report WHOLE`, with the same claims file. Every table of numbers must be the unsplit one's, line
for line, once the joined report's SWEEP/ prefixes are taken off the treatment names.
    split_sweep_test.py RIBO_MASTER
"""
import os
import subprocess
import sys
import tempfile

TREATMENTS = {
    "60x30": 'ribbon { segments: 60 motor_spacing: 30 }',
    "60x10": 'ribbon { segments: 60 motor_spacing: 10 }',
    "60x30-off": 'ribbon { segments: 60 motor_spacing: 30 collision_mode: COLLISIONS_OFF }',
}
CLAIMS = """name: "split-test"
treatment { id: "60x30" ribbon { segments: 60 motor_spacing: 30 } }
treatment { id: "60x10" ribbon { segments: 60 motor_spacing: 10 } }
treatment { id: "60x30-off" ribbon { segments: 60 motor_spacing: 30 collision_mode: COLLISIONS_OFF } }
claim { id: "thirty-above-ten" statement: "60 x30 beats 60 x10"
        comparisons { comparison { first: "60x30" second: "60x10" expect: GREATER } } }
claim { id: "off-same" statement: "the collision rule changes nothing"
        margin { absolute: 3 }
        comparisons { comparison { first: "60x30" second: "60x30-off" expect: NO_DIFFERENCE } } }
"""
TABLES = ["final-best.csv", "curves.csv", "comparisons.csv", "lengths.csv", "claims.csv",
          "claims-budget.csv"]


def sweep_file(name, treatments):
    lines = [f'name: "{name}"', "base_seed: 7", "generations: 4", "runs_per_treatment: 3",
             "defaults { neat { population_size: 10 } }"]
    lines += [f'treatment {{ name: "{t}" {TREATMENTS[t]} }}' for t in treatments]
    return "\n".join(lines) + "\n"


def run(*argv):
    done = subprocess.run(argv, capture_output=True, text=True)
    if done.returncode != 0:
        sys.exit(f"{' '.join(argv)} exited {done.returncode}:\n{done.stderr[-3000:]}")
    return done.stdout


def main():
    master = os.path.abspath(sys.argv[1])
    with tempfile.TemporaryDirectory(prefix="ribo-split-") as work:
        os.chdir(work)
        with open("claims.txtpb", "w") as f:
            f.write(CLAIMS)
        parts = {"whole": ["60x30", "60x10", "60x30-off"], "part-a": ["60x30", "60x10"],
                 "part-b": ["60x30-off"]}
        for name, treatments in parts.items():
            with open(f"{name}.txtpb", "w") as f:
                f.write(sweep_file(name, treatments))
            run(master, "run", f"{name}.txtpb", "--out", name, "--quiet", "--local-workers", "2")
        common = ["--claims", "claims.txtpb", "--no-replay"]
        run(master, "report", "whole", *common)
        run(master, "report", "part-a", "part-b", "--out", "joined", *common)
        compared = 0
        for table in TABLES:
            with open(os.path.join("whole", "report", table)) as f:
                whole = f.read()
            with open(os.path.join("joined", table)) as f:
                joined = f.read()
            if table in ("final-best.csv", "curves.csv", "comparisons.csv"):
                assert "part-a/60x30," in joined and "part-b/60x30-off," in joined, table
            unprefixed = joined.replace("part-a/", "").replace("part-b/", "")
            if unprefixed != whole:
                for a, b in zip(whole.splitlines(), unprefixed.splitlines()):
                    if a != b:
                        sys.exit(f"{table} differs:\n  unsplit: {a}\n  joined:  {b}")
                sys.exit(f"{table}: {len(whole.splitlines())} lines unsplit, "
                         f"{len(unprefixed.splitlines())} joined")
            compared += len(whole.splitlines())
        claims = open(os.path.join("joined", "claims.csv")).read()
        assert "not in this sweep" not in claims, claims
        # Several sweeps need --out; the error says so and writes nothing.
        refused = subprocess.run([master, "report", "part-a", "part-b"], capture_output=True,
                                 text=True)
        assert refused.returncode == 2, refused.returncode
        assert "needs --out" in refused.stderr, refused.stderr
        print(f"split sweep: {len(TABLES)} tables, {compared} lines, equal to the unsplit report")


if __name__ == "__main__":
    main()
