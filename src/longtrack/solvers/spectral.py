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

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from longtrack.core.cases import Cases, Roots, characteristic_roots, prepare
from longtrack.core.solution import SUMMARY_FIELDS, summarise
from longtrack.core.statuses import (
    STATUS_ERROR_ABOVE_BOUND,
    STATUS_NO_DECAY,
    STATUS_PERIOD_TOO_SHORT,
    STATUS_TOLERANCE_NOT_MET,
    STATUS_UNRESOLVED,
)
from longtrack.loads.models import LoadDistribution, UniformLoad
from longtrack.solvers.base import (
    Discretisation,
    SingleCase,
    Solver,
    SolverOptions,
    evaluate_profiles,
)
from longtrack.solvers.closed import closed_evaluator

__all__ = ["Discretisation", "wavenumbers", "symbol", "choose_discretisation",
           "summarise_spectral", "SpectralSeries", "tail_bound", "NoDecayError",
           "STATUS_NO_DECAY", "STATUS_PERIOD_TOO_SHORT", "STATUS_TOLERANCE_NOT_MET",
           "STATUS_ERROR_ABOVE_BOUND", "ESTIMATES", "SpectralSolver", "DISCRETISATION_UNITS",
           "series_load"]


#: Every estimate the spectral solver makes, each a column of its tables: relative errors of
#: the displacement and the rail-force maxima, their wrap-around and truncation parts, and the
#: period λ [m] and number of modes n it used.
ESTIMATES = ("error_estimate", "force_error_estimate", "wrap_error", "truncation_error",
             "force_wrap_error", "force_truncation_error", "period", "modes")
#: Units of the discretisation facts among them (the errors are relative).
DISCRETISATION_UNITS = {"period": "m", "modes": "-"}

#: Largest number of modes the automatic choice may take (and a fixed one may have): it
#: bounds every case's work and memory (FFT of 4·MAX_MODES points for the wrap estimate).
MAX_MODES = 2**17
_MAX_ELEMENTS = 2**22  # complex values per batch of cases (memory bound)


class NoDecayError(ValueError):
    """The response does not decay away from the train (c = 0 above cut-off): no period is long
    enough for a periodic method; use the closed form (limiting absorption)."""






def wavenumbers(discretisation: Discretisation) -> np.ndarray:
    """Ω_p = 2πp/λ [rad/m] for p = −n … n (eq. 16)."""
    p = np.arange(-discretisation.modes, discretisation.modes + 1)
    return 2 * np.pi * p / discretisation.period


def symbol(cases: Cases, omega, wavenumber) -> np.ndarray:
    """S(Ω) [N/m²] of eq. (12) for U ∝ e^{iΩξ}, shape (n_cases, n_modes)."""
    omega = np.asarray(omega, dtype=float)[:, None]
    d = cases.effective_stiffness[:, None]
    m = cases.mass_per_length[:, None]
    v = cases.speed[:, None]
    c = cases.foundation_damping[:, None]
    k = cases.foundation_stiffness[:, None]
    w = np.asarray(wavenumber)[None, :]
    return d * w**2 + 2 * m * v * omega * w + k - m * omega**2 + 1j * c * (omega - v * w)


@dataclass(frozen=True)
class _Rest(LoadDistribution):
    """g − s: a load shape less its singular part (continuous, for the Fourier series)."""

    load: LoadDistribution
    singular: LoadDistribution

    def fourier_transform(self, wavenumber, half_length):
        return (self.load.fourier_transform(wavenumber, half_length)
                - self.singular.fourier_transform(wavenumber, half_length))

    def dynamic_fourier_transform(self, wavenumber, half_length, kappa):
        return (self.load.dynamic_fourier_transform(wavenumber, half_length, kappa)
                - self.singular.dynamic_fourier_transform(wavenumber, half_length, kappa))

    def phase_wavenumber(self, kappa):
        return self.load.phase_wavenumber(kappa)


def series_load(load: LoadDistribution, exact: bool) -> LoadDistribution:
    """The part of *load* the Fourier series carries: all of it, or with *exact* the
    continuous rest after its singular part (:meth:`LoadDistribution.singular_part`)."""
    singular = load.singular_part() if exact else None
    return load if singular is None else _Rest(load, singular)


@dataclass(frozen=True)
class SpectralSeries:
    """Fourier coefficients Û_p [m] of u₀ and U for a batch of cases on one discretisation,
    plus, in exact mode, the closed-form response to the load's singular part."""

    discretisation: Discretisation
    static: np.ndarray   # (n_cases, 2n+1)
    dynamic: np.ndarray  # (n_cases, 2n+1)
    exact: Callable | None = None  # evaluator of the singular part, or None

    @classmethod
    def build(cls, cases: Cases, load: LoadDistribution, discretisation: Discretisation,
              exact: bool = False):
        """Coefficients of the constant (ω = 0, θ₀) and varying (ω, Δθ) parts.  With *exact*,
        the load's singular part (jumps, point loads) is solved in closed form and the series
        carries the continuous rest; without, the series carries the whole load (the paper)."""
        carried = series_load(load, exact)
        omega_p = wavenumbers(discretisation)
        half = cases.half_length[:, None]
        period = discretisation.period
        static = (cases.theta0[:, None] * carried.fourier_transform(omega_p, half) / period
                  / symbol(cases, np.zeros(len(cases)), omega_p))
        dynamic = (cases.dtheta[:, None] / period
                   * carried.dynamic_fourier_transform(omega_p, half,
                                                       cases.imperfection_wavenumber)
                   / symbol(cases, cases.omega, omega_p))
        evaluator = None
        if carried is not load:
            evaluator = closed_evaluator(cases, characteristic_roots(cases, np.zeros(len(cases))),
                                         characteristic_roots(cases, cases.omega),
                                         carried.singular)
        return cls(discretisation, static, dynamic, evaluator)

    def _with_exact(self, xi, orders, parts):
        if self.exact is None:
            return parts
        return [(a + c, b + d) for (a, b), (c, d) in zip(parts, self.exact(xi, orders),
                                                         strict=True)]

    @property
    def grid(self) -> np.ndarray:
        """ξ_j = −λ/2 + jλ/N [m], j = 0 … N−1, N the FFT size."""
        size = self.discretisation.fft_size
        return -self.discretisation.period / 2 + self.discretisation.period * np.arange(size) / size

    def on_grid(self, orders) -> list[tuple[np.ndarray, np.ndarray]]:
        """[(d^q u₀/dξ^q, d^q U/dξ^q) on :attr:`grid`] by inverse FFT."""
        disc = self.discretisation
        size = disc.fft_size
        p = np.arange(-disc.modes, disc.modes + 1)
        index = np.mod(p, size)
        # e^{iΩ_p ξ_0} with ξ_0 = −λ/2 is (−1)^p.
        phase = np.where(p % 2 == 0, 1.0, -1.0) * size
        omega_p = wavenumbers(disc)
        out = []
        for order in orders:
            factor = phase * (1j * omega_p) ** order
            pair = []
            for coefficients in (self.static, self.dynamic):
                spectrum = np.zeros((coefficients.shape[0], size), dtype=complex)
                spectrum[:, index] = coefficients * factor
                pair.append(np.fft.ifft(spectrum, axis=1))
            out.append((pair[0].real, pair[1]))
        grid = np.broadcast_to(self.grid, (self.static.shape[0], size))
        return self._with_exact(grid, orders, out)

    def evaluate(self, xi, orders) -> list[tuple[np.ndarray, np.ndarray]]:
        """[(d^q u₀/dξ^q, d^q U/dξ^q) at ξ [m] of shape (n_cases, p)] by direct summation,
        in blocks of points bounded in memory."""
        omega_p = wavenumbers(self.discretisation)
        xi = np.asarray(xi, dtype=float)
        width = max(1, _MAX_ELEMENTS // (xi.shape[0] * omega_p.size))
        out = [(np.empty(xi.shape), np.empty(xi.shape, dtype=complex)) for _ in orders]
        for start in range(0, xi.shape[1], width):
            block = slice(start, start + width)
            phases = np.exp(1j * xi[:, block, None] * omega_p)  # (n, p, modes)
            for (static, dynamic), order in zip(out, orders, strict=True):
                factor = (1j * omega_p) ** order
                static[:, block] = np.einsum("npm,nm->np", phases, self.static * factor).real
                dynamic[:, block] = np.einsum("npm,nm->np", phases, self.dynamic * factor)
        return self._with_exact(xi, orders, out)


def tail_bound(cases: Cases, load: LoadDistribution, disc: Discretisation,
               order: int = 0) -> np.ndarray:
    """Σ over omitted modes |p| > n of |Ω_p|^q·(|Û_p static| + |Û_p dynamic|) [m^{1−q}], the
    largest error the truncation can make in the q-th derivative anywhere.

    Modes n < |p| ≤ 4n are summed; beyond, the terms are extrapolated as a power law
    |p|^{−s} with s fitted between 2n and 4n (infinite if s ≤ 1: the series does not converge
    uniformly, as for the rail force under point loads).
    """
    p = np.arange(disc.modes + 1, 4 * disc.modes + 1)
    total = np.zeros(len(cases))
    last = np.zeros(len(cases))
    middle = np.zeros(len(cases))
    for sign in (1, -1):
        omega_p = sign * 2 * np.pi * p / disc.period
        half = cases.half_length[:, None]
        shape = np.abs(load.fourier_transform(omega_p, half)) / disc.period
        varying = np.abs(load.dynamic_fourier_transform(
            omega_p, half, cases.imperfection_wavenumber)) / disc.period
        terms = np.abs(omega_p) ** order * (
            shape * np.abs(cases.theta0[:, None] / symbol(cases, np.zeros(len(cases)), omega_p))
            + varying * np.abs(cases.dtheta[:, None] / symbol(cases, cases.omega, omega_p))
        )
        total += terms.sum(axis=1)
        # Envelopes (maxima over a few modes) so that zeros of sin(Ωl) do not fool the fit.
        last += terms[:, -8:].max(axis=1)
        middle += terms[:, disc.modes - 8:disc.modes].max(axis=1)
    with np.errstate(divide="ignore", invalid="ignore"):
        exponent = np.log(middle / last) / np.log(2.0)
        remainder = np.where(exponent > 1, last * 4 * disc.modes / (exponent - 1), np.inf)
    return total + np.where(last > 0, remainder, 0.0)


def _rounded_period(minimum, span):
    """Round λ up to span·2^{j/4} (a few discrete periods, so batches share them)."""
    steps = np.ceil(4 * np.log2(np.maximum(minimum / span, 1.0)) + 1e-12)
    return span * 2 ** (steps / 4)


def choose_discretisation(cases: Cases, load: LoadDistribution, tolerance: float,
                          static: Roots, dynamic: Roots) -> list[Discretisation | None]:
    """Per-case λ and n meeting *tolerance* (relative) on the displacement profiles; None for a
    case that would need more than :data:`MAX_MODES` modes to resolve its shortest length
    over its period (its work is bounded before anything is allocated).

    λ: the train plus the distance over which the slowest decay rate α reduces the response by
    tolerance/4, λ ≥ 2 l_t + ln(4/tol)/α.  n: from Ω_max = 16·max|r| (+ 2κ for a phased load),
    resolving every length scale, doubled until the omitted modes sum to ≤ tol/4 of
    θ₀/k + |Δθ/a|.
    """
    slowest = np.minimum(static.slowest_decay, dynamic.slowest_decay)
    if np.any(slowest <= 0):
        raise NoDecayError("choose_discretisation needs decaying responses (c > 0 or ω below "
                           "cut-off)")
    span = 2 * cases.half_length
    with np.errstate(over="ignore", divide="ignore", invalid="ignore"):
        period = _rounded_period(span + np.log(4 / tolerance) / slowest, span)
        # Ω_max resolves every length scale 16 times over, about the load's centre κ when
        # its varying part is phased (its spectrum is ĝ(Ω − κ)).
        fastest = (16 * np.maximum(static.largest_wavenumber, dynamic.largest_wavenumber)
                   + 2 * load.phase_wavenumber(cases.imperfection_wavenumber))
        needed = np.maximum(np.ceil(fastest * period / (2 * np.pi)), 64)
    resolvable = np.isfinite(period) & np.isfinite(needed) & (needed <= MAX_MODES)
    modes = np.where(resolvable, 2 ** np.ceil(np.log2(np.where(resolvable, needed, 1))),
                     0).astype(np.int64)
    scale = np.abs(cases.theta0 / cases.foundation_stiffness) + np.abs(
        cases.dtheta / dynamic.dynamic_stiffness
    )
    pending = np.flatnonzero(resolvable)
    while pending.size:
        bounds = np.array([
            tail_bound(cases.subset([i]), load, Discretisation(period[i], modes[i]))[0]
            for i in pending
        ])
        done = (bounds <= tolerance / 4 * scale[pending]) | (modes[pending] >= MAX_MODES)
        modes[pending[~done]] *= 2
        pending = pending[~done]
    return [Discretisation(float(lam), int(n)) if ok else None
            for lam, n, ok in zip(period, modes, resolvable, strict=True)]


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
    prepared = prepare(cases, load)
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
            exhausted = missed & (hopeless | np.array([chosen[i].modes >= MAX_MODES
                                                       for i in pending]))
            status[ok[pending[exhausted]]] = STATUS_TOLERANCE_NOT_MET
            refine = missed & ~exhausted
            for i, more_modes in zip(pending[refine], (truncation > wrap)[refine], strict=True):
                chosen[i] = (Discretisation(chosen[i].period, 2 * chosen[i].modes)
                             if more_modes else chosen[i].doubled())
            pending = pending[refine]
        bad = ok[status[ok] != "ok"]
        for name in SUMMARY_FIELDS:
            out[name][bad] = np.nan
    out["status"] = status
    out["omega0"] = cases.cutoff_frequency
    out["v_cr"] = cases.critical_speed
    return out


def _summarise_batches(cases: Cases, load: LoadDistribution,
                       chosen: list[Discretisation], exact: bool) -> dict:
    """Solve the cases grouped by discretisation, in batches bounded in memory."""
    out: dict[str, np.ndarray] = {}
    for disc in sorted(set(chosen), key=lambda d: (d.period, d.modes)):
        group = np.flatnonzero([d == disc for d in chosen])
        per_batch = max(1, _MAX_ELEMENTS // (2 * disc.fft_size))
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
    options = ("tolerance", "discretisation", "error_bound")
    statuses = ("supercritical", "resonant", STATUS_NO_DECAY, STATUS_PERIOD_TOO_SHORT,
                STATUS_TOLERANCE_NOT_MET, STATUS_ERROR_ABOVE_BOUND, STATUS_UNRESOLVED)
    estimates = ESTIMATES
    units = DISCRETISATION_UNITS

    def summarise(self, cases: Cases, load: LoadDistribution, options: SolverOptions) -> dict:
        return summarise_spectral(cases, load, tolerance=options.tolerance,
                                  discretisation=options.discretisation,
                                  error_bound=options.error_bound)

    def single(self, cases: Cases, load: LoadDistribution, xi, options: SolverOptions
               ) -> SingleCase:
        summary = self.summarise(cases, load, options)
        if summary["status"][0] != "ok":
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
