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


#: The options that take a value per deck, in the order _model reads them.
_PER_DECK = ("--deck-length", "--bearing-stiffness", "--fixed-bearing", "--deck-dT")


def _dest(flag: str) -> str:
    """The name argparse keeps *flag*'s value under."""
    return flag[2:].replace("-", "_")


def _per_deck(args) -> dict[str, tuple]:
    """Each per-deck option's value for every deck, left to right (by flag): one value for
    all, or one per deck (their count --decks where given)."""
    counts = {flag: len(getattr(args, _dest(flag))) for flag in _PER_DECK}
    several = {flag: count for flag, count in counts.items() if count > 1}
    if args.decks is not None:
        wrong = [flag for flag, count in several.items() if count != args.decks]
        if wrong:
            raise ValueError(f"{wrong[0]}: {several[wrong[0]]} values for --decks "
                             f"{args.decks}; give one value for every deck or one per deck")
    elif len(set(several.values())) > 1:
        (first, one), (second, other) = list(several.items())[:2]
        raise ValueError(f"{second}: {other} values, but {first} gives {one} decks; give "
                         "each per-deck option one value for every deck or one per deck")
    decks = args.decks or max(several.values(), default=1)
    return {flag: getattr(args, _dest(flag)) * (decks if counts[flag] == 1 else 1)
            for flag in _PER_DECK}


def _model(args) -> TrackBridge:
    unloaded, loaded = RESISTANCE_PRESETS[args.resistance]
    if (args.deck_top or args.deck_bearing) and args.deck_EI is None:
        raise ValueError("--deck-top and --deck-bearing go with --deck-EI")
    each = _per_deck(args)
    decks = tuple(Deck(length, args.deck_EA, args.deck_alpha, heated, bearing, stiffness,
                       args.deck_EI, args.deck_top, args.deck_bearing)
                  for length, stiffness, bearing, heated in zip(*each.values(), strict=True))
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
        "deck_length_m": [deck.length for deck in model.decks], "decks": len(model.decks),
        "bearing_stiffness_N_m": [deck.bearing_stiffness for deck in model.decks],
        "fixed_bearing": [deck.fixed_bearing or "none" for deck in model.decks],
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
    rows = [("decks", " + ".join(f"{deck.length:g} m (ΔT_d {deck.temperature_change:g} K)"
                                 for deck in model.decks), ""),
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
