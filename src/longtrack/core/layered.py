"""The track as two layers (issue #33): the rails on their fastenings on a sleeper layer on the
ballast, in the moving frame, and the characteristic roots of its equations.

Per metre of track, both rails together, fixed frame (x, t), θ the paper's load:

    rail:      −EA·u'' + m_r·ü + c_f·(u̇ − ẇ) + k_f·(u − w) = θ(x, t)
    sleepers:   m_s·ẅ + c_b·ẇ + k_b·w − c_f·(u̇ − ẇ) − k_f·(u − w) = 0

with m_r = m − m_s (the paper's moving mass m split into the rails' and the sleeper layer's),
k_b, c_b the paper's k, c (now the sleeper–ballast interface) and k_f, c_f the fastenings'.
For U(ξ)·e^{iωt}, ξ = x − vt, a time derivative is s = iω − v·d/dξ; e^{rξ} solves the
homogeneous equations where

    P(r) = R·(F + B) + F·B = 0,   R = −EA r² + m_r s²,  F = k_f + c_f s,  B = m_s s² + c_b s + k_b,

s = iω − v r: a quartic in r whose leading coefficient is −m_s v²·(EA − m_r v²).  The rail's
response to a load θ̂·e^{rξ} is θ̂·(F + B)/P, the sleepers' θ̂·F/P.  With k_f → ∞, P/F tends to
the one-layer polynomial of eq. (12) with m = m_r + m_s, k = k_b, c = c_b: the paper's track.

Of the four roots one lies ahead of the load (Re r < 0) and three behind it, for every speed
0 < v < √(EA/m_r) with some damping: no root can cross the imaginary axis (a wave of real
frequency in a damped layer), and as v → 0 the sleeper layer's two roots,
r ≈ (iω + (c_f + c_b)/(2m_s) ∓ i√((k_f + k_b)/m_s))/v, go to infinity behind (the sleepers
ringing after the load has passed).  The Green's function of the rail,
G(x) = Σ_ahead Res_j·e^{r_j x} (x > 0), −Σ_behind Res_j·e^{r_j x} (x < 0), Res_j the residues
of (F + B)/P, is continuous (its residues sum to zero), so it is a sum of three kernels of the
one-layer form, each the root ahead with one root behind (:meth:`LayeredRoots.kernels`), and
every closed-form load of :mod:`longtrack.loads` convolves with it unchanged.
"""

from __future__ import annotations

from dataclasses import dataclass, fields

import numpy as np

from longtrack.core.cases import Cases, Prepared, Roots, prepare, validate_load
from longtrack.core.statuses import STATUS_AT_REST, STATUS_OK, STATUS_RESONANT, STATUS_SUPERCRITICAL

__all__ = ["LayeredRoots", "layered_roots", "layered_polynomial", "layered_transfer",
           "prepare_layered", "prepare_track", "LAYERED_FIELDS", "FASTENING_DEFAULTS"]

#: The two-layer track's defaults, the config's ``fastening:`` section (docs/model.md, "The
#: track as two layers", says where each comes from): a fastening of 20 kN/mm per rail seat,
#: two rails, a seat every 0.6 m; a sleeper of 320 kg every 0.6 m (the paper's own sleepers:
#: 653.3 = 2·60.0 + 320/0.6 kg/m, so the rails carry 120 kg/m); the fastening's damping an
#: assumption of the order of the ballast's.
FASTENING_DEFAULTS = {
    "stiffness_N_m2": 2 * 20e6 / 0.6,
    "damping_Ns_m2": 2.0e4,
    "sleeper_layer_mass_kg_m": 320.0 / 0.6,
}

#: Summary scalars of the two-layer track beside the rail's (which are
#: :data:`~longtrack.core.solution.SUMMARY_FIELDS`): name → (unit, meaning).
LAYERED_FIELDS: dict[str, tuple[str, str]] = {
    "sleeper_u_static_max": ("m", "max over ξ of |w₀|, the sleeper layer's constant-load "
                             "displacement"),
    "sleeper_u_dyn_amp_max": ("m", "max over ξ of |W|, the sleeper layer's varying amplitude"),
    "sleeper_u_total_max": ("m", "max over ξ, t of |w₀ + Re(W e^{iωt})|"),
    "fastening_relative_max": ("m", "max over ξ, t of |u − w|, the fastenings' deformation"),
    "fastening_force_max": ("N/m", "max over ξ, t of |k_f (u − w) + c_f (u̇ − ẇ)|, the "
                            "fastenings' force per metre of track"),
    "ballast_force_max": ("N/m", "max over ξ, t of |k w + c ẇ|, the ballast's force per metre "
                          "of track"),
}
_POLISH_STEPS = 3


@dataclass(frozen=True)
class LayeredRoots:
    """The four roots of P(r) = 0 per case and the residues of each field's transfer function.

    Attributes
    ----------
    roots : complex (n, 4)
        Column 0 the root ahead of the load (Re r < 0), columns 1–3 those behind it [1/m].
    rail, sleeper : complex (n, 4)
        Residues of (F + B)/P and F/P at each root [m/N].
    dynamic_stiffness : complex (n,)
        P(0)/(F(0) + B(0)) [N/m²]: the rail's response to a uniform load far inside it is θ
        over this (k − m ω² + i c ω on one layer, k_b k_f/(k_b + k_f) at rest).
    degenerate : bool (n,)
        Two roots coincide, or the roots do not split one ahead and three behind (undamped
        resonance): no bounded steady state.
    """

    roots: np.ndarray
    rail: np.ndarray
    sleeper: np.ndarray
    dynamic_stiffness: np.ndarray
    degenerate: np.ndarray

    def subset(self, index) -> LayeredRoots:
        return LayeredRoots(**{f.name: getattr(self, f.name)[index] for f in fields(self)})

    @property
    def largest_wavenumber(self) -> np.ndarray:
        """max_j |r_j| [1/m] per case."""
        return np.max(np.abs(self.roots), axis=1)

    @property
    def slowest_decay(self) -> np.ndarray:
        """min_j |Re r_j| [1/m]: the slowest spatial decay of the response."""
        return np.min(np.abs(self.roots.real), axis=1)

    def kernels(self) -> list[Roots]:
        """The Green's functions as three one-layer kernels K_j of unit amplitude, the root
        ahead with root behind j: K_j = e^{r_a x} for x ≥ 0, e^{r_j x} for x < 0.  A field's
        Green's function is Σ_j g_j·K_j with g_j = −Res_j (:meth:`weights`), its parts ahead
        adding up to Res_a (the residues sum to zero).  Each K_j is returned as the
        :class:`~longtrack.core.cases.Roots` of the quadratic D'(r − r_a)(r − r_j) with
        D' = 1/(r_j − r_a), whose Green's amplitude is 1, so that every closed-form load of
        :mod:`longtrack.loads` convolves with it."""
        ahead = self.roots[:, 0]
        out = []
        for j in (1, 2, 3):
            behind = self.roots[:, j]
            leading = 1.0 / (behind - ahead)
            out.append(Roots(behind=behind, ahead=ahead, effective_stiffness=leading,
                             dynamic_stiffness=-leading * ahead * behind,
                             first_order=-leading * (ahead + behind),
                             degenerate=np.zeros(ahead.shape, dtype=bool)))
        return out

    def weights(self, field: str) -> np.ndarray:
        """g_j = −Res_j of *field* ('rail' or 'sleeper') at the three roots behind, (n, 3)
        [m/N]: its Green's function is Σ_j g_j·K_j (:meth:`kernels`)."""
        return -getattr(self, field)[:, 1:]


def _coefficients(cases: Cases, omega):
    """(EA, m_r, m_s, k_f, c_f, k_b, c_b, v, ω) as (n, 1) arrays."""
    columns = (cases.axial_stiffness, cases.rail_mass, cases.sleeper_layer_mass,
               cases.fastening_stiffness, cases.fastening_damping, cases.foundation_stiffness,
               cases.foundation_damping, cases.speed, np.broadcast_to(omega, cases.speed.shape))
    return tuple(np.asarray(column, dtype=float)[:, None] for column in columns)


def _factors(cases: Cases, omega, r):
    """(s, R, F, B) of P = R·(F + B) + F·B at roots *r* (n, p): s = iω − v r,
    R = −EA r² + m_r s², F = k_f + c_f s, B = m_s s² + c_b s + k_b."""
    ea, m_r, m_s, k_f, c_f, k_b, c_b, v, w = _coefficients(cases, omega)
    s = 1j * w - v * r
    return s, -ea * r**2 + m_r * s**2, k_f + c_f * s, m_s * s**2 + c_b * s + k_b


def layered_polynomial(cases: Cases, omega, r):
    """P(r), dP/dr and the transfer numerators F + B, F at roots *r* (n, p), in factored form
    (no expanded coefficients: accurate however far k_f is from k_b)."""
    ea, m_r, m_s, k_f, c_f, k_b, c_b, v, w = _coefficients(cases, omega)
    s, rail, fastening, ballast = _factors(cases, omega, r)
    d_rail = -2 * ea * r - 2 * m_r * v * s
    d_fastening = -c_f * v
    d_ballast = -v * (2 * m_s * s + c_b)
    value = rail * (fastening + ballast) + fastening * ballast
    slope = (d_rail * (fastening + ballast) + rail * (d_fastening + d_ballast)
             + d_fastening * ballast + fastening * d_ballast)
    return value, slope, fastening + ballast, fastening


def layered_transfer(cases: Cases, omega, wavenumber) -> tuple[np.ndarray, np.ndarray]:
    """(H_u, H_w) [m/N]: the rail's and the sleepers' response to a load e^{iΩξ}·e^{iωt} of
    unit amplitude, at wavenumbers Ω (m,) [rad/m], shape (n, m): (F + B)/P and F/P at r = iΩ."""
    r = 1j * np.asarray(wavenumber, dtype=float)[None, :]
    value, _, rail, sleeper = layered_polynomial(cases, omega, r)
    return rail / value, sleeper / value


def _expanded(cases: Cases, omega) -> np.ndarray:
    """Coefficients of P in ascending powers of r, (n, 5) complex (for the starting roots)."""
    ea, m_r, m_s, k_f, c_f, k_b, c_b, v, w = (column[:, 0] for column in
                                               _coefficients(cases, omega))
    s = np.stack([1j * w, -v + 0j], axis=1)
    s2 = _multiply(s, s)
    rail = m_r[:, None] * s2
    rail[:, 2] -= ea
    fastening = c_f[:, None] * s
    fastening[:, 0] += k_f
    ballast = m_s[:, None] * s2
    ballast[:, :2] += c_b[:, None] * s
    ballast[:, 0] += k_b
    total = ballast.copy()
    total[:, :2] += fastening
    product = _multiply(fastening, ballast)
    polynomial = _multiply(rail, total)
    polynomial[:, :4] += product
    return polynomial


def _multiply(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Product of polynomials row by row, coefficients in ascending powers."""
    out = np.zeros((a.shape[0], a.shape[1] + b.shape[1] - 1), dtype=complex)
    for i in range(a.shape[1]):
        out[:, i:i + b.shape[1]] += a[:, i:i + 1] * b
    return out


def _absorption_key(cases: Cases, omega, roots: np.ndarray) -> np.ndarray:
    """Re(dr/dε) for damping ε added to both interfaces (c_f = c_b = ε → 0⁺): the side an
    undamped root on the imaginary axis moves to (limiting absorption)."""
    _, slope, _, _ = layered_polynomial(cases, omega, roots)
    s, rail, fastening, ballast = _factors(cases, omega, roots)
    d_epsilon = s * (2 * rail + fastening + ballast)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.real(-d_epsilon / slope)


def layered_roots(cases: Cases, omega) -> LayeredRoots:
    """The four roots of P(r) = 0 for frequency *omega* [rad/s] (n,) and the fields' residues.

    Starting values are the eigenvalues of the companion matrix of the expanded quartic
    (LAPACK balances it); each root is then polished by Newton steps on the factored P, so that
    the slow roots keep their relative accuracy beside sleeper roots 10⁶ times larger.  Needs
    v > 0, m_s > 0 and v < √(EA/m_r) (the constructor of the cases and the solver's status
    check see to that).
    """
    polynomial = _expanded(cases, omega)
    monic = polynomial[:, :4] / polynomial[:, 4:5]
    companion = np.zeros((len(cases), 4, 4), dtype=complex)
    companion[:, 1:, :3] = np.eye(3)
    companion[:, :, 3] = -monic
    roots = np.linalg.eigvals(companion)
    for _ in range(_POLISH_STEPS):
        value, slope, _, _ = layered_polynomial(cases, omega, roots)
        with np.errstate(divide="ignore", invalid="ignore"):
            step = value / slope
        roots = np.where(np.isfinite(step), roots - step, roots)
    key = roots.real.copy()
    undamped = (cases.fastening_damping == 0) & (cases.foundation_damping == 0)
    if undamped.any():
        on_axis = undamped[:, None] & (np.abs(roots.real) <= 1e-12 * np.abs(roots))
        key = np.where(on_axis, _absorption_key(cases, omega, roots), key)
    order = np.argsort(key, axis=1, kind="stable")
    roots = np.take_along_axis(roots, order, axis=1)
    key = np.take_along_axis(key, order, axis=1)
    _, slope, rail, sleeper = layered_polynomial(cases, omega, roots)
    at_zero, _, total, _ = layered_polynomial(cases, omega, np.zeros((len(cases), 1)))
    # Coincident within rounding, pair by pair on the pair's own scale (as for one layer).
    sizes = np.maximum(np.abs(roots[:, :, None]), np.abs(roots[:, None, :]))
    gaps = np.where(np.eye(4, dtype=bool)[None], np.inf,
                    np.abs(roots[:, :, None] - roots[:, None, :]) / sizes)
    coincident = np.min(gaps, axis=(1, 2)) <= 1e-6
    degenerate = coincident | ~(key[:, 0] < 0) | ~(key[:, 1] > 0)
    with np.errstate(divide="ignore", invalid="ignore"):
        return LayeredRoots(roots=roots, rail=rail / slope, sleeper=sleeper / slope,
                            dynamic_stiffness=(at_zero / total)[:, 0], degenerate=degenerate)


def prepare_layered(cases: Cases, load=None) -> Prepared:
    """:func:`longtrack.core.cases.prepare` on a two-layer track: 'at_rest' where v = 0 (the
    sleeper layer's roots are at infinity), 'supercritical' where v ≥ √(EA/m_r), 'resonant'
    where roots coincide or do not split one ahead and three behind."""
    if not cases.layered.all():
        raise ValueError("a block mixes one-layer and two-layer cases")
    status = np.full(len(cases), STATUS_OK, dtype=object)
    status[cases.speed == 0] = STATUS_AT_REST
    status[(cases.speed > 0)
           & (cases.axial_stiffness - cases.rail_mass * cases.speed**2 <= 0)] = \
        STATUS_SUPERCRITICAL
    moving = np.flatnonzero(status == STATUS_OK)
    sub = cases.subset(moving)
    static = layered_roots(sub, np.zeros(len(sub)))
    dynamic = layered_roots(sub, sub.omega)
    resonant = static.degenerate | dynamic.degenerate
    status[moving[resonant]] = STATUS_RESONANT
    keep = np.flatnonzero(~resonant)
    prepared = Prepared(status=status, ok=moving[keep], cases=sub.subset(keep),
                        static=static.subset(keep), dynamic=dynamic.subset(keep))
    validate_load(prepared.cases, load)
    return prepared


def prepare_track(cases: Cases, load=None) -> Prepared:
    """:func:`longtrack.core.cases.prepare` on either track: the two-layer one's four roots
    where the cases have two layers (all of them, or none), the one-layer track's two else."""
    return prepare_layered(cases, load) if cases.layered.any() else prepare(cases, load)
