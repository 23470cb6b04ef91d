"""Track, train and imperfection model of Czyczuła & Chudyba (2018), SI units throughout.

Symbols follow the paper:

========  ===========================================================  ========
symbol    meaning                                                      unit
========  ===========================================================  ========
E         Young's modulus of rail steel                                Pa
A         cross-section area of the two rails                          m²
EA        longitudinal stiffness of the substitute bar (two rails)     N
m         mass per unit length (rails, optionally sleepers)            kg/m
k         longitudinal foundation stiffness                            N/m²
c         longitudinal foundation damping                              N·s/m²
2·l_t     train length; the load acts on |ξ| ≤ l_t                     m
q₀        vertical load per unit length                                N/m
μ         longitudinal load factor, θ₀ = μ·q₀ (eq. 1)                  –
s₀        imperfection amplitude per rail                              m
k_c       wheel/rail contact (or suspension) stiffness                 N/m
μ_v       longitudinal factor of the varying load, Δθ = μ_v·q_v (eq. 2) –
L_s       imperfection length                                          m
v         train speed                                                  m/s
ω         circular frequency of the varying load, ω = 2πv/L_s (eq. 2)  rad/s
========  ===========================================================  ========
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

__all__ = [
    "Track",
    "Train",
    "Imperfection",
    "MASS_VARIANTS",
    "PAPER_TRACK",
    "PAPER_TRAIN",
    "PAPER_IMPERFECTION",
    "axial_stiffness",
    "critical_speed",
    "beta",
    "cutoff_frequency",
    "moving_cutoff_frequency",
    "harmonic_critical_speed",
    "load_frequency",
    "imperfection_wavenumber",
    "constant_load",
    "varying_load_amplitude",
    "resonant_imperfection_length",
    "require_positive",
    "require_nonnegative",
]


def require_positive(name: str, value: float) -> float:
    """Return ``float(value)`` or raise ``ValueError`` naming *name* unless finite and > 0."""
    value = float(value)
    if not math.isfinite(value) or value <= 0.0:
        raise ValueError(f"{name} must be a finite number > 0, got {value!r}")
    return value


def require_nonnegative(name: str, value: float) -> float:
    """Return ``float(value)`` or raise ``ValueError`` naming *name* unless finite and ≥ 0."""
    value = float(value)
    if not math.isfinite(value) or value < 0.0:
        raise ValueError(f"{name} must be a finite number >= 0, got {value!r}")
    return value


@dataclass(frozen=True)
class Track:
    """Two rails as one bar on a visco-elastic longitudinal foundation (section 2).

    Parameters
    ----------
    youngs_modulus : float
        E, Young's modulus of rail steel [Pa].
    rail_area : float
        A, cross-section area of the two rails together [m²].
    mass_per_length : float
        m, mass per unit length [kg/m]: 653.3 for rails and sleepers, 120 for rails only.
    foundation_stiffness : float
        k, longitudinal foundation stiffness [N/m²].
    foundation_damping : float
        c, longitudinal foundation damping [N·s/m²]; 0 is allowed (undamped track).
    """

    youngs_modulus: float
    rail_area: float
    mass_per_length: float
    foundation_stiffness: float
    foundation_damping: float = 0.0

    def __post_init__(self) -> None:
        for name in ("youngs_modulus", "rail_area", "mass_per_length", "foundation_stiffness"):
            object.__setattr__(self, name, require_positive(name, getattr(self, name)))
        object.__setattr__(
            self,
            "foundation_damping",
            require_nonnegative("foundation_damping", self.foundation_damping),
        )

    @property
    def axial_stiffness(self) -> float:
        """EA [N]."""
        return axial_stiffness(self.youngs_modulus, self.rail_area)

    @property
    def critical_speed(self) -> float:
        """v_cr = √(EA/m) [m/s] (eq. 7)."""
        return float(critical_speed(self.axial_stiffness, self.mass_per_length))

    @property
    def cutoff_frequency(self) -> float:
        """ω₀ = √(k/m) [rad/s]."""
        return float(cutoff_frequency(self.foundation_stiffness, self.mass_per_length))


@dataclass(frozen=True)
class Train:
    """Braking/traction load spread over the train (section 2, eq. 1).

    Parameters
    ----------
    length : float
        2·l_t, train length [m].
    vertical_load : float
        q₀, vertical load per unit length [N/m].
    load_factor : float
        μ, longitudinal load factor [–]; θ₀ = μ·q₀.
    """

    length: float
    vertical_load: float
    load_factor: float

    def __post_init__(self) -> None:
        object.__setattr__(self, "length", require_positive("length", self.length))
        object.__setattr__(
            self, "vertical_load", require_nonnegative("vertical_load", self.vertical_load)
        )
        object.__setattr__(
            self, "load_factor", require_nonnegative("load_factor", self.load_factor)
        )

    @property
    def half_length(self) -> float:
        """l_t [m]."""
        return self.length / 2.0

    @property
    def theta0(self) -> float:
        """θ₀ = μ·q₀, constant longitudinal load [N/m] (eq. 1)."""
        return float(constant_load(self.load_factor, self.vertical_load))


@dataclass(frozen=True)
class Imperfection:
    """Cosine vertical imperfection that makes the longitudinal load vary (eqs. 2, 3).

    Parameters
    ----------
    length : float
        L_s, imperfection length [m].
    amplitude : float
        s₀, amplitude per rail [m].
    contact_stiffness : float
        k_c, wheel/rail contact stiffness (short imperfections) [N/m].
    load_factor : float
        μ_v, longitudinal factor of the varying load [–].
    """

    length: float
    amplitude: float
    contact_stiffness: float
    load_factor: float

    def __post_init__(self) -> None:
        object.__setattr__(self, "length", require_positive("length", self.length))
        for name in ("amplitude", "contact_stiffness", "load_factor"):
            object.__setattr__(self, name, require_nonnegative(name, getattr(self, name)))

    @property
    def vertical_amplitude(self) -> float:
        """q_v = 2·s₀·k_c [N/m as used by the paper] (eq. 3)."""
        return 2.0 * self.amplitude * self.contact_stiffness

    @property
    def dtheta(self) -> float:
        """Δθ = μ_v·q_v, amplitude of the varying load [N/m] (eq. 2)."""
        return float(varying_load_amplitude(self.load_factor, self.amplitude,
                                            self.contact_stiffness))

    def frequency(self, speed: float) -> float:
        """ω = 2πv/L_s [rad/s] at train speed *speed* [m/s] (eq. 2)."""
        return float(load_frequency(speed, self.length))


#: The paper's mass variants m [kg/m] (section 5): 2·60 kg/m of rail + 320 kg per 0.6 m of
#: sleepers, or the rails alone.
MASS_VARIANTS: dict[str, float] = {"rails_and_sleepers": 653.3, "rails_only": 120.0}

#: Section 5: 60E1 rails, E = 2.1e11 Pa, A = 2·7687e-6 m², m = 653.3 kg/m, k = 6000 kN/m²
#: (upper end of 4000–6000), c = 9033 N·s/m² (lower end of 9033–75000).
PAPER_TRACK = Track(
    youngs_modulus=2.1e11,
    rail_area=2 * 7687e-6,
    mass_per_length=MASS_VARIANTS["rails_and_sleepers"],
    foundation_stiffness=6.0e6,
    foundation_damping=9033.0,
)

#: Section 5: EMU-250 (Pendolino), 2·l_t = 185 m, q₀ = 24.22 kN/m, μ = 0.2 → θ₀ = 4.844 kN/m.
PAPER_TRAIN = Train(length=185.0, vertical_load=24220.0, load_factor=0.2)

#: Section 5: s₀ = 10 µm per rail, k_c = 1.2e6 kN/m, μ_v = 0.2 → Δθ = 4.8 kN/m.  L_s = 0.75 m is
#: the Fig. 2 peak the paper reports (it spans 0.3–1.2 m).
PAPER_IMPERFECTION = Imperfection(
    length=0.75, amplitude=10.0e-6, contact_stiffness=1.2e9, load_factor=0.2
)


def axial_stiffness(youngs_modulus, rail_area):
    """EA [N] from E [Pa] and A [m²]."""
    return np.multiply(youngs_modulus, rail_area)


def critical_speed(axial_stiffness, mass_per_length):
    """v_cr = √(EA/m) [m/s], the speed above which no steady state exists (eq. 7).

    Parameters
    ----------
    axial_stiffness : array_like
        EA [N].
    mass_per_length : array_like
        m [kg/m].
    """
    return np.sqrt(np.divide(axial_stiffness, mass_per_length))


def beta(foundation_stiffness, axial_stiffness, mass_per_length, speed):
    """β = √(k / (EA − m·v²)) [1/m], decay rate of the undamped constant-load response (eq. 6).

    NaN where v ≥ v_cr (no steady state, eq. 7).
    """
    effective = np.subtract(axial_stiffness, np.multiply(mass_per_length, np.square(speed)))
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(effective > 0, np.sqrt(foundation_stiffness / effective), np.nan)


def cutoff_frequency(foundation_stiffness, mass_per_length):
    """ω₀ = √(k/m) [rad/s], the cut-off frequency of the bar on its foundation."""
    return np.sqrt(np.divide(foundation_stiffness, mass_per_length))


def moving_cutoff_frequency(foundation_stiffness, axial_stiffness, mass_per_length, speed):
    """ω_c(v) = ω₀·√(1 − v²/v_cr²) [rad/s]: an undamped load of frequency ω moving at v radiates
    waves if and only if ω > ω_c(v).

    From the dispersion relation of eq. (12) for u ∝ exp(i(κξ + ωt)) with c = 0,
    (EA − m v²) κ² + 2 m v ω κ + k − m ω² = 0, whose discriminant
    4·[EA·(m ω² − k) + m v² k] changes sign at ω = ω_c(v).  NaN for v ≥ v_cr.
    """
    omega0 = cutoff_frequency(foundation_stiffness, mass_per_length)
    ratio = np.square(speed) / np.square(critical_speed(axial_stiffness, mass_per_length))
    with np.errstate(invalid="ignore"):
        return np.where(ratio < 1, omega0 * np.sqrt(1 - ratio), np.nan)


def harmonic_critical_speed(frequency, foundation_stiffness, axial_stiffness, mass_per_length):
    """v*(ω) = v_cr·√(1 − ω²/ω₀²) [m/s], critical speed of a moving harmonic load.

    The same zero of the discriminant as :func:`moving_cutoff_frequency`, solved for v: at
    v = v*(ω) the undamped response to a load of frequency ω is unbounded.  Defined for
    0 ≤ ω < ω₀; NaN for ω ≥ ω₀ (such a load radiates at every speed).
    """
    omega0 = cutoff_frequency(foundation_stiffness, mass_per_length)
    ratio = np.square(frequency) / np.square(omega0)
    vcr = critical_speed(axial_stiffness, mass_per_length)
    with np.errstate(invalid="ignore"):
        return np.where(ratio < 1, vcr * np.sqrt(1 - ratio), np.nan)


def load_frequency(speed, imperfection_length):
    """ω = 2πv/L_s [rad/s] (eq. 2), v [m/s], L_s [m]."""
    return np.divide(np.multiply(2 * np.pi, speed), imperfection_length)


def imperfection_wavenumber(imperfection_length):
    """κ = 2π/L_s [rad/m], the wavenumber of a cosine imperfection of length L_s [m]; a point
    of the train at ξ meets it at phase κξ, and ω = κ v (eq. 2)."""
    return np.divide(2 * np.pi, imperfection_length)


def constant_load(load_factor, vertical_load):
    """θ₀ = μ·q₀ [N/m], the constant longitudinal load (eq. 1); μ [–], q₀ [N/m]."""
    return np.multiply(load_factor, vertical_load)


def varying_load_amplitude(load_factor, amplitude, contact_stiffness):
    """Δθ = μ_v·q_v = μ_v·2·s₀·k_c [N/m], amplitude of the varying load (eqs. 2, 3).

    Parameters
    ----------
    load_factor : array_like
        μ_v [–].
    amplitude : array_like
        s₀, imperfection amplitude per rail [m].
    contact_stiffness : array_like
        k_c, wheel/rail contact (or suspension) stiffness [N/m].
    """
    return np.multiply(np.multiply(np.multiply(load_factor, 2), amplitude), contact_stiffness)


def resonant_imperfection_length(speed, foundation_stiffness, axial_stiffness, mass_per_length):
    """L_s at which the varying load resonates at train speed v [m]: ω = 2πv/L_s = ω_c(v).

    L_s = 2πv / (ω₀·√(1 − v²/v_cr²)); for v ≪ v_cr this is 2πv/ω₀.
    """
    cutoff = moving_cutoff_frequency(foundation_stiffness, axial_stiffness, mass_per_length, speed)
    return 2 * np.pi * np.divide(speed, cutoff)
