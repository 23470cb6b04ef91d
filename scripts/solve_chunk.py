"""Solve one chunk of a study into Parquet (thin: the physics is longtrack's)."""

import json
import logging

from longtrack.studies.settings import study_settings
from longtrack.studies.tables import config_fingerprint, write_chunk

logging.basicConfig(filename=snakemake.log[0], level=logging.INFO,  # noqa: F821
                    format="%(asctime)s %(message)s")
params, wildcards = snakemake.params, snakemake.wildcards  # noqa: F821
index = int(wildcards.chunk)
rows = write_chunk(study_settings(json.loads(params.config), wildcards.study), index,
                   wildcards.study, config_fingerprint(params.config),
                   snakemake.output.chunk)  # noqa: F821
logging.info("study %s chunk %d: %d cases", wildcards.study, index, rows)
