"""A sweep's database (DIR/results.sqlite, docs/reference/database.md) as pandas DataFrames."""
import os
import sqlite3
from dataclasses import dataclass

import pandas as pd

TABLES = ("sweep", "master", "treatment", "run", "generation", "champion", "summary")
SCHEMA_VERSION = 1


@dataclass
class Sweep:
    """One DataFrame a table of the database; `path` is the file read."""

    path: str
    sweep: pd.DataFrame
    master: pd.DataFrame
    treatment: pd.DataFrame
    run: pd.DataFrame
    generation: pd.DataFrame
    champion: pd.DataFrame
    summary: pd.DataFrame

    def best_so_far(self):
        """Each run's best fitness so far, generation by generation (Fig. 6's curves)."""
        g = self.generation.sort_values(["treatment", "run", "generation"])
        return g.assign(best_so_far=g.groupby(["treatment", "run"]).best_fitness.cummax())

    def final_best(self):
        """Each finished run's best fitness at its last generation (Fig. 5's samples)."""
        done = self.run[self.run.state == "finished"][["treatment", "run"]]
        last = self.best_so_far().groupby(["treatment", "run"]).tail(1)
        return last.merge(done, on=["treatment", "run"])[["treatment", "run", "best_so_far"]]


def load_sweep(path):
    """The sweep in directory `path` (its results.sqlite), or a database file itself. It may be
    read while the sweep runs: the tables are read in one transaction, so generations are whole.
    """
    file = os.path.join(path, "results.sqlite") if os.path.isdir(path) else path
    if not os.path.exists(file):
        raise FileNotFoundError(
            f"{file} is missing: the sweep ran with --no-database or before the database "
            f"existed; `ribo-master export {path} --sqlite {file}` makes it")
    db = sqlite3.connect(f"file:{file}?mode=ro", uri=True, timeout=10)
    try:
        (version,) = db.execute("SELECT version FROM schema_version").fetchone()
        if version != SCHEMA_VERSION:
            raise ValueError(f"{file}: schema version {version}; this package reads "
                             f"{SCHEMA_VERSION}")
        db.execute("BEGIN")
        frames = {t: pd.read_sql_query(f"SELECT * FROM {t}", db) for t in TABLES}
        db.execute("COMMIT")
    finally:
        db.close()
    return Sweep(path=file, **frames)
