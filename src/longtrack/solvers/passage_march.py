"""The compiled march of the passage in the fixed frame (:func:`longtrack.solvers.timedomain.
integrate_passage`): explicit central differences of eq. (11) in time and space, each node with
its own plastic slip, the train's load and loaded law on the cells it covers, and the record of
the last load periods in the moving frame.  Compiled by Numba (cached on disk)."""

import math

import numpy as np
from numba import njit

from longtrack.solvers.compiled_law import compiled_return_mapping

__all__ = ["march"]


@njit(cache=True)
def _node_step(u_left, u_node, u_right, u_before, slip, load, stiffness, plastic, viscous,
               inertia, curvature):  # pragma: no cover - compiled
    """A node's u [m] one step on and its plastic slip [m]: the bilinear law's resistance at
    its u (return mapping), then eq. (11)'s explicit central difference from its u and its
    neighbours' (*u_left*, *u_right*) now and its own u a step before (*u_before*).  Scalars
    only, so that the compiled march inlines it (an array argument would cost a reference
    count per call)."""
    resistance, slip = compiled_return_mapping(u_node, slip, stiffness, plastic)
    return (load + curvature * (u_right - 2.0 * u_node + u_left) - resistance
            + inertia * (2.0 * u_node - u_before) + viscous * u_before) / (inertia + viscous), slip


@njit(cache=True)
def _cell_law(covered, stiffness, loaded_stiffness, plastic, loaded_plastic, damping,
              loaded_damping, damping_rate):  # pragma: no cover - compiled
    """A node's k [N/m²], r_max [N/m] and viscous term c/(2·dt) [N·s/m³] when the train covers
    the fraction *covered* of its cell (0 outside the train, 1 under it)."""
    return (stiffness + (loaded_stiffness - stiffness) * covered,
            plastic + (loaded_plastic - plastic) * covered,
            (damping + (loaded_damping - damping) * covered) * damping_rate)


@njit(cache=True)
def _step_all(u, u_old, u_new, slip, stiffness, plastic, viscous, inertia,
              curvature):  # pragma: no cover - compiled
    """Every inner node one step on (:func:`_node_step`) with one law and no load.  (Given
    views of the arrays for a part of the track: a loop from 1, never from a variable start,
    keeps i − 1 ≥ 0 known to the compiler, which then vectorises it: 3× faster.)"""
    for i in range(1, u.size - 1):
        u_new[i], slip[i] = _node_step(u[i - 1], u[i], u[i + 1], u_old[i], slip[i], 0.0,
                                       stiffness, plastic, viscous, inertia, curvature)


@njit(cache=True)
def _step_damped(u, u_old, u_new, slip, stiffness, plastic, viscous, inertia,
                 curvature):  # pragma: no cover - compiled
    """:func:`_step_all` with each inner node's own viscous term viscous[i − 1] [N·s/m³]
    (an absorbing layer's)."""
    for i in range(1, u.size - 1):
        u_new[i], slip[i] = _node_step(u[i - 1], u[i], u[i + 1], u_old[i], slip[i], 0.0,
                                       stiffness, plastic, viscous[i - 1], inertia, curvature)


@njit(cache=True)
def march(x0, dx, nodes, steps, dt, axial_stiffness, mass, damping, loaded_damping,
          stiffness, loaded_stiffness, plastic, loaded_plastic, theta0, dtheta, omega,
          half_length, speed, ramp, record_from, earlier_from, period_steps, window_low,
          axle_offsets, axle_phases, axle_weight, layer_damping, u_high, u_low, force_high,
          force_low, final, final_slip):  # pragma: no cover - compiled
    # The record: the first half of its periods from earlier_from (half-way through the
    # travel), the second half from record_from (the last periods).
    periods, bins = u_high.shape
    half_periods = periods // 2
    u = np.zeros(nodes)
    u_old = np.zeros(nodes)
    u_new = np.zeros(nodes)
    slip = np.zeros(nodes)
    point_load = np.zeros(nodes)
    axles = axle_offsets.size
    # Loop constants: one division per node update (by the node's own left-hand side).
    inertia = mass / (dt * dt)
    damping_rate = 1.0 / (2.0 * dt)
    curvature = axial_stiffness / (dx * dx)
    # The law of the cells the train does not cover, as the cell's own formula gives it.
    unloaded_stiffness, unloaded_plastic, unloaded_viscous = _cell_law(
        0.0, stiffness, loaded_stiffness, plastic, loaded_plastic, damping, loaded_damping,
        damping_rate)
    slip_before = np.zeros(nodes)
    # The absorbing layers: layer_damping[j] [N·s/m²] more damping at the j-th node from
    # either fixed end (none beyond the array), as viscous terms c/(2·dt) of the nodes
    # 1 … layers − 1 and, in their order, nodes − layers … nodes − 2.
    layers = max(layer_damping.size, 1)
    left_viscous = unloaded_viscous + layer_damping[1:] * damping_rate
    right_viscous = left_viscous[::-1].copy()
    # The parts of the track stepped by one loop each, as views reaching one node beyond
    # them either side: between the layers, and the two layers.
    inner = slice(layers - 1, nodes - layers + 1)
    left, right = slice(0, layers + 1), slice(nodes - layers - 1, nodes)
    for step in range(steps):
        t = step * dt
        centre = speed * t
        weight = 0.5 * (1.0 - math.cos(math.pi * t / ramp)) if t < ramp else 1.0
        varying = dtheta * math.cos(omega * t)
        for j in range(axles):  # each axle's force on the two nodes either side of it
            where = (centre + axle_offsets[j] - x0) / dx
            node = int(math.floor(where))
            part = where - node
            force = weight * axle_weight * (theta0 + dtheta * math.cos(omega * t
                                                                       + axle_phases[j])) / dx
            if 1 <= node < nodes - 1:
                point_load[node] += force * (1.0 - part)
            if 1 <= node + 1 < nodes - 1:
                point_load[node + 1] += force * part
        # Every node is stepped with the unloaded law first (one loop the compiler vectorises;
        # the absorbing layers' nodes with their own damping), then the nodes first … last − 1,
        # the only ones the train can cover or an axle load (never in a layer), again from
        # their slip before the step, with their own law and load.
        first = min(max(int(math.floor((centre - half_length - x0) / dx)) - 2, 1), nodes - 1)
        last = min(max(int(math.ceil((centre + half_length - x0) / dx)) + 3, first), nodes - 1)
        slip_before[:last - first] = slip[first:last]
        _step_all(u[inner], u_old[inner], u_new[inner], slip[inner], unloaded_stiffness,
                  unloaded_plastic, unloaded_viscous, inertia, curvature)
        for part, viscous in ((left, left_viscous), (right, right_viscous)):
            _step_damped(u[part], u_old[part], u_new[part], slip[part], unloaded_stiffness,
                         unloaded_plastic, viscous, inertia, curvature)
        for i in range(first, last):
            x = x0 + i * dx
            low = max(x - 0.5 * dx, centre - half_length)
            high = min(x + 0.5 * dx, centre + half_length)
            covered = max(high - low, 0.0) / dx
            if axles:
                load = point_load[i]
                point_load[i] = 0.0
            else:
                load = weight * (theta0 + varying) * covered
            k, limit, viscous = _cell_law(covered, stiffness, loaded_stiffness, plastic,
                                          loaded_plastic, damping, loaded_damping,
                                          damping_rate)
            u_new[i], slip[i] = _node_step(u[i - 1], u[i], u[i + 1], u_old[i],
                                           slip_before[i - first], load, k, limit, viscous,
                                           inertia, curvature)
        u_new[0] = 0.0
        u_new[nodes - 1] = 0.0
        u_old, u, u_new = u, u_new, u_old
        if step >= record_from:
            period = half_periods + min((step - record_from) // period_steps,
                                        half_periods - 1)
        elif earlier_from <= step < earlier_from + half_periods * period_steps:
            period = (step - earlier_from) // period_steps
        else:
            period = -1
        if period >= 0:
            shift = speed * (t + dt)
            for i in range(1, nodes - 1):
                b = int(round((x0 + i * dx - shift - window_low) / dx))
                if 0 <= b < bins:
                    value = u[i]
                    u_high[period, b] = max(u_high[period, b], value)
                    u_low[period, b] = min(u_low[period, b], value)
                # N on the cell i … i + 1, at its midpoint: never straddles an axle's jump in
                # N by more than that one cell, whose value lies between the two sides'.
                b = int(round((x0 + (i + 0.5) * dx - shift - window_low) / dx))
                if 0 <= b < bins:
                    force = axial_stiffness * (u[i + 1] - u[i]) / dx
                    force_high[period, b] = max(force_high[period, b], force)
                    force_low[period, b] = min(force_low[period, b], force)
    shift = speed * steps * dt
    for i in range(nodes):
        b = int(round((x0 + i * dx - shift - window_low) / dx))
        if 0 <= b < bins:
            final[b] = u[i]
            final_slip[b] = slip[i]
