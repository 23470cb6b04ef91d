"""The track across a bridge (UIC 774-3, #34), its temperature stage: the solver against the
closed form at the end of continuous welded rail, against a mesh-free solution of the
continuous equations written here, and in its reciprocal limits."""

import dataclasses
import math
import re

import numpy as np
import pytest
from accuracy import stated

from longtrack.core.bridge import Deck, TrackBridge, breathing_end
from longtrack.core.bridge_inputs import ENVELOPE_COLUMNS, json_key
from longtrack.core.resistance import Bilinear
from longtrack.solvers.track_bridge import bridge_mesh, solve_thermal

#: A deck that does not move: far stiffer than the rails and held at both ends.
RIGID_DECK = Deck(100.0, 1e16, fixed_bearing="both")


def _cut_at(state, position):
    """The two rail unknowns at a cut at *position* [m] (left side, right side)."""
    return np.flatnonzero(np.isclose(state.mesh.x, position))


def _plastic_front(x, displacement, elastic_limit):
    """Where |u| first reaches u₀ from the left, interpolated between nodes [m]."""
    magnitude = np.abs(displacement)
    node = np.flatnonzero(magnitude >= elastic_limit)[0]
    return x[node - 1] + (elastic_limit - magnitude[node - 1]) / (
        magnitude[node] - magnitude[node - 1]) * (x[node] - x[node - 1])


@pytest.mark.parametrize("temperature_change", [50.0, -40.0])
def test_the_breathing_end_is_its_closed_form(temperature_change):
    """A rail expansion device at a deck that does not move, the rails heated or cooled: each
    side's end displacement and the length over which the resistance is plastic equal
    breathing_end's closed form (plastic zone and elastic tail matched) to 1e-6, on 0.1 m
    elements."""
    model = TrackBridge((RIGID_DECK,), rail_temperature_change=temperature_change,
                        expansion_devices=(300.0,))
    expected = breathing_end(model.rail_axial_stiffness, model.rail_expansion_coefficient,
                             temperature_change, model.resistance)
    assert expected.breathing_length > 50.0  # the plastic zone is there
    state = solve_thermal(model, spacing=0.1)
    assert state.status == "ok"
    left, right = _cut_at(state, 300.0)
    tolerance = stated(1e-6)
    assert state.displacement[left] == pytest.approx(expected.end_displacement, rel=tolerance)
    assert -state.displacement[right] == pytest.approx(expected.end_displacement,
                                                       rel=tolerance)
    front = _plastic_front(state.mesh.x[:left + 1], state.displacement[:left + 1],
                           model.resistance.elastic_limit)
    assert 300.0 - front == pytest.approx(expected.breathing_length, rel=tolerance)


def test_an_end_that_stays_elastic_is_its_closed_form():
    """5 K: E·A·α·ΔT below √(E·A·r_max·u₀), no slip; v(0) = α·ΔT/β to 1e-6 on 0.05 m."""
    model = TrackBridge((RIGID_DECK,), rail_temperature_change=5.0, expansion_devices=(300.0,))
    expected = breathing_end(model.rail_axial_stiffness, model.rail_expansion_coefficient, 5.0,
                             model.resistance)
    assert expected.breathing_length == 0.0
    state = solve_thermal(model, spacing=0.05)
    left, _ = _cut_at(state, 300.0)
    assert state.displacement[left] == pytest.approx(expected.end_displacement,
                                                     rel=stated(1e-6))
    assert np.all(state.plastic_slip == 0.0)


@pytest.mark.parametrize("device_stiffness", [2e7, 1e8, 1e9])
def test_an_expansion_device_of_stiffness_k_d_holds_the_ends_by_hand(device_stiffness):
    """Derived by hand: each elastic side of the cut, heated by ΔT, is u = ∓v·e^{−β|x − x_d|}
    (β = √(k/(E·A))), its end force E·A·(β·v − α·ΔT) the device's compression −k_d·2v, so
    v = E·A·α·ΔT/(E·A·β + 2·k_d) (α·ΔT/β at k_d = 0, the free end); to 1e-6 on 0.05 m, the
    device's force k_d·2v balancing the rail's at the cut."""
    model = TrackBridge((RIGID_DECK,), rail_temperature_change=5.0, expansion_devices=(300.0,),
                        expansion_device_stiffness=device_stiffness)
    axial, strain = model.rail_axial_stiffness, model.rail_expansion_coefficient * 5.0
    beta = math.sqrt(model.resistance.stiffness / axial)
    expected = axial * strain / (axial * beta + 2 * device_stiffness)
    state = solve_thermal(model, spacing=0.05)
    left, right = _cut_at(state, 300.0)
    assert state.displacement[left] == pytest.approx(expected, rel=stated(1e-6))
    assert state.displacement[right] == pytest.approx(-expected, rel=stated(1e-6))
    assert np.all(state.plastic_slip == 0.0)
    free = solve_thermal(TrackBridge((RIGID_DECK,), rail_temperature_change=5.0,
                                     expansion_devices=(300.0,)), spacing=0.05)
    assert state.displacement[left] < free.displacement[_cut_at(free, 300.0)[0]]


@pytest.mark.parametrize("stiffness", [-1.0, math.inf, math.nan, "stiff"])
def test_a_bad_expansion_device_stiffness_is_refused_naming_it(stiffness):
    with pytest.raises(ValueError, match="track_bridge.expansion_device_stiffness must be a "
                                         "finite number >= 0 N/m"):
        TrackBridge((RIGID_DECK,), expansion_devices=(300.0,),
                    expansion_device_stiffness=stiffness)


def _continuous_elastic(model: TrackBridge, x_rail, x_slope, x_deck):
    """The continuous equations of one deck with a fixed bearing of stiffness K at its left
    end on an elastic resistance k, solved without a mesh: on the embankments
    E·A·u'' = k·u (u = A·sinh(βx)/sinh(βE) and its mirror, held at the far ends); on the deck
    E·A·u'' = k·(u − w) and E_d·A_d·w'' = −k·(u − w), so c = E·A·u + E_d·A_d·w is linear and
    s = u − w = b₁e^{γξ} + b₂e^{−γξ}, γ² = k(1/(E·A) + 1/(E_d·A_d)); u, u' continuous at the
    deck ends, E_d·A_d·(w' − α_d·ΔT_d) = K·w at the bearing (K = 0: a deck without one) and
    w' = α_d·ΔT_d at the free end.
    Returns u at *x_rail*, u' at *x_slope*, w at *x_deck* and the bearing's force K·w."""
    (deck,) = model.decks
    bearing_stiffness = deck.bearing_stiffness if deck.fixed_ends else 0.0
    axial, deck_axial, k = model.rail_axial_stiffness, deck.axial_stiffness, \
        model.resistance.stiffness
    embankment, length = model.embankment_length, deck.length
    beta = math.sqrt(k / axial)
    gamma = math.sqrt(k * (1 / axial + 1 / deck_axial))
    total = axial + deck_axial
    strain = deck.expansion_coefficient * deck.temperature_change
    coth = 1 / math.tanh(beta * embankment)

    def deck_rows(xi):  # u, u', w, w' as rows over the unknowns (A, B, c0, c1, b1, b2)
        grow, decay = math.exp(gamma * (xi - length)), math.exp(-gamma * xi)
        s, ds = [grow, decay], [gamma * grow, -gamma * decay]
        u = np.array([0, 0, 1 / total, xi / total, *(deck_axial / total * v for v in s)])
        du = np.array([0, 0, 0, 1 / total, *(deck_axial / total * v for v in ds)])
        w = np.array([0, 0, 1 / total, xi / total, *(-axial / total * v for v in s)])
        dw = np.array([0, 0, 0, 1 / total, *(-axial / total * v for v in ds)])
        return u, du, w, dw

    u0, du0, w0, dw0 = deck_rows(0.0)
    u1, du1, w1, dw1 = deck_rows(length)
    matrix = np.array([
        u0 - [1, 0, 0, 0, 0, 0],                       # u(E) = A
        u1 - [0, 1, 0, 0, 0, 0],                       # u(E + L) = B
        du0 - [beta * coth, 0, 0, 0, 0, 0],            # u' continuous at E
        du1 + [0, beta * coth, 0, 0, 0, 0],            # u' continuous at E + L
        deck_axial * dw0 - bearing_stiffness * w0,     # the bearing
        dw1,                                           # the free end
    ])
    rhs = np.array([0, 0, 0, 0, deck_axial * strain, strain])
    a, b, *deck_constants = np.linalg.solve(matrix, rhs)
    constants = [a, b, *deck_constants]

    def rail(x, slope):
        value = np.empty_like(x)
        left, right = x <= embankment, x >= embankment + length
        on = ~left & ~right
        shape = np.cosh if slope else np.sinh
        value[left] = a * (beta if slope else 1) * shape(beta * x[left]) / np.sinh(
            beta * embankment)
        value[right] = b * (-beta if slope else 1) * shape(
            beta * (model.length - x[right])) / np.sinh(beta * embankment)
        value[on] = [deck_rows(xi - embankment)[int(slope)] @ constants for xi in x[on]]
        return value

    w = np.array([deck_rows(xi - embankment)[2] @ constants for xi in x_deck])
    return rail(x_rail, False), rail(x_slope, True), w, bearing_stiffness * w[0]


def test_a_heated_deck_on_an_elastic_track_is_the_mesh_free_solution():
    """A 60 m deck on a 600 MN/m bearing heated by 20 K, the track's resistance elastic (its
    slip force out of reach): rail and deck displacements, the rail force and the bearing's
    force equal the continuous equations' exact solution to 1e-4 on 0.25 m elements."""
    deck = Deck(60.0, 210e9 * 0.74, temperature_change=20.0, bearing_stiffness=600e6)
    model = TrackBridge((deck,), resistance=Bilinear(1e12, 1e5))  # k = 10⁷ N/m², elastic
    state = solve_thermal(model, spacing=0.25, steps=1)
    x_deck, w = state.deck_displacement(0)
    u_exact, slope_exact, w_exact, bearing = _continuous_elastic(model, state.mesh.x,
                                                                 state.x_middle, x_deck)
    u = state.displacement[:state.mesh.x.size]
    tolerance = stated(1e-4)
    assert np.max(np.abs(u - u_exact)) <= tolerance * np.max(np.abs(u_exact))
    assert np.max(np.abs(w - w_exact)) <= tolerance * np.max(np.abs(w_exact))
    force_exact = model.rail_axial_stiffness * slope_exact
    assert np.max(np.abs(state.rail_force - force_exact)) <= tolerance * np.max(
        np.abs(force_exact))
    assert state.bearing_forces[0][0] == pytest.approx(bearing, rel=tolerance)
    assert np.max(np.abs(w_exact)) > 1e-3  # the deck does move


def test_a_deck_without_a_fixed_bearing_on_an_elastic_track_is_the_mesh_free_solution():
    """A 60 m deck on movable bearings only, heated by 20 K, held by the elastic track alone:
    rail and deck displacements and the rail force equal the continuous equations' exact
    solution with no bearing (K = 0) to 1e-4 on 0.25 m elements; the deck expands about its
    middle."""
    deck = Deck(60.0, 210e9 * 0.74, temperature_change=20.0, fixed_bearing=None)
    model = TrackBridge((deck,), resistance=Bilinear(1e12, 1e5))  # k = 10⁷ N/m², elastic
    state = solve_thermal(model, spacing=0.25, steps=1)
    x_deck, w = state.deck_displacement(0)
    u_exact, slope_exact, w_exact, bearing = _continuous_elastic(model, state.mesh.x,
                                                                 state.x_middle, x_deck)
    tolerance = stated(1e-4)
    u = state.displacement[:state.mesh.x.size]
    assert np.max(np.abs(u - u_exact)) <= tolerance * np.max(np.abs(u_exact))
    assert np.max(np.abs(w - w_exact)) <= tolerance * np.max(np.abs(w_exact))
    force_exact = model.rail_axial_stiffness * slope_exact
    assert np.max(np.abs(state.rail_force - force_exact)) <= tolerance * np.max(
        np.abs(force_exact))
    assert bearing == 0.0 and state.bearing_forces == [(None, None)]
    assert w_exact[0] == pytest.approx(-w_exact[-1], rel=1e-9) and w_exact[-1] > 1e-3


def test_a_deck_without_a_fixed_bearing_is_held_by_the_track_alone():
    """A heated deck on movable bearings only under a braking train, the code's ballast
    slipping: its bearing envelope is 0, and though the bridge is symmetric about its middle
    (the two directions' extremes mirror images of one size) the estimates bound the change
    to elements of 0.25 m; its bending is refused.  (That the ground then carries the whole
    train's load: test_the_train_load_is_carried_by_the_ground_and_the_bearing.)"""
    from longtrack.solvers.track_bridge_train import estimated_envelope, train_envelope

    model = _heated_deck(None)
    estimated = estimated_envelope(model, spacing=0.5)
    assert estimated.status == "ok" and estimated.envelope.bearing_force.value == 0.0
    finer = train_envelope(model, spacing=0.25, load_steps=(20, 8))
    for name in ("deck_displacement", "relative_displacement"):
        change = abs(abs(getattr(finer, name).value)
                     - abs(getattr(estimated.envelope, name).value))
        assert change <= estimated.estimates[name], name
    with pytest.raises(ValueError, match="without a fixed bearing is solved without its bend"):
        Deck(60.0, 1e11, fixed_bearing=None, flexural_rigidity=1e12)


def test_a_deck_without_track_resistance_expands_freely():
    """r_max → 0: the deck's free end moves α_d·ΔT_d·L_d from its rigid bearing, the rail
    stays at rest (no additional stress)."""
    deck = Deck(60.0, 210e9 * 0.74, temperature_change=35.0)
    model = TrackBridge((deck,), resistance=Bilinear(1e-6))
    state = solve_thermal(model)
    _, w = state.deck_displacement(0)
    assert w[0] == 0.0
    assert w[-1] == pytest.approx(1.2e-5 * 35.0 * 60.0, rel=1e-9)
    assert np.max(np.abs(state.additional_stress)) < 1.0  # Pa, against tens of N/mm²


@pytest.mark.parametrize("lengths", [(60.0,), (60.0, 40.0)])
def test_a_deck_held_at_both_ends_at_the_rails_temperature_is_the_plain_rail(lengths):
    """ΔT_d = ΔT_r and both bearings rigid, one deck or two in a row: no deck can move, so the
    rail is a continuous welded rail without a bridge (u = 0, N = −E·A·α·ΔT, no additional
    force), and each bearing holds its deck's restrained force E_d·A_d·α_d·ΔT_d."""
    decks = tuple(Deck(length, 210e9 * 0.74, temperature_change=35.0, fixed_bearing="both")
                  for length in lengths)
    model = TrackBridge(decks, rail_temperature_change=35.0)
    state = solve_thermal(model)
    assert np.max(np.abs(state.displacement)) < 1e-15
    restrained = model.rail_axial_stiffness * 1.2e-5 * 35.0
    assert state.rail_force == pytest.approx(np.full_like(state.rail_force, -restrained),
                                             rel=1e-12)
    assert np.max(np.abs(state.additional_force)) <= 1e-9 * restrained
    assert len(state.bearing_forces) == len(decks)
    for deck, forces in zip(decks, state.bearing_forces, strict=True):
        held = deck.axial_stiffness * 1.2e-5 * 35.0
        assert forces == pytest.approx((-held, held), rel=1e-9)


@pytest.mark.parametrize("change, message", [
    ({"length": 0.5}, "deck.length must be within 1–1000 m"),
    ({"temperature_change": 150.0}, "deck.temperature_change must be within ±100 K"),
    ({"fixed_bearing": "middle"}, "deck.fixed_bearing must be 'left', 'right', 'both'"),
    ({"bearing_stiffness": -1.0}, "deck.bearing_stiffness must be a number > 0"),
    ({"axial_stiffness": math.nan}, "deck.axial_stiffness must be a finite number > 0")])
def test_a_bad_deck_is_refused_naming_its_field(change, message):
    with pytest.raises(ValueError, match=message):
        Deck(**{"length": 60.0, "axial_stiffness": 1e11, **change})


def test_a_bad_track_bridge_is_refused_before_any_work():
    deck = Deck(60.0, 1e11)
    with pytest.raises(ValueError, match="embankment_length must be 100 m or more"):
        TrackBridge((deck,), embankment_length=50.0)
    with pytest.raises(ValueError, match=r"expansion_devices: 310.0 m is not at a deck end "
                                         r"\(300, 360 m\)"):
        TrackBridge((deck,), expansion_devices=(310.0,))
    with pytest.raises(ValueError, match="at most 200000"):
        bridge_mesh(TrackBridge((deck,)), 1e-3)
    with pytest.raises(ValueError, match="expansion_device_stiffness goes with "
                                         "track_bridge.expansion_devices"):
        TrackBridge((deck,), expansion_device_stiffness=1e8)
    with pytest.raises(ValueError, match="deck.fixed_bearing must be 'left', 'right', 'both' "
                                         "or None"):
        Deck(60.0, 1e11, fixed_bearing="middle")


# The train's stage (solvers/track_bridge_train.py).

def test_a_spring_past_its_limit_switched_to_the_loaded_law_and_unloaded_by_hand():
    """k = 10⁷ N/m² (20 kN/m at 2 mm) pushed to 3 mm slips 1 mm at 20 kN/m; switched to the
    loaded law (60 kN/m at 2 mm, k_L = 3·10⁷) its force stays 20 kN/m, so its slip becomes
    3 − 20/30 = 2.333… mm; pushed on to 5 mm it holds 60 kN/m (slip 3 mm); unloaded to 0 it
    reverses through the elastic branch and slips back: −60 kN/m, slip 2 mm."""
    from longtrack.solvers.track_bridge import bilinear_springs
    from longtrack.solvers.track_bridge_train import switch_law

    k, r, k_loaded, r_loaded = 1e7, 20e3, 3e7, 60e3
    force, _, slip = bilinear_springs(np.array([3e-3]), np.array([0.0]), k, r)
    assert (force[0], slip[0]) == pytest.approx((20e3, 1e-3), rel=1e-12)
    slip = switch_law(np.array([3e-3]), slip, k, r, k_loaded, r_loaded)
    assert slip[0] == pytest.approx(3e-3 - 20e3 / 3e7, rel=1e-12)
    force, _, _ = bilinear_springs(np.array([3e-3]), slip, k_loaded, r_loaded)
    assert force[0] == pytest.approx(20e3, rel=1e-12)
    force, _, slip = bilinear_springs(np.array([5e-3]), slip, k_loaded, r_loaded)
    assert (force[0], slip[0]) == pytest.approx((60e3, 3e-3), rel=1e-12)
    force, tangent, slip = bilinear_springs(np.array([0.0]), slip, k_loaded, r_loaded)
    assert (force[0], tangent[0], slip[0]) == pytest.approx((-60e3, 0.0, 2e-3), rel=1e-12)


def test_braking_on_an_elastic_embankment_is_the_closed_form():
    """20 kN/m of braking over 300 m of a 1000 m embankment on an elastic k: the rail's
    displacement and force equal the bar on an elastic foundation under a uniform load over
    [x₁, x₂] (the integral of its Green's function q/(2√(k·E·A))·e^{−β|x−s|}):
    u = q/(2k)·(2 − e^{−β(x−x₁)} − e^{−β(x₂−x)}) inside, q/(2k)·|e^{−β|x−x₁|} − e^{−β|x₂−x|}|
    outside, u' = q·β/(2k)·(e^{−β|x−x₁|} − e^{−β|x₂−x|}) everywhere, to 10⁻⁵ on 0.25 m
    elements."""
    from longtrack.solvers.track_bridge import bridge_system
    from longtrack.solvers.track_bridge_train import TrainLoad, solve_position

    elastic = Bilinear(1e12, 1e5)  # k = 10⁷ N/m², its slip force out of reach
    model = TrackBridge((RIGID_DECK,), embankment_length=1000.0, resistance=elastic,
                        loaded_resistance=elastic)
    system = bridge_system(model, 0.25)
    thermal = solve_thermal(model, system=system)
    state = solve_position(system, thermal, TrainLoad(700.0, 1, 300.0))
    q, k = 20e3, elastic.stiffness
    beta = math.sqrt(k / model.rail_axial_stiffness)
    x = state.mesh.x[:1 + np.flatnonzero(state.mesh.x <= 1000.0)[-1]]
    start, end = 400.0, 700.0

    def exact(x, slope):
        near, far = np.exp(-beta * np.abs(x - start)), np.exp(-beta * np.abs(end - x))
        if slope:  # the same expression inside and on both tails
            return q / (2 * k) * beta * (near - far)
        inside = (x >= start) & (x <= end)
        return q / (2 * k) * np.where(inside, 2 - near - far, np.abs(near - far))

    u = state.displacement[:x.size]
    assert np.max(np.abs(u - exact(x, False))) <= stated(1e-5) * q / k
    middle = state.x_middle[state.x_middle < 1000.0]
    force = state.rail_force[:middle.size]
    exact_force = model.rail_axial_stiffness * exact(middle, True)
    assert np.max(np.abs(force - exact_force)) <= stated(1e-5) * np.max(np.abs(exact_force))
    assert np.max(np.abs(u)) == pytest.approx(q / k, rel=1e-3)  # the middle of the load


def _heated_deck(fixed="left"):
    return TrackBridge((Deck(60.0, 210e9 * 0.74, temperature_change=35.0, fixed_bearing=fixed,
                             bearing_stiffness=600e6),))


@pytest.mark.parametrize("case, fixed", [("braking", "left"), ("traction", "left"),
                                         ("braking", None), ("braking", "two decks")])
def test_the_train_load_is_carried_by_the_ground_and_the_bearing(case, fixed):
    """Over a heated deck with the track slipping, the train's horizontal load equals what
    the ground's springs and the bearings take beyond the temperature stage, to 10⁻⁹; a deck
    on movable bearings only (no fixed one) passes all of it to the ground; two decks in a row
    (40 m fixed at its left end, 30 m at its right) share it with their two bearings."""
    from longtrack.core.resistance import CODE_LOAD_CASES
    from longtrack.solvers.track_bridge import bridge_system
    from longtrack.solvers.track_bridge_train import TrainLoad, solve_position

    model = _heated_deck(fixed) if fixed != "two decks" else TrackBridge((
        Deck(40.0, 210e9 * 0.74, temperature_change=35.0, bearing_stiffness=600e6),
        Deck(30.0, 210e9 * 0.74, temperature_change=35.0, fixed_bearing="right",
             bearing_stiffness=900e6)))
    system = bridge_system(model)
    thermal = solve_thermal(model, system=system)
    train = TrainLoad(400.0, 1, 300.0, case)
    state = solve_position(system, thermal, train)
    assert state.status == "ok"

    def taken(state, loaded):
        """What the ground (its springs and the rail's holds at the far ends) and the
        bearing take from the structure [N, toward +x]."""
        from longtrack.solvers.track_bridge import bilinear_springs

        stiffness = np.where(loaded, model.loaded_resistance.stiffness,
                             model.resistance.stiffness)
        resistance = np.where(loaded, model.loaded_resistance.plastic_resistance,
                              model.resistance.plastic_resistance)
        force = bilinear_springs(state.relative_displacement, state.plastic_slip, stiffness,
                                 resistance)[0] * state.mesh.spring_length
        ends = np.isin(state.mesh.spring_rail, (0, state.mesh.x.size - 1))
        ground = (state.mesh.spring_support < 0) & ~ends  # an end's spring goes to its hold
        holds = state.rail_force[0] - state.rail_force[-1]
        bearings = [bearing for pair in state.bearing_forces for bearing in pair
                    if bearing is not None]
        return float(np.sum(force[ground])) + holds + sum(bearings)

    x = state.mesh.x[state.mesh.spring_rail]
    under = (x >= 100.0) & (x <= 400.0)
    expected = CODE_LOAD_CASES[case].load * CODE_LOAD_CASES[case].loaded_length(300.0)
    sign = 1 if case == "braking" else -1
    carried = taken(state, under) - taken(thermal, np.zeros_like(under))
    assert carried == pytest.approx(sign * expected, rel=1e-9)
    assert np.any(np.abs(state.relative_displacement) > model.resistance.elastic_limit)


def test_a_mirrored_bridge_travelled_the_other_way_has_the_same_envelopes():
    """The fixed bearing on the other end and the train the other way: every envelope's
    value the same (to 10⁻⁹ of itself), at the mirrored place (within an element)."""
    from longtrack.solvers.track_bridge_train import train_envelope

    left = train_envelope(_heated_deck("left"), step=5.0, spacing=1.0)
    right = train_envelope(_heated_deck("right"), step=5.0, spacing=1.0)
    length = _heated_deck().length
    for name in ("thermal", "braking", "combined"):
        for kind in ("compression", "tension"):
            one, other = getattr(left, name)[kind], getattr(right, name)[kind]
            assert other.value == pytest.approx(one.value, rel=1e-9), (name, kind)
            # at the mirrored place, within an element (two elements either side of a deck
            # end can hold the same extreme to rounding)
            assert abs(other.x - (length - one.x)) <= 1.0 + 1e-9
    for name in ("relative_displacement", "deck_displacement", "bearing_force"):
        one, other = getattr(left, name), getattr(right, name)
        assert abs(other.value) == pytest.approx(abs(one.value), rel=1e-9), name
    # The code's checks read the model: the deck's limit under braking is 30 mm only where
    # rail expansion devices stand at both ends of the bridge (UIC 774-3), 5 mm otherwise.
    both = dataclasses.replace(_heated_deck("left"), expansion_devices=(300.0, 360.0))
    one = dataclasses.replace(_heated_deck("left"), expansion_devices=(300.0,))
    for model, limit in ((_heated_deck("left"), 5e-3), (one, 5e-3), (both, 30e-3)):
        (deck_check,) = [check for check in left.checks(model)
                         if check["name"] == "deck_displacement_braking"]
        assert deck_check["limit"] == limit
        assert deck_check["utilisation"] == pytest.approx(abs(left.deck_displacement.value)
                                                          / limit, rel=1e-12)
    assert left.positions == right.positions == 2 * (60 // 5 + 300 // 5 + 1)
    assert left.combined["compression"].value < left.thermal["compression"].value < 0


def test_each_envelope_moves_by_less_than_its_estimate_when_mesh_and_load_steps_halve():
    """The estimate of each envelope (the change from elements twice as long with half the
    load steps) bounds what halving the elements and the load steps once more changes it by;
    a tolerance below the estimates makes the case error_above_bound, not ok."""
    from longtrack.solvers.track_bridge_train import (
        ENVELOPES,
        envelope_value,
        estimated_envelope,
        train_envelope,
    )

    model = _heated_deck()
    estimated = estimated_envelope(model, spacing=1.0)
    assert estimated.status == "ok"
    finer = train_envelope(model, spacing=0.5, load_steps=(20, 8))
    for name in ENVELOPES:
        change = abs(envelope_value(finer, name) - envelope_value(estimated.envelope, name))
        assert 0 < estimated.estimates[name] and change <= estimated.estimates[name], name
    tight = estimated_envelope(model, spacing=1.0, tolerance=1e-4)
    assert tight.status == "error_above_bound"


def test_the_bridge_command_gives_the_envelopes_with_their_checks(capsys):
    """``longtrack bridge --json``: SI keys, the library's envelopes (magnitudes) and
    estimates, and each of the code's checks with its limit (72 N/mm² compression, 4 mm)."""
    import json

    from longtrack.cli import main
    from longtrack.solvers.track_bridge_train import estimated_envelope

    assert main(["bridge", "--json", "--spacing", "1.0", "--deck-dT", "35"]) == 0
    output = json.loads(capsys.readouterr().out)
    expected = estimated_envelope(_heated_deck(), spacing=1.0)
    combined = expected.envelope.combined
    assert output["rail_stress_compression_max_Pa_combined"] == -combined["compression"].value
    assert output["rail_stress_tension_max_Pa_thermal"] == \
        expected.envelope.thermal["tension"].value
    assert output["estimates"]["relative_displacement_max_m"] == \
        expected.estimates["relative_displacement"]
    assert output["worst_position_m"] == combined["compression"].head
    assert output["status"] == "ok" and output["positions"] == expected.envelope.positions
    checks = {check["name"]: check for check in output["limits"]}
    stress = checks["rail_stress_compression_combined"]
    assert (stress["limit"], stress["pass"]) == (72e6, True)
    assert stress["utilisation"] == pytest.approx(-combined["compression"].value / 72e6)
    assert checks["relative_displacement_braking"]["limit"] == 4e-3


def test_the_bridge_command_and_a_study_take_expansion_devices(capsys):
    """``--expansion-devices both --device-stiffness K_D`` and a study's ``expansion_devices:
    both``: the library's bridge with devices at both deck ends holding the rail with k_d,
    its deck checked against 30 mm (5 mm without); the command and the study give every
    envelope of one bridge alike, under one record (#32)."""
    import json

    from longtrack.cli import main
    from longtrack.solvers.track_bridge_train import estimated_envelope
    from longtrack.studies.bridges import bridge_units
    from longtrack.studies.kinds import STUDY_KINDS

    assert main(["bridge", "--json", "--spacing", "1.0", "--expansion-devices", "both",
                 "--device-stiffness", "5e7", "--train-length", "100"]) == 0
    output = json.loads(capsys.readouterr().out)
    model = dataclasses.replace(_heated_deck(), expansion_devices=(300.0, 360.0),
                                expansion_device_stiffness=5e7)
    expected = estimated_envelope(model, train_length=100.0, spacing=1.0)
    assert output["rail_stress_tension_max_Pa_combined"] == \
        expected.envelope.combined["tension"].value
    assert output["expansion_devices"] == "both"
    assert output["expansion_device_stiffness_N_m"] == 5e7
    checks = {check["name"]: check for check in output["limits"]}
    assert checks["deck_displacement_braking"]["limit"] == 30e-3
    kind = STUDY_KINDS["bridges"]
    for devices, limit in (("both", 30e-3), ("none", 5e-3)):
        settings = kind.settings(_bridges_config(deck_length_m=[60.0], expansion_devices=devices,
                                                 train_length_m=100.0), "spans")
        row = kind.table(settings).iloc[0]
        assert row["utilisation_deck_displacement_braking"] == pytest.approx(
            row["deck_end_displacement_max"] / limit, rel=1e-12)
    # The same bridge: the command's JSON and the study's row hold every envelope and its
    # estimate under one record's column and unit.
    units = bridge_units(settings)
    row = kind.table(kind.settings(_bridges_config(
        deck_length_m=[60.0], expansion_devices="both", expansion_device_stiffness_N_m=5e7,
        train_length_m=100.0), "spans")).iloc[0]
    assert len(ENVELOPE_COLUMNS) == 9
    for column, unit in ENVELOPE_COLUMNS.values():
        assert units[column] == units[f"{column}_estimate"] == unit
        assert output[json_key(column, unit)] == row[column], column
        assert output["estimates"][json_key(column, unit)] == row[f"{column}_estimate"], column


def test_the_bridge_command_and_a_study_take_several_decks(capsys):
    """``--decks 2`` and a study's ``deck_count: 2``: the library's two equal decks in a row,
    each on its own fixed bearing; expansion devices go at the ends of the bridge, not between
    its decks."""
    import json

    from longtrack.cli import main
    from longtrack.core.bridge_inputs import bridge_end_devices
    from longtrack.solvers.track_bridge_train import estimated_envelope
    from longtrack.studies.kinds import STUDY_KINDS

    argv = ["bridge", "--json", "--spacing", "1.0", "--deck-length", "30", "--decks", "2",
            "--train-length", "100"]
    assert main(argv) == 0
    output = json.loads(capsys.readouterr().out)
    deck = Deck(30.0, 210e9 * 0.74, temperature_change=35.0, bearing_stiffness=600e6)
    expected = estimated_envelope(TrackBridge((deck, deck)), train_length=100.0, spacing=1.0)
    assert bridge_end_devices("both", 300.0, (deck, deck)) == (300.0, 360.0)
    assert bridge_end_devices("right", 300.0, (deck, deck)) == (360.0,)
    assert output["rail_stress_compression_max_Pa_combined"] == \
        -expected.envelope.combined["compression"].value
    assert output["bearing_force_max_N_combined"] == abs(expected.envelope.bearing_force.value)
    assert output["decks"] == 2
    kind = STUDY_KINDS["bridges"]
    row = kind.table(kind.settings(_bridges_config(deck_length_m=[30.0], deck_count=2,
                                                   train_length_m=100.0), "spans")).iloc[0]
    assert row["rail_stress_compression_max_combined"] == \
        output["rail_stress_compression_max_Pa_combined"]
    with pytest.raises(SystemExit) as refused:
        main(["bridge", "--decks", "0"])
    assert refused.value.code == 2
    assert "--decks: must be a whole number of decks, 1–20" in capsys.readouterr().err


def test_the_bridge_command_takes_decks_that_differ(capsys):
    """#34: per-deck values, comma-separated, left to right (``--deck-length 30,60
    --fixed-bearing left,right --bearing-stiffness 6e8,1e9 --deck-dT 35,20``): the library's
    two different decks, every envelope equal; a count that does not match is refused in
    one line naming the option."""
    import json

    from longtrack.cli import main
    from longtrack.core.statuses import STATUS_EXIT_CODES
    from longtrack.solvers.track_bridge_train import envelope_value, estimated_envelope

    code = main(["bridge", "--json", "--spacing", "1.0", "--train-length", "100",
                 "--deck-length", "30,60", "--fixed-bearing", "left,right",
                 "--bearing-stiffness", "6e8,1e9", "--deck-dT", "35,20"])
    output = json.loads(capsys.readouterr().out)
    decks = (Deck(30.0, 210e9 * 0.74, temperature_change=35.0, fixed_bearing="left",
                  bearing_stiffness=600e6),
             Deck(60.0, 210e9 * 0.74, temperature_change=20.0, fixed_bearing="right",
                  bearing_stiffness=1e9))
    expected = estimated_envelope(TrackBridge(decks), train_length=100.0, spacing=1.0)
    assert output["status"] == expected.status and code == STATUS_EXIT_CODES[expected.status]
    assert output["decks"] == 2 and output["deck_length_m"] == [30.0, 60.0]
    assert output["fixed_bearing"] == ["left", "right"]
    for name, (column, unit) in ENVELOPE_COLUMNS.items():
        assert output[json_key(column, unit)] == abs(envelope_value(expected.envelope, name))
    for argv, message in (
            (["--deck-length", "30,60", "--bearing-stiffness", "6e8,1e9,2e9"],
             "--bearing-stiffness: 3 values, but --deck-length gives 2 decks"),
            (["--decks", "3", "--deck-length", "30,60"], "--deck-length: 2 values for --decks 3")):
        assert main(["bridge", *argv]) == 2
        error = capsys.readouterr().err
        assert message in error and len(error.strip().splitlines()) == 1


def test_the_bridge_command_and_a_study_take_a_deck_without_a_fixed_bearing(capsys):
    """``--fixed-bearing none`` and a study's ``fixed_bearing: none``: the library's deck on
    movable bearings only, its bearing force 0, the row ok."""
    import json

    from longtrack.cli import main
    from longtrack.solvers.track_bridge_train import estimated_envelope
    from longtrack.studies.kinds import STUDY_KINDS

    assert main(["bridge", "--json", "--spacing", "1.0", "--fixed-bearing", "none",
                 "--train-length", "100"]) == 0
    output = json.loads(capsys.readouterr().out)
    expected = estimated_envelope(_heated_deck(None), train_length=100.0, spacing=1.0)
    assert output["rail_stress_compression_max_Pa_combined"] == \
        -expected.envelope.combined["compression"].value
    assert output["deck_end_displacement_max_m"] == \
        abs(expected.envelope.deck_displacement.value)
    assert output["bearing_force_max_N_combined"] == 0.0 and output["status"] == "ok"
    kind = STUDY_KINDS["bridges"]
    row = kind.table(kind.settings(_bridges_config(fixed_bearing="none", train_length_m=100.0),
                                   "spans")).iloc[0]
    assert row["rail_stress_compression_max_combined"] == \
        output["rail_stress_compression_max_Pa_combined"]
    assert row["bearing_force_max_combined"] == 0.0 and row["status"] == "ok"


@pytest.mark.parametrize("argv, message", [
    (["--embankment", "50"], "--embankment must be 100 m or more"),
    (["--deck-dT", "300"], "--deck-dT must be within ±100 K"),
    (["--load-case", "traction", "--braking", "1e4"], "--braking goes with --load-case braking"),
    (["--train-length", "400"], "shorter than the train (400 m)"),
    (["--positions", "10"], "--positions must be within (0, 5] m"),
    (["--device-stiffness", "1e8"], "--device-stiffness goes with --expansion-devices"),
    (["--fixed-bearing", "none", "--deck-EI", "1e12"], "--deck-EI: a deck without a fixed "
                                                       "bearing is solved without its bending"),
    (["--decks", "20", "--deck-length", "1000"],
     "a bridge of 20000 m on elements of 0.5 m with the train every 5 m takes 6.6e+08 "
     "node-positions, more than 5e+07")])
def test_the_bridge_command_refuses_a_bad_value_in_one_line(capsys, argv, message):
    from longtrack.cli import main

    assert main(["bridge", *argv]) == 2
    error = capsys.readouterr().err
    assert message in error and len(error.strip().splitlines()) == 1


@pytest.mark.parametrize("start, end", [(0.0, 60.0), (12.0, 45.0), (30.0, 60.0)])
def test_the_decks_rotation_is_the_point_load_formula_integrated(start, end):
    """θ(x) of a simply supported span under a uniform load over [a, b] against the textbook
    rotation under a point load P at s (x ≤ s: P·(L−s)·(L² − (L−s)² − 3x²)/(6·L·E·I), else its
    mirror) integrated over the load by quadrature, to 10⁻¹⁰."""
    from scipy.integrate import quad

    from longtrack.core.bridge import deck_rotation

    span, rigidity, load = 60.0, 5.4e11, 80e3

    def point(x, s):
        if x <= s:
            return (span - s) * (span ** 2 - (span - s) ** 2 - 3 * x ** 2) / (6 * span * rigidity)
        return -s * (span ** 2 - s ** 2 - 3 * (span - x) ** 2) / (6 * span * rigidity)

    def integrated(x):  # the kernel has a kink at s = x: each side on its own
        pieces = [(start, min(max(x, start), end)), (min(max(x, start), end), end)]
        return load * sum(quad(lambda s: point(x, s), lower, upper, epsabs=0,
                               epsrel=1e-13)[0] for lower, upper in pieces if upper > lower)

    x = np.linspace(0.0, span, 13)
    expected = [integrated(value) for value in x]
    got = deck_rotation(x, span, rigidity, load, start, end)
    assert np.max(np.abs(got - expected)) <= 1e-10 * np.max(np.abs(expected))
    if (start, end) == (0.0, 60.0):
        assert got[0] == pytest.approx(load * span ** 3 / (24 * rigidity), rel=1e-14)


def test_a_bending_deck_moves_its_top_by_its_end_rotations():
    """No track resistance, a deck far stiffer than the rails on a rigid bearing: under the
    train's 80 kN/m over the whole deck its axis moves rigidly by e_b·θ(0) (the bearing holds
    its bottom) and its top's ends by e_b·θ(0) + e_top·θ(end), θ(0) = −θ(L) = qL³/(24EI)."""
    from longtrack.solvers.track_bridge import bridge_system
    from longtrack.solvers.track_bridge_train import TrainLoad, bending, solve_position

    deck = Deck(60.0, 1e16, flexural_rigidity=5.4e11, top_eccentricity=1.2,
                bearing_eccentricity=1.8)
    model = TrackBridge((deck,), resistance=Bilinear(1e-6), loaded_resistance=Bilinear(1e-6))
    system = bridge_system(model)
    thermal = solve_thermal(model, system=system)
    train = TrainLoad(360.0, 1, 300.0, load=1e-3)  # over the whole deck, (almost) no braking
    state = solve_position(system, thermal, train)
    rotation = 80e3 * 60.0 ** 3 / (24 * 5.4e11)
    _, w = state.deck_displacement(0)
    assert w == pytest.approx(np.full_like(w, 1.8 * rotation), rel=1e-9)
    _, ends = bending(system, train)
    assert [value for _, value in ends] == pytest.approx(
        [(1.8 + 1.2) * rotation, (1.8 - 1.2) * rotation], rel=1e-12)
    right_end = np.flatnonzero(state.mesh.spring_support == system.mesh.deck_offsets[0]
                               + system.mesh.deck_nodes[0].size - 1)
    rail = state.displacement[np.flatnonzero(np.isclose(state.mesh.x, 360.0))[0]]
    assert abs(rail) < 1e-7  # the rail stays (no resistance, a load of 1 mN/m)
    assert state.relative_displacement[right_end] == pytest.approx(
        rail - (1.8 - 1.2) * rotation, rel=1e-9)


def test_the_other_choice_at_the_switch_adds_force_no_load_balances():
    """Keeping each spring's slip at the switch instead of its force (the other choice): the
    loaded law restarts from the slip, so an elastic spring's force jumps by k_L/k = 3 at the
    switch with nothing to balance it, and the train's envelopes grow: on the heated deck the
    combined compression by more than 20 % (it is +26 % on 0.5 m elements, docs/model.md)."""
    from longtrack.solvers.track_bridge import bilinear_springs
    from longtrack.solvers.track_bridge_train import switch_law, train_envelope

    relative, slip = np.array([1e-3]), np.array([0.0])  # elastic: 10 kN/m under 20 kN/m
    kept = switch_law(relative, slip, 1e7, 20e3, 3e7, 60e3)
    assert bilinear_springs(relative, kept, 3e7, 60e3)[0][0] == pytest.approx(10e3)
    assert bilinear_springs(relative, slip, 3e7, 60e3)[0][0] == pytest.approx(30e3)
    model = _heated_deck()
    force_kept = train_envelope(model, spacing=1.0).combined["compression"].value
    slip_kept = train_envelope(model, spacing=1.0, keep_force=False).combined["compression"]
    assert slip_kept.value < 1.2 * force_kept < 0


def _bridges_config(**study):
    import yaml
    from test_workflow import ROOT

    from longtrack.studies.kinds import prepare_config

    config = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
    config["bridges"] = {"spans": {"deck_length_m": [60.0], "spacing_m": 1.0, **study}}
    return prepare_config(config, ROOT / "config" / "schema.yaml")


def test_a_bridges_study_is_a_row_per_bridge_with_units():
    """A ``bridges:`` study of two decks: each row the library's estimated envelope of its
    bridge (magnitudes, estimates, the code's checks, status), every column with its unit."""
    from longtrack.solvers.track_bridge_train import estimated_envelope
    from longtrack.studies.kinds import STUDY_KINDS

    kind = STUDY_KINDS["bridges"]
    settings = kind.settings(_bridges_config(deck_length_m=[40.0, 60.0]), "spans")
    table = kind.table(settings)
    assert list(table["deck_length"]) == [40.0, 60.0]
    assert set(table.columns) == set(kind.units(settings))
    expected = estimated_envelope(_heated_deck(), spacing=1.0)
    row = table.iloc[1]
    assert row["rail_stress_compression_max_combined"] == \
        -expected.envelope.combined["compression"].value
    assert row["relative_displacement_max_estimate"] == \
        expected.estimates["relative_displacement"]
    assert row["status"] == expected.status == "ok"
    assert bool(row["check_rail_stress_compression_combined"]) is True


@pytest.mark.parametrize("study, message", [
    ({"deck_length_m": [0.5]}, "bridges.spans.deck_length_m must be within 1–1000 m"),
    ({"train_length_m": 400.0}, "bridges.spans.embankment_m: 300 m is shorter than "
                                "train_length_m (400 m)"),
    ({"embankment_m": 5000.0, "spacing_m": 0.05}, "bridges.spans.spacing_m 0.05 m gives "
                                                  "201201 nodes over 10060 m; at most 200000"),
    ({"deck_length_m": [1000.0], "deck_count": 20, "spacing_m": 0.5},
     "a bridge of 20000 m on elements of 0.5 m with the train every 5 m takes 6.6e+08"),
    ({"expansion_device_stiffness_N_m": 1e8}, "bridges.spans.expansion_device_stiffness_N_m "
                                              "goes with bridges.spans.expansion_devices")])
def test_a_bad_bridges_study_is_refused_naming_its_key(study, message):
    from longtrack.studies.config import ConfigError

    with pytest.raises(ConfigError, match=re.escape(message)):
        _bridges_config(**study)


def test_a_bridges_study_beyond_max_cases_is_refused_before_any_work():
    from longtrack.studies.bridges import check_bridges
    from longtrack.studies.config import ConfigError

    config = _bridges_config(deck_length_m={"start": 1, "stop": 1000, "num": 200},
                             deck_dT_K=[10, 20, 30])
    config["max_cases"] = 500
    with pytest.raises(ConfigError, match="600 bridges is more than max_cases = 500"):
        check_bridges(config, "spans")


def test_the_reports_bridge_summary_counts_what_the_table_says():
    """The report's track–bridge prose (report.bridges.bridge_summary) on a table made by
    hand: per check the ok rows passing it and the largest utilisation among them; per
    bearing stiffness the longest deck passing all four checks; a row not ok counts in
    neither."""
    import pandas as pd

    from longtrack.report.bridges import bridge_summary
    from longtrack.studies.bridges import CHECK_NAMES

    rows = []
    for length, stiffness, passes, status in ((30, 1e8, (1, 1, 1, 1), "ok"),
                                              (60, 1e8, (1, 1, 0, 1), "ok"),
                                              (90, 1e8, (1, 1, 1, 1), "error_above_bound"),
                                              (30, 1e9, (1, 1, 1, 1), "ok"),
                                              (60, 1e9, (1, 1, 1, 1), "ok")):
        row = {"deck_length": float(length), "bearing_stiffness": stiffness,
               "deck_temperature_change": 35.0, "braking_load": 2e4, "resistance": "ballasted",
               "status": status}
        for name, passed in zip(CHECK_NAMES, passes, strict=True):
            row[f"check_{name}"] = bool(passed)
            row[f"utilisation_{name}"] = length / 100 if passed else 1.5
        rows.append(row)
    summary = bridge_summary(pd.DataFrame(rows))
    assert (summary["rows"], summary["ok_rows"]) == (5, 4)
    assert summary["longest_passing"] == {1e8: 30.0, 1e9: 60.0}
    relative = summary["checks"]["relative_displacement_braking"]
    assert (relative["passed"], relative["largest_utilisation"]) == (3, 1.5)
    stress = summary["checks"]["rail_stress_compression_combined"]
    assert (stress["passed"], stress["largest_utilisation"]) == (4, 0.6)
    assert summary["lengths"] == [30.0, 60.0, 90.0]


def test_the_stress_along_the_track_at_the_worst_positions_holds_the_envelopes_extremes():
    """The report's profiles (#34): the temperature stage and each worst combined position
    solved again give the envelope's own extremes, the train's alone is the staged state minus
    the temperature stage's, and the rail is unstressed at the fixed far ends' elements."""
    from longtrack.solvers.track_bridge_profiles import worst_profiles

    profiles = worst_profiles(_heated_deck(), train_length=100.0, spacing=1.0)
    envelope = profiles.envelope
    assert profiles.combined["compression"].min() == envelope.combined["compression"].value
    assert profiles.combined["tension"].max() == envelope.combined["tension"].value
    assert profiles.thermal.min() == envelope.thermal["compression"].value
    for name in ("compression", "tension"):
        np.testing.assert_array_equal(profiles.braking[name],
                                      profiles.combined[name] - profiles.thermal)
        assert profiles.positions[name] == envelope.combined[name]
        assert abs(profiles.combined[name][0]) < 1e-3 * abs(envelope.combined[name].value)
    assert profiles.x.size == profiles.thermal.size == 660  # 1 m elements over 300 + 60 + 300 m


def test_the_governing_bridge_is_the_most_utilised_ok_row():
    import pandas as pd

    from longtrack.studies.bridge_profiles import GOVERNING, governing_row

    table = pd.DataFrame({"status": ["ok", "not_converged", "ok", "ok"],
                          GOVERNING: [0.5, 2.0, 0.9, float("nan")]})
    assert governing_row(table) == 2
    table["status"] = "not_converged"
    assert governing_row(table) == 1


def test_the_bridge_profiles_experiment_is_its_studys_governing_bridge():
    """The experiment reads the bridges study bound to track_bridge: the profiles of its most
    utilised ok bridge, whose combined compression is that row's table value exactly."""
    import json

    from longtrack.studies.experiments import EXPERIMENTS
    from longtrack.studies.kinds import STUDY_KINDS
    from longtrack.workflow import experiment_inputs, experiment_params, report_roles

    config = _bridges_config(deck_length_m=[30.0, 60.0], train_length_m=100.0)
    config["bridges"]["spans"]["default"] = True
    roles = report_roles({**config, "report": {"track_bridge": "spans"}})
    assert experiment_inputs("bridge_profiles", roles) == {
        "track_bridge": "results/bridges/spans.parquet"}
    params = json.loads(experiment_params(config, "bridge_profiles", roles))
    assert set(params) == {"bridges", "max_cases", "roles"}
    kind = STUDY_KINDS["bridges"]
    table = kind.table(kind.settings(config, "spans"))
    profiles = EXPERIMENTS["bridge_profiles"].build(params, {"track_bridge": table})
    row = int(profiles["row"].iloc[0])
    assert row == int(table["utilisation_rail_stress_compression_combined"].idxmax())
    assert profiles["combined_compression"].min() == \
        -table["rail_stress_compression_max_combined"].iloc[row]
    assert profiles["deck_length"].iloc[0] == table["deck_length"].iloc[row]
    assert (profiles["bridge_start"].iloc[0], profiles["bridge_end"].iloc[0]) == (
        300.0, 300.0 + table["deck_length"].iloc[row])
