"""Solve one chunk of a study into Parquet (thin: the physics is longtrack's)."""

import json
import logging
import time

from longtrack.study import COLUMN_UNITS, solve_chunk, study_settings, write_parquet

logging.basicConfig(filename=snakemake.log[0], level=logging.INFO,  # noqa: F821
                    format="%(asctime)s %(message)s")
config = json.loads(snakemake.params.config)  # noqa: F821
study = snakemake.wildcards.study  # noqa: F821
index = int(snakemake.wildcards.chunk)  # noqa: F821
start = time.perf_counter()
rows = solve_chunk(study_settings(config, study), index, study)
elapsed = time.perf_counter() - start
write_parquet(rows, snakemake.output.chunk, COLUMN_UNITS,  # noqa: F821
              {"study": study, "chunk": index, "solve_seconds": elapsed})
logging.info("study %s chunk %d: %d cases in %.3f s", study, index, len(rows), elapsed)
