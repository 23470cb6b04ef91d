"""The ``bridges:`` studies (#34): a grid of track–bridge cases of UIC 774-3's staged analysis,
one row per bridge — deck length × fixed-bearing stiffness × ΔT_d × ΔT_r × braking load ×
resistance preset — with its envelopes, their error estimates and the code's checks."""

from __future__ import annotations

import itertools
import math

import pandas as pd

from longtrack.core.bridge import CHECK_MEANINGS, RESISTANCE_PRESETS, Deck, TrackBridge
from longtrack.core.bridge_inputs import ENVELOPE_COLUMNS, bridge_end_devices, named_as_given
from longtrack.solvers.track_bridge_mesh import check_work
from longtrack.solvers.track_bridge_train import envelope_value, estimated_envelope
from longtrack.studies.config import ConfigError, axis_values

__all__ = ["BRIDGE_AXES", "BRIDGE_ROLES", "CHECK_NAMES", "bridge_settings", "check_bridges",
           "bridge_units", "bridge_table", "bridge_models", "bridge_count"]

#: Config axis → (table column, unit): the grid's axes, in the order they vary.
BRIDGE_AXES = {
    "deck_length_m": ("deck_length", "m"),
    "bearing_stiffness_N_m": ("bearing_stiffness", "N/m"),
    "deck_dT_K": ("deck_temperature_change", "K"),
    "rail_dT_K": ("rail_temperature_change", "K"),
    "braking_N_m": ("braking_load", "N/m"),
    "resistance": ("resistance", "-"),
}
#: Envelope → its column (magnitudes, :data:`~longtrack.core.bridge_inputs.ENVELOPE_COLUMNS`).
_COLUMN_OF = {name: column for name, (column, _) in ENVELOPE_COLUMNS.items()}
#: Column → unit of the envelopes and the worst position (the estimates as their envelopes).
_RESULT_UNITS = {**dict(ENVELOPE_COLUMNS.values()), "worst_position": "m", "positions": "-"}

#: The code's checks a row carries (core.bridge.bridge_checks; the decks do not bend).
CHECK_NAMES = tuple(name for name in CHECK_MEANINGS if name != "deck_top_displacement_bending")

#: The report's roles a ``bridges:`` study may take.
BRIDGE_ROLES: dict[str, str] = {
    "track_bridge": "track–bridge cases over deck length × fixed-bearing stiffness: the "
                    "code's checks (UIC 774-3)",
}


def bridge_settings(config: dict, name: str) -> dict:
    """The settings of the ``bridges:`` study *name* of a validated config (schema defaults
    filled in): its axes expanded and the deck's and track's constants."""
    studies = config.get("bridges") or {}
    if name not in studies:
        raise ConfigError(f"bridges.{name}: no such study; known: "
                          f"{', '.join(sorted(studies)) or 'none'}")
    study = studies[name]
    axes = {key: (list(study[key]) if key == "resistance"
                  else axis_values(study[key], "bridges", name, key).tolist())
            for key in BRIDGE_AXES}
    constants = ("deck_EA_N", "deck_alpha_per_K", "fixed_bearing", "deck_count",
                 "expansion_devices",
                 "expansion_device_stiffness_N_m", "train_length_m", "embankment_m",
                 "spacing_m", "position_step_m", "tolerance", "chunk_size")
    return {"name": name, "axes": axes, **{key: study[key] for key in constants},
            "max_cases": int(config["max_cases"])}


def bridge_models(settings: dict):
    """Each bridge of the grid: (its axis values by config key, its TrackBridge)."""
    keys = list(BRIDGE_AXES)
    for values in itertools.product(*(settings["axes"][key] for key in keys)):
        point = dict(zip(keys, values, strict=True))
        unloaded, loaded = RESISTANCE_PRESETS[point["resistance"]]
        deck = Deck(point["deck_length_m"], settings["deck_EA_N"],
                    settings["deck_alpha_per_K"], point["deck_dT_K"], settings["fixed_bearing"],
                    point["bearing_stiffness_N_m"])
        decks = (deck,) * settings["deck_count"]
        devices = bridge_end_devices(settings["expansion_devices"], settings["embankment_m"],
                                     decks)
        yield point, TrackBridge(decks, rail_temperature_change=point["rail_dT_K"],
                                 embankment_length=settings["embankment_m"],
                                 resistance=unloaded, loaded_resistance=loaded,
                                 expansion_devices=devices,
                                 expansion_device_stiffness=settings[
                                     "expansion_device_stiffness_N_m"])


def bridge_count(settings: dict) -> int:
    """How many bridges the grid of *settings* holds (the rows of its table)."""
    return math.prod(len(values) for values in settings["axes"].values())


def check_bridges(config: dict, name: str) -> None:
    """Every bridge of study *name* buildable (each value within its model's range), the
    presets known, the train fitting on the embankments and the grid within ``max_cases``;
    ConfigError naming ``bridges.<name>.<key>``."""
    settings = bridge_settings(config, name)
    where = f"bridges.{name}"
    unknown = [preset for preset in settings["axes"]["resistance"]
               if preset not in RESISTANCE_PRESETS]
    if unknown:
        raise ConfigError(f"{where}.resistance: unknown preset {unknown[0]!r}; known: "
                          f"{', '.join(RESISTANCE_PRESETS)}")
    size = bridge_count(settings)
    if size > settings["max_cases"]:
        raise ConfigError(f"{where}: {size:,} bridges is more than max_cases = "
                          f"{settings['max_cases']:,}; shorten its axes or raise max_cases")
    braking = [value for value in settings["axes"]["braking_N_m"] if not 0 < value <= 1e6]
    if braking:
        raise ConfigError(f"{where}.braking_N_m: {braking[0]!r} is outside (0, 10⁶] N/m")
    if settings["embankment_m"] < settings["train_length_m"]:
        raise ConfigError(f"{where}.embankment_m: {settings['embankment_m']:g} m is shorter "
                          f"than train_length_m ({settings['train_length_m']:g} m): the train "
                          "must fit on either side of the bridge")
    try:
        for _, model in bridge_models(settings):
            # its nodes and its work bounded before any job
            check_work(model, settings["spacing_m"], settings["train_length_m"],
                       settings["position_step_m"])
    except ValueError as error:
        raise ConfigError(named_as_given(str(error), 0, f"{where}.")) from None


def bridge_units(settings: dict) -> dict[str, str]:
    """Units of a bridges table's columns (SI)."""
    return {**{column: unit for column, unit in BRIDGE_AXES.values()}, **_RESULT_UNITS,
            **{f"{column}_estimate": unit for column, unit in _RESULT_UNITS.items()
               if column in _COLUMN_OF.values()},
            **{f"check_{name}": "-" for name in CHECK_NAMES},
            **{f"utilisation_{name}": "-" for name in CHECK_NAMES}, "status": "-"}


def bridge_table(settings: dict, start: int = 0, stop: int | None = None) -> pd.DataFrame:
    """One row per bridge of the grid (those *start* … *stop* − 1 of :func:`bridge_models`'
    order: a chunk): its axis values, the envelopes (magnitudes) with their estimates, each
    of the code's checks (pass, utilisation) and the status."""
    rows = []
    for point, model in itertools.islice(bridge_models(settings), start, stop):
        result = estimated_envelope(model, settings["train_length_m"], "braking",
                                    settings["position_step_m"], settings["spacing_m"],
                                    settings["tolerance"], point["braking_N_m"])
        envelope = result.envelope
        row = {column: point[key] for key, (column, _) in BRIDGE_AXES.items()}
        for name, column in _COLUMN_OF.items():
            row[column] = abs(envelope_value(envelope, name))
            row[f"{column}_estimate"] = result.estimates[name]
        row["worst_position"] = envelope.combined["compression"].head
        row["positions"] = envelope.positions
        for check in envelope.checks(model):
            row[f"check_{check['name']}"] = bool(check["pass"])
            row[f"utilisation_{check['name']}"] = check["utilisation"]
        row["status"] = result.status
        rows.append(row)
    return pd.DataFrame(rows)
