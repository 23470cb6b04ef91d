"""The RMS response of the track to random vertical irregularity, through the phased transfer
function.

Response
--------
A profile component z(x) = a·cos(Ωx + φ) fixed to the track gives each wheel the varying load
of eq. (3) at its own phase (:class:`~longtrack.loads.PhasedLoad`, κ = Ω, ω = Ωv), of
amplitude Δθ = μ_v·2·k_c·a (eqs. 2, 3: Δθ per metre of profile amplitude is μ_v·2·k_c).  With
H_Ω(ξ) the complex response amplitude per metre of profile amplitude, the stationary variance at
the moving-frame point ξ is

    var u(ξ) = ∫ S(Ω)·|H_Ω(ξ)|² dΩ,        var N(ξ) = ∫ S(Ω)·EA²·|H_Ω'(ξ)|² dΩ,

the quadrature over the band by Gauss–Legendre panels in log Ω, doubled until the RMS maxima
over the train settle.  The constant part θ₀ is deterministic and not included.  The paper's
load law is for short imperfections through the contact stiffness; for long wavelengths it
overstates the load (the suspension filters it), which the report says.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from longtrack.core.cases import Cases, characteristic_roots
from longtrack.core.model import moving_cutoff_frequency
from longtrack.core.statuses import (
    STATUS_ERROR_ABOVE_TOLERANCE,
    STATUS_OK,
    STATUS_SUPERCRITICAL,
    STATUS_UNRESOLVED,
)
from longtrack.irregularity.spectra import Band, Spectrum
from longtrack.loads.shapes import LoadDistribution

__all__ = ["Spectrum", "Band", "rms_response", "rms_responses", "band_rms", "RmsResult",
           "synthesise_profile", "superposed_response", "transfer", "RMS_STATUSES",
           "DEFAULT_PEAK_FACTOR", "MAX_NODES", "MAX_GRID_POINTS", "MAX_TERMS", "RMS_CASE_FIELDS"]

#: Gauss–Legendre points per panel of the wavenumber quadrature.
_ORDER = 8
#: Panels of the first quadrature (doubled until the RMS maxima settle).
_FIRST_PANELS = 16
#: Most quadrature wavenumbers per case: beyond, the case is 'unresolved' (bounds its work).
MAX_NODES = 2**15
#: Most ξ points over the train per case (bounds its memory).
MAX_GRID_POINTS = 2**16
#: Grid spacing in units of the shortest length scale of the response (as the closed form).
_GRID_SPACING = 0.5
#: Most transfer-function terms (wavenumbers × ξ points × load pieces, summed over the
#: quadrature's doublings) per case: beyond, 'unresolved' before the next doubling starts
#: (bounds its time: a millimetre band within the caps above ran for 11 minutes).
MAX_TERMS = 2**31
#: Complex values evaluated per block of wavenumbers (bounds memory).
_BLOCK_VALUES = 2**21
#: Stated peak factor: a Gaussian response exceeds mean + 3σ 0.13 % of the time.
DEFAULT_PEAK_FACTOR = 3.0
RMS_STATUSES = (STATUS_OK, STATUS_SUPERCRITICAL, STATUS_UNRESOLVED, STATUS_ERROR_ABOVE_TOLERANCE)


def _panel_edges(lower: float, upper: float, panels: int, breaks) -> np.ndarray:
    """Panel edges: *panels* geometric panels over [lower, upper], each break inside added."""
    edges = np.geomspace(lower, upper, panels + 1)
    inside = [b for b in breaks if lower < b < upper]
    return np.unique(np.concatenate([edges, inside]))


def _nodes(edges: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Gauss–Legendre nodes and weights of order _ORDER on every panel, in log Ω (dΩ = Ω d ln Ω)."""
    x, w = np.polynomial.legendre.leggauss(_ORDER)
    low, high = np.log(edges[:-1])[:, None], np.log(edges[1:])[:, None]
    log_nodes = 0.5 * (low + high) + 0.5 * (high - low) * x[None, :]
    nodes = np.exp(log_nodes).ravel()
    weights = (0.5 * (high - low) * w[None, :]).ravel() * nodes
    return nodes, weights


def _per_profile(load_per_profile, omega: np.ndarray) -> np.ndarray:
    """Δθ per metre of profile amplitude at each ω [rad/s]: a constant, or a law of ω."""
    if callable(load_per_profile):
        return np.asarray(load_per_profile(omega), dtype=float)
    return np.full(np.shape(omega), float(load_per_profile))


#: The fields of a case the RMS response reads (its ω, κ and Δθ are the quadrature's).
RMS_CASE_FIELDS = ("speed", "youngs_modulus", "rail_area", "mass_per_length",
                   "foundation_stiffness", "foundation_damping", "half_length", "theta0")


def _at_wavenumbers(case: Cases, wavenumbers: np.ndarray, load_per_profile) -> Cases:
    """The case repeated at each wavenumber Ω [rad/m]: κ = Ω, ω = Ωv, Δθ = *load_per_profile*
    (a constant or a law of ω)."""
    count = wavenumbers.size
    fields = {name: np.repeat(getattr(case, name), count) for name in RMS_CASE_FIELDS}
    omega = wavenumbers * case.speed[0]
    return Cases(**fields, dtheta=_per_profile(load_per_profile, omega), omega=omega,
                 imperfection_wavenumber=wavenumbers)


def transfer(case: Cases, load: LoadDistribution, wavenumbers, xi, load_per_profile
             ) -> tuple[np.ndarray, np.ndarray]:
    """H_Ω(ξ) [m/m] and dH_Ω/dξ [1/m]: the phased response amplitude per metre of profile
    amplitude, shape (wavenumbers, points), for one *case* (its ω, κ, Δθ are not read);
    *load_per_profile* Δθ per metre of profile amplitude [N/m per m], a constant (eq. 3) or a
    callable of ω [rad/s] (the wheel–track law: its phase is the same for every wheel, so
    only its magnitude enters |H|)."""
    wavenumbers = np.asarray(wavenumbers, dtype=float)
    nodes = _at_wavenumbers(case, wavenumbers, load_per_profile)
    roots = characteristic_roots(nodes, nodes.omega)
    grid = np.broadcast_to(np.asarray(xi, dtype=float), (wavenumbers.size, np.size(xi)))
    value, slope = load.dynamic_green_convolution(roots, nodes.half_length, wavenumbers, grid,
                                                  (0, 1))
    scale = nodes.dtheta[:, None]
    return scale * value, scale * slope


def _resonance(case: Cases) -> float:
    """Ω at which ω = Ωv meets the cut-off ω_c(v) (eq. 12's roots merge when c = 0) [rad/m]."""
    cutoff = moving_cutoff_frequency(case.foundation_stiffness[0], case.axial_stiffness[0],
                                     case.mass_per_length[0], case.speed[0])
    return float(cutoff / case.speed[0]) if case.speed[0] > 0 else math.inf


def _grid(case: Cases, load: LoadDistribution, lower: float, upper: float, breaks
          ) -> np.ndarray | None:
    """ξ grid over the train [m]: spacing ≤ 0.5/(shortest length scale over the band), the load's
    breakpoints included; None if it would need more than MAX_GRID_POINTS."""
    probe = np.unique(np.concatenate([np.geomspace(lower, upper, 65),
                                      [b for b in breaks if lower < b < upper]]))
    nodes = _at_wavenumbers(case, probe, 1.0)
    roots = characteristic_roots(nodes, nodes.omega)
    scale = float(np.max(roots.largest_wavenumber + load.phase_wavenumber(probe)))
    half = float(case.half_length[0])
    points = math.ceil(2 * half * scale / _GRID_SPACING) + 1
    if not math.isfinite(points) or points > MAX_GRID_POINTS:
        return None
    points = max(points, 257) | 1  # odd: every other point is the coarse check grid
    return np.linspace(-half, half, points)


def _variances(case, load, spectra, edges, grid, laws):
    """var u(ξ) [m²] and var N(ξ) [N²] per law of *laws* and spectrum (law, spectrum, ξ) on
    *grid* for the panels *edges*: the transfer per unit Δθ computed once for all the laws,
    each weighted by its |Δθ per metre of profile|² (only the law's magnitude enters |H|)."""
    nodes, weights = _nodes(edges)
    density = np.stack([spectrum.density(nodes) for spectrum in spectra]) * weights[None, :]
    per_profile = np.stack([_per_profile(law, nodes * case.speed[0]) for law in laws])
    if not np.all(np.isfinite(per_profile)):
        raise ValueError("the load law's Δθ per metre of profile amplitude is not finite over "
                         "the band: check the law's inputs")
    laws_density = np.concatenate([density * part[None, :] ** 2 for part in per_profile])
    axial = float(case.axial_stiffness[0])
    var_u = np.zeros((len(laws) * len(spectra), grid.size))
    var_n = np.zeros((len(laws) * len(spectra), grid.size))
    per_block = max(1, _BLOCK_VALUES // grid.size)
    for start in range(0, nodes.size, per_block):
        block = slice(start, start + per_block)
        value, slope = transfer(case, load, nodes[block], grid, 1.0)
        var_u += laws_density[:, block] @ np.abs(value) ** 2
        var_n += laws_density[:, block] @ (axial**2 * np.abs(slope) ** 2)
    shape = (len(laws), len(spectra), grid.size)
    return var_u.reshape(shape), var_n.reshape(shape), nodes.size


@dataclass(frozen=True)
class RmsResult:
    """RMS response of one case to each spectrum over one band (arrays over the spectra).

    Attributes
    ----------
    profile_rms : σ_z over the band [m] (closed form of the spectrum's variance).
    u_rms_max, N_rms_max : max over the train of the RMS displacement [m] and rail force [N].
    xi_u_rms_max, xi_N_rms_max : where [m] (moving frame, train centre 0, + ahead).
    quadrature_error_estimate : relative change of those maxima in the last doubling [–].
    search_error_estimate : relative change of the maxima from every other ξ point [–].
    nodes : wavenumbers of the last quadrature.
    status : 'ok', 'supercritical', 'unresolved' (not converged within MAX_NODES, or the grid
        would exceed MAX_GRID_POINTS), or 'error_above_tolerance'.
    """

    profile_rms: np.ndarray
    u_rms_max: np.ndarray
    xi_u_rms_max: np.ndarray
    N_rms_max: np.ndarray
    xi_N_rms_max: np.ndarray
    quadrature_error_estimate: np.ndarray
    search_error_estimate: np.ndarray
    nodes: int
    status: str


def _with_breakpoints(uniform: np.ndarray, load: LoadDistribution, half_length: float
                      ) -> tuple[np.ndarray, np.ndarray]:
    """The search grid (uniform ∪ the load's breakpoints, sorted) and a mask of its coarse
    subset (every other uniform point and the breakpoints), for the search error estimate."""
    breakpoints = np.asarray(load.search_points(half_length), dtype=float)
    grid = np.concatenate([uniform, breakpoints])
    coarse = np.concatenate([np.arange(uniform.size) % 2 == 0, np.ones(breakpoints.size, bool)])
    order = np.argsort(grid, kind="stable")
    return grid[order], coarse[order]


def _maxima(variance, grid, coarse):
    """max over ξ of the RMS per spectrum, where, and its relative change on the coarse grid."""
    rms = np.sqrt(variance)
    at = np.argmax(rms, axis=1)
    top = rms[np.arange(rms.shape[0]), at]
    with np.errstate(invalid="ignore", divide="ignore"):
        change = np.where(top > 0, (top - np.max(rms[:, coarse], axis=1)) / top, 0.0)
    return top, grid[at], change


def _relative(new, old):
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(new > 0, np.abs(new - old) / new, np.abs(new - old))


def rms_response(case: Cases, load: LoadDistribution, spectra: Sequence[Spectrum],
                 wavelengths: Band, load_per_profile, *, tolerance: float = 1e-3
                 ) -> RmsResult:
    """RMS displacement and rail force of one case for each of *spectra* over one band.

    Parameters
    ----------
    case : Cases
        One case: track, train and speed v > 0 (its ω, κ, Δθ are not read).
    load : LoadDistribution
        A load whose points meet the profile at their own phase (``axles_phased``,
        ``distributed_phased``).
    spectra : sequence of Spectrum
        One-sided S(Ω) [m²/(rad/m)]; one result per spectrum, one quadrature for all.
    wavelengths : Band
        λ₁ … λ₂ [m].
    load_per_profile : float or callable
        Δθ per metre of profile amplitude [N/m per m]: μ_v·2·k_c (eq. 3), or a callable of
        ω [rad/s] (a law of the varying load, :attr:`LoadLaw.per_amplitude`).
    tolerance : float
        Relative tolerance of the RMS maxima (quadrature and ξ search) [–].
    """
    return rms_responses(case, load, spectra, wavelengths, [load_per_profile],
                         tolerance=tolerance)[0]


def rms_responses(case: Cases, load: LoadDistribution, spectra: Sequence[Spectrum],
                  wavelengths: Band, laws: Sequence, *, tolerance: float = 1e-3
                  ) -> list[RmsResult]:
    """:func:`rms_response` of one case under each of *laws* (each a ``load_per_profile``),
    on one quadrature: the transfer function, most of the work, is evaluated once per
    wavenumber for them all, and each law's result is the one of the first doubling at which
    its own maxima settle, as it would be alone."""
    if len(case) != 1:
        raise ValueError(f"rms_response takes one case, got {len(case)}")
    if getattr(load, "in_phase", True):
        raise ValueError("a random profile is fixed to the track: use a load whose points meet "
                         "it at their own phase (axles_phased, distributed_phased)")
    if not (math.isfinite(tolerance) and 0 < tolerance < 1):
        raise ValueError(f"tolerance must lie in (0, 1), got {tolerance!r}")
    if case.speed[0] <= 0:
        raise ValueError(f"speed must be > 0 for a moving train, got {case.speed[0]!r} m/s")
    count = len(spectra)
    lower, upper = wavelengths.wavenumbers
    profile = np.sqrt([spectrum.variance(lower, upper) for spectrum in spectra])
    empty = np.full(count, np.nan)

    def failed(status, nodes=0):
        return RmsResult(profile, empty, empty, empty, empty, empty, empty, nodes, status)

    if case.effective_stiffness[0] <= 0:
        return [failed(STATUS_SUPERCRITICAL) for _ in laws]
    breaks = [_resonance(case)]
    uniform = _grid(case, load, lower, upper, breaks)
    if uniform is None:
        return [failed(STATUS_UNRESOLVED) for _ in laws]
    grid, coarse = _with_breakpoints(uniform, load, float(case.half_length[0]))
    panels, nodes, terms = _FIRST_PANELS, 0, 0
    pieces = len(load.axle_positions) if load.axle_positions is not None else 2
    results: list[RmsResult | None] = [None] * len(laws)
    previous = {}  # law → its maxima (u, N) at the doubling before
    while pending := [index for index, result in enumerate(results) if result is None]:
        edges = _panel_edges(lower, upper, panels, breaks)
        terms += (edges.size - 1) * _ORDER * grid.size * pieces
        if (edges.size - 1) * _ORDER > MAX_NODES or terms > MAX_TERMS:
            return [failed(STATUS_UNRESOLVED, nodes) if result is None else result
                    for result in results]
        # only the laws not yet settled: a settled one's Δθ (a quadrature of its own under
        # the wheel–track law) is not evaluated again
        var_u, var_n, nodes = _variances(case, load, spectra, edges, grid,
                                         [laws[index] for index in pending])
        for index, law_u, law_n in zip(pending, var_u, var_n, strict=True):
            u, n = _maxima(law_u, grid, coarse), _maxima(law_n, grid, coarse)
            if index in previous:
                quadrature = np.maximum(_relative(u[0], previous[index][0][0]),
                                        _relative(n[0], previous[index][1][0]))
                if np.all(quadrature <= tolerance):
                    search = np.maximum(u[2], n[2])
                    status = (STATUS_OK if np.all(search <= tolerance)
                              else STATUS_ERROR_ABOVE_TOLERANCE)
                    results[index] = RmsResult(profile, u[0], u[1], n[0], n[1], quadrature,
                                               search, nodes, status)
            previous[index] = (u, n)
        panels *= 2
    return results


def band_rms(spectra: Sequence[Spectrum], wavelengths: Band, speed: float, magnitude, *,
             tolerance: float = 1e-3) -> tuple[np.ndarray, np.ndarray]:
    """RMS over the band of a quantity whose magnitude per metre of profile amplitude is
    *magnitude*(ω) at ω = vΩ [rad/s]: √∫ S(Ω)·magnitude(vΩ)² dΩ per spectrum (the axle force of
    the wheel–track law, say), and its quadrature estimate (the relative change when the
    Gauss–Legendre panels are doubled, until it is within *tolerance* or at MAX_NODES)."""
    lower, upper = wavelengths.wavenumbers
    panels, previous = _FIRST_PANELS, None
    while True:
        nodes, weights = _nodes(_panel_edges(lower, upper, panels, []))
        density = np.stack([spectrum.density(nodes) for spectrum in spectra]) * weights[None, :]
        value = np.sqrt(density @ np.asarray(magnitude(nodes * speed), dtype=float) ** 2)
        if previous is not None:
            change = _relative(value, previous)
            if np.all(change <= tolerance) or 2 * nodes.size > MAX_NODES:
                return value, change
        previous, panels = value, 2 * panels


def synthesise_profile(spectrum: Spectrum, wavelengths: Band, components: int
                       ) -> tuple[np.ndarray, np.ndarray]:
    """Wavenumbers Ω_n [rad/m] and amplitudes a_n [m] of a random-phase profile
    z(x) = Σ a_n cos(Ω_n x + φ_n) with the spectrum over the band: *components* equal
    intervals ΔΩ, Ω_n their midpoints, a_n = √(2·S(Ω_n)·ΔΩ) (one-sided S: E z² = Σ a_n²/2).
    The phases φ_n, uniform on [0, 2π), are the caller's (a seeded generator)."""
    lower, upper = wavelengths.wavenumbers
    step = (upper - lower) / components
    wavenumbers = lower + step * (np.arange(components) + 0.5)
    return wavenumbers, np.sqrt(2 * spectrum.density(wavenumbers) * step)


def superposed_response(transfer_values: np.ndarray, amplitudes: np.ndarray, phases: np.ndarray
                        ) -> np.ndarray:
    """u = Re Σ_n a_n·e^{iφ_n}·H_n at t = 0 for each row of *phases* (realisations × components),
    H_n = *transfer_values* (components,) at one ξ: responses by superposition [m]."""
    return np.real(np.exp(1j * phases) @ (amplitudes * transfer_values))
