"""One experiment of the report into Parquet (thin: longtrack.studies.experiments)."""

import json
import logging
import time

import pandas as pd

from longtrack.studies.experiments import EXPERIMENTS
from longtrack.studies.tables import config_fingerprint, write_parquet

logging.basicConfig(filename=snakemake.log[0], level=logging.INFO,  # noqa: F821
                    format="%(asctime)s %(message)s")
params, inputs = snakemake.params, snakemake.input  # noqa: F821
experiment = EXPERIMENTS[params.experiment]
started = time.perf_counter()
tables = {role: pd.read_parquet(inputs[role]) for role in params.roles}
table = experiment.build(json.loads(params.config), tables)
seconds = time.perf_counter() - started
write_parquet(table, snakemake.output.table, dict(experiment.units),  # noqa: F821
              {"config_sha256": config_fingerprint(params.config), "solve_seconds": seconds})
logging.info("%s: %d rows in %.1f s", params.experiment, len(table), seconds)
