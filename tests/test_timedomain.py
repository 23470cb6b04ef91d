"""Independent time-domain integration of eq. (11) against the steady-state solution."""

import dataclasses

import numpy as np
import pytest
from timedomain import integrate_fixed_frame

import longtrack as lt


@pytest.mark.parametrize("speed_kmh, damping, mass, length, duration", [
    (60, 9033.0, 653.3, 0.75, 2.5),    # light damping, above cut-off: waves radiate
    (60, 9033.0, 653.3, 1.5, 2.5),     # light damping, below cut-off
    (200, 75000.0, 653.3, 0.75, 1.0),  # heavy damping, Fig. 1 speed
    (100, 9033.0, 120.0, 0.5, 1.0),    # rails only
])
def test_time_domain_reaches_the_steady_state(speed_kmh, damping, mass, length, duration):
    track = dataclasses.replace(lt.PAPER_TRACK, foundation_damping=damping, mass_per_length=mass)
    imperfection = dataclasses.replace(lt.PAPER_IMPERFECTION, length=length)
    v = speed_kmh / 3.6
    xi, u, final_time = integrate_fixed_frame(
        axial_stiffness=track.axial_stiffness, mass=mass, stiffness=track.foundation_stiffness,
        damping=damping, half_length=lt.PAPER_TRAIN.half_length,
        theta0=lt.PAPER_TRAIN.theta0, dtheta=imperfection.dtheta,
        omega=imperfection.frequency(v), speed=v, duration=duration)
    near = np.abs(xi) < 600
    steady = lt.solve(track, lt.PAPER_TRAIN, v, imperfection, xi=xi[near]).total(final_time)
    peak = np.max(np.abs(steady))
    assert np.max(np.abs(u[near] - steady)) <= 0.005 * peak
