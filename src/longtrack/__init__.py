"""longtrack: steady longitudinal response of railway track to braking/traction loads and to the
loads that vertical imperfections make vary (Czyczuła & Chudyba, 2018).  SI units throughout."""

from .api import SOLVERS, ResonanceError, SupercriticalSpeedError, solve, summarise_cases
from .cases import Cases, characteristic_roots
from .loads import AxleLoads, SampledLoad, UniformLoad, emu250_axle_positions
from .model import (
    MASS_VARIANTS,
    PAPER_IMPERFECTION,
    PAPER_TRACK,
    PAPER_TRAIN,
    Imperfection,
    Track,
    Train,
)
from .solution import SUMMARY_FIELDS, Solution
from .spectral import PAPER_DISCRETISATION, Discretisation, NoDecayError

__version__ = "0.1.0"

__all__ = [
    "SOLVERS", "ResonanceError", "SupercriticalSpeedError", "solve", "summarise_cases",
    "Cases", "characteristic_roots", "AxleLoads", "SampledLoad", "UniformLoad",
    "emu250_axle_positions", "MASS_VARIANTS", "PAPER_IMPERFECTION", "PAPER_TRACK", "PAPER_TRAIN",
    "Imperfection", "Track", "Train", "SUMMARY_FIELDS", "Solution", "PAPER_DISCRETISATION",
    "Discretisation", "NoDecayError", "__version__",
]
