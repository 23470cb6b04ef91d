rule report:
    input:
        figures=expand(PATHS["figure_svg"], figure=FIGURES_DRAWN),
        captions=expand(PATHS["figure_caption"], figure=FIGURES_DRAWN),
        figure_data=expand(PATHS["figure_data"], figure=FIGURES_DRAWN),
        summaries=expand(PATHS["summary"], study=REPORTED),
        kind_tables=[kind_table(kind, name) for kind, role, name in KIND_ROLES],
        experiments=expand(PATHS["experiment"], experiment=EXPERIMENTS_MADE),
        template="report/report.html.j2",
        css="report/style.css",
        library=library("render_report.py"),
    output:
        html=PATHS["report_html"],
        pdf=PATHS["report_pdf"],
        config=PATHS["report_config"],
        data=directory(PATHS["report_data"]),
    params:
        config=json.dumps(config, sort_keys=True),
        studies=REPORTED,
        listed=DEFAULT_STUDIES,
        roles=ROLES,
        kind_roles=[role for kind, role, name in KIND_ROLES],
        kind_config=[kind_params(config, kind, name) for kind, role, name in KIND_ROLES],
        figures=FIGURES_DRAWN,
        experiments=EXPERIMENTS_MADE,
        experiments_config=[experiment_params(config, name, FIGURE_ROLES)
                            for name in EXPERIMENTS_MADE],
    conda:
        "../envs/longtrack.yaml"
    log:
        PATHS["log_report"],
    benchmark:
        PATHS["benchmark_report"]
    resources:
        mem_mb=2000,
        runtime=15,
    script:
        "../../scripts/render_report.py"
