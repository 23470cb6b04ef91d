"""Draw every figure of the report and write its caption and data, in one job (thin:
longtrack.report.figures.FIGURES): each table is read once, and one start-up of Python, pandas
and matplotlib serves all the figures."""

import json
import logging
import sys
from pathlib import Path

import pandas as pd

from longtrack.report.figures import draw, figure_data, figure_tables
from longtrack.studies.arrow import frame_csv
from longtrack.studies.tables import table_units

logging.basicConfig(filename=snakemake.log[0], level=logging.INFO,  # noqa: F821
                    format="%(asctime)s %(message)s")
params, output = snakemake.params, snakemake.output  # noqa: F821
read = {path: pd.read_parquet(path) for path in snakemake.input.tables}  # noqa: F821
units = {path: table_units(path) for path in read}


def write_bytes(path: str, data: bytes) -> None:
    """*data* into *path* through a temporary file, so that no half-written file remains."""
    temporary = Path(path).with_name(f".{Path(path).name}.tmp")
    temporary.write_bytes(data)
    temporary.replace(path)


for name, svg, caption, data in zip(params.figures, output.svg, output.caption, output.data,
                                    strict=True):
    paths = params.tables[name]
    tables = figure_tables(name, {key: read[path].copy() for key, path in paths.items()})
    write_bytes(caption, (draw(name, tables, params.figure[name], svg) + "\n").encode())
    write_bytes(data, frame_csv(figure_data(tables, {key: units[path]
                                                     for key, path in paths.items()})))
    logging.info("figure %s written", name)
# What the figures were drawn with: every library module this job loaded (the rule's library
# input must hold them all, tests/test_workflow.py).
logging.info("library modules loaded: %s", json.dumps(sorted(
    module.__file__ for module in list(sys.modules.values())
    if "/longtrack/" in (getattr(module, "__file__", None) or ""))))
