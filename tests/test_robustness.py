"""Robustness: physics out of range as statuses, strict mode, guards, interrupted runs,
determinism, output hygiene."""

import copy
import dataclasses
import os
import signal
import subprocess
import sys
import time

import numpy as np
import pandas as pd
import pytest
import yaml
from test_workflow import ROOT, copy_workflow

import longtrack as lt
import longtrack.solvers.series as series
import longtrack.studies.grid as grid
from longtrack.core.cases import Cases
from longtrack.studies import kinds as configuration
from longtrack.studies.config import ConfigError
from longtrack.studies.settings import study_settings

UNDAMPED = dataclasses.replace(lt.PAPER_TRACK, foundation_damping=0.0)


def test_spectral_statuses_for_cases_it_cannot_solve(monkeypatch):
    cases = Cases.from_model(UNDAMPED, lt.PAPER_TRAIN, np.array([60 / 3.6, 60 / 3.6]),
                             omega=np.array([20.0, 140.0]), dtheta=4800.0)
    summary = lt.summarise_cases(cases, "spectral")
    assert list(summary["status"]) == ["ok", "no_decay"]  # 140 rad/s radiates undamped
    assert np.isfinite(summary["u_total_max"][0]) and np.isnan(summary["u_total_max"][1])
    short = lt.summarise_cases(cases.subset([0]), "spectral",
                               discretisation=lt.Discretisation(150.0, 100))
    assert list(short["status"]) == ["period_too_short"]
    monkeypatch.setattr(series, "MAX_MODES", 1024)
    # A load with a smooth part the series must carry (the uniform load is all jumps, taken
    # in closed form): 1024 modes cannot meet 1e-9.
    wavy = lt.SampledLoad.from_callable(lambda xi: 1 + 0.5 * np.cos(xi / 9), 92.5, 401)
    hard = lt.summarise_cases(Cases.from_model(lt.PAPER_TRACK, lt.PAPER_TRAIN, 60 / 3.6,
                                               lt.PAPER_IMPERFECTION), "spectral",
                              tolerance=1e-9, load=wavy)
    assert list(hard["status"]) == ["tolerance_not_met"] and np.isnan(hard["u_total_max"][0])


def _settings(**study_overrides):
    config = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
    config["studies"] = {"s": {"speed_kmh": [100, 20000], "k_kN_m2": [6000], "c_Ns_m2": [9033],
                               "Ls_m": [0.75], "mass": ["rails_only"], **study_overrides}}
    return configuration.prepare_config(config, ROOT / "config" / "schema.yaml")


def test_strict_turns_missing_steady_states_into_a_failure():
    lenient = grid.solve_chunk(study_settings(_settings(), "s"), 0, "s")
    assert lenient["status"].to_pylist() == ["ok", "supercritical"]
    config = _settings()
    config["strict"] = True
    with pytest.raises(ConfigError, match="strict: true.*supercritical.*20000"):
        grid.solve_chunk(study_settings(config, "s"), 0, "s")


def test_no_nan_in_an_ok_row(monkeypatch):
    real = grid.summarise_cases

    def corrupted(*args, **kwargs):
        out = real(*args, **kwargs)
        out["u_total_max"][0] = np.nan
        return out

    monkeypatch.setattr(grid, "summarise_cases", corrupted)
    with pytest.raises(FloatingPointError, match="non-finite"):
        grid.solve_chunk(study_settings(_settings(), "s"), 0, "s")


# 8 cases of the paper's own solver (about 0.4 CPU-s each): a job's solve lasts long enough
# for a kill to land inside one.
SLOW = {"speed_kmh": [60, 120], "k_kN_m2": [5000], "c_Ns_m2": [20000, 75000],
        "Ls_m": [0.5, 1.0], "mass": ["rails_only"], "solver": "paper", "chunk_size": 1}


def _workflow(directory, chunk_size):
    copy_workflow(directory)
    config = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
    config["studies"] = {"slow": {**SLOW, "chunk_size": chunk_size}}
    (directory / "config" / "config.yaml").write_text(yaml.safe_dump(config))


def _snakemake(directory, *args):
    return [sys.executable, "-m", "snakemake", *args, "results/slow/summary.parquet"]


def _numbers(directory):
    return pd.read_parquet(directory / "results" / "slow" / "summary.parquet")


@pytest.fixture(scope="module")
def baseline(tmp_path_factory):
    """An uninterrupted run with 2 cores and chunks of 3 cases (3 chunks)."""
    directory = tmp_path_factory.mktemp("baseline")
    _workflow(directory, chunk_size=3)
    subprocess.run(_snakemake(directory, "--cores", "2"), cwd=directory, check=True,
                   capture_output=True)
    return _numbers(directory)


def _chunks(directory):
    folder = directory / "results" / "slow" / "chunks"
    return {p.name: p.stat().st_mtime_ns for p in folder.glob("*.parquet")} if \
        folder.exists() else {}


@pytest.mark.parametrize("how", ["SIGINT", "SIGKILL of the process group"])
def test_interrupted_run_resumes_without_redoing_chunks(tmp_path, baseline, how):
    """Killed mid-run and run again, the study is the uninterrupted run's bit for bit: run a
    second time, on 1 core then 2, in chunks of 1 case where the baseline took 3 on 2 cores,
    with some chunks from before the kill: a second run of the study gives its numbers again,
    whatever its chunking and cores."""
    _workflow(tmp_path, chunk_size=1)  # 8 jobs: the kill lands mid-run however fast they are
    # A shell that runs the suite in the background ignores SIGINT, and its children inherit
    # that: give Snakemake the default disposition, as an interactive user's would be.
    process = subprocess.Popen(_snakemake(tmp_path, "--cores", "1"), cwd=tmp_path,
                               stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                               start_new_session=True,
                               preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    deadline = time.monotonic() + 120
    while len(_chunks(tmp_path)) < 2 and time.monotonic() < deadline:
        time.sleep(0.05)
    # Completed chunks: present for a while, so Snakemake has recorded them as done (a job
    # that ends at the very moment of the kill is rightly redone).
    done = _chunks(tmp_path)
    time.sleep(1.0)
    if how == "SIGINT":
        process.send_signal(signal.SIGINT)
    else:
        os.killpg(process.pid, signal.SIGKILL)
    process.wait(timeout=60)
    assert 2 <= len(_chunks(tmp_path)) < 8, "the kill must land mid-run"
    assert not (tmp_path / "results" / "slow" / "summary.parquet").exists()
    for path in (tmp_path / "results" / "slow" / "chunks").glob("*.parquet"):
        pd.read_parquet(path)  # every chunk file present is whole
    # their files as the killed run left them (Snakemake touches an output when it records
    # the job done): the run again must not write them
    kept = {name: _chunks(tmp_path)[name] for name in done}
    if how != "SIGINT":  # a killed Snakemake cannot release its lock itself
        subprocess.run(_snakemake(tmp_path, "--unlock"), cwd=tmp_path, check=True,
                       capture_output=True)
    rerun = subprocess.run(_snakemake(tmp_path, "--cores", "2"), cwd=tmp_path,
                           capture_output=True, text=True)
    assert rerun.returncode == 0, rerun.stderr[-2000:]
    after = _chunks(tmp_path)
    assert len(after) == 8
    assert {name: after[name] for name in kept} == kept, "completed chunks must not be redone"
    pd.testing.assert_frame_equal(_numbers(tmp_path), baseline, check_exact=True)


def test_outputs_stay_in_their_study_and_make_clean_removes_only_them(tmp_path, baseline):
    _workflow(tmp_path, chunk_size=4)
    before = {p for p in tmp_path.rglob("*") if p.is_file()}
    subprocess.run(_snakemake(tmp_path, "--cores", "2"), cwd=tmp_path, check=True,
                   capture_output=True)
    created = {p for p in tmp_path.rglob("*") if p.is_file()} - before
    outside = [p for p in created
               if not p.is_relative_to(tmp_path / "results" / "slow")
               and not p.is_relative_to(tmp_path / ".snakemake")]
    assert outside == []
    (tmp_path / "Makefile").write_text((ROOT / "Makefile").read_text())
    subprocess.run(["make", "clean"], cwd=tmp_path, check=True, capture_output=True)
    assert not (tmp_path / "results").exists()
    assert before | {tmp_path / "Makefile"} == {p for p in tmp_path.rglob("*") if p.is_file()}


def test_changed_study_touches_nothing_else(tmp_path):
    copy_workflow(tmp_path)
    config = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
    one = {"speed_kmh": [60], "k_kN_m2": [6000], "c_Ns_m2": [9033], "Ls_m": [0.5, 1.0],
           "mass": ["rails_only"]}
    config["studies"] = {"a": copy.deepcopy(one), "b": copy.deepcopy(one)}
    path = tmp_path / "config" / "config.yaml"
    path.write_text(yaml.safe_dump(config))
    targets = ["results/a/summary.parquet", "results/b/summary.parquet"]
    run = [sys.executable, "-m", "snakemake", "--cores", "2", *targets]
    subprocess.run(run, cwd=tmp_path, check=True, capture_output=True)
    b_files = {p: p.stat().st_mtime_ns for p in (tmp_path / "results" / "b").rglob("*")}
    config["studies"]["a"]["c_Ns_m2"] = [20000]
    path.write_text(yaml.safe_dump(config))
    subprocess.run(run, cwd=tmp_path, check=True, capture_output=True)
    assert {p: p.stat().st_mtime_ns for p in (tmp_path / "results" / "b").rglob("*")} == b_files
    assert set(pd.read_parquet(tmp_path / "results" / "a" / "summary.parquet")["c"]) == {20000}
