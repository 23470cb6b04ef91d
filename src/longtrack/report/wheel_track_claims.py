"""The paper's conclusion re-judged with the varying load a real wheel on a real track makes
(the wheel–track law): at the Fig. 2 conditions and over speed × L_s, and for random vertical
profiles.  Each function as in :mod:`longtrack.report.claims`, which lists them."""

from __future__ import annotations

import numpy as np
import pandas as pd

from longtrack.core.load_laws import static_axle_load
from longtrack.core.statuses import STATUS_CONTACT_LOSS
from longtrack.report.analysis import (
    contact_loss_amplitude,
    fig2_peak_records,
    significance_amplitude,
)
from longtrack.report.random_profiles import rms_summary
from longtrack.report.verdicts import SIGNIFICANT
from longtrack.studies.roles import bind_roles
from longtrack.studies.settings import study_settings

__all__ = ["wheel_track_significance_claim", "wheel_track_random_profile_claim"]


def wheel_track_significance_claim(config: dict, roles: dict[str, pd.DataFrame]) -> dict:
    """The same conclusion with the varying load a real wheel on a real track makes (the
    wheel–track law) instead of eq. (3): the varying part against the constant one where the
    paper's Fig. 2 peaks, and where over speed × L_s it still adds more than SIGNIFICANT."""
    paper, wheel = roles["fig2"], roles["fig2_wheel_track"]
    peaks = fig2_peak_records(paper)
    keys = ["mass_variant", "c"]
    ratios = []
    for row in peaks[np.isfinite(peaks["peak_Ls"])].itertuples():
        same = wheel[(wheel["mass_variant"] == row.mass_variant) & (wheel["c"] == row.c)]
        nearest = same.loc[(same["Ls"] - row.peak_Ls).abs().idxmin()]
        ratios.append(nearest["u_dyn_amp_max"] / nearest["u_static_max"])
    ratios = pd.Series(ratios, dtype=float)
    paper_ratio = (paper.groupby(keys)["u_dyn_amp_max"].max()
                   / paper.groupby(keys)["u_static_max"].first())
    worst = float((wheel["u_total_max"] / wheel["u_static_max"]).max())
    ours = (f"max|U|/max|u₀| where the paper's Fig. 2 peaks: "
            f"{ratios.min():.2g}–{ratios.max():.2g} (paper's law: "
            f"{paper_ratio.min():.2g}–{paper_ratio.max():.2g}); peak max|u| "
            f"{worst:.3f}× the constant part")
    grid = roles.get("map_wheel_track")
    if grid is not None:
        settings = study_settings(config, bind_roles(config)["map_wheel_track"])
        law = {"mu_v": settings["imperfection"]["mu_v"], "axles": settings["vehicle"]["axles"],
               "train_length_m": settings["train"]["length_m"],
               "static_axle_load_N": static_axle_load(settings)}
        s0 = settings["imperfection"]["amplitude_m"]
        needed = significance_amplitude(grid, s0, SIGNIFICANT)
        first_lost = int((contact_loss_amplitude(grid, s0, law) < needed).sum())
        best = grid.loc[needed.idxmin()]
        ours += (f"; over {grid['speed_kmh'].min():.0f}–{grid['speed_kmh'].max():.0f} km/h × "
                 f"L_s {grid['Ls'].min():g}–{grid['Ls'].max():g} m, max|U| reaches "
                 f"{SIGNIFICANT:.0%} of max|u₀| only from s₀ = {needed.min() * 1e3:.2g} mm "
                 f"(at {best['speed_kmh']:.0f} km/h, L_s = {best['Ls']:g} m); the wheel "
                 f"loses contact first in {first_lost} of {len(grid)} cells")
    amplitude = study_settings(config, bind_roles(config)["fig2_wheel_track"])[
        "imperfection"]["amplitude_m"]
    return {
        "claim": "effect of imperfections significant — with the varying load a real wheel "
                 "on a real track makes (beyond the paper)",
        "inputs": f"the Fig. 2 cases, s₀ = {amplitude * 1e6:g} µm, wheel–track law (typical "
                  "vehicle and track)",
        "ours": ours,
        "brief": f"max|U|/max|u₀| {ratios.min():.2g}–{ratios.max():.2g} (paper's law "
                 f"{paper_ratio.min():.2g}–{paper_ratio.max():.2g})",
        "verdict": "agree" if worst > 1 + SIGNIFICANT else "disagree",
        "why": "at 14–56 Hz a wheel follows a 10 µm imperfection almost freely: the force it "
               "makes is set by its unsprung mass (M_w·ω²·s₀, hundreds of newtons), not the "
               "contact spring's 2·s₀·k_c, and eq. (3) takes a force per axle as a force per "
               "metre of train; only near the wheel–track resonance or with large amplitudes "
               "does the varying part approach the constant one",
    }


def wheel_track_random_profile_claim(config: dict, roles: dict[str, pd.DataFrame]) -> dict:
    """The random profiles' conclusion under the wheel–track law: the irregularity study's
    wheel_track rows (role ``rms_wheel_track``: the ``rms`` study's rows under that law)."""
    table = roles["rms_wheel_track"]
    summary = rms_summary(table)
    constant = float(roles["fig2"]["u_static_max"].max())
    lost = int((table["status"] == STATUS_CONTACT_LOSS).sum())
    above = int((table["u_peak"] > SIGNIFICANT * constant).sum())
    peaks = [values["u_peak"] for values in summary["by_band"].values()]
    by_band = "; ".join(f"{band} {values['u_peak'][0] * 1e3:.2g}–{values['u_peak'][1] * 1e3:.2g}"
                        " mm" for band, values in summary["by_band"].items())
    return {
        "claim": "effect of imperfections significant — for random track irregularity, with "
                 "the varying load a real wheel makes (beyond the paper)",
        "inputs": f"{table['spectrum'].nunique()} spectra, bands "
                  f"{', '.join(table['band'].unique())}, {summary['speeds_kmh'][0]:.0f}–"
                  f"{summary['speeds_kmh'][1]:.0f} km/h, wheel–track law (typical vehicle and "
                  "track)",
        "ours": f"{summary['peak_factor']:g}σ displacement {by_band} against the constant "
                f"part's {constant * 1e3:.3g} mm, above {SIGNIFICANT:.0%} of it in {above} of "
                f"{len(table)} rows; the wheel loses contact (3σ axle force above the static "
                f"axle load) in {lost}",
        "brief": f"{summary['peak_factor']:g}σ u {min(low for low, _ in peaks) * 1e3:.2g}–"
                 f"{max(high for _, high in peaks) * 1e3:.2g} mm, max|u₀| "
                 f"{constant * 1e3:.3g} mm",
        "verdict": ("agree" if float(table["u_peak"].median()) > SIGNIFICANT * constant
                    else "disagree"),
        "why": "the suspension filters the long waves and the wheel's inertia sets the force "
               "at short ones: the varying load is orders of magnitude below eq. (3)'s; the "
               f"verdict is the typical (median) row's, {SIGNIFICANT:.0%} of the constant part "
               "the threshold, and where a profile is rough enough for it to matter the wheel "
               "often loses contact first",
    }
