rule report:
    input:
        figures=expand("results/figures/{figure}.svg", figure=FIGURES),
        summaries=expand("results/{study}/summary.parquet", study=DEFAULT_STUDIES),
        template="report/report.html.j2",
        css="report/style.css",
        library=LIBRARY,
    output:
        html="results/report/report.html",
        pdf="results/report/report.pdf",
    params:
        config=json.dumps(config, sort_keys=True),
        studies=DEFAULT_STUDIES,
        figures=FIGURES,
    conda:
        "../envs/longtrack.yaml"
    log:
        "results/report/logs/report.log",
    resources:
        mem_mb=2000,
        runtime=15,
    script:
        "../../scripts/render_report.py"
