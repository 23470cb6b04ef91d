"""The harmonic operators, transforms and compiled kernels of the bilinear track's periodic
state (:mod:`longtrack.solvers.periodic`): the march of the material lines, the elastic track's
tridiagonal systems per time harmonic with their transparent ends, the change between line
samples and harmonics, and the maxima over a period.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from longtrack.core.cases import Cases
from longtrack.solvers.compiled_law import compiled_return_mapping

__all__ = ["march_lines", "Track", "samples", "harmonics_of", "extremes", "interpolate", "REFINE",
           "peak_sampling", "SingularHarmonics", "SINGULAR_PIVOT"]

#: Phases per line on which the maxima over the period are taken.
REFINE = 16
#: Phases per line on which the points where those maxima may lie are found.
SCREEN = 2
#: Smallest pivot of a harmonic system, relative to its largest diagonal term, that the
#: unpivoted factorisation accepts: below it round-off is amplified by more than 10¹⁰ (the
#: answers would keep fewer than 6 digits), and at 0 the system is singular (a NaN).
SINGULAR_PIVOT = 1e-10


class SingularHarmonics(ArithmeticError):
    """A time harmonic's tridiagonal system is singular to working precision: its smallest
    pivot relative to its largest diagonal term (:attr:`smallest_pivot`) is below
    :data:`SINGULAR_PIVOT`."""

    def __init__(self, smallest_pivot: float):
        super().__init__(f"a harmonic system of the periodic state is singular: smallest "
                         f"relative pivot {smallest_pivot:.1e} < {SINGULAR_PIVOT:g}")
        self.smallest_pivot = smallest_pivot


@njit(cache=True)
def march_lines(displacement, stiffness, plastic, slip, source):  # pragma: no cover - compiled
    """u_p on every (node, line) from u there, each line marched from the last node (ahead,
    no slip) to the first; *source* on each the node where its line last slipped (−1 if it
    has not: the march's derivative, u_p there following u at that node); returns the lowest
    and highest node where a line slipped (−1, −1 if none)."""
    nodes, lines = displacement.shape
    carried = np.zeros(lines)
    slipped_at = np.full(lines, -1)
    rearmost, foremost = -1, -1
    for i in range(nodes - 1, -1, -1):
        for q in range(lines):
            _, new = compiled_return_mapping(displacement[i, q], carried[q], stiffness[i],
                                             plastic[i])
            if new != carried[q]:
                rearmost = i
                slipped_at[q] = i
                if foremost < 0:
                    foremost = i
            carried[q] = new
            slip[i, q] = new
            source[i, q] = slipped_at[q]
    return rearmost, foremost


def _transparent_root(lower, diagonal, upper, inside: bool):
    """The root z of lower + diagonal·z + upper·z² = 0 inside (|z| < 1) or outside the unit
    circle, per harmonic: W_j = z^j decays ahead (inside) or behind (outside)."""
    root = np.sqrt(diagonal * diagonal - 4 * upper * lower)
    first, second = (-diagonal + root) / (2 * upper), (-diagonal - root) / (2 * upper)
    smaller = np.abs(first) < np.abs(second)
    return np.where(smaller == inside, first, second)


@njit(cache=True)
def _factor(lower, diagonal, upper):  # pragma: no cover - compiled
    """LU factors of tridiagonal systems (one per row of the arrays; Thomas, no pivoting: the
    second-difference term 2D/h² dominates every diagonal)."""
    ratio = np.empty_like(diagonal)
    pivot = np.empty_like(diagonal)
    for n in range(diagonal.shape[0]):
        pivot[n, 0] = diagonal[n, 0]
        for i in range(1, diagonal.shape[1]):
            ratio[n, i - 1] = upper[n, i - 1] / pivot[n, i - 1]
            pivot[n, i] = diagonal[n, i] - lower[n, i] * ratio[n, i - 1]
    return ratio, pivot


@njit(cache=True)
def _solve(lower, ratio, pivot, rhs):  # pragma: no cover - compiled
    """Solve the factored tridiagonal systems for *rhs* (overwritten with the solution)."""
    count, nodes = rhs.shape
    for n in range(count):
        rhs[n, 0] = rhs[n, 0] / pivot[n, 0]
        for i in range(1, nodes):
            rhs[n, i] = (rhs[n, i] - lower[n, i] * rhs[n, i - 1]) / pivot[n, i]
        for i in range(nodes - 2, -1, -1):
            rhs[n, i] -= ratio[n, i] * rhs[n, i + 1]
    return rhs


class Track:
    """The elastic track's harmonic operators on the ξ grid (module docstring)."""

    def __init__(self, case: Cases, xi: np.ndarray, under: np.ndarray, harmonics: int):
        h = xi[1] - xi[0]
        ea, mass = float(case.axial_stiffness[0]), float(case.mass_per_length[0])
        speed, omega = float(case.speed[0]), float(case.omega[0])
        effective = ea - mass * speed**2
        outside = (float(case.foundation_stiffness[0]), float(case.foundation_damping[0]))
        inside = (float(case.loaded_stiffness[0]), float(case.loaded_damping[0]))
        self.stiffness = outside[0] + under * (inside[0] - outside[0])
        damping = outside[1] + under * (inside[1] - outside[1])
        kappa = float(case.imperfection_wavenumber[0])
        frequency = np.arange(harmonics)[:, None] * omega

        def stencil(k, c):
            first = c * speed + 2j * mass * speed * frequency
            zeroth = k - mass * frequency**2 + 1j * frequency * c
            return (effective / h**2 - first / (2 * h), -2 * effective / h**2 - zeroth,
                    effective / h**2 + first / (2 * h))

        lower, diagonal, upper = (np.ascontiguousarray(np.broadcast_to(part, (harmonics,
                                                                              xi.size)))
                                  for part in stencil(self.stiffness, damping))
        diagonal = diagonal.copy()
        low_out, diag_out, up_out = (part[:, 0] for part in stencil(*outside))
        ahead = _transparent_root(low_out, diag_out, up_out, inside=True)
        behind = _transparent_root(low_out, diag_out, up_out, inside=False)
        diagonal[:, -1] += upper[:, -1] * ahead
        diagonal[:, 0] += lower[:, 0] / behind
        # Behind node 0 the slip pattern P_n(ξ₀)·e^{inκ(ξ − ξ₀)} the track keeps drives the
        # discrete particular solution G ρ^j (ρ = e^{inκh}); the ghost node carries it.
        rho = np.exp(1j * np.arange(harmonics) * kappa * h)
        particular = 1.0 / (low_out / rho + diag_out + up_out * rho)
        self.rear_factor = 1 - low_out * (1 / rho - 1 / behind) * particular
        self.lower, self.diagonal, self.upper = lower, diagonal, upper
        self.ratio, self.pivot = _factor(lower, diagonal, upper)
        with np.errstate(invalid="ignore", divide="ignore"):
            smallest = float(np.min(np.abs(self.pivot)) / np.max(np.abs(diagonal)))
        #: The smallest pivot relative to the largest diagonal term (NaN-free: 0 if not finite).
        self.smallest_pivot = smallest if np.isfinite(smallest) else 0.0
        if not self.smallest_pivot >= SINGULAR_PIVOT:
            raise SingularHarmonics(self.smallest_pivot)

    def slip_response(self, slip_harmonics: np.ndarray) -> np.ndarray:
        """W_n of the track's response to the slip's force k·u_p, from its harmonics P_n."""
        rhs = -self.stiffness * slip_harmonics
        rhs[:, 0] *= self.rear_factor
        return _solve(self.lower, self.ratio, self.pivot, rhs)


    def slipping_inverse(self, fraction: np.ndarray):
        """An inverse of (J − I) on harmonics for the fixed point's Newton steps, were a
        *fraction* of the lines at each node slipping there (J = fraction·R, R the slip's
        response −A⁻¹·k per harmonic, A the system's matrix): (fraction·R − I)⁻¹ =
        −k⁻¹·A·(A + k·fraction)⁻¹·k, one more tridiagonal system per harmonic.  Where the
        lines slip the track's own response to their slip is nearly the slip (its long waves
        barely resisted) and J − I nearly singular: this is what keeps GMRES short there."""
        ratio, pivot = _factor(self.lower, self.diagonal + self.stiffness * fraction,
                               self.upper)

        def apply(harmonics):
            solved = _solve(self.lower, ratio, pivot, harmonics * self.stiffness)
            out = self.diagonal * solved
            out[:, 1:] += self.lower[:, 1:] * solved[:, :-1]
            out[:, :-1] += self.upper[:, :-1] * solved[:, 1:]
            return -out / self.stiffness
        return apply


def samples(harmonics: np.ndarray, shift: np.ndarray, lines: int) -> np.ndarray:
    """u on (node, line) from its time harmonics W_n (n, node): u = Σ W_n e^{in(ψ − κξ)}."""
    spectrum = np.zeros((harmonics.shape[1], lines // 2 + 1), dtype=complex)
    spectrum[:, :harmonics.shape[0]] = (harmonics * shift).T
    return np.fft.irfft(spectrum * lines, n=lines, axis=1)


def harmonics_of(samples: np.ndarray, shift: np.ndarray, harmonics: int) -> np.ndarray:
    """The time harmonics P_n (n, node) of line samples (node, line) (inverse of samples; the
    Nyquist harmonic dropped)."""
    spectrum = np.fft.rfft(samples, axis=1)[:, :harmonics] / samples.shape[1]
    return spectrum.T * np.conj(shift)


def _on_phases(harmonics: np.ndarray, phases: int) -> np.ndarray:
    """Σ W_n e^{inψ} (harmonics (n, point)) on *phases* equally spaced ψ per point (point, ψ)."""
    spectrum = np.zeros((harmonics.shape[1], phases // 2 + 1), dtype=complex)
    spectrum[:, :harmonics.shape[0]] = harmonics.T
    return np.fft.irfft(spectrum * phases, n=phases, axis=1)


def _vertex_extremes(values: np.ndarray) -> list[tuple[np.ndarray, np.ndarray]]:
    """[(max, its correction), (min, its correction)] per row of periodic samples *values*, each
    sampled extremum carried to the vertex of the parabola through it and its neighbours."""
    out = []
    rows = np.arange(values.shape[0])
    for sign in (1.0, -1.0):
        at = np.argmax(sign * values, axis=1)
        middle = values[rows, at]
        before, after = values[rows, at - 1], values[rows, (at + 1) % values.shape[1]]
        curvature = before - 2 * middle + after
        with np.errstate(divide="ignore", invalid="ignore"):
            vertex = np.where(curvature != 0, middle - 0.125 * (after - before) ** 2 / curvature,
                              middle)
        refined_value = np.maximum(sign * vertex, sign * middle) * sign
        out.append((refined_value, np.abs(refined_value - middle)))
    return out


def _contenders(harmonics: np.ndarray, high: np.ndarray, low: np.ndarray, phases: int
                ) -> np.ndarray:
    """The points (bool per point) where the largest max, the largest −min or the largest range
    over the period of Σ W_n e^{inψ} may lie, and their neighbours, from the largest *high* and
    smallest *low* of its samples on *phases* phases: a point is left out only where a bound on
    its own extremum (the sampled one plus the most the function can rise between samples,
    ⅛ (Δψ)² max|f''| with max|f''| ≤ 2 Σ n²|W_n|, or |W_0| + 2 Σ |W_n| whichever is less) lies
    below what another point's samples already reach, by 10⁻⁶ of the largest value, far beyond
    the vertices' rounding."""
    orders = np.arange(harmonics.shape[0])[:, None]
    moduli = np.abs(harmonics)
    reach = 2 * moduli[1:].sum(axis=0)
    rise = 0.125 * (2 * np.pi / phases) ** 2 * 2 * (orders**2 * moduli).sum(axis=0)
    high_bound = np.minimum(high + rise, harmonics[0].real + reach)
    low_bound = np.maximum(low - rise, harmonics[0].real - reach)
    slack = 1e-6 * max(float(np.max(np.abs(high), initial=0.0)),
                       float(np.max(np.abs(low), initial=0.0)), 1e-300)
    may = ((high_bound >= high.max(initial=-np.inf) - slack)
           | (-low_bound >= (-low).max(initial=-np.inf) - slack)
           | (high_bound - low_bound >= (high - low).max(initial=-np.inf) - slack))
    may[1:] |= may[:-1].copy()
    may[:-1] |= may[1:].copy()
    return may


def extremes(harmonics: np.ndarray, lines: int) -> tuple[np.ndarray, np.ndarray]:
    """(max, its correction) and (min, its correction) over the period at each point of
    Σ W_n e^{inωt}: on REFINE·lines phases, each sampled extremum carried to the vertex of the
    parabola through it and its two neighbours (the error of a sampled extremum, ~(Δφ)²/8 of
    the amplitude, to ~(Δφ)⁴; the correction, what the vertex added, bounds it).

    Only the largest of them over the points are asked for (the largest max, −min and range,
    and at the largest the neighbours' values): the fine phases are taken where those may lie
    (:func:`_contenders`, from :data:`SCREEN` phases per line), elsewhere the extrema on the
    coarse phases (each within the largest, uncorrected): the same largest values as every
    point refined, for the screen's eighth of that work and the fine phases at 2.5 % of the
    points (12 of the bilinear study's cases, measured)."""
    coarse = _on_phases(harmonics, SCREEN * lines)
    high, low = coarse.max(axis=1), coarse.min(axis=1)
    contenders = _contenders(harmonics, high, low, SCREEN * lines)
    high_error, low_error = np.zeros_like(high), np.zeros_like(low)
    (fine_high, fine_high_error), (fine_low, fine_low_error) = _vertex_extremes(
        _on_phases(harmonics[:, contenders], REFINE * lines))
    high[contenders], high_error[contenders] = fine_high, fine_high_error
    low[contenders], low_error[contenders] = fine_low, fine_low_error
    return (high, high_error), (low, low_error)


def interpolate(points: np.ndarray, xi: np.ndarray, harmonics: np.ndarray) -> np.ndarray:
    """Harmonics (n, node) linearly interpolated to *points* [m]."""
    return np.array([np.interp(points, xi, part.real) + 1j * np.interp(points, xi, part.imag)
                     for part in harmonics])


def peak_sampling(envelope: np.ndarray, correction: np.ndarray, nodes: int) -> float:
    """How far the largest sampled value of *envelope* (nodes, then kink points) can lie below
    the true maximum, relative to it: the phase sampling's correction there, and at a node
    (not a kink, where u or N is smooth) ⅛ of its second difference (the most a parabola's
    vertex between the nodes can add)."""
    at = int(np.argmax(envelope))
    peak = float(envelope[at])
    if not peak > 0:
        return 0.0
    term = float(correction[at])
    if 0 < at < nodes - 1:
        term += abs(float(envelope[at - 1] - 2 * peak + envelope[at + 1])) / 8
    return term / peak
