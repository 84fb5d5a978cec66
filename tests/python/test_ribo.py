"""python/ribo on a real sweep: the database's DataFrames against the run CSVs and summary.csv,
a best genome and a checkpoint read into their messages, and a clear error for a sweep without
a database. RIBO_MASTER names the ribo-master to run (ctest sets it).
"""
import csv
import glob
import os
import subprocess

import pandas as pd
import pytest

import ribo

SWEEP = """name: "python-test"
base_seed: 21
generations: 5
runs_per_treatment: 2
defaults { neat { population_size: 10 } }
treatment { name: "60x30" ribbon { segments: 60 motor_spacing: 30 } }
treatment { name: "60x10" ribbon { segments: 60 motor_spacing: 10 } }
"""


@pytest.fixture(scope="module")
def out(tmp_path_factory):
    work = tmp_path_factory.mktemp("sweep")
    (work / "sweep.txtpb").write_text(SWEEP)
    subprocess.run([os.environ["RIBO_MASTER"], "run", str(work / "sweep.txtpb"), "--out",
                    str(work / "out"), "--quiet", "--local-workers", "2"], check=True,
                   stderr=subprocess.DEVNULL)
    return work / "out"


def test_the_generations_are_the_run_csvs(out):
    sweep = ribo.load_sweep(str(out))
    # round_trip: pandas' default parser may miss a double's last bit; the CSVs print every one.
    csvs = pd.concat(pd.read_csv(p, float_precision="round_trip", dtype={"seed": str})
                     for p in sorted(glob.glob(str(out / "runs/*/run-*.csv"))))
    key = ["treatment", "run", "generation"]
    mine = sweep.generation[csvs.columns.drop("seed")].sort_values(key).reset_index(drop=True)
    theirs = csvs.drop(columns="seed").sort_values(key).reset_index(drop=True)
    pd.testing.assert_frame_equal(mine, theirs, check_exact=True, check_dtype=False)
    assert len(sweep.generation) == 2 * 2 * 5
    seeds = sweep.run.set_index(["treatment", "run"]).seed
    for _, row in csvs.drop_duplicates(["treatment", "run"]).iterrows():
        assert seeds[(row.treatment, row.run)] == row.seed  # Text: a seed may not fit int64.


def test_the_summary_and_the_final_best_are_summary_csvs(out):
    sweep = ribo.load_sweep(str(out))
    for row in csv.DictReader(open(out / "summary.csv")):
        mine = sweep.summary.set_index("treatment").loc[row["treatment"]]
        assert mine.mean_best_fitness == float(row["mean_best_fitness"])
        assert mine.sd_best_fitness == float(row["sd_best_fitness"])
        finals = sweep.final_best()
        assert finals[finals.treatment == row["treatment"]].best_so_far.mean() == \
            pytest.approx(float(row["mean_best_fitness"]), rel=1e-12)
    assert sweep.sweep.base_seed.item() == "21"
    assert list(sweep.treatment.name) == ["60x30", "60x10"]
    assert list(sweep.treatment["ribbon.motor_spacing"]) == [30, 10]


def test_a_best_genome_and_a_checkpoint_read_into_their_messages(out):
    sweep = ribo.load_sweep(str(out))
    genome = ribo.read_genome(str(out / "runs/60x30/run-00.best.txtpb"))
    assert len(genome.nodes) > 0 and len(genome.connections) > 0
    champion = sweep.champion.set_index(["treatment", "run"]).loc[("60x30", 0)]
    from google.protobuf import text_format
    assert text_format.Parse(champion.genome, type(genome)()) == genome
    checkpoint = ribo.read_checkpoint(str(out / "state/run-0000.pb"))
    assert (checkpoint.treatment, checkpoint.run) == ("60x30", 0)
    assert len(checkpoint.generations) == 5
    assert checkpoint.best_fitness == champion.fitness


def test_a_sweep_without_a_database_says_how_to_make_one(tmp_path):
    with pytest.raises(FileNotFoundError, match="ribo-master export"):
        ribo.load_sweep(str(tmp_path))


def test_the_analysis_notebook_runs(out, tmp_path):
    """docs/guide/analysis.ipynb, executed as CI and a reader run it, on this sweep."""
    notebook = os.path.join(os.path.dirname(__file__), "..", "..", "docs", "guide",
                            "analysis.ipynb")
    env = dict(os.environ, RIBO_SWEEP=str(out), MPLBACKEND="Agg")
    done = subprocess.run(["jupyter", "nbconvert", "--to", "notebook", "--execute",
                           "--output-dir", str(tmp_path), "--output", "executed", notebook],
                          env=env, capture_output=True, text=True)
    assert done.returncode == 0, done.stderr[-3000:]
    executed = (tmp_path / "executed.ipynb").read_text()
    assert "Welch t" in executed or "not meaningful" in executed
    assert "CPPN:" in executed
