"""Bad configs fail before any job runs, with a message naming the key path and what is allowed.

Each class of mistake goes through the same two steps as the Snakefile: the JSON schema
(longtrack.studies.config.check_values, snakemake.utils.validate with its defaults, and
longtrack.studies.kinds.check_config)."""

import copy
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml

from longtrack.studies.cancellation import cancellation_axes
from longtrack.studies.config import ConfigError, axis_values, load_schema
from longtrack.studies.kinds import prepare_config
from longtrack.studies.settings import study_settings, study_size

ROOT = Path(__file__).resolve().parents[1]
SCHEMA = str(ROOT / "config" / "schema.yaml")
BASE = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())


def checked(config):
    return prepare_config(copy.deepcopy(config), SCHEMA)


def with_change(path, value):
    config = copy.deepcopy(BASE)
    node = config
    for key in path[:-1]:
        node = node.setdefault(key, {})
    if value is KeyError:
        del node[path[-1]]
    else:
        node[path[-1]] = value
    return config


def test_default_config_is_valid_and_defaults_fill_in():
    config = checked({"studies": {"one": {"speed_kmh": [60], "k_kN_m2": [6000],
                                          "c_Ns_m2": [9033], "Ls_m": [0.75],
                                          "mass": ["rails_only"]}}})
    assert config["track"]["E_Pa"] == 2.1e11
    assert config["solver"]["paper_mode"] == {"period_m": 780.0, "modes": 1000}
    assert config["studies"]["one"]["solver"] == "closed"
    checked(BASE)


SCHEMA_MISTAKES = [
    ("unknown key", ("studies", "fig2", "speeed_kmh"), [60], "speeed_kmh"),
    ("unknown top-level key", ("tracks",), {}, "tracks"),
    ("wrong type", ("train", "length_m"), "long", "length_m"),
    ("negative stiffness", ("studies", "fig2", "k_kN_m2"), [-6000], "k_kN_m2"),
    ("zero stiffness", ("studies", "fig2", "k_kN_m2"), [0], "k_kN_m2"),
    ("zero mass", ("mass_variants_kg_m", "rails_only"), 0.0, "rails_only"),
    ("zero length", ("studies", "fig2", "Ls_m"), [0.0, 0.5], "Ls_m"),
    ("negative damping", ("studies", "fig2", "c_Ns_m2"), [-1.0], "c_Ns_m2"),
    ("empty axis", ("studies", "fig2", "speed_kmh"), [], "speed_kmh"),
    ("num below 1", ("studies", "fig2", "Ls_m"), {"start": 0.3, "stop": 1.2, "num": 0},
     "Ls_m"),
    ("missing axis", ("studies", "fig2", "mass"), KeyError, "mass"),
    ("zero train length", ("train", "length_m"), 0, "length_m"),
    ("tolerance out of range", ("solver", "tolerance"), 0.5, "tolerance"),
    ("no studies", ("studies",), {}, "studies"),
    ("unknown band", ("irregularity", "rms", "band"), ["D3"], "band"),
    ("short band of one wavelength", ("irregularity", "rms", "short_wave_band_m"), [0.3],
     "short_wave_band_m"),
    ("zero RMS speed", ("irregularity", "rms", "speed_kmh"), [0, 60], "speed_kmh"),
]


@pytest.mark.parametrize("what, path, value, key", SCHEMA_MISTAKES,
                         ids=[m[0] for m in SCHEMA_MISTAKES])
def test_schema_rejects_with_key_path(what, path, value, key):
    with pytest.raises(ConfigError) as error:
        checked(with_change(path, value))
    assert key in str(error.value)


SEMANTIC_MISTAKES = [
    ("cancellation axis reversed", ("cancellation", "pivot_over_Ls"),
     {"start": 30, "stop": 20, "step": 1},
     "cancellation.pivot_over_Ls: start (30.0) must not exceed stop (20.0)"),
    ("cancellation map too large", ("cancellation", "wheelbase_over_Ls"),
     {"start": 0.5, "stop": 200.5, "step": 0.5},
     "cancellation: 401 wheelbases × 25 pivot spacings = 10025 cells; at most 10000"),
    ("start above stop", ("studies", "fig2", "Ls_m"), {"start": 1.2, "stop": 0.3, "num": 5},
     "studies.fig2.Ls_m: start (1.2) must not exceed stop (0.3)"),
    ("unknown mass variant", ("studies", "fig2", "mass"), ["concrete"],
     "studies.fig2.mass: unknown mass variant 'concrete'"),
    ("unknown solver", ("studies", "fig2", "solver"), "fem",
     "studies.fig2.solver: unknown solver 'fem'; known: closed, spectral, paper"),
    ("unknown load", ("studies", "fig2", "load"), "wind",
     "studies.fig2.load: unknown load 'wind'; known: uniform, axles, axles_phased, "
     "distributed_phased"),
    ("unknown foundation", ("studies", "fig2", "foundation"), "slab",
     "studies.fig2.foundation: unknown foundation 'slab'; known: uniform, loaded_unloaded, "
     "bilinear"),
    ("train too short for its axles", ("studies", "axles", "train"), {"length_m": 100.0},
     "studies.axles.load: train_length 100.0 m is too short for 7 cars with bogie pivots 19.0 m "
     "apart; give the axles' own positions (axle_positions_m"),
    ("bilinear without its solver", ("studies", "loaded_unloaded", "foundation"), "bilinear",
     "studies.loaded_unloaded.foundation: solver 'closed' cannot solve the 'bilinear' "
     "foundation; it solves uniform, loaded_unloaded, two_layer; use solver: nonlinear"),
    ("a passage's travel under the closed form", ("studies", "fig2", "time_domain"),
     {"travel_m": 800.0}, "studies.fig2.time_domain: goes with solver: nonlinear, not solver: "
     "closed"),
    ("axle positions without axles", ("studies", "fig2", "axle_positions_m"), [-10.0, 10.0],
     "studies.fig2.axle_positions_m: goes with an axle load (axles, axles_phased), not load "
     "'uniform'"),
    ("axle positions on a random profile without axles", ("irregularity", "rms"),
     {"speed_kmh": [60], "k_kN_m2": [6000], "c_Ns_m2": [9033], "mass": ["rails_only"],
      "load": "distributed_phased", "axle_positions_m": [-10.0, 10.0]},
     "irregularity.rms.axle_positions_m: goes with an axle load (axles, axles_phased), not "
     "load 'distributed_phased'"),
    ("a spectrum twice", ("irregularity", "rms", "spectrum"), ["fra_5", "fra_5"],
     "irregularity.rms.spectrum: lists a spectrum more than once"),
    ("axle outside the train", ("studies", "axles", "axle_positions_m"), [-10.0, 100.0],
     "studies.axles.load: axle positions [100.0] m lie outside the train"),
    ("unknown role", ("report",), {"figure_2": "fig2"},
     "report.figure_2: unknown role 'figure_2'; known roles: fig1, fig2,"),
    ("role bound to a missing study", ("report",), {"fig2": "nosuch"},
     "report.fig2: no study named 'nosuch'; studies: fig1, fig2,"),
    ("in-phase load on a random profile", ("irregularity", "rms", "load"), "uniform",
     "irregularity.rms.load: 'uniform' is in phase along the train; a random profile is fixed "
     "to the track"),
    ("unknown spectrum", ("irregularity", "rms", "spectrum"), ["iso_8608"],
     "irregularity.rms.spectrum: unknown spectrum 'iso_8608'; known: german_low, german_high, "
     "fra_1"),
    ("short band reversed", ("irregularity", "rms", "short_wave_band_m"), [3.0, 0.3],
     "irregularity.rms.short_wave_band_m: a wavelength band needs 0.001 m ≤ shortest < "
     "longest"),
    ("RMS study too large", ("irregularity", "rms", "speed_kmh"),
     {"start": 1, "stop": 400, "step": 0.1},
     "irregularity.rms: 23,946 RMS cases is more than 10,000 (one job)"),  # × 2 load laws
    ("RMS study named like a study", ("irregularity", "fig2"),
     {"speed_kmh": [60], "k_kN_m2": [6000], "c_Ns_m2": [9033], "mass": ["rails_only"]},
     "irregularity.fig2: a study of studies: has this name"),
    ("loaded track on a uniform foundation", ("studies", "fig2", "loaded_track"),
     {"k_kN_m2": 30000}, "studies.fig2.loaded_track: goes with foundation: loaded_unloaded"),
    ("loaded_unloaded by the paper solver", ("studies", "loaded_unloaded", "solver"), "paper",
     "studies.loaded_unloaded.foundation: solver 'paper' cannot solve the 'loaded_unloaded' "
     "foundation"),
    ("phased load by the paper solver", ("studies", "axles_phased", "solver"), "paper",
     "studies.axles_phased.load: solver 'paper' takes a load in phase along the train, not "
     "'axles_phased'; use closed or spectral"),
    ("rms role bound to a missing study", ("report",), {"rms": "nosuch"},
     "report.rms: no study named 'nosuch'; irregularity: rms"),
]


@pytest.mark.parametrize("what, path, value, message", SEMANTIC_MISTAKES,
                         ids=[m[0] for m in SEMANTIC_MISTAKES])
def test_semantic_checks_name_the_key(what, path, value, message):
    with pytest.raises(ConfigError, match="^" + re.escape(message)):
        checked(with_change(path, value))


def test_the_report_s_maps_of_the_paper_s_discretisation_and_cancellation_are_config():
    """By default the sweeps and the map the report has always drawn (λ 300 … 8000 m, n 125 …
    8000; a/L_s 0.5 … 8 by 0.25, b/L_s 20 … 32 by 0.5: 775 cells); a map of 10⁴ cells is
    taken (about a minute), 401 × 25 refused above."""
    config = checked(BASE)
    assert config["convergence"] == {
        "periods_m": [300, 400, 500, 600, 780, 1000, 1500, 2000, 3000, 5000, 8000],
        "modes": [125, 250, 500, 1000, 2000, 4000, 8000]}
    wheelbases, pivots = cancellation_axes(config["cancellation"])
    assert list(wheelbases) == [0.5 + 0.25 * i for i in range(31)]
    assert list(pivots) == [20.0 + 0.5 * i for i in range(25)]
    largest = with_change(("cancellation", "wheelbase_over_Ls"),
                          {"start": 0.5, "stop": 200.0, "step": 0.5})
    assert cancellation_axes(checked(largest)["cancellation"])[0].size == 400


def test_the_schema_is_read_as_yaml_reads_it_and_its_defaults_are_not_shared():
    """load_schema (libyaml, once per version of the file) gives yaml.safe_load's document; a
    default filled into one config is a copy: changing it changes no other config."""
    assert load_schema(SCHEMA) == yaml.safe_load(Path(SCHEMA).read_text())
    first, second = checked(BASE), checked(BASE)
    first["convergence"]["modes"].append(16000)
    first["fig2_bilinear"]["travel_m"][0] = 1.0
    assert second["convergence"]["modes"] == [125, 250, 500, 1000, 2000, 4000, 8000]
    assert second["fig2_bilinear"]["travel_m"] == [200.0, 600.0, 1200.0]
    assert checked(BASE)["convergence"]["modes"][-1] == 8000


def test_axis_forms():
    assert list(axis_values([1, 2], "a")) == [1.0, 2.0]
    assert axis_values({"start": 0.3, "stop": 1.2, "num": 91}, "a")[45] == pytest.approx(0.75)
    assert list(axis_values({"start": 0, "stop": 300, "step": 100}, "a")) == [0, 100, 200, 300]
    assert list(axis_values({"start": 0, "stop": 250, "step": 100}, "a")) == [0, 100, 200]
    assert list(axis_values({"start": 5, "stop": 5, "num": 1}, "a")) == [5.0]


@pytest.mark.parametrize("spec", [{"start": 0, "stop": 1, "num": 10**12},
                                  {"start": 0, "stop": 1e6, "step": 1e-6},
                                  {"start": 0, "stop": 1e308, "step": 1e-308}])
def test_an_axis_is_counted_before_it_is_built(spec):
    """10¹² values (7.3 TiB) were built by np.linspace inside the check before the size check
    refused them; the length is refused first, naming the key, with nothing allocated (an
    infinite count too)."""
    import tracemalloc
    tracemalloc.start()
    with pytest.raises(ConfigError, match=r"^studies\.big\.speed_kmh: .* values is more than "
                                          r"10,000,000 on one axis"):
        axis_values(spec, "studies", "big", "speed_kmh")
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    assert peak < 1e6  # bytes
    assert len(axis_values({"start": 0, "stop": 1, "num": 10**7}, "a")) == 10**7


def test_study_overrides_top_level_values():
    config = copy.deepcopy(BASE)
    config["studies"]["fig2"]["train"] = {"length_m": 100.0}
    config = checked(config)
    settings = study_settings(config, "fig2")
    assert settings["train"] == {"length_m": 100.0, "q0_N_m": 24220.0, "mu": 0.2}
    assert study_settings(config, "grid")["train"]["length_m"] == 185.0
    assert study_size(settings) == 364


def test_snakemake_stops_before_any_job_with_the_message(tmp_path):
    bad = with_change(("studies", "fig2", "k_kN_m2"), [-6000])
    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump(bad))
    process = subprocess.run([sys.executable, "-m", "snakemake", "-n", "--cores", "1",
                              "--configfile", str(path)], cwd=ROOT, capture_output=True,
                             text=True)
    assert process.returncode != 0
    output = process.stdout + process.stderr
    assert "k_kN_m2" in output and "minimum" in output.lower()
    assert "Building DAG" not in output


def test_a_jobs_params_hold_everything_its_settings_read():
    """The study jobs get only the sections their settings read (so an edit elsewhere reruns
    none of them): settings built from a job's params equal those built from the whole config,
    for every study and irregularity study of the default config, and a section the settings
    read that the params left out would fail (KeyError), not default silently; likewise for
    the studies of every other kind (irregularity, bridges)."""
    import json

    from longtrack.studies.kinds import STUDY_KINDS, table_kinds
    from longtrack.workflow import kind_params, study_params

    config = checked(BASE)
    config["strict"] = True  # a value only .get() reads: it must travel in the params too
    for name in config["studies"]:
        given = study_settings(json.loads(study_params(config, name)), name)
        whole = study_settings(config, name)
        assert given.pop("default") is None  # rule all's flag, no number depends on it
        whole.pop("default")
        given_axes, whole_axes = given.pop("axes"), whole.pop("axes")
        assert given == whole, name
        assert given_axes.keys() == whole_axes.keys()
        assert all(np.array_equal(given_axes[key], whole_axes[key]) for key in whole_axes)
    assert table_kinds() == ["irregularity", "bridges"]
    for kind in table_kinds():
        settings = STUDY_KINDS[kind].settings
        for name in config[kind]:
            assert settings(json.loads(kind_params(config, kind, name)), name) \
                == settings(config, name), (kind, name)
    params = json.loads(study_params(config, "fig2"))
    assert "fig2_bilinear" not in params and "irregularity" not in params
    assert "report" not in params


def test_an_edit_of_the_vehicle_changes_the_params_of_the_wheel_track_studies_alone():
    """#31: editing only vehicle.unsprung_mass_kg reran all 16 studies, their params carrying
    the vehicle and track_vertical sections whichever law they take.  Now the params (what
    reruns a job) change for the studies and irregularity studies of the wheel–track law and
    for no other, and a study of the paper's law builds its settings without those sections."""
    import copy

    from longtrack.studies.kinds import table_kinds
    from longtrack.workflow import kind_params, study_params

    config = checked(BASE)
    edited = copy.deepcopy(config)
    edited["vehicle"]["unsprung_mass_kg"] += 1.0

    def laws(study):
        named = study.get("load_law") or "contact_spring"
        return {named} if isinstance(named, str) else set(named)

    changed = {name for name in config["studies"]
               if study_params(config, name) != study_params(edited, name)}
    wheel = {name for name, study in config["studies"].items() if "wheel_track" in laws(study)}
    assert changed == wheel and wheel and len(changed) < len(config["studies"])
    for kind in table_kinds():
        for name, study in config[kind].items():
            moved = kind_params(config, kind, name) != kind_params(edited, kind, name)
            assert moved == ("wheel_track" in laws(study)), (kind, name)
    assert "vehicle" not in study_settings(config, "fig2")


def test_axle_positions_go_with_a_load_axis_that_has_axle_loads():
    """load: [uniform, axles_phased] with axle_positions_m was refused because one of its loads
    has no axles; the positions apply to the axle loads, and the uniform rows are the uniform
    load's."""
    config = with_change(("studies", "fig2", "load"), ["uniform", "axles_phased"])
    config["studies"]["fig2"]["axle_positions_m"] = [-60.0, -20.0, 20.0, 60.0]
    settings = study_settings(checked(config), "fig2")
    assert list(settings["axes"]["load"]) == ["uniform", "axles_phased"]
    assert settings["axle_positions_m"] == [-60.0, -20.0, 20.0, 60.0]


def test_the_schemas_choices_and_caps_are_the_librarys():
    """The schema's enums and caps are the library's tables and limits, so that the library
    refuses what the config refuses (#32: SpectralOptions took a tolerance of 0.5): the
    nonlinear methods and phases, the bands (and 'short'), and the tolerance below
    MAX_TOLERANCE, which SpectralOptions refuses too."""
    from longtrack.core.solution import MAX_TOLERANCE
    from longtrack.irregularity.spectra import BANDS
    from longtrack.solvers.options import (
        NONLINEAR_METHODS,
        PERIODIC_PHASES,
        NonlinearOptions,
        SpectralOptions,
    )

    schema = yaml.safe_load(Path(SCHEMA).read_text())
    definitions = schema["$defs"]
    nonlinear = definitions["nonlinear_solver"]["properties"]
    assert tuple(nonlinear["method"]["enum"]) == NONLINEAR_METHODS
    assert tuple(nonlinear["phases"]["enum"]) == PERIODIC_PHASES
    # Every option a solver declares (solvers.base.option) is the config key it names, with
    # its choices or bounds (the config's solver: section, where a study's overrides go too).
    solver = schema["properties"]["solver"]["properties"]
    for item in NonlinearOptions.declared():
        section, key = item.metadata["config"]
        entry = definitions[solver[section]["$ref"].rsplit("/", 1)[1]]["properties"][key]
        if item.metadata["choices"] is not None:
            assert tuple(entry["enum"]) == item.metadata["choices"], item.name
        else:
            smallest, largest = item.metadata["bounds"]
            assert entry["maximum"] == largest, item.name
            assert entry.get("minimum", entry.get("exclusiveMinimum")) == smallest, item.name
    assert tuple(schema["properties"]["fig2_bilinear"]["properties"]["phases"]["enum"]) \
        == PERIODIC_PHASES
    bands = definitions["irregularity_study"]["properties"]["band"]["items"]["enum"]
    assert bands == [*BANDS, "short"]
    assert definitions["tolerance"]["exclusiveMaximum"] == MAX_TOLERANCE
    with pytest.raises(ValueError, match=r"travel must lie in \[0, 5000\] m"):
        NonlinearOptions(travel=5001.0)
    with pytest.raises(ValueError, match=r"tolerance must be a number in \(0, 0\.1\)"):
        SpectralOptions(tolerance=0.5)
    assert SpectralOptions(tolerance=0.09).tolerance == 0.09
