"""The command line's parser: every subcommand, its flags and their help, each case
parameter's flag from :data:`~longtrack.core.parameters.PARAMETERS` (its unit and sign)."""

from __future__ import annotations

import argparse
import math

import numpy as np

from longtrack import __version__
from longtrack.api import SOLVERS
from longtrack.core.foundations import FOUNDATIONS, with_layers
from longtrack.core.load_laws import (
    DEFAULT_LOAD_LAW,
    LOAD_LAWS,
    TRACK_VERTICAL_KEYS,
    VEHICLE_KEYS,
)
from longtrack.core.model import (
    PAPER_IMPERFECTION,
)
from longtrack.core.parameters import PARAMETERS, complete_columns
from longtrack.irregularity.rms import DEFAULT_PEAK_FACTOR
from longtrack.irregularity.spectra import BANDS, SPECTRA
from longtrack.loads.models import LOADS
from longtrack.solvers.base import PAPER_DISCRETISATION
from longtrack.studies.config import paper_config

__all__ = ["build_parser", "declared_flags"]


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


def _deck_count(text: str) -> int:
    """An argparse type: a number of decks, 1–20."""
    if not (text.isdigit() and 1 <= int(text) <= 20):
        raise argparse.ArgumentTypeError(f"must be a whole number of decks, 1–20, got {text!r}")
    return int(text)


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


def paper_defaults() -> dict:
    """Column → default value of every command-line parameter: the paper's section 5 case, and
    the two-layer track's fastenings and sleepers (:data:`~longtrack.core.layered.
    FASTENING_DEFAULTS`: its parameters are the cases' with a layered --foundation only)."""
    columns = complete_columns({parameter.column: np.array([parameter.default])
                                for parameter in PARAMETERS.values()
                                if parameter.default is not None},
                               {**paper_config(), "foundation": with_layers()[0]})
    return {column: float(values[0]) for column, values in columns.items()}


#: The wheel–track law's options: (section, config key) → flag (SI, per wheel, pad or half
#: sleeper).
WHEEL_TRACK_FLAGS = {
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
    for (section, key), flag in WHEEL_TRACK_FLAGS.items():
        if profile and flag == "--contact-stiffness":
            continue
        add(flag, dest=f"{section}.{key}", default=None,
            type=_number("nonnegative" if key.endswith("damping_Ns_m") else "positive"),
            help=f"wheel_track law: {section}.{key} ({defaults[section][key]:g})")


def _declared(options, name: str):
    """An argparse type: a number as declared option *name* of *options* checks it."""
    def parse(text: str) -> float:
        try:
            return options.checked(name, float(text))
        except ValueError as error:
            raise argparse.ArgumentTypeError(str(error)) from None

    return parse


def declared_flags() -> dict:
    """Flag → (solver, field) of every option a registered solver declares with a flag
    (:func:`longtrack.solvers.base.option`), in registry order."""
    flags = {}
    for name, solver in SOLVERS.items():
        for item in solver.Options.declared():
            if item.metadata["flag"]:
                flags.setdefault(item.metadata["flag"], (name, item))
    return flags


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="longtrack", description=__doc__.splitlines()[0])
    parser.add_argument("--version", action="version", version=f"longtrack {__version__}")
    commands = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)

    solve_cmd = commands.add_parser(
        "solve", help="steady response of one case (defaults: the paper's section 5 example)")
    defaults = paper_defaults()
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
    for solver, item in declared_flags().values():  # each with its declared help and check
        choices, goes_with = item.metadata["choices"], item.metadata["goes_with"]
        default = item.default if isinstance(item.default, str) else f"{item.default:g}"
        takes = f"--{goes_with[0].replace('_', '-')} {goes_with[1]}: " if goes_with else ""
        add(item.metadata["flag"], dest=item.name, default=None, choices=choices,
            type=type(choices[0]) if choices else _declared(SOLVERS[solver].Options, item.name),
            help=f"{takes}{item.metadata['help']} ({default})")
    add("--solver", choices=SOLVERS.names(), default=None,
        help="method: " + "; ".join(f"{name}: {solver.description}"
                                    for name, solver in SOLVERS.items())
             + " (default: closed, or the first that takes the load and foundation)")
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
    _add_bridge_command(commands)
    return parser


def _stiffness_or_rigid(text: str) -> float:
    """An argparse type: a finite number > 0, or 'inf' for a rigid bearing."""
    if text.strip().lower() in ("inf", "rigid"):
        return math.inf
    return _number("positive")(text)


def _per_deck(parse):
    """An argparse type: one value (every deck's) or comma-separated values, one per deck,
    each read by *parse*."""
    def values(text: str) -> tuple:
        return tuple(parse(part.strip()) for part in text.split(","))
    return values


def _bearing_place(text: str) -> str:
    """An argparse type: which end of a deck its fixed bearing holds."""
    if text not in ("left", "right", "both", "none"):
        raise argparse.ArgumentTypeError(f"must be left, right, both or none, got {text!r}")
    return text


def _add_bridge_command(commands) -> None:
    """``longtrack bridge``: one track–bridge case of UIC 774-3's staged analysis (SI flags)."""
    from longtrack.core.bridge import RESISTANCE_PRESETS, STEEL_EXPANSION
    from longtrack.core.bridge_inputs import DEVICE_PLACES

    bridge = commands.add_parser(
        "bridge", help="the track across one deck (UIC 774-3): temperature, then the train at "
                       "every position in both directions; envelopes and the code's checks")
    add = bridge.add_argument
    each = ("; one value for every deck, or one per deck separated by commas (decks that "
            "differ, left to right)")
    add("--deck-length", type=_per_deck(_number("positive")), default=(60.0,),
        help="L_d [m] (60)" + each)
    add("--decks", type=_deck_count, default=None, metavar="N",
        help="N decks in a row, each on its own bearings (1, or as many as the per-deck "
             "values)")
    add("--bearing-stiffness", type=_per_deck(_stiffness_or_rigid), default=(600e6,),
        help="K of the fixed bearing with its pier [N/m], or inf for a rigid one (6e8)" + each)
    add("--fixed-bearing", type=_per_deck(_bearing_place), default=("left",),
        help="which end of the deck the fixed bearing holds: left, right, both or none "
             "(movable bearings only, the deck held by the track alone) (left)" + each)
    add("--deck-EA", type=_number("positive"), default=210e9 * 0.74,
        help="E_d·A_d of the deck [N] (1.554e11: steel, 0.74 m²)")
    add("--deck-alpha", type=_number("positive"), default=STEEL_EXPANSION,
        help=f"α_d of the deck [1/K] ({STEEL_EXPANSION:g}, steel)")
    add("--deck-dT", type=_per_deck(_number("any")), default=(35.0,),
        help="ΔT_d of the deck [K] (35)" + each)
    add("--deck-EI", type=_number("positive"), default=None,
        help="E_d·I_d of the deck [N·m²]: its bending under the train's 80 kN/m (none)")
    add("--deck-top", type=_number("nonnegative"), default=0.0, metavar="E_TOP",
        help="from the deck's neutral axis up to its top [m] (0)")
    add("--deck-bearing", type=_number("nonnegative"), default=0.0, metavar="E_BOT",
        help="from the deck's neutral axis down to its bearings [m] (0)")
    add("--rail-dT", type=_number("any"), default=0.0, help="ΔT_r of the rails [K] (0)")
    add("--expansion-devices", choices=DEVICE_PLACES, default="none",
        help="rail expansion devices at the deck's ends, the rail cut there (none)")
    add("--device-stiffness", type=_number("nonnegative"), default=0.0, metavar="K_D",
        help="each device's longitudinal stiffness between the rail's ends [N/m] (0: free)")
    add("--load-case", choices=("braking", "traction"), default="braking",
        help="the train's horizontal load: braking 20 kN/m over the train (at most 6000 kN) "
             "or traction 33 kN/m at its head (at most 1000 kN) (braking)")
    add("--braking", type=_number("positive"), default=None, metavar="Q_B",
        help="braking load [N/m] instead of the code's 20000")
    add("--train-length", type=_number("positive"), default=300.0, help="L_t [m] (300)")
    add("--embankment", type=_number("positive"), default=300.0,
        help="each embankment's length [m], at least 100 and the train's (300)")
    add("--resistance", choices=list(RESISTANCE_PRESETS), default="ballasted",
        help="the track's resistance: ballasted 20/60 kN/m at 2 mm, frozen or slab 40/60 kN/m "
             "at 0.5 mm (ballasted)")
    add("--positions", type=_number("positive"), default=5.0, metavar="STEP",
        help="the train's head every STEP m, at most 5 (5)")
    add("--spacing", type=_number("positive"), default=0.5,
        help="element length [m] (0.5; the estimates compare twice it)")
    add("--json", action="store_true", help="print one JSON object with SI keys")
