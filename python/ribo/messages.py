"""Genomes and checkpoints read into the schema's messages (proto/ribo/v1/)."""
from google.protobuf import text_format


def _modules():
    try:
        from ribo.v1 import ribo_pb2, sweep_pb2
    except ImportError as e:
        raise ImportError(
            "ribo's protobuf modules are missing: build the project (deploy/local/setup.sh), "
            "which writes build/python/ribo/v1/, or set RIBO_PYTHON_PROTO to a directory that "
            f"holds ribo/v1/ ({e})") from e
    return ribo_pb2, sweep_pb2


def read_genome(path):
    """A genome in text format, as DIR/runs/TREATMENT/run-NN.best.txtpb holds it (its comment
    lines, which give the fitness and fold pattern, are skipped as text format allows)."""
    ribo_pb2, _ = _modules()
    with open(path) as f:
        return text_format.Parse(f.read(), ribo_pb2.Genome())


def read_checkpoint(path):
    """A run's checkpoint, DIR/state/run-NNNN.pb: everything needed to continue the run."""
    _, sweep_pb2 = _modules()
    with open(path, "rb") as f:
        checkpoint = sweep_pb2.RunCheckpoint()
        checkpoint.ParseFromString(f.read())
    return checkpoint
