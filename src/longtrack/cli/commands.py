"""``longtrack rms``, ``longtrack wheel-force`` and ``longtrack critical-speed``."""

from __future__ import annotations

import sys

import numpy as np

from longtrack.cli.output import no_answer, print_json, print_table, strict
from longtrack.cli.solve import check_vertical_options, law_settings, single_case
from longtrack.core.load_laws import (
    DEFAULT_LOAD_LAW,
    LOAD_LAWS,
    static_axle_load,
    track_from_config,
    vehicle_from_config,
)
from longtrack.core.model import (
    MASS_VARIANTS,
    PAPER_TRACK,
    critical_speed,
)
from longtrack.core.solution import MAX_TOLERANCE
from longtrack.core.statuses import (
    STATUS_CONTACT_LOSS,
    STATUS_EXIT_CODES,
    STATUS_OK,
    CaseStatusError,
)
from longtrack.core.units import KMH_PER_M_S, M_S_PER_KMH
from longtrack.core.wheel_track import (
    contact_receptance,
    moving_rail_receptance,
    rail_receptance,
    wheel_force,
    wheel_receptance,
)
from longtrack.irregularity.spectra import band
from longtrack.loads.models import LOADS, axle_load_names
from longtrack.studies.settings import train_axles

__all__ = ["rms_command", "critical_speed_command", "wheel_force_command"]


#: The RMS row's numbers (studies.irregularity.rms_rows) and the unit their JSON key ends in.
_RMS_KEYS = (("load_per_profile", "N_m2"), ("profile_rms", "m"), ("u_rms_max", "m"),
             ("xi_u_rms_max", "m"), ("N_rms_max", "N"), ("xi_N_rms_max", "m"),
             ("peak_factor", ""), ("u_peak", "m"), ("N_peak", "N"),
             ("quadrature_error_estimate", ""), ("search_error_estimate", ""),
             ("axle_force_rms", "N"), ("axle_force_error_estimate", ""))


def rms_command(args) -> int:
    # pandas: loaded only where a table is made
    from longtrack.studies.irregularity import rms_rows

    try:
        if not 0 < args.tol < MAX_TOLERANCE:
            raise ValueError(f"--tol must lie in (0, {MAX_TOLERANCE:g}), got {args.tol:g}")
        check_vertical_options(args)
        if len(args.short_wave_band) != 2:
            raise ValueError("--short-wave-band takes two wavelengths, SHORTEST,LONGEST [m]")
        if args.axle_positions is not None and args.load not in axle_load_names():
            raise ValueError(f"--axle-positions goes with --load "
                             f"{' or '.join(axle_load_names())}, not {args.load}")
        cases, _ = single_case(args, law=DEFAULT_LOAD_LAW)  # its Δθ is not read: the band's is
        wavelengths = band(args.band, args.short_wave_band)
        load = LOADS[args.load].build(float(cases.half_length[0]) * 2, args.axle_positions)
        load.validate(float(cases.half_length[0]))
        settings = law_settings(args, train_axles({
            "axle_positions_m": args.axle_positions,
            "train": {"length_m": float(cases.half_length[0]) * 2}}))
        settings["imperfection"]["contact_stiffness_N_m"] = args.contact_stiffness
        settings["vehicle"]["contact_stiffness_N_m"] = args.contact_stiffness
        settings["train"]["length_m"] = float(cases.half_length[0]) * 2
        [[row]] = rms_rows(cases, load, [LOAD_LAWS[args.load_law]], settings, [args.spectrum],
                           wavelengths, args.tol, args.peak_factor)
    except ValueError as error:
        print(f"longtrack rms: error: {error}", file=sys.stderr)
        return 2
    status = row["status"]
    out = {
        "spectrum": args.spectrum, "band": args.band,
        "band_m": [wavelengths.shortest, wavelengths.longest], "load": args.load,
        "axle_positions_m": None if load.axle_positions is None else list(load.axle_positions),
        "v_m_s": float(cases.speed[0]), "k_N_m2": float(cases.foundation_stiffness[0]),
        "c_Ns_m2": float(cases.foundation_damping[0]), "m_kg_m": float(cases.mass_per_length[0]),
        **{f"{name}_{unit}" if unit else name: float(row[name]) for name, unit in _RMS_KEYS},
        "load_law": args.load_law, "nodes": row["nodes"], "status": status,
    }
    if args.json:
        print_json(strict(out))
        return STATUS_EXIT_CODES[status]
    if status != STATUS_OK:
        return no_answer("rms", status, str(CaseStatusError(status)))
    rows = [
        ("spectrum", args.spectrum, ""), ("band", f"{args.band} {wavelengths.shortest:g}–"
                                                  f"{wavelengths.longest:g}", "m"),
        ("load", args.load, ""), ("speed v", f"{out['v_m_s'] * KMH_PER_M_S:.1f}", "km/h"),
        ("profile RMS σ_z", f"{out['profile_rms_m'] * 1e3:.4g}", "mm"),
        ("max RMS u", f"{out['u_rms_max_m'] * 1e3:.4g}", "mm"),
        ("  at ξ", f"{out['xi_u_rms_max_m']:.2f}", "m"),
        ("max RMS N", f"{out['N_rms_max_N'] / 1e3:.4g}", "kN"),
        (f"peak u ({args.peak_factor:g}σ)", f"{out['u_peak_m'] * 1e3:.4g}", "mm"),
        (f"peak N ({args.peak_factor:g}σ)", f"{out['N_peak_N'] / 1e3:.4g}", "kN"),
        ("error estimate, quadrature", f"{out['quadrature_error_estimate']:.1e}", "relative"),
        ("error estimate, ξ search", f"{out['search_error_estimate']:.1e}", "relative"),
        ("status", status, ""),
    ]
    print_table(rows)
    return 0


def critical_speed_command() -> int:
    ea = PAPER_TRACK.axial_stiffness
    print(f"EA = {ea:.4e} N (E = {PAPER_TRACK.youngs_modulus:g} Pa, "
          f"A = {PAPER_TRACK.rail_area:g} m²)")
    print(f"{'mass variant':<20}  {'m [kg/m]':>9}  {'v_cr [m/s]':>10}  {'v_cr [km/h]':>11}")
    for name, mass in MASS_VARIANTS.items():
        v = float(critical_speed(ea, mass))
        print(f"{name:<20}  {mass:>9.1f}  {v:>10.1f}  {v * KMH_PER_M_S:>11.0f}")
    return 0


def wheel_force_command(args) -> int:
    """The wheel–track law at one speed and L_s: the force, its receptances and Δθ."""
    try:
        axles = train_axles({"axle_positions_m": args.axle_positions,
                             "train": {"length_m": args.train_length}})
        settings = law_settings(args, axles)
    except ValueError as error:
        print(f"longtrack wheel-force: error: {error}", file=sys.stderr)
        return 2
    settings["train"]["length_m"] = args.train_length
    speed = args.speed_kmh * M_S_PER_KMH
    omega = 2 * np.pi * speed / args.Ls
    vehicle = vehicle_from_config(settings["vehicle"])
    track = track_from_config(settings["track_vertical"])
    amplitude = settings["imperfection"]["amplitude_m"]
    force = abs(complex(wheel_force(amplitude, omega, vehicle, track, speed=speed)))
    dtheta, lost = LOAD_LAWS["wheel_track"].varying_load(np.array([omega]), np.array([speed]),
                                                         settings)
    axle_load = static_axle_load(settings)

    def pair(value):
        value = complex(value)
        return [value.real, value.imag]

    result = {"frequency_Hz": omega / (2 * np.pi), "omega_rad_s": omega, "s0_m": amplitude,
              "wheel_force_amplitude_N": force, "axle_force_amplitude_N": 2 * force,
              "static_axle_load_N": axle_load, "axles": axles,
              "dtheta_N_m": float(dtheta[0]), "contact_loss": bool(lost[0]),
              "receptance_wheel_m_N": pair(wheel_receptance(omega, vehicle)),
              "receptance_contact_m_N": pair(contact_receptance(vehicle)),
              "receptance_rail_m_N": pair(moving_rail_receptance(omega, speed, track)),
              "receptance_rail_standing_m_N": pair(rail_receptance(omega, track))}
    if args.json:
        print_json(result)
    else:
        print_table((
            ("frequency f = v/L_s", f"{result['frequency_Hz']:.2f}", "Hz"),
            ("wheel force amplitude |F|", f"{force / 1e3:.4f}", "kN"),
            ("axle force 2|F|", f"{2 * force / 1e3:.4f}", "kN"),
            ("static axle load", f"{axle_load / 1e3:.2f}", "kN"),
            ("Δθ over the train", f"{result['dtheta_N_m']:.3f}", "N/m"),
            ("contact loss", str(result["contact_loss"]), "")))
    return STATUS_EXIT_CODES[STATUS_CONTACT_LOSS] if result["contact_loss"] else 0
