"""The bilinear track's periodic state in the moving frame against the passage of the train in
the time domain it replaces as the default, side by side on one core, in one run.

    python benchmarks/bench_periodic.py          (about 3 minutes)

(1) The Fig. 2 peak case on the bilinear track (lightest damping, rails and sleepers,
L_s = 1.08 m, r_max = k·u₀ = 12 kN/m): the nonlinear solver's row by the periodic state
(64 samples per period and 32 for its estimate; best of 3) and by the passage over 600 m on three
grids of 0.5, 0.75 and 1 m (the method and travel the solver took by default before).
Goals: ≤ 1 s, and ≥ 10× faster than the passage.
(2) The default `bilinear` study (28 cases) through the study's own chunk solver
(``solve_range``) by the periodic state, and by the passage over the 1000 m the study ran before,
on four of its cases (the slipping peak row and three others; each passage case takes about
the same time), extrapolated to 28.  Goal: ≥ 10× faster.
Prints the figures and writes benchmarks/results/periodic.json.
"""

from __future__ import annotations

import copy
import dataclasses
import os
import time
from pathlib import Path

os.environ.setdefault("OMP_NUM_THREADS", "1")  # one core

import numpy as np  # noqa: E402
import yaml  # noqa: E402
from common import best_of, write_results  # noqa: E402

import longtrack as lt  # noqa: E402
from longtrack.api import summarise_cases  # noqa: E402
from longtrack.core.cases import Cases  # noqa: E402
from longtrack.solvers.options import NonlinearOptions  # noqa: E402
from longtrack.studies.grid import solve_range  # noqa: E402
from longtrack.studies.kinds import prepare_config  # noqa: E402
from longtrack.studies.settings import study_settings, study_size  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
GOAL_CASE_S, GOAL_RATIO = 1.0, 10.0
#: Rows of the bilinear study the passage is timed on: the slipping peak row (L_s = 0.48 m,
#: c = 9033 N·s/m², over the train), its phased twin, and two heavily damped rows.
PASSAGE_ROWS = (6, 7, 20, 21)


def _fig2_case() -> Cases:
    """The paper's Fig. 2 peak case on the bilinear track of its own k (u₀ = 2 mm)."""
    track = lt.Track(2.1e11, 0.015374, 653.3, 6e6, 9033.0)
    case = Cases.from_model(track, lt.PAPER_TRAIN, 60 / 3.6,
                            lt.Imperfection(1.08, 10e-6, 1.2e9, 0.2))
    return dataclasses.replace(case, elastic_limit=np.full(1, 0.002))


def _config(method: dict) -> dict:
    config = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
    study = config["studies"]["bilinear"]
    study["nonlinear"] = method
    if method["method"] == "time_domain":  # the passage's own options go with it alone
        study["time_domain"] = {"travel_m": 1000, "dx_m": 0.5}
    return prepare_config(copy.deepcopy(config), ROOT / "config" / "schema.yaml")


def main() -> None:
    case = _fig2_case()
    periodic_s, row = best_of(3, lambda: summarise_cases(case, "nonlinear"))
    start = time.perf_counter()
    passage = summarise_cases(case, "nonlinear", options=NonlinearOptions(
        nonlinear_method="time_domain", travel=600.0, grid_spacing=0.5))
    passage_s = time.perf_counter() - start
    figures = {"fig2_case": {
        "periodic_s": periodic_s, "passage_600m_s": passage_s,
        "ratio": passage_s / periodic_s,
        "periodic_u_total_max_m": float(row["u_total_max"][0]),
        "periodic_error_estimate": float(row["error_estimate"][0]),
        "passage_u_total_max_m": float(passage["u_total_max"][0]),
        "passage_status": str(passage["status"][0]),
        "met": periodic_s <= GOAL_CASE_S and passage_s / periodic_s >= GOAL_RATIO}}
    print(f"Fig. 2 case: periodic {periodic_s:.2f} s (max|u| {row['u_total_max'][0] * 1e3:.2f} "
          f"mm, {row['status'][0]}), passage over 600 m {passage_s:.1f} s "
          f"({passage['status'][0]}): {passage_s / periodic_s:.0f}×")
    settings = study_settings(_config({"method": "periodic"}), "bilinear")
    size = study_size(settings)
    start = time.perf_counter()
    table = solve_range(settings, 0, size, "bilinear")
    study_s = time.perf_counter() - start
    passage_settings = study_settings(_config({"method": "time_domain"}), "bilinear")
    start = time.perf_counter()
    for index in PASSAGE_ROWS:
        solve_range(passage_settings, index, index + 1, "bilinear")
    per_case = (time.perf_counter() - start) / len(PASSAGE_ROWS)
    figures["bilinear_study"] = {
        "cases": size, "periodic_s": study_s, "ok": int((table["status"] == "ok").sum()),
        "passage_s_per_case": per_case, "passage_s_extrapolated": per_case * size,
        "ratio": per_case * size / study_s, "met": per_case * size / study_s >= GOAL_RATIO}
    print(f"bilinear study ({size} cases): periodic {study_s:.1f} s, "
          f"{figures['bilinear_study']['ok']} ok; passage {per_case:.1f} s a case "
          f"(≈ {per_case * size:.0f} s for the study): {per_case * size / study_s:.0f}×")
    figures["goals"] = {"case_s": GOAL_CASE_S, "ratio": GOAL_RATIO}
    print(f"wrote {write_results('periodic', figures)}")


if __name__ == "__main__":
    main()
