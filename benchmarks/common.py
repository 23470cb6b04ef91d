"""Shared helpers of the benchmarks: the paper's parameter ranges as random cases, the machine
they ran on with a speed reference measured in the same run, and output."""

from __future__ import annotations

import json
import platform
import resource
import sys
import time
from pathlib import Path

import numpy as np

from longtrack import MASS_VARIANTS, PAPER_IMPERFECTION, PAPER_TRACK, PAPER_TRAIN
from longtrack.core.cases import Cases
from longtrack.core.machine import machine_facts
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


def bench_study_settings(study: dict) -> dict:
    """The settings of one study *study* (its config keys, chunked as one job) on the repo's
    config, checked as the pipeline checks it."""
    import copy

    import yaml

    from longtrack.studies.kinds import prepare_config
    from longtrack.studies.settings import study_settings

    root = Path(__file__).resolve().parents[1]
    config = yaml.safe_load((root / "config" / "config.yaml").read_text())
    config["studies"] = {"bench": {**study, "chunk_size": 10**7}}
    config["report"] = {}
    return study_settings(prepare_config(copy.deepcopy(config),
                                         root / "config" / "schema.yaml"), "bench")


def best_of(repeats: int, function):
    """(shortest wall time [s] of *repeats* calls of *function*, the last call's result)."""
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        result = function()
        times.append(time.perf_counter() - start)
    return min(times), result


def cpu_seconds() -> float:
    """CPU time [s] (user + system) of this process and its finished children so far."""
    own, children = (resource.getrusage(who) for who in
                     (resource.RUSAGE_SELF, resource.RUSAGE_CHILDREN))
    return own.ru_utime + own.ru_stime + children.ru_utime + children.ru_stime


def _numpy_workload() -> float:
    """A fixed NumPy workload: SIMD transcendental functions and a BLAS product."""
    x = np.linspace(0.0, 1.0, 2_000_000)
    matrix = np.sin(np.arange(300 * 300, dtype=float)).reshape(300, 300)
    total = 0.0
    for _ in range(5):
        total += float(np.exp(-x).sum() + np.cos(x).sum())
        total += float((matrix @ matrix).trace())
    return total


def machine_reference(repeats: int = 3) -> dict[str, float]:
    """The machine's speed, measured now: the shortest CPU time [s] of a fixed NumPy workload
    and of a fixed compiled (Numba) loop, each over *repeats* runs (compilation excluded).  A
    benchmark's figure over these is comparable between machines; a ratio against a baseline
    measured in the same run needs neither.  The NumPy workload runs on one BLAS thread whatever
    the benchmark uses: on two threads a small product's CPU time counts the threads' spinning
    (0.38 against 0.20 CPU-s here), which depends on the load beside it, not on the machine."""
    from numba import njit
    from threadpoolctl import threadpool_limits

    @njit(cache=False)
    def recurrence(n):  # a first-order recurrence: latency-bound, as the marches are
        value = 0.0
        for i in range(n):
            value = 0.999999 * value + 1e-3 * ((i % 7) - 3.0)
        return value

    recurrence(10)

    def cpu_of(function) -> float:
        times = []
        for _ in range(repeats):
            start = time.process_time()
            function()
            times.append(time.process_time() - start)
        return min(times)

    with threadpool_limits(limits=1):
        numpy_seconds = cpu_of(_numpy_workload)
    return {"numpy_reference_cpu_seconds": round(numpy_seconds, 3),
            "numba_reference_cpu_seconds": round(cpu_of(lambda: recurrence(200_000_000)), 3)}


def machine_line(facts: dict, reference: dict) -> str:
    """One line naming the machine and its speed reference, for a benchmark's printout."""
    return (f"machine: {facts['cpu']}, {facts['cores']} cores; NumPy SIMD {facts['numpy_simd']}; "
            f"BLAS {facts['blas']}; Numba for {facts['numba_cpu']}; speed reference "
            f"{reference['numpy_reference_cpu_seconds']:.2f} CPU-s NumPy, "
            f"{reference['numba_reference_cpu_seconds']:.2f} CPU-s Numba")


def write_results(name: str, figures: dict) -> Path:
    """Write *figures* with the machine's facts, its speed reference (measured now) and the CPU
    seconds the benchmark took to benchmarks/results/<name>.json, and print the machine."""
    spent = cpu_seconds()
    facts, reference = machine_facts(), machine_reference()
    print(machine_line(facts, reference))
    print(f"CPU time of this benchmark: {spent:.1f} s")
    RESULTS.mkdir(exist_ok=True)
    path = RESULTS / f"{name}.json"
    payload = {
        "python": sys.version.split()[0],
        "numpy": np.__version__,
        "machine": platform.machine(),
        "machine_facts": facts,
        **reference,
        "benchmark_cpu_seconds": round(spent, 1),
        **figures,
    }
    path.write_text(json.dumps(payload, indent=2) + "\n")
    return path
