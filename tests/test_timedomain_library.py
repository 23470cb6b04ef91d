"""The library's fixed-frame time-domain solver (longtrack.solvers.timedomain): its linear limit
against
the closed form, and on the bilinear track against the moving-frame steady state."""

import numpy as np
import pytest
from accuracy import stated

import longtrack as lt
from longtrack.core.cases import Cases
from longtrack.core.resistance import CODE_RESISTANCE
from longtrack.loads.shapes import UniformLoad
from longtrack.solvers.bilinear import bilinear_steady_state
from longtrack.solvers.closed import summarise_closed
from longtrack.solvers.timedomain import integrate_passage


def test_linear_limit_is_the_closed_form():
    """The Fig. 2 case (60 km/h, L_s = 0.75 m, c = 9033 N·s/m²) after 50 m of travel: max|u| over
    the last two periods within 6e-5 of the closed form's max(|u₀| + |U|) (measured 5.6e-5);
    max|N| within 3e-3 (measured 2.4e-3; first order at the train's ends); the profile at the
    last instant within 6e-4 of the peak (measured 5.4e-4)."""
    track = lt.Track(2.1e11, 0.015374, 653.3, 6e6, 9033.0)
    case = Cases.from_model(track, lt.PAPER_TRAIN, 60 / 3.6, lt.Imperfection(0.75, 10e-6,
                                                                             1.2e9, 0.2))
    result = integrate_passage(case, travel=50.0)
    model = UniformLoad()
    closed = summarise_closed(case, model)
    assert result.u_total_max == pytest.approx(closed["u_total_max"][0], rel=stated(6e-5), abs=0)
    assert result.N_total_max == pytest.approx(closed["N_total_max"][0], rel=stated(3e-3), abs=0)
    # And the whole profile at the last instant, u₀ + Re(U e^{iωT}), over ±300 m of the train.
    steady = lt.solve_case(case, load=model, xi=result.xi).total(result.steps * result.dt)
    assert np.max(np.abs(result.final - steady)) <= stated(6e-4) * np.max(np.abs(steady))


def test_bilinear_passage_reaches_the_moving_frame_steady_state():
    """25 kN/m over the train on the code's unloaded ballast (20 kN/m plateau) at 200 km/h,
    2000 m of travel: the displacement near the train within 1.6e-4 of the steady state's peak
    (measured 1.52e-4), the residual creep within 1e-4 (measured 5.2e-5)."""
    case = Cases(speed=200 / 3.6, youngs_modulus=2.1e11, rail_area=0.015374,
                 mass_per_length=653.3, foundation_stiffness=1e7, foundation_damping=9033.0,
                 half_length=92.5, theta0=25e3, dtheta=0.0, omega=0.0)
    resistance = CODE_RESISTANCE["ballast_unloaded"]
    result = integrate_passage(case, travel=2000.0, unloaded=resistance, dx=1.0)
    state = bilinear_steady_state(axial_stiffness=2.1e11 * 0.015374, mass=653.3,
                                  speed=200 / 3.6, damping=9033.0, half_length=92.5, load=25e3,
                                  unloaded=resistance, step=1.0)
    steady = np.interp(result.xi, state.xi, state.displacement)
    assert np.max(np.abs(result.final - steady)) <= stated(1.6e-4) * np.max(np.abs(steady))
    assert result.residual_creep == pytest.approx(state.residual_creep, rel=stated(1e-4), abs=0)
    assert result.residual_creep > resistance.elastic_limit  # the track was dragged along


def test_bad_input_and_bounded_work():
    case = Cases.from_model(lt.PAPER_TRACK, lt.PAPER_TRAIN, 60 / 3.6, lt.PAPER_IMPERFECTION)
    with pytest.raises(ValueError, match="travel must be a finite number > 0"):
        integrate_passage(case, travel=0.0)
    with pytest.raises(ValueError, match="takes the loads uniform, axles, axles_phased, not "
                                         "PhasedLoad"):
        integrate_passage(case, travel=10.0, load=lt.LOADS["distributed_phased"].build(185.0,
                                                                                     None))
    with pytest.raises(ValueError, match="node updates"):
        integrate_passage(case, travel=1e6, dx=0.01)
    with pytest.raises(ValueError, match="speed must be > 0"):
        integrate_passage(Cases.from_model(lt.PAPER_TRACK, lt.PAPER_TRAIN, 0.0), travel=10.0)


@pytest.mark.parametrize(("samples_per_period", "bound"), [(8.3, 1e-3), (16.3, 1e-4)])
def test_the_residual_creep_is_the_slip_averaged_over_one_imperfection_length(
        samples_per_period, bound):
    """#31: the periodic state's creep was the mean of the slip over an L_s, the passage's the
    slip at one point (±0.8 % apart at L_s = 100 m).  Both are now the mean over one L_s
    (core.resistance.period_mean): of a + b·cos(2πx/L_s + φ) sampled at L_s/8.3 and L_s/16.3,
    the mean a to 1e-3·b and 1e-4·b (measured 5.8e-4, 6.7e-5) at every phase φ, where the
    first sample alone is off by up to b."""
    from longtrack.core.resistance import period_mean

    length = 1.08
    dx = length / samples_per_period
    x = dx * np.arange(400)
    for phase in np.linspace(0, 2 * np.pi, 50):
        slip = 2.0 + np.cos(2 * np.pi * x / length + phase)
        assert period_mean(slip, dx, length) == pytest.approx(2.0, abs=bound)
    assert period_mean(np.full(5, 3.0), dx, 0.0) == 3.0  # a constant load: the point itself
