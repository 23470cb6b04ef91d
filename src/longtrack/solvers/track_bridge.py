"""The quasi-static track–bridge solver (UIC 774-3, #34): the rails and each deck as bars of
linear finite elements on one set of nodes, the track's bilinear resistance lumped at the rail
nodes (each half element's length on what that half rests on: the ground on the embankments,
the deck on the bridge), solved by Newton's method with the law's return mapping
(:func:`longtrack.core.resistance.return_mapping`, vectorised) in load steps.

The rail force is N = E·A·(u' − α·ΔT_r); the *additional* force is N + E·A·α·ΔT_r, the part a
continuous welded rail without the bridge would not carry, and the additional stress that over
the rails' area.  SI throughout.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from longtrack.core.bridge import TrackBridge
from longtrack.core.statuses import STATUS_NOT_CONVERGED, STATUS_OK
from longtrack.solvers.track_bridge_mesh import MAX_NODES, BridgeMesh, bars, bridge_mesh

__all__ = ["BridgeMesh", "BridgeState", "BridgeSystem", "Imposed", "bridge_mesh", "bridge_system",
           "unloaded_law", "bilinear_springs", "solve_thermal", "MAX_NODES"]

#: Newton stops when the residual is this fraction of the load's scale and no spring changed
#: between elastic and plastic.
_RESIDUAL_TOLERANCE = 1e-10
_MAX_ITERATIONS = 60


@dataclass(frozen=True)
class BridgeState:
    """The solved state of one stage.

    Attributes
    ----------
    mesh : BridgeMesh
    displacement : ndarray
        Every unknown [m]: the rail's at its nodes, then each deck's.
    plastic_slip : ndarray
        u_p [m] of every spring (the state the next stage starts from).
    rail_force : ndarray
        N [N] in each rail element (compression < 0), at the elements' middles ``x_middle``.
    additional_force : ndarray
        N + E·A·α·ΔT_r [N] per rail element.
    additional_stress : ndarray
        additional_force over the rails' area [Pa].
    relative_displacement : ndarray
        u − w [m] at every spring.
    bearing_forces : list of tuple
        Per deck, the force [N] the deck puts on each of its fixed bearings (left, right;
        None where it has none), positive toward +x.
    iterations : int
        Newton iterations over all load steps.
    status : str
        ``STATUS_OK``, or ``STATUS_NOT_CONVERGED`` where Newton's method did not settle in a
        load step (the state is then that of the last step that did).
    """

    mesh: BridgeMesh
    displacement: np.ndarray
    plastic_slip: np.ndarray
    rail_force: np.ndarray
    additional_force: np.ndarray
    additional_stress: np.ndarray
    relative_displacement: np.ndarray
    bearing_forces: list
    iterations: int
    status: str

    @property
    def x_middle(self) -> np.ndarray:
        """The middle [m] of each rail element (where rail_force is)."""
        return self.mesh.x[self.mesh.elements].mean(axis=1)

    def deck_displacement(self, deck: int) -> tuple[np.ndarray, np.ndarray]:
        """(x [m], w [m]) of deck *deck*'s nodes."""
        nodes = self.mesh.deck_nodes[deck]
        start = self.mesh.deck_offsets[deck]
        return self.mesh.x[nodes], self.displacement[start:start + nodes.size]


def bilinear_springs(relative, slip, stiffness, resistance):
    """The bilinear law at every spring (:func:`~longtrack.core.resistance.return_mapping`,
    vectorised): resistance per metre [N/m], tangent [N/m²] and the new slip [m]."""
    trial = stiffness * (relative - slip)
    plastic = np.abs(trial) > resistance
    force = np.clip(trial, -resistance, resistance)
    new_slip = np.where(plastic, relative - np.sign(trial) * resistance / stiffness, slip)
    return force, np.where(plastic, 0.0, stiffness), new_slip


@dataclass(frozen=True)
class Imposed:
    """The deck's bending under the train's vertical load, as displacements it imposes.

    Attributes
    ----------
    spring_offset : ndarray
        Per spring, the deck top's displacement beyond its axis, e_top·θ(x) [m] (0 on the
        ground).
    bearing_offset : ndarray
        Per unknown, where a fixed bearing holds the deck's bottom: the axis's displacement
        that leaves the bottom where the bearing is, e_b·θ [m] (0 elsewhere).
    """

    spring_offset: np.ndarray
    bearing_offset: np.ndarray

    def scaled(self, factor: float) -> Imposed:
        return Imposed(self.spring_offset * factor, self.bearing_offset * factor)


@dataclass(frozen=True)
class BridgeSystem:
    """A model's mesh and the parts of its equations that do not change: the bars' and the
    finite bearings' stiffness, the temperature load, the held unknowns.  Assembled once by
    :func:`bridge_system`; :meth:`equilibrium` solves it under any load and laws.

    The free unknowns are ordered along the track (each rail node, then the deck nodes at its
    place), so that every equation couples only unknowns ``band`` places apart at most: the
    tangent matrix is banded (``position``: each unknown's place, −1 if held) and each Newton
    step is a banded solve of O(n), its constant part ``constant_band`` made once."""

    model: TrackBridge
    mesh: BridgeMesh
    rows: np.ndarray
    cols: np.ndarray
    values: np.ndarray
    stiffness_matrix: object
    thermal: np.ndarray
    free: np.ndarray
    position: np.ndarray
    band: int
    constant_band: np.ndarray
    bearing_stiffness: np.ndarray
    rigid: np.ndarray

    @property
    def on_deck(self) -> np.ndarray:
        return self.mesh.spring_support >= 0

    def relative(self, displacement: np.ndarray, imposed: Imposed | None = None) -> np.ndarray:
        """u − w [m] at every spring (w the deck's top where the deck bends: *imposed*)."""
        support = self.mesh.spring_support
        under = np.where(support >= 0, displacement[np.maximum(support, 0)], 0.0)
        if imposed is not None:
            under = under + imposed.spring_offset
        return displacement[self.mesh.spring_rail] - under

    def internal(self, displacement, slip, stiffness, resistance, load,
                 imposed: Imposed | None = None) -> np.ndarray:
        """K·U − F plus every spring's force, at every unknown [N]: zero at the free ones in
        equilibrium, the support's force on the structure at the held ones."""
        return self._residual(displacement, slip, stiffness, resistance, load, imposed)[0]

    def _residual(self, displacement, slip, stiffness, resistance, load, imposed):
        """(:meth:`internal`, the springs' tangent [N/m²], their slip after the step [m]):
        the law evaluated once for both."""
        force, tangent, trial_slip = bilinear_springs(self.relative(displacement, imposed),
                                                      slip, stiffness, resistance)
        spring = force * self.mesh.spring_length
        residual = self.stiffness_matrix @ displacement - load
        if imposed is not None:  # a finite bearing holds the deck's bottom, not its axis
            residual -= self.bearing_stiffness * imposed.bearing_offset
        np.add.at(residual, self.mesh.spring_rail, spring)
        np.add.at(residual, self.mesh.spring_support[self.on_deck], -spring[self.on_deck])
        return residual, tangent, trial_slip

    def equilibrium(self, displacement, slip, stiffness, resistance, loads, imposed=None):
        """From *displacement* and the springs' *slip* [m], each load vector of *loads* [N] in
        turn (load steps), on springs of elastic slope *stiffness* [N/m²] and plastic
        resistance *resistance* [N/m] (per spring): Newton's method with the return mapping.
        *imposed*: per step, the deck's bending (:class:`Imposed`) or None.
        Returns (displacement, slip, iterations, status); where a step does not settle, the
        state of the last one that did, and ``STATUS_NOT_CONVERGED``."""
        from scipy.linalg import solve_banded

        mesh, free = self.mesh, self.free
        rail, support, on_deck = mesh.spring_rail, mesh.spring_support, self.on_deck
        scale = max(float(np.max(np.abs(self.thermal))),
                    float(np.max(resistance)) * mesh.x[-1])
        displacement, iterations = displacement.copy(), 0
        places = self.position[free]
        stiffest = float(np.max(np.abs(self.values)))
        for load, bent in zip(loads, imposed or [None] * len(loads), strict=True):
            settled, plastic_before = displacement.copy(), None
            if bent is not None:  # a rigid bearing holds the deck's bottom where it is
                displacement[self.rigid] = bent.bearing_offset[self.rigid]
            # The residual's floor is the rounding of the bars' forces: a very stiff deck
            # moved as a body carries forces of E_d·A_d/h·u in its equations.
            scale_now = max(scale, float(np.max(np.abs(load))), 1e-5 * stiffest * float(
                np.max(np.abs(displacement))))
            for _ in range(_MAX_ITERATIONS):
                residual, tangent, trial_slip = self._residual(displacement, slip, stiffness,
                                                               resistance, load, bent)
                plastic = tangent == 0.0
                if np.max(np.abs(residual[free])) <= _RESIDUAL_TOLERANCE * scale_now and \
                        plastic_before is not None and np.array_equal(plastic, plastic_before):
                    break
                plastic_before = plastic
                iterations += 1
                spring = tangent * mesh.spring_length
                coupled = spring[on_deck]
                matrix = self.constant_band.copy()
                _add_banded(matrix, self.position, self.band,
                            np.concatenate([rail, support[on_deck], rail[on_deck],
                                            support[on_deck]]),
                            np.concatenate([rail, support[on_deck], support[on_deck],
                                            rail[on_deck]]),
                            np.concatenate([spring, coupled, -coupled, -coupled]))
                right = np.empty(places.size)
                right[places] = residual[free]
                try:
                    change = solve_banded((self.band, self.band), matrix, right,
                                          check_finite=False)[places]
                except np.linalg.LinAlgError:  # a deck without a bearing, all of it slipping
                    return settled, slip, iterations, STATUS_NOT_CONVERGED
                if not np.all(np.isfinite(change)):
                    return settled, slip, iterations, STATUS_NOT_CONVERGED
                displacement[free] -= change
            else:
                return settled, slip, iterations, STATUS_NOT_CONVERGED
            slip = trial_slip
        return displacement, slip, iterations, STATUS_OK

    def state(self, displacement, slip, stiffness, resistance, load, iterations,
              status, imposed: Imposed | None = None) -> BridgeState:
        """The :class:`BridgeState` of a solved *displacement* under *load* (and the deck's
        bending *imposed*)."""
        model, mesh = self.model, self.mesh
        u = displacement[:mesh.x.size]
        axial = model.rail_axial_stiffness
        free_strain = model.rail_expansion_coefficient * model.rail_temperature_change
        first, second = mesh.elements.T
        rail_force = axial * ((u[second] - u[first]) / (mesh.x[second] - mesh.x[first])
                              - free_strain)
        additional = rail_force + axial * free_strain
        # A bearing's force: its spring's, or for a rigid one what the deck's equations leave.
        internal = self.internal(displacement, slip, stiffness, resistance, load, imposed)
        held_at = np.zeros(mesh.unknowns) if imposed is None else imposed.bearing_offset
        # What the deck puts on each bearing: a finite one's spring force, a rigid one's
        # reaction (what the deck's equations leave at its held unknown).
        on_bearing = np.where(np.isin(np.arange(mesh.unknowns), self.rigid), -internal,
                              self.bearing_stiffness * (displacement - held_at))
        per_deck = []
        for deck, nodes, offset in zip(model.decks, mesh.deck_nodes, mesh.deck_offsets,
                                       strict=True):
            ends = {"left": offset, "right": offset + nodes.size - 1}
            per_deck.append(tuple(float(on_bearing[ends[side]]) if side in deck.fixed_ends
                                  else None for side in ("left", "right")))
        return BridgeState(mesh, displacement, slip, rail_force, additional,
                           additional / model.rail_area, self.relative(displacement, imposed),
                           per_deck, iterations, status)


def bridge_system(model: TrackBridge, spacing: float = 0.5) -> BridgeSystem:
    """The :class:`BridgeSystem` of *model* on nodes every ≤ *spacing* [m] (a deck with no
    fixed bearing is held by the track alone)."""
    from scipy.sparse import coo_matrix

    mesh = bridge_mesh(model, spacing)
    (rows, cols, values), thermal, bearings = bars(mesh, model)
    size = mesh.unknowns
    # A rigid bearing holds its unknown; a finite one is a spring to the ground on it.
    rigid = np.array([unknown for unknown, stiffness in bearings if math.isinf(stiffness)],
                     dtype=int)
    finite = np.zeros(size)
    for unknown, stiffness in bearings:
        if not math.isinf(stiffness):
            finite[unknown] = stiffness
    springs = np.flatnonzero(finite)
    rows, cols = np.concatenate([rows, springs]), np.concatenate([cols, springs])
    values = np.concatenate([values, finite[springs]])
    free = np.setdiff1d(np.arange(size), [0, mesh.x.size - 1, *rigid])
    # Along the track: each unknown's rail node, the rail's before the decks' at one place.
    node = np.concatenate([np.arange(mesh.x.size), *mesh.deck_nodes])
    kind = np.concatenate([np.zeros(mesh.x.size, dtype=int),
                           *(np.full(nodes.size, deck + 1)
                             for deck, nodes in enumerate(mesh.deck_nodes))])
    order = free[np.lexsort((kind[free], node[free]))]
    position = np.full(size, -1)
    position[order] = np.arange(order.size)
    pairs = [(rows, cols),
             (mesh.spring_rail[mesh.spring_support >= 0],
              mesh.spring_support[mesh.spring_support >= 0])]
    band = max(int(np.max(np.abs(position[a] - position[b]), initial=0, where=(
        position[a] >= 0) & (position[b] >= 0))) for a, b in pairs)
    constant = np.zeros((2 * band + 1, order.size))
    _add_banded(constant, position, band, rows, cols, values)
    return BridgeSystem(model, mesh, rows, cols, values,
                        coo_matrix((values, (rows, cols)), shape=(size, size)).tocsr(),
                        thermal, free, position, band, constant, finite, rigid)


def _add_banded(matrix, position, band, rows, cols, values) -> None:
    """Add the entries (rows, cols, values) between free unknowns into *matrix*, the
    LAPACK band storage (``scipy.linalg.solve_banded``) of half-bandwidth *band* over the
    unknowns' places *position*."""
    row, col = position[rows], position[cols]
    keep = (row >= 0) & (col >= 0)
    np.add.at(matrix, (band + row[keep] - col[keep], col[keep]), values[keep])


def unloaded_law(system: BridgeSystem) -> tuple[np.ndarray, np.ndarray]:
    """(k [N/m²], r_max [N/m]) of every spring under the model's unloaded resistance."""
    count = system.mesh.spring_length.size
    resistance = system.model.resistance
    return (np.full(count, resistance.stiffness),
            np.full(count, resistance.plastic_resistance))


def solve_thermal(model: TrackBridge, spacing: float = 0.5, steps: int = 10,
                  system: BridgeSystem | None = None) -> BridgeState:
    """Stage 1 of UIC 774-3's staged analysis: the unloaded track and the decks under their
    temperature changes ΔT_r, ΔT_d, applied in *steps* equal load steps from rest, on nodes
    every ≤ *spacing* [m] (or on *system*, assembled for *model* already).

    The rail is held at both far ends of the embankments; a rigid fixed bearing holds its
    deck end, a finite one (K) is a spring to the ground.
    """
    if not (isinstance(steps, int) and 1 <= steps <= 1000):
        raise ValueError(f"steps must be an integer within 1–1000, got {steps!r}")
    system = system or bridge_system(model, spacing)
    stiffness, resistance = unloaded_law(system)
    start = np.zeros(system.mesh.unknowns)
    displacement, slip, iterations, status = system.equilibrium(
        start, np.zeros(stiffness.size), stiffness, resistance,
        [system.thermal * (step / steps) for step in range(1, steps + 1)])
    return system.state(displacement, slip, stiffness, resistance, system.thermal, iterations,
                        status)
