"""One entry point per use: :func:`solve` for one case with profiles, :func:`summarise_cases` for
many cases, summary scalars only."""

from __future__ import annotations

import numpy as np

from .cases import (
    STATUS_OK,
    STATUS_RESONANT,
    STATUS_SUPERCRITICAL,
    Cases,
    characteristic_roots,
)
from .closed import closed_evaluator, paper_eq10, profile_grid, summarise_closed
from .loads import LoadDistribution, UniformLoad
from .model import Imperfection, Track, Train, beta
from .paper import PaperSeries
from .solution import SUMMARY_FIELDS, Solution, summarise
from .spectral import (
    PAPER_DISCRETISATION,
    STATUS_NO_DECAY,
    STATUS_PERIOD_TOO_SHORT,
    STATUS_TOLERANCE_NOT_MET,
    Discretisation,
    NoDecayError,
    SpectralSeries,
    summarise_spectral,
)

__all__ = ["SOLVERS", "SupercriticalSpeedError", "ResonanceError", "solve", "summarise_cases"]

SOLVERS = ("closed", "spectral", "paper")
_PROFILE_BLOCK = 256  # ξ points per block of direct Fourier summation


class SupercriticalSpeedError(ValueError):
    """v ≥ v_cr = √(EA/m): no steady state exists (eq. 7)."""


class ResonanceError(ValueError):
    """Undamped track with ω exactly at the moving cut-off: the response is unbounded."""


def summarise_cases(cases: Cases, solver: str = "closed", *, load: LoadDistribution | None = None,
                    tolerance: float = 1e-4,
                    discretisation: Discretisation | None = None) -> dict:
    """Summary scalars for many cases (see :data:`~longtrack.solution.SUMMARY_FIELDS`).

    ``closed`` and ``spectral`` are vectorised; ``paper`` solves case by case (the reference).
    Cases that have no steady state get a ``status`` other than 'ok' and NaN numbers.
    """
    if solver == "closed":
        return summarise_closed(cases, load)
    if solver == "spectral":
        return summarise_spectral(cases, load, tolerance=tolerance,
                                  discretisation=discretisation)
    if solver == "paper":
        rows = [_paper_summary(cases.subset([i]), load or UniformLoad(),
                               discretisation or PAPER_DISCRETISATION)
                for i in range(len(cases))]
        return {key: np.array([row[key] for row in rows]) for key in rows[0]}
    raise ValueError(f"solver must be one of {SOLVERS}, got {solver!r}")


def solve(
    track: Track,
    train: Train,
    speed: float,
    imperfection: Imperfection | None = None,
    *,
    omega: float | None = None,
    dtheta: float | None = None,
    theta0: float | None = None,
    solver: str = "closed",
    load: LoadDistribution | None = None,
    xi=None,
    tolerance: float = 1e-4,
    discretisation: Discretisation | None = None,
    p1: str = "corrected",
) -> Solution:
    """Steady response of one case, with profiles on ξ [m] and the summary scalars.

    Parameters
    ----------
    track, train, imperfection
        The model (:mod:`longtrack.model`); ω = 2πv/L_s and Δθ from the imperfection unless
        *omega* [rad/s] or *dtheta* [N/m] are given.
    speed : float
        v [m/s], below v_cr.
    solver : {'closed', 'spectral', 'paper'}
        Closed form (exact), spectral (automatic λ and n for *tolerance*, or a fixed
        *discretisation*) or the paper's 4×4 systems (default λ = 780 m, n = 1000; *p1*
        'corrected' or 'printed').
    load : LoadDistribution
        Shape of the load over the train (default uniform, as in the paper).
    xi : array_like, optional
        Where to give the profiles; by default a grid covering the response.

    Raises
    ------
    SupercriticalSpeedError
        v ≥ v_cr.
    ResonanceError
        c = 0 and ω at the moving cut-off.
    """
    if solver not in SOLVERS:
        raise ValueError(f"solver must be one of {SOLVERS}, got {solver!r}")
    load = UniformLoad() if load is None else load
    profiles = None
    cases = Cases.from_model(track, train, speed, imperfection, omega=omega, dtheta=dtheta,
                             theta0=theta0)
    _raise_for_status(cases.status()[0], cases, tolerance)
    if solver == "closed":
        summary = summarise_closed(cases, load)
        evaluate, grid = _closed_profiles(cases, load, xi)
        details = {}
    elif solver == "spectral":
        summary = summarise_spectral(cases, load, tolerance=tolerance,
                                     discretisation=discretisation)
        _raise_for_status(summary["status"][0], cases, tolerance)
        disc = Discretisation(float(summary["period"][0]), int(summary["modes"][0]))
        series = SpectralSeries.build(cases, load, disc)
        evaluate = series.evaluate
        if xi is None:  # the FFT grid: synthesise by inverse FFT, not by direct sums
            grid = series.grid
            (u0, u), (du0, du) = series.on_grid((0, 1))
            profiles = [u0[0], u[0], du0[0], du[0]]
        else:
            grid = np.asarray(xi, dtype=float)
        details = {key: float(summary[key][0]) for key in
                   ("period", "modes", "wrap_error", "truncation_error", "force_error_estimate")}
    else:
        disc = discretisation or PAPER_DISCRETISATION
        if disc.period <= 2 * cases.half_length[0]:
            _raise_for_status(STATUS_PERIOD_TOO_SHORT, cases, tolerance)
        series = PaperSeries.solve(cases, load, disc, p1)
        summary = {key: np.atleast_1d(value)
                   for key, value in _paper_summary(cases, load, disc, p1, series).items()}
        evaluate = _paper_evaluator(cases, load, series)
        size = disc.fft_size
        grid = (-disc.period / 2 + disc.period * np.arange(size) / size if xi is None
                else np.asarray(xi, dtype=float))
        details = {"period": disc.period, "modes": disc.modes, "p1": p1}
    profiles = _profiles(evaluate, grid) if profiles is None else profiles
    if solver == "paper":
        b = beta(cases.foundation_stiffness, cases.axial_stiffness, cases.mass_per_length,
                 cases.speed)[0]
        profiles[0] = paper_eq10(grid, cases.theta0[0], cases.foundation_stiffness[0], b,
                                 cases.half_length[0])
    u0, u, du0, du = profiles
    ea = float(cases.axial_stiffness[0])
    return Solution(
        xi=grid, u_static=u0, u_dynamic=u, normal_force_static=ea * du0,
        normal_force_dynamic=ea * du, axial_stiffness=ea, speed=float(cases.speed[0]),
        omega=float(cases.omega[0]), omega0=float(cases.cutoff_frequency[0]),
        critical_speed=float(cases.critical_speed[0]),
        **{name: float(summary[name][0]) for name in SUMMARY_FIELDS},
        error_estimate=float(summary["error_estimate"][0]),
        solver=solver, details=details,
    )


def _raise_for_status(status: str, cases: Cases, tolerance: float) -> None:
    """Raise the error that a single case's status stands for (nothing for 'ok')."""
    if status == STATUS_SUPERCRITICAL:
        raise SupercriticalSpeedError(
            f"speed {cases.speed[0]} m/s is not below the critical speed v_cr = "
            f"{cases.critical_speed[0]:.1f} m/s (eq. 7): no steady state exists")
    if status == STATUS_RESONANT:
        raise ResonanceError(
            "undamped track (c = 0) loaded exactly at the moving cut-off frequency: the "
            "response is unbounded; give c > 0")
    if status == STATUS_NO_DECAY:
        raise NoDecayError(
            "undamped load above the cut-off frequency radiates waves that never decay: no "
            "period is long enough; use the closed form (limiting absorption)")
    if status == STATUS_PERIOD_TOO_SHORT:
        raise ValueError("the period must exceed the train length "
                         f"({2 * cases.half_length[0]} m)")
    if status == STATUS_TOLERANCE_NOT_MET:
        raise ValueError(f"the spectral solver cannot meet the tolerance {tolerance} within "
                         "its largest number of modes; give a larger tolerance")


def _profiles(evaluate, xi):
    """[u₀, U, u₀', U'] at the points *xi*, evaluated in blocks."""
    parts = [[], [], [], []]
    flat = np.asarray(xi, dtype=float).ravel()
    for start in range(0, flat.size, _PROFILE_BLOCK):
        block = flat[start:start + _PROFILE_BLOCK][None, :]
        (u0, u), (du0, du) = evaluate(block, (0, 1))
        for part, values in zip(parts, (u0, u, du0, du), strict=True):
            part.append(values[0])
    return [np.concatenate(part) for part in parts]


def _closed_profiles(cases, load, xi):
    static = characteristic_roots(cases, np.zeros(1))
    dynamic = characteristic_roots(cases, cases.omega)
    grid = profile_grid(cases, static, dynamic) if xi is None else np.asarray(xi, dtype=float)
    return closed_evaluator(cases, static, dynamic, load), grid


def _paper_evaluator(case: Cases, load: LoadDistribution, series: PaperSeries):
    """u₀ from eq. (10) (the closed form with c = 0, which equals it), U from the 4×4 series."""
    undamped = Cases(**{**case.__dict__, "foundation_damping": np.zeros(1)})
    static_roots = characteristic_roots(undamped, np.zeros(1))
    dynamic_roots = characteristic_roots(undamped, undamped.omega)
    static = closed_evaluator(undamped, static_roots, dynamic_roots, load)

    def evaluate(xi, orders):
        return [(a, series.evaluate(xi, order))
                for (a, _), order in zip(static(xi, orders), orders, strict=True)]

    return evaluate


def _paper_summary(case: Cases, load: LoadDistribution, disc: Discretisation,
                   p1: str = "corrected", series: PaperSeries | None = None) -> dict:
    """Summary of one case by the paper's method; the error estimate is that of the same
    truncated series computed spectrally (identical to it, see the tests)."""
    status = case.status()[0]
    if status == STATUS_OK and disc.period <= 2 * case.half_length[0]:
        status = STATUS_PERIOD_TOO_SHORT
    nan_row = {name: np.nan for name in SUMMARY_FIELDS}
    if status != STATUS_OK:
        return {**nan_row, "error_estimate": np.nan, "status": status,
                "omega0": case.cutoff_frequency[0], "v_cr": case.critical_speed[0]}
    series = PaperSeries.solve(case, load, disc, p1) if series is None else series
    evaluate = _paper_evaluator(case, load, series)
    size = disc.fft_size
    grid = (-disc.period / 2 + disc.period * np.arange(size) / size)[None, :]
    result = summarise(evaluate, grid, case.axial_stiffness)
    estimate = summarise_spectral(case, load, discretisation=disc)["error_estimate"][0]
    row = {name: float(result[name][0]) for name in SUMMARY_FIELDS}
    return {**row, "error_estimate": float(estimate), "status": status,
            "omega0": float(case.cutoff_frequency[0]), "v_cr": float(case.critical_speed[0])}
