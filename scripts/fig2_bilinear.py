"""The Fig. 2 peak cases on the bilinear track, periodic state and passages (thin:
longtrack.studies.fig2_bilinear.fig2_on_bilinear)."""

import json
import logging

import pandas as pd

from longtrack.studies.fig2_bilinear import fig2_on_bilinear
from longtrack.studies.tables import config_fingerprint, write_parquet

logging.basicConfig(filename=snakemake.log[0], level=logging.INFO,  # noqa: F821
                    format="%(asctime)s %(message)s")
params, inputs = snakemake.params, snakemake.input  # noqa: F821
config = json.loads(params.config)
table = fig2_on_bilinear(pd.read_parquet(inputs.summary), params.travel_m,
                         float(config["resistance"]["elastic_limit_m"]), params.dx_m,
                         params.phases)
write_parquet(table, snakemake.output.table,  # noqa: F821
              {"mass_variant": "-", "m": "kg/m", "c": "N*s/m^2", "Ls": "m", "travel": "m",
               "r_max": "N/m", "elastic_limit": "m", "u_total_max_linear": "m",
               "u_total_max": "m", "N_total_max": "N", "residual_creep": "m", "steps": "-",
               "u_total_max_periodic": "m", "N_total_max_periodic": "N",
               "residual_creep_periodic": "m", "periodic_error_estimate": "relative",
               "periodic_status": "-"},
              {"config_sha256": config_fingerprint(params.config)})
logging.info("%d passages", len(table))
