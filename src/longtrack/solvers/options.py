"""Each solver's options, a frozen :class:`~longtrack.solvers.base.SolverOptions` subclass
per solver (its :attr:`~longtrack.solvers.base.Solver.Options`): the fields that change its
numbers, checked on construction, each entering the case ids of its studies.

They live apart from the solvers so that the config's defaults and the command line's choices
read them without loading the solvers (SciPy, numba).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from longtrack.core.solution import MAX_TOLERANCE
from longtrack.solvers.base import (
    PAPER_DISCRETISATION,
    Discretisation,
    SolverOptions,
    check_choice,
    check_discretisation,
    check_error_bound,
    option,
)

__all__ = ["SpectralOptions", "PaperOptions", "NonlinearOptions", "P1_FORMS",
           "NONLINEAR_METHODS", "PERIODIC_PHASES", "PASSAGE_LENGTHS", "travel_problem"]

#: The two forms of P₁ in eq. (19): the one derived from eq. (15), and the one printed.
P1_FORMS = ("corrected", "printed")

#: How the nonlinear solver solves the varying load on the bilinear track.
NONLINEAR_METHODS = ("periodic", "time_domain")
#: How far behind the train the passage reads the residual creep [m] (its record window).
CREEP_WINDOW = 300.0
#: Load periods a passage records at its end.
RECORD_PERIODS = 2
#: An absorbing layer's extra damping over its length, as a fraction of its peak: the mean of
#: (s/layer)² over the depth s (:func:`longtrack.solvers.timedomain.layer_profile`), which the
#: echo's decay through the layer is known from before a passage runs.
LAYER_PROFILE_MEAN = 1 / 3
#: The load models (:data:`longtrack.loads.LOADS`) the passage takes: each axle's force is
#: spread over the two nodes either side of it, so its phase needs no finer grid; a load each
#: point of the train meets at its own phase varies like cos κx, which it would.
LOADS_IN_TIME = ("uniform", "axles", "axles_phased")
#: The passage's travel and grid spacing dx [m], as the config's schema takes them
#: (``time_domain.travel_m``, ``dx_m``; tested against it): at most 5 km of travel, 5 cm to
#: 5 m a cell (within these the work and memory caps refuse what is too fine, before anything
#: is allocated; beyond far wider ones, 1e308 m or 1e-320 m, the counts that bound the work
#: would overflow).
PASSAGE_LENGTHS = {"travel": (0.0, 5000.0), "grid_spacing": (0.05, 5.0)}
#: The periodic state's resolutions: samples per load period of a material point's history.
PERIODIC_PHASES = (32, 64, 128, 256, 512)


def check_tolerance(name: str, value) -> float:
    """A relative tolerance *name*: a number in (0, MAX_TOLERANCE), as the config takes."""
    tolerance = float(value)
    if not (math.isfinite(tolerance) and 0 < tolerance < MAX_TOLERANCE):
        raise ValueError(f"{name} must be a number in (0, {MAX_TOLERANCE:g}), got {value!r}")
    return tolerance


@dataclass(frozen=True)
class SpectralOptions(SolverOptions):
    """The spectral solver's options.

    Parameters
    ----------
    tolerance : float
        Relative tolerance [–] of the automatic discretisation, 0 < tol < MAX_TOLERANCE (0.1,
        as the config and the command line take).
    discretisation : Discretisation, optional
        Fixed period λ [m] and number of modes n (the paper's method: λ = 780 m, n = 1000);
        None (default): chosen for *tolerance*.
    error_bound : float
        Largest error estimate [–] a fixed discretisation may have and its case still be
        'ok' (default 10 %; ``math.inf`` for studies of the error itself); a non-finite
        estimate is never 'ok'.
    """

    tolerance: float = option(
        1e-4, config=("tolerance",), flag="--tol", check=check_tolerance,
        help="relative tolerance of the spectral solver's automatic discretisation")
    discretisation: Discretisation | None = None
    error_bound: float = 0.1

    def __post_init__(self) -> None:
        self.check_declared()
        check_discretisation(self.discretisation, optional=True)
        object.__setattr__(self, "error_bound", check_error_bound(self.error_bound))


@dataclass(frozen=True)
class PaperOptions(SolverOptions):
    """The paper solver's options.

    Parameters
    ----------
    discretisation : Discretisation
        Period λ [m] and number of modes n (default the paper's λ = 780 m, n = 1000).
    p1 : {'corrected', 'printed'}
        P₁ of eq. (19): derived from eq. (15), or as printed.
    error_bound : float
        Largest error estimate [–] the discretisation may have and its case still be 'ok'
        (default 10 %; ``math.inf`` for studies of the error itself); a non-finite estimate is
        never 'ok'.
    """

    discretisation: Discretisation = PAPER_DISCRETISATION
    p1: str = "corrected"
    error_bound: float = 0.1

    def __post_init__(self) -> None:
        check_discretisation(self.discretisation, optional=False)
        check_choice("p1", self.p1, P1_FORMS)
        object.__setattr__(self, "error_bound", check_error_bound(self.error_bound))


def travel_problem(travel: float, train_length: float) -> str | None:
    """Why a passage over *travel* [m] cannot give a train *train_length* [m] long its answer,
    or None: it must run the train past its start by its length and the window behind it where
    the residual creep is read."""
    needed = train_length + CREEP_WINDOW
    if travel > needed:
        return None
    return (f"{travel:g} m must be more than the train's length + {CREEP_WINDOW:g} m = "
            f"{needed:g} m (the residual creep is read {CREEP_WINDOW:g} m behind the train)")


@dataclass(frozen=True)
class NonlinearOptions(SolverOptions):
    """The nonlinear solver's options.

    Parameters
    ----------
    nonlinear_method : {'periodic', 'time_domain'}
        How it finds the varying load's response on the bilinear track: its periodic steady
        state in the moving frame, or a passage in the time domain over *travel* (the
        independent reference).
    phases : int
        The periodic state's resolution: samples per load period of each material point's
        history (on a grid of phases/4 points per imperfection length), a power of two from 32
        to 512 (its estimate compares it with half as many).
    travel : float
        How far the train runs over the track in the time domain [m].
    grid_spacing : float
        Grid spacing dx of the time domain [m].
    error_bound : float
        Largest error estimate [–] a case may have and still be 'ok' (default 10 %).
    """

    nonlinear_method: str = option(
        "periodic", config=("nonlinear", "method"), flag="--nonlinear-method",
        choices=NONLINEAR_METHODS,
        help="--foundation bilinear with a varying load: periodic: its periodic state in the "
             "moving frame; time_domain: a passage over --travel, the independent reference")
    phases: int = option(
        64, config=("nonlinear", "phases"), flag="--phases", choices=PERIODIC_PHASES,
        goes_with=("nonlinear_method", "periodic"),
        help="the periodic state's samples per load period of a material point's history (the "
             "estimate compares it with half as many)")
    travel: float = option(
        600.0, config=("time_domain", "travel_m"), flag="--travel",
        bounds=PASSAGE_LENGTHS["travel"], goes_with=("nonlinear_method", "time_domain"),
        help="how far the train runs [m]")
    grid_spacing: float = option(
        0.5, config=("time_domain", "dx_m"), flag="--dx",
        bounds=PASSAGE_LENGTHS["grid_spacing"], goes_with=("nonlinear_method", "time_domain"),
        help="the passage's grid spacing [m]")
    error_bound: float = 0.1

    def __post_init__(self) -> None:
        self.check_declared()
        object.__setattr__(self, "error_bound", check_error_bound(self.error_bound))

    @classmethod
    def study_problem(cls, settings) -> tuple[str, str] | None:
        """A passage must run the train past its start by its length and the window behind
        it where the residual creep is read (:func:`travel_problem`)."""
        values = cls.settings_values(settings)
        if values["nonlinear_method"] != "time_domain":
            return None
        problem = travel_problem(values["travel"], settings["train"]["length_m"])
        path = next(item.metadata["config"] for item in cls.declared() if item.name == "travel")
        return None if problem is None else (".".join(path), problem)
