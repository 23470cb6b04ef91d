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
