# Each figure: SVG (vector, embedded in the HTML and the PDF) and PNG.
FIGURE_INPUTS = {
    "fig1": {"summary": "results/fig1/summary.parquet",
             "profiles": "results/fig1/profiles.parquet"},
    "fig2": {"summary": "results/fig2/summary.parquet",
             "paper_method": "results/fig2_paper_method/summary.parquet"},
    "dynamic_factor": {"summary": "results/critical_speed/summary.parquet"},
    "map_displacement": {"summary": "results/grid/summary.parquet"},
    "map_force": {"summary": "results/grid/summary.parquet"},
}
STUDY_OF_FIGURE = {"fig1": "fig1", "fig2": "fig2", "dynamic_factor": "critical_speed",
                   "map_displacement": "grid", "map_force": "grid"}
# A user's config may leave studies out: their figures are then left out too.
FIGURES = [name for name, study in STUDY_OF_FIGURE.items() if study in STUDIES]
MAP_TRACK = {"mass_variant": "rails_and_sleepers", "stiffness": 6.0e6, "damping": 9033.0}


rule figure:
    input:
        unpack(lambda wildcards: {
            key: path for key, path in FIGURE_INPUTS[wildcards.figure].items()
            if path.split("/")[1] in STUDIES
        }),
    output:
        svg="results/figures/{figure}.svg",
        png="results/figures/{figure}.png",
    params:
        period=config["solver"]["paper_mode"]["period_m"],
        map_track=MAP_TRACK,
    conda:
        "../envs/longtrack.yaml"
    log:
        "results/figures/logs/{figure}.log",
    wildcard_constraints:
        figure="|".join(STUDY_OF_FIGURE),
    resources:
        mem_mb=1000,
        runtime=10,
    script:
        "../../scripts/figure.py"
