"""What every solver provides: the options it reads, the batch summary, one case with profiles.

A solver is one object (a subclass of :class:`Solver`) registered by name in
:data:`longtrack.api.SOLVERS`; :func:`longtrack.solve` and
:func:`longtrack.summarise_cases` dispatch to it, the pipeline and the command line read their
choices from the registry.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from longtrack.core.paper_statements import PAPER_MODES, PAPER_PERIOD_M
from longtrack.core.solution import SUMMARY_FIELDS
from longtrack.core.statuses import STATUS_OK
from longtrack.loads.models import LOADS

if TYPE_CHECKING:
    from longtrack.core.cases import Cases
    from longtrack.loads.shapes import LoadDistribution

__all__ = ["SolverOptions", "SingleCase", "Solver", "evaluate_profiles", "P1_FORMS",
           "NONLINEAR_METHODS", "PERIODIC_PHASES"]

#: The two forms of P₁ in eq. (19): the one derived from eq. (15), and the one printed.
P1_FORMS = ("corrected", "printed")
#: How the nonlinear solver solves the varying load on the bilinear track.
NONLINEAR_METHODS = ("periodic", "time_domain")
#: The periodic state's resolutions: samples per load period of a material point's history.
PERIODIC_PHASES = (32, 64, 128, 256, 512)
_PROFILE_BLOCK = 256  # ξ points per block of direct evaluation (bounds memory)


@dataclass(frozen=True)
class Discretisation:
    """Period λ [m] and number of modes n of the Fourier series (eq. 16)."""

    period: float
    modes: int

    def __post_init__(self) -> None:
        if not (np.isfinite(self.period) and self.period > 0):
            raise ValueError(f"period must be > 0 m, got {self.period!r}")
        if int(self.modes) != self.modes or self.modes < 1:
            raise ValueError(f"modes must be a whole number >= 1, got {self.modes!r}")
        object.__setattr__(self, "modes", int(self.modes))

    @property
    def fft_size(self) -> int:
        """Smallest power of two holding the 2n + 1 modes."""
        return int(2 ** np.ceil(np.log2(2 * self.modes + 1)))

    def fits(self, half_length):
        """True where the period is longer than the train 2·l_t [m] (a train longer than the
        period overlaps its own periodic copies: no answer, status 'period_too_short')."""
        return self.period > 2 * np.asarray(half_length)

    def doubled(self) -> Discretisation:
        """Twice the period at the same Ω_max (for the wrap-around estimate)."""
        return Discretisation(2 * self.period, 2 * self.modes)


#: The paper's own choice (section 5): λ = 2·300 m + 180 m = 780 m, n = 1000 modes.
PAPER_DISCRETISATION = Discretisation(period=PAPER_PERIOD_M, modes=PAPER_MODES)


@dataclass(frozen=True)
class SolverOptions:
    """Method options; each solver reads only those named in its :attr:`Solver.options`.

    Parameters
    ----------
    tolerance : float
        Relative tolerance [–] of the automatic spectral discretisation, 0 < tol < 1.
    discretisation : Discretisation, optional
        Fixed period λ [m] and number of modes n (the paper's method: λ = 780 m, n = 1000);
        None: chosen for *tolerance* (spectral) or the paper's (paper solver).
    p1 : {'corrected', 'printed'}
        P₁ of eq. (19) for the paper solver: derived from eq. (15), or as printed.
    error_bound : float
        Largest error estimate [–] a fixed discretisation may have and its case still be
        'ok' (default 10 %; ``math.inf`` for studies of the error itself); a non-finite
        estimate is never 'ok'.
    travel : float
        How far the train runs over the track in the time domain [m] (nonlinear solver).
    grid_spacing : float
        Grid spacing dx of the time domain [m] (nonlinear solver).
    nonlinear_method : {'periodic', 'time_domain'}
        How the nonlinear solver finds the varying load's response on the bilinear track: its
        periodic steady state in the moving frame, or a passage in the time domain over
        *travel* (the independent reference).
    phases : int
        The periodic state's resolution: samples per load period of each material point's
        history (on a grid of phases/4 points per imperfection length), a power of two from
        32 to 512 (its estimate compares it with half as many).
    """

    tolerance: float = 1e-4
    discretisation: Discretisation | None = None
    p1: str = "corrected"
    error_bound: float = 0.1
    travel: float = 600.0
    grid_spacing: float = 0.5
    nonlinear_method: str = "periodic"
    phases: int = 64

    def __post_init__(self) -> None:
        if self.nonlinear_method not in NONLINEAR_METHODS:
            raise ValueError(f"nonlinear_method must be one of {', '.join(NONLINEAR_METHODS)}, "
                             f"got {self.nonlinear_method!r}")
        if self.phases not in PERIODIC_PHASES:
            raise ValueError(f"phases must be one of {', '.join(map(str, PERIODIC_PHASES))}, "
                             f"got {self.phases!r}")
        object.__setattr__(self, "phases", int(self.phases))
        for name in ("travel", "grid_spacing"):
            value = float(getattr(self, name))
            if not (math.isfinite(value) and value > 0):
                raise ValueError(f"{name} must be a finite number > 0 m, got "
                                 f"{getattr(self, name)!r}")
            object.__setattr__(self, name, value)
        tolerance = float(self.tolerance)
        if not (math.isfinite(tolerance) and 0 < tolerance < 1):
            raise ValueError(f"tolerance must be a number in (0, 1), got {self.tolerance!r}")
        object.__setattr__(self, "tolerance", tolerance)
        bound = float(self.error_bound)
        if not bound > 0:  # math.inf: no bound, but a non-finite estimate is still not 'ok'
            raise ValueError(f"error_bound must be a number > 0, got {self.error_bound!r}")
        object.__setattr__(self, "error_bound", bound)
        if self.p1 not in P1_FORMS:
            raise ValueError(f"p1 must be one of {', '.join(P1_FORMS)}, got {self.p1!r}")

    def describe(self, names) -> dict:
        """The options *names* as plain JSON values (for case ids and provenance)."""
        out = {}
        for name in names:
            value = getattr(self, name)
            if name == "discretisation" and value is not None:
                value = {"period_m": value.period, "modes": value.modes}
            out[name] = value
        return out


@dataclass(frozen=True)
class SingleCase:
    """One case solved with profiles.

    Attributes
    ----------
    summary : dict
        The batch summary of the case (arrays of length 1, see ``summarise``).
    grid : ndarray
        ξ [m] of the profiles.
    profiles : list of ndarray
        [u₀, U, du₀/dξ, dU/dξ] on *grid* [m, m, –, –]; None when the status is not 'ok'.
    details : dict
        Solver-specific facts for :attr:`longtrack.Solution.details`.
    """

    summary: dict
    grid: np.ndarray | None = None
    profiles: list | None = None
    details: dict = field(default_factory=dict)

    @property
    def status(self) -> str:
        return str(self.summary["status"][0])


class Solver:
    """Base of the registered solvers.

    Attributes
    ----------
    name : str
        Registry key.
    description : str
        One line for the command line and the README.
    options : tuple of str
        The :class:`SolverOptions` fields that change this solver's numbers (they enter the
        case id of a study).
    statuses : tuple of str
        Every status its summaries may carry besides 'ok' (any other is a bug, refused by
        :meth:`summarise`).
    foundations : tuple of str
        Foundation models (:data:`longtrack.core.foundations.FOUNDATIONS`) it can solve.
    loads : tuple of str or None
        Load models (:data:`longtrack.loads.models.LOADS`) it can take; None: every one.
    in_phase_only : bool
        True if it takes only loads in phase along the train (the paper's real series).
    estimates : tuple of str
        Every error estimate (and discretisation fact) its summaries carry: each is a column of
        a study table.
    units : dict
        Unit of each estimate that is not a relative one ('relative' otherwise).
    """

    name = ""
    description = ""
    options: tuple[str, ...] = ()
    statuses: tuple[str, ...] = ()
    foundations: tuple[str, ...] = ("uniform",)
    loads: tuple[str, ...] | None = None
    in_phase_only = False
    estimates: tuple[str, ...] = ("error_estimate", "force_error_estimate")
    units: dict[str, str] = {}

    def refusal(self, load: str, foundation: str) -> tuple[str, str] | None:
        """Why this solver cannot take the load model *load* on the foundation model
        *foundation* (names of :data:`~longtrack.loads.models.LOADS` and
        :data:`~longtrack.core.foundations.FOUNDATIONS`): (the key at fault, 'load' or
        'foundation', and a sentence saying what it takes), or None if it can.  The one check
        of the config, the command line and the entry points."""
        if foundation not in self.foundations:
            return "foundation", (f"solver {self.name!r} cannot solve the {foundation!r} "
                                  f"foundation; it solves {', '.join(self.foundations)}")
        if self.loads is not None and load not in self.loads:
            return "load", (f"solver {self.name!r} takes the load {', '.join(self.loads)}, "
                            f"not {load!r}")
        if self.in_phase_only and not LOADS[load].in_phase:
            return "load", (f"solver {self.name!r} takes a load in phase along the train, not "
                            f"{load!r}; use closed or spectral")
        return None

    def estimate_units(self) -> dict[str, str]:
        """Estimate column → unit, in column order."""
        return {name: self.units.get(name, "relative") for name in self.estimates}

    def summarise(self, cases: Cases, load: LoadDistribution, options: SolverOptions) -> dict:
        """Summary scalars of every case (one row per case): the solver's own
        (:meth:`solve_batch`), then what every solver's summary has alike: NaN numbers where the
        status is not 'ok', and each case's ω₀ = √(k/m) [rad/s] and v_cr = √(EA/m) [m/s]."""
        out = self.solve_batch(cases, load, options)
        undeclared = set(map(str, out["status"])) - {STATUS_OK, *self.statuses}
        if undeclared:
            raise RuntimeError(f"solver {self.name!r} gave the status(es) "
                               f"{', '.join(sorted(undeclared))} it does not declare in "
                               "`statuses`; this is a bug, please report it")
        not_ok = np.asarray(out["status"]) != STATUS_OK
        for name in SUMMARY_FIELDS:
            out[name] = np.where(not_ok, np.nan, np.asarray(out[name], dtype=float))
        out["omega0"] = cases.cutoff_frequency
        out["v_cr"] = cases.critical_speed
        return out

    def solve_batch(self, cases: Cases, load: LoadDistribution, options: SolverOptions
                    ) -> dict:
        """The solver's summary of every case: the
        :data:`~longtrack.core.solution.SUMMARY_FIELDS`, its :attr:`estimates` and ``status``
        (see :func:`longtrack.solvers.closed.summarise_closed`)."""
        raise NotImplementedError

    def single(self, cases: Cases, load: LoadDistribution, xi, options: SolverOptions
               ) -> SingleCase:
        """One case (``len(cases) == 1``) with profiles on *xi* [m] (None: the solver's own
        grid covering the response)."""
        raise NotImplementedError


def evaluate_profiles(evaluate, xi) -> list[np.ndarray]:
    """[u₀, U, u₀', U'] of one case at the points *xi* [m], evaluated in blocks.

    *evaluate* is an evaluator as in :mod:`longtrack.core.maxima` for a single case.
    """
    parts = [[], [], [], []]
    flat = np.asarray(xi, dtype=float).ravel()
    for start in range(0, flat.size, _PROFILE_BLOCK):
        block = flat[start:start + _PROFILE_BLOCK][None, :]
        (u0, u), (du0, du) = evaluate(block, (0, 1))
        for part, values in zip(parts, (u0, u, du0, du), strict=True):
            part.append(values[0])
    return [np.concatenate(part) for part in parts]
