"""Concatenate a study's chunks into one summary table (thin)."""

import json
import logging

from longtrack.study import COLUMN_UNITS, merge_chunks, write_parquet

logging.basicConfig(filename=snakemake.log[0], level=logging.INFO,  # noqa: F821
                    format="%(asctime)s %(message)s")
config = json.loads(snakemake.params.config)  # noqa: F821
study = snakemake.wildcards.study  # noqa: F821
table, metadata = merge_chunks(snakemake.input.chunks)  # noqa: F821
write_parquet(table, snakemake.output.summary, COLUMN_UNITS,  # noqa: F821
              {**metadata, "study": study, "config": config})
logging.info("study %s: %d cases from %d chunks", study, len(table), len(snakemake.input.chunks))  # noqa: F821
