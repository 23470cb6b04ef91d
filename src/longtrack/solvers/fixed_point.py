"""The fixed point of the periodic state's slip map u_p = G(u_p)
(:mod:`longtrack.solvers.periodic`: march ← displacement ← slip): Anderson mixing, then
Newton's method on G's exact derivative where the mixing stalls.
"""

from __future__ import annotations

import math

import numpy as np

from longtrack.solvers.anderson import Anderson
from longtrack.solvers.periodic_grid import NEWTON_BASIS

__all__ = ["fixed_point", "NEWTON_EVALUATIONS"]

#: Growth of the fixed point's residual over its best at which the mixing starts again.
_RESTART = 100.0
#: Anderson steps without halving its best residual after which Newton's method takes over
#: (since Newton is preconditioned 30, not 100: at u₀ = 0.5 mm, L_s = 5 m 318 evaluations of
#: the map where the mixing had spent 802 stalling, for 1435 products against 1361).
_STALL = 30
#: Most evaluations of the map and its derivative Newton's method may make (bounds a case's
#: work).
NEWTON_EVALUATIONS = 2000
#: Most halvings of a Newton step.
_HALVINGS = 6


def fixed_point(mapped, slip: np.ndarray, scale: float, tolerance: float, max_iterations: int,
                 depth: int) -> tuple[np.ndarray, tuple[int, int], float, int]:
    """The slip u_p = G(u_p) (*mapped*: march ← displacement ← slip, with G's derivative
    there) from *slip*, to max|G(u_p) − u_p| ≤ *tolerance* × *scale*: (slip, the march's reach
    in it, that residual relative to *scale*, evaluations of G and of its derivative).

    Anderson mixing first (restarted from its best iterate where it diverges); where it stalls
    (its best residual not halved in :data:`_STALL` steps) or runs out of *max_iterations*,
    Newton's method on F(u_p) = G(u_p) − u_p from its best iterate (:func:`_newton`).  The
    map is piecewise linear (each step of a line elastic or slipping), so where the mixing's
    contraction fails (braking at twice the resistance: residual 0.11 after 500 steps) Newton's
    steps still find its fixed point — a periodic state the passage is seen to creep to
    (tests/test_periodic.py)."""
    mixing = Anderson(slip.size, depth)
    residual, best, halved = math.inf, (math.inf, slip, (-1, -1)), 0
    for taken in range(1, max_iterations + 1):
        new, reach, _ = mapped(slip)
        difference = new - slip
        residual = float(np.max(np.abs(difference))) / scale
        if residual <= tolerance:
            return new, reach, residual, taken
        if not residual < _RESTART * best[0]:  # the mixing diverges: start it again from the
            mixing = Anderson(slip.size, depth)  # best iterate, a plain step first
            slip = best[1]
            continue
        if residual < best[0]:
            halved = taken if residual < best[0] / 2 else halved
            best = (residual, new, reach)
        if taken - halved > _STALL:
            break
        slip = mixing.step(new.ravel(), difference.ravel()).reshape(slip.shape)
    if not NEWTON_EVALUATIONS:
        return best[1], best[2], best[0], taken
    del mixing  # its history's memory is Newton's (PeriodicResolution.memory)
    return _newton(mapped, best[1], scale, tolerance, taken)


def _newton(mapped, slip: np.ndarray, scale: float, tolerance: float, taken: int
            ) -> tuple[np.ndarray, tuple[int, int], float, int]:
    """Newton's method on F(u_p) = G(u_p) − u_p from *slip*, *taken* evaluations already
    made (the result as :func:`fixed_point`'s).

    Each step solves (J − I)·δ = −F by GMRES on G's exact derivative J (the march's: a
    point's slip follows the displacement where its line last slipped; the track's response is
    linear) with a basis of at most :data:`NEWTON_BASIS`, preconditioned on the right by
    *linearise*'s approximate inverse (the lines slipping at each node, as if all harmonics
    slipped alike: :meth:`~longtrack.solvers.periodic_track.Track.slipping_inverse`), to a
    relative residual min(0.1, max|F|/scale) that tightens as F falls (no closer than a tenth
    of what the tolerance needs), then halves the step until ‖F‖₂ falls (at most :data:`_HALVINGS`
    times; judged by max|F| instead, the full steps at the Fig. 2 peak with c = 1000 N·s/m²,
    which change where lines slip, were refused down to 1/16 and Newton crept).  Each product
    with J costs about one evaluation of G; at most :data:`NEWTON_EVALUATIONS` of both.  It
    replaces SciPy's ``newton_krylov``, whose finite-difference products straddle the map's
    kinks: at u₀ = 0.5 mm, L_s = 5 m on 16 lines that stalled at a residual of 1.7e-3 after
    2000 evaluations, where this reaches 3e-11.
    """
    budget = taken + NEWTON_EVALUATIONS
    evaluations = taken + 1
    new, reach, linearise = mapped(slip)
    residual = float(np.max(np.abs(new - slip))) / scale
    norm = float(np.linalg.norm(new - slip))
    while residual > tolerance and evaluations < budget:
        # the tolerance needs no closer solve than tolerance/residual (the map is piecewise
        # linear: near its fixed point a step's error is the solve's)
        accuracy = max(min(0.1, residual), 0.1 * tolerance / residual)
        step, products = _newton_step(*linearise(), new - slip, accuracy,
                                      max(1, min(NEWTON_BASIS, budget - evaluations - 1)))
        evaluations += products
        for _ in range(_HALVINGS + 1):
            trial = slip + step
            trial_new, trial_reach, trial_linearise = mapped(trial)
            evaluations += 1
            trial_residual = float(np.max(np.abs(trial_new - trial))) / scale
            trial_norm = float(np.linalg.norm(trial_new - trial))
            if trial_norm < norm or evaluations >= budget:
                break
            step /= 2
        if not trial_norm < norm:
            break
        slip, new, reach, linearise, residual, norm = (trial, trial_new, trial_reach,
                                                       trial_linearise, trial_residual, trial_norm)
    return new, reach, residual, evaluations


def _newton_step(product, precondition, remainder: np.ndarray, rtol: float, basis: int
                 ) -> tuple[np.ndarray, int]:
    """(δ, products taken): δ solving (J − I)·δ = −F for F = *remainder* to the relative
    residual *rtol* by GMRES on at most *basis* products with J (*product*), unrestarted,
    preconditioned on the right by *precondition* (≈ (J − I)⁻¹): δ = M·y, (J − I)·M·y = −F,
    so that the residual GMRES measures is the system's own."""
    from scipy.sparse.linalg import LinearOperator, gmres

    products = 0

    def matvec(flat):
        nonlocal products
        products += 1
        direction = precondition(flat.reshape(remainder.shape))
        return (product(direction) - direction).ravel()

    operator = LinearOperator((remainder.size,) * 2, matvec=matvec, dtype=float)
    solved, _ = gmres(operator, -remainder.ravel(), rtol=rtol, restart=basis, maxiter=1)
    return precondition(solved.reshape(remainder.shape)), products
