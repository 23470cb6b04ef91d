rule solve_chunk:
    input:
        library=library("solve_chunk.py"),
    output:
        chunk=PATHS["chunk"],
    params:
        config=lambda wildcards: study_params(config, wildcards.study),
    conda:
        "../envs/longtrack.yaml"
    log:
        "results/{study}/logs/chunk_{chunk}.log",
    resources:
        mem_mb=1000,
        runtime=30,
        cpus_per_task=1,
    script:
        "../../scripts/solve_chunk.py"


rule merge_chunks:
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
        "results/{study}/logs/merge.log",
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
        "results/{study}/logs/profiles.log",
    resources:
        mem_mb=2000,
        runtime=30,
    script:
        "../../scripts/solve_profiles.py"
