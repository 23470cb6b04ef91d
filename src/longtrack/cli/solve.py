"""``longtrack solve``: one case through any solver, the bilinear track's through the nonlinear
solver, with the code's checks; and the single case and load-law settings the other commands
share."""

from __future__ import annotations

import contextlib
import logging
import sys

import numpy as np

from longtrack.api import SOLVERS, solve_case, solvers_taking, summarise_cases
from longtrack.cli.arguments import WHEEL_TRACK_FLAGS, declared_flags, paper_defaults
from longtrack.cli.output import SUMMARY_KEYS, no_answer, print_json, print_table, strict
from longtrack.core.foundations import FOUNDATIONS, with_layers, with_loaded_stretch
from longtrack.core.load_laws import (
    DEFAULT_LOAD_LAW,
    track_from_config,
    vehicle_from_config,
)
from longtrack.core.parameters import PARAMETERS, cases_from_columns, complete_columns
from longtrack.core.resistance import code_check
from longtrack.core.statuses import (
    REASON_LOGGER,
    STATUS_ADVICE,
    STATUS_CONTACT_LOSS,
    STATUS_EXIT_CODES,
    STATUS_OK,
    CaseStatusError,
)
from longtrack.core.units import KMH_PER_M_S
from longtrack.loads.models import LOADS, axle_load_names
from longtrack.solvers.base import PAPER_DISCRETISATION
from longtrack.solvers.nonlinear import track_resistances, varies
from longtrack.solvers.options import NonlinearOptions, travel_problem
from longtrack.studies.config import paper_config
from longtrack.studies.settings import train_axles

__all__ = ["solve_command", "single_case", "law_settings", "check_vertical_options"]


def check_vertical_options(args) -> None:
    """The vehicle's and track's options go with --load-law wheel_track (ValueError)."""
    vertical = [flag for (section, key), flag in WHEEL_TRACK_FLAGS.items()
                if getattr(args, f"{section}.{key}", None) is not None]
    if vertical and args.load_law != "wheel_track":
        raise ValueError(f"{vertical[0]} goes with --load-law wheel_track")


def law_settings(args, axles: int) -> dict:
    """The config-shaped settings of the varying load the options describe (the paper's, with
    the options given replacing its values); ValueError naming the option for a bad one."""
    settings = paper_config()
    for key, value in (("amplitude_m", getattr(args, "s0", None)), ("mu_v", args.mu_v)):
        if value is not None:
            settings["imperfection"][key] = value
    for section, key in WHEEL_TRACK_FLAGS:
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
        for (section, key), flag in WHEEL_TRACK_FLAGS.items():
            message = message.replace(f"{section}.{key} ", f"{flag} ")
        raise ValueError(message) from None
    return settings


def single_case(args, settings: dict | None = None, law: str | None = None):
    """The case the options describe, and its parameter columns: the paper's, with every
    option given replacing its value; v, ω and (unless --dtheta) Δθ under *law* (default
    --load-law) derived from them, with the varying load's *settings* (default: the
    paper's)."""
    defaults = paper_defaults()
    given = {"load_law": np.array([law or args.load_law])}
    for parameter in PARAMETERS.values():
        if parameter.cli_flag:
            value = getattr(args, parameter.column, None)
            if value is None and parameter.cli_derived:
                continue  # derived: the loaded track from the unloaded one, Δθ by its law...
            given[parameter.column] = np.array([defaults[parameter.column] if value is None
                                                else value])
    foundation = getattr(args, "foundation", None) or "uniform"
    columns = complete_columns(given, {**(settings or paper_config()), "foundation": foundation})
    return cases_from_columns(columns), columns


def solve_command(args) -> int:
    try:
        if args.solver is None:  # the closed form where it applies, else one that does,
            # else one that solves the foundation (which then names the load it refuses)
            able = solvers_taking(args.load, args.foundation) or [
                name for name, solver in SOLVERS.items()
                if args.foundation in solver.foundations] or ["closed"]
            args.solver = "closed" if "closed" in able else able[0]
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
        layer = [parameter.cli_flag for parameter in PARAMETERS.values()
                 if parameter.layered and getattr(args, parameter.column) is not None]
        if layer and not FOUNDATIONS[args.foundation].layered:
            raise ValueError(f"{layer[0]} goes with --foundation {' or '.join(with_layers())}")
        if FOUNDATIONS[args.foundation].layered:
            defaults = paper_defaults()
            mass, sleepers = (defaults[column] if getattr(args, column) is None
                              else getattr(args, column) for column in ("m", "ms"))
            if not sleepers < mass:
                raise ValueError(f"--sleeper-layer-mass {sleepers:g} kg/m must be below --mass "
                                 f"{mass:g} kg/m: the sleeper layer is part of the track's "
                                 "mass, the rails carry the rest")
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
        check_vertical_options(args)
        train_length = args.train_length or paper_defaults()["train_length"]
        axles = (train_axles({"axle_positions_m": args.axle_positions,
                              "train": {"length_m": train_length}})
                 if args.load_law == "wheel_track" else None)
        cases, columns = single_case(args, law_settings(args, axles))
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
        given = {**({"discretisation": PAPER_DISCRETISATION} if args.paper_mode else {}),
                 **{item.name: getattr(args, item.name)
                    for item in SOLVERS[args.solver].Options.declared()}}
        solution = solve_case(cases, solver=args.solver, load=load,
                              options=SOLVERS[args.solver].options_from(given))
    except CaseStatusError as error:
        if args.json:
            print_json({"solver": args.solver, "load": args.load,
                         "load_law": args.load_law,
                         "foundation": args.foundation, "status": error.status,
                         "message": str(error),
                         **{f"{name}_{unit}": None for name, unit in SUMMARY_KEYS}})
        return no_answer("solve", error.status, str(error))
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
    layered = FOUNDATIONS[args.foundation].layered
    if layered:
        result.update({"fastening_stiffness_N_m2": float(cases.fastening_stiffness[0]),
                       "fastening_damping_Ns_m2": float(cases.fastening_damping[0]),
                       "sleeper_layer_mass_kg_m": float(cases.sleeper_layer_mass[0])})
    if args.json:
        print_json(result)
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
    if layered:
        rows += [
            ("max |w| sleepers, total", f"{result['sleeper_u_total_max_m'] * 1e3:.4f}", "mm"),
            ("max |u − w| fastenings", f"{result['fastening_relative_max_m'] * 1e3:.4f}",
             "mm"),
            ("max fastening force", f"{result['fastening_force_max_N_m'] / 1e3:.3f}", "kN/m"),
            ("max ballast force", f"{result['ballast_force_max_N_m'] / 1e3:.3f}", "kN/m"),
            ("error estimate, layers", f"{result['layer_error_estimate']:.2e}", "relative"),
        ]
    print_table(rows)
    return 0


def _method_options(args) -> None:
    """Refuse a solver's flag the chosen solver or method does not take (it would be dropped
    silently), then fill the rest with their declared defaults."""
    flags = declared_flags()
    given = [flag for flag, (_, item) in flags.items() if getattr(args, item.name) is not None]
    for flag in given:
        owner = flags[flag][0]
        if owner != args.solver:
            foundations = SOLVERS[owner].foundations
            where = ("" if "uniform" in foundations
                     else f" (--foundation {' or '.join(foundations)})")
            own = [other for other, (name, _) in flags.items() if name == args.solver]
            raise ValueError(f"{flag} goes with the {owner} solver{where}; the {args.solver} "
                             "solver takes " + (", ".join(own) if own else
                                                f"none of {', '.join(flags)}"))
    method = args.nonlinear_method or NonlinearOptions.nonlinear_method
    refused = NonlinearOptions.not_taken([flags[flag][1].name for flag in given],
                                         {"nonlinear_method": method})
    if refused:
        takes = [item.metadata["flag"] for item in NonlinearOptions.declared()
                 if item.metadata["goes_with"] == ("nonlinear_method", method)]
        raise ValueError(f"{refused[0].metadata['flag']} goes with --nonlinear-method "
                         f"{refused[0].metadata['goes_with'][1]}; the {method} method takes "
                         f"{', '.join(takes)}")
    for _, item in flags.values():
        if getattr(args, item.name) is None:
            setattr(args, item.name, item.default)


#: The summary numbers the code's checks read (core.resistance.code_check).
_CHECKED = ("u_total_max", "N_total_max", "N_compression_max", "N_tension_max")


def _checks(values, area: float, elastic_limit: float, ok: bool) -> dict:
    """The code's checks of one case (core.resistance.code_check) under the CLI's keys."""
    checks = code_check(**{name: values[name] for name in _CHECKED}, area=area,
                        elastic_limit=elastic_limit, ok=ok)
    return {"beyond_elastic_limit": checks["beyond_elastic_limit"],
            "rail_stress_max_Pa": checks["rail_stress_max"],
            "stress_utilisation": checks["stress_utilisation"]}


@contextlib.contextmanager
def _reasons():
    """The messages the solvers give on :data:`REASON_LOGGER` (why a case has its status)
    while the block runs, in a list."""
    said: list[str] = []

    class Collect(logging.Handler):
        def emit(self, record):
            said.append(record.getMessage())

    logger, handler = logging.getLogger(REASON_LOGGER), Collect(logging.INFO)
    level = logger.level
    logger.setLevel(logging.INFO)
    logger.addHandler(handler)
    try:
        yield said
    finally:
        logger.removeHandler(handler)
        logger.setLevel(level)


def _nonlinear(args, cases, load) -> int:
    """The bilinear track (UIC 774-3) through the nonlinear solver: the constant load's
    moving-frame steady state, a varying load's periodic state or passage over --travel."""
    options = NonlinearOptions(**{item.name: getattr(args, item.name)
                                  for item in NonlinearOptions.declared()})
    with _reasons() as reasons:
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
        "travel_m": args.travel if passage else None,
        "dx_m": args.grid_spacing if passage else None,
        "v_m_s": float(cases.speed[0]), "k_N_m2": float(cases.foundation_stiffness[0]),
        "k_loaded_N_m2": float(cases.loaded_stiffness[0]),
        "c_Ns_m2": float(cases.foundation_damping[0]),
        "c_loaded_Ns_m2": float(cases.loaded_damping[0]), "theta0_N_m": float(cases.theta0[0]),
        "dtheta_N_m": float(cases.dtheta[0]), "omega_rad_s": float(cases.omega[0]),
        "elastic_limit_m": limit, "r_max_N_m": resistances[0].plastic_resistance,
        "r_max_loaded_N_m": resistances[1].plastic_resistance,
        **{f"{name}_{unit}": value[name]
           for name, unit in (*SUMMARY_KEYS, ("residual_creep", "m"))},
        **_checks(value, area, limit, ok=status == STATUS_OK),
        **{name: value[name] for name in ("error_estimate", "force_error_estimate",
                                          "grid_change", "period_change", "travel_change",
                                          "reflection_estimate", "creep_error_estimate",
                                          "fixed_point_residual")},
        "status": status,
    }
    result = strict(result)
    if args.json:
        print_json(result)
        return STATUS_EXIT_CODES[status]
    if status != STATUS_OK:  # the solver's own reason where it gave one, with the advice
        return no_answer("solve", status, str(CaseStatusError(
            status, f"{reasons[-1]}; {STATUS_ADVICE[status]}" if reasons else None)))

    def shown(key, scale, form):
        return "—" if result[key] is None else format(result[key] * scale, form)

    print_table((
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
           ("echo of the passage's ends", shown("reflection_estimate", 1, ".2e"),
            "relative")) if passage else
          (("error estimate, residual creep", shown("creep_error_estimate", 1, ".2e"),
            "relative"),
           ("fixed point's residual", shown("fixed_point_residual", 1, ".2e"), "relative"))),
        ("status", status, "")))
    return 0
