"""Distributions of the longitudinal load along the train: the shape g(ξ), its transform, and
its convolution with the Green's function of eq. (12) where it is made of uniform pieces.

A distribution is a dimensionless shape g(ξ) [–], non-zero only on the train |ξ| ≤ l_t, whose mean
over the train is 1: the constant load is θ₀·g(ξ) and the varying load Δθ·g(ξ)·cos ωt [N/m]
(eqs. 1, 13).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from longtrack.core.cases import Roots

__all__ = ["LoadDistribution", "UniformLoad", "point_load_convolver", "SampledLoad", "StepLoad"]


class LoadDistribution:
    """Base class of load shapes g(ξ) [–] with mean 1 over the train."""

    #: True if :meth:`green_convolution` is available (closed-form solver).
    closed_form = False
    #: True if the varying load is in phase along the train (the paper's eq. 13); False if each
    #: point of the train meets the imperfection at its own phase (see :class:`PhasedLoad`).
    in_phase = True

    def fourier_transform(self, wavenumber: np.ndarray, half_length: float) -> np.ndarray:
        """ĝ(Ω) = ∫ g(ξ)·e^{−iΩξ} dξ [m] at wavenumbers Ω [rad/m] for a train of half-length l_t."""
        raise NotImplementedError

    def green_convolution(self, roots: Roots, half_length, xi, orders) -> list[np.ndarray]:
        """[d^q/dξ^q ∫ G(ξ − s)·g(s) ds for q in orders] [m^{2−q}/N], G the Green's function of
        eq. (12): the response to the load g(ξ) [N/m per unit θ].

        *roots* and *half_length* have shape (n,), *xi* shape (n, p); returns complex (n, p).
        """
        raise NotImplementedError(f"{type(self).__name__} has no closed form; use 'spectral'")

    def green_convolver(self, roots: Roots, half_length) -> Callable:
        """convolve(ξ, orders) = :meth:`green_convolution` (roots, half_length, ξ, orders), with
        what does not depend on ξ worked out once: a search evaluates it many times."""
        return lambda xi, orders: self.green_convolution(roots, half_length, xi, orders)

    def dynamic_fourier_transform(self, wavenumber, half_length, kappa) -> np.ndarray:
        """ĝ_v(Ω) [m] of the varying load's shape at wavenumbers Ω (m,): ĝ itself in phase
        (eq. 13); *kappa* is the imperfection's wavenumber κ = 2π/L_s [rad/m] per case (n,),
        *half_length* of shape (n, 1)."""
        return self.fourier_transform(wavenumber, half_length)

    def dynamic_green_convolution(self, roots: Roots, half_length, kappa, xi, orders
                                  ) -> list[np.ndarray]:
        """:meth:`green_convolution` for the varying load's shape (the same, in phase)."""
        return self.green_convolution(roots, half_length, xi, orders)

    def dynamic_green_convolver(self, roots: Roots, half_length, kappa) -> Callable:
        """:meth:`green_convolver` of :meth:`dynamic_green_convolution`."""
        return lambda xi, orders: self.dynamic_green_convolution(roots, half_length, kappa, xi,
                                                                 orders)

    @property
    def axle_positions(self) -> tuple[float, ...] | None:
        """ξ_j [m] of the axles if the shape is made of axle loads, else None."""
        return None

    def phase_wavenumber(self, kappa) -> np.ndarray:
        """The wavenumber [rad/m] the varying load's phase adds to the response's shortest
        length scale: 0 in phase, κ for a phased load."""
        return np.zeros_like(np.asarray(kappa, dtype=float))

    def breakpoints(self, half_length: float) -> np.ndarray:
        """Points ξ [m] where g or its derivative jumps (edges, axles): kept in maxima searches."""
        return np.array([-half_length, half_length])

    def search_points(self, half_length: float) -> np.ndarray:
        """The points every maxima search holds: the breakpoints, and where the rail force
        jumps (under a point load) also the float just below each, so that both one-sided
        limits are seen (the closed form takes x ≥ 0 as ahead of a point load)."""
        return self.breakpoints(half_length)

    def validate(self, half_length: float) -> None:
        """Raise ``ValueError`` if the shape does not fit a train of half-length l_t [m]."""

    def singular_part(self) -> LoadDistribution | None:
        """A part s of the shape with a closed form such that g − s is continuous (its jumps
        and point loads), or None.  The automatic spectral solver takes s exactly and only the
        continuous rest by Fourier series, so that the rail force, whose series converges like
        1/n at a jump, meets the tolerance as the displacement does."""
        return None


@dataclass(frozen=True)
class UniformLoad(LoadDistribution):
    """g = 1 on |ξ| ≤ l_t: the paper's load, spread uniformly over the train (section 2)."""

    closed_form = True

    def fourier_transform(self, wavenumber, half_length):
        # ∫_{−l}^{l} e^{−iΩξ} dξ = 2 sin(Ωl)/Ω
        return (2.0 * half_length * np.sinc(np.asarray(wavenumber) * half_length / np.pi)).astype(
            complex
        )

    def green_convolution(self, roots, half_length, xi, orders):
        half_length = np.asarray(half_length)[:, None]
        front = _primitive_of_green(roots, xi + half_length, orders)
        rear = _primitive_of_green(roots, xi - half_length, orders)
        return [f - r for f, r in zip(front, rear, strict=True)]

    def singular_part(self):
        return self


def _green_exponentials(roots: Roots, x: np.ndarray, powers) -> list[np.ndarray]:
    """[G(0)·r^p·e^{r x} for p in powers], r = r₋ for x ≥ 0 and r₊ for x < 0: the decaying
    root on each side, so the exponential never overflows."""
    root = np.where(x >= 0, roots.ahead[:, None], roots.behind[:, None])
    base = roots.green_amplitude[:, None] * np.exp(root * x)
    lowest = min(powers)
    if lowest < -1:
        raise ValueError("powers below -1 are not needed and not supported")
    value = base / root if lowest == -1 else base
    for _ in range(max(lowest, 0)):
        value = value * root
    by_power = {lowest: value}
    for power in range(lowest + 1, max(powers) + 1):  # integer powers by products
        value = value * root
        by_power[power] = value
    return [by_power[power] for power in powers]


def point_load_convolver(roots: Roots, positions: np.ndarray, amplitudes, weight) -> Callable:
    """convolve(ξ, orders) → [d^q/dξ^q of w·Σ_j A_j·G(ξ − ξ_j) for q in orders] for point loads
    at *positions* ξ_j (amplitudes A_j per case, shape (n, J), or 1), in O(J + p) per case
    instead of O(J·p), the sums over the axles made once for every ξ asked later.

    G(ξ − ξ_j) = G(0)·e^{r₋(ξ − ξ_j)} for the axles at or behind ξ and G(0)·e^{r₊(ξ − ξ_j)} for
    those ahead, so the sums over either side obey recurrences over the sorted axles,
    L_j = A_j + e^{r₋(ξ_j − ξ_{j−1})}·L_{j−1} and R_j = A_j + e^{−r₊(ξ_{j+1} − ξ_j)}·R_{j+1},
    whose factors are at most 1 in modulus (no overflow), and at ξ between ξ_j and ξ_{j+1}
    the response is G(0)·[e^{r₋(ξ − ξ_j)}·L_j + e^{r₊(ξ − ξ_{j+1})}·R_{j+1}].
    """
    order = np.argsort(positions, kind="stable")
    at = positions[order]
    count = at.size
    cases = roots.ahead.shape[0]
    amplitude = (np.ones((cases, count), dtype=complex) if amplitudes is None
                 else np.broadcast_to(amplitudes, (cases, count))[:, order])
    ahead, behind = roots.ahead[:, None], roots.behind[:, None]
    gaps = np.diff(at)[None, :]
    left = np.empty((cases, count), dtype=complex)
    right = np.empty((cases, count), dtype=complex)
    left[:, 0] = amplitude[:, 0]
    step_left = np.exp(ahead * gaps)
    for j in range(1, count):
        left[:, j] = amplitude[:, j] + step_left[:, j - 1] * left[:, j - 1]
    right[:, -1] = amplitude[:, -1]
    step_right = np.exp(-behind * gaps)
    for j in range(count - 2, -1, -1):
        right[:, j] = amplitude[:, j] + step_right[:, j] * right[:, j + 1]
    # The sums of the axles behind a point (index 0: none) and ahead of it (index J: none).
    behind_sums = np.concatenate([np.zeros((cases, 1)), left], axis=1)
    ahead_sums = np.concatenate([right, np.zeros((cases, 1))], axis=1)
    scale = np.asarray(weight)[:, None] * roots.green_amplitude[:, None]

    def convolve(xi, orders):
        # Axles at or behind each point (x = ξ − ξ_j ≥ 0 counts as ahead of the load, as G
        # does).
        index = np.searchsorted(at, xi, side="right")
        behind_sum = np.take_along_axis(behind_sums, index, axis=1)
        ahead_sum = np.take_along_axis(ahead_sums, index, axis=1)
        nearest_behind = at[np.maximum(index - 1, 0)]
        nearest_ahead = at[np.minimum(index, count - 1)]
        # (clipped where the side holds no axle, so that a fast root's exponential cannot
        # overflow)
        from_behind = np.where(index > 0, np.exp(ahead * np.maximum(xi - nearest_behind, 0.0)),
                               0.0) * behind_sum
        from_ahead = np.where(index < count,
                              np.exp(behind * np.minimum(xi - nearest_ahead, 0.0)),
                              0.0) * ahead_sum
        return [scale * (ahead**q * from_behind + behind**q * from_ahead) for q in orders]

    return convolve


def _primitive_of_green(roots: Roots, x: np.ndarray, orders) -> list[np.ndarray]:
    """d^q/dx^q of F(x) = ∫_{−∞}^{x} G: F = G(0)e^{r₊x}/r₊ (x < 0), 1/a + G(0)e^{r₋x}/r₋ (x ≥ 0)."""
    values = _green_exponentials(roots, x, [order - 1 for order in orders])
    return [
        value + np.where(x >= 0, 1.0 / roots.dynamic_stiffness[:, None], 0.0) if order == 0
        else value
        for order, value in zip(orders, values, strict=True)
    ]


@dataclass(frozen=True)
class SampledLoad(LoadDistribution):
    """A piecewise-linear shape through the points (ξ_i, g_i), zero outside them.

    Parameters
    ----------
    xi : tuple of float
        ξ_i [m], non-decreasing, within the train; a repeated ξ makes a jump.
    values : tuple of float
        g_i [–]; rescaled so that the mean over the train is 1.
    """

    xi: tuple[float, ...]
    values: tuple[float, ...]

    def __post_init__(self) -> None:
        xi = np.asarray(self.xi, dtype=float)
        values = np.asarray(self.values, dtype=float)
        if xi.ndim != 1 or xi.shape != values.shape or xi.size < 2:
            raise ValueError("xi and values must be 1-D sequences of equal length >= 2")
        if not (np.all(np.isfinite(xi)) and np.all(np.isfinite(values))):
            raise ValueError("xi and values must be finite")
        if np.any(np.diff(xi) < 0):
            raise ValueError("xi must be non-decreasing")
        integral = float(np.sum(np.diff(xi) * (values[1:] + values[:-1]) / 2))
        if integral <= 0:
            raise ValueError("the sampled load must have a positive integral")
        object.__setattr__(self, "xi", tuple(xi))
        object.__setattr__(self, "values", tuple(values))
        object.__setattr__(self, "_integral", integral)

    @classmethod
    def from_callable(
        cls, shape: Callable[[np.ndarray], np.ndarray], half_length: float, points: int = 2049
    ) -> SampledLoad:
        """Sample *shape*(ξ) at *points* evenly spaced ξ over the train |ξ| ≤ l_t [m]."""
        xi = np.linspace(-half_length, half_length, points)
        return cls(tuple(xi), tuple(np.asarray(shape(xi), dtype=float)))

    def validate(self, half_length):
        if abs(self.xi[0]) > half_length * (1 + 1e-12) or abs(self.xi[-1]) > half_length * (
            1 + 1e-12
        ):
            raise ValueError(f"sampled load extends beyond the train |xi| <= {half_length} m")

    def fourier_transform(self, wavenumber, half_length):
        # g'' = Σ Δs_i δ(ξ − ξ_i) + Σ J_i δ'(ξ − ξ_i) (slope and value jumps, including the
        # drops to zero at both ends), so ĝ(Ω) = −[Σ Δs_i e^{−iΩξ_i} + iΩ Σ J_i e^{−iΩξ_i}] / Ω².
        scale = 2.0 * half_length / self._integral
        xi = np.asarray(self.xi)
        values = np.asarray(self.values)
        nodes = np.concatenate([[xi[0]], xi, [xi[-1]]])
        padded = np.concatenate([[0.0], values, [0.0]])
        widths = np.diff(nodes)
        with np.errstate(divide="ignore", invalid="ignore"):
            slopes = np.where(widths > 0, np.diff(padded) / widths, 0.0)
        jumps = np.where(widths == 0, np.diff(padded), 0.0)
        slope_jumps = np.diff(slopes)  # at nodes[1:-1] == xi
        jump_at = nodes[:-1]
        wavenumber = np.asarray(wavenumber, dtype=float)
        w = wavenumber[..., None]
        with np.errstate(divide="ignore", invalid="ignore"):
            transform = -(
                (slope_jumps * np.exp(-1j * w * xi)).sum(-1)
                + 1j * wavenumber * (jumps * np.exp(-1j * w * jump_at)).sum(-1)
            ) / wavenumber**2
        return scale * np.where(wavenumber == 0, self._integral, transform)

    def breakpoints(self, half_length):
        return np.asarray(self.xi)

    def singular_part(self):
        xi = np.asarray(self.xi)
        padded = np.concatenate([[0.0], np.asarray(self.values), [0.0]])
        nodes = np.concatenate([[xi[0]], xi, [xi[-1]]])
        jumps = np.where(np.diff(nodes) == 0, np.diff(padded), 0.0)
        at = nodes[:-1]
        keep = jumps != 0
        return StepLoad(tuple(at[keep]), tuple(jumps[keep]), self._integral)


@dataclass(frozen=True)
class StepLoad(LoadDistribution):
    """Jumps of size J_i at ξ_i (Σ J_i = 0): g = w·Σ J_i·H(ξ − ξ_i), piecewise constant,
    w = 2 l_t / *integral* (the scale of the :class:`SampledLoad` it is the jumps of)."""

    positions: tuple[float, ...]
    sizes: tuple[float, ...]
    integral: float
    closed_form = True

    def _weight(self, half_length):
        return 2.0 * np.asarray(half_length, dtype=float) / self.integral

    def fourier_transform(self, wavenumber, half_length):
        # ∫ H(ξ − a) e^{−iΩξ} dξ = e^{−iΩa}/(iΩ) for a compact sum (Σ J = 0); −Σ J a at Ω = 0.
        wavenumber = np.asarray(wavenumber, dtype=float)
        at = np.asarray(self.positions)
        sizes = np.asarray(self.sizes)
        phases = np.exp(-1j * wavenumber[..., None] * at)
        with np.errstate(divide="ignore", invalid="ignore"):
            transform = (sizes * phases).sum(-1) / (1j * wavenumber)
        return self._weight(half_length) * np.where(wavenumber == 0, -(sizes * at).sum(),
                                                    transform)

    def green_convolution(self, roots, half_length, xi, orders):
        totals = [np.zeros(xi.shape, dtype=complex) for _ in orders]
        for position, size in zip(self.positions, self.sizes, strict=True):
            for total, term in zip(totals, _primitive_of_green(roots, xi - position, orders),
                                   strict=True):
                total += size * term
        weight = self._weight(half_length)[:, None]
        return [weight * total for total in totals]

    def breakpoints(self, half_length):
        return np.asarray(self.positions)

