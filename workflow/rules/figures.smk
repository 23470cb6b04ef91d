# Each figure: SVG (vector, embedded in the HTML and the PDF) and PNG.
rule figure:
    input:
        unpack(lambda wildcards: {
            key: path for key, path in FIGURE_INPUTS[wildcards.figure].items()
            if _study(path) in STUDIES or _study(path) == "convergence"
        }),
        library=LIBRARY,
    output:
        svg="results/figures/{figure}.svg",
        png="results/figures/{figure}.png",
    params:
        period=config["solver"]["paper_mode"]["period_m"],
    conda:
        "../envs/longtrack.yaml"
    log:
        "results/figures/logs/{figure}.log",
    wildcard_constraints:
        figure="|".join(FIGURE_INPUTS),
    resources:
        mem_mb=1000,
        runtime=10,
    script:
        "../../scripts/figure.py"


rule convergence:
    input:
        library=LIBRARY,
    output:
        errors="results/convergence/errors.parquet",
    params:
        config=lambda wildcards: study_config("fig2"),
        periods_m=[300, 400, 500, 600, 780, 1000, 1500, 2000, 3000, 5000, 8000],
        modes=[125, 250, 500, 1000, 2000, 4000, 8000],
    conda:
        "../envs/longtrack.yaml"
    log:
        "results/convergence/logs/convergence.log",
    resources:
        mem_mb=2000,
        runtime=15,
    script:
        "../../scripts/convergence.py"
