"""Draw one figure of the report (thin: the drawing is longtrack.figures)."""

import logging

import pandas as pd

from longtrack import figures

logging.basicConfig(filename=snakemake.log[0], level=logging.INFO,  # noqa: F821
                    format="%(asctime)s %(message)s")
name = snakemake.wildcards.figure  # noqa: F821
inputs = snakemake.input  # noqa: F821
summary = pd.read_parquet(inputs.summary)
if name == "fig1":
    figure = figures.figure_fig1(pd.read_parquet(inputs.profiles), summary.iloc[0],
                                 period=snakemake.params.period)  # noqa: F821
elif name == "fig2":
    paper = pd.read_parquet(inputs.paper_method) if "paper_method" in inputs.keys() else None
    figure = figures.figure_fig2(summary, paper)
elif name == "dynamic_factor":
    figure = figures.figure_dynamic_factor(summary)
else:
    quantity = "u_total_max" if name == "map_displacement" else "N_total_max"
    figure = figures.figure_map(summary, quantity, **snakemake.params.map_track)  # noqa: F821
figures.save(figure, snakemake.output.svg, snakemake.output.png)  # noqa: F821
logging.info("figure %s written", name)
