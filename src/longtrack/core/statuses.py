"""Every status a case can have, in one table (:data:`STATUS_TABLE`): each a :class:`Status`
with its name, what it means, what to change to get an answer and the command line's exit
code.  Only 'ok' rows carry numbers; every other status comes with NaN numbers and says why.
:data:`STATUSES`, :data:`STATUS_ADVICE` and :data:`STATUS_EXIT_CODES` are views of the table."""

from __future__ import annotations

from dataclasses import dataclass
from types import MappingProxyType

from longtrack.core.registry import Registry

__all__ = ["Status", "STATUS_TABLE", "STATUS_OK", "STATUS_SUPERCRITICAL", "STATUS_RESONANT",
           "STATUS_UNRESOLVED", "STATUS_NO_DECAY", "STATUS_PERIOD_TOO_SHORT",
           "STATUS_TOLERANCE_NOT_MET", "STATUS_ERROR_ABOVE_BOUND", "STATUS_NOT_PERIODIC",
           "STATUS_AT_REST", "STATUS_NOT_CONVERGED", "STATUS_CONTACT_LOSS",
           "STATUS_NO_PERIODIC_STATE", "STATUS_ERROR_ABOVE_TOLERANCE", "STATUSES",
           "STATUS_ADVICE", "STATUS_EXIT_CODES", "CaseStatusError", "SupercriticalSpeedError",
           "ResonanceError", "NoDecayError", "status_error", "REASON_LOGGER"]


#: Each status's name, for the code that sets or tests it.
STATUS_OK = "ok"
STATUS_SUPERCRITICAL = "supercritical"
STATUS_RESONANT = "resonant"
STATUS_NO_DECAY = "no_decay"
STATUS_PERIOD_TOO_SHORT = "period_too_short"
STATUS_TOLERANCE_NOT_MET = "tolerance_not_met"
STATUS_ERROR_ABOVE_BOUND = "error_above_bound"
STATUS_UNRESOLVED = "unresolved"
STATUS_NOT_PERIODIC = "not_periodic"
STATUS_AT_REST = "at_rest"
STATUS_ERROR_ABOVE_TOLERANCE = "error_above_tolerance"
STATUS_NOT_CONVERGED = "not_converged"
STATUS_CONTACT_LOSS = "contact_loss"
STATUS_NO_PERIODIC_STATE = "no_periodic_state"

#: The logger on which a solver says, in one message, why a case got the status it got where a
#: status has several causes (which of no_periodic_state's, with its numbers): a job's log
#: holds it, and the command line's one line quotes it (:mod:`longtrack.cli.solve`).
REASON_LOGGER = "longtrack.reasons"


@dataclass(frozen=True)
class Status:
    """One status.

    Attributes
    ----------
    name : str
        As the tables and the JSON carry it.
    meaning : str
        What it means.
    advice : str
        What to change to get an answer ('' for 'ok').
    exit_code : int
        The command line's exit code: 0 for 'ok', one of its own for every other status
        (fixed: scripts may test them; 2 is the command line's refusal of its input).
    """

    name: str
    meaning: str
    advice: str
    exit_code: int


def _table(*statuses: Status) -> Registry[Status]:
    codes = [status.exit_code for status in statuses]
    if len(set(codes)) != len(codes) or 2 in codes:
        raise ValueError(f"every status needs an exit code of its own, not 2: {codes}")
    return Registry("status", {status.name: status for status in statuses})


#: Every status a case can have, one row each.
STATUS_TABLE: Registry[Status] = _table(
    Status(STATUS_OK,
           "every number meets its tolerance (or, for a fixed discretisation, its error bound)",
           "", 0),
    Status(STATUS_SUPERCRITICAL,
           "v ≥ v_cr = √(EA/m): no steady state exists (eq. 7)",
           "give a speed below v_cr", 10),
    Status(STATUS_RESONANT,
           "undamped and loaded exactly at the moving cut-off: the response is unbounded; or, on "
           "the loaded/unloaded track, the stretch under the train so lightly damped at its own "
           "cut-off that the closed form's matching cannot resolve it (cancellation_estimate above"
           " 1e-6); or, on the bilinear track, a time harmonic of the periodic state at a "
           "resonance of the discrete track (a harmonic system's smallest_pivot below 1e-10 of its"
           " diagonal)",
           "give c > 0 (on the loaded/unloaded track, more damping c_L under the train)", 11),
    Status(STATUS_NO_DECAY,
           "undamped above cut-off: the radiated waves never decay, which a periodic method cannot"
           " represent",
           "use the closed form (limiting absorption), or give c > 0", 12),
    Status(STATUS_PERIOD_TOO_SHORT,
           "a fixed period not longer than the train",
           "give a period longer than the train", 13),
    Status(STATUS_TOLERANCE_NOT_MET,
           "the automatic discretisation cannot meet the tolerance within its largest number of "
           "modes",
           "give a larger tolerance", 14),
    Status(STATUS_ERROR_ABOVE_BOUND,
           "the error estimate of a fixed discretisation is above the bound (solver.error_bound) "
           "or not finite",
           "give a longer period or more modes, a finer grid, or let the spectral solver choose "
           "them", 15),
    Status(STATUS_UNRESOLVED,
           "the case needs more resolution than the caps on work and memory allow",
           "give a looser tolerance, or a case of fewer wavelengths per train (a longer L_s, a "
           "coarser grid)", 16),
    Status(STATUS_NOT_PERIODIC,
           "the time-domain response near the train still changes from one load period to the next"
           " by more than the error bound (the track keeps slipping), or the passage is too short "
           "to hold its record of two load periods in its second half",
           "give a longer travel, or more damping", 17),
    Status(STATUS_AT_REST,
           "v = 0: the bilinear track's solver and the two-layer track's closed form need a "
           "moving train",
           "give a speed > 0", 18),
    Status(STATUS_ERROR_ABOVE_TOLERANCE,
           "the RMS response's search over the train did not settle to the study's tolerance",
           "give a larger tolerance", 19),
    Status(STATUS_NOT_CONVERGED,
           "the fixed point on the bilinear track's slip did not reach its tolerance within its "
           "iterations (ratcheting that does not settle)",
           "give a coarser grid step, or more damping", 20),
    Status(STATUS_CONTACT_LOSS,
           "under the wheel–track law the varying axle force 2|F| reaches the static axle load: "
           "the wheel would lift off, and the linear contact law (and so every number) no longer "
           "holds",
           "give a smaller imperfection amplitude s₀ (a smoother profile), or a speed or L_s away "
           "from the wheel–track resonance", 21),
    Status(STATUS_NO_PERIODIC_STATE,
           "the bilinear track's periodic state in the moving frame was not found: its fixed point"
           " on the slip did not settle within its iterations, even by continuation in the varying"
           " load (ratcheting that does not settle), or the slip reaches further from the train "
           "than its grid may grow, or the imperfection is so long that the harmonics its slip "
           "needs (to a quarter beyond the track's own frequency √(k/m)) take more "
           "material lines than it may hold",
           "give more damping, or solve it as a passage (nonlinear_method time_domain) to see how "
           "it builds up", 22),
)

#: Views of :data:`STATUS_TABLE`: name → meaning, advice (every status but 'ok'), exit code.
STATUSES = MappingProxyType({name: status.meaning for name, status in STATUS_TABLE.items()})
STATUS_ADVICE = MappingProxyType({name: status.advice for name, status in STATUS_TABLE.items()
                                  if status.advice})
STATUS_EXIT_CODES = MappingProxyType({name: status.exit_code
                                      for name, status in STATUS_TABLE.items()})


class CaseStatusError(ValueError):
    """A single case has no answer: its status (a name of :data:`STATUS_TABLE`) is not 'ok'.

    Attributes
    ----------
    status : str
        The case's status.
    """

    def __init__(self, status: str, message: str | None = None):
        entry = STATUS_TABLE[status]
        super().__init__(message or f"{entry.meaning}; {entry.advice}")
        self.status = status


class SupercriticalSpeedError(CaseStatusError):
    """v ≥ v_cr = √(EA/m): no steady state exists (eq. 7)."""

    def __init__(self, message: str | None = None):
        super().__init__(STATUS_SUPERCRITICAL, message)


class ResonanceError(CaseStatusError):
    """Undamped track with ω exactly at the moving cut-off: the response is unbounded."""

    def __init__(self, message: str | None = None):
        super().__init__(STATUS_RESONANT, message)


class NoDecayError(CaseStatusError):
    """The response does not decay away from the train (c = 0 above cut-off): no period is long
    enough for a periodic method; use the closed form (limiting absorption)."""

    def __init__(self, message: str | None = None):
        super().__init__(STATUS_NO_DECAY, message)


#: The statuses with an exception of their own (the others raise CaseStatusError).
_STATUS_ERRORS = MappingProxyType({error("").status: error for error in (
    SupercriticalSpeedError, ResonanceError, NoDecayError)})


def status_error(status: str, message: str | None = None) -> CaseStatusError:
    """The exception of a single case of *status* (not 'ok'): its own class where it has one,
    CaseStatusError otherwise, with *message* (or the status's meaning and advice)."""
    error = _STATUS_ERRORS.get(status)
    return error(message) if error is not None else CaseStatusError(status, message)
