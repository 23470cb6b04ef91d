"""Draw one figure of the report (thin: the drawing is longtrack.figures)."""

import logging

import pandas as pd

from longtrack import figures

logging.basicConfig(filename=snakemake.log[0], level=logging.INFO,  # noqa: F821
                    format="%(asctime)s %(message)s")
name = snakemake.wildcards.figure  # noqa: F821
tables = {key: pd.read_parquet(path) for key, path in snakemake.input.items()  # noqa: F821
          if key != "library"}
summary = tables["summary"]
if name == "fig1":
    figure = figures.figure_fig1(tables["profiles"], summary.iloc[0],
                                 period=snakemake.params.period)  # noqa: F821
elif name == "fig2":
    figure = figures.figure_fig2(summary, tables.get("paper_method"))
elif name == "dynamic_factor":
    figure = figures.figure_dynamic_factor(summary)
elif name == "peak_bounds":
    figure = figures.figure_peak_bounds(summary)
elif name == "convergence":
    figure = figures.figure_convergence(tables["errors"], summary, tables["paper_method"])
elif name == "loads":
    figure = figures.figure_loads(summary, tables["axles"])
else:
    quantity = "u_total_max" if name == "map_displacement" else "N_total_max"
    figure = figures.figure_map(summary, quantity)
figures.save(figure, snakemake.output.svg, snakemake.output.png)  # noqa: F821
logging.info("figure %s written", name)
