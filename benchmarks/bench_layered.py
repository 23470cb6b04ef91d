"""A closed-form study's chunk on the two-layer track against the same chunk on the paper's
one-layer track, in one run (issue #33: goal ≤ 2× per case).

    python benchmarks/bench_layered.py [--cases N]

One core; the Fig. 2 conditions over speed 10–300 km/h × L_s 0.3–1.2 m, both dampings, the
rails-and-sleepers variant (the two-layer track splits it: rails 120 kg/m, sleepers 533.3 kg/m);
the chunk built and solved as a study job does it (``solve_range``).  Prints the figures and
writes benchmarks/results/layered.json.
"""

from __future__ import annotations

import argparse
import os

os.environ.setdefault("OMP_NUM_THREADS", "1")  # one core

from common import bench_study_settings, best_of, write_results  # noqa: E402

from longtrack.studies.grid import solve_range  # noqa: E402
from longtrack.studies.settings import study_size  # noqa: E402

GOAL = 2.0


def _settings(foundation: str, cases: int) -> dict:
    speeds = max(1, cases // (2 * 50))
    return bench_study_settings({
        "speed_kmh": {"start": 10, "stop": 300, "num": speeds}, "k_kN_m2": [6000],
        "c_Ns_m2": [9033, 75000], "Ls_m": {"start": 0.3, "stop": 1.2, "num": 50},
        "mass": ["rails_and_sleepers"], "foundation": foundation})


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cases", type=int, default=2_000, help="cases of the chunk")
    args = parser.parse_args()
    figures = {}
    for foundation in ("uniform", "two_layer"):
        settings = _settings(foundation, args.cases)
        size = study_size(settings)
        seconds, rows = best_of(2, lambda s=settings, n=size: solve_range(s, 0, n, "bench"))
        figures[foundation] = {"cases": size, "seconds": seconds,
                               "ms_per_case": 1e3 * seconds / size,
                               "ok": int((rows["status"] == "ok").sum())}
        print(f"{foundation:<10}{size:>8} cases {seconds:7.2f} s  "
              f"{1e3 * seconds / size:8.3f} ms/case  {figures[foundation]['ok']} ok")
    ratio = figures["two_layer"]["seconds"] / figures["uniform"]["seconds"]
    figures.update({"ratio_two_layer_to_one_layer": ratio, "goal": GOAL, "met": ratio <= GOAL})
    print(f"two_layer / uniform per case: {ratio:.1f}×; goal ≤ {GOAL:.0f}×: "
          f"{'met' if ratio <= GOAL else 'NOT met'}")
    print(f"wrote {write_results('layered', figures)}")


if __name__ == "__main__":
    main()
