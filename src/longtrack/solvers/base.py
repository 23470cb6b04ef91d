"""What every solver provides: the options it reads, the batch summary, one case with profiles.

A solver is one object (a subclass of :class:`Solver`) registered by name in
:data:`longtrack.api.SOLVERS`; :func:`longtrack.solve` and
:func:`longtrack.summarise_cases` dispatch to it, the pipeline and the command line read their
choices from the registry.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, fields
from typing import TYPE_CHECKING

import numpy as np

from longtrack.core.paper_statements import PAPER_MODES, PAPER_PERIOD_M
from longtrack.core.solution import SUMMARY_FIELDS
from longtrack.core.statuses import STATUS_OK
from longtrack.loads.models import LOADS

if TYPE_CHECKING:
    from longtrack.core.cases import Cases
    from longtrack.loads.shapes import LoadDistribution

__all__ = ["SolverOptions", "option", "check_error_bound", "check_length", "check_choice",
           "check_discretisation", "SingleCase", "Solver", "evaluate_profiles"]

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


def check_error_bound(value) -> float:
    """The option ``error_bound`` [–]: the largest error estimate a case may have and still be
    'ok', a number > 0 (``math.inf``: no bound, but a non-finite estimate is still not 'ok')."""
    bound = float(value)
    if not bound > 0:
        raise ValueError(f"error_bound must be a number > 0, got {value!r}")
    return bound


def check_length(name: str, value, smallest: float = 0.0, largest: float = math.inf) -> float:
    """A length option *name* [m]: a finite number > 0, and within [*smallest*, *largest*]
    where those are given."""
    length = float(value)
    if not (math.isfinite(length) and length > 0):
        raise ValueError(f"{name} must be a finite number > 0 m, got {value!r}")
    if not smallest <= length <= largest:
        raise ValueError(f"{name} must lie in [{smallest:g}, {largest:g}] m, got {value!r}")
    return length


def check_choice(name: str, value, choices: tuple):
    """An option *name* that is one of *choices*."""
    if value not in choices:
        raise ValueError(f"{name} must be one of {', '.join(map(str, choices))}, got {value!r}")
    return value


def check_discretisation(value, optional: bool) -> Discretisation | None:
    """The option ``discretisation``: a :class:`Discretisation`, or None where *optional*."""
    if not (isinstance(value, Discretisation) or (optional and value is None)):
        raise ValueError(f"discretisation must be a Discretisation(period, modes)"
                         f"{' or None' if optional else ''}, got {value!r}")
    return value


def option(default, *, config: tuple[str, ...], flag: str | None = None, help: str = "",
           choices: tuple | None = None, bounds: tuple[float, float] | None = None,
           check=None, goes_with: tuple[str, str] | None = None):
    """A field of a :class:`SolverOptions` subclass, declared once for the library, the config
    and the command line: its *default*; its key path *config* in a study's settings (the
    config's ``solver:`` section, which a study may override); its command-line *flag* and
    *help*; its check, *choices*, the *bounds* [smallest, largest] of a length [m] or a
    *check* (name, value) → value, which the constructor applies (and the schema's are tested
    against); *goes_with* (option, value): taken only where that other option has that value
    (else refused, never dropped)."""
    return field(default=default, metadata={"config": config, "flag": flag, "help": help,
                                            "choices": choices, "bounds": bounds,
                                            "check": check, "goes_with": goes_with})


@dataclass(frozen=True)
class SolverOptions:
    """Base of the solvers' options.

    Each solver's :attr:`Solver.Options` is a frozen subclass whose fields are the method
    options that change its numbers; they enter the case ids of its studies.  This base has
    none: a solver without options (the closed form, a toy) takes it as it is.  A field made
    by :func:`option` is read from a study's settings, given a flag and checked from its
    declaration alone.
    """

    @classmethod
    def names(cls) -> tuple[str, ...]:
        """The option names, in field order."""
        return tuple(option.name for option in fields(cls))

    @classmethod
    def declared(cls) -> tuple:
        """The fields declared by :func:`option`, in field order."""
        return tuple(item for item in fields(cls) if "config" in item.metadata)

    @classmethod
    def settings_values(cls, settings) -> dict:
        """Option name → its value in a study's *settings* (its config key path)."""
        values = {}
        for item in cls.declared():
            value = settings
            for key in item.metadata["config"]:
                value = value[key]
            values[item.name] = value
        return values

    @classmethod
    def config_defaults(cls) -> dict:
        """The ``solver:`` sections of the config its declared fields fill, with their
        defaults: {section: {key: default}}."""
        out: dict = {}
        for item in cls.declared():
            *sections, key = item.metadata["config"]
            target = out
            for section in sections:
                target = target.setdefault(section, {})
            target[key] = item.default
        return out

    @classmethod
    def sections(cls) -> frozenset[str]:
        """The config sections its declared fields live in (those of a key path of two or
        more: ``nonlinear``, ``time_domain``)."""
        return frozenset(item.metadata["config"][0] for item in cls.declared()
                         if len(item.metadata["config"]) > 1)

    @classmethod
    def study_problem(cls, settings) -> tuple[str, str] | None:
        """(config key path, why) where the options cannot answer a study beside its other
        *settings* (the passage's travel against the train's length), or None; none here."""
        return None

    @classmethod
    def not_taken(cls, given, values: dict) -> list:
        """The declared fields among the option names *given* whose ``goes_with`` the option
        *values* (name → value) do not meet: those to refuse, never drop."""
        return [item for item in cls.declared() if item.name in given
                and item.metadata["goes_with"] is not None
                and values[item.metadata["goes_with"][0]] != item.metadata["goes_with"][1]]

    @classmethod
    def checked(cls, name: str, value):
        """*value* of declared option *name* as its check makes it (ValueError naming it)."""
        item = next(item for item in cls.declared() if item.name == name)
        choices, check = item.metadata["choices"], item.metadata["check"]
        if choices is not None:
            return type(choices[0])(check_choice(name, value, choices))
        if item.metadata["bounds"] is not None:
            return check_length(name, value, *item.metadata["bounds"])
        return check(name, value) if check is not None else value

    def check_declared(self) -> None:
        """Apply each declared field's check (:meth:`checked`)."""
        for item in self.declared():
            object.__setattr__(self, item.name, self.checked(item.name,
                                                             getattr(self, item.name)))

    def describe(self) -> dict:
        """Every option as a plain JSON value (for case ids and provenance)."""
        out = {}
        for name in self.names():
            value = getattr(self, name)
            if isinstance(value, Discretisation):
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
    Options : type
        Its options: a frozen :class:`SolverOptions` subclass whose fields change this solver's
        numbers (they enter the case id of a study); the base's (none) by default.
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
    Options: type[SolverOptions] = SolverOptions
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

    def options_from(self, values) -> SolverOptions:
        """This solver's :attr:`Options` from *values*, a mapping that may hold any solver's
        option values (a study's settings, the command line's): it takes those it names and
        leaves the rest to their defaults."""
        return self.Options(**{name: values[name] for name in self.Options.names()
                               if name in values})

    def options_given(self, options: SolverOptions | None = None, **values) -> SolverOptions:
        """The options of a call: *options* (an instance of :attr:`Options`) or option *values*
        by name, not both; a name this solver does not take is a TypeError naming those it
        does."""
        if options is not None:
            if values:
                raise TypeError(f"give the {self.name} solver's options either as options= or "
                                f"by name ({', '.join(values)}), not both")
            if not isinstance(options, self.Options):
                raise TypeError(f"the {self.name} solver takes {self.Options.__name__}, not "
                                f"{type(options).__name__}")
            return options
        unknown = sorted(set(values) - set(self.Options.names()))
        if unknown:
            takes = ", ".join(self.Options.names()) or "none"
            raise TypeError(f"the {self.name} solver has no option {', '.join(unknown)}; its "
                            f"options: {takes}")
        return self.Options(**values)

    def estimate_units(self) -> dict[str, str]:
        """Estimate column → unit, in column order."""
        return {name: self.units.get(name, "relative") for name in self.estimates}

    def summarise(self, cases: Cases, load: LoadDistribution, options: SolverOptions) -> dict:
        """Summary scalars of every case (one row per case): the solver's own
        (:meth:`solve_batch`), then what every solver's summary has alike: NaN numbers where the
        status is not 'ok', and each case's ω₀ = √(k/m) [rad/s] and v_cr = √(EA/m) [m/s]."""
        out = self.solve_batch(cases, load, self.options_given(options))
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
