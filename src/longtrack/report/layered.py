"""Is one layer enough?  The paper's track (rails and sleepers as one mass on one foundation)
against the track as two layers, rail on fastenings on a sleeper layer on the ballast
(:mod:`longtrack.core.layered`): the Fig. 2 peaks, the one-layer model's error over speed × L_s,
and the paper's implicit claim re-judged.  Tables in SI, as the studies wrote them."""

from __future__ import annotations

import numpy as np
import pandas as pd

from longtrack.core.statuses import STATUS_OK
from longtrack.core.units import M_S_PER_KMH
from longtrack.report.analysis import peak_locations
from longtrack.report.curves import same_curve
from longtrack.report.verdicts import UNCHANGED

__all__ = ["sleeper_frequency", "sleeper_resonant_length", "layer_peak_records", "layer_peaks",
           "one_layer_error", "layer_claim"]

#: Digits the (v, L_s) of two studies are matched on: their axes are the same numbers written
#: by different grids (0.3 + 0.03 i and 0.3 + 0.01 j), equal to rounding.
_MATCH_DIGITS = 9


def sleeper_frequency(frame: pd.DataFrame) -> np.ndarray:
    """ω_s = √((k_f + k)/m_s) [rad/s] of each row: the sleeper layer ringing between its two
    springs with the rail held (the fast roots' frequency in a material point's time)."""
    return np.sqrt((frame["kf"].to_numpy() + frame["k"].to_numpy()) / frame["ms"].to_numpy())


def sleeper_resonant_length(speed_kmh, frame: pd.DataFrame, every: bool = False
                            ) -> np.ndarray:
    """L_s = 2πv/ω_s [m] at speeds *speed_kmh* [km/h]: where the varying load meets the sleeper
    layer's frequency (the first row's ω_s, or with *every* each row's)."""
    frequency = sleeper_frequency(frame)
    return 2 * np.pi * np.asarray(speed_kmh) * M_S_PER_KMH / (frequency if every
                                                                 else frequency[0])


def layer_peak_records(fig2: pd.DataFrame, two_layer: pd.DataFrame) -> pd.DataFrame:
    """Per damping c: the two-layer Fig. 2 peak (``peak_Ls`` [m], ``peak_u`` [m]) and the
    one-layer peaks of each mass variant (``one_<variant>_Ls``, ``one_<variant>_u``), with
    ``ratio_<variant>`` = two-layer / one-layer peak max|u|, and the sleeper layer's resonant
    length at the study's speed ``sleeper_Ls`` [m]."""
    ours = peak_locations(two_layer[two_layer["status"] == STATUS_OK])
    theirs = peak_locations(fig2[fig2["status"] == STATUS_OK])
    rows = []
    for record in ours.itertuples():
        row = {"c": record.c, "peak_Ls": record.peak_Ls, "peak_u": record.peak_u}
        for variant in sorted(theirs["mass_variant"].unique()):
            match = same_curve(theirs, {"c": record.c, "mass_variant": variant})
            if len(match):
                row[f"one_{variant}_Ls"] = float(match["peak_Ls"].iloc[0])
                row[f"one_{variant}_u"] = float(match["peak_u"].iloc[0])
                row[f"ratio_{variant}"] = record.peak_u / float(match["peak_u"].iloc[0])
        speed = float(two_layer["speed_kmh"].iloc[0])
        row["sleeper_Ls"] = float(sleeper_resonant_length(speed, two_layer))
        rows.append(row)
    return pd.DataFrame(rows)


def layer_peaks(fig2: pd.DataFrame, two_layer: pd.DataFrame) -> pd.DataFrame:
    """:func:`layer_peak_records` for the report: mm and m, labelled (a peak L_s at an end of
    the range is no peak inside it)."""
    records = layer_peak_records(fig2, two_layer)
    inside = f"none in {two_layer['Ls'].min():g}–{two_layer['Ls'].max():g} m"

    def where(values):
        return [inside if np.isnan(value) else f"{value:.3f}" for value in values]

    table = {"c [N·s/m²]": records["c"], "two layers: peak L_s [m]": where(records["peak_Ls"]),
             "two layers: peak max|u| [mm]": records["peak_u"] * 1e3}
    for column in records.columns:
        if column.startswith("one_") and column.endswith("_u"):
            variant = column[4:-2]
            label = variant.replace("_", " ")
            table[f"one layer, {label}: peak max|u| [mm]"] = records[column] * 1e3
            table[f"two / one layer, {label}"] = records[f"ratio_{variant}"]
    return pd.DataFrame(table)


def one_layer_error(one_layer: pd.DataFrame, two_layer: pd.DataFrame,
                    quantity: str = "u_total_max") -> pd.DataFrame:
    """The one-layer rows at the two-layer study's (v, L_s, c, k) for each mass variant, with
    ``error`` = (one-layer − two-layer)/two-layer of *quantity*: the one-layer model's error
    if the two-layer track is the track; with the two-layer rows' own columns (k_f, m_s, …),
    one row per two-layer row."""
    keys = ["speed_kmh", "Ls", "k", "c"]

    def keyed(frame):
        frame = frame[frame["status"] == STATUS_OK].copy()
        for key in keys:
            frame[f"_{key}"] = frame[key].round(_MATCH_DIGITS)
        return frame

    ours, theirs = keyed(two_layer), keyed(one_layer)
    own = [column for column in ours.columns if column not in theirs.columns]  # k_f, m_s, …
    joined = theirs.merge(ours[[f"_{key}" for key in keys] + [quantity] + own],
                          on=[f"_{key}" for key in keys], suffixes=("", "_two_layer"))
    joined["error"] = joined[quantity] / joined[f"{quantity}_two_layer"] - 1
    return joined.drop(columns=[f"_{key}" for key in keys])


def layer_claim(config: dict, roles: dict[str, pd.DataFrame]) -> dict:
    """The paper's track as one mass on one foundation, re-judged against the two-layer track:
    its Fig. 2 peak and, over speed × L_s, the largest error of the one-layer maxima and where
    it lies."""
    records = layer_peak_records(roles["fig2"], roles["fig2_two_layer"])
    variants = [variant for variant in ("rails_and_sleepers", "rails_only")
                if f"ratio_{variant}" in records]
    two = roles["fig2_two_layer"].iloc[0]
    peaks = "; ".join(
        f"c = {row.c:.0f} N·s/m²: two-layer peak {row.peak_u * 1e3:.3g} mm "
        + (f"at L_s = {row.peak_Ls:.2f} m" if np.isfinite(row.peak_Ls)
           else "(no peak inside the L_s range)") + "".join(
            f", ×{getattr(row, f'ratio_{variant}'):.2f} "
            f"({getattr(row, f'ratio_{variant}') - 1:+.0%}) the one-layer "
            f"{variant.replace('_', ' ')} peak" for variant in variants)
        for row in records.itertuples())
    worst = {variant: float(np.nanmax(np.abs(records[f"ratio_{variant}"] - 1)))
             for variant in variants}
    where = ""
    if "map_two_layer" in roles and "map" in roles:
        errors = one_layer_error(roles["map"], roles["map_two_layer"])
        parts = []
        for variant, group in errors.groupby("mass_variant"):
            row = group.loc[group["error"].abs().idxmax()]
            worst[variant] = max(worst.get(variant, 0.0), abs(float(row["error"])))
            parts.append(f"{row['error']:+.0%} ({variant.replace('_', ' ')}, at "
                         f"{row['speed_kmh']:.0f} km/h, L_s = {row['Ls']:.2f} m)")
        where = ("; over speed × L_s the one-layer max|u| is off by up to "
                 + " and ".join(parts))
    best = min(worst, key=worst.get)
    changed = min(worst.values()) > UNCHANGED
    resonance = sleeper_frequency(roles["fig2_two_layer"])[0]
    return {
        "claim": "the track is one mass on one foundation (implicit)",
        "inputs": f"the Fig. 2 cases on the two-layer track: fastenings k_f = "
                  f"{two['kf'] / 1e6:.3g} MN/m², c_f = {two['cf']:g} N·s/m², a sleeper layer "
                  f"of m_s = {two['ms']:.1f} kg/m of m = {two['m']:.1f} kg/m on the paper's k, c",
        "ours": peaks + where,
        "brief": ", ".join(f"{variant.replace('_and_', '+').replace('_', ' ')} ≤{value:.0%} off"
                           for variant, value in worst.items()),
        "verdict": "disagree" if changed else "agree",
        "why": (f"even the better variant ({best.replace('_', ' ')}) is off by "
                f"{worst[best]:.0%} somewhere: the sleeper layer on its two springs has its own "
                f"frequency (ω_s = {resonance:.0f} rad/s), below which the sleepers move with "
                "the rail and above which they lag behind it, leaving the rail nearly alone on "
                "its fastenings; one mass on one spring has neither" if changed else
                f"the {best.replace('_', ' ')} variant stays within {UNCHANGED:.0%} of the "
                "two-layer track; the other variant does not")
               + (f"; the rails alone are far lighter than the track that moves "
                  f"(off by up to {worst['rails_only']:.0%})" if "rails_only" in worst else ""),
    }
