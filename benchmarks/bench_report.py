"""`make report` from empty on 2 cores: its wall time against the floor measured in the same run
(the CPU time of all its jobs over the cores) and against the goal of 90 s (#20), per rule.

    python benchmarks/bench_report.py          (about 1.5 minutes)

The workflow (Snakefile, config/, workflow/, scripts/, report/, profiles/) is copied into a
temporary folder and run there from an empty results/ with the default profile, as `make report`
runs it, so that the results/ of this checkout are not touched.  The CPU time is what the
operating system counted for Snakemake and every job it ran (user + system, of the finished
child processes); the floor is that time over the 2 cores, the wall time no scheduler could beat.
Each rule's job-seconds come from Snakemake's log (its start and finish stamps, 1 s resolution).
Prints the figures and writes benchmarks/results/report.json.
"""

from __future__ import annotations

import collections
import datetime
import re
import resource
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from common import write_results

ROOT = Path(__file__).resolve().parents[1]
CORES = 2
GOAL_SECONDS = 90.0
WORKFLOW_PARTS = ("Snakefile", "config", "workflow", "scripts", "report", "profiles")
_STAMP = re.compile(r"\[(\w{3} \w{3} +\d+ [\d:]{8} \d{4})\]")


def job_seconds(log: str) -> dict[str, tuple[int, int]]:
    """Rule → (jobs, seconds between each job's start and finish stamps) from a Snakemake log."""
    started: dict[str, tuple[str, datetime.datetime]] = {}
    totals: dict[str, list[int]] = collections.defaultdict(lambda: [0, 0])
    stamp = rule = None
    for line in log.splitlines():
        if match := _STAMP.match(line):
            stamp = datetime.datetime.strptime(match.group(1), "%a %b %d %H:%M:%S %Y")
        elif match := re.match(r"(?:local)?rule (\w+):", line):
            rule = match.group(1)
        elif (match := re.match(r"\s+jobid: (\d+)", line)) and rule is not None:
            started[match.group(1)] = (rule, stamp)
            rule = None
        elif match := re.match(r"Finished jobid: (\d+)", line):
            name, start = started[match.group(1)]
            totals[name][0] += 1
            totals[name][1] += int((stamp - start).total_seconds())
    return {name: (jobs, seconds) for name, (jobs, seconds) in totals.items()}


def main() -> None:
    with tempfile.TemporaryDirectory(prefix="longtrack-report-") as folder:
        work = Path(folder)
        for part in WORKFLOW_PARTS:
            source = ROOT / part
            (shutil.copytree if source.is_dir() else shutil.copy2)(source, work / part)
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        start = time.perf_counter()
        process = subprocess.run(
            [str(Path(sys.executable).with_name("snakemake")), "--profile", "profiles/default",
             "--cores", str(CORES)], cwd=work, capture_output=True, text=True)
        wall = time.perf_counter() - start
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
        if process.returncode != 0:
            sys.exit(f"make report failed:\n{process.stderr[-3000:]}")
        pdf_bytes = (work / "results" / "report" / "report.pdf").stat().st_size
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    floor = cpu / CORES
    rules = job_seconds(process.stderr)
    print(f"make report from empty, {CORES} cores: {wall:.1f} s wall "
          f"({wall / GOAL_SECONDS:.2f}× the goal of {GOAL_SECONDS:.0f} s)")
    print(f"  CPU time of Snakemake and its jobs {cpu:.1f} s; floor {floor:.1f} s "
          f"(CPU over {CORES} cores); wall / floor {wall / floor:.2f}")
    print("  job-seconds per rule (1 s stamps):")
    for name, (jobs, seconds) in sorted(rules.items(), key=lambda item: -item[1][1]):
        print(f"    {name:15s} {jobs:3d} jobs {seconds:4d} s")
    path = write_results("report", {
        "cores": CORES, "wall_seconds": round(wall, 1), "cpu_seconds": round(cpu, 1),
        "floor_seconds": round(floor, 1), "wall_over_floor": round(wall / floor, 3),
        "goal_seconds": GOAL_SECONDS, "wall_over_goal": round(wall / GOAL_SECONDS, 3),
        "report_pdf_bytes": pdf_bytes,
        "rules": {name: {"jobs": jobs, "seconds": seconds} for name, (jobs, seconds)
                  in rules.items()}})
    print(f"written {path}")


if __name__ == "__main__":
    main()
