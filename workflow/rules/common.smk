import glob
import json
from pathlib import Path

from longtrack.study import check_config, chunk_count, default_studies, study_settings

check_config(config)

STUDIES = list(config["studies"])
DEFAULT_STUDIES = default_studies(config)
SETTINGS = {name: study_settings(config, name) for name in STUDIES}
CHUNKS = {name: chunk_count(settings) for name, settings in SETTINGS.items()}
# Only values that change a study's numbers: its own entry (without `default`) and every
# top-level value it inherits.  A change reruns that study and what reads it, nothing else.
# The library's source is an input of every rule: a change to the physics reruns what it
# computed (Snakemake tracks the scripts themselves, not the modules they import).
LIBRARY = sorted(glob.glob(str(Path(workflow.basedir) / "src" / "longtrack" / "*.py")))
INHERITED = {key: config[key] for key in
             ("track", "train", "imperfection", "mass_variants_kg_m", "solver", "chunk_size",
              "strict")}


def study_config(name):
    """The minimal config for one study, as canonical JSON; as a params value, any change reruns the jobs."""
    study = {key: value for key, value in config["studies"][name].items() if key != "default"}
    return json.dumps({**INHERITED, "studies": {name: study}}, sort_keys=True)


# The report's figures and what each reads.  A figure is drawn when the studies it needs are
# in the config (a user's config may leave some out).
FIGURE_INPUTS = {
    "fig1": {"summary": "results/fig1/summary.parquet",
             "profiles": "results/fig1/profiles.parquet"},
    "fig2": {"summary": "results/fig2/summary.parquet",
             "paper_method": "results/fig2_paper_method/summary.parquet"},
    "dynamic_factor": {"summary": "results/critical_speed/summary.parquet"},
    "peak_bounds": {"summary": "results/fig2_bounds/summary.parquet"},
    "convergence": {"errors": "results/convergence/errors.parquet",
                    "summary": "results/fig2/summary.parquet",
                    "paper_method": "results/fig2_paper_method/summary.parquet"},
    "map_displacement": {"summary": "results/map/summary.parquet"},
    "map_force": {"summary": "results/map/summary.parquet"},
    "loads": {"summary": "results/fig2/summary.parquet",
              "axles": "results/axles/summary.parquet"},
}
OPTIONAL_INPUTS = {("fig2", "paper_method")}


def _study(path):
    return path.split("/")[1]


def _drawable(name):
    return all(_study(path) in STUDIES or _study(path) == "convergence" and "fig2" in STUDIES
               for key, path in FIGURE_INPUTS[name].items()
               if (name, key) not in OPTIONAL_INPUTS)


FIGURES = [name for name in FIGURE_INPUTS if _drawable(name)]
