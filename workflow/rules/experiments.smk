# The report's experiments (longtrack.studies.experiments.EXPERIMENTS): what the report needs
# beyond the parameter studies, each a table, so that the report job only reads.
rule experiment:
    # The report waits for them; the longest (the Fig. 2 passages) first.
    priority: lambda wildcards: EXPERIMENTS[wildcards.experiment].priority
    input:
        unpack(lambda wildcards: experiment_inputs(wildcards.experiment, FIGURE_ROLES)),
        library=library("experiment.py"),
    output:
        table=PATHS["experiment"],
    params:
        experiment=lambda wildcards: wildcards.experiment,
        roles=lambda wildcards: list(experiment_inputs(wildcards.experiment, FIGURE_ROLES)),
        config=lambda wildcards: experiment_params(config, wildcards.experiment, FIGURE_ROLES),
    conda:
        "../envs/longtrack.yaml"
    log:
        PATHS["log_experiment"],
    benchmark:
        PATHS["benchmark_experiment"]
    wildcard_constraints:
        experiment="|".join(EXPERIMENTS_MADE),
    resources:
        mem_mb=lambda wildcards: EXPERIMENTS[wildcards.experiment].mem_mb,
        runtime=lambda wildcards: EXPERIMENTS[wildcards.experiment].runtime_min,
    script:
        "../../scripts/experiment.py"
