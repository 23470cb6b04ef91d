"""An independent check of the steady-state solvers: explicit central-difference integration of
eq. (11) in the fixed frame, the load uniform over a train that moves over the grid."""

from __future__ import annotations

import numpy as np


def _march(*, x, axial_stiffness, mass, stiffness, damping, duration, load, order, courant):
    """Central differences in time from rest, fixed ends: m u_tt + c u_t − EA u_xx + k u =
    load(t) on the grid *x*, u_xx to second or fourth *order*; k and c numbers, or callables
    of t giving their value at every node.  Returns (u(x, T), T).

    Each step is u_new = (load + EA·u_xx + (2m/dt² − k)·u + (c/(2dt) − m/dt²)·u_old) /
    (m/dt² + c/(2dt)), written into buffers kept over the steps."""
    dx = x[1] - x[0]
    wave_speed = np.sqrt(axial_stiffness / mass)
    spectral_radius = (4 if order == 2 else 16 / 3) * wave_speed**2 / dx**2
    stiffness_at = stiffness if callable(stiffness) else (lambda t: stiffness)
    damping_at = damping if callable(damping) else (lambda t: damping)
    dt = 2 * courant / np.sqrt(spectral_radius + np.max(stiffness_at(0.0)) / mass)
    steps = int(np.ceil(duration / dt))
    dt = duration / steps
    u_old, u, u_new = np.zeros_like(x), np.zeros_like(x), np.zeros_like(x)
    curvature, scratch = np.zeros_like(x), np.zeros_like(x)  # EA·u_xx; 0 on the rim
    rim = order // 2
    inner = slice(rim, x.size - rim)
    inertia = mass / dt**2
    for n in range(steps):
        if order == 2:
            np.add(u[2:], u[:-2], out=curvature[inner])
            np.multiply(u[inner], 2.0, out=scratch[inner])
            curvature[inner] -= scratch[inner]
            curvature[inner] *= axial_stiffness / dx**2
        else:
            np.add(u[3:-1], u[1:-3], out=curvature[inner])
            curvature[inner] *= 16.0
            np.add(u[4:], u[:-4], out=scratch[inner])
            curvature[inner] -= scratch[inner]
            np.multiply(u[inner], 30.0, out=scratch[inner])
            curvature[inner] -= scratch[inner]
            curvature[inner] *= axial_stiffness / (12 * dx**2)
        stiffness, damping = stiffness_at(n * dt), damping_at(n * dt)
        np.multiply(u, 2 * inertia - stiffness, out=u_new)
        np.multiply(u_old, damping / (2 * dt) - inertia, out=scratch)
        u_new += scratch
        u_new += curvature
        u_new += load(n * dt)
        u_new /= inertia + damping / (2 * dt)
        u_new[:rim] = u_new[-rim:] = 0.0
        u_old, u, u_new = u, u_new, u_old
    return u, steps * dt


def _train_cells(edges, low, high):
    """(first, stop) cell indices whose cells [edges[i], edges[i+1]] may overlap [low, high]."""
    first = max(int(np.searchsorted(edges, low)) - 1, 0)
    return first, min(int(np.searchsorted(edges, high)) + 1, edges.size - 1)


def _covered(edges, dx, low, high):
    """The fraction of each cell [edges[i], edges[i+1]] inside [low, high] (0 elsewhere),
    computed only on the cells near it."""
    fraction = np.zeros(edges.size - 1)
    first, stop = _train_cells(edges, low, high)
    fraction[first:stop] = np.clip(np.minimum(edges[first + 1:stop + 1], high)
                                   - np.maximum(edges[first:stop], low), 0.0, None) / dx
    return fraction


def _ramp(t, ramp):
    return 0.5 * (1 - np.cos(np.pi * t / ramp)) if t < ramp else 1.0


def integrate_fixed_frame(*, axial_stiffness, mass, stiffness, damping, half_length, theta0,
                          dtheta, omega, speed, duration, dx=0.5, ramp=0.3, courant=0.9,
                          loaded_stiffness=None, loaded_damping=None):
    """Integrate m u_tt + c u_t − EA u_xx + k u = (θ₀ + Δθ cos ωt)·H(l − |x − x_c(t)|)·r(t)
    from rest, x_c(t) = v t, r(t) a smooth ramp over *ramp* s.  The domain is long enough that
    waves reflected at its fixed ends never come back to the train.  With *loaded_stiffness*
    and *loaded_damping*, k and c are those under the train wherever it stands (each cell by
    the fraction of it the train covers), the unloaded ones elsewhere.

    Returns (x − x_c(T) [m], u(x, T) [m], T [s]) at the final instant T ≈ *duration*.
    """
    wave_speed = np.sqrt(axial_stiffness / mass)
    pad = 0.5 * (wave_speed + speed) * duration + 4 * half_length + 600.0
    x = np.arange(-pad, speed * duration + pad, dx)
    edges = np.concatenate([x - dx / 2, [x[-1] + dx / 2]])

    def covered(t):
        # Fraction of each cell under the train: a load that moves smoothly over the grid.
        return _covered(edges, dx, speed * t - half_length, speed * t + half_length)

    def load(t):
        return _ramp(t, ramp) * (theta0 + dtheta * np.cos(omega * t)) * covered(t)

    if loaded_stiffness is not None:
        k_unloaded, c_unloaded = stiffness, damping

        def stiffness(t):
            return k_unloaded + (loaded_stiffness - k_unloaded) * covered(t)

        def damping(t):
            return c_unloaded + (loaded_damping - c_unloaded) * covered(t)

    u, final_time = _march(x=x, axial_stiffness=axial_stiffness, mass=mass,
                           stiffness=stiffness, damping=damping, duration=duration, load=load,
                           order=2, courant=courant)
    return x - speed * final_time, u, final_time


def integrate_wheels(*, axial_stiffness, mass, stiffness, damping, speed, wavenumber, duration,
                     amplitude=1.0, half_length=None, positions=None, dx=0.2, ramp=0.3,
                     courant=0.9):
    """Integrate m u_tt + c u_t − EA u_xx + k u = q(x, t)·r(t) from rest in the fixed frame,
    where q is the varying load that the wheels take from the imperfection under them:
    s(x)/s₀ = cos(κx) read at each wheel's current position x_j(t) = ξ_j + v t (point loads
    *amplitude*·cos(κ x_j(t)) at *positions* ξ_j), or at every point under a train
    |x − v t| ≤ *half_length* (density *amplitude*·cos(κx)).  No phase formula enters.
    Fourth-order differences in space (κ dx ≤ 0.4 keeps their error ≲ 1e-4), central in time;
    the domain reaches so far that waves reflected at its fixed ends come back damped by e⁻¹⁰.

    Returns (x − v T [m], u(x, T) [m], T [s]).
    """
    wave_speed = np.sqrt(axial_stiffness / mass)
    reach = wave_speed * min(duration, 10 * mass / damping) / 2
    span = half_length if positions is None else np.max(np.abs(positions))
    x = np.arange(-(reach + span + 300.0), speed * duration + reach + span + 300.0, dx)
    edges = np.concatenate([x - dx / 2, [x[-1] + dx / 2]])

    def load(t):
        density = np.zeros_like(x)
        if positions is None:  # density cos(κx) under the train, averaged over each cell
            first, stop = _train_cells(edges, speed * t - half_length, speed * t + half_length)
            low = np.maximum(edges[first:stop], speed * t - half_length)
            high = np.minimum(edges[first + 1:stop + 1], speed * t + half_length)
            inside = np.flatnonzero(high > low)
            density[first + inside] = (np.sin(wavenumber * high[inside])
                                       - np.sin(wavenumber * low[inside])) / (wavenumber * dx)
        else:  # each wheel's point load on its two nodes (linear shape functions)
            where = np.asarray(positions) + speed * t
            force = np.cos(wavenumber * where)
            cell = np.floor((where - x[0]) / dx).astype(int)
            share = (where - x[cell]) / dx
            np.add.at(density, cell, force * (1 - share) / dx)
            np.add.at(density, cell + 1, force * share / dx)
        return _ramp(t, ramp) * amplitude * density

    u, final_time = _march(x=x, axial_stiffness=axial_stiffness, mass=mass,
                           stiffness=stiffness, damping=damping, duration=duration, load=load,
                           order=4, courant=courant)
    return x - speed * final_time, u, final_time


def integrate_two_layers(*, axial_stiffness, rail_mass, sleeper_mass, fastening_stiffness,
                         fastening_damping, ballast_stiffness, ballast_damping, half_length,
                         theta0, dtheta, omega, speed, duration, dx=0.5, ramp=0.3,
                         courant=0.9):
    """Integrate the two layers of issue #33 from rest in the fixed frame, the load
    (θ₀ + Δθ cos ωt)·H(l − |x − vt|)·r(t) on the rail (each cell by the fraction the train
    covers):

        m_r u_tt + c_f (u_t − w_t) + k_f (u − w) − EA u_xx = load,
        m_s w_tt + c_b w_t + k_b w − c_f (u_t − w_t) − k_f (u − w) = 0,

    central differences in space and time; the velocities' coupling makes a 2×2 system per
    node, solved in closed form.  Returns (x − v T [m], u(x, T), w(x, T) [m], T [s])."""
    wave_speed = np.sqrt(axial_stiffness / rail_mass)
    pad = 0.5 * (wave_speed + speed) * duration + 4 * half_length + 600.0
    x = np.arange(-pad, speed * duration + pad, dx)
    edges = np.concatenate([x - dx / 2, [x[-1] + dx / 2]])
    relative = fastening_stiffness * (1 / rail_mass + 1 / sleeper_mass)
    spectral_radius = 4 * wave_speed**2 / dx**2 + relative + ballast_stiffness / sleeper_mass
    dt = 2 * courant / np.sqrt(spectral_radius)
    steps = int(np.ceil(duration / dt))
    dt = duration / steps
    u_old, u = np.zeros_like(x), np.zeros_like(x)
    w_old, w = np.zeros_like(x), np.zeros_like(x)
    # (m/dt² + c/(2dt)) terms of the new values: [[a, −b], [−b, d]]·[u_new, w_new] = rhs
    a = rail_mass / dt**2 + fastening_damping / (2 * dt)
    b = fastening_damping / (2 * dt)
    d = sleeper_mass / dt**2 + (fastening_damping + ballast_damping) / (2 * dt)
    determinant = a * d - b * b
    rail_rhs, sleeper_rhs, spring, relative, scratch = (np.zeros_like(x) for _ in range(5))
    u_new, w_new = np.zeros_like(x), np.zeros_like(x)
    for n in range(steps):
        t = n * dt
        centre = speed * t
        # rail: load + EA·u_xx − k_f(u − w) + m_r(2u − u_old)/dt² + c_f(u_old − w_old)/(2dt)
        np.add(u[2:], u[:-2], out=rail_rhs[1:-1])
        np.multiply(u[1:-1], 2.0, out=scratch[1:-1])
        rail_rhs[1:-1] -= scratch[1:-1]
        rail_rhs *= axial_stiffness / dx**2  # (0 at the fixed ends)
        np.subtract(u, w, out=spring)
        spring *= fastening_stiffness
        np.subtract(u_old, w_old, out=relative)
        relative *= fastening_damping / (2 * dt)
        rail_rhs -= spring
        np.multiply(u, 2 * rail_mass / dt**2, out=scratch)
        rail_rhs += scratch
        np.multiply(u_old, rail_mass / dt**2, out=scratch)
        rail_rhs -= scratch
        rail_rhs += relative
        rail_rhs += (_ramp(t, ramp) * (theta0 + dtheta * np.cos(omega * t))
                     * _covered(edges, dx, centre - half_length, centre + half_length))
        # sleepers: k_f(u − w) − k_b w + m_s(2w − w_old)/dt² − c_f(u_old − w_old)/(2dt)
        #           + c_b w_old/(2dt)
        np.multiply(w, 2 * sleeper_mass / dt**2 - ballast_stiffness, out=sleeper_rhs)
        sleeper_rhs += spring
        np.multiply(w_old, ballast_damping / (2 * dt) - sleeper_mass / dt**2, out=scratch)
        sleeper_rhs += scratch
        sleeper_rhs -= relative
        np.multiply(rail_rhs, d / determinant, out=u_new)
        np.multiply(sleeper_rhs, b / determinant, out=scratch)
        u_new += scratch
        np.multiply(rail_rhs, b / determinant, out=w_new)
        np.multiply(sleeper_rhs, a / determinant, out=scratch)
        w_new += scratch
        u_new[0] = u_new[-1] = w_new[0] = w_new[-1] = 0.0
        u_old, u, u_new = u, u_new, u_old
        w_old, w, w_new = w, w_new, w_old
    return x - speed * steps * dt, u, w, steps * dt
