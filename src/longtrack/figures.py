"""The report's figures (matplotlib).  Tables in SI come in; axes are labelled in mm, kN, km/h."""

from __future__ import annotations

from pathlib import Path

import matplotlib
import matplotlib.ticker

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

from .model import resonant_imperfection_length  # noqa: E402

__all__ = ["figure_fig1", "figure_fig2", "figure_dynamic_factor", "figure_map", "save",
           "figure_convergence", "figure_peak_bounds", "figure_loads", "peak_locations",
           "dynamic_factors"]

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
    start = period / 2 - case["train_length"] / 2
    where = (f"coordinate along the track s = ξ + λ/2 [m] (train {start:.1f}–"
             f"{start + case['train_length']:.1f} m, travelling to +s)")
    for axes, window in ((full, (0.0, period)), (zoom, detail)):
        inside = (s >= window[0]) & (s <= window[1])
        axes.fill_between(s[inside], lower[inside], upper[inside], color="#c9d6ea",
                          label="envelope u₀ ± |U| (max/min over t)")
        axes.plot(s[inside], u0[inside], color="#1f4e9c", lw=1.4, label="constant part u₀")
        axes.plot(s[inside], u0[inside] + uc[inside], color="black", lw=0.7, ls="--",
                  label="total u₀ + U_c (t = 0)")
        axes.set_xlim(*window)
        axes.set_xlabel(where)
        axes.set_ylabel("longitudinal rail displacement [mm]")
        axes.grid(alpha=0.3)
    inside = s <= period
    full.plot(s[inside], uc[inside], color="#b5341f", lw=0.9, label="varying part U_c (t = 0)")
    # The detail panel gives the varying part its own scale (right), as it is small here.
    inside = (s >= detail[0]) & (s <= detail[1])
    varying = zoom.twinx()
    varying.plot(s[inside], uc[inside], color="#b5341f", lw=0.9)
    varying.set_ylabel("varying part U_c (t = 0) [mm]", color="#b5341f")
    varying.tick_params(axis="y", colors="#b5341f")
    full.axvspan(detail[0], detail[1], color="#f2e6b3", alpha=0.5, lw=0)
    full.legend(loc="upper right")
    full.set_title(
        f"v = {case['speed_kmh']:.0f} km/h, k = {case['k'] / 1e6:.0f} MN/m², "
        f"m = {case['m']:.1f} kg/m; assumed (not stated in the paper): "
        f"c = {case['c']:.0f} N·s/m², L_s = {case['Ls']:.2f} m")
    zoom.set_title(f"detail {detail[0]:.0f}–{detail[1]:.0f} m (varying part on the right scale)")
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
    axes.legend(loc="upper left")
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


def _percent_above_one(factor):
    return (factor - 1) * 100


def _curves_by_track(frame: pd.DataFrame, x: str, panels) -> None:
    """One curve per (mass variant, k) of *frame* in each panel; *panels* are
    (axes, column, transform) with the transform from SI to the plotted unit."""
    for (variant, stiffness), group in frame.groupby(["mass_variant", "k"]):
        label = f"{variant.replace('_', ' ')}, k = {stiffness / 1e6:.0f} MN/m²"
        for axes, column, transform in panels:
            axes.plot(group[x], transform(group[column]), label=label)


def figure_dynamic_factor(summary: pd.DataFrame):
    """Dynamic factor − 1 of the constant-load displacement and rail force up to 300 km/h."""
    factors = dynamic_factors(summary)
    figure, (left, right) = plt.subplots(1, 2, figsize=(7.0, 3.2), constrained_layout=True)
    _curves_by_track(factors, "speed_kmh", [(left, "displacement_factor", _percent_above_one),
                                            (right, "force_factor", _percent_above_one)])
    left.set_ylabel("displacement dynamic factor − 1 [%]")
    right.set_ylabel("rail force dynamic factor − 1 [%]")
    for axes in (left, right):
        axes.set_xlabel("train speed v [km/h]")
        axes.grid(alpha=0.3)
    left.legend(fontsize=7)
    figure.suptitle("constant load, undamped track (c = 0): increase over the static response",
                    fontsize=9)
    return figure


def figure_map(summary: pd.DataFrame, quantity: str):
    """Maps over (v, L_s) of *quantity* (u_total_max [mm] or N_total_max [kN]), one panel per
    mass variant, with the resonance line L_s = 2πv/ω₀ and the curve where v equals the
    harmonic-load critical speed v*(ω = 2πv/L_s), i.e. L_s = 2πv/ω_c(v)."""
    variants = sorted(summary["mass_variant"].unique())
    scale, unit = (MM, "mm") if quantity.startswith("u") else (KN, "kN")
    name = "max |u|" if quantity.startswith("u") else "max |N|"
    figure, panels = plt.subplots(1, len(variants), figsize=(7.2, 3.4), constrained_layout=True,
                                  squeeze=False)
    for axes, variant in zip(panels[0], variants, strict=True):
        subset = summary[summary["mass_variant"] == variant]
        first = subset.iloc[0]
        table = subset.pivot_table(index="Ls", columns="speed_kmh", values=quantity)
        mesh = axes.pcolormesh(table.columns, table.index, table.to_numpy() * scale,
                               shading="nearest", cmap="viridis", rasterized=True)
        figure.colorbar(mesh, ax=axes).set_label(f"{name} [{unit}]")
        speeds = np.linspace(table.columns.min(), table.columns.max(), 200)
        v = speeds / 3.6
        naive = 2 * np.pi * v / np.sqrt(first["k"] / first["m"])
        exact = resonant_imperfection_length(v, first["k"], first["E"] * first["A"], first["m"])
        axes.plot(speeds, naive, color="white", lw=1.4, ls="--", label="L_s = 2πv/ω₀")
        axes.plot(speeds, exact, color="#ff7f0e", lw=1.0, ls=":", label="v = v*(ω)")
        axes.set_ylim(table.index.min(), table.index.max())
        axes.set_xlabel("train speed v [km/h]")
        axes.set_ylabel("imperfection length L_s [m]")
        axes.set_title(f"{variant.replace('_', ' ')} (m = {first['m']:.1f} kg/m), "
                       f"k = {first['k'] / 1e6:.0f} MN/m², c = {first['c']:.0f} N·s/m²",
                       fontsize=7)
        axes.legend(loc="upper left", fontsize=6)
    return figure


def paper_method_deviation(fig2: pd.DataFrame, paper_method: pd.DataFrame) -> pd.DataFrame:
    """The Fig. 2 rows with ``deviation``, the relative difference of u_total_max computed by the
    paper's method (λ = 780 m, n = 1000) from the exact one, per (L_s, c, mass variant)."""
    merged = fig2.merge(paper_method, on=["Ls", "c", "mass_variant"], suffixes=("", "_paper"))
    merged["deviation"] = np.abs(merged["u_total_max_paper"] / merged["u_total_max"] - 1)
    return merged


def figure_convergence(errors: pd.DataFrame, fig2: pd.DataFrame, paper_method: pd.DataFrame):
    """(a) error of max|u| against λ at the paper's Ω_max, (b) against n at λ = 780 m, with the
    solver's own estimate dashed; (c) the resulting error of the paper-method Fig. 2 curves."""
    figure, (by_period, by_modes, curve) = plt.subplots(1, 3, figsize=(7.2, 3.0),
                                                        constrained_layout=True)
    for index, (label, group) in enumerate(errors.groupby("label", sort=False)):
        colour = f"C{index}"
        for axes, sweep, key in ((by_period, "period", "period"), (by_modes, "modes", "modes")):
            part = group[group["sweep"] == sweep].sort_values(key)
            axes.loglog(part[key], part["error"], "o-", color=colour, ms=3, label=label)
            axes.loglog(part[key], part["estimate"], "--", color=colour, lw=0.8)
    for axes, value, name, ticks in (
            (by_period, 780.0, "λ [m] (n ∝ λ)", [300, 780, 2000, 8000]),
            (by_modes, 1000, "number of modes n (λ = 780 m)", [125, 1000, 8000])):
        axes.axvline(value, color="grey", ls=":", lw=1)
        axes.set_xlabel(name)
        axes.set_xticks(ticks, [str(t) for t in ticks])
        axes.xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
        axes.grid(alpha=0.3, which="both")
    by_period.set_ylabel("relative error of max|u|")
    by_period.legend(fontsize=6, loc="lower left")
    by_period.set_title("(a) period; dashed: estimate", fontsize=8)
    by_modes.set_title("(b) modes", fontsize=8)
    deviation = paper_method_deviation(fig2, paper_method)
    for (variant, damping), group in deviation.groupby(["mass_variant", "c"]):
        group = group.sort_values("Ls")
        curve.semilogy(group["Ls"], group["deviation"],
                       label=f"{variant.replace('_', ' ')}, c = {damping:.0f}")
    curve.set_xlabel("L_s [m]")
    curve.set_title("(c) paper's Fig. 2 curves", fontsize=8)
    curve.legend(fontsize=6)
    curve.grid(alpha=0.3, which="both")
    return figure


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


def figure_peak_bounds(summary: pd.DataFrame, reported_peak: float = 0.75):
    """Where the Fig. 2 peak goes over the paper's c range, both masses and k = 4000, 6000."""
    peaks = peak_locations(summary)
    figure, (where, height) = plt.subplots(1, 2, figsize=(7.0, 3.2), constrained_layout=True)
    _curves_by_track(peaks, "c", [(where, "peak_Ls", lambda ls: ls),
                                  (height, "peak_u", lambda u: u * MM)])
    where.axhline(reported_peak, color="grey", ls=":", lw=1.2)
    where.annotate("paper: 0.75 m", (summary["c"].min(), reported_peak), fontsize=7,
                   color="grey", xytext=(2, 3), textcoords="offset points")
    where.set_ylabel("L_s at the peak [m] (none: no interior peak)")
    height.set_ylabel("peak max|u| [mm]")
    for axes in (where, height):
        axes.set_xlabel("foundation damping c [N·s/m²]")
        axes.grid(alpha=0.3)
    where.legend(fontsize=7)
    figure.suptitle("Fig. 2 conditions (v = 60 km/h, L_s = 0.3–1.2 m) over the paper's "
                    "ranges of c, k and m", fontsize=9)
    return figure


def figure_loads(uniform: pd.DataFrame, axles: pd.DataFrame):
    """max|u| against L_s for the uniform load and for 28 axle loads (same total force)."""
    figure, axes = plt.subplots(figsize=(7.0, 3.6), constrained_layout=True)
    keys = ["mass_variant", "c"]
    for index, ((variant, damping), group) in enumerate(uniform.groupby(keys)):
        other = axles[(axles["mass_variant"] == variant) & (axles["c"] == damping)]
        label = f"{variant.replace('_', ' ')}, c = {damping:.0f} N·s/m²"
        axes.plot(group["Ls"], group["u_total_max"] * MM, color=f"C{index}", label=label)
        axes.plot(other["Ls"], other["u_total_max"] * MM, color=f"C{index}", ls="--")
    axes.set_xlabel("imperfection length L_s [m]")
    axes.set_ylabel("maximum rail displacement max|u| [mm]")
    axes.set_title("solid: load uniform over the train (paper); dashed: 28 axle loads "
                   "(assumed EMU-250 layout)")
    axes.grid(alpha=0.3)
    axes.legend(fontsize=7)
    return figure
