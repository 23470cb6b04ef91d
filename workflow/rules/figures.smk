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

