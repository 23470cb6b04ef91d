"""The paper's quantitative claims, each checked by one function against the studies bound to
the roles it needs: inputs used, our value, a verdict and why.  Every number in the prose is
computed from the config and the tables; only what the paper itself says is a constant here.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import pandas as pd

from longtrack.core.model import beta, cutoff_frequency
from longtrack.core.paper_statements import (
    PAPER_CRITICAL_RANGE_KMH,
    PAPER_DAMPING_RANGE,
    PAPER_NEGLIGIBLE_UP_TO_KMH,
    PAPER_PEAK_LS,
    PAPER_RESPONSE_EXTENT_M,
)
from longtrack.core.statuses import STATUS_OK
from longtrack.core.units import KMH_PER_M_S
from longtrack.report.analysis import (
    critical_speed_records,
    dynamic_factor_records,
    fig2_peak_records,
    peak_crossing_records,
    phased_peak_records,
)
from longtrack.report.curves import curve_keys, same_curve
from longtrack.report.layered import layer_claim
from longtrack.report.verdicts import ABOUT, NEGLIGIBLE, SIGNIFICANT, UNCHANGED
from longtrack.report.wheel_track_claims import (
    wheel_track_random_profile_claim,
    wheel_track_significance_claim,
)
from longtrack.studies.roles import bind_roles
from longtrack.studies.settings import study_settings

__all__ = ["Claim", "CLAIMS", "claims", "phased_significance_claim", "PAPER_NEGLIGIBLE_UP_TO_KMH",
           "PAPER_RESPONSE_EXTENT_M", "PAPER_DAMPING_RANGE"]




def _listing(values, scale: float = 1.0, form: str = "{:.0f}") -> str:
    """'a', 'a and b' or 'a, b and c' of the distinct values × scale."""
    texts = [form.format(value * scale) for value in sorted(pd.unique(np.asarray(values)))]
    return texts[0] if len(texts) == 1 else ", ".join(texts[:-1]) + " and " + texts[-1]


def _variants(frame: pd.DataFrame, noun: str = "mass variants") -> str:
    names = sorted(frame["mass_variant"].unique())
    if len(names) == 2:
        return f"both {noun}"
    return f"{noun} " + ", ".join(name.replace("_", " ") for name in names)


def critical_speed_claim(config: dict, roles: dict[str, pd.DataFrame]) -> dict:
    """Critical speed 4000–7000 km/h (section 3, eq. 7) against v_cr = √(EA/m)."""
    table = critical_speed_records(config)
    speeds = ", ".join(f"{r.v_cr * KMH_PER_M_S:.0f} km/h (m = {r.m:g} kg/m)"
                       for r in table.itertuples())
    ea = config["track"]["E_Pa"] * config["track"]["A_m2"]
    masses = [ea / (v / KMH_PER_M_S) ** 2 for v in PAPER_CRITICAL_RANGE_KMH[::-1]]
    inside = table["within_paper_range"].any()
    count = len(table)
    return {
        "claim": "critical speed 4000–7000 km/h (section 3, eq. 7)",
        "inputs": f"EA = {ea:.4g} N, " + ("both mass variants" if count == 2
                                          else f"{count} mass variants"),
        "ours": speeds,
        "brief": " and ".join(f"{r.v_cr * KMH_PER_M_S:.0f}" for r in table.itertuples())
                 + " km/h",
        "verdict": "agree" if inside else "disagree",
        "why": "v_cr = √(EA/m) with the paper's own EA and m lies above the stated range; the "
               f"range needs m = {masses[0]:.0f}–{masses[1]:.0f} kg/m",
    }


def dynamic_factor_claim(config: dict, roles: dict[str, pd.DataFrame]) -> dict:
    """The dynamic factor of the constant load is negligible up to 300 km/h (section 3)."""
    study = roles["critical_speed"]
    limit = PAPER_NEGLIGIBLE_UP_TO_KMH
    factors = dynamic_factor_records(study, limit)
    worst_u = float(factors["displacement_factor"].max() - 1)
    worst_n = float(factors["force_factor"].max() - 1)
    at_limit = study[np.isclose(study["speed_kmh"], limit)]
    softening = float((at_limit["m"] * at_limit["v_m_s"] ** 2
                       / (at_limit["E"] * at_limit["A"])).max())
    return {
        "claim": "dynamic factor of the constant load negligible up to 300 km/h "
                 "(undamped track)",
        "inputs": f"c = {_listing(study['c'])}, k = {_listing(study['k'], 1e-3)} kN/m², "
                  f"{_variants(study, 'masses')}, v = {study['speed_kmh'].min():.0f}–"
                  f"{study['speed_kmh'].max():.0f} km/h",
        "ours": f"displacement +{worst_u * 100:.3f} %, rail force +{worst_n * 100:.3f} % "
                f"at {limit:.0f} km/h",
        "brief": f"u +{worst_u * 100:.3f} %, N +{worst_n * 100:.3f} %",
        "verdict": "agree" if max(worst_u, worst_n) < NEGLIGIBLE else "disagree",
        "why": f"D = EA − m v² changes by m v²/EA ≈ {softening * 100:.2f} % at {limit:.0f} km/h",
    }


def response_extent_claim(config: dict, roles: dict[str, pd.DataFrame]) -> dict:
    """The response is confined to about 300 m ahead of and behind the train (section 5): from
    the experiment ``response_extent``."""
    row = roles["fig1"].iloc[0]
    table = roles["response_extent"]
    static = float(table.loc[table["part"] == "static", "extent"].iloc[0])
    total = table[table["part"] == "total"]
    extents = dict(zip(total["case"], total["extent"].astype(float), strict=True))
    inputs = (f"Fig. 1 case (v = {row['speed_kmh']:.0f} km/h, L_s = {row['Ls']} m)")
    if "fig2" in roles:
        inputs += f" and Fig. 2 case (v = {_listing(roles['fig2']['speed_kmh'])} km/h)"
    decay_length = 1 / float(beta(row["k"], row["E"] * row["A"], row["m"], row["v_m_s"]))
    limit = PAPER_RESPONSE_EXTENT_M
    return {
        "claim": f"response confined to about {limit:.0f} m ahead of and behind the train "
                 "(section 5, basis of λ = 780 m)",
        "inputs": inputs + ", 1 % of the peak",
        "ours": f"constant part {static:.0f} m; total: "
                + "; ".join(f"{name}: {value:.0f} m" for name, value in extents.items()),
        "brief": f"constant part {static:.0f} m, total up to {max(extents.values()):.0f} m",
        "verdict": ("agree" if max(static, *extents.values()) <= (1 + ABOUT) * limit
                    else "disagree"),
        "why": f"the constant part decays over 1/β ≈ {decay_length:.0f} m; above cut-off the "
               "varying load radiates waves that light damping lets travel much further",
    }


def fig2_peak_claim(config: dict, roles: dict[str, pd.DataFrame]) -> dict:
    """The Fig. 2 peak is at L_s = 0.75 m (section 5)."""
    fig2 = roles["fig2"]
    peaks = fig2_peak_records(fig2)
    near = (peaks["peak_Ls"] - PAPER_PEAK_LS).abs() <= 0.02
    low, high = fig2["Ls"].min(), fig2["Ls"].max()
    listing = "; ".join(
        f"{r.mass_variant.replace('_', ' ')}, c = {r.c:.0f}: "
        + (f"{r.peak_Ls:.3f} m" if np.isfinite(r.peak_Ls)
           else f"no peak inside {low:g}–{high:g} m") for r in peaks.itertuples())
    bounds = roles.get("fig2_bounds")
    crossings = None if bounds is None else peak_crossing_records(bounds)
    possible = ([] if crossings is None else
                [f"{r.mass_variant.replace('_', ' ')}, k = {r.k / 1e3:.0f} kN/m²: "
                 f"c ≈ {', '.join(f'{x:.0f}' for x in r.crossings)} N·s/m²"
                 for r in crossings.itertuples() if r.crossings])
    verdict = "agree" if near.any() else "undetermined" if possible else "disagree"
    found = peaks["peak_Ls"].dropna()
    tracks = fig2.drop_duplicates("mass_variant")
    resonance = 2 * np.pi * tracks["v_m_s"] / cutoff_frequency(tracks["k"], tracks["m"])
    why = ("the peak sits near the resonance L_s ≈ 2πv/ω₀ ("
           + ", ".join(f"{ls:.2f} m for {m:g} kg/m"
                       for ls, m in zip(resonance, tracks["m"], strict=True))
           + ") and moves to longer L_s with damping; ")
    why += ("within the paper's ranges only " + "; ".join(possible)
            + f" put it at {PAPER_PEAK_LS} m, and the paper does not state c or m"
            if possible else f"no combination within the paper's ranges puts it at "
                             f"{PAPER_PEAK_LS} m")
    inputs = f"c = {_listing(fig2['c'])} N·s/m², {_variants(fig2)}"
    if bounds is not None:
        inputs += (f"; c over {bounds['c'].min():.0f}–{bounds['c'].max():.0f} and "
                   f"k = {', '.join(f'{k:.0f}' for k in sorted(bounds['k'].unique() / 1e3))}"
                   " kN/m² for the bounds")
    return {
        "claim": f"Fig. 2 peak at L_s = {PAPER_PEAK_LS} m (v = 60 km/h, k = 6000 kN/m²)",
        "inputs": inputs,
        "ours": listing,
        "brief": (f"peaks at L_s = {_listing(found, form='{:.3f}')} m" if len(found)
                  else f"no peak inside {low:g}–{high:g} m"),
        "verdict": verdict,
        "why": why,
    }


def significance_claim(config: dict, roles: dict[str, pd.DataFrame]) -> dict:
    """The effect of imperfections on the longitudinal response is significant (section 6)."""
    fig2 = roles["fig2"]
    significant = fig2_peak_records(fig2)["peak_ratio"].max()
    settings = study_settings(config, bind_roles(config)["fig2"])
    amplitude = settings["imperfection"]["amplitude_m"]
    return {
        "claim": "effect of imperfections on the longitudinal response is significant",
        "inputs": f"Fig. 2 cases, s₀ = {amplitude * 1e6:g} µm",
        "ours": f"peak max|u| up to {significant:.2f}× the constant-load max|u₀|",
        "brief": f"max|u| up to {significant:.2f}× max|u₀|",
        "verdict": "agree" if significant > 1 + SIGNIFICANT else "disagree",
        "why": "near resonance the varying part is as large as the constant part or larger",
    }


def phased_significance_claim(config: dict, roles: dict[str, pd.DataFrame]) -> dict:
    """The same conclusion with each axle meeting the imperfection at its own phase: a fixed
    imperfection is met by successive wheels at successive phases (eq. 13 has them in phase)."""
    peaks = phased_peak_records(roles)
    phased = peaks["u_dyn_peak_axles_phased"] * 1e3
    in_phase = peaks["u_dyn_peak_fig2"] * 1e3
    constant = peaks["u_static_max"] * 1e3
    fig2 = roles["axles_phased"]
    keys = curve_keys(roles["fig2"], along=("Ls", "load"))
    total = np.array([same_curve(fig2, key)["u_total_max"].max()
                      for key in peaks[keys].to_dict("records")]) * 1e3
    worst = float(np.max(total / constant.to_numpy()))
    return {
        "claim": "effect of imperfections significant — with each axle at its own phase "
                 "(beyond the paper)",
        "inputs": f"the Fig. 2 cases, {len(roles['axles_phased']['Ls'].unique())} L_s, "
                  f"{len(peaks)} tracks, {_variants(fig2)}, axle loads e^{{iκξ_j}}",
        "ours": f"peak max|U| {float(phased.min()):.3g}–{float(phased.max()):.3g} mm "
                f"(in phase, uniform: {float(in_phase.min()):.3g}–{float(in_phase.max()):.3g} "
                f"mm); peak max|u| up to {worst:.2f}× the constant part",
        "brief": f"max|u| up to {worst:.2f}× max|u₀|",
        "verdict": "agree" if worst > 1 + SIGNIFICANT else "disagree",
        "why": "a fixed imperfection is met by the axles one after another: their varying "
               "loads add with phases κ ξ_j and partly cancel (a load spread over the train "
               "cancels almost wholly, leaving Δθ/(k + EA κ²) and the train's ends), so the "
               "paper's in-phase load overstates the varying part",
    }


def random_profile_claim(config: dict, roles: dict[str, pd.DataFrame]) -> dict:
    """The conclusion once more, for random vertical profiles (German, FRA spectra) through the
    paper's own load law, each axle at its own phase."""
    from longtrack.report.random_profiles import rms_summary

    table = roles["rms"]
    summary = rms_summary(table)
    constant = float(roles["fig2"]["u_static_max"].max())
    theta0 = float(roles["fig2"]["theta0"].iloc[0])
    short = summary["by_band"].get("short")
    low, high = (short or next(iter(summary["by_band"].values())))["u_peak"]
    return {
        "claim": "effect of imperfections significant — for random track irregularity "
                 "(beyond the paper)",
        "inputs": f"{table['spectrum'].nunique()} spectra, bands "
                  f"{', '.join(table['band'].unique())}, {summary['speeds_kmh'][0]:.0f}–"
                  f"{summary['speeds_kmh'][1]:.0f} km/h, loads {', '.join(table['load'].unique())}"
                  f", Δθ = μ_v·2·k_c = {summary['load_per_profile']:.3g} N/m per m of profile "
                  "(eq. 3)",
        "ours": f"RMS of the varying load {summary['load_rms'][0] / 1e3:.3g}–"
                f"{summary['load_rms'][1] / 1e3:.3g} kN/m against θ₀ = {theta0 / 1e3:.3g} kN/m; "
                f"{summary['peak_factor']:g}σ displacement in the "
                f"{'short-wave band' if short else 'first band'} {low * 1e3:.3g}–{high * 1e3:.3g}"
                f" mm against the constant part's {constant * 1e3:.3g} mm",
        "brief": f"{summary['peak_factor']:g}σ u {low * 1e3:.3g}–{high * 1e3:.3g} mm, max|u₀| "
                 f"{constant * 1e3:.3g} mm",
        "verdict": "agree" if low > SIGNIFICANT * constant else "disagree",
        "why": "with the paper's contact-stiffness law a profile of ordinary quality gives "
               "varying loads many times the braking load: the conclusion holds, but the law "
               "(a rigid wheel pressed on a 1.2·10⁹ N/m contact spring) is outside its range "
               "for wavelengths of metres, where the suspension filters the load, and the "
               "displacements lie far beyond the 2 mm elastic limit of the ballast",
    }


def elastic_claim(config: dict, roles: dict[str, pd.DataFrame]) -> dict:
    """Where the paper's conclusions depend on staying elastic: its Fig. 2 rows against the
    elastic limit u₀ of the code's resistance (UIC 774-3)."""
    fig2 = roles["fig2"]
    ok = fig2[fig2["status"] == STATUS_OK]
    limit = float(ok["elastic_limit"].iloc[0])
    beyond = ok[ok["beyond_elastic_limit"]]
    largest = float(ok["u_total_max"].max())
    return {
        "claim": "the linear visco-elastic foundation describes the response (implicit in the "
                 "model)",
        "inputs": f"the Fig. 2 cases, {len(ok)} rows; u₀ = {limit * 1e3:g} mm (UIC 774-3)",
        "ours": f"{len(beyond)} of {len(ok)} rows beyond u₀; peak max|u| {largest * 1e3:.3g} mm "
                f"= {largest / limit:.2g}× u₀",
        "brief": f"{len(beyond)} of {len(ok)} rows beyond u₀ = {limit * 1e3:g} mm, up to "
                 f"{largest / limit:.2g}×",
        "verdict": "disagree" if len(beyond) else "agree",
        "why": "the code's ballast slips beyond 2 mm (plastic plateau 20/60 kN/m): where the "
               "Fig. 2 peaks exceed it, the linear answer is outside the model's range, and the "
               "conclusion that imperfections matter rests on displacements the track cannot "
               "carry elastically" if len(beyond) else
               "every Fig. 2 row stays within the elastic range",
    }


def bilinear_claim(config: dict, roles: dict[str, pd.DataFrame]) -> dict:
    """The significance conclusion once more on the code's bilinear track: the peak of the
    loaded/unloaded cases with and without slip (the ``bilinear`` study: the nonlinear
    solver's periodic state, or its passages)."""
    from longtrack.report.resistance import bilinear_peak_records

    table = bilinear_peak_records(roles)
    if not len(table):
        return {"claim": "the effect of imperfections is significant (section 6), on the "
                         "code's bilinear track",
                "inputs": "no ok rows in the bilinear study",
                "ours": "—", "brief": "—", "verdict": "undetermined",
                "why": "nothing to compare"}
    departure = table["ratio"].sub(1).abs()
    worst = table.loc[departure.idxmax()]
    bilinear = roles["bilinear"]
    ok_rows = int(bilinear["status"].eq(STATUS_OK).sum())
    changed = abs(float(worst["ratio"]) - 1) > UNCHANGED
    kept = [str(load) for load, group in table.groupby("load", sort=False)
            if departure[group.index].max() <= UNCHANGED]
    per_load = "; ".join(
        f"{load}: ×{row['ratio']:.3g} ({row['bilinear_peak'] * 1e3:.3g} mm)"
        for load, row in ((load, table.loc[group.index[departure[group.index].argmax()]])
                          for load, group in table.groupby("load", sort=False)))
    return {
        "claim": "the effect of imperfections is significant (section 6), on the code's "
                 "bilinear track",
        "inputs": f"the bilinear study, {len(bilinear)} cases ({ok_rows} ok), load "
                  f"{worst['load']}, L_s {worst['Ls_min']:.2f}–{worst['Ls_max']:.2f} m, "
                  f"c = {worst['c']:.0f} N·s/m²; against the same cases on the linear "
                  "track",
        "ours": f"peak max|u| {worst['bilinear_peak'] * 1e3:.3g} mm against the linear "
                f"{worst['linear_peak'] * 1e3:.3g} mm (×{worst['ratio']:.3g});"
                f" residual creep up to {worst['residual_creep'] * 1e3:.3g} mm; by load, "
                f"the largest change: {per_load}",
        "brief": f"peak ×{worst['ratio']:.3g} ({worst['bilinear_peak'] * 1e3:.3g} mm against "
                 f"{worst['linear_peak'] * 1e3:.3g} mm)",
        "verdict": "disagree" if changed else "agree",
        "why": "beyond u₀ the ballast slips at every cycle of the varying load: the peak is "
               "no longer the linear one, and the slip stays in the track behind the train"
               + (f"; under the {' and '.join(kept)} load the peaks stay within 10 % of the "
                  "linear ones (the track stays elastic)" if kept else "")
               if changed else "the peak stays within 10 % of the linear one: the cases stay "
               "(nearly) elastic, so the linear conclusion survives the code's resistance",
    }


@dataclass(frozen=True)
class Claim:
    """A claim check and the roles it needs (:mod:`longtrack.studies.roles`)."""

    check: Callable[[dict, dict], dict]
    roles: tuple[str, ...]


#: The claims, in the report's order.
CLAIMS: tuple[Claim, ...] = (
    Claim(critical_speed_claim, ()),
    Claim(dynamic_factor_claim, ("critical_speed",)),
    Claim(response_extent_claim, ("fig1", "response_extent")),
    Claim(fig2_peak_claim, ("fig2",)),
    Claim(significance_claim, ("fig2",)),
    Claim(phased_significance_claim, ("fig2", "axles_phased")),
    Claim(wheel_track_significance_claim, ("fig2", "fig2_wheel_track")),
    Claim(random_profile_claim, ("fig2", "rms")),
    Claim(wheel_track_random_profile_claim, ("fig2", "rms_wheel_track")),
    Claim(elastic_claim, ("fig2",)),
    Claim(bilinear_claim, ("bilinear", "linear_twin")),
    Claim(layer_claim, ("fig2", "fig2_two_layer")),
)


def claims(config: dict, roles: dict[str, pd.DataFrame]) -> list[dict]:
    """Every claim whose roles are bound: each a dict with claim, inputs, ours, verdict, why.

    *config* is a completed config (:func:`longtrack.studies.config.complete_config`); *roles* maps
    role → the summary table of the study bound to it (:func:`longtrack.studies.roles.bind_roles`).
    """
    from longtrack.report.random_profiles import by_load_law

    roles = by_load_law(roles)
    return [claim.check(config, roles) for claim in CLAIMS
            if all(role in roles for role in claim.roles)]
