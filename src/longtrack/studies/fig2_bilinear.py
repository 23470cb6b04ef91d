"""The Fig. 2 peak cases on the bilinear track in the time domain: a table for the report."""

from __future__ import annotations

import pandas as pd

from longtrack.core.resistance import Bilinear
from longtrack.solvers.timedomain import integrate_passage
from longtrack.studies.grid import cases_from_frame

__all__ = ["fig2_on_bilinear"]


def fig2_on_bilinear(summary, travels, elastic_limit: float, dx: float = 0.5):
    """The Fig. 2 peak case of the lightest damping, per mass variant of *summary* (a Fig. 2
    study table), run on the bilinear track (r_max = k·u₀, the study's k) over each of *travels*
    [m]: the peak max|u| with plasticity against the linear closed form's, and the creep.

    Returns a DataFrame: mass_variant, m [kg/m], c, Ls [m], travel [m], r_max [N/m],
    elastic_limit [m], u_total_max_linear, u_total_max [m], N_total_max [N], residual_creep
    [m], steps."""

    ok = summary[summary["status"] == "ok"]
    light = ok[ok["c"] == ok["c"].min()]
    rows = []
    for variant, group in light.groupby("mass_variant", sort=False):
        peak = group.loc[[group["u_total_max"].idxmax()]]
        case = cases_from_frame(peak)
        resistance = Bilinear(float(case.foundation_stiffness[0]) * elastic_limit,
                              elastic_limit)
        for travel in travels:
            result = integrate_passage(case, travel=float(travel), unloaded=resistance, dx=dx)
            rows.append({"mass_variant": variant, "m": float(peak["m"].iloc[0]),
                         "c": float(peak["c"].iloc[0]), "Ls": float(peak["Ls"].iloc[0]),
                         "travel": float(travel), "r_max": resistance.plastic_resistance,
                         "elastic_limit": elastic_limit,
                         "u_total_max_linear": float(peak["u_total_max"].iloc[0]),
                         "u_total_max": result.u_total_max,
                         "N_total_max": result.N_total_max,
                         "residual_creep": result.residual_creep, "steps": result.steps})
    return pd.DataFrame(rows)

