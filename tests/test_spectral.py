"""Spectral and paper 4×4 solvers against the closed form and each other."""

import dataclasses

import numpy as np
import pytest
from accuracy import stated, stated_at_least

import longtrack as lt
from longtrack.core.model import beta
from longtrack.solvers.closed import paper_eq10

TRACK = lt.PAPER_TRACK
TRAIN = lt.PAPER_TRAIN
IMPERFECTION = lt.PAPER_IMPERFECTION


def _profile_error(solution, reference):
    """max over ξ of |Δu₀| + |ΔU| relative to the reference's total maximum."""
    difference = (np.abs(solution.u_static - reference.u_static)
                  + np.abs(solution.u_dynamic - reference.u_dynamic))
    return float(np.max(difference) / reference.u_total_max)


def test_eq10_against_spectral_at_zero_frequency_undamped():
    track = dataclasses.replace(TRACK, foundation_damping=0.0)
    v = 150 / 3.6
    spectral = lt.solve(track, TRAIN, v, omega=0.0, dtheta=0.0, solver="spectral",
                        tolerance=1e-8)
    b = beta(track.foundation_stiffness, track.axial_stiffness, track.mass_per_length, v)
    exact = paper_eq10(spectral.xi, TRAIN.theta0, track.foundation_stiffness, b,
                       TRAIN.half_length)
    assert np.max(np.abs(spectral.u_static - exact)) / exact.max() <= 1e-6


def _random_cases(seed, count):
    rng = np.random.default_rng(seed)
    for _ in range(count):
        yield dict(
            speed=rng.uniform(0, 300) / 3.6,
            stiffness=10 ** rng.uniform(np.log10(2e6), np.log10(2e7)),
            damping=10 ** rng.uniform(np.log10(5e3), np.log10(1.5e5)),
            length=10 ** rng.uniform(np.log10(0.3), np.log10(15.0)),
            mass=rng.choice([120.0, 653.3]),
        )


@pytest.mark.parametrize("params", list(_random_cases(20261214, 10)), ids=lambda p: (
    f"v{p['speed'] * 3.6:.0f}-k{p['stiffness']:.2g}-c{p['damping']:.2g}-Ls{p['length']:.2g}"
    f"-m{p['mass']:.0f}"))
def test_closed_against_spectral_automatic(params):
    """The automatic spectral solver takes the uniform load's jumps in closed form, so the
    independent check is the plain Fourier series of the whole load (the paper's method) on
    a period and a number of modes longer and finer than the automatic choice."""
    track = dataclasses.replace(TRACK, foundation_stiffness=params["stiffness"],
                                foundation_damping=params["damping"],
                                mass_per_length=params["mass"])
    imperfection = dataclasses.replace(IMPERFECTION, length=params["length"])
    auto = lt.solve(track, TRAIN, params["speed"], imperfection, solver="spectral")
    plain = lt.Discretisation(2 * auto.details["period"], 16 * int(auto.details["modes"]))
    spectral = lt.solve(track, TRAIN, params["speed"], imperfection, solver="spectral",
                        discretisation=plain)
    closed = lt.solve(track, TRAIN, params["speed"], imperfection, xi=spectral.xi)
    for name in ("u_total_max", "N_total_max"):
        assert getattr(auto, name) == pytest.approx(getattr(closed, name), rel=1e-4)
    assert spectral.error_estimate <= 1e-4
    error = _profile_error(spectral, closed)
    assert error <= 1e-4
    assert error <= spectral.error_estimate  # the estimate does not flatter
    for name in ("u_static_max", "u_dyn_amp_max", "u_total_max"):
        assert getattr(spectral, name) == pytest.approx(getattr(closed, name), rel=1e-4)
    for name in ("N_static_max", "N_total_max"):
        deviation = abs(getattr(spectral, name) / getattr(closed, name) - 1)
        assert deviation <= spectral.details["force_error_estimate"]


@pytest.mark.parametrize("load_name", ["axles", "sampled"])
def test_other_load_distributions_closed_against_spectral(load_name):
    track = dataclasses.replace(TRACK, foundation_damping=40000.0)
    if load_name == "axles":
        load = lt.AxleLoads()
        reference_load = load
    else:  # a sampled constant shape is the uniform load exactly
        load = lt.SampledLoad.from_callable(np.ones_like, TRAIN.half_length, points=257)
        reference_load = lt.UniformLoad()
    spectral = lt.solve(track, TRAIN, 160 / 3.6, IMPERFECTION, solver="spectral", load=load)
    closed = lt.solve(track, TRAIN, 160 / 3.6, IMPERFECTION, xi=spectral.xi,
                      load=reference_load)
    assert _profile_error(spectral, closed) <= 1e-4
    assert spectral.u_total_max == pytest.approx(closed.u_total_max, rel=1e-4)


def test_axle_loads_tend_to_uniform_far_from_the_train():
    """28 equal point loads carry the same total force as the uniform load: far ahead the
    displacement is the same to the size of the axle spacing relative to the decay length."""
    track = dataclasses.replace(TRACK, foundation_damping=40000.0)
    xi = np.array([250.0, 300.0])
    axles = lt.solve(track, TRAIN, 100 / 3.6, omega=0.0, dtheta=0.0, load=lt.AxleLoads(), xi=xi)
    uniform = lt.solve(track, TRAIN, 100 / 3.6, omega=0.0, dtheta=0.0, xi=xi)
    assert axles.u_static == pytest.approx(uniform.u_static, rel=0.05)
    assert axles.u_static_max > uniform.u_static_max  # peaks under the axles


@pytest.mark.parametrize("damping", [9033.0, 75000.0])
def test_paper_4x4_equals_spectral_at_same_period_and_modes(damping):
    track = dataclasses.replace(TRACK, foundation_damping=damping)
    for speed_kmh, length in ((60, 0.75), (200, 1.1)):
        paper = lt.solve(track, TRAIN, speed_kmh / 3.6, dataclasses.replace(
            IMPERFECTION, length=length), solver="paper")
        spectral = lt.solve(track, TRAIN, speed_kmh / 3.6, dataclasses.replace(
            IMPERFECTION, length=length), solver="spectral",
            discretisation=lt.PAPER_DISCRETISATION)
        np.testing.assert_array_equal(paper.xi, spectral.xi)
        difference = np.max(np.abs(paper.u_dynamic - spectral.u_dynamic))
        assert difference <= 1e-9 * np.max(np.abs(spectral.u_dynamic))
        assert paper.u_dyn_amp_max == pytest.approx(spectral.u_dyn_amp_max, rel=1e-9)


@pytest.mark.parametrize("length", [0.75, 1.5])  # ω above and below the cut-off ω₀
def test_printed_p1_is_wrong_and_derived_p1_is_right(length):
    """With the printed P₁ the bar acts as a negative spring (below cut-off P₁ vanishes at
    Ω² = (k − mω²)/(EA − mv²)): the profile is wrong by ≥ 5 % of its peak."""
    track = dataclasses.replace(TRACK, foundation_damping=75000.0)  # small wrap-around error
    imperfection = dataclasses.replace(IMPERFECTION, length=length)
    corrected = lt.solve(track, TRAIN, 60 / 3.6, imperfection, solver="paper")
    printed = lt.solve(track, TRAIN, 60 / 3.6, imperfection, solver="paper", p1="printed")
    closed = lt.solve(track, TRAIN, 60 / 3.6, imperfection, xi=corrected.xi)
    corrected_error = np.max(np.abs(corrected.u_dynamic - closed.u_dynamic)) / np.max(
        np.abs(closed.u_dynamic))
    printed_error = np.max(np.abs(printed.u_dynamic - closed.u_dynamic)) / np.max(
        np.abs(closed.u_dynamic))
    assert corrected_error <= 1e-3
    assert printed_error >= stated_at_least(0.05)


def test_paper_period_error_estimate_tracks_true_error_for_light_damping():
    """λ = 780 m, n = 1000 with c = 9033 N·s/m²: the waves radiated by the varying load wrap
    around the period; the estimate must expose it, within a factor 2 of the true error."""
    spectral = lt.solve(TRACK, TRAIN, 60 / 3.6, IMPERFECTION, solver="spectral",
                        discretisation=lt.PAPER_DISCRETISATION)
    closed = lt.solve(TRACK, TRAIN, 60 / 3.6, IMPERFECTION, xi=spectral.xi)
    true_error = _profile_error(spectral, closed)
    assert true_error > 1e-2  # the paper's choice is not converged here
    assert 0.5 <= spectral.error_estimate / true_error <= 2.0
    # The relative error of the Fig. 2 quantity itself is of the same order.
    assert abs(spectral.u_total_max / closed.u_total_max - 1) > 1e-2


def test_period_shorter_than_train_is_rejected():
    with pytest.raises(ValueError, match="period must exceed the train"):
        lt.solve(TRACK, TRAIN, 30.0, IMPERFECTION, solver="spectral",
                 discretisation=lt.Discretisation(period=150.0, modes=200))


def test_the_papers_discretisation_is_off_by_up_to_3_percent_along_fig2():
    """The README and the report say the paper's λ = 780 m, n = 1000 is off by up to 3 % along
    the Fig. 2 curves, against the closed form.  The worst curve is the lightly damped one
    with the rails and sleepers' mass (c = 9033 N·s/m², 653.3 kg/m; measured 3.1 % at
    L_s = 0.68 m; the others ≤ 0.05 %); the error is the period: λ = 3 km with the same n is
    within 10⁻⁵ there."""
    track = dataclasses.replace(TRACK, mass_per_length=653.3, foundation_damping=9033.0)
    each = [lt.Cases.from_model(track, TRAIN, 60 / 3.6,
                                lt.Imperfection(length, 10e-6, 1.2e9, 0.2))
            for length in np.linspace(0.3, 1.2, 91)]
    cases = lt.Cases(**{name: np.concatenate([getattr(c, name) for c in each])
                        for name in lt.Cases.__dataclass_fields__})
    closed = lt.summarise_cases(cases)["u_total_max"]
    worst = {}
    for period in (780.0, 3000.0):
        paper = lt.summarise_cases(cases, "spectral",
                                   discretisation=lt.Discretisation(period, 1000))
        worst[period] = np.max(np.abs(paper["u_total_max"] / closed - 1))
    assert 0.025 <= worst[780.0] <= stated(0.035)  # "up to 3 %" (2.5–3.5 %)
    assert worst[3000.0] <= 1e-5


@pytest.mark.parametrize("modes", [37, 1000])
def test_the_direct_sum_at_points_equals_the_fft_on_its_grid(modes):
    """SpectralSeries.evaluate (the series summed at any ξ, its modes taken in runs) against
    the inverse FFT (SpectralSeries.on_grid) at the FFT's own points, for u₀, U and their
    first two derivatives: the same series by two methods, equal to rounding.  The mode counts
    leave the last run part-filled (2n+1 = 75 and 2001 modes in runs of 9 and 45)."""
    from longtrack.solvers.series import SpectralSeries

    speeds = np.array([30.0, 120.0, 250.0]) / 3.6
    cases = lt.Cases.from_model(dataclasses.replace(TRACK, foundation_damping=30000.0), TRAIN,
                                speeds, IMPERFECTION)
    series = SpectralSeries.build(cases, lt.AxleLoads(), lt.Discretisation(780.0, modes))
    grid = np.broadcast_to(series.grid, (len(cases), series.grid.size))
    for (u0_fft, u_fft), (u0_sum, u_sum) in zip(series.on_grid((0, 1, 2)),
                                                  series.evaluate(grid, (0, 1, 2)), strict=True):
        for fft, direct in ((u0_fft, u0_sum), (u_fft, u_sum)):
            scale = np.max(np.abs(fft), axis=1, keepdims=True)
            assert np.all(np.abs(direct - fft) <= 1e-11 * scale)


def test_a_points_value_does_not_depend_on_the_points_beside_it():
    """SpectralSeries.evaluate gives each point the same bits whether it is evaluated alone, with
    any number of others or in any order, and whatever the other cases of the batch: the
    maxima search evaluates as many candidates per case as the batch's case with the most, so
    anything else would make a study's numbers depend on its chunks."""
    from longtrack.solvers.series import SpectralSeries

    speeds = np.array([30.0, 120.0, 250.0]) / 3.6
    cases = lt.Cases.from_model(dataclasses.replace(TRACK, foundation_damping=30000.0), TRAIN,
                                speeds, IMPERFECTION)
    series = SpectralSeries.build(cases, lt.AxleLoads(), lt.Discretisation(780.0, 1000))
    alone = SpectralSeries.build(cases.subset(np.array([1])), lt.AxleLoads(),
                                 lt.Discretisation(780.0, 1000))
    rng = np.random.default_rng(1)
    xi = rng.uniform(-100.0, 100.0, (3, 40))
    reference = series.evaluate(xi, (0, 1, 2))
    order = rng.permutation(40)
    for points, got in ((slice(0, 7), series.evaluate(xi[:, :7], (0, 1, 2))),
                        (order, series.evaluate(xi[:, order], (0, 1, 2)))):
        for (u0, u), (u0_got, u_got) in zip(reference, got, strict=True):
            assert np.array_equal(u0[:, points], u0_got) and np.array_equal(u[:, points], u_got)
    for (u0, u), (u0_got, u_got) in zip(reference, alone.evaluate(xi[1:2], (0, 1, 2)),
                                        strict=True):
        assert np.array_equal(u0[1], u0_got[0]) and np.array_equal(u[1], u_got[0])
