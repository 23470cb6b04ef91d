"""The report's plots of the wheel–track law of the varying load: the load under both laws and
the receptances behind it, Fig. 2 under both laws, and where the varying part is significant.
Tables in (SI), display units (mm, kN, km/h, Hz) only on the axes."""

from __future__ import annotations

import numpy as np
import pandas as pd

from longtrack.report.analysis import contact_loss_amplitude, significance_amplitude
from longtrack.report.curves import curves, other_axes, same_curve
from longtrack.report.plots import COLOURS, KN, MM, _pyplot

__all__ = ["figure_wheel_track_load", "figure_fig2_laws", "figure_significance_map"]


def figure_wheel_track_load(paper: pd.DataFrame, wheel_track: pd.DataFrame,
                            receptances: pd.DataFrame):
    """(a) Δθ against L_s at the Fig. 2 conditions under the paper's contact-spring law and
    under the wheel–track law; (b) one wheel's |F|/s₀ over frequency, with the magnitudes of
    its three receptances, and the band of frequencies Fig. 2 spans."""
    plt = _pyplot()
    figure, (load, spectrum) = plt.subplots(1, 2, figsize=(7.2, 3.3), constrained_layout=True)
    for frame, label, style in ((paper, "contact spring (paper, eq. 3)", "-"),
                                (wheel_track, "wheel–track", "--")):
        first = frame.sort_values("Ls").drop_duplicates("Ls")
        load.plot(first["Ls"], first["dtheta"] * KN, color="black", ls=style, label=label)
    load.set_yscale("log")
    load.set_xlabel("imperfection length L_s [m]")
    load.set_ylabel("varying load Δθ [kN/m]")
    load.set_title(f"(a) v = {paper['speed_kmh'].iloc[0]:.0f} km/h", fontsize=8)
    load.grid(alpha=0.3, which="both")
    load.legend(fontsize=7)
    frequency = receptances["frequency"]
    spectrum.loglog(frequency, receptances["force_per_amplitude"] * KN / MM, color="black",
                    label="|F|/s₀ [kN/mm]")
    spectrum.set_xlabel("frequency f = v/L_s [Hz]")
    spectrum.set_ylabel("|F|/s₀ per wheel [kN/mm]")
    other = spectrum.twinx()
    for column, colour, label in (("receptance_wheel", "#1f4e9c", "|α_W| wheel"),
                                  ("receptance_contact", "#2a9d55", "|α_C| contact"),
                                  ("receptance_rail", "#b5341f", "|α_R| rail")):
        other.loglog(frequency, receptances[column], color=colour, lw=0.9, ls=":", label=label)
    other.set_ylabel("receptance [m/N]")
    speed = paper["v_m_s"].iloc[0]
    band = (speed / paper["Ls"].max(), speed / paper["Ls"].min())
    spectrum.axvspan(*band, color="grey", alpha=0.15, lw=0)
    spectrum.set_title(f"(b) shaded: Fig. 2, {band[0]:.0f}–{band[1]:.0f} Hz", fontsize=8)
    lines = spectrum.get_legend_handles_labels()
    more = other.get_legend_handles_labels()
    spectrum.legend(lines[0] + more[0], lines[1] + more[1], fontsize=6, loc="lower right")
    spectrum.grid(alpha=0.3, which="both")
    return figure


def figure_fig2_laws(paper: pd.DataFrame, wheel_track: pd.DataFrame):
    """max|u| against L_s at the Fig. 2 conditions, per mass variant and damping: solid under
    the paper's law, dashed under the wheel–track law; dotted the constant part alone."""
    plt = _pyplot()
    figure, axes = plt.subplots(figsize=(7.0, 3.8), constrained_layout=True)
    dampings = sorted(paper["c"].unique())
    for key, group in curves(paper, along=("Ls", "load_law")):
        variant, damping = key["mass_variant"], key["c"]
        colour = COLOURS.get((variant, dampings.index(damping) % 2))
        other = same_curve(wheel_track, key).sort_values("Ls")
        group = group.sort_values("Ls")
        axes.plot(group["Ls"], group["u_total_max"] * MM, color=colour, lw=1.4,
                  label=f"{variant.replace('_', ' ')}, c = {damping:.0f} N·s/m²"
                        + other_axes(key, paper, ("mass_variant", "c")))
        axes.plot(other["Ls"], other["u_total_max"] * MM, color=colour, lw=1.4, ls="--")
        axes.plot(group["Ls"], group["u_static_max"] * MM, color=colour, lw=0.8, ls=":")
    axes.set_xlabel("imperfection length L_s [m]")
    axes.set_ylabel("maximum rail displacement max|u| [mm]")
    axes.set_title("solid: the paper's load law (eq. 3); dashed: wheel–track law; dotted: "
                   "constant load alone", fontsize=8)
    axes.set_xlim(paper["Ls"].min(), paper["Ls"].max())
    axes.grid(alpha=0.3)
    axes.legend(fontsize=7, loc="upper right")
    return figure


def figure_significance_map(summary: pd.DataFrame, params):
    """Over speed and L_s under the wheel–track law: the imperfection amplitude s₀ [mm] at which
    the varying part reaches ``params['significant']`` of the constant one (log colour), the
    config's s₀ as a contour, and the cells where the wheel loses contact first (×)."""
    from matplotlib.colors import LogNorm

    plt = _pyplot()
    figure, axes = plt.subplots(figsize=(7.0, 3.8), constrained_layout=True)
    amplitude = params["amplitude_m"]
    frame = summary.assign(
        needed=significance_amplitude(summary, amplitude, params["significant"]) * MM,
        lost=contact_loss_amplitude(summary, amplitude, params) * MM)
    table = frame.pivot_table(index="Ls", columns="speed_kmh", values="needed", dropna=False)
    values = table.to_numpy()
    mesh = axes.pcolormesh(table.columns, table.index, values, shading="nearest",
                           cmap="viridis_r", rasterized=True,
                           norm=LogNorm(vmin=np.nanmin(values), vmax=np.nanmax(values)))
    figure.colorbar(mesh, ax=axes).set_label(
        f"s₀ for max|U| = {params['significant']:.0%} of max|u₀| [mm]")
    if np.nanmin(values) < amplitude * MM < np.nanmax(values):
        axes.contour(table.columns, table.index, values, levels=[amplitude * MM],
                     colors="white", linewidths=1.2)
    first_lost = frame[frame["lost"] < frame["needed"]]
    if len(first_lost):
        axes.plot(first_lost["speed_kmh"], first_lost["Ls"], "x", color="#ff7f0e", ms=3,
                  label="contact lost at a smaller s₀")
        axes.legend(loc="upper left", fontsize=7)
    axes.set_yscale("log")
    axes.set_xlabel("train speed v [km/h]")
    axes.set_ylabel("imperfection length L_s [m]")
    first = summary.iloc[0]
    axes.set_title(f"wheel–track law, k = {first['k'] / 1e6:.0f} MN/m², c = {first['c']:.0f} "
                   f"N·s/m², {first['mass_variant'].replace('_', ' ')}", fontsize=8)
    return figure
