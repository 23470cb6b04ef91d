"""The numbers behind the report's figures, tables and claims (no plotting: tables in, tables
out, SI inside).  Each function names the role of the study it reads
(:mod:`longtrack.studies.roles`)."""

from __future__ import annotations

import numpy as np
import pandas as pd

from longtrack.core.model import critical_speed
from longtrack.core.parameters import PARAMETERS
from longtrack.studies.grid import solve_row

__all__ = ["peak_locations", "dynamic_factors", "paper_method_deviation",
           "critical_speed_table", "dynamic_factor_table", "study_table", "failed_cases",
           "fig2_peaks", "paper_method_error", "peak_crossings", "peak_outcome",
           "response_extent", "phased_peaks", "PHASED_LOADS", "PAPER_CRITICAL_RANGE_KMH",
           "PAPER_PEAK_LS", "KMH"]

#: km/h per m/s.
KMH = 3.6
#: What the paper says: critical speed 4000–7000 km/h (section 3) [km/h].
PAPER_CRITICAL_RANGE_KMH = (4000.0, 7000.0)
#: What the paper says: the Fig. 2 peak is at L_s = 0.75 m (section 5) [m].
PAPER_PEAK_LS = 0.75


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
    """Peak of max|u| over L_s for every (mass variant, k, c): L_s at the peak [m] (NaN where
    the maximum sits at an end of the L_s range: no interior peak) and its value [m]."""
    rows = []
    for (variant, stiffness, damping), group in summary.groupby(["mass_variant", "k", "c"]):
        group = group.sort_values("Ls")
        ls = group["Ls"].to_numpy()
        values = group["u_total_max"].to_numpy()
        best = int(np.argmax(values))
        interior = 0 < best < len(values) - 1
        peak_ls, peak_value = _peak(ls, values)
        rows.append({"mass_variant": variant, "k": stiffness, "c": damping,
                     "peak_Ls": peak_ls if interior else np.nan, "peak_u": peak_value})
    return pd.DataFrame(rows)


def dynamic_factors(summary: pd.DataFrame) -> pd.DataFrame:
    """Dynamic factors of the constant-load response against speed, per (mass variant, k):
    u_static_max(v)/u_static_max(0) and N_static_max(v)/N_static_max(0)."""
    rows = []
    for (variant, stiffness, damping), group in summary.groupby(["mass_variant", "k", "c"]):
        group = group.sort_values("speed_kmh")
        still = group.iloc[0]
        if still["speed_kmh"] != 0:
            raise ValueError("the dynamic factor needs the speed 0 km/h in the study")
        rows.append(pd.DataFrame({
            "mass_variant": variant, "k": stiffness, "c": damping, "m": group["m"],
            "speed_kmh": group["speed_kmh"],
            "displacement_factor": group["u_static_max"] / still["u_static_max"],
            "force_factor": group["N_static_max"] / still["N_static_max"],
        }))
    return pd.concat(rows, ignore_index=True)


def paper_method_deviation(fig2: pd.DataFrame, paper_method: pd.DataFrame) -> pd.DataFrame:
    """The Fig. 2 rows with ``deviation``, the relative difference of u_total_max computed by the
    paper's method (λ = 780 m, n = 1000) from the exact one, per (L_s, c, mass variant)."""
    merged = fig2.merge(paper_method, on=["Ls", "c", "mass_variant"], suffixes=("", "_paper"))
    merged["deviation"] = np.abs(merged["u_total_max_paper"] / merged["u_total_max"] - 1)
    return merged


def critical_speed_table(config: dict) -> pd.DataFrame:
    """v_cr = √(EA/m) (eq. 7) for each mass variant, beside the paper's 4000–7000 km/h."""
    ea = config["track"]["E_Pa"] * config["track"]["A_m2"]
    rows = []
    for name, mass in config["mass_variants_kg_m"].items():
        v = float(critical_speed(ea, mass))
        low, high = PAPER_CRITICAL_RANGE_KMH
        rows.append({"mass variant": name, "m [kg/m]": mass, "v_cr [m/s]": v,
                     "v_cr [km/h]": v * KMH,
                     "within the paper's 4000–7000 km/h": "yes" if low <= v * KMH <= high
                     else "no"})
    return pd.DataFrame(rows)


def dynamic_factor_table(summary: pd.DataFrame, speed_kmh: float = 300.0) -> pd.DataFrame:
    """Dynamic factors of the constant-load response at *speed_kmh*, per mass variant and k."""
    factors = dynamic_factors(summary)
    at = factors[np.isclose(factors["speed_kmh"], speed_kmh)]
    return pd.DataFrame({
        "mass variant": at["mass_variant"], "k [MN/m²]": at["k"] / 1e6,
        f"displacement factor at {speed_kmh:.0f} km/h": at["displacement_factor"],
        f"rail-force factor at {speed_kmh:.0f} km/h": at["force_factor"],
    }).reset_index(drop=True)


def study_table(summaries: dict[str, pd.DataFrame], seconds: dict[str, float]) -> pd.DataFrame:
    """One row per study: cases, solver, a count per status, the rows beyond the elastic limit
    u₀ of the track's resistance, solve time."""
    statuses = sorted({status for frame in summaries.values() for status in frame["status"]},
                      key=lambda status: (status != "ok", status))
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


def failed_cases(summaries: dict[str, pd.DataFrame], limit: int = 20) -> pd.DataFrame:
    """The first *limit* cases per study whose status is not 'ok', with the inputs the
    parameter table marks as shown, in their config units."""
    shown = [p for p in PARAMETERS if p.shown]
    columns = ["study", "status", *(f"{p.label} [{p.display_unit}]" for p in shown)]
    parts = []
    for name, frame in summaries.items():
        bad = frame[frame["status"] != "ok"].head(limit)
        if len(bad):
            parts.append(pd.DataFrame({
                "study": name, "status": bad["status"],
                **{f"{p.label} [{p.display_unit}]": bad[p.column] / p.to_si for p in shown}}))
    return pd.concat(parts, ignore_index=True) if parts else pd.DataFrame(columns=columns)


def fig2_peaks(summary: pd.DataFrame) -> pd.DataFrame:
    """Peak of max|u| over L_s for each (mass variant, c), refined by a parabola; the peak L_s
    is NaN where max|u| is largest at an end of the L_s range (no peak inside it)."""
    peaks = peak_locations(summary)
    static = summary.groupby(["mass_variant", "c"])["u_static_max"].first()
    rows = []
    for row in peaks.itertuples():
        constant = float(static[(row.mass_variant, row.c)])
        rows.append({"mass variant": row.mass_variant, "c [N·s/m²]": row.c,
                     "peak L_s [m]": row.peak_Ls, "peak max|u| [mm]": row.peak_u * 1e3,
                     "constant part max|u₀| [mm]": constant * 1e3,
                     "peak / constant part": row.peak_u / constant})
    return pd.DataFrame(rows)


def paper_method_error(fig2: pd.DataFrame, paper_method: pd.DataFrame) -> float:
    """Largest relative error of the paper-method (λ = 780 m, n = 1000) Fig. 2 curves."""
    return float(paper_method_deviation(fig2, paper_method)["deviation"].max())


def peak_crossings(summary: pd.DataFrame, target: float = PAPER_PEAK_LS) -> pd.DataFrame:
    """For each (mass variant, k), the damping c [N·s/m²] at which the Fig. 2 peak sits at
    L_s = *target* (linear interpolation between neighbouring c), if any."""
    rows = []
    for (variant, stiffness), group in peak_locations(summary).groupby(["mass_variant", "k"]):
        group = group.sort_values("c").dropna(subset=["peak_Ls"])
        c, ls = group["c"].to_numpy(), group["peak_Ls"].to_numpy() - target
        crossings = [c[i] - ls[i] * (c[i + 1] - c[i]) / (ls[i + 1] - ls[i])
                     for i in range(len(c) - 1) if ls[i] * ls[i + 1] <= 0 and ls[i] != ls[i + 1]]
        rows.append({"mass variant": variant, "k [kN/m²]": stiffness / 1e3,
                     "c range with a peak [N·s/m²]":
                         f"{c.min():.0f}–{c.max():.0f}" if len(c) else "none",
                     "peak L_s over that range [m]":
                         f"{ls.min() + target:.3f}–{ls.max() + target:.3f}" if len(c) else "–",
                     "c putting the peak at 0.75 m [N·s/m²]":
                         ", ".join(f"{x:.0f}" for x in crossings) or "none"})
    return pd.DataFrame(rows)


def peak_outcome(crossings: pd.DataFrame) -> str:
    """One plain sentence: which combinations put the Fig. 2 peak at 0.75 m, if any."""
    key = "c putting the peak at 0.75 m [N·s/m²]"
    hits = crossings[crossings[key] != "none"]
    misses = sorted({row["mass variant"].replace("_", " ") for _, row in crossings.iterrows()}
                    - {row["mass variant"].replace("_", " ") for _, row in hits.iterrows()})
    if hits.empty:
        return "No combination of damping, stiffness and mass within the paper's ranges puts " \
               "the peak at 0.75 m."
    sentences = [f"With {row['mass variant'].replace('_', ' ')} and k = "
                 f"{row['k [kN/m²]']:.0f} kN/m², the peak is at 0.75 m for c ≈ {row[key]} N·s/m²."
                 for _, row in hits.iterrows()]
    if misses:
        sentences.append(f"With {' or '.join(misses)} it never is, whatever c in the paper's "
                         "range.")
    sentences.append("The paper's value is therefore reachable only for the combinations "
                     "named, none of which the paper states.")
    return " ".join(sentences)


def response_extent(row, fraction: float = 0.01, part: str = "total") -> float:
    """Distance [m] beyond the train's ends within which the response exceeds *fraction* of its
    peak (the larger of the two sides), from the closed form out to 5 km."""
    xi = np.linspace(-5000.0, 5000.0, 100001)
    solution = solve_row(row, xi=xi)
    magnitude = (np.abs(solution.u_static) if part == "static"
                 else np.abs(solution.u_static) + np.abs(solution.u_dynamic))
    above = np.flatnonzero(magnitude >= fraction * magnitude.max())
    return float(max(xi[above[-1]], -xi[above[0]]) - row["train_length"] / 2)


#: The load roles of the phased comparison, with their labels.
PHASED_LOADS = {"fig2": "in phase, uniform (the paper)", "axles": "in phase, axles",
                "axles_phased": "own phase, axles", "distributed_phased": "own phase, uniform"}


def phased_peaks(roles: dict[str, pd.DataFrame]) -> pd.DataFrame:
    """Per (mass variant, c) of the Fig. 2 conditions: the peak over L_s of the varying
    amplitude max|U| [m] for each load bound (in phase and phased), the constant part, and
    the ratio of the phased to the in-phase axle loads' peaks."""
    rows = []
    keys = ["mass_variant", "c"]
    for (variant, damping), group in roles["fig2"].groupby(keys):
        row = {"mass variant": variant, "c [N·s/m²]": f"{damping:.0f}",
               "constant part max|u₀| [mm]": float(group["u_static_max"].max()) * 1e3}
        for role, label in PHASED_LOADS.items():
            if role in roles:
                frame = roles[role]
                same = frame[(frame["mass_variant"] == variant) & (frame["c"] == damping)]
                row[f"{label}: peak max|U| [mm]"] = float(same["u_dyn_amp_max"].max()) * 1e3
        if {"axles", "axles_phased"} <= roles.keys():
            row["own phase / in phase (axles)"] = (row["own phase, axles: peak max|U| [mm]"]
                                                   / row["in phase, axles: peak max|U| [mm]"])
        rows.append(row)
    return pd.DataFrame(rows)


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


def elastic_range(summaries: dict[str, pd.DataFrame]) -> pd.DataFrame:
    """Per study: its ok rows, how many lie beyond the elastic limit u₀ (max|u| > u₀, where the
    linear model stops being true), the largest max|u| [mm] and stress utilisation."""
    rows = []
    for name, frame in summaries.items():
        ok = frame[frame["status"] == "ok"]
        if not len(ok) or "beyond_elastic_limit" not in ok:
            continue
        rows.append({"study": name, "ok rows": len(ok),
                     "beyond u₀": int(ok["beyond_elastic_limit"].sum()),
                     "share beyond u₀": float(ok["beyond_elastic_limit"].mean()),
                     "u₀ [mm]": float(ok["elastic_limit"].iloc[0]) * 1e3,
                     "largest max|u| [mm]": float(ok["u_total_max"].max()) * 1e3,
                     "largest stress utilisation": float(ok["stress_utilisation"].max())})
    return pd.DataFrame(rows)


def loaded_unloaded_peaks(roles: dict[str, pd.DataFrame]) -> pd.DataFrame:
    """Per (mass variant, c): the Fig. 2 peaks (over L_s) on the paper's uniform track and on the
    code's loaded/unloaded track, and their ratio."""
    rows = []
    code = roles["loaded_unloaded"]
    for (variant, damping), paper in roles["fig2"].groupby(["mass_variant", "c"]):
        same = code[(code["mass_variant"] == variant) & (code["c"] == damping)]
        if not len(same):
            continue
        rows.append({
            "mass variant": variant, "c [N·s/m²]": f"{damping:.0f}",
            "paper: k [kN/m²]": float(paper["k"].iloc[0]) / 1e3,
            "paper: peak max|u| [mm]": float(paper["u_total_max"].max()) * 1e3,
            "code: k / k_L [kN/m²]": f"{same['k'].iloc[0] / 1e3:.0f} / "
                                     f"{same['k_loaded'].iloc[0] / 1e3:.0f}",
            "code: peak max|u| [mm]": float(same["u_total_max"].max()) * 1e3,
            "code: constant part max|u₀| [mm]": float(same["u_static_max"].max()) * 1e3,
            "code / paper": float(same["u_total_max"].max() / paper["u_total_max"].max()),
            "code: peak L_s [m]": float(same.loc[same["u_total_max"].idxmax(), "Ls"]),
        })
    return pd.DataFrame(rows)


def bilinear_peaks(config: dict, roles: dict[str, pd.DataFrame]) -> pd.DataFrame:
    """Per (load, mass variant, c) of the study bound to ``bilinear``: its peak max|u| over
    its L_s against the same cases on the linear track (the closed form, with the study's k_L
    under the train), rows beyond u₀ in each, the largest residual creep, and how close to
    periodic and how accurate the passages were."""
    from longtrack.api import summarise_cases
    from longtrack.studies.grid import cases_from_frame
    from longtrack.studies.roles import bind_roles
    from longtrack.studies.settings import study_load, study_settings

    settings = study_settings(config, bind_roles(config)["bilinear"])
    rows = []
    for (model, variant, damping), group in roles["bilinear"].groupby(["load", "mass_variant",
                                                                       "c"], sort=False):
        linear = summarise_cases(cases_from_frame(group), "closed",
                                 load=study_load(settings, model))
        ok = group["status"].to_numpy() == "ok"
        if not ok.any() or not (linear["status"] == "ok").all():
            continue
        limit = group["elastic_limit"].to_numpy()
        bilinear = group[ok]
        rows.append({
            "load": model, "mass variant": variant, "c [N·s/m²]": f"{damping:.0f}",
            "L_s [m]": f"{group['Ls'].min():.2f}–{group['Ls'].max():.2f}",
            "linear: peak max|u| [mm]": float(linear["u_total_max"].max()) * 1e3,
            "linear: rows beyond u₀": f"{int((linear['u_total_max'] > limit).sum())} of "
                                      f"{len(group)}",
            "bilinear: peak max|u| [mm]": float(bilinear["u_total_max"].max()) * 1e3,
            "bilinear / linear": float(bilinear["u_total_max"].max()
                                       / linear["u_total_max"].max()),
            "bilinear: rows beyond u₀": f"{int(bilinear['beyond_elastic_limit'].sum())} of "
                                        f"{len(bilinear)} ok",
            "largest residual creep [mm]": float(bilinear["residual_creep"].max()) * 1e3,
            "largest period change": float(bilinear["period_change"].max()),
            "largest error estimate": float(bilinear[["error_estimate",
                                                      "force_error_estimate"]].to_numpy().max()),
        })
    return pd.DataFrame(rows)


def code_load_cases(config: dict, speed_kmh: float = 60.0) -> pd.DataFrame:
    """The code's longitudinal load cases (EN 1991-2 §6.5.3, no dynamic factor) on plain
    track, steady closed form at *speed_kmh*: on the paper's uniform k and on the code's
    loaded/unloaded track (UIC 774-3 slopes: 20 and 60 kN/m over u₀), per mass variant of the
    config.  Displacement, rail force, stress utilisation, and whether max|u| exceeds u₀."""
    from longtrack.core.cases import Cases
    from longtrack.core.resistance import CODE_LOAD_CASES, CODE_RESISTANCE, stress_utilisation
    from longtrack.loads.models import UniformLoad
    from longtrack.solvers.closed import summarise_closed

    track, train = config["track"], config["train"]
    limit = float(config["resistance"]["elastic_limit_m"])
    area = float(track["A_m2"])
    unloaded = CODE_RESISTANCE["ballast_unloaded"]
    loaded = CODE_RESISTANCE["ballast_loaded"]
    foundations = {
        "paper: uniform k = 6000 kN/m²": (6e6, 6e6),
        f"code: k = {unloaded.stiffness / 1e3:.0f}, k_L = {loaded.stiffness / 1e3:.0f} kN/m²":
            (unloaded.stiffness, loaded.stiffness),
    }
    rows = []
    for case in CODE_LOAD_CASES.values():
        length = case.loaded_length(float(train["length_m"]))
        for label, (stiffness, loaded_stiffness) in foundations.items():
            cases = Cases(speed=speed_kmh / 3.6, youngs_modulus=track["E_Pa"], rail_area=area,
                          mass_per_length=config["mass_variants_kg_m"]["rails_and_sleepers"],
                          foundation_stiffness=stiffness, foundation_damping=9033.0,
                          half_length=length / 2, theta0=case.load, dtheta=0.0, omega=0.0,
                          loaded_stiffness=loaded_stiffness)
            summary = summarise_closed(cases, UniformLoad())
            rows.append({
                "load case": case.description, "loaded length [m]": length,
                "track": label,
                "max|u| [mm]": float(summary["u_total_max"][0]) * 1e3,
                "max|N| [kN]": float(summary["N_total_max"][0]) / 1e3,
                "stress utilisation": float(stress_utilisation(
                    summary["N_compression_max"][0], summary["N_tension_max"][0], area)),
                "beyond u₀": bool(summary["u_total_max"][0] > limit),
            })
    return pd.DataFrame(rows)


def code_load_cases_bilinear(config: dict, speed_kmh: float = 60.0) -> pd.DataFrame:
    """The code's load cases on the code's bilinear ballast (UIC 774-3: u₀ = 2 mm; 20 or 12 kN/m
    unloaded outside the train, 60 kN/m loaded under it, or the unloaded value under it too,
    as for track whose resistance the train does not raise) and on frozen ballast or slab track
    (u₀ = 0.5 mm, 40 / 60 kN/m), moving-frame steady state: the largest
    displacement and rail force, the stress utilisation, and the residual creep the passage
    leaves behind."""
    from longtrack.core.resistance import CODE_LOAD_CASES, CODE_RESISTANCE, stress_utilisation
    from longtrack.solvers.bilinear import bilinear_steady_state

    track, train = config["track"], config["train"]
    area = float(track["A_m2"])
    mass = float(config["mass_variants_kg_m"]["rails_and_sleepers"])
    rows = []
    for case in CODE_LOAD_CASES.values():
        length = case.loaded_length(float(train["length_m"]))
        for name, under in (("ballast_unloaded", "ballast_loaded"),
                            ("ballast_unloaded_moderate", "ballast_loaded"),
                            ("ballast_unloaded", "ballast_unloaded"),
                            ("frozen_or_slab_unloaded", "frozen_or_slab_loaded")):
            unloaded, loaded = CODE_RESISTANCE[name], CODE_RESISTANCE[under]
            state = bilinear_steady_state(
                axial_stiffness=float(track["E_Pa"]) * area, mass=mass, speed=speed_kmh / 3.6,
                damping=9033.0, half_length=length / 2, load=case.load, unloaded=unloaded,
                loaded=loaded, step=0.5)
            force = state.rail_force
            rows.append({
                "load case": case.description,
                "track": name.removesuffix("_unloaded").replace("_", " "),
                "r_max outside / under the train [kN/m]":
                    f"{unloaded.plastic_resistance / 1e3:g} / {loaded.plastic_resistance / 1e3:g}",
                "u₀ [mm]": unloaded.elastic_limit * 1e3,
                "max|u| [mm]": float(np.max(np.abs(state.displacement))) * 1e3,
                "slips (max|u| > u₀)": bool(np.max(np.abs(state.displacement))
                                           > unloaded.elastic_limit),
                "max|N| [kN]": float(np.max(np.abs(force))) / 1e3,
                "stress utilisation": float(stress_utilisation(
                    max(float(-np.min(force)), 0.0), max(float(np.max(force)), 0.0), area)),
                "residual creep [mm]": state.residual_creep * 1e3,
                "status": state.status,
            })
    return pd.DataFrame(rows)


def fig2_bilinear_table(table: pd.DataFrame) -> pd.DataFrame:
    """The Fig. 2 peak cases on the bilinear track for the report, in mm and kN (the creep '—'
    until the train has passed the whole record window)."""
    return pd.DataFrame({
        "mass variant": table["mass_variant"], "c [N·s/m²]": table["c"].map("{:.0f}".format),
        "L_s [m]": table["Ls"], "r_max [kN/m]": table["r_max"] / 1e3,
        "travel [m]": table["travel"],
        "linear: max|u| [mm]": table["u_total_max_linear"] * 1e3,
        "bilinear: max|u| [mm]": table["u_total_max"] * 1e3,
        "bilinear: max|N| [kN]": table["N_total_max"] / 1e3,
        "residual creep [mm]": table["residual_creep"].map(
            lambda value: "—" if np.isnan(value) else f"{value * 1e3:.4g}"),
    })
