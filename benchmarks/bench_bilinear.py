"""A 100-case study on the code's bilinear track end to end through Snakemake on 2 cores (the
nonlinear solver: each case a moving-frame steady state and time-domain passages over 500 m
on three grids), against the same 100 cases on the linear loaded/unloaded track (closed form)
through the same pipeline, in one run.

    python benchmarks/bench_bilinear.py          (about 9 minutes)

Studies `bilinear_100` and `loaded_unloaded_100` of benchmarks/large_studies.yaml (20 chunks
each).  Goal: ≤ 15 minutes on 2 cores.  Prints the figures and writes
benchmarks/results/bilinear_study.json.
"""

from __future__ import annotations

import pandas as pd
from bench_pipeline import ROOT, run_pipeline
from common import write_results

GOAL_S = 900.0


def main() -> None:
    figures = {}
    for study in ("loaded_unloaded_100", "bilinear_100"):
        figures[study] = run_pipeline(study, 20)
        table = pd.read_parquet(ROOT / "results" / study / "summary.parquet")
        figures[study]["cases"] = len(table)
        figures[study]["statuses"] = table["status"].value_counts().to_dict()
        print(f"{study:<22}{figures[study]['seconds']:8.1f} s  {len(table)} cases  "
              f"{figures[study]['statuses']}")
    ratio = figures["bilinear_100"]["seconds"] / figures["loaded_unloaded_100"]["seconds"]
    figures.update({"ratio_to_closed_form_study": ratio, "goal_s": GOAL_S,
                    "met": figures["bilinear_100"]["seconds"] <= GOAL_S})
    print(f"bilinear / closed-form study: {ratio:.1f}×; goal {GOAL_S:.0f} s: "
          f"{'met' if figures['met'] else 'NOT met'}")
    print(f"wrote {write_results('bilinear_study', figures)}")


if __name__ == "__main__":
    main()
