"""The law of the varying load through studies, the config check and the command line: the
paper's contact-spring law unchanged, the wheel–track law's Δθ as derived by hand from its
force, its rows equal to the single case's, contact loss as a status."""

import copy
import dataclasses
import json
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml

from longtrack.cli import main
from longtrack.core.load_laws import vehicle_config
from longtrack.core.wheel_track import DEFAULT_VEHICLE, DEFAULT_VERTICAL_TRACK, wheel_force
from longtrack.studies.config import ConfigError
from longtrack.studies.grid import solve_range, study_cases
from longtrack.studies.kinds import prepare_config
from longtrack.studies.settings import study_settings

ROOT = Path(__file__).resolve().parents[1]
SCHEMA = ROOT / "config" / "schema.yaml"
RAW = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())


def _config(**study):
    config = copy.deepcopy(RAW)
    config["studies"]["mine"] = {"speed_kmh": [60, 120], "k_kN_m2": [6000],
                                 "c_Ns_m2": [9033], "Ls_m": [0.2772, 0.75],
                                 "mass": ["rails_and_sleepers"], "default": False, **study}
    return prepare_config(config, SCHEMA)


def test_naming_the_papers_law_changes_nothing():
    """``load_law: contact_spring`` is the default: the same rows, case ids included."""
    plain = solve_range(study_settings(_config(), "mine"), 0, 4, "mine")
    named = solve_range(study_settings(_config(load_law="contact_spring"), "mine"), 0, 4, "mine")
    pd.testing.assert_frame_equal(plain, named)
    assert (plain["dtheta"] == 0.2 * 2 * 10e-6 * 1.2e9).all()


def test_wheel_track_dtheta_is_each_axles_force_spread_over_the_train():
    """Δθ = μ_v·2|F|·N_axles/(2l_t), |F| = s₀/|α_W + α_C + α_R| at ω = 2πv/L_s (the wheel
    rolling at v), for the 28
    axles of the assumed EMU-250 over 185 m; the rows' ids differ from the paper law's."""
    config = _config(load_law=["contact_spring", "wheel_track"])
    frame = study_cases(study_settings(config, "mine"))
    wheel = frame[frame["load_law"] == "wheel_track"]
    omega = 2 * np.pi * wheel["v_m_s"].to_numpy() / wheel["Ls"].to_numpy()
    force = np.abs(wheel_force(10e-6, omega, DEFAULT_VEHICLE, DEFAULT_VERTICAL_TRACK,
                               speed=wheel["v_m_s"].to_numpy()))
    assert wheel["dtheta"].to_numpy() == pytest.approx(0.2 * 2 * force * 28 / 185.0, rel=1e-15)
    assert frame["case_id"].nunique() == len(frame)


def test_a_rigid_heavy_wheel_on_a_rigid_rail_is_the_papers_law_read_per_axle():
    """The limit the paper's eq. (3) stands for: the wheel–track law then presses 2·s₀·k_H per
    axle, and spread over the train gives the paper's Δθ × N_axles/(2l_t)."""
    rigid = {"vehicle": {"unsprung_mass_kg": 1e30, "bogie_mass_kg": 1e30, "body_mass_kg": 1e30},
             "track_vertical": {"rail_EI_Nm2": 1e60, "pad_stiffness_N_m": 1e30,
                                "ballast_stiffness_N_m": 1e30}}
    frame = study_cases(study_settings(_config(load_law="wheel_track", **rigid), "mine"))
    assert frame["dtheta"].to_numpy() == pytest.approx(4800.0 * 28 / 185.0, rel=1e-12)


def test_a_study_row_under_wheel_track_is_the_single_case_of_the_command_line(capsys):
    rows = solve_range(study_settings(_config(load_law="wheel_track"), "mine"), 0, 4, "mine")
    for row in rows.itertuples():
        assert main(["solve", "--load-law", "wheel_track", "--speed-kmh", str(row.speed_kmh),
                     "--Ls", repr(row.Ls), "--mass", repr(row.m), "--json"]) == 0
        printed = json.loads(capsys.readouterr().out)
        assert printed["load_law"] == "wheel_track"
        assert printed["dtheta_N_m"] == row.dtheta
        assert printed["u_total_max_m"] == row.u_total_max


def test_contact_loss_is_a_status_with_no_numbers(capsys):
    """At the P2 resonance (60 km/h, L_s = 0.2772 m) an imperfection of 0.5 mm makes an axle
    force of about 540 kN, above the 160 kN static axle load: the wheel would lift off."""
    config = _config(load_law="wheel_track", imperfection={"amplitude_m": 5e-4},
                     speed_kmh=[60])
    rows = solve_range(study_settings(config, "mine"), 0, 2, "mine")
    lost = rows[rows["Ls"] == 0.2772]
    assert list(lost["status"]) == ["contact_loss"]
    assert lost["u_total_max"].isna().all() and lost["N_total_max"].isna().all()
    assert (rows.loc[rows["Ls"] == 0.75, "status"] == "ok").all()
    code = main(["solve", "--load-law", "wheel_track", "--s0", "5e-4", "--Ls", "0.2772",
                 "--json"])
    printed = json.loads(capsys.readouterr().out)
    assert code == 21 and printed["status"] == "contact_loss"
    assert printed["u_total_max_m"] is None


@pytest.mark.parametrize(("study", "message"), [
    ({"load_law": "rigid"}, r"studies\.mine\.load_law: unknown load law 'rigid'; known: "
                            r"contact_spring, wheel_track"),
    ({"load_law": "wheel_track", "track_vertical": {"pad_damping_Ns_m": 0,
                                                    "ballast_damping_Ns_m": 0}},
     r"track_vertical\.pad_damping_Ns_m and track_vertical\.ballast_damping_Ns_m are both 0"),
    ({"load_law": "wheel_track", "load": "axles", "axle_positions_m": [-50, 0, 50],
      "vehicle": {"axles": 28}},
     r"studies\.mine\.vehicle: Additional properties are not allowed \('axles' was "
     r"unexpected\)"),
])
def test_a_bad_load_law_setting_names_its_key(study, message):
    with pytest.raises(ConfigError, match=message):
        _config(**study)


@pytest.mark.parametrize(("section", "values", "message"), [
    ("vehicle", {"unsprung_mass_kg": -800},
     "vehicle.unsprung_mass_kg: -800 is less than or equal to the minimum of 0"),
    ("track_vertical", {"sleeper_spacing_m": 0},
     "track_vertical.sleeper_spacing_m: 0 is less than or equal to the minimum of 0"),
])
def test_the_schema_refuses_a_bad_value_in_one_line_naming_the_key(section, values, message):
    config = copy.deepcopy(RAW)
    config[section] = values
    with pytest.raises(ConfigError) as refused:
        prepare_config(config, SCHEMA)
    assert str(refused.value) == message


def test_the_wheel_force_command_reports_the_receptances_and_the_force(capsys):
    assert main(["wheel-force", "--speed-kmh", "60", "--Ls", "0.2772", "--json"]) == 0
    printed = json.loads(capsys.readouterr().out)
    total = sum(complex(*printed[f"receptance_{part}_m_N"]) for part in ("wheel", "contact",
                                                                           "rail"))
    assert printed["frequency_Hz"] == pytest.approx(60 / 3.6 / 0.2772, rel=1e-15)
    assert printed["wheel_force_amplitude_N"] == pytest.approx(10e-6 / abs(total), rel=1e-12)
    assert printed["axle_force_amplitude_N"] == 2 * printed["wheel_force_amplitude_N"]
    assert printed["dtheta_N_m"] == pytest.approx(
        0.2 * printed["axle_force_amplitude_N"] * 28 / 185, rel=1e-15)
    # the vehicle's own: 2 wheels × (800 + 700 + 6650) kg × 9.80665 m/s²
    assert printed["static_axle_load_N"] == pytest.approx(2 * 8150 * 9.80665, rel=1e-15)
    assert printed["contact_loss"] is False
    heavier = dataclasses.replace(DEFAULT_VEHICLE, unsprung_mass=1600.0)
    assert main(["wheel-force", "--speed-kmh", "60", "--Ls", "0.75", "--unsprung-mass", "1600",
                 "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["wheel_force_amplitude_N"] == pytest.approx(
        abs(wheel_force(10e-6, 2 * np.pi * 60 / 3.6 / 0.75, heavier, DEFAULT_VERTICAL_TRACK,
                        speed=60 / 3.6)),
        rel=1e-15)


@pytest.mark.parametrize(("masses_kg", "s0", "lost"), [
    ((100, 100, 100), 2e-4, True),      # 2|F| = 7.07 kN on a 2·300·g = 5.88 kN axle
    ((2000, 2000, 20000), 1e-3, False),  # 2|F| = 399 kN on a 470.7 kN axle
])
@pytest.mark.parametrize("train_length", [185, 400])
def test_contact_loss_is_judged_against_the_vehicles_own_axle_load(capsys, masses_kg, s0, lost,
                                                                   train_length):
    """Contact is lost where the axle's varying force 2|F| reaches the axle's own weight
    2(M_w + M_b + M_c)·g, whatever the train's q₀ or length (they once decided it: the light
    vehicle kept contact under a force above its weight, the heavy one lost it under less)."""
    unsprung, bogie, body = masses_kg
    code = main(["wheel-force", "--unsprung-mass", str(unsprung), "--bogie-mass", str(bogie),
                 "--body-mass", str(body), "--s0", str(s0), "--speed-kmh", "160", "--Ls", "0.75",
                 "--train-length", str(train_length), "--json"])
    printed = json.loads(capsys.readouterr().out)
    assert printed["static_axle_load_N"] == pytest.approx(2 * sum(masses_kg) * 9.80665,
                                                          rel=1e-15)
    assert (printed["axle_force_amplitude_N"] >= printed["static_axle_load_N"]) == lost
    assert printed["contact_loss"] is lost and code == (21 if lost else 0)
    solved = main(["solve", "--load-law", "wheel_track", "--unsprung-mass", str(unsprung),
                   "--bogie-mass", str(bogie), "--body-mass", str(body), "--s0", str(s0),
                   "--speed-kmh", "160", "--Ls", "0.75", "--train-length", str(train_length),
                   "--json"])
    assert json.loads(capsys.readouterr().out)["status"] == ("contact_loss" if lost else "ok")
    assert solved == (21 if lost else 0)


def test_wheel_track_options_go_with_their_law(capsys):
    assert main(["solve", "--unsprung-mass", "900"]) == 2
    assert "--unsprung-mass goes with --load-law wheel_track" in capsys.readouterr().err
    assert main(["solve", "--load-law", "wheel_track", "--dtheta", "100"]) == 2
    assert "--dtheta goes with --load-law contact_spring" in capsys.readouterr().err


def test_the_default_sections_are_the_library_defaults():
    config = _config()
    defaults = vehicle_config()
    assert config["vehicle"] == defaults["vehicle"]
    assert config["track_vertical"] == defaults["track_vertical"]


def test_the_reports_amplitudes_are_where_the_solver_crosses_them():
    """The significance map's s₀ (max|U| = 10 % of max|u₀|) and contact-loss s₀, derived from a
    row at 10 µm by linearity, are where the solver run at those amplitudes crosses them."""
    from longtrack.report.analysis import contact_loss_amplitude, significance_amplitude

    law = {"mu_v": 0.2, "axles": 28, "train_length_m": 185.0,
           "static_axle_load_N": 2 * 8150 * 9.80665}
    row = solve_range(study_settings(_config(load_law="wheel_track", speed_kmh=[160],
                                             Ls_m=[0.75]), "mine"), 0, 1, "mine")
    needed = float(significance_amplitude(row, 10e-6, 0.1).iloc[0])
    lost = float(contact_loss_amplitude(row, 10e-6, law).iloc[0])
    at_needed = solve_range(study_settings(_config(
        load_law="wheel_track", speed_kmh=[160], Ls_m=[0.75],
        imperfection={"amplitude_m": needed}), "mine"), 0, 1, "mine").iloc[0]
    assert at_needed["u_dyn_amp_max"] / at_needed["u_static_max"] == pytest.approx(0.1,
                                                                                   rel=1e-12)
    for factor, status in ((0.999, "ok"), (1.001, "contact_loss")):
        beside = solve_range(study_settings(_config(
            load_law="wheel_track", speed_kmh=[160], Ls_m=[0.75],
            imperfection={"amplitude_m": lost * factor}), "mine"), 0, 1, "mine").iloc[0]
        assert beside["status"] == status


def _rms_settings(**study):
    from longtrack.studies.irregularity import irregularity_settings

    config = copy.deepcopy(RAW)
    config["irregularity"] = {"mine": {"speed_kmh": [160], "k_kN_m2": [6000], "c_Ns_m2": [9033],
                                       "mass": ["rails_and_sleepers"], "band": ["D1", "short"],
                                       "spectrum": ["german_low", "fra_1"], **study}}
    return irregularity_settings(prepare_config(config, SCHEMA), "mine")


def test_random_profiles_under_a_rigid_wheel_are_the_papers_law_per_axle():
    """With a rigid, infinitely heavy wheel on a rigid rail the wheel–track law's transfer is
    eq. (3)'s × N_axles/(2l_t) at every wavelength: the RMS responses scale by exactly that
    (its weight, of masses 10³⁰ kg, keeps it on the rail)."""
    from longtrack.studies.irregularity import rms_table

    rigid = {"vehicle": {"unsprung_mass_kg": 1e30, "bogie_mass_kg": 1e30, "body_mass_kg": 1e30},
             "track_vertical": {"rail_EI_Nm2": 1e60, "pad_stiffness_N_m": 1e30,
                                "ballast_stiffness_N_m": 1e30}}
    table = rms_table(_rms_settings(load_law=["contact_spring", "wheel_track"],
                                    **rigid))
    paper = table[table["load_law"] == "contact_spring"].reset_index(drop=True)
    wheel = table[table["load_law"] == "wheel_track"].reset_index(drop=True)
    assert (wheel["status"] == "ok").all() and (paper["status"] == "ok").all()
    for column in ("u_rms_max", "N_rms_max"):
        assert wheel[column].to_numpy() == pytest.approx(paper[column].to_numpy() * 28 / 185,
                                                         rel=1e-12)
    # the rigid wheel's axle force is eq. (3)'s per axle, 2·k_c·σ_z
    assert wheel["axle_force_rms"].to_numpy() == pytest.approx(
        2 * 1.2e9 * wheel["profile_rms"].to_numpy(), rel=1e-9)


def test_random_profiles_lose_contact_where_three_sigma_of_the_axle_force_lifts_the_wheel():
    """Each wheel–track row's axle-force RMS is the quadrature of ∫S(Ω)·(2|F(vΩ)|)²dΩ (SciPy's
    adaptive quadrature, independent of the Gauss–Legendre panels), and a row is contact_loss,
    with no numbers, exactly where 3 × it reaches the static axle load."""
    from scipy import integrate

    from longtrack.irregularity.spectra import SPECTRA, band
    from longtrack.studies.irregularity import rms_table

    settings = _rms_settings(load_law="wheel_track", speed_kmh=[160, 300])
    table = rms_table(settings)
    static = 2 * 8150 * 9.80665  # the vehicle's own axle load [N]
    for row in table.itertuples():
        lower, upper = band(row.band, settings["short_wave_band_m"]).wavenumbers
        def integrand(log_wavenumber, row=row):
            wavenumber = np.exp(log_wavenumber)
            force = 2 * abs(wheel_force(1.0, wavenumber * row.v_m_s, DEFAULT_VEHICLE,
                                        DEFAULT_VERTICAL_TRACK, speed=row.v_m_s))
            return SPECTRA[row.spectrum].density(wavenumber) * force ** 2 * wavenumber
        reference = np.sqrt(integrate.quad(integrand, np.log(lower), np.log(upper),
                                           epsabs=0, epsrel=1e-10, limit=500)[0])
        assert row.axle_force_rms == pytest.approx(reference, rel=1e-3)
        assert row.axle_force_error_estimate <= 1e-3
        lost = 3 * row.axle_force_rms >= static
        assert (row.status == "contact_loss") == lost
        assert np.isnan(row.u_rms_max) == lost
    assert (table["status"] == "contact_loss").any() and (table["status"] == "ok").any()


def test_the_rms_command_under_wheel_track_is_the_tables_row(capsys):
    from longtrack.studies.irregularity import rms_table

    row = rms_table(_rms_settings(load_law="wheel_track", band=["D1"],
                                  spectrum=["german_low"])).iloc[0]
    assert main(["rms", "--load-law", "wheel_track", "--spectrum", "german_low", "--band", "D1",
                 "--speed-kmh", "160", "--json"]) == 0
    printed = json.loads(capsys.readouterr().out)
    assert printed["load_law"] == "wheel_track"
    assert printed["u_rms_max_m"] == row["u_rms_max"]
    assert printed["axle_force_rms_N"] == row["axle_force_rms"]
    assert main(["rms", "--unsprung-mass", "900"]) == 2
