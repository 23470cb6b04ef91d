"""The real parts some tests need (Debian's chromium, pdftoppm, a SLURM controller): on a
machine without them such a test skips and says why, but under CI (``CI=1``, or ``true`` as
the CI service sets it) it fails, saying what is missing: .ci/run installs them, and a CI run
without them proves nothing about them."""

import functools
import os

import pytest

IN_CI = os.environ.get("CI", "").lower() in ("1", "true")


def needs(available: bool, what: str):
    """Decorator for a test that needs *what* (a sentence naming it and where it comes from):
    the test as it is where it is *available*; else a skip, or under CI a failure."""
    if available:
        return lambda test: test
    if not IN_CI:
        return pytest.mark.skip(reason=f"{what} is missing")

    def failing(test):
        @functools.wraps(test)
        def missing(*args, **kwargs):
            pytest.fail(f"{what} is missing, and CI=1 needs it: .ci/run installs it")
        return missing
    return failing
