# The study kinds made by one job per study (longtrack.studies.kinds.STUDY_KINDS, all but the
# parameter grid): the irregularity (RMS) and the bridges studies, one table each; a change to
# one kind's modules reruns none of the other kind's tables.  A bridges study of more than one
# chunk (its chunk_size) is made by a job per chunk (rule kind_chunk) that this rule merges.
rule study_table:
    input:
        library=lambda wildcards: kind_library(wildcards.kind),
        chunks=lambda wildcards: kind_chunks(wildcards.kind, wildcards.name),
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


rule kind_chunk:
    input:
        library=lambda wildcards: kind_library(wildcards.kind, "kind_chunk.py"),
    output:
        chunk=PATHS["kind_chunk"],
    params:
        config=lambda wildcards: kind_params(config, wildcards.kind, wildcards.name),
        kind=lambda wildcards: wildcards.kind,
        study=lambda wildcards: wildcards.name,
        chunk=lambda wildcards: int(wildcards.chunk),
    conda:
        "../envs/longtrack.yaml"
    log:
        PATHS["log_kind_chunk"],
    benchmark:
        PATHS["benchmark_kind_chunk"]
    wildcard_constraints:
        kind="|".join({kind for kind, _ in KIND_CHUNKS}) or "^$",
        name="|".join(name for _, name in KIND_CHUNKS) or "^$",
        chunk=r"\d+",
    resources:
        mem_mb=lambda wildcards: STUDY_KINDS[wildcards.kind].mem_mb,
        runtime=lambda wildcards: STUDY_KINDS[wildcards.kind].runtime_min,
    script:
        "../../scripts/kind_chunk.py"
