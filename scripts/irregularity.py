"""The RMS table of one irregularity study (thin: longtrack.irregularity.rms_table)."""

import json
import logging
import time

from longtrack.core.parameters import parameter_units
from longtrack.studies.irregularity import RMS_UNITS, irregularity_settings, rms_table
from longtrack.studies.tables import config_fingerprint, write_parquet

logging.basicConfig(filename=snakemake.log[0], level=logging.INFO,  # noqa: F821
                    format="%(asctime)s %(message)s")
params = snakemake.params  # noqa: F821
started = time.perf_counter()
table = rms_table(irregularity_settings(json.loads(params.config), params.study))
seconds = time.perf_counter() - started
write_parquet(table, snakemake.output.table,  # noqa: F821
              {**parameter_units(), **RMS_UNITS},
              {"config_sha256": config_fingerprint(params.config), "solve_seconds": seconds})
logging.info("%d rows (%s) in %.1f s", len(table),
             ", ".join(f"{status}: {count}" for status, count
                       in table["status"].value_counts().items()), seconds)
