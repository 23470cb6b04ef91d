"""A load whose every point meets the fixed imperfection at its own phase: g(ξ)·e^{iκξ} (each
wheel at ξ_j is at x = ξ_j + vt, so its varying load is Re(ΔF·e^{+iκξ_j}·e^{iωt}))."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from longtrack.core.cases import Roots
from longtrack.loads.axles import AxleLoads
from longtrack.loads.shapes import LoadDistribution, UniformLoad, point_load_convolver

__all__ = ["PhasedLoad"]


def _phased_step(roots: Roots, kappa, xi, start, orders) -> list[np.ndarray]:
    """d^q/dξ^q of ∫_a^∞ e^{iκs}·G(ξ − s) ds, a = *start*: the response to a load e^{iκs}
    beginning at a [m/N·m, per unit Δθ], from the two exponentials of G (no series).

    For ξ ≥ a it is e^{iκξ}/A − G(0)·e^{iκa}·e^{r₋(ξ−a)}/(iκ − r₋), for ξ < a
    −G(0)·e^{iκa}·e^{r₊(ξ−a)}/(iκ − r₊), with A = D κ² − i b κ + a_ω the symbol of eq. (12) at
    U ∝ e^{iκξ} (= k + EA κ² when ω = κ v: the load stands still in the fixed frame).
    """
    kappa = np.asarray(kappa, dtype=complex)[:, None]
    x = xi - start
    ahead = x >= 0
    root = np.where(ahead, roots.ahead[:, None], roots.behind[:, None])
    symbol = (roots.effective_stiffness[:, None] * kappa**2
              - 1j * roots.first_order[:, None] * kappa + roots.dynamic_stiffness[:, None])
    edge = -roots.green_amplitude[:, None] * np.exp(1j * kappa * start + root * x) / (
        1j * kappa - root)
    forced = np.exp(1j * kappa * xi) / symbol
    return [np.where(ahead, (1j * kappa) ** q * forced, 0.0) + root**q * edge for q in orders]


@dataclass(frozen=True)
class PhasedLoad(LoadDistribution):
    """A load shape whose varying part each point of the train meets at its own phase.

    A vertical imperfection s(x) = s₀ cos κx is fixed to the track (κ = 2π/L_s); a wheel at
    ξ_j (moving frame, + ahead) is at x = ξ_j + v t, so its varying load is
    ΔF_j cos(κ ξ_j + ω t) = Re(ΔF_j e^{+iκξ_j} e^{iωt}), ω = κ v.  The varying shape is
    g(ξ)·e^{iκξ}; its transform is ĝ(Ω − κ).  The constant part is *base* unchanged.  The
    paper's in-phase load (eq. 13) is the case κ ξ_j ∈ 2πℤ for every axle.

    Parameters
    ----------
    base : LoadDistribution
        The shape over the train: :class:`AxleLoads` (``axles_phased``) or
        :class:`UniformLoad` (``distributed_phased``).
    """

    base: LoadDistribution
    in_phase = False

    @property
    def closed_form(self) -> bool:
        return isinstance(self.base, AxleLoads | UniformLoad)

    def fourier_transform(self, wavenumber, half_length):
        return self.base.fourier_transform(wavenumber, half_length)

    def green_convolution(self, roots, half_length, xi, orders):
        return self.base.green_convolution(roots, half_length, xi, orders)

    def green_convolver(self, roots, half_length):
        return self.base.green_convolver(roots, half_length)

    def dynamic_fourier_transform(self, wavenumber, half_length, kappa):
        # Wavenumbers Ω (m,), κ per case (n,): ĝ(Ω − κ) of shape (n, m).
        shifted = np.asarray(wavenumber)[None, :] - np.asarray(kappa, dtype=float)[:, None]
        return self.base.fourier_transform(shifted, half_length)

    def dynamic_green_convolver(self, roots, half_length, kappa):
        if isinstance(self.base, AxleLoads):
            positions = np.asarray(self.base.positions)
            phase = np.exp(1j * np.asarray(kappa)[:, None] * positions)
            return point_load_convolver(roots, positions, phase, self.base._weight(half_length))
        if isinstance(self.base, UniformLoad):
            half = np.asarray(half_length)[:, None]

            def convolve(xi, orders):
                rear = _phased_step(roots, kappa, xi, -half, orders)
                front = _phased_step(roots, kappa, xi, half, orders)
                return [r - f for r, f in zip(rear, front, strict=True)]

            return convolve
        raise NotImplementedError(f"{type(self.base).__name__} has no phased closed form; "
                                  "use 'spectral'")

    def dynamic_green_convolution(self, roots, half_length, kappa, xi, orders):
        return self.dynamic_green_convolver(roots, half_length, kappa)(xi, orders)

    def breakpoints(self, half_length):
        return self.base.breakpoints(half_length)

    def search_points(self, half_length):
        return self.base.search_points(half_length)

    def phase_wavenumber(self, kappa):
        # Point loads only weigh each axle's exponentials by a constant phase: no new length
        # scale.  A load spread over the train is forced like e^{iκξ}.
        kappa = np.asarray(kappa, dtype=float)
        return np.zeros_like(kappa) if isinstance(self.base, AxleLoads) else kappa

    @property
    def axle_positions(self):
        return self.base.axle_positions

    def validate(self, half_length):
        self.base.validate(half_length)

    def singular_part(self):
        singular = self.base.singular_part()
        return None if singular is None else PhasedLoad(singular)

