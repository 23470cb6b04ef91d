"""The laws that turn a vertical imperfection into the varying longitudinal load Δθ, one table.

* ``contact_spring``: eq. (3) as the paper reads it, Δθ = μ_v·2·s₀·k_c per metre of train (the
  force a rigid, infinitely heavy wheel on a rigid rail presses into its contact spring, per
  axle, taken as a force per metre).  The paper's own studies use it: their numbers are
  unchanged.
* ``wheel_track``: the force a real wheel on a real track makes (:mod:`.wheel_track`): per axle
  2|F| with F = s₀/(α_W + α_C + α_R) at ω = 2πv/L_s, the wheel rolling at v; into the
  longitudinal model each axle's μ_v·2|F|, spread over the train, Δθ = μ_v·2|F|·N_axles/(2l_t).
  Where 2|F| reaches the vehicle's own static axle load 2(M_w + M_b + M_c)·g the wheel would
  lift off and the linear contact law no longer holds: the case is ``contact_loss``.

The config's sections ``vehicle:`` and ``track_vertical:`` hold the wheel–track law's values,
each key with its unit (:data:`VEHICLE_KEYS`, :data:`TRACK_VERTICAL_KEYS`); the studies fill in
``vehicle.axles`` (N_axles) from their axle layout: one fact, never a key of its own.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass

import numpy as np

from longtrack.core.model import varying_load_amplitude
from longtrack.core.registry import Registry
from longtrack.core.wheel_track import (
    DEFAULT_VEHICLE,
    DEFAULT_VERTICAL_TRACK,
    Vehicle,
    VerticalTrack,
    wheel_force,
)

__all__ = ["LoadLaw", "LOAD_LAWS", "VEHICLE_KEYS", "TRACK_VERTICAL_KEYS", "vehicle_config",
           "vehicle_from_config", "track_from_config", "varying_load", "static_axle_load",
           "DEFAULT_LOAD_LAW"]

#: The law of the paper's studies, and of any study that names none.
DEFAULT_LOAD_LAW = "contact_spring"

#: Config key (with its unit) → :class:`~longtrack.core.wheel_track.Vehicle` field.
VEHICLE_KEYS = {"unsprung_mass_kg": "unsprung_mass", "primary_stiffness_N_m": "primary_stiffness",
                "primary_damping_Ns_m": "primary_damping", "bogie_mass_kg": "bogie_mass",
                "secondary_stiffness_N_m": "secondary_stiffness",
                "secondary_damping_Ns_m": "secondary_damping", "body_mass_kg": "body_mass",
                "contact_stiffness_N_m": "contact_stiffness"}
#: Config key (with its unit) → :class:`~longtrack.core.wheel_track.VerticalTrack` field.
TRACK_VERTICAL_KEYS = {"rail_EI_Nm2": "rail_bending_stiffness", "rail_mass_kg_m": "rail_mass",
                       "sleeper_spacing_m": "sleeper_spacing", "pad_stiffness_N_m":
                       "pad_stiffness", "pad_damping_Ns_m": "pad_damping",
                       "sleeper_mass_kg": "sleeper_mass",
                       "ballast_stiffness_N_m": "ballast_stiffness",
                       "ballast_damping_Ns_m": "ballast_damping"}


def vehicle_config() -> dict[str, dict[str, float]]:
    """The default ``vehicle:`` and ``track_vertical:`` sections, in the config's keys."""
    return {"vehicle": {key: getattr(DEFAULT_VEHICLE, field)
                        for key, field in VEHICLE_KEYS.items()},
            "track_vertical": {key: getattr(DEFAULT_VERTICAL_TRACK, field)
                               for key, field in TRACK_VERTICAL_KEYS.items()}}


def _built(kind, keys: Mapping[str, str], section: Mapping, name: str):
    values = {field: section[key] for key, field in keys.items()}
    try:
        return kind(**values)
    except ValueError as error:  # name the config key, not the field
        message = str(error)
        for key, field in keys.items():
            message = message.replace(f"{name}.{field} ", f"{name}.{key} ")
        raise ValueError(message) from None


def vehicle_from_config(section: Mapping) -> Vehicle:
    """The :class:`Vehicle` of a ``vehicle:`` section (keys of :data:`VEHICLE_KEYS`)."""
    return _built(Vehicle, VEHICLE_KEYS, section, "vehicle")


def track_from_config(section: Mapping) -> VerticalTrack:
    """The :class:`VerticalTrack` of a ``track_vertical:`` section."""
    return _built(VerticalTrack, TRACK_VERTICAL_KEYS, section, "track_vertical")


@dataclass(frozen=True)
class LoadLaw:
    """One law of the varying load.

    Attributes
    ----------
    description : str
        What it is, with the paper's equation.
    varying_load : callable
        varying_load(omega, speed, settings) → (Δθ [N/m], contact_loss [bool]) per case, from
        ω [rad/s], the train's speed v [m/s] and the config-shaped settings (``imperfection``,
        ``train``, ``vehicle``, ``track_vertical``).
    per_amplitude : callable
        per_amplitude(omega, speed, settings) → Δθ per metre of imperfection amplitude [N/m
        per m] (the law is linear in s₀; the random profiles' RMS integrates it over the band).
    axle_force_per_amplitude : callable or None
        axle_force_per_amplitude(omega, speed, settings) → 2|F|/s₀ [N/m], the axle's varying
        force per metre of amplitude, where the law knows it (contact loss is checked
        against it).
    sections : tuple of str
        The config sections it reads.
    """

    description: str
    varying_load: Callable[[np.ndarray, np.ndarray, Mapping], tuple[np.ndarray, np.ndarray]]
    per_amplitude: Callable[[np.ndarray, np.ndarray, Mapping], np.ndarray]
    axle_force_per_amplitude: Callable[[np.ndarray, np.ndarray, Mapping], np.ndarray] | None
    sections: tuple[str, ...]


def static_axle_load(settings: Mapping) -> float:
    """2·(M_w + M_b + M_c)·g [N], the static load of one axle of the vehicle whose wheel makes
    the force (:attr:`~longtrack.core.wheel_track.Vehicle.static_wheel_load`): the load its
    varying force is checked against, whatever the train's q₀ or length."""
    return 2.0 * vehicle_from_config(settings["vehicle"]).static_wheel_load


def _contact_spring(omega, speed, settings):
    imperfection = settings["imperfection"]
    dtheta = varying_load_amplitude(imperfection["mu_v"], imperfection["amplitude_m"],
                                    imperfection["contact_stiffness_N_m"])
    return np.broadcast_to(dtheta, np.shape(omega)), np.zeros(np.shape(omega), dtype=bool)


def _contact_spring_per_amplitude(omega, speed, settings):
    imperfection = settings["imperfection"]
    return np.broadcast_to(varying_load_amplitude(imperfection["mu_v"], 1.0,
                                                  imperfection["contact_stiffness_N_m"]),
                           np.shape(omega))


def _wheel_track_axle_force(omega, speed, settings):
    return 2.0 * np.abs(wheel_force(1.0, omega, vehicle_from_config(settings["vehicle"]),
                                    track_from_config(settings["track_vertical"]), speed=speed))


def _spread_over_train(axle_force, settings):
    """Δθ [N/m] of each axle's varying force 2|F| [N]: μ_v·2|F|·N_axles/(2l_t)."""
    return (settings["imperfection"]["mu_v"] * axle_force
            * float(settings["vehicle"]["axles"]) / settings["train"]["length_m"])


def _wheel_track_per_amplitude(omega, speed, settings):
    return _spread_over_train(_wheel_track_axle_force(omega, speed, settings), settings)


def _wheel_track(omega, speed, settings):
    # the axle force once: each of its receptances is a quadrature per case
    per_amplitude = _wheel_track_axle_force(omega, speed, settings)
    amplitude = settings["imperfection"]["amplitude_m"]
    return (_spread_over_train(per_amplitude, settings) * amplitude,
            per_amplitude * amplitude >= static_axle_load(settings))


LOAD_LAWS: Registry[LoadLaw] = Registry("load law", {
    "contact_spring": LoadLaw(
        "eq. (3) as the paper reads it: Δθ = μ_v·2·s₀·k_c per metre of train", _contact_spring,
        _contact_spring_per_amplitude, None, ("imperfection",)),
    "wheel_track": LoadLaw(
        "the wheel chain rolling on the rail and its support (receptances at ω = 2πv/L_s, the "
        "rail's the moving load's): each axle's "
        "μ_v·2|F| spread over the train; contact_loss where 2|F| reaches the vehicle's static axle "
        "load",
        _wheel_track, _wheel_track_per_amplitude, _wheel_track_axle_force,
        ("imperfection", "train", "vehicle", "track_vertical")),
})


def varying_load(laws, omega, speed, settings) -> tuple[np.ndarray, np.ndarray]:
    """(Δθ [N/m], contact_loss) of every case at ω [rad/s] and speed v [m/s], each under its
    law (names of :data:`LOAD_LAWS`, one per case, or one for all)."""
    omega, speed = np.broadcast_arrays(np.asarray(omega, dtype=float),
                                       np.asarray(speed, dtype=float))
    laws = np.broadcast_to(np.asarray(laws).astype(str), omega.shape)
    dtheta = np.empty(omega.shape)
    lost = np.zeros(omega.shape, dtype=bool)
    for name in dict.fromkeys(laws.ravel().tolist()):  # not np.unique: it loads numpy.ma
        rows = laws == name
        dtheta[rows], lost[rows] = LOAD_LAWS[name].varying_load(omega[rows], speed[rows],
                                                                settings)
    return dtheta, lost
