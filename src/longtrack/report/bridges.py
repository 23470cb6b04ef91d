"""The report's track–bridge section (UIC 774-3, #34): the ``bridges:`` study bound to the role
``track_bridge`` summarised for the prose and drawn against the code's limits.  Tables in SI;
N/mm² and mm only on the axes and in the text."""

from __future__ import annotations

import pandas as pd

from longtrack.core.bridge import (
    CHECK_MEANINGS,
    RAIL_EXPANSION,
    RELATIVE_DISPLACEMENT_LIMIT,
    RESISTANCE_PRESETS,
    UIC60_RAILS_AREA,
    breathing_end,
)
from longtrack.core.resistance import RAIL_STRESS_LIMITS
from longtrack.core.statuses import STATUS_OK
from longtrack.report.plots import MM, _pyplot

__all__ = ["bridge_summary", "figure_bridges", "draw_bridge_profiles", "breathing",
           "BREATHING_TEMPERATURE"]

_N_MM2 = 1e-6
#: The rail temperature change [K] of the section's breathing rail end (heated).
BREATHING_TEMPERATURE = 50.0


def breathing(preset: str) -> dict:
    """The free end of continuous welded rail (two UIC 60, E = 210 GPa) heated by
    :data:`BREATHING_TEMPERATURE` on resistance *preset*, in closed form
    (:func:`~longtrack.core.bridge.breathing_end`): its breathing length [m] and end
    displacement [m]."""
    end = breathing_end(210e9 * UIC60_RAILS_AREA, RAIL_EXPANSION, BREATHING_TEMPERATURE,
                        RESISTANCE_PRESETS[preset][0])
    return {"length": end.breathing_length, "end_displacement": end.end_displacement}


def bridge_summary(table: pd.DataFrame, study: dict | None = None) -> dict:
    """The numbers the report's prose gives of a bridges table: its rows and ok rows, per check
    how many ok bridges pass it and the largest utilisation, per bearing stiffness [N/m] the
    longest deck [m] whose every check passes (None where none does), and the constants of
    its config section *study* (``bridges.<name>``) the prose names."""
    study = study or {}
    ok = table[table["status"] == STATUS_OK]
    rows = {"rows": len(table), "ok_rows": len(ok)}
    names = [name for name in CHECK_MEANINGS if f"check_{name}" in table]
    checks = {name: {"meaning": CHECK_MEANINGS[name],
                     "passed": int(ok[f"check_{name}"].astype(bool).sum()),
                     "largest_utilisation": float(ok[f"utilisation_{name}"].max())
                     if len(ok) else None}
              for name in names}
    passing = ok[[f"check_{name}" for name in names]].astype(bool).all(axis=1)
    longest = {}
    for stiffness, group in ok.groupby("bearing_stiffness"):
        lengths = group.loc[passing[group.index], "deck_length"]
        longest[float(stiffness)] = float(lengths.max()) if len(lengths) else None
    return {**rows, "checks": checks, "longest_passing": longest,
            "lengths": sorted(map(float, table["deck_length"].unique())),
            "temperature": sorted(map(float, table["deck_temperature_change"].unique())),
            "braking": sorted(map(float, table["braking_load"].unique())),
            "resistance": sorted(map(str, table["resistance"].unique())),
            "breathing": {preset: breathing(preset)
                          for preset in sorted(map(str, table["resistance"].unique()))},
            "breathing_temperature": BREATHING_TEMPERATURE,
            **{key: study.get(key) for key in ("fixed_bearing", "embankment_m", "train_length_m",
                                                "spacing_m", "position_step_m", "tolerance",
                                                "expansion_devices", "deck_alpha_per_K",
                                                "deck_count")}}


def figure_bridges(table: pd.DataFrame):
    """Against the deck length, per fixed-bearing stiffness: the combined additional rail
    stresses (compression, tension) with the code's 72 and 92 N/mm², and the rail–support
    displacement under braking with its 4 mm; open markers where a row is not ok."""
    plt = _pyplot()
    figure, (stress, relative) = plt.subplots(1, 2, figsize=(7.4, 3.2), constrained_layout=True)
    for index, (stiffness, group) in enumerate(table.groupby("bearing_stiffness")):
        group = group.sort_values("deck_length")
        ok = (group["status"] == STATUS_OK).to_numpy()
        label = f"K = {stiffness / 1e6:g} MN/m"
        for axes, column, scale, style in (
                (stress, "rail_stress_compression_max_combined", _N_MM2, "-"),
                (stress, "rail_stress_tension_max_combined", _N_MM2, "--"),
                (relative, "relative_displacement_max", MM, "-")):
            values = group[column].to_numpy() * scale
            line, = axes.plot(group["deck_length"], values, style, color=f"C{index}",
                              label=label if style == "-" else None)
            axes.plot(group["deck_length"][~ok], values[~ok], "o", mfc="none",
                      color=line.get_color())
    for limit, name in ((RAIL_STRESS_LIMITS["compression"], "72 N/mm² (compression)"),
                        (RAIL_STRESS_LIMITS["tension"], "92 N/mm² (tension)")):
        stress.axhline(limit * _N_MM2, color="#b5341f", lw=0.8, ls=":")
        stress.annotate(name, (0.02, limit * _N_MM2), xycoords=("axes fraction", "data"),
                        va="bottom", fontsize=7, color="#b5341f")
    relative.axhline(RELATIVE_DISPLACEMENT_LIMIT * MM, color="#b5341f", lw=0.8, ls=":")
    stress.set_ylabel("additional rail stress [N/mm²]\n(solid: compression, dashed: tension)")
    relative.set_ylabel("rail–support displacement, braking [mm]")
    for axes in (stress, relative):
        axes.set_xlabel("deck length [m]")
        axes.set_ylim(bottom=0)
        axes.grid(alpha=0.3)
    stress.legend(fontsize=7)
    return figure


def draw_bridge_profiles(tables, params):
    """The additional rail stress along the track of the governing bridge (the experiment
    ``bridge_profiles``), above with the train where the combined compression is largest,
    below where the combined tension is: the temperature stage's, the braking train's alone
    and combined, against the code's limits (dotted), combined beyond them in red, the deck
    shaded and the train a bar; and its caption."""
    table = tables["profiles"]
    first = table.iloc[0]
    plt = _pyplot()
    figure, panels = plt.subplots(2, 1, figsize=(7.4, 5.4), sharex=True,
                                  constrained_layout=True)
    x = table["x"].to_numpy()
    limits = (-RAIL_STRESS_LIMITS["compression"] * _N_MM2, RAIL_STRESS_LIMITS["tension"] * _N_MM2)
    for axes, name in zip(panels, ("compression", "tension"), strict=True):
        combined = table[f"combined_{name}"].to_numpy() * _N_MM2
        axes.axvspan(first["bridge_start"], first["bridge_end"], color="#e8e8e8", lw=0,
                     label="deck")
        axes.plot(x, table["thermal"] * _N_MM2, color="#777777", lw=1.0, label="temperature")
        axes.plot(x, table[f"braking_{name}"] * _N_MM2, color="#1f4e9c", lw=1.0,
                  label="braking train alone")
        axes.plot(x, combined, color="black", lw=1.4, label="combined")
        beyond = (combined < limits[0]) | (combined > limits[1])
        axes.plot(x[beyond], combined[beyond], "o", ms=2.5, color="#b5341f",
                  label="combined beyond the limit" if beyond.any() else None)
        for limit in limits:
            axes.axhline(limit, color="#b5341f", lw=0.8, ls=":")
        head, direction = first[f"head_{name}"], first[f"direction_{name}"]
        axes.plot([head - direction * first["train_length"], head], [0.92 * limits[1]] * 2,
                  color="#6a9be0", lw=4, solid_capstyle="butt", label="train")
        axes.set_ylabel(f"additional rail stress [N/mm²]\n(worst {name})")
        axes.grid(alpha=0.3)
    panels[1].set_xlabel("x along the track [m]")
    panels[0].legend(fontsize=7, ncol=2, loc="lower left")
    travel = {1: "toward +x", -1: "toward −x"}
    caption = (
        "Additional rail stress along the track of the governing bridge of the study (the most "
        f"utilised in combined compression: a {first['deck_length']:g} m deck on a fixed "
        f"bearing of K = {first['bearing_stiffness'] / 1e6:g} MN/m; its row is "
        f"{first['status']}), with the braking train where the combined compression is "
        f"largest (above: head at x = {first['head_compression']:g} m, travelling "
        f"{travel[int(first['direction_compression'])]}) and where the combined tension is "
        f"(below: head at {first['head_tension']:g} m, "
        f"{travel[int(first['direction_tension'])]}): the temperature stage's, the train's alone "
        "(the staged state minus the temperature stage's) and combined, against the code's "
        "72 and 92 N/mm² (dotted; combined beyond them in red); the deck is shaded, the train "
        "a bar. Compression is negative.")
    return figure, caption
