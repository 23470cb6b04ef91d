"""The two-layer track (issue #33): rail on fastenings on a sleeper layer on ballast, in closed
form, against the paper's one-layer track as its limit, a Fourier synthesis of the two
equations written here, and a fixed-frame march of the two layers."""

import json
import re
from pathlib import Path

import numpy as np
import pytest
import yaml
from accuracy import stated
from timedomain import integrate_two_layers

from longtrack.cli import main
from longtrack.core.cases import Cases
from longtrack.core.layered import prepare_track
from longtrack.core.maxima import maximise
from longtrack.loads.models import LOADS
from longtrack.solvers.closed import summarise_closed
from longtrack.solvers.layered import layered_evaluator
from longtrack.studies.config import ConfigError
from longtrack.studies.grid import solve_range
from longtrack.studies.kinds import prepare_config
from longtrack.studies.settings import study_settings

ROOT = Path(__file__).resolve().parents[1]

EA = 2.1e11 * 2 * 7687e-6
MAXIMA = ("u_static_max", "u_dyn_amp_max", "u_total_max", "N_static_max", "N_total_max",
          "N_tension_max", "N_compression_max")


def _cases(*, speed_kmh=60.0, length=0.75, k=6e6, c=9033.0, mass=653.3, fastening=6.67e7,
           fastening_damping=2e4, sleeper_mass=320 / 0.6, theta0=4844.0, dtheta=4800.0):
    speed = np.asarray(speed_kmh, dtype=float) / 3.6
    return Cases(speed=speed, youngs_modulus=2.1e11, rail_area=2 * 7687e-6,
                 mass_per_length=mass, foundation_stiffness=k, foundation_damping=c,
                 half_length=92.5, theta0=theta0, dtheta=dtheta,
                 omega=2 * np.pi * speed / np.asarray(length), imperfection_wavenumber=2 * np.pi
                 / np.asarray(length), fastening_stiffness=fastening,
                 fastening_damping=fastening_damping, sleeper_layer_mass=sleeper_mass)


def _fig2_grid():
    """24 cases over the ranges of the paper's Fig. 2: 60 km/h, L_s 0.3–1.2 m, k 4000–6000
    kN/m², c 9033–75000 N·s/m²."""
    length, k, c = np.meshgrid(np.linspace(0.3, 1.2, 6), [4e6, 6e6], [9033.0, 75000.0],
                               indexing="ij")
    return dict(length=length.ravel(), k=k.ravel(), c=c.ravel())


@pytest.mark.parametrize("load", ["uniform", "distributed_phased"])
def test_a_rigid_fastening_is_the_one_layer_track(load):
    """On 24 cases over Fig. 2's ranges the two-layer maxima approach the paper's one-layer
    closed form for the same m, k, c as 1/k_f: the differences at k_f = 10¹³ and 10¹⁴ N/m²
    are in the ratio 10 to 0.1 % (or within the rows' estimates).  At k_f = 10¹⁵ the
    constant part's maxima agree to ≤ 1e-8 (measured 5.8e-9: k/k_f) and every maximum to
    ≤ 2e-7 (measured 1.7e-7: the varying part's difference goes as |k + iωc − m_s ω²|²/k_f,
    and m_s ω² reaches 11 k at L_s = 0.3 m) within the row's own estimates (the sleepers'
    ringing, unresolved there)."""
    shape = LOADS[load].build(185.0, None)
    grid = _fig2_grid()
    one = summarise_closed(_cases(**grid, fastening=0.0), shape)
    differences, estimates = {}, {}
    for fastening in (1e13, 1e14, 1e15):
        two = summarise_closed(_cases(**grid, fastening=fastening), shape)
        assert np.all(two["status"] == "ok")
        differences[fastening] = {name: np.abs(two[name] / one[name] - 1) for name in MAXIMA}
        estimates[fastening] = np.maximum(two["error_estimate"], two["force_error_estimate"])
    for name in MAXIMA:
        low, high = differences[1e13][name], differences[1e14][name]
        assert np.all(np.abs(low - 10 * high)
                      <= 1e-3 * low + 10 * (estimates[1e13] + estimates[1e14])), name
        assert np.all(differences[1e15][name] <= stated(2e-7) + estimates[1e15]), name
    for name in ("u_static_max", "N_static_max"):
        assert np.max(differences[1e15][name]) <= stated(1e-8), name
    # the sleepers move with the rail
    assert np.max(np.abs(two["sleeper_u_total_max"] / one["u_total_max"] - 1)) <= 1e-6


@pytest.mark.parametrize("load", ["uniform", "axles"])
def test_the_difference_from_one_layer_falls_as_k_over_k_f(load):
    """(two-layer − one-layer)/one-layer × k_f/k settles as k_f grows: between k_f = 10⁹ and
    10¹⁰ N/m² it changes by less than twice the next order, k/k_f = 0.6 % at 10⁹, for the
    maxima of the constant part, under the train's
    spread load and its axles alike (the difference itself falls tenfold)."""
    shape = LOADS[load].build(185.0, None)
    one = summarise_closed(_cases(fastening=0.0), shape)
    ratios = {}
    for fastening in (1e9, 1e10):
        two = summarise_closed(_cases(fastening=fastening), shape)
        assert two["status"][0] == "ok"
        ratios[fastening] = {name: (two[name][0] / one[name][0] - 1) * fastening / 6e6
                             for name in ("u_static_max", "N_static_max")}
    for name in ("u_static_max", "N_static_max"):
        # the next term is of order k/k_f = 6e-3 at 10⁹
        assert abs(ratios[1e10][name] / ratios[1e9][name] - 1) < 2 * 6e6 / 1e9, name
        assert abs(ratios[1e10][name]) > 0.1  # the effect is there, of order k/k_f


def _transfer(case: Cases, omega, wavenumber):
    """The rail's and the sleepers' response to θ̂·e^{iΩξ}e^{iωt}, solved here from the two
    equations: with Ω_m = ω − vΩ the frequency a material point sees and F = k_f + iΩ_m c_f,
    [EAΩ² − m_rΩ_m² + F, −F; −F, k_b + iΩ_m c_b − m_sΩ_m² + F]·[U, W] = [θ̂, 0]."""
    v = float(case.speed[0])
    material = omega - v * wavenumber
    fastening = float(case.fastening_stiffness[0]) + 1j * material * float(
        case.fastening_damping[0])
    rail = EA * wavenumber**2 - float(case.rail_mass[0]) * material**2 + fastening
    sleeper = (float(case.foundation_stiffness[0]) + 1j * material
               * float(case.foundation_damping[0])
               - float(case.sleeper_layer_mass[0]) * material**2 + fastening)
    determinant = rail * sleeper - fastening**2
    return sleeper / determinant, fastening / determinant


#: The synthesis's grid spacing [m] (Ω_max = π/h = 804 rad/m) and the axles on it: point loads
#: on grid points make their transform a sparse FFT.
_SPACING = 1 / 256


def _synthesis(case: Cases, load, decay):
    """u₀, U, w₀, W on an FFT grid [m] by the Fourier series of the two equations, the load's
    transform taken from its shape (the axles', on grid points, by FFT), over a period in which
    the slowest *decay* [1/m] falls by e⁻²⁰.  Under point loads the rail's kink (its slope
    jumps by P/(EA − m_r v²)) is taken out of the series and added back in closed form:
    s(x) = e^{−α|x|}/(2Dα), ŝ = 1/(D(Ω² + α²)), so that the series converges like 1/Ω_max²."""
    period = 2.0 ** np.ceil(np.log2(2 * (92.5 + 20 / decay)))
    points = int(round(period / _SPACING))
    xi = (np.arange(points) - points // 2) * _SPACING
    wavenumber = 2 * np.pi * np.fft.fftfreq(points, _SPACING)
    half = float(case.half_length[0])
    kappa = float(case.imperfection_wavenumber[0])
    d_rail = EA - float(case.rail_mass[0]) * float(case.speed[0]) ** 2
    alpha = 1.0
    axles = load.axle_positions
    out = []
    for part, (omega, amplitude) in enumerate(((0.0, float(case.theta0[0])),
                                               (float(case.omega[0]), float(case.dtheta[0])))):
        phased = part == 1 and not load.in_phase
        rail, sleeper = _transfer(case, omega, wavenumber)
        if axles is None:
            transform = (load.fourier_transform(wavenumber, half) if part == 0 else np.asarray(
                load.dynamic_fourier_transform(wavenumber, half, case.imperfection_wavenumber)
            ).reshape(-1))
            kink = None
        else:
            weights = 2 * half / len(axles) * (np.exp(1j * kappa * np.asarray(axles)) if phased
                                                else np.ones(len(axles)))
            spikes = np.zeros(points, dtype=complex)
            np.add.at(spikes, np.rint(np.asarray(axles) / _SPACING).astype(int) + points // 2,
                      weights)
            transform = np.fft.fft(spikes) * np.exp(-1j * wavenumber * xi[0])
            rail = rail - 1 / (d_rail * (wavenumber**2 + alpha**2))
            kink = (weights, axles)
        phase = np.exp(1j * wavenumber * xi[0])  # the grid starts at ξ₀, not 0
        out.append([amplitude * np.fft.ifft(transform * transfer * phase) / _SPACING
                    for transfer in (rail, sleeper)] + [kink, amplitude, d_rail, alpha])
    return xi, out


def _profiles(xi, out, index):
    """(u₀, U, w₀, W) of a :func:`_synthesis` at the grid points *index*."""
    values = []
    for rail, sleeper, kink, amplitude, d_rail, alpha in out:
        rail = rail[index].copy()
        if kink is not None:
            weights, axles = kink
            rail += amplitude * (weights[None, :] * np.exp(
                -alpha * np.abs(xi[index][:, None] - np.asarray(axles)))).sum(axis=1) / (
                    2 * d_rail * alpha)
        values.append((rail, sleeper[index]))
    (u0, w0), (u, w) = values
    return u0.real, u, w0.real, w


def _on_grid(layout):
    """The assumed EMU-250 axles moved to the nearest synthesis grid points."""
    return tuple(np.rint(np.asarray(layout) / _SPACING) * _SPACING)


@pytest.mark.parametrize("seed", range(4))
def test_closed_form_against_a_fourier_synthesis_of_the_two_equations(seed):
    """32 random two-layer cases (10–400 km/h, k_f 10⁶–10¹⁰ N/m², m_s 5–95 % of m, light and
    heavy damping down to responses decaying at 5e-3 /m, each load model): the closed form's
    profiles of the rail and of the sleepers equal the Fourier synthesis to ≤ 1e-7 of their
    peak (measured ≤ 3.1e-8) at every point within 400 m of the train, and each closed-form
    maximum is at least the synthesis's largest sample."""
    rng = np.random.default_rng(seed)
    layout = _on_grid(LOADS["axles"].build(185.0, None).axle_positions)
    drawn = 0
    for load_name in ("uniform", "axles", "axles_phased", "distributed_phased") * 4:
        if drawn == 8:
            break
        speed = rng.uniform(10, 400)
        sleeper_fraction = rng.uniform(0.05, 0.95)
        # the sleepers' ringing |r| ≈ √(k_f/m_s)/v stays resolved by the synthesis
        top = np.log10(min(1e10, (300 * speed / 3.6) ** 2 * 653.3 * sleeper_fraction))
        case = _cases(speed_kmh=speed, length=rng.uniform(0.2, 5.0), k=rng.uniform(2e6, 2e7),
                      c=10 ** rng.uniform(3, 5), fastening=10 ** rng.uniform(6, top),
                      fastening_damping=10 ** rng.uniform(3, 5),
                      sleeper_mass=653.3 * sleeper_fraction)
        load = LOADS[load_name].build(185.0, layout if "axles" in load_name else None)
        prepared = prepare_track(case)
        decay = float(min(prepared.static.slowest_decay[0], prepared.dynamic.slowest_decay[0]))
        if decay < 5e-3:  # the synthesis would need a period beyond 8 km: draw again
            continue
        xi, out = _synthesis(case, load, decay)
        near = np.flatnonzero(np.abs(xi) <= 92.5 + 400)[::7]
        u0, u, w0, w = _profiles(xi, out, near)
        for quantity, static, dynamic in (("rail", u0, u), ("sleeper", w0, w)):
            evaluate = layered_evaluator(case, prepared.static, prepared.dynamic, load,
                                         quantity)
            ((closed_static, closed_dynamic),) = evaluate(xi[near][None, :], (0,))
            peak = np.max(np.abs(static)) + np.max(np.abs(dynamic))
            error = (np.max(np.abs(closed_static[0] - static))
                     + np.max(np.abs(closed_dynamic[0] - dynamic)))
            assert error <= stated(1e-7) * peak, (load_name, quantity, error / peak)
        summary = summarise_closed(case, load)
        assert summary["status"][0] == "ok"
        assert summary["u_total_max"][0] >= np.max(np.abs(u0) + np.abs(u)) * (1 - 1e-12)
        assert summary["sleeper_u_total_max"][0] >= np.max(np.abs(w0) + np.abs(w)) * (1 - 1e-12)
        drawn += 1
    assert drawn == 8


@pytest.mark.parametrize("speed_kmh, duration", [(60.0, 1.5), (200.0, 1.0)])
def test_closed_form_against_a_fixed_frame_march_of_the_two_layers(speed_kmh, duration):
    """The two layers marched from rest in the fixed frame (central differences, the train
    moving over the grid, no moving frame or root enters) reach the closed form's rail and
    sleeper profiles within 1e-4 of their peak near the train (measured ≤ 4.6e-5)."""
    case = _cases(speed_kmh=speed_kmh)
    xi, u, w, final_time = integrate_two_layers(
        axial_stiffness=EA, rail_mass=float(case.rail_mass[0]),
        sleeper_mass=float(case.sleeper_layer_mass[0]),
        fastening_stiffness=float(case.fastening_stiffness[0]),
        fastening_damping=float(case.fastening_damping[0]),
        ballast_stiffness=float(case.foundation_stiffness[0]),
        ballast_damping=float(case.foundation_damping[0]), half_length=92.5,
        theta0=float(case.theta0[0]), dtheta=float(case.dtheta[0]),
        omega=float(case.omega[0]), speed=float(case.speed[0]), duration=duration)
    near = np.abs(xi) < 600
    prepared = prepare_track(case)
    load = LOADS["uniform"].build(185.0, None)
    for quantity, marched in (("rail", u), ("sleeper", w)):
        evaluate = layered_evaluator(case, prepared.static, prepared.dynamic, load, quantity)
        ((static, dynamic),) = evaluate(xi[near][None, :], (0,))
        steady = static[0] + np.real(dynamic[0] * np.exp(1j * float(case.omega[0])
                                                        * final_time))
        error = np.max(np.abs(marched[near] - steady)) / np.max(np.abs(steady))
        assert error <= stated(1e-4), (quantity, error)


def test_a_sleeper_layer_as_heavy_as_the_track_is_refused_naming_both():
    with pytest.raises(ValueError, match=r"sleeper_layer_mass .*mass_per_length"):
        _cases(sleeper_mass=653.3)
    with pytest.raises(ValueError, match="sleeper_layer_mass"):
        _cases(sleeper_mass=0.0)


def test_the_command_line_solves_the_two_layer_track_and_refuses_its_flags_elsewhere(capsys):
    """`solve --foundation two_layer --json` gives the library's two-layer maxima for the paper's
    case with the fastening defaults; its flags with another foundation, and a sleeper layer
    as heavy as the track, are one line naming the flags (exit 2)."""
    assert main(["solve", "--foundation", "two_layer", "--fastening-stiffness", "1e8",
                 "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    case = _cases(fastening=1e8)
    expected = summarise_closed(case, LOADS["uniform"].build(185.0, None))
    assert out["status"] == "ok" and out["foundation"] == "two_layer"
    assert out["fastening_stiffness_N_m2"] == 1e8
    assert out["sleeper_layer_mass_kg_m"] == pytest.approx(320 / 0.6, rel=1e-15)
    for name, key in (("u_total_max", "u_total_max_m"),
                      ("sleeper_u_total_max", "sleeper_u_total_max_m"),
                      ("fastening_force_max", "fastening_force_max_N_m")):
        assert out[key] == pytest.approx(expected[name][0], rel=1e-12), key
    assert main(["solve", "--fastening-stiffness", "1e8"]) == 2
    assert "--fastening-stiffness goes with --foundation two_layer" in capsys.readouterr().err
    assert main(["solve", "--foundation", "two_layer", "--sleeper-layer-mass", "700"]) == 2
    err = capsys.readouterr().err
    assert "--sleeper-layer-mass 700 kg/m must be below --mass 653.3 kg/m" in err
    assert err.count("\n") == 1


def _config(**study):
    config = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
    config["studies"] = {"layers": {"speed_kmh": [60], "k_kN_m2": [6000], "c_Ns_m2": [9033],
                                    "Ls_m": [0.75], "mass": ["rails_and_sleepers"], **study}}
    config["report"] = {}
    return config


@pytest.mark.parametrize("study, message", [
    ({"kf_N_m2": [1e8]}, "studies.layers.kf_N_m2: goes with foundation: two_layer, not "
                         "'uniform'"),
    ({"fastening": {"stiffness_N_m2": 1e8}}, "studies.layers.fastening: goes with foundation: "
                                             "two_layer"),
    ({"foundation": "two_layer", "mass": ["rails_only"]},
     "studies.layers.ms_kg_m (or fastening.sleeper_layer_mass_kg_m): a sleeper layer of 533.333 "
     "kg/m is not below the mass of variant 'rails_only' (120 kg/m)"),
    ({"foundation": "two_layer", "kf_N_m2": [-1.0]}, "kf_N_m2"),
    ({"foundation": "two_layer", "fastening": {"damping_Ns_m2": -5}}, "damping_Ns_m2"),
])
def test_a_two_layer_mistake_in_the_config_is_one_line_naming_the_key(study, message):
    with pytest.raises(ConfigError, match=re.escape(message)):
        prepare_config(_config(**study), ROOT / "config" / "schema.yaml")


def test_a_two_layer_study_has_the_layers_columns_and_the_library_numbers():
    """A two-layer study's rows (its k_f axis, the fastening section's damping) are the closed
    form's for the same cases; editing the fastening section changes no one-layer study's
    settings."""
    config = prepare_config(_config(foundation="two_layer", kf_N_m2=[5e7, 2e8],
                                    fastening={"damping_Ns_m2": 1e4}),
                            ROOT / "config" / "schema.yaml")
    settings = study_settings(config, "layers")
    rows = solve_range(settings, 0, 2, "layers")
    assert rows["status"].tolist() == ["ok", "ok"]
    assert rows["kf"].tolist() == [5e7, 2e8] and rows["cf"].tolist() == [1e4, 1e4]
    case = _cases(fastening=np.array([5e7, 2e8]), fastening_damping=1e4)
    expected = summarise_closed(case, LOADS["uniform"].build(185.0, None))
    for name in ("u_total_max", "sleeper_u_total_max", "ballast_force_max"):
        assert rows[name].to_numpy() == pytest.approx(expected[name], rel=1e-12), name
    config["studies"]["plain"] = {**config["studies"]["layers"], "foundation": "uniform"}
    del config["studies"]["plain"]["kf_N_m2"], config["studies"]["plain"]["fastening"]
    assert "fastening" not in study_settings(config, "plain")


@pytest.mark.parametrize("load_name", ["uniform", "axles_phased"])
def test_the_maxima_search_misses_no_crest_of_a_dense_grid(load_name):
    """Each maximum of both layers (rail, sleepers, fastening's deformation and force, ballast)
    equals, within its own estimate (and 10⁻¹⁰), the same search refined from a dense uniform
    grid (2¹⁸ points over the train and 60 m behind it, where the sleepers ring): the
    solver's grid, coarse over the train and fine behind each edge and axle, finds the global
    crest."""
    rng = np.random.default_rng(7)
    load = LOADS[load_name].build(185.0, None)
    case = _cases(speed_kmh=rng.uniform(30, 300, 4), length=rng.uniform(0.3, 1.2, 4),
                  fastening=10 ** rng.uniform(7, 8.5, 4))
    summary = summarise_closed(case, load)
    assert np.all(summary["status"] == "ok")
    prepared = prepare_track(case)
    grid = np.sort(np.concatenate([
        np.broadcast_to(np.linspace(-92.5 - 60, 92.5, 2**18), (len(case), 2**18)),
        np.stack([load.search_points(92.5)] * len(case))], axis=1), axis=1)
    for quantity, name, estimate in (
            ("rail", "u_total_max", "error_estimate"),
            ("sleeper", "sleeper_u_total_max", "layer_error_estimate"),
            ("relative", "fastening_relative_max", "layer_error_estimate"),
            ("fastening", "fastening_force_max", "layer_error_estimate"),
            ("ballast", "ballast_force_max", "layer_error_estimate")):
        evaluate = layered_evaluator(case, prepared.static, prepared.dynamic, load, quantity)
        dense = maximise(evaluate, grid).value
        assert np.all(np.abs(summary[name] / dense - 1) <= summary[estimate] + 1e-10), quantity


def test_an_answer_beyond_the_estimates_or_the_rails_critical_speed_is_a_status(capsys):
    """Undamped layers (c = c_f = 0): the waves radiated behind the train beat, the search's
    estimate passes 1 % and the row is 'unresolved', never 'ok' with a 4 % estimate; between
    √(EA/m) and √(EA/m_r) the two-layer track still has a steady state (no 'supercritical'), and
    beyond √(EA/m_r) the refusal names that speed."""
    undamped = summarise_closed(_cases(c=0.0, fastening_damping=0.0),
                                LOADS["uniform"].build(185.0, None))
    assert undamped["status"][0] == "unresolved" and np.isnan(undamped["u_total_max"][0])
    assert undamped["error_estimate"][0] > 1e-2
    rails = np.sqrt(EA / (653.3 - 320 / 0.6)) * 3.6  # km/h
    between = summarise_closed(_cases(speed_kmh=0.95 * rails),
                               LOADS["uniform"].build(185.0, None))
    assert between["status"][0] != "supercritical"
    assert main(["solve", "--foundation", "two_layer", "--speed-kmh", f"{1.01 * rails}"]) == 10
    assert f"√(EA/m_r) = {rails / 3.6:.1f} m/s" in capsys.readouterr().err
