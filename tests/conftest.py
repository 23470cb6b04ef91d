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


def pytest_configure(config):
    """Under pytest-xdist, in the controller before its workers start: Numba's compiled marches
    compiled once (or loaded from its cache), so that the workers and the Snakemake jobs the
    tests start load them from the cache.  In a fresh clone the cache is cold, and each of the
    first processes to march would compile its own at once (6.5 of 8.5 CPU-s for one tiny
    case, measured; 2 CPU-s in all once cached)."""
    if hasattr(config, "workerinput") or not config.getoption("numprocesses", default=None):
        return
    import dataclasses

    import numpy as np

    import longtrack as lt
    from longtrack.solvers.options import NonlinearOptions

    case = lt.Cases.from_model(lt.Track(2.1e11, 0.015374, 120.0, 1e7, 9033.0), lt.PAPER_TRAIN,
                               60 / 3.6, lt.Imperfection(0.5, 10e-6, 1.2e9, 0.2))
    case = dataclasses.replace(case, loaded_stiffness=np.full(1, 3e7))
    for options in (NonlinearOptions(), NonlinearOptions(nonlinear_method="time_domain",
                                                         travel=100.0, grid_spacing=1.0)):
        lt.summarise_cases(case, "nonlinear", options=options)  # the periodic state, a passage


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
