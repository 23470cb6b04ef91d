"""Tighten each figure of README's "Accuracy, as tested" by 10×, one at a time, and run the
test that asserts it: each must fail (``make accuracy-tightened``; a row asserting exact
equality has no figure to tighten).  Prints one line per row and exits 1 if a row's test still
passes."""

import os
import re
import subprocess
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))
from test_accuracy_table import ROOT, _rows  # noqa: E402


def main() -> int:
    still_pass = []
    for asserted, path, name in _rows():
        figure = re.search(r"\(([^)]*)\)", asserted)
        test = f"{path}::{name}"
        if figure is None:
            print(f"exact    {test} ({asserted}: no figure to tighten)")
            continue
        environment = {**os.environ, "LONGTRACK_TIGHTEN": "10",
                       "LONGTRACK_TIGHTEN_ONLY": figure.group(1)}
        process = subprocess.run([sys.executable, "-m", "pytest", "-q", "-x", "-p", "no:xdist",
                                  "-p", "no:cacheprovider", test], cwd=ROOT, env=environment,
                                 capture_output=True, text=True)
        failed = process.returncode != 0
        print(f"{'fails   ' if failed else 'PASSES  '} {test} at {asserted} / 10")
        if not failed:
            still_pass.append(test)
    return 1 if still_pass else 0


if __name__ == "__main__":
    sys.exit(main())
