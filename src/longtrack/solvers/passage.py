"""The bilinear track's varying load as a passage in the time domain (``nonlinear_method``
'time_domain' of :mod:`longtrack.solvers.nonlinear`): how far its fixed ends lie and how they
absorb, its three grids, and the estimates of its row that are its own.

The waves the train sends out come back from the passage's fixed ends.  On the paper's damping
900 m of track beyond the train's start and end damp them on their way to within the error
bound (:func:`reflection_estimate`, known before the passage runs).  On a lighter-damped track
margins of 1500 m, and where those are not enough either their outer 1200 m absorb: their
damping rises with the depth into them (:func:`~longtrack.solvers.timedomain.layer_profile`)
as far as the round trip then damps the fixed ends' echo to half the bound
(:func:`passage_ends`).  A layer reflects a little itself,
where its damping changes: so the coarsest grid runs a second time with a layer twice as long
and half as steep, and twice the change that makes is the layer's own echo, in the row's
``reflection_estimate`` beside the fixed ends'.
"""

from __future__ import annotations

import logging
import math
from dataclasses import dataclass

import numpy as np

from longtrack.core.cases import Cases
from longtrack.core.resistance import Bilinear
from longtrack.core.statuses import REASON_LOGGER, STATUS_NOT_PERIODIC, STATUS_UNRESOLVED
from longtrack.loads.shapes import LoadDistribution
from longtrack.solvers.options import LAYER_PROFILE_MEAN, RECORD_PERIODS, NonlinearOptions

__all__ = ["reflection_estimate", "passage_ends", "solve_passages", "Passages"]

_REASONS = logging.getLogger(REASON_LOGGER)
#: Track beyond the train's start and end of a passage [m] where that damps the ends' echoes
#: to the error bound.
_BEYOND = 900.0
#: On a lighter-damped track: the margins [m] and the absorbing layer in their outer part [m].
_ABSORBING = (1500.0, 1200.0)
#: The passage's grids in units of its dx: three, for the grid estimate.
_GRIDS = np.array([1.0, 1.5, 2.0])
#: What a passage's values are compared in, for the absorbing layer's own echo.
_COMPARED = ("u_total_max", "u_dyn_amp_max", "N_total_max", "N_tension_max",
             "N_compression_max")


def _closing(case: Cases) -> float:
    """m·(c_w + v) [kg/s]: the bar's mass per metre times the speed at which an echo and the
    train close, c_w = √(EA/m) the bar's wave speed."""
    ea, mass = float(case.axial_stiffness[0]), float(case.mass_per_length[0])
    return mass * (math.sqrt(ea / mass) + float(case.speed[0]))


def _echo_decay(case: Cases) -> float:
    """d = c/(m·(c_w + v)) [1/m]: the ends' echo R = e^{−d·margin} (reflection_estimate)."""
    damping = min(float(case.foundation_damping[0]), float(case.loaded_damping[0]))
    return damping / _closing(case)


def reflection_estimate(case: Cases, behind: float, ahead: float, layer: float = 0.0,
                        peak: float = 0.0) -> float:
    """How much of the response the waves reflected at the passage's fixed ends can add near
    the train, relative to it [–]: known before the passage runs.

    A wave leaving the train reaches an end at least *ahead* (or *behind*) metres away and
    comes back at most at the bar's speed c_w = √(EA/m) (the train closing at v), so it has
    been on its way at least t = 2·min(ahead, behind)/(c_w + v) and decays on the way like
    e^{−c t/(2m)} (c the lighter of the damping outside and under the train; dispersion only
    slows it, near the cut-off most).  Through an absorbing *layer* [m] whose damping rises to
    *peak* [N·s/m²] as (s/layer)², its mean ⅓·peak (:data:`~longtrack.solvers.options.
    LAYER_PROFILE_MEAN`), there and back, it decays by e^{−peak·layer/(3m(c_w + v))} more.
    Every later round trip takes as long again: R/(1 − R); infinite for an undamped track
    without a layer.  (What the layer itself reflects is measured, not known before:
    :func:`solve_passages`.)
    """
    exponent = (_echo_decay(case) * min(ahead, behind)
                + LAYER_PROFILE_MEAN * peak * layer / _closing(case))
    returned = math.exp(-exponent)
    return returned / (1 - returned) if returned < 1 else math.inf


def passage_ends(case: Cases, bound: float) -> tuple[float, float, float]:
    """(margin [m], absorbing layer [m], its peak damping [N·s/m²]) of a passage whose fixed
    ends' echoes stay within *bound*: 900 m and no layer where that is enough, else margins of
    1500 m (the Fig. 2 peak at c = 3000 N·s/m², 0.19 on 900 m, 0.048 on 1500 m) whose outer
    1200 m absorb where that is not enough either, as steeply as the round trip needs to damp
    the echo to half the bound (any lighter damping, none at all too)."""
    if reflection_estimate(case, _BEYOND, _BEYOND) <= bound:
        return _BEYOND, 0.0, 0.0
    margin, layer = _ABSORBING
    needed = math.log((2 + bound) / bound) - _echo_decay(case) * margin  # R/(1 − R) = bound/2
    if needed <= 0:  # the longer margins alone damp the echo enough
        return margin, 0.0, 0.0
    # (a part in 10⁶ more, so that rounding cannot leave the estimate a hair above it)
    return margin, layer, _closing(case) * needed / (LAYER_PROFILE_MEAN * layer) * (1 + 1e-6)


def _relative_change(value: float, other: float) -> float:
    return abs(value - other) / abs(value) if value != 0 else abs(other)


@dataclass(frozen=True)
class Passages:
    """The passages of one case: *results* on dx, 1.5·dx and 2·dx (fine first); the
    *reflection* estimate [–] of their ends (the fixed ends', known before, or the absorbing
    layer's own echo, measured on the coarsest grid); *layer_creep*, twice the change of the
    residual creep the longer layer makes there [–] (0 without a layer)."""

    results: list
    reflection: float
    layer_creep: float


def solve_passages(case: Cases, load: LoadDistribution, options: NonlinearOptions,
                   unloaded: Bilinear, loaded: Bilinear) -> Passages | tuple[str, dict]:
    """The :class:`Passages` of one case, or (status, values) where none is run."""
    from longtrack.solvers.timedomain import integrate_passage, passage_problem

    # The record (the last RECORD_PERIODS load periods, each v·2π/ω of travel) must lie in
    # the passage's second half, or it cannot show the passage settled.
    period_travel = 2 * math.pi * float(case.speed[0]) / float(case.omega[0])
    if RECORD_PERIODS * period_travel > options.travel / 2:
        return STATUS_NOT_PERIODIC, {}
    beyond, layer, peak = passage_ends(case, options.error_bound)
    known = reflection_estimate(case, beyond, beyond, layer, peak)
    dx = options.grid_spacing
    runs = [(spacing, beyond, layer, peak) for spacing in _GRIDS * dx]
    if layer:  # the layer's own echo: the coarse grid again, its layer twice as long, half
        runs.append((runs[2][0], beyond + layer, 2 * layer, peak / 2))  # as steep
    for spacing, margin, _, _ in runs:
        problem = passage_problem(case, options.travel, spacing, margin, margin,
                                  unloaded.stiffness, loaded.stiffness)
        if problem is not None:
            _REASONS.info("%s", problem)
            return STATUS_UNRESOLVED, {}
    results = [integrate_passage(case, travel=options.travel, load=load, unloaded=unloaded,
                                 loaded=loaded, dx=spacing, behind=margin, ahead=margin,
                                 layer=length, layer_damping=steepest)
               for spacing, margin, length, steepest in runs]
    if not layer:
        return Passages(results, known, 0.0)
    coarse, check = results[2], results[3]
    measured = max(2 * _relative_change(getattr(coarse, name), getattr(check, name))
                   for name in _COMPARED)
    return Passages(results[:3], max(known, measured),
                    2 * _relative_change(coarse.residual_creep, check.residual_creep))
