"""The report's rail stress along the track at the worst positions (UIC 774-3, #34): of the
``bridges:`` study bound to the role ``track_bridge``, its governing bridge (the row whose
combined compression check is the most utilised, of its ok rows) solved again position by
position (:func:`longtrack.solvers.track_bridge_profiles.worst_profiles`), one row per rail
element."""

from __future__ import annotations

import itertools
from collections.abc import Mapping

import numpy as np
import pandas as pd

from longtrack.core.statuses import STATUS_OK
from longtrack.solvers.track_bridge_profiles import WORST, worst_profiles
from longtrack.studies.bridges import bridge_models, bridge_settings

__all__ = ["PROFILE_UNITS", "GOVERNING", "governing_row", "bridge_profiles"]

#: The check that chooses the governing bridge: the most utilised of it governs.
GOVERNING = "utilisation_rail_stress_compression_combined"
#: Column → unit of the profiles' table: per rail element its middle and additional stresses
#: (the temperature stage's, and at each worst position the train's alone and combined), and
#: the bridge's constants (the row of the study it is, its deck, where the bridge lies, each
#: worst position's train head and direction, the train's length, the row's status).
PROFILE_UNITS = {"x": "m", "thermal": "Pa",
                 **{f"{part}_{name}": "Pa" for name in WORST for part in ("braking", "combined")},
                 "row": "-", "deck_length": "m", "bearing_stiffness": "N/m",
                 "bridge_start": "m", "bridge_end": "m",
                 **{f"{key}_{name}": unit for name in WORST
                    for key, unit in (("head", "m"), ("direction", "-"))},
                 "train_length": "m", "status": "-"}


def governing_row(table: pd.DataFrame) -> int:
    """The position of the governing bridge in a bridges *table*: the largest combined
    compression utilisation among its ok rows (among all its rows where none is ok)."""
    ok = (table["status"] == STATUS_OK).to_numpy()
    utilisation = table[GOVERNING].to_numpy(dtype=float)
    candidates = np.where(ok if ok.any() else np.ones(len(table), dtype=bool),
                          np.nan_to_num(utilisation, nan=-np.inf), -np.inf)
    return int(np.argmax(candidates))


def bridge_profiles(config: Mapping, tables: Mapping[str, pd.DataFrame]) -> pd.DataFrame:
    """The experiment: the governing bridge's profiles (:data:`PROFILE_UNITS`), on the
    study's mesh, position step, train and braking load."""
    settings = bridge_settings(dict(config), config["roles"]["track_bridge"])
    table = tables["track_bridge"]
    row = governing_row(table)
    point, model = next(itertools.islice(bridge_models(settings), row, None))
    profiles = worst_profiles(model, settings["train_length_m"], "braking",
                              settings["position_step_m"], settings["spacing_m"],
                              point["braking_N_m"])
    out = {"x": profiles.x, "thermal": profiles.thermal}
    for name in WORST:
        out[f"braking_{name}"] = profiles.braking[name]
        out[f"combined_{name}"] = profiles.combined[name]
    constants = {"row": row, "deck_length": point["deck_length_m"],
                 "bearing_stiffness": point["bearing_stiffness_N_m"],
                 "bridge_start": model.embankment_length,
                 "bridge_end": model.embankment_length + model.bridge_length,
                 **{f"{key}_{name}": getattr(profiles.positions[name], key)
                    for name in WORST for key in ("head", "direction")},
                 "train_length": settings["train_length_m"],
                 "status": str(table["status"].iloc[row])}
    return pd.DataFrame({**out, **{key: np.full(profiles.x.size, value)
                                   for key, value in constants.items()}})
