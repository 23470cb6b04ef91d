"""The report's figures, by name: what each draws, from which studies (by role), with which
caption.  Tables in SI come in; axes are labelled in mm, kN, km/h.

:data:`FIGURES` is the one table of figures: the pipeline's figure rule, its script and the
report read it.  matplotlib is imported only when a figure is drawn.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from functools import partial
from pathlib import Path

import numpy as np
import pandas as pd

from longtrack.core.load_laws import static_axle_load
from longtrack.core.paper_statements import PAPER_PEAK_LS
from longtrack.core.registry import Registry
from longtrack.core.statuses import STATUS_CONTACT_LOSS
from longtrack.loads.axles import EMU250_LAYOUT
from longtrack.report.analysis import contact_loss_amplitude, significance_amplitude
from longtrack.report.bilinear_plots import figure_passage_approach
from longtrack.report.bridges import draw_bridge_profiles, figure_bridges
from longtrack.report.curves import curve_keys
from longtrack.report.layered_plots import draw_fig2_layers, draw_kf_map_layers, draw_map_layers
from longtrack.report.plots import (
    discretisation_text,
    figure_cancellation,
    figure_convergence,
    figure_dynamic_factor,
    figure_fig1,
    figure_fig2,
    figure_loads,
    figure_map,
    figure_peak_bounds,
    figure_phased,
    save,
)
from longtrack.report.random_profile_plots import figure_rms
from longtrack.report.verdicts import SIGNIFICANT
from longtrack.report.wheel_track_plots import (
    figure_fig2_laws,
    figure_significance_map,
    figure_wheel_track_load,
)
from longtrack.studies.settings import train_axles

__all__ = ["FigureSpec", "FigureInput", "FIGURES", "draw", "figure_data", "save", "figure_fig1",
           "figure_fig2", "figure_dynamic_factor", "figure_map", "figure_convergence",
           "figure_peak_bounds", "figure_loads", "figure_phased", "figure_cancellation"]


def _variant_text(frame: pd.DataFrame) -> str:
    names = sorted(frame["mass_variant"].unique())
    return "both mass variants" if len(names) == 2 else \
        "mass variant " + ", ".join(name.replace("_", " ") for name in names)


def _values_text(values, scale: float = 1.0) -> str:
    texts = [f"{value * scale:.0f}" for value in sorted(pd.unique(np.asarray(values)))]
    return texts[0] if len(texts) == 1 else ", ".join(texts[:-1]) + " and " + texts[-1]


# Each draw_* takes the figure's tables (by input key) and its params, and returns the figure
# and its caption, computed from the same data.

def _draw_fig1(tables, params):
    case = tables["summary"].iloc[0]
    detail = (350.0, 400.0)
    figure = figure_fig1(tables["profiles"], case, period=params["period_m"], detail=detail)
    caption = (f"Fig. 1 reproduced: distribution of the longitudinal rail displacement, "
               f"v = {case['speed_kmh']:.0f} km/h, k = {case['k'] / 1e3:.0f} kN/m², with the "
               f"paper's detail panel {detail[0]:.0f}–{detail[1]:.0f} m. The paper does not "
               "state c and L_s for this figure; the values used are printed on it.")
    return figure, caption


def _draw_fig2(tables, params):
    summary, paper_method = tables["summary"], tables.get("paper_method")
    figure = figure_fig2(summary, paper_method, paper_mode=params)
    first = summary.iloc[0]
    caption = (f"Fig. 2 reproduced: maximum rail displacement against imperfection length, "
               f"v = {first['speed_kmh']:.0f} km/h, k = {first['k'] / 1e3:.0f} kN/m², one curve "
               "per damping and mass variant, each peak marked.")
    if paper_method is not None:
        caption += (" Dashed: the paper's Fourier method with its "
                    f"{discretisation_text(params)}.")
    return figure, caption


def _draw_peak_bounds(tables, params):
    summary = tables["summary"]
    caption = (f"Where the Fig. 2 peak lies, and how high it is, over the damping range "
               f"{summary['c'].min():.0f}–{summary['c'].max():.0f} N·s/m², "
               f"{_variant_text(summary)} and k = {_values_text(summary['k'], 1e-3)} kN/m². "
               "A line ends where max|u| no longer has a peak inside "
               f"L_s = {summary['Ls'].min():g}–{summary['Ls'].max():g} m.")
    return figure_peak_bounds(summary), caption


def _draw_convergence(tables, params):
    figure = figure_convergence(tables["errors"], tables["summary"], tables["paper_method"])
    errors = tables["errors"]
    at = errors["period"][errors["sweep"] == "modes"].iloc[0]
    caption = ("Error of the paper's discretisation against the exact closed form at the "
               f"Fig. 2 conditions, L_s = {PAPER_PEAK_LS} m: (a) against the period λ at the "
               f"paper's mode density, (b) against the number of modes at λ = {at:g} m "
               "(dotted: the paper's choice; dashed: longtrack's own a-posteriori error "
               "estimate), (c) the resulting error along the paper's Fig. 2 curves.")
    return figure, caption


def _draw_dynamic_factor(tables, params):
    caption = ("Dynamic factor of the constant-load response (undamped track): the increase "
               "of max|u₀| and max|N₀| over their static values.")
    return figure_dynamic_factor(tables["summary"]), caption


def _draw_map(tables, params, quantity):
    name = "displacement" if quantity == "u_total_max" else "force"
    caption = (f"Maximum rail {name} over train speed and imperfection length, with the "
               "resonance line L_s = 2πv/ω₀ and the curve v = v*(ω), ω = 2πv/L_s (they "
               "coincide at these speeds, v ≪ v_cr).")
    return figure_map(tables["summary"], quantity), caption


def _draw_loads(tables, params):
    axles = 4 * EMU250_LAYOUT["cars"]
    caption = (f"The load spread uniformly over the train (the paper's model) against {axles} "
               "equal axle loads with the same total (assumed EMU-250 layout: "
               f"{EMU250_LAYOUT['cars']} cars, bogie pivots "
               f"{EMU250_LAYOUT['bogie_pivot_spacing_m']:.1f} m apart, wheelbase "
               f"{EMU250_LAYOUT['bogie_wheelbase_m']:.1f} m).")
    return figure_loads(tables["summary"], tables["axles"]), caption


def _draw_phased(tables, params):
    first = tables["summary"].iloc[0]
    caption = ("Wheels at their own phase: the varying amplitude max|U| against L_s at the "
               f"Fig. 2 conditions (v = {first['speed_kmh']:.0f} km/h, k = "
               f"{first['k'] / 1e3:.0f} kN/m²) for the paper's load, in phase along the train, "
               "and for axle loads and the uniform load whose every point meets the fixed "
               "imperfection at its own phase e^{iκξ}; right: the ratio for the axle loads "
               "(assumed EMU-250 layout).")
    return figure_phased(tables), caption


def _draw_cancellation(tables, params):
    table = tables["table"]
    emu = table.iloc[((table["wheelbase"] - EMU250_LAYOUT["bogie_wheelbase_m"]).abs()
                      + (table["pivot_spacing"] - EMU250_LAYOUT["bogie_pivot_spacing_m"]).abs()
                      ).to_numpy().argmin()]
    finite = table["ratio"].dropna()
    caption = (f"How much of the varying part survives when each axle meets the imperfection "
               f"at its own phase, over the bogie geometry in imperfection lengths "
               f"(L_s = {table['Ls'].iloc[0]} m, {EMU250_LAYOUT['cars']} cars): the ratio runs "
               f"from {finite.min():.3g} to {finite.max():.3g}; near the assumed EMU-250 "
               f"bogies it is {emu['ratio']:.3g}. Where the wheelbase is a whole number of L_s "
               "the two axles of a bogie add; half a length off they cancel.")
    return figure_cancellation(table), caption


def _draw_wheel_track_load(tables, params):
    paper = tables["paper"]
    caption = (f"The varying load under the two laws at the Fig. 2 conditions (v = "
               f"{paper['speed_kmh'].iloc[0]:.0f} km/h, s₀ = {params['amplitude_m'] * 1e6:g} µm, "
               f"μ_v = {params['mu_v']:g}): (a) Δθ against L_s — the paper's eq. (3), "
               "μ_v·2·s₀·k_c per metre, against each axle's μ_v·2|F| spread over the train, "
               f"{params['axles']} axles over {params['train_length_m']:g} m; (b) what sets |F|: "
               "one wheel's force per unit imperfection and its three receptances (typical "
               "vehicle and track, listed in the model section).")
    return figure_wheel_track_load(paper, tables["wheel_track"], tables["receptances"]), caption


def _draw_fig2_laws(tables, params):
    paper, wheel_track = tables["paper"], tables["wheel_track"]
    keys = curve_keys(paper, along=("Ls", "load_law"))
    ratio = (wheel_track.groupby(keys)["u_dyn_amp_max"].max()
             / paper.groupby(keys)["u_dyn_amp_max"].max())
    caption = ("Fig. 2 under the paper's load law and under the wheel–track law (both mass "
               "variants, both dampings). The wheel–track law's varying amplitude peaks at "
               f"{ratio.min():.2g}–{ratio.max():.2g} of the paper's.")
    return figure_fig2_laws(paper, wheel_track), caption


def _draw_significance_map(tables, params):
    summary = tables["summary"]
    needed = significance_amplitude(summary, params["amplitude_m"], params["significant"])
    lost = contact_loss_amplitude(summary, params["amplitude_m"], params)
    caption = (f"Where imperfections matter under the wheel–track law: over speed and "
               f"imperfection length, the amplitude s₀ at which the varying amplitude max|U| "
               f"reaches {params['significant']:.0%} of the constant part's max|u₀| (the "
               f"paper's significance; max|U| is linear in s₀). It ranges from "
               f"{needed.min() * 1e3:.2g} to {needed.max() * 1e3:.3g} mm; the white line, if "
               f"drawn, is the config's s₀ = {params['amplitude_m'] * 1e6:g} µm. In "
               f"{int((lost < needed).sum())} of {len(summary)} cells (×) the wheel would lose "
               "contact at a smaller s₀ than that.")
    return figure_significance_map(summary, params), caption


def _draw_rms(tables, params, law):
    table = tables["rms"]
    rows = table[table["load_law"] == law] if "load_law" in table else table
    lost = int((rows["status"] == STATUS_CONTACT_LOSS).sum())
    name = ("the paper's load law (eq. 3)" if law == "contact_spring"
            else "the wheel–track law")
    caption = (f"RMS response to random vertical profiles under {name}: the largest RMS "
               "displacement (top) and rail force (bottom) over the train against speed, one "
               f"line per spectrum, per band; each wheel meets the profile at its own phase "
               f"({rows['load'].iloc[0]}). Multiply by the peak factor "
               f"{rows['peak_factor'].iloc[0]:g} for the stated peaks."
               + (f" A gap is a row without an answer ({lost} lose contact)." if lost else ""))
    return figure_rms(table, law), caption


def _draw_passage_approach(tables, params):
    table = tables["passages"]
    caption = ("The Fig. 2 peak cases (lightest damping) on the bilinear track, r_max = k·u₀: "
               "max|u| of the passage of the train in the time domain after each travel "
               f"({', '.join(f'{value:g}' for value in sorted(table['travel'].unique()))} m, "
               f"from rest, grid {params['dx_m']:g} m) approaching the periodic state in the "
               "moving frame (solid line; dashed: ± its error estimate); dotted: the linear "
               "track's peak.")
    return figure_passage_approach(table), caption


def _draw_bridges(tables, params):
    table = tables["table"]
    lengths = ", ".join(f"{value:g}" for value in sorted(table["deck_length"].unique()))
    caption = ("Track–bridge interaction as UIC 774-3 computes it: one deck "
               f"({lengths} m) between two embankments on the code's ballast, heated by "
               f"{', '.join(f'{v:g}' for v in sorted(table['deck_temperature_change'].unique()))}"
               " K, then a braking train at every position in both directions; left, the "
               "largest additional rail stresses (temperature and braking combined), right, "
               "the largest rail–support displacement from the braking, each per fixed-bearing "
               "stiffness K, against the code's limits (dotted); open markers: rows not ok.")
    return figure_bridges(table), caption


def _law_params(config: Mapping) -> dict:
    imperfection = config["imperfection"]
    axles = train_axles({"axle_positions_m": None, "train": config["train"]})
    return {"amplitude_m": imperfection["amplitude_m"], "mu_v": imperfection["mu_v"],
            "train_length_m": config["train"]["length_m"], "axles": axles,
            "static_axle_load_N": static_axle_load(config), "significant": SIGNIFICANT}


@dataclass(frozen=True)
class FigureInput:
    """A table a figure reads: the study bound to *role* (:mod:`longtrack.studies.roles`), its
    ``summary`` or ``profiles``, the ``convergence`` errors computed for that study, an
    experiment's table (``experiment:<name>``, made once *role* is bound), or the table of a
    study of another kind bound to *role* (``kind``: the irregularity study's RMS table);
    *rows*, if given, the (column, value) pairs of the rows it draws (the rest are not its
    data: :func:`figure_tables`)."""

    role: str
    table: str = "summary"
    optional: bool = False
    rows: tuple[tuple[str, str], ...] = ()


def _paper_mode(config: Mapping) -> dict:
    return dict(config["solver"]["paper_mode"])


@dataclass(frozen=True)
class FigureSpec:
    """One figure of the report.

    Attributes
    ----------
    draw : callable
        draw(tables, params) → (matplotlib figure, caption); *tables* by input key.
    inputs : dict
        Input key → :class:`FigureInput`.
    params : callable
        params(config) → the config values the figure shows (they rerun it when changed).
    """

    draw: Callable[[Mapping[str, pd.DataFrame], Mapping], tuple]
    inputs: Mapping[str, FigureInput]
    params: Callable[[Mapping], dict] = field(default=lambda config: {})


#: The report's figures, by name (the order the report shows them is its template's).
FIGURES: Registry[FigureSpec] = Registry("figure", {
    "fig1": FigureSpec(_draw_fig1, {"summary": FigureInput("fig1"),
                                    "profiles": FigureInput("fig1", "profiles")}, _paper_mode),
    "fig2": FigureSpec(_draw_fig2, {"summary": FigureInput("fig2"),
                                    "paper_method": FigureInput("fig2_paper_method",
                                                                optional=True)}, _paper_mode),
    "dynamic_factor": FigureSpec(_draw_dynamic_factor,
                                 {"summary": FigureInput("critical_speed")}),
    "peak_bounds": FigureSpec(_draw_peak_bounds, {"summary": FigureInput("fig2_bounds")}),
    "convergence": FigureSpec(_draw_convergence, {
        "errors": FigureInput("fig2", "experiment:convergence"), "summary": FigureInput("fig2"),
        "paper_method": FigureInput("fig2_paper_method")}),
    "map_displacement": FigureSpec(partial(_draw_map, quantity="u_total_max"),
                                   {"summary": FigureInput("map")}),
    "map_force": FigureSpec(partial(_draw_map, quantity="N_total_max"),
                            {"summary": FigureInput("map")}),
    "loads": FigureSpec(_draw_loads, {"summary": FigureInput("fig2"),
                                      "axles": FigureInput("axles")}),
    "cancellation": FigureSpec(_draw_cancellation,
                               {"table": FigureInput("fig2", "experiment:cancellation")}),
    "phased": FigureSpec(_draw_phased, {
        "summary": FigureInput("fig2"), "axles_phased": FigureInput("axles_phased"),
        "axles": FigureInput("axles", optional=True),
        "distributed_phased": FigureInput("distributed_phased", optional=True)}),
    "wheel_track_load": FigureSpec(_draw_wheel_track_load, {
        "paper": FigureInput("fig2"), "wheel_track": FigureInput("fig2_wheel_track"),
        "receptances": FigureInput("fig2_wheel_track", "experiment:wheel_track_receptances")},
        _law_params),
    "fig2_laws": FigureSpec(_draw_fig2_laws, {"paper": FigureInput("fig2"),
                                              "wheel_track": FigureInput("fig2_wheel_track")}),
    "significance_map": FigureSpec(_draw_significance_map,
                                   {"summary": FigureInput("map_wheel_track")}, _law_params),
    "passage_approach": FigureSpec(
        _draw_passage_approach, {"passages": FigureInput("fig2", "experiment:fig2_bilinear")},
        lambda config: dict(config["fig2_bilinear"])),
    "fig2_layers": FigureSpec(draw_fig2_layers, {"one_layer": FigureInput("fig2"),
                                                  "two_layer": FigureInput("fig2_two_layer")}),
    "map_layers": FigureSpec(draw_map_layers, {"one_layer": FigureInput("map"),
                                                "two_layer": FigureInput("map_two_layer")}),
    "kf_map_layers": FigureSpec(draw_kf_map_layers,
                                {"one_layer": FigureInput("fig2"),
                                 "two_layer": FigureInput("kf_map_two_layer")}),
    "bridges": FigureSpec(_draw_bridges, {"table": FigureInput("track_bridge", "kind")}),
    "bridge_profiles": FigureSpec(draw_bridge_profiles, {
        "profiles": FigureInput("track_bridge", "experiment:bridge_profiles")}),
    "rms": FigureSpec(partial(_draw_rms, law="contact_spring"),
                      {"rms": FigureInput("rms", "kind",
                                          rows=(("load_law", "contact_spring"),))}),
    "rms_wheel_track": FigureSpec(partial(_draw_rms, law="wheel_track"),
                                  {"rms": FigureInput("rms", "kind",
                                                      rows=(("load_law", "wheel_track"),))}),
})


def figure_tables(name: str, tables: Mapping[str, pd.DataFrame]) -> dict[str, pd.DataFrame]:
    """The tables figure *name* draws from, read by input key: each input's rows only
    (:attr:`FigureInput.rows`; a table without the column is taken whole)."""
    inputs = FIGURES[name].inputs
    selected = {}
    for key, table in tables.items():
        for column, value in inputs[key].rows if key in inputs else ():
            if column in table:
                table = table[table[column] == value].reset_index(drop=True)
        selected[key] = table
    return selected


def figure_data(tables: Mapping[str, pd.DataFrame],
                units: Mapping[str, Mapping[str, str]] | None = None) -> pd.DataFrame:
    """The numbers a figure is drawn from: its input tables stacked, each row with the key of
    the input it comes from (column ``input``), SI columns as in the tables, each named with
    its unit as *units* (input key → column → unit, the Parquet's) give it: ``u_total_max [m]``,
    a float of unit '-' (a ratio) ``wheelbase_over_Ls [-]``; text and integers (ids, counts of
    unit '-') bare.  Integer columns stay integers where a table without them leaves gaps
    (nullable): a 64-bit case id made a float loses its last digits and matches no summary's."""
    def labelled(key: str, table: pd.DataFrame) -> pd.DataFrame:
        table = table.astype({column: "UInt64" if dtype.kind == "u" else "Int64"
                              for column, dtype in table.dtypes.items() if dtype.kind in "iu"})
        unit = (units or {}).get(key, {})
        names = {column: f"{column} [{unit[column]}]" if column in unit and (
                     unit[column] != "-" or table[column].dtype.kind == "f") else column
                 for column in table.columns}
        return table.rename(columns=names).assign(input=key)[["input", *names.values()]]

    return pd.concat([labelled(key, table) for key, table in tables.items()], ignore_index=True)


def draw(name: str, tables: Mapping[str, pd.DataFrame], params: Mapping, svg: str | Path) -> str:
    """Draw figure *name* of :data:`FIGURES` from its *tables*, write it as SVG, and
    return its caption.  An unknown name is an error, never a fallback."""
    spec = FIGURES[name]
    missing = [key for key, item in spec.inputs.items()
               if not item.optional and key not in tables]
    if missing:
        raise ValueError(f"figure {name!r} needs the tables {', '.join(missing)}")
    figure, caption = spec.draw(tables, params)
    save(figure, svg)
    return caption
