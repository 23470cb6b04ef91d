"""The solver of the bilinear track (UIC 774-3), one case at a time.

The constant load θ₀ alone has a steady state in the moving frame
(:func:`longtrack.solvers.bilinear.bilinear_steady_state`).  The load θ₀ + Δθ cos ωt has a
periodic one there (``nonlinear_method`` 'periodic', the default:
:func:`longtrack.solvers.periodic_chain.solve_periodic`, at ``phases`` on as many material lines as
it needs, against half the phases and half the lines, whose largest change is the
``grid_change``; ``fixed_point_residual`` what its fixed point on the slip left), or the
train is run over the track in the fixed frame (:func:`longtrack.solvers.timedomain.
integrate_passage`, 'time_domain', the independent reference) for ``travel`` metres and the
response near it recorded over its last two load periods; the rest of this docstring is
about the passage.  The resistance is r_max = k·u₀ outside the train and
k_L·u₀ under it (the case's ``elastic_limit`` u₀).  The load is spread over the train or on
its axles, in phase or each axle at its own phase
(:data:`~longtrack.solvers.options.LOADS_IN_TIME`).

Every number is computed on three grids (dx, 1.5·dx, 2·dx): twice the fine grid's
first-order error as either coarser grid tells it is the ``grid_change`` estimate (a bound:
the rail force peaks at the kink of the train's ends, where the passage's sampled maximum
converges like dx, not monotonically, so that two grids can agree by chance); under
axle loads the displacement's also holds how far a peak at an axle between grid points can lie
above the sampled one.
``period_change`` says how much max|u| still changed from the last load period but one to the
last, ``travel_change`` how much from the same record half-way through the travel to the last
(both 0 for the constant load's steady state): on a slipping track the slip builds up over
hundreds of periods, which consecutive periods cannot show.  ``reflection_estimate`` bounds
the echo of the passage's ends (the fixed ends', known before it runs; on a lightly damped
track, through absorbing layers, also the layers' own, measured: :mod:`longtrack.solvers.
passage`), ``creep_error_estimate`` the creep still to come.  A row is 'ok' only while every
estimate is within ``solver.error_bound`` ('error_above_bound', or 'not_periodic' where a
period, travel or creep change is over it).
"""

from __future__ import annotations

import logging
import math
import time

import numpy as np

from longtrack.core.cases import Cases
from longtrack.core.resistance import Bilinear
from longtrack.core.solution import SUMMARY_FIELDS
from longtrack.core.statuses import (
    REASON_LOGGER,
    STATUS_AT_REST,
    STATUS_ERROR_ABOVE_BOUND,
    STATUS_NO_DECAY,
    STATUS_NO_PERIODIC_STATE,
    STATUS_NOT_CONVERGED,
    STATUS_NOT_PERIODIC,
    STATUS_OK,
    STATUS_RESONANT,
    STATUS_SUPERCRITICAL,
    STATUS_UNRESOLVED,
)
from longtrack.loads.shapes import LoadDistribution
from longtrack.solvers.base import SingleCase, Solver
from longtrack.solvers.options import (
    LOADS_IN_TIME,
    NonlinearOptions,
)

# The heavy parts (Numba's marches, SciPy's banded solver) are imported where they are called,
# so that importing this module (the command line, the config check) loads neither.

__all__ = ["NonlinearSolver", "summarise_nonlinear", "NONLINEAR_ESTIMATES", "varies",
           "track_resistances"]

#: The estimate columns (relative unless a unit is given in :attr:`NonlinearSolver.units`).
NONLINEAR_ESTIMATES = ("error_estimate", "force_error_estimate", "grid_change", "period_change",
                       "travel_change", "reflection_estimate", "residual_creep",
                       "creep_error_estimate", "fixed_point_residual", "fixed_point_iterations",
                       "smallest_pivot", "margin_change")
_LOG = logging.getLogger(__name__)
_REASONS = logging.getLogger(REASON_LOGGER)
#: Grid of the moving-frame steady state [m] (its coarse twin has twice the spacing).
_STEADY_STEP = 0.25
def varies(cases: Cases) -> np.ndarray:
    """Which cases have a varying load (Δθ ≠ 0 and ω ≠ 0): those run in the time domain; the
    rest are the constant load's steady state."""
    return (cases.dtheta != 0) & (cases.omega != 0)


def track_resistances(case: Cases) -> tuple[Bilinear, Bilinear]:
    """The bilinear resistance of one case outside and under the train: r_max = k·u₀ and
    k_L·u₀ [N/m] at its elastic limit u₀ (the one place r_max is made from a case)."""
    limit = float(case.elastic_limit[0])
    return (Bilinear(float(case.foundation_stiffness[0]) * limit, limit),
            Bilinear(float(case.loaded_stiffness[0]) * limit, limit))


def _steady(case: Cases, load: LoadDistribution, step: float):
    """The constant load's moving-frame steady state on a grid of *step* [m]."""
    from longtrack.solvers.bilinear import bilinear_steady_state
    from longtrack.solvers.timedomain import time_domain_axles

    unloaded, loaded = track_resistances(case)
    positions, _, _ = time_domain_axles(load, case)
    return bilinear_steady_state(
        axial_stiffness=float(case.axial_stiffness[0]), mass=float(case.mass_per_length[0]),
        speed=float(case.speed[0]), damping=float(case.foundation_damping[0]),
        loaded_damping=float(case.loaded_damping[0]),
        half_length=float(case.half_length[0]), load=float(case.theta0[0]),
        unloaded=unloaded, loaded=loaded, step=step,
        axles=tuple(positions) if positions.size else None)


def _steady_summary(state) -> dict:
    """The summary fields of a steady state (the load is constant: nothing oscillates)."""
    u, force = np.abs(state.displacement), state.rail_force
    at_u, at_force = int(np.argmax(u)), int(np.argmax(np.abs(force)))
    return {"u_static_max": u[at_u], "u_dyn_amp_max": 0.0, "u_total_max": u[at_u],
            "xi_at_max": state.xi[at_u], "N_static_max": abs(force[at_force]),
            "N_total_max": abs(force[at_force]), "xi_at_N_max": state.xi[at_force],
            "N_tension_max": max(float(force.max()), 0.0),
            "N_compression_max": max(float(-force.min()), 0.0),
            "residual_creep": state.residual_creep}


def _passage_summary(result, static: dict) -> dict:
    """The summary fields of a passage; the constant-load ones from the steady state."""
    return {"u_static_max": static["u_static_max"], "u_dyn_amp_max": result.u_dyn_amp_max,
            "u_total_max": result.u_total_max, "xi_at_max": result.xi_at_max,
            "N_static_max": static["N_static_max"], "N_total_max": result.N_total_max,
            "xi_at_N_max": result.xi_at_N_max, "N_tension_max": result.N_tension_max,
            "N_compression_max": result.N_compression_max,
            "residual_creep": result.residual_creep}


def _periodic_summary(state, static: dict) -> dict:
    """The summary fields of a periodic state; the constant-load ones from the steady state."""
    return {"u_static_max": static["u_static_max"], "N_static_max": static["N_static_max"],
            **{name: getattr(state, name) for name in (
                "u_dyn_amp_max", "u_total_max", "xi_at_max", "N_total_max", "xi_at_N_max",
                "N_tension_max", "N_compression_max", "residual_creep")}}


def _sampling(case: Cases, values: dict, step: float, dx: float) -> float:
    """Under axle loads u peaks at a kink (an axle) that need not be a grid point, on both
    grids alike: the nearest point is within half a spacing of it, so the sampled maximum is
    short by at most ½·spacing·max|u′| = ½·spacing·max|N|/EA (relative to the maximum)."""
    ea = float(case.axial_stiffness[0])
    return max(0.5 * spacing * force / ea / displacement
               for spacing, force, displacement in (
                   (step, values["N_static_max"], values["u_static_max"]),
                   (dx, values["N_total_max"], values["u_total_max"])))


def _farthest(fine: dict, others: list[dict]) -> dict:
    """Each value of the states that differ from *fine* in one resolution each, the one
    farthest from *fine*'s (so the estimate is the largest change any resolution makes)."""
    return {name: max((other[name] for other in others), key=lambda value: abs(value - fine[name]))
            for name in fine}


def _change(fine: float, middle: float, coarse: float) -> float:
    """Twice the first-order error of the fine grid's value as two grid pairs tell it,
    dx against 2·dx (|f − c|) and against 1.5·dx (2·|f − m|): a maximum sampled on cells that
    move past the kinks of the train's ends converges like dx but not monotonically, so one
    pair can agree by chance (the Fig. 2 case at dx = 0.5 m: a rail-force change of 5e-5
    from 1 m to 0.5 m against a true error of 2.4e-3)."""
    change = max(abs(fine - coarse), 2 * abs(fine - middle))
    return 2 * change / fine if fine > 0 else 2 * change


def _solve_one(case: Cases, load: LoadDistribution, options: NonlinearOptions
               ) -> tuple[str, dict]:
    """(status, values) of one case whose own status is 'ok'."""
    from longtrack.solvers.bilinear import MAX_POINTS, steady_points
    from longtrack.solvers.passage import solve_passages
    from longtrack.solvers.periodic_chain import (
        TOO_LONG,
        WIDER,
        largest_change,
        solve_periodic,
        with_wider_margins,
    )
    from longtrack.solvers.periodic_track import SingularHarmonics
    from longtrack.solvers.timedomain import time_domain_axles

    if steady_points(float(case.half_length[0]), _STEADY_STEP) > MAX_POINTS:
        return STATUS_UNRESOLVED, {}
    states = [_steady(case, load, step) for step in (_STEADY_STEP, 2 * _STEADY_STEP)]
    if any(state.status != STATUS_OK for state in states):
        return STATUS_NOT_CONVERGED, {}
    static = [_steady_summary(state) for state in states]
    step = states[0].xi[1] - states[0].xi[0]
    residual = max(state.residual for state in states)
    iterations = max(state.iterations for state in states)
    pivot = math.nan  # only the periodic state solves harmonic systems
    margin = 0.0  # nor has margins of its own
    sampled = None
    varying = bool(varies(case)[0])
    passage = varying and options.nonlinear_method == "time_domain"
    if not varying:
        fine, coarse, period_change, travel_change, reflection = (static[0], static[1], 0.0,
                                                                  0.0, 0.0)
        middle = fine  # the steady state converges smoothly: two grids tell
        creep_error = 0.0  # the steady state's creep is that of its own grid
    elif options.nonlinear_method == "periodic":
        if not float(case.foundation_damping[0]) > 0:  # no decaying waves for its ends
            return STATUS_NO_DECAY, {}
        unloaded, loaded = track_resistances(case)
        try:
            # the lines double while the estimate they give (twice a change) is over the bound
            reason, periodic, coarser = solve_periodic(case, load, unloaded, loaded,
                                                       options.phases,
                                                       lines_change=options.error_bound / 2)
            wide = None if reason is not None else with_wider_margins(
                case, load, unloaded, loaded, periodic, options.phases)
        except SingularHarmonics as singular:  # a harmonic at a resonance of the discrete track
            _LOG.info("nonlinear: no periodic state: %s", singular)
            return STATUS_RESONANT, {"smallest_pivot": singular.smallest_pivot}
        if reason is not None:
            _LOG.info("nonlinear: no periodic state: %s", reason)
            return (STATUS_NO_PERIODIC_STATE if reason in (STATUS_NOT_CONVERGED, "slip_reach",
                                                           TOO_LONG)
                    else STATUS_UNRESOLVED), {}
        if wide is None:
            _REASONS.info("the periodic state on margins %d times as wide, its margins' "
                          "estimate, would exceed the memory cap", WIDER)
            return STATUS_UNRESOLVED, {}
        if wide.status != STATUS_OK:
            _REASONS.info("the periodic state's fixed point on the slip settled on its own "
                          "margins but not on margins %d times as wide (its margins' "
                          "estimate): residual %.1e of max|u| after %d evaluations", WIDER,
                          wide.residual, wide.iterations)
            return STATUS_NO_PERIODIC_STATE, {}
        narrow = _periodic_summary(periodic, static[0])
        coarse = _farthest(narrow, [_periodic_summary(state, static[1]) for state in coarser])
        # The answer is on the widest grid; against the states at half its phases and at half
        # its lines (or both at once), the grid's and the lines' errors, and the margins'.
        fine = _periodic_summary(wide, static[0])
        margin = largest_change(wide, (periodic,))  # the margins' share
        middle, period_change, travel_change, reflection = fine, 0.0, 0.0, 0.0
        solved = (periodic, *coarser, wide)
        residual = max(residual, *(state.residual for state in solved))
        iterations = max(iterations, *(state.iterations for state in solved))
        pivot = min(state.smallest_pivot for state in solved)
        creep_error = max(_change(narrow["residual_creep"], narrow["residual_creep"],
                                  coarse["residual_creep"]), margin)
        dx = float(periodic.xi[1] - periodic.xi[0])
        sampled = (wide.sampling, wide.force_sampling)
    elif options.nonlinear_method == "time_domain":
        unloaded, loaded = track_resistances(case)
        outcome = solve_passages(case, load, options, unloaded, loaded)
        if isinstance(outcome, tuple):
            return outcome
        dx = options.grid_spacing
        fine, middle, coarse = (_passage_summary(result, part) for result, part in
                                zip(outcome.results, (static[0], static[0], static[1]),
                                    strict=True))
        period_change = outcome.results[0].period_change
        travel_change = outcome.results[0].travel_change
        reflection = outcome.reflection
        # Twice the change of the slip along the track behind the train (the creep read at
        # the window's rear end falls short where the response was still building up there:
        # the default study's peak row, 4.1 mm after 500 m of travel, 5.2 mm after 1000 m),
        # or what the response still changed over the travel's second half (#31: at c = 3000
        # the first was 0.21 % and the creep 0.27 % short of the passage settled), or what a
        # longer absorbing layer changed it by.
        creep_error = max(2 * outcome.results[0].creep_change, travel_change,
                          outcome.layer_creep)
    grid_u = max(_change(fine[name], middle[name], coarse[name])
                 for name in ("u_static_max", "u_total_max", "u_dyn_amp_max"))
    if time_domain_axles(load, case)[0].size:
        grid_u = max(grid_u, _sampling(case, fine, step, dx if varying else step))
    if sampled is not None:  # the periodic state's maxima between its nodes and phases
        grid_u = max(grid_u, sampled[0], margin)
    grid_force = max(_change(fine[name], middle[name], coarse[name])
                     for name in ("N_static_max", "N_total_max", "N_tension_max",
                                  "N_compression_max"))
    if sampled is not None:
        grid_force = max(grid_force, sampled[1], margin)
    unsettled = max(period_change, travel_change)
    values = {**fine, "grid_change": max(grid_u, grid_force), "period_change": period_change,
              "travel_change": travel_change, "reflection_estimate": reflection,
              "creep_error_estimate": creep_error, "fixed_point_residual": residual,
              "fixed_point_iterations": iterations, "smallest_pivot": pivot,
              "margin_change": margin,
              "error_estimate": max(grid_u, unsettled, reflection),
              "force_error_estimate": max(grid_force, unsettled, reflection)}
    if not (values["error_estimate"] <= options.error_bound
            and values["force_error_estimate"] <= options.error_bound
            and creep_error <= options.error_bound):
        status = (STATUS_NOT_PERIODIC if passage and max(unsettled, creep_error)
                  > options.error_bound else STATUS_ERROR_ABOVE_BOUND)
        return status, {name: values[name] for name in NONLINEAR_ESTIMATES
                        if name != "residual_creep"}
    return STATUS_OK, values


def summarise_nonlinear(cases: Cases, load: LoadDistribution, options: NonlinearOptions) -> dict:
    """Summary scalars of every case on the bilinear track (see the module docstring).

    Returns the :data:`~longtrack.core.solution.SUMMARY_FIELDS` (NaN where the status is not
    'ok'), :data:`NONLINEAR_ESTIMATES` (the residual creep u(−∞) [m] among them) and
    ``status``.  Each case is logged (``logging``, INFO: a job's log file) with its
    status and time, since one takes seconds.
    """
    from longtrack.solvers.timedomain import time_domain_axles

    if len(cases):
        time_domain_axles(load, cases.subset([0]))  # a load the passage cannot take: an error
    out = {name: np.full(len(cases), np.nan) for name in (*SUMMARY_FIELDS, *NONLINEAR_ESTIMATES)}
    status = cases.status()
    moving = cases.speed > 0
    for index in np.flatnonzero((status == STATUS_OK) & moving):
        start = time.perf_counter()
        status[index], values = _solve_one(cases.subset([index]), load, options)
        for name, value in values.items():
            out[name][index] = value
        _LOG.info("nonlinear: case %d of %d, %s, %.1f s", index + 1, len(cases), status[index],
                  time.perf_counter() - start)
    status[(status == STATUS_OK) & ~moving] = STATUS_AT_REST
    out["status"] = status
    return out


class NonlinearSolver(Solver):
    """The bilinear track: the constant load's moving-frame steady state, and the varying
    load's passage in the time domain."""

    name = "nonlinear"
    description = ("the bilinear track: moving-frame steady state (constant load), its "
                   "periodic state in the moving frame or a passage in the time domain "
                   "(varying load)")
    Options = NonlinearOptions
    statuses = (STATUS_SUPERCRITICAL, STATUS_RESONANT, STATUS_AT_REST, STATUS_UNRESOLVED,
                STATUS_NOT_CONVERGED, STATUS_ERROR_ABOVE_BOUND, STATUS_NOT_PERIODIC,
                STATUS_NO_PERIODIC_STATE, STATUS_NO_DECAY)
    foundations = ("bilinear",)
    loads = LOADS_IN_TIME
    estimates = NONLINEAR_ESTIMATES
    units = {"residual_creep": "m", "fixed_point_iterations": "count"}

    def solve_batch(self, cases: Cases, load: LoadDistribution, options: NonlinearOptions
                    ) -> dict:
        return summarise_nonlinear(cases, load, options)

    def single(self, cases: Cases, load: LoadDistribution, xi, options: NonlinearOptions
               ) -> SingleCase:
        raise ValueError("the nonlinear solver gives summaries only (no profiles)")
