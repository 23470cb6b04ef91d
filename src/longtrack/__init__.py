"""longtrack: steady longitudinal response of railway track to braking/traction loads and to the
loads that vertical imperfections make vary (Czyczuła & Chudyba, 2018).  SI units throughout.

The names below are imported on first use (PEP 562), so that a job that only reads tables or
draws a figure does not load the solvers (numba, SciPy) it never calls.
"""

import importlib

__version__ = "0.1.0"

#: Each public name -> the module that defines it.
_HOMES = {
    "longtrack.api": ("SOLVERS", "solve", "solve_case", "summarise_cases"),
    "longtrack.core.cases": ("Cases", "characteristic_roots"),
    "longtrack.core.foundations": ("FOUNDATIONS",),
    "longtrack.core.model": ("MASS_VARIANTS", "PAPER_IMPERFECTION", "PAPER_TRACK", "PAPER_TRAIN",
                             "Imperfection", "Track", "Train"),
    "longtrack.core.parameters": ("PARAMETERS",),
    "longtrack.core.solution": ("SUMMARY_FIELDS", "Solution"),
    "longtrack.core.statuses": ("STATUSES", "CaseStatusError", "NoDecayError", "ResonanceError",
                                "SupercriticalSpeedError"),
    "longtrack.loads.axles": ("AxleLoads", "emu250_axle_positions"),
    "longtrack.loads.models": ("LOADS",),
    "longtrack.loads.shapes": ("SampledLoad", "UniformLoad"),
    "longtrack.solvers.base": ("PAPER_DISCRETISATION", "Discretisation", "Solver",
                               "SolverOptions"),
    "longtrack.solvers.options": ("NonlinearOptions", "PaperOptions", "SpectralOptions"),
}
_HOME_OF = {name: module for module, names in _HOMES.items() for name in names}

__all__ = [*_HOME_OF, "__version__"]


def __getattr__(name: str):
    if name not in _HOME_OF:
        raise AttributeError(f"module 'longtrack' has no attribute {name!r}")
    value = getattr(importlib.import_module(_HOME_OF[name]), name)
    globals()[name] = value
    return value


def __dir__():
    return sorted(__all__)
