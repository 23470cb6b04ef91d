"""The report's numbers on random vertical irregularity: the RMS table's summary for the prose
and the claims, its rows by law of the varying load."""

from __future__ import annotations

import numpy as np
import pandas as pd

from longtrack.core.statuses import STATUS_OK

__all__ = ["RMS_BAND_LABELS", "rms_summary", "by_load_law"]


#: Bands of the RMS tables in the report, in order, with their labels.
RMS_BAND_LABELS = {"D1": "D1 (3–25 m)", "D2": "D2 (25–70 m)", "short": "short waves"}


def rms_summary(table: pd.DataFrame) -> dict:
    """Numbers the report's prose and the claim quote from an RMS table (its ok rows)."""
    ok = table[table["status"] == STATUS_OK]
    return {
        "rows": len(table), STATUS_OK: len(ok),
        "speeds_kmh": (float(table["speed_kmh"].min()), float(table["speed_kmh"].max())),
        "load_per_profile": float(table["load_per_profile"].iloc[0]),
        "peak_factor": float(table["peak_factor"].iloc[0]),
        "largest_estimate": float(np.nanmax(ok[["quadrature_error_estimate",
                                                "search_error_estimate"]].to_numpy()))
        if len(ok) else float("nan"),
        "by_band": {band: {"profile_rms": (float(group["profile_rms"].min()),
                                           float(group["profile_rms"].max())),
                           "u_peak": (float(group["u_peak"].min()), float(group["u_peak"].max()))}
                    for band, group in ok.groupby("band", sort=False)},
        "load_rms": (float((ok["profile_rms"] * ok["load_per_profile"]).min()),
                     float((ok["profile_rms"] * ok["load_per_profile"]).max())),
        "short_band_m": (float(table.loc[table["band"] == "short",
                                         "band_shortest_wavelength"].min())
                         if (table["band"] == "short").any() else None,
                         float(table.loc[table["band"] == "short",
                                         "band_longest_wavelength"].max())
                         if (table["band"] == "short").any() else None),
    }


def by_load_law(roles: dict[str, pd.DataFrame]) -> dict[str, pd.DataFrame]:
    """*roles* with the ``rms`` table's rows split by their load law: ``rms`` keeps the
    paper's (contact_spring), ``rms_wheel_track`` holds the wheel–track law's, if any."""
    table = roles.get("rms")
    if table is None or "load_law" not in table:
        return roles
    split = {**roles, "rms": table[table["load_law"] == "contact_spring"]}
    wheel = table[table["load_law"] == "wheel_track"]
    if len(wheel):
        split["rms_wheel_track"] = wheel
    return split
