"""The track across a bridge as UIC Code 774-3 models it: the two rails together as one bar,
continuous over the embankments and the decks, on a bilinear resistance per metre of track in
the relative displacement between the rail and what it rests on (the ground on the
embankments, the deck on the bridge); each deck a bar on its bearings.  Quasi-static and
one-dimensional (#34).  Inputs are SI throughout: m, N, K, 1/K.

The closed forms of this module are the continuous solution of the rail alone at the end of
continuous welded rail (:func:`breathing_end`), which the solver is tested against.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from longtrack.core.resistance import CODE_RESISTANCE, RAIL_STRESS_LIMITS, Bilinear

__all__ = ["Deck", "TrackBridge", "BreathingEnd", "breathing_end", "RESISTANCE_PRESETS",
           "bridge_checks", "CHECK_MEANINGS", "RELATIVE_DISPLACEMENT_LIMIT",
           "DECK_DISPLACEMENT_LIMITS", "deck_rotation", "BENDING_DISPLACEMENT_LIMIT",
           "RAIL_EXPANSION",
           "UIC60_RAILS_AREA", "STEEL_EXPANSION", "CONCRETE_EXPANSION"]

#: α of rail steel [1/K] (UIC 774-3).
RAIL_EXPANSION = 1.2e-5
#: α of a steel deck and of a concrete deck [1/K] (UIC 774-3, EN 1991-1-5).
STEEL_EXPANSION = 1.2e-5
CONCRETE_EXPANSION = 1.0e-5
#: A of two UIC 60 rails [m²]: 2 × 76.70 cm².
UIC60_RAILS_AREA = 2 * 76.70e-4

_SIDES = ("left", "right")

#: The track's resistance by name, (unloaded, loaded): UIC 774-3's ballast (20 / 60 kN/m at
#: 2 mm) and its rail in frozen ballast or on a slab with conventional fastenings (40 / 60 kN/m
#: at 0.5 mm; core.resistance.CODE_RESISTANCE says where the values come from).
RESISTANCE_PRESETS = {
    "ballasted": (CODE_RESISTANCE["ballast_unloaded"], CODE_RESISTANCE["ballast_loaded"]),
    "frozen": (CODE_RESISTANCE["frozen_or_slab_unloaded"],
               CODE_RESISTANCE["frozen_or_slab_loaded"]),
    "slab": (CODE_RESISTANCE["frozen_or_slab_unloaded"],
             CODE_RESISTANCE["frozen_or_slab_loaded"]),
}
#: UIC 774-3's limit on the rail's displacement relative to the deck or the embankment under
#: braking or traction [m].
RELATIVE_DISPLACEMENT_LIMIT = 4e-3
#: ... and on the deck's absolute displacement under braking or traction [m]: without rail
#: expansion devices, and with one at both ends of the bridge.
DECK_DISPLACEMENT_LIMITS = {"without_devices": 5e-3, "devices_at_both_ends": 30e-3}
#: ... and on the displacement of a deck's top end from its bending under the vertical load [m].
BENDING_DISPLACEMENT_LIMIT = 8e-3


#: UIC 774-3's checks of a track–bridge case by name, each with what it checks (the last only
#: where the decks bend).
CHECK_MEANINGS = {
    "rail_stress_compression_combined": "additional rail compression, combined",
    "rail_stress_tension_combined": "additional rail tension, combined",
    "relative_displacement_braking": "rail–support displacement under braking",
    "deck_displacement_braking": "deck displacement under braking",
    "deck_top_displacement_bending": "deck top's end displacement from bending",
}


def bridge_checks(compression: float, tension: float, relative_displacement: float,
                  deck_displacement: float, devices_at_both_ends: bool = False,
                  bending_displacement: float | None = None) -> list[dict]:
    """UIC 774-3's checks of a track–bridge case (:data:`CHECK_MEANINGS`), each {name, value,
    limit, utilisation, pass} in SI: the additional rail stress combined (compression and
    tension magnitudes [Pa] against 72 and 92 N/mm², ballasted track), under braking or
    traction alone the rail–support relative displacement and the deck's displacement [m]
    (4 mm; 5 mm, or 30 mm with rail expansion devices at both ends), and where the decks bend
    the deck top's end displacement from bending (8 mm)."""
    deck_limit = DECK_DISPLACEMENT_LIMITS["devices_at_both_ends" if devices_at_both_ends
                                          else "without_devices"]
    measured = ((compression, RAIL_STRESS_LIMITS["compression"]),
                (tension, RAIL_STRESS_LIMITS["tension"]),
                (relative_displacement, RELATIVE_DISPLACEMENT_LIMIT),
                (deck_displacement, deck_limit),
                (bending_displacement, BENDING_DISPLACEMENT_LIMIT))
    checks = []
    for name, (value, limit) in zip(CHECK_MEANINGS, measured, strict=True):
        if value is None:  # the decks do not bend
            continue
        value = abs(float(value))
        checks.append({"name": name, "value": value, "limit": limit,
                       "utilisation": value / limit, "pass": value <= limit})
    return checks


def _positive(owner: str, **values: float) -> None:
    for name, value in values.items():
        if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
            raise ValueError(f"{owner}.{name} must be a finite number > 0, got {value!r}")


def _finite(owner: str, **values: float) -> None:
    for name, value in values.items():
        if not (isinstance(value, (int, float)) and math.isfinite(value)):
            raise ValueError(f"{owner}.{name} must be a finite number, got {value!r}")


@dataclass(frozen=True)
class Deck:
    """One deck: a bar of length L_d on a fixed bearing at one end (or none) and movable
    bearings elsewhere.

    Parameters
    ----------
    length : float
        L_d [m], 1 m … 1000 m.
    axial_stiffness : float
        E_d·A_d [N].
    expansion_coefficient : float
        α_d [1/K] (default steel's, 1.2·10⁻⁵).
    temperature_change : float
        ΔT_d [K], uniform over the deck (±100 K at most).
    fixed_bearing : str or None
        "left", "right", "both" (a fixed bearing at each end, each of stiffness K) or None
        ("none" alike: the deck then rests on movable bearings only and is held by the track
        alone).
    bearing_stiffness : float
        K [N/m] of a fixed bearing, with its pier and foundation (> 0; ``math.inf`` for a
        rigid one).
    flexural_rigidity : float or None
        E_d·I_d [N·m²] of the simply supported deck; None: its bending under the train is left
        out.
    top_eccentricity : float
        e_top [m], from the deck's neutral axis up to its top, where the track rests (0–20 m).
    bearing_eccentricity : float
        e_b [m], from the neutral axis down to the bearings (0–20 m).
    """

    length: float
    axial_stiffness: float
    expansion_coefficient: float = STEEL_EXPANSION
    temperature_change: float = 0.0
    fixed_bearing: str | None = "left"
    bearing_stiffness: float = math.inf
    flexural_rigidity: float | None = None
    top_eccentricity: float = 0.0
    bearing_eccentricity: float = 0.0

    @property
    def fixed_ends(self) -> tuple[str, ...]:
        """The ends ("left", "right") held by a fixed bearing."""
        return _SIDES if self.fixed_bearing == "both" else tuple(
            side for side in _SIDES if side == self.fixed_bearing)

    def __post_init__(self) -> None:
        _positive("deck", length=self.length, axial_stiffness=self.axial_stiffness,
                  expansion_coefficient=self.expansion_coefficient)
        _finite("deck", temperature_change=self.temperature_change)
        if not 1.0 <= self.length <= 1000.0:
            raise ValueError(f"deck.length must be within 1–1000 m, got {self.length!r}")
        if abs(self.temperature_change) > 100.0:
            raise ValueError("deck.temperature_change must be within ±100 K, got "
                             f"{self.temperature_change!r}")
        if self.fixed_bearing == "none":
            object.__setattr__(self, "fixed_bearing", None)
        if self.fixed_bearing not in (*_SIDES, "both", None):
            raise ValueError("deck.fixed_bearing must be 'left', 'right', 'both' or None, got "
                             f"{self.fixed_bearing!r}")
        if self.flexural_rigidity is not None:
            _positive("deck", flexural_rigidity=self.flexural_rigidity)
            if self.fixed_bearing is None:
                raise ValueError("deck.flexural_rigidity: a deck without a fixed bearing is "
                                 "solved without its bending (give no flexural rigidity)")
        for name in ("top_eccentricity", "bearing_eccentricity"):
            value = getattr(self, name)
            if not (isinstance(value, (int, float)) and 0.0 <= value <= 20.0):
                raise ValueError(f"deck.{name} must be within 0–20 m, got {value!r}")
        if not (isinstance(self.bearing_stiffness, (int, float))
                and self.bearing_stiffness > 0 and not math.isnan(self.bearing_stiffness)):
            raise ValueError("deck.bearing_stiffness must be a number > 0 (inf for a rigid "
                             f"bearing), got {self.bearing_stiffness!r}")


@dataclass(frozen=True)
class TrackBridge:
    """The rails over one or more decks in a row between two embankments.

    Parameters
    ----------
    decks : tuple of Deck
        From left to right, each starting where the one before ends.
    rail_area : float
        A of the rails together [m²] (default two UIC 60 rails); the additional rail stress
        is the rail force over it.
    rail_youngs_modulus : float
        E [Pa] (default 210 GPa).
    rail_expansion_coefficient : float
        α [1/K] (default 1.2·10⁻⁵).
    rail_temperature_change : float
        ΔT_r [K] (±100 K at most).
    embankment_length : float
        Length [m] of each embankment, 100 m at least (the code's minimum; default 300 m);
        the rail is held at its far ends.
    resistance : Bilinear
        The track's resistance per metre, unloaded (default the code's ballast, 20 kN/m at
        2 mm).
    loaded_resistance : Bilinear
        Under the train (default 60 kN/m at 2 mm).
    expansion_devices : tuple of float
        x [m] of each rail expansion device, each at a deck end (x = 0 at the left
        embankment's far end): the rail is cut there.
    expansion_device_stiffness : float
        k_d [N/m], the longitudinal stiffness of each device between the rail's two ends
        (both rails together; default 0: each side ends free).
    vertical_load : float
        The train's vertical load on a deck [N/m] (default 80 kN/m, LM71 as UIC 774-3
        simplifies it), bending the decks that have a flexural rigidity.
    """

    decks: tuple[Deck, ...]
    rail_area: float = UIC60_RAILS_AREA
    rail_youngs_modulus: float = 210e9
    rail_expansion_coefficient: float = RAIL_EXPANSION
    rail_temperature_change: float = 0.0
    embankment_length: float = 300.0
    resistance: Bilinear = field(default_factory=lambda: CODE_RESISTANCE["ballast_unloaded"])
    loaded_resistance: Bilinear = field(
        default_factory=lambda: CODE_RESISTANCE["ballast_loaded"])
    expansion_devices: tuple[float, ...] = ()
    expansion_device_stiffness: float = 0.0
    vertical_load: float = 80e3

    def __post_init__(self) -> None:
        object.__setattr__(self, "decks", tuple(self.decks))
        if not self.decks or not all(isinstance(deck, Deck) for deck in self.decks):
            raise ValueError("track_bridge.decks must be one or more Deck")
        _positive("track_bridge", rail_area=self.rail_area,
                  rail_youngs_modulus=self.rail_youngs_modulus,
                  rail_expansion_coefficient=self.rail_expansion_coefficient,
                  embankment_length=self.embankment_length)
        _finite("track_bridge", rail_temperature_change=self.rail_temperature_change)
        if self.embankment_length < 100.0:
            raise ValueError("track_bridge.embankment_length must be 100 m or more (UIC "
                             f"774-3), got {self.embankment_length!r}")
        if abs(self.rail_temperature_change) > 100.0:
            raise ValueError("track_bridge.rail_temperature_change must be within ±100 K, "
                             f"got {self.rail_temperature_change!r}")
        if not (isinstance(self.vertical_load, (int, float)) and 0.0 <= self.vertical_load <= 1e6):
            raise ValueError("track_bridge.vertical_load must be within 0–10⁶ N/m, got "
                             f"{self.vertical_load!r}")
        if not (isinstance(self.expansion_device_stiffness, (int, float))
                and 0.0 <= self.expansion_device_stiffness < math.inf):
            raise ValueError("track_bridge.expansion_device_stiffness must be a finite number "
                             f">= 0 N/m, got {self.expansion_device_stiffness!r}")
        object.__setattr__(self, "expansion_devices", tuple(self.expansion_devices))
        if self.expansion_device_stiffness and not self.expansion_devices:
            raise ValueError("track_bridge.expansion_device_stiffness goes with "
                             "track_bridge.expansion_devices (a device at a deck end)")
        ends = sorted({end for pair in self.deck_ends() for end in pair})
        for position in self.expansion_devices:
            if position not in ends:
                raise ValueError(f"track_bridge.expansion_devices: {position!r} m is not at a "
                                 f"deck end ({', '.join(f'{end:g}' for end in ends)} m)")

    @property
    def rail_axial_stiffness(self) -> float:
        """E·A [N] of the rails together."""
        return self.rail_youngs_modulus * self.rail_area

    @property
    def bridge_length(self) -> float:
        """The decks' total length [m]."""
        return sum(deck.length for deck in self.decks)

    @property
    def length(self) -> float:
        """The modelled length [m]: both embankments and the decks."""
        return 2 * self.embankment_length + self.bridge_length

    @property
    def devices_at_both_ends(self) -> bool:
        """Whether a rail expansion device stands at both ends of the bridge (UIC 774-3 then
        allows the deck 30 mm under braking instead of 5 mm)."""
        ends = self.deck_ends()
        return ends[0][0] in self.expansion_devices and ends[-1][1] in self.expansion_devices

    @property
    def decks_bend(self) -> bool:
        """Whether any deck has a flexural rigidity (its bending is then solved and checked)."""
        return any(deck.flexural_rigidity is not None for deck in self.decks)

    def deck_ends(self) -> list[tuple[float, float]]:
        """Each deck's (start, end) coordinate x [m], x = 0 at the left embankment's far end."""
        ends, start = [], self.embankment_length
        for deck in self.decks:
            ends.append((start, start + deck.length))
            start += deck.length
        return ends


@dataclass(frozen=True)
class BreathingEnd:
    """The continuous solution at a free rail end (:func:`breathing_end`).

    Attributes
    ----------
    end_displacement : float
        u(0) [m], the free end's displacement, positive outward (heating: the rail grows).
    breathing_length : float
        a [m], the length from the end over which the resistance is at its plastic value
        r_max and the rail force grows linearly (0 if the end stays elastic); beyond it the
        force approaches its far value −E·A·α·ΔT_r as e^{−β(x − a)}, β = √(k/(E·A)).
    far_force : float
        N∞ = −E·A·α·ΔT_r [N], the rail force far from the end (compression when heated).
    """

    end_displacement: float
    breathing_length: float
    far_force: float


def breathing_end(axial_stiffness: float, expansion_coefficient: float,
                  temperature_change: float, resistance: Bilinear) -> BreathingEnd:
    """The rail at the free end of continuous welded rail (or at a rail expansion device)
    under a temperature change, on the bilinear resistance: closed form.

    With x from the end into the rail and v = −u(x) the displacement toward the end (heating,
    ΔT > 0; cooling mirrors it), equilibrium N' = r and N = E·A·(u' − α·ΔT):

    * plastic zone 0 ≤ x ≤ a (v ≥ u₀): N = −r_max·x from N(0) = 0;
    * elastic zone x ≥ a: v = u₀·e^{−β(x−a)}, so N(a) = √(E·A·k)·u₀ − E·A·α·ΔT;

    matching N at a gives a = (E·A·α·ΔT − √(E·A·r_max·u₀))/r_max, and integrating the strain
    over the plastic zone v(0) = u₀ + α·ΔT·a − r_max·a²/(2·E·A).  Where
    E·A·α·ΔT ≤ √(E·A·r_max·u₀) the end stays elastic: v(0) = α·ΔT/β, a = 0.

    Parameters
    ----------
    axial_stiffness : float
        E·A [N] of the rails.
    expansion_coefficient : float
        α [1/K].
    temperature_change : float
        ΔT_r [K].
    resistance : Bilinear
        r_max [N/m] and u₀ [m] of the track's resistance.
    """
    _positive("breathing_end", axial_stiffness=axial_stiffness,
              expansion_coefficient=expansion_coefficient)
    _finite("breathing_end", temperature_change=temperature_change)
    strain = expansion_coefficient * abs(temperature_change)
    sign = math.copysign(1.0, temperature_change)
    r_max, limit = resistance.plastic_resistance, resistance.elastic_limit
    beta = math.sqrt(resistance.stiffness / axial_stiffness)
    far_force = -axial_stiffness * expansion_coefficient * temperature_change
    elastic_force = math.sqrt(axial_stiffness * r_max * limit)
    if axial_stiffness * strain <= elastic_force:
        return BreathingEnd(sign * strain / beta, 0.0, far_force)
    length = (axial_stiffness * strain - elastic_force) / r_max
    end = limit + strain * length - r_max * length ** 2 / (2 * axial_stiffness)
    return BreathingEnd(sign * end, length, far_force)


def deck_rotation(x, span: float, flexural_rigidity: float, load: float, start: float,
                  end: float) -> np.ndarray:
    """θ(x) = v'(x) [rad] of a simply supported span under a uniform load over [start, end]
    (v downward, so θ > 0 at the left support), closed form.

    With the left reaction R = q·(b − a)·(L − (a + b)/2)/L and Macaulay brackets ⟨·⟩,
    M = R·x − q/2·(⟨x − a⟩² − ⟨x − b⟩²), E·I·v'' = −M, v(0) = v(L) = 0:
    θ = (J(L)/L − I(x))/(E·I), I = ∫₀ˣ M = R·x²/2 − q/6·(⟨x − a⟩³ − ⟨x − b⟩³) and
    J = ∫₀ˣ I = R·x³/6 − q/24·(⟨x − a⟩⁴ − ⟨x − b⟩⁴).

    Parameters
    ----------
    x : array_like
        Along the span [m], 0 … L.
    span, flexural_rigidity, load : float
        L [m], E·I [N·m²], q [N/m] (downward).
    start, end : float
        a, b [m], 0 ≤ a ≤ b ≤ L.
    """
    x = np.asarray(x, dtype=float)
    reaction = load * (end - start) * (span - (start + end) / 2) / span

    def bracket(value, power):
        return np.maximum(value, 0.0) ** power

    def first(z):
        return reaction * z ** 2 / 2 - load / 6 * (bracket(z - start, 3) - bracket(z - end, 3))

    second = reaction * span ** 3 / 6 - load / 24 * (bracket(span - start, 4)
                                                     - bracket(span - end, 4))
    return (second / span - first(x)) / flexural_rigidity
