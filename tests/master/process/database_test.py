#!/usr/bin/python3
"""The sweep database for real: a sweep served by two workers started apart, one of them killed
(SIGKILL), then the master killed and the sweep resumed with local workers. Meanwhile a reader
polls DIR/results.sqlite and must always see whole generations: each run's rows are generations
0..n-1 with n its `generations_done`. At the end: PRAGMA integrity_check is ok; the generation
rows equal the run CSVs' rows to the last digit, with none twice; the summary equals summary.csv;
and `ribo-master export` rebuilds from the checkpoints a database equal to the live one (but the
columns only the master's loop knew: cache lookups and hits, worker seconds).
    database_test.py RIBO_MASTER RIBO_WORKER
"""
import csv
import glob
import os
import signal
import sqlite3
import subprocess
import sys
import tempfile
import threading
import time

SWEEP = """name: "database-test"
base_seed: 13
generations: 12
runs_per_treatment: 3
defaults { neat { population_size: 10 } }
treatment { name: "60x30" ribbon { segments: 60 motor_spacing: 30 } }
treatment { name: "60x10" ribbon { segments: 60 motor_spacing: 10 } }
"""
COST = {"cache_lookups", "cache_hits", "worker_seconds"}


def fail(message):
    sys.exit(f"database_test: FAILED: {message}")


def wait_for(what, seconds, test):
    end = time.time() + seconds
    while time.time() < end:
        if test():
            return
        time.sleep(0.1)
    fail(f"waited {seconds} s for {what}")


def generations_written(out):
    rows = 0
    for path in glob.glob(os.path.join(out, "runs", "*", "run-*.csv")):
        with open(path) as f:
            rows += max(0, sum(1 for _ in f) - 1)
    return rows


class Poller(threading.Thread):
    """Reads the database in one transaction at a time until told to stop."""

    def __init__(self, path):
        super().__init__(daemon=True)
        self.path, self.stop, self.reads, self.problems = path, False, 0, []

    def run(self):
        while not self.stop:
            if os.path.exists(self.path):
                try:
                    self.read()
                except sqlite3.OperationalError as e:  # Locked or not yet made: read again.
                    if "no such table" not in str(e) and "locked" not in str(e):
                        self.problems.append(str(e))
            time.sleep(0.05)

    def read(self):
        db = sqlite3.connect(self.path, timeout=10, isolation_level=None)
        try:
            db.execute("BEGIN")
            runs = db.execute("SELECT treatment, run, generations_done FROM run").fetchall()
            for treatment, run, done in runs:
                got = [g for (g,) in db.execute(
                    "SELECT generation FROM generation WHERE treatment = ? AND run = ? "
                    "ORDER BY generation", (treatment, run))]
                if got != list(range(done)):
                    self.problems.append(f"{treatment} run {run}: generations_done {done}, "
                                         f"rows {got}")
            db.execute("COMMIT")
            self.reads += 1
        finally:
            db.close()


def table(db, name, leave_out=()):
    columns = [r[1] for r in db.execute(f"PRAGMA table_info({name})") if r[1] not in leave_out]
    return columns, sorted(db.execute(f"SELECT {', '.join(map(repr, columns))} FROM {name}"))


def main():
    master, worker = (os.path.abspath(p) for p in sys.argv[1:3])
    with tempfile.TemporaryDirectory(prefix="ribo-database-") as work:
        os.chdir(work)
        with open("sweep.txtpb", "w") as f:
            f.write(SWEEP)
        out = os.path.join(work, "out")
        path = os.path.join(out, "results.sqlite")
        poller = Poller(path)
        poller.start()
        log = open("master.log", "w")
        first = subprocess.Popen([master, "run", "sweep.txtpb", "--out", out, "--quiet",
                                  "--bind", "tcp://127.0.0.1:*", "--local-workers", "0"],
                                 stderr=log)
        wait_for("the endpoint", 30, lambda: os.path.exists(os.path.join(out, "endpoint")))
        endpoint = open(os.path.join(out, "endpoint")).read().strip()
        workers = [subprocess.Popen([worker, "--connect", endpoint, "--exit-with-master"],
                                    stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
                   for _ in range(2)]
        wait_for("a few generations", 120, lambda: generations_written(out) >= 6)
        workers[0].send_signal(signal.SIGKILL)
        before = generations_written(out)
        wait_for("more generations", 120, lambda: generations_written(out) >= before + 6)
        first.send_signal(signal.SIGKILL)
        first.wait()
        # The other worker goes on knocking at the endpoint, which the resumed master takes
        # again: it may serve it beside the local ones.
        if os.path.exists(os.path.join(out, "summary.csv")):
            fail("the sweep ended before the master was killed")
        resumed = subprocess.run([master, "resume", out, "--quiet", "--local-workers", "2"],
                                 stderr=log)
        workers[1].kill()
        workers[1].wait()
        if resumed.returncode != 0:
            fail(f"resume exited {resumed.returncode}: {open('master.log').read()[-2000:]}")
        poller.stop = True
        poller.join()
        if poller.problems:
            fail(f"a reader saw part of a generation: {poller.problems[:3]}")
        if poller.reads < 10:
            fail(f"the reader read only {poller.reads} times")

        db = sqlite3.connect(path)
        if db.execute("PRAGMA integrity_check").fetchone()[0] != "ok":
            fail("integrity_check")
        # Every run CSV row, column by column, to the last digit; no row twice, none missing.
        rows = 0
        for csv_path in sorted(glob.glob(os.path.join(out, "runs", "*", "run-*.csv"))):
            for r in csv.DictReader(open(csv_path)):
                got = db.execute(
                    "SELECT g.*, run.seed FROM generation g JOIN run USING (treatment, run) "
                    "WHERE treatment = ? AND run = ? AND generation = ?",
                    (r["treatment"], int(r["run"]), int(r["generation"]))).fetchall()
                if len(got) != 1:
                    fail(f"{csv_path} generation {r['generation']}: {len(got)} rows")
                names = [d[0] for d in db.execute(
                    "SELECT g.*, run.seed FROM generation g JOIN run USING (treatment, run) "
                    "LIMIT 0").description]
                row = dict(zip(names, got[0]))
                for column, text in r.items():
                    value = row[column]
                    expected = text if isinstance(value, str) else type(value)(text)
                    if value != expected:
                        fail(f"{csv_path} generation {r['generation']} {column}: database "
                             f"{value!r}, CSV {text}")
                rows += 1
        total = db.execute("SELECT count(*) FROM generation").fetchone()[0]
        if total != rows or rows != 2 * 3 * 12:
            fail(f"{total} generation rows, {rows} CSV rows, 72 planned")
        if db.execute("SELECT count(*) FROM generation WHERE cache_hits IS NOT NULL"
                      ).fetchone()[0] < rows // 2:
            fail("the master wrote no cost for most generations")
        for r in csv.DictReader(open(os.path.join(out, "summary.csv"))):
            got = db.execute("SELECT runs, runs_finished, mean_best_fitness, sd_best_fitness "
                             "FROM summary WHERE treatment = ?", (r["treatment"],)).fetchone()
            want = (int(r["runs"]), int(r["runs_finished"]), float(r["mean_best_fitness"]),
                    float(r["sd_best_fitness"]))
            if got != want:
                fail(f"summary of {r['treatment']}: database {got}, summary.csv {want}")
        masters = db.execute("SELECT epoch FROM master ORDER BY epoch").fetchall()
        if masters != [(1,), (2,)]:
            fail(f"masters {masters}")

        subprocess.run([master, "export", out, "--sqlite", "exported.sqlite"], check=True,
                       stdout=subprocess.DEVNULL)
        exported = sqlite3.connect("exported.sqlite")
        for name in ["sweep", "master", "treatment", "run", "generation", "champion", "summary",
                     "schema_version"]:
            live = table(db, name, COST)
            rebuilt = table(exported, name, COST)
            if live != rebuilt:
                fail(f"table {name}: the exported database differs from the live one")
        if exported.execute("SELECT count(*) FROM generation WHERE cache_hits IS NOT NULL"
                            ).fetchone()[0]:
            fail("export invented costs")
        print(f"database: {rows} generation rows equal to the run CSVs, {poller.reads} reads "
              "of whole generations, export equal to the live database")


if __name__ == "__main__":
    main()
