"""Profiles of every case of a study, long format (thin)."""

import json
import logging

from longtrack.studies.grid import PROFILE_UNITS, profiles_table
from longtrack.studies.settings import study_settings
from longtrack.studies.tables import write_parquet

logging.basicConfig(filename=snakemake.log[0], level=logging.INFO,  # noqa: F821
                    format="%(asctime)s %(message)s")
config = json.loads(snakemake.params.config)  # noqa: F821
study = snakemake.wildcards.study  # noqa: F821
table = profiles_table(study_settings(config, study))
write_parquet(table, snakemake.output.profiles, PROFILE_UNITS, {"study": study})  # noqa: F821
logging.info("study %s: %d profile rows", study, len(table))
