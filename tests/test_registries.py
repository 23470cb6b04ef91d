"""One room per change: a solver and a figure added through their registries alone run through a
study; every list of choices (schema, command line, config check) comes from the registries;
the parameter table drives the study columns and the command line; rules depend on the modules
their scripts import."""

import ast
import copy
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml

import longtrack as lt
from longtrack.cli import build_parser
from longtrack.core.parameters import PARAMETERS
from longtrack.core.registry import Registry, UnknownNameError
from longtrack.report.figures import FIGURES, FigureInput, FigureSpec, draw
from longtrack.solvers.base import SingleCase, Solver
from longtrack.solvers.closed import summarise_closed
from longtrack.studies.config import ConfigError
from longtrack.studies.grid import study_cases, study_units
from longtrack.studies.kinds import prepare_config
from longtrack.studies.roles import ROLES, bind_roles
from longtrack.studies.settings import solver_options, study_settings
from longtrack.studies.tables import merge_study, write_chunk
from longtrack.workflow import drawable_figures, figure_inputs, script_modules

ROOT = Path(__file__).resolve().parents[1]
SCHEMA = ROOT / "config" / "schema.yaml"


class StaticOnly(Solver):
    """A toy solver: the closed form of the constant load alone (Δθ = 0)."""

    name = "static_only"
    description = "toy: constant load only"
    statuses = ("supercritical", "resonant")

    def solve_batch(self, cases, load, options):
        quiet = lt.Cases(**{**cases.__dict__, "dtheta": np.zeros(len(cases))})
        return summarise_closed(quiet, load)

    def single(self, cases, load, xi, options):
        return SingleCase(self.solve_batch(cases, load, options))


def _toy_figure(tables, params):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    summary = tables["summary"]
    figure, axes = plt.subplots()
    axes.plot(summary["Ls"], summary["u_total_max"])
    return figure, f"toy: {len(summary)} cases, {params['label']}"


@pytest.fixture
def toy_parts():
    lt.SOLVERS.register("static_only", StaticOnly())
    FIGURES.register("toy", FigureSpec(_toy_figure, {"summary": FigureInput("fig2")},
                                       lambda config: {"label": config["studies"]["mine"]
                                                       ["solver"]}))
    yield
    lt.SOLVERS.unregister("static_only")
    FIGURES.unregister("toy")


def test_a_toy_solver_and_figure_run_through_a_study_by_registration_alone(toy_parts,
                                                                           tmp_path):
    config = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
    config["studies"] = {"mine": {"speed_kmh": [60], "k_kN_m2": [6000], "c_Ns_m2": [9033],
                                  "Ls_m": [0.5, 0.75, 1.0], "mass": ["rails_only"],
                                  "solver": "static_only", "chunk_size": 2}}
    config["report"] = {"fig2": "mine"}
    prepare_config(config, SCHEMA)  # the config check knows the new solver by its name
    settings = study_settings(config, "mine")
    paths = []
    for index in range(2):
        paths.append(tmp_path / f"{index}.parquet")
        write_chunk(settings, index, "mine", "fingerprint", paths[-1])
    merge_study(settings, "mine", "fingerprint", paths, tmp_path / "summary.parquet")
    summary = pd.read_parquet(tmp_path / "summary.parquet")
    # The constant part alone: its total equals its static maximum, and equals the closed
    # form's static maximum of the same cases.
    closed = lt.summarise_cases(lt.Cases.from_model(
        lt.Track(2.1e11, 0.015374, 120.0, 6e6, 9033.0), lt.PAPER_TRAIN, 60 / 3.6,
        lt.Imperfection(0.75, 10e-6, 1.2e9, 0.2)))
    assert list(summary["solver"]) == ["static_only"] * 3
    assert np.array_equal(summary["u_total_max"], summary["u_static_max"])
    assert summary["u_total_max"].iloc[1] == pytest.approx(closed["u_static_max"][0],
                                                           rel=1e-12)
    roles = bind_roles(config)
    assert "toy" in drawable_figures(roles)
    assert figure_inputs("toy", roles) == {"summary": "results/mine/summary.parquet"}
    caption = draw("toy", {"summary": summary}, FIGURES["toy"].params(config),
                   tmp_path / "toy.svg")
    assert caption == "toy: 3 cases, static_only"
    assert (tmp_path / "toy.svg").read_text().lstrip().startswith("<?xml")


def test_registry_refuses_duplicates_and_names_the_known_entries():
    registry = Registry("thing", {"a": 1, "b": 2})
    with pytest.raises(ValueError, match="already registered"):
        registry.register("a", 3)
    with pytest.raises(UnknownNameError, match="unknown thing 'c'; known: a, b"):
        registry["c"]


def test_unknown_figure_is_an_error_never_a_fallback(tmp_path):
    with pytest.raises(UnknownNameError, match="unknown figure 'map_stress'"):
        draw("map_stress", {}, {}, tmp_path / "a.svg")


def test_choices_of_schema_and_command_line_are_the_registries():
    schema = yaml.safe_load(SCHEMA.read_text())["$defs"]["study"]["properties"]
    for key, registry in (("solver", lt.SOLVERS), ("load", lt.LOADS),
                          ("foundation", lt.FOUNDATIONS)):
        listed = schema[key]["description"].split(": ", 1)[1]
        assert listed.split(", ") == list(registry.names()), key
    solve = build_parser()._subparsers._group_actions[0].choices["solve"]
    solver = next(a for a in solve._actions if a.dest == "solver")
    assert tuple(solver.choices) == lt.SOLVERS.names()
    flags = {a.option_strings[0] for a in solve._actions if a.option_strings}
    assert {p.cli_flag for p in PARAMETERS.values() if p.cli_flag} <= flags


def test_report_roles_in_the_schema_are_the_roles_of_the_library():
    text = yaml.safe_load(SCHEMA.read_text())["properties"]["report"]["description"]
    listed = text.split("(roles: ", 1)[1].split(";", 1)[0].split(", ")
    assert listed == list(ROLES)
    from longtrack.studies.kinds import STUDY_KINDS

    figure_roles = {item.role for spec in FIGURES.values() for item in spec.inputs.values()}
    kind_roles = {role for kind in STUDY_KINDS.values() for role in kind.roles}
    assert figure_roles <= set(ROLES) | kind_roles
    assert {item.role for spec in FIGURES.values() for item in spec.inputs.values()
            if item.table == "kind"} <= kind_roles


def test_study_columns_are_the_parameter_table():
    config = prepare_config(yaml.safe_load((ROOT / "config" / "config.yaml").read_text()),
                            SCHEMA)
    frame = study_cases(study_settings(config, "fig2"), 0, 3)
    one_layer = [p.column for p in PARAMETERS.values() if not p.layered]
    assert list(frame.columns) == ["case_id", *one_layer]
    units = study_units(study_settings(config, "fig2"))
    assert list(units)[1:len(one_layer) + 1] == one_layer
    # the two-layer track's parameters are columns of its studies only
    config["studies"]["fig2"]["foundation"] = "two_layer"
    frame = study_cases(study_settings(config, "fig2"), 0, 3)
    assert list(frame.columns) == ["case_id", *(p.column for p in PARAMETERS.values())]
    assert frame["kf"].iloc[0] == config["fastening"]["stiffness_N_m2"]
    # Hand-derived: k = 6000 kN/m² → 6e6 N/m²; ω = 2π·(60/3.6)/0.3; θ₀ = 0.2·24220;
    # Δθ = 0.2·2·10e-6·1.2e9 = 4800 N/m.
    first = frame.iloc[0]
    assert first["k"] == 6e6 and first["v_m_s"] == pytest.approx(60 / 3.6, rel=1e-15)
    assert first["omega"] == pytest.approx(2 * np.pi * 60 / 3.6 / 0.3, rel=1e-15)
    assert first["theta0"] == pytest.approx(4844.0) and first["dtheta"] == pytest.approx(4800)


def test_case_id_follows_every_option_that_changes_numbers():
    config = prepare_config(yaml.safe_load((ROOT / "config" / "config.yaml").read_text()),
                            SCHEMA)
    base = config["studies"]["fig2"]

    def ids(**change):
        changed = copy.deepcopy(config)
        changed["studies"]["fig2"] = {**base, **change}
        return study_cases(study_settings(changed, "fig2"), 0, 4)["case_id"].to_numpy()

    reference = ids()
    assert np.array_equal(reference, ids(default=False))  # not a number-changing option
    variants = [ids(solver="spectral"), ids(solver="spectral", tolerance=1e-6),
                ids(solver="spectral", spectral_paper_mode=True), ids(load="axles"),
                ids(load="axles_phased"), ids(solver="paper")]
    for variant in variants:
        assert not np.any(np.isin(variant, reference))
    assert len({tuple(v) for v in variants}) == len(variants)


def test_each_solver_takes_its_own_options_and_refuses_others_naming_its_own():
    cases = lt.Cases.from_model(lt.PAPER_TRACK, lt.PAPER_TRAIN, 60 / 3.6, lt.PAPER_IMPERFECTION)
    refused = [
        ({"solver": "closed", "tolerance": 1e-6},
         r"^the closed solver has no option tolerance; its options: none$"),
        ({"solver": "spectral", "phases": 128}, r"^the spectral solver has no option phases; "
         r"its options: tolerance, discretisation, error_bound$"),
        ({"solver": "paper", "options": lt.SpectralOptions()},
         r"^the paper solver takes PaperOptions, not SpectralOptions$"),
        ({"solver": "spectral", "options": lt.SpectralOptions(), "tolerance": 1e-6},
         r"not both$"),
    ]
    for call, message in refused:
        with pytest.raises(TypeError, match=message):
            lt.summarise_cases(cases, **call)
    by_name = lt.summarise_cases(cases, "spectral", tolerance=1e-6)
    given = lt.summarise_cases(cases, "spectral", options=lt.SpectralOptions(tolerance=1e-6))
    assert by_name["u_total_max"][0] == given["u_total_max"][0]
    assert by_name["period"][0] > lt.summarise_cases(cases, "spectral")["period"][0]  # taken
    with pytest.raises(ValueError, match=r"^phases must be one of 32, 64, 128, 256, 512, got 100$"):
        lt.NonlinearOptions(phases=100)
    with pytest.raises(ValueError, match=r"^discretisation must be a Discretisation"):
        lt.PaperOptions(discretisation=None)
    assert lt.PaperOptions().discretisation == lt.PAPER_DISCRETISATION


def test_a_study_gets_its_solvers_own_options_from_the_config():
    config = prepare_config(yaml.safe_load((ROOT / "config" / "config.yaml").read_text()),
                            SCHEMA)
    for study in config["studies"]:
        settings = study_settings(config, study)
        options = solver_options(settings)
        assert type(options) is lt.SOLVERS[settings["solver"]].Options
        if "phases" in options.names():
            assert options.phases == settings["nonlinear"]["phases"]
        if "tolerance" in options.names():
            assert options.tolerance == settings["tolerance"]


def test_a_role_bound_to_a_missing_study_is_a_config_error():
    config = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
    config["report"] = {"fig2": "nosuch"}
    with pytest.raises(ConfigError, match=r"^report\.fig2: no study named 'nosuch'"):
        prepare_config(config, SCHEMA)


def _runtime_modules(script: Path) -> set[str]:
    """Files of the longtrack modules importing the script's own imports really loads."""
    source = script.read_text()
    imports = [ast.get_source_segment(source, node) for node in ast.parse(source).body
               if isinstance(node, ast.Import | ast.ImportFrom)
               and (getattr(node, "module", None) or node.names[0].name).startswith("longtrack")]
    code = "\n".join(imports) + "\nimport sys\nprint('\\n'.join(sorted(m.__file__ for n, m " \
                                "in sys.modules.items() if n.split('.')[0] == 'longtrack')))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout
    return set(out.split())


@pytest.mark.parametrize("script", sorted(p.name for p in (ROOT / "scripts").glob("*.py")))
def test_each_rule_depends_on_every_module_its_script_loads(script):
    path = ROOT / "scripts" / script
    assert _runtime_modules(path) <= set(script_modules(path))


def test_a_caption_edit_reruns_figures_and_report_not_the_solver():
    package = Path(lt.__file__).parent
    solver_side = set(script_modules(ROOT / "scripts" / "solve_chunk.py"))
    report_side = {str(path) for path in (package / "report").glob("*.py")}
    assert report_side and not report_side & solver_side
    assert str(package / "workflow.py") not in solver_side
    assert str(package / "report" / "figures.py") in script_modules(ROOT / "scripts" / "figure.py")
    assert str(package / "report" / "claims.py") in script_modules(
        ROOT / "scripts" / "render_report.py")


def test_summaries_are_bound_to_roles_by_default_and_by_config():
    config = {"studies": {"fig2": {}, "mine": {}}}
    assert bind_roles(config) == {"fig2": "fig2"}
    config["report"] = {"fig2": "mine", "map": "fig2"}
    assert bind_roles(config) == {"fig2": "mine", "map": "fig2"}
    assert pd.Series(bind_roles(config)).index.isin(list(ROLES)).all()


def test_every_status_a_solver_can_give_is_explained():
    from longtrack.core.statuses import STATUSES
    for solver in lt.SOLVERS.values():
        assert set(solver.statuses) <= set(STATUSES), solver.name


def test_a_toy_load_runs_through_a_study_by_registration_alone(tmp_path):
    """One row of LOADS (loads/models.py) and a study may name it: the config check takes it
    and the study's rows equal the library's for the same distribution, bit for bit."""
    from longtrack.loads.axles import AxleLoads
    from longtrack.loads.models import LOADS, LoadModel

    two_axles = AxleLoads((-50.0, 50.0))
    LOADS.register("two_axles", LoadModel("toy: two axles 100 m apart",
                                          lambda train_length, positions=None: two_axles))
    try:
        config = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
        config["studies"] = {"mine": {"speed_kmh": [60, 160], "k_kN_m2": [6000],
                                      "c_Ns_m2": [9033], "Ls_m": [0.75], "mass": ["rails_only"],
                                      "load": "two_axles"}}
        config["report"] = {"fig2": "mine"}
        prepare_config(config, SCHEMA)
        settings = study_settings(config, "mine")
        write_chunk(settings, 0, "mine", "fingerprint", tmp_path / "0.parquet")
        rows = pd.read_parquet(tmp_path / "0.parquet")
    finally:
        LOADS.unregister("two_axles")
    cases = lt.Cases.from_model(lt.Track(2.1e11, 0.015374, 120.0, 6e6, 9033.0), lt.PAPER_TRAIN,
                                np.array([60, 160]) / 3.6, lt.Imperfection(0.75, 10e-6, 1.2e9,
                                                                           0.2))
    direct = lt.summarise_cases(cases, load=two_axles)
    assert list(rows["load"]) == ["two_axles"] * 2
    assert np.array_equal(rows["u_total_max"].to_numpy(), direct["u_total_max"])
    assert not np.array_equal(direct["u_total_max"],
                              lt.summarise_cases(cases)["u_total_max"])  # not the uniform load


def test_a_toy_experiment_is_made_and_wired_by_registration_alone():
    """One row of EXPERIMENTS (studies/experiments.py): the workflow makes it once its roles are
    bound, reads the study it names, and its params hold what its table depends on."""
    import json

    from longtrack.studies.experiments import EXPERIMENTS, Experiment, made_experiments
    from longtrack.workflow import experiment_inputs, experiment_params

    EXPERIMENTS.register("toy", Experiment(
        lambda config, tables: tables["fig2"][["case_id"]], {"case_id": "-"}, roles=("fig2",),
        sections=("train",)))
    try:
        config = prepare_config(yaml.safe_load((ROOT / "config" / "config.yaml").read_text()),
                                SCHEMA)
        assert "toy" not in made_experiments({})
        roles = {"fig2": "fig2_bounds"}
        assert "toy" in made_experiments(roles)
        assert experiment_inputs("toy", roles) == {"fig2": "results/fig2_bounds/summary.parquet"}
        params = json.loads(experiment_params(config, "toy", roles))
        assert params["roles"] == roles and list(params["studies"]) == ["fig2_bounds"]
        assert params["train"] == config["train"] and "irregularity" not in params
    finally:
        EXPERIMENTS.unregister("toy")


TOY_KIND = '''
"""A toy study kind: the closed form's constant-load maximum over speed, one job per study."""
import numpy as np
import pandas as pd

from longtrack.api import summarise_cases
from longtrack.core.parameters import cases_from_columns, complete_columns
from longtrack.studies.config import ConfigError
from longtrack.studies.kinds import STUDY_KINDS, StudyKind
from longtrack.studies.settings import SHARED_SECTIONS, base_settings


def settings(config, name):
    study = config["constant_load"][name]
    return {**base_settings(config, study), "speed_kmh": list(study["speed_kmh"])}


def check(config, name):
    if min(config["constant_load"][name]["speed_kmh"]) < 0:
        raise ConfigError(f"constant_load.{name}.speed_kmh: every speed must be >= 0 km/h")


def table(settings):
    columns = complete_columns({
        "speed_kmh": np.array(settings["speed_kmh"], dtype=float),
        "k": np.full(len(settings["speed_kmh"]), 6e6),
        "c": np.full(len(settings["speed_kmh"]), 9033.0),
        "mass_variant": np.array(["rails_only"] * len(settings["speed_kmh"])),
        "load": np.array(["uniform"] * len(settings["speed_kmh"])),
        "Ls": np.ones(len(settings["speed_kmh"]))}, settings)
    summary = summarise_cases(cases_from_columns(columns))
    return pd.DataFrame({"v_m_s": columns["v_m_s"], "u_static_max": summary["u_static_max"],
                         "status": summary["status"]})


STUDY_KINDS.register("constant_load", StudyKind(
    "toy: the constant load's maximum over speed", settings, check, SHARED_SECTIONS,
    {"constant": "toy"}, lambda settings: {"v_m_s": "m/s", "u_static_max": "m", "status": "-"},
    table=table, mem_mb=500, runtime_min=5))
'''


def test_a_toy_study_kind_is_checked_made_and_built_by_registration_alone(tmp_path):
    """A kind is a module with its settings, check and table, one row of STUDY_KINDS
    (studies/kinds.py) and its section of config/schema.yaml: then the config check runs its
    check, ``rule all`` builds its default studies through the rule ``study_table`` with the
    kind's resources, and its table carries the kind's units.  (Here the module registers its
    own row, and a ``sitecustomize`` loads it into Snakemake and the job: the stand-in for the
    row in kinds.py.)"""
    import os

    import pyarrow.parquet as pq
    from test_workflow import SNAKEMAKE, copy_workflow

    copy_workflow(tmp_path)
    toy = tmp_path / "toy"
    toy.mkdir()
    (toy / "toy_kind.py").write_text(TOY_KIND)
    (toy / "sitecustomize.py").write_text("import toy_kind  # noqa: F401\n")
    schema_path = tmp_path / "config" / "schema.yaml"
    schema = yaml.safe_load(schema_path.read_text())
    schema["properties"]["constant_load"] = {
        "type": "object", "default": {}, "additionalProperties": {
            "type": "object", "properties": {"speed_kmh": {"type": "array"},
                                             "default": {"type": "boolean", "default": True}}}}
    schema_path.write_text(yaml.safe_dump(schema, allow_unicode=True))
    config = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
    config["studies"] = {"fig1": config["studies"]["fig1"]}
    config["irregularity"] = {}
    config["bridges"] = {}
    config["constant_load"] = {"mine": {"speed_kmh": [0, 100, 200]},
                               "spare": {"speed_kmh": [50], "default": False}}
    config_path = tmp_path / "config" / "config.yaml"
    environment = {**os.environ, "PYTHONPATH": str(toy)}

    def run(*args):
        return subprocess.run([*SNAKEMAKE, "--cores", "2", *args], cwd=tmp_path,
                              capture_output=True, text=True, env=environment)

    config["constant_load"]["mine"]["speed_kmh"] = [-10]
    config_path.write_text(yaml.safe_dump(config))
    refused = run("-n")
    assert refused.returncode != 0
    assert "constant_load.mine.speed_kmh: every speed must be >= 0 km/h" in (refused.stdout
                                                                             + refused.stderr)
    config["constant_load"]["mine"]["speed_kmh"] = [0, 100, 200]
    config_path.write_text(yaml.safe_dump(config))
    planned = run("-n")
    assert planned.returncode == 0, planned.stderr[-3000:]
    blocks = [block for block in planned.stdout.split("rule ")[1:]
              if block.startswith("study_table:")]
    assert len(blocks) == 1  # rule all builds the default study only, not `spare`
    assert "output: results/constant_load/mine.parquet" in blocks[0]
    assert "runtime=5, mem_mb=500" in blocks[0]  # the kind's resources
    made = run("results/constant_load/mine.parquet")
    assert made.returncode == 0, made.stderr[-3000:]
    path = tmp_path / "results" / "constant_load" / "mine.parquet"
    table = pd.read_parquet(path)
    direct = lt.summarise_cases(lt.Cases.from_model(
        lt.Track(2.1e11, 0.015374, 120.0, 6e6, 9033.0), lt.PAPER_TRAIN,
        np.array([0, 100, 200]) / 3.6, lt.Imperfection(1.0, 10e-6, 1.2e9, 0.2)))
    assert np.array_equal(table["u_static_max"].to_numpy(), direct["u_static_max"])
    assert list(table["status"]) == list(direct["status"])
    assert pq.read_schema(path).field("u_static_max").metadata[b"unit"] == b"m"


def test_a_toy_foundation_runs_through_a_study_and_the_cli_by_registration_alone(
        monkeypatch, tmp_path, capsys):
    """One row of FOUNDATIONS (core/foundations.py) and its name among the foundations of a
    solver that solves it (solvers/closed.py; config/schema.yaml lists the names): a study and
    ``longtrack solve`` take it, its numbers are those of the same fields on loaded_unloaded,
    its case ids its own, and a solver that does not take it is refused by name."""
    import json

    from longtrack.cli import main
    from longtrack.core.foundations import FOUNDATIONS, FoundationModel
    from longtrack.solvers.closed import ClosedSolver

    FOUNDATIONS.register("stiff_under_train", FoundationModel(
        "toy: a stiffer track under the train", loaded_stretch=True))
    monkeypatch.setattr(ClosedSolver, "foundations",
                        (*ClosedSolver.foundations, "stiff_under_train"))
    try:
        rows = {}
        for foundation in ("stiff_under_train", "loaded_unloaded"):
            config = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
            config["studies"] = {"mine": {
                "speed_kmh": [60, 160], "k_kN_m2": [6000], "c_Ns_m2": [9033],
                "Ls_m": [0.75], "mass": ["rails_only"], "foundation": foundation,
                "loaded_track": {"k_kN_m2": 30000}}}
            config["report"] = {"fig2": "mine"}
            prepare_config(config, SCHEMA)
            write_chunk(study_settings(config, "mine"), 0, "mine", "fingerprint",
                        tmp_path / f"{foundation}.parquet")
            rows[foundation] = pd.read_parquet(tmp_path / f"{foundation}.parquet")
        config["studies"]["mine"].update(foundation="stiff_under_train", solver="spectral")
        with pytest.raises(ConfigError, match="solver 'spectral' cannot solve the "
                                              "'stiff_under_train' foundation.*use solver: "
                                              "closed"):
            prepare_config(config, SCHEMA)
        printed = {}
        for foundation in ("stiff_under_train", "loaded_unloaded"):
            assert main(["solve", "--foundation", foundation, "--k-loaded", "3e7",
                         "--json"]) == 0
            printed[foundation] = json.loads(capsys.readouterr().out)
    finally:
        FOUNDATIONS.unregister("stiff_under_train")
    toy, twin = rows["stiff_under_train"], rows["loaded_unloaded"]
    uniform = lt.summarise_cases(lt.Cases.from_model(
        lt.Track(2.1e11, 0.015374, 120.0, 6e6, 9033.0), lt.PAPER_TRAIN, np.array([60]) / 3.6,
        lt.Imperfection(0.75, 10e-6, 1.2e9, 0.2)))
    assert np.array_equal(toy["u_total_max"], twin["u_total_max"])
    assert toy["u_total_max"].iloc[0] < 0.9 * uniform["u_total_max"][0]  # k_L = 5 k: stiffer
    assert not set(toy["case_id"]) & set(twin["case_id"])
    assert printed["stiff_under_train"]["foundation"] == "stiff_under_train"
    assert printed["stiff_under_train"]["u_total_max_m"] == printed["loaded_unloaded"][
        "u_total_max_m"]



def test_a_toy_case_parameter_is_an_axis_a_column_an_id_and_a_flag_by_registration_alone(
        tmp_path, capsys):
    """One row of PARAMETERS (core/parameters.py) and its axis key in config/schema.yaml: a
    study expands the axis (the last axis, varying fastest), its column carries the row's
    unit, its values separate the case ids, the report lists it with the failed cases in its
    config unit, and ``longtrack solve`` takes its flag."""
    import json

    import pyarrow.parquet as pq

    from longtrack.cli import main
    from longtrack.core.parameters import Parameter
    from longtrack.report.analysis import failed_cases

    schema = yaml.safe_load(SCHEMA.read_text())
    schema["$defs"]["study"]["properties"]["toy_spacing_cm"] = {
        "$ref": "#/$defs/nonnegative_axis"}
    schema_path = tmp_path / "schema.yaml"
    schema_path.write_text(yaml.safe_dump(schema, allow_unicode=True))
    PARAMETERS.register("toy_spacing", Parameter(
        "toy_spacing", "m", "toy d", "toy: a spacing", axis="toy_spacing_cm",
        config_unit="cm", to_si=0.01, cli_flag="--toy-spacing", default=0.6, shown=True))
    try:
        config = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
        config["studies"] = {"mine": {"speed_kmh": [60, 160], "k_kN_m2": [6000],
                                      "c_Ns_m2": [9033], "Ls_m": [0.75], "mass": ["rails_only"],
                                      "toy_spacing_cm": [50, 75]}}
        config["report"] = {"fig2": "mine"}
        prepare_config(config, schema_path)
        settings = study_settings(config, "mine")
        write_chunk(settings, 0, "mine", "fingerprint", tmp_path / "0.parquet")
        rows = pd.read_parquet(tmp_path / "0.parquet")
        unit = pq.read_schema(tmp_path / "0.parquet").field("toy_spacing").metadata
        rows["status"] = "resonant"  # to be listed as the report lists cases without a result
        listed = failed_cases({"mine": rows})
        printed = {}
        for flags in ([], ["--toy-spacing", "0.65"]):
            assert main(["solve", *flags, "--json"]) == 0
            printed[len(flags)] = json.loads(capsys.readouterr().out)
        with pytest.raises(SystemExit) as refused:
            main(["solve", "--toy-spacing", "-1"])
        message = capsys.readouterr().err
    finally:
        PARAMETERS.unregister("toy_spacing")
    assert list(rows["speed_kmh"]) == [60, 60, 160, 160]
    assert list(rows["toy_spacing"]) == pytest.approx([0.5, 0.75, 0.5, 0.75], rel=1e-15)
    assert unit[b"unit"] == b"m"
    assert rows["case_id"].nunique() == 4
    # the toy parameter changes no number: rows differing only in it are equal
    assert np.array_equal(rows["u_total_max"].to_numpy()[::2],
                          rows["u_total_max"].to_numpy()[1::2])
    assert list(listed["toy d [cm]"]) == pytest.approx([50, 75, 50, 75], rel=1e-15)
    assert printed[0] == printed[2]  # taken, and (a toy) it changes no number
    assert refused.value.code == 2 and "--toy-spacing" in message


def test_each_status_raises_its_own_exception_from_beside_the_table():
    """core.statuses holds the statuses' exceptions with the table: status_error gives the
    status's own class where it has one (supercritical, resonant, no_decay, each carrying its
    status), CaseStatusError for the rest, and the public names are those classes."""
    from longtrack.core.statuses import STATUS_TABLE, CaseStatusError, status_error

    own = {"supercritical": lt.SupercriticalSpeedError, "resonant": lt.ResonanceError,
           "no_decay": lt.NoDecayError}
    for name in STATUS_TABLE.names():
        if name == "ok":
            continue
        error = status_error(name, "why")
        assert type(error) is own.get(name, CaseStatusError), name
        assert error.status == name and str(error) == "why"
    assert str(status_error("supercritical")).startswith(STATUS_TABLE["supercritical"].meaning)


def test_a_toy_solvers_declared_option_is_a_flag_checked_and_refused_by_registration_alone(
        capsys):
    """A solver whose options declare one field (solvers.base.option: config key, default,
    bounds, flag, help) gets its flag on ``longtrack solve``, its default and its bound, and
    the flag is refused with any other solver, by registering the solver alone."""
    from dataclasses import dataclass

    from longtrack.cli import main
    from longtrack.solvers.base import SolverOptions, option

    @dataclass(frozen=True)
    class ScaledOptions(SolverOptions):
        scale: float = option(1.0, config=("toy", "scale_m"), flag="--toy-scale",
                              bounds=(0.5, 2.0), help="toy: the constant load's scale [m]")

        def __post_init__(self):
            self.check_declared()

    class Scaled(StaticOnly):
        name = "toy_scaled"
        Options = ScaledOptions

        def single(self, cases, load, xi, options):  # the closed form of θ₀ × scale alone
            closed = lt.SOLVERS["closed"]
            scaled = lt.Cases(**{**cases.__dict__, "theta0": cases.theta0 * options.scale,
                                 "dtheta": np.zeros(len(cases))})
            return closed.single(scaled, load, xi, closed.Options())

    lt.SOLVERS.register("toy_scaled", Scaled())
    try:
        answers = {}
        for scale in ("1", "1.5"):
            assert main(["solve", "--solver", "toy_scaled", "--toy-scale", scale,
                         "--json"]) == 0
            answers[scale] = json.loads(capsys.readouterr().out)
        with pytest.raises(SystemExit) as refused:  # as the command line is read
            main(["solve", "--solver", "toy_scaled", "--toy-scale", "3"])
        assert refused.value.code == 2
        bound = capsys.readouterr().err
        assert main(["solve", "--toy-scale", "1.5"]) == 2
        other = capsys.readouterr().err
        assert ScaledOptions.config_defaults() == {"toy": {"scale_m": 1.0}}
        assert ScaledOptions.settings_values({"toy": {"scale_m": 1.5}}) == {"scale": 1.5}
    finally:
        lt.SOLVERS.unregister("toy_scaled")
    assert answers["1.5"]["u_static_max_m"] == pytest.approx(
        1.5 * answers["1"]["u_static_max_m"], rel=1e-12)
    assert "argument --toy-scale: scale must lie in [0.5, 2] m, got 3.0" in bound
    assert "--toy-scale goes with the toy_scaled solver; the closed solver takes none of" in other
