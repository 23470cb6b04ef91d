"""Per-case cost of the three solvers at equal accuracy (1e-4), and the floor, in one run.

    python benchmarks/bench_solver.py [--cases N]

Measures, on one core: the paper's 4×4 systems (case by case, on a plain-series period and
number of modes, λ = 6000 m, n = 4096), the spectral solver batched, the closed form batched
(uniform load; 28 axle loads in phase and each at its own phase), and a bare batched FFT of the
spectral solver's size.  Prints ratios to the paper 4×4 method and writes
benchmarks/results/solver.json.
"""

from __future__ import annotations

import argparse
import math
import os

os.environ.setdefault("OMP_NUM_THREADS", "1")  # one core

import numpy as np  # noqa: E402
from common import best_of, paper_range_cases, write_results  # noqa: E402

from longtrack import AxleLoads, Discretisation, PaperOptions, summarise_cases  # noqa: E402
from longtrack.core.statuses import STATUS_OK  # noqa: E402
from longtrack.loads.phased import PhasedLoad  # noqa: E402


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cases", type=int, default=50_000, help="closed-form batch size")
    parser.add_argument("--spectral-cases", type=int, default=400)
    parser.add_argument("--paper-cases", type=int, default=4)
    parser.add_argument("--axle-cases", type=int, default=10_000)
    args = parser.parse_args()

    closed_cases = paper_range_cases(args.cases, seed=1)
    closed_time, closed = best_of(3, lambda: summarise_cases(closed_cases, "closed"))

    spectral_cases = paper_range_cases(args.spectral_cases, seed=2)
    spectral_time, spectral = best_of(
        1, lambda: summarise_cases(spectral_cases, "spectral", tolerance=1e-4))
    reference = summarise_cases(spectral_cases, "closed")
    ok = spectral["status"] == STATUS_OK
    spectral_accuracy = float(np.max(np.abs(
        spectral["u_total_max"][ok] / reference["u_total_max"][ok] - 1)))

    axle_cases = paper_range_cases(args.axle_cases, seed=3)
    axles_time, _ = best_of(3, lambda: summarise_cases(axle_cases, load=AxleLoads()))
    phased_time, _ = best_of(3, lambda: summarise_cases(axle_cases,
                                                         load=PhasedLoad(AxleLoads())))

    paper_times = []
    paper_errors = []
    # The paper's plain series carries the whole load: a period and modes that resolve it.
    disc = Discretisation(6000.0, 4096)
    for i in range(args.paper_cases):
        case = spectral_cases.subset([i])
        elapsed, row = best_of(1, lambda c=case: summarise_cases(
            c, "paper", options=PaperOptions(discretisation=disc, error_bound=math.inf)))
        paper_times.append(elapsed)
        # The paper method takes eq. (10) (undamped) for u₀: compare the varying part.
        paper_errors.append(abs(row["u_dyn_amp_max"][0] / reference["u_dyn_amp_max"][i] - 1))
    paper_per_case = float(np.mean(paper_times))

    # Floor: a bare batched complex FFT of the sizes the spectral solver used, per case.
    sizes = [Discretisation(p, int(m)).fft_size for p, m in
             zip(spectral["period"][ok], spectral["modes"][ok], strict=True)]
    size = int(np.median(sizes))
    block = np.ones((max(1, 2**22 // size), size), dtype=complex)
    fft_time, _ = best_of(3, lambda: np.fft.ifft(block, axis=1))
    fft_per_case = fft_time / block.shape[0]

    closed_per_case = closed_time / args.cases
    spectral_per_case = spectral_time / args.spectral_cases
    figures = {
        "closed_cases": args.cases,
        "closed_cases_per_s": 1 / closed_per_case,
        "closed_s_per_case": closed_per_case,
        "closed_error_estimate_max": float(np.nanmax(closed["error_estimate"])),
        "spectral_cases": args.spectral_cases,
        "spectral_s_per_case": spectral_per_case,
        "spectral_max_rel_error_vs_closed": spectral_accuracy,
        "spectral_median_fft_size": size,
        "paper_cases": args.paper_cases,
        "paper_s_per_case": paper_per_case,
        "paper_max_rel_error_vs_closed_dynamic": float(max(paper_errors)),
        "fft_floor_s_per_case": fft_per_case,
        "speedup_closed_vs_paper": paper_per_case / closed_per_case,
        "speedup_spectral_vs_paper": paper_per_case / spectral_per_case,
        "spectral_over_fft_floor": spectral_per_case / fft_per_case,
        "axle_cases": args.axle_cases,
        "closed_axles_in_phase_cases_per_s": args.axle_cases / axles_time,
        "closed_axles_phased_cases_per_s": args.axle_cases / phased_time,
        "phased_over_in_phase_time": phased_time / axles_time,
        "goal_speedup_vs_paper": 1000,
        "goal_closed_cases_per_s": 20_000,
        "goal_closed_axles_phased_cases_per_s": 5_000,
    }
    path = write_results("solver", figures)
    print(f"{'method':<28}{'s/case':>12}{'× faster than paper 4×4':>26}")
    for name, per_case in (("paper 4×4 (eqs. 17-19)", paper_per_case),
                           ("spectral, batched", spectral_per_case),
                           ("closed form, batched", closed_per_case),
                           ("floor: bare batched FFT", fft_per_case)):
        print(f"{name:<28}{per_case:>12.3e}{paper_per_case / per_case:>26.1f}")
    print(f"closed form: {1 / closed_per_case:,.0f} cases/s on one core (goal 20,000)")
    print(f"closed form, 28 axles: {args.axle_cases / axles_time:,.0f} cases/s in phase, "
          f"{args.axle_cases / phased_time:,.0f} cases/s each at its own phase "
          f"(goal 5,000; phased / in phase time {phased_time / axles_time:.2f})")
    print(f"accuracy vs closed form: spectral {spectral_accuracy:.1e}, paper 4×4 (max |U|) "
          f"{max(paper_errors):.1e} (goal 1e-4)")
    print(f"written to {path}")


if __name__ == "__main__":
    main()
