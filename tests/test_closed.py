"""Closed form: eq. (10), the differential equation itself, limits and regimes."""

import dataclasses

import numpy as np
import pytest
from accuracy import stated

import longtrack as lt
from longtrack.core.cases import Cases, characteristic_roots
from longtrack.core.model import beta
from longtrack.solvers.closed import closed_evaluator, paper_eq10

TRACK = lt.PAPER_TRACK
TRAIN = lt.PAPER_TRAIN
UNDAMPED = dataclasses.replace(TRACK, foundation_damping=0.0)


def test_undamped_constant_load_equals_eq10():
    v = 200 / 3.6
    xi = np.linspace(-800, 800, 3201)
    solution = lt.solve(UNDAMPED, TRAIN, v, omega=0.0, dtheta=0.0, xi=xi)
    b = beta(UNDAMPED.foundation_stiffness, UNDAMPED.axial_stiffness, UNDAMPED.mass_per_length, v)
    expected = paper_eq10(xi, TRAIN.theta0, UNDAMPED.foundation_stiffness, b, TRAIN.half_length)
    assert np.max(np.abs(solution.u_static - expected)) <= 1e-12 * expected.max()
    # Eq. (10a) at ξ = 0: θ₀/k·(1 − 1/(ch βl + sh βl)) = θ₀/k·(1 − e^{−βl}); the maximum.
    assert solution.u_static_max == pytest.approx(
        TRAIN.theta0 / UNDAMPED.foundation_stiffness * (1 - np.exp(-b * TRAIN.half_length)),
        rel=1e-12)
    assert solution.xi_at_max == pytest.approx(0.0, abs=1e-6)


@pytest.mark.parametrize("speed_kmh, damping, mass, length", [
    (60, 9033, 653.3, 0.75), (200, 75000, 653.3, 0.3), (300, 0.0, 120.0, 1.2),
    (120, 20000, 120.0, 3.0),
])
def test_closed_form_satisfies_eq12(speed_kmh, damping, mass, length):
    """−D U'' − (cv + 2imvω) U' + (k − mω² + icω) U = Δθ·H(l − |ξ|), checked away from the
    edges with independent finite differences of the closed-form U, and continuity of U and U'
    at the edges."""
    track = dataclasses.replace(TRACK, foundation_damping=damping, mass_per_length=mass)
    imperfection = dataclasses.replace(lt.PAPER_IMPERFECTION, length=length)
    v = speed_kmh / 3.6
    cases = Cases.from_model(track, TRAIN, v, imperfection)
    evaluate = closed_evaluator(cases, characteristic_roots(cases, np.zeros(1)),
                                characteristic_roots(cases, cases.omega), lt.UniformLoad())
    omega = cases.omega[0]
    h = 1e-3
    for centre in (-150.0, -40.0, 0.0, 60.0, 130.0):
        xi = np.array([[centre - h, centre, centre + h]])
        (u0, u), = evaluate(xi, (0,))
        d2 = (u[0, 2] - 2 * u[0, 1] + u[0, 0]) / h**2
        d1 = (u[0, 2] - u[0, 0]) / (2 * h)
        d = track.axial_stiffness - mass * v**2
        residual = (-d * d2 - (damping * v + 2j * mass * v * omega) * d1
                    + (track.foundation_stiffness - mass * omega**2 + 1j * damping * omega)
                    * u[0, 1])
        load = imperfection.dtheta if abs(centre) < TRAIN.half_length else 0.0
        scale = abs(track.foundation_stiffness * u[0, 1]) + imperfection.dtheta
        assert abs(residual - load) < 1e-4 * scale
    for edge in (-TRAIN.half_length, TRAIN.half_length):
        xi = np.array([[edge - 1e-12, edge + 1e-12]])
        (u0, u), (du0, du) = evaluate(xi, (0, 1))
        assert abs(u[0, 1] - u[0, 0]) < 1e-9 * abs(u[0, 0])
        assert abs(du[0, 1] - du[0, 0]) < 1e-6 * np.max(np.abs(du))


def test_constant_load_deep_inside_long_train_tends_to_theta0_over_k():
    long_train = lt.Train(length=5000.0, vertical_load=TRAIN.vertical_load,
                          load_factor=TRAIN.load_factor)
    solution = lt.solve(TRACK, long_train, 100 / 3.6, omega=0.0, dtheta=0.0, xi=np.array([0.0]))
    assert solution.u_static[0] == pytest.approx(TRAIN.theta0 / TRACK.foundation_stiffness,
                                                 rel=1e-12)


def test_supercritical_speed_is_an_error():
    with pytest.raises(lt.SupercriticalSpeedError, match="critical speed"):
        lt.solve(TRACK, TRAIN, TRACK.critical_speed * 1.01, lt.PAPER_IMPERFECTION)
    summary = lt.summarise_cases(
        Cases.from_model(TRACK, TRAIN, np.array([50.0, 3000.0]), lt.PAPER_IMPERFECTION))
    assert list(summary["status"]) == ["ok", "supercritical"]
    assert np.isfinite(summary["u_total_max"][0]) and np.isnan(summary["u_total_max"][1])


def test_undamped_radiating_load_is_the_limit_of_vanishing_damping():
    """c = 0 with ω above cut-off: the closed form gives the limiting-absorption answer, the
    limit c → 0⁺ of the damped one (outgoing waves), not a periodic resonance."""
    v = 60 / 3.6
    xi = np.linspace(-400, 400, 801)
    undamped = lt.solve(UNDAMPED, TRAIN, v, lt.PAPER_IMPERFECTION, xi=xi)
    assert undamped.omega > undamped.omega0
    errors = []
    for damping in (1.0, 0.1):
        damped = lt.solve(dataclasses.replace(UNDAMPED, foundation_damping=damping), TRAIN, v,
                          lt.PAPER_IMPERFECTION, xi=xi)
        errors.append(np.max(np.abs(damped.u_dynamic - undamped.u_dynamic)))
    scale = undamped.u_dyn_amp_max
    assert errors[1] < 1e-3 * scale
    assert errors[1] < errors[0] / 5  # converges as c → 0⁺
    # Outgoing waves: |U| is constant ahead of and behind the train (no decay, no growth).
    ahead = np.abs(undamped.u_dynamic[xi > 200])
    assert np.ptp(ahead) < 1e-9 * ahead.max()
    with pytest.raises(lt.NoDecayError):
        lt.solve(UNDAMPED, TRAIN, v, lt.PAPER_IMPERFECTION, solver="spectral")


def test_maxima_are_of_the_continuous_functions():
    """The summary maxima equal a brute-force maximum on a very fine grid (1 mm), never less."""
    track = dataclasses.replace(TRACK, foundation_damping=30000.0, mass_per_length=120.0)
    solution = lt.solve(track, TRAIN, 250 / 3.6, lt.PAPER_IMPERFECTION,
                        xi=np.arange(-TRAIN.half_length, TRAIN.half_length + 1e-9, 1e-3))
    brute = np.max(np.abs(solution.u_static) + np.abs(solution.u_dynamic))
    assert solution.u_total_max >= brute * (1 - 1e-13)
    assert solution.u_total_max == pytest.approx(brute, rel=1e-8)
    force = np.max(np.abs(solution.normal_force_static) + np.abs(solution.normal_force_dynamic))
    assert solution.N_total_max == pytest.approx(force, rel=1e-8)
    assert solution.N_total_max >= force * (1 - 1e-13)


def test_batch_maxima_never_miss_a_peak_over_the_papers_ranges():
    """Against a 5 mm brute-force search over the train, for random cases over the paper's
    ranges (including fast, short imperfections whose edge waves make many local maxima)."""
    rng = np.random.default_rng(11)
    n = 40
    speed = rng.uniform(10, 300, n) / 3.6
    cases = Cases(speed=speed, youngs_modulus=2.1e11, rail_area=0.015374,
                  mass_per_length=rng.choice([120.0, 653.3], n),
                  foundation_stiffness=rng.uniform(4e6, 6e6, n),
                  foundation_damping=rng.uniform(9033, 75000, n), half_length=92.5,
                  theta0=4844.0, dtheta=4800.0,
                  omega=2 * np.pi * speed / rng.uniform(0.05, 1.2, n))
    summary = lt.summarise_cases(cases)
    xi = np.linspace(-92.5, 92.5, 37001)[None, :]
    for i in range(n):
        case = cases.subset([i])
        evaluate = closed_evaluator(case, characteristic_roots(case, np.zeros(1)),
                                    characteristic_roots(case, case.omega), lt.UniformLoad())
        (u0, u), (du0, du) = evaluate(xi, (0, 1))
        brute = np.max(np.abs(u0) + np.abs(u))
        force = np.max(np.abs(du0) + np.abs(du)) * case.axial_stiffness[0]
        assert summary["u_total_max"][i] >= brute * (1 - 1e-12)
        assert summary["N_total_max"][i] >= force * (1 - 1e-12)
        assert summary["u_total_max"][i] <= brute * (1 + 1e-6)  # 5 mm is close already


def _near_equal_peaks(xi, orders, static=True, dynamic=True):
    """B(ξ) = (1 + 10⁻³ ξ/100)(1.5 + 0.5 cos kξ), k = 2π/0.7317 rad/m, on 0–100 m: 137 peaks
    whose heights rise by 10⁻³ from first to last, far less than a grid sampling them at
    0.5/k spacing loses (up to ≈ 1 %): which grid sample is highest is set by where the grid
    falls, not by the peaks.  Derivatives by hand."""
    k = 2 * np.pi / 0.7317
    ramp, slope = 1 + 1e-5 * xi, 1e-5
    wave = 1.5 + 0.5 * np.cos(k * xi)
    d_wave = -0.5 * k * np.sin(k * xi)
    d2_wave = -0.5 * k**2 * np.cos(k * xi)
    by_order = {0: ramp * wave, 1: slope * wave + ramp * d_wave,
                2: 2 * slope * d_wave + ramp * d2_wave, 3: None}
    return [(np.zeros_like(xi), by_order[q].astype(complex)) for q in orders]


def test_the_maximum_is_the_global_one_among_near_equal_peaks(monkeypatch):
    """Hand-derived: the global maximum of _near_equal_peaks on [0, 100 m] is just past the
    last crest c = 136·0.7317 m, at c + δ with sin kδ = 2·10⁻⁵/((1 + 10⁻⁵ c)·0.5 k) to first
    order (δ ≈ 5·10⁻⁷ m; the error of that is of order δ³k⁴, 10⁻¹³).  Found to the last bit;
    refining only the three best grid samples (NEAR_MAXIMA = 0) misses it by more than 5e-6."""
    from longtrack.core import maxima

    k = 2 * np.pi / 0.7317
    grid = maxima.search_grid(np.zeros(1), np.full(1, 100.0), int(np.ceil(100 * k / 0.5)) + 1)
    crest = 136 * 0.7317
    shift = 2e-5 / ((1 + 1e-5 * crest) * 0.5 * k**2)
    exact = (1 + 1e-5 * (crest + shift)) * (1.5 + 0.5 * np.cos(k * shift))
    found = maxima.maximise(_near_equal_peaks, grid, static=False)
    assert found.value[0] == exact  # to the last bit
    assert found.location[0] == pytest.approx(crest, abs=1e-6)
    monkeypatch.setattr(maxima, "NEAR_MAXIMA", 0.0)
    blind = maxima.maximise(_near_equal_peaks, grid, static=False)
    assert blind.value[0] < exact * (1 - 5e-6)


def _dense_maximum(evaluate, order, value, half_length, axles):
    """An independent global maximum of value(a⁽ᵠ⁾, B⁽ᵠ⁾) over the train: 200,001 points over
    ±(l_t + 2 m) with every axle's ξ and the floats either side of it (the kinks where a point
    load's force jumps), the 40 best samples each refined by SciPy's bounded Brent search
    within its neighbours."""
    from scipy.optimize import minimize_scalar

    axles = np.asarray(axles)
    xi = np.sort(np.concatenate([np.linspace(-half_length - 2, half_length + 2, 200_001),
                                 axles, np.nextafter(axles, -np.inf),
                                 np.nextafter(axles, np.inf)]))
    ((a, b),) = evaluate(xi[None, :], (order,))
    sampled = value(a[0], b[0])

    def minus(x):
        ((a, b),) = evaluate(np.array([[x]]), (order,))
        return -float(value(a[0, 0], b[0, 0]))

    best = float(np.max(sampled))
    for i in np.argsort(sampled)[-40:]:
        lower, upper = xi[max(i - 1, 0)], xi[min(i + 1, xi.size - 1)]
        found = minimize_scalar(minus, bounds=(lower, upper), method="bounded",
                                options={"xatol": 1e-10})
        best = max(best, -float(found.fun))
    return best


@pytest.mark.parametrize("seed", range(8))
def test_phased_axle_maxima_are_global_against_an_independent_search(seed):
    """8 to 40 axles at their own phases, irregularly spaced over a random part of the train,
    30–350 km/h, L_s 0.1–5 m (log-uniform), k 1–100 MN/m², c 0–30 kN·s/m², m 120–700 kg/m:
    u_total_max, u_dyn_amp_max and N_total_max within 1e-15 of an independent dense search
    (:func:`_dense_maximum`: both evaluate the same closed form, so they agree to its rounding;
    measured ≤ 2.2e-16), and never below it by more than rounding."""
    from longtrack.core.cases import prepare
    from longtrack.loads.models import LOADS
    from longtrack.solvers.closed import closed_form_evaluator

    rng = np.random.default_rng(seed)
    spread = rng.uniform(30.0, 92.0)
    positions = tuple(np.sort(rng.uniform(-spread, spread, int(rng.integers(8, 41)))))
    load = LOADS["axles_phased"].build(185.0, positions)
    track = lt.Track(2.1e11, 0.015374, rng.uniform(120.0, 700.0),
                     float(np.exp(rng.uniform(np.log(1e6), np.log(1e8)))), rng.uniform(0, 3e4))
    imperfection = lt.Imperfection(float(np.exp(rng.uniform(np.log(0.1), np.log(5.0)))),
                                   10e-6, 1.2e9, 0.2)
    cases = lt.Cases.from_model(track, lt.PAPER_TRAIN, np.array([rng.uniform(30, 350) / 3.6]),
                                imperfection)
    summary = lt.summarise_cases(cases, load=load)
    assert summary["status"][0] == "ok"
    prepared = prepare(cases)
    evaluate = closed_form_evaluator(prepared.cases, prepared.static, prepared.dynamic, load)
    axial = float(cases.axial_stiffness[0])
    parts = {"u_total_max": (0, lambda a, b: np.abs(a.real) + np.abs(b)),
             "u_dyn_amp_max": (0, lambda a, b: np.abs(b)),
             "N_total_max": (1, lambda a, b: axial * (np.abs(a.real) + np.abs(b)))}
    for name, (order, value) in parts.items():
        reference = _dense_maximum(evaluate, order, value, float(cases.half_length[0]),
                                   positions)
        assert summary[name][0] == pytest.approx(reference, rel=stated(1e-15), abs=0), name
        assert summary[name][0] >= reference * (1 - 1e-12), name


def test_the_crest_a_tester_found_missed_under_eight_phased_axles_is_found():
    """The layout of issue #31 (8 axles at −80, −77.3, −60.1, −57.4, 10, 12.7, 70.2, 72.9 m;
    143 km/h, k = 4.5 MN/m², c = 21 kN·s/m², m = 653.33 kg/m, L_s = 0.52 m, θ₀ = 4840 N/m,
    Δθ = 4800 N/m): max|U| was 3.003276e-4 m at ξ = −60.1 m, 2.8e-4 below a dense search's
    crest, with an estimate of 0.035 and status ok.  Now :func:`_dense_maximum`'s value to the
    last bit: the crest is the kink at ξ = −60.1 m, which both searches evaluate."""
    from longtrack.loads.phased import PhasedLoad

    positions = (-80.0, -77.3, -60.1, -57.4, 10.0, 12.7, 70.2, 72.9)
    load = PhasedLoad(lt.AxleLoads(positions))
    speed, length = 143 / 3.6, 0.52
    cases = Cases(speed=speed, youngs_modulus=2.1e11, rail_area=0.015374,
                  mass_per_length=653.33, foundation_stiffness=4.5e6,
                  foundation_damping=21e3, half_length=92.5, theta0=4840.0, dtheta=4800.0,
                  omega=2 * np.pi * speed / length, imperfection_wavenumber=2 * np.pi / length)
    found = lt.summarise_cases(cases, load=load)
    evaluate = closed_evaluator(cases, characteristic_roots(cases, np.zeros(1)),
                                characteristic_roots(cases, cases.omega), load)
    reference = _dense_maximum(evaluate, 0, lambda a, b: np.abs(b), 92.5, positions)
    assert found["status"][0] == "ok"
    assert found["u_dyn_amp_max"][0] == reference
    assert found["xi_at_max"][0] == -60.1


@pytest.mark.parametrize("wheelbase_over_Ls, pivots_over_Ls", [(8.0, 20.0), (8.0, 21.0),
                                                               (7.0, 20.0)])
def test_a_peak_just_behind_an_axle_is_found(wheelbase_over_Ls, pivots_over_Ls):
    """The 28 axles of the assumed EMU-250 at their own phases (60 km/h, L_s = 0.75 m, c = 9033
    N·s/m², bogie geometry of three cells of the report's cancellation map): max|U| peaks
    between grid points a few tenths of a metre behind an axle.  The search holds each axle's
    ξ and the float just below it; whichever of the two, equal to rounding, is the grid's
    local maximum, Newton from it climbs only its own side, so both are refined (without the
    twin these cells came out 2.3e-5 to 1.5e-4 low, with a search estimate of 0).  Against an
    independent search (a grid of 200,001 points, its 40 best samples refined by SciPy's
    bounded Brent search, :func:`_dense_maximum`) the value is never lower than the
    reference's, to rounding."""
    from longtrack.loads.axles import axle_layout
    from longtrack.loads.phased import PhasedLoad

    length = 0.75
    positions = tuple(axle_layout(185.0, 7, pivots_over_Ls * length, wheelbase_over_Ls * length))
    load = PhasedLoad(lt.AxleLoads(positions))
    cases = lt.Cases.from_model(lt.Track(2.1e11, 0.015374, 653.3, 6e6, 9033.0), lt.PAPER_TRAIN,
                                60 / 3.6, lt.Imperfection(length, 10e-6, 1.2e9, 0.2))
    found = lt.summarise_cases(cases, load=load)["u_dyn_amp_max"][0]
    evaluate = closed_evaluator(cases, characteristic_roots(cases, np.zeros(1)),
                                characteristic_roots(cases, cases.omega), load)
    reference = _dense_maximum(evaluate, 0, lambda a, b: np.abs(b), 92.5, positions)
    assert found >= reference * (1 - 1e-12)


@pytest.mark.parametrize("phased", [False, True])
def test_the_varying_amplitude_alone_is_the_full_summary_s_to_the_bit(phased):
    """summarise_closed(..., dynamic_only=True), the cancellation map's one search of six
    (3.7× faster), gives the full summary's u_dyn_amp_max bit for bit, an estimate no larger
    (that search's alone), and no other number (NaN)."""
    from longtrack.loads.axles import AxleLoads, axle_layout
    from longtrack.loads.phased import PhasedLoad
    from longtrack.solvers.closed import summarise_closed

    cases = lt.Cases.from_model(lt.Track(2.1e11, 0.015374, 653.3, 6e6, 9033.0), lt.PAPER_TRAIN,
                                np.array([60 / 3.6, 160 / 3.6]),
                                lt.Imperfection(0.75, 10e-6, 1.2e9, 0.2))
    load = AxleLoads(tuple(axle_layout(185.0, 7, 16.5, 2.5)))
    load = PhasedLoad(load) if phased else load
    full = summarise_closed(cases, load)
    alone = summarise_closed(cases, load, dynamic_only=True)
    assert np.array_equal(alone["u_dyn_amp_max"], full["u_dyn_amp_max"])
    assert (alone["error_estimate"] <= full["error_estimate"]).all()  # one search of its six
    assert np.isnan(alone["u_total_max"]).all() and np.isnan(alone["N_total_max"]).all()
    assert list(alone["status"]) == list(full["status"]) == ["ok", "ok"]
