"""`make report` from empty on 2 cores: its wall and CPU time against the floor measured in the
same run (the CPU time of all its jobs over the cores), per rule, and, with ``--baseline REV``,
against the same run of commit REV measured back to back on this machine.

    python benchmarks/bench_report.py [--baseline REV]     (about 1.5 minutes a run)

The workflow (Snakefile, config/, workflow/, scripts/, report/, profiles/) is copied into a
temporary folder and run there from an empty results/ with the default profile, as `make report`
runs it, so that the results/ of this checkout are not touched; a baseline is REV's own
workflow and library (``git archive``), imported ahead of this checkout's (PYTHONPATH), with
this environment's packages.  The CPU time is what the operating system counted for Snakemake
and every job it ran (user + system, of the finished child processes); the floor is that time
over the 2 cores, the wall time no scheduler could beat.  Each rule's job-seconds come from
Snakemake's log (its start and finish stamps, 1 s resolution).  Prints the figures with the
machine and its speed reference and writes benchmarks/results/report.json.
"""

from __future__ import annotations

import argparse
import collections
import datetime
import io
import os
import re
import resource
import shutil
import subprocess
import sys
import tarfile
import tempfile
import time
from pathlib import Path

from common import write_results

ROOT = Path(__file__).resolve().parents[1]
CORES = 2
GOAL_SECONDS = 90.0
#: make report's CPU time against the baseline's, the goal of #30.
GOAL_CPU_RATIO = 0.6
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


def run_report(source: Path, library: Path | None = None) -> dict:
    """make report from empty of the workflow in *source*, in a copy, with the library in
    *library* ahead of this checkout's: wall and CPU seconds, job-seconds per rule."""
    with tempfile.TemporaryDirectory(prefix="longtrack-report-") as folder:
        work = Path(folder)
        for part in WORKFLOW_PARTS:
            path = source / part
            (shutil.copytree if path.is_dir() else shutil.copy2)(path, work / part)
        environment = dict(os.environ)
        if library is not None:
            environment["PYTHONPATH"] = os.pathsep.join(
                filter(None, (str(library), environment.get("PYTHONPATH"))))
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        start = time.perf_counter()
        process = subprocess.run(
            [str(Path(sys.executable).with_name("snakemake")), "--profile", "profiles/default",
             "--cores", str(CORES)], cwd=work, capture_output=True, text=True, env=environment)
        wall = time.perf_counter() - start
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
        if process.returncode != 0:
            sys.exit(f"make report failed in {source}:\n{process.stderr[-3000:]}")
        pdf_bytes = (work / "results" / "report" / "report.pdf").stat().st_size
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return {"wall_seconds": round(wall, 1), "cpu_seconds": round(cpu, 1),
            "floor_seconds": round(cpu / CORES, 1), "wall_over_floor": round(wall * CORES / cpu, 3),
            "report_pdf_bytes": pdf_bytes,
            "rules": {name: {"jobs": jobs, "seconds": seconds}
                      for name, (jobs, seconds) in job_seconds(process.stderr).items()}}


def _print(label: str, run: dict) -> None:
    print(f"{label}: make report from empty, {CORES} cores: {run['wall_seconds']:.1f} s wall "
          f"({run['wall_seconds'] / GOAL_SECONDS:.2f}× the goal of {GOAL_SECONDS:.0f} s); "
          f"CPU {run['cpu_seconds']:.1f} s, floor {run['floor_seconds']:.1f} s, "
          f"wall / floor {run['wall_over_floor']:.2f}")
    for name, rule in sorted(run["rules"].items(), key=lambda item: -item[1]["seconds"]):
        print(f"    {name:15s} {rule['jobs']:3d} jobs {rule['seconds']:4d} s")


def checkout(revision: str, folder: Path) -> Path:
    """The tree of commit *revision* of this repository, unpacked into *folder*."""
    archive = subprocess.run(["git", "-C", str(ROOT), "archive", revision], check=True,
                             capture_output=True).stdout
    with tarfile.open(fileobj=io.BytesIO(archive)) as tar:
        tar.extractall(folder, filter="data")
    return folder


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--baseline", metavar="REV",
                        help="also run commit REV's make report, first, back to back")
    args = parser.parse_args()
    figures = {"cores": CORES, "goal_seconds": GOAL_SECONDS}
    if args.baseline:
        with tempfile.TemporaryDirectory(prefix="longtrack-baseline-") as folder:
            tree = checkout(args.baseline, Path(folder))
            baseline = run_report(tree, library=tree / "src")
        _print(f"baseline {args.baseline}", baseline)
        figures["baseline"] = {"revision": args.baseline, **baseline}
    current = run_report(ROOT)
    _print("this checkout", current)
    figures.update(current)
    figures["wall_over_goal"] = round(current["wall_seconds"] / GOAL_SECONDS, 3)
    if args.baseline:
        cpu_ratio = current["cpu_seconds"] / baseline["cpu_seconds"]
        wall_ratio = current["wall_seconds"] / baseline["wall_seconds"]
        figures |= {"cpu_over_baseline": round(cpu_ratio, 3),
                    "wall_over_baseline": round(wall_ratio, 3)}
        verdict = "met" if cpu_ratio <= GOAL_CPU_RATIO else "not met"
        print(f"against {args.baseline}: CPU {cpu_ratio:.2f}×, wall {wall_ratio:.2f}× "
              f"(CPU goal ≤ {GOAL_CPU_RATIO}×: {verdict})")
    print(f"written {write_results('report', figures)}")


if __name__ == "__main__":
    main()
