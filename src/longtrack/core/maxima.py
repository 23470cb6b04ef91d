"""Maxima over ξ of |a(ξ)| + |B(ξ)| for a real a (constant part) and a complex B (amplitude of
the varying part), taken on the continuous functions: a grid locates the peak, safeguarded Newton
steps on the derivative refine it.

max over ξ and t of |a(ξ) + Re(B(ξ)·e^{iωt})| = max over ξ of (|a| + |B|), since the phase of
B·e^{iωt} runs through every value in a period.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

__all__ = ["Maximum", "maximise", "search_grid", "scaled_parts", "MAX_SEARCH_POINTS"]

#: Most search points per case of a closed form: the shortest length scale of a case must be
#: resolved over the train with at most this many (bounds its work and memory before anything
#: is allocated).
MAX_SEARCH_POINTS = 2**20

#: evaluate(ξ, orders, static=True, dynamic=True) → [(d^q a/dξ^q, d^q B/dξ^q) for q in orders],
#: ξ of shape (n, p); a part not asked for (``static=False`` or ``dynamic=False``) may be None,
#: so that a search of one part does not pay for the other.
Evaluator = Callable[..., list[tuple[np.ndarray | None, np.ndarray | None]]]

_NEWTON_STEPS = 4
#: Local maxima of the grid refined per case, at least.
_CANDIDATES = 3
#: Every local maximum of the grid within this fraction of the best grid value is refined too:
#: a peak sampled at spacing h ≤ 0.5/s (s the largest wavenumber of the functions, the
#: solvers' search grids) may lie up to (s h)²/8 ≈ 3 % above its best sample, so a lower sample
#: may hide the global maximum.
NEAR_MAXIMA = 0.05
#: Candidates refined together (memory: cases × this many points per evaluation).
_CANDIDATES_PER_PASS = 32


@dataclass(frozen=True)
class Maximum:
    """Per-case maximum: value, the ξ [m] where it occurs, and |last Newton change| of value."""

    value: np.ndarray
    location: np.ndarray
    change: np.ndarray


def scaled_parts(cases, orders, constant, varying) -> list[tuple]:
    """[(θ₀·Re a_q, Δθ·B_q) for q in orders] of the responses *constant* a_q and *varying* B_q
    to unit loads (lists per order, or None where a part was not asked for: None again)."""
    theta0, dtheta = cases.theta0[:, None], cases.dtheta[:, None]
    return [(None if constant is None else theta0 * constant[i].real,
             None if varying is None else dtheta * varying[i]) for i in range(len(orders))]


def search_grid(lower, upper, points: int, breakpoints=None) -> np.ndarray:
    """(n, points + len(breakpoints)) sorted search grid over [lower, upper] per case, holding the
    breakpoints (edges, axles) of the load where the functions have kinks or jumps
    (:meth:`longtrack.loads.LoadDistribution.search_points`)."""
    lower = np.asarray(lower, dtype=float)[:, None]
    upper = np.asarray(upper, dtype=float)[:, None]
    grid = lower + (upper - lower) * np.linspace(0.0, 1.0, points)[None, :]
    if breakpoints is not None:
        grid = np.sort(np.concatenate([grid, np.atleast_2d(breakpoints)], axis=1), axis=1)
    return grid


def _value(a0, b0, static: bool, dynamic: bool, signed=None):
    """f = |a| + |B| (either part may be left out); with *signed* (±1 per case, shape (n, 1))
    f = signed·a + |B|, the largest value of one sign of a + Re(B e^{iωt})."""
    f = np.zeros(np.shape(b0 if a0 is None else a0))
    if signed is not None:
        f += signed * np.real(a0)
    elif static:
        f += np.abs(np.real(a0))
    if dynamic:
        f += np.abs(b0)
    return f


def _parts(static: bool, dynamic: bool, signed) -> dict:
    """The parts of a search's function an evaluator must give: a (constant) where it is
    counted or signed, B (varying) where it is counted."""
    return {"static": static or signed is not None, "dynamic": dynamic}


def _objective(evaluate: Evaluator, xi, order, static: bool, dynamic: bool, signed=None):
    """f, f', f'' of f = |a⁽ᵠ⁾| + |B⁽ᵠ⁾| (q = order), or signed·a⁽ᵠ⁾ + |B⁽ᵠ⁾|."""
    (a0, b0), (a1, b1), (a2, b2) = evaluate(xi, (order, order + 1, order + 2),
                                            **_parts(static, dynamic, signed))
    f = np.zeros(xi.shape)
    df = np.zeros(xi.shape)
    d2f = np.zeros(xi.shape)
    if signed is not None:
        f += signed * np.real(a0)
        df += signed * np.real(a1)
        d2f += signed * np.real(a2)
    elif static:
        a0 = np.real(a0)
        sign = np.sign(a0)
        f += np.abs(a0)
        df += sign * np.real(a1)
        d2f += sign * np.real(a2)
    if dynamic:
        modulus = np.abs(b0)
        safe = np.where(modulus > 0, modulus, 1.0)
        cross = np.real(np.conj(b0) * b1)
        f += modulus
        df += np.where(modulus > 0, cross / safe, 0.0)
        d2f += np.where(
            modulus > 0,
            (np.abs(b1) ** 2 + np.real(np.conj(b0) * b2)) / safe - cross**2 / safe**3,
            0.0,
        )
    return f, df, d2f


def _candidates(f: np.ndarray, count: int) -> np.ndarray:
    """Indices (n, count) of the *count* largest local maxima of each row of *f* (ends count;
    rows with fewer maxima repeat their best)."""
    padded = np.pad(f, ((0, 0), (1, 1)), constant_values=-np.inf)
    peaks = (padded[:, 1:-1] >= padded[:, :-2]) & (padded[:, 1:-1] >= padded[:, 2:])
    ranked = np.where(peaks, f, -np.inf)
    count = min(count, f.shape[1])
    top = np.argpartition(-ranked, count - 1, axis=1)[:, :count]
    best = np.argmax(ranked, axis=1)[:, None]
    return np.where(np.isfinite(np.take_along_axis(ranked, top, axis=1)), top, best)


def _near_maxima(f: np.ndarray) -> int:
    """The most local maxima a row of *f* has within :data:`NEAR_MAXIMA` of its best value (a
    flat run of equal values counts once)."""
    padded = np.pad(f, ((0, 0), (1, 1)), constant_values=-np.inf)
    peaks = (padded[:, 1:-1] > padded[:, :-2]) & (padded[:, 1:-1] >= padded[:, 2:])
    best = np.max(f, axis=1, keepdims=True)
    return int(np.max(np.sum(peaks & (f >= best - NEAR_MAXIMA * np.abs(best)), axis=1),
                      initial=0))


def _with_kink_twins(grid: np.ndarray, starts: np.ndarray) -> np.ndarray:
    """*starts* (n, count) and each one's twin across a kink (n, 2·count; *starts* alone if none
    has one).  Where a grid point has a neighbour a rounding away (a point load's ξ and the
    float just below it, the pair :meth:`~longtrack.loads.shapes.LoadDistribution.search_points`
    holds), the function has two one-sided branches and only a start on each side can climb
    its own.  The two samples are
    equal to rounding, so which of them is the grid's local maximum is chance; without its
    twin a peak just behind an axle was missed by up to 1.5e-4 of the maximum."""
    last = grid.shape[1] - 1
    at = np.take_along_axis(grid, starts, axis=1)
    tolerance = 4 * np.spacing(np.abs(at))
    left, right = np.maximum(starts - 1, 0), np.minimum(starts + 1, last)
    below = at - np.take_along_axis(grid, left, axis=1)
    above = np.take_along_axis(grid, right, axis=1) - at
    # (a point held twice, gap 0, is one point: nothing to climb on the other side)
    twin = np.where((below > 0) & (below <= tolerance), left,
                    np.where((above > 0) & (above <= tolerance), right, starts))
    if np.array_equal(twin, starts):  # no kink among the starts (a load without point loads)
        return starts
    return np.concatenate([starts, twin], axis=1)


def _refine(evaluate, grid, f, starts, order, static, dynamic, signed):
    """Newton refinement of the grid maxima at *starts* (n, count), :data:`_CANDIDATES_PER_PASS`
    columns at a time: each candidate's best value, its ξ and its last change (n, count)."""
    if starts.shape[1] > _CANDIDATES_PER_PASS:
        parts = [_refine(evaluate, grid, f, starts[:, first:first + _CANDIDATES_PER_PASS],
                         order, static, dynamic, signed)
                 for first in range(0, starts.shape[1], _CANDIDATES_PER_PASS)]
        return tuple(np.concatenate(items, axis=1) for items in zip(*parts, strict=True))
    value = np.take_along_axis(f, starts, axis=1)
    location = np.take_along_axis(grid, starts, axis=1)
    last = grid.shape[1] - 1
    lower = np.take_along_axis(grid, np.maximum(starts - 1, 0), axis=1)
    upper = np.take_along_axis(grid, np.minimum(starts + 1, last), axis=1)
    x = location.copy()
    previous = value.copy()
    change = np.zeros_like(value)
    for _ in range(_NEWTON_STEPS):
        fx, dfx, d2fx = _objective(evaluate, x, order, static, dynamic, signed)
        better = fx >= value
        change = np.where(better, np.abs(fx - previous), change)
        value = np.where(better, fx, value)
        location = np.where(better, x, location)
        previous = fx
        concave = d2fx < 0
        with np.errstate(divide="ignore", invalid="ignore"):
            step = np.where(concave, -dfx / d2fx, 0.0)
        x = np.clip(x + step, lower, upper)
    return value, location, change


def maximise(
    evaluate: Evaluator,
    grid: np.ndarray,
    *,
    order: int = 0,
    static: bool = True,
    dynamic: bool = True,
    grid_values: tuple[np.ndarray, np.ndarray] | None = None,
    signed: np.ndarray | None = None,
) -> Maximum:
    """Maximum over ξ of |a⁽ᵠ⁾(ξ)| + |B⁽ᵠ⁾(ξ)| within each row of *grid* (n, p).

    The grid must resolve the functions (a few points per shortest length scale).  The
    :data:`_CANDIDATES` highest local maxima of the grid, and every other within
    :data:`NEAR_MAXIMA` of the best, are each refined by Newton steps on f' = 0, kept within
    their two neighbours and only taken while f is concave, so that a peak the grid
    undersamples is not lost to a neighbour that merely sampled higher.  The result is
    never below the best grid value.  *grid_values*, if given, are (a⁽ᵠ⁾, B⁽ᵠ⁾) on the grid
    already computed (e.g. by an FFT).  *signed* (±1 per case, shape (n,)) maximises
    signed·a⁽ᵠ⁾ + |B⁽ᵠ⁾| instead: the largest value of a⁽ᵠ⁾ + Re(B⁽ᵠ⁾e^{iωt}) of that sign.
    """
    if grid_values is None:
        (grid_values,) = evaluate(grid, (order,), **_parts(static, dynamic, signed))
    if signed is not None:
        signed = np.asarray(signed, dtype=float)[:, None]
    f = _value(*grid_values, static, dynamic, signed)
    count = max(_CANDIDATES, _near_maxima(f))
    starts = _with_kink_twins(grid, _candidates(f, count))
    value, location, change = _refine(evaluate, grid, f, starts, order, static, dynamic, signed)
    pick = np.argmax(value, axis=1)[:, None]
    return Maximum(value=np.take_along_axis(value, pick, axis=1)[:, 0],
                   location=np.take_along_axis(location, pick, axis=1)[:, 0],
                   change=np.take_along_axis(change, pick, axis=1)[:, 0])
