"""Command line: ``longtrack solve`` and ``longtrack critical-speed``.

Options take engineering units where named so (``--speed-kmh``); everything else is SI.
"""

from __future__ import annotations

import argparse
import json
import math
import sys

from . import __version__
from .api import SOLVERS, solve
from .model import (
    MASS_VARIANTS,
    PAPER_IMPERFECTION,
    PAPER_TRACK,
    PAPER_TRAIN,
    Imperfection,
    Track,
    Train,
    critical_speed,
)
from .spectral import PAPER_DISCRETISATION

__all__ = ["main", "build_parser"]

KMH = 1 / 3.6  # m/s per km/h


class _Parser(argparse.ArgumentParser):
    def error(self, message):  # one line, exit code 2
        self.exit(2, f"{self.prog}: error: {message}\n")


def _positive(text: str) -> float:
    value = float(text)
    if not math.isfinite(value) or value <= 0:
        raise argparse.ArgumentTypeError(f"must be a number > 0, got {text!r}")
    return value


def _nonnegative(text: str) -> float:
    value = float(text)
    if not math.isfinite(value) or value < 0:
        raise argparse.ArgumentTypeError(f"must be a number >= 0, got {text!r}")
    return value


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="longtrack", description=__doc__.splitlines()[0])
    parser.add_argument("--version", action="version", version=f"longtrack {__version__}")
    commands = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)

    solve_cmd = commands.add_parser(
        "solve", help="steady response of one case (defaults: the paper's section 5 example)")
    track, train, imp = PAPER_TRACK, PAPER_TRAIN, PAPER_IMPERFECTION
    add = solve_cmd.add_argument
    add("--speed-kmh", type=_nonnegative, default=60.0, help="train speed v [km/h] (60)")
    add("--k", type=_positive, default=track.foundation_stiffness,
        help=f"foundation stiffness k [N/m²] ({track.foundation_stiffness:g})")
    add("--c", type=_nonnegative, default=track.foundation_damping,
        help=f"foundation damping c [N·s/m²] ({track.foundation_damping:g})")
    add("--mass", type=_positive, default=track.mass_per_length,
        help=f"mass per length m [kg/m] ({track.mass_per_length:g}; rails only: 120)")
    add("--Ls", type=_positive, default=imp.length,
        help=f"imperfection length L_s [m] ({imp.length:g})")
    add("--E", type=_positive, default=track.youngs_modulus,
        help=f"Young's modulus E [Pa] ({track.youngs_modulus:g})")
    add("--A", type=_positive, default=track.rail_area,
        help=f"area of the two rails A [m²] ({track.rail_area:g})")
    add("--train-length", type=_positive, default=train.length,
        help=f"train length 2·l_t [m] ({train.length:g})")
    add("--theta0", type=_nonnegative, default=train.theta0,
        help=f"constant longitudinal load θ₀ [N/m] ({train.theta0:g})")
    add("--dtheta", type=_nonnegative, default=None,
        help=f"amplitude of the varying load Δθ [N/m] (from q_v, μ_v: {imp.dtheta:g})")
    add("--solver", choices=SOLVERS, default="closed", help="method (closed)")
    add("--tol", type=_positive, default=1e-4, help="relative tolerance, spectral (1e-4)")
    add("--paper-mode", action="store_true",
        help=f"spectral with the paper's λ = {PAPER_DISCRETISATION.period:g} m, "
             f"n = {PAPER_DISCRETISATION.modes}")
    add("--json", action="store_true", help="print one JSON object with SI keys")

    commands.add_parser("critical-speed", help="v_cr = √(EA/m) for the mass variants (eq. 7)")
    return parser


def _solve(args) -> int:
    try:
        track = Track(args.E, args.A, args.mass, args.k, args.c)
        train = Train(args.train_length, vertical_load=args.theta0, load_factor=1.0)
        imperfection = Imperfection(args.Ls, PAPER_IMPERFECTION.amplitude,
                                    PAPER_IMPERFECTION.contact_stiffness,
                                    PAPER_IMPERFECTION.load_factor)
        if args.tol >= 1:
            raise ValueError(f"--tol must be below 1, got {args.tol}")
        solution = solve(
            track, train, args.speed_kmh * KMH, imperfection, dtheta=args.dtheta,
            solver=args.solver, tolerance=args.tol,
            discretisation=PAPER_DISCRETISATION if args.paper_mode else None,
        )
    except ValueError as error:
        print(f"longtrack solve: error: {error}", file=sys.stderr)
        return 2
    result = solution.to_dict()
    if args.json:
        print(json.dumps(result, indent=2))
        return 0
    rows = [
        ("solver", result["solver"], ""),
        ("speed v", f"{args.speed_kmh:.1f}", "km/h"),
        ("critical speed v_cr", f"{result['v_cr_m_s'] / KMH:.0f}", "km/h"),
        ("load frequency ω", f"{result['omega_rad_s']:.2f}", "rad/s"),
        ("cut-off ω₀ = √(k/m)", f"{result['omega0_rad_s']:.2f}", "rad/s"),
        ("ω/ω₀", f"{result['omega_over_omega0']:.3f}", ""),
        ("max |u₀| (constant load)", f"{result['u_static_max_m'] * 1e3:.4f}", "mm"),
        ("max |U| (varying amplitude)", f"{result['u_dyn_amp_max_m'] * 1e3:.4f}", "mm"),
        ("max |u| total", f"{result['u_total_max_m'] * 1e3:.4f}", "mm"),
        ("  at ξ", f"{result['xi_at_max_m']:.2f}", "m"),
        ("max |N₀| (constant load)", f"{result['N_static_max_N'] / 1e3:.2f}", "kN"),
        ("max |N| total", f"{result['N_total_max_N'] / 1e3:.2f}", "kN"),
        ("error estimate", f"{result['error_estimate']:.2e}", "relative"),
    ]
    width = max(len(name) for name, _, _ in rows)
    for name, value, unit in rows:
        print(f"{name:<{width}}  {value:>12}  {unit}")
    return 0


def _critical_speed() -> int:
    ea = PAPER_TRACK.axial_stiffness
    print(f"EA = {ea:.4e} N (E = {PAPER_TRACK.youngs_modulus:g} Pa, "
          f"A = {PAPER_TRACK.rail_area:g} m²)")
    print(f"{'mass variant':<20}  {'m [kg/m]':>9}  {'v_cr [m/s]':>10}  {'v_cr [km/h]':>11}")
    for name, mass in MASS_VARIANTS.items():
        v = float(critical_speed(ea, mass))
        print(f"{name:<20}  {mass:>9.1f}  {v:>10.1f}  {v / KMH:>11.0f}")
    return 0


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    if args.command == "solve":
        return _solve(args)
    return _critical_speed()


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
