"""ribo's results in Python: a sweep's database as pandas DataFrames, and its genomes and
checkpoints as protobuf messages.

    import ribo
    sweep = ribo.load_sweep("out/quick")
    sweep.generation.groupby(["treatment", "generation"]).best_fitness.mean()
    genome = ribo.read_genome("out/quick/runs/60x30/run-00.best.txtpb")

The messages' modules are generated from proto/ by the build (build/python/ribo/v1/*_pb2.py);
RIBO_PYTHON_PROTO names another directory that holds ribo/v1/. Needs Debian's python3-pandas
and python3-protobuf; nothing else.
"""
import os as _os

_here = _os.path.dirname(_os.path.abspath(__file__))
_generated = _os.environ.get("RIBO_PYTHON_PROTO") or _os.path.join(
    _here, _os.pardir, _os.pardir, "build", "python")
# The generated modules import each other as ribo.v1.*: this package holds them too.
__path__.append(_os.path.join(_generated, "ribo"))

from ribo.messages import read_checkpoint, read_genome  # noqa: E402
from ribo.sweep import Sweep, load_sweep  # noqa: E402

__all__ = ["Sweep", "load_sweep", "read_checkpoint", "read_genome"]
