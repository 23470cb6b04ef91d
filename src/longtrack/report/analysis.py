"""The numbers behind the report's figures, tables and claims (no plotting: tables in, tables
out, SI inside).  Each function names the role of the study it reads
(:mod:`longtrack.studies.roles`)."""

from __future__ import annotations

import numpy as np
import pandas as pd

from longtrack.core.model import critical_speed
from longtrack.core.paper_statements import (
    PAPER_CRITICAL_RANGE_KMH,
    PAPER_PEAK_LS,
)
from longtrack.core.parameters import PARAMETERS
from longtrack.core.statuses import STATUS_OK
from longtrack.core.units import KMH_PER_M_S
from longtrack.report.curves import curve_keys, curves, same_curve

__all__ = ["peak_locations", "dynamic_factors", "paper_method_deviation", "critical_speed_table",
           "critical_speed_records", "dynamic_factor_table", "dynamic_factor_records",
           "study_table", "failed_cases",
           "fig2_peaks", "fig2_peak_records", "paper_method_error", "peak_crossings",
           "peak_crossing_records",
           "peak_outcome", "phased_peaks", "phased_peak_records", "PHASED_LOADS",
           "PAPER_CRITICAL_RANGE_KMH", "PAPER_PEAK_LS", "significance_amplitude",
           "contact_loss_amplitude"]

#: km/h per m/s.


def _peak(ls: np.ndarray, values: np.ndarray) -> tuple[float, float]:
    """Peak of a sampled curve refined by a parabola through the best three points."""
    best = int(np.argmax(values))
    if 0 < best < len(values) - 1:
        y0, y1, y2 = values[best - 1:best + 2]
        denominator = y0 - 2 * y1 + y2
        shift = 0.5 * (y0 - y2) / denominator if denominator != 0 else 0.0
        step = ls[best + 1] - ls[best]
        return ls[best] + shift * step, y1 - 0.25 * (y0 - y2) * shift
    return float(ls[best]), float(values[best])


def peak_locations(summary: pd.DataFrame) -> pd.DataFrame:
    """Peak of max|u| over L_s for every curve (mass variant, k, c and any other study axis,
    :func:`~longtrack.report.curves.curves`): L_s at the peak [m] (NaN where the maximum
    sits at an end of the L_s range: no interior peak) and its value [m]."""
    rows = []
    for key, group in curves(summary, along=("Ls",)):
        group = group.sort_values("Ls")
        ls = group["Ls"].to_numpy()
        values = group["u_total_max"].to_numpy()
        best = int(np.argmax(values))
        interior = 0 < best < len(values) - 1
        peak_ls, peak_value = _peak(ls, values)
        rows.append({**key, "peak_Ls": peak_ls if interior else np.nan, "peak_u": peak_value})
    return pd.DataFrame(rows)


def dynamic_factors(summary: pd.DataFrame) -> pd.DataFrame:
    """Dynamic factors of the constant-load response against speed, per curve (mass variant,
    k, c, …): u_static_max(v)/u_static_max(0) and N_static_max(v)/N_static_max(0)."""
    rows = []
    for key, group in curves(summary, along=("speed_kmh",)):
        group = group.sort_values("speed_kmh")
        still = group.iloc[0]
        if still["speed_kmh"] != 0:
            raise ValueError("the dynamic factor needs the speed 0 km/h in the study")
        rows.append(pd.DataFrame({
            **key, "m": group["m"], "speed_kmh": group["speed_kmh"],
            "displacement_factor": group["u_static_max"] / still["u_static_max"],
            "force_factor": group["N_static_max"] / still["N_static_max"],
        }))
    return pd.concat(rows, ignore_index=True)


def paper_method_deviation(fig2: pd.DataFrame, paper_method: pd.DataFrame) -> pd.DataFrame:
    """The Fig. 2 rows with ``deviation``, the relative difference of u_total_max computed by the
    paper's method (λ = 780 m, n = 1000) from the exact one, per L_s on each curve."""
    merged = fig2.merge(paper_method, on=[*curve_keys(fig2, along=("Ls",)), "Ls"],
                        suffixes=("", "_paper"))
    merged["deviation"] = np.abs(merged["u_total_max_paper"] / merged["u_total_max"] - 1)
    return merged


def critical_speed_records(config: dict) -> pd.DataFrame:
    """v_cr = √(EA/m) (eq. 7) for each mass variant, SI: ``mass_variant``, ``m`` [kg/m],
    ``v_cr`` [m/s], ``within_paper_range`` (the paper's 4000–7000 km/h)."""
    ea = config["track"]["E_Pa"] * config["track"]["A_m2"]
    low, high = PAPER_CRITICAL_RANGE_KMH
    rows = []
    for name, mass in config["mass_variants_kg_m"].items():
        v = float(critical_speed(ea, mass))
        rows.append({"mass_variant": name, "m": mass, "v_cr": v,
                     "within_paper_range": bool(low <= v * KMH_PER_M_S <= high)})
    return pd.DataFrame(rows)


def critical_speed_table(config: dict) -> pd.DataFrame:
    """:func:`critical_speed_records` for the report, in km/h beside m/s."""
    records = critical_speed_records(config)
    return pd.DataFrame({
        "mass variant": records["mass_variant"], "m [kg/m]": records["m"],
        "v_cr [m/s]": records["v_cr"], "v_cr [km/h]": records["v_cr"] * KMH_PER_M_S,
        "within the paper's 4000–7000 km/h": np.where(records["within_paper_range"], "yes",
                                                       "no")})


def dynamic_factor_records(summary: pd.DataFrame, speed_kmh: float = 300.0) -> pd.DataFrame:
    """:func:`dynamic_factors` at *speed_kmh* [km/h], per mass variant and k."""
    factors = dynamic_factors(summary)
    return factors[np.isclose(factors["speed_kmh"], speed_kmh)].reset_index(drop=True)


def dynamic_factor_table(summary: pd.DataFrame, speed_kmh: float = 300.0) -> pd.DataFrame:
    """Dynamic factors of the constant-load response at *speed_kmh*, per mass variant and k."""
    at = dynamic_factor_records(summary, speed_kmh)
    return pd.DataFrame({
        "mass variant": at["mass_variant"], "k [MN/m²]": at["k"] / 1e6,
        f"displacement factor at {speed_kmh:.0f} km/h": at["displacement_factor"],
        f"rail-force factor at {speed_kmh:.0f} km/h": at["force_factor"],
    })


def study_table(summaries: dict[str, pd.DataFrame], seconds: dict[str, float]) -> pd.DataFrame:
    """One row per study: cases, solver, a count per status, the rows beyond the elastic limit
    u₀ of the track's resistance, solve time."""
    statuses = sorted({status for frame in summaries.values() for status in frame["status"]},
                      key=lambda status: (status != STATUS_OK, status))
    rows = []
    for name, frame in summaries.items():
        counts = frame["status"].value_counts()
        rows.append({"study": name, "cases": len(frame),
                     "solver": ", ".join(sorted(frame["solver"].unique())),
                     **{status: int(counts.get(status, 0)) for status in statuses},
                     "beyond u₀": int(frame["beyond_elastic_limit"].sum())
                     if "beyond_elastic_limit" in frame else 0,
                     "solve time [s]": seconds.get(name, float("nan"))})
    return pd.DataFrame(rows)


def failed_cases(summaries: dict[str, pd.DataFrame], limit: int = 20,
                 total: int = 25) -> pd.DataFrame:
    """The first *limit* cases per study whose status is not 'ok', at most *total* in all (a
    table of the report), with the inputs the parameter table marks as shown, in their config
    units."""
    shown = [p for p in PARAMETERS.values() if p.shown]
    columns = ["study", "status", *(f"{p.label} [{p.display_unit}]" for p in shown)]
    parts = []
    for name, frame in summaries.items():
        bad = frame[frame["status"] != STATUS_OK].head(limit)
        if len(bad):
            parts.append(pd.DataFrame({
                "study": name, "status": bad["status"],
                **{f"{p.label} [{p.display_unit}]": bad[p.column] / p.to_si for p in shown}}))
    return (pd.concat(parts, ignore_index=True).head(total) if parts
            else pd.DataFrame(columns=columns))


def fig2_peak_records(summary: pd.DataFrame) -> pd.DataFrame:
    """:func:`peak_locations` per curve, with the constant part's max|u₀| ``u_static_max``
    [m] and ``peak_ratio`` = peak max|u| / max|u₀|."""
    peaks = peak_locations(summary)
    constant = np.array([float(same_curve(summary, key)["u_static_max"].iloc[0])
                         for key in peaks[curve_keys(summary, along=("Ls",))]
                         .to_dict("records")])
    return peaks.assign(u_static_max=constant, peak_ratio=peaks["peak_u"] / constant)


def fig2_peaks(summary: pd.DataFrame) -> pd.DataFrame:
    """Peak of max|u| over L_s for each (mass variant, c), refined by a parabola; the peak L_s
    is NaN where max|u| is largest at an end of the L_s range (no peak inside it)."""
    records = fig2_peak_records(summary)
    return pd.DataFrame({
        "mass variant": records["mass_variant"], "c [N·s/m²]": records["c"],
        "peak L_s [m]": records["peak_Ls"], "peak max|u| [mm]": records["peak_u"] * 1e3,
        "constant part max|u₀| [mm]": records["u_static_max"] * 1e3,
        "peak / constant part": records["peak_ratio"]})


def paper_method_error(fig2: pd.DataFrame, paper_method: pd.DataFrame) -> float:
    """Largest relative error of the paper-method (λ = 780 m, n = 1000) Fig. 2 curves."""
    return float(paper_method_deviation(fig2, paper_method)["deviation"].max())


def peak_crossing_records(summary: pd.DataFrame, target: float = PAPER_PEAK_LS
                          ) -> pd.DataFrame:
    """For each (mass variant, k): ``c_min``, ``c_max`` [N·s/m²] of the dampings with a peak
    inside the L_s range (NaN if none), ``Ls_min``, ``Ls_max`` [m] of those peaks, and
    ``crossings``, the dampings c at which the Fig. 2 peak sits at L_s = *target* [m] (linear
    interpolation between neighbouring c; a tuple, empty if none)."""
    rows = []
    for key, group in curves(peak_locations(summary), along=("c",)):
        group = group.sort_values("c").dropna(subset=["peak_Ls"])
        c, ls = group["c"].to_numpy(), group["peak_Ls"].to_numpy() - target
        crossings = tuple(float(c[i] - ls[i] * (c[i + 1] - c[i]) / (ls[i + 1] - ls[i]))
                          for i in range(len(c) - 1)
                          if ls[i] * ls[i + 1] <= 0 and ls[i] != ls[i + 1])
        some = len(c) > 0
        rows.append({**key,
                     "c_min": c.min() if some else np.nan, "c_max": c.max() if some else np.nan,
                     "Ls_min": ls.min() + target if some else np.nan,
                     "Ls_max": ls.max() + target if some else np.nan, "crossings": crossings})
    return pd.DataFrame(rows)


def peak_crossings(summary: pd.DataFrame, target: float = PAPER_PEAK_LS) -> pd.DataFrame:
    """:func:`peak_crossing_records` for the report."""
    return pd.DataFrame([{
        "mass variant": row.mass_variant, "k [kN/m²]": row.k / 1e3,
        "c range with a peak [N·s/m²]": (f"{row.c_min:.0f}–{row.c_max:.0f}"
                                         if np.isfinite(row.c_min) else "none"),
        "peak L_s over that range [m]": (f"{row.Ls_min:.3f}–{row.Ls_max:.3f}"
                                         if np.isfinite(row.c_min) else "–"),
        f"c putting the peak at {target:g} m [N·s/m²]":
            ", ".join(f"{x:.0f}" for x in row.crossings) or "none",
    } for row in peak_crossing_records(summary, target).itertuples()])


def peak_outcome(crossings: pd.DataFrame, target: float = PAPER_PEAK_LS) -> str:
    """One plain sentence: which combinations put the Fig. 2 peak at *target* [m], if any
    (*crossings* from :func:`peak_crossing_records`)."""
    hits = crossings[crossings["crossings"].map(len) > 0]
    misses = sorted({variant.replace("_", " ") for variant in crossings["mass_variant"]}
                    - {variant.replace("_", " ") for variant in hits["mass_variant"]})
    if hits.empty:
        return "No combination of damping, stiffness and mass within the paper's ranges puts " \
               f"the peak at {target:g} m."
    sentences = [f"With {row.mass_variant.replace('_', ' ')} and k = {row.k / 1e3:.0f} kN/m², "
                 f"the peak is at {target:g} m for c ≈ "
                 f"{', '.join(f'{x:.0f}' for x in row.crossings)} N·s/m²."
                 for row in hits.itertuples()]
    if misses:
        sentences.append(f"With {' or '.join(misses)} it never is, whatever c in the paper's "
                         "range.")
    sentences.append("The paper's value is therefore reachable only for the combinations "
                     "named, none of which the paper states.")
    return " ".join(sentences)


#: The load roles of the phased comparison, with their labels.
PHASED_LOADS = {"fig2": "in phase, uniform (the paper)", "axles": "in phase, axles",
                "axles_phased": "own phase, axles", "distributed_phased": "own phase, uniform"}


def phased_peak_records(roles: dict[str, pd.DataFrame]) -> pd.DataFrame:
    """Per (mass variant, c) of the Fig. 2 conditions, SI: the constant part ``u_static_max``,
    the peak over L_s of the varying amplitude max|U| of each load role bound
    (``u_dyn_peak_<role>``, :data:`PHASED_LOADS`), and ``phased_ratio`` of the phased to the
    in-phase axle loads' peaks (where both are bound)."""
    rows = []
    for key, group in curves(roles["fig2"], along=("Ls", "load")):
        row = {**key, "u_static_max": float(group["u_static_max"].max())}
        for role in PHASED_LOADS:
            if role in roles:
                same = same_curve(roles[role], key)
                row[f"u_dyn_peak_{role}"] = float(same["u_dyn_amp_max"].max())
        if {"axles", "axles_phased"} <= roles.keys():
            row["phased_ratio"] = row["u_dyn_peak_axles_phased"] / row["u_dyn_peak_axles"]
        rows.append(row)
    return pd.DataFrame(rows)


def phased_peaks(roles: dict[str, pd.DataFrame]) -> pd.DataFrame:
    """:func:`phased_peak_records` for the report, in mm, labelled by load."""
    records = phased_peak_records(roles)
    table = {"mass variant": records["mass_variant"],
             "c [N·s/m²]": [f"{damping:.0f}" for damping in records["c"]],
             "constant part max|u₀| [mm]": records["u_static_max"] * 1e3}
    for role, label in PHASED_LOADS.items():
        if f"u_dyn_peak_{role}" in records:
            table[f"{label}: peak max|U| [mm]"] = records[f"u_dyn_peak_{role}"] * 1e3
    if "phased_ratio" in records:
        table["own phase / in phase (axles)"] = records["phased_ratio"]
    return pd.DataFrame(table)


def significance_amplitude(summary: pd.DataFrame, amplitude: float, significant: float
                           ) -> pd.Series:
    """s₀ [m] at which the varying amplitude max|U| reaches *significant* × the constant part's
    max|u₀| (max|U| is linear in s₀: the rows' *amplitude* scaled)."""
    return amplitude * significant / (summary["u_dyn_amp_max"] / summary["u_static_max"])


def contact_loss_amplitude(summary: pd.DataFrame, amplitude: float, params) -> pd.Series:
    """s₀ [m] at which the axle force 2|F| reaches the vehicle's static axle load
    (``static_axle_load_N``, :func:`~longtrack.core.load_laws.static_axle_load`; 2|F| from the
    rows' Δθ = μ_v·2|F|·N_axles/(2l_t), linear in s₀)."""
    axle_force = summary["dtheta"] * params["train_length_m"] / (params["mu_v"] * params["axles"])
    return amplitude * params["static_axle_load_N"] / axle_force
