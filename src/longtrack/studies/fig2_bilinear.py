"""The Fig. 2 peak cases on the bilinear track: their periodic state, and the passage of the
train in the time domain approaching it, for the report."""

from __future__ import annotations

import dataclasses

import numpy as np
import pandas as pd

from longtrack.api import summarise_cases
from longtrack.core.statuses import STATUS_OK
from longtrack.solvers.nonlinear import track_resistances
from longtrack.solvers.options import NonlinearOptions
from longtrack.studies.grid import cases_from_frame

__all__ = ["fig2_on_bilinear"]


def fig2_on_bilinear(summary, travels, elastic_limit: float, dx: float = 0.5,
                     phases: int = NonlinearOptions.phases):
    """The Fig. 2 peak case of the lightest damping, per mass variant of *summary* (a Fig. 2
    study table), on the bilinear track (r_max = k·u₀ and k_L·u₀, the study's k and k_L): its
    periodic state (*phases* samples per period) and the passage of the train over each of
    *travels* [m] (grid *dx* [m]): the peak max|u| with plasticity against the linear closed
    form's, and the creep.

    Returns a DataFrame: mass_variant, m [kg/m], c, Ls [m], travel [m], r_max [N/m],
    elastic_limit [m], u_total_max_linear, u_total_max [m], N_total_max [N], residual_creep
    [m], steps (of the passage), and the periodic state's u_total_max_periodic [m],
    N_total_max_periodic [N], residual_creep_periodic [m], periodic_error_estimate (the
    largest of its estimates) and periodic_status."""
    # Imported here: the Snakefile imports this module through the experiments' registry at
    # every start, and the compiled march (Numba) loads only in the job that runs it.
    from longtrack.solvers.timedomain import integrate_passage

    ok = summary[summary["status"] == STATUS_OK]
    light = ok[ok["c"] == ok["c"].min()]
    rows = []
    for variant, group in light.groupby("mass_variant", sort=False):
        peak = group.loc[[group["u_total_max"].idxmax()]]
        case = cases_from_frame(peak)
        case = dataclasses.replace(case, elastic_limit=np.full(1, elastic_limit))
        resistance, loaded = track_resistances(case)
        state = summarise_cases(case, "nonlinear", phases=phases)
        periodic = {"u_total_max_periodic": float(state["u_total_max"][0]),
                    "N_total_max_periodic": float(state["N_total_max"][0]),
                    "residual_creep_periodic": float(state["residual_creep"][0]),
                    "periodic_error_estimate": float(max(
                        state[name][0] for name in ("error_estimate", "force_error_estimate",
                                                    "creep_error_estimate"))),
                    "periodic_status": str(state["status"][0])}
        for travel in travels:
            result = integrate_passage(case, travel=float(travel), unloaded=resistance,
                                       loaded=loaded, dx=dx)
            rows.append({"mass_variant": variant, "m": float(peak["m"].iloc[0]),
                         "c": float(peak["c"].iloc[0]), "Ls": float(peak["Ls"].iloc[0]),
                         "travel": float(travel), "r_max": resistance.plastic_resistance,
                         "elastic_limit": elastic_limit,
                         "u_total_max_linear": float(peak["u_total_max"].iloc[0]),
                         "u_total_max": result.u_total_max,
                         "N_total_max": result.N_total_max,
                         "residual_creep": result.residual_creep, "steps": result.steps,
                         **periodic})
    return pd.DataFrame(rows)

