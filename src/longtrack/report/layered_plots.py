"""The report's plots of the two-layer track against the paper's one layer: Fig. 2 on both, and
the one-layer model's error over speed × L_s.  Tables in SI; mm and km/h only on the axes."""

from __future__ import annotations

import numpy as np
import pandas as pd

from longtrack.report.curves import curves, other_axes, same_curve
from longtrack.report.layered import (
    layer_peak_records,
    one_layer_error,
    sleeper_resonant_length,
)
from longtrack.report.plots import MM, _pyplot

__all__ = ["figure_fig2_layers", "figure_layer_error_map", "draw_fig2_layers",
           "draw_map_layers", "draw_kf_map_layers"]


def figure_fig2_layers(fig2: pd.DataFrame, two_layer: pd.DataFrame):
    """Fig. 2 (max|u| against L_s) on the two-layer track, a solid curve per damping, beside
    the paper's one-layer curves of each mass variant (dashed, dotted), and the L_s at which the
    varying load meets the sleeper layer's frequency."""
    plt = _pyplot()
    figure, axes = plt.subplots(figsize=(7.0, 3.6), constrained_layout=True)
    styles = {"rails_and_sleepers": "--", "rails_only": ":"}
    for index, (key, group) in enumerate(curves(two_layer, along=("Ls",))):
        colour = f"C{index}"
        group = group.sort_values("Ls")
        axes.plot(group["Ls"], group["u_total_max"] * MM, color=colour, lw=1.6,
                  label=f"two layers, c = {key['c']:.0f} N·s/m²"
                        + other_axes(key, two_layer, ("c", "mass_variant")))
        for variant, style in styles.items():
            one = same_curve(fig2, {"c": key["c"], "mass_variant": variant,
                                    "k": key["k"], "speed_kmh": key["speed_kmh"]})
            if len(one):
                one = one.sort_values("Ls")
                axes.plot(one["Ls"], one["u_total_max"] * MM, color=colour, lw=0.9, ls=style,
                          label=f"one layer, {variant.replace('_', ' ')} (m = "
                                f"{one['m'].iloc[0]:.1f} kg/m)")
    resonance = float(sleeper_resonant_length(two_layer["speed_kmh"].iloc[0], two_layer))
    if two_layer["Ls"].min() <= resonance <= two_layer["Ls"].max():
        axes.axvline(resonance, color="grey", ls="-.", lw=1.0)
        axes.annotate("sleeper layer: ω = ω_s", (resonance, 0.02), rotation=90, fontsize=7,
                      xycoords=("data", "axes fraction"), color="grey", xytext=(-9, 0),
                      textcoords="offset points")
    first = two_layer.iloc[0]
    axes.set_title(f"v = {first['speed_kmh']:.0f} km/h, k = {first['k'] / 1e6:.0f} MN/m², "
                   f"k_f = {first['kf'] / 1e6:.3g} MN/m², m_s = {first['ms']:.1f} kg/m")
    axes.set_xlabel("imperfection length L_s [m]")
    axes.set_ylabel("maximum rail displacement max|u| [mm]")
    axes.set_xlim(two_layer["Ls"].min(), two_layer["Ls"].max())
    axes.grid(alpha=0.3)
    axes.legend(fontsize=6, ncol=2)
    return figure


def figure_layer_error_map(one_layer: pd.DataFrame, two_layer: pd.DataFrame,
                           along: str = "speed_kmh"):
    """(one-layer − two-layer)/two-layer max|u| over (*along*, L_s), *along* the train speed
    ``speed_kmh`` or the fastenings' stiffness ``kf`` (a log axis), a panel per mass variant of
    the one-layer table, with the L_s where the varying load meets the sleeper layer's
    frequency."""
    errors = one_layer_error(one_layer, two_layer)
    variants = sorted(errors["mass_variant"].unique())
    plt = _pyplot()
    figure, panels = plt.subplots(1, len(variants), figsize=(7.2, 3.4), constrained_layout=True,
                                  squeeze=False)
    for axes, variant in zip(panels[0], variants, strict=True):
        subset = errors[errors["mass_variant"] == variant]
        bound = max(float(subset["error"].abs().max()), 1e-12)  # each panel its own scale
        table = subset.pivot_table(index="Ls", columns=along, values="error")
        scale = 1e-6 if along == "kf" else 1.0  # k_f in MN/m² on the axis
        mesh = axes.pcolormesh(table.columns * scale, table.index, table.to_numpy() * 100,
                               shading="nearest", cmap="RdBu_r", vmin=-bound * 100,
                               vmax=bound * 100, rasterized=True)
        figure.colorbar(mesh, ax=axes).set_label("one-layer error of max|u| [%]")
        if along == "kf":
            stiffness = np.geomspace(table.columns.min(), table.columns.max(), 200)
            first = two_layer.iloc[0]
            resonance = sleeper_resonant_length(
                first["speed_kmh"], pd.DataFrame({"kf": stiffness, "k": first["k"],
                                                  "ms": first["ms"]}), every=True)
            axes.plot(stiffness * scale, resonance, color="black", lw=1.0, ls="-.",
                      label="L_s = 2πv/ω_s (sleeper layer)")
            axes.set_xscale("log")
            axes.set_xlabel("fastening stiffness k_f [MN/m²]")
        else:
            speeds = np.linspace(table.columns.min(), table.columns.max(), 200)
            axes.plot(speeds, sleeper_resonant_length(speeds, two_layer), color="black",
                      lw=1.0, ls="-.", label="L_s = 2πv/ω_s (sleeper layer)")
            axes.set_xlabel("train speed v [km/h]")
        axes.set_ylim(table.index.min(), table.index.max())
        axes.set_ylabel("imperfection length L_s [m]")
        axes.set_title(f"one layer: {variant.replace('_', ' ')} (m = "
                       f"{subset['m'].iloc[0]:.1f} kg/m)", fontsize=7)
        axes.legend(loc="upper left", fontsize=6)
    return figure


def draw_fig2_layers(tables, params):
    """The report's figure ``fig2_layers`` (:data:`~longtrack.report.figures.FIGURES`) and its
    caption."""
    one, two = tables["one_layer"], tables["two_layer"]
    records = layer_peak_records(one, two)
    ratios = {variant: records[f"ratio_{variant}"] for variant in ("rails_and_sleepers",
                                                                   "rails_only")
              if f"ratio_{variant}" in records}
    first = two.iloc[0]
    caption = ("Fig. 2 on the track as two layers (solid): the rails (m − m_s = "
               f"{first['m'] - first['ms']:.1f} kg/m) on fastenings (k_f = "
               f"{first['kf'] / 1e6:.3g} MN/m², c_f = {first['cf']:g} N·s/m²) on a sleeper layer "
               f"(m_s = {first['ms']:.1f} kg/m) on the paper's k, c; against the paper's one "
               "layer (dashed: rails and sleepers, dotted: rails only). The two-layer peak is "
               + "; ".join(f"{values.min():.2f}–{values.max():.2f}× the one-layer "
                           f"{variant.replace('_', ' ')} peak"
                           for variant, values in ratios.items())
               + ". The rails-only variant has no sleeper layer to split: on two layers the "
               "rails and the sleepers both move, each on its own spring, so one two-layer curve "
               "per damping stands beside both of the paper's variants.")
    return figure_fig2_layers(one, two), caption


def draw_kf_map_layers(tables, params):
    """The report's figure ``kf_map_layers`` and its caption."""
    one, two = tables["one_layer"], tables["two_layer"]
    errors = one_layer_error(one, two)
    worst = errors.groupby("mass_variant")["error"].agg(lambda e: e.abs().max())
    first = two.iloc[0]
    caption = (f"The one-layer model's error of max|u| against the two-layer track at the "
               f"Fig. 2 speed ({first['speed_kmh']:g} km/h, c = {first['c']:g} N·s/m²) over the "
               f"fastenings' stiffness k_f ({two['kf'].min() / 1e6:g}–"
               f"{two['kf'].max() / 1e6:g} MN/m²; fastenings of 10–40 kN/mm per rail seat every "
               "0.6 m are 33–133 MN/m²) and L_s: up to "
               + ", ".join(f"{value:.0%} ({name.replace('_', ' ')})"
                           for name, value in worst.items())
               + ". Dash-dotted: L_s = 2πv/ω_s, ω_s = √((k_f + k)/m_s); as k_f grows the "
               "rails and sleepers move as one and the rails-and-sleepers variant becomes "
               "exact.")
    return figure_layer_error_map(one, two, along="kf"), caption


def draw_map_layers(tables, params):
    """The report's figure ``map_layers`` and its caption."""
    errors = one_layer_error(tables["one_layer"], tables["two_layer"])
    worst = errors.groupby("mass_variant")["error"].agg(lambda e: e.abs().max())
    caption = ("The one-layer model's error of max|u| if the two-layer track is the track, over "
               "speed and L_s (c, k as in the map; each panel one of the paper's mass variants "
               "against the same two-layer rows): up to "
               + ", ".join(f"{value:.0%} ({name.replace('_', ' ')})"
                           for name, value in worst.items())
               + ". Dash-dotted: L_s = 2πv/ω_s, where the varying load meets the sleeper "
               "layer's frequency ω_s = √((k_f + k)/m_s).")
    return figure_layer_error_map(tables["one_layer"], tables["two_layer"]), caption
