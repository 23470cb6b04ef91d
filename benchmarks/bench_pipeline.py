"""The `bigrid` study (10⁶ cases) end to end through Snakemake on 2 cores, against the floor;
the same grid at 10⁷ cases; a 10⁸-case study planned through the SLURM profile.

    python benchmarks/bench_pipeline.py          (about 6 minutes)

In one run: (1) Snakemake builds results/bigrid/summary.parquet from an empty results/bigrid/
with 2 cores, while a progress line counts finished chunks and the resident memory of the whole
process tree and of its largest process is sampled; (2) the same cases through the batch solver
in this process, one core (the floor); (3) a few cases through the paper's 4×4 method,
extrapolated; (4) `bigrid_1e7` (benchmarks/large_studies.yaml, 10⁷ cases) end to end, whose
time must stay ≤ 11× the 10⁶ time and whose largest process ≤ 1 GiB (the merge streams);
(5) `snakemake -n --profile profiles/slurm` for `bigrid_1e8` (10⁸ cases), goal ≤ 60 s.
Prints the figures and writes benchmarks/results/pipeline.json.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import time
from pathlib import Path

import pandas as pd
import psutil
import yaml
from common import write_results

import longtrack as lt
from longtrack.solvers.options import SpectralOptions
from longtrack.studies.grid import cases_from_frame, solve_row, study_cases
from longtrack.studies.kinds import prepare_config
from longtrack.studies.settings import chunk_count, study_settings, study_size

ROOT = Path(__file__).resolve().parents[1]
STUDY = "bigrid"
LARGE = Path(__file__).parent / "large_studies.yaml"


def _config():
    config = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
    return prepare_config(config, ROOT / "config" / "schema.yaml")


def run_pipeline(study: str, chunks: int) -> dict:
    shutil.rmtree(ROOT / "results" / study, ignore_errors=True)
    command = [sys.executable, "-m", "snakemake", f"results/{study}/summary.parquet",
               "--cores", "2", "--configfile", str(LARGE), "--quiet", "all"]
    start = time.perf_counter()
    process = subprocess.Popen(command, cwd=ROOT, stdout=subprocess.DEVNULL,
                               stderr=subprocess.PIPE, text=True)
    parent = psutil.Process(process.pid)
    peak = largest = 0
    chunk_dir = ROOT / "results" / study / "chunks"
    while process.poll() is None:
        try:
            sizes = [p.memory_info().rss for p in [parent, *parent.children(recursive=True)]
                     if p.is_running()]
            peak, largest = max(peak, sum(sizes)), max(largest, *sizes)
        except (psutil.Error, ValueError):
            pass
        done = len(list(chunk_dir.glob("*.parquet"))) if chunk_dir.exists() else 0
        print(f"\r  snakemake {study}: {done}/{chunks} chunks, "
              f"{time.perf_counter() - start:5.1f} s, memory {peak / 2**20:6.0f} MiB "
              f"(largest process {largest / 2**20:5.0f} MiB)", end="", flush=True)
        time.sleep(0.2)
    elapsed = time.perf_counter() - start
    print()
    if process.returncode != 0:
        sys.exit(f"snakemake failed:\n{process.stderr.read()[-3000:]}")
    summary = ROOT / "results" / study / "summary.parquet"
    result = {"seconds": elapsed, "peak_rss_bytes": peak, "largest_process_rss_bytes": largest,
              "summary_bytes": summary.stat().st_size}
    shutil.rmtree(ROOT / "results" / study / "chunks", ignore_errors=True)
    return result


def plan_on_slurm(study: str) -> float:
    """Seconds for `snakemake -n` to plan *study* through the SLURM profile."""
    command = [sys.executable, "-m", "snakemake", f"results/{study}/summary.parquet", "-n",
               "--profile", "profiles/slurm", "--configfile", str(LARGE), "--quiet", "rules"]
    start = time.perf_counter()
    process = subprocess.run(command, cwd=ROOT, capture_output=True, text=True)
    if process.returncode != 0:
        sys.exit(f"planning failed:\n{process.stderr[-3000:]}")
    return time.perf_counter() - start


def run_in_process(settings) -> float:
    """Seconds to solve every case in this process (one core), chunk by chunk."""
    size = settings["chunk_size"]
    total = study_size(settings)
    start = time.perf_counter()
    for first in range(0, total, size):
        frame = study_cases(settings, first, first + size)
        lt.summarise_cases(cases_from_frame(frame))
        print(f"\r  in process: {min(first + size, total):,}/{total:,} cases", end="",
              flush=True)
    print()
    return time.perf_counter() - start


#: A plain Fourier series (the paper's method, no closed-form part) long and fine enough for
#: every case of the grid: the independent check of the closed form.
PLAIN_SERIES = SpectralOptions(discretisation=lt.Discretisation(8000.0, 2**15))


def accuracy(summary: pd.DataFrame, rows: int = 200, spectral_rows: int = 12) -> dict:
    """Largest relative deviation of sampled rows from single-case solves: closed form, and the
    plain Fourier series (an independent method)."""
    sample = summary.sample(rows, random_state=7)
    closed_error = spectral_error = 0.0
    for i, row in enumerate(sample.itertuples()):
        exact = solve_row(row)
        closed_error = max(closed_error, abs(row.u_total_max / exact.u_total_max - 1))
        if i < spectral_rows:
            other = solve_row(row, solver="spectral", options=PLAIN_SERIES)
            spectral_error = max(spectral_error, abs(row.u_total_max / other.u_total_max - 1))
    return {"closed": closed_error, "spectral": spectral_error}


def main() -> None:
    os.chdir(ROOT)
    config = _config()
    settings = study_settings(config, STUDY)
    total = study_size(settings)
    chunks = chunk_count(settings)
    print(f"{STUDY}: {total:,} cases in {chunks} chunks")
    pipeline = run_pipeline(STUDY, chunks)
    floor_seconds = run_in_process(settings)
    summary = pd.read_parquet(ROOT / "results" / STUDY / "summary.parquet")
    paper_cases = study_cases(settings, 0, total).sample(4, random_state=3)
    start = time.perf_counter()
    for row in paper_cases.itertuples():
        solve_row(row, solver="paper")
    paper_per_case = (time.perf_counter() - start) / len(paper_cases)
    errors = accuracy(summary)
    config["studies"].update(yaml.safe_load(LARGE.read_text())["studies"])
    large = study_settings(config, "bigrid_1e7")
    print(f"bigrid_1e7: {study_size(large):,} cases in {chunk_count(large)} chunks")
    ten_times = run_pipeline("bigrid_1e7", chunk_count(large))
    plan_seconds = plan_on_slurm("bigrid_1e8")
    end_to_end = total / pipeline["seconds"]
    in_process = total / floor_seconds
    figures = {
        "cases": total, "chunks": chunks,
        "end_to_end_seconds": pipeline["seconds"], "end_to_end_cases_per_s": end_to_end,
        "in_process_seconds": floor_seconds, "in_process_cases_per_s": in_process,
        "end_to_end_over_in_process": end_to_end / in_process,
        "paper_4x4_s_per_case": paper_per_case,
        "paper_4x4_extrapolated_seconds": paper_per_case * total,
        "end_to_end_speedup_over_paper_4x4": end_to_end * paper_per_case,
        "peak_rss_mib": pipeline["peak_rss_bytes"] / 2**20,
        "summary_mib": pipeline["summary_bytes"] / 2**20,
        "max_rel_error_vs_closed_form": errors["closed"],
        "max_rel_error_vs_plain_fourier_series": errors["spectral"],
        "largest_process_rss_mib": pipeline["largest_process_rss_bytes"] / 2**20,
        "cases_1e7": study_size(large), "end_to_end_seconds_1e7": ten_times["seconds"],
        "time_1e7_over_1e6": ten_times["seconds"] / pipeline["seconds"],
        "largest_process_rss_mib_1e7": ten_times["largest_process_rss_bytes"] / 2**20,
        "peak_rss_mib_1e7": ten_times["peak_rss_bytes"] / 2**20,
        "slurm_plan_seconds_1e8": plan_seconds,
        "goals": {"end_to_end_seconds": 60, "end_to_end_over_in_process": 0.6,
                  "peak_rss_mib": 2048, "accuracy": 1e-4, "time_1e7_over_1e6": 11,
                  "largest_process_rss_mib_1e7": 1024, "slurm_plan_seconds_1e8": 60},
    }
    path = write_results("pipeline", figures)
    print(f"end to end (2 cores): {pipeline['seconds']:.1f} s, {end_to_end:,.0f} cases/s "
          f"(goal ≤ 60 s)")
    print(f"in process (1 core):  {floor_seconds:.1f} s, {in_process:,.0f} cases/s; "
          f"ratio {end_to_end / in_process:.2f} (goal ≥ 0.6)")
    print(f"paper 4×4: {paper_per_case:.3f} s/case → {paper_per_case * total / 3600:.0f} h for "
          f"the grid; end to end is {end_to_end * paper_per_case:,.0f}× faster")
    print(f"peak memory {figures['peak_rss_mib']:.0f} MiB (goal ≤ 2048), summary "
          f"{figures['summary_mib']:.1f} MiB")
    print(f"accuracy: {errors['closed']:.1e} vs closed form, {errors['spectral']:.1e} vs a "
          f"plain Fourier series, λ = 8000 m, n = 2^15 (goal ≤ 1e-4)")
    print(f"10⁷ cases end to end: {ten_times['seconds']:.0f} s = "
          f"{figures['time_1e7_over_1e6']:.1f}× the 10⁶ time (goal ≤ 11), largest process "
          f"{figures['largest_process_rss_mib_1e7']:.0f} MiB (goal ≤ 1024)")
    print(f"10⁸ cases planned on the SLURM profile in {plan_seconds:.1f} s (goal ≤ 60)")
    print(f"written to {path}")


if __name__ == "__main__":
    main()
