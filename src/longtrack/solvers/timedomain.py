"""Fixed-frame time-domain integration of eq. (11) with the code's nonlinear resistance: the
reference for the cases no closed form covers (the varying load on the bilinear track).

    m u_tt + c u_t − EA u_xx + r(u, u_p) = q(x, t)

explicit central differences in time and space (second order) on a fixed grid, the train
moving over it at v from rest (its load ramped in over *ramp* seconds), each node carrying its
own plastic slip (return mapping of :mod:`longtrack.core.resistance`; r = k·u where the
resistance is
linear).  Under the train the loaded track's k, r_max and c apply, elsewhere the unloaded ones,
each cell by the fraction of it the train covers.  The load is θ₀ + Δθ·cos ωt over the train
(the paper's, in phase), or the same total on the axles, each axle's force spread over the two
nodes either side of it and varying like cos(ωt + φ_j): in phase, or φ_j = κξ_j where each
axle meets the fixed imperfection at its own phase.  A load spread over the train with each
point at its own phase varies like cos κx in the fixed frame, which a grid of dx ≈ 0.5 m cannot
carry at κ = 2π/L_s for L_s ≈ 1 m, and is left to the closed form.
The grid reaches far enough behind and ahead that the waves reflected at its fixed
ends come back damped, on a lightly damped track through absorbing layers: the outer part of
each margin damped more with depth (:func:`layer_profile`).  The kernel,
:mod:`longtrack.solvers.passage_march`, is compiled by Numba.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from longtrack.core.cases import Cases
from longtrack.core.resistance import Bilinear, period_mean
from longtrack.loads.axles import AxleLoads
from longtrack.loads.phased import PhasedLoad
from longtrack.loads.shapes import LoadDistribution, UniformLoad
from longtrack.solvers.options import CREEP_WINDOW, LOADS_IN_TIME, RECORD_PERIODS
from longtrack.solvers.passage_march import march

__all__ = ["TimeDomainResult", "integrate_passage", "layer_profile", "passage_grid",
           "passage_problem", "MAX_UPDATES", "MAX_PASSAGE_BYTES", "time_domain_axles"]

#: Most node updates (time steps × nodes) of one integration: bounds its work up front.
MAX_UPDATES = 2**35
#: Most memory one integration may take [bytes]: its node arrays and its record.
MAX_PASSAGE_BYTES = 2**31


def time_domain_axles(load: LoadDistribution, case: Cases):
    """(ξ_j [m], phases κξ_j or 0 [rad], weight 2l_t/N [m]) of the axles of *load*, or empty
    arrays and 0 for the uniform load; ``ValueError`` for a load the integration cannot take."""
    half = float(case.half_length[0])
    if type(load) is UniformLoad:
        return np.zeros(0), np.zeros(0), 0.0
    base = load.base if isinstance(load, PhasedLoad) else load
    if type(base) is not AxleLoads:
        raise ValueError(f"the time domain takes the loads {', '.join(LOADS_IN_TIME)}, not "
                         f"{type(load).__name__}({type(base).__name__})")
    positions = np.asarray(base.positions, dtype=float)
    phases = (float(case.imperfection_wavenumber[0]) * positions if isinstance(load, PhasedLoad)
              else np.zeros_like(positions))
    return positions, phases, float(base._weight(half))


@dataclass(frozen=True)
class TimeDomainResult:
    """The passage of the train, recorded in the moving frame over its last load periods.

    Attributes
    ----------
    xi : ndarray
        ξ [m] of the record window (train centre 0, + ahead).
    u_high, u_low : ndarray (periods, bins)
        max and min over each recorded period (oldest first) of u [m] at each ξ.
    force_high, force_low : ndarray (periods, bins)
        The same of the rail force N = EA ∂u/∂x [N] (tension > 0).
    final : ndarray
        u(ξ) [m] at the end.
    residual_creep : float
        The plastic slip u_p [m] at the rear end of the window at the end, averaged over one
        imperfection length L_s (it varies within L_s; the periodic state's is the same mean,
        :func:`~longtrack.core.resistance.period_mean`): where the rail has come to rest,
        the displacement the passage leaves (0 on a linear track, whatever waves still
        run there); NaN until the train has run its length and the window beyond its start
        (the rear end still holds track it started on).
    steps : int
        Time steps taken, of dt [s].
    dt : float
    earlier_u_max : float
        max|u| [m] near the train over as many load periods ending half-way through the
        travel: with :attr:`travel_change`, whether the passage still moves over hundreds of
        periods (a slip building up), which two consecutive periods cannot tell.
    creep_nearer : float
        The same mean of the plastic slip u_p [m] half-way along the window behind the train
        (NaN where the residual creep is).
    """

    xi: np.ndarray
    u_high: np.ndarray
    u_low: np.ndarray
    force_high: np.ndarray
    force_low: np.ndarray
    final: np.ndarray
    residual_creep: float
    steps: int
    dt: float
    earlier_u_max: float = math.nan
    creep_nearer: float = math.nan

    @property
    def creep_change(self) -> float:
        """How much the slip left behind the train still changes along the track, relative to
        it: :attr:`creep_nearer` against the residual creep (both on track the whole train has
        passed).  Where the response built up as the train ran, the track it crossed early
        keeps less slip than the track it crossed late, and the creep read at the window's
        rear end falls short; 0 where nothing slipped, NaN where the creep is unknown."""
        if self.creep_nearer == self.residual_creep:
            return 0.0
        return float(abs(self.creep_nearer - self.residual_creep)
                     / max(abs(self.creep_nearer), abs(self.residual_creep)))

    @property
    def envelope(self) -> np.ndarray:
        """max over the record time of |u| [m] at each ξ."""
        return np.maximum(self.u_high, -self.u_low).max(axis=0)

    @property
    def force_envelope(self) -> np.ndarray:
        """max over the record time of |N| [N] at each ξ."""
        return np.maximum(self.force_high, -self.force_low).max(axis=0)

    @property
    def u_total_max(self) -> float:
        """max over ξ and the record time of |u| [m]."""
        return float(self.envelope.max())

    @property
    def N_total_max(self) -> float:
        """max over ξ and the record time of |N| [N]."""
        return float(self.force_envelope.max())

    @property
    def N_tension_max(self) -> float:
        """The largest tension [N] (0 if the rails are never in tension)."""
        return max(float(self.force_high.max()), 0.0)

    @property
    def N_compression_max(self) -> float:
        """The largest compression [N] (0 if never in compression)."""
        return max(float(-self.force_low.min()), 0.0)

    @property
    def u_dyn_amp_max(self) -> float:
        """max over ξ of half the range of u [m] over the last period: the amplitude of the
        oscillation (U of the linear solution; 0 for a constant load)."""
        return float(0.5 * (self.u_high[-1] - self.u_low[-1]).max())

    @property
    def xi_at_max(self) -> float:
        """ξ [m] where u_total_max occurs."""
        return float(self.xi[np.argmax(self.envelope)])

    @property
    def xi_at_N_max(self) -> float:
        """ξ [m] where N_total_max occurs."""
        return float(self.xi[np.argmax(self.force_envelope)])

    @property
    def travel_change(self) -> float:
        """The relative change of max|u| from the record half-way through the travel to the
        last: 0 once the response near the train has stopped moving over the travel's second
        half (an exponential approach changes more over that half than it has left to go)."""
        peak = self.u_total_max
        return float(abs(peak - self.earlier_u_max) / peak) if peak > 0 else 0.0

    @property
    def period_change(self) -> float:
        """The relative change of max|u| from the last period but one to the last: 0 once the
        response near the train is periodic.  (max|N|, sampled on cells that move past the
        kinks of the train's ends and axles, jitters from period to period by about its grid
        error, which the grid estimate covers; u is smooth where it peaks.)"""
        if len(self.u_high) < 2:
            return math.nan
        peaks = np.maximum(self.u_high, -self.u_low).max(axis=1)
        return float(abs(peaks[-1] - peaks[-2]) / peaks[-1]) if peaks[-1] > 0 else 0.0


def layer_profile(layer: float, peak: float, dx: float) -> np.ndarray:
    """The extra damping [N·s/m²] of an absorbing layer *layer* [m] long at its nodes j·dx
    from the fixed end (j = 0 the end itself): *peak*·(s/layer)² at the depth
    s = layer − j·dx into it, rising from 0 smoothly (its slope too) so that the layer itself
    reflects little, its mean over the layer LAYER_PROFILE_MEAN·peak (tested); empty for no
    layer."""
    if not (layer > 0 and peak > 0):
        return np.zeros(0)
    depth = layer - dx * np.arange(int(layer // dx) + 1)
    return peak * (depth / layer) ** 2


def passage_grid(case: Cases, travel: float, dx: float, behind: float, ahead: float,
                 stiffness: float, loaded_stiffness: float, courant: float = 0.9):
    """dt [s], time steps and nodes of a passage over *travel* [m] (see
    :func:`integrate_passage`): known before anything is allocated."""
    ea, mass = float(case.axial_stiffness[0]), float(case.mass_per_length[0])
    wave_speed = math.sqrt(ea / mass)
    dt = 2 * courant / math.sqrt(4 * wave_speed**2 / dx**2
                                 + max(stiffness, loaded_stiffness) / mass)
    steps = int(math.ceil(travel / float(case.speed[0]) / dt))
    nodes = int(math.ceil((travel + 2 * float(case.half_length[0]) + behind + ahead) / dx)) + 1
    return dt, steps, nodes


def _record_bins(half: float, window: float, dx: float) -> int:
    """Cells of the record: the train and the window either side of it."""
    return int(round(2 * (half + window) / dx)) + 1


def passage_problem(case: Cases, travel: float, dx: float, behind: float, ahead: float,
                    stiffness: float, loaded_stiffness: float, window: float = CREEP_WINDOW,
                    record_periods: int = RECORD_PERIODS, courant: float = 0.9
                    ) -> str | None:
    """Why a passage (see :func:`integrate_passage`) would take more work or memory than its
    caps (:data:`MAX_UPDATES` node updates, :data:`MAX_PASSAGE_BYTES`), or None: known before
    anything is allocated."""
    _, steps, nodes = passage_grid(case, travel, dx, behind, ahead, stiffness,
                                   loaded_stiffness, courant)
    if steps * nodes > MAX_UPDATES:
        return (f"{steps:,} steps × {nodes:,} nodes is more than {MAX_UPDATES:,} node updates; "
                "shorten the travel or coarsen dx")
    bins = _record_bins(float(case.half_length[0]), window, dx)
    memory = 8 * (5 * nodes + (8 * record_periods + 2) * bins)
    if memory > MAX_PASSAGE_BYTES:
        return (f"the passage would take {memory / 2**30:.1f} GiB, more than "
                f"{MAX_PASSAGE_BYTES / 2**30:g} GiB; coarsen dx")
    return None


def integrate_passage(case: Cases, *, travel: float, load: LoadDistribution | None = None,
                      unloaded: Bilinear | None = None, loaded: Bilinear | None = None,
                      dx: float = 0.5, window: float = CREEP_WINDOW, behind: float = 900.0,
                      ahead: float = 900.0, ramp: float = 0.3, courant: float = 0.9,
                      record_periods: int = RECORD_PERIODS, layer: float = 0.0,
                      layer_damping: float = 0.0) -> TimeDomainResult:
    """Run the train of *case* over *travel* [m] of track from rest and record the last
    *record_periods* periods of its varying load (or of 0.05 s each if it has none).

    Parameters
    ----------
    case : Cases
        One case: EA, m, k, c (and k_L, c_L under the train), l_t, θ₀, Δθ, ω, κ, v > 0.
    travel : float
        How far the train runs [m]; the steady state needs a few decay lengths, a slipping
        track the passage of much more (its slip builds up behind the train).
    load : LoadDistribution, optional
        The uniform load (θ₀ + Δθ cos ωt over the train, in phase; the default), or axle loads
        of weight 2l_t/N each, (θ₀ + Δθ cos(ωt + φ_j)), φ_j = 0 in phase or κξ_j where each
        axle meets the imperfection at its own phase (:data:`LOADS_IN_TIME`).
    unloaded, loaded : Bilinear, optional
        The bilinear resistance outside and under the train (loaded defaults to unloaded); its
        k replaces the case's.  None: the case's linear k, k_L.
    dx : float
        Grid spacing [m]; dt follows from the stability limit × *courant*.
    window : float
        How far ahead of and behind the train the record reaches [m].
    behind, ahead : float
        Track beyond the train's start and end positions [m].
    layer, layer_damping : float
        The outer *layer* [m] of both margins absorbs: its damping rises by
        *layer_damping*·(s/layer)² [N·s/m²] with the depth s into it, to the fixed end
        (:func:`layer_profile`); none by default.  The train never reaches it.
    """
    if len(case) != 1:
        raise ValueError(f"integrate_passage takes one case, got {len(case)}")
    offsets, phases, axle_weight = time_domain_axles(load or UniformLoad(), case)
    speed = float(case.speed[0])
    if not speed > 0:
        raise ValueError(f"speed must be > 0 m/s for a passage, got {speed!r}")
    for name, value in (("travel", travel), ("dx", dx), ("window", window), ("ramp", ramp)):
        if not (math.isfinite(value) and value > 0):
            raise ValueError(f"{name} must be a finite number > 0, got {value!r}")
    if not (0 <= layer <= min(behind, ahead) - 5 * dx and 0 <= layer_damping < math.inf):
        raise ValueError(f"the absorbing layer must lie in the margins, 5 cells clear of the "
                         f"train (0 ≤ layer ≤ {min(behind, ahead) - 5 * dx!r} m) with a finite "
                         f"damping ≥ 0, got {layer!r} m, {layer_damping!r} N·s/m²")
    if unloaded is None and loaded is not None:
        raise ValueError("a loaded bilinear resistance needs the unloaded one too")
    loaded = loaded or unloaded
    ea, mass = float(case.axial_stiffness[0]), float(case.mass_per_length[0])
    half = float(case.half_length[0])
    if unloaded is None:
        stiffness, loaded_stiffness = float(case.foundation_stiffness[0]), float(
            case.loaded_stiffness[0])
        plastic = loaded_plastic = math.inf
    else:
        stiffness, loaded_stiffness = unloaded.stiffness, loaded.stiffness
        plastic, loaded_plastic = unloaded.plastic_resistance, loaded.plastic_resistance
    problem = passage_problem(case, travel, dx, behind, ahead, stiffness, loaded_stiffness,
                              window, record_periods, courant)
    if problem is not None:
        raise ValueError(problem)
    dt, steps, nodes = passage_grid(case, travel, dx, behind, ahead, stiffness,
                                    loaded_stiffness, courant)
    omega = float(case.omega[0])
    period = 2 * math.pi / omega if omega > 0 else 0.05
    period_steps = max(int(math.ceil(period / dt)), 1)
    record_from = max(steps - record_periods * period_steps, 0)
    earlier_from = max(steps // 2 - record_periods * period_steps, 0)
    bins = _record_bins(half, window, dx)
    u_high, force_high = np.full((2, 2 * record_periods, bins), -np.inf)
    u_low, force_low = np.full((2, 2 * record_periods, bins), np.inf)
    final, final_slip = np.zeros((2, bins))
    march(-half - behind, dx, nodes, steps, dt, ea, mass, float(case.foundation_damping[0]),
          float(case.loaded_damping[0]), stiffness, loaded_stiffness, plastic, loaded_plastic,
          float(case.theta0[0]), float(case.dtheta[0]), omega, half, speed,
          ramp, record_from, earlier_from, period_steps, -half - window, offsets, phases,
          axle_weight, layer_profile(layer, layer_damping, dx), u_high, u_low, force_high,
          force_low, final, final_slip)
    earlier = np.maximum(u_high[:record_periods], -u_low[:record_periods]).max()
    u_high, u_low = u_high[record_periods:], u_low[record_periods:]
    force_high, force_low = force_high[record_periods:], force_low[record_periods:]
    xi = -half - window + dx * np.arange(bins)
    # The window's rear end holds track the whole train passed over from rest only once the
    # train has run beyond its start by its length and the window.
    passed = travel > 2 * half + window
    kappa = float(case.imperfection_wavenumber[0])
    length = 2 * math.pi / kappa if kappa > 0 and omega > 0 else 0.0
    nearer = int(round(0.5 * window / dx))
    return TimeDomainResult(xi=xi, u_high=u_high, u_low=u_low, force_high=force_high,
                            force_low=force_low, final=final,
                            residual_creep=period_mean(final_slip, dx, length) if passed
                            else math.nan, steps=steps, dt=dt, earlier_u_max=float(earlier),
                            creep_nearer=(period_mean(final_slip[nearer:], dx, length)
                                          if passed else math.nan))
