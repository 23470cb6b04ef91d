"""The report's plots, one function each: tables in (SI), a matplotlib figure and its caption
out; display units (km/h, mm, kN) only on the axes.  matplotlib is imported only when a figure
is drawn."""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

import numpy as np
import pandas as pd

from longtrack.core.model import resonant_imperfection_length
from longtrack.core.paper_statements import PAPER_MODES, PAPER_PEAK_LS, PAPER_PERIOD_M
from longtrack.core.units import KMH_PER_M_S
from longtrack.loads.axles import EMU250_LAYOUT
from longtrack.report.analysis import (
    PHASED_LOADS,
    dynamic_factors,
    paper_method_deviation,
    peak_locations,
)
from longtrack.report.analysis import _peak as refined_peak
from longtrack.report.curves import curves, other_axes, same_curve

__all__ = ["MM", "KN", "COLOURS", "discretisation_text", "save", "figure_fig1", "figure_fig2",
           "figure_dynamic_factor", "figure_map", "figure_convergence", "figure_peak_bounds",
           "figure_loads", "figure_phased", "figure_cancellation"]


MM = 1e3


KN = 1e-3


_STYLE = {"font.size": 9, "axes.titlesize": 9, "axes.labelsize": 9, "legend.fontsize": 8,
          "svg.fonttype": "none", "figure.dpi": 100, "savefig.dpi": 150,
          "svg.hashsalt": "longtrack"}


COLOURS = {("rails_and_sleepers", 0): "#1f4e9c", ("rails_and_sleepers", 1): "#6a9be0",
           ("rails_only", 0): "#b5341f", ("rails_only", 1): "#e8907f"}


def discretisation_text(paper_mode: Mapping | None) -> str:
    if paper_mode is None:
        return "fixed λ and n"
    return f"λ = {paper_mode['period_m']:g} m, n = {paper_mode['modes']}"



def _pyplot():
    """matplotlib.pyplot with the non-interactive backend and the report's style."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    plt.rcParams.update(_STYLE)
    return plt


def save(figure, svg: str | Path) -> None:
    """Write *figure* as SVG (vector, for HTML and PDF), deterministically; log axes labelled
    in plain text.  On its own canvas, not cropped to what it draws (``bbox_inches="tight"``,
    a tenth of the figures job): its constrained layout keeps every text inside it
    (tests/test_reader.py reads each text's box in a browser)."""
    from longtrack.report.log_labels import plain_log_labels

    plain_log_labels(figure)
    figure.savefig(svg, format="svg", metadata={"Date": None})
    _pyplot().close(figure)


def figure_fig1(profiles: pd.DataFrame, case: pd.Series,
                period: float = PAPER_PERIOD_M,
                detail=(350.0, 400.0)):
    """Fig. 1: u₀, the varying part at t = 0, the envelope u₀ ± |U| and the total at t = 0,
    on the paper's coordinate s = ξ + λ/2 ∈ [0, λ] (train centred at λ/2, travelling to +s),
    with the detail panel of the paper."""
    s = profiles["xi"].to_numpy() + period / 2
    u0 = profiles["u_static"].to_numpy() * MM
    uc = profiles["U_c"].to_numpy() * MM
    upper = profiles["envelope_upper"].to_numpy() * MM
    lower = profiles["envelope_lower"].to_numpy() * MM
    plt = _pyplot()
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
        f"m = {case['m']:.1f} kg/m;\nassumed (not stated in the paper): "
        f"c = {case['c']:.0f} N·s/m², L_s = {case['Ls']:.2f} m")
    zoom.set_title(f"detail {detail[0]:.0f}–{detail[1]:.0f} m (varying part on the right scale)")
    return figure


def figure_fig2(summary: pd.DataFrame, paper_method: pd.DataFrame | None = None,
                reported_peak: float = PAPER_PEAK_LS, paper_mode: Mapping | None = None):
    """Fig. 2: max over ξ, t of |u| against L_s, a curve per damping and mass variant with its
    peak marked; the paper's reported peak (0.75 m) drawn; the paper method's result (fixed
    *paper_mode* period_m, modes) dashed, if given."""
    plt = _pyplot()
    figure, axes = plt.subplots(figsize=(7.0, 3.5), constrained_layout=True)
    for key, group in curves(summary, along=("Ls",)):
        variant, damping = key["mass_variant"], key["c"]
        index = sorted(summary["c"].unique()).index(damping)
        colour = COLOURS.get((variant, index % 2), None)
        group = group.sort_values("Ls")
        ls = group["Ls"].to_numpy()
        values = group["u_total_max"].to_numpy() * MM
        axes.plot(ls, values, color=colour, lw=1.5,
                  label=f"{variant.replace('_', ' ')} (m = {group['m'].iloc[0]:.1f} kg/m), "
                        f"c = {damping:.0f} N·s/m²"
                        + other_axes(key, summary, ("mass_variant", "c")))
        peak_ls, peak_value = refined_peak(ls, values)
        axes.plot([peak_ls], [peak_value], "o", color=colour, ms=5)
        axes.annotate(f"{peak_ls:.2f} m", (peak_ls, peak_value), textcoords="offset points",
                      xytext=(4, 4), fontsize=7, color=colour)
        if paper_method is not None:
            same = same_curve(paper_method, key).sort_values("Ls")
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
        title += f";\ndashed: paper's Fourier method, {discretisation_text(paper_mode)}"
    axes.set_title(title)
    axes.set_xlim(summary["Ls"].min(), summary["Ls"].max())
    low, high = axes.get_ylim()
    axes.set_ylim(low, high + 0.06 * (high - low))  # room for the highest peak's label
    axes.grid(alpha=0.3)
    axes.legend(loc="upper left")
    return figure


def _percent_above_one(factor):
    return (factor - 1) * 100


def _curves_by_track(frame: pd.DataFrame, x: str, panels) -> None:
    """One curve per study-axis value but *x*'s (mass variant, k, …) of *frame* in each
    panel; *panels* are (axes, column, transform) with the transform from SI to the plotted
    unit."""
    for key, group in curves(frame, along=(x,)):
        label = (f"{key['mass_variant'].replace('_', ' ')}, k = {key['k'] / 1e6:.0f} MN/m²"
                 + other_axes(key, frame, ("mass_variant", "k")))
        for axes, column, transform in panels:
            axes.plot(group[x], transform(group[column]), label=label)


def figure_dynamic_factor(summary: pd.DataFrame):
    """Dynamic factor − 1 of the constant-load displacement and rail force up to 300 km/h."""
    factors = dynamic_factors(summary)
    plt = _pyplot()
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
    plt = _pyplot()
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
        v = speeds / KMH_PER_M_S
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


def figure_convergence(errors: pd.DataFrame, fig2: pd.DataFrame, paper_method: pd.DataFrame):
    """(a) error of max|u| against λ at the paper's Ω_max, (b) against n at λ = 780 m, with the
    solver's own estimate dashed; (c) the resulting error of the paper-method Fig. 2 curves."""
    from matplotlib.ticker import NullFormatter

    plt = _pyplot()
    figure, (by_period, by_modes, curve) = plt.subplots(1, 3, figsize=(7.2, 3.0),
                                                        constrained_layout=True)
    for index, (label, group) in enumerate(errors.groupby("label", sort=False)):
        colour = f"C{index}"
        for axes, sweep, key in ((by_period, "period", "period"), (by_modes, "modes", "modes")):
            part = group[group["sweep"] == sweep].sort_values(key)
            axes.loglog(part[key], part["error"], "o-", color=colour, ms=3, label=label)
            axes.loglog(part[key], part["estimate"], "--", color=colour, lw=0.8)
    for axes, value, name, ticks in (
            (by_period, PAPER_PERIOD_M, "λ [m] (n ∝ λ)", [300, 780, 2000, 8000]),
            (by_modes, PAPER_MODES, "number of modes n (λ = 780 m)",
             [125, 1000, 8000])):
        axes.axvline(value, color="grey", ls=":", lw=1)
        axes.set_xlabel(name)
        axes.set_xticks(ticks, [str(t) for t in ticks])
        axes.xaxis.set_minor_formatter(NullFormatter())
        axes.grid(alpha=0.3, which="both")
    by_period.set_ylabel("relative error of max|u|")
    by_period.legend(fontsize=6, loc="lower left")
    by_period.set_title("(a) period; dashed: estimate", fontsize=8)
    by_modes.set_title("(b) modes", fontsize=8)
    deviation = paper_method_deviation(fig2, paper_method)
    for key, group in curves(deviation, along=("Ls",)):
        group = group.sort_values("Ls")
        curve.semilogy(group["Ls"], group["deviation"],
                       label=f"{key['mass_variant'].replace('_', ' ')}, c = {key['c']:.0f}"
                             + other_axes(key, deviation, ("mass_variant", "c")))
    curve.set_xlabel("L_s [m]")
    curve.set_title("(c) paper's Fig. 2 curves", fontsize=8)
    curve.legend(fontsize=6)
    curve.grid(alpha=0.3, which="both")
    return figure


def figure_peak_bounds(summary: pd.DataFrame, reported_peak: float = PAPER_PEAK_LS):
    """Where the Fig. 2 peak goes over the paper's c range, both masses and k = 4000, 6000."""
    peaks = peak_locations(summary)
    plt = _pyplot()
    figure, (where, height) = plt.subplots(1, 2, figsize=(7.0, 3.2), constrained_layout=True)
    _curves_by_track(peaks, "c", [(where, "peak_Ls", lambda ls: ls),
                                  (height, "peak_u", lambda u: u * MM)])
    where.axhline(reported_peak, color="grey", ls=":", lw=1.2)
    where.annotate(f"paper: {reported_peak} m", (summary["c"].min(), reported_peak), fontsize=7,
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
    plt = _pyplot()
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


def figure_phased(tables: Mapping[str, pd.DataFrame]):
    """The varying amplitude max|U| against L_s at the Fig. 2 conditions for the paper's
    in-phase load and for loads whose points meet the imperfection at their own phase, one
    panel per mass variant (lightest damping), and the ratio own phase / in phase for the
    axle loads (every damping)."""
    plt = _pyplot()
    summary = tables["summary"]
    variants = sorted(summary["mass_variant"].unique())
    lightest = summary["c"].min()
    figure, panels = plt.subplots(1, len(variants) + 1, figsize=(7.2, 3.2),
                                  constrained_layout=True)
    styles = {"summary": ("black", "-"), "axles": ("#1f4e9c", "--"),
              "axles_phased": ("#b5341f", "-"), "distributed_phased": ("#2a9d55", ":")}
    for axes, variant in zip(panels, variants, strict=False):
        for key, label in (("summary", PHASED_LOADS["fig2"]), *(
                (role, PHASED_LOADS[role]) for role in ("axles", "axles_phased",
                                                         "distributed_phased"))):
            if key not in tables:
                continue
            frame = tables[key]
            same = frame[(frame["mass_variant"] == variant) & (frame["c"] == lightest)]
            same = same.sort_values("Ls")
            colour, style = styles[key]
            axes.semilogy(same["Ls"], same["u_dyn_amp_max"] * MM, color=colour, ls=style,
                          label=label)
        axes.set_title(f"{variant.replace('_', ' ')}, c = {lightest:.0f} N·s/m²", fontsize=8)
        axes.set_xlabel("imperfection length L_s [m]")
        axes.grid(alpha=0.3, which="both")
    panels[0].set_ylabel("varying amplitude max|U| [mm]")
    panels[0].legend(fontsize=6)
    ratio_axes = panels[-1]
    if {"axles", "axles_phased"} <= tables.keys():
        phased = tables["axles_phased"]
        for key, group in curves(phased, along=("Ls", "load")):
            other = same_curve(tables["axles"], key)
            merged = group.merge(other, on="Ls", suffixes=("", "_in_phase")).sort_values("Ls")
            ratio_axes.semilogy(merged["Ls"], merged["u_dyn_amp_max"]
                                / merged["u_dyn_amp_max_in_phase"],
                                label=f"{key['mass_variant'].replace('_', ' ')}, "
                                      f"c = {key['c']:.0f}"
                                      + other_axes(key, phased, ("mass_variant", "c")))
        ratio_axes.axhline(1.0, color="grey", lw=0.8)
        ratio_axes.legend(fontsize=6)
    ratio_axes.set_title("axles: own phase / in phase", fontsize=8)
    ratio_axes.set_xlabel("imperfection length L_s [m]")
    ratio_axes.grid(alpha=0.3, which="both")
    return figure


def figure_cancellation(table: pd.DataFrame):
    """Map of own phase / in phase (peak max|U|) over wheelbase/L_s and pivot spacing/L_s,
    the assumed EMU-250 bogies marked."""
    plt = _pyplot()
    from matplotlib.colors import LogNorm

    grid = table.pivot_table(index="pivot_over_Ls", columns="wheelbase_over_Ls", values="ratio")
    figure, axes = plt.subplots(figsize=(7.0, 3.6), constrained_layout=True)
    mesh = axes.pcolormesh(grid.columns, grid.index, grid.to_numpy(), shading="nearest",
                           cmap="magma", norm=LogNorm(), rasterized=True)
    figure.colorbar(mesh, ax=axes).set_label("own phase / in phase, peak max|U| [–]")
    length = float(table["Ls"].iloc[0])
    axes.plot([EMU250_LAYOUT["bogie_wheelbase_m"] / length],
              [EMU250_LAYOUT["bogie_pivot_spacing_m"] / length], "o", color="cyan", ms=6,
              label="assumed EMU-250 bogies")
    axes.set_xlabel("bogie wheelbase / L_s [–]")
    axes.set_ylabel("bogie pivot spacing / L_s [–]")
    axes.legend(loc="upper right", fontsize=7)
    first = table.iloc[0]
    axes.set_title(f"L_s = {length} m, v = {first['speed_kmh']:.0f} km/h, "
                   f"k = {first['k'] / 1e6:.0f} MN/m², c = {first['c']:.0f} N·s/m², "
                   f"m = {first['m']:.1f} kg/m", fontsize=8)
    return figure

