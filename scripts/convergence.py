"""Errors of the paper's discretisation against λ and n (thin: longtrack.studies.convergence)."""

import json
import logging

from longtrack.studies.convergence import discretisation_errors, fig2_cases
from longtrack.studies.settings import study_settings
from longtrack.studies.tables import write_parquet

logging.basicConfig(filename=snakemake.log[0], level=logging.INFO,  # noqa: F821
                    format="%(asctime)s %(message)s")
params = snakemake.params  # noqa: F821
cases, labels = fig2_cases(study_settings(json.loads(params.config), params.study))
errors = discretisation_errors(cases, labels, params.periods_m, params.modes)
write_parquet(errors, snakemake.output.errors,  # noqa: F821
              {"period": "m", "error": "relative", "estimate": "relative"})
logging.info("%d discretisation errors", len(errors))
