"""The track–bridge solver's mesh (#34): the rail's and each deck's nodes on one set of
coordinates, the springs of the track's resistance (each half element's length on what that
half rests on), and the bars' stiffness and temperature load.  SI throughout."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from longtrack.core.bridge import TrackBridge

__all__ = ["BridgeMesh", "mesh_plan", "check_work", "bridge_mesh", "bars", "MAX_NODES",
           "MAX_WORK"]

#: The most rail nodes a case may take (memory and work bounded before allocation).
MAX_NODES = 200_000


@dataclass(frozen=True)
class BridgeMesh:
    """The nodes and springs of a :class:`~longtrack.core.bridge.TrackBridge`.

    Attributes
    ----------
    x : ndarray
        Rail node coordinates [m] (0 at the left embankment's far end; twice at a cut).
    elements : ndarray of int, shape (n, 2)
        The rail's elements by their nodes (none across a cut).
    deck_nodes : list of ndarray
        Per deck, the indices of the rail nodes it spans (its own nodes lie at the same x).
    deck_offsets : list of int
        Per deck, the unknown index of its first node (the rail's are 0 … len(x) − 1).
    spring_rail, spring_support : ndarray of int
        Per spring, its rail unknown and the unknown it rests on (−1: the ground).
    spring_length : ndarray
        Per spring, the length of track it stands for [m].
    cuts : list of tuple
        Per rail expansion device, its two rail unknowns (the left side's end, the right's).
    """

    x: np.ndarray
    elements: np.ndarray
    deck_nodes: list
    deck_offsets: list
    spring_rail: np.ndarray
    spring_support: np.ndarray
    spring_length: np.ndarray
    cuts: list

    @property
    def unknowns(self) -> int:
        return self.x.size + sum(nodes.size for nodes in self.deck_nodes)


def mesh_plan(model: TrackBridge, spacing: float) -> tuple[list, list, list]:
    """(segment edges x [m], elements per segment, a cut at each inner edge?) of *model* on
    elements ≤ *spacing* [m]; ValueError naming the spacing beyond :data:`MAX_NODES`, counted
    before anything is allocated (a study's check calls it for every bridge)."""
    if not (math.isfinite(spacing) and spacing > 0):
        raise ValueError(f"spacing must be a finite number > 0 m, got {spacing!r}")
    edges = [0.0, model.embankment_length, *(end for _, end in model.deck_ends()),
             model.length]
    counts = [max(1, math.ceil((right - left) / spacing - 1e-9))
              for left, right in zip(edges[:-1], edges[1:], strict=False)]
    cut = [edge in model.expansion_devices for edge in edges[1:-1]]
    if sum(counts) + 1 + sum(cut) > MAX_NODES:
        raise ValueError(f"spacing {spacing:g} m gives {sum(counts) + 1} nodes over "
                         f"{model.length:g} m; at most {MAX_NODES} (give a larger spacing)")
    return edges, counts, cut


#: The most node-positions (unknowns × train positions, both directions) a staged analysis
#: may take: about two minutes on one core (2.4 µs each on the benchmark's machine).
MAX_WORK = 5e7


def check_work(model: TrackBridge, spacing: float, train_length: float, step: float) -> None:
    """ValueError, before anything is solved, where the staged analysis of *model* on elements
    ≤ *spacing* [m] with the head every *step* [m] would take more than :data:`MAX_WORK`
    node-positions (a step that is not a number > 0 is refused where the positions are
    made)."""
    if not (math.isfinite(step) and step > 0):
        return
    edges, counts, cut = mesh_plan(model, spacing)
    nodes = sum(counts) + 1 + sum(cut) + sum(count + 1 for count in counts[1:-1])  # rail, decks
    travel = model.bridge_length + train_length
    work = nodes * 2 * (math.ceil(travel / step) + 1)
    if work > MAX_WORK:
        raise ValueError(
            f"a bridge of {model.bridge_length:g} m on elements of {spacing:g} m with the train "
            f"every {step:g} m takes {work:.2g} node-positions, more than {MAX_WORK:.0e}: give "
            "a larger spacing or fewer, shorter decks")


def bridge_mesh(model: TrackBridge, spacing: float) -> BridgeMesh:
    """Nodes every ≤ *spacing* [m], each embankment and deck divided evenly, deck ends on
    nodes, the rail's node doubled where an expansion device cuts it; ValueError beyond
    :data:`MAX_NODES` (before anything is allocated)."""
    edges, counts, cut = mesh_plan(model, spacing)
    coordinates, segment_nodes, elements, element_segment, cuts = [], [], [], [], []
    for segment, (left, right, count) in enumerate(zip(edges[:-1], edges[1:], counts,
                                                       strict=True)):
        shared = segment > 0 and not cut[segment - 1]
        if segment > 0 and cut[segment - 1]:
            cuts.append((len(coordinates) - 1, len(coordinates)))
        first = len(coordinates) - 1 if shared else len(coordinates)
        coordinates.extend(np.linspace(left, right, count + 1)[1 if shared else 0:])
        nodes = np.arange(first, first + count + 1)
        segment_nodes.append(nodes)
        elements.extend(zip(nodes[:-1], nodes[1:], strict=True))
        element_segment.extend([segment] * count)
    x = np.array(coordinates)
    elements = np.array(elements)
    deck_nodes = segment_nodes[1:-1]
    offsets = list(x.size + np.concatenate([[0], np.cumsum([n.size for n in deck_nodes])[:-1]]))
    # Each element's halves stand on what its middle rests on (segments 0 and last: the
    # embankments, on the ground).
    rail, support, length = [], [], []
    for (first, second), segment in zip(elements, element_segment, strict=True):
        deck = segment - 1
        for node in (first, second):
            rail.append(node)
            on_deck = 0 <= deck < len(model.decks)
            support.append(offsets[deck] + node - deck_nodes[deck][0] if on_deck else -1)
            length.append((x[second] - x[first]) / 2)
    keys = np.array(rail) * (x.size + 10**9) + (np.array(support) + 1)
    _, first_of, inverse = np.unique(keys, return_index=True, return_inverse=True)
    return BridgeMesh(x, elements, deck_nodes, offsets, np.array(rail)[first_of],
                      np.array(support)[first_of], np.bincount(inverse, weights=length), cuts)


def bars(mesh: BridgeMesh, model: TrackBridge):
    """(rows, cols, values) of the bars' and the rail expansion devices' stiffness and the
    thermal load vector at full temperature change, and each fixed bearing as (unknown,
    stiffness)."""
    rows, cols, values = [], [], []
    load = np.zeros(mesh.unknowns)
    bearings = []

    def bar(left: np.ndarray, right: np.ndarray, lengths: np.ndarray, axial: float,
            strain: float):
        stiffness = axial / lengths
        for a, b, sign in ((left, left, 1), (right, right, 1), (left, right, -1),
                           (right, left, -1)):
            rows.append(a)
            cols.append(b)
            values.append(sign * stiffness)
        np.add.at(load, left, -axial * strain)
        np.add.at(load, right, axial * strain)

    first, second = mesh.elements.T
    bar(first, second, mesh.x[second] - mesh.x[first], model.rail_axial_stiffness,
        model.rail_expansion_coefficient * model.rail_temperature_change)
    if mesh.cuts and model.expansion_device_stiffness > 0:
        # a device: a spring of k_d between the rail's two ends (a bar of E·A/l = k_d, l = 1)
        ends = np.array(mesh.cuts).T
        bar(ends[0], ends[1], np.ones(len(mesh.cuts)), model.expansion_device_stiffness, 0.0)
    for deck, nodes, offset in zip(model.decks, mesh.deck_nodes, mesh.deck_offsets,
                                   strict=True):
        left = offset + np.arange(nodes.size - 1)
        bar(left, left + 1, np.diff(mesh.x[nodes]), deck.axial_stiffness,
            deck.expansion_coefficient * deck.temperature_change)
        for side in deck.fixed_ends:
            bearings.append((offset + (0 if side == "left" else nodes.size - 1),
                             deck.bearing_stiffness))
    return (np.concatenate(rows), np.concatenate(cols), np.concatenate(values)), load, bearings
