"""Closed-form steady response on an infinite track (eqs. 5, 10, 12, 15).

The Green's function of eq. (12) is a pair of exponentials, G(x) = G(0)·e^{r₋x} ahead of a unit
point load (x > 0) and G(0)·e^{r₊x} behind it, G(0) = 1/(D(r₊ − r₋)), r± the roots of
D r² + b r − a = 0 (:mod:`longtrack.core.cases`).  Convolved with a load uniform over the train, it
gives on either side of each load edge one exponential; with c = 0 and ω = 0 it reduces to
eq. (10).  Exact for any c ≥ 0 and ω (limiting absorption for c = 0 above cut-off).  A loaded
stretch under the train with its own k, c (UIC 774-3) is matched at ±l_t
(:mod:`longtrack.solvers.segmented`).
"""

from __future__ import annotations

import numpy as np

from longtrack.core.cases import Cases, Roots, prepare
from longtrack.core.layered import LAYERED_FIELDS, prepare_track
from longtrack.core.maxima import MAX_SEARCH_POINTS, scaled_parts, search_grid
from longtrack.core.solution import SUMMARY_FIELDS, summarise
from longtrack.core.statuses import (
    STATUS_OK,
    STATUS_RESONANT,
    STATUS_SUPERCRITICAL,
    STATUS_UNRESOLVED,
)
from longtrack.loads.shapes import LoadDistribution, UniformLoad
from longtrack.solvers.base import SingleCase, Solver, SolverOptions, evaluate_profiles
from longtrack.solvers.layered import layered_evaluator, summarise_layered
from longtrack.solvers.segmented import loaded_cases, matching_terms, segmented_evaluator

__all__ = ["paper_eq10", "summarise_closed", "closed_evaluator", "closed_form_evaluator",
           "profile_grid",
           "ClosedSolver", "ESTIMATES", "MAX_CANCELLATION"]

#: The closed form's estimates: the search's changes of the displacement and rail-force
#: maxima, and the loaded/unloaded matching's cancellation (0 on one medium).
ESTIMATES = ("error_estimate", "force_error_estimate", "cancellation_estimate")

_MIN_SEARCH_POINTS = 64
#: Search-grid spacing in units of the shortest length scale 1/max|r| (≈ 12 points per
#: wavelength of the radiated waves; the best three local maxima are refined).
_SEARCH_SPACING = 0.5
#: Grid values per block of cases solved together (bounds memory; cache-friendly).
_BLOCK_VALUES = 2**18
#: Largest cancellation estimate of an 'ok' row on the loaded/unloaded track: beyond it the
#: loaded stretch is too lightly damped at its cut-off for the matching to resolve it.
MAX_CANCELLATION = 1e-6


def paper_eq10(xi, theta0, foundation_stiffness, beta, half_length):
    """Eq. (10): undamped steady response u(ξ) [m] to θ₀ [N/m] uniform over |ξ| ≤ l_t.

    u = θ₀/k·(1 − ch(βξ)/(ch(βl) + sh(βl)))               for |ξ| ≤ l_t     (10a)
    u = θ₀/k·sh(βl)/(ch(βl) + sh(βl))·e^{−β(|ξ|−l)}       for |ξ| > l_t     (10b)

    with ch + sh = e^{βl} written as such to avoid overflow.  β [1/m] from eq. (6).
    """
    xi = np.abs(np.asarray(xi, dtype=float))
    scale = theta0 / foundation_stiffness
    inside = scale * (1 - 0.5 * (np.exp(beta * (xi - half_length))
                                 + np.exp(-beta * (xi + half_length))))
    outside = scale * 0.5 * (1 - np.exp(-2 * beta * half_length)) * np.exp(
        -beta * (xi - half_length)
    )
    return np.where(xi <= half_length, inside, outside)


def closed_evaluator(cases: Cases, static: Roots, dynamic: Roots, load: LoadDistribution):
    """evaluate(ξ, orders, static=True, dynamic=True) → [(d^q u₀/dξ^q, d^q U/dξ^q)] for the
    cases, ξ of shape (n, p); a part not asked for is None."""
    constant = load.green_convolver(static, cases.half_length)
    varying = load.dynamic_green_convolver(dynamic, cases.half_length,
                                           cases.imperfection_wavenumber)

    def evaluate(xi, orders, static=True, dynamic=True):
        return scaled_parts(cases, orders, constant(xi, orders) if static else None,
                            varying(xi, orders) if dynamic else None)

    return evaluate


def closed_form_evaluator(cases: Cases, static, dynamic, load: LoadDistribution):
    """The closed form's evaluator of u₀ and U: on a uniform track, on the loaded/unloaded one
    (:mod:`longtrack.solvers.segmented`) when every case has a loaded stretch of its own, on
    the two-layer track (:mod:`longtrack.solvers.layered`, the rail) when every case has two
    layers; *static*, *dynamic* the roots :func:`~longtrack.core.layered.prepare_track` gave."""
    if cases.layered.any():
        return layered_evaluator(cases, static, dynamic, load)
    if cases.segmented.any():
        if not cases.segmented.all():
            raise ValueError("a block mixes uniform and loaded/unloaded cases")
        return segmented_evaluator(cases, load)
    return closed_evaluator(cases, static, dynamic, load)


def shortest_scale(cases: Cases, static: Roots, dynamic: Roots, load: LoadDistribution):
    """The largest wavenumber [rad/m] in the response: max|r| of either part, plus κ where
    the varying load is phased (its forced part varies like e^{iκξ})."""
    return np.maximum(static.largest_wavenumber, dynamic.largest_wavenumber
                      + load.phase_wavenumber(cases.imperfection_wavenumber))


def _search_points(cases: Cases, static: Roots, dynamic: Roots, load: LoadDistribution
                   ) -> np.ndarray:
    """Points per case of the search grid over the train: spacing ≤ 0.5/(shortest scale),
    ≥ 64 points, rounded up to a power of two (cases sharing a size are solved together); 0
    for a case that would need more than :data:`MAX_SEARCH_POINTS` (status 'unresolved')."""
    scale = shortest_scale(cases, static, dynamic, load)
    with np.errstate(over="ignore", invalid="ignore"):
        needed = np.maximum(np.ceil(2 * cases.half_length * scale / _SEARCH_SPACING) + 1,
                            _MIN_SEARCH_POINTS)
    resolvable = np.isfinite(needed) & (needed <= MAX_SEARCH_POINTS)
    return np.where(resolvable, 2 ** np.ceil(np.log2(np.where(resolvable, needed, 1))),
                    0).astype(np.int64)


def summarise_closed(cases: Cases, load: LoadDistribution | None = None, *,
                     dynamic_only: bool = False) -> dict:
    """Summary scalars of every case, closed form, vectorised (one row per case).

    Returns the :data:`~longtrack.core.solution.SUMMARY_FIELDS` as float arrays (NaN where the
    status
    is not 'ok'), ``status`` (object array), ``error_estimate`` and ``force_error_estimate``
    (relative change of the displacement and the rail-force maxima in the last refinement step:
    the closed form itself is exact).
    Each case's numbers depend on that case alone, never on the others in the batch.
    With *dynamic_only* only ``u_dyn_amp_max`` and ``error_estimate`` are computed (the rest
    NaN), by the same search.
    """
    load = UniformLoad() if load is None else load
    if not load.closed_form:
        raise ValueError(f"{type(load).__name__} has no closed form; use the spectral solver")
    if cases.layered.any():
        return summarise_layered(cases, load)
    prepared = prepare(cases, load)
    out = {name: np.full(len(cases), np.nan) for name in (*SUMMARY_FIELDS, *ESTIMATES)}
    ok, sub, static, dynamic = prepared.ok, prepared.cases, prepared.static, prepared.dynamic
    segmented = sub.segmented
    points = _search_points(sub, static, dynamic, load)
    if segmented.any():
        # The loaded track under the train: its own roots (and resonance), its scales too.
        inner = prepare(loaded_cases(sub.subset(segmented)))
        resonant = np.setdiff1d(np.arange(int(segmented.sum())), inner.ok)
        prepared.status[ok[np.flatnonzero(segmented)[resonant]]] = inner.status[resonant]
        rows = np.flatnonzero(segmented)[inner.ok]
        points[rows] = np.maximum(points[rows], _search_points(inner.cases, inner.static,
                                                               inner.dynamic, load))
        points[np.flatnonzero(segmented)[resonant]] = -1
    prepared.status[ok[points == 0]] = STATUS_UNRESOLVED
    for size in sorted(set(points[points > 0].tolist())):  # not np.unique: it loads numpy.ma
        for flag in (False, True):
            for group in _blocks(np.flatnonzero((points == size) & (segmented == flag)),
                                 int(size)):
                _summarise_block(out, ok[group], sub.subset(group), static.subset(group),
                                 dynamic.subset(group), load, int(size), dynamic_only)
    solved = ok[points > 0]
    out["cancellation_estimate"][solved] = 0.0  # one medium: nothing to match, nothing cancels
    matched = np.flatnonzero((points > 0) & segmented)
    if matched.size:
        _cancellation(out, prepared.status, ok[matched], sub.subset(matched), load)
    out["status"] = prepared.status
    return out


def _cancellation(out, status, rows, cases_m: Cases, load) -> None:
    """The matching's cancellation estimate ε·(terms/answer)² of the loaded/unloaded rows
    (:func:`~longtrack.solvers.segmented.matching_terms`), for u₀ and U; rows beyond
    :data:`MAX_CANCELLATION` become 'resonant' (numbers NaN, estimates kept)."""
    static_terms, dynamic_terms = matching_terms(cases_m, load)
    with np.errstate(divide="ignore", invalid="ignore"):
        ratios = [np.where(cases_m.theta0 == 0, 0.0,
                           np.abs(cases_m.theta0) * static_terms / out["u_static_max"][rows]),
                  np.where(cases_m.dtheta == 0, 0.0,
                           np.abs(cases_m.dtheta) * dynamic_terms / out["u_dyn_amp_max"][rows])]
    estimate = np.finfo(float).eps * np.maximum(*ratios) ** 2
    estimate = np.where(np.isnan(estimate), np.inf, estimate)
    out["cancellation_estimate"][rows] = estimate
    bad = rows[~(estimate <= MAX_CANCELLATION)]
    status[bad] = STATUS_RESONANT
    for name in SUMMARY_FIELDS:
        out[name][bad] = np.nan


def _blocks(index: np.ndarray, points: int):
    """Split *index* into blocks of at most _BLOCK_VALUES / points cases (bounded memory)."""
    per_block = max(1, _BLOCK_VALUES // points)
    for start in range(0, index.size, per_block):
        yield index[start:start + per_block]


def _summarise_block(out, rows, cases_g, static_g, dynamic_g, load, size, dynamic_only):
    """Fill *out* at *rows* with the summary of one block of cases sharing a grid size."""
    half = cases_g.half_length
    breakpoints = np.stack([load.search_points(h) for h in half])
    grid = search_grid(-half, half, size, breakpoints)
    result = summarise(closed_form_evaluator(cases_g, static_g, dynamic_g, load), grid,
                       cases_g.axial_stiffness, dynamic_only=dynamic_only)
    for name in SUMMARY_FIELDS:
        if name in result:  # all of them unless dynamic_only
            out[name][rows] = result[name]
    out["error_estimate"][rows] = result["max_search_change"]
    if "force_search_change" in result:
        out["force_error_estimate"][rows] = result["force_search_change"]


def profile_grid(cases: Cases, static: Roots, dynamic: Roots, load: LoadDistribution, *,
                 decay: float = 1e-4, max_points: int = 40001) -> np.ndarray:
    """A default ξ grid [m] for plotting one case: the train plus the distance over which the
    slowest wave decays by *decay* (at most 3 km) each side, resolving the shortest length."""
    slowest = float(min(static.slowest_decay[0], dynamic.slowest_decay[0]))
    tail = 3000.0 if slowest <= 0 else min(np.log(1 / decay) / slowest, 3000.0)
    span = 2 * (float(cases.half_length[0]) + tail)
    shortest = 1 / float(shortest_scale(cases, static, dynamic, load)[0])
    points = int(min(max(span / (0.1 * shortest), 2001), max_points))
    return np.linspace(-span / 2, span / 2, points)


class ClosedSolver(Solver):
    """The exact Green's function of eq. (12), vectorised over cases (the default)."""

    name = "closed"
    description = "exact Green's function of eq. (12); vectorised over cases"
    statuses = (STATUS_SUPERCRITICAL, STATUS_RESONANT, STATUS_UNRESOLVED)
    estimates = ESTIMATES
    foundations = ("uniform", "loaded_unloaded", "two_layer")

    def solve_batch(self, cases: Cases, load: LoadDistribution, options: SolverOptions
                    ) -> dict:
        return summarise_closed(cases, load)

    def single(self, cases: Cases, load: LoadDistribution, xi, options: SolverOptions
               ) -> SingleCase:
        summary = summarise_closed(cases, load)
        if summary["status"][0] != STATUS_OK:
            return SingleCase(summary)
        prepared = prepare_track(cases)
        static, dynamic = prepared.static, prepared.dynamic
        grid = (profile_grid(cases, static, dynamic, load) if xi is None
                else np.asarray(xi, float))
        profiles = evaluate_profiles(closed_form_evaluator(cases, static, dynamic, load), grid)
        # The two-layer track's own maxima, keyed with their units as the rail's are.
        details = {f"{name}_{unit.replace('/', '_')}": float(summary[name][0])
                   for name, (unit, _) in LAYERED_FIELDS.items() if name in summary}
        if "layer_error_estimate" in summary:
            details["layer_error_estimate"] = float(summary["layer_error_estimate"][0])
        return SingleCase(summary, grid, profiles, details)
