"""Golden set: rows of every default study, points of the Fig. 1 profiles and small versions of
the report's other tables, each number within a tolerance rounding cannot break and a change of
the physics would.

Same machine, the numbers are bit for bit (whatever the chunking, cores, order, rerun or resume:
tests/test_workflow.py, tests/test_spectral.py and tests/test_scale.py hold that).  Across
processors they are not: NumPy dispatches its transcendental functions to the widest SIMD the
CPU has (AVX-512, AVX2, …), OpenBLAS picks a matrix kernel per CPU, Numba compiles for the
host, and each may round an operation differently by an ulp or so.  A result of n dependent
operations of condition κ then differs by about κ·n·u (u = 2⁻⁵³ ≈ 1.1·10⁻¹⁶); across an
AVX-512 and an AVX2-only machine the maxima differed by ≤ 1.3·10⁻¹³ of themselves (#30).  So
each golden number is compared within a tolerance derived per kind of column:

* a value (displacement, force, ratio, …): ≤ :data:`VALUE_RTOL` = 10⁻¹⁰ of the scale of its
  column (its largest magnitude among the golden rows of its table, so that a value near zero in
  a column of large values is held on that column's scale: its rounding is the column's);
  for a result of an iteration (a row of the periodic state, with its ``fixed_point_residual``,
  or a ``*_periodic`` column), ≤ :data:`ITERATION_FACTOR` times the tolerance its fixed point
  stops at (10⁻⁹ of max|u|: ``FIXED_POINT_TOLERANCE``), where that is larger: another machine
  may stop one step earlier or later;
* a position of a maximum (``xi_*``): a maximum is the root of the derivative, but where the crest
  is flat (f'' → 0) its position moves by w·√(2δ) for a rounding δ of the value on a crest of
  width w ≤ its column's scale: ≤ √(2·VALUE_RTOL)·scale;
* an error estimate (a relative number): a difference of two results, each moving by its value
  tolerance, or the last step of an iteration — the maxima search's last Newton change, which
  where the search ends on a kink or at rounding level comes out anywhere between 0 and its
  last step (under a few ulps of the inputs, 7.2·10⁻⁸ became 1.4·10⁻¹⁶, and 0 became
  4.6·10⁻⁶ while the maximum itself moved by less than 10⁻¹⁰): ≤ :data:`ESTIMATE_ATOL` = 10⁻⁵
  (a tenth of the default tolerance 10⁻⁴ statuses are judged against; the status is a name,
  held exactly) plus :data:`ESTIMATE_RTOL` of itself;
* integers, flags and names (statuses, step counts, case ids): exactly.

The tolerance is shown right, on this machine and machine-independently, by
``test_golden_cases_are_stable_under_rounding_and_move_under_a_physics_change``: the golden
cases solved again with every input of every case perturbed by a few ulps and the series' matrix
products in blocks of another size (what another CPU's rounding does) stay inside it, while the
track's stiffness or damping ×(1 + 10⁻⁶) moves some value of every table outside it.  `.ci/run`
runs these tests a second time with NumPy held to AVX2 and Numba compiling for Haswell.

History of the file.  tests/golden/default_studies.json was first extracted from the tables
`make report` wrote before the registries and the parameter table replaced the hand-wired
pipeline (commit 0fd93db), which was to change no number, and held it to that.  It was
extracted again when later changes moved numbers on purpose; against those first tables, only
these differ:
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
(≤ 5e-13).  The experiment response_extent was extracted again when its extent became the
crossing of the 1 % level interpolated between grid points, not the last 0.1 m grid point above
it (#30: it moved by ≤ 0.05 m, and now moves with the physics).  The periodic state's rows and
columns were extracted again when each level of its chain of resolutions below the finest took
half the lines of the one above (#31): their estimates moved on purpose (the peak row's creep
estimate 2.29 % → 2.90 %), their values by the fixed point's stopping noise only (≤ 6.6·10⁻⁹,
within the 10⁻⁸ of the rule above).  Added since (#33), not changing the others: three rows
each of the two-layer studies fig2_two_layer and map_two_layer (the one-layer studies' columns
and case ids are unchanged: a two-layer parameter is a column of two-layer tables only).  The
numbers themselves are backed by the independent
checks of the other tests (closed form against eq. (10), the plain Fourier series and the
paper's 4×4 systems, time-domain integration); this file only guards against drift.
"""

import contextlib
import dataclasses
import json
import math
import re
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml

from longtrack.core.cases import Cases
from longtrack.core.resistance import CODE_RESISTANCE, Bilinear
from longtrack.solvers import series
from longtrack.solvers.periodic import FIXED_POINT_TOLERANCE
from longtrack.studies.cancellation import study_cancellation
from longtrack.studies.fig2_bilinear import fig2_on_bilinear
from longtrack.studies.grid import profiles_table, solve_range
from longtrack.studies.irregularity import irregularity_settings, rms_table
from longtrack.studies.kinds import prepare_config
from longtrack.studies.settings import study_settings, study_size

ROOT = Path(__file__).resolve().parents[1]
GOLDEN_PATH = Path(__file__).parent / "golden" / "default_studies.json"
GOLDEN = json.loads(GOLDEN_PATH.read_text())
CONFIG = prepare_config(yaml.safe_load((ROOT / "config" / "config.yaml").read_text()),
                        ROOT / "config" / "schema.yaml")

#: A value's tolerance, relative to its column's scale: 750× the largest difference seen across
#: processors (1.3e-13), 10⁴× below what a physics change of 10⁻⁶ moves a maximum by.
VALUE_RTOL = 1e-10
#: A result of an iteration (the periodic state's fixed point on the slip): within this many
#: times the tolerance the iteration stops at, of its column's scale.
ITERATION_FACTOR = 10.0
#: An error estimate (a relative number): within this of its golden value, plus ESTIMATE_RTOL of
#: itself.
ESTIMATE_ATOL = 1e-5
ESTIMATE_RTOL = 1e-6
_ESTIMATE = re.compile(r"(estimate|error|change|fixed_point_residual)(_passage|_periodic)?$")
_POSITION = re.compile(r"^xi(_|$)")


def _decode(text: str):
    """A golden cell: a float as its hex, None as 'None', anything else as its str."""
    if text == "None":
        return None
    if "0x" in text or text in ("nan", "inf", "-inf"):
        return float.fromhex(text)
    return text


def _encode(value) -> str:
    return float(value).hex() if isinstance(value, float | np.floating) else str(value)


def column_scales(rows: list[dict[str, str]]) -> dict[str, float]:
    """Column → the largest finite magnitude of its floats among the golden *rows*."""
    scales: dict[str, float] = {}
    for row in rows:
        for column, text in row.items():
            value = _decode(text)
            if isinstance(value, float) and math.isfinite(value):
                scales[column] = max(scales.get(column, 0.0), abs(value))
    return scales


def tolerance(column: str, expected: float, scale: float, row: dict[str, str]) -> float:
    """The largest |actual − expected| rounding may make of a golden float (module docstring)."""
    iterated = "fixed_point_residual" in row or column.endswith("_periodic")
    value_rtol = max(VALUE_RTOL, ITERATION_FACTOR * FIXED_POINT_TOLERANCE) if iterated \
        else VALUE_RTOL
    if _POSITION.search(column):
        return math.sqrt(2 * value_rtol) * scale
    if _ESTIMATE.search(column):
        return ESTIMATE_ATOL + ESTIMATE_RTOL * abs(expected)
    return value_rtol * scale


def ratios(expected_rows: list[dict[str, str]], actual_rows: list[dict]) -> list[tuple]:
    """(row, column, expected, actual, |difference| / tolerance) of every cell: a cell is within
    its tolerance where the ratio is ≤ 1 (anything but a float: 0 if equal, else inf)."""
    scales = column_scales(expected_rows)
    out = []
    for index, (expected_row, actual_row) in enumerate(zip(expected_rows, actual_rows,
                                                           strict=True)):
        for column, text in expected_row.items():
            expected, actual = _decode(text), actual_row[column]
            if isinstance(expected, float) and isinstance(actual, float | np.floating):
                if math.isnan(expected) or math.isnan(actual):
                    ratio = 0.0 if math.isnan(expected) and math.isnan(actual) else math.inf
                else:
                    allowed = tolerance(column, expected, scales.get(column, 0.0), expected_row)
                    error = abs(float(actual) - expected)
                    ratio = error / allowed if allowed > 0 else (0.0 if error == 0 else math.inf)
            elif expected is None:
                ratio = 0.0 if actual is None or actual is pd.NA else math.inf
            else:
                ratio = 0.0 if str(expected) == str(actual) else math.inf
            out.append((index, column, expected, actual, ratio))
    return out


def _study(name: str):
    def build() -> list[dict]:
        settings = study_settings(CONFIG, name)
        return [solve_range(settings, entry["index"], entry["index"] + 1, name).iloc[0].to_dict()
                for entry in GOLDEN["studies"][name]]
    return build


def _fig1_profiles() -> list[dict]:
    table = profiles_table(study_settings(CONFIG, "fig1"))
    return [table.iloc[entry["index"]].to_dict() for entry in GOLDEN["profiles"]["fig1"]]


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
    """The Fig. 2 peak cases on the bilinear track after a short travel on a coarse grid, their
    periodic states on 32 phases (half the default's time)."""
    settings = study_settings(CONFIG, "fig2")
    summary = solve_range(settings, 0, study_size(settings), "fig2")
    return fig2_on_bilinear(summary, [40.0], float(CONFIG["resistance"]["elastic_limit_m"]),
                            1.0, phases=32)


def _experiment(name: str):
    """An experiment of EXPERIMENTS on the default config, its roles' tables solved here: the
    bilinear study's by its golden rows (its elastic row and its slipping peak: the rows the
    passages beside it pick) or, for the linear twin, which reads nothing else of it, by its
    cases alone."""
    def build() -> pd.DataFrame:
        from longtrack.studies.experiments import EXPERIMENTS
        from longtrack.studies.grid import study_cases
        roles = {"fig1": "fig1", "fig2": "fig2", "bilinear": "bilinear"}
        tables = {}
        for role in (*EXPERIMENTS[name].roles, *EXPERIMENTS[name].optional_roles):
            settings = study_settings(CONFIG, roles[role])
            if role == "bilinear" and name == "linear_twin":
                tables[role] = study_cases(settings)
            elif role == "bilinear":
                tables[role] = pd.concat([solve_range(settings, entry["index"],
                                                      entry["index"] + 1, role)
                                          for entry in GOLDEN["studies"]["bilinear"]],
                                         ignore_index=True)
            else:
                tables[role] = solve_range(settings, 0, study_size(settings), roles[role])
        return EXPERIMENTS[name].build({**CONFIG, "roles": roles}, tables)
    return build


#: The report's tables beyond the parameter studies, each as a small version of itself, and
#: its experiments.
TABLES = {"rms": _rms, "cancellation": _cancellation, "fig2_bilinear": _fig2_bilinear,
          **{name: _experiment(name) for name in (
              "code_load_cases", "code_load_cases_bilinear", "bilinear_passages",
              "response_extent", "linear_twin")}}


def _records(table) -> list[dict]:
    return table if isinstance(table, list) else table.to_dict("records")


#: Every golden table: name → (its expected rows, a function solving its actual rows).
GOLDEN_TABLES = {
    **{f"studies.{name}": (entries, _study(name))
       for name, entries in GOLDEN["studies"].items()},
    "profiles.fig1": (GOLDEN["profiles"]["fig1"], _fig1_profiles),
    **{f"tables.{name}": (GOLDEN["tables"][name], build) for name, build in TABLES.items()},
}


def _expected(name: str) -> list[dict[str, str]]:
    rows = GOLDEN_TABLES[name][0]
    return [row["values"] if "values" in row else row for row in rows]


@pytest.mark.parametrize("name", sorted(GOLDEN_TABLES))
def test_golden_tables_within_their_rounding_tolerance(name):
    expected, build = _expected(name), GOLDEN_TABLES[name][1]
    actual = _records(build())
    if name.startswith("tables."):
        assert list(actual[0]) == list(expected[0]), name
    assert len(actual) == len(expected), name
    outside = [cell for cell in ratios(expected, actual) if cell[-1] > 1]
    assert not outside, f"{name}: {outside[:5]}"


#: The inputs that fix a discretisation: the grids of the periodic state and the passages are
#: counted from them by ceil() (points per L_s, the train's length, the travel), which every IEEE
#: machine rounds alike (division and multiplication are correctly rounded everywhere); an ulp of
#: them may add a grid point and move a result by its discretisation error, not by rounding.
GEOMETRY = ("speed", "half_length", "imperfection_wavenumber")
#: Every other float field of every case ×(1 + j·2⁻⁵²), j a few ulps, a different j per field.
_ULPS = {field.name: (-3, 2, -1, 4, -2, 3, 1, -4, 2, -3, 1, -2, 3, -1)[i % 14]
         for i, field in enumerate(dataclasses.fields(Cases)) if field.name not in GEOMETRY}


@dataclasses.dataclass(frozen=True)
class Perturbation:
    """Factors on the fields of every Cases and every Bilinear resistance built while it is in
    force, and the series' matrix-product block (points)."""

    cases: dict
    law: dict = dataclasses.field(default_factory=dict)
    points_per_product: int = series._POINTS_PER_PRODUCT


@contextlib.contextmanager
def perturbed(change: Perturbation):
    """Every Cases and Bilinear built inside the block with *change*'s factors on its fields."""
    originals = {Cases: Cases.__post_init__, Bilinear: Bilinear.__post_init__}

    def scaled(kind, factors):
        def post_init(self):
            originals[kind](self)
            for name, factor in factors.items():
                object.__setattr__(self, name, getattr(self, name) * factor)
        return post_init

    block, code = series._POINTS_PER_PRODUCT, dict(CODE_RESISTANCE)
    Cases.__post_init__ = scaled(Cases, change.cases)
    Bilinear.__post_init__ = scaled(Bilinear, change.law)
    series._POINTS_PER_PRODUCT = change.points_per_product
    # The code's resistances were built at import: built again, in place, under the change.
    CODE_RESISTANCE.update({name: dataclasses.replace(law) for name, law in code.items()})
    try:
        yield
    finally:
        Cases.__post_init__, Bilinear.__post_init__ = originals[Cases], originals[Bilinear]
        series._POINTS_PER_PRODUCT = block
        CODE_RESISTANCE.update(code)


_ULP = 2.0 ** -52
#: What another CPU's rounding does: every input off by a few ulps, the series' sums blocked
#: otherwise (BLAS rounds by the matrix's shape).
ROUNDING = Perturbation(cases={name: 1 + j * _ULP for name, j in _ULPS.items()},
                        law={"plastic_resistance": 1 + 2 * _ULP, "elastic_limit": 1 - 3 * _ULP},
                        points_per_product=8)
#: Changes of the physics every table must notice: the track's stiffness (and the slope of the
#: bilinear law, at the same u₀), or its damping, ×(1 + 10⁻⁶).
STIFFER = Perturbation(cases={"foundation_stiffness": 1 + 1e-6, "loaded_stiffness": 1 + 1e-6},
                       law={"plastic_resistance": 1 + 1e-6})
MORE_DAMPED = Perturbation(cases={"foundation_damping": 1 + 1e-6, "loaded_damping": 1 + 1e-6})
#: Tables none of whose numbers depend on damping: the undamped critical-speed study (c = 0),
#: and the code's load cases on the bilinear track, which take the paper's damping constant.
UNDAMPED = ("studies.critical_speed", "tables.code_load_cases_bilinear")


def largest_ratio(name: str) -> tuple:
    """The cell of golden table *name*, solved now, farthest outside (or nearest) its tolerance."""
    expected, build = _expected(name), GOLDEN_TABLES[name][1]
    return max(ratios(expected, _records(build())), key=lambda cell: cell[-1])


@pytest.mark.parametrize("name", sorted(GOLDEN_TABLES))
def test_golden_cases_are_stable_under_rounding_and_move_under_a_physics_change(name):
    """The tolerance is neither too tight nor too loose, whatever the machine: a few ulps on
    every input and another blocking of the series' sums stay inside it; the stiffness or the
    damping ×(1 + 10⁻⁶) moves some golden value of the table outside it."""
    with perturbed(ROUNDING):
        cell = largest_ratio(name)
    assert cell[-1] <= 1, f"{name}: rounding moved {cell[1]} of row {cell[0]} past its tolerance"
    changes = (STIFFER,) if name in UNDAMPED else (STIFFER, MORE_DAMPED)
    for change in changes:
        with perturbed(change):
            cell = largest_ratio(name)
        assert cell[-1] > 1, f"{name}: {change} moved nothing past its tolerance"


if __name__ == "__main__":
    # python tests/test_golden.py --measure [table …]: each table's largest ratio (difference
    # over tolerance) as solved now, under the rounding perturbation and under the two physics
    # changes.  Any other arguments: extract again the tables section, the bilinear study's two
    # rows and the rows of every study named (at their indices), after a change that moves numbers.
    import sys

    if sys.argv[1:2] == ["--measure"]:
        for name in sys.argv[2:] or sorted(GOLDEN_TABLES):
            print(name, "now", largest_ratio(name), flush=True)
            for label, change in (("rounding", ROUNDING), ("stiffer", STIFFER),
                                  ("damped", MORE_DAMPED)):
                with perturbed(change):
                    print(name, label, largest_ratio(name), flush=True)
        sys.exit()
    golden = json.loads(GOLDEN_PATH.read_text())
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
    GOLDEN_PATH.write_text(json.dumps(golden, indent=1) + "\n")
