"""The one result type of every solver, and the summary scalars shared by all of them."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from longtrack.core.maxima import Evaluator, maximise

__all__ = ["Solution", "SUMMARY_FIELDS", "MAX_TOLERANCE", "summarise"]


#: The loosest relative tolerance a study or the command line takes (the config schema's
#: ``$defs/tolerance`` has the same bound; a test keeps them equal).
MAX_TOLERANCE = 0.1

#: Summary scalars per case: name → (unit, meaning).  These are the Parquet columns of a study.
SUMMARY_FIELDS: dict[str, tuple[str, str]] = {
    "u_static_max": ("m", "max over ξ of |u₀|, constant-load displacement"),
    "u_dyn_amp_max": ("m", "max over ξ of |U|, amplitude of the varying displacement"),
    "u_total_max": ("m", "max over ξ, t of |u₀ + Re(U e^{iωt})| = max(|u₀| + |U|)"),
    "xi_at_max": ("m", "ξ where u_total_max occurs (train centre 0, + ahead)"),
    "N_static_max": ("N", "max over ξ of |N₀|, N₀ = EA du₀/dξ, constant-load rail force"),
    "N_total_max": ("N", "max over ξ, t of |N₀ + Re(N_U e^{iωt})| = max(|N₀| + |EA U'|)"),
    "xi_at_N_max": ("m", "ξ where N_total_max occurs"),
    "N_tension_max": ("N", "largest tension over ξ, t: max(N₀ + |EA U'|, 0)"),
    "N_compression_max": ("N", "largest compression over ξ, t: max(−N₀ + |EA U'|, 0)"),
}


def summarise(evaluate: Evaluator, grid: np.ndarray, axial_stiffness: np.ndarray,
              grid_values=None, *, dynamic_only: bool = False) -> dict:
    """Summary scalars (:data:`SUMMARY_FIELDS`) of *n* cases from their profile evaluator.

    Parameters
    ----------
    evaluate : callable
        evaluate(ξ, orders, static=True, dynamic=True) → [(d^q u₀/dξ^q, d^q U/dξ^q) for q in
        orders] [m^{1−q}] (:data:`~longtrack.core.maxima.Evaluator`).
    grid : ndarray (n, p)
        ξ [m] resolving the profiles over the region that holds their maxima.
    axial_stiffness : ndarray (n,)
        EA [N], turning du/dξ into the rail force N.
    grid_values : list, optional
        [(u₀, U), (u₀', U')] on the grid if already known (spectral: from the FFT).
    dynamic_only : bool
        Only ``u_dyn_amp_max`` (and ``max_search_change``), by the same search: for a caller
        that needs max|U| alone (the cancellation map: one of six searches).

    Returns
    -------
    dict of ndarray (n,)
        The summary fields plus ``max_search_change`` and ``force_search_change``, the largest
        relative change of a displacement (rail-force) maximum in the last Newton step: an
        estimate of the maximisation error.
    """
    if dynamic_only:
        (values,) = (evaluate(grid, (0,), static=False) if grid_values is None
                     else grid_values[:1])
        dynamic = maximise(evaluate, grid, static=False, dynamic=True, grid_values=values)
        return {"u_dyn_amp_max": dynamic.value,
                "max_search_change": dynamic.change / np.where(dynamic.value > 0,
                                                               dynamic.value, 1.0)}
    values, slopes = evaluate(grid, (0, 1)) if grid_values is None else grid_values
    static = maximise(evaluate, grid, static=True, dynamic=False, grid_values=values)
    dynamic = maximise(evaluate, grid, static=False, dynamic=True, grid_values=values)
    total = maximise(evaluate, grid, grid_values=values)
    force_static = maximise(evaluate, grid, order=1, static=True, dynamic=False,
                            grid_values=slopes)
    force_total = maximise(evaluate, grid, order=1, grid_values=slopes)
    # The largest tension (N > 0) and compression: the sign of N₀ where |N| peaks has
    # N_total_max; the other sign needs its own search.
    (at_peak, _), = evaluate(force_total.location[:, None], (1,), dynamic=False)
    peak_sign = np.where(np.real(at_peak[:, 0]) >= 0, 1.0, -1.0)
    other = maximise(evaluate, grid, order=1, grid_values=slopes, signed=-peak_sign)
    other_value = np.maximum(axial_stiffness * other.value, 0.0)
    peak_value = axial_stiffness * force_total.value
    def relative_change(*maxima):
        return np.max([m.change / np.where(m.value > 0, m.value, 1.0) for m in maxima], axis=0)

    return {
        "u_static_max": static.value,
        "u_dyn_amp_max": dynamic.value,
        "u_total_max": total.value,
        "xi_at_max": total.location,
        "N_static_max": axial_stiffness * force_static.value,
        "N_total_max": axial_stiffness * force_total.value,
        "xi_at_N_max": force_total.location,
        "N_tension_max": np.where(peak_sign > 0, peak_value, other_value),
        "N_compression_max": np.where(peak_sign > 0, other_value, peak_value),
        "max_search_change": relative_change(static, dynamic, total),
        "force_search_change": relative_change(force_static, force_total, other),
    }


@dataclass(frozen=True)
class Solution:
    """Steady response of one case: u(ξ, t) = u₀(ξ) + Re(U(ξ)·e^{iωt}) (eqs. 10, 14).

    Attributes
    ----------
    xi : ndarray
        ξ = x − v t [m], origin at the train centre, positive in the direction of travel.
    u_static : ndarray
        u₀(ξ) [m], response to the constant load θ₀ (positive in the direction of travel).
    u_dynamic : ndarray of complex
        U(ξ) [m], complex amplitude of the varying part: U_c = Re U, U_s = −Im U (eq. 14).
    normal_force_static : ndarray
        N₀ = EA·du₀/dξ [N].
    normal_force_dynamic : ndarray of complex
        EA·dU/dξ [N], complex amplitude of the varying rail force.
    axial_stiffness, speed, omega, omega0, critical_speed : float
        EA [N], v [m/s], ω [rad/s], ω₀ = √(k/m) [rad/s], v_cr [m/s].
    u_static_max, u_dyn_amp_max, u_total_max, xi_at_max, N_static_max, N_total_max, xi_at_N_max,
    N_tension_max, N_compression_max
        See :data:`SUMMARY_FIELDS` [m or N]; maxima of the continuous functions.
    error_estimate, force_error_estimate : float
        Estimated relative error of the displacement and of the rail-force results.
    solver : str
        'closed', 'spectral' or 'paper'.
    details : dict
        Solver-specific facts (period λ [m], number of modes, error parts).
    """

    xi: np.ndarray
    u_static: np.ndarray
    u_dynamic: np.ndarray
    normal_force_static: np.ndarray
    normal_force_dynamic: np.ndarray
    axial_stiffness: float
    speed: float
    omega: float
    omega0: float
    critical_speed: float
    u_static_max: float
    u_dyn_amp_max: float
    u_total_max: float
    xi_at_max: float
    N_static_max: float
    N_total_max: float
    xi_at_N_max: float
    N_tension_max: float
    N_compression_max: float
    error_estimate: float
    force_error_estimate: float
    solver: str
    details: dict

    @property
    def U_c(self) -> np.ndarray:
        """U_c(ξ) = Re U [m], cosine part of eq. (14)."""
        return self.u_dynamic.real

    @property
    def U_s(self) -> np.ndarray:
        """U_s(ξ) = −Im U [m], sine part of eq. (14)."""
        return -self.u_dynamic.imag

    @property
    def envelope_upper(self) -> np.ndarray:
        """max over t of u(ξ, t) = u₀ + |U| [m]."""
        return self.u_static + np.abs(self.u_dynamic)

    @property
    def envelope_lower(self) -> np.ndarray:
        """min over t of u(ξ, t) = u₀ − |U| [m]."""
        return self.u_static - np.abs(self.u_dynamic)

    @property
    def force_envelope_upper(self) -> np.ndarray:
        """max over t of N(ξ, t) [N]."""
        return self.normal_force_static + np.abs(self.normal_force_dynamic)

    @property
    def force_envelope_lower(self) -> np.ndarray:
        """min over t of N(ξ, t) [N]."""
        return self.normal_force_static - np.abs(self.normal_force_dynamic)

    def total(self, time: float) -> np.ndarray:
        """u(ξ, t) = u₀ + U_c cos ωt + U_s sin ωt [m] at time *time* [s] (eq. 14)."""
        return self.u_static + np.real(self.u_dynamic * np.exp(1j * self.omega * time))

    def normal_force(self, time: float) -> np.ndarray:
        """N(ξ, t) [N] at time *time* [s]."""
        return self.normal_force_static + np.real(
            self.normal_force_dynamic * np.exp(1j * self.omega * time)
        )

    def to_dict(self) -> dict:
        """The summary as one JSON-ready object with SI keys."""
        return {
            "solver": self.solver,
            "v_m_s": self.speed,
            "v_cr_m_s": self.critical_speed,
            "omega_rad_s": self.omega,
            "omega0_rad_s": self.omega0,
            "omega_over_omega0": self.omega / self.omega0,
            "u_static_max_m": self.u_static_max,
            "u_dyn_amp_max_m": self.u_dyn_amp_max,
            "u_total_max_m": self.u_total_max,
            "xi_at_max_m": self.xi_at_max,
            "N_static_max_N": self.N_static_max,
            "N_total_max_N": self.N_total_max,
            "xi_at_N_max_m": self.xi_at_N_max,
            "N_tension_max_N": self.N_tension_max,
            "N_compression_max_N": self.N_compression_max,
            "error_estimate": self.error_estimate,
            "force_error_estimate": self.force_error_estimate,
            **{key: value for key, value in self.details.items() if np.isscalar(value)},
        }
