"""Wheels meet the imperfection at their own phase: the phased loads' closed forms against a
fixed-frame time-domain integration that reads each wheel's load from the imperfection under
it (no phase formula enters), against the plain Fourier series, and against hand limits."""

import dataclasses

import numpy as np
import pytest
from accuracy import stated, stated_at_least
from timedomain import integrate_wheels

import longtrack as lt
from longtrack.core.cases import Cases
from longtrack.loads.phased import PhasedLoad
from longtrack.solvers.series import SpectralSeries

TRACK = lt.PAPER_TRACK
OMEGA_C = TRACK.cutoff_frequency  # ≈ ω_c(v) for v ≪ v_cr: 95.8 rad/s


def _steady(track, load, speed, length, xi):
    return lt.solve(track, lt.PAPER_TRAIN, speed, lt.Imperfection(length, 10e-6, 1.2e9, 0.2),
                    theta0=0.0, load=load, xi=xi)


CASES = [  # (load, c [N·s/m²], v [km/h], L_s [m], duration [s]); L_s = 4 m: κ dx = 0.31
    ("axles", 9033.0, 300, 4.0, 1.4),         # light damping, above cut-off (ω/ω₀ = 1.37)
    ("axles", 9033.0, 100, 4.0, 1.4),         # light, below (0.46)
    ("axles", 75000.0, 300, 4.0, 0.6),        # heavy, above
    ("axles", 75000.0, 100, 4.0, 0.6),        # heavy, below
    ("distributed", 9033.0, 300, 4.0, 1.4),
    ("distributed", 9033.0, 100, 4.0, 1.4),
    ("distributed", 75000.0, 300, 4.0, 0.6),
    ("distributed", 75000.0, 100, 4.0, 0.6),
]


@pytest.mark.parametrize("kind, damping, speed_kmh, length, duration", CASES,
                         ids=[f"{c[0]}-c{c[1]:.0f}-v{c[2]}" for c in CASES])
def test_time_domain_with_loads_read_under_each_wheel(kind, damping, speed_kmh, length,
                                                      duration):
    track = dataclasses.replace(TRACK, foundation_damping=damping)
    speed = speed_kmh / 3.6
    kappa = 2 * np.pi / length
    axles = lt.AxleLoads()
    common = dict(axial_stiffness=track.axial_stiffness, mass=track.mass_per_length,
                  stiffness=track.foundation_stiffness, damping=damping, speed=speed,
                  wavenumber=kappa, duration=duration)
    dtheta = lt.PAPER_IMPERFECTION.dtheta
    if kind == "axles":
        force = dtheta * lt.PAPER_TRAIN.length / len(axles.positions)  # same total as uniform
        xi, u, time = integrate_wheels(amplitude=force, positions=np.array(axles.positions),
                                       **common)
        load = PhasedLoad(axles)
    else:
        xi, u, time = integrate_wheels(amplitude=dtheta, half_length=lt.PAPER_TRAIN.half_length,
                                       **common)
        load = PhasedLoad(lt.UniformLoad())
    assert (2 * np.pi * speed / length > OMEGA_C) == (speed_kmh == 300)
    near = np.abs(xi) < 500
    solution = _steady(track, load, speed, length, xi[near])
    steady = np.real(solution.u_dynamic * np.exp(1j * solution.omega * time))
    peak = np.max(np.abs(solution.u_dynamic))
    assert np.max(np.abs(u[near] - steady)) <= stated(1e-3) * peak  # measured 2.7e-4 to 9.9e-4


def test_the_phase_is_plus_kappa_xi_for_a_train_travelling_to_plus_x():
    """An asymmetric axle layout tells e^{+iκξ_j} from e^{−iκξ_j}: the time domain follows the
    first (within 0.1 % of the peak); the second is ≥ 100 % off.  Each as a sum of single
    in-phase axles (superposition)."""
    track = dataclasses.replace(TRACK, foundation_damping=75000.0)
    positions = np.array([-80.0, -31.0, 12.5, 77.0])
    speed, length = 100 / 3.6, 4.0
    kappa = 2 * np.pi / length
    force = 4800.0 * lt.PAPER_TRAIN.length / len(positions)
    xi, u, time = integrate_wheels(
        axial_stiffness=track.axial_stiffness, mass=track.mass_per_length,
        stiffness=track.foundation_stiffness, damping=75000.0, speed=speed, wavenumber=kappa,
        duration=0.6, amplitude=force, positions=positions)
    near = np.abs(xi) < 400
    single = [_steady(track, lt.AxleLoads((p,)), speed, length, xi[near]).u_dynamic
              / len(positions) for p in positions]
    phased = _steady(track, PhasedLoad(lt.AxleLoads(tuple(positions))), speed, length,
                     xi[near]).u_dynamic
    plus = sum(np.exp(1j * kappa * p) * s for p, s in zip(positions, single, strict=True))
    minus = sum(np.exp(-1j * kappa * p) * s for p, s in zip(positions, single, strict=True))
    assert np.max(np.abs(phased - plus)) <= 1e-12 * np.max(np.abs(plus))
    omega = kappa * speed

    def misfit(amplitude):
        steady = np.real(amplitude * np.exp(1j * omega * time))
        return np.max(np.abs(u[near] - steady)) / np.max(np.abs(amplitude))

    assert misfit(plus) <= stated(1e-3)  # measured 5.1e-4
    assert misfit(minus) >= stated_at_least(1.0)  # measured 1.10


def test_axles_spaced_by_whole_imperfection_lengths_are_in_phase():
    length = 0.75
    positions = tuple(length * np.array([-110, -107, -40, -37, 37, 40, 107, 110]))
    speed = 60 / 3.6
    cases = Cases.from_model(TRACK, lt.PAPER_TRAIN, speed, lt.Imperfection(length, 10e-6,
                                                                             1.2e9, 0.2))
    phased = lt.summarise_cases(cases, load=PhasedLoad(lt.AxleLoads(positions)))
    in_phase = lt.summarise_cases(cases, load=lt.AxleLoads(positions))
    for name in ("u_dyn_amp_max", "u_total_max", "N_total_max"):
        assert phased[name][0] == pytest.approx(in_phase[name][0], rel=1e-9), name


def test_distributed_phased_deep_inside_a_long_train_is_quasi_static():
    """The load Δθ·e^{iκξ} stands still in the fixed frame: far from the ends of a long,
    well-damped train the response is Δθ/(k + EA κ²) by hand."""
    track = dataclasses.replace(TRACK, foundation_damping=75000.0)
    train = lt.Train(length=4000.0, vertical_load=24220.0, load_factor=0.2)
    length = 1.0
    solution = lt.solve(track, train, 60 / 3.6, lt.Imperfection(length, 10e-6, 1.2e9, 0.2),
                        load=PhasedLoad(lt.UniformLoad()), xi=np.array([0.0, 0.25, 300.0]))
    kappa = 2 * np.pi / length
    expected = 4800.0 / (track.foundation_stiffness + track.axial_stiffness * kappa**2)
    assert np.abs(solution.u_dynamic) == pytest.approx(expected, rel=1e-6)
    # and its phase follows the imperfection: U(ξ) ∝ e^{iκξ}
    assert solution.u_dynamic[1] / solution.u_dynamic[0] == pytest.approx(
        np.exp(1j * kappa * 0.25), abs=1e-6)


@pytest.mark.parametrize("kind", ["axles", "distributed"])
@pytest.mark.parametrize("length", [0.5, 1.2, 6.0])
def test_phased_closed_form_against_the_plain_fourier_series(kind, length):
    """The plain series of the whole load, ĝ(Ω − κ) mode by mode, on a long, fine period."""
    base = lt.AxleLoads() if kind == "axles" else lt.UniformLoad()
    load = PhasedLoad(base)
    track = dataclasses.replace(TRACK, foundation_damping=30000.0)
    speed = 120 / 3.6
    imperfection = lt.Imperfection(length, 10e-6, 1.2e9, 0.2)
    cases = Cases.from_model(track, lt.PAPER_TRAIN, speed, imperfection)
    series = SpectralSeries.build(cases, load, lt.Discretisation(3000.0, 2**16))
    xi = np.linspace(-600.0, 600.0, 1201)
    (_, plain), = series.evaluate(xi[None, :], (0,))
    closed = lt.solve(track, lt.PAPER_TRAIN, speed, imperfection, load=load, xi=xi)
    scale = np.max(np.abs(closed.u_dynamic))
    assert np.max(np.abs(plain[0] - closed.u_dynamic)) <= stated(1e-4) * scale
    automatic = lt.summarise_cases(cases, "spectral", load=load)
    assert automatic["status"][0] == "ok"
    assert automatic["u_dyn_amp_max"][0] == pytest.approx(closed.u_dyn_amp_max,
                                                          rel=stated(1e-4), abs=0)


def test_load_is_a_study_axis():
    """One study over two load models gives, per model, the rows of a study of that model
    alone (the load varies fastest), with distinct case ids."""
    import copy
    from pathlib import Path

    import yaml

    from longtrack.studies.grid import solve_range
    from longtrack.studies.kinds import prepare_config
    from longtrack.studies.settings import study_settings

    root = Path(__file__).resolve().parents[1]
    config = yaml.safe_load((root / "config" / "config.yaml").read_text())
    axes = {"speed_kmh": [60], "k_kN_m2": [6000], "c_Ns_m2": [9033], "Ls_m": [0.5, 0.9],
            "mass": ["rails_only"]}
    config["studies"] = {"both": {**axes, "load": ["uniform", "axles_phased"]},
                         "uniform": copy.deepcopy(axes),
                         "phased": {**axes, "load": "axles_phased"}}
    prepare_config(config, root / "config" / "schema.yaml")
    both = solve_range(study_settings(config, "both"), 0, 4, "both")
    assert list(both["load"]) == ["uniform", "axles_phased"] * 2
    assert both["case_id"].is_unique
    for name, model in (("uniform", "uniform"), ("phased", "axles_phased")):
        alone = solve_range(study_settings(config, name), 0, 2, name)
        part = both[both["load"] == model].reset_index(drop=True)
        for column in ("u_total_max", "u_dyn_amp_max", "N_total_max", "omega"):
            assert np.array_equal(part[column], alone[column]), (name, column)
        assert np.array_equal(part["case_id"], alone["case_id"])
