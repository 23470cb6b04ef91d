# longtrack: parametric studies of the longitudinal track response (Czyczuła & Chudyba 2018).
#   snakemake --profile profiles/default                       the report (rule all)
#   snakemake --profile profiles/default results/grid/summary.parquet   one study
from snakemake.utils import min_version

min_version("9.0")


configfile: "config/config.yaml"


# The config is checked and completed once, in common.smk, before any rule is defined.
include: "workflow/rules/common.smk"


wildcard_constraints:
    study="|".join(STUDIES),
    chunk=r"\d+",


include: "workflow/rules/studies.smk"
include: "workflow/rules/figures.smk"
include: "workflow/rules/study_tables.smk"
include: "workflow/rules/experiments.smk"
include: "workflow/rules/report.smk"


rule all:
    default_target: True
    input:
        PATHS["report_html"],
        PATHS["report_pdf"],
        expand(PATHS["summary"], study=DEFAULT_STUDIES),
        expand(PATHS["profiles"], study=PROFILE_STUDIES),
        DEFAULT_TABLES,
