"""Stage 2 of UIC 774-3's staged analysis (#34): from the temperature stage's state, the train
at one position: the loaded law under it, its braking or traction load on the rail; and the
envelopes over every position in both directions.

The law switches with each spring's force kept: the new elastic branch passes through the
current point (u − u_p' = F/k_L), so a spring already slipping at 20 kN/m under the
temperature stays at that force when the train arrives, and resists up to 60 kN/m beyond it.
The other choice, restarting the loaded law from the spring's slip (F jumping to k_L·(u − u_p)),
would treble the force of every elastic spring under the train at the switch with no load to
balance it.  Each position is solved from the temperature stage's state, not from the one
before (the code's staged analysis, not a passage).  SI throughout.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from longtrack.core.bridge import TrackBridge, bridge_checks, deck_rotation
from longtrack.core.bridge_inputs import ENVELOPE_COLUMNS
from longtrack.core.resistance import CODE_LOAD_CASES
from longtrack.core.statuses import STATUS_ERROR_ABOVE_BOUND, STATUS_NOT_CONVERGED, STATUS_OK
from longtrack.solvers.track_bridge import (
    BridgeState,
    BridgeSystem,
    Imposed,
    bilinear_springs,
    bridge_system,
    solve_thermal,
    unloaded_law,
)
from longtrack.solvers.track_bridge_mesh import check_work

__all__ = ["switch_law", "TrainLoad", "bending", "solve_position", "Extreme", "TrainEnvelope",
           "train_envelope", "positions", "ENVELOPES", "envelope_value", "EstimatedEnvelope",
           "estimated_envelope", "LOAD_STEPS"]

#: The code's horizontal load cases this stage takes (core.resistance.CODE_LOAD_CASES).
LOAD_CASES = ("braking", "traction")
#: The load steps of the temperature stage and of each train position (halved on the coarse mesh).
LOAD_STEPS = (10, 4)


def switch_law(relative, slip, stiffness, resistance, new_stiffness, new_resistance):
    """The slip [m] that keeps each spring's force where its law changes to the elastic slope
    *new_stiffness* [N/m²] and resistance *new_resistance* [N/m]: u − u_p' = F/k_new, F the
    force now (at most the new resistance)."""
    force, _, _ = bilinear_springs(relative, slip, stiffness, resistance)
    return relative - np.clip(force, -new_resistance, new_resistance) / new_stiffness


@dataclass(frozen=True)
class TrainLoad:
    """The train at one position.

    Parameters
    ----------
    head : float
        x [m] of the train's head.
    direction : int
        +1 travelling toward +x, −1 toward −x.
    length : float
        L_t [m]: the loaded law acts under the whole train.
    case : str
        "braking" (the load along the travel, over the train, at most 6000 kN) or "traction"
        (against it, at the head, at most 1000 kN): EN 1991-2 §6.5.3's values.
    load : float or None
        q [N/m] instead of the case's own (its cap on the total kept).
    """

    head: float
    direction: int
    length: float = 300.0
    case: str = "braking"
    load: float | None = None

    def __post_init__(self) -> None:
        if self.direction not in (1, -1):
            raise ValueError(f"direction must be +1 or -1, got {self.direction!r}")
        if not (math.isfinite(self.length) and self.length > 0):
            raise ValueError(f"train length must be a finite number > 0 m, got {self.length!r}")
        if self.case not in LOAD_CASES:
            raise ValueError(f"case must be one of {', '.join(LOAD_CASES)}, got {self.case!r}")
        if self.load is not None and not (math.isfinite(self.load) and 0 < self.load <= 1e6):
            raise ValueError(f"load must be within (0, 10⁶] N/m, got {self.load!r}")

    def extent(self, length: float) -> tuple[float, float]:
        """(start, end) x [m] of the part of the train *length* metres long from its head."""
        other = self.head - self.direction * length
        return min(self.head, other), max(self.head, other)

    def horizontal(self) -> tuple[float, float, float]:
        """(q [N/m] toward +x, start, end [m]) of the horizontal load on the rail."""
        case = CODE_LOAD_CASES[self.case]
        if self.load is not None:
            case = dataclasses.replace(case, load=self.load)
        sign = self.direction if self.case == "braking" else -self.direction
        return sign * case.load, *self.extent(case.loaded_length(self.length))


def _nodal_load(system: BridgeSystem, load: float, start: float, end: float) -> np.ndarray:
    """The rail's consistent nodal loads [N] of *load* [N/m] over [start, end] [m]."""
    x = system.mesh.x
    first, second = system.mesh.elements.T
    left, right = np.maximum(x[first], start), np.minimum(x[second], end)
    covered = right > left
    length = x[second] - x[first]
    # ∫ of each linear shape function over the covered part, times the load.
    at_second = ((right ** 2 - left ** 2) / 2 - x[first] * (right - left)) / length
    at_first = (right - left) - at_second
    vector = np.zeros(system.mesh.unknowns)
    np.add.at(vector, first[covered], load * at_first[covered])
    np.add.at(vector, second[covered], load * at_second[covered])
    return vector


def bending(system: BridgeSystem, train: TrainLoad) -> tuple[Imposed | None, list]:
    """The decks' bending under the train's vertical load at its position: what it imposes
    (:class:`~longtrack.solvers.track_bridge.Imposed`: e_top·θ at the springs on a deck, e_b·θ
    at its fixed bearings), None where no deck with a flexural rigidity carries the train; and
    per deck end (x [m], e_b·θ(fixed) + e_top·θ(end) [m]), the deck top's displacement from
    bending alone."""
    model, mesh = system.model, system.mesh
    spring_offset = np.zeros(mesh.spring_length.size)
    bearing_offset = np.zeros(mesh.unknowns)
    start, end = train.extent(train.length)
    ends, bent = [], False
    for deck, (left, right), nodes, first in zip(model.decks, model.deck_ends(),
                                                 mesh.deck_nodes, mesh.deck_offsets,
                                                 strict=True):
        covered = (max(start, left) - left, min(end, right) - left)
        if deck.flexural_rigidity is None or model.vertical_load == 0 or \
                covered[1] <= covered[0]:
            continue
        bent = True

        def rotation(x, deck=deck, left=left, covered=covered):
            return deck_rotation(np.asarray(x) - left, deck.length, deck.flexural_rigidity,
                                 model.vertical_load, *covered)

        on = (mesh.spring_support >= first) & (mesh.spring_support < first + nodes.size)
        spring_offset[on] = deck.top_eccentricity * rotation(mesh.x[mesh.spring_rail[on]])
        for side in deck.fixed_ends:
            bearing_offset[first if side == "left" else first + nodes.size - 1] = \
                deck.bearing_eccentricity * rotation(left if side == "left" else right)
        held = left if deck.fixed_ends[0] == "left" else right
        shift = deck.bearing_eccentricity * float(rotation(held))
        ends += [(place, shift + deck.top_eccentricity * float(rotation(place)))
                 for place in (left, right)]
    return (Imposed(spring_offset, bearing_offset) if bent else None), ends


def solve_position(system: BridgeSystem, thermal: BridgeState, train: TrainLoad,
                   steps: int = 4, keep_force: bool = True,
                   deck_bending: tuple | None = None) -> BridgeState:
    """The track and decks with *train* on them, from the temperature stage's state
    *thermal*: the loaded law under the train (each spring's force kept at the switch; with
    *keep_force* false, its slip kept instead, the other choice, for comparison), then the
    horizontal load and the decks' bending under the vertical load together in *steps* equal
    steps (*deck_bending*: :func:`bending` of this train, if the caller has it)."""
    model = system.model
    stiffness, resistance = unloaded_law(system)
    start, end = train.extent(train.length)
    x = system.mesh.x[system.mesh.spring_rail]
    under = (x >= start) & (x <= end)
    loaded = model.loaded_resistance
    slip = thermal.plastic_slip.copy()
    if keep_force:
        slip[under] = switch_law(thermal.relative_displacement[under], slip[under],
                                 stiffness[under], resistance[under], loaded.stiffness,
                                 loaded.plastic_resistance)
    stiffness[under], resistance[under] = loaded.stiffness, loaded.plastic_resistance
    horizontal = _nodal_load(system, *train.horizontal())
    loads = [system.thermal + horizontal * (step / steps) for step in range(1, steps + 1)]
    imposed, _ = deck_bending or bending(system, train)
    stepped = None if imposed is None else [imposed.scaled(step / steps)
                                            for step in range(1, steps + 1)]
    displacement, slip, iterations, status = system.equilibrium(
        thermal.displacement, slip, stiffness, resistance, loads, stepped)
    return system.state(displacement, slip, stiffness, resistance, loads[-1],
                        thermal.iterations + iterations,
                        status if thermal.status == STATUS_OK else thermal.status, imposed)


def positions(model: TrackBridge, train_length: float, step: float, direction: int
              ) -> np.ndarray:
    """The head's positions x [m], every ≤ *step* [m], from the train fully off the bridge
    on the side it comes from to fully off on the other; ValueError where an embankment is
    shorter than the train."""
    if model.embankment_length < train_length:
        raise ValueError(f"track_bridge.embankment_length {model.embankment_length:g} m is "
                         f"shorter than the train ({train_length:g} m): the train must fit "
                         "on either side of the bridge")
    if not (math.isfinite(step) and 0 < step <= 5.0):
        raise ValueError(f"position step must be within (0, 5] m (UIC 774-3), got {step!r}")
    first, last = model.embankment_length, model.embankment_length + model.bridge_length
    travel = last - first + train_length
    heads = first + np.linspace(0.0, travel, math.ceil(travel / step - 1e-9) + 1)
    return heads if direction == 1 else (first + last) - heads


@dataclass(frozen=True)
class Extreme:
    """The largest value of one quantity over the positions, and where.

    Attributes
    ----------
    value : float
        In the quantity's unit (SI).
    x : float
        Where along the track [m].
    head : float
        The train's head [m] at the position it occurs for (NaN for temperature alone).
    direction : int
        +1 or −1 (0 for temperature alone).
    """

    value: float
    x: float
    head: float
    direction: int


@dataclass(frozen=True)
class TrainEnvelope:
    """The envelopes of the staged analysis over every position in both directions.

    Attributes
    ----------
    thermal, braking, combined : dict of str to Extreme
        ``compression`` (the most negative additional rail stress [Pa]) and ``tension`` (the
        most positive): for temperature alone, for the train alone (staged result minus the
        temperature stage's) and combined.
    relative_displacement : Extreme
        The largest rail–support relative displacement of the train alone [m].
    deck_displacement : Extreme
        The largest deck-end displacement of the train alone [m].
    bearing_force : Extreme
        The largest bearing force combined [N] (its x: the bearing's).
    bending_displacement : Extreme
        The largest displacement of a deck's top end from its bending alone,
        e_b·θ(fixed) + e_top·θ(end) [m] (closed form; 0 where no deck bends).
    positions : int
        How many train positions were solved (both directions).
    status : str
        ``STATUS_OK`` only if every position's equilibrium settled.
    """

    thermal: dict
    braking: dict
    combined: dict
    relative_displacement: Extreme
    deck_displacement: Extreme
    bearing_force: Extreme
    bending_displacement: Extreme
    positions: int
    status: str

    def checks(self, model: TrackBridge) -> list[dict]:
        """The code's checks of these envelopes of *model*
        (:func:`~longtrack.core.bridge.bridge_checks`): the deck's limit 30 mm where rail
        expansion devices stand at both ends of the bridge, the bending one where its decks
        bend."""
        return bridge_checks(-self.combined["compression"].value,
                             self.combined["tension"].value, self.relative_displacement.value,
                             self.deck_displacement.value, model.devices_at_both_ends,
                             self.bending_displacement.value if model.decks_bend else None)


def _stress_extremes(stress, x, head, direction, best) -> dict:
    for name, index in (("compression", int(np.argmin(stress))),
                        ("tension", int(np.argmax(stress)))):
        value = float(stress[index])
        if best.get(name) is None or (value < best[name].value if name == "compression"
                                      else value > best[name].value):
            best[name] = Extreme(value, float(x[index]), head, direction)
    return best


def _largest(value, x, head, direction, best):
    index = int(np.argmax(np.abs(value)))
    if best is None or abs(value[index]) > abs(best.value):
        return Extreme(float(value[index]), float(x[index]), head, direction)
    return best


def train_envelope(model: TrackBridge, train_length: float = 300.0, case: str = "braking",
                   step: float = 5.0, spacing: float = 0.5, load_steps: tuple = LOAD_STEPS,
                   load: float | None = None, keep_force: bool = True) -> TrainEnvelope:
    """The staged analysis of *model*: the temperature stage, then the train (*case*, a
    train *train_length* metres long) at every position ≤ *step* metres apart in both
    directions, each from the temperature stage's state; the envelopes.  *load_steps*: the
    temperature stage's and each position's load steps; *load*: q [N/m] instead of the
    case's; *keep_force*: as :func:`solve_position`."""
    system = bridge_system(model, spacing)
    thermal = solve_thermal(model, steps=load_steps[0], system=system)
    x_middle = thermal.x_middle
    # Each deck's two ends (x, unknown), in the order of BridgeState.bearing_forces.
    deck_x = np.array([system.mesh.x[nodes[index]] for nodes in system.mesh.deck_nodes
                       for index in (0, -1)])
    deck_unknowns = np.array([offset + index for nodes, offset in
                              zip(system.mesh.deck_nodes, system.mesh.deck_offsets, strict=True)
                              for index in (0, nodes.size - 1)])
    spring_x = system.mesh.x[system.mesh.spring_rail]
    braking, combined, relative, deck, bearing = {}, {}, None, None, None
    bent = Extreme(0.0, math.nan, math.nan, 0)
    status, count = thermal.status, 0
    for direction in (1, -1):
        for head in map(float, positions(model, train_length, step, direction)):
            train = TrainLoad(head, direction, train_length, case, load)
            deck_bending = bending(system, train)
            state = solve_position(system, thermal, train, load_steps[1], keep_force,
                                   deck_bending)
            for place, value in deck_bending[1]:
                if abs(value) > abs(bent.value):
                    bent = Extreme(value, place, head, direction)
            count += 1
            if state.status != STATUS_OK:
                status = STATUS_NOT_CONVERGED
            _stress_extremes(state.additional_stress - thermal.additional_stress, x_middle,
                             head, direction, braking)
            _stress_extremes(state.additional_stress, x_middle, head, direction, combined)
            relative = _largest(state.relative_displacement - thermal.relative_displacement,
                                spring_x, head, direction, relative)
            deck = _largest(state.displacement[deck_unknowns]
                            - thermal.displacement[deck_unknowns], deck_x, head, direction,
                            deck)
            forces = np.array([np.nan if force is None else force
                               for pair in state.bearing_forces for force in pair])
            known = ~np.isnan(forces)
            if known.any():
                bearing = _largest(forces[known], deck_x[known], head, direction, bearing)
    if bearing is None:  # no deck has a fixed bearing: none carries a force
        bearing = Extreme(0.0, math.nan, math.nan, 0)
    return TrainEnvelope(_stress_extremes(thermal.additional_stress, x_middle, math.nan, 0, {}),
                         braking, combined, relative, deck, bearing, bent, count, status)


#: The envelopes of a :class:`TrainEnvelope` by name, each an :class:`Extreme`.
ENVELOPES = tuple(ENVELOPE_COLUMNS)


def envelope_value(envelope: TrainEnvelope, name: str) -> float:
    """The value of envelope *name* (of :data:`ENVELOPES`) [SI]."""
    group, _, kind = name.partition(".")
    extreme = getattr(envelope, group)
    return (extreme[kind] if kind else extreme).value


@dataclass(frozen=True)
class EstimatedEnvelope:
    """A :class:`TrainEnvelope` with the error estimate of each of its values.

    Attributes
    ----------
    envelope : TrainEnvelope
        On the finer mesh and load steps.
    estimates : dict of str to float
        Per name of :data:`ENVELOPES`, ||value| − |the value on elements twice as long with
        half the load steps|| [SI], the estimate of the magnitude's error.
    status : str
        The first of the two envelopes' statuses that is not ok (an estimate from an
        unsettled solve bounds nothing), else ``STATUS_ERROR_ABOVE_BOUND`` where an estimate
        exceeds *tolerance* of the largest magnitude of its group (stresses, displacements,
        forces), else ok.
    """

    envelope: TrainEnvelope
    estimates: dict
    status: str


def estimated_envelope(model: TrackBridge, train_length: float = 300.0,
                       case: str = "braking", step: float = 5.0, spacing: float = 0.5,
                       tolerance: float = 0.05, load: float | None = None
                       ) -> EstimatedEnvelope:
    """:func:`train_envelope` on elements ≤ *spacing* [m] with :data:`LOAD_STEPS`, its estimates
    against elements twice as long with half the steps; ok only where each is within *tolerance*
    of its group's scale."""
    if not (math.isfinite(tolerance) and 0 < tolerance < 1):
        raise ValueError(f"tolerance must be within (0, 1), got {tolerance!r}")
    check_work(model, spacing, train_length, step)
    fine = train_envelope(model, train_length, case, step, spacing, LOAD_STEPS, load)
    coarse = train_envelope(model, train_length, case, step, 2 * spacing,
                            tuple(steps // 2 for steps in LOAD_STEPS), load)
    # Magnitudes compared: where a bridge is symmetric, its two directions' extremes are
    # mirror images of one size, and which sign a mesh picks is rounding.
    estimates = {name: abs(abs(envelope_value(fine, name)) - abs(envelope_value(coarse, name)))
                 for name in ENVELOPES}
    group = {name: "stress" if "." in name else name for name in ENVELOPES}
    scale = {}
    for name in ENVELOPES:
        scale[group[name]] = max(scale.get(group[name], 0.0), abs(envelope_value(fine, name)))
    within = all(estimates[name] <= tolerance * scale[group[name]] for name in ENVELOPES)
    unsettled = [envelope.status for envelope in (fine, coarse) if envelope.status != STATUS_OK]
    status = unsettled[0] if unsettled else STATUS_OK if within else STATUS_ERROR_ABOVE_BOUND
    return EstimatedEnvelope(fine, estimates, status)
