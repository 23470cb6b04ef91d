"""The peak over speed of a lightly damped harmonic load sits at v*(ω) = v_cr √(1 − ω²/ω₀²)."""

import dataclasses

import numpy as np
import pytest
from scipy.optimize import minimize_scalar

import longtrack as lt
from longtrack.core.cases import Cases
from longtrack.core.model import harmonic_critical_speed


@pytest.mark.parametrize("ratio", [0.3, 0.6, 0.85])
def test_peak_of_harmonic_load_response_over_speed(ratio):
    track = dataclasses.replace(lt.PAPER_TRACK, foundation_damping=200.0)
    short_load = lt.Train(length=2.0, vertical_load=1.0, load_factor=1.0)  # ≈ a point load
    omega = ratio * track.cutoff_frequency
    v_star = float(harmonic_critical_speed(omega, track.foundation_stiffness,
                                           track.axial_stiffness, track.mass_per_length))

    def amplitude(speed):
        cases = Cases.from_model(track, short_load, speed, omega=omega, dtheta=1.0)
        return lt.summarise_cases(cases)["u_dyn_amp_max"]

    speeds = np.linspace(0.05, 0.98, 400) * track.critical_speed
    coarse = amplitude(speeds)
    best = speeds[np.argmax(coarse)]
    step = speeds[1] - speeds[0]
    fine = minimize_scalar(lambda v: -amplitude(np.array([v]))[0],
                           bounds=(best - step, best + step), method="bounded",
                           options={"xatol": 1e-6 * track.critical_speed})
    assert fine.x == pytest.approx(v_star, rel=0.02)
