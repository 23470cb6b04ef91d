"""Every status a case can have, in one table: its name and what it means.  Only 'ok' rows
carry numbers; every other status comes with NaN numbers and says why."""

from __future__ import annotations

__all__ = ["STATUS_OK", "STATUS_SUPERCRITICAL", "STATUS_RESONANT", "STATUS_UNRESOLVED",
           "STATUS_NO_DECAY", "STATUS_PERIOD_TOO_SHORT", "STATUS_TOLERANCE_NOT_MET",
           "STATUS_ERROR_ABOVE_BOUND", "STATUS_NOT_PERIODIC", "STATUS_AT_REST",
           "STATUS_ERROR_ABOVE_TOLERANCE", "STATUSES"]

STATUS_OK = "ok"


#: v ≥ v_cr: no steady state exists (eq. 7).
STATUS_SUPERCRITICAL = "supercritical"


#: c = 0 and ω exactly at the moving cut-off ω_c(v): the undamped response is unbounded.
STATUS_RESONANT = "resonant"


#: The case needs finer resolution than a solver's caps on work and memory allow (search
#: points, modes, FFT size): no answer rather than an allocation that cannot succeed.
STATUS_UNRESOLVED = "unresolved"

#: c = 0 above cut-off: waves never decay, so no period is long enough (use the closed form).
STATUS_NO_DECAY = "no_decay"


#: A fixed period λ not longer than the train.
STATUS_PERIOD_TOO_SHORT = "period_too_short"


#: The error estimate stays above the tolerance at the largest number of modes.
STATUS_TOLERANCE_NOT_MET = "tolerance_not_met"


#: A fixed discretisation whose error estimate is above the bound, or not finite.
STATUS_ERROR_ABOVE_BOUND = "error_above_bound"

#: Status of a passage whose response still changes from period to period by more than the
#: error bound.
STATUS_NOT_PERIODIC = "not_periodic"


#: Status of a case at v = 0: the passage and the marching from ahead need a moving train.
STATUS_AT_REST = "at_rest"

#: The random-profile RMS search did not settle to its tolerance within the caps.
STATUS_ERROR_ABOVE_TOLERANCE = "error_above_tolerance"

#: Every status a case can have, and what it means; only 'ok' rows carry numbers.
STATUSES: dict[str, str] = {
    "ok": "every number meets its tolerance (or, for a fixed discretisation, its error bound)",
    "supercritical": "v ≥ v_cr = √(EA/m): no steady state exists (eq. 7)",
    "resonant": "undamped and loaded exactly at the moving cut-off: the response is unbounded",
    "no_decay": "undamped above cut-off: the radiated waves never decay, which a periodic "
                "method cannot represent",
    "period_too_short": "a fixed period not longer than the train",
    "tolerance_not_met": "the automatic discretisation cannot meet the tolerance within its "
                         "largest number of modes",
    "error_above_bound": "the error estimate of a fixed discretisation is above the bound "
                         "(solver.error_bound) or not finite",
    "unresolved": "the case needs more resolution than the caps on work and memory allow",
    "not_periodic": "the time-domain response near the train still changes from one load "
                    "period to the next by more than the error bound (the track keeps slipping)",
    "at_rest": "v = 0: the bilinear track's solver needs a moving train",
    "error_above_tolerance": "the RMS response's search over the train did not settle to the "
                             "study's tolerance",
}

