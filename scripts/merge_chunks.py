"""Verify a study's chunks and merge them into one summary table, streamed (thin)."""

import json
import logging

from longtrack.studies.settings import study_settings
from longtrack.studies.tables import config_fingerprint, merge_study

logging.basicConfig(filename=snakemake.log[0], level=logging.INFO,  # noqa: F821
                    format="%(asctime)s %(message)s")
params, study = snakemake.params, snakemake.wildcards.study  # noqa: F821
metadata = merge_study(study_settings(json.loads(params.config), study), study,
                       config_fingerprint(params.config), snakemake.input.chunks,  # noqa: F821
                       snakemake.output.summary)  # noqa: F821
logging.info("study %s: %d cases from %d chunks", study, metadata["cases"], metadata["chunks"])
