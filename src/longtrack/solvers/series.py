"""The Fourier series of eqs. (16)–(18) on a period λ in complex form: wavenumbers, the symbol of
eq. (12), the series of a load's continuous part, its tail bound, and the choice of λ and n for a
tolerance."""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from longtrack.core.cases import Cases, Roots
from longtrack.core.layered import layered_polynomial, prepare_track
from longtrack.core.statuses import NoDecayError
from longtrack.loads.shapes import LoadDistribution
from longtrack.solvers.base import (
    Discretisation,
)
from longtrack.solvers.closed import closed_form_evaluator

__all__ = ["MAX_MODES", "MAX_BATCH_ELEMENTS", "wavenumbers", "symbol",
           "series_load", "SpectralSeries", "tail_bound", "choose_discretisation"]


#: Largest number of modes the automatic choice may take (and a fixed one may have): it
#: bounds every case's work and memory (FFT of 4·MAX_MODES points for the wrap estimate).
MAX_MODES = 2**17


MAX_BATCH_ELEMENTS = 2**22  # complex values per batch of cases (memory bound)


#: Points summed per matrix product in SpectralSeries.evaluate (a fixed shape, so that a
#: point's rounding does not depend on how many are evaluated together).
_POINTS_PER_PRODUCT = 16



def wavenumbers(discretisation: Discretisation) -> np.ndarray:
    """Ω_p = 2πp/λ [rad/m] for p = −n … n (eq. 16)."""
    p = np.arange(-discretisation.modes, discretisation.modes + 1)
    return 2 * np.pi * p / discretisation.period


def symbol(cases: Cases, omega, wavenumber) -> np.ndarray:
    """S(Ω) [N/m²] of eq. (12) for U ∝ e^{iΩξ}, shape (n_cases, n_modes): the load over the
    rail's response, P/(F + B) on a two-layer track (:mod:`longtrack.core.layered`)."""
    if cases.layered.any():
        value, _, rail, _ = layered_polynomial(cases, omega, 1j * np.asarray(wavenumber)[None, :])
        return value / rail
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
    _run_cache: dict = field(default_factory=dict, init=False, repr=False, compare=False)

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
            prepared = prepare_track(cases)
            evaluator = closed_form_evaluator(cases, prepared.static, prepared.dynamic,
                                              carried.singular)
        return cls(discretisation, static, dynamic, evaluator)

    def _with_exact(self, xi, orders, parts, static=True, dynamic=True):
        if self.exact is None:
            return parts
        exact = self.exact(xi, orders, static=static, dynamic=dynamic)
        return [(None if a is None else a + c, None if b is None else b + d)
                for (a, b), (c, d) in zip(parts, exact, strict=True)]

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

    def _run_wavenumbers(self) -> tuple[np.ndarray, np.ndarray]:
        """Ω_{bB} (b = 0 … outer−1) and Ω_j − Ω_0 (j = 0 … B−1) [rad/m], B = ⌊√(2n)⌋ + 1: the
        runs of modes :meth:`evaluate` sums."""
        omega_p = wavenumbers(self.discretisation)
        inner = math.isqrt(omega_p.size - 1) + 1
        return omega_p[::inner], omega_p[:inner] - omega_p[0]

    def _runs(self, order: int) -> tuple[np.ndarray, np.ndarray]:
        """The coefficients (iΩ_p)^q·Û_p of u₀ and U of order q as (n_cases, outer, B) arrays,
        [b, j] = mode bB + j (zero past the last mode); kept per order."""
        if order not in self._run_cache:
            omega_p = wavenumbers(self.discretisation)
            coarse, fine = self._run_wavenumbers()

            def runs(coefficients):
                padded = np.zeros((coefficients.shape[0], coarse.size * fine.size),
                                  dtype=complex)
                padded[:, :omega_p.size] = coefficients * (1j * omega_p) ** order
                return padded.reshape(-1, coarse.size, fine.size)

            self._run_cache[order] = (runs(self.static), runs(self.dynamic))
        return self._run_cache[order]

    def evaluate(self, xi, orders, static=True, dynamic=True
                 ) -> list[tuple[np.ndarray, np.ndarray]]:
        """[(d^q u₀/dξ^q, d^q U/dξ^q) at ξ [m] of shape (n_cases, p)] by direct summation,
        :data:`_POINTS_PER_PRODUCT` points at a time (memory: cases × √(2n+1) × those points);
        a part *static* or *dynamic* does not ask for is None.

        The modes are taken in runs of B ≈ √(2n+1): Ω_{bB+j} = Ω_{bB} + (Ω_j − Ω_0), so that
        e^{iξΩ_p} = e^{iξΩ_{bB}}·e^{iξ(Ω_j − Ω_0)} takes 2√(2n+1) exponentials per point instead
        of 2n+1, and the sum over j is a matrix product.
        """
        xi = np.asarray(xi, dtype=float)
        runs = [self._runs(order) for order in orders]
        coarse, fine = self._run_wavenumbers()
        points = xi.shape[1]
        # Blocks of exactly _POINTS_PER_PRODUCT points (the last padded with its last point):
        # the matrix product's rounding may depend on its shape, so a point's value must not
        # depend on how many others are evaluated with it (chunking, candidate counts).
        padded = -(-points // _POINTS_PER_PRODUCT) * _POINTS_PER_PRODUCT
        xi_padded = np.concatenate([xi, np.repeat(xi[:, -1:], padded - points, axis=1)], axis=1)
        shape = (xi.shape[0], padded)
        out = [(np.empty(shape) if static else None,
                np.empty(shape, dtype=complex) if dynamic else None) for _ in orders]
        for start in range(0, padded, _POINTS_PER_PRODUCT):
            block = slice(start, start + _POINTS_PER_PRODUCT)
            at = xi_padded[:, block, None]
            starts = np.exp(1j * at * coarse).transpose(0, 2, 1)  # (n, outer, p)
            steps = np.exp(1j * at * fine).transpose(0, 2, 1)     # (n, B, p)
            for (constant, varying), (static_runs, dynamic_runs) in zip(out, runs, strict=True):
                if constant is not None:
                    constant[:, block] = np.sum(starts * (static_runs @ steps), axis=1).real
                if varying is not None:
                    varying[:, block] = np.sum(starts * (dynamic_runs @ steps), axis=1)
        out = [tuple(None if part is None else part[:, :points] for part in pair) for pair in out]
        return self._with_exact(xi, orders, out, static, dynamic)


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
    scale = np.abs(cases.theta0 / static.dynamic_stiffness) + np.abs(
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

