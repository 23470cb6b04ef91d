"""The chain of resolutions that gives the bilinear track's periodic state
(:func:`longtrack.solvers.periodic.periodic_state`) its answer and its estimate: levels of
twice the samples and lines, margins grown where the slip reaches, the lines a long imperfection
needs, continuation in Δθ where a fixed point fails, and the answer on wider margins.
"""

from __future__ import annotations

import dataclasses
import logging
import math

from longtrack.core.cases import Cases
from longtrack.core.resistance import Bilinear
from longtrack.core.statuses import REASON_LOGGER, STATUS_NOT_CONVERGED, STATUS_OK
from longtrack.loads.shapes import LoadDistribution
from longtrack.solvers.periodic import PeriodicState, periodic_state
from longtrack.solvers.periodic_grid import (
    FEWEST_LINES,
    FIRST_MARGIN,
    MAX_LINES,
    SUBSTEPS,
    PeriodicResolution,
    finest_lines,
    lines_problem,
    periodic_problem,
)

__all__ = ["solve_periodic", "with_wider_margins", "largest_change", "TOO_LONG", "MAX_MARGIN",
           "WIDER", "CONTINUATION", "LINES_CHANGE", "ESTIMATED"]

#: The chain of resolutions starts at this many samples per period.
_FIRST_PHASES = 16
#: Largest margin ahead of or behind the train the grid may grow to [m].
MAX_MARGIN = 1600.0
#: How many times further the answer's grid reaches than the chain's (:func:`with_wider_margins`).
WIDER = 4
#: The varying load's fractions a level steps through where its fixed point fails from the
#: level below: each solved from the one before (continuation in Δθ).
CONTINUATION = (0.25, 0.5, 0.75, 1.0)
#: The maxima and the creep whose changes between resolutions are the state's estimates.
ESTIMATED = ("u_total_max", "u_dyn_amp_max", "N_total_max", "N_tension_max",
             "N_compression_max", "residual_creep")
#: The reason given where the case needs more lines than MAX_LINES (:func:`lines_problem`).
TOO_LONG = "too_long"
#: The finest level's largest change from the one below beyond which the lines double, by
#: default: half the nonlinear solver's default error bound (its estimates are twice a change).
LINES_CHANGE = 0.05
_LOG = logging.getLogger(__name__)
_REASONS = logging.getLogger(REASON_LOGGER)


def _continued(case: Cases, load: LoadDistribution, unloaded: Bilinear, loaded: Bilinear,
               resolution: PeriodicResolution, initial) -> PeriodicState:
    """The periodic state at *resolution* from *initial*; where its fixed point does not settle
    (the Fig. 2 peak with c = 3000 N·s/m² diverged at its first level), from the state of
    each fraction of Δθ in :data:`CONTINUATION` in turn, the last the case itself."""
    state = periodic_state(case, load, unloaded, loaded, resolution, initial=initial)
    for fraction in CONTINUATION if state.status != STATUS_OK else ():
        part = dataclasses.replace(case, dtheta=case.dtheta * fraction)
        state = periodic_state(part, load, unloaded, loaded, resolution, initial=initial)
        if state.status != STATUS_OK:
            break
        initial = state
    return state


def _level(case: Cases, load: LoadDistribution, unloaded: Bilinear, loaded: Bilinear,
           count: int, lines: int, margins: tuple[float, float], initial):
    """The periodic state at *count* phases and *lines* lines from *initial*, on a grid whose
    margins (behind, ahead) [m] double (up to :data:`MAX_MARGIN`), each solve from the last,
    while a material point slips in the outer half of either: (reason or None, state,
    margins, why: the reason in a sentence with its numbers, or None)."""
    half = float(case.half_length[0])
    behind, ahead = margins
    while True:
        resolution = PeriodicResolution(count // SUBSTEPS, lines, ahead=ahead, behind=behind,
                                        substeps=SUBSTEPS)
        problem = periodic_problem(case, resolution)
        if problem is not None:
            return problem, None, margins, problem
        state = _continued(case, load, unloaded, loaded, resolution, initial)
        if state.status != STATUS_OK:
            return STATUS_NOT_CONVERGED, None, margins, (
                f"the periodic state's fixed point on the slip did not settle at {count} "
                f"phases, {lines} lines, margins {behind:g} m behind and {ahead:g} m ahead, "
                f"even by continuation in the varying load: residual {state.residual:.1e} of "
                f"max|u| after {state.iterations} evaluations")
        rear, front = state.slip_reach
        grow_behind = rear < -half - behind / 2
        grow_ahead = front > half + ahead / 2
        if not (grow_behind or grow_ahead):
            return None, state, (behind, ahead), None
        if max(ahead, behind) >= MAX_MARGIN:
            reach = [text for grows, text in (
                (grow_behind, f"{-half - rear:.0f} m behind the train's rear end"),
                (grow_ahead, f"{front - half:.0f} m ahead of its front")) if grows]
            return "slip_reach", None, margins, (
                f"the slip reaches {' and '.join(reach)}, in the outer half of margins of "
                f"{behind:g} m behind and {ahead:g} m ahead, as far as the periodic state's "
                f"grid may grow ({MAX_MARGIN:g} m)")
        behind, ahead = (2 * behind if grow_behind else behind,
                         2 * ahead if grow_ahead else ahead)
        initial = state


def largest_change(fine: PeriodicState, others) -> float:
    """The largest relative change of the maxima and the creep (:data:`ESTIMATED`) from *fine*
    to any of *others* (0 where both are 0)."""
    return max(abs(getattr(fine, name) - getattr(other, name))
               / max(abs(getattr(fine, name)), abs(getattr(other, name)), 1e-300)
               for other in others for name in ESTIMATED)


def solve_periodic(case: Cases, load: LoadDistribution, unloaded: Bilinear, loaded: Bilinear,
                   phases: int, margin: float = FIRST_MARGIN,
                   lines_change: float = LINES_CHANGE):
    """The periodic state of one case at *phases* samples per load period of each material
    line's history (phases/:data:`SUBSTEPS` grid points per L_s) on as many material lines as
    it needs, and the states that differ from it in one resolution each, for its estimate:
    (reason or None, fine, coarser).

    Solved up a chain of resolutions from 16 samples (each level twice the samples and the
    lines of the one below, the finest :func:`finest_lines`), each starting from the one below
    (one march over its displacement), on a grid reaching *margin* [m] ahead of and behind the
    train at first (grown by :func:`_level`); a level whose fixed point fails is reached by
    continuation in Δθ (:func:`_continued`).  Where the finest and the level below (then the
    state on half its lines) differ by more than *lines_change*, the lines double (up
    to :data:`MAX_LINES`, while their fixed points settle) at *phases* and at half of them,
    so that *coarser* is then the state on half the lines and the state at half the phases,
    each otherwise the answer's resolution (at L_s = 2 m, Δθ = r_max, 16 lines against 8
    differ by 13 %, 32 against 16 by 1.4 %).

    The reason is why no state was found ('not_converged', 'slip_reach', :data:`TOO_LONG`, or
    the memory cap's message, checked before anything is allocated), with fine and coarser
    None; a singular harmonic system raises
    :class:`~longtrack.solvers.periodic_track.SingularHarmonics`.
    """
    too_long = lines_problem(case)
    if too_long is not None:
        _REASONS.info("%s", too_long)
        return TOO_LONG, None, None
    finest = finest_lines(case)
    margins = (margin, margin)
    levels, state = [], None
    top = int(math.log2(phases // _FIRST_PHASES))
    for level in range(top + 1):
        lines = max(FEWEST_LINES, finest >> (top - level))
        reason, state, margins, why = _level(case, load, unloaded, loaded,
                                             _FIRST_PHASES * 2**level, lines, margins, state)
        if reason is not None:
            _REASONS.info("%s", why)
            return reason, None, None
        levels.append(state)
    fine, coarser = levels[-1], (levels[-2],)
    # coarser[0]: the level below (half the phases and lines), then the state on half the lines
    while largest_change(fine, coarser[:1]) > lines_change and 2 * fine.lines <= MAX_LINES:
        reason, finer, margins, why = _level(case, load, unloaded, loaded, phases,
                                             2 * fine.lines, margins, fine)
        if reason is None:
            reason, half_phases, margins, why = _level(case, load, unloaded, loaded, phases // 2,
                                                       2 * fine.lines, margins, coarser[-1])
        if reason is not None:  # the answer stays on the lines it has, judged by its estimate
            _LOG.info("periodic state: not solved on %d lines (%s): the answer is on %d",
                      2 * fine.lines, why, fine.lines)
            break
        fine, coarser = finer, (fine, half_phases)
    return None, fine, coarser


def with_wider_margins(case: Cases, load: LoadDistribution, unloaded: Bilinear,
                       loaded: Bilinear, fine: PeriodicState, phases: int
                       ) -> PeriodicState | None:
    """*fine* (the answer of :func:`solve_periodic` at *phases*) solved again on a grid
    reaching :data:`WIDER` times as far ahead of and behind the train, from *fine*: the
    answer, and against *fine* the margins' share of its error (with the grid's alignment to
    the train's ends, which moves with the span).  They converge unevenly: at the Fig. 2 peak
    first margins of 50, 100, 200, 400 m give max|u| = 36.44, 36.54, 36.19, 36.20 mm, the slip
    far inside every one (the slowly decaying harmonics reach them), so one doubling could not
    tell.  None where that grid is beyond :data:`MAX_PERIODIC_BYTES`."""
    half = float(case.half_length[0])
    resolution = PeriodicResolution(phases // SUBSTEPS, fine.lines,
                                    ahead=WIDER * (fine.xi[-1] - half),
                                    behind=WIDER * (-half - fine.xi[0]), substeps=SUBSTEPS)
    if periodic_problem(case, resolution) is not None:
        return None  # beyond the memory cap: no estimate, so no answer
    return _continued(case, load, unloaded, loaded, resolution, fine)
