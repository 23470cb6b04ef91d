"""Solve a study of one chunk straight into its summary table (thin: the physics is longtrack's)."""

import json
import logging

from longtrack.studies.settings import study_settings
from longtrack.studies.tables import config_fingerprint, write_study

logging.basicConfig(filename=snakemake.log[0], level=logging.INFO,  # noqa: F821
                    format="%(asctime)s %(message)s")
params, study = snakemake.params, snakemake.wildcards.study  # noqa: F821
rows = write_study(study_settings(json.loads(params.config), study), study,
                   config_fingerprint(params.config), snakemake.output.summary)  # noqa: F821
logging.info("study %s: %d cases in one chunk", study, rows)
