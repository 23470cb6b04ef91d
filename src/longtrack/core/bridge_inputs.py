"""A track–bridge case at the edges (#34): how the command line and the ``bridges:`` study
name the model's fields and its envelopes, and where their rail expansion devices stand."""

from __future__ import annotations

__all__ = ["BRIDGE_FIELDS", "named_as_given", "DEVICE_PLACES", "bridge_end_devices",
           "ENVELOPE_COLUMNS", "json_key"]

#: The staged analysis's stages, as the envelopes' names and columns end.
_STAGES = ("thermal", "braking", "combined")
#: Each envelope of the solver (these are :data:`~longtrack.solvers.track_bridge_train.
#: ENVELOPES`, in order) → (the ``bridges:`` table's column of its magnitude, its SI unit):
#: one record, of which the command's JSON keys are made too (:func:`json_key`).
ENVELOPE_COLUMNS: dict[str, tuple[str, str]] = {
    **{f"{stage}.{kind}": (f"rail_stress_{kind}_max_{stage}", "Pa")
       for stage in _STAGES for kind in ("compression", "tension")},
    "relative_displacement": ("relative_displacement_max", "m"),
    "deck_displacement": ("deck_end_displacement_max", "m"),
    "bearing_force": ("bearing_force_max_combined", "N"),
}


def json_key(column: str, unit: str) -> str:
    """The ``longtrack bridge --json`` key of a table *column* of *unit*: the unit before the
    column's stage (``rail_stress_compression_max_Pa_thermal``), else after the column."""
    stem, _, stage = column.rpartition("_")
    return f"{stem}_{unit}_{stage}" if stage in _STAGES else f"{column}_{unit}"


#: The model's fields as a bad value's message names them → (the ``bridges:`` study's config
#: key, the ``longtrack bridge`` flag): one record, so that the study and the command name the
#: option the user gave (None where one of them does not take it).
BRIDGE_FIELDS: dict[str, tuple[str | None, str | None]] = {
    "deck.length": ("deck_length_m", "--deck-length"),
    "deck.axial_stiffness": ("deck_EA_N", "--deck-EA"),
    "deck.expansion_coefficient": ("deck_alpha_per_K", "--deck-alpha"),
    "deck.temperature_change": ("deck_dT_K", "--deck-dT"),
    "deck.bearing_stiffness": ("bearing_stiffness_N_m", "--bearing-stiffness"),
    "deck.flexural_rigidity": (None, "--deck-EI"),
    "deck.top_eccentricity": (None, "--deck-top"),
    "deck.bearing_eccentricity": (None, "--deck-bearing"),
    "track_bridge.rail_temperature_change": ("rail_dT_K", "--rail-dT"),
    "track_bridge.embankment_length": ("embankment_m", "--embankment"),
    "track_bridge.expansion_device_stiffness": ("expansion_device_stiffness_N_m",
                                                "--device-stiffness"),
    "track_bridge.expansion_devices": ("expansion_devices", "--expansion-devices"),
    "spacing": ("spacing_m", "--spacing"),
    "position step": ("position_step_m", "--positions"),
}


def named_as_given(message: str, where: int, prefix: str = "") -> str:
    """*message* of a bad bridge value with each model field named as the user gave it: by
    its config key (*where* = 0, after *prefix*, e.g. ``bridges.<name>.``) or its flag (1)."""
    for name, given in BRIDGE_FIELDS.items():
        if given[where] is not None:
            message = message.replace(name, prefix + given[where], 1)
    return message


#: Where rail expansion devices may stand on a bridge of the command line and the study kind:
#: none, at its left end, at its right end, at both.
DEVICE_PLACES = ("none", "left", "right", "both")


def bridge_end_devices(places: str, embankment_length: float, decks) -> tuple[float, ...]:
    """x [m] of rail expansion devices at the bridge's ends by *places* (:data:`DEVICE_PLACES`)
    for *decks* in a row after an embankment of *embankment_length* [m]."""
    if places not in DEVICE_PLACES:
        raise ValueError(f"expansion devices must be one of {', '.join(DEVICE_PLACES)}, got "
                         f"{places!r}")
    right = embankment_length + sum(deck.length for deck in decks)
    return {"none": (), "left": (embankment_length,), "right": (right,),
            "both": (embankment_length, right)}[places]
