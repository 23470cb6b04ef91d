"""Where the pipeline writes its tables, figures and report under ``results/``: each path once,
for the rules' outputs, the inputs the workflow computes for them, and the folders a study may
not be named after (``RESERVED_NAMES`` of :mod:`longtrack.studies.config`, tested against
these)."""

from __future__ import annotations

__all__ = ["PATHS", "JOB_RECORDS"]

#: Name → path pattern (Snakemake wildcards in braces).
PATHS: dict[str, str] = {
    "chunk": "results/{study}/chunks/{chunk}.parquet",
    "summary": "results/{study}/summary.parquet",
    "profiles": "results/{study}/profiles.parquet",
    "kind_table": "results/{kind}/{name}.parquet",
    "kind_chunk": "results/{kind}/{name}/chunks/{chunk}.parquet",
    "experiment": "results/experiments/{experiment}.parquet",
    "figure_svg": "results/figures/{figure}.svg",
    "figure_caption": "results/figures/{figure}.txt",
    "figure_data": "results/figures/{figure}.csv",
    "report_html": "results/report/report.html",
    "report_pdf": "results/report/report.pdf",
    "report_config": "results/report/config_used.yaml",
    "report_data": "results/report/data",
}

#: Rule → the name of one of its jobs (its output's wildcards): its log is
#: ``results/<job>.log`` under a ``logs`` folder and its benchmark (Snakemake's seconds, CPU
#: seconds and peak memory of the job) ``results/<job>.tsv`` under ``benchmarks``, as
#: ``PATHS["log_<rule>"]`` and ``PATHS["benchmark_<rule>"]``.
JOB_RECORDS: dict[str, tuple[str, str]] = {
    "solve_chunk": ("{study}", "chunk_{chunk}"),
    "solve_study": ("{study}", "study"),
    "merge_chunks": ("{study}", "merge"),
    "solve_profiles": ("{study}", "profiles"),
    "study_table": ("{kind}", "{name}"),
    "kind_chunk": ("{kind}", "{name}_chunk_{chunk}"),
    "experiment": ("experiments", "{experiment}"),
    "figures": ("figures", "figures"),
    "report": ("report", "report"),
}
for _rule, (_folder, _job) in JOB_RECORDS.items():
    PATHS[f"log_{_rule}"] = f"results/{_folder}/logs/{_job}.log"
    PATHS[f"benchmark_{_rule}"] = f"results/{_folder}/benchmarks/{_job}.tsv"
