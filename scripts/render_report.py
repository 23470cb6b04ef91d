"""Render the HTML and PDF report (thin: the content is longtrack.reporting)."""

import datetime
import json
import logging
from pathlib import Path

import pandas as pd
import pyarrow.parquet as pq

from longtrack.reporting import render_report

logging.basicConfig(filename=snakemake.log[0], level=logging.INFO,  # noqa: F821
                    format="%(asctime)s %(message)s")
config = json.loads(snakemake.params.config)  # noqa: F821
summaries, seconds = {}, {}
for study, path in zip(snakemake.params.studies, snakemake.input.summaries, strict=True):  # noqa: F821
    summaries[study] = pd.read_parquet(path)
    metadata = pq.read_schema(path).metadata
    seconds[study] = float(json.loads(metadata.get(b"longtrack.solve_seconds", b"0")))
figures = dict(zip(snakemake.params.figures, map(Path, snakemake.input.figures), strict=True))  # noqa: F821
render_report(
    config=config, summaries=summaries, seconds=seconds, figures=figures,
    template=Path(snakemake.input.template), css=Path(snakemake.input.css),  # noqa: F821
    html_path=Path(snakemake.output.html), pdf_path=Path(snakemake.output.pdf),  # noqa: F821
    built=datetime.datetime.now(datetime.UTC).strftime("%Y-%m-%d %H:%M UTC"),
)
logging.info("report written")
