"""The report's numbers on random vertical irregularity: the RMS tables per band and their
summary for the claim."""

from __future__ import annotations

import numpy as np
import pandas as pd

__all__ = ["RMS_BAND_LABELS", "rms_tables", "rms_summary", "by_load_law"]


#: Bands of the RMS tables in the report, in order, with their labels.
RMS_BAND_LABELS = {"D1": "D1 (3–25 m)", "D2": "D2 (25–70 m)", "short": "short waves"}


def rms_tables(table: pd.DataFrame) -> dict[str, pd.DataFrame]:
    """The RMS table of an irregularity study for the report: per quantity ('u' in mm, 'N' in
    kN), rows band × spectrum, columns the speeds [km/h], the largest RMS over the train (of the
    study's first track and load); a case that is not ok shows NaN."""
    first = table[(table["k"] == table["k"].iloc[0]) & (table["c"] == table["c"].iloc[0])
                  & (table["m"] == table["m"].iloc[0]) & (table["load"] == table["load"].iloc[0])]
    ok = first.assign(u=np.where(first["status"] == "ok", first["u_rms_max"] * 1e3, np.nan),
                      N=np.where(first["status"] == "ok", first["N_rms_max"] / 1e3, np.nan))
    out = {}
    for quantity in ("u", "N"):
        pivot = ok.pivot_table(index=["band", "spectrum"], columns="speed_kmh", values=quantity,
                               sort=False, dropna=False)
        pivot.columns = [f"{speed:g}" for speed in pivot.columns]
        pivot = pivot.reset_index()
        pivot["band"] = pivot["band"].map(lambda name: RMS_BAND_LABELS.get(name, name))
        out[quantity] = pivot
    return out


def rms_summary(table: pd.DataFrame) -> dict:
    """Numbers the report's prose and the claim quote from an RMS table (its ok rows)."""
    ok = table[table["status"] == "ok"]
    return {
        "rows": len(table), "ok": len(ok),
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
