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
                                      ballast_stiffness=1e30)  # (standing: the limits' own)
    immovable = dataclasses.replace(VEHICLE, unsprung_mass=1e30, bogie_mass=1e30,
                                    body_mass=1e30)
    pressed = wheel_force(amplitude, omega, immovable, rigid_track, speed=0.0)
    assert abs(pressed) == pytest.approx(amplitude * VEHICLE.contact_stiffness, rel=1e-12,
                                         abs=0)
    free = dataclasses.replace(VEHICLE, primary_stiffness=1e-30, primary_damping=0.0,
                               contact_stiffness=1e30)
    inertia = wheel_force(amplitude, omega, free, rigid_track, speed=0.0)
    assert abs(inertia) == pytest.approx(VEHICLE.unsprung_mass * omega ** 2 * amplitude,
                                         rel=1e-12, abs=0)
    assert wheel_force(amplitude, 0.0, VEHICLE, TRACK, speed=0.0) == 0.0
    assert wheel_force(amplitude, 0.0, VEHICLE, TRACK, speed=30.0) == 0.0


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
        def minus_force(w, v=vehicle, t=track):
            return -abs(wheel_force(1, w, v, t, speed=0.0))

        peak = optimize.minimize_scalar(minus_force, bounds=bounds, method="bounded",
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


# (speed [km/h], L_s [m]): 14 Hz, the P2 resonance (60.1 Hz), 44 Hz, 111 Hz
ROLLING = [(40.0, 0.8), (60.0, 0.2772), (80.0, 0.5), (200.0, 0.5)]


@pytest.mark.parametrize(("speed_kmh", "length"), ROLLING)
def test_a_wheel_rolling_in_the_time_domain_meets_the_receptance_force(speed_kmh, length):
    """The wheel chain rolling over a finite rail (finite differences, Newmark, an independent
    method): standing under the passing irregularity it is the standing receptance's force,
    rolling at v the moving load's (:func:`moving_rail_receptance`), each to 0.2 % (the
    method's own error, second order in dx and dt).  At 200 km/h over L_s = 0.5 m the wheel's
    travel adds 5.7 % to the force, which the standing receptance the law once used missed."""
    speed = speed_kmh / 3.6
    omega = 2 * np.pi * speed / length
    standing = rolling_force_amplitude(VEHICLE, TRACK, omega, 0.0)
    rolling = rolling_force_amplitude(VEHICLE, TRACK, omega, speed)
    assert standing == pytest.approx(abs(wheel_force(10e-6, omega, VEHICLE, TRACK, speed=0.0)),
                                     rel=stated(2e-3), abs=0)  # measured ≤ 1.33e-3
    assert rolling == pytest.approx(abs(wheel_force(10e-6, omega, VEHICLE, TRACK, speed=speed)),
                                    rel=stated(2e-3), abs=0)  # measured ≤ 2.9e-4
    if speed_kmh == 200.0:
        assert rolling / standing - 1 >= stated_at_least(0.05)  # measured 5.7 %


def _quadrature_moving_receptance(omega, speed, track):
    """(1/2π)∫dk/(EI·k⁴ + s(Ω) − m_r·Ω²), Ω = ω − kv, by SciPy's adaptive quadrature on k =
    K·tan θ, split where Ω = 0 (k = ω/v): not the library's fixed-panel rule."""
    bending = track.rail_bending_stiffness
    scale = (abs(support_stiffness(omega, track)) / bending) ** 0.25

    def integrand(theta):
        k = scale * np.tan(theta)
        frequency = omega - k * speed
        return scale / np.cos(theta) ** 2 / (bending * k ** 4 - track.rail_mass * frequency ** 2
                                             + support_stiffness(frequency, track))

    total = 0j
    for part, unit in ((np.real, 1.0), (np.imag, 1j)):
        total += unit * integrate.quad(lambda t, part=part: part(integrand(t)), -np.pi / 2,
                                       np.pi / 2, points=[np.arctan(omega / speed / scale)],
                                       epsabs=0, epsrel=1e-12, limit=2000)[0]
    return total / (2 * np.pi)


@pytest.mark.parametrize(("speed_kmh", "length"), [(10.0, 0.05), (60.0, 0.2772), (200.0, 0.5),
                                                   (300.0, 0.75), (300.0, 20.0), (400.0, 0.05)])
def test_the_moving_receptance_is_the_quadrature_of_its_integral(speed_kmh, length):
    """10–400 km/h, L_s 0.05–20 m, against adaptive quadrature (≤ 1e-11; measured ≤ 6.1e-12);
    at a creeping speed (1 mm/s) the standing receptance's closed form (≤ 1e-10; measured
    ≤ 2.1e-11)."""
    from longtrack.core.wheel_track import moving_rail_receptance

    speed = speed_kmh / 3.6
    omega = 2 * np.pi * speed / length
    reference = _quadrature_moving_receptance(omega, speed, TRACK)
    found = moving_rail_receptance(omega, speed, TRACK)
    assert abs(found / reference - 1) <= stated(1e-11)
    creeping = moving_rail_receptance(omega, 1e-3, TRACK)
    assert abs(creeping / rail_receptance(omega, TRACK) - 1) <= stated(1e-10)


def test_a_case_s_moving_receptance_does_not_depend_on_the_cases_beside_it():
    """Each case's panels are doubled until its own sums settle and each row is summed on its
    own: 200 cases solved together are bit for bit each solved alone (a study's row is the
    command line's single case)."""
    from longtrack.core.wheel_track import moving_rail_receptance

    rng = np.random.default_rng(3)
    speed = rng.uniform(10, 400, 200) / 3.6
    omega = 2 * np.pi * speed / np.exp(rng.uniform(np.log(0.05), np.log(20.0), 200))
    together = moving_rail_receptance(omega, speed, TRACK)
    alone = np.array([moving_rail_receptance(w, v, TRACK) for w, v in zip(omega, speed,
                                                                          strict=True)])
    assert np.array_equal(together, alone)
