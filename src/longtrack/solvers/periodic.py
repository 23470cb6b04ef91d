"""The varying load on the bilinear track at its periodic steady state, in the moving frame.

Seen from the train (ξ = x − v t, train centre 0, + ahead) the response to θ₀ + Δθ·cos(ωt + φ)
on the bilinear track is periodic in time with the load's period T = 2π/ω once the passage has
settled.  A material point x crosses the moving frame along ξ = x − v t: its phase
ψ = ωt + κξ = κx (κ = ω/v = 2π/L_s) stays fixed, so the field lives on a grid (ξ_i, ψ_q) whose
lines ψ = const are material points — the slip u_p each carries is marched along its line from
ahead of the train (at rest, no slip) to behind, by the return mapping of
:mod:`longtrack.core.resistance`, with no interpolation.

The displacement is w = w_lin + w_slip.  w_lin is the exact linear response of the elastic
track (k, c; k_L, c_L under the train) to the load, from the closed form
(:func:`longtrack.solvers.segmented.segmented_evaluator`): u₀(ξ) + Re(U(ξ)·e^{iωt}).  w_slip is
the response of the same track to the slip's force k·u_p, time harmonic by time harmonic
(w = Σ W_n(ξ)·e^{inωt}; at a fixed ξ the samples of the M lines are M equispaced phases, so the
change between line samples and harmonics is an exact FFT):

    D W_n″ + (c v + 2i m v nω) W_n′ − (k − m n²ω² + i nω c) W_n = −k P_n,   D = EA − m v²,

one tridiagonal system per harmonic (second-order differences), closed by exact discrete
transparent ends: ahead the decaying discrete root, behind the decaying root on top of the
slip pattern the track keeps (u_p frozen at its material points, P_n ∝ e^{inκξ}).  A fixed point
on the slip (march ← displacement ← slip), Anderson-accelerated as in
:mod:`longtrack.solvers.bilinear`, gives the periodic state in one solve.

Resolution: the grid has *samples_per_period* points per L_s along ξ and at most ``max_step``;
each material line is marched in *substeps* steps a cell (its history sampled
samples_per_period·substeps times a load period, the slip's response interpolated linearly
between the nodes, the closed form's exact); *lines* phases (harmonics up to lines/2 − 1).  The
maxima over the period are parabola vertices on REFINE·lines phases, at every node and either
side of the train's ends and axles (where u and N have kinks).
:func:`longtrack.solvers.periodic_chain.solve_periodic` climbs a chain of resolutions, grows the
grid's reach where the slip needs it and takes the lines the case needs.
"""

from __future__ import annotations

import logging
import math
from dataclasses import dataclass

import numpy as np

from longtrack.core.cases import Cases
from longtrack.core.resistance import Bilinear
from longtrack.core.statuses import STATUS_NOT_CONVERGED, STATUS_OK
from longtrack.loads.shapes import LoadDistribution
from longtrack.solvers.fixed_point import fixed_point
from longtrack.solvers.periodic_grid import (
    MAX_PERIODIC_BYTES,
    PeriodicResolution,
    periodic_problem,
)
from longtrack.solvers.periodic_track import (
    Track,
    extremes,
    harmonics_of,
    interpolate,
    march_lines,
    peak_sampling,
    samples,
)
from longtrack.solvers.segmented import segmented_evaluator

__all__ = ["PeriodicResolution", "PeriodicState", "periodic_state", "periodic_problem",
           "MAX_PERIODIC_BYTES", "FIXED_POINT_TOLERANCE"]

#: How far either side of a kink (train end, axle) its one-sided values are read [m].
_SIDE = 1e-7
#: The fixed point on the slip stops when no slip changes by more than this × max|u|.
FIXED_POINT_TOLERANCE = 1e-9
_LOG = logging.getLogger(__name__)


@dataclass(frozen=True)
class PeriodicState:
    """The periodic steady state of one case (summary scalars; the fields are not kept).

    Attributes
    ----------
    u_total_max, u_dyn_amp_max : float
        max over ξ, t of |u| [m]; max over ξ of half the range of u over a period [m].
    xi_at_max : float
        ξ [m] of u_total_max.
    N_total_max, N_tension_max, N_compression_max : float
        max |N|, largest tension, largest compression over ξ, t [N].
    xi_at_N_max : float
        ξ [m] of N_total_max.
    residual_creep : float
        The slip u_p [m] the track keeps behind the train, averaged over an imperfection
        length (the material points' pattern within L_s; its range is ``creep_range``).
    creep_range : float
        max − min over the lines of that slip [m].
    slip_reach : tuple of float
        ξ [m] of the rearmost and foremost grid point where a material point slipped (NaN,
        NaN if none did).
    sampling, force_sampling : float
        How far max|u|, max|N| sampled on the grid and phases can lie below the true maxima,
        relative (:func:`~longtrack.solvers.periodic_track.peak_sampling`).
    xi : ndarray
        The grid [m].
    harmonics : ndarray (harmonic, node)
        W_n of u on *xi* [m] (u = Σ W_n e^{inωt} over n = −(lines/2 − 1) … lines/2 − 1).
    iterations : int
        Evaluations of the fixed point's map on the slip and of its derivative (Anderson's
        steps, then any of Newton's method).
    smallest_pivot : float
        Smallest pivot of the harmonic systems relative to their largest diagonal term [–].
    residual : float
        max |G(u_p) − u_p| of the fixed point at the end, relative to max|u| [–].
    status : str
        'ok' or 'not_converged'.
    """

    u_total_max: float
    u_dyn_amp_max: float
    xi_at_max: float
    N_total_max: float
    N_tension_max: float
    N_compression_max: float
    xi_at_N_max: float
    residual_creep: float
    creep_range: float
    slip_reach: tuple[float, float]
    sampling: float
    force_sampling: float
    xi: np.ndarray
    harmonics: np.ndarray
    iterations: int
    smallest_pivot: float
    residual: float
    status: str

    @property
    def lines(self) -> int:
        """Material lines the state was solved on."""
        return 2 * self.harmonics.shape[0]


def _kinks(case: Cases, load: LoadDistribution) -> np.ndarray:
    """ξ [m] where u or N has a kink: the train's ends and any axles."""
    half = float(case.half_length[0])
    points = [-half, half, *np.asarray(getattr(getattr(load, "base", load), "positions", ()),
                                       dtype=float)]
    return np.array(points)


def periodic_state(case: Cases, load: LoadDistribution, unloaded: Bilinear, loaded: Bilinear,
                   resolution: PeriodicResolution = PeriodicResolution(),
                   tolerance: float = FIXED_POINT_TOLERANCE, max_iterations: int = 500,
                   initial=None
                   ) -> PeriodicState:
    """The periodic steady state of one case on the bilinear track (module docstring).

    Parameters
    ----------
    case : Cases
        One case (v > 0 below v_cr, ω > 0, c > 0 outside the train); its k, k_L are the
        elastic slopes of *unloaded*, *loaded*.
    load : LoadDistribution
        Any closed-form load (over the train, on its axles, in phase or each at its own phase).
    unloaded, loaded : Bilinear
        The resistance outside and under the train.
    tolerance : float
        The fixed point stops when no slip changes by more than tolerance × max|u|.
    """
    half = float(case.half_length[0])
    kappa = float(case.imperfection_wavenumber[0])
    if not (float(case.omega[0]) > 0 and float(case.foundation_damping[0]) > 0):
        raise ValueError("the periodic state needs ω > 0 and damping c > 0 outside the train")
    problem = periodic_problem(case, resolution)
    if problem is not None:
        raise ValueError(problem)
    h, nodes = resolution.grid(half, 2 * math.pi / kappa)
    xi = -half - resolution.behind + h * np.arange(nodes)
    substeps = resolution.substeps
    marched = xi[0] + h / substeps * np.arange((nodes - 1) * substeps + 1)

    def under_train(points, spacing):  # 1 under the train, 0 outside, ½ on its ends
        edge = np.abs(np.abs(points) - half) < spacing / 2
        return np.where(edge, 0.5, (np.abs(points) < half) * 1.0)

    lines, count = resolution.lines, resolution.lines // 2
    track = Track(case, xi, under_train(xi, h), count)
    march_under = under_train(marched, h / substeps)
    march_stiffness = unloaded.stiffness + march_under * (loaded.stiffness - unloaded.stiffness)
    plastic = unloaded.plastic_resistance + march_under * (loaded.plastic_resistance
                                                           - unloaded.plastic_resistance)
    shift = np.exp(-1j * np.arange(count)[:, None] * kappa * xi[None, :])
    march_shift = np.exp(-1j * np.arange(count)[:, None] * kappa * marched[None, :])
    evaluate = segmented_evaluator(case, load)
    (static, dynamic), (static_slope, dynamic_slope) = evaluate(xi[None, :], (0, 1))
    linear = np.zeros((count, nodes), dtype=complex)
    linear[0], linear[1] = static[0], dynamic[0] / 2
    (march_static, march_dynamic), = evaluate(marched[None, :], (0,))
    march_linear = np.zeros((count, marched.size), dtype=complex)
    march_linear[0], march_linear[1] = march_static[0], march_dynamic[0] / 2
    weight = np.arange(substeps) / substeps

    def modulus_bound(values):  # |u| ≤ |W_0| + 2 Σ|W_n| however the harmonics add up
        return np.abs(values[0]) + 2 * np.abs(values[1:]).sum(axis=0)

    def between_nodes(values):
        """*values* at the nodes (last axis) linearly at the march points between them: each
        node's value and, *weight* of the way on, the change to the next added (a node's own
        value exactly), written in place."""
        spans = values.shape[-1] - 1
        out = np.empty((*values.shape[:-1], spans * substeps + 1), dtype=values.dtype)
        within = out[..., :-1].reshape(*values.shape[:-1], spans, substeps)
        np.multiply((values[..., 1:] - values[..., :-1])[..., None], weight, out=within)
        within += values[..., :-1, None]
        out[..., -1] = values[..., -1]
        return out

    march_bound = modulus_bound(march_linear)

    def interpolated(part, size):
        """The slip's response *part* at the nodes linearly at the first *size* points where
        the lines are marched (the nodes a point after them too, so that every point is made
        as on the whole grid)."""
        used = min(-(-(size - 1) // substeps) + 2, nodes)
        return between_nodes(part[:, :used])[:, :size]

    def on_march_points(part, size):
        """u's harmonics at the first *size* march points: the closed form's exactly, the
        slip's response *part* interpolated."""
        return march_linear[:, :size] + interpolated(part, size)

    def march(harmonics):
        # Ahead of the foremost point where some line could slip, no line has slipped: the
        # lines are marched from there, the same numbers for less work.  |k·u| ≤ r_max there
        # by the moduli of the closed form's harmonics and of the slip's response at the
        # nodes either side (interpolated), with a margin far beyond their rounding.
        part = harmonics - linear
        bound = march_bound + between_nodes(modulus_bound(part))
        could = np.flatnonzero(march_stiffness * bound * (1 + 1e-9) > plastic)
        front = int(could[-1]) + 1 if could.size else 0
        out = np.zeros((marched.size, lines))
        source = np.full((marched.size, lines), -1, dtype=np.int32)
        reach = march_lines(samples(on_march_points(part, front), march_shift[:, :front],
                                    lines), march_stiffness[:front], plastic[:front],
                            out[:front], source[:front])
        return out[::substeps], reach, source[::substeps].copy()

    def derivative(source):
        """(J·δ, ≈ (J − I)⁻¹·δ): the map's derivative at the slip whose march gave *source*
        (each point's slip follows the displacement where its line last slipped, the march
        point *source*, and is fixed where it has not) and its preconditioner."""
        held = source >= 0
        points, line = source[held], np.nonzero(held)[1]
        size = int(points.max()) + 1 if points.size else 0

        def product(direction):
            out = np.zeros_like(direction)
            if size:
                part = track.slip_response(harmonics_of(direction, shift, count))
                out[held] = samples(interpolated(part, size), march_shift[:, :size],
                                    lines)[points, line]
            return out

        # the share of the lines slipping at each node: their last slip within two cells
        # ahead of it (at u₀ = 0.5 mm, L_s = 5 m: 1455 products within one, 1361 within two,
        # 1656 within four, 2883 counting every line that has slipped)
        here = held & (source < (np.arange(nodes)[:, None] + 2) * substeps)
        inverse = track.slipping_inverse(here.mean(axis=1))

        def precondition(direction):
            """≈ (J − I)⁻¹·direction: the harmonics by Track.slipping_inverse, the rest
            (the Nyquist line pattern, which the track does not answer) by −I."""
            harmonics = harmonics_of(direction, shift, count)
            return samples(inverse(harmonics) + harmonics, shift, lines) - direction
        return product, precondition

    def displacement(slip):
        return linear + track.slip_response(harmonics_of(slip, shift, count))

    def mapped(slip):
        new, reach, source = march(displacement(slip))
        return new, reach, lambda: derivative(source)

    if initial is None:
        slip = np.zeros((nodes, lines))
    else:  # one march over the displacement of a coarser solution of the same case
        start = np.zeros((count, nodes), dtype=complex)
        start[:initial.harmonics.shape[0]] = interpolate(xi, initial.xi, initial.harmonics)
        slip, _, _ = march(start)
    scale = max(float(np.max(np.abs(static))) + float(np.max(np.abs(dynamic))), 1e-300)
    slip, reach, residual, taken = fixed_point(mapped, slip, scale, tolerance, max_iterations,
                                        resolution.depth)
    status = STATUS_OK if residual <= tolerance else STATUS_NOT_CONVERGED
    harmonics = displacement(slip)
    slip_part = harmonics - linear
    slip_slope = np.gradient(slip_part, h, axis=1, edge_order=2)
    slope = slip_slope.copy()
    slope[0] += static_slope[0]
    slope[1] += dynamic_slope[0] / 2
    # Either side of each kink: the closed form exactly, the slip's response interpolated.
    kinks = _kinks(case, load)
    kinks = np.concatenate([kinks - _SIDE, kinks + _SIDE])
    (k_static, k_dynamic), (k_static_slope, k_dynamic_slope) = evaluate(kinks[None, :], (0, 1))
    at_kinks = interpolate(kinks, xi, slip_part)
    slope_kinks = interpolate(kinks, xi, slip_slope)
    at_kinks[0] += k_static[0]
    at_kinks[1] += k_dynamic[0] / 2
    slope_kinks[0] += k_static_slope[0]
    slope_kinks[1] += k_dynamic_slope[0] / 2
    points = np.concatenate([xi, kinks])
    (high, high_error), (low, low_error) = extremes(
        np.concatenate([harmonics, at_kinks], axis=1), lines)
    ea = float(case.axial_stiffness[0])
    (force_high, force_high_error), (force_low, force_low_error) = (
        (ea * value, ea * error) for value, error in
        extremes(np.concatenate([slope, slope_kinks], axis=1), lines))
    envelope = np.maximum(high, -low)
    force = np.maximum(force_high, -force_low)
    rear_slip = slip[0]
    rearmost, foremost = reach
    return PeriodicState(
        u_total_max=float(envelope.max()), u_dyn_amp_max=float(0.5 * (high - low).max()),
        xi_at_max=float(points[np.argmax(envelope)]), N_total_max=float(force.max()),
        N_tension_max=max(float(force_high.max()), 0.0),
        N_compression_max=max(float(-force_low.min()), 0.0),
        xi_at_N_max=float(points[np.argmax(force)]),
        residual_creep=float(rear_slip.mean()),
        creep_range=float(rear_slip.max() - rear_slip.min()),
        slip_reach=((float(marched[rearmost]), float(marched[foremost])) if rearmost >= 0
                    else (math.nan, math.nan)), xi=xi, harmonics=harmonics,
        sampling=peak_sampling(envelope, np.where(high >= -low, high_error, low_error), nodes),
        force_sampling=peak_sampling(force, np.where(force_high >= -force_low, force_high_error,
                                                 force_low_error), nodes),
        iterations=taken, smallest_pivot=track.smallest_pivot, residual=residual, status=status)
