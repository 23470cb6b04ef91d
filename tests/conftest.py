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

#: Fixtures that run a workflow once for the tests that read it → the worker group of those
#: tests (a fixture is built once per worker that runs a test needing it).
SHARED_RUNS = {"small_run": "workflow", "baseline": "robustness_baseline"}
#: Tests that mostly wait (for a scheduler's status checks) → the group they join, at its
#: head.  pytest-xdist hands out the largest groups first: the small run's to one worker, the
#: robustness baseline's to the other, so the real SLURM's waits (some 20 s of its 28) fall
#: while the small run's Snakemake keeps both cores busy, not beside a one-core test.
WAITING = {"tests/test_slurm.py::": "robustness_baseline"}


def pytest_collection_modifyitems(items):
    """Under pytest-xdist (``make test``: two workers), the tests of each shared workflow run
    (:data:`SHARED_RUNS`) go to one worker, so that the run is made once, and the waiting tests
    (:data:`WAITING`) first of theirs; the other tests spread over both (each Snakemake run
    that writes does so in a copy of the workflow of its own; in the repository itself the
    tests only dry-run and lint, which take no lock and write no results)."""
    for item in items:
        for fixture, group in SHARED_RUNS.items():
            if fixture in item.fixturenames:
                item.add_marker(pytest.mark.xdist_group(group))
        for prefix, group in WAITING.items():
            if item.nodeid.startswith(prefix):
                item.add_marker(pytest.mark.xdist_group(group))
    items.sort(key=lambda item: not any(item.nodeid.startswith(prefix) for prefix in WAITING))


@pytest.fixture(scope="session")
def small_run(tmp_path_factory):
    """The workflow with small versions of every default study, run once for all tests."""
    from test_workflow import (
        ROOT,
        SMALL_BRIDGES,
        SMALL_EXPERIMENTS,
        SMALL_FIG2_BILINEAR,
        SMALL_IRREGULARITY,
        SMALL_STUDIES,
        copy_workflow,
        snakemake,
    )
    directory = tmp_path_factory.mktemp("workflow")
    copy_workflow(directory)
    config = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
    config["studies"] = SMALL_STUDIES
    config["irregularity"] = SMALL_IRREGULARITY
    config["bridges"] = SMALL_BRIDGES
    config["fig2_bilinear"] = SMALL_FIG2_BILINEAR
    config |= SMALL_EXPERIMENTS
    config["chunk_size"] = 40  # few jobs: each job's start-up is most of a small study's time
    (directory / "config" / "config.yaml").write_text(yaml.safe_dump(config))
    # rule all and, on request, the study that is not a default one: one Snakemake start
    snakemake(directory, "--profile", "profiles/default", "all", "results/extra/summary.parquet")
    return directory
