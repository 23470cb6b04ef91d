"""A closed-form study's chunk under the wheel–track law against the same chunk under the
paper's contact-spring law, in one run (the law is a handful of complex operations per case).

    python benchmarks/bench_load_law.py [--cases N]

One core; the Fig. 2 conditions over speed 10–300 km/h × L_s 0.3–1.2 m, both mass variants, both
dampings; the chunk built and solved as a study job does it (``solve_range``: cases, Δθ by the
law, the closed form, the code checks).  Goal: wheel_track at most 10 % slower.  Prints the
figures and writes benchmarks/results/load_law.json.
"""

from __future__ import annotations

import argparse
import os

os.environ.setdefault("OMP_NUM_THREADS", "1")  # one core

from common import bench_study_settings, best_of, write_results  # noqa: E402

from longtrack.studies.grid import solve_range  # noqa: E402
from longtrack.studies.settings import study_size  # noqa: E402

GOAL = 1.10


def _settings(law: str, cases: int) -> dict:
    speeds = max(1, cases // (4 * 250))
    return bench_study_settings({
        "speed_kmh": {"start": 10, "stop": 300, "num": speeds}, "k_kN_m2": [6000],
        "c_Ns_m2": [9033, 75000], "Ls_m": {"start": 0.3, "stop": 1.2, "num": 250},
        "mass": ["rails_and_sleepers", "rails_only"], "load_law": law})


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cases", type=int, default=100_000, help="cases of the chunk")
    args = parser.parse_args()
    figures = {}
    for law in ("contact_spring", "wheel_track"):
        settings = _settings(law, args.cases)
        size = study_size(settings)
        seconds, rows = best_of(3, lambda s=settings, n=size: solve_range(s, 0, n, "bench"))
        figures[law] = {"cases": size, "seconds": seconds, "cases_per_s": size / seconds,
                        "ok": int((rows["status"] == "ok").sum())}
        print(f"{law:<16}{size:>8} cases {seconds:7.2f} s  {size / seconds:9.0f} cases/s  "
              f"{figures[law]['ok']} ok")
    ratio = figures["wheel_track"]["seconds"] / figures["contact_spring"]["seconds"]
    figures.update({"ratio_wheel_track_to_contact_spring": ratio, "goal": GOAL,
                    "met": ratio <= GOAL})
    print(f"wheel_track / contact_spring: {ratio:.3f}×; goal ≤ {GOAL:.2f}×: "
          f"{'met' if ratio <= GOAL else 'NOT met'}")
    print(f"wrote {write_results('load_law', figures)}")


if __name__ == "__main__":
    main()
