"""The report's numbers on the track's resistance as the code defines it (UIC 774-3): rows beyond
the elastic limit, the loaded/unloaded track against the paper, the bilinear track against the
linear one, and the code's load cases."""

from __future__ import annotations

import numpy as np
import pandas as pd

from longtrack.core.statuses import STATUS_OK
from longtrack.report.curves import curves, other_axes, same_curve

__all__ = ["elastic_range", "loaded_unloaded_peaks", "bilinear_peaks", "bilinear_peak_records",
           "code_load_cases", "code_load_cases_bilinear", "fig2_bilinear_table",
           "bilinear_passages_table"]


def elastic_range(summaries: dict[str, pd.DataFrame]) -> pd.DataFrame:
    """Per study: its ok rows, how many lie beyond the elastic limit u₀ (max|u| > u₀, where the
    linear model stops being true), the largest max|u| [mm] and stress utilisation."""
    rows = []
    for name, frame in summaries.items():
        ok = frame[frame["status"] == STATUS_OK]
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
    """Per curve of the Fig. 2 study (mass variant, c, …): the Fig. 2 peaks (over L_s) on the
    paper's uniform track and on the code's loaded/unloaded track, and their ratio."""
    rows = []
    code, fig2 = roles["loaded_unloaded"], roles["fig2"]
    for key, paper in curves(fig2, along=("Ls", "k")):
        same = same_curve(code, key)
        if not len(same):
            continue
        rows.append({
            "mass variant": key["mass_variant"] + other_axes(key, fig2, ("mass_variant", "c")),
            "c [N·s/m²]": f"{key['c']:.0f}",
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


def bilinear_peak_records(roles: dict[str, pd.DataFrame]) -> pd.DataFrame:
    """Per (load, mass variant, c) of the study bound to ``bilinear``, SI: its peak max|u|
    over its L_s (``bilinear_peak`` [m], ok rows) against the same cases on the linear track
    (``linear_peak``: the experiment ``linear_twin``, the closed form with the study's k_L
    under the train, over the same ok rows: a row the passage could not resolve is left out of
    both), ``ratio`` of the two, rows beyond u₀ in each (the linear ones of all rows), the
    largest residual creep [m], and the largest error estimate of u, N and the creep."""
    twin = roles["linear_twin"].set_index("case_id")
    rows = []
    for key, group in curves(roles["bilinear"], along=("Ls",), sort=False):
        linear = twin.loc[group["case_id"]]
        ok = group["status"].to_numpy() == STATUS_OK
        if not ok.any() or not (linear["status"] == STATUS_OK).all():
            continue
        limit = group["elastic_limit"].to_numpy()
        bilinear = group[ok]
        linear_peak = linear["u_total_max"].to_numpy()
        same_rows = float(linear_peak[ok].max())
        rows.append({
            **key, "Ls_min": group["Ls"].min(), "Ls_max": group["Ls"].max(), "rows": len(group),
            "linear_peak": same_rows,
            "linear_beyond": int((linear_peak > limit).sum()),
            "bilinear_peak": float(bilinear["u_total_max"].max()),
            "ratio": float(bilinear["u_total_max"].max() / same_rows),
            "ok_rows": len(bilinear),
            "bilinear_beyond": int(bilinear["beyond_elastic_limit"].sum()),
            "residual_creep": float(bilinear["residual_creep"].max()),
            "error_estimate": float(bilinear[["error_estimate", "force_error_estimate",
                                              "creep_error_estimate"]].to_numpy().max()),
        })
    return pd.DataFrame(rows)


def bilinear_peaks(roles: dict[str, pd.DataFrame]) -> pd.DataFrame:
    """:func:`bilinear_peak_records` for the report, in mm."""
    return pd.DataFrame([{
        "load": row.load, "mass variant": row.mass_variant, "c [N·s/m²]": f"{row.c:.0f}",
        "L_s [m]": f"{row.Ls_min:.2f}–{row.Ls_max:.2f}",
        "linear: peak max|u| of the ok rows [mm]": row.linear_peak * 1e3,
        "linear: rows beyond u₀": f"{row.linear_beyond} of {row.rows}",
        "bilinear: peak max|u| [mm]": row.bilinear_peak * 1e3,
        "bilinear / linear": row.ratio,
        "bilinear: rows beyond u₀": f"{row.bilinear_beyond} of {row.ok_rows} ok",
        "largest residual creep [mm]": row.residual_creep * 1e3,
        "largest error estimate (u, N, creep)": row.error_estimate,
    } for row in bilinear_peak_records(roles).itertuples()])


def code_load_cases(table: pd.DataFrame) -> pd.DataFrame:
    """The code's load cases on plain track (the experiment ``code_load_cases``), in display
    units: displacement [mm], rail force [kN], stress utilisation, beyond u₀."""
    return pd.DataFrame({
        "load case": table["load_case"], "loaded length [m]": table["loaded_length"],
        "track": table["track"], "max|u| [mm]": table["u_total_max"] * 1e3,
        "max|N| [kN]": table["N_total_max"] / 1e3,
        "stress utilisation": table["stress_utilisation"],
        "beyond u₀": table["beyond_elastic_limit"].astype(bool),
    })


def code_load_cases_bilinear(table: pd.DataFrame) -> pd.DataFrame:
    """The code's load cases on the bilinear tracks (the experiment
    ``code_load_cases_bilinear``), in display units."""
    return pd.DataFrame({
        "load case": table["load_case"], "track": table["track"],
        "r_max outside / under the train [kN/m]": [
            f"{outside / 1e3:g} / {under / 1e3:g}"
            for outside, under in zip(table["r_max"], table["r_max_loaded"], strict=True)],
        "u₀ [mm]": table["elastic_limit"] * 1e3,
        "max|u| [mm]": table["u_total_max"] * 1e3,
        "slips (max|u| > u₀)": table["u_total_max"] > table["elastic_limit"],
        "max|N| [kN]": table["N_total_max"] / 1e3,
        "stress utilisation": table["stress_utilisation"],
        "residual creep [mm]": table["residual_creep"] * 1e3,
        "status": table["status"],
    })


def bilinear_passages_table(table: pd.DataFrame) -> pd.DataFrame:
    """The experiment ``bilinear_passages`` for the report: one column per row of the study
    (its periodic state, then the passage beside it), in mm and kN."""
    columns = {}
    for row in table.itertuples():
        label = f"{row.load}, L_s = {row.Ls:g} m, c = {row.c:.0f}"
        columns[label] = {
            "periodic: max|u| [mm]": f"{row.u_total_max_periodic * 1e3:.4g}",
            "passage: max|u| [mm]": f"{row.u_total_max_passage * 1e3:.4g}",
            "periodic: max|N| [kN]": f"{row.N_total_max_periodic / 1e3:.4g}",
            "passage: max|N| [kN]": f"{row.N_total_max_passage / 1e3:.4g}",
            "periodic: residual creep [mm]": f"{row.residual_creep_periodic * 1e3:.4g}",
            "passage: residual creep [mm]": f"{row.residual_creep_passage * 1e3:.4g}",
            "periodic: largest estimate": f"{row.error_estimate_periodic:.2g}",
            "passage: largest estimate": f"{row.error_estimate_passage:.2g}",
            "passage: status": row.status_passage,
            "passage: travel [m], grid [m]": f"{row.travel_passage:g}, {row.dx_passage:g}"}
    return pd.DataFrame(columns).rename_axis("quantity").reset_index()


def fig2_bilinear_table(table: pd.DataFrame) -> pd.DataFrame:
    """The Fig. 2 peak cases on the bilinear track for the report, in mm and kN: each passage
    (the creep '—' until the train has passed the whole record window), then the periodic
    state it approaches (travel '∞')."""
    periodic = table.drop_duplicates("mass_variant").assign(
        travel=np.inf, u_total_max=lambda frame: frame["u_total_max_periodic"],
        N_total_max=lambda frame: frame["N_total_max_periodic"],
        residual_creep=lambda frame: frame["residual_creep_periodic"])
    table = pd.concat([table, periodic]).sort_values(["mass_variant", "travel"], kind="stable")
    return pd.DataFrame({
        "mass variant": table["mass_variant"], "c [N·s/m²]": table["c"].map("{:.0f}".format),
        "L_s [m]": table["Ls"], "r_max [kN/m]": table["r_max"] / 1e3,
        "travel [m]": table["travel"].map(lambda value: "∞ (periodic state)"
                                          if np.isinf(value) else f"{value:g}"),
        "linear: max|u| [mm]": table["u_total_max_linear"] * 1e3,
        "bilinear: max|u| [mm]": table["u_total_max"] * 1e3,
        "bilinear: max|N| [kN]": table["N_total_max"] / 1e3,
        "residual creep [mm]": table["residual_creep"].map(
            lambda value: "—" if np.isnan(value) else f"{value * 1e3:.4g}"),
    })

