"""Command line: ``longtrack solve``, ``longtrack rms``, ``longtrack wheel-force`` and
``longtrack critical-speed``.

Options take engineering units where named so (``--speed-kmh``); everything else is SI.
"""

from __future__ import annotations

import argparse
import contextlib
import io
import json
import math
import sys
import warnings
from functools import partial

import numpy as np

from longtrack import __version__
from longtrack.api import SOLVERS, solve_case, solvers_taking, summarise_cases
from longtrack.core.foundations import FOUNDATIONS, with_loaded_stretch
from longtrack.core.load_laws import (
    DEFAULT_LOAD_LAW,
    LOAD_LAWS,
    TRACK_VERTICAL_KEYS,
    VEHICLE_KEYS,
    static_axle_load,
    track_from_config,
    vehicle_from_config,
)
from longtrack.core.model import (
    MASS_VARIANTS,
    PAPER_IMPERFECTION,
    PAPER_TRACK,
    critical_speed,
)
from longtrack.core.parameters import PARAMETERS, cases_from_columns, complete_columns
from longtrack.core.resistance import code_check
from longtrack.core.solution import MAX_TOLERANCE, SUMMARY_FIELDS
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
from longtrack.irregularity.rms import DEFAULT_PEAK_FACTOR
from longtrack.irregularity.spectra import BANDS, SPECTRA, band
from longtrack.loads.models import LOADS, axle_load_names
from longtrack.solvers.base import PAPER_DISCRETISATION
from longtrack.solvers.nonlinear import track_resistances, travel_problem, varies
from longtrack.solvers.options import NONLINEAR_METHODS, PERIODIC_PHASES, NonlinearOptions
from longtrack.studies.config import paper_config
from longtrack.studies.settings import train_axles

__all__ = ["main", "build_parser"]


class _Parser(argparse.ArgumentParser):
    def error(self, message):  # one line, exit code 2
        self.exit(2, f"{self.prog}: error: {message}\n")


def _number(sign: str):
    """An argparse type: a finite number of *sign* ('positive': > 0, 'nonnegative': ≥ 0,
    'any'; a parameter's :attr:`~longtrack.core.parameters.Parameter.allowed_sign`)."""
    relation = {"positive": " > 0", "nonnegative": " >= 0", "any": ""}[sign]

    def parse(text: str) -> float:
        try:
            value = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
        if not math.isfinite(value) or (sign == "positive" and value <= 0) or (
                sign == "nonnegative" and value < 0):
            raise argparse.ArgumentTypeError(
                f"must be a finite number{relation}, got {text!r}")
        return value

    return parse


def _positions(text: str) -> tuple[float, ...]:
    """An argparse type: comma-separated finite axle positions [m]."""
    try:
        values = tuple(float(part) for part in text.split(","))
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"expected numbers separated by commas, got {text!r}") from None
    if not all(math.isfinite(value) for value in values):
        raise argparse.ArgumentTypeError(f"positions must be finite, got {text!r}")
    return values


#: Parameters of one RMS case (the imperfection's L_s and Δθ come from the band and eq. 3).
_RMS_PARAMETERS = {"speed_kmh", "k", "c", "m", "E", "A", "train_length"}



#: The summary's keys in the JSON of ``solve``: (name, unit suffix).
_SUMMARY_KEYS = tuple((name, unit) for name, (unit, _) in SUMMARY_FIELDS.items())


def _strict(value):
    """*value* with every non-finite float made None (JSON has no NaN or Infinity)."""
    if isinstance(value, dict):
        return {key: _strict(item) for key, item in value.items()}
    if isinstance(value, list | tuple):
        return [_strict(item) for item in value]
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


def _print_json(value) -> None:
    """One strict JSON object on standard output: unknown numbers are null."""
    print(json.dumps(_strict(value), indent=2, allow_nan=False))


def _no_answer(command: str, status: str, message: str) -> int:
    """One line on standard error naming the status and what to change; its exit code."""
    print(f"longtrack {command}: no answer (status {status!r}): {message}", file=sys.stderr)
    return STATUS_EXIT_CODES[status]


def _paper_defaults() -> dict:
    """Column → default value of every command-line parameter: the paper's section 5 case."""
    columns = complete_columns({parameter.column: np.array([parameter.default])
                                for parameter in PARAMETERS.values()
                                if parameter.default is not None}, paper_config())
    return {column: float(values[0]) for column, values in columns.items()}


#: The wheel–track law's options: (section, config key) → flag (SI, per wheel, pad or half
#: sleeper).
_WHEEL_TRACK_FLAGS = {
    **{("vehicle", key): "--" + field.replace("_", "-") for key, field in VEHICLE_KEYS.items()},
    **{("track_vertical", key): "--rail-EI" if field == "rail_bending_stiffness"
       else "--" + field.replace("_", "-") for key, field in TRACK_VERTICAL_KEYS.items()},
}


def _add_wheel_track_options(command, profile: bool = False) -> None:
    """--s0, --mu-v and the vehicle's and vertical track's values; for a random *profile*
    (``rms``, which has its own --mu-v and --contact-stiffness) the vehicle's and track's
    values but the contact stiffness."""
    defaults = paper_config()
    add = command.add_argument
    if not profile:
        add("--s0", type=_number("nonnegative"), default=None,
            help=f"imperfection amplitude s₀ per rail [m] ({PAPER_IMPERFECTION.amplitude:g})")
        add("--mu-v", dest="mu_v", type=_number("nonnegative"), default=None,
            help=f"μ_v, factor of the varying load [–] ({PAPER_IMPERFECTION.load_factor:g})")
    for (section, key), flag in _WHEEL_TRACK_FLAGS.items():
        if profile and flag == "--contact-stiffness":
            continue
        add(flag, dest=f"{section}.{key}", default=None,
            type=_number("nonnegative" if key.endswith("damping_Ns_m") else "positive"),
            help=f"wheel_track law: {section}.{key} ({defaults[section][key]:g})")


def _check_vertical_options(args) -> None:
    """The vehicle's and track's options go with --load-law wheel_track (ValueError)."""
    vertical = [flag for (section, key), flag in _WHEEL_TRACK_FLAGS.items()
                if getattr(args, f"{section}.{key}", None) is not None]
    if vertical and args.load_law != "wheel_track":
        raise ValueError(f"{vertical[0]} goes with --load-law wheel_track")


def _law_settings(args, axles: int) -> dict:
    """The config-shaped settings of the varying load the options describe (the paper's, with
    the options given replacing its values); ValueError naming the option for a bad one."""
    settings = paper_config()
    for key, value in (("amplitude_m", getattr(args, "s0", None)), ("mu_v", args.mu_v)):
        if value is not None:
            settings["imperfection"][key] = value
    for section, key in _WHEEL_TRACK_FLAGS:
        value = getattr(args, f"{section}.{key}", None)
        if value is not None:
            settings[section][key] = value
    settings["vehicle"]["axles"] = axles
    if axles is None:  # the law does not read the vehicle
        return settings
    try:
        vehicle_from_config(settings["vehicle"])
        track_from_config(settings["track_vertical"])
    except ValueError as error:
        message = str(error)
        for (section, key), flag in _WHEEL_TRACK_FLAGS.items():
            message = message.replace(f"{section}.{key} ", f"{flag} ")
        raise ValueError(message) from None
    return settings


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="longtrack", description=__doc__.splitlines()[0])
    parser.add_argument("--version", action="version", version=f"longtrack {__version__}")
    commands = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)

    solve_cmd = commands.add_parser(
        "solve", help="steady response of one case (defaults: the paper's section 5 example)")
    defaults = _paper_defaults()
    for parameter in PARAMETERS.values():
        if parameter.cli_flag:
            solve_cmd.add_argument(
                parameter.cli_flag, dest=parameter.column, default=None,
                type=_number(parameter.allowed_sign),
                help=f"{parameter.description} [{parameter.unit}] "
                     f"({defaults[parameter.column]:g})")
    add = solve_cmd.add_argument
    add("--load-law", choices=LOAD_LAWS.names(), default=DEFAULT_LOAD_LAW,
        help="law of the varying load: " + "; ".join(f"{name}: {law.description}"
                                                   for name, law in LOAD_LAWS.items())
             + f" ({DEFAULT_LOAD_LAW}); --dtheta goes with {DEFAULT_LOAD_LAW} only")
    _add_wheel_track_options(solve_cmd)
    add("--load", choices=LOADS.names(), default="uniform",
        help="load model: " + "; ".join(f"{name}: {model.description}"
                                        for name, model in LOADS.items()) + " (uniform)")
    add("--axle-positions", type=_positions, default=None, metavar="X1,X2,...",
        help="axle positions [m] in the moving frame (train centre 0, + ahead), for the axle "
             "loads (default: the assumed EMU-250 layout); a negative first one as "
             "--axle-positions=-50,0,50")
    add("--foundation", choices=FOUNDATIONS.names(), default="uniform",
        help="foundation: " + "; ".join(f"{name}: {model.description}"
                                        for name, model in FOUNDATIONS.items())
             + " (uniform); --k, --c are the unloaded track's, --k-loaded, --c-loaded the "
               "loaded one's (default: the same); bilinear: the constant load as a steady "
               "state, a varying one at its periodic state (--nonlinear-method)")
    add("--nonlinear-method", choices=NONLINEAR_METHODS, default=None,
        help="--foundation bilinear with a varying load: periodic: its periodic state in the "
             "moving frame; time_domain: a passage over --travel, the independent reference "
             f"({NonlinearOptions.nonlinear_method})")
    add("--phases", type=int, choices=PERIODIC_PHASES, default=None,
        help="the periodic state's samples per load period of a material point's history (the "
             f"estimate compares it with half as many) ({NonlinearOptions.phases})")
    add("--travel", type=_number("positive"), default=None,
        help="--nonlinear-method time_domain: how far the train runs [m] "
             f"({NonlinearOptions.travel:g})")
    add("--dx", type=_number("positive"), default=None,
        help=f"its grid spacing [m] ({NonlinearOptions.grid_spacing:g})")
    add("--solver", choices=SOLVERS.names(), default=None,
        help="method: " + "; ".join(f"{name}: {solver.description}"
                                    for name, solver in SOLVERS.items())
             + " (default: closed, or the first that takes the load and foundation)")
    add("--tol", type=_number("positive"), default=1e-4,
        help="relative tolerance, spectral (1e-4)")
    add("--paper-mode", action="store_true",
        help=f"the paper's λ = {PAPER_DISCRETISATION.period:g} m, "
             f"n = {PAPER_DISCRETISATION.modes} (spectral, paper)")
    add("--json", action="store_true", help="print one JSON object with SI keys")

    rms_cmd = commands.add_parser(
        "rms", help="RMS response to one random vertical-profile spectrum over one band")
    for parameter in PARAMETERS.values():
        if parameter.cli_flag and parameter.column in _RMS_PARAMETERS:
            rms_cmd.add_argument(
                parameter.cli_flag, dest=parameter.column, default=None,
                # a random profile is met only by a moving train
                type=_number("positive" if parameter.column == "speed_kmh"
                             else parameter.allowed_sign),
                help=f"{parameter.description} [{parameter.unit}] "
                     f"({defaults[parameter.column]:g})")
    add = rms_cmd.add_argument
    add("--spectrum", choices=SPECTRA.names(), default="german_low",
        help="; ".join(f"{name}: {spectrum.description}" for name, spectrum in SPECTRA.items())
             + " (german_low)")
    add("--band", choices=[*BANDS.names(), "short"], default="D1",
        help="wavelength band: D1 3–25 m, D2 25–70 m (EN 13848), short = --short-wave-band "
             "(D1)")
    add("--short-wave-band", type=_positions, default=(0.3, 3.0), metavar="SHORTEST,LONGEST",
        help="wavelengths [m] of the band 'short' (0.3,3)")
    add("--load", choices=[name for name, model in LOADS.items() if not model.in_phase],
        default="axles_phased", help="load model, each point at its own phase (axles_phased)")
    add("--axle-positions", type=_positions, default=None, metavar="X1,X2,...",
        help="axle positions [m] in the moving frame (default: the assumed EMU-250 layout)")
    add("--load-law", choices=LOAD_LAWS.names(), default=DEFAULT_LOAD_LAW,
        help=f"law of the varying load ({DEFAULT_LOAD_LAW}); wheel_track: |F|/s₀ per wavelength")
    _add_wheel_track_options(rms_cmd, profile=True)
    add("--contact-stiffness", type=_number("positive"),
        default=PAPER_IMPERFECTION.contact_stiffness,
        help=f"k_c of eq. (3), or k_H of the wheel–track law [N/m] "
             f"({PAPER_IMPERFECTION.contact_stiffness:g})")
    add("--mu-v", type=_number("nonnegative"), default=PAPER_IMPERFECTION.load_factor,
        help=f"μ_v, factor of the varying load [–] ({PAPER_IMPERFECTION.load_factor:g})")
    add("--peak-factor", type=_number("positive"), default=DEFAULT_PEAK_FACTOR,
        help=f"stated peak = factor × RMS ({DEFAULT_PEAK_FACTOR:g})")
    add("--tol", type=_number("positive"), default=1e-3,
        help="relative tolerance of the RMS maxima (1e-3)")
    add("--json", action="store_true", help="print one JSON object with SI keys")

    wheel_cmd = commands.add_parser(
        "wheel-force", help="the wheel–track law's varying force at one speed and L_s")
    add = wheel_cmd.add_argument
    add("--speed-kmh", type=_number("nonnegative"), default=defaults["speed_kmh"],
        help=f"train speed v [km/h] ({defaults['speed_kmh']:g})")
    add("--Ls", type=_number("positive"), default=defaults["Ls"],
        help=f"imperfection length L_s [m] ({defaults['Ls']:g})")
    add("--train-length", type=_number("positive"), default=defaults["train_length"],
        help=f"train length 2·l_t [m], over which the axles' force is spread "
             f"({defaults['train_length']:g})")
    add("--axle-positions", type=_positions, default=None, metavar="X1,X2,...",
        help="axle positions [m] (their number is N_axles; default: the assumed EMU-250 layout)")
    _add_wheel_track_options(wheel_cmd)
    add("--json", action="store_true", help="print one JSON object with SI keys")

    commands.add_parser("critical-speed", help="v_cr = √(EA/m) for the mass variants (eq. 7)")
    return parser


def _case(args, settings: dict | None = None, law: str | None = None):
    """The case the options describe, and its parameter columns: the paper's, with every
    option given replacing its value; v, ω and (unless --dtheta) Δθ under *law* (default
    --load-law) derived from them, with the varying load's *settings* (default: the
    paper's)."""
    defaults = _paper_defaults()
    given = {"load_law": np.array([law or args.load_law])}
    for parameter in PARAMETERS.values():
        if parameter.cli_flag:
            value = getattr(args, parameter.column, None)
            if value is None and parameter.derive is not None and parameter.field in (
                    "loaded_stiffness", "loaded_damping", "dtheta"):
                continue  # derived: the loaded track from the unloaded one, Δθ by its law
            given[parameter.column] = np.array([defaults[parameter.column] if value is None
                                                else value])
    columns = complete_columns(given, settings or paper_config())
    return cases_from_columns(columns), columns


def _solve(args) -> int:
    try:
        if args.solver is None:  # the closed form where it applies, else one that does,
            # else one that solves the foundation (which then names the load it refuses)
            able = solvers_taking(args.load, args.foundation) or [
                name for name, solver in SOLVERS.items()
                if args.foundation in solver.foundations] or ["closed"]
            args.solver = "closed" if "closed" in able else able[0]
        if not args.tol < MAX_TOLERANCE:
            raise ValueError(f"--tol must lie in (0, {MAX_TOLERANCE:g}), got {args.tol:g}")
        if args.paper_mode and "discretisation" not in SOLVERS[args.solver].Options.names():
            raise ValueError(f"--paper-mode fixes the period and modes of a Fourier method; "
                             f"the {args.solver} solver has none (use --solver spectral or "
                             "paper)")
        if args.axle_positions is not None and args.load not in axle_load_names():
            raise ValueError(f"--axle-positions goes with an axle load (--load "
                             f"{' or '.join(axle_load_names())}), not --load {args.load}")
        loaded = [flag for flag, value in (("--k-loaded", args.k_loaded),
                                           ("--c-loaded", args.c_loaded)) if value is not None]
        if loaded and not FOUNDATIONS[args.foundation].loaded_stretch:
            raise ValueError(f"{loaded[0]} goes with --foundation "
                             f"{' or '.join(with_loaded_stretch())}")
        refusal = SOLVERS[args.solver].refusal(args.load, args.foundation)
        if refusal is not None:
            able = solvers_taking(args.load, args.foundation)
            raise ValueError(f"--{refusal[0]} {getattr(args, refusal[0])}: {refusal[1]}"
                             + (f"; use --solver {' or '.join(able)}" if able else ""))
        if args.dtheta is not None and args.load_law != DEFAULT_LOAD_LAW:
            raise ValueError(f"--dtheta goes with --load-law {DEFAULT_LOAD_LAW}; --load-law "
                             f"{args.load_law} derives Δθ (give --s0, --mu-v)")
        if args.dtheta is not None and (args.s0 is not None or args.mu_v is not None):
            raise ValueError("--dtheta gives Δθ itself: leave out --s0 and --mu-v, or --dtheta")
        _check_vertical_options(args)
        train_length = args.train_length or _paper_defaults()["train_length"]
        axles = (train_axles({"axle_positions_m": args.axle_positions,
                              "train": {"length_m": train_length}})
                 if args.load_law == "wheel_track" else None)
        cases, columns = _case(args, _law_settings(args, axles))
        load = LOADS[args.load].build(float(cases.half_length[0]) * 2, args.axle_positions)
        load.validate(float(cases.half_length[0]))
        if columns["contact_loss"][0]:
            raise CaseStatusError(STATUS_CONTACT_LOSS)
        _method_options(args)
        if args.solver == "nonlinear":
            problem = (travel_problem(args.travel, float(cases.half_length[0]) * 2)
                       if varies(cases)[0] and args.nonlinear_method == "time_domain"
                       else None)
            if problem is not None:
                raise ValueError(f"--travel {problem}")
            return _nonlinear(args, cases, load)
        given = {"tolerance": args.tol,
                 **({"discretisation": PAPER_DISCRETISATION} if args.paper_mode else {})}
        solution = solve_case(cases, solver=args.solver, load=load,
                              options=SOLVERS[args.solver].options_from(given))
    except CaseStatusError as error:
        if args.json:
            _print_json({"solver": args.solver, "load": args.load,
                         "load_law": args.load_law,
                         "foundation": args.foundation, "status": error.status,
                         "message": str(error),
                         **{f"{name}_{unit}": None for name, unit in _SUMMARY_KEYS}})
        return _no_answer("solve", error.status, str(error))
    except ValueError as error:
        print(f"longtrack solve: error: {error}", file=sys.stderr)
        return 2
    positions = load.axle_positions
    elastic_limit = float(cases.elastic_limit[0])
    area = float(cases.rail_area[0])
    result = {**solution.to_dict(), "load": args.load, "load_law": args.load_law,
              "dtheta_N_m": float(cases.dtheta[0]),
              "axle_positions_m": None if positions is None else list(positions),
              "foundation": args.foundation,
              "k_loaded_N_m2": float(cases.loaded_stiffness[0]),
              "c_loaded_Ns_m2": float(cases.loaded_damping[0]),
              "elastic_limit_m": elastic_limit,
              **_checks({name: getattr(solution, name) for name in _CHECKED}, area,
                        elastic_limit, ok=True),
              "status": STATUS_OK}
    if args.json:
        _print_json(result)
        return 0
    speed_kmh = result["v_m_s"] * KMH_PER_M_S
    rows = [
        ("solver", result["solver"], ""),
        ("load", result["load"], ""),
        ("speed v", f"{speed_kmh:.1f}", "km/h"),
        ("critical speed v_cr", f"{result['v_cr_m_s'] * KMH_PER_M_S:.0f}", "km/h"),
        ("load frequency ω", f"{result['omega_rad_s']:.2f}", "rad/s"),
        ("cut-off ω₀ = √(k/m)", f"{result['omega0_rad_s']:.2f}", "rad/s"),
        ("ω/ω₀", f"{result['omega_over_omega0']:.3f}", ""),
        ("max |u₀| (constant load)", f"{result['u_static_max_m'] * 1e3:.4f}", "mm"),
        ("max |U| (varying amplitude)", f"{result['u_dyn_amp_max_m'] * 1e3:.4f}", "mm"),
        ("max |u| total", f"{result['u_total_max_m'] * 1e3:.4f}", "mm"),
        ("  at ξ", f"{result['xi_at_max_m']:.2f}", "m"),
        ("max |N₀| (constant load)", f"{result['N_static_max_N'] / 1e3:.2f}", "kN"),
        ("max |N| total", f"{result['N_total_max_N'] / 1e3:.2f}", "kN"),
        ("foundation", result["foundation"], ""),
        ("rail stress max |σ|", f"{result['rail_stress_max_Pa'] / 1e6:.2f}", "N/mm²"),
        ("stress utilisation (72/92 N/mm²)", f"{result['stress_utilisation']:.3f}", ""),
        ("beyond u₀ (elastic limit)", f"{result['beyond_elastic_limit']} "
         f"({result['elastic_limit_m'] * 1e3:g} mm)", ""),
        ("error estimate, displacement", f"{result['error_estimate']:.2e}", "relative"),
        ("error estimate, rail force", f"{result['force_error_estimate']:.2e}", "relative"),
    ]
    _print_table(rows)
    return 0


#: The RMS row's numbers (studies.irregularity.rms_rows) and the unit their JSON key ends in.
_RMS_KEYS = (("load_per_profile", "N_m2"), ("profile_rms", "m"), ("u_rms_max", "m"),
             ("xi_u_rms_max", "m"), ("N_rms_max", "N"), ("xi_N_rms_max", "m"),
             ("peak_factor", ""), ("u_peak", "m"), ("N_peak", "N"),
             ("quadrature_error_estimate", ""), ("search_error_estimate", ""),
             ("axle_force_rms", "N"), ("axle_force_error_estimate", ""))


def _rms(args) -> int:
    # pandas: loaded only where a table is made
    from longtrack.studies.irregularity import rms_rows

    try:
        if not 0 < args.tol < MAX_TOLERANCE:
            raise ValueError(f"--tol must lie in (0, {MAX_TOLERANCE:g}), got {args.tol:g}")
        _check_vertical_options(args)
        if len(args.short_wave_band) != 2:
            raise ValueError("--short-wave-band takes two wavelengths, SHORTEST,LONGEST [m]")
        if args.axle_positions is not None and args.load not in axle_load_names():
            raise ValueError(f"--axle-positions goes with --load "
                             f"{' or '.join(axle_load_names())}, not {args.load}")
        cases, _ = _case(args, law=DEFAULT_LOAD_LAW)  # its Δθ is not read: the band's is
        wavelengths = band(args.band, args.short_wave_band)
        load = LOADS[args.load].build(float(cases.half_length[0]) * 2, args.axle_positions)
        load.validate(float(cases.half_length[0]))
        settings = _law_settings(args, train_axles({
            "axle_positions_m": args.axle_positions,
            "train": {"length_m": float(cases.half_length[0]) * 2}}))
        settings["imperfection"]["contact_stiffness_N_m"] = args.contact_stiffness
        settings["vehicle"]["contact_stiffness_N_m"] = args.contact_stiffness
        settings["train"]["length_m"] = float(cases.half_length[0]) * 2
        [row] = rms_rows(cases, load, LOAD_LAWS[args.load_law], settings, [args.spectrum],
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
        _print_json(_strict(out))
        return STATUS_EXIT_CODES[status]
    if status != STATUS_OK:
        return _no_answer("rms", status, str(CaseStatusError(status)))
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
    _print_table(rows)
    return 0


#: The nonlinear solver's method flags, and the option each fills; each method's own flags.
_METHOD_FLAGS = {"--nonlinear-method": "nonlinear_method", "--phases": "phases",
                 "--travel": "travel", "--dx": "grid_spacing"}
_FLAGS_OF_METHOD = {"periodic": ("--phases",), "time_domain": ("--travel", "--dx")}


def _method_options(args) -> None:
    """Refuse a method flag the chosen solver or method does not take (it would be dropped
    silently), then fill the rest with the nonlinear solver's defaults."""
    given = [flag for flag in _METHOD_FLAGS if getattr(args, _dest(flag)) is not None]
    if given and args.solver != "nonlinear":
        raise ValueError(f"{given[0]} goes with the nonlinear solver (--foundation bilinear); "
                         f"the {args.solver} solver takes none of {', '.join(_METHOD_FLAGS)}")
    method = args.nonlinear_method or NonlinearOptions.nonlinear_method
    other = [flag for flag in given if flag not in ("--nonlinear-method",
                                                    *_FLAGS_OF_METHOD[method])]
    if other:
        takes = next(name for name, flags in _FLAGS_OF_METHOD.items() if other[0] in flags)
        raise ValueError(f"{other[0]} goes with --nonlinear-method {takes}; the {method} method "
                         f"takes {', '.join(_FLAGS_OF_METHOD[method])}")
    for flag, option in _METHOD_FLAGS.items():
        if getattr(args, _dest(flag)) is None:
            setattr(args, _dest(flag), getattr(NonlinearOptions, option))


def _dest(flag: str) -> str:
    return flag.removeprefix("--").replace("-", "_")


#: The summary numbers the code's checks read (core.resistance.code_check).
_CHECKED = ("u_total_max", "N_total_max", "N_compression_max", "N_tension_max")


def _checks(values, area: float, elastic_limit: float, ok: bool) -> dict:
    """The code's checks of one case (core.resistance.code_check) under the CLI's keys."""
    checks = code_check(**{name: values[name] for name in _CHECKED}, area=area,
                        elastic_limit=elastic_limit, ok=ok)
    return {"beyond_elastic_limit": checks["beyond_elastic_limit"],
            "rail_stress_max_Pa": checks["rail_stress_max"],
            "stress_utilisation": checks["stress_utilisation"]}


def _nonlinear(args, cases, load) -> int:
    """The bilinear track (UIC 774-3) through the nonlinear solver: the constant load's
    moving-frame steady state, a varying load's periodic state or passage over --travel."""
    options = NonlinearOptions(travel=args.travel, grid_spacing=args.dx,
                               nonlinear_method=args.nonlinear_method, phases=args.phases)
    summary = summarise_cases(cases, "nonlinear", load=load, options=options)
    value = {name: float(values[0]) for name, values in summary.items() if name != "status"}
    status = str(summary["status"][0])
    limit = float(cases.elastic_limit[0])
    resistances = track_resistances(cases)
    area = float(cases.rail_area[0])
    varying = bool(varies(cases)[0])
    passage = varying and args.nonlinear_method == "time_domain"
    result = {
        "solver": "nonlinear", "foundation": "bilinear", "load": args.load,
        "load_law": args.load_law,
        "axle_positions_m": None if load.axle_positions is None else list(load.axle_positions),
        "method": (("time_domain" if passage else "periodic") if varying
                   else "moving-frame steady state"),
        "phases": args.phases if varying and not passage else None,
        "travel_m": args.travel if passage else None, "dx_m": args.dx if passage else None,
        "v_m_s": float(cases.speed[0]), "k_N_m2": float(cases.foundation_stiffness[0]),
        "k_loaded_N_m2": float(cases.loaded_stiffness[0]),
        "c_Ns_m2": float(cases.foundation_damping[0]),
        "c_loaded_Ns_m2": float(cases.loaded_damping[0]), "theta0_N_m": float(cases.theta0[0]),
        "dtheta_N_m": float(cases.dtheta[0]), "omega_rad_s": float(cases.omega[0]),
        "elastic_limit_m": limit, "r_max_N_m": resistances[0].plastic_resistance,
        "r_max_loaded_N_m": resistances[1].plastic_resistance,
        **{f"{name}_{unit}": value[name]
           for name, unit in (*_SUMMARY_KEYS, ("residual_creep", "m"))},
        **_checks(value, area, limit, ok=status == STATUS_OK),
        **{name: value[name] for name in ("error_estimate", "force_error_estimate",
                                          "grid_change", "period_change", "travel_change",
                                          "reflection_estimate", "creep_error_estimate",
                                          "fixed_point_residual")},
        "status": status,
    }
    result = _strict(result)
    if args.json:
        _print_json(result)
        return STATUS_EXIT_CODES[status]
    if status != STATUS_OK:
        return _no_answer("solve", status, str(CaseStatusError(status)))

    def shown(key, scale, form):
        return "—" if result[key] is None else format(result[key] * scale, form)

    _print_table((
        ("solver", f"nonlinear ({result['method']})", ""),
        ("foundation", f"bilinear, r_max {result['r_max_N_m'] / 1e3:g} / "
                       f"{result['r_max_loaded_N_m'] / 1e3:g} kN/m outside / under the train",
         ""),
        *((("travel", f"{args.travel:g}", "m"),) if passage else ()),
        *((("phases (samples per load period)", f"{args.phases}", ""),)
          if varying and not passage else ()),
        ("max |u₀| (constant load)", shown("u_static_max_m", 1e3, ".4f"), "mm"),
        ("max |u| total", shown("u_total_max_m", 1e3, ".4f"), "mm"),
        ("beyond u₀", f"{result['beyond_elastic_limit']} ({limit * 1e3:g} mm)", ""),
        ("max |N| total", shown("N_total_max_N", 1e-3, ".2f"), "kN"),
        ("stress utilisation (72/92 N/mm²)", shown("stress_utilisation", 1, ".3f"), ""),
        ("residual creep", shown("residual_creep_m", 1e3, ".4f"), "mm"),
        ("error estimate, displacement", shown("error_estimate", 1, ".2e"), "relative"),
        ("error estimate, rail force", shown("force_error_estimate", 1, ".2e"), "relative"),
        *((("change over the last period", shown("period_change", 1, ".2e"), "relative"),
           ("change over the travel's second half", shown("travel_change", 1, ".2e"),
            "relative"),
           ("echo of the track's fixed ends", shown("reflection_estimate", 1, ".2e"),
            "relative")) if passage else
          (("error estimate, residual creep", shown("creep_error_estimate", 1, ".2e"),
            "relative"),
           ("fixed point's residual", shown("fixed_point_residual", 1, ".2e"), "relative"))),
        ("status", status, "")))
    return 0


def _print_table(rows) -> None:
    """One line per (name, value, unit), names padded to the longest."""
    width = max(len(name) for name, _, _ in rows)
    for name, value, unit in rows:
        print(f"{name:<{width}}  {value:>12}  {unit}")


def _critical_speed() -> int:
    ea = PAPER_TRACK.axial_stiffness
    print(f"EA = {ea:.4e} N (E = {PAPER_TRACK.youngs_modulus:g} Pa, "
          f"A = {PAPER_TRACK.rail_area:g} m²)")
    print(f"{'mass variant':<20}  {'m [kg/m]':>9}  {'v_cr [m/s]':>10}  {'v_cr [km/h]':>11}")
    for name, mass in MASS_VARIANTS.items():
        v = float(critical_speed(ea, mass))
        print(f"{name:<20}  {mass:>9.1f}  {v:>10.1f}  {v * KMH_PER_M_S:>11.0f}")
    return 0


def _wheel_force(args) -> int:
    """The wheel–track law at one speed and L_s: the force, its receptances and Δθ."""
    try:
        axles = train_axles({"axle_positions_m": args.axle_positions,
                             "train": {"length_m": args.train_length}})
        settings = _law_settings(args, axles)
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
        _print_json(result)
    else:
        _print_table((
            ("frequency f = v/L_s", f"{result['frequency_Hz']:.2f}", "Hz"),
            ("wheel force amplitude |F|", f"{force / 1e3:.4f}", "kN"),
            ("axle force 2|F|", f"{2 * force / 1e3:.4f}", "kN"),
            ("static axle load", f"{axle_load / 1e3:.2f}", "kN"),
            ("Δθ over the train", f"{result['dtheta_N_m']:.3f}", "N/m"),
            ("contact loss", str(result["contact_loss"]), "")))
    return STATUS_EXIT_CODES[STATUS_CONTACT_LOSS] if result["contact_loss"] else 0


def _numbers_given(argv: list[str]) -> list[str]:
    """The numeric options on the command line, as given (``--Ls 1e-300``)."""
    given = []
    for index, token in enumerate(argv):
        flag, equals, value = token.partition("=")
        if not equals and index + 1 < len(argv):
            value = argv[index + 1]
        try:
            float(value.split(",")[0])
        except ValueError:
            continue
        if flag.startswith("--") and flag != "--json":
            given.append(f"{flag} {value}")
    return given


def _computed(command: str, run, argv: list[str]) -> int:
    """Run *run*() with its output held back: where floating point overflowed, divided by
    zero or lost its value on the way (a RuntimeWarning), nothing it printed is shown and the
    command is refused in one line naming the numeric options given, instead of answering with
    nulls or infinities behind a page of warnings."""
    out, err = io.StringIO(), io.StringIO()
    with (warnings.catch_warnings(record=True) as caught, contextlib.redirect_stdout(out),
          contextlib.redirect_stderr(err)):
        warnings.simplefilter("always", RuntimeWarning)
        code = run()
    numeric = [item for item in caught if issubclass(item.category, RuntimeWarning)]
    for item in caught:
        if item not in numeric:
            warnings.warn_explicit(item.message, item.category, item.filename, item.lineno)
    if numeric:
        given = _numbers_given(argv)
        print(f"longtrack {command}: error: {', '.join(given) or 'the defaults'}: beyond what "
              f"the model computes in floating point ({numeric[0].message}); give values "
              "of physical size", file=sys.stderr)
        return 2
    sys.stdout.write(out.getvalue())
    sys.stderr.write(err.getvalue())
    return code


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else list(argv)
    args = build_parser().parse_args(argv)
    commands = {"solve": partial(_solve, args), "rms": partial(_rms, args),
                "wheel-force": partial(_wheel_force, args)}
    return _computed(args.command, commands.get(args.command, _critical_speed), argv)


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
