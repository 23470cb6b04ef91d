"""The accuracy and agreement figures the README and the report state, as the tests assert them.

A test asserts a stated figure through :func:`stated` (an upper bound on an error) or
:func:`stated_at_least` (a lower bound, such as how far off a wrong formula is), written with
the figure itself, so the README's table "Accuracy, as tested" and the test read the same
number (``tests/test_accuracy_table.py`` checks that they do).  ``LONGTRACK_TIGHTEN=10`` divides
every upper bound by 10 and multiplies every lower bound by 10: each listed test must then fail,
which shows that the figure is what the test holds, not a looser one.
"""

import os

#: How much tighter than stated every figure is asserted (1: as stated).
TIGHTEN = float(os.environ.get("LONGTRACK_TIGHTEN", "1"))
#: Tighten only this figure (``LONGTRACK_TIGHTEN_ONLY=3e-7``), so that a test asserting two
#: figures shows each of them failing (``tests/tighten_each_figure.py``); unset: all.
ONLY = os.environ.get("LONGTRACK_TIGHTEN_ONLY")


def _factor(figure: float) -> float:
    return TIGHTEN if ONLY is None or float(ONLY) == figure else 1.0


def stated(figure: float) -> float:
    """The upper bound *figure* a README or report statement makes, as asserted."""
    return figure / _factor(figure)


def stated_at_least(figure: float) -> float:
    """The lower bound *figure* a README or report statement makes, as asserted."""
    return figure * _factor(figure)
