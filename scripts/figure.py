"""Draw one figure of the report and write its caption (thin: longtrack.report.figures.FIGURES)."""

import logging
from pathlib import Path

import pandas as pd

from longtrack.report.figures import draw, figure_data, figure_tables
from longtrack.studies.tables import table_units

logging.basicConfig(filename=snakemake.log[0], level=logging.INFO,  # noqa: F821
                    format="%(asctime)s %(message)s")
name = snakemake.wildcards.figure  # noqa: F821
paths = {key: path for key, path in snakemake.input.items() if key != "library"}  # noqa: F821
tables = figure_tables(name, {key: pd.read_parquet(path) for key, path in paths.items()})
output = snakemake.output  # noqa: F821
caption = draw(name, tables, snakemake.params.figure, output.svg)  # noqa: F821
temporary = Path(output.caption).with_name(f".{Path(output.caption).name}.tmp")
temporary.write_text(caption + "\n", encoding="utf-8")
temporary.replace(output.caption)
temporary = Path(output.data).with_name(f".{Path(output.data).name}.tmp")
figure_data(tables, {key: table_units(path) for key, path in paths.items()}).to_csv(
    temporary, index=False)
temporary.replace(output.data)
logging.info("figure %s written", name)
