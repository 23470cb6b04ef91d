import json
from pathlib import Path

from longtrack.report.figures import FIGURES
from longtrack.studies.experiments import EXPERIMENTS, made_experiments
from longtrack.studies.kinds import (
    STUDY_KINDS,
    bind_kind_roles,
    default_names,
    kind_chunk_ranges,
    kind_table,
    prepare_config,
    table_kinds,
)
from longtrack.studies.roles import bind_roles
from longtrack.studies.settings import chunk_count, default_studies, study_settings
from longtrack.workflow import (
    PATHS,
    drawable_figures,
    experiment_inputs,
    experiment_params,
    figure_inputs,
    kind_params,
    kind_script_modules,
    report_roles,
    script_modules,
    study_params,
    study_priority,
)

# The config, once, before any job: one short message per mistake (NaN, numbers YAML read as
# text, keys that are not names, ...), the schema's validation filling in its defaults, the
# paper's model values it leaves out (longtrack.core.model), then the checks the schema cannot
# make (longtrack.studies.kinds.prepare_config).
prepare_config(config, Path(workflow.basedir) / "config" / "schema.yaml")

STUDIES = list(config["studies"])
DEFAULT_STUDIES = default_studies(config)
SETTINGS = {name: study_settings(config, name) for name in STUDIES}
CHUNKS = {name: chunk_count(settings) for name, settings in SETTINGS.items()}
# A study of one chunk is solved straight into its summary (rule solve_study); the others in
# chunks that rule merge_chunks joins.  "(?!)" matches no study.
ONE_CHUNK = "|".join(name for name in STUDIES if CHUNKS[name] == 1) or "(?!)"
MANY_CHUNKS = "|".join(name for name in STUDIES if CHUNKS[name] > 1) or "(?!)"
PROFILE_STUDIES = [name for name in DEFAULT_STUDIES if SETTINGS[name]["profiles"]]
# Role -> study: the report's parts ask for studies by role (config key `report`).
ROLES = bind_roles(config)
# Role -> study of every kind, for the figures (an RMS figure reads the irregularity study).
FIGURE_ROLES = report_roles(config)
FIGURES_DRAWN = drawable_figures(FIGURE_ROLES)
# Figure -> input key -> the table it reads.
FIGURE_TABLES = {name: figure_inputs(name, FIGURE_ROLES) for name in FIGURES_DRAWN}
# The report's experiments whose roles (of any kind) are bound (longtrack.studies.experiments).
EXPERIMENTS_MADE = made_experiments(FIGURE_ROLES)
# Studies the report reads: the default ones and every one bound to a role.
REPORTED = list(dict.fromkeys([*DEFAULT_STUDIES, *ROLES.values()]))
# The study kinds made in one job per study (irregularity, ...): kind -> its studies, the
# tables rule all builds, and (kind, role, study) for the report.
TABLE_STUDIES = {kind: list(config.get(kind) or {}) for kind in table_kinds()}
DEFAULT_TABLES = [
    kind_table(kind, name) for kind in TABLE_STUDIES for name in default_names(config, kind)
]
KIND_ROLES = [
    (kind, role, name) for kind in TABLE_STUDIES
    for role, name in bind_kind_roles(config, kind).items()
]
# The studies of a kind made by chunk (the bridges) with more than one chunk: (kind, name) ->
# each chunk's (start, stop) rows, each made by its own job (rule kind_chunk) and merged by
# rule study_table; a study of one chunk is made by rule study_table directly.
KIND_CHUNKS = {
    (kind, name): ranges for kind, names in TABLE_STUDIES.items() for name in names
    if len(ranges := kind_chunk_ranges(kind, STUDY_KINDS[kind].settings(config, name))) > 1
}


def library(script):
    """The library modules *script* imports (from the import graph): a change to them reruns
    the rule's jobs, a change elsewhere does not."""
    return script_modules(Path(workflow.basedir) / "scripts" / script)


def kind_library(kind, script="study_table.py"):
    """The library modules *script* imports for a table of *kind*, without the other kinds'
    table modules (longtrack.workflow.kind_script_modules)."""
    return kind_script_modules(Path(workflow.basedir) / "scripts" / script, kind)


def kind_chunks(kind, name):
    """The chunk files of study *name* of *kind* that rule study_table merges (none where
    the study is made in one job)."""
    return [PATHS["kind_chunk"].format(kind=kind, name=name, chunk=index)
            for index in range(len(KIND_CHUNKS.get((kind, name), ())))]

