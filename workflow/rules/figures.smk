# Each figure of longtrack.report.figures.FIGURES whose roles are bound: SVG (vector, embedded in the
# HTML and the PDF), its caption computed from the same data.
rule figure:
    input:
        unpack(lambda wildcards: figure_inputs(wildcards.figure, FIGURE_ROLES)),
        library=figure_library,
    output:
        svg=PATHS["figure_svg"],
        caption=PATHS["figure_caption"],
        data=PATHS["figure_data"],
    params:
        figure=lambda wildcards: FIGURES[wildcards.figure].params(config),
    conda:
        "../envs/longtrack.yaml"
    log:
        PATHS["log_figure"],
    benchmark:
        PATHS["benchmark_figure"]
    wildcard_constraints:
        figure="|".join(FIGURES_DRAWN),
    resources:
        mem_mb=1000,
        runtime=10,
    script:
        "../../scripts/figure.py"


# The error of the paper's discretisation, for the study bound to the role fig2.
rule convergence:
    input:
        library=library("convergence.py"),
    output:
        errors=PATHS["convergence"],
    params:
        config=lambda wildcards: study_params(config, ROLES["fig2"]),
        study=lambda wildcards: ROLES["fig2"],
        periods_m=list(SWEEP_PERIODS_M),
        modes=list(SWEEP_MODES),
    conda:
        "../envs/longtrack.yaml"
    log:
        PATHS["log_convergence"],
    benchmark:
        PATHS["benchmark_convergence"]
    resources:
        mem_mb=2000,
        runtime=15,
    script:
        "../../scripts/convergence.py"


# How much of the varying part survives each axle's own phase, over the bogie geometry in
# imperfection lengths (the study bound to fig2, its lightest damping, L_s = 0.75 m).
rule cancellation:
    input:
        library=library("cancellation.py"),
    output:
        table=PATHS["cancellation"],
    params:
        config=lambda wildcards: study_params(config, ROLES["fig2"]),
        study=lambda wildcards: ROLES["fig2"],
        imperfection_length_m=MAP_LENGTH,
        wheelbase_over_Ls=list(WHEELBASES_OVER_LS),
        pivot_over_Ls=list(PIVOTS_OVER_LS),
    conda:
        "../envs/longtrack.yaml"
    log:
        PATHS["log_cancellation"],
    benchmark:
        PATHS["benchmark_cancellation"]
    resources:
        mem_mb=1000,
        runtime=10,
    script:
        "../../scripts/cancellation.py"


# The Fig. 2 peak cases (lightest damping, each mass variant) on the bilinear track: the
# periodic state, and the passage in the time domain after each travel of
# config fig2_bilinear.travel_m.
rule fig2_bilinear:
    input:
        summary=lambda wildcards: PATHS["summary"].format(study=ROLES["fig2"]),
        library=library("fig2_bilinear.py"),
    output:
        table=PATHS["fig2_bilinear"],
    priority: 10  # the longest job of the report (its passages): started as soon as it can
    params:
        config=lambda wildcards: study_params(config, ROLES["fig2"]),
        travel_m=config["fig2_bilinear"]["travel_m"],
        dx_m=config["fig2_bilinear"]["dx_m"],
        phases=config["fig2_bilinear"]["phases"],
    conda:
        "../envs/longtrack.yaml"
    log:
        PATHS["log_fig2_bilinear"],
    benchmark:
        PATHS["benchmark_fig2_bilinear"]
    resources:
        mem_mb=1000,
        runtime=30,
    script:
        "../../scripts/fig2_bilinear.py"
