"""Spectral (Fourier-series) steady response, the paper's method of eqs. (16)–(18) in complex form.

On a period λ the load and the response are Fourier series with wavenumbers Ω_p = 2πp/λ,
|p| ≤ n.  Eq. (12) for U(ξ) = Σ Û_p e^{iΩ_p ξ} gives, mode by mode,

    Û_p = Δθ·ĝ(Ω_p) / (λ·S(Ω_p)),
    S(Ω) = (EA − m v²) Ω² + 2 m v ω Ω + k − m ω² + i c (ω − v Ω),

the complex form of the 4×4 systems of eq. (17) with P₁ derived from eq. (15) (see
:mod:`longtrack.solvers.paper`).  The constant part is the same with ω = 0 and θ₀.  A periodic
solution
is the infinite-track one plus its copies shifted by multiples of λ (Poisson summation): λ must
be long enough for the response to decay between copies, or waves wrap around.

Error estimate (a posteriori): the wrap-around part is the largest difference between the
solutions with periods λ and 2λ at equal Ω_max; the truncation part bounds the omitted modes,
Σ_{|p|>n} |Û_p|, summed to 4n and extrapolated beyond.
"""

from __future__ import annotations

import numpy as np

from longtrack.core.cases import Cases
from longtrack.core.layered import prepare_track
from longtrack.core.solution import SUMMARY_FIELDS, summarise
from longtrack.core.statuses import (
    STATUS_ERROR_ABOVE_BOUND,
    STATUS_NO_DECAY,
    STATUS_OK,
    STATUS_PERIOD_TOO_SHORT,
    STATUS_RESONANT,
    STATUS_SUPERCRITICAL,
    STATUS_TOLERANCE_NOT_MET,
    STATUS_UNRESOLVED,
    NoDecayError,
)
from longtrack.loads.shapes import LoadDistribution, UniformLoad
from longtrack.solvers import series
from longtrack.solvers.base import (
    Discretisation,
    SingleCase,
    Solver,
    evaluate_profiles,
)
from longtrack.solvers.options import SpectralOptions
from longtrack.solvers.series import (
    MAX_BATCH_ELEMENTS,
    SpectralSeries,
    choose_discretisation,
    series_load,
    tail_bound,
)

__all__ = ["Discretisation", "choose_discretisation", "summarise_spectral", "SpectralSeries",
           "tail_bound", "NoDecayError", "STATUS_NO_DECAY", "STATUS_PERIOD_TOO_SHORT",
           "STATUS_TOLERANCE_NOT_MET", "STATUS_ERROR_ABOVE_BOUND", "ESTIMATES", "SpectralSolver",
           "DISCRETISATION_UNITS", "series_load"]


#: Every estimate the spectral solver makes, each a column of its tables: relative errors of
#: the displacement and the rail-force maxima, their wrap-around and truncation parts, and the
#: period λ [m] and number of modes n it used.
ESTIMATES = ("error_estimate", "force_error_estimate", "wrap_error", "truncation_error",
             "force_wrap_error", "force_truncation_error", "period", "modes")
#: Units of the discretisation facts among them (the errors are relative).
DISCRETISATION_UNITS = {"period": "m", "modes": "-"}


def summarise_spectral(cases: Cases, load: LoadDistribution | None = None, *,
                       tolerance: float = 1e-4,
                       discretisation: Discretisation | None = None,
                       error_bound: float = 0.1) -> dict:
    """Summary scalars of every case by the spectral method, vectorised over cases that share a
    discretisation.

    *discretisation* fixes λ and n for all (paper mode: λ = 780 m, n = 1000) and the series
    carries the whole load, as in the paper; a case whose error estimate (displacement or rail
    force) is above *error_bound*, or not finite, gets the status 'error_above_bound'.
    Otherwise each case gets its own λ and n for *tolerance* on every reported maximum,
    displacement and rail force alike: the load's singular part (jumps, point loads) is solved
    in closed form and the series carries the continuous rest; a case whose estimates stay
    above the tolerance within :data:`MAX_MODES` gets 'tolerance_not_met'.

    Returns the fields of :func:`longtrack.solvers.closed.summarise_closed` plus :data:`ESTIMATES`.
    """
    load = UniformLoad() if load is None else load
    exact = discretisation is None
    prepared = prepare_track(cases, load)
    status = prepared.status
    out = {name: np.full(len(cases), np.nan) for name in (*SUMMARY_FIELDS, *ESTIMATES)}
    sub, static, dynamic = prepared.cases, prepared.static, prepared.dynamic
    decays = np.minimum(static.slowest_decay, dynamic.slowest_decay) > 0
    status[prepared.ok[~decays]] = STATUS_NO_DECAY
    if discretisation is not None:
        short = ~discretisation.fits(sub.half_length)
        status[prepared.ok[short & decays]] = STATUS_PERIOD_TOO_SHORT
        decays &= ~short
    keep = np.flatnonzero(decays)
    ok, sub = prepared.ok[keep], sub.subset(keep)
    static, dynamic = static.subset(keep), dynamic.subset(keep)
    if ok.size:
        if discretisation is None:
            chosen = choose_discretisation(sub, series_load(load, exact), tolerance, static,
                                           dynamic)
        else:
            chosen = [discretisation] * len(sub)
        unresolved = np.array([disc is None for disc in chosen])
        status[ok[unresolved]] = STATUS_UNRESOLVED
        pending = np.flatnonzero(~unresolved)
        while pending.size:
            results = _summarise_batches(sub.subset(pending), load,
                                         [chosen[i] for i in pending], exact)
            for name, values in results.items():
                out[name][ok[pending]] = values
            worst = np.maximum(results["error_estimate"], results["force_error_estimate"])
            if discretisation is not None:
                above = ~(np.isfinite(worst) & (worst <= error_bound))  # NaN, inf never ok
                status[ok[pending[above]]] = STATUS_ERROR_ABOVE_BOUND
                break
            # Automatic mode: a case whose estimates miss the tolerance is solved again, with
            # twice the modes where truncation dominates, else twice the period (each case's
            # choice depends on that case alone).
            missed = ~(worst <= tolerance)
            truncation = np.maximum(results["truncation_error"],
                                    results["force_truncation_error"])
            wrap = np.maximum(results["wrap_error"], results["force_wrap_error"])
            hopeless = ~np.isfinite(truncation)  # a series that does not converge uniformly
            exhausted = missed & (hopeless | np.array([chosen[i].modes >= series.MAX_MODES
                                                       for i in pending]))
            status[ok[pending[exhausted]]] = STATUS_TOLERANCE_NOT_MET
            refine = missed & ~exhausted
            for i, more_modes in zip(pending[refine], (truncation > wrap)[refine], strict=True):
                chosen[i] = (Discretisation(chosen[i].period, 2 * chosen[i].modes)
                             if more_modes else chosen[i].doubled())
            pending = pending[refine]
        bad = ok[status[ok] != STATUS_OK]
        for name in SUMMARY_FIELDS:
            out[name][bad] = np.nan
    out["status"] = status
    return out


def _summarise_batches(cases: Cases, load: LoadDistribution,
                       chosen: list[Discretisation], exact: bool) -> dict:
    """Solve the cases grouped by discretisation, in batches bounded in memory."""
    out: dict[str, np.ndarray] = {}
    for disc in sorted(set(chosen), key=lambda d: (d.period, d.modes)):
        group = np.flatnonzero([d == disc for d in chosen])
        per_batch = max(1, MAX_BATCH_ELEMENTS // (2 * disc.fft_size))
        for start in range(0, group.size, per_batch):
            rows = group[start:start + per_batch]
            result = _summarise_group(cases.subset(rows), load, disc, exact)
            for name, values in result.items():
                out.setdefault(name, np.full(len(cases), np.nan))[rows] = values
    return out


def _with_breakpoints(series: SpectralSeries, values, cases: Cases, load: LoadDistribution):
    """(grid, values) of the FFT grid joined by the load's breakpoints (edges, axles), sorted:
    the rail force has kinks or jumps there and its maximum is often at one, between two FFT
    points, where no Newton step on a smooth function reaches it."""
    size = series.discretisation.fft_size
    breakpoints = np.stack([load.search_points(h) for h in cases.half_length])
    grid = np.concatenate([np.broadcast_to(series.grid, (len(cases), size)), breakpoints],
                          axis=1)
    order = np.argsort(grid, axis=1, kind="stable")
    joined = []
    for (a, b), (c, d) in zip(values, series.evaluate(breakpoints, (0, 1)), strict=True):
        joined.append(tuple(np.take_along_axis(np.concatenate([x, y], axis=1), order, axis=1)
                            for x, y in ((a, c), (b, d))))
    return np.take_along_axis(grid, order, axis=1), joined


def _summarise_group(cases: Cases, load: LoadDistribution, disc: Discretisation,
                     exact: bool) -> dict:
    series = SpectralSeries.build(cases, load, disc, exact)
    values = series.on_grid((0, 1))
    grid, joined = _with_breakpoints(series, values, cases, load)
    result = summarise(series.evaluate, grid, cases.axial_stiffness, grid_values=joined)
    # Wrap-around: compare with period 2λ on the common points (the middle half of its grid).
    doubled = SpectralSeries.build(cases, load, disc.doubled(), exact)
    doubled_values = doubled.on_grid((0, 1))
    (u0_2, u_2), _ = doubled_values
    middle = slice(disc.fft_size // 2, disc.fft_size // 2 + disc.fft_size)
    (u0, u), _ = values
    wrap = np.max(np.abs(u0 - u0_2[:, middle]) + np.abs(u - u_2[:, middle]), axis=1)
    # The rail force of the period's copies is compared at its maxima: the force profile's
    # pointwise change overstates the error of the maxima about tenfold (tests).
    grid_2, joined_2 = _with_breakpoints(doubled, doubled_values, cases, load)
    longer = summarise(doubled.evaluate, grid_2, cases.axial_stiffness, grid_values=joined_2)
    carried = series_load(load, exact)
    truncation = tail_bound(cases, carried, disc, order=0)
    truncation_force = tail_bound(cases, carried, disc, order=1)
    scale = np.where(result["u_total_max"] > 0, result["u_total_max"], 1.0)
    force_scale = np.where(result["N_total_max"] > 0, result["N_total_max"], 1.0)
    wrap_force = np.maximum(np.abs(result["N_total_max"] - longer["N_total_max"]),
                            np.abs(result["N_static_max"] - longer["N_static_max"]))
    result["wrap_error"] = wrap / scale
    result["truncation_error"] = truncation / scale
    result["error_estimate"] = (wrap + truncation) / scale + result.pop("max_search_change")
    result["force_wrap_error"] = wrap_force / force_scale
    result["force_truncation_error"] = truncation_force * cases.axial_stiffness / force_scale
    result["force_error_estimate"] = (result["force_wrap_error"]
                                      + result["force_truncation_error"]
                                      + result.pop("force_search_change"))
    result["period"] = np.full(len(cases), disc.period)
    result["modes"] = np.full(len(cases), disc.modes)
    return result


class SpectralSolver(Solver):
    """The paper's Fourier series (eqs. 16–18) in complex form, by FFT: λ and n chosen for the
    tolerance, or fixed (the paper's λ = 780 m, n = 1000)."""

    name = "spectral"
    description = ("Fourier series of eqs. (16)-(18) by FFT; automatic period and modes, "
                   "or fixed ones")
    Options = SpectralOptions
    statuses = (STATUS_SUPERCRITICAL, STATUS_RESONANT, STATUS_NO_DECAY, STATUS_PERIOD_TOO_SHORT,
                STATUS_TOLERANCE_NOT_MET, STATUS_ERROR_ABOVE_BOUND, STATUS_UNRESOLVED)
    estimates = ESTIMATES
    units = DISCRETISATION_UNITS

    def solve_batch(self, cases: Cases, load: LoadDistribution, options: SpectralOptions
                    ) -> dict:
        return summarise_spectral(cases, load, tolerance=options.tolerance,
                                  discretisation=options.discretisation,
                                  error_bound=options.error_bound)

    def single(self, cases: Cases, load: LoadDistribution, xi, options: SpectralOptions
               ) -> SingleCase:
        summary = self.summarise(cases, load, options)
        if summary["status"][0] != STATUS_OK:
            return SingleCase(summary)
        disc = Discretisation(float(summary["period"][0]), int(summary["modes"][0]))
        series = SpectralSeries.build(cases, load, disc, exact=options.discretisation is None)
        if xi is None:  # the FFT grid: synthesise by inverse FFT, not by direct sums
            grid = series.grid
            (u0, u), (du0, du) = series.on_grid((0, 1))
            profiles = [u0[0], u[0], du0[0], du[0]]
        else:
            grid = np.asarray(xi, dtype=float)
            profiles = evaluate_profiles(series.evaluate, grid)
        details = {key: float(summary[key][0]) for key in ESTIMATES}
        return SingleCase(summary, grid, profiles, details)
