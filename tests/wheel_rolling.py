"""An independent reference for the wheel–track receptance model: the wheel chain rolling at v
over a finite rail in the time domain.

Not the library's method: finite differences in x for the rail (Euler–Bernoulli, the pad and the
sleeper smeared per node, the ballast under it), the wheel's three masses and two suspensions,
the linear contact spring at the wheel's moving position (hat functions between two nodes), the
irregularity under the moving wheel r(x) = s₀·cos(2πx/L_s) switched on smoothly, Newmark's
average acceleration in time, the moving contact handled by Sherman–Morrison on a factorised
constant matrix.  Displacements are downward, r upward; the contact's compression is
z_w − u(x_w) + r(x_w), its force F = k_H·(compression), on the rail downward and on the wheel
upward.  The force amplitude at ω is fitted (cos, sin, a constant and a slope) over whole
periods after the transient.
"""

from __future__ import annotations

import numpy as np
from scipy import sparse
from scipy.sparse.linalg import splu

from longtrack.core.wheel_track import Vehicle, VerticalTrack


def _system(vehicle: Vehicle, track: VerticalTrack, nodes: int, dx: float):
    """Mass, damping and stiffness of rail (u_j at 2j), sleepers (w_j at 2j + 1) and the wheel
    chain (z_w, z_b, z_c at the end), without the contact."""
    size = 2 * nodes + 3
    wheel, bogie, body = 2 * nodes, 2 * nodes + 1, 2 * nodes + 2
    spacing = track.sleeper_spacing
    mass = np.empty(size)
    mass[0:2 * nodes:2] = track.rail_mass * dx
    mass[1:2 * nodes:2] = track.sleeper_mass / spacing * dx
    mass[[wheel, bogie, body]] = vehicle.unsprung_mass, vehicle.bogie_mass, vehicle.body_mass

    def coupled(rows, cols, values, a, b, value):  # a spring or damper between dof a and b
        rows += [a, b, a, b]
        cols += [a, b, b, a]
        values += [value, value, -value, -value]

    def grounded(rows, cols, values, a, value):
        rows.append(a)
        cols.append(a)
        values.append(value)

    matrices = []
    for pad, ballast, primary, secondary in (
            (track.pad_damping, track.ballast_damping, vehicle.primary_damping,
             vehicle.secondary_damping),
            (track.pad_stiffness, track.ballast_stiffness, vehicle.primary_stiffness,
             vehicle.secondary_stiffness)):
        rows, cols, values = [], [], []
        for j in range(nodes):
            coupled(rows, cols, values, 2 * j, 2 * j + 1, pad / spacing * dx)
            grounded(rows, cols, values, 2 * j + 1, ballast / spacing * dx)
        coupled(rows, cols, values, wheel, bogie, primary)
        coupled(rows, cols, values, bogie, body, secondary)
        matrices.append(sparse.coo_matrix((values, (rows, cols)), shape=(size, size)).tocsc())
    damping, stiffness = matrices
    # EI·u'''' by the five-point stencil; the rail held beyond its ends (u = 0 there), which are
    # far enough from the wheel for its response to have died out
    beam = sparse.diags([1.0, -4.0, 6.0, -4.0, 1.0], [-2, -1, 0, 1, 2],
                        shape=(nodes, nodes)).tocoo()
    beam.data *= track.rail_bending_stiffness / dx ** 3
    stiffness = stiffness + sparse.coo_matrix(
        (beam.data, (2 * beam.row, 2 * beam.col)), shape=(size, size)).tocsc()
    return mass, damping.tocsc(), stiffness.tocsc(), wheel


def rolling_force_amplitude(vehicle: Vehicle, track: VerticalTrack, omega: float,
                            speed: float, amplitude: float = 10e-6, *,
                            dx: float = 0.05, margin: float = 15.0, periods_per_step: int = 200,
                            ramp: float = 0.3, settle: float = 0.5, record: float = 0.3,
                            ) -> float:
    """|F| [N] of the wheel rolling at *speed* [m/s] over r = s₀·cos(2πx/L_s) met at ω = 2πv/L_s
    [rad/s] (*speed* 0: a standing wheel under the irregularity passing at ω), fitted after the
    transient."""
    duration = ramp + settle + record
    dt = 2 * np.pi / omega / periods_per_step
    steps = int(np.ceil(duration / dt))
    travel = speed * duration
    nodes = int(np.ceil((travel + 2 * margin) / dx)) + 1
    mass, damping, stiffness, wheel = _system(vehicle, track, nodes, dx)
    a0, a1 = 4.0 / dt ** 2, 2.0 / dt
    factor = splu((stiffness + a1 * damping + sparse.diags(a0 * mass)).tocsc())
    size = len(mass)
    columns = {}

    def column(dof):
        if dof not in columns:
            unit = np.zeros(size)
            unit[dof] = 1.0
            columns[dof] = factor.solve(unit)
        return columns[dof]

    k_h = vehicle.contact_stiffness
    x = np.zeros(size)
    v = np.zeros(size)
    a = np.zeros(size)
    times = np.arange(1, steps + 1) * dt
    forces = np.empty(steps)
    for n, time in enumerate(times):
        position = margin + speed * time
        node = int(position // dx)
        share = position / dx - node  # hat functions: 1 − share at node, share at node + 1
        phase = omega * time
        switch = 1.0 if time >= ramp else np.sin(0.5 * np.pi * time / ramp) ** 2
        roughness = switch * amplitude * np.cos(phase)
        # g = ∂(compression)/∂x: −φ at the rail nodes, +1 at the wheel
        dofs = (2 * node, 2 * node + 2, wheel)
        weights = (-(1.0 - share), -share, 1.0)
        h = sum(weight * column(dof) for dof, weight in zip(dofs, weights, strict=True))
        load = np.zeros(size)
        for dof, weight in zip(dofs, weights, strict=True):
            load[dof] = -k_h * roughness * weight
        rhs = load + mass * (a0 * x + (4.0 / dt) * v + a) + damping @ (a1 * x + v)
        y = factor.solve(rhs)
        g_y = sum(weight * y[dof] for dof, weight in zip(dofs, weights, strict=True))
        g_h = sum(weight * h[dof] for dof, weight in zip(dofs, weights, strict=True))
        new = y - h * (k_h * g_y / (1.0 + k_h * g_h))
        new_a = a0 * (new - x) - (4.0 / dt) * v - a
        v = v + 0.5 * dt * (a + new_a)
        a, x = new_a, new
        compression = sum(weight * x[dof] for dof, weight in zip(dofs, weights, strict=True))
        forces[n] = k_h * (compression + roughness)
    last = times > duration - record
    t = times[last]
    design = np.column_stack([np.cos(omega * t), np.sin(omega * t), np.ones_like(t), t - t[0]])
    coefficients = np.linalg.lstsq(design, forces[last], rcond=None)[0]
    return float(np.hypot(coefficients[0], coefficients[1]))
