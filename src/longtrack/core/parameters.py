"""The case parameters, each once: config key and unit, factor to SI, ``Cases`` field, Parquet
column and unit, command-line flag, meaning.

The study axes of the config schema, the construction of a study's cases, its Parquet columns,
the case id, the command line and the report's tables are all derived from :data:`PARAMETERS`;
adding a case parameter is one row here (plus its ``Cases`` field, if the solvers use it).
Derived quantities (θ₀, Δθ, ω) are computed by :mod:`longtrack.core.model`.
"""

from __future__ import annotations

import hashlib
import json
from collections.abc import Callable, Mapping
from dataclasses import dataclass

import numpy as np

from longtrack.core.cases import Cases, field_sign
from longtrack.core.foundations import FOUNDATIONS
from longtrack.core.load_laws import DEFAULT_LOAD_LAW, varying_load
from longtrack.core.model import (
    PAPER_IMPERFECTION,
    PAPER_TRACK,
    constant_load,
    imperfection_wavenumber,
    load_frequency,
)
from longtrack.core.paper_statements import PAPER_SPEED_KMH
from longtrack.core.registry import Registry
from longtrack.core.units import M_S_PER_KMH

__all__ = ["Parameter", "PARAMETERS", "axis_parameters", "complete_columns",
           "cases_from_columns", "case_ids", "parameter_units", "axis_default", "layered_track"]


@dataclass(frozen=True)
class Parameter:
    """One case parameter.

    Attributes
    ----------
    column : str
        Parquet column of a study table (SI unless the name says otherwise).
    unit : str
        Unit of the column.
    label : str
        Short name in the report's tables.
    description : str
        Meaning, with the paper's symbol.
    field : str, optional
        The :class:`~longtrack.core.cases.Cases` field it fills (``field_factor`` × column).
    field_factor : float
        Factor from the column to the field (train length → half-length: 0.5).
    axis : str, optional
        Study axis key in the config (its unit in the name); the column is axis × ``to_si``.
    config_unit : str, optional
        Unit of the axis value as the config and the report show it (default: ``unit``).
    to_si : float
        Factor from the config unit to the column's unit.
    setting : (str, str), optional
        (section, key) of a config value every case of a study shares.
    derive : callable, optional
        derive(columns, settings) → values, from the columns before it and the settings.
    cli_flag : str, optional
        Option of ``longtrack solve``, in the column's unit.
    default : float, optional
        The value of a single case that neither the command line nor a setting gives (the
        paper's section 5 example), in the column's unit.
    sign : str, optional
        'positive', 'nonnegative' or 'any' where the parameter fills no field (or needs a
        stricter sign than its field); by default its field's
        (:func:`~longtrack.core.cases.field_sign`), 'positive' without one.  Its CLI flag
        takes what it allows.
    shown : bool
        Listed with the cases that have no result in the report.
    identifies : bool
        A text column that enters the case id (numeric columns always do).
    layered : bool
        A parameter of the two-layer track (:attr:`FoundationModel.layered`): its axis and its
        flag go with such a foundation only; elsewhere the tables have no such column (the
        :class:`Cases` field keeps its default 0: one layer), so the studies before it keep
        their columns and case ids.
    cli_derived : bool
        Derived on the command line too where its flag is not given (from the other flags and
        the settings), not set to its ``default``.
    """

    column: str
    unit: str
    label: str
    description: str
    field: str | None = None
    field_factor: float = 1.0
    axis: str | None = None
    config_unit: str | None = None
    to_si: float = 1.0
    setting: tuple[str, str] | None = None
    derive: Callable[[Mapping, Mapping], np.ndarray] | None = None
    cli_flag: str | None = None
    default: float | None = None
    sign: str | None = None
    shown: bool = False
    identifies: bool = False
    layered: bool = False
    cli_derived: bool = False

    @property
    def display_unit(self) -> str:
        return self.config_unit or self.unit

    @property
    def allowed_sign(self) -> str:
        """'positive', 'nonnegative' or 'any': what values the parameter takes."""
        return self.sign or (field_sign(self.field) if self.field else "positive")


def _mass(columns, settings):
    variants = settings["mass_variants_kg_m"]
    return np.array([variants[name] for name in columns["mass_variant"]], dtype=float)


def _theta0(columns, settings):
    return constant_load(settings["train"]["mu"], settings["train"]["q0_N_m"])


def _varying_load(columns, settings):
    """(Δθ, contact_loss) of the cases under their load laws (:data:`LOAD_LAWS`)."""
    laws = columns.get("load_law", settings.get("load_law") or DEFAULT_LOAD_LAW)
    return varying_load(laws, load_frequency(columns["v_m_s"], columns["Ls"]), columns["v_m_s"],
                        settings)


def layered_track(settings: Mapping) -> bool:
    """Whether the settings' foundation (a study's, or the command line's) has two layers."""
    foundation = settings.get("foundation") or "uniform"
    return foundation in FOUNDATIONS and FOUNDATIONS[foundation].layered


def _fastening(key: str):
    """derive() of a two-layer track's value: the settings' ``fastening.<key>`` where the
    study's foundation has two layers, else 0 (no fastening layer)."""
    def derive(columns, settings):
        return float(settings["fastening"][key]) if layered_track(settings) else 0.0
    return derive


def _loaded(key: str, column: str, to_si: float):
    """derive() of a loaded-track value: the study's ``loaded_track.<key>`` in SI, else the
    unloaded value of *column* (a uniform track)."""
    def derive(columns, settings):
        value = (settings.get("loaded_track") or {}).get(key)
        return columns[column] if value is None else float(value) * to_si
    return derive


_PARAMETER_ROWS: tuple[Parameter, ...] = (
    Parameter("speed_kmh", "km/h", "speed", "train speed v", axis="speed_kmh",
              cli_flag="--speed-kmh", default=PAPER_SPEED_KMH, sign=field_sign("speed"),
              shown=True),
    Parameter("v_m_s", "m/s", "v", "train speed v", field="speed",
              derive=lambda columns, settings: columns["speed_kmh"] * M_S_PER_KMH),
    Parameter("k", "N/m^2", "k", "longitudinal foundation stiffness k",
              field="foundation_stiffness", axis="k_kN_m2", config_unit="kN/m²", to_si=1e3,
              cli_flag="--k", default=PAPER_TRACK.foundation_stiffness, shown=True),
    Parameter("c", "N*s/m^2", "c", "longitudinal foundation damping c",
              field="foundation_damping", axis="c_Ns_m2", config_unit="N·s/m²", cli_flag="--c",
              default=PAPER_TRACK.foundation_damping, shown=True),
    Parameter("Ls", "m", "L_s", "imperfection length L_s", axis="Ls_m", cli_flag="--Ls",
              default=PAPER_IMPERFECTION.length, shown=True),
    Parameter("mass_variant", "-", "mass variant", "name of a mass variant of the config",
              axis="mass"),
    Parameter("load", "-", "load", "load model over the train (longtrack.LOADS)",
              axis="load", identifies=True),
    Parameter("load_law", "-", "load law", "law of the varying load (longtrack.LOAD_LAWS); "
              "its effect is all in Δθ, which the case id holds", axis="load_law"),
    Parameter("m", "kg/m", "m", "mass per unit length m (rails, optionally sleepers)",
              field="mass_per_length", derive=_mass, cli_flag="--mass",
              default=PAPER_TRACK.mass_per_length, shown=True),
    Parameter("E", "Pa", "E", "Young's modulus of rail steel E", field="youngs_modulus",
              setting=("track", "E_Pa"), cli_flag="--E"),
    Parameter("A", "m^2", "A", "cross-section area of the two rails A", field="rail_area",
              setting=("track", "A_m2"), cli_flag="--A"),
    Parameter("train_length", "m", "2·l_t", "train length 2·l_t", field="half_length",
              field_factor=0.5, setting=("train", "length_m"), cli_flag="--train-length"),
    Parameter("theta0", "N/m", "θ₀", "constant longitudinal load θ₀ = μ·q₀ (eq. 1)",
              field="theta0", derive=_theta0, cli_flag="--theta0"),
    Parameter("dtheta", "N/m", "Δθ", "amplitude of the varying load Δθ (eqs. 2, 3: μ_v·2·s₀·k_c "
              "under the contact-spring law)", field="dtheta",
              derive=lambda columns, settings: _varying_load(columns, settings)[0],
              cli_flag="--dtheta", cli_derived=True),
    Parameter("contact_loss", "-", "contact loss", "the varying axle force reaches the static "
              "axle load (wheel_track law): the wheel would lift off, no linear answer",
              derive=lambda columns, settings: _varying_load(columns, settings)[1]),
    Parameter("omega", "rad/s", "ω", "circular frequency of the varying load ω = 2πv/L_s "
              "(eq. 2)", field="omega",
              derive=lambda columns, settings: load_frequency(columns["v_m_s"], columns["Ls"])),
    Parameter("kappa", "rad/m", "κ", "wavenumber of the imperfection κ = 2π/L_s (phased loads)",
              field="imperfection_wavenumber",
              derive=lambda columns, settings: imperfection_wavenumber(columns["Ls"])),
    Parameter("k_loaded", "N/m^2", "k_L", "foundation stiffness under the train k_L (UIC "
              "774-3 loaded track; k unless set)", field="loaded_stiffness",
              derive=_loaded("k_kN_m2", "k", 1e3), cli_flag="--k-loaded", cli_derived=True),
    Parameter("c_loaded", "N*s/m^2", "c_L", "foundation damping under the train c_L (c unless "
              "set)", field="loaded_damping", derive=_loaded("c_Ns_m2", "c", 1.0),
              cli_flag="--c-loaded", cli_derived=True),
    Parameter("elastic_limit", "m", "u₀", "elastic limit u₀ of the track's resistance (UIC "
              "774-3): the linear model holds while max|u| ≤ u₀",
              field="elastic_limit", setting=("resistance", "elastic_limit_m"), cli_flag="--u0"),
    Parameter("kf", "N/m^2", "k_f", "fastenings' longitudinal stiffness k_f per metre of track, "
              "both rails (two-layer track; 0: one layer)", field="fastening_stiffness",
              axis="kf_N_m2", config_unit="N/m²", derive=_fastening("stiffness_N_m2"),
              cli_flag="--fastening-stiffness", sign="positive", layered=True,
              cli_derived=True),
    Parameter("cf", "N*s/m^2", "c_f", "fastenings' longitudinal damping c_f per metre of track "
              "(two-layer track)", field="fastening_damping", derive=_fastening("damping_Ns_m2"),
              cli_flag="--fastening-damping", layered=True, cli_derived=True),
    Parameter("ms", "kg/m", "m_s", "the sleeper layer's mass m_s per metre, part of m (two-layer "
              "track: the rails carry m − m_s)", field="sleeper_layer_mass", axis="ms_kg_m",
              derive=_fastening("sleeper_layer_mass_kg_m"), cli_flag="--sleeper-layer-mass",
              sign="positive", layered=True, cli_derived=True),
)

#: Every case parameter by its column, in table order (a new one: :meth:`Registry.register`).
PARAMETERS: Registry[Parameter] = Registry(
    "case parameter", {parameter.column: parameter for parameter in _PARAMETER_ROWS})

def axis_parameters() -> tuple[Parameter, ...]:
    """The parameters that are study axes, in axis order (the last varies fastest)."""
    return tuple(parameter for parameter in PARAMETERS.values() if parameter.axis)


def axis_default(parameter: Parameter, settings: Mapping) -> list:
    """The values of *parameter*'s axis where a study gives none: its fastening value on a
    two-layer track, 0 elsewhere (a layered axis, whose column a one-layer table does not
    have); None for an axis every study must give."""
    if not parameter.layered:
        return None
    return [float(parameter.derive({}, settings)) / parameter.to_si]


def parameter_units(settings: Mapping | None = None) -> dict[str, str]:
    """Column → unit of every parameter column of a table of *settings*, in table order: the
    two-layer track's only where its foundation has two layers."""
    layered = settings is not None and layered_track(settings)
    return {parameter.column: parameter.unit for parameter in PARAMETERS.values()
            if layered or not parameter.layered}


def complete_columns(given: Mapping[str, np.ndarray], settings: Mapping
                     ) -> dict[str, np.ndarray]:
    """Every parameter column that *given* and *settings* determine, in table order.

    *given* holds columns already known (axis values in column units, or values the command
    line sets); the rest come from the *settings* (``setting``, config-shaped) or are derived
    (``derive``).  An axis not given is left out (the command line gives m, not a variant).
    """
    count = max((np.size(value) for value in given.values()), default=1)
    columns: dict[str, np.ndarray] = {}
    layered = layered_track(settings)
    for parameter in PARAMETERS.values():
        if parameter.layered and not layered:
            continue  # one layer: the Cases' default, no fastening layer
        if parameter.column in given:
            value = given[parameter.column]
        elif parameter.setting is not None:
            section, key = parameter.setting
            value = float(settings[section][key])
        elif parameter.derive is not None:
            value = parameter.derive(columns, settings)
        else:
            continue
        value = np.asarray(value)
        columns[parameter.column] = np.full(count, value) if value.ndim == 0 else value
    return columns


def cases_from_columns(columns: Mapping) -> Cases:
    """The :class:`~longtrack.core.cases.Cases` of a table (dict of arrays, a DataFrame, or a row)
    with the parameter columns."""
    return Cases(**{parameter.field: np.asarray(columns[parameter.column], dtype=float)
                    * parameter.field_factor
                    for parameter in PARAMETERS.values() if parameter.field
                    and (parameter.column in columns or not parameter.layered)})


def _splitmix(state: np.ndarray, bits: np.ndarray) -> np.ndarray:
    with np.errstate(over="ignore"):
        state = state ^ bits
        state = state + np.uint64(0x9E3779B97F4A7C15)
        state = (state ^ (state >> np.uint64(30))) * np.uint64(0xBF58476D1CE4E5B9)
        state = (state ^ (state >> np.uint64(27))) * np.uint64(0x94D049BB133111EB)
        return state ^ (state >> np.uint64(31))


def case_ids(columns: Mapping, method: Mapping) -> np.ndarray:
    """A stable 64-bit id of each case: its parameters and the method that solves it.

    *method* (solver name, the options it reads, load and foundation models) enters as
    canonical JSON hashed by BLAKE2b, so that no two option sets share a seed; each numeric
    parameter column then mixes its float64 bit pattern in (splitmix64, vectorised).  The id
    does not depend on the row's position, the chunking or the machine.
    """
    numeric = [parameter.column for parameter in PARAMETERS.values()
               if parameter.column in columns
               and np.asarray(columns[parameter.column]).dtype.kind == "f"]
    text = [parameter.column for parameter in PARAMETERS.values()
            if parameter.identifies and parameter.column in columns]
    canonical = json.dumps({"method": method, "parameters": numeric + text}, sort_keys=True,
                           separators=(",", ":"))
    count = len(np.asarray(columns[numeric[0]]))
    state = np.full(count, _digest(canonical), dtype=np.uint64)
    for column in numeric:
        bits = np.ascontiguousarray(columns[column], dtype="<f8").view("<u8")
        state = _splitmix(state, bits)
    for column in text:
        names, where = np.unique(np.asarray(columns[column]).astype(str), return_inverse=True)
        digests = np.array([_digest(name) for name in names], dtype=np.uint64)
        state = _splitmix(state, digests[where])
    return state


def _digest(text: str) -> int:
    """64 bits of BLAKE2b of *text*."""
    return int.from_bytes(hashlib.blake2b(text.encode(), digest_size=8).digest(), "little")
