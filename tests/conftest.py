import os
import sys
from pathlib import Path

# One BLAS thread per process, as Snakemake gives each job of the pipeline (threads: 1): the
# two test workers share the two cores without OpenBLAS threads spinning against each other,
# and the tests compute as the jobs do.  Set before NumPy loads, and for the subprocesses.
for _variable in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ[_variable] = "1"

# tests/ holds helpers (the time-domain integrator) imported by the tests.
sys.path.insert(0, str(Path(__file__).parent))


import pytest  # noqa: E402
import yaml  # noqa: E402


def pytest_collection_modifyitems(items):
    """Under pytest-xdist (``make test``: two workers), every test of the small workflow run,
    and every test that runs Snakemake in the repository itself, goes to one worker: the
    session fixture is built once, and no two Snakemake processes share a working directory."""
    for item in items:
        if "small_run" in item.fixturenames or item.path.name == "test_workflow.py":
            item.add_marker(pytest.mark.xdist_group("workflow"))


@pytest.fixture(scope="session")
def small_run(tmp_path_factory):
    """The workflow with small versions of every default study, run once for all tests."""
    from test_workflow import ROOT, SMALL_IRREGULARITY, SMALL_STUDIES, copy_workflow, snakemake
    directory = tmp_path_factory.mktemp("workflow")
    copy_workflow(directory)
    config = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
    config["studies"] = SMALL_STUDIES
    config["irregularity"] = SMALL_IRREGULARITY
    config["fig2_bilinear"] = {"travel_m": [30.0], "dx_m": 1.0}
    config["chunk_size"] = 40  # few jobs: each job's start-up is most of a small study's time
    (directory / "config" / "config.yaml").write_text(yaml.safe_dump(config))
    snakemake(directory, "--profile", "profiles/default")
    snakemake(directory, "results/extra/summary.parquet")
    return directory
