# The report's experiments (longtrack.studies.experiments.EXPERIMENTS): what the report needs
# beyond the parameter studies, each a table, so that the report job only reads.
rule experiment:
    priority: 5  # the report waits for them; the passage beside the bilinear study takes seconds
    input:
        unpack(lambda wildcards: experiment_inputs(wildcards.experiment, ROLES)),
        library=library("experiment.py"),
    output:
        table=PATHS["experiment"],
    params:
        experiment=lambda wildcards: wildcards.experiment,
        roles=lambda wildcards: list(experiment_inputs(wildcards.experiment, ROLES)),
        config=lambda wildcards: experiment_params(config, wildcards.experiment, ROLES),
    conda:
        "../envs/longtrack.yaml"
    log:
        PATHS["log_experiment"],
    benchmark:
        PATHS["benchmark_experiment"]
    wildcard_constraints:
        experiment="|".join(EXPERIMENTS_MADE),
    resources:
        mem_mb=1000,
        runtime=10,
    script:
        "../../scripts/experiment.py"
