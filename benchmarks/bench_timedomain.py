"""Cost of the library's time-domain solver (longtrack.solvers.timedomain) on one core, against the
closed form of the same case, in one run.

    python benchmarks/bench_timedomain.py

The Fig. 2 peak case (60 km/h, c = 9033 N·s/m², rails and sleepers, L_s = 1.08 m): linear over
50 m of travel (the steady state), and on the bilinear track (r_max = k·u₀ = 12 kN/m) over
200 and 600 m.  The 100-case figure is the slowest of them × 100 / 2 cores.  Writes
benchmarks/results/timedomain.json.
"""

from __future__ import annotations

import os
import time

os.environ.setdefault("OMP_NUM_THREADS", "1")  # one core

from common import write_results  # noqa: E402

import longtrack as lt  # noqa: E402
from longtrack.core.cases import Cases  # noqa: E402
from longtrack.core.resistance import Bilinear  # noqa: E402
from longtrack.loads.shapes import UniformLoad  # noqa: E402
from longtrack.solvers.closed import summarise_closed  # noqa: E402
from longtrack.solvers.timedomain import integrate_passage  # noqa: E402

GOAL_FIG2_CASE_S = 30.0
GOAL_100_CASES_S = 900.0


def main() -> None:
    track = lt.Track(2.1e11, 0.015374, 653.3, 6e6, 9033.0)
    case = Cases.from_model(track, lt.PAPER_TRAIN, 60 / 3.6,
                            lt.Imperfection(1.08, 10e-6, 1.2e9, 0.2))
    integrate_passage(case, travel=1.0)  # compile once (cached afterwards)
    start = time.perf_counter()
    closed = summarise_closed(case, UniformLoad())
    closed_s = time.perf_counter() - start
    figures = {"closed_s": closed_s, "runs": {}}
    for label, travel, resistance in (("linear", 50.0, None),
                                      ("bilinear", 200.0, Bilinear(12e3)),
                                      ("bilinear", 600.0, Bilinear(12e3))):
        start = time.perf_counter()
        result = integrate_passage(case, travel=travel, unloaded=resistance)
        elapsed = time.perf_counter() - start
        figures["runs"][f"{label}/{travel:g}"] = {
            "s": elapsed, "steps": result.steps, "u_total_max_m": result.u_total_max,
            "ratio_to_closed": elapsed / closed_s,
            "node_updates_per_s": result.steps * (travel + 2 * 92.5 + 1800) / 0.5 / elapsed}
        print(f"{label:<9}{travel:>7.0f} m  {elapsed:7.2f} s  {result.steps:>8} steps  "
              f"max|u| {result.u_total_max * 1e3:7.3f} mm  {elapsed / closed_s:>10,.0f}× "
              "the closed form")
    slowest = max(run["s"] for run in figures["runs"].values())
    figures.update({"slowest_case_s": slowest, "goal_fig2_case_s": GOAL_FIG2_CASE_S,
                    "estimated_100_cases_on_2_cores_s": slowest * 100 / 2,
                    "goal_100_cases_s": GOAL_100_CASES_S,
                    "linear_vs_closed_rel": figures["runs"]["linear/50"]["u_total_max_m"]
                    / float(closed["u_total_max"][0]) - 1})
    path = write_results("timedomain", figures)
    print(f"slowest case {slowest:.1f} s (goal {GOAL_FIG2_CASE_S:g} s); 100 such cases on 2 "
          f"cores ≈ {slowest * 50:.0f} s (goal {GOAL_100_CASES_S:g} s); linear limit vs closed "
          f"form {figures['linear_vs_closed_rel']:+.1e}")
    print(f"written to {path}")


if __name__ == "__main__":
    main()
