"""The report's figures (matplotlib).  Tables in SI come in; axes are labelled in mm, kN, km/h."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

from .model import resonant_imperfection_length  # noqa: E402

__all__ = ["figure_fig1", "figure_fig2", "figure_dynamic_factor", "figure_map", "save"]

MM = 1e3
KN = 1e-3
_STYLE = {"font.size": 9, "axes.titlesize": 9, "axes.labelsize": 9, "legend.fontsize": 8,
          "svg.fonttype": "none", "figure.dpi": 100, "savefig.dpi": 150,
          "svg.hashsalt": "longtrack"}
plt.rcParams.update(_STYLE)
COLOURS = {("rails_and_sleepers", 0): "#1f4e9c", ("rails_and_sleepers", 1): "#6a9be0",
           ("rails_only", 0): "#b5341f", ("rails_only", 1): "#e8907f"}


def save(figure, svg: str | Path, png: str | Path) -> None:
    """Write *figure* as SVG (vector, for HTML and PDF) and PNG, deterministically."""
    figure.savefig(svg, format="svg", bbox_inches="tight", metadata={"Date": None})
    figure.savefig(png, format="png", bbox_inches="tight", metadata={"Software": None})
    plt.close(figure)


def figure_fig1(profiles: pd.DataFrame, case: pd.Series, period: float = 780.0,
                detail=(350.0, 400.0)):
    """Fig. 1: u₀, the varying part at t = 0, the envelope u₀ ± |U| and the total at t = 0,
    on the paper's coordinate s = ξ + λ/2 ∈ [0, λ] (train centred at λ/2, travelling to +s),
    with the detail panel of the paper."""
    s = profiles["xi"].to_numpy() + period / 2
    u0 = profiles["u_static"].to_numpy() * MM
    uc = profiles["U_c"].to_numpy() * MM
    upper = profiles["envelope_upper"].to_numpy() * MM
    lower = profiles["envelope_lower"].to_numpy() * MM
    figure, (full, zoom) = plt.subplots(2, 1, figsize=(7.0, 6.0), constrained_layout=True)
    for axes, window in ((full, (0.0, period)), (zoom, detail)):
        inside = (s >= window[0]) & (s <= window[1])
        axes.fill_between(s[inside], lower[inside], upper[inside], color="#c9d6ea",
                          label="envelope u₀ ± |U| (max/min over t)")
        axes.plot(s[inside], u0[inside], color="#1f4e9c", lw=1.4, label="constant part u₀")
        axes.plot(s[inside], uc[inside], color="#b5341f", lw=0.9,
                  label="varying part U_c (t = 0)")
        axes.plot(s[inside], u0[inside] + uc[inside], color="black", lw=0.7, ls="--",
                  label="total u₀ + U_c (t = 0)")
        axes.set_xlim(*window)
        axes.set_xlabel("coordinate along the track s = ξ + λ/2 [m] (train 297.5–482.5 m)")
        axes.set_ylabel("longitudinal rail displacement [mm]")
        axes.grid(alpha=0.3)
    full.axvspan(detail[0], detail[1], color="#f2e6b3", alpha=0.5, lw=0)
    full.legend(loc="upper right")
    full.set_title(
        f"v = {case['speed_kmh']:.0f} km/h, k = {case['k'] / 1e6:.0f} MN/m², "
        f"m = {case['m']:.1f} kg/m; assumed (not stated in the paper): "
        f"c = {case['c']:.0f} N·s/m², L_s = {case['Ls']:.2f} m")
    zoom.set_title(f"detail {detail[0]:.0f}–{detail[1]:.0f} m")
    return figure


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


def figure_fig2(summary: pd.DataFrame, paper_method: pd.DataFrame | None = None,
                reported_peak: float = 0.75):
    """Fig. 2: max over ξ, t of |u| against L_s, a curve per damping and mass variant with its
    peak marked; the paper's reported peak (0.75 m) drawn; the paper method's λ = 780 m result
    dashed, if given."""
    figure, axes = plt.subplots(figsize=(7.0, 4.2), constrained_layout=True)
    for (variant, damping), group in summary.groupby(["mass_variant", "c"], sort=True):
        index = sorted(summary["c"].unique()).index(damping)
        colour = COLOURS.get((variant, index % 2), None)
        group = group.sort_values("Ls")
        ls = group["Ls"].to_numpy()
        values = group["u_total_max"].to_numpy() * MM
        axes.plot(ls, values, color=colour, lw=1.5,
                  label=f"{variant.replace('_', ' ')} (m = {group['m'].iloc[0]:.1f} kg/m), "
                        f"c = {damping:.0f} N·s/m²")
        peak_ls, peak_value = _peak(ls, values)
        axes.plot([peak_ls], [peak_value], "o", color=colour, ms=5)
        axes.annotate(f"{peak_ls:.2f} m", (peak_ls, peak_value), textcoords="offset points",
                      xytext=(4, 4), fontsize=7, color=colour)
        if paper_method is not None:
            same = paper_method[(paper_method["mass_variant"] == variant)
                                & (paper_method["c"] == damping)].sort_values("Ls")
            axes.plot(same["Ls"], same["u_total_max"] * MM, color=colour, lw=0.8, ls="--")
    axes.axvline(reported_peak, color="grey", ls=":", lw=1.2)
    axes.annotate(f"peak reported by the paper: {reported_peak} m", (reported_peak, 0.02),
                  xycoords=("data", "axes fraction"), rotation=90, fontsize=7, color="grey",
                  xytext=(-9, 0), textcoords="offset points")
    axes.set_xlabel("imperfection length L_s [m]")
    axes.set_ylabel("maximum rail displacement max|u| [mm]")
    first = summary.iloc[0]
    title = (f"v = {first['speed_kmh']:.0f} km/h, k = {first['k'] / 1e6:.0f} MN/m²; "
             "solid: exact (closed form)")
    if paper_method is not None:
        title += "; dashed: paper's Fourier method, λ = 780 m, n = 1000"
    axes.set_title(title)
    axes.set_xlim(summary["Ls"].min(), summary["Ls"].max())
    axes.grid(alpha=0.3)
    axes.legend(loc="upper right")
    return figure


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


def figure_dynamic_factor(summary: pd.DataFrame):
    """Dynamic factor − 1 of the constant-load displacement and rail force up to 300 km/h."""
    factors = dynamic_factors(summary)
    figure, (left, right) = plt.subplots(1, 2, figsize=(7.0, 3.2), constrained_layout=True)
    for (variant, stiffness), group in factors.groupby(["mass_variant", "k"]):
        label = f"{variant.replace('_', ' ')}, k = {stiffness / 1e6:.0f} MN/m²"
        left.plot(group["speed_kmh"], (group["displacement_factor"] - 1) * 100, label=label)
        right.plot(group["speed_kmh"], (group["force_factor"] - 1) * 100, label=label)
    left.set_ylabel("displacement dynamic factor − 1 [%]")
    right.set_ylabel("rail force dynamic factor − 1 [%]")
    for axes in (left, right):
        axes.set_xlabel("train speed v [km/h]")
        axes.grid(alpha=0.3)
    left.legend(fontsize=7)
    figure.suptitle("constant load, undamped track (c = 0): increase over the static response",
                    fontsize=9)
    return figure


def figure_map(summary: pd.DataFrame, quantity: str, *, mass_variant: str, stiffness: float,
               damping: float):
    """Map over (v, L_s) of *quantity* (u_total_max [mm] or N_total_max [kN]) for one track,
    with the resonance line L_s = 2πv/ω_c(v)."""
    subset = summary[(summary["mass_variant"] == mass_variant) & (summary["k"] == stiffness)
                     & (summary["c"] == damping)]
    table = subset.pivot_table(index="Ls", columns="speed_kmh", values=quantity)
    scale, unit = (MM, "mm") if quantity.startswith("u") else (KN, "kN")
    figure, axes = plt.subplots(figsize=(7.0, 3.6), constrained_layout=True)
    mesh = axes.pcolormesh(table.columns, table.index, table.to_numpy() * scale, shading="nearest",
                           cmap="viridis")
    colourbar = figure.colorbar(mesh, ax=axes)
    name = "max |u|" if quantity.startswith("u") else "max |N|"
    colourbar.set_label(f"{name} [{unit}]")
    first = subset.iloc[0]
    speeds = np.linspace(table.columns.min(), table.columns.max(), 200)
    resonance = resonant_imperfection_length(speeds / 3.6, stiffness, first["E"] * first["A"],
                                             first["m"])
    axes.plot(speeds, resonance, color="white", lw=1.2, ls="--",
              label="resonance L_s = 2πv/ω_c(v)")
    axes.set_ylim(table.index.min(), table.index.max())
    axes.set_xlabel("train speed v [km/h]")
    axes.set_ylabel("imperfection length L_s [m]")
    axes.set_title(f"{mass_variant.replace('_', ' ')} (m = {first['m']:.1f} kg/m), "
                   f"k = {stiffness / 1e6:.0f} MN/m², c = {damping:.0f} N·s/m²")
    axes.legend(loc="upper left", fontsize=7)
    return figure
