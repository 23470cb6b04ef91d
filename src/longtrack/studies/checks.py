"""Checks of one study the schema cannot make (ranges, registered names, sizes), each mistake one
message naming its key path: :func:`check_study` for a parameter study (``studies:``),
:func:`check_irregularity` for an ``irregularity:`` study.  The whole config's checks (every
kind, names, roles) are :func:`longtrack.studies.kinds.check_config`.

Kept apart from the settings so that the solver's jobs do not depend on the modules only the
checks read (the irregularity study's, for one).
"""

from __future__ import annotations

import math

import numpy as np

from longtrack.api import SOLVERS, solvers_taking
from longtrack.core.foundations import FOUNDATIONS, with_layers, with_loaded_stretch
from longtrack.core.load_laws import LOAD_LAWS, track_from_config, vehicle_from_config
from longtrack.core.parameters import PARAMETERS, axis_parameters, complete_columns
from longtrack.core.registry import UnknownNameError
from longtrack.irregularity.spectra import SPECTRA, Band
from longtrack.loads.models import LOADS, axle_load_names
from longtrack.studies.config import (
    MAX_NAME_LENGTH,
    ConfigError,
    axis_values,
)
from longtrack.studies.irregularity import irregularity_settings
from longtrack.studies.settings import FOUNDATION_SECTIONS, study_load, study_settings, study_size

__all__ = ["check_study", "check_irregularity", "check_name", "MAX_RMS_CASES"]


#: Most RMS cases (speed × track × load × band) of one irregularity study: it runs as one job.
MAX_RMS_CASES = 10000


def check_irregularity(config: dict, name: str) -> None:
    """Checks of the ``irregularity:`` study *name* the schema cannot make (names, band,
    size, loads that meet the profile at their own phase); raises :class:`ConfigError`."""
    where = f"irregularity.{name}"
    settings = irregularity_settings(config, name)
    axes = settings["axes"]
    for variant in axes["mass"]:
        if variant not in settings["mass_variants_kg_m"]:
            raise ConfigError(f"{where}.mass: unknown mass variant {variant!r}; known: "
                              f"{', '.join(sorted(settings['mass_variants_kg_m']))}")
    for model in axes["load"]:
        try:
            in_phase = LOADS[model].in_phase
        except UnknownNameError as error:
            raise ConfigError(f"{where}.load: {error}") from None
        if in_phase:
            raise ConfigError(f"{where}.load: {model!r} is in phase along the train; a "
                              "random profile is fixed to the track: use axles_phased or "
                              "distributed_phased")
    _check_axle_positions(settings, where)
    _check_load_laws(settings, where)
    if len(set(settings["spectra"])) != len(settings["spectra"]):
        raise ConfigError(f"{where}.spectrum: lists a spectrum more than once")
    for spectrum in settings["spectra"]:
        try:
            SPECTRA[spectrum]
        except UnknownNameError as error:
            raise ConfigError(f"{where}.spectrum: {error}") from None
    try:
        Band(*settings["short_wave_band_m"])
    except ValueError as error:
        raise ConfigError(f"{where}.short_wave_band_m: {error}") from None
    if min(axes["speed_kmh"]) <= 0:
        raise ConfigError(f"{where}.speed_kmh: every speed must be > 0 km/h")
    for axis, values in axes.items():
        if len(set(values)) != len(values):
            raise ConfigError(f"{where}.{axis}: lists a value more than once")
    size = math.prod(len(values) for values in axes.values())
    if size > MAX_RMS_CASES:
        raise ConfigError(f"{where}: {size:,} RMS cases is more than {MAX_RMS_CASES:,} "
                          "(one job); shorten its axes")


def _check_axle_positions(settings: dict, where: str) -> None:
    """Every load of the study's load axis fits its train, and ``axle_positions_m`` goes with
    a load axis that has an axle load on it (they apply to its axle loads)."""
    loads = {}
    for model in map(str, settings["axes"]["load"]):
        try:
            loads[model] = study_load(settings, model)
        except ValueError as error:
            raise ConfigError(f"{where}.load: {error}") from None
    if settings["axle_positions_m"] is not None and all(
            load.axle_positions is None for load in loads.values()):
        raise ConfigError(f"{where}.axle_positions_m: goes with an axle load "
                          f"({', '.join(axle_load_names())}), not load "
                          f"{', '.join(map(repr, loads))}")


def _check_load_laws(settings: dict, where: str) -> None:
    """The study's load laws are registered; under the wheel–track law its ``vehicle:`` and
    ``track_vertical:`` make a wheel and a track."""
    laws = list(map(str, settings["axes"]["load_law"]))
    for law in laws:
        try:
            LOAD_LAWS[law]
        except UnknownNameError as error:
            raise ConfigError(f"{where}.load_law: {error}") from None
    if "wheel_track" not in laws:
        return
    try:
        vehicle_from_config(settings["vehicle"])
        track_from_config(settings["track_vertical"])
    except ValueError as error:
        raise ConfigError(f"{where} (or the top level): {error}") from None


def check_name(key: str, name: str, reserved: tuple[str, ...]) -> None:
    """Study *name* of config section *key* is not one of the *reserved* names (folders of
    ``results/`` the pipeline keeps for itself) and not longer than
    :data:`~longtrack.studies.config.MAX_NAME_LENGTH`."""
    if name in reserved or len(name) > MAX_NAME_LENGTH:
        raise ConfigError(
            f"{key}.{name[:MAX_NAME_LENGTH]}: a study may not be named "
            + (f"{name!r}: results/{name}/ is the pipeline's own (reserved: "
               f"{', '.join(reserved)})" if name in reserved
               else f"with more than {MAX_NAME_LENGTH} characters"))


def check_study(config: dict, name: str) -> None:
    """Checks of parameter study *name* the schema cannot make: axis ranges, mass variant
    names, the registered solver, load and foundation names (and that the load fits the
    train).  Raises :class:`ConfigError` naming the key path.  (Every axis has at least one
    value, so every study has cases; physics out of range, such as a period shorter than the
    train, is a per-case status, not a config error.)"""
    settings = study_settings(config, name)
    known = settings["mass_variants_kg_m"]
    for variant in settings["axes"]["mass"]:
        if variant not in known:
            raise ConfigError(
                f"studies.{name}.mass: unknown mass variant {str(variant)!r}; known: "
                f"{', '.join(sorted(known))} (define it under mass_variants_kg_m)")
    _check_load_laws(settings, f"studies.{name}")
    _check_size(config, settings, name)
    _check_finite(settings, name)
    if settings["profile_xi_m"] is not None:
        axis_values(settings["profile_xi_m"], "studies", name, "profile_xi_m")
    for key, registry, names in (("solver", SOLVERS, [settings["solver"]]),
                                 ("load", LOADS, settings["axes"]["load"]),
                                 ("foundation", FOUNDATIONS, [settings["foundation"]])):
        for entry in map(str, names):
            try:
                registry[entry]
            except UnknownNameError as error:
                raise ConfigError(f"studies.{name}.{key}: {error}") from None
    _check_layers(config["studies"][name], settings, name)
    solver = SOLVERS[settings["solver"]]
    if settings["loaded_track"] and not FOUNDATIONS[settings["foundation"]].loaded_stretch:
        raise ConfigError(
            f"studies.{name}.loaded_track: goes with foundation: "
            f"{' or '.join(with_loaded_stretch())}, not {settings['foundation']!r}")
    for load in map(str, settings["axes"]["load"]):
        refusal = solver.refusal(load, settings["foundation"])
        if refusal is not None:
            able = solvers_taking(load, settings["foundation"])
            raise ConfigError(f"studies.{name}.{refusal[0]}: {refusal[1]}"
                              + (f"; use solver: {' or '.join(able)}" if able else ""))
    problem = solver.Options.study_problem(settings)
    if problem is not None:
        path, why = problem
        raise ConfigError(f"studies.{name}.{path} (or solver.{path}): {why}")
    _check_options_taken(solver.Options, config["studies"][name], settings, name)
    _check_sections(solver, config["studies"][name], name)
    _check_axle_positions(settings, f"studies.{name}")


def _check_sections(solver, study: dict, name: str) -> None:
    """A section of other solvers' declared options (``time_domain:``, ``nonlinear:``) beside
    a solver that declares none there is refused, naming the solvers that take it."""
    own = solver.Options.sections()
    for key in sorted(study):
        takers = [other.name for other in SOLVERS.values() if key in other.Options.sections()]
        if takers and key not in own:
            raise ConfigError(f"studies.{name}.{key}: goes with solver: {' or '.join(takers)}, "
                              f"not solver: {solver.name}")


def _check_layers(study: dict, settings: dict, name: str) -> None:
    """The two-layer track's axes and section go with a layered foundation only, and its
    sleeper layer is lighter than every mass variant the study splits it from (m_r = m − m_s
    > 0)."""
    foundation = FOUNDATIONS[settings["foundation"]]
    keys = [parameter.axis for parameter in PARAMETERS.values()
            if parameter.layered and parameter.axis] + list(FOUNDATION_SECTIONS)
    if not foundation.layered:
        for key in keys:
            if key in study:
                raise ConfigError(f"studies.{name}.{key}: goes with foundation: "
                                  f"{' or '.join(with_layers())}, not {settings['foundation']!r}")
        return
    heaviest = float(np.max(settings["axes"]["ms_kg_m"]))
    for variant in map(str, settings["axes"]["mass"]):
        mass = float(settings["mass_variants_kg_m"][variant])
        if not heaviest < mass:
            raise ConfigError(
                f"studies.{name}.ms_kg_m (or fastening.sleeper_layer_mass_kg_m): a sleeper "
                f"layer of {heaviest:g} kg/m is not below the mass of variant {variant!r} "
                f"({mass:g} kg/m): it is part of that mass, the rails carry the rest; choose "
                "a lighter sleeper layer or a heavier mass variant")


def _check_options_taken(options, study: dict, settings: dict, name: str) -> None:
    """An option the study gives that goes with another option's value it does not have
    (:func:`~longtrack.solvers.base.option` ``goes_with``: the passage's travel beside the
    periodic method) is refused naming its key, never dropped silently."""
    declared = {item.name: item for item in options.declared()}
    values = options.settings_values(settings)
    given = []
    for item in declared.values():
        value = study
        for key in item.metadata["config"]:
            value = value.get(key) if isinstance(value, dict) else None
        if value is not None:
            given.append(item.name)
    for item in options.not_taken(given, values)[:1]:
        other, needed = item.metadata["goes_with"]
        path = ".".join(item.metadata["config"])
        other_path = ".".join(declared[other].metadata["config"])
        raise ConfigError(f"studies.{name}.{path}: goes with {other_path}: {needed}, not "
                          f"{values[other]!r}; remove it or change {other_path}")


def _check_size(config: dict, settings: dict, name: str) -> None:
    """Axis values distinct (case ids unique), the study within ``max_cases``, its profiles
    within ``max_profile_points``; sizes in exact integers."""
    for axis, values in settings["axes"].items():
        distinct = len(set(values.tolist()))
        if distinct != len(values):
            raise ConfigError(f"studies.{name}.{axis}: lists a value more than once "
                              f"({len(values) - distinct} repeated)")
    size = study_size(settings)
    if size > config["max_cases"]:
        raise ConfigError(f"studies.{name}: {size:,} cases is more than max_cases = "
                          f"{config['max_cases']:,}; shorten its axes or raise max_cases")
    if settings["profiles"] and settings["profile_xi_m"] is not None:
        points = len(axis_values(settings["profile_xi_m"], "studies", name, "profile_xi_m"))
        if size * points > config["max_profile_points"]:
            raise ConfigError(
                f"studies.{name}.profile_xi_m: {size:,} cases × {points:,} points is more "
                f"than max_profile_points = {config['max_profile_points']:,}")


def _check_finite(settings: dict, name: str) -> None:
    """Every parameter and the derived quantities (EA, θ₀, Δθ, ω, m v²) finite at the ends of
    the axes, so that no job meets an overflow."""
    ends = {axis: values[[0, -1]] if values.dtype.kind not in "US" else values[:1]
            for axis, values in settings["axes"].items()}
    given = {}
    for parameter in axis_parameters():
        values = np.asarray(ends[parameter.axis])
        given[parameter.column] = (values.astype(str) if values.dtype.kind in "US"
                                   else values.astype(float) * parameter.to_si)
    grid = np.meshgrid(*(np.arange(len(v)) for v in given.values()), indexing="ij")
    corners = {column: values[index.ravel()]
               for (column, values), index in zip(given.items(), grid, strict=True)}
    with np.errstate(over="ignore", invalid="ignore"):
        columns = complete_columns(corners, settings)
        derived = {"E·A": columns["E"] * columns["A"],
                   "m·v²": columns["m"] * columns["v_m_s"] ** 2}
    for key, values in {**columns, **derived}.items():
        values = np.asarray(values)
        if values.dtype.kind == "f" and not np.all(np.isfinite(values)):
            raise ConfigError(f"studies.{name}: {key} overflows (is not finite) with these "
                              "values; check the magnitudes of its axes and settings")


