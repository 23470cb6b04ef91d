"""An independent check of the steady-state solvers: explicit central-difference integration of
eq. (11) in the fixed frame, the load uniform over a train that moves over the grid."""

from __future__ import annotations

import numpy as np


def _march(*, x, axial_stiffness, mass, stiffness, damping, duration, load, order, courant):
    """Central differences in time from rest, fixed ends: m u_tt + c u_t − EA u_xx + k u =
    load(t) on the grid *x*, u_xx to second or fourth *order*; k and c numbers, or callables
    of t giving their value at every node.  Returns (u(x, T), T)."""
    dx = x[1] - x[0]
    wave_speed = np.sqrt(axial_stiffness / mass)
    spectral_radius = (4 if order == 2 else 16 / 3) * wave_speed**2 / dx**2
    stiffness_at = stiffness if callable(stiffness) else (lambda t: stiffness)
    damping_at = damping if callable(damping) else (lambda t: damping)
    dt = 2 * courant / np.sqrt(spectral_radius + np.max(stiffness_at(0.0)) / mass)
    steps = int(np.ceil(duration / dt))
    dt = duration / steps
    u_old = np.zeros_like(x)
    u = np.zeros_like(x)
    rim = order // 2
    for n in range(steps):
        laplacian = np.zeros_like(u)
        if order == 2:
            laplacian[1:-1] = (u[2:] - 2 * u[1:-1] + u[:-2]) / dx**2
        else:
            laplacian[2:-2] = (-u[4:] + 16 * u[3:-1] - 30 * u[2:-2] + 16 * u[1:-3]
                               - u[:-4]) / (12 * dx**2)
        stiffness, damping = stiffness_at(n * dt), damping_at(n * dt)
        left = mass / dt**2 + damping / (2 * dt)
        u_new = (load(n * dt) + axial_stiffness * laplacian - stiffness * u
                 + mass * (2 * u - u_old) / dt**2 + damping * u_old / (2 * dt)) / left
        u_new[:rim] = u_new[-rim:] = 0.0
        u_old, u = u, u_new
    return u, steps * dt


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
        centre = speed * t
        return np.clip(np.minimum(edges[1:], centre + half_length)
                       - np.maximum(edges[:-1], centre - half_length), 0.0, None) / dx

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
            low = np.maximum(edges[:-1], speed * t - half_length)
            high = np.minimum(edges[1:], speed * t + half_length)
            inside = high > low
            density[inside] = (np.sin(wavenumber * high[inside])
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
    for n in range(steps):
        t = n * dt
        centre = speed * t
        covered = np.clip(np.minimum(edges[1:], centre + half_length)
                          - np.maximum(edges[:-1], centre - half_length), 0.0, None) / dx
        load = _ramp(t, ramp) * (theta0 + dtheta * np.cos(omega * t)) * covered
        laplacian = np.zeros_like(u)
        laplacian[1:-1] = (u[2:] - 2 * u[1:-1] + u[:-2]) / dx**2
        spring = fastening_stiffness * (u - w)
        rail_rhs = (load + axial_stiffness * laplacian - spring
                    + rail_mass * (2 * u - u_old) / dt**2
                    + fastening_damping * (u_old - w_old) / (2 * dt))
        sleeper_rhs = (spring - ballast_stiffness * w + sleeper_mass * (2 * w - w_old) / dt**2
                       - fastening_damping * (u_old - w_old) / (2 * dt)
                       + ballast_damping * w_old / (2 * dt))
        u_new = (d * rail_rhs + b * sleeper_rhs) / determinant
        w_new = (b * rail_rhs + a * sleeper_rhs) / determinant
        u_new[0] = u_new[-1] = w_new[0] = w_new[-1] = 0.0
        u_old, u, w_old, w = u, u_new, w, w_new
    return x - speed * steps * dt, u, w, steps * dt
