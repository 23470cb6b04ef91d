"""The wheel–track load law (core/wheel_track.py) against independent methods: the rail's point
receptance by direct quadrature, the limits by hand, the resonance where the receptances'
real parts cancel, and the wheel chain rolling over a finite rail in the time domain
(tests/wheel_rolling.py)."""

import dataclasses
import warnings

import numpy as np
import pytest
from accuracy import stated, stated_at_least
from scipy import integrate, optimize
from wheel_rolling import rolling_force_amplitude

from longtrack.core.wheel_track import (
    DEFAULT_VEHICLE,
    DEFAULT_VERTICAL_TRACK,
    Vehicle,
    VerticalTrack,
    contact_receptance,
    rail_receptance,
    support_stiffness,
    wheel_force,
    wheel_receptance,
)

TRACK = DEFAULT_VERTICAL_TRACK
VEHICLE = DEFAULT_VEHICLE


def _damped(scale):
    """The default vehicle and track with every damping × *scale*."""
    return (dataclasses.replace(VEHICLE, primary_damping=VEHICLE.primary_damping * scale,
                                secondary_damping=VEHICLE.secondary_damping * scale),
            dataclasses.replace(TRACK, pad_damping=TRACK.pad_damping * scale,
                                ballast_damping=TRACK.ballast_damping * scale))


def _quadrature_receptance(omega, track):
    """(1/2π)∫dk/(EI·k⁴ + s − m_r·ω²) over the real line by adaptive quadrature: twice the
    integral over k ≥ 0 (the integrand is even), split about the propagating wave's k."""
    s = support_stiffness(omega, track)
    bending, mass = track.rail_bending_stiffness, track.rail_mass
    candidates = np.power(complex((mass * omega ** 2 - s) / bending), 0.25) * np.array(
        [1, 1j, -1, -1j])
    near = candidates[np.argmin(np.abs(candidates.imag) + 1e9 * (candidates.real < 0))]
    centre, width = abs(near.real), abs(near.imag)
    edges = sorted({0.0, max(centre - 20 * width, 0.0), max(centre - width, 0.0), centre,
                    centre + width, centre + 20 * width, 4 * centre + 1.0})
    total = 0j
    for part, unit in ((np.real, 1.0), (np.imag, 1j)):
        def integrand(k, part=part):
            return part(1.0 / (bending * k ** 4 + s - mass * omega ** 2))
        pieces = [integrate.quad(integrand, a, b, epsabs=0, epsrel=1e-13, limit=1000)[0]
                  for a, b in zip(edges[:-1], edges[1:], strict=True) if b > a]
        pieces.append(integrate.quad(integrand, edges[-1], np.inf, epsabs=0, epsrel=1e-13,
                                     limit=1000)[0])
        total += unit * sum(pieces)
    return total / np.pi


@pytest.mark.parametrize("damping_scale", [0.01, 1.0, 10.0])
def test_rail_receptance_is_the_quadrature_of_its_integral(damping_scale):
    """0.1 Hz – 5 kHz, light (1/100 of the defaults), default and heavy (×10) damping."""
    _, track = _damped(damping_scale)
    omega = 2 * np.pi * np.geomspace(0.1, 5000.0, 25)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", integrate.IntegrationWarning)
        reference = np.array([_quadrature_receptance(w, track) for w in omega])
    error = np.abs(rail_receptance(omega, track) - reference) / np.abs(reference)
    assert np.max(error) <= stated(1e-12)  # measured 5.1e-13 (light damping)


def test_the_limits_by_hand():
    """A rigid, infinitely heavy wheel on a rigid rail presses s₀·k_H per wheel (eq. 3 read per
    wheel: 2·s₀·k_H per axle); a free wheel mass on a rigid rail with a rigid contact needs
    M_w·ω²·s₀; no frequency, no force."""
    amplitude, omega = 10e-6, 2 * np.pi * 22.2
    rigid_track = dataclasses.replace(TRACK, rail_bending_stiffness=1e60, pad_stiffness=1e30,
                                      ballast_stiffness=1e30)
    immovable = dataclasses.replace(VEHICLE, unsprung_mass=1e30, bogie_mass=1e30,
                                    body_mass=1e30)
    pressed = wheel_force(amplitude, omega, immovable, rigid_track)
    assert abs(pressed) == pytest.approx(amplitude * VEHICLE.contact_stiffness, rel=1e-12,
                                         abs=0)
    free = dataclasses.replace(VEHICLE, primary_stiffness=1e-30, primary_damping=0.0,
                               contact_stiffness=1e30)
    inertia = wheel_force(amplitude, omega, free, rigid_track)
    assert abs(inertia) == pytest.approx(VEHICLE.unsprung_mass * omega ** 2 * amplitude,
                                         rel=1e-12, abs=0)
    assert wheel_force(amplitude, 0.0, VEHICLE, TRACK) == 0.0


def test_the_force_peaks_where_the_real_parts_of_the_receptances_cancel():
    """The wheel-on-track (P2) resonance: with light damping the peak of |F| is where
    Re(α_W + α_C + α_R) = 0, and it moves off it as the damping squared (the peak of
    1/|α| lies where Re·Re' + Im·Im' = 0)."""
    offsets = {}
    for scale in (0.01, 0.1):
        vehicle, track = _damped(scale)

        def real_part(omega, vehicle=vehicle, track=track):
            return (wheel_receptance(omega, vehicle) + contact_receptance(vehicle)
                    + rail_receptance(omega, track)).real

        bounds = (2 * np.pi * 40, 2 * np.pi * 90)
        zero = optimize.brentq(real_part, *bounds, xtol=1e-13)
        peak = optimize.minimize_scalar(lambda w, v=vehicle, t=track: -abs(wheel_force(1, w, v, t)),
                                        bounds=bounds, method="bounded",
                                        options={"xatol": 1e-10}).x
        offsets[scale] = abs(peak / zero - 1)
        assert 59 < zero / (2 * np.pi) < 62  # the P2 resonance of this wheel on this track
    assert offsets[0.01] <= stated(1e-6)  # measured 8.9e-7
    assert offsets[0.1] / offsets[0.01] == pytest.approx(100, rel=0.02)


def test_bad_vehicle_or_track_values_name_their_key():
    with pytest.raises(ValueError, match=r"vehicle\.unsprung_mass must be a finite number > 0"):
        dataclasses.replace(VEHICLE, unsprung_mass=-1.0)
    with pytest.raises(ValueError, match=r"track_vertical\.sleeper_spacing must be .*> 0"):
        dataclasses.replace(TRACK, sleeper_spacing=0.0)
    with pytest.raises(ValueError,
                       match="pad_damping and track_vertical.ballast_damping are both 0"):
        dataclasses.replace(TRACK, pad_damping=0.0, ballast_damping=0.0)
    assert isinstance(VEHICLE, Vehicle) and isinstance(TRACK, VerticalTrack)


# (speed [km/h], L_s [m]): 14 Hz, the P2 resonance (60.1 Hz), 44 Hz
ROLLING = [(40.0, 0.8), (60.0, 0.2772), (80.0, 0.5)]


@pytest.mark.parametrize(("speed_kmh", "length"), ROLLING)
def test_a_wheel_rolling_in_the_time_domain_meets_the_receptance_force(speed_kmh, length):
    """The wheel chain rolling over a finite rail (finite differences, Newmark): standing under
    the passing irregularity it is the receptance model's force to 0.2 % (the method's own
    error, second order in dx and dt); rolling at the speeds of Fig. 2 to 1 % (the speed
    effect the receptance model neglects is inside that: 0.33 % at the resonance at 60 km/h)."""
    speed = speed_kmh / 3.6
    omega = 2 * np.pi * speed / length
    expected = abs(wheel_force(10e-6, omega, VEHICLE, TRACK))
    standing = rolling_force_amplitude(VEHICLE, TRACK, omega, 0.0)
    rolling = rolling_force_amplitude(VEHICLE, TRACK, omega, speed)
    assert standing == pytest.approx(expected, rel=stated(2e-3), abs=0)  # measured ≤ 1.33e-3
    assert rolling == pytest.approx(expected, rel=stated(1e-2), abs=0)  # measured ≤ 3.3e-3


def test_at_200_kmh_the_wheel_s_travel_changes_the_force_by_several_percent():
    """What the receptance model neglects, measured: at 200 km/h over L_s = 0.5 m (111 Hz) the
    rolling wheel's force is 5.8 % above the standing one's, which is the receptance force to
    0.2 %."""
    speed = 200 / 3.6
    omega = 2 * np.pi * speed / 0.5
    expected = abs(wheel_force(10e-6, omega, VEHICLE, TRACK))
    standing = rolling_force_amplitude(VEHICLE, TRACK, omega, 0.0)
    rolling = rolling_force_amplitude(VEHICLE, TRACK, omega, speed)
    assert standing == pytest.approx(expected, rel=stated(2e-3), abs=0)  # measured 6.7e-4
    assert rolling / standing - 1 >= stated_at_least(0.05)  # measured 5.8 %
