"""One closed-form case from the command line, start to end, in CPU seconds: `longtrack solve`
against the floor measured in the same run (the interpreter starting and importing NumPy, which
every command pays) and the goal of 0.4 CPU-s (#30).

    python benchmarks/bench_cli.py [--repeats N]

Each command runs as its own process; its CPU time (user + system) is what the operating system
counted for it.  Also checks that the closed form's command loads neither Numba, SciPy's linalg
nor pandas.  Prints the figures with the machine and writes benchmarks/results/cli.json.
"""

from __future__ import annotations

import argparse
import resource
import statistics
import subprocess
import sys
from pathlib import Path

from common import write_results

GOAL_CPU_SECONDS = 0.4
LONGTRACK = str(Path(sys.executable).with_name("longtrack"))
COMMANDS = {
    "floor: python -c 'import numpy'": [sys.executable, "-c", "import numpy"],
    "longtrack solve --solver closed": [LONGTRACK, "solve", "--solver", "closed"],
    "longtrack solve --solver closed --json": [LONGTRACK, "solve", "--solver", "closed",
                                               "--json"],
}
_LOADED = ("import sys, longtrack.cli; print(','.join(name for name in "
           "('numba', 'scipy.linalg', 'pandas') if name in sys.modules))")


def cpu_of(command: list[str]) -> float:
    """CPU seconds of one run of *command* (a process of its own)."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    subprocess.run(command, check=True, capture_output=True)
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=15)
    args = parser.parse_args()
    for command in COMMANDS.values():  # warm the file cache and the bytecode
        cpu_of(command)
    figures = {}
    for label, command in COMMANDS.items():
        runs = [cpu_of(command) for _ in range(args.repeats)]
        figures[label] = {"median_cpu_seconds": round(statistics.median(runs), 3),
                          "best_cpu_seconds": round(min(runs), 3)}
    floor = figures["floor: python -c 'import numpy'"]["median_cpu_seconds"]
    for label, values in figures.items():
        print(f"{label:42s} median {values['median_cpu_seconds']:.3f} CPU-s, best "
              f"{values['best_cpu_seconds']:.3f} ({values['median_cpu_seconds'] / floor:.2f}× "
              "the floor)")
    solve = figures["longtrack solve --solver closed"]["median_cpu_seconds"]
    loaded = subprocess.run([sys.executable, "-c", _LOADED], check=True, capture_output=True,
                            text=True).stdout.strip()
    print(f"closed-form solve: {solve:.3f} CPU-s, goal ≤ {GOAL_CPU_SECONDS}: "
          f"{'met' if solve <= GOAL_CPU_SECONDS else 'not met'}; the command loads "
          f"{loaded or 'none of numba, scipy.linalg, pandas'}")
    figures |= {"goal_cpu_seconds": GOAL_CPU_SECONDS, "loaded": loaded}
    print(f"written {write_results('cli', figures)}")


if __name__ == "__main__":
    main()
