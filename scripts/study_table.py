"""The table of one study of a kind made in one job (thin: longtrack.studies.kinds)."""

import json
import logging
import time

from longtrack.studies.kinds import STUDY_KINDS
from longtrack.studies.tables import config_fingerprint, write_parquet

logging.basicConfig(filename=snakemake.log[0], level=logging.INFO,  # noqa: F821
                    format="%(asctime)s %(message)s")
params = snakemake.params  # noqa: F821
kind = STUDY_KINDS[params.kind]
started = time.perf_counter()
settings = kind.settings(json.loads(params.config), params.study)
table = kind.table(settings)
seconds = time.perf_counter() - started
write_parquet(table, snakemake.output.table, kind.units(settings),  # noqa: F821
              {"config_sha256": config_fingerprint(params.config), "solve_seconds": seconds})
logging.info("%s.%s: %d rows (%s) in %.1f s", params.kind, params.study, len(table),
             ", ".join(f"{status}: {count}" for status, count
                       in table["status"].value_counts().items()), seconds)
