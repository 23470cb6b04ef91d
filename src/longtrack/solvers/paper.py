"""The paper's own method, eqs. (16)–(19), kept literally as the reference: a real Fourier series
on [0, λ] with the train centred at λ/2, one 4×4 linear system per mode (eq. 17), the mean term
from eq. (18); the constant part from eq. (10), like the paper.

Eq. (19) as printed has P₁ = (m v² − EA) Ω_i² − m ω² + k.  Substituting the series (16) into
eq. (15) gives, for the cos Ω_i ξ terms of the first equation,

    A_i [(EA − m v²) Ω_i² − m ω² + k] + B_i [−c v Ω_i] + C_i [c ω] + D_i [−2 m v ω Ω_i] = a_i,

because d²/dξ² brings −Ω_i² and the bar term of eq. (15) is (m v² − EA)·U''.  So
P₁ = (EA − m v²) Ω_i² − m ω² + k: the printed sign of the first term is a slip.  With it, the
bar's stiffness acts as a negative spring (a spurious resonance at Ω_i² = (k − m ω²)/(EA − m v²)).
The corrected P₁ is the default; ``p1="printed"`` keeps the printed one for comparison.
P₂ … P₅ are as printed.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from longtrack.core.cases import Cases, characteristic_roots
from longtrack.core.solution import SUMMARY_FIELDS, summarise
from longtrack.core.statuses import (
    STATUS_ERROR_ABOVE_BOUND,
    STATUS_NO_DECAY,
    STATUS_OK,
    STATUS_PERIOD_TOO_SHORT,
    STATUS_RESONANT,
    STATUS_SUPERCRITICAL,
    STATUS_UNRESOLVED,
)
from longtrack.loads.shapes import LoadDistribution
from longtrack.solvers.base import (
    Discretisation,
    SingleCase,
    Solver,
    check_choice,
    evaluate_profiles,
)
from longtrack.solvers.closed import closed_evaluator
from longtrack.solvers.options import P1_FORMS, PaperOptions
from longtrack.solvers.spectral import DISCRETISATION_UNITS, ESTIMATES, summarise_spectral

__all__ = ["mode_coefficients", "PaperSeries", "PaperSolver", "PAPER_MAX_MODES"]

#: Largest number of modes the paper solver takes: it sums every mode at every point of the
#: period's grid, work ∝ modes²; a case asking more is 'unresolved'.
PAPER_MAX_MODES = 2**14
_BLOCK_VALUES = 2**21  # angles per block of points


def mode_coefficients(case: Cases, wavenumber: np.ndarray, p1: str = "corrected"):
    """P₁ … P₅ of eq. (19) for one case at wavenumbers Ω_i [rad/m]; see the module docstring."""
    check_choice("p1", p1, P1_FORMS)
    ea = float(case.axial_stiffness[0])
    m = float(case.mass_per_length[0])
    v = float(case.speed[0])
    c = float(case.foundation_damping[0])
    k = float(case.foundation_stiffness[0])
    omega = float(case.omega[0])
    bar = (ea - m * v**2) if p1 == "corrected" else (m * v**2 - ea)
    P1 = bar * wavenumber**2 - m * omega**2 + k
    P2 = -c * v * wavenumber
    P3 = np.full_like(wavenumber, c * omega)
    P4 = -2 * m * v * omega * wavenumber
    P5 = k - m * omega**2
    return P1, P2, P3, P4, P5


@dataclass(frozen=True)
class PaperSeries:
    """U_c, U_s of eq. (16) for one case: mean terms U₁₀/2, U₂₀/2 and A_i, B_i, C_i, D_i."""

    discretisation: Discretisation
    mean_cos: float
    mean_sin: float
    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray

    @classmethod
    def solve(cls, case: Cases, load: LoadDistribution, discretisation: Discretisation,
              p1: str = "corrected") -> PaperSeries:
        """Solve eqs. (17) and (18) mode by mode for the varying load Δθ·g(ξ)."""
        if len(case) != 1:
            raise ValueError("the paper solver takes one case at a time")
        lam = discretisation.period
        if not discretisation.fits(case.half_length[0]):
            raise ValueError(f"period {lam} m must exceed the train length "
                             f"{2 * case.half_length[0]} m")
        i = np.arange(1, discretisation.modes + 1)
        omega_i = 2 * np.pi * i / lam
        dtheta = float(case.dtheta[0])
        half = float(case.half_length[0])
        # a_i − i b_i = (2/λ)∫_0^λ Δθ e^{−iΩ_i ξ'} dξ', ξ' = ξ + λ/2 (train centred at λ/2).
        transform = load.fourier_transform(omega_i, half) * np.where(i % 2 == 0, 1.0, -1.0)
        a = 2 * dtheta / lam * transform.real
        b = -2 * dtheta / lam * transform.imag
        a0 = 2 * dtheta / lam * load.fourier_transform(np.zeros(1), half).real[0]
        P1, P2, P3, P4, P5 = mode_coefficients(case, omega_i, p1)
        matrices = np.stack([
            np.stack([P1, P2, P3, P4], axis=-1),
            np.stack([-P2, P1, -P4, P3], axis=-1),
            np.stack([-P3, -P4, P1, P2], axis=-1),
            np.stack([P4, -P3, -P2, P1], axis=-1),
        ], axis=-2)  # (n, 4, 4): eq. (17)
        rhs = np.stack([a, b, np.zeros_like(a), np.zeros_like(a)], axis=-1)[..., None]
        A, B, C, D = np.linalg.solve(matrices, rhs)[..., 0].T
        denominator = P5**2 + P3[0] ** 2
        U10 = a0 * P5 / denominator  # eq. (18)
        U20 = a0 * P3[0] / denominator
        return cls(discretisation, U10 / 2, U20 / 2, A, B, C, D)

    def evaluate(self, xi: np.ndarray, order: int = 0) -> np.ndarray:
        """d^q U/dξ^q [m^{1−q}] at ξ [m] (train centre 0), U = U_c − i·U_s (eq. 14)."""
        lam = self.discretisation.period
        omega_i = 2 * np.pi * np.arange(1, self.discretisation.modes + 1) / lam
        xi = np.asarray(xi, dtype=float)
        flat = xi.ravel()
        out = np.empty(flat.shape, dtype=complex)
        width = max(1, _BLOCK_VALUES // omega_i.size)  # points per block (bounded memory)
        for start in range(0, flat.size, width):
            angle = np.multiply.outer(flat[start:start + width] + lam / 2, omega_i)
            # d^q/dξ^q of cos and sin: rotate the phase by q·π/2.
            cos_q = omega_i**order * np.cos(angle + order * np.pi / 2)
            sin_q = omega_i**order * np.sin(angle + order * np.pi / 2)
            u_cos = cos_q @ self.A + sin_q @ self.B
            u_sin = cos_q @ self.C + sin_q @ self.D
            if order == 0:
                u_cos = u_cos + self.mean_cos
                u_sin = u_sin + self.mean_sin
            out[start:start + width] = u_cos - 1j * u_sin
        return out.reshape(xi.shape)


def paper_evaluator(case: Cases, load: LoadDistribution, series: PaperSeries):
    """u₀ as eq. (10) (the closed form with c = 0, which equals it), U from the 4×4 series."""
    undamped = Cases(**{**case.__dict__, "foundation_damping": np.zeros(1)})
    static_roots = characteristic_roots(undamped, np.zeros(1))
    dynamic_roots = characteristic_roots(undamped, undamped.omega)
    closed = closed_evaluator(undamped, static_roots, dynamic_roots, load)

    def evaluate(xi, orders, static=True, dynamic=True):
        constant = (closed(xi, orders, dynamic=False) if static
                    else [(None, None)] * len(orders))
        return [(a, series.evaluate(xi, order) if dynamic else None)
                for (a, _), order in zip(constant, orders, strict=True)]

    return evaluate


def _period_grid(disc: Discretisation) -> np.ndarray:
    """ξ_j = −λ/2 + jλ/N [m], the FFT grid of the period."""
    size = disc.fft_size
    return -disc.period / 2 + disc.period * np.arange(size) / size


class PaperSolver(Solver):
    """Eqs. (17)–(19) literally, one 4×4 system per mode, case by case: the reference.  The
    error estimate is that of the same truncated series computed spectrally (identical to it,
    see the tests)."""

    name = "paper"
    description = "eqs. (17)-(19) literally, one 4x4 system per mode (the reference; slow)"
    Options = PaperOptions
    in_phase_only = True
    statuses = (STATUS_SUPERCRITICAL, STATUS_RESONANT, STATUS_NO_DECAY, STATUS_PERIOD_TOO_SHORT,
                STATUS_ERROR_ABOVE_BOUND, STATUS_UNRESOLVED)
    estimates = ESTIMATES
    units = DISCRETISATION_UNITS

    def solve_batch(self, cases: Cases, load: LoadDistribution, options: PaperOptions
                    ) -> dict:
        rows = [self._summary(cases.subset([i]), load, options)[0] for i in range(len(cases))]
        return {key: np.array([row[key] for row in rows]) for key in rows[0]}

    def single(self, cases: Cases, load: LoadDistribution, xi, options: PaperOptions
               ) -> SingleCase:
        row, series = self._summary(cases, load, options)
        summary = {key: np.atleast_1d(value) for key, value in row.items()}
        if series is None:
            return SingleCase(summary)
        disc = series.discretisation
        grid = _period_grid(disc) if xi is None else np.asarray(xi, dtype=float)
        profiles = evaluate_profiles(paper_evaluator(cases, load, series), grid)
        return SingleCase(summary, grid, profiles,
                          {"period": disc.period, "modes": disc.modes, "p1": options.p1})

    @staticmethod
    def _summary(case: Cases, load: LoadDistribution, options: PaperOptions):
        """(summary row of one case, its series or None when the status is not 'ok').  The
        status and the estimates are those of the same truncated series computed spectrally:
        'no_decay' (undamped above cut-off, no period is long enough), 'period_too_short',
        'error_above_bound'."""
        if not load.in_phase:
            raise ValueError("the paper's real Fourier series (eqs. 16-17) takes a varying load "
                             "in phase along the train; use the closed or spectral solver")
        disc = options.discretisation
        spectral = summarise_spectral(case, load, discretisation=disc,
                                      error_bound=options.error_bound)
        status = str(spectral["status"][0])
        if status == STATUS_OK and disc.modes > PAPER_MAX_MODES:
            status = STATUS_UNRESOLVED
        common = {"status": status, **{name: float(spectral[name][0]) for name in ESTIMATES}}
        if status != STATUS_OK:
            return {**{name: np.nan for name in SUMMARY_FIELDS}, **common}, None
        series = PaperSeries.solve(case, load, disc, options.p1)
        grid = np.sort(np.concatenate([_period_grid(disc),
                                       load.search_points(float(case.half_length[0]))]))
        result = summarise(paper_evaluator(case, load, series), grid[None, :],
                           case.axial_stiffness)
        row = {name: float(result[name][0]) for name in SUMMARY_FIELDS}
        return {**row, **common}, series
