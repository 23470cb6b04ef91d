"""The machine facts the report and the benchmarks name: they follow what NumPy and Numba are
told, not only what the CPU is."""

import json
import os
import platform
import subprocess
import sys

import pytest

from longtrack.core.machine import cpu_model, simd_level

_FACTS = ("import json; from longtrack.core.machine import machine_facts; "
          "print(json.dumps(machine_facts()))")


def _facts_with(**environment) -> dict:
    output = subprocess.run([sys.executable, "-c", _FACTS], check=True, capture_output=True,
                            text=True, env={**os.environ, **environment}).stdout
    return json.loads(output)


def test_the_simd_level_drops_a_group_numpy_is_told_to_leave_out():
    used = simd_level().partition(" + ")[2].split()
    if not used:
        pytest.skip("NumPy dispatches no group beyond its baseline on this CPU")
    held = _facts_with(NPY_DISABLE_CPU_FEATURES=used[-1])
    assert used[-1] not in held["numpy_simd"].split()
    # The same baseline, with or without groups beyond it left.
    assert held["numpy_simd"].partition(" + ")[0] == simd_level().partition(" + ")[0]


def test_numba_s_target_is_the_one_it_is_told():
    assert _facts_with(NUMBA_CPU_NAME="haswell")["numba_cpu"] == "haswell (NUMBA_CPU_NAME)"


def test_the_cpu_is_named_as_the_kernel_lists_it():
    try:
        with open("/proc/cpuinfo") as cpuinfo:
            names = {line.split(":", 1)[1].strip() for line in cpuinfo
                     if line.lower().startswith("model name")}
    except OSError:
        names = set()
    # Where the kernel names no model (no /proc/cpuinfo, or an ARM one), the platform's name.
    names = names or {platform.processor() or platform.machine() or "unknown"}
    assert cpu_model().split(" (")[0] in names
