"""Model inputs, derived quantities and the moving harmonic load's critical speed."""

import dataclasses

import numpy as np
import pytest

import longtrack as lt
from longtrack.core.cases import Cases, characteristic_roots
from longtrack.core.model import (
    critical_speed,
    harmonic_critical_speed,
    moving_cutoff_frequency,
    resonant_imperfection_length,
)


def test_paper_numbers_by_hand():
    # Section 5: θ₀ = 0.2·24.22 kN/m = 4.844 kN/m; Δθ = 0.2·2·10 µm·1.2e9 N/m = 4.8 kN/m.
    assert lt.PAPER_TRAIN.theta0 == pytest.approx(4844.0)
    assert lt.PAPER_IMPERFECTION.dtheta == pytest.approx(4800.0)
    # EA = 2.1e11·0.015374 = 3.22854e9 N; v_cr = √(EA/m).
    assert lt.PAPER_TRACK.axial_stiffness == pytest.approx(3.22854e9)
    assert lt.PAPER_TRACK.critical_speed == pytest.approx(np.sqrt(3.22854e9 / 653.3))
    assert float(critical_speed(3.22854e9, 120.0)) * 3.6 == pytest.approx(18673.0, abs=1.0)
    # ω = 2πv/L_s: 60 km/h over 0.75 m.
    assert lt.PAPER_IMPERFECTION.frequency(60 / 3.6) == pytest.approx(2 * np.pi * 16.6667 / 0.75,
                                                                      rel=1e-5)


@pytest.mark.parametrize("field, value", [
    ("youngs_modulus", 0.0), ("rail_area", -1.0), ("mass_per_length", float("nan")),
    ("foundation_stiffness", -5.0), ("foundation_damping", -1.0),
])
def test_track_validation_names_the_field(field, value):
    with pytest.raises(ValueError, match=field):
        dataclasses.replace(lt.PAPER_TRACK, **{field: value})


def test_train_and_imperfection_validation():
    with pytest.raises(ValueError, match="length"):
        lt.Train(length=0.0, vertical_load=1.0, load_factor=0.2)
    with pytest.raises(ValueError, match="length"):
        lt.Imperfection(length=-0.3, amplitude=1e-5, contact_stiffness=1e9, load_factor=0.2)
    with pytest.raises(ValueError, match="speed"):
        Cases.from_model(lt.PAPER_TRACK, lt.PAPER_TRAIN, -1.0)


def _undamped_cases(speed, omega):
    track = dataclasses.replace(lt.PAPER_TRACK, foundation_damping=0.0)
    return Cases.from_model(track, lt.PAPER_TRAIN, speed, omega=omega)


def test_harmonic_critical_speed_is_the_double_root_of_the_dispersion_relation():
    """v*(ω) = v_cr √(1 − ω²/ω₀²): below it the undamped roots of eq. (12) are evanescent
    (real parts ≠ 0), above it they are waves (purely imaginary), at it they coincide."""
    track = lt.PAPER_TRACK
    omega = 0.6 * track.cutoff_frequency
    v_star = float(harmonic_critical_speed(omega, track.foundation_stiffness,
                                           track.axial_stiffness, track.mass_per_length))
    assert v_star == pytest.approx(track.critical_speed * 0.8)
    below = characteristic_roots(c := _undamped_cases(0.99 * v_star, omega), c.omega)
    above = characteristic_roots(c := _undamped_cases(1.01 * v_star, omega), c.omega)
    at = characteristic_roots(c := _undamped_cases(v_star, omega), c.omega)
    assert below.behind.real[0] > 1e-4 and below.ahead.real[0] < -1e-4
    assert above.behind.real[0] == 0 and above.ahead.real[0] == 0
    gap = abs(at.behind[0] - at.ahead[0]) / abs(at.behind[0])
    assert gap < 1e-6


def test_moving_cutoff_and_resonant_length_are_consistent():
    track = lt.PAPER_TRACK
    v = 200 / 3.6
    omega_c = float(moving_cutoff_frequency(track.foundation_stiffness, track.axial_stiffness,
                                            track.mass_per_length, v))
    back = float(harmonic_critical_speed(omega_c, track.foundation_stiffness,
                                         track.axial_stiffness, track.mass_per_length))
    assert back == pytest.approx(v, rel=1e-10)
    length = float(resonant_imperfection_length(v, track.foundation_stiffness,
                                                track.axial_stiffness, track.mass_per_length))
    assert 2 * np.pi * v / length == pytest.approx(omega_c, rel=1e-12)
    # v ≪ v_cr: close to 2πv/ω₀.
    assert length == pytest.approx(2 * np.pi * v / track.cutoff_frequency, rel=1e-3)


def test_status_flags_supercritical_and_resonant():
    track = dataclasses.replace(lt.PAPER_TRACK, foundation_damping=0.0)
    vcr = track.critical_speed
    omega_c = float(moving_cutoff_frequency(track.foundation_stiffness, track.axial_stiffness,
                                            track.mass_per_length, 100.0))
    cases = Cases.from_model(track, lt.PAPER_TRAIN, np.array([100.0, vcr, 1.2 * vcr, 100.0]),
                             omega=np.array([10.0, 10.0, 10.0, omega_c]))
    assert list(cases.status()) == ["ok", "supercritical", "supercritical", "resonant"]
