"""Every status a case can have, in one table: its name and what it means.  Only 'ok' rows
carry numbers; every other status comes with NaN numbers and says why."""

from __future__ import annotations

__all__ = ["STATUS_OK", "STATUS_SUPERCRITICAL", "STATUS_RESONANT", "STATUS_UNRESOLVED",
           "STATUS_NO_DECAY", "STATUS_PERIOD_TOO_SHORT", "STATUS_TOLERANCE_NOT_MET",
           "STATUS_ERROR_ABOVE_BOUND", "STATUS_NOT_PERIODIC", "STATUS_AT_REST",
           "STATUS_NOT_CONVERGED", "STATUS_CONTACT_LOSS", "STATUS_NO_PERIODIC_STATE",
           "STATUS_ERROR_ABOVE_TOLERANCE", "STATUSES", "STATUS_ADVICE", "STATUS_EXIT_CODES",
           "CaseStatusError"]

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

#: The bilinear track's fixed point on the slip did not reach its tolerance in its iterations.
STATUS_NOT_CONVERGED = "not_converged"
#: The periodic state on the bilinear track was not found: its fixed point on the slip did not
#: settle (ratcheting that does not settle within the iterations), or the slip reaches further
#: from the train than the grid may grow.
STATUS_NO_PERIODIC_STATE = "no_periodic_state"
#: Under the wheel–track law the varying axle force reaches the static axle load: the wheel
#: would lift off and the linear contact law no longer holds.
STATUS_CONTACT_LOSS = "contact_loss"
#: The random-profile RMS search did not settle to its tolerance within the caps.
STATUS_ERROR_ABOVE_TOLERANCE = "error_above_tolerance"

#: Every status a case can have, and what it means; only 'ok' rows carry numbers.
STATUSES: dict[str, str] = {
    "ok": "every number meets its tolerance (or, for a fixed discretisation, its error bound)",
    "supercritical": "v ≥ v_cr = √(EA/m): no steady state exists (eq. 7)",
    "resonant": "undamped and loaded exactly at the moving cut-off: the response is unbounded; "
                "or, on the loaded/unloaded track, the stretch under the train so lightly "
                "damped at its own cut-off that the closed form's matching cannot resolve it "
                "(cancellation_estimate above 1e-6); or, on the bilinear track, a time harmonic "
                "of the periodic state at a resonance of the discrete track (a harmonic "
                "system's smallest_pivot below 1e-10 of its diagonal)",
    "no_decay": "undamped above cut-off: the radiated waves never decay, which a periodic "
                "method cannot represent",
    "period_too_short": "a fixed period not longer than the train",
    "tolerance_not_met": "the automatic discretisation cannot meet the tolerance within its "
                         "largest number of modes",
    "error_above_bound": "the error estimate of a fixed discretisation is above the bound "
                         "(solver.error_bound) or not finite",
    "unresolved": "the case needs more resolution than the caps on work and memory allow",
    "not_periodic": "the time-domain response near the train still changes from one load "
                    "period to the next by more than the error bound (the track keeps slipping), "
                    "or the passage is too short to hold its record of two load periods in its "
                    "second half",
    "at_rest": "v = 0: the bilinear track's solver needs a moving train",
    "not_converged": "the fixed point on the bilinear track's slip did not reach its tolerance "
                     "within its iterations (ratcheting that does not settle)",
    "no_periodic_state": "the bilinear track's periodic state in the moving frame was not found: "
                         "its fixed point on the slip did not settle within its iterations "
                         "(ratcheting that does not settle), or the slip reaches further from "
                         "the train than its grid may grow",
    "error_above_tolerance": "the RMS response's search over the train did not settle to the "
                             "study's tolerance",
    "contact_loss": "under the wheel–track law the varying axle force 2|F| reaches the static "
                    "axle load: the wheel would lift off, and the linear contact law (and so "
                    "every number) no longer holds",
}


#: What to change to get an answer, per status (the command line and the errors say it).
STATUS_ADVICE: dict[str, str] = {
    "supercritical": "give a speed below v_cr",
    "resonant": "give c > 0 (on the loaded/unloaded track, more damping c_L under the train)",
    "no_decay": "use the closed form (limiting absorption), or give c > 0",
    "period_too_short": "give a period longer than the train",
    "tolerance_not_met": "give a larger tolerance",
    "error_above_bound": "give a longer period or more modes, a finer grid, or let the "
                         "spectral solver choose them",
    "unresolved": "give a looser tolerance, or a case of fewer wavelengths per train "
                  "(a longer L_s, a coarser grid)",
    "not_periodic": "give a longer travel, or more damping",
    "at_rest": "give a speed > 0",
    "error_above_tolerance": "give a larger tolerance",
    "not_converged": "give a coarser grid step, or more damping",
    "no_periodic_state": "give more damping, or solve it as a passage (nonlinear_method "
                         "time_domain) to see how it builds up",
    "contact_loss": "give a smaller imperfection amplitude s₀ (a smoother profile), or a speed or "
                    "L_s away from the wheel–track resonance",
}

#: The command line's exit code per status: 0 for 'ok', 2 for input it refuses, one code of
#: its own for every other status (fixed: scripts may test them).
STATUS_EXIT_CODES: dict[str, int] = {
    "ok": 0, "supercritical": 10, "resonant": 11, "no_decay": 12, "period_too_short": 13,
    "tolerance_not_met": 14, "error_above_bound": 15, "unresolved": 16, "not_periodic": 17,
    "at_rest": 18, "error_above_tolerance": 19, "not_converged": 20, "contact_loss": 21,
    "no_periodic_state": 22,
}


class CaseStatusError(ValueError):
    """A single case has no answer: its status (a key of :data:`STATUSES`) is not 'ok'.

    Attributes
    ----------
    status : str
        The case's status.
    """

    def __init__(self, status: str, message: str | None = None):
        super().__init__(message or f"{STATUSES[status]}; {STATUS_ADVICE[status]}")
        self.status = status
