"""The bilinear law of :mod:`longtrack.core.resistance`, compiled once for the two marches of
the bilinear track: the passage in the fixed frame (:mod:`longtrack.solvers.timedomain`) and
the material lines of the periodic state (:mod:`longtrack.solvers.periodic_track`)."""

from numba import njit

from longtrack.core.resistance import return_mapping

__all__ = ["compiled_return_mapping"]

#: :func:`longtrack.core.resistance.return_mapping`, compiled (cached on disk).
compiled_return_mapping = njit(cache=True)(return_mapping)
