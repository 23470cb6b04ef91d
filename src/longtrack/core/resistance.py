"""Longitudinal track resistance as UIC Code 774-3 (and EN 1991-2 §6.5.4) define it: bilinear,
elastic up to u₀ = 2 mm, then a constant plastic resistance per metre of track.

The resistance of a material point of the track is elastic–perfectly-plastic,

    r = k·(u − u_p),   |r| ≤ r_max,   k = r_max/u₀,

unloading along the elastic slope k; the plastic slip u_p is carried by the material point
(return mapping: a trial r = k(u − u_p) beyond ±r_max is returned to ±r_max and u_p moves by
the excess).  The code's values: r_max = 20 kN/m unloaded, 60 kN/m loaded (its validation cases;
12 kN/m for moderately maintained unloaded track), frozen ballast or slab track stiffer.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

__all__ = ["CHECK_FIELDS", "code_checks", "code_check", "Bilinear", "CODE_RESISTANCE",
           "return_mapping", "DEFAULT_ELASTIC_LIMIT",
           "RAIL_STRESS_LIMITS", "stress_utilisation", "CODE_LOAD_CASES", "CodeLoadCase",
           "period_mean"]

#: u₀, the elastic limit of the ballast's resistance [m] (UIC 774-3).
DEFAULT_ELASTIC_LIMIT = 0.002


@dataclass(frozen=True)
class Bilinear:
    """An elastic–perfectly-plastic resistance per metre of track.

    Parameters
    ----------
    plastic_resistance : float
        r_max [N/m], the resistance once the track slips.
    elastic_limit : float
        u₀ [m], the displacement at which it starts to slip (default 2 mm).
    """

    plastic_resistance: float
    elastic_limit: float = DEFAULT_ELASTIC_LIMIT

    def __post_init__(self) -> None:
        for name in ("plastic_resistance", "elastic_limit"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value > 0):
                raise ValueError(f"{name} must be a finite number > 0, got {value!r}")

    @property
    def stiffness(self) -> float:
        """k = r_max/u₀ [N/m²], the elastic slope."""
        return self.plastic_resistance / self.elastic_limit


def return_mapping(displacement: float, plastic_slip: float, stiffness: float,
                   plastic_resistance: float) -> tuple[float, float]:
    """One return-mapping step of the bilinear law at one material point: the one both solvers
    of the bilinear track call (the moving-frame steady state's march and, compiled, the
    time-domain passage), so the law is written once.

    Parameters
    ----------
    displacement : float
        u [m], the point's new total displacement.
    plastic_slip : float
        u_p [m], the slip it carried before this step.
    stiffness : float
        k [N/m²], the elastic slope now (k_L while the train stands on the point).
    plastic_resistance : float
        r_max [N/m] now.

    Returns
    -------
    resistance : float
        r [N/m], |r| ≤ r_max: k·(u − u_p) if within, else ±r_max.
    plastic_slip : float
        the updated u_p [m]: unchanged while elastic, else u ∓ r_max/k.
    """
    trial = stiffness * (displacement - plastic_slip)
    if trial > plastic_resistance:
        return plastic_resistance, displacement - plastic_resistance / stiffness
    if trial < -plastic_resistance:
        return -plastic_resistance, displacement + plastic_resistance / stiffness
    return trial, plastic_slip


#: Elastic limit u₀ [m] of the rail's resistance in frozen ballast or on ballastless (slab)
#: track with conventional fastenings, UIC 774-3 as quoted in the secondary literature (the
#: code's own text was not at hand to check it; so are the two entries that use it).
FROZEN_OR_SLAB_ELASTIC_LIMIT = 0.0005

#: The code's track resistances, by name (r_max [N/m], u₀ [m]): the sleeper in ballast
#: (u₀ = 2 mm; 12 kN/m for moderately maintained unloaded track), and the rail in frozen
#: ballast or on a slab with conventional fastenings (u₀ = 0.5 mm).  A study takes one as
#: k = r_max/u₀ (k_L under the train) and ``resistance.elastic_limit_m`` = u₀.
CODE_RESISTANCE = {
    "ballast_unloaded": Bilinear(20e3),
    "ballast_unloaded_moderate": Bilinear(12e3),
    "ballast_loaded": Bilinear(60e3),
    "frozen_or_slab_unloaded": Bilinear(40e3, FROZEN_OR_SLAB_ELASTIC_LIMIT),
    "frozen_or_slab_loaded": Bilinear(60e3, FROZEN_OR_SLAB_ELASTIC_LIMIT),
}

#: Permissible additional rail stresses of UIC 774-3 [Pa]: compression, tension.
RAIL_STRESS_LIMITS = {"compression": 72e6, "tension": 92e6}


def stress_utilisation(force_compression, force_tension, rail_area):
    """Largest of the compression and tension stress ratios, σ = N/A over 72 and 92 N/mm².

    Parameters
    ----------
    force_compression, force_tension : array_like
        The largest compressive and tensile normal force in the rails [N] (both ≥ 0).
    rail_area : array_like
        A [m²] of the rails that carry N (σ = N/A is the stress in each rail).
    """
    compression = np.divide(force_compression, rail_area) / RAIL_STRESS_LIMITS["compression"]
    tension = np.divide(force_tension, rail_area) / RAIL_STRESS_LIMITS["tension"]
    return np.maximum(compression, tension)


@dataclass(frozen=True)
class CodeLoadCase:
    """A longitudinal load case of EN 1991-2 §6.5.3 (no dynamic factor).

    Attributes
    ----------
    load : float
        q [N/m] over the loaded length.
    total_cap : float
        Largest total force [N]: the loaded length is at most total_cap/q.
    description : str
    """

    load: float
    total_cap: float
    description: str

    def loaded_length(self, train_length: float) -> float:
        """The length [m] the load acts on for a train *train_length* [m] long."""
        return min(float(train_length), self.total_cap / self.load)


#: The code's load cases, by name.
CODE_LOAD_CASES = {
    "braking": CodeLoadCase(20e3, 6000e3, "braking, 20 kN/m, at most 6000 kN (LM71, SW/0)"),
    "traction": CodeLoadCase(33e3, 1000e3, "traction, 33 kN/m, at most 1000 kN"),
    "braking_sw2": CodeLoadCase(35e3, math.inf, "braking SW/2, 35 kN/m"),
}


#: The code checks of every linear study row: column → (unit, meaning).
CHECK_FIELDS = {
    "beyond_elastic_limit": ("-", "max|u| > u₀: the row lies beyond the elastic range of the "
                                  "track's resistance, where the linear model does not hold"),
    "rail_stress_max": ("Pa", "largest additional rail stress |σ| = max|N|/A"),
    "stress_utilisation": ("-", "largest of the compression (σ/72 N/mm²) and tension "
                                "(σ/92 N/mm²) ratios"),
}


def _checks(columns, ok) -> tuple[np.ndarray, dict]:
    """max|u| > u₀ of every row, and the other :data:`CHECK_FIELDS` (NaN unless *ok*)."""
    area = np.asarray(columns["A"], dtype=float)
    beyond = np.asarray(columns["u_total_max"], dtype=float) > np.asarray(
        columns["elastic_limit"], dtype=float)
    return beyond, {
        "rail_stress_max": np.where(ok, np.asarray(columns["N_total_max"]) / area, np.nan),
        "stress_utilisation": np.where(ok, stress_utilisation(
            np.asarray(columns["N_compression_max"]), np.asarray(columns["N_tension_max"]),
            area), np.nan),
    }


def code_checks(columns, ok) -> dict:
    """The :data:`CHECK_FIELDS` of study rows from their summary columns (u_total_max,
    N_total_max, N_tension_max, N_compression_max [m, N]), the rail area A [m²] and the
    elastic limit u₀ [m]; rows not *ok* get NaN, and an unknown (masked) beyond_elastic_limit:
    a row without numbers is not known to stay within the limit."""
    beyond, others = _checks(columns, ok)
    return {"beyond_elastic_limit": np.ma.MaskedArray(beyond, mask=~np.asarray(ok, dtype=bool)),
            **others}


def code_check(*, u_total_max: float, N_total_max: float, N_compression_max: float,
               N_tension_max: float, area: float, elastic_limit: float, ok: bool = True) -> dict:
    """The :data:`CHECK_FIELDS` of one case (as :func:`code_checks` makes them for a row), as
    Python values: beyond_elastic_limit (None unless *ok*), rail_stress_max [Pa] and
    stress_utilisation [–] (NaN unless *ok*)."""
    beyond, others = _checks({"A": area, "u_total_max": u_total_max,
                              "elastic_limit": elastic_limit, "N_total_max": N_total_max,
                              "N_compression_max": N_compression_max,
                              "N_tension_max": N_tension_max}, ok)
    return {"beyond_elastic_limit": bool(beyond) if ok else None,
            **{name: float(value) for name, value in others.items()}}


def period_mean(values: np.ndarray, dx: float, period: float) -> float:
    """The residual creep as both nonlinear methods define it: the mean of the slip samples
    *values* (spacing *dx* [m]) over their first *period* [m], the imperfection length L_s
    (the trapezoid rule on their linear interpolant, exact to O(dx²) for a smooth periodic
    slip); the first value where the period is 0 (a constant load: nothing varies along the
    track)."""
    if period <= 0:
        return float(values[0])
    x = dx * np.arange(values.size)
    inside = x < period
    points = np.append(x[inside], period)
    samples = np.append(values[inside], np.interp(period, x, values))
    return float(np.trapezoid(samples, points) / period)
