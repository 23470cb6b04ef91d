"""Closed form on a track whose foundation under the train differs from that outside it
(UIC 774-3's loaded and unloaded track), exact by matching exponentials at ξ = ±l_t.

In the moving frame the loaded stretch is exactly the train, |ξ| ≤ l_t, so eq. (12),
D U″ + b U′ − a U = −q, has coefficients a, b of the loaded track (k_L, c_L) inside and of the
unloaded track (k_U, c_U) outside; D = EA − m v² is the same everywhere.  With P(ξ) the
response of an infinite loaded track to the load (any closed-form load, :mod:`longtrack.loads`):

    U = P(ξ) + C₁·e^{r₊ᴸ(ξ − l)} + C₂·e^{r₋ᴸ(ξ + l)}     |ξ| ≤ l
    U = A·e^{r₋ᵁ(ξ − l)}                                 ξ > l
    U = B·e^{r₊ᵁ(ξ + l)}                                 ξ < −l

U and U′ continuous at ±l give two equations for C₁, C₂ (A, B follow):

    (r₊ᴸ − r₋ᵁ)·C₁ + (r₋ᴸ − r₋ᵁ)·E₂·C₂ = r₋ᵁ·P(l) − P′(l)
    (r₊ᴸ − r₊ᵁ)·E₁·C₁ + (r₋ᴸ − r₊ᵁ)·C₂ = r₊ᵁ·P(−l) − P′(−l)

with E₁ = e^{−2l r₊ᴸ}, E₂ = e^{2l r₋ᴸ} (|E| ≤ 1: nothing overflows).  The same for the
constant part (ω = 0) and the varying part (ω, phased or not).  With k_L = k_U, c_L = c_U the
right-hand sides vanish (P is then the answer).
"""

from __future__ import annotations

import numpy as np

from longtrack.core.cases import Cases, Roots, characteristic_roots
from longtrack.core.maxima import scaled_parts

__all__ = ["segmented_response", "loaded_cases", "segmented_evaluator", "matching_terms"]


def loaded_cases(cases: Cases) -> Cases:
    """The cases with the loaded track's k, c as their foundation (the medium under the train)."""
    fields = {name: getattr(cases, name) for name in cases.__dataclass_fields__}
    fields["foundation_stiffness"] = cases.loaded_stiffness
    fields["foundation_damping"] = cases.loaded_damping
    return Cases(**fields)


def _matching(particular, inner: Roots, outer: Roots, half):
    """P(±l) (n, 2), C₁, C₂ (n, 1) and E₁, E₂ of the matching at ξ = ±l (module docstring)."""
    ends = np.concatenate([half, -half], axis=1)
    value, slope = particular(ends, (0, 1))
    behind_in, ahead_in = inner.behind[:, None], inner.ahead[:, None]
    behind_out, ahead_out = outer.behind[:, None], outer.ahead[:, None]
    e1 = np.exp(-2 * half * behind_in)
    e2 = np.exp(2 * half * ahead_in)
    a11, a12 = behind_in - ahead_out, (ahead_in - ahead_out) * e2
    a21, a22 = (behind_in - behind_out) * e1, ahead_in - behind_out
    f1 = ahead_out * value[:, :1] - slope[:, :1]
    f2 = behind_out * value[:, 1:] - slope[:, 1:]
    determinant = a11 * a22 - a12 * a21
    c1 = (f1 * a22 - a12 * f2) / determinant
    c2 = (a11 * f2 - a21 * f1) / determinant
    return value, c1, c2, e1, e2


def segmented_response(particular, inner: Roots, outer: Roots, half_length, xi, orders
                       ) -> list[np.ndarray]:
    """d^q U/dξ^q at *xi* (n, p) of the three-region solution, for q in *orders*.

    *particular*(x, orders) gives the infinite-inner-medium response P and its derivatives at
    points x (n, p); *inner*, *outer* the roots of the loaded and unloaded track.
    """
    half = np.asarray(half_length, dtype=float)[:, None]
    value, c1, c2, e1, e2 = _matching(particular, inner, outer, half)
    behind_in, ahead_in = inner.behind[:, None], inner.ahead[:, None]
    behind_out, ahead_out = outer.behind[:, None], outer.ahead[:, None]
    front = value[:, :1] + c1 + c2 * e2
    rear = value[:, 1:] + c1 * e1 + c2
    inside = np.abs(xi) <= half
    ahead = xi > half
    # Each exponential evaluated only where it decays (clipped arguments elsewhere).
    x_in = np.clip(xi, -half, half)
    grow_back = np.exp(behind_in * (x_in - half))
    grow_front = np.exp(ahead_in * (x_in + half))
    tail_front = np.exp(ahead_out * (np.maximum(xi, half) - half))
    tail_rear = np.exp(behind_out * (np.minimum(xi, -half) + half))
    particular_values = particular(xi, orders)
    out = []
    for order, p in zip(orders, particular_values, strict=True):
        inner_part = p + c1 * behind_in**order * grow_back + c2 * ahead_in**order * grow_front
        outer_part = np.where(ahead, front * ahead_out**order * tail_front,
                              rear * behind_out**order * tail_rear)
        out.append(np.where(inside, inner_part, outer_part))
    return out


def segmented_evaluator(cases: Cases, load):
    """evaluate(ξ, orders) → [(d^q u₀/dξ^q, d^q U/dξ^q)] on the loaded/unloaded track, as
    :func:`longtrack.solvers.closed.closed_evaluator` does on a uniform one."""
    loaded = loaded_cases(cases)
    zero = np.zeros(len(cases))
    static_in = characteristic_roots(loaded, zero)
    static_out = characteristic_roots(cases, zero)
    dynamic_in = characteristic_roots(loaded, cases.omega)
    dynamic_out = characteristic_roots(cases, cases.omega)
    half = cases.half_length
    kappa = cases.imperfection_wavenumber

    static_particular = load.green_convolver(static_in, half)
    dynamic_particular = load.dynamic_green_convolver(dynamic_in, half, kappa)

    def evaluate(xi, orders, static=True, dynamic=True):
        return scaled_parts(
            cases, orders,
            segmented_response(static_particular, static_in, static_out, half, xi, orders)
            if static else None,
            segmented_response(dynamic_particular, dynamic_in, dynamic_out, half, xi, orders)
            if dynamic else None)

    return evaluate


def matching_terms(cases: Cases, load) -> tuple[np.ndarray, np.ndarray]:
    """The size of the terms the matching adds up, per unit load: max(|P(±l)|, |C₁|, |C₂|) [m
    per N/m] of the constant and of the varying part of each case.

    Where the loaded stretch is lightly damped at its own moving cut-off, its two roots nearly
    merge: P and the C-terms grow like 1/(r₊ − r₋) and cancel to the bounded answer, and the
    rounding of r₊ − r₋ (relative ε·|b² + 4Da|-scale over |b² + 4Da|) grows like the square of
    their size.  ``longtrack.solvers.closed`` turns it into the row's cancellation estimate,
    ε·(terms/answer)², tested to bound the true error against a finite-difference solution.
    """
    loaded = loaded_cases(cases)
    zero = np.zeros(len(cases))
    half = cases.half_length
    parts = []
    for omega, convolve in ((zero, lambda roots, x, orders: load.green_convolution(
            roots, half, x, orders)),
                            (cases.omega, lambda roots, x, orders: load.dynamic_green_convolution(
                                roots, half, cases.imperfection_wavenumber, x, orders))):
        inner, outer = characteristic_roots(loaded, omega), characteristic_roots(cases, omega)
        with np.errstate(all="ignore"):
            value, c1, c2, _, _ = _matching(lambda x, orders, inner=inner, convolve=convolve:
                                            convolve(inner, x, orders), inner, outer,
                                            np.asarray(half, dtype=float)[:, None])
        parts.append(np.max(np.abs(np.concatenate([value, c1, c2], axis=1)), axis=1))
    return parts[0], parts[1]
