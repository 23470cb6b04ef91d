"""How much of the varying response survives when each axle meets the imperfection at its own
phase, as a function of the bogie geometry measured in imperfection lengths."""

from __future__ import annotations

import numpy as np
import pandas as pd

from longtrack.core.paper_statements import PAPER_PEAK_LS
from longtrack.loads.axles import AxleLoads, axle_layout
from longtrack.loads.phased import PhasedLoad
from longtrack.solvers.closed import summarise_closed
from longtrack.studies.config import ConfigError, axis_values

__all__ = ["cancellation_map", "study_cancellation", "cancellation_axes", "MAP_LENGTH",
           "MAX_MAP_CELLS"]

#: The report's cancellation map is at the paper's reported Fig. 2 peak L_s [m]; its bogie
#: geometry is config ``cancellation`` (by default wheelbases a/L_s = 0.5 … 8 and pivot
#: spacings b/L_s = 20 … 32: the assumed EMU-250's bogies lie inside).
MAP_LENGTH = PAPER_PEAK_LS
#: The largest map (wheelbases × pivot spacings): two closed-form maxima each, about 5 ms.
MAX_MAP_CELLS = 10_000


def cancellation_axes(section: dict) -> tuple[np.ndarray, np.ndarray]:
    """The map's a/L_s and b/L_s [–] from config section ``cancellation``, refused (naming the
    key) where an axis is empty or reversed or the map has more than :data:`MAX_MAP_CELLS`
    cells."""
    axes = tuple(axis_values(section[key], "cancellation", key)
                 for key in ("wheelbase_over_Ls", "pivot_over_Ls"))
    cells = axes[0].size * axes[1].size
    if cells > MAX_MAP_CELLS:
        raise ConfigError(f"cancellation: {axes[0].size} wheelbases × {axes[1].size} pivot "
                          f"spacings = {cells} cells; at most {MAX_MAP_CELLS}")
    return axes


def cancellation_map(case, train_length: float, cars: int, wheelbase_ratios,
                     pivot_ratios) -> pd.DataFrame:
    """Ratio of the peak varying amplitude max|U| with each axle at its own phase to the same
    axles in phase, for bogie wheelbases a = (a/L_s)·L_s and pivot spacings b = (b/L_s)·L_s.

    Parameters
    ----------
    case : Cases
        One case (track, speed, ω = 2πv/L_s and κ = 2π/L_s of its imperfection length L_s).
    train_length : float
        2·l_t [m], shared equally by *cars* cars of two two-axle bogies each.
    wheelbase_ratios, pivot_ratios : array_like
        a/L_s and b/L_s [–].

    Returns
    -------
    DataFrame
        wheelbase_over_Ls, pivot_over_Ls, wheelbase [m], pivot_spacing [m], ratio [–] (NaN
        where the bogies do not fit in a car).
    """
    length = 2 * np.pi / float(case.imperfection_wavenumber[0])
    rows = []
    for a in np.asarray(wheelbase_ratios, dtype=float):
        for b in np.asarray(pivot_ratios, dtype=float):
            try:
                positions = tuple(axle_layout(train_length, cars, b * length, a * length))
            except ValueError:
                ratio = np.nan
            else:
                in_phase, phased = (
                    summarise_closed(case, load, dynamic_only=True)["u_dyn_amp_max"][0]
                    for load in (AxleLoads(positions), PhasedLoad(AxleLoads(positions))))
                ratio = phased / in_phase
            rows.append({"wheelbase_over_Ls": a, "pivot_over_Ls": b,
                         "wheelbase": a * length, "pivot_spacing": b * length, "ratio": ratio})
    return pd.DataFrame(rows)


def study_cancellation(settings: dict, imperfection_length: float, wheelbase_ratios,
                       pivot_ratios) -> pd.DataFrame:
    """:func:`cancellation_map` for a study's first track and speed at its lightest damping,
    at one imperfection length L_s [m], for the assumed EMU-250 number of cars."""
    from longtrack.loads.axles import EMU250_LAYOUT
    from longtrack.studies.grid import at_imperfection_length, cases_from_frame, study_cases

    frame = study_cases(settings)
    frame = at_imperfection_length(frame[frame["c"] == frame["c"].min()].iloc[:1],
                                   imperfection_length)
    table = cancellation_map(cases_from_frame(frame), float(frame["train_length"].iloc[0]),
                             EMU250_LAYOUT["cars"], wheelbase_ratios, pivot_ratios)
    for column in ("speed_kmh", "k", "c", "m", "mass_variant"):
        table[column] = frame[column].iloc[0]
    table["Ls"] = imperfection_length
    return table
