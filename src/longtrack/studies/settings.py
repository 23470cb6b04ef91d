"""A study's settings: the config's shared sections with the study's overrides, its axes, its
solver options and load, its size in cases and chunks."""

from __future__ import annotations

import copy
import math

from longtrack.core.foundations import FOUNDATIONS
from longtrack.core.load_laws import DEFAULT_LOAD_LAW, LOAD_LAWS
from longtrack.core.parameters import axis_default, axis_parameters
from longtrack.loads.models import LOADS
from longtrack.loads.shapes import LoadDistribution
from longtrack.solvers.base import Discretisation, SolverOptions
from longtrack.studies.config import ConfigError, axis_values

__all__ = ["OVERRIDABLE", "SHARED_SECTIONS", "STUDY_SECTIONS", "base_settings", "study_settings",
           "default_studies", "study_size", "chunk_count", "solver_options", "study_load",
           "case_method", "train_axles", "fill_train_axles", "LAW_SECTIONS",
           "FOUNDATION_SECTIONS", "sections_read"]

#: Settings a study may override (the rest of its keys are its own).
OVERRIDABLE = ("track", "train", "imperfection", "mass_variants_kg_m", "tolerance",
               "error_bound", "paper_mode", "time_domain", "nonlinear", "chunk_size", "resistance",
               "loaded_track")


#: Config sections every kind of study reads, each overridable key by key per study.
SHARED_SECTIONS = ("track", "train", "imperfection", "mass_variants_kg_m", "resistance",
                   "vehicle", "track_vertical", "fastening")
#: Every top-level config section :func:`study_settings` reads (besides ``studies``): a
#: parameter study's jobs are given these and no others, so editing another section (the
#: report's, ``fig2_bilinear:``, ``irregularity:``) reruns none of its chunks.
STUDY_SECTIONS = (*SHARED_SECTIONS, "solver", "chunk_size", "strict", "loaded_track")
#: Shared sections only a load law reads (its :attr:`~longtrack.core.load_laws.LoadLaw.sections`):
#: a study depends on them only where one of its laws reads them.
LAW_SECTIONS = ("vehicle", "track_vertical")
#: Shared sections only a foundation reads (its :attr:`FoundationModel.sections`).
FOUNDATION_SECTIONS = ("fastening",)


def sections_read(sections, study) -> tuple[str, ...]:
    """Those of *sections* the config's *study* reads: :data:`LAW_SECTIONS` only where one of
    its load laws (``load_law``, one name or several; the paper's if none) reads them, and
    :data:`FOUNDATION_SECTIONS` only where its foundation does, so an edit of the vehicle
    reruns only the studies of the wheel–track law, one of the fastening only the two-layer
    studies."""
    laws = study.get("load_law") or DEFAULT_LOAD_LAW
    laws = [laws] if isinstance(laws, str) else list(laws)
    read = {section for law in laws if law in LOAD_LAWS for section in LOAD_LAWS[law].sections}
    foundation = study.get("foundation") or "uniform"
    read |= set(FOUNDATIONS[foundation].sections if foundation in FOUNDATIONS else ())
    return tuple(section for section in sections
                 if section not in (*LAW_SECTIONS, *FOUNDATION_SECTIONS) or section in read)


def base_settings(config: dict, study: dict) -> dict:
    """The config's :data:`SHARED_SECTIONS` the study reads (:func:`sections_read`) with
    *study*'s overrides on top, key by key."""
    settings = {key: dict(config[key]) for key in sections_read(SHARED_SECTIONS, study)}
    for key in settings:
        settings[key].update(study.get(key, {}))
    return settings


def study_settings(config: dict, name: str) -> dict:
    """The settings of study *name*: top-level values with the study's overrides on top."""
    if name not in config.get("studies", {}):
        raise ConfigError(f"studies.{name}: no such study; known: "
                          f"{', '.join(sorted(config.get('studies', {})))}")
    study = config["studies"][name]
    # Every key of the config's solver: section (tolerance, error_bound, its sections: where
    # the solvers' declared options live, solvers.base.option), a study overriding any of them.
    solver = {key: dict(value) if isinstance(value, dict) else value
              for key, value in config["solver"].items()}
    settings = {
        **base_settings(config, study),
        **solver,
        "chunk_size": config["chunk_size"],
        "strict": config.get("strict", False),
        "loaded_track": dict(config.get("loaded_track") or {}),
    }
    for key in dict.fromkeys((*OVERRIDABLE, *solver)):
        if key in study and key not in SHARED_SECTIONS:
            value = study[key]
            settings[key] = {**settings[key], **value} if isinstance(value, dict) else value
    for key in ("solver", "profiles", "profile_xi_m", "default", "spectral_paper_mode", "load",
                "load_law", "foundation", "axle_positions_m"):
        settings[key] = copy.deepcopy(study.get(key))
    settings["solver"] = settings["solver"] or "closed"
    loads = settings.pop("load") or "uniform"
    laws = settings.pop("load_law") or DEFAULT_LOAD_LAW
    settings["foundation"] = settings["foundation"] or "uniform"
    axes = {**study, "load": [loads] if isinstance(loads, str) else loads,
            "load_law": [laws] if isinstance(laws, str) else laws}
    fill_train_axles(settings, axes["load_law"], f"studies.{name}")
    settings["axes"] = {parameter.axis: axis_values(
        axes[parameter.axis] if parameter.axis in axes else axis_default(parameter, settings),
        "studies", name, parameter.axis) for parameter in axis_parameters()}
    return settings


def default_studies(config: dict) -> list[str]:
    """Names of the studies that ``rule all`` builds."""
    return [name for name, study in config["studies"].items() if study.get("default", True)]


def study_size(settings: dict) -> int:
    """Number of cases of a study (product of the axis lengths)."""
    return math.prod(len(values) for values in settings["axes"].values())


def chunk_count(settings: dict) -> int:
    """Number of chunks of ``chunk_size`` cases."""
    return max(1, -(-study_size(settings) // settings["chunk_size"]))


def _discretisation(settings) -> Discretisation | None:
    """The fixed λ, n for the paper solver and for spectral in paper mode; else None (auto)."""
    if settings["solver"] == "paper" or (settings["solver"] == "spectral"
                                         and settings.get("spectral_paper_mode")):
        return Discretisation(settings["paper_mode"]["period_m"], settings["paper_mode"]["modes"])
    return None


def solver_options(settings: dict) -> SolverOptions:
    """The options of the study's solver (its :attr:`~longtrack.solvers.base.Solver.Options`,
    from the config's ``solver:`` section with the study's overrides)."""
    # Imported here: a job that only reads settings (a figure) need not load the solvers.
    from longtrack.api import SOLVERS

    options = SOLVERS[settings["solver"]].Options
    return SOLVERS[settings["solver"]].options_from({
        "discretisation": _discretisation(settings),
        "error_bound": settings["error_bound"], **options.settings_values(settings)})


def fill_train_axles(settings: dict, laws, where: str) -> None:
    """Set ``vehicle.axles`` (N_axles, :func:`train_axles`: the layout's, one fact) in
    *settings*, in place, where one of the *laws* is the wheel–track law; a train its layout
    does not fit is a ConfigError naming *where*."""
    if "wheel_track" not in laws:
        return
    try:
        settings["vehicle"]["axles"] = train_axles(settings)
    except ValueError as error:
        raise ConfigError(f"{where}.load_law: wheel_track spreads each axle's force over the "
                          f"train, but {error}") from None


def train_axles(settings: dict) -> int:
    """N_axles of the study's train: its ``axle_positions_m``, else the assumed layout's (the
    wheel–track law spreads each axle's force over the train)."""
    positions = settings.get("axle_positions_m")
    if positions is not None:
        return len(positions)
    return len(LOADS["axles"].build(settings["train"]["length_m"], None).axle_positions)


def study_load(settings: dict, model: str, train_length: float | None = None
               ) -> LoadDistribution:
    """The load distribution of the study's load *model* (a name of
    :data:`longtrack.loads.LOADS` on its ``load`` axis), with its ``axle_positions_m`` if
    given."""
    positions = settings.get("axle_positions_m")
    load = LOADS[model].build(train_length or settings["train"]["length_m"],
                              None if positions is None else tuple(positions))
    load.validate((train_length or settings["train"]["length_m"]) / 2)
    return load


def case_method(settings: dict) -> dict:
    """What, besides the parameters, decides a case's numbers (for its id)."""
    return {"solver": settings["solver"], "options": solver_options(settings).describe(),
            "axle_positions_m": settings.get("axle_positions_m"),
            "foundation": settings["foundation"]}

