"""The solvers, by name: one table (like SciPy's ``solve_ivp`` methods).

Adding a solver is one module with a :class:`~longtrack.method.Solver` subclass and one row
here; the command line, the config check and the case ids read their choices from this table.
"""

from __future__ import annotations

from .closed import ClosedSolver
from .method import Solver
from .nonlinear import NonlinearSolver
from .paper import PaperSolver
from .registry import Registry
from .spectral import SpectralSolver

__all__ = ["SOLVERS"]

SOLVERS: Registry[Solver] = Registry("solver", {
    "closed": ClosedSolver(),
    "spectral": SpectralSolver(),
    "paper": PaperSolver(),
    "nonlinear": NonlinearSolver(),
})
