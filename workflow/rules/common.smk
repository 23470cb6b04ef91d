import json

from longtrack.study import check_config, chunk_count, default_studies, study_settings

check_config(config)

STUDIES = list(config["studies"])
DEFAULT_STUDIES = default_studies(config)
SETTINGS = {name: study_settings(config, name) for name in STUDIES}
CHUNKS = {name: chunk_count(settings) for name, settings in SETTINGS.items()}
# Only values that change a study's numbers: its own entry (without `default`) and every
# top-level value it inherits.  A change reruns that study and what reads it, nothing else.
INHERITED = {key: config[key] for key in
             ("track", "train", "imperfection", "mass_variants_kg_m", "solver", "chunk_size",
              "strict")}


def study_config(name):
    """The minimal config for one study, as canonical JSON; as a params value, any change reruns the jobs."""
    study = {key: value for key, value in config["studies"][name].items() if key != "default"}
    return json.dumps({**INHERITED, "studies": {name: study}}, sort_keys=True)
