"""Golden set: rows of every default study and points of the Fig. 1 profiles, bit for bit.

tests/golden/default_studies.json was first extracted from the tables `make report` wrote
before the registries and the parameter table replaced the hand-wired pipeline (commit
0fd93db), which was to change no number, and held it to that.  It was extracted again when
later changes moved numbers on purpose; against those first tables, only these differ:
the closed form's ``error_estimate`` (split into the displacement's and
``force_error_estimate``, whose maximum is the old value, bit for bit); the axle study's
rail-force maxima (the search now holds the float just below each axle too, the other
one-sided limit of the force's jump under a point load: up to +2.1 %; its sums over the
axles by recurrences: rounding); and the paper-method
study's rail-force maxima (its search now holds the load's edges, where the force has a kink:
≤ 2e-8) and varying part (rounding, ≤ 8e-16); ``force_error_estimate`` where it now also covers
the search for the largest tension or compression (#12: ≤ 1.7e-5 relative, or from 0 to
≤ 2.3e-9).  Added since, not changing the others: the columns N_tension_max,
N_compression_max, k_loaded, c_loaded, elastic_limit and the code checks, and the studies
loaded_unloaded, axles_phased and distributed_phased (the latter two extracted after the layers
moved into folders, #17, whose report text was checked equal to the one before), two rows
of the bilinear study (an elastic one and the slipping peak case) and small versions of the
report's other tables (RMS, cancellation map, Fig. 2 on the bilinear track, every
experiment of EXPERIMENTS), extracted by
``python tests/test_golden.py`` (#22); the slipping bilinear row's error estimates since
hold its change over the travel's second half (``travel_change``, #18), and the study runs
1000 m where it ran 500 (its creep had not settled) with a third grid for its grid estimate,
extracted again; the RMS table gained its rows under the wheel–track law and the columns
load_law, axle_force_rms and axle_force_error_estimate, and the studies the columns load_law and
contact_loss, its paper-law rows bit for bit the old ones (#19).  The bilinear study's rows were
extracted again when its varying load moved from the passage to the periodic state in the moving
frame (#20: new numbers on purpose, and the column fixed_point_residual); the Fig. 2 passages
gained the periodic state's columns (the passages' own values bit for bit), and the linear twin
only new case ids (the nonlinear method and its phases are in them); the experiment
bilinear_passages was added.  Rounding only, extracted again (``python tests/test_golden.py
fig2_paper_method``): the paper-method rows when the series' direct sum took its exponentials in
runs of √(2n+1) modes (maxima ≤ 1e-14 relative; the estimates, differences of maxima, ≤ 1.2e-5
of themselves) and the passages when their march divided once a node instead of five times
(≤ 5e-13).  The numbers
themselves are backed by the independent checks of the other tests (closed form against
eq. (10), the plain Fourier series and the paper's 4×4 systems, time-domain integration); this
file only guards against drift.
"""

import json
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml

from longtrack.studies.cancellation import study_cancellation
from longtrack.studies.fig2_bilinear import fig2_on_bilinear
from longtrack.studies.grid import profiles_table, solve_range
from longtrack.studies.irregularity import irregularity_settings, rms_table
from longtrack.studies.kinds import prepare_config
from longtrack.studies.settings import study_settings, study_size

ROOT = Path(__file__).resolve().parents[1]
GOLDEN = json.loads((Path(__file__).parent / "golden" / "default_studies.json").read_text())
CONFIG = prepare_config(yaml.safe_load((ROOT / "config" / "config.yaml").read_text()),
                        ROOT / "config" / "schema.yaml")


def _same(expected: str, actual) -> bool:
    if expected == "None":  # unknown, as pandas holds it
        return actual is None or actual is pd.NA
    if isinstance(actual, float | np.floating):
        value = float.fromhex(expected)
        return (np.isnan(value) and np.isnan(actual)) or value == actual
    return expected == str(actual)


@pytest.mark.parametrize("study", sorted(GOLDEN["studies"]))
def test_default_study_rows_are_bit_identical(study):
    settings = study_settings(CONFIG, study)
    for entry in GOLDEN["studies"][study]:
        row = solve_range(settings, entry["index"], entry["index"] + 1, study).iloc[0]
        different = {column: (float.fromhex(value) if "0x" in value else value, row[column])
                     for column, value in entry["values"].items()
                     if not _same(value, row[column])}
        assert not different, f"{study} case {entry['index']}: {different}"


def test_fig1_profiles_are_bit_identical():
    table = profiles_table(study_settings(CONFIG, "fig1"))
    for entry in GOLDEN["profiles"]["fig1"]:
        row = table.iloc[entry["index"]]
        for column, value in entry["values"].items():
            assert float.fromhex(value) == row[column], (entry["index"], column)


def _rms() -> pd.DataFrame:
    """The default RMS study at its first speed, in the D1 and short-wave bands."""
    settings = irregularity_settings(CONFIG, "rms")
    axes = {**settings["axes"], "speed_kmh": settings["axes"]["speed_kmh"][:1],
            "band": ["D1", "short"]}
    return rms_table({**settings, "axes": axes})


def _cancellation() -> pd.DataFrame:
    """A corner of the cancellation map (the rule's L_s, its first wheelbases and pivots)."""
    return study_cancellation(study_settings(CONFIG, "fig2"), 0.75, [0.5, 0.75, 1.0, 1.25],
                              [20.0, 20.5])


def _fig2_bilinear() -> pd.DataFrame:
    """The Fig. 2 peak cases on the bilinear track after a short travel on a coarse grid."""
    settings = study_settings(CONFIG, "fig2")
    summary = solve_range(settings, 0, study_size(settings), "fig2")
    return fig2_on_bilinear(summary, [40.0], float(CONFIG["resistance"]["elastic_limit_m"]),
                            1.0)


def _experiment(name: str):
    """An experiment of EXPERIMENTS on the default config, its roles' tables solved here (the
    bilinear study's by its cases alone for the linear twin, which reads nothing else of it)."""
    def build() -> pd.DataFrame:
        from longtrack.studies.experiments import EXPERIMENTS
        from longtrack.studies.grid import study_cases
        roles = {"fig1": "fig1", "fig2": "fig2", "bilinear": "bilinear"}
        tables = {}
        for role in (*EXPERIMENTS[name].roles, *EXPERIMENTS[name].optional_roles):
            settings = study_settings(CONFIG, roles[role])
            tables[role] = (study_cases(settings) if role == "bilinear" and name == "linear_twin"
                            else solve_range(settings, 0, study_size(settings), roles[role]))
        return EXPERIMENTS[name].build({**CONFIG, "roles": roles}, tables)
    return build


#: The report's tables beyond the parameter studies, each as a small version of itself, and
#: its experiments.
TABLES = {"rms": _rms, "cancellation": _cancellation, "fig2_bilinear": _fig2_bilinear,
          **{name: _experiment(name) for name in (
              "code_load_cases", "code_load_cases_bilinear", "bilinear_passages",
              "response_extent", "linear_twin")}}


def _encode(value) -> str:
    return float(value).hex() if isinstance(value, float | np.floating) else str(value)


@pytest.mark.parametrize("name", sorted(TABLES))
def test_the_reports_other_tables_are_bit_identical(name):
    table = TABLES[name]()
    expected = GOLDEN["tables"][name]
    assert list(table.columns) == list(expected[0]), name
    assert len(table) == len(expected)
    for index, (row, values) in enumerate(zip(table.to_dict("records"), expected,
                                              strict=True)):
        different = {column: (value, row[column]) for column, value in values.items()
                     if not _same(value, row[column])}
        assert not different, f"{name} row {index}: {different}"


if __name__ == "__main__":
    # Extract again the tables section, the bilinear study's two rows and the rows of every
    # study named on the command line (at their indices), after a change that moves numbers.
    import sys

    path = Path(__file__).parent / "golden" / "default_studies.json"
    golden = json.loads(path.read_text())
    indices = {"bilinear": (1, 6)}  # an elastic case and the slipping peak case
    indices |= {name: tuple(entry["index"] for entry in golden["studies"][name])
                for name in sys.argv[1:]}
    for name, rows in indices.items():
        settings = study_settings(CONFIG, name)
        kept = {entry["index"]: entry["values"] for entry in golden["studies"].get(name, [])}
        golden["studies"][name] = []
        for index in rows:
            row = solve_range(settings, index, index + 1, name).iloc[0]
            columns = kept[index] if name != "bilinear" and index in kept else row.index
            golden["studies"][name].append(
                {"index": index, "values": {column: _encode(row[column]) for column in columns}})
    golden["tables"] = {name: [{column: _encode(value) for column, value in row.items()}
                               for row in build().to_dict("records")]
                        for name, build in TABLES.items()}
    path.write_text(json.dumps(golden, indent=1) + "\n")
