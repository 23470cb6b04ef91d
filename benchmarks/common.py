"""Shared helpers of the benchmarks: the paper's parameter ranges as random cases, and output."""

from __future__ import annotations

import json
import platform
import sys
import time
from pathlib import Path

import numpy as np

from longtrack import MASS_VARIANTS, PAPER_IMPERFECTION, PAPER_TRACK, PAPER_TRAIN
from longtrack.core.cases import Cases
from longtrack.core.model import load_frequency

RESULTS = Path(__file__).parent / "results"


def paper_range_cases(count: int, seed: int = 0) -> Cases:
    """*count* random cases over the paper's ranges (section 5): v 10–300 km/h,
    k 4000–6000 kN/m², c 9033–75000 N·s/m², L_s 0.3–1.2 m, both mass variants."""
    rng = np.random.default_rng(seed)
    speed = rng.uniform(10, 300, count) / 3.6
    length = rng.uniform(0.3, 1.2, count)
    return Cases(
        speed=speed, youngs_modulus=PAPER_TRACK.youngs_modulus, rail_area=PAPER_TRACK.rail_area,
        mass_per_length=rng.choice(list(MASS_VARIANTS.values()), count),
        foundation_stiffness=rng.uniform(4e6, 6e6, count),
        foundation_damping=rng.uniform(9033, 75000, count),
        half_length=PAPER_TRAIN.half_length, theta0=PAPER_TRAIN.theta0,
        dtheta=PAPER_IMPERFECTION.dtheta, omega=load_frequency(speed, length),
    )


def best_of(repeats: int, function):
    """(shortest wall time [s] of *repeats* calls of *function*, the last call's result)."""
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        result = function()
        times.append(time.perf_counter() - start)
    return min(times), result


def write_results(name: str, figures: dict) -> Path:
    """Write *figures* with the machine's facts to benchmarks/results/<name>.json."""
    RESULTS.mkdir(exist_ok=True)
    path = RESULTS / f"{name}.json"
    payload = {
        "python": sys.version.split()[0],
        "numpy": np.__version__,
        "machine": platform.machine(),
        **figures,
    }
    path.write_text(json.dumps(payload, indent=2) + "\n")
    return path
