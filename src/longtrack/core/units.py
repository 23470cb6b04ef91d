"""Units at the edges, in one place: the library is SI inside; configs, the command line, plots
and the report show speeds in km/h."""

from __future__ import annotations

__all__ = ["KMH_PER_M_S", "M_S_PER_KMH"]

#: km/h in one m/s: a speed v [m/s] is v·3.6 km/h.
KMH_PER_M_S = 3.6
#: m/s in one km/h: the factor to SI of a speed in km/h.
M_S_PER_KMH = 1 / KMH_PER_M_S
