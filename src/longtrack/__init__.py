"""longtrack: steady longitudinal response of railway track to braking/traction loads and to the
loads that vertical imperfections make vary (Czyczuła & Chudyba, 2018).  SI units throughout."""

from longtrack.api import (
    SOLVERS,
    ResonanceError,
    SupercriticalSpeedError,
    solve,
    solve_case,
    summarise_cases,
)
from longtrack.core.cases import Cases, characteristic_roots
from longtrack.core.foundations import FOUNDATIONS
from longtrack.core.model import (
    MASS_VARIANTS,
    PAPER_IMPERFECTION,
    PAPER_TRACK,
    PAPER_TRAIN,
    Imperfection,
    Track,
    Train,
)
from longtrack.core.parameters import PARAMETERS
from longtrack.core.solution import SUMMARY_FIELDS, Solution
from longtrack.core.statuses import STATUSES, CaseStatusError
from longtrack.loads.axles import AxleLoads, emu250_axle_positions
from longtrack.loads.models import LOADS
from longtrack.loads.shapes import SampledLoad, UniformLoad
from longtrack.solvers.base import PAPER_DISCRETISATION, Discretisation, Solver, SolverOptions
from longtrack.solvers.series import NoDecayError

__version__ = "0.1.0"

__all__ = [
    "SOLVERS", "LOADS", "FOUNDATIONS", "PARAMETERS", "Solver", "SolverOptions",
    "CaseStatusError", "ResonanceError", "SupercriticalSpeedError", "solve", "solve_case",
    "summarise_cases",
    "Cases", "characteristic_roots", "AxleLoads", "SampledLoad", "UniformLoad",
    "emu250_axle_positions", "MASS_VARIANTS", "PAPER_IMPERFECTION", "PAPER_TRACK", "PAPER_TRAIN",
    "Imperfection", "Track", "Train", "SUMMARY_FIELDS", "Solution", "STATUSES",
    "PAPER_DISCRETISATION",
    "Discretisation", "NoDecayError", "__version__",
]
