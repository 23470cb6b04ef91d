"""The thresholds the report's verdicts use, by name (the claims and the figures read them)."""

from __future__ import annotations

__all__ = ["NEGLIGIBLE", "ABOUT", "SIGNIFICANT", "UNCHANGED"]

#: Verdict thresholds, each a relative change: below NEGLIGIBLE a change is negligible ("the
#: dynamic factor is negligible"); within ABOUT a stated value holds ("about 300 m"); beyond
#: SIGNIFICANT an effect is significant (the varying part adds more than 10 % to the constant
#: response); within UNCHANGED a conclusion survives a model beyond the paper.
NEGLIGIBLE = 0.01
ABOUT = 0.1
SIGNIFICANT = 0.1
UNCHANGED = 0.1
