"""The report's experiments: the computations beyond the parameter studies that the report's
tables and claims need, each a table that a rule makes (``results/experiments/<name>.parquet``),
so that the report itself only reads.

:data:`EXPERIMENTS` is the one table of them: what each computes, from which studies (by role)
and which config sections, with the units of its columns (SI).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass

import numpy as np
import pandas as pd

from longtrack.api import summarise_cases
from longtrack.core.cases import Cases
from longtrack.core.load_laws import track_from_config, vehicle_from_config
from longtrack.core.paper_statements import (
    PAPER_DAMPING,
    PAPER_DAMPING_RANGE,
    PAPER_PEAK_LS,
    PAPER_SPEED_KMH,
    PAPER_STIFFNESS,
)
from longtrack.core.registry import Registry
from longtrack.core.resistance import CODE_LOAD_CASES, CODE_RESISTANCE, code_check
from longtrack.core.statuses import STATUS_OK
from longtrack.core.units import KMH_PER_M_S
from longtrack.core.wheel_track import (
    contact_receptance,
    rail_receptance,
    wheel_force,
    wheel_receptance,
)
from longtrack.loads.shapes import UniformLoad
from longtrack.solvers.closed import summarise_closed
from longtrack.solvers.options import NonlinearOptions
from longtrack.studies.bridge_profiles import PROFILE_UNITS, bridge_profiles
from longtrack.studies.cancellation import MAP_LENGTH, cancellation_axes, study_cancellation
from longtrack.studies.convergence import discretisation_errors, fig2_cases
from longtrack.studies.fig2_bilinear import fig2_on_bilinear
from longtrack.studies.grid import cases_from_frame, solve_row
from longtrack.studies.settings import study_load, study_settings

__all__ = ["Experiment", "EXPERIMENTS", "made_experiments", "reference_mass",
           "response_extent"]


def reference_mass(config: Mapping) -> tuple[str, float]:
    """The mass variant the code's load cases use: the heaviest of the config's
    ``mass_variants_kg_m`` (rails and sleepers in the paper), as (name, m [kg/m])."""
    name = max(config["mass_variants_kg_m"], key=lambda key: config["mass_variants_kg_m"][key])
    return name, float(config["mass_variants_kg_m"][name])


def code_load_cases(config: Mapping, tables: Mapping[str, pd.DataFrame]) -> pd.DataFrame:
    """The code's longitudinal load cases (EN 1991-2 §6.5.3, no dynamic factor) on plain track,
    steady closed form at the paper's speed: on the paper's uniform k and on the code's
    loaded/unloaded track (UIC 774-3 slopes: 20 and 60 kN/m over u₀), for the config's
    :func:`reference_mass`.  SI columns: the largest displacement [m] and rail force [N], the
    stress utilisation [–], and whether max|u| exceeds u₀."""
    track, train = config["track"], config["train"]
    limit = float(config["resistance"]["elastic_limit_m"])
    area = float(track["A_m2"])
    unloaded = CODE_RESISTANCE["ballast_unloaded"]
    loaded = CODE_RESISTANCE["ballast_loaded"]
    foundations = {
        f"paper: uniform k = {PAPER_STIFFNESS / 1e3:.0f} kN/m²": (PAPER_STIFFNESS,
                                                                  PAPER_STIFFNESS),
        f"code: k = {unloaded.stiffness / 1e3:.0f}, k_L = {loaded.stiffness / 1e3:.0f} kN/m²":
            (unloaded.stiffness, loaded.stiffness),
    }
    rows = []
    for case in CODE_LOAD_CASES.values():
        length = case.loaded_length(float(train["length_m"]))
        for label, (stiffness, loaded_stiffness) in foundations.items():
            cases = Cases(speed=PAPER_SPEED_KMH / KMH_PER_M_S, youngs_modulus=track["E_Pa"],
                          rail_area=area, mass_per_length=reference_mass(config)[1],
                          foundation_stiffness=stiffness, foundation_damping=PAPER_DAMPING,
                          half_length=length / 2, theta0=case.load, dtheta=0.0, omega=0.0,
                          loaded_stiffness=loaded_stiffness)
            summary = summarise_closed(cases, UniformLoad())
            checks = code_check(**{name: float(summary[name][0]) for name in (
                "u_total_max", "N_total_max", "N_compression_max", "N_tension_max")},
                area=area, elastic_limit=limit)
            rows.append({
                "load_case": case.description, "loaded_length": length, "track": label,
                "u_total_max": float(summary["u_total_max"][0]),
                "N_total_max": float(summary["N_total_max"][0]),
                **{name: checks[name] for name in ("stress_utilisation",
                                                   "beyond_elastic_limit")},
            })
    return pd.DataFrame(rows)


#: The bilinear tracks of the code's load cases: (resistance outside the train, under it).
BILINEAR_TRACKS = (("ballast_unloaded", "ballast_loaded"),
                   ("ballast_unloaded_moderate", "ballast_loaded"),
                   ("ballast_unloaded", "ballast_unloaded"),
                   ("frozen_or_slab_unloaded", "frozen_or_slab_loaded"))


def code_load_cases_bilinear(config: Mapping, tables: Mapping[str, pd.DataFrame]
                             ) -> pd.DataFrame:
    """The code's load cases on the code's bilinear ballast (UIC 774-3: u₀ = 2 mm; 20 or 12 kN/m
    unloaded outside the train, 60 kN/m loaded under it, or the unloaded value under it too, as
    for track whose resistance the train does not raise) and on frozen ballast or slab track
    (u₀ = 0.5 mm, 40 / 60 kN/m), moving-frame steady state at the paper's speed and damping:
    the largest displacement [m] and rail force [N], the stress utilisation, and the residual
    creep [m] the passage leaves behind."""
    # Imported here, as the passages' march in fig2_bilinear: the Snakefile reads this module's
    # registry at every start, and SciPy's linalg loads only in the job that builds the table.
    from longtrack.solvers.bilinear import bilinear_steady_state

    track, train = config["track"], config["train"]
    area = float(track["A_m2"])
    rows = []
    for case in CODE_LOAD_CASES.values():
        length = case.loaded_length(float(train["length_m"]))
        for name, under in BILINEAR_TRACKS:
            unloaded, loaded = CODE_RESISTANCE[name], CODE_RESISTANCE[under]
            state = bilinear_steady_state(
                axial_stiffness=float(track["E_Pa"]) * area, mass=reference_mass(config)[1],
                speed=PAPER_SPEED_KMH / KMH_PER_M_S, damping=PAPER_DAMPING, half_length=length / 2,
                load=case.load, unloaded=unloaded, loaded=loaded, step=0.5)
            force = state.rail_force
            checks = code_check(u_total_max=float(np.max(np.abs(state.displacement))),
                                N_total_max=float(np.max(np.abs(force))),
                                N_compression_max=max(float(-np.min(force)), 0.0),
                                N_tension_max=max(float(np.max(force)), 0.0), area=area,
                                elastic_limit=unloaded.elastic_limit)
            rows.append({
                "load_case": case.description,
                "track": name.removesuffix("_unloaded").replace("_", " "),
                "r_max": unloaded.plastic_resistance,
                "r_max_loaded": loaded.plastic_resistance,
                "elastic_limit": unloaded.elastic_limit,
                "u_total_max": float(np.max(np.abs(state.displacement))),
                "N_total_max": float(np.max(np.abs(force))),
                "stress_utilisation": checks["stress_utilisation"],
                "residual_creep": state.residual_creep,
                "status": state.status,
            })
    return pd.DataFrame(rows)


def response_extent(row, fraction: float = 0.01, part: str = "total") -> float:
    """Distance [m] beyond the train's ends within which the response exceeds *fraction* of its
    peak (the larger of the two sides), from the closed form out to 5 km: the outermost points
    of a 0.1 m grid above the level bracket each side's crossing, which is then interpolated on
    1001 points across its bracket (to ~10⁻⁹ m), so that the extent is a smooth function of the
    case, not a grid point."""
    def magnitude(xi):
        solution = solve_row(row, xi=xi)
        return (np.abs(solution.u_static) if part == "static"
                else np.abs(solution.u_static) + np.abs(solution.u_dynamic))

    xi = np.linspace(-5000.0, 5000.0, 100001)
    peak = solve_row(row, xi=xi[:1])
    level = fraction * (peak.u_static_max if part == "static" else peak.u_total_max)
    above = np.flatnonzero(magnitude(xi) >= level)
    outermost = (above[-1], above[0])
    fine = np.concatenate([np.linspace(xi[index], xi[index] + side * (xi[1] - xi[0]), 1001)
                           for index, side in zip(outermost, (1, -1), strict=True)])
    ahead, behind = (_falling_crossing(points, values, level) for points, values in
                     zip(np.split(fine, 2), np.split(magnitude(fine), 2), strict=True))
    return float(max(ahead, -behind) - row["train_length"] / 2)


def _falling_crossing(points: np.ndarray, values: np.ndarray, level: float) -> float:
    """Where *values*, falling along *points* (away from the train), cross *level*."""
    if np.any(np.diff(values) > 0):
        raise RuntimeError("the response does not fall monotonically across the bracket of its "
                           f"{level:g} m level; refine the extent's grid")
    return float(np.interp(-level, -values, points))


def response_extents(config: Mapping, tables: Mapping[str, pd.DataFrame]) -> pd.DataFrame:
    """How far from the train the response reaches (1 % of its peak): the Fig. 1 case's
    constant part, its total at its own c and at the paper's heaviest c, and, where a Fig. 2
    study is bound, its cases at the paper's reported peak L_s (first mass variant)."""
    row = tables["fig1"].iloc[0]
    heavy = PAPER_DAMPING_RANGE[1]
    rows = [("static", "constant part", response_extent(row, part="static")),
            ("total", f"Fig. 1 case, c = {row['c']:.0f}", response_extent(row)),
            ("total", f"Fig. 1 case, c = {heavy:.0f}",
             response_extent({**row.to_dict(), "c": heavy}))]
    if "fig2" in tables:
        fig2 = tables["fig2"]
        at_peak = fig2[np.isclose(fig2["Ls"], PAPER_PEAK_LS)
                       & (fig2["mass_variant"] == fig2["mass_variant"].iloc[0])]
        rows += [("total", f"Fig. 2 case, L_s = {PAPER_PEAK_LS} m, c = {case['c']:.0f}",
                  response_extent(case)) for _, case in at_peak.iterrows()]
    return pd.DataFrame(rows, columns=["part", "case", "extent"])


def linear_twin(config: Mapping, tables: Mapping[str, pd.DataFrame]) -> pd.DataFrame:
    """The cases of the study bound to ``bilinear`` on the linear track (the closed form, with
    the study's k_L under the train): case_id, u_total_max [m], status."""
    name = config["roles"]["bilinear"]
    settings = study_settings(config, name)
    frame = tables["bilinear"]
    out = []
    for model, group in frame.groupby("load", sort=False):
        linear = summarise_cases(cases_from_frame(group), "closed",
                                 load=study_load(settings, model))
        out.append(pd.DataFrame({"case_id": group["case_id"].to_numpy(),
                                 "u_total_max": np.asarray(linear["u_total_max"], dtype=float),
                                 "status": np.asarray(linear["status"]).astype(str)}))
    return pd.concat(out, ignore_index=True)


#: The passage beside the periodic state (``bilinear_passages``): travel and grid [m].
PASSAGE_TRAVEL_M, PASSAGE_DX_M = 1000.0, 1.0


def bilinear_passages(config: Mapping, tables: Mapping[str, pd.DataFrame]) -> pd.DataFrame:
    """The largest ok row of each load of the study bound to ``bilinear`` among those where the
    track slips (residual creep > 0: where a passage builds up to its state over hundreds of
    load periods; its periodic state, the nonlinear solver's default) beside a passage of the
    train in the time domain over :data:`PASSAGE_TRAVEL_M` on a :data:`PASSAGE_DX_M` grid (and
    1.5, 2 times it): case_id, load, Ls [m], c [N·s/m²], then u_total_max [m], N_total_max
    [N], residual_creep [m] and error_estimate [–] (the largest of the row's estimates) of
    each, ``_periodic`` and ``_passage``, the passage's status, travel [m] and dx [m]."""
    settings = study_settings(config, config["roles"]["bilinear"])
    frame = tables["bilinear"]
    ok = frame[(frame["status"] == STATUS_OK) & (frame["residual_creep"] > 0)]
    options = NonlinearOptions(nonlinear_method="time_domain", travel=PASSAGE_TRAVEL_M,
                               grid_spacing=PASSAGE_DX_M, error_bound=settings["error_bound"])
    rows = []
    for model, group in ok.groupby("load", sort=False):
        row = group.loc[group["u_total_max"].idxmax()]
        passage = summarise_cases(cases_from_frame(group.loc[[row.name]]), "nonlinear",
                                  load=study_load(settings, model), options=options)
        estimates = ("error_estimate", "force_error_estimate", "creep_error_estimate")
        rows.append({"case_id": row["case_id"], "load": model, "Ls": row["Ls"], "c": row["c"],
                     **{f"{name}_periodic": float(row[name]) for name in (
                         "u_total_max", "N_total_max", "residual_creep")},
                     "error_estimate_periodic": float(max(row[name] for name in estimates)),
                     **{f"{name}_passage": float(passage[name][0]) for name in (
                         "u_total_max", "N_total_max", "residual_creep")},
                     "error_estimate_passage": float(max(passage[name][0]
                                                         for name in estimates)),
                     "status_passage": str(passage["status"][0]),
                     "travel_passage": PASSAGE_TRAVEL_M, "dx_passage": PASSAGE_DX_M})
    return pd.DataFrame(rows)


def wheel_track_receptances(config: Mapping, tables: Mapping[str, pd.DataFrame]
                            ) -> pd.DataFrame:
    """The wheel–track law over frequency, 1 Hz – 1 kHz (300 points, logarithmic): the force
    per unit imperfection |F|/s₀ [N/m] of one wheel and the magnitudes of its three
    receptances |α_W|, |α_C|, |α_R| [m/N], for the config's ``vehicle:`` and
    ``track_vertical:``, of a standing wheel (v = 0: the receptances of the frequency alone;
    the studies' rows take the rolling wheel's)."""
    vehicle = vehicle_from_config(config["vehicle"])
    track = track_from_config(config["track_vertical"])
    frequency = np.geomspace(1.0, 1000.0, 300)
    omega = 2 * np.pi * frequency
    return pd.DataFrame({
        "frequency": frequency,
        "force_per_amplitude": np.abs(wheel_force(1.0, omega, vehicle, track, speed=0.0)),
        "receptance_wheel": np.abs(wheel_receptance(omega, vehicle)),
        "receptance_contact": np.full(len(omega), contact_receptance(vehicle)),
        "receptance_rail": np.abs(rail_receptance(omega, track))})


@dataclass(frozen=True)
class Experiment:
    """An experiment of the report.

    Attributes
    ----------
    build : callable
        build(config, tables) → DataFrame; *config* holds the sections it reads, the studies of
        its roles and ``roles`` (role → study); *tables* the summaries of those roles.
    units : mapping
        Column → unit (SI) of its table.
    roles : tuple of str
        The roles whose summaries it needs (it is made only when they are bound).
    optional_roles : tuple of str
        Roles it reads when bound.
    sections : tuple of str
        The config sections it reads.
    priority : int
        Its job's priority (the longest first, so that no long job starts last).
    mem_mb, runtime_min : int
        Its job's memory [MB] and time [min] on a cluster.
    """

    build: Callable[[Mapping, Mapping[str, pd.DataFrame]], pd.DataFrame]
    units: Mapping[str, str]
    roles: tuple[str, ...] = ()
    optional_roles: tuple[str, ...] = ()
    sections: tuple[str, ...] = ("track", "train", "mass_variants_kg_m", "resistance")
    priority: int = 5
    mem_mb: int = 1000
    runtime_min: int = 10


def _fig2_study(config: Mapping) -> dict:
    """The settings of the study bound to the role fig2 (an experiment's *config*)."""
    return study_settings(config, config["roles"]["fig2"])


def _convergence(config, tables) -> pd.DataFrame:
    """The error of the paper's discretisation against λ and n (config ``convergence``) at the
    Fig. 2 peak L_s."""
    section = config["convergence"]
    return discretisation_errors(*fig2_cases(_fig2_study(config)), section["periods_m"],
                                 section["modes"])


def _cancellation(config, tables) -> pd.DataFrame:
    """How much of the varying part survives each axle's own phase, over the bogie geometry
    in imperfection lengths (config ``cancellation``; the Fig. 2 study's lightest damping,
    L_s = MAP_LENGTH)."""
    return study_cancellation(_fig2_study(config), MAP_LENGTH,
                              *cancellation_axes(config["cancellation"]))


def _fig2_bilinear(config, tables) -> pd.DataFrame:
    """The Fig. 2 peak cases on the bilinear track: periodic state and passages after each
    travel of config ``fig2_bilinear``."""
    section = config["fig2_bilinear"]
    return fig2_on_bilinear(tables["fig2"], section["travel_m"],
                            float(config["resistance"]["elastic_limit_m"]), section["dx_m"],
                            section["phases"])


EXPERIMENTS: Registry[Experiment] = Registry("experiment", {
    "code_load_cases": Experiment(code_load_cases, {
        "load_case": "-", "loaded_length": "m", "track": "-", "u_total_max": "m",
        "N_total_max": "N", "stress_utilisation": "-", "beyond_elastic_limit": "-"}),
    "code_load_cases_bilinear": Experiment(code_load_cases_bilinear, {
        "load_case": "-", "track": "-", "r_max": "N/m", "r_max_loaded": "N/m",
        "elastic_limit": "m", "u_total_max": "m", "N_total_max": "N",
        "stress_utilisation": "-", "residual_creep": "m", "status": "-"}),
    "response_extent": Experiment(response_extents, {"part": "-", "case": "-", "extent": "m"},
                                  roles=("fig1",), optional_roles=("fig2",), sections=()),
    "linear_twin": Experiment(linear_twin, {"case_id": "-", "u_total_max": "m", "status": "-"},
                              roles=("bilinear",)),
    "bilinear_passages": Experiment(bilinear_passages, {
        "case_id": "-", "load": "-", "Ls": "m", "c": "N*s/m^2",
        "u_total_max_periodic": "m", "N_total_max_periodic": "N", "residual_creep_periodic": "m",
        "error_estimate_periodic": "relative", "u_total_max_passage": "m",
        "N_total_max_passage": "N", "residual_creep_passage": "m",
        "error_estimate_passage": "relative", "status_passage": "-", "travel_passage": "m",
        "dx_passage": "m"}, roles=("bilinear",)),
    "wheel_track_receptances": Experiment(wheel_track_receptances, {
        "frequency": "Hz", "force_per_amplitude": "N/m", "receptance_wheel": "m/N",
        "receptance_contact": "m/N", "receptance_rail": "m/N"},
        roles=("fig2_wheel_track",), sections=("vehicle", "track_vertical")),
    "convergence": Experiment(_convergence, {"period": "m", "error": "relative",
                                             "estimate": "relative"},
                              roles=("fig2",), sections=("convergence",), mem_mb=2000,
                              runtime_min=15),
    "cancellation": Experiment(_cancellation, {
        "wheelbase": "m", "pivot_spacing": "m", "ratio": "-", "k": "N/m^2", "c": "N*s/m^2",
        "m": "kg/m", "Ls": "m", "speed_kmh": "km/h"}, roles=("fig2",),
        sections=("cancellation",)),
    # The longest job of the report (its passages): started as soon as it can.
    "fig2_bilinear": Experiment(_fig2_bilinear, {
        "mass_variant": "-", "m": "kg/m", "c": "N*s/m^2", "Ls": "m", "travel": "m",
        "r_max": "N/m", "elastic_limit": "m", "u_total_max_linear": "m", "u_total_max": "m",
        "N_total_max": "N", "residual_creep": "m", "steps": "-", "u_total_max_periodic": "m",
        "N_total_max_periodic": "N", "residual_creep_periodic": "m",
        "periodic_error_estimate": "relative", "periodic_status": "-"},
        roles=("fig2",), sections=("fig2_bilinear", "resistance"), priority=10,
        runtime_min=30),
    "bridge_profiles": Experiment(bridge_profiles, PROFILE_UNITS, roles=("track_bridge",),
                                  sections=()),
})


def made_experiments(roles: Mapping[str, str]) -> list[str]:
    """The experiments whose required roles are all bound, in registry order."""
    return [name for name, experiment in EXPERIMENTS.items()
            if all(role in roles for role in experiment.roles)]
