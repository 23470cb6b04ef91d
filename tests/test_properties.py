"""Property-based checks over the valid parameter space (closed form)."""

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

import longtrack as lt
from longtrack.core.cases import Cases, characteristic_roots
from longtrack.solvers.closed import closed_evaluator

parameters = st.fixed_dictionaries({
    "speed": st.floats(0.0, 150.0),
    "stiffness": st.floats(1e6, 1e8),
    "damping": st.floats(0.0, 2e5),
    "mass": st.floats(50.0, 2000.0),
    "length": st.floats(0.1, 30.0),
    "train_length": st.floats(10.0, 500.0),
})


def _cases(p, theta0=4844.0, dtheta=4800.0, train_length=None):
    return Cases(speed=p["speed"], youngs_modulus=2.1e11, rail_area=0.015374,
                 mass_per_length=p["mass"], foundation_stiffness=p["stiffness"],
                 foundation_damping=p["damping"],
                 half_length=(train_length or p["train_length"]) / 2, theta0=theta0,
                 dtheta=dtheta, omega=2 * np.pi * p["speed"] / p["length"])


@settings(max_examples=60, deadline=None)
@given(parameters)
def test_finite_and_linear_in_the_load(p):
    once = lt.summarise_cases(_cases(p))
    if once["status"][0] == "resonant":
        return
    assert once["status"][0] == "ok"
    for name in ("u_static_max", "u_dyn_amp_max", "u_total_max", "N_static_max",
                 "N_total_max"):
        assert np.isfinite(once[name][0]) and once[name][0] >= 0
    twice = lt.summarise_cases(_cases(p, theta0=2 * 4844.0, dtheta=2 * 4800.0))
    for name in ("u_static_max", "u_dyn_amp_max", "u_total_max", "N_total_max"):
        assert np.isclose(twice[name][0], 2 * once[name][0], rtol=1e-12, atol=0)


def _profile(cases, xi):
    static = characteristic_roots(cases, np.zeros(1))
    dynamic = characteristic_roots(cases, cases.omega)
    (u0, u), = closed_evaluator(cases, static, dynamic, lt.UniformLoad())(xi[None, :], (0,))
    return u0[0], u[0], static, dynamic


@settings(max_examples=40, deadline=None)
@given(parameters)
def test_undamped_constant_load_profile_is_symmetric(p):
    cases = _cases({**p, "damping": 0.0}, dtheta=0.0)
    xi = np.linspace(0, 3 * cases.half_length[0], 301)
    ahead, _, _, _ = _profile(cases, xi)
    behind, _, _, _ = _profile(cases, -xi)
    assert np.allclose(ahead, behind, rtol=1e-10, atol=1e-14 * np.abs(ahead).max())


@settings(max_examples=40, deadline=None)
@given(parameters)
def test_deep_inside_a_long_train_the_constant_part_is_theta0_over_k(p):
    cases = _cases(p)
    static = characteristic_roots(cases, np.zeros(1))
    long = _cases(p, train_length=80 / static.slowest_decay[0])
    u0, _, _, _ = _profile(long, np.array([0.0]))
    assert np.isclose(u0[0], 4844.0 / p["stiffness"], rtol=1e-9)


@settings(max_examples=40, deadline=None)
@given(parameters.filter(lambda p: p["damping"] > 100.0))
def test_response_decays_far_from_the_train(p):
    cases = _cases(p)
    u0_near, u_near, static, dynamic = _profile(cases, np.linspace(-cases.half_length[0],
                                                                   cases.half_length[0], 201))
    slowest = min(static.slowest_decay[0], dynamic.slowest_decay[0])
    far = cases.half_length[0] + 25 / slowest  # e^{-25} ≈ 1e-11
    u0_far, u_far, _, _ = _profile(cases, np.array([-far, far]))
    peak = np.max(np.abs(u0_near) + np.abs(u_near))
    assert np.all(np.abs(u0_far) + np.abs(u_far) <= 1e-9 * peak)


def _harmonic_field(seed: int, lines: int, points: int) -> np.ndarray:
    """Harmonics (lines/2, points) of a response peaking somewhere along the track and decaying
    away from it, its higher harmonics smaller, with the ties a screen could stumble on: a run
    of equal points and a point a rounding away from its neighbour."""
    rng = np.random.default_rng(seed)
    count = lines // 2
    decay = np.exp(-np.abs(np.arange(points) - rng.integers(points)) / rng.uniform(1.0, 60.0))
    falloff = rng.uniform(0.05, 1.0) ** np.arange(count)
    harmonics = (rng.normal(size=(count, points)) + 1j * rng.normal(size=(count, points))
                 ) * decay * falloff[:, None]
    harmonics[0] = harmonics[0].real + rng.normal(scale=3.0) * decay
    run = rng.integers(points)
    harmonics[:, run:run + 5] = harmonics[:, run:run + 1]
    twin = rng.integers(points - 1)
    harmonics[:, twin + 1] = harmonics[:, twin] * (1 + 2 * np.finfo(float).eps)
    return harmonics


@settings(max_examples=80, deadline=None)
@given(st.integers(0, 2**32 - 1), st.sampled_from([8, 16, 32, 64]), st.integers(3, 300))
def test_the_periods_largest_extrema_are_those_of_every_point_refined(seed, lines, points):
    """The periodic state's maxima over the period, refined only where the screen lets them lie
    (periodic_track.extremes), are bit for bit those of every point refined: the largest max,
    −min and range, where the envelope peaks, and its neighbours and correction there; and each
    point the screen leaves out has, evaluated directly on 4096 phases (cosines, no FFT), a max,
    −min and range below the largest refined ones."""
    from longtrack.solvers.periodic_track import (
        REFINE,
        SCREEN,
        _contenders,
        _on_phases,
        _vertex_extremes,
        extremes,
    )

    harmonics = _harmonic_field(seed, lines, points)
    (high, high_error), (low, low_error) = extremes(harmonics, lines)
    (all_high, all_high_error), (all_low, all_low_error) = _vertex_extremes(
        _on_phases(harmonics, REFINE * lines))
    envelope, all_envelope = np.maximum(high, -low), np.maximum(all_high, -all_low)
    at = int(np.argmax(all_envelope))
    assert int(np.argmax(envelope)) == at
    near = slice(max(at - 1, 0), at + 2)
    assert np.array_equal(envelope[near], all_envelope[near])
    assert high_error[at] == all_high_error[at] and low_error[at] == all_low_error[at]
    for mine, every in ((high, all_high), (-low, -all_low), (high - low, all_high - all_low)):
        assert mine.max() == every.max()
    coarse = _on_phases(harmonics, SCREEN * lines)
    left_out = ~_contenders(harmonics, coarse.max(axis=1), coarse.min(axis=1), SCREEN * lines)
    psi = 2 * np.pi * np.arange(4096) / 4096
    orders = np.arange(harmonics.shape[0])
    waves = np.exp(1j * orders[:, None] * psi[None, :])
    direct = harmonics[0].real[:, None] + 2 * np.real(harmonics[1:].T @ waves[1:])
    true_high, true_low = direct.max(axis=1), direct.min(axis=1)
    assert np.all(true_high[left_out] < high.max())
    assert np.all(-true_low[left_out] < (-low).max())
    assert np.all((true_high - true_low)[left_out] < (high - low).max())
