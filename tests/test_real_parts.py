"""Under CI a test that needs a real part (chromium, pdftoppm, SLURM) fails where the part is
missing; elsewhere it skips.  Checked by running a test that needs a missing part in a
pytest of its own, with and without CI=1."""

import os
import subprocess
import sys
from pathlib import Path

import pytest

HERE = Path(__file__).resolve().parent


@pytest.mark.parametrize("ci, outcome", [("1", "1 failed"), ("true", "1 failed"),
                                         ("", "1 skipped")])
def test_a_missing_real_part_fails_under_ci_and_skips_elsewhere(ci, outcome, tmp_path):
    (tmp_path / "test_needs.py").write_text(
        "from real_parts import needs\n\n\n"
        "@needs(False, 'a part this machine lacks')\n"
        "def test_it():\n"
        "    assert True\n")
    environment = {**os.environ, "CI": ci, "PYTHONPATH": str(HERE)}
    process = subprocess.run([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider",
                              "-p", "no:xdist", str(tmp_path / "test_needs.py")],
                             capture_output=True, text=True, cwd=tmp_path, env=environment)
    assert outcome in process.stdout, process.stdout[-2000:]
    if ci:
        assert "a part this machine lacks is missing, and CI=1 needs it" in process.stdout
        assert process.returncode == 1
