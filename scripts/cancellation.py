"""The cancellation map for the study bound to fig2 (thin: longtrack.studies.cancellation)."""

import json
import logging

from longtrack.studies.cancellation import study_cancellation
from longtrack.studies.settings import study_settings
from longtrack.studies.tables import write_parquet

logging.basicConfig(filename=snakemake.log[0], level=logging.INFO,  # noqa: F821
                    format="%(asctime)s %(message)s")
params = snakemake.params  # noqa: F821
table = study_cancellation(study_settings(json.loads(params.config), params.study),
                           params.imperfection_length_m, params.wheelbase_over_Ls,
                           params.pivot_over_Ls)
write_parquet(table, snakemake.output.table,  # noqa: F821
              {"wheelbase": "m", "pivot_spacing": "m", "ratio": "-", "k": "N/m^2",
               "c": "N*s/m^2", "m": "kg/m", "Ls": "m", "speed_kmh": "km/h"})
logging.info("%d layouts", len(table))
