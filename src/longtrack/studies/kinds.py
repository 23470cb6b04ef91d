"""STUDY_KINDS: the kinds of study a config holds, one top-level section each, and the checks of
a whole config.

* ``studies:`` — parameter studies: a grid of cases solved by chunk (the rules of
  ``workflow/rules/studies.smk``), ``results/<name>/summary.parquet`` (and profiles).
* ``irregularity:`` — RMS responses to random vertical profiles
  (:mod:`longtrack.studies.irregularity`).
* ``bridges:`` — track–bridge cases of UIC 774-3's staged analysis
  (:mod:`longtrack.studies.bridges`).

Every kind but the grid is one job per study (the rule ``study_table``): the kind's
``settings`` from the job's params, its ``table`` from them, written with its ``units`` to
``results/<kind>/<name>.parquet``; a kind with a ``size`` (the bridges) in chunks of
``chunk_size`` rows, a job each (rule ``kind_chunk``), which that job merges.  A job's params
are the config sections of the kind's ``sections`` and the study
(:func:`longtrack.workflow.kind_params`); the report reads the study bound to each of the
kind's ``roles``.  A new kind is a module with those functions, one
row here, its section in ``config/schema.yaml`` and its use in the report: the rule, its
params, ``rule all`` and the report's inputs follow.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import Path

import pandas as pd

from longtrack.core.registry import Registry
from longtrack.studies.bridges import (
    BRIDGE_ROLES,
    bridge_count,
    bridge_settings,
    bridge_table,
    bridge_units,
    check_bridges,
)
from longtrack.studies.cancellation import cancellation_axes
from longtrack.studies.checks import check_irregularity, check_name, check_study
from longtrack.studies.config import (
    RESERVED_NAMES,
    ConfigError,
    check_values,
    complete_config,
    fill_defaults,
)
from longtrack.studies.grid import study_units
from longtrack.studies.irregularity import (
    IRREGULARITY_ROLES,
    irregularity_settings,
    rms_table,
    rms_units,
)
from longtrack.studies.paths import PATHS
from longtrack.studies.roles import ROLES, bind_study_roles
from longtrack.studies.settings import SHARED_SECTIONS, STUDY_SECTIONS, study_settings
from longtrack.studies.tables import kind_chunk_identity

__all__ = ["StudyKind", "STUDY_KINDS", "GRID", "table_kinds", "kind_chunk_ranges",
           "kind_chunk_identities", "kind_table", "default_names", "bind_kind_roles",
           "check_config", "prepare_config"]


@dataclass(frozen=True)
class StudyKind:
    """A kind of study: a top-level config section of named studies.

    Attributes
    ----------
    description : str
        One line for the README and the schema.
    settings : callable
        ``settings(config, name) -> dict``: study *name*'s settings from a config that holds
        at least the kind's *sections* and the study.
    check : callable
        ``check(config, name)``: raises :class:`~longtrack.studies.config.ConfigError` naming
        the key path of what the schema cannot check.
    sections : tuple of str
        The top-level config sections *settings* reads besides the kind's own: a job's params.
    roles : mapping
        Role → what the report expects of the study bound to it.
    units : callable
        ``units(settings) -> {column: unit}`` of the kind's table (SI).
    table : callable or None
        ``table(settings) -> DataFrame``, the kind's table, a ``status`` column among its
        columns (:data:`~longtrack.core.statuses.STATUSES`); None for the parameter grid,
        solved by chunk.
    size : callable or None
        ``size(settings) -> int``, the rows of a study of a kind made by chunk of
        ``settings["chunk_size"]`` rows, each ``table(settings, start, stop)`` in a job of its
        own (rule ``kind_chunk``) and merged (rule ``study_table``); None: the table in one
        job.
    mem_mb, runtime_min : int
        The job's resources for a scheduler (MB, minutes).
    """

    description: str
    settings: Callable[[dict, str], dict]
    check: Callable[[dict, str], None]
    sections: tuple[str, ...]
    roles: Mapping[str, str]
    units: Callable[[dict], dict[str, str]]
    table: Callable[..., pd.DataFrame] | None = None
    size: Callable[[dict], int] | None = None
    mem_mb: int = 1000
    runtime_min: int = 30


#: The parameter grid's config section.
GRID = "studies"

STUDY_KINDS: Registry[StudyKind] = Registry("study kind", {
    GRID: StudyKind("parameter studies: a grid of cases, solved by chunk", study_settings,
                    check_study, STUDY_SECTIONS, ROLES, study_units),
    "irregularity": StudyKind(
        "RMS response to random vertical profiles over speed, track, load and band",
        irregularity_settings, check_irregularity, SHARED_SECTIONS, IRREGULARITY_ROLES,
        rms_units, table=rms_table),
    "bridges": StudyKind(
        "track–bridge interaction (UIC 774-3) over deck length, bearing stiffness, "
        "temperatures, braking and resistance", bridge_settings, check_bridges, ("max_cases",),
        BRIDGE_ROLES, bridge_units, table=bridge_table, size=bridge_count, runtime_min=60),
})


def table_kinds() -> list[str]:
    """The kinds made by one job per study (all but the grid), or by chunk (``size``)."""
    return [key for key, kind in STUDY_KINDS.items() if kind.table is not None]


def kind_chunk_ranges(key: str, settings: Mapping) -> list[tuple[int, int]]:
    """(start, stop) of each chunk of a study of kind *key* made by chunk (none for a kind
    made in one job)."""
    kind = STUDY_KINDS[key]
    if kind.size is None:
        return []
    rows, size = kind.size(settings), settings["chunk_size"]
    return [(start, min(start + size, rows)) for start in range(0, rows, size)]


def kind_chunk_identities(key: str, name: str, fingerprint: str, settings: Mapping
                          ) -> list[dict]:
    """What each chunk of study *name* of kind *key* under the config *fingerprint* is
    (:func:`~longtrack.studies.tables.kind_chunk_identity`): the chunk's job writes it, the
    merge checks it."""
    return [kind_chunk_identity(key, name, fingerprint, index, start, stop)
            for index, (start, stop) in enumerate(kind_chunk_ranges(key, settings))]


def kind_table(key: str, name: str) -> str:
    """Where study *name* of kind *key* is written (a grid study: its summary)."""
    if STUDY_KINDS[key].table is None:
        return PATHS["summary"].format(study=name)
    return PATHS["kind_table"].format(kind=key, name=name)


def default_names(config: Mapping, key: str) -> list[str]:
    """Names of the studies of kind *key* that ``rule all`` builds (``default``, true unless
    set)."""
    return [name for name, study in (config.get(key) or {}).items()
            if study.get("default", True)]


def bind_kind_roles(config: dict, key: str) -> dict[str, str]:
    """Role → study name of kind *key* for every bound role of the kind."""
    return bind_study_roles(config, key, STUDY_KINDS[key].roles)


def check_config(config: dict) -> None:
    """Checks of a whole config the schema cannot make: every study of every kind (its own
    ``check``), names (not reserved, not shared between kinds), the report's roles and the
    cancellation map's size.
    Raises :class:`ConfigError` naming the key path."""
    reserved = tuple(dict.fromkeys((*RESERVED_NAMES, *STUDY_KINDS)))
    kind_of: dict[str, str] = {}
    for key, kind in STUDY_KINDS.items():
        for name in config.get(key) or {}:
            check_name(key, name, reserved)
            if name in kind_of:
                raise ConfigError(f"{key}.{name}: a study of {kind_of[name]}: has this name; "
                                  "give this one its own")
            kind_of[name] = key
            kind.check(config, name)
    known = [role for kind in STUDY_KINDS.values() for role in kind.roles]
    for role in config.get("report") or {}:
        if role not in known:
            raise ConfigError(f"report.{role}: unknown role {role!r}; known roles: "
                              f"{', '.join(known)}")
    for key in STUDY_KINDS:
        try:
            bind_kind_roles(config, key)
        except ValueError as error:
            raise ConfigError(str(error)) from None
    if "cancellation" in config:  # filled in from the schema
        cancellation_axes(config["cancellation"])


def prepare_config(config: dict, schema: str | Path) -> dict:
    """A config as the workflow sees it, in place: its values checked (:func:`check_values`),
    validated against *schema* with its defaults filled in (:func:`fill_defaults`), the
    paper's values completed, and checked (:func:`check_config`).  Returns *config*."""
    check_values(config, schema)
    fill_defaults(config, schema)
    complete_config(config)
    check_config(config)
    return config
