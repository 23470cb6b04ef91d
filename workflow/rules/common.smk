import json
from pathlib import Path

from longtrack.report.figures import FIGURES
from longtrack.studies.checks import check_config
from longtrack.studies.config import complete_config
from longtrack.studies.experiments import made_experiments
from longtrack.studies.roles import bind_irregularity_roles, bind_roles
from longtrack.studies.settings import chunk_count, default_studies, study_settings
from longtrack.workflow import (
    EXPERIMENT_TABLE,
    IRREGULARITY_TABLE,
    drawable_figures,
    experiment_inputs,
    experiment_params,
    figure_inputs,
    irregularity_params,
    script_modules,
    study_params,
)

# The paper's model values the config leaves out come from the library (longtrack.core.model), then
# the checks the schema cannot make; both before any job.
complete_config(config)
check_config(config)

STUDIES = list(config["studies"])
DEFAULT_STUDIES = default_studies(config)
SETTINGS = {name: study_settings(config, name) for name in STUDIES}
CHUNKS = {name: chunk_count(settings) for name, settings in SETTINGS.items()}
PROFILE_STUDIES = [name for name in DEFAULT_STUDIES if SETTINGS[name]["profiles"]]
# Role -> study: the report's parts ask for studies by role (config key `report`).
ROLES = bind_roles(config)
FIGURES_DRAWN = drawable_figures(ROLES)
# The report's experiments whose roles are bound (longtrack.studies.experiments).
EXPERIMENTS_MADE = made_experiments(ROLES)
# Studies the report reads: the default ones and every one bound to a role.
REPORTED = list(dict.fromkeys([*DEFAULT_STUDIES, *ROLES.values()]))
# Irregularity (RMS) studies: those rule all builds, and role -> study for the report.
IRREGULARITY_STUDIES = list(config.get("irregularity") or {})
DEFAULT_IRREGULARITY = [
    name for name, study in (config.get("irregularity") or {}).items() if study["default"]
]
RMS_ROLES = bind_irregularity_roles(config)


def library(script):
    """The library modules *script* imports (from the import graph): a change to them reruns
    the rule's jobs, a change elsewhere does not."""
    return script_modules(Path(workflow.basedir) / "scripts" / script)
