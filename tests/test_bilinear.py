"""The constant load on the code's bilinear track: the moving-frame steady state against the
linear closed form while elastic, and against an independent fixed-frame quasi-static passage
of the train (incremental, each node with its own slip history) where the track slips."""

import numpy as np
import pytest
from accuracy import stated
from scipy.linalg import solve_banded

from longtrack.core.cases import Cases
from longtrack.core.model import PAPER_TRACK, PAPER_TRAIN
from longtrack.core.resistance import CODE_RESISTANCE, Bilinear
from longtrack.loads.shapes import UniformLoad
from longtrack.solvers.bilinear import bilinear_steady_state
from longtrack.solvers.segmented import segmented_evaluator

EA, MASS, HALF = PAPER_TRACK.axial_stiffness, PAPER_TRACK.mass_per_length, PAPER_TRAIN.half_length


def test_elastic_steady_state_is_the_linear_closed_form():
    """Braking 20 kN/m on the code's loaded/unloaded ballast stays below 2 mm: the steady state
    is the linear closed form on k = 10,000, k_L = 30,000 kN/m² (1e-6 of the peak)."""
    speed, damping = 60 / 3.6, 9033.0
    state = bilinear_steady_state(axial_stiffness=EA, mass=MASS, speed=speed, damping=damping,
                                  half_length=HALF, load=20e3,
                                  unloaded=CODE_RESISTANCE["ballast_unloaded"],
                                  loaded=CODE_RESISTANCE["ballast_loaded"], step=0.05)
    assert state.status == "ok" and np.all(np.abs(state.displacement) < 0.002)
    case = Cases(speed=speed, youngs_modulus=PAPER_TRACK.youngs_modulus,
                 rail_area=PAPER_TRACK.rail_area, mass_per_length=MASS,
                 foundation_stiffness=10e6, foundation_damping=damping, half_length=HALF,
                 theta0=20e3, dtheta=0.0, omega=0.0, loaded_stiffness=30e6)
    near = np.abs(state.xi) <= 300
    (a, _), = segmented_evaluator(case, UniformLoad())(state.xi[near][None, :], (0,))
    error = np.max(np.abs(state.displacement[near] - a[0]))  # measured 4.5e-7 of the peak
    assert error <= stated(1e-6) * np.max(np.abs(a))
    assert abs(state.residual_creep) <= 1e-9  # nothing slipped: nothing left behind


def _clipped_law(u, slip, k, r_max):
    """The bilinear law, vectorised and written apart from the solvers' return mapping: the
    trial force clipped to ±r_max, the excess taken up as slip.  Returns (r, u_p)."""
    trial = k * (u - slip)
    resistance = np.clip(trial, -r_max, r_max)
    return resistance, slip + (trial - resistance) / k


def _quasi_static_passage(*, load, resistance, travel, dx=0.5, pad=500.0):
    """EA u_xx − r = −q(x − x_c) at every position x_c of the train, moved by dx from rest
    (the train first appears at x_c = −l_t); r by the return mapping of each node's own history
    (Newton with the tangent stiffness at each position).  Returns ξ = x − x_c and u."""
    x = np.arange(-2 * HALF - pad, travel + pad + dx / 2, dx)
    u = np.zeros_like(x)
    slip = np.zeros_like(x)
    k, r_max = resistance.stiffness, resistance.plastic_resistance
    count = x.size
    for centre in np.arange(-HALF, travel + dx / 2, dx):
        distance = np.abs(x - centre)
        q = load * np.where(np.abs(distance - HALF) < dx / 2, 0.5, distance < HALF)
        for _ in range(50):
            r, new_slip = _clipped_law(u, slip, k, r_max)
            tangent = np.where(new_slip != slip, 0.0, k)
            residual = np.zeros_like(u)
            residual[1:-1] = EA * (u[2:] - 2 * u[1:-1] + u[:-2]) / dx**2 - r[1:-1] + q[1:-1]
            bands = np.zeros((3, count))
            bands[0, 2:] = EA / dx**2
            bands[1, 1:-1] = -2 * EA / dx**2 - tangent[1:-1]
            bands[2, :-2] = EA / dx**2
            bands[1, 0] = bands[1, -1] = 1.0
            delta = solve_banded((1, 1), bands, -residual)
            u = u + delta
            if np.max(np.abs(delta)) <= 1e-12:
                break
        _, slip = _clipped_law(u, slip, k, r_max)
    return x - centre, u


@pytest.mark.parametrize("load, resistance", [
    (25e3, CODE_RESISTANCE["ballast_unloaded"]),   # partly plastic: slips mid-train
    (35e3, CODE_RESISTANCE["ballast_unloaded"]),   # SW/2 braking beyond the 20 kN/m plateau
])
def test_plastic_steady_state_against_a_quasi_static_passage(load, resistance):
    """At a walking pace (inertia and damping ≤ 1e-4 of the stiffness terms) the moving-frame
    steady state equals the fixed-frame incremental passage within 0.2 % of the peak (measured
    1.7e-4 at 25 kN/m, 1.6e-3 at 35 kN/m), and the residual creep behind the train is what the
    passage leaves there (within 0.2 %; measured 9e-5, 1.6e-3).  The passage approaches
    its steady state slowly (after 400 m of travel it is 24 % off, after 1200 m 0.5 %): it
    runs 2000 m."""
    state = bilinear_steady_state(axial_stiffness=EA, mass=MASS, speed=1.0, damping=9033.0,
                                  half_length=HALF, load=load, unloaded=resistance, step=1.0)
    assert state.status == "ok"
    assert np.max(np.abs(state.displacement)) > resistance.elastic_limit  # it does slip
    xi, u = _quasi_static_passage(load=load, resistance=resistance, travel=2000.0, dx=1.0)
    near = (xi >= -300) & (xi <= 300)
    steady = np.interp(xi[near], state.xi, state.displacement)
    peak = np.max(np.abs(steady))
    assert np.max(np.abs(u[near] - steady)) <= stated(2e-3) * peak
    assert state.residual_creep == pytest.approx(u[near][0], rel=stated(2e-3), abs=0)
    assert abs(state.residual_creep) > 1e-5


def test_bad_input_is_refused():
    with pytest.raises(ValueError, match="not below the critical speed"):
        bilinear_steady_state(axial_stiffness=EA, mass=MASS, speed=3000.0, damping=0.0,
                              half_length=HALF, load=20e3, unloaded=Bilinear(20e3))


def test_rail_force_peaks_at_the_train_ends_as_the_closed_form():
    """While elastic, the largest rail force equals the closed form's max|N| (which sits at a
    train end, where u″ jumps) within 1e-3."""
    from longtrack.solvers.closed import summarise_closed
    speed = 60 / 3.6
    state = bilinear_steady_state(axial_stiffness=EA, mass=MASS, speed=speed, damping=9033.0,
                                  half_length=HALF, load=20e3,
                                  unloaded=CODE_RESISTANCE["ballast_unloaded"],
                                  loaded=CODE_RESISTANCE["ballast_loaded"], step=0.5)
    case = Cases(speed=speed, youngs_modulus=PAPER_TRACK.youngs_modulus,
                 rail_area=PAPER_TRACK.rail_area, mass_per_length=MASS,
                 foundation_stiffness=10e6, foundation_damping=9033.0, half_length=HALF,
                 theta0=20e3, dtheta=0.0, omega=0.0, loaded_stiffness=30e6)
    expected = summarise_closed(case, UniformLoad())["N_total_max"][0]
    assert np.max(np.abs(state.rail_force)) == pytest.approx(expected, rel=1e-3)


def test_command_line_bilinear_constant_load(capsys):
    """`--foundation bilinear --dtheta 0`: r_max = k·u₀ each side, the library's steady state
    under SI keys with the residual creep; with the varying load, its periodic state (the
    default) or the time domain (--nonlinear-method time_domain)."""
    import json

    from longtrack.cli import main
    assert main(["solve", "--foundation", "bilinear", "--dtheta", "0", "--theta0", "25000",
                 "--k", "1e7", "--speed-kmh", "3.6", "--json"]) == 0
    result = json.loads(capsys.readouterr().out)
    state = bilinear_steady_state(axial_stiffness=EA, mass=MASS, speed=1.0, damping=9033.0,
                                  half_length=HALF, load=25e3,
                                  unloaded=CODE_RESISTANCE["ballast_unloaded"])
    assert result["r_max_N_m"] == pytest.approx(20e3)
    assert result["residual_creep_m"] == pytest.approx(state.residual_creep, rel=1e-9)
    assert result["beyond_elastic_limit"] is True and result["status"] == "ok"
    # A varying load: elastic at the paper's case (1.8 mm < 2 mm), so the linear closed form's
    # peak, and no slip left behind, by the periodic state and by a passage.  (The travel
    # must exceed the train's length + 300 m, as in a study; on a 1 m grid: 3.2e-4 from the
    # closed form, 3 CPU-s where the default 0.5 m took 10.)
    assert main(["solve", "--foundation", "bilinear", "--nonlinear-method", "time_domain",
                 "--travel", "500", "--dx", "1.0", "--json"]) == 0
    timed = json.loads(capsys.readouterr().out)
    assert main(["solve", "--foundation", "bilinear", "--json"]) == 0
    periodic = json.loads(capsys.readouterr().out)
    assert main(["solve", "--json"]) == 0
    linear = json.loads(capsys.readouterr().out)
    assert timed["method"] == "time_domain" and timed["residual_creep_m"] == 0.0
    assert timed["u_total_max_m"] == pytest.approx(linear["u_total_max_m"], rel=5e-3)
    assert periodic["method"] == "periodic" and periodic["phases"] == 64
    assert periodic["travel_m"] is None and periodic["residual_creep_m"] == 0.0
    assert periodic["u_total_max_m"] == pytest.approx(linear["u_total_max_m"], rel=1e-6)
    assert main(["solve", "--foundation", "bilinear", "--load", "distributed_phased"]) == 2
    assert ("--load distributed_phased: solver 'nonlinear' takes the load uniform, axles, "
            "axles_phased, not 'distributed_phased'") in capsys.readouterr().err


def test_the_codes_braking_case_converges_to_its_round_off_floor():
    """UIC 774-3's braking case, 20 kN/m over 300 m on the paper's k with u₀ = 2 mm (r_max =
    12 kN/m: the track slips by ≈ 0.16 m): the fixed point reaches the round-off of its own
    terms (it stalled at 1–2e-10 of q against a fixed 1e-10 and came back unresolved), a
    residual below 1e-8 of q (an error in u of ≈ 1e-11 m at k = 6e6 N/m²), and its answer is the
    one a looser tolerance converges to (1e-9 of q)."""
    track = dict(axial_stiffness=EA, mass=MASS, speed=60 / 3.6, damping=9033.0,
                 half_length=150.0, load=20e3, unloaded=Bilinear(12e3, 0.002), step=0.25)
    tight = bilinear_steady_state(**track)
    loose = bilinear_steady_state(**track, tolerance=1e-9)
    assert tight.status == "ok" and loose.status == "ok"
    assert tight.residual_creep > 0.1  # it really slips
    peak = np.max(np.abs(loose.displacement))
    assert np.max(np.abs(tight.displacement - loose.displacement)) <= 1e-6 * peak
    assert tight.residual <= 1e-8


def test_a_fixed_point_that_does_not_settle_says_so():
    """Too few iterations for a slipping case: the status names what happened
    ('not_converged'), not 'unresolved' (which means a case beyond the caps)."""
    state = bilinear_steady_state(axial_stiffness=EA, mass=MASS, speed=60 / 3.6,
                                  damping=9033.0, half_length=150.0, load=20e3,
                                  unloaded=Bilinear(12e3, 0.002), step=0.25, max_iterations=3)
    assert state.status == "not_converged" and state.residual > 1e-10


def test_an_elastic_soft_track_leaves_no_creep():
    """A very soft track (k = 20,000 N/m², decay length √(EA/k) ≈ 400 m, longer than the
    grid reaches behind the train) that never slips (u₀ = 1 m): the displacement at the grid's
    rear end is the elastic tail, not creep; the residual creep is the slip the track carries,
    exactly 0 (it was reported as creep)."""
    state = bilinear_steady_state(axial_stiffness=EA, mass=MASS, speed=60 / 3.6,
                                  damping=9033.0, half_length=HALF, load=20e3,
                                  unloaded=Bilinear(20e3, 1.0), step=1.0)
    assert state.status == "ok"
    assert abs(state.displacement[0]) > 1e-3  # the elastic tail reaches the rear end
    assert state.residual_creep == 0.0
