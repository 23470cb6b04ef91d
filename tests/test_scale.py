"""Large grids: batch equals single-case, chunking never changes a number, Parquet readable as
one dataset with statistics, the same workflow through cluster executors."""

import copy
import os
import shutil
import stat
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pyarrow as pa
import pyarrow.dataset as ds
import pyarrow.parquet as pq
import pytest
import yaml
from test_workflow import ROOT, copy_workflow

import longtrack as lt
from longtrack.studies.grid import solve_chunk, solve_row
from longtrack.studies.kinds import prepare_config
from longtrack.studies.settings import study_settings

CONFIG = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
SPREAD = {"speed_kmh": {"start": 0, "stop": 300, "num": 7}, "k_kN_m2": [4000, 6000],
          "c_Ns_m2": [0, 9033, 75000], "Ls_m": {"start": 0.3, "stop": 1.2, "num": 4},
          "mass": ["rails_and_sleepers", "rails_only"]}


def _config(chunk_size, solver="closed", **extra):
    """The config of the study 'spread', checked and completed."""
    config = copy.deepcopy(CONFIG)
    config["studies"] = {"spread": {**SPREAD, "solver": solver, **extra}}
    config["chunk_size"] = chunk_size
    prepare_config(config, ROOT / "config" / "schema.yaml")
    return config


def _settings(chunk_size, solver="closed", **extra):
    return study_settings(_config(chunk_size, solver, **extra), "spread")


def _solve_all(settings):
    size = settings["chunk_size"]
    total = int(np.prod([len(v) for v in settings["axes"].values()]))
    return pd.concat([solve_chunk(settings, i).to_pandas() for i in range(-(-total // size))],
                     ignore_index=True)


def test_batch_equals_single_case_path():
    rows = _solve_all(_settings(10_000))
    assert len(rows) == 336
    sample = rows.sample(25, random_state=1)
    for row in sample.itertuples():
        solution = solve_row(row)
        for name in ("u_static_max", "u_dyn_amp_max", "u_total_max", "N_static_max",
                     "N_total_max"):
            assert getattr(row, name) == pytest.approx(getattr(solution, name), rel=1e-12)


@pytest.mark.parametrize("solver", ["closed", "spectral"])
def test_results_do_not_depend_on_chunk_size_bit_for_bit(solver):
    extra = {} if solver == "closed" else {"c_Ns_m2": [20000, 75000],
                                           "speed_kmh": [50, 250], "Ls_m": [0.5, 1.1]}
    whole = _solve_all(_settings(100_000, solver, **extra))
    for size in (1, 7, 64):
        chunked = _solve_all(_settings(size, solver, **extra))
        pd.testing.assert_frame_equal(whole, chunked, check_exact=True)


def test_summary_reads_as_one_dataset_with_statistics(tmp_path):
    from longtrack.studies.tables import ROW_GROUP_ROWS, merge_study, write_chunk
    settings = _settings(100)
    paths = []
    for index in range(4):
        path = tmp_path / f"{index}.parquet"
        write_chunk(settings, index, "spread", "f", path)
        paths.append(path)
    target = tmp_path / "summary.parquet"
    metadata = merge_study(settings, "spread", "f", paths, target)
    table = pq.read_table(target)
    assert metadata["chunks"] == 4 and table.num_rows == 336
    assert ROW_GROUP_ROWS >= 100_000
    meta = pq.ParquetFile(target).metadata
    statistics = meta.row_group(0).column(table.schema.get_field_index("u_total_max")).statistics
    assert statistics.has_min_max
    fast = ds.dataset(target).to_table(filter=ds.field("speed_kmh") > 250).to_pandas()
    everything = pd.read_parquet(target)
    assert len(fast) == (everything["speed_kmh"] > 250).sum() > 0


def test_slurm_profile_dry_run():
    process = subprocess.run([sys.executable, "-m", "snakemake", "--profile", "profiles/slurm",
                              "-n", "--forceall"], cwd=ROOT, capture_output=True, text=True)
    assert process.returncode == 0, process.stdout + process.stderr
    assert "solve_chunk" in process.stdout


def test_every_rule_a_profile_gives_resources_to_is_a_rule_of_the_workflow():
    """A profile's set-resources for a rule the workflow does not have is silently ignored by
    Snakemake (the SLURM profile's 'figure' after the rule became 'figures': its jobs ran on
    the default memory): each name must be a rule of the Snakefile or workflow/rules."""
    import re

    import yaml

    sources = [ROOT / "Snakefile", *sorted((ROOT / "workflow" / "rules").glob("*.smk"))]
    rules = {name for path in sources
             for name in re.findall(r"^rule (\w+):", path.read_text(), re.M)}
    assert {"solve_chunk", "figures", "report"} <= rules
    for profile in sorted((ROOT / "profiles").glob("*/config.yaml")):
        named = set((yaml.safe_load(profile.read_text()) or {}).get("set-resources") or {})
        assert named <= rules, (profile, named - rules)


FAKE_SUBMIT = """#!/bin/bash
# A stand-in for sbatch: run the job script in the background with an empty environment, so a
# job that needed anything but its declared inputs and its own script would fail.
jobscript="${@: -1}"
env -i HOME="$HOME" PATH=/usr/bin:/bin bash "$jobscript" > "$jobscript.log" 2>&1 &
echo "fake-$$-$RANDOM"
"""


def test_cluster_generic_executor_with_fake_submit(tmp_path):
    """A study of one job through the generic cluster executor (a fake submit command): its
    table is the library's.  Chunks and their merge on a cluster: tests/test_slurm.py."""
    copy_workflow(tmp_path)
    config = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
    config["studies"] = {"tiny": {"speed_kmh": [60, 120], "k_kN_m2": [6000],
                                  "c_Ns_m2": [9033, 75000], "Ls_m": [0.5, 0.9],
                                  "mass": ["rails_only"]}}
    (tmp_path / "config" / "config.yaml").write_text(yaml.safe_dump(config))
    submit = tmp_path / "fake_submit.sh"
    submit.write_text(FAKE_SUBMIT)
    submit.chmod(submit.stat().st_mode | stat.S_IEXEC)
    process = subprocess.run(
        [sys.executable, "-m", "snakemake", "--executor", "cluster-generic",
         "--cluster-generic-submit-cmd", str(submit), "--jobs", "2", "--latency-wait", "5",
         "--seconds-between-status-checks", "1",
         "results/tiny/summary.parquet"],
        cwd=tmp_path, capture_output=True, text=True, timeout=300,
        env={**os.environ, "PATH": f"{Path(sys.executable).parent}:{os.environ['PATH']}"})
    assert process.returncode == 0, process.stdout[-3000:] + process.stderr[-3000:]
    summary = pd.read_parquet(tmp_path / "results" / "tiny" / "summary.parquet")
    assert len(summary) == 8 and (summary["status"] == "ok").all()
    assert "with external jobid 'fake-" in process.stderr
    local = lt.summarise_cases(lt.Cases.from_model(
        lt.Track(2.1e11, 0.015374, 120.0, 6e6, 9033.0), lt.PAPER_TRAIN, 60 / 3.6,
        lt.Imperfection(0.5, 10e-6, 1.2e9, 0.2)))
    assert summary["u_total_max"].iloc[0] == local["u_total_max"][0]
    shutil.rmtree(tmp_path / ".snakemake", ignore_errors=True)


def test_a_chunk_job_solves_and_writes_without_pandas(tmp_path):
    """A study's chunk is solved and written as its job does it (the prepared config as JSON,
    :func:`write_chunk`), and checked as the merge does, without importing pandas (half a second
    of each job's start-up); the file is the one the frame path gives: same schema, same rows."""
    import json

    from longtrack.studies.grid import solve_range

    settings_json = json.dumps(_config(10))
    path = tmp_path / "chunk.parquet"
    script = ("import json, sys\n"
              "from longtrack.studies.settings import study_settings\n"
              "from longtrack.studies.tables import chunk_problem, write_chunk\n"
              f"config = json.loads({settings_json!r})\n"
              f"settings = study_settings(config, 'spread')\n"
              f"write_chunk(settings, 1, 'spread', 'f', {str(path)!r})\n"
              f"assert chunk_problem(settings, 1, 'spread', 'f', {str(path)!r}) is None\n"
              "print(*sorted({name.split('.')[0] for name in sys.modules} & {'pandas'}))")
    done = subprocess.run([sys.executable, "-c", script], check=True, capture_output=True,
                          text=True)
    assert done.stdout.split() == []
    table = pq.read_table(path)
    assert {table.schema.field(name).type for name in ("status", "solver", "mass_variant")} == {
        pa.large_string()}
    frame = solve_range(study_settings(json.loads(settings_json), "spread"), 10, 20, "spread")
    assert len(table) == 10
    pd.testing.assert_frame_equal(table.to_pandas().astype({"beyond_elastic_limit": "boolean"}),
                                  frame, check_exact=True)
