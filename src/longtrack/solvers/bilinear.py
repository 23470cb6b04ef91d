"""The constant braking/traction load on the code's bilinear track: a moving-frame steady state.

In the moving frame ξ = x − v t the track's material passes from ξ = +∞ (ahead of the train,
at rest, no slip) to ξ = −∞.  The steady state of m u_tt + c u_t − EA u_xx + r = q is

    D u″ + c v u′ − r(ξ) = −q(ξ),       D = EA − m v²,

with r the elastic–perfectly-plastic resistance of :mod:`longtrack.core.resistance`, whose slip
u_p a material point carries: r and u_p follow from u by the return mapping marched from ahead
(ξ large) to behind.  Under the train the resistance is the loaded track's (r_max,L = k_L u₀),
outside the unloaded one's.  Behind the train the material keeps the slip it took: the rail is
left displaced by u(−∞) = the residual creep, with no force in it.

Solved on a ξ grid, second-order differences, u = 0 far ahead, u′ = 0 far behind, by a fixed
point on the slip (each step one banded solve of the elastic track with the slip of the last
iterate on the right-hand side), Anderson-accelerated.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.linalg import solve_banded

from longtrack.core.resistance import Bilinear, return_mapping
from longtrack.core.statuses import STATUS_NOT_CONVERGED, STATUS_OK

__all__ = ["BilinearSteadyState", "bilinear_steady_state", "march_return_mapping", "steady_points",
           "MAX_POINTS"]

#: Most grid points of one steady state (bounds its work and memory up front).
MAX_POINTS = 2**22
#: Iterates the Anderson mixing remembers.
_ANDERSON_DEPTH = 8


def march_return_mapping(displacement, stiffness, plastic_resistance):
    """r and u_p along ξ for the displacement u on an ascending grid, the material coming from
    the last point (ahead) to the first (behind), at rest and without slip ahead.

    Returns (r [N/m], u_p [m], slipping [bool]) at every point."""
    count = displacement.size
    resistance = np.empty(count)
    slip = np.empty(count)
    slipping = np.zeros(count, dtype=bool)
    carried = 0.0
    for i in range(count - 1, -1, -1):
        resistance[i], new = return_mapping(displacement[i], carried, stiffness[i],
                                            plastic_resistance[i])
        slipping[i] = new != carried
        slip[i] = carried = new
    return resistance, slip, slipping


def steady_points(half_length: float, step: float, ahead: float = 400.0,
                  behind: float = 600.0) -> int:
    """Grid points of :func:`bilinear_steady_state` for a train of half-length l_t [m]."""
    return int(round((2 * half_length + ahead + behind) / step)) + 1


def _slope(u: np.ndarray, h: float, kinks: np.ndarray) -> np.ndarray:
    """u′ by second-order differences: central, and at the nodes where u″ jumps (the train's
    ends) the one-sided value of either side with the larger magnitude (the force peaks there)."""
    slope = np.gradient(u, h, edge_order=2)
    for i in kinks:
        if 2 <= i < u.size - 2:
            behind = (3 * u[i] - 4 * u[i - 1] + u[i - 2]) / (2 * h)
            ahead = (-3 * u[i] + 4 * u[i + 1] - u[i + 2]) / (2 * h)
            slope[i] = behind if abs(behind) >= abs(ahead) else ahead
    return slope


def _axle_slopes(slope: np.ndarray, u: np.ndarray, h: float, node: np.ndarray,
                 part: np.ndarray) -> np.ndarray:
    """*slope* with u′ either side of each axle load (between nodes i = *node* and i + 1, at
    the fraction *part* of the cell) replaced by its one-sided limit at the axle: N jumps there
    by the axle's force.  Each side's second-order one-sided difference at its node, carried to
    the axle with the curvature of that side (second order, from nodes that do not straddle the
    load)."""
    slope = slope.copy()
    for i, p in zip(node, part, strict=True):
        if 2 <= i and i + 3 < u.size:
            behind = (3 * u[i] - 4 * u[i - 1] + u[i - 2]) / (2 * h)
            ahead = (-3 * u[i + 1] + 4 * u[i + 2] - u[i + 3]) / (2 * h)
            slope[i] = behind + p * (u[i] - 2 * u[i - 1] + u[i - 2]) / h
            slope[i + 1] = ahead - (1 - p) * (u[i + 1] - 2 * u[i + 2] + u[i + 3]) / h
    return slope


@dataclass(frozen=True)
class BilinearSteadyState:
    """The steady response to a constant load on the bilinear track.

    Attributes
    ----------
    xi : ndarray
        ξ [m], train centre 0, + ahead.
    displacement, resistance, plastic_slip : ndarray
        u [m], r [N/m], u_p [m] on *xi*.
    rail_force : ndarray
        N = EA u′ [N].
    residual_creep : float
        The plastic slip u_p [m] at the grid's rear end: what the track keeps once the train
        has passed (u there also holds the elastic tail where the track is soft).
    iterations : int
        Fixed-point iterations taken.
    residual : float
        Largest |D u″ + c v u′ − r + q| at the end, relative to the largest |q| [–].
    status : str
        'ok' or 'unresolved' (no convergence within max_iterations).
    """

    xi: np.ndarray
    displacement: np.ndarray
    resistance: np.ndarray
    plastic_slip: np.ndarray
    rail_force: np.ndarray
    residual_creep: float
    iterations: int
    residual: float
    status: str


def bilinear_steady_state(*, axial_stiffness: float, mass: float, speed: float,
                          damping: float, half_length: float, load: float,
                          unloaded: Bilinear, loaded: Bilinear | None = None,
                          loaded_damping: float | None = None, axles=None, ahead: float = 400.0,
                          behind: float = 600.0, step: float = 0.25,
                          tolerance: float = 1e-10, max_iterations: int = 1000
                          ) -> BilinearSteadyState:
    """Steady response to a constant load *load* [N/m] over |ξ| ≤ *half_length* [m].

    Parameters
    ----------
    axial_stiffness, mass, speed, damping : float
        EA [N], m [kg/m], v [m/s] (below v_cr), c [N·s/m²] (outside the train).
    unloaded, loaded : Bilinear
        The resistance outside and under the train (loaded defaults to unloaded).
    loaded_damping : float, optional
        c_L [N·s/m²] under the train (default: *damping*).
    axles : sequence of float, optional
        ξ_j [m] of N axles: the same total load on them, *load*·2l_t/N each, spread over the two
        grid points either side of each axle; None: spread uniformly over the train.
    ahead, behind : float
        How far the grid reaches ahead of and behind the train [m].
    step : float
        Grid spacing [m].
    tolerance : float
        The iteration stops when the discrete equation holds to tolerance × |q| at every
        point (the ``residual``), or to the round-off of its own terms where that is larger
        (8 ε times the largest term D·u'' of the equation: a slipping track at u ≈ 0.15 m cannot
        be solved more finely than that in double precision).
    """
    loaded = loaded or unloaded
    effective = axial_stiffness - mass * speed**2
    if not effective > 0:
        raise ValueError(f"speed {speed!r} m/s is not below the critical speed")
    points = steady_points(half_length, step, ahead, behind)
    if points > MAX_POINTS:
        raise ValueError(f"the grid would need {points:,} points; use a larger step")
    xi = np.linspace(-half_length - behind, half_length + ahead, points)
    h = xi[1] - xi[0]
    edge = np.abs(np.abs(xi) - half_length) < h / 2
    # Under the train 1, outside 0, a node on an edge ½ (second order at the jumps).
    under = np.where(edge, 0.5, (np.abs(xi) < half_length) * 1.0)
    stiffness = unloaded.stiffness + under * (loaded.stiffness - unloaded.stiffness)
    plastic = unloaded.plastic_resistance + under * (loaded.plastic_resistance
                                                     - unloaded.plastic_resistance)
    if axles is None:
        q = load * under
    else:
        q = np.zeros(points)
        where = (np.asarray(axles, dtype=float) - xi[0]) / h
        node = np.floor(where).astype(int)
        part = where - node
        force = load * 2 * half_length / len(where) / h
        np.add.at(q, node, force * (1 - part))
        np.add.at(q, node + 1, force * part)
    viscous = (damping + under * ((damping if loaded_damping is None else loaded_damping)
                                  - damping))[1:-1] * speed / (2 * h)
    # D u'' + c v u': central differences.  Rows: behind u' = 0, ahead u = 0.
    upper = effective / h**2 + viscous
    lower = effective / h**2 - viscous
    diagonal = -2 * effective / h**2

    def operator(u):
        out = np.zeros_like(u)
        out[1:-1] = upper * u[2:] + diagonal * u[1:-1] + lower * u[:-2]
        return out

    # Fixed point on the slip: u = L⁻¹(−q − k u_p(u)), L = D∂² + c v ∂ − k (the elastic track),
    # accelerated by Anderson mixing of the last few iterates.
    bands = np.zeros((3, points))
    bands[0, 2:] = upper
    bands[1, 1:-1] = diagonal - stiffness[1:-1]
    bands[2, :-2] = lower
    scale = effective / h**2  # boundary rows scaled like the others (pivoting stays exact)
    bands[1, 0], bands[0, 1] = -scale, scale    # u' = 0 behind
    bands[1, -1], bands[2, -2] = scale, 0.0     # u = 0 ahead

    def picard(u):
        _, slip, _ = march_return_mapping(u, stiffness, plastic)
        rhs = -q - stiffness * slip
        rhs[0] = rhs[-1] = 0.0
        return solve_banded((1, 1), bands, rhs)

    def round_off(u):
        """The residual double precision leaves: 8 ε times the largest term of the stencil."""
        terms = np.abs(upper * u[2:]) + np.abs(diagonal * u[1:-1]) + np.abs(lower * u[:-2])
        return 8 * np.finfo(float).eps * float(np.max(terms))

    u = np.zeros(points)
    history_u, history_f = [], []
    status, taken = STATUS_NOT_CONVERGED, 0
    for taken in range(1, max_iterations + 1):  # noqa: B007 - the count is reported
        mapped = picard(u)
        if not np.isfinite(mapped).all():  # beyond floating point: no state, never a NaN
            break
        difference = mapped - u
        resistance, _, _ = march_return_mapping(mapped, stiffness, plastic)
        error = operator(mapped) - resistance + q
        if float(np.max(np.abs(error[1:-1]))) <= max(tolerance * abs(load), round_off(mapped)):
            u = mapped
            status = STATUS_OK
            break
        history_u.append(mapped)
        history_f.append(difference)
        if len(history_f) > _ANDERSON_DEPTH:
            history_u.pop(0)
            history_f.pop(0)
        if len(history_f) > 1:
            changes = np.diff(np.array(history_f), axis=0).T
            weights, *_ = np.linalg.lstsq(changes, difference, rcond=None)
            u = mapped - np.diff(np.array(history_u), axis=0).T @ weights
        else:
            u = mapped
    resistance, slip, _ = march_return_mapping(u, stiffness, plastic)
    residual = operator(u) - resistance + q
    relative = float(np.max(np.abs(residual[1:-1]))) / max(abs(load), 1e-300)
    return BilinearSteadyState(
        xi=xi, displacement=u, resistance=resistance, plastic_slip=slip,
        rail_force=axial_stiffness * _axle_slopes(_slope(u, h, np.flatnonzero(edge)), u, h,
                                                  node, part) if axles is not None
        else axial_stiffness * _slope(u, h, np.flatnonzero(edge)),
        residual_creep=float(slip[0]),  # not u[0]: on soft track that is the elastic tail
        iterations=taken, residual=relative, status=status)
