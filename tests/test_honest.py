"""Nothing wrong is ever marked ok: honest statuses, every estimate a column, verified chunks,
bounded work, and every config mistake caught before any job in one short message."""

import copy
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pyarrow.parquet as pq
import pytest
import yaml

import longtrack as lt
import longtrack.core.model as model
import longtrack.solvers.series as series
from longtrack.cli import main
from longtrack.core.cases import Cases
from longtrack.solvers.spectral import ESTIMATES
from longtrack.studies.config import ConfigError
from longtrack.studies.grid import profiles_table, solve_range, study_columns
from longtrack.studies.kinds import prepare_config
from longtrack.studies.settings import study_settings
from longtrack.studies.tables import (
    StaleChunks,
    chunk_problem,
    merge_study,
    write_chunk,
    write_parquet,
    write_study,
)

ROOT = Path(__file__).resolve().parents[1]
SCHEMA = ROOT / "config" / "schema.yaml"
BASE = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
UNDAMPED = lt.Track(2.1e11, 0.015374, 653.3, 6e6, 0.0)


def _config(**studies):
    config = copy.deepcopy(BASE)
    config["studies"] = studies
    return prepare_config(config, SCHEMA)


ONE = {"speed_kmh": [60], "k_kN_m2": [6000], "c_Ns_m2": [9033], "Ls_m": [0.5, 0.75, 1.0],
       "mass": ["rails_only", "rails_and_sleepers"]}


# --- statuses --------------------------------------------------------------------------------

def test_paper_solver_refuses_undamped_radiation_like_the_spectral_solver(capsys):
    # ω = 2π·(60/3.6)/0.75 = 139.6 rad/s > ω_c ≈ ω₀ = √(6e6/653.3) = 95.8 rad/s: it radiates.
    cases = Cases.from_model(UNDAMPED, lt.PAPER_TRAIN, 60 / 3.6, lt.PAPER_IMPERFECTION)
    for solver in ("paper", "spectral"):
        summary = lt.summarise_cases(cases, solver,
                                     discretisation=lt.PAPER_DISCRETISATION)
        assert list(summary["status"]) == ["no_decay"] and np.isnan(summary["u_total_max"][0])
    assert main(["solve", "--solver", "paper", "--c", "0"]) == 12  # the status no_decay
    assert "never decay" in capsys.readouterr().err


@pytest.mark.parametrize("load", [lt.UniformLoad(), lt.AxleLoads()], ids=["uniform", "axles"])
def test_spectral_rail_force_meets_the_tolerance(load):
    """Closed form (exact) against the automatic spectral solver at its default 1e-4, over
    the Fig. 2 conditions: every maximum, the rail force included, within the tolerance, and
    the estimates say so (before, the rail force was 0.2-5 % off and still 'ok')."""
    speed = 60 / 3.6
    cases = Cases.from_model(lt.PAPER_TRACK, lt.PAPER_TRAIN, speed,
                             omega=model.load_frequency(speed, np.array([0.3, 0.75, 1.2])),
                             dtheta=4800.0)
    exact = lt.summarise_cases(cases, load=load)
    spectral = lt.summarise_cases(cases, "spectral", load=load)
    assert list(spectral["status"]) == ["ok"] * 3
    for name in ("u_total_max", "u_dyn_amp_max", "N_static_max", "N_total_max"):
        assert np.all(np.abs(spectral[name] / exact[name] - 1) <= 1e-4), name
    assert np.all(spectral["force_error_estimate"] <= 1e-4)


def test_jumps_in_closed_form_and_the_smooth_rest_by_series_add_up():
    """A trapezoid over the train (jumps at the ends, a kink in the middle) is half a uniform
    load plus half a tent, which has no jump and whose series converges fast: the automatic
    spectral profile and rail force equal that independent sum."""
    half = lt.PAPER_TRAIN.half_length
    trapezoid = lt.SampledLoad((-half, 0.0, half), (0.5, 1.5, 0.5))
    tent = lt.SampledLoad((-half, 0.0, half), (0.0, 1.0, 0.0))
    xi = np.linspace(-400, 400, 801)
    common = dict(speed=60 / 3.6, imperfection=lt.Imperfection(0.6, 10e-6, 1.2e9, 0.2), xi=xi)
    whole = lt.solve(lt.PAPER_TRACK, lt.PAPER_TRAIN, load=trapezoid, solver="spectral",
                     tolerance=1e-6, **common)
    uniform = lt.solve(lt.PAPER_TRACK, lt.PAPER_TRAIN, **common)
    smooth = lt.solve(lt.PAPER_TRACK, lt.PAPER_TRAIN, load=tent, solver="spectral",
                      discretisation=lt.Discretisation(6000.0, 2**14), **common)
    for part in ("u_static", "u_dynamic", "normal_force_static", "normal_force_dynamic"):
        expected = 0.5 * getattr(uniform, part) + 0.5 * getattr(smooth, part)
        scale = np.max(np.abs(expected))
        assert np.max(np.abs(getattr(whole, part) - expected)) <= 1e-5 * scale, part


def test_a_fixed_discretisation_is_ok_only_within_its_error_bound():
    cases = Cases.from_model(lt.PAPER_TRACK, lt.PAPER_TRAIN, 60 / 3.6, lt.PAPER_IMPERFECTION)
    coarse = lt.summarise_cases(cases, "spectral", discretisation=lt.Discretisation(1e6, 1))
    assert list(coarse["status"]) == ["error_above_bound"]
    assert np.isnan(coarse["u_total_max"][0]) and not coarse["error_estimate"][0] <= 0.1
    paper = lt.summarise_cases(cases, "paper")  # the paper's own λ = 780 m, n = 1000
    assert list(paper["status"]) == ["ok"]
    assert 0 < paper["error_estimate"][0] < 0.1 and 0 < paper["force_error_estimate"][0] < 0.1
    strict = lt.summarise_cases(cases, "paper", options=lt.PaperOptions(error_bound=1e-3))
    assert list(strict["status"]) == ["error_above_bound"]


def test_every_estimate_of_a_solver_is_a_column_of_its_table():
    config = _config(closed=ONE, spectral={**ONE, "solver": "spectral"},
                     paper_mode={**ONE, "solver": "spectral", "spectral_paper_mode": True})
    for name, expected in (("closed", {"error_estimate", "force_error_estimate"}),
                           ("spectral", set(ESTIMATES)), ("paper_mode", set(ESTIMATES))):
        settings = study_settings(config, name)
        table = solve_range(settings, 0, 6, name)
        assert expected <= set(table.columns) and list(table.columns) == study_columns(settings)
        assert table.loc[table["status"] == "ok", sorted(expected)].notna().all().all()


def test_solve_takes_one_case_or_says_so():
    with pytest.raises(ValueError, match="one case.*summarise_cases"):
        lt.solve(lt.PAPER_TRACK, lt.PAPER_TRAIN, np.array([10.0, 5000.0]),
                 lt.PAPER_IMPERFECTION)


def test_profiles_of_a_case_without_a_steady_state_are_a_status_row():
    config = _config(p={"speed_kmh": [60, 30000], "k_kN_m2": [6000], "c_Ns_m2": [9033],
                        "Ls_m": [0.75], "mass": ["rails_only"], "profiles": True,
                        "profile_xi_m": {"start": -10, "stop": 10, "num": 5}})
    table = profiles_table(study_settings(config, "p"))
    assert list(table["status"]) == ["ok"] * 5 + ["supercritical"]
    assert table.iloc[-1][["xi", "u_static"]].isna().all()


# --- bounded work ----------------------------------------------------------------------------

def _adversarial() -> Cases:
    """v a hair below v_cr, L_s = 1e-7 m, k = 1e21 N/m², E·A near overflow."""
    base = dict(speed=60 / 3.6, youngs_modulus=2.1e11, rail_area=0.015374,
                mass_per_length=653.3, foundation_stiffness=6e6, foundation_damping=9033.0,
                half_length=92.5, theta0=4844.0, dtheta=4800.0, omega=139.6)
    changes = [{"speed": lt.PAPER_TRACK.critical_speed * (1 - 1e-12)},
               {"omega": 2 * np.pi * (60 / 3.6) / 1e-7}, {"foundation_stiffness": 1e21},
               {"youngs_modulus": 1e300}]
    return Cases(**{key: np.array([{**base, **change}[key] for change in changes])
                    for key in base})


def test_cases_beyond_the_work_caps_are_unresolved_not_a_memory_error():
    closed = lt.summarise_cases(_adversarial())
    assert list(closed["status"][:3]) == ["unresolved"] * 3
    spectral = lt.summarise_cases(_adversarial(), "spectral")
    assert list(spectral["status"][:3]) == ["unresolved"] * 3
    for summary in (closed, spectral):
        ok = summary["status"] == "ok"
        assert np.all(np.isfinite(summary["u_total_max"][ok]))


def test_every_solver_stays_within_the_jobs_declared_memory():
    """The adversarial cases through each solver under an address-space limit of the
    solve_chunk rule's mem_mb (1000 MB) above what the imports take."""
    code = f"""
import resource, sys
sys.path.insert(0, {str(Path(__file__).parent)!r})
import numpy as np, longtrack as lt
from test_honest import _adversarial
used = int(open('/proc/self/statm').read().split()[0]) * resource.getpagesize()
limit = used + 1000 * 2**20
resource.setrlimit(resource.RLIMIT_AS, (limit, limit))
for solver in ('closed', 'spectral', 'paper'):
    summary = lt.summarise_cases(_adversarial(), solver)
    print(solver, ' '.join(summary['status']))
"""
    process = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                             timeout=300)
    assert process.returncode == 0, process.stderr[-2000:]
    assert "MemoryError" not in process.stderr
    assert len(process.stdout.splitlines()) == 3


# --- chunks ----------------------------------------------------------------------------------

def _chunks(tmp_path, settings, name="s"):
    paths = [tmp_path / f"{i}.parquet" for i in range(3)]
    for index, path in enumerate(paths):
        write_chunk(settings, index, name, "fingerprint", path)
    return paths


def test_merge_refuses_and_removes_a_copied_truncated_or_stale_chunk(tmp_path):
    """The merge only verifies: chunks it cannot trust are named, removed and not merged (no
    summary); solved again (as their own jobs would), the merge gives the same numbers."""
    settings = study_settings(_config(s={**ONE, "chunk_size": 2}), "s")
    paths = _chunks(tmp_path, settings)
    merge_study(settings, "s", "fingerprint", paths, tmp_path / "good.parquet")
    good = pd.read_parquet(tmp_path / "good.parquet")
    assert len(good) == 6 and good["case_id"].is_unique
    paths[1].write_bytes(paths[0].read_bytes())                       # a copy over another
    paths[2].write_bytes(paths[2].read_bytes()[:200])                 # truncated
    write_chunk(settings, 0, "s", "another config", paths[0])         # stale
    problems = [chunk_problem(settings, i, "s", "fingerprint", p) for i, p in enumerate(paths)]
    assert "config_sha256 'another config'" in problems[0]
    assert "chunk 0 (expected 1)" in problems[1]
    assert problems[2].startswith("unreadable")
    with pytest.raises(StaleChunks, match=r"study s: 3 chunk file\(s\) cannot be merged, "
                                          r"removed; run again.*chunk 0 .*another config.*"
                                          r"chunk 1 .*chunk 2 .*unreadable"):
        merge_study(settings, "s", "fingerprint", paths, tmp_path / "again.parquet")
    assert not any(path.exists() for path in paths)
    assert not (tmp_path / "again.parquet").exists()
    for index, path in enumerate(paths):
        write_chunk(settings, index, "s", "fingerprint", path)
    merge_study(settings, "s", "fingerprint", paths, tmp_path / "again.parquet")
    again = pd.read_parquet(tmp_path / "again.parquet")
    numeric = [c for c in good.columns if c not in ("solver", "status", "mass_variant")]
    assert np.array_equal(good[numeric].to_numpy(), again[numeric].to_numpy())


def test_a_study_of_one_chunk_is_written_as_merging_its_chunk_would(tmp_path):
    """Rule solve_study's summary equals rule solve_chunk's chunk merged by merge_chunks: every
    value bit for bit, the same metadata but the solve time; a study of several chunks is
    refused (it is solved in chunks and merged)."""
    settings = study_settings(_config(s={**ONE, "chunk_size": 6}), "s")
    write_study(settings, "s", "fingerprint", tmp_path / "direct.parquet")
    write_chunk(settings, 0, "s", "fingerprint", tmp_path / "0.parquet")
    merge_study(settings, "s", "fingerprint", [tmp_path / "0.parquet"], tmp_path / "merged.parquet")
    direct, merged = (pq.read_table(tmp_path / name) for name in ("direct.parquet",
                                                                 "merged.parquet"))
    assert direct.num_rows == 6 and direct.to_pandas().equals(merged.to_pandas())
    assert direct.schema.remove_metadata() == merged.schema.remove_metadata()
    assert [field.metadata for field in direct.schema] == [field.metadata
                                                          for field in merged.schema]
    metadata = [{key: value for key, value in table.schema.metadata.items()
                 if key != b"longtrack.solve_seconds"} for table in (direct, merged)]
    assert metadata[0] == metadata[1]
    assert json.loads(metadata[0][b"longtrack.chunks"]) == 1
    several = study_settings(_config(s={**ONE, "chunk_size": 2}), "s")
    with pytest.raises(ConfigError, match="studies.s: 3 chunks"):
        write_study(several, "s", "fingerprint", tmp_path / "refused.parquet")
    assert not (tmp_path / "refused.parquet").exists()


def test_merge_streams_row_groups_and_keeps_the_units(tmp_path, monkeypatch):
    import longtrack.studies.tables as tables
    monkeypatch.setattr(tables, "ROW_GROUP_ROWS", 4)
    settings = study_settings(_config(s={**ONE, "chunk_size": 3}), "s")
    paths = [tmp_path / f"{i}.parquet" for i in range(2)]
    for index, path in enumerate(paths):
        write_chunk(settings, index, "s", "f", path)
    merge_study(settings, "s", "f", paths, tmp_path / "summary.parquet")
    meta = pq.ParquetFile(tmp_path / "summary.parquet").metadata
    assert [meta.row_group(i).num_rows for i in range(meta.num_row_groups)] == [4, 2]
    schema = pq.read_schema(tmp_path / "summary.parquet")
    assert schema.field("N_total_max").metadata[b"unit"] == b"N"
    assert json.loads(schema.metadata[b"longtrack.cases"]) == 6


def test_a_killed_writes_leftovers_are_removed_by_the_next_write(tmp_path):
    target = tmp_path / "t.parquet"
    leftover = tmp_path / ".t.parquet.abc123.tmp"
    leftover.write_bytes(b"half a file")
    write_parquet(pd.DataFrame({"x": [1.0]}), target, {"x": "m"})
    assert not leftover.exists() and target.exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["t.parquet"]


# --- config mistakes -------------------------------------------------------------------------

STUDY = "{speed_kmh: [60], k_kN_m2: [6000], c_Ns_m2: [9033], Ls_m: [0.75], mass: [rails_only]}"
MISTAKES = [
    ("nan", "track: {E_Pa: .nan}", "track.E_Pa: must be a finite number, got nan"),
    ("inf in an axis", f"studies: {{s: {STUDY.replace('[6000]', '[.inf]')}}}",
     "studies.s.k_kN_m2.0: must be a finite number, got inf"),
    ("overflow of a derived quantity", "track: {E_Pa: 1.0e+308, A_m2: 10.0}",
     "E·A overflows"),
    ("number read as text", "track: {E_Pa: 2.1e11}",
     "track.E_Pa: YAML reads '2.1e11' as text, not a number; write 2.1e+11"),
    ("integer with a decimal point", "chunk_size: 2.0",
     "chunk_size: must be a whole number written without a decimal point, got 2.0"),
    ("boolean as a name", f"studies: {{on: {STUDY}}}",
     "studies: the key True is a boolean to YAML, not a name"),
    ("number as a name", f"studies: {{123: {STUDY}}}",
     "studies: the key 123 is a number to YAML"),
    ("reserved name", f"studies: {{figures: {STUDY}}}",
     "studies.figures: a study may not be named 'figures'"),
    ("long name", f"studies: {{{'a' * 70}: {STUDY}}}", "with more than 64 characters"),
    ("repeated axis value", f"studies: {{s: {STUDY.replace('[60]', '[60, 60]')}}}",
     "studies.s.speed_kmh: lists a value more than once"),
    ("study beyond int64", "studies: {s: {speed_kmh: {start: 1, stop: 2, num: 100000}, "
     "k_kN_m2: {start: 1, stop: 2, num: 100000}, c_Ns_m2: {start: 1, stop: 2, num: 100000}, "
     "Ls_m: {start: 1, stop: 2, num: 100000}, mass: [rails_only]}}",
     "studies.s: 100,000,000,000,000,000,000 cases is more than max_cases"),
    ("profile grid beyond its cap", "studies: {s: {speed_kmh: [60, 120], k_kN_m2: [6000], "
     "c_Ns_m2: [9033], Ls_m: [0.75], mass: [rails_only], profiles: true, "
     "profile_xi_m: {start: 0, stop: 1, num: 6000000}}}",
     "studies.s.profile_xi_m: 2 cases × 6,000,000 points is more than max_profile_points"),
    ("profile axis beyond what is built", "studies: {s: {speed_kmh: [60], k_kN_m2: [6000], "
     "c_Ns_m2: [9033], Ls_m: [0.75], mass: [rails_only], profiles: true, "
     "profile_xi_m: {start: 0, stop: 1, num: 20000000}}}",
     "studies.s.profile_xi_m: 20,000,000 values is more than 10,000,000 on one axis"),
    ("oneOf in words", f"studies: {{s: {STUDY.replace('[0.75]', '{start: 1, stop: 2}')}}}",
     "studies.s.Ls_m: got {'start': 1, 'stop': 2}; allowed: {start, stop, num}"),
]


@pytest.mark.parametrize("what, text, message", MISTAKES, ids=[m[0] for m in MISTAKES])
def test_config_mistakes_give_one_short_message(what, text, message):
    config = copy.deepcopy(BASE)
    config.update(yaml.safe_load(text))
    with pytest.raises(ConfigError) as error:
        prepare_config(config, SCHEMA)
    assert message in str(error.value)
    assert len(str(error.value).splitlines()) == 1 and len(str(error.value)) < 300


def test_snakemake_says_an_unknown_key_in_a_few_lines(tmp_path):
    config = copy.deepcopy(BASE)
    config["studies"]["fig2"]["speeed_kmh"] = [60]
    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump(config))
    process = subprocess.run([sys.executable, "-m", "snakemake", "-n", "--cores", "1",
                              "--configfile", str(path)], cwd=ROOT, capture_output=True,
                             text=True)
    output = process.stdout + process.stderr
    assert process.returncode != 0 and "'speeed_kmh' was unexpected" in output
    assert "studies.fig2" in output and len(output.splitlines()) <= 10
    assert "Building DAG" not in output


def test_contradictory_command_line_flags_are_an_error(capsys):
    assert main(["solve", "--paper-mode", "--solver", "closed"]) == 2
    assert "--paper-mode" in capsys.readouterr().err


def test_the_schemas_tolerance_limit_is_the_command_lines():
    from longtrack.core.solution import MAX_TOLERANCE
    limits = yaml.safe_load(SCHEMA.read_text())
    assert limits["$defs"]["tolerance"]["exclusiveMaximum"] == MAX_TOLERANCE


def test_the_schemas_mode_limit_is_the_solvers():
    limits = yaml.safe_load(SCHEMA.read_text())
    assert limits["$defs"]["paper_mode"]["properties"]["modes"]["maximum"] \
        == series.MAX_MODES
