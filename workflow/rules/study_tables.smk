# The study kinds made by one job per study (longtrack.studies.kinds.STUDY_KINDS, all but the
# parameter grid): the irregularity (RMS) and the bridges studies, one table each; a change to
# one kind's modules reruns none of the other kind's tables.
rule study_table:
    input:
        library=lambda wildcards: kind_library(wildcards.kind),
    output:
        table=PATHS["kind_table"],
    params:
        config=lambda wildcards: kind_params(config, wildcards.kind, wildcards.name),
        kind=lambda wildcards: wildcards.kind,
        study=lambda wildcards: wildcards.name,
    conda:
        "../envs/longtrack.yaml"
    log:
        PATHS["log_study_table"],
    benchmark:
        PATHS["benchmark_study_table"]
    wildcard_constraints:
        kind="|".join(TABLE_STUDIES) or "^$",
        name="|".join(name for names in TABLE_STUDIES.values() for name in names) or "^$",
    resources:
        mem_mb=lambda wildcards: STUDY_KINDS[wildcards.kind].mem_mb,
        runtime=lambda wildcards: STUDY_KINDS[wildcards.kind].runtime_min,
    script:
        "../../scripts/study_table.py"
