"""The code's bilinear resistance law (UIC 774-3) and its load cases and stress limits."""

from pathlib import Path

import numpy as np
import pytest

from longtrack.core.resistance import (
    CODE_LOAD_CASES,
    CODE_RESISTANCE,
    Bilinear,
    return_mapping,
    stress_utilisation,
)


def _cycle(law, path, steps=600):
    """Drive one material point along the displacements *path* [m] (piecewise linear)."""
    u = np.concatenate([np.linspace(a, b, steps) for a, b in zip(path[:-1], path[1:],
                                                                  strict=True)])
    slip, forces = 0.0, []
    for value in u:
        force, slip = return_mapping(value, slip, law.stiffness, law.plastic_resistance)
        forces.append(float(force))
    return u, np.array(forces), slip


def test_hysteresis_cycle_of_the_moderate_unloaded_track():
    """0 → 3 → −3 → 1.8 mm with u₀ = 2 mm and 12 kN/m: plateaus at ±12 kN/m, unloading on the
    initial slope 6000 kN/m², and the slip left at the end as the geometry says by hand."""
    law = CODE_RESISTANCE["ballast_unloaded_moderate"]
    assert law.stiffness == pytest.approx(12e3 / 0.002)
    u, r, slip = _cycle(law, [0.0, 0.003, -0.003, 0.0018])
    # Loading: elastic to 2 mm, then the plateau.
    first = slice(0, 600)
    elastic = np.abs(u[first]) < 0.002 - 1e-9
    assert np.allclose(r[first][elastic], law.stiffness * u[first][elastic], rtol=1e-12)
    assert np.allclose(r[first][u[first] > 0.002 + 1e-9], 12e3, rtol=1e-12)
    # Unloading from 3 mm (slip 1 mm): the initial slope until −12 kN/m at u = −1 mm.
    back = slice(600, 1200)
    unloading = u[back] > -0.001 + 1e-9
    assert np.allclose(r[back][unloading], law.stiffness * (u[back][unloading] - 0.001),
                       rtol=1e-9, atol=1e-6)
    assert np.allclose(r[back][u[back] < -0.001 - 1e-9], -12e3, rtol=1e-12)
    # Reloading from −3 mm (slip −1 mm): elastic up to u = 1 mm, plateau to 1.8 mm.
    again = slice(1200, 1800)
    assert np.allclose(r[again][u[again] < 0.001 - 1e-9],
                       law.stiffness * (u[again][u[again] < 0.001 - 1e-9] + 0.001),
                       rtol=1e-9, atol=1e-6)
    assert r[-1] == pytest.approx(12e3) and slip == pytest.approx(0.0018 - 0.002)
    assert np.max(np.abs(r)) <= 12e3 * (1 + 1e-12)


def test_one_step_from_rest_by_hand():
    law = Bilinear(60e3)
    steps = [return_mapping(u, 0.0, law.stiffness, law.plastic_resistance)
             for u in (0.0005, -0.0019, 0.0025, -0.004)]
    assert np.allclose(steps, [(15e3, 0.0), (-57e3, 0.0), (60e3, 0.0005), (-60e3, -0.002)],
                       rtol=1e-12, atol=0)


def test_cyclic_reverse_slip_dissipates_the_hand_derived_energy():
    """Cycling ±3 mm on u₀ = 2 mm: from the second half-cycle on, the slip swings between
    +1 and −1 mm and each full cycle dissipates r_max·4 mm (the loop's area: the plateaus
    ±r_max over a slip travel of 2 × 2 mm), the same every cycle (no ratchet)."""
    law = CODE_RESISTANCE["ballast_unloaded_moderate"]  # 12 kN/m
    path = [0.0, 0.003] + [-0.003, 0.003] * 3
    u, r, slip = _cycle(law, path, steps=4000)
    cycles = [slice(4000 + 8000 * n, 12000 + 8000 * n) for n in range(3)]
    for cycle in cycles:
        energy = np.sum(0.5 * (r[cycle][1:] + r[cycle][:-1]) * np.diff(u[cycle]))
        assert energy == pytest.approx(12e3 * 0.004, rel=1e-6)  # ∮ r du [J/m], loop up then down
    assert slip == pytest.approx(0.001, rel=1e-9)


def test_loaded_and_unloaded_plateaus_by_hand():
    """The train's stretch slips at 60 kN/m (k_L = 30,000 kN/m²), then the train leaves and the
    same point has 20 kN/m (k = 10,000 kN/m²) with the slip it carried (the time domain blends
    the two by the part of a cell under the train): a hand-derived history."""
    loaded, unloaded = CODE_RESISTANCE["ballast_loaded"], CODE_RESISTANCE["ballast_unloaded"]
    slip = 0.0
    history = [(loaded, 0.001, 30e3, 0.0), (loaded, 0.004, 60e3, 0.002),
               (unloaded, 0.004, 20e3, 0.002), (unloaded, 0.003, 10e3, 0.002),
               (unloaded, 0.0, -20e3, 0.002), (unloaded, -0.001, -20e3, 0.001),
               (loaded, 0.0, -30e3, 0.001), (loaded, 0.004, 60e3, 0.002)]
    for law, u, force, carried in history:
        r, slip = return_mapping(u, slip, law.stiffness, law.plastic_resistance)
        assert (r, slip) == (pytest.approx(force, rel=1e-12), pytest.approx(carried, rel=1e-12))


def test_bad_resistance_is_refused():
    with pytest.raises(ValueError, match="elastic_limit must be a finite number > 0"):
        Bilinear(20e3, elastic_limit=0.0)


def test_code_load_cases_and_stress_limits():
    """Braking 20 kN/m capped at 6000 kN acts on 300 m at most; traction 33 kN/m at 1000 kN
    on 30.3 m; σ = N/A against 72 (compression) and 92 N/mm² (tension)."""
    assert CODE_LOAD_CASES["braking"].loaded_length(400.0) == pytest.approx(300.0)
    assert CODE_LOAD_CASES["braking"].loaded_length(185.0) == pytest.approx(185.0)
    assert CODE_LOAD_CASES["traction"].loaded_length(185.0) == pytest.approx(1000 / 33)
    assert CODE_LOAD_CASES["braking_sw2"].loaded_length(185.0) == pytest.approx(185.0)
    area = 7687e-6
    assert stress_utilisation(72e6 * area, 0.0, area) == pytest.approx(1.0)
    assert stress_utilisation(0.0, 92e6 * area, area) == pytest.approx(1.0)
    assert stress_utilisation(36e6 * area, 92e6 * area, area) == pytest.approx(1.0)


def test_tension_and_compression_maxima_by_brute_force():
    """The solver's largest tension and compression against a dense evaluation of
    N₀ ± |EA U'| over the train (independent of its search and Newton steps); the larger of the
    two is max|N|."""
    import longtrack as lt
    for speed, length in ((60 / 3.6, 0.75), (200 / 3.6, 1.1)):
        case = lt.Cases.from_model(lt.PAPER_TRACK, lt.PAPER_TRAIN, speed,
                                   lt.Imperfection(length, 10e-6, 1.2e9, 0.2))
        xi = np.linspace(-92.5, 92.5, 400001)
        solution = lt.solve_case(case, xi=xi)
        static = solution.normal_force_static
        varying = np.abs(solution.normal_force_dynamic)
        assert solution.N_tension_max == pytest.approx(np.max(static + varying), rel=1e-6)
        assert solution.N_compression_max == pytest.approx(np.max(varying - static), rel=1e-6)
        assert max(solution.N_tension_max, solution.N_compression_max) == pytest.approx(
            solution.N_total_max, rel=1e-12)


def test_study_rows_carry_the_code_checks():
    """Every row: beyond_elastic_limit is max|u| > u₀ (the config's), rail_stress_max is
    max|N|/A, the utilisation the larger of the two ratios."""
    import copy
    from pathlib import Path

    import yaml

    from longtrack.studies.grid import solve_range
    from longtrack.studies.kinds import prepare_config
    from longtrack.studies.settings import study_settings
    root = Path(__file__).resolve().parents[1]
    config = yaml.safe_load((root / "config" / "config.yaml").read_text())
    config["resistance"] = {"elastic_limit_m": 0.003}
    config = prepare_config(copy.deepcopy(config), root / "config" / "schema.yaml")
    rows = solve_range(study_settings(config, "fig2"), 0, 364, "fig2")
    assert set(rows["elastic_limit"]) == {0.003}
    assert (rows["beyond_elastic_limit"] == (rows["u_total_max"] > 0.003)).all()
    assert 0 < rows["beyond_elastic_limit"].sum() < len(rows)
    assert np.allclose(rows["rail_stress_max"], rows["N_total_max"] / rows["A"], rtol=1e-15)
    expected = np.maximum(rows["N_compression_max"] / rows["A"] / 72e6,
                          rows["N_tension_max"] / rows["A"] / 92e6)
    assert np.allclose(rows["stress_utilisation"], expected, rtol=1e-15)


def test_frozen_or_slab_track_is_stiffer_and_holds_sw2_braking_elastically():
    """Frozen ballast or slab track (u₀ = 0.5 mm, 40 / 60 kN/m): slopes 80,000 / 120,000 kN/m²
    (r_max/u₀).  Under SW/2 braking (35 kN/m) over the train it stays elastic — no slip
    anywhere, max|u| = 0.29 mm below u₀, from 35/k_L in the train's middle — where the 20 kN/m
    ballast under and outside the train slips by more than 100 mm (the report's table)."""
    from longtrack.solvers.bilinear import bilinear_steady_state

    unloaded = CODE_RESISTANCE["frozen_or_slab_unloaded"]
    loaded = CODE_RESISTANCE["frozen_or_slab_loaded"]
    assert (unloaded.stiffness, loaded.stiffness) == pytest.approx((8e7, 1.2e8))
    common = dict(axial_stiffness=2.1e11 * 0.015374, mass=653.3, speed=60 / 3.6,
                  damping=9033.0, half_length=200.0, load=35e3, step=0.5)
    frozen = bilinear_steady_state(**common, unloaded=unloaded, loaded=loaded)
    assert frozen.status == "ok" and not frozen.plastic_slip.any()  # never slips
    assert abs(frozen.residual_creep) < 1e-12
    assert np.max(np.abs(frozen.displacement)) == pytest.approx(35e3 / 1.2e8, rel=1e-3)
    ballast = bilinear_steady_state(**common, unloaded=CODE_RESISTANCE["ballast_unloaded"])
    assert ballast.residual_creep > 0.1


def test_a_row_without_numbers_is_not_known_to_stay_elastic():
    """A supercritical row has no numbers: its beyond_elastic_limit is null (unknown), not
    False (it said the track stayed within the limit); the ok row beside it is known."""
    from longtrack.core.resistance import code_checks

    columns = {"A": np.full(2, 0.015374), "u_total_max": np.array([0.003, np.nan]),
               "elastic_limit": np.full(2, 0.002), "N_total_max": np.array([1e5, np.nan]),
               "N_compression_max": np.array([1e5, np.nan]),
               "N_tension_max": np.array([0.0, np.nan])}
    checks = code_checks(columns, np.array([True, False]))
    assert checks["beyond_elastic_limit"].tolist() == [True, None]
    assert np.isnan(checks["rail_stress_max"][1]) and np.isnan(checks["stress_utilisation"][1])


def test_one_case_is_checked_as_its_study_row_and_by_one_function_only():
    """code_check of one case gives its study row's code_checks, value for value (the rail
    stress 1e5/0.015374 Pa, the utilisation σ/72 N/mm² against compression); and no module
    but core.resistance computes a utilisation (the CLI and the experiments call code_check)."""
    import tokenize

    from longtrack.core.resistance import code_check, code_checks

    columns = {"A": np.full(1, 0.015374), "u_total_max": np.array([0.003]),
               "elastic_limit": np.full(1, 0.002), "N_total_max": np.array([1e5]),
               "N_compression_max": np.array([1e5]), "N_tension_max": np.array([2e4])}
    row = code_checks(columns, np.array([True]))
    one = code_check(**{name: float(values[0]) for name, values in columns.items()
                        if name not in ("A", "elastic_limit")}, area=0.015374,
                     elastic_limit=0.002)
    assert one == {"beyond_elastic_limit": True, "rail_stress_max": row["rail_stress_max"][0],
                   "stress_utilisation": row["stress_utilisation"][0]}
    assert one["rail_stress_max"] == 1e5 / 0.015374
    assert one["stress_utilisation"] == pytest.approx(1e5 / 0.015374 / 72e6, rel=1e-15)
    assert code_check(**{name: float(values[0]) for name, values in columns.items()
                         if name not in ("A", "elastic_limit")}, area=0.015374,
                      elastic_limit=0.002, ok=False)["beyond_elastic_limit"] is None
    source = Path(__file__).resolve().parents[1] / "src" / "longtrack"
    callers = []
    for path in sorted(source.rglob("*.py")):
        with path.open("rb") as handle:
            names = [token.string for token in tokenize.tokenize(handle.readline)
                     if token.type == tokenize.NAME]
        if "stress_utilisation" in names and path.name != "resistance.py":
            callers.append(path.relative_to(source).as_posix())
    assert callers == []
