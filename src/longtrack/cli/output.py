"""What the commands print: strict JSON (no NaN), one-line refusals with their status's exit
code, text tables."""

from __future__ import annotations

import json
import math
import sys

from longtrack.core.solution import SUMMARY_FIELDS
from longtrack.core.statuses import (
    STATUS_EXIT_CODES,
)

__all__ = ["SUMMARY_KEYS", "strict", "print_json", "no_answer", "print_table"]

#: The summary's keys in the JSON of ``solve``: (name, unit suffix).
SUMMARY_KEYS = tuple((name, unit) for name, (unit, _) in SUMMARY_FIELDS.items())


def strict(value):
    """*value* with every non-finite float made None (JSON has no NaN or Infinity)."""
    if isinstance(value, dict):
        return {key: strict(item) for key, item in value.items()}
    if isinstance(value, list | tuple):
        return [strict(item) for item in value]
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


def print_json(value) -> None:
    """One strict JSON object on standard output: unknown numbers are null."""
    print(json.dumps(strict(value), indent=2, allow_nan=False))


def no_answer(command: str, status: str, message: str) -> int:
    """One line on standard error naming the status and what to change; its exit code."""
    print(f"longtrack {command}: no answer (status {status!r}): {message}", file=sys.stderr)
    return STATUS_EXIT_CODES[status]


def print_table(rows) -> None:
    """One line per (name, value, unit), names padded to the longest."""
    width = max(len(name) for name, _, _ in rows)
    for name, value, unit in rows:
        print(f"{name:<{width}}  {value:>12}  {unit}")
