"""The code's bilinear track through Snakemake on 2 cores, end to end, in one run: a 100-case
study by the periodic state (the nonlinear solver's default since #20) and by passages in the
time domain over 500 m on three grids (before), against the same 100 cases on the linear
loaded/unloaded track (closed form); with ``--grid`` instead, a 10⁴-case bilinear grid by the
periodic state, its time and the largest process's memory.

    python benchmarks/bench_bilinear.py          (about 10 minutes)
    python benchmarks/bench_bilinear.py --grid   (the 10⁴ cases: about 15 minutes)

Studies `bilinear_100`, `bilinear_100_periodic`, `loaded_unloaded_100` (20 chunks each) and
`bilinear_1e4` (40) of benchmarks/large_studies.yaml.  Goals: the periodic study ≥ 10× faster
than the passages; the 10⁴ grid ≤ 2 h.  Prints the figures and writes
benchmarks/results/bilinear_study.json (bilinear_grid.json for the grid).
"""

from __future__ import annotations

import argparse

import pandas as pd
from bench_pipeline import ROOT, run_pipeline
from common import write_results

GOAL_RATIO, GOAL_GRID_S = 10.0, 7200.0


def _run(study: str, chunks: int) -> dict:
    figures = run_pipeline(study, chunks)
    table = pd.read_parquet(ROOT / "results" / study / "summary.parquet")
    figures["cases"] = len(table)
    figures["statuses"] = table["status"].value_counts().to_dict()
    print(f"{study:<24}{figures['seconds']:8.1f} s  {len(table)} cases  {figures['statuses']}  "
          f"largest process {figures['largest_process_rss_bytes'] / 2**20:.0f} MiB")
    return figures


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--grid", action="store_true", help="the 10^4-case grid instead")
    args = parser.parse_args()
    if args.grid:
        grid = _run("bilinear_1e4", 40)
        grid["met"] = grid["seconds"] <= GOAL_GRID_S
        print(f"10^4 grid: {grid['seconds'] / 60:.1f} min; goal ≤ {GOAL_GRID_S / 3600:.0f} h: "
              f"{'met' if grid['met'] else 'NOT met'}")
        print(f"wrote {write_results('bilinear_grid', grid)}")
        return
    figures = {study: _run(study, 20) for study in ("loaded_unloaded_100",
                                                    "bilinear_100_periodic", "bilinear_100")}
    ratio = figures["bilinear_100"]["seconds"] / figures["bilinear_100_periodic"]["seconds"]
    figures.update({"ratio_passages_to_periodic": ratio,
                    "ratio_periodic_to_closed_form": figures["bilinear_100_periodic"]["seconds"]
                    / figures["loaded_unloaded_100"]["seconds"], "goal_ratio": GOAL_RATIO,
                    "met": ratio >= GOAL_RATIO})
    print(f"passages / periodic state: {ratio:.1f}×; goal ≥ {GOAL_RATIO:.0f}×: "
          f"{'met' if figures['met'] else 'NOT met'}")
    print(f"wrote {write_results('bilinear_study', figures)}")


if __name__ == "__main__":
    main()
