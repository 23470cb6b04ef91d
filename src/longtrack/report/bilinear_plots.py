"""The report's plot of the bilinear track's periodic state: the passage of the train in the
time domain approaching it.  Tables in SI; mm and m only on the axes."""

from __future__ import annotations

import pandas as pd

from longtrack.report.plots import MM, _pyplot

__all__ = ["figure_passage_approach"]


def figure_passage_approach(table: pd.DataFrame):
    """max|u| of the passage against its travel for each Fig. 2 peak case, with the periodic
    state's value as a line (dashed: ± its error estimate)."""
    plt = _pyplot()
    figure, axes = plt.subplots(figsize=(7.2, 3.0), constrained_layout=True)
    for index, (variant, group) in enumerate(table.groupby("mass_variant", sort=False)):
        colour = f"C{index}"
        group = group.sort_values("travel")
        label = f"{variant.replace('_', ' ')}, L_s = {group['Ls'].iloc[0]:g} m"
        axes.plot(group["travel"], group["u_total_max"] * MM, "o-", color=colour,
                  label=f"passage, {label}")
        periodic = group["u_total_max_periodic"].iloc[0] * MM
        estimate = group["periodic_error_estimate"].iloc[0]
        axes.axhline(periodic, color=colour, lw=1.2, label=f"periodic state, {label}")
        for side in (-1, 1):
            axes.axhline(periodic * (1 + side * estimate), color=colour, lw=0.6, ls="--")
        axes.plot(group["travel"], group["u_total_max_linear"] * MM, ":", color=colour,
                  label=f"linear track, {label}")
    axes.set_xscale("log")
    axes.set_xlabel("travel of the passage [m]")
    axes.set_ylabel("max|u| [mm]")
    axes.grid(alpha=0.3, which="both")
    axes.legend(fontsize=6)
    return figure
