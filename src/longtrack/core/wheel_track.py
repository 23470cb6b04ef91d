"""Vertical wheel–track interaction under a moving irregularity: the force a real wheel on a real
track makes from a cosine vertical imperfection (the physical alternative to eq. 3).

The classical moving-irregularity model in receptances (displacement per force) at the load's
circular frequency ω = 2πv/L_s (eq. 2), with the time factor e^{iωt}:

* wheel: a chain body share M_c — secondary (k₂, c₂) — bogie share M_b — primary (k₁, c₁) —
  unsprung mass M_w, of dynamic stiffness D_w = −M_w·ω² + Z₁·D_b/(Z₁ + D_b),
  D_b = −M_b·ω² + Z₂·D_c/(Z₂ + D_c), D_c = −M_c·ω², Z_i = k_i + iωc_i; α_W = 1/D_w;
* contact: the linearised Hertz stiffness k_H, α_C = 1/k_H;
* rail: an infinite Euler–Bernoulli beam (EI, m_r, one rail) on a continuous two-layer support
  smeared over the sleeper spacing d — a pad (k_p, c_p per pad), half a sleeper (m_s), the
  ballast under it (k_b, c_b) — of stiffness per metre
  s(ω) = K_p·(K_b − m_s'·ω²)/(K_p + K_b − m_s'·ω²), K_p = (k_p + iωc_p)/d,
  K_b = (k_b + iωc_b)/d, m_s' = m_s/d; α_R = i/(4EI)·Σ k_j⁻³ over the two roots with
  Im k_j > 0 of EI·k⁴ + s(ω) − m_r·ω² = 0 (the residues of (1/2π)∫dk/(EI·k⁴ + s − m_r·ω²));
* the wheel travels along the rail at v: the rail's receptance at the contact is the moving
  load's, α_R(ω, v) = (1/2π)∫dk/(EI·k⁴ + s(Ω) − m_r·Ω²), Ω = ω − kv (the frequency at which a
  material point sees the component e^{ik(x − vt) + iωt}); at v = 0 the residues above;
* the wheel–rail force per wheel F = s₀/(α_W + α_C + α_R), per axle 2F (both rails carry s₀ in
  phase, as eq. 3 has it).

A rigid, infinitely heavy wheel on a rigid rail (α_W = α_R = 0) gives |F| = s₀·k_H, the contact
spring law of eq. 3 read per wheel.  (The standing receptance, which neglects the travel, is
5.7 % low at 200 km/h over L_s = 0.5 m and 13 % at 300 km/h over 0.75 m.)
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass, fields

import numpy as np

from longtrack.core.model import PAPER_IMPERFECTION

__all__ = ["Vehicle", "VerticalTrack", "DEFAULT_VEHICLE", "DEFAULT_VERTICAL_TRACK",
           "GRAVITY", "wheel_receptance", "contact_receptance", "support_stiffness",
           "rail_receptance", "moving_rail_receptance", "wheel_force", "RECEPTANCE_TOLERANCE"]

#: Relative change of the moving receptance between two doublings of its quadrature's panels
#: at which it stops (:func:`moving_rail_receptance`).
RECEPTANCE_TOLERANCE = 1e-10
#: Gauss–Legendre nodes per panel; panels at first and at most (bounds each case's work).
_PANEL_NODES, _FIRST_PANELS, _MOST_PANELS = 16, 16, 2**13
#: Quadrature values evaluated together (bounds memory: cases × nodes of a block).
_BLOCK_VALUES = 2**22

#: Standard gravity [m/s²]: a wheel's static load is its chain's mass × g.
GRAVITY = 9.80665


def _check_fields(instance, owner: str) -> None:
    """Every field of a frozen dataclass *instance* as a finite float, > 0 (≥ 0 for a damping);
    a ValueError names ``<owner>.<field>`` otherwise."""
    for field in fields(instance):
        value = float(getattr(instance, field.name))
        positive = not field.name.endswith("damping")
        if not math.isfinite(value) or value < 0.0 or (positive and value == 0.0):
            bound = "> 0" if positive else ">= 0"
            raise ValueError(f"{owner}.{field.name} must be a finite number {bound}, "
                             f"got {value!r}")
        object.__setattr__(instance, field.name, value)


@dataclass(frozen=True)
class Vehicle:
    """The vertical chain of one wheel (shares of a bogie and a car body per wheel) and its
    contact, in SI.

    Parameters
    ----------
    unsprung_mass : float
        M_w, the wheel's share of the wheelset [kg].
    primary_stiffness, primary_damping : float
        k₁ [N/m], c₁ [N·s/m], the primary suspension per wheel.
    bogie_mass : float
        M_b, the bogie frame's share per wheel [kg].
    secondary_stiffness, secondary_damping : float
        k₂ [N/m], c₂ [N·s/m], the secondary suspension per wheel.
    body_mass : float
        M_c, the car body's share per wheel [kg].
    contact_stiffness : float
        k_H, linearised Hertz contact stiffness [N/m].
    """

    unsprung_mass: float
    primary_stiffness: float
    primary_damping: float
    bogie_mass: float
    secondary_stiffness: float
    secondary_damping: float
    body_mass: float
    contact_stiffness: float

    def __post_init__(self) -> None:
        _check_fields(self, "vehicle")

    @property
    def static_wheel_load(self) -> float:
        """(M_w + M_b + M_c)·g, the wheel's static load [N]."""
        return (self.unsprung_mass + self.bogie_mass + self.body_mass) * GRAVITY


@dataclass(frozen=True)
class VerticalTrack:
    """One rail on its pads, sleepers and ballast, vertically, in SI.

    Parameters
    ----------
    rail_bending_stiffness : float
        EI of one rail [N·m²].
    rail_mass : float
        m_r, one rail's mass per metre [kg/m].
    sleeper_spacing : float
        d [m].
    pad_stiffness, pad_damping : float
        k_p [N/m], c_p [N·s/m] per pad.
    sleeper_mass : float
        m_s, half a sleeper [kg].
    ballast_stiffness, ballast_damping : float
        k_b [N/m], c_b [N·s/m] under half a sleeper.
    """

    rail_bending_stiffness: float
    rail_mass: float
    sleeper_spacing: float
    pad_stiffness: float
    pad_damping: float
    sleeper_mass: float
    ballast_stiffness: float
    ballast_damping: float

    def __post_init__(self) -> None:
        _check_fields(self, "track_vertical")
        if self.pad_damping == 0.0 and self.ballast_damping == 0.0:
            raise ValueError("track_vertical.pad_damping and track_vertical.ballast_damping "
                             "are both 0; an undamped infinite rail has no point receptance "
                             "where its waves propagate: give either a damping > 0")


#: Typical values (the issue's, stated as such in the report): 800 kg unsprung mass per wheel,
#: primary 1.0 MN/m and 15 kN·s/m, 700 kg of bogie, secondary 0.3 MN/m and 10 kN·s/m, 6650 kg
#: of car body (so that a wheel's static load is the paper's 80 kN), k_H = the paper's k_c.
DEFAULT_VEHICLE = Vehicle(unsprung_mass=800.0, primary_stiffness=1.0e6, primary_damping=15e3,
                          bogie_mass=700.0, secondary_stiffness=0.3e6, secondary_damping=10e3,
                          body_mass=6650.0,
                          contact_stiffness=PAPER_IMPERFECTION.contact_stiffness)

#: Typical values: 60E1 rail (EI = 2.1e11 Pa × 3.0383e-5 m⁴, 60.21 kg/m), sleepers every
#: 0.6 m, pads 200 MN/m and 20 kN·s/m, half of the paper's 320 kg sleeper, ballast 100 MN/m and
#: 60 kN·s/m under half a sleeper.
DEFAULT_VERTICAL_TRACK = VerticalTrack(
    rail_bending_stiffness=2.1e11 * 3.0383e-5, rail_mass=60.21, sleeper_spacing=0.6,
    pad_stiffness=200e6, pad_damping=20e3, sleeper_mass=160.0, ballast_stiffness=100e6,
    ballast_damping=60e3)


def _series(first, second):
    """Dynamic stiffness of two in series, Z₁·Z₂/(Z₁ + Z₂) [N/m]."""
    return first * second / (first + second)


def _wheel_stiffness(omega, vehicle: Vehicle):
    """D_w, the wheel chain's dynamic stiffness seen at the contact [N/m]."""
    omega = np.asarray(omega, dtype=float)
    body = -vehicle.body_mass * omega ** 2
    secondary = vehicle.secondary_stiffness + 1j * omega * vehicle.secondary_damping
    bogie = -vehicle.bogie_mass * omega ** 2 + _series(secondary, body)
    primary = vehicle.primary_stiffness + 1j * omega * vehicle.primary_damping
    return -vehicle.unsprung_mass * omega ** 2 + _series(primary, bogie)


def wheel_receptance(omega, vehicle: Vehicle):
    """α_W = 1/D_w [m/N], the wheel's receptance at ω [rad/s] (complex, e^{iωt})."""
    return 1.0 / _wheel_stiffness(omega, vehicle)


def contact_receptance(vehicle: Vehicle) -> float:
    """α_C = 1/k_H [m/N]."""
    return 1.0 / vehicle.contact_stiffness


def _support_layers(omega, track: VerticalTrack):
    """The support's two layers per metre of rail at ω [rad/s], in real and imaginary parts
    [N/m²]: the pad K_p = (k_p + iωc_p)/d and the sleeper on its ballast K_b − m_s'·ω²
    (module docstring)."""
    spacing = track.sleeper_spacing
    return (track.pad_stiffness / spacing, omega * (track.pad_damping / spacing),
            track.ballast_stiffness / spacing - (track.sleeper_mass / spacing) * omega ** 2,
            omega * (track.ballast_damping / spacing))


def support_stiffness(omega, track: VerticalTrack):
    """s(ω) [N/m²], the pad–sleeper–ballast support per metre of rail (complex)."""
    pad_real, pad_imag, sleeper_real, sleeper_imag = _support_layers(
        np.asarray(omega, dtype=float), track)
    return _series(pad_real + 1j * pad_imag, sleeper_real + 1j * sleeper_imag)


def rail_receptance(omega, track: VerticalTrack):
    """α_R [m/N], the point receptance of the infinite rail on its support at ω [rad/s].

    α_R = i/(4EI)·Σ k_j⁻³ over the two roots with Im k_j > 0 of k⁴ = (m_r·ω² − s(ω))/EI.
    """
    omega = np.asarray(omega, dtype=float)
    bending = track.rail_bending_stiffness
    quartic = (track.rail_mass * omega ** 2 - support_stiffness(omega, track)) / bending
    root = np.power(quartic.astype(complex), 0.25)[..., None] * np.array([1, 1j, -1, -1j])
    upper = np.where(root.imag > 0.0, root ** -3.0, 0.0)
    return 1j / (4.0 * bending) * upper.sum(axis=-1)


@functools.cache
def _panel_rule(panels: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """tan θ, cos²θ and the weights of composite Gauss–Legendre on *panels* equal panels of
    (−π/2, π/2) (read-only; made once per panel count)."""
    nodes, weights = np.polynomial.legendre.leggauss(_PANEL_NODES)
    edges = np.linspace(-np.pi / 2, np.pi / 2, panels + 1)
    half = (edges[1] - edges[0]) / 2
    theta = ((edges[:-1] + edges[1:]) / 2 + half * nodes[:, None]).T.ravel()
    rule = (np.tan(theta), np.cos(theta) ** 2, np.tile(weights * half, panels))
    for array in rule:
        array.flags.writeable = False
    return rule


def _moving_sum(omega, speed, scale, panels: int, track: VerticalTrack):
    """(1/2π)∫ over k = K·tan θ of the moving receptance's integrand, composite Gauss–Legendre
    in θ on *panels* equal panels of (−π/2, π/2) (the integrand ~ 1/(EI·k⁴) far out), per case
    (*omega*, *speed*, *scale* = K of shape (n, 1)); each row summed on its own (pairwise), so
    a case's value does not depend on the cases beside it.

    The integrand 1/(R + K_p·S/(K_p + S)), R = EI·k⁴ − m_r·Ω², S = K_b − m_s'·Ω² (module
    docstring), is evaluated as (K_p + S)/(R·(K_p + S) + K_p·S) in real and imaginary parts:
    one division, no complex temporaries (20 000 cases 1.56 → 1.14 CPU-s, the same values to
    5e-16)."""
    tangent, cosine_squared, weights = _panel_rule(panels)
    wavenumber = scale * tangent
    frequency = omega - wavenumber * speed
    pad_real, pad_imag, sleeper_real, sleeper_imag = _support_layers(frequency, track)
    beam = track.rail_bending_stiffness * wavenumber**4 - track.rail_mass * frequency**2
    sum_real, sum_imag = pad_real + sleeper_real, pad_imag + sleeper_imag
    below_real = beam * sum_real + (pad_real * sleeper_real - pad_imag * sleeper_imag)
    below_imag = beam * sum_imag + (pad_real * sleeper_imag + pad_imag * sleeper_real)
    factor = (scale * weights / cosine_squared) / (below_real**2 + below_imag**2)
    real = np.sum(factor * (sum_real * below_real + sum_imag * below_imag), axis=-1)
    imag = np.sum(factor * (sum_imag * below_real - sum_real * below_imag), axis=-1)
    return (real + 1j * imag) / (2 * np.pi)


def _moving_block(omega, speed, track: VerticalTrack) -> np.ndarray:
    """The moving receptance of a block of cases (1-D *omega*, *speed*), each case's panels
    doubled until its own two last sums agree (non-finite inputs: NaN at once)."""
    scale = (np.abs(support_stiffness(omega, track)) / track.rail_bending_stiffness) ** 0.25
    value = _moving_sum(omega[:, None], speed[:, None], scale[:, None], _FIRST_PANELS, track)
    out = np.full(omega.shape, complex(np.nan, np.nan))
    active = np.flatnonzero(np.isfinite(value))
    panels = _FIRST_PANELS
    while active.size:
        if panels >= _MOST_PANELS:
            worst = active[0]
            raise ValueError(
                f"the moving rail receptance at v = {speed[worst]:g} m/s, ω = {omega[worst]:g} "
                f"rad/s did not settle to {RECEPTANCE_TOLERANCE:g} on {panels * _PANEL_NODES} "
                "nodes: give the track's support some damping")
        panels *= 2
        finer = _moving_sum(omega[active, None], speed[active, None], scale[active, None],
                            panels, track)
        settled = ~(np.abs(finer - value[active]) > RECEPTANCE_TOLERANCE * np.abs(finer))
        out[active[settled]] = finer[settled]
        value[active] = finer
        active = active[~settled]
    return out


def moving_rail_receptance(omega, speed, track: VerticalTrack):
    """α_R [m/N] at the contact of a load moving at v [m/s] along the rail, oscillating at ω
    [rad/s] in its own frame: (1/2π)∫dk/(EI·k⁴ + s(Ω) − m_r·Ω²), Ω = ω − kv (module docstring);
    at v = 0 the standing :func:`rail_receptance`, in closed form.

    Composite Gauss–Legendre in θ (k = K·tan θ, K⁴ = |s(ω)|/EI), each case's panels doubled
    until its two last sums agree to :data:`RECEPTANCE_TOLERANCE` (the support is damped, so
    the integrand is smooth); ValueError naming the case where they do not within the most
    panels; NaN where the inputs are beyond floating point.
    """
    omega, speed = np.broadcast_arrays(np.asarray(omega, dtype=float),
                                       np.asarray(speed, dtype=float))
    out = np.asarray(rail_receptance(omega, track), dtype=complex).copy()
    moving = np.flatnonzero(speed.ravel() != 0)
    flat_omega, flat_speed, flat_out = omega.ravel(), speed.ravel(), out.reshape(-1)
    per_block = max(1, _BLOCK_VALUES // (_PANEL_NODES * _MOST_PANELS))
    for start in range(0, moving.size, per_block):
        rows = moving[start:start + per_block]
        flat_out[rows] = _moving_block(flat_omega[rows], flat_speed[rows], track)
    return out if out.ndim else complex(out)


def wheel_force(amplitude, omega, vehicle: Vehicle, track: VerticalTrack, *, speed):
    """F = s₀/(α_W + α_C + α_R) [N], the complex wheel–rail force amplitude per wheel under an
    imperfection of amplitude s₀ [m] (per rail) met at ω [rad/s] by a wheel rolling at *speed*
    v [m/s] (α_R the moving load's, :func:`moving_rail_receptance`).

    Written as s₀·D_w/(1 + D_w·(α_C + α_R)), which is finite where D_w = 0 (ω = 0: no force).
    """
    stiffness = _wheel_stiffness(omega, vehicle)
    compliance = contact_receptance(vehicle) + moving_rail_receptance(omega, speed, track)
    return np.multiply(amplitude, stiffness / (1.0 + stiffness * compliance))
