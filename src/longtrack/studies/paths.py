"""Where the pipeline writes its tables, figures and report under ``results/``: each path once,
for the rules' outputs, the inputs the workflow computes for them, and the folders a study may
not be named after (``RESERVED_NAMES`` of :mod:`longtrack.studies.config`, tested against
these)."""

from __future__ import annotations

__all__ = ["PATHS"]

#: Name → path pattern (Snakemake wildcards in braces).
PATHS: dict[str, str] = {
    "chunk": "results/{study}/chunks/{chunk}.parquet",
    "summary": "results/{study}/summary.parquet",
    "profiles": "results/{study}/profiles.parquet",
    "kind_table": "results/{kind}/{name}.parquet",
    "experiment": "results/experiments/{experiment}.parquet",
    "convergence": "results/convergence/errors.parquet",
    "cancellation": "results/cancellation/map.parquet",
    "fig2_bilinear": "results/time_domain/fig2_bilinear.parquet",
    "figure_svg": "results/figures/{figure}.svg",
    "figure_png": "results/figures/{figure}.png",
    "figure_caption": "results/figures/{figure}.txt",
    "figure_data": "results/figures/{figure}.csv",
    "report_html": "results/report/report.html",
    "report_pdf": "results/report/report.pdf",
    "report_config": "results/report/config_used.yaml",
    "report_data": "results/report/data",
}
