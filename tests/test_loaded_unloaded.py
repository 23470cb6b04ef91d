"""The loaded/unloaded foundation (UIC 774-3): the closed form by matching exponentials at
ξ = ±l_t, against an independent finite-difference solution of the moving-frame
boundary-value problem and against a fixed-frame time-domain integration."""

import dataclasses

import numpy as np
import pytest
from accuracy import stated, stated_at_least
from scipy.linalg import solve_banded
from timedomain import integrate_fixed_frame

from longtrack.api import solve_case
from longtrack.core.cases import Cases, characteristic_roots, prepare
from longtrack.core.model import PAPER_TRACK, PAPER_TRAIN, load_frequency
from longtrack.loads.models import LOADS
from longtrack.loads.shapes import UniformLoad
from longtrack.solvers.closed import closed_evaluator, summarise_closed
from longtrack.solvers.segmented import segmented_evaluator

UNLOADED_K, LOADED_K = 10e6, 30e6  # the code's elastic slopes: 20 and 60 kN/m over 2 mm


def _cases(speed_kmh=60.0, length=0.75, damping=9033.0, loaded_damping=30000.0,
           loaded_stiffness=LOADED_K, stiffness=UNLOADED_K):
    speed = speed_kmh / 3.6
    return Cases(speed=speed, youngs_modulus=PAPER_TRACK.youngs_modulus,
                 rail_area=PAPER_TRACK.rail_area, mass_per_length=PAPER_TRACK.mass_per_length,
                 foundation_stiffness=stiffness, foundation_damping=damping,
                 half_length=PAPER_TRAIN.half_length, theta0=PAPER_TRAIN.theta0, dtheta=4800.0,
                 omega=load_frequency(speed, length), imperfection_wavenumber=2 * np.pi / length,
                 loaded_stiffness=loaded_stiffness, loaded_damping=loaded_damping)


def _finite_differences(case: Cases, omega: float, density, step, span=4000.0):
    """D U'' + b(ξ) U' − a(ξ) U = −q(ξ) on [−span, span], U = 0 at both ends, second-order
    central differences; a, b take the loaded values under the train, the unloaded ones
    outside, their mean at a node on an edge (as q does).  Independent of the closed form."""
    xi = np.linspace(-span, span, int(round(2 * span / step)) + 1)
    half = float(case.half_length[0])
    inside = np.where(np.abs(np.abs(xi) - half) < step / 2, 0.5, (np.abs(xi) < half) * 1.0)
    v, m, ea = float(case.speed[0]), float(case.mass_per_length[0]), float(
        case.axial_stiffness[0])
    k = case.foundation_stiffness[0] + inside * (case.loaded_stiffness[0]
                                                 - case.foundation_stiffness[0])
    c = case.foundation_damping[0] + inside * (case.loaded_damping[0]
                                               - case.foundation_damping[0])
    d = ea - m * v**2
    b = c * v + 2j * m * v * omega
    a = k - m * omega**2 + 1j * c * omega
    bands = np.zeros((3, xi.size), dtype=complex)
    bands[0, 1:] = (d / step**2 + b / (2 * step))[:-1]      # U_{i+1}
    bands[1, :] = -2 * d / step**2 - a                       # U_i
    bands[2, :-1] = (d / step**2 - b / (2 * step))[1:]       # U_{i−1}
    rhs = -density(xi, inside).astype(complex)
    bands[1, [0, -1]], bands[0, 1], bands[2, -2], rhs[[0, -1]] = 1.0, 0.0, 0.0, 0.0
    return xi, solve_banded((1, 1), bands, rhs)


def _extrapolated(case, omega, density, step):
    """Richardson extrapolation of the second-order solutions on steps h and h/2:
    (4·U_{h/2} − U_h)/3 on the coarse nodes, error O(h⁴)."""
    xi, coarse = _finite_differences(case, omega, density, step)
    _, fine = _finite_differences(case, omega, density, step / 2)
    return xi, (4 * fine[::2] - coarse) / 3


@pytest.mark.parametrize("part", ["constant", "varying in phase", "varying phased"])
def test_closed_form_equals_finite_differences(part):
    case = _cases()
    load = LOADS["distributed_phased"].build(185.0, None) if part == "varying phased" \
        else UniformLoad()
    evaluate = segmented_evaluator(case, load)
    kappa = float(case.imperfection_wavenumber[0])
    if part == "constant":
        omega, amplitude = 0.0, float(case.theta0[0])

        def density(xi, inside):
            return amplitude * inside
    else:
        omega, amplitude = float(case.omega[0]), float(case.dtheta[0])

        def density(xi, inside):
            phase = np.exp(1j * kappa * xi) if part == "varying phased" else 1.0
            return amplitude * inside * phase
    # κ h = 0.17 for the phased load: the extrapolated scheme's error is then ~1e-6.
    xi, reference = _extrapolated(case, omega, density, step=0.02)
    window = np.abs(xi) <= 600.0
    (static, dynamic), = evaluate(xi[window][None, :], (0,))
    closed = static[0] if part == "constant" else dynamic[0]
    scale = np.max(np.abs(reference[window]))
    assert np.max(np.abs(closed - reference[window])) <= stated(3e-7) * scale  # measured 2.75e-7
    # The loaded stretch matters: the uniform track's closed form is ≥ 160 % of the peak off.
    uniform_case = dataclasses.replace(case, loaded_stiffness=case.foundation_stiffness,
                                       loaded_damping=case.foundation_damping)
    prepared = prepare(uniform_case)
    (static, dynamic), = closed_evaluator(prepared.cases, prepared.static, prepared.dynamic,
                                          load)(xi[window][None, :], (0,))
    uniform = static[0] if part == "constant" else dynamic[0]
    # measured 1.64
    assert np.max(np.abs(uniform - reference[window])) >= stated_at_least(1.6) * scale


def test_equal_media_give_the_uniform_closed_form():
    """k_L = k_U and c_L = c_U: the matching adds nothing (rounding only)."""
    case = _cases(loaded_stiffness=UNLOADED_K, loaded_damping=9033.0)
    xi = np.linspace(-400.0, 400.0, 2001)[None, :]
    for load in (UniformLoad(), LOADS["axles_phased"].build(185.0, None)):
        segmented = segmented_evaluator(case, load)(xi, (0, 1))
        uniform = closed_evaluator(case, characteristic_roots(case, np.zeros(1)),
                                   characteristic_roots(case, case.omega), load)(xi, (0, 1))
        for (a, b), (a_ref, b_ref) in zip(segmented, uniform, strict=True):
            assert np.max(np.abs(a - a_ref)) <= 1e-9 * np.max(np.abs(a_ref))
            assert np.max(np.abs(b - b_ref)) <= 1e-9 * np.max(np.abs(b_ref))


def test_summary_uses_the_loaded_track_under_the_train():
    """Deep inside a long, stiffly loaded train u₀ → θ₀/k_L; the stiffer loaded track gives a
    smaller peak than the unloaded one alone, a larger than the loaded one alone."""
    long_train = Cases(**{**{f: getattr(_cases(), f) for f in Cases.__dataclass_fields__},
                          "half_length": 2000.0})
    xi = np.array([[0.0]])
    (a, _), = segmented_evaluator(long_train, UniformLoad())(xi, (0,))
    assert a[0, 0] == pytest.approx(PAPER_TRAIN.theta0 / LOADED_K, rel=1e-9)
    both = summarise_closed(_cases(), UniformLoad())["u_static_max"][0]
    soft = summarise_closed(_cases(loaded_stiffness=UNLOADED_K, loaded_damping=9033.0),
                            UniformLoad())["u_static_max"][0]
    stiff = summarise_closed(_cases(stiffness=LOADED_K, damping=30000.0), UniformLoad()
                             )["u_static_max"][0]
    assert stiff < both < soft


@pytest.mark.parametrize("speed_kmh, length, duration", [
    (60.0, 0.75, 2.5),   # the Fig. 2 case: above cut-off, waves radiate
    (200.0, 0.75, 1.0),  # the Fig. 1 speed
])
def test_closed_form_against_the_fixed_frame_time_domain(speed_kmh, length, duration):
    """A fixed-frame integration in which every cell takes the loaded k, c while the train
    stands on it (no matching enters) reaches the closed form within 0.06 % of the peak
    (measured 4.7e-4 and 5.2e-4)."""
    case = _cases(speed_kmh=speed_kmh, length=length)
    xi, u, final_time = integrate_fixed_frame(
        axial_stiffness=float(case.axial_stiffness[0]), mass=float(case.mass_per_length[0]),
        stiffness=UNLOADED_K, damping=9033.0, half_length=float(case.half_length[0]),
        theta0=float(case.theta0[0]), dtheta=float(case.dtheta[0]),
        omega=float(case.omega[0]), speed=float(case.speed[0]), duration=duration,
        loaded_stiffness=LOADED_K, loaded_damping=30000.0)
    near = np.abs(xi) < 600
    steady = solve_case(case, xi=xi[near]).total(final_time)
    assert np.max(np.abs(u[near] - steady)) <= stated(6e-4) * np.max(np.abs(steady))


def test_command_line_and_config_take_the_loaded_track(capsys):
    """`--foundation loaded_unloaded --k-loaded`: the closed form on that track; the loaded
    values default to the unloaded ones given; a loaded value without the foundation, or a
    solver that cannot do it, is an error naming the option."""
    import json

    from longtrack.cli import main
    assert main(["solve", "--foundation", "loaded_unloaded", "--k", "1e7", "--k-loaded", "3e7",
                 "--c-loaded", "30000", "--json"]) == 0
    result = json.loads(capsys.readouterr().out)
    case = _cases(speed_kmh=60.0)
    expected = summarise_closed(case, UniformLoad())
    assert result["foundation"] == "loaded_unloaded" and result["k_loaded_N_m2"] == 3e7
    assert result["u_total_max_m"] == pytest.approx(expected["u_total_max"][0], rel=1e-12)
    assert main(["solve", "--foundation", "loaded_unloaded", "--k", "1e7", "--json"]) == 0
    same = json.loads(capsys.readouterr().out)
    assert same["k_loaded_N_m2"] == 1e7 and same["c_loaded_Ns_m2"] == 9033.0
    assert main(["solve", "--k-loaded", "3e7"]) == 2
    assert "--k-loaded goes with --foundation loaded_unloaded" in capsys.readouterr().err
    assert main(["solve", "--foundation", "loaded_unloaded", "--solver", "spectral"]) == 2
    assert ("--foundation loaded_unloaded: solver 'spectral' cannot solve the 'loaded_unloaded' "
            "foundation; it solves uniform; use --solver closed") in capsys.readouterr().err


@pytest.mark.parametrize("part, floor", [("varying in phase", 3e-7), ("varying phased", 2e-6)])
def test_a_lightly_damped_loaded_stretch_at_its_cut_off_is_within_its_estimate_or_resonant(
        part, floor):
    """The loaded stretch at its own moving cut-off (L_s = 0.489 m at 60 km/h, k_L = 30,000
    kN/m²) with c_L from 1e-12 to 1 N·s/m²: its two roots nearly merge and the matching
    cancels large terms (at 1e-12 the closed form was 1.7 % off, marked ok).  Every 'ok' row
    within its cancellation estimate of the finite-difference solution, plus that reference's
    own error at this wavelength (*floor*: κh = 0.26 for the phased load); the rest
    'resonant' with an estimate above 1e-6, NaN numbers."""
    from longtrack.core.model import moving_cutoff_frequency
    from longtrack.solvers.closed import MAX_CANCELLATION

    base = _cases()
    speed = float(base.speed[0])
    cutoff = float(moving_cutoff_frequency(LOADED_K, float(base.axial_stiffness[0]),
                                           float(base.mass_per_length[0]), speed))
    load = LOADS["distributed_phased" if part == "varying phased" else "uniform"].build(
        185.0, None)
    statuses = []
    for loaded_damping in (1e-12, 1e-6, 1e-3, 1.0):
        case = _cases(length=2 * np.pi * speed / cutoff, loaded_damping=loaded_damping)
        kappa, amplitude = float(case.imperfection_wavenumber[0]), float(case.dtheta[0])
        summary = summarise_closed(case, load)
        statuses.append(summary["status"][0])
        estimate = summary["cancellation_estimate"][0]
        if statuses[-1] != "ok":
            assert statuses[-1] == "resonant" and estimate > MAX_CANCELLATION
            assert np.isnan(summary["u_total_max"][0])
            continue

        def density(xi, inside, kappa=kappa, amplitude=amplitude):
            phase = np.exp(1j * kappa * xi) if part == "varying phased" else 1.0
            return amplitude * inside * phase

        xi, reference = _extrapolated(case, float(case.omega[0]), density, step=0.02)
        window = np.abs(xi) <= 600.0
        (_, dynamic), = segmented_evaluator(case, load)(xi[window][None, :], (0,))
        error = np.max(np.abs(dynamic[0] - reference[window])) / np.max(np.abs(reference))
        assert error <= estimate + floor, (loaded_damping, error, estimate)
    assert statuses[0] == "resonant" and statuses[-1] == "ok"


def test_an_undamped_loaded_stretch_says_so_on_the_command_line(capsys):
    """c_L = 0 at the loaded stretch's cut-off (c = 9033 outside): the status names the loaded
    stretch and c_L, not an undamped track."""
    from longtrack.cli import main
    assert main(["solve", "--foundation", "loaded_unloaded", "--k", "1e7", "--k-loaded", "3e7",
                 "--c-loaded", "0", "--Ls", "0.48869345838095335"]) == 11
    said = capsys.readouterr().err
    assert "status 'resonant'" in said and "loaded stretch under the train (c_L = 0" in said
    assert "more damping c_L under the train" in said
