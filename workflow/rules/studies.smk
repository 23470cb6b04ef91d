# A study of several chunks: each chunk in a job of its own, then merged.
rule solve_chunk:
    priority: lambda wildcards: study_priority(wildcards.study, SETTINGS[wildcards.study], ROLES)
    input:
        library=library("solve_chunk.py"),
    output:
        chunk=PATHS["chunk"],
    params:
        config=lambda wildcards: study_params(config, wildcards.study),
    conda:
        "../envs/longtrack.yaml"
    log:
        PATHS["log_solve_chunk"],
    benchmark:
        PATHS["benchmark_solve_chunk"]
    wildcard_constraints:
        study=MANY_CHUNKS,
    resources:
        mem_mb=1000,
        runtime=30,
        cpus_per_task=1,
    script:
        "../../scripts/solve_chunk.py"


# A study of one chunk: solved and written as its summary in one job (no chunk file, no merge).
rule solve_study:
    priority: lambda wildcards: study_priority(wildcards.study, SETTINGS[wildcards.study], ROLES)
    input:
        library=library("solve_study.py"),
    output:
        summary=PATHS["summary"],
    params:
        config=lambda wildcards: study_params(config, wildcards.study),
    conda:
        "../envs/longtrack.yaml"
    log:
        PATHS["log_solve_study"],
    benchmark:
        PATHS["benchmark_solve_study"]
    wildcard_constraints:
        study=ONE_CHUNK,
    resources:
        mem_mb=1000,
        runtime=30,
        cpus_per_task=1,
    script:
        "../../scripts/solve_study.py"


rule merge_chunks:
    priority: lambda wildcards: study_priority(wildcards.study, SETTINGS[wildcards.study], ROLES)
    input:
        chunks=lambda wildcards: expand(
            PATHS["chunk"],
            study=wildcards.study,
            chunk=range(CHUNKS[wildcards.study]),
        ),
        library=library("merge_chunks.py"),
    output:
        summary=PATHS["summary"],
    params:
        config=lambda wildcards: study_params(config, wildcards.study),
    conda:
        "../envs/longtrack.yaml"
    log:
        PATHS["log_merge_chunks"],
    benchmark:
        PATHS["benchmark_merge_chunks"]
    wildcard_constraints:
        study=MANY_CHUNKS,
    resources:
        mem_mb=2000,
        runtime=15,
    script:
        "../../scripts/merge_chunks.py"


rule solve_profiles:
    input:
        library=library("solve_profiles.py"),
    output:
        profiles=PATHS["profiles"],
    params:
        config=lambda wildcards: study_params(config, wildcards.study),
    conda:
        "../envs/longtrack.yaml"
    log:
        PATHS["log_solve_profiles"],
    benchmark:
        PATHS["benchmark_solve_profiles"]
    resources:
        mem_mb=2000,
        runtime=30,
    script:
        "../../scripts/solve_profiles.py"
