"""The wiring of the Snakemake workflow, kept here so that it is tested without Snakemake: where
each table lives, which studies and figures a config asks for, what reruns a job.

* A job's ``params`` is the canonical JSON of everything in the config that can change its
  numbers (:func:`study_params`): the config sections its settings read and the study itself,
  so an edit elsewhere (the report, another study kind) reruns none of its jobs.
* A rule's inputs include the library modules its script imports, found from the import graph
  (:func:`script_modules`): editing a caption reruns the figures and the report, not the
  solver's chunks.
"""

from __future__ import annotations

import functools
import json
import re
from collections.abc import Mapping
from pathlib import Path

from longtrack.report.figures import FIGURES
from longtrack.studies.experiments import EXPERIMENTS
from longtrack.studies.kinds import GRID, STUDY_KINDS, bind_kind_roles, table_kinds
from longtrack.studies.paths import PATHS
from longtrack.studies.roles import bind_roles
from longtrack.studies.settings import STUDY_SECTIONS, sections_read

__all__ = ["table_path", "study_params", "figure_inputs", "drawable_figures",
           "kind_script_modules",
           "script_modules", "kind_params", "PATHS", "experiment_inputs", "experiment_params",
           "report_roles"]

_PACKAGE = Path(__file__).resolve().parent


def table_path(kind: str, study: str) -> str:
    """Where a study's table of *kind* ('summary', 'profiles', or 'experiment:<name>', an
    experiment's table) is written."""
    if kind.startswith("experiment:"):
        return PATHS["experiment"].format(experiment=kind.removeprefix("experiment:"))
    if kind not in ("summary", "profiles"):
        raise ValueError(f"unknown table kind {kind!r}; known: summary, profiles, "
                         "experiment:<name>")
    return PATHS[kind].format(study=study)


def kind_params(config: Mapping, key: str, name: str) -> str:
    """Canonical JSON of what decides the numbers of study *name* of kind *key*
    (:data:`~longtrack.studies.kinds.STUDY_KINDS`): the config sections its settings read (the
    vehicle's only under a law that reads it, :func:`~longtrack.studies.settings.sections_read`)
    and the study itself, without its ``default`` flag."""
    study = {item: value for item, value in config[key][name].items() if item != "default"}
    rest = {section: config[section]
            for section in sections_read(STUDY_KINDS[key].sections, config[key][name])
            if section in config}
    return json.dumps({**rest, key: {name: study}}, sort_keys=True)


def study_params(config: Mapping, name: str) -> str:
    """Canonical JSON of what decides parameter study *name*'s numbers (:func:`kind_params`:
    the sections of :data:`~longtrack.studies.settings.STUDY_SECTIONS` and the study)."""
    return kind_params(config, GRID, name)


def _kind_of_role(role: str) -> str:
    """The study kind whose studies play *role* (a parameter study's, or another kind's)."""
    return next((kind for kind in table_kinds() if role in STUDY_KINDS[kind].roles), GRID)


def _role_table(role: str, roles: Mapping[str, str]) -> str:
    """The table of the study bound to *role*: a parameter study's summary, another kind's
    table."""
    kind = _kind_of_role(role)
    return (table_path("summary", roles[role]) if kind == GRID
            else PATHS["kind_table"].format(kind=kind, name=roles[role]))


def experiment_inputs(name: str, roles: Mapping[str, str]) -> dict[str, str]:
    """Role → table path of every study experiment *name* reads (its required roles and the
    optional ones that are bound; *roles* those of every kind, :func:`report_roles`): a
    parameter study's summary, another kind's table."""
    experiment = EXPERIMENTS[name]
    return {role: _role_table(role, roles)
            for role in (*experiment.roles, *experiment.optional_roles) if role in roles}


def experiment_params(config: Mapping, name: str, roles: Mapping[str, str]) -> str:
    """Canonical JSON of what decides experiment *name*'s table: the config sections it reads,
    and for each study it reads, that study (under its kind's section) with the sections of
    its kind's settings (:data:`~longtrack.studies.settings.STUDY_SECTIONS` for a parameter
    study) and the role it plays."""
    read = experiment_inputs(name, roles)
    kinds = {role: _kind_of_role(role) for role in read}
    sections = [*EXPERIMENTS[name].sections,
                *(section for kind in dict.fromkeys(kinds.values())
                  for section in (STUDY_SECTIONS if kind == GRID else STUDY_KINDS[kind].sections))]
    studies: dict = {}
    for role, kind in kinds.items():
        studies.setdefault(kind, {})[roles[role]] = config[kind][roles[role]]
    return json.dumps({**{section: config[section] for section in sections if section in config},
                       **studies, "roles": {role: roles[role] for role in read}}, sort_keys=True)


def report_roles(config: Mapping) -> dict[str, str]:
    """Role → study of every bound role the report's figures may read: the parameter studies'
    (:func:`~longtrack.studies.roles.bind_roles`) and those of the other study kinds."""
    return {**bind_roles(config), **{role: name for kind in table_kinds()
                                     for role, name in bind_kind_roles(config, kind).items()}}


def figure_inputs(name: str, roles: Mapping[str, str]) -> dict[str, str] | None:
    """Input key → path of every table figure *name* reads, given role → study
    (:func:`report_roles`); None if a role it needs is not bound (the figure is then not
    drawn).  An input of table ``kind`` is the table of the study kind whose role it is."""
    paths = {}
    for key, item in FIGURES[name].inputs.items():
        if item.role not in roles:
            if not item.optional:
                return None
        elif item.table == "kind":
            paths[key] = _role_table(item.role, roles)
        else:
            paths[key] = table_path(item.table, roles[item.role])
    return paths


def drawable_figures(roles: Mapping[str, str]) -> list[str]:
    """The figures whose required roles are all bound, in registry order."""
    return [name for name in FIGURES if figure_inputs(name, roles) is not None]


#: Solvers whose chunks take seconds a case, not microseconds: started before the others.
SLOW_SOLVERS = ("nonlinear", "spectral")


def study_priority(study: str, settings: Mapping, roles: Mapping[str, str]) -> int:
    """The scheduling priority of a study's chunks and merge: 10 for the study the Fig. 2
    passages on the bilinear track wait for (role fig2, the report's longest job) and for the
    studies of a slow solver, so that no long job is left to start last; 0 for the rest."""
    return 10 if study == roles.get("fig2") or settings["solver"] in SLOW_SOLVERS else 0


def _imports(path: Path) -> set[str]:
    """The longtrack modules a file imports anywhere in it (also inside functions)."""
    return _parsed_imports(str(path), path.stat().st_mtime_ns)


#: An import statement of a longtrack module, at the start of a line (also indented, inside a
#: function): ``from longtrack… import names`` (the names in parentheses over several lines or
#: to the end of the line) or ``import longtrack…[, …]``.  A scan, not a parse: Snakemake walks
#: the import graph at every start, and parsing the package took 0.45 s of it; the test
#: suite holds the scan equal to the parse of every module.
_IMPORT = re.compile(r"^[ \t]*(?:from[ \t]+(longtrack[\w.]*)[ \t]+import[ \t]+(\([^)]*\)|[^\n#]*)"
                     r"|import[ \t]+(longtrack[^\n#]*))", re.MULTILINE)


@functools.cache
def _parsed_imports(path: str, modified: int) -> frozenset[str]:
    """:func:`_imports` of the file as it was when last *modified* [ns] (scanned once: every
    rule's library inputs walk the same modules)."""
    def named(listed: str) -> list[str]:  # "a as b, c" → ["a", "c"]
        return [name.split()[0] for name in listed.split(",") if name.split()]

    found = set()
    for module, names, imported in _IMPORT.findall(Path(path).read_text()):
        if imported:  # import longtrack.a [as b], …
            found |= {name for name in named(imported) if name.split(".")[0] == "longtrack"}
            continue
        found.add(module)
        # `from longtrack.core import cases` names a module
        found |= {f"{module}.{name}" for name in named(re.sub(r"#[^\n]*|[()\\]", " ", names))
                  if _module_file(f"{module}.{name}") is not None}
    return frozenset(found)


def _module_file(name: str) -> Path | None:
    """The file of module *name* (a package's ``__init__``), or None if it is not one."""
    folder = _PACKAGE.joinpath(*name.split(".")[1:])
    for path in (folder.with_suffix(".py"), folder / "__init__.py"):
        if path.is_file():
            return path
    return None


def _packages(name: str) -> list[Path]:
    """The ``__init__`` files Python runs to import module *name*: longtrack's and each
    package's on the way."""
    parts = name.split(".")
    return [_module_file(".".join(parts[:end])) for end in range(1, len(parts))]


def script_modules(script: str | Path, leave_out: frozenset[str] = frozenset()) -> list[str]:
    """Files of every longtrack module *script* imports, directly or through other modules
    (the ``__init__`` of every package on the way included), sorted; the modules named in
    *leave_out* are neither listed nor followed."""
    seen: set[Path] = set()
    pending = list(_imports(Path(script)))
    while pending:
        name = pending.pop()
        path = _module_file(name)
        if path is None or path in seen or name in leave_out:
            continue
        seen.add(path)
        pending.extend(_imports(path))
        for package in _packages(name):
            if package not in seen:
                seen.add(package)
                pending.extend(_imports(package))
    return sorted(str(path) for path in seen)


def kind_script_modules(script: str | Path, kind: str) -> list[str]:
    """:func:`script_modules` of the script that makes a table of study kind *kind*, without
    the modules of the other kinds' tables (and what only they import): the kinds' registry
    imports them all, but a change to the bridges' model cannot change an RMS table."""
    own = _module_file(STUDY_KINDS[kind].table.__module__)
    needed = {Path(path) for path in script_modules(own)} | {own}
    others = {STUDY_KINDS[other].table.__module__ for other in table_kinds() if other != kind}
    return script_modules(script, frozenset(name for name in others
                                            if _module_file(name) not in needed))
