"""The report's plot of the RMS response to random vertical profiles: per band, the largest RMS
displacement and rail force over the train against speed, one line per spectrum (log scale),
under one law of the varying load.  Tables in (SI), mm, kN and km/h on the axes."""

from __future__ import annotations

import pandas as pd

from longtrack.core.statuses import STATUS_OK
from longtrack.report.plots import KN, MM, _pyplot
from longtrack.report.random_profiles import RMS_BAND_LABELS

__all__ = ["figure_rms"]


def figure_rms(table: pd.DataFrame, law: str):
    """RMS u [mm] (top) and N [kN] (bottom) against speed, one panel per band, one line per
    spectrum, for the rows of *law* (its first track and load); a row without an answer leaves
    a gap."""
    plt = _pyplot()
    rows = table[(table["load_law"] == law) if "load_law" in table else slice(None)]
    rows = rows[(rows["k"] == rows["k"].iloc[0]) & (rows["c"] == rows["c"].iloc[0])
                & (rows["m"] == rows["m"].iloc[0]) & (rows["load"] == rows["load"].iloc[0])]
    bands = list(dict.fromkeys(rows["band"]))
    figure, panels = plt.subplots(2, len(bands), figsize=(7.2, 5.0), constrained_layout=True,
                                  squeeze=False, sharex=True)
    for column, band in enumerate(bands):
        in_band = rows[rows["band"] == band]
        for index, (spectrum, group) in enumerate(in_band.groupby("spectrum", sort=False)):
            group = group.sort_values("speed_kmh")
            ok = group["status"] == STATUS_OK
            style = {"color": f"C{index}", "marker": "o", "ms": 2.5, "lw": 1.0}
            panels[0][column].plot(group["speed_kmh"], (group["u_rms_max"] * MM).where(ok),
                                   label=spectrum.replace("_", " "), **style)
            panels[1][column].plot(group["speed_kmh"], (group["N_rms_max"] * KN).where(ok),
                                   **style)
        panels[0][column].set_title(RMS_BAND_LABELS.get(band, band), fontsize=8)
        panels[1][column].set_xlabel("train speed v [km/h]")
        for axes in (panels[0][column], panels[1][column]):
            axes.set_yscale("log")
            axes.grid(alpha=0.3, which="both")
    panels[0][0].set_ylabel("RMS max|u| over the train [mm]")
    panels[1][0].set_ylabel("RMS max|N| over the train [kN]")
    panels[0][0].legend(fontsize=6, ncol=2)
    return figure
