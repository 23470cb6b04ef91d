"""``longtrack bridge``: one track–bridge case of UIC 774-3's staged analysis (#34), its
envelopes with their error estimates and the code's checks."""

from __future__ import annotations

import sys

from longtrack.cli.output import no_answer, print_json, print_table
from longtrack.core.bridge import RESISTANCE_PRESETS, Deck, TrackBridge
from longtrack.core.bridge_inputs import (
    ENVELOPE_COLUMNS,
    bridge_end_devices,
    json_key,
    named_as_given,
)
from longtrack.core.statuses import STATUS_EXIT_CODES, STATUS_OK
from longtrack.solvers.track_bridge_train import envelope_value, estimated_envelope

__all__ = ["bridge_command"]

#: Every envelope's JSON key (magnitudes, SI), the stresses' first.
_KEYS = {name: json_key(column, unit) for name, (column, unit) in ENVELOPE_COLUMNS.items()}
_STRESS_KEYS = {name: key for name, key in _KEYS.items() if "." in name}


def _model(args) -> TrackBridge:
    unloaded, loaded = RESISTANCE_PRESETS[args.resistance]
    if (args.deck_top or args.deck_bearing) and args.deck_EI is None:
        raise ValueError("--deck-top and --deck-bearing go with --deck-EI")
    deck = Deck(args.deck_length, args.deck_EA, args.deck_alpha, args.deck_dT,
                args.fixed_bearing, args.bearing_stiffness, args.deck_EI, args.deck_top,
                args.deck_bearing)
    decks = (deck,) * args.decks
    return TrackBridge(decks, rail_temperature_change=args.rail_dT,
                       embankment_length=args.embankment, resistance=unloaded,
                       loaded_resistance=loaded,
                       expansion_devices=bridge_end_devices(args.expansion_devices,
                                                            args.embankment, decks),
                       expansion_device_stiffness=args.device_stiffness)


def bridge_command(args) -> int:
    try:
        if args.braking is not None and args.load_case != "braking":
            raise ValueError("--braking goes with --load-case braking")
        model = _model(args)
        result = estimated_envelope(model, args.train_length, args.load_case, args.positions,
                                    args.spacing, load=args.braking)
    except ValueError as error:
        print(f"longtrack bridge: error: {named_as_given(str(error), 1)}", file=sys.stderr)
        return 2
    envelope = result.envelope
    worst = envelope.combined["compression"]
    checks = envelope.checks(model)
    output = {
        "deck_length_m": args.deck_length, "decks": args.decks,
        "bearing_stiffness_N_m": args.bearing_stiffness,
        "load_case": args.load_case, "resistance": args.resistance,
        "expansion_devices": args.expansion_devices,
        "expansion_device_stiffness_N_m": args.device_stiffness,
        **{key: abs(envelope_value(envelope, name)) for name, key in _KEYS.items()},
        "deck_top_displacement_max_m_bending": (None if args.deck_EI is None else
                                                abs(envelope.bending_displacement.value)),
        "worst_position_m": worst.head, "worst_direction": worst.direction,
        "worst_x_m": worst.x, "positions": envelope.positions,
        "estimates": {_KEYS[name]: value for name, value in result.estimates.items()},
        "status": result.status, "limits": checks,
    }
    if args.json:
        print_json(output)
        return STATUS_EXIT_CODES[result.status]
    if result.status != STATUS_OK:
        return no_answer("bridge", result.status, "an envelope's estimate exceeds its "
                         "tolerance or a position did not settle: give a smaller --spacing")
    rows = [("deck", f"{args.decks} × {args.deck_length:g} m, ΔT_d {args.deck_dT:g} K", ""),
            ("positions (both directions)", f"{envelope.positions}", "")]
    for name, key in _STRESS_KEYS.items():
        rows.append((f"rail stress, {name.replace('.', ' ')}", f"{output[key] / 1e6:.2f}",
                     "N/mm²"))
    rows += [("bearing force, combined", f"{output['bearing_force_max_N_combined'] / 1e3:.1f}",
              "kN"),
             ("deck end displacement, train", f"{output['deck_end_displacement_max_m'] * 1e3:.3f}",
              "mm"),
             ("rail–support displacement, train",
              f"{output['relative_displacement_max_m'] * 1e3:.3f}", "mm")]
    rows += [(f"check {check['name']}", f"{check['utilisation']:.2f}",
              "pass" if check["pass"] else "FAIL") for check in checks]
    print_table(rows)
    return 0
