"""One entry point per use: :func:`solve` for one case with profiles, :func:`summarise_cases` for
many cases, summary scalars only.  Both dispatch to a solver of
:data:`longtrack.api.SOLVERS`."""

from __future__ import annotations

import numpy as np

from longtrack.core.cases import Cases
from longtrack.core.foundations import FOUNDATIONS, with_loaded_stretch
from longtrack.core.layered import prepare_track
from longtrack.core.model import Imperfection, Track, Train
from longtrack.core.registry import Registry
from longtrack.core.solution import SUMMARY_FIELDS, Solution
from longtrack.core.statuses import (
    STATUS_ADVICE,
    STATUS_ERROR_ABOVE_BOUND,
    STATUS_NO_DECAY,
    STATUS_OK,
    STATUS_PERIOD_TOO_SHORT,
    STATUS_RESONANT,
    STATUS_SUPERCRITICAL,
    STATUS_TOLERANCE_NOT_MET,
    status_error,
)
from longtrack.loads.shapes import LoadDistribution, UniformLoad
from longtrack.solvers.base import Solver, SolverOptions
from longtrack.solvers.closed import ClosedSolver
from longtrack.solvers.nonlinear import NonlinearSolver
from longtrack.solvers.paper import PaperSolver
from longtrack.solvers.spectral import SpectralSolver

__all__ = ["SOLVERS", "solvers_taking", "solve", "solve_case", "summarise_cases"]


def summarise_cases(cases: Cases, solver: str = "closed", *, load: LoadDistribution | None = None,
                    options: SolverOptions | None = None, **option_values) -> dict:
    """Summary scalars for many cases (see :data:`~longtrack.core.solution.SUMMARY_FIELDS`).

    *solver* names an entry of :data:`~longtrack.api.SOLVERS`; its options are *options*, an
    instance of its own :attr:`~longtrack.solvers.base.Solver.Options` (``SpectralOptions``,
    ``PaperOptions``, ``NonlinearOptions``), or given by name (``tolerance=1e-6``,
    ``phases=128``); a name the solver does not take is a TypeError.  Cases that have no
    steady state get a ``status`` other than 'ok' and NaN numbers.
    """
    method = SOLVERS[solver]
    options = method.options_given(options, **option_values)
    _check_foundation(cases, method)
    return method.summarise(cases, load or UniformLoad(), options)


def _check_foundation(cases: Cases, method) -> None:
    """A solver given cases with a loaded stretch of their own must be able to solve it."""
    def takes_a_loaded_stretch(solver: Solver) -> bool:
        return any(FOUNDATIONS[name].loaded_stretch for name in solver.foundations)

    if cases.segmented.any() and not takes_a_loaded_stretch(method):
        able = [name for name, solver in SOLVERS.items() if takes_a_loaded_stretch(solver)]
        raise ValueError(f"the {method.name} solver takes a uniform foundation; cases with a "
                         f"loaded track under the train ({', '.join(with_loaded_stretch())}) "
                         f"need the {' or '.join(able)} solver")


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
    options: SolverOptions | None = None,
    **option_values,
) -> Solution:
    """Steady response of one case, with profiles on ξ [m] and the summary scalars.

    Parameters
    ----------
    track, train, imperfection
        The model (:mod:`longtrack.core.model`); ω = 2πv/L_s and Δθ from the imperfection unless
        *omega* [rad/s] or *dtheta* [N/m] are given; θ₀ [N/m] from the train unless *theta0*.
    speed : float
        v [m/s], below v_cr; a scalar (many cases go through :func:`summarise_cases`).
    solver : str
        A name of :data:`~longtrack.api.SOLVERS`: 'closed' (exact), 'spectral'
        (automatic λ and n for a *tolerance*, or a fixed *discretisation*) or 'paper' (the
        paper's 4×4 systems, default λ = 780 m, n = 1000; *p1* 'corrected' or 'printed').
    options, **option_values
        The solver's options: an instance of its
        :attr:`~longtrack.solvers.base.Solver.Options`, or its options by name
        (``tolerance=1e-6``, ``discretisation=lt.Discretisation(780.0, 1000)``, ``p1=...``).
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
    NoDecayError, ValueError
        The solver cannot give this case an answer (its status says why).
    """
    for name, value in (("speed", speed), ("omega", omega), ("dtheta", dtheta),
                        ("theta0", theta0)):
        if value is not None and np.ndim(value) != 0:
            raise ValueError(f"solve takes one case: {name} must be a scalar, got shape "
                             f"{np.shape(value)}; use summarise_cases for many cases")
    cases = Cases.from_model(track, train, speed, imperfection, omega=omega, dtheta=dtheta,
                             theta0=theta0)
    return solve_case(cases, solver=solver, load=load, xi=xi, options=options, **option_values)


def solve_case(cases: Cases, *, solver: str = "closed", load: LoadDistribution | None = None,
               xi=None, options: SolverOptions | None = None, **option_values) -> Solution:
    """:func:`solve` for one case given as a :class:`~longtrack.core.cases.Cases` of length 1."""
    if len(cases) != 1:
        raise ValueError(f"solve_case takes one case, got {len(cases)}; use summarise_cases")
    method = SOLVERS[solver]
    options = method.options_given(options, **option_values)
    _check_foundation(cases, method)
    _raise_for_status(prepare_track(cases).status[0], cases, options)
    result = method.single(cases, load or UniformLoad(), xi, options)
    _raise_for_status(result.status, cases, options)
    u0, u, du0, du = result.profiles
    summary = result.summary
    ea = float(cases.axial_stiffness[0])
    return Solution(
        xi=result.grid, u_static=u0, u_dynamic=u, normal_force_static=ea * du0,
        normal_force_dynamic=ea * du, axial_stiffness=ea, speed=float(cases.speed[0]),
        omega=float(cases.omega[0]), omega0=float(cases.cutoff_frequency[0]),
        critical_speed=float(cases.critical_speed[0]),
        **{name: float(summary[name][0]) for name in SUMMARY_FIELDS},
        error_estimate=float(summary["error_estimate"][0]),
        force_error_estimate=float(summary["force_error_estimate"][0]),
        solver=solver, details=result.details,
    )


def _raise_for_status(status: str, cases: Cases, options: SolverOptions) -> None:
    """Raise the error that a single case's status stands for (nothing for 'ok'): a
    :class:`CaseStatusError` (or its subclass for the status) saying what happened and what to
    change (:data:`~longtrack.core.statuses.STATUS_ADVICE`)."""
    if status == STATUS_OK:
        return
    facts = {
        STATUS_SUPERCRITICAL: f"speed {cases.speed[0]} m/s is not below the critical speed "
                              + (f"√(EA/m_r) = "
                                 f"{np.sqrt(cases.axial_stiffness[0] / cases.rail_mass[0]):.1f}"
                                 " m/s of the rails on their fastenings" if cases.layered[0] else
                                 f"v_cr = {cases.critical_speed[0]:.1f} m/s (eq. 7)")
                              + ": no steady state exists",
        STATUS_RESONANT: (f"the loaded stretch under the train (c_L = "
                          f"{cases.loaded_damping[0]:g} N·s/m², c = "
                          f"{cases.foundation_damping[0]:g} outside) is undamped, or so lightly "
                          "damped, at its own moving cut-off that the closed form's matching "
                          "cannot resolve the response" if cases.segmented[0] else
                          "undamped track (c = 0) loaded exactly at the moving cut-off "
                          "frequency: the response is unbounded"),
        STATUS_NO_DECAY: "undamped load above the cut-off frequency radiates waves that never "
                         "decay: no period is long enough",
        STATUS_PERIOD_TOO_SHORT: f"the period must exceed the train length "
                                 f"({2 * cases.half_length[0]} m)",
    }
    # These two read options that only the solvers giving them have.
    if status == STATUS_TOLERANCE_NOT_MET:
        facts[status] = (f"the spectral solver cannot meet the tolerance {options.tolerance} "
                         "within its largest number of modes")
    if status == STATUS_ERROR_ABOVE_BOUND:
        facts[status] = (f"the error estimate of the fixed discretisation exceeds the bound "
                         f"{options.error_bound} (or is not finite)")
    message = (f"{facts[status]}; {STATUS_ADVICE[status]}" if status in facts else None)
    raise status_error(status, message)


#: The solvers, by name: one table (like SciPy's ``solve_ivp`` methods).  Adding a solver is one
#: module with a :class:`~longtrack.solvers.base.Solver` subclass and one row here; the command
#: line, the config check and the case ids read their choices from this table.
SOLVERS: Registry[Solver] = Registry("solver", {
    "closed": ClosedSolver(),
    "spectral": SpectralSolver(),
    "paper": PaperSolver(),
    "nonlinear": NonlinearSolver(),
})


def solvers_taking(load: str, foundation: str) -> list[str]:
    """The names of the solvers that take the load model *load* on the foundation *foundation*
    (:meth:`~longtrack.solvers.base.Solver.refusal` is None), in registry order."""
    return [name for name, solver in SOLVERS.items() if solver.refusal(load, foundation) is None]
