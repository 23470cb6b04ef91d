"""How good is the paper's Fourier discretisation (λ = 780 m, n = 1000)?  Errors of the spectral
method against the exact closed form as the period λ and the number of modes n change."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

from longtrack.api import summarise_cases
from longtrack.core.cases import Cases
from longtrack.core.paper_statements import PAPER_PEAK_LS
from longtrack.solvers.base import PAPER_DISCRETISATION, Discretisation
from longtrack.studies.grid import at_imperfection_length, cases_from_frame, study_cases

__all__ = ["discretisation_errors", "fig2_cases"]


def discretisation_errors(cases: Cases, labels: list[str], periods, modes) -> pd.DataFrame:
    """Relative error of u_total_max and the spectral error estimate for each case and each
    discretisation: periods λ [m] at the paper's Ω_max = 2π·1000/780 rad/m (n ∝ λ), and numbers
    of modes n at the paper's λ = 780 m.

    Returns a long table: label, sweep ('period' or 'modes'), period [m], modes, error,
    estimate (both relative to the exact u_total_max).
    """
    exact = summarise_cases(cases)["u_total_max"]
    density = PAPER_DISCRETISATION.modes / PAPER_DISCRETISATION.period
    plans = [("period", Discretisation(float(p), max(1, round(density * p)))) for p in periods]
    plans += [("modes", Discretisation(PAPER_DISCRETISATION.period, int(n))) for n in modes]
    rows = []
    for sweep, disc in plans:
        # No error bound: the point is to see how large the error of a poor choice is.
        result = summarise_cases(cases, "spectral", discretisation=disc,
                                 error_bound=math.inf)
        for i, label in enumerate(labels):
            rows.append({"label": label, "sweep": sweep, "period": disc.period,
                         "modes": disc.modes,
                         "error": abs(result["u_total_max"][i] / exact[i] - 1),
                         "estimate": result["error_estimate"][i]})
    return pd.DataFrame(rows)


def fig2_cases(settings: dict, imperfection_length: float = PAPER_PEAK_LS
               ) -> tuple[Cases, list[str]]:
    """The Fig. 2 study's tracks (each c and mass variant, its first speed and k) at one L_s."""
    frame = study_cases(settings)
    frame = frame[np.isclose(frame["k"], frame["k"].iloc[0])]
    frame = at_imperfection_length(frame.drop_duplicates(["c", "mass_variant"]),
                                   imperfection_length)
    cases = cases_from_frame(frame)
    labels = [f"m = {m:g} kg/m, c = {c:.0f} N·s/m²" for m, c in zip(frame["m"], frame["c"],
                                                                    strict=True)]
    return cases, labels

