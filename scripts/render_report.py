"""Render the HTML and PDF report (thin: the content is longtrack.report.analysis and .claims)."""

import datetime
import json
import logging
from pathlib import Path

import pandas as pd
import pyarrow.parquet as pq

from longtrack.report.render import render_report
from longtrack.studies.tables import config_fingerprint, summary_problem
from longtrack.workflow import study_params

logging.basicConfig(filename=snakemake.log[0], level=logging.INFO,  # noqa: F821
                    format="%(asctime)s %(message)s")
params, inputs = snakemake.params, snakemake.input  # noqa: F821
config = json.loads(params.config)
tables, seconds, machines = {}, {}, set()
for study, path in zip(params.studies, inputs.summaries, strict=True):
    problem = summary_problem(path, config_fingerprint(study_params(config, study)))
    if problem is not None:
        raise SystemExit(f"{path} is {problem}; remove it (or run snakemake with "
                         f"--forcerun merge_chunks) so that it is computed again")
    tables[study] = pd.read_parquet(path)
    metadata = pq.read_schema(path).metadata
    seconds[study] = float(json.loads(metadata.get(b"longtrack.solve_seconds", b"0")))
    machines.update(json.loads(metadata.get(b"longtrack.machines", b"[]")))
kind_tables = {}
for role, path, study_json in zip(params.kind_roles, inputs.kind_tables, params.kind_config,
                                  strict=True):
    problem = summary_problem(path, config_fingerprint(study_json))
    if problem is not None:
        raise SystemExit(f"{path} is {problem}; remove it so that it is computed again")
    kind_tables[role] = pd.read_parquet(path)
experiments = {}
for name, path, experiment_json in zip(params.experiments, inputs.experiments,
                                       params.experiments_config, strict=True):
    problem = summary_problem(path, config_fingerprint(experiment_json))
    if problem is not None:
        raise SystemExit(f"{path} is {problem}; remove it so that it is computed again")
    experiments[name] = pd.read_parquet(path)
figures = {name: (Path(svg), Path(caption).read_text(encoding="utf-8").strip())
           for name, svg, caption in zip(params.figures, inputs.figures, inputs.captions,
                                         strict=True)}
figure_data = dict(zip(params.figures, map(Path, inputs.figure_data), strict=True))
render_report(
    config=config, summaries={study: tables[study] for study in params.listed},
    roles={role: tables[study] for role, study in params.roles.items()},
    kind_tables=kind_tables, experiments=experiments,
    seconds={study: seconds[study] for study in params.listed}, figures=figures,
    solved_on=sorted(machines),
    template=Path(inputs.template), css=Path(inputs.css),
    html_path=Path(snakemake.output.html), pdf_path=Path(snakemake.output.pdf),  # noqa: F821
    config_path=Path(snakemake.output.config),  # noqa: F821
    data_path=Path(snakemake.output.data), figure_data=figure_data,  # noqa: F821
    built=datetime.datetime.now(datetime.UTC).strftime("%Y-%m-%d %H:%M UTC"),
)
logging.info("report written")
