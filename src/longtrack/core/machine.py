"""The machine numbers are computed on: its CPU, the SIMD level NumPy dispatches to, the BLAS
kernel and the CPU Numba compiles for.

Same config ⇒ same numbers bit for bit on one machine; across processors the same to rounding
(within the goldens' tolerance, tests/test_golden.py), because these four choose how an operation
rounds.  The report's provenance and every benchmark name them beside their figures.
"""

from __future__ import annotations

import os
import platform
from pathlib import Path

__all__ = ["cpu_model", "machine_facts", "simd_level"]


def cpu_model() -> str:
    """The processor's model name with its family and model numbers ('AMD EPYC (cpu family 25,
    model 17)': a virtual machine may show no more of the name), or the architecture where
    unknown."""
    try:
        lines = Path("/proc/cpuinfo").read_text().splitlines()
    except OSError:
        lines = []
    facts = {}
    for line in lines:
        key, _, value = line.partition(":")
        facts.setdefault(key.strip().lower(), value.strip())
    name = facts.get("model name") or platform.processor() or platform.machine() or "unknown"
    numbers = [f"{key} {facts[key]}" for key in ("cpu family", "model") if facts.get(key)]
    return f"{name} ({', '.join(numbers)})" if numbers else name


def simd_level() -> str:
    """NumPy's SIMD dispatch: its baseline and the extension groups it found and uses
    ('X86_V2 + X86_V3 X86_V4 AVX512_ICL'); ``NPY_DISABLE_CPU_FEATURES`` removes groups."""
    try:
        from numpy._core._multiarray_umath import (
            __cpu_baseline__,
            __cpu_dispatch__,
            __cpu_features__,
        )
    except ImportError:  # a NumPy without the dispatch tables
        return "unknown"
    used = [name for name in __cpu_dispatch__ if __cpu_features__.get(name)]
    return " ".join(__cpu_baseline__) + (" + " + " ".join(used) if used else "")


def _blas() -> str:
    """NumPy's BLAS and the kernels it picked for this CPU (SciPy's own copy, where loaded,
    picks the same way); every BLAS loaded where NumPy's is not found by its path."""
    import numpy as np
    from threadpoolctl import threadpool_info

    blas = [info for info in threadpool_info() if info.get("user_api") == "blas"]
    # by real paths: an environment reached through a symbolic link names NumPy by the link
    numpy_libraries = Path(np.__file__).resolve().parent.with_name("numpy.libs")
    own = [info for info in blas
           if Path(info.get("filepath", "")).resolve().is_relative_to(numpy_libraries)]
    return "; ".join(f"{info.get('internal_api', '?')} {info.get('version', '?')} "
                     f"({info.get('architecture', '?')} kernels)"
                     for info in own or blas) or "not found"


def _numba_target() -> str:
    """The CPU Numba compiles for (``NUMBA_CPU_NAME`` if set, else the host's), without
    importing Numba itself."""
    named = os.environ.get("NUMBA_CPU_NAME")
    if named:
        return f"{named} (NUMBA_CPU_NAME)"
    import llvmlite.binding

    return f"{llvmlite.binding.get_host_cpu_name()} (host)"


def machine_facts() -> dict[str, str]:
    """CPU model, cores, architecture, NumPy's SIMD level, the BLAS kernel, Numba's target CPU
    and the OS, each as one line of text."""
    import numpy as np

    return {"cpu": cpu_model(), "cores": str(os.cpu_count()), "architecture": platform.machine(),
            "numpy_simd": simd_level(), "blas": _blas(), "numba_cpu": _numba_target(),
            "numpy": np.__version__, "os": f"{platform.system()} {platform.release()}"}
