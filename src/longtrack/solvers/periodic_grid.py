"""The resolution of the bilinear track's periodic state (:mod:`longtrack.solvers.periodic`):
its grid, material lines and march steps, and the memory a solve at a resolution takes, known
before anything is allocated.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from longtrack.core.cases import Cases
from longtrack.solvers.periodic_track import REFINE

__all__ = ["PeriodicResolution", "periodic_problem", "MAX_PERIODIC_BYTES", "ANDERSON_DEPTH",
           "NEWTON_BASIS",
           "LINES", "FEWEST_LINES", "MAX_LINES", "SUBSTEPS", "FIRST_MARGIN", "finest_lines",
           "lines_problem"]

#: Most memory one periodic solve may take [bytes] (known before anything is allocated).
MAX_PERIODIC_BYTES = 2**31
#: Iterates the Anderson mixing remembers, at least; on more than 16 lines, half the lines (at
#: L_s = 20 m on 64 lines the fixed point failed within 1500 iterations remembering 8 and 20,
#: took 688 remembering 28 and 291 remembering 32).
ANDERSON_DEPTH = 8
#: Most GMRES products with the map's derivative one Newton step of the fixed point takes (its
#: Krylov basis, unrestarted).  Preconditioned (Track.slipping_inverse), 40 solve the case of
#: u₀ = 0.5 mm at L_s = 5 m (32 phases) in 1395 products; unpreconditioned, 40 reached a
#: relative residual of only 0.2–0.98 and Newton stalled at 4e-3, and 150 took 2852.
NEWTON_BASIS = 40
#: Material lines (phases) per period at the finest level, at least: harmonics 0 … 7.  They set
#: the accuracy too (16 and 32 lines differ by 0.55 % at the Fig. 2 peak), so each level below
#: takes half the lines above it, at least FEWEST_LINES, and the estimate sees them (#31: with
#: 16 lines at every level and the step capped, it compared one grid twice).  Long
#: imperfections take more (:func:`finest_lines`), at most MAX_LINES.
LINES, FEWEST_LINES, MAX_LINES = 16, 4, 64
#: How far beyond the track's own frequency the finest level's harmonics reach.
BEYOND_RESONANCE = 1.25
#: Steps of a material line's march per grid cell: its history is sampled *phases* times per
#: load period on a grid of phases/SUBSTEPS points per L_s (the march needs the finer
#: sampling, the equilibrium not: at the bilinear study's peak row 16 grid points per L_s with
#: 4 steps each are within 0.3 % of 64 with 1).
SUBSTEPS = 4
#: The margin ahead of and behind the train the grid starts from [m].
FIRST_MARGIN = 50.0


@dataclass(frozen=True)
class PeriodicResolution:
    """The resolution of a periodic solve.

    Parameters
    ----------
    samples_per_period : int
        Grid points per imperfection length L_s along ξ (a material point's history is sampled
        this often per load period), ≥ 4.
    lines : int
        Material lines (phases) per period, even, ≥ 4: harmonics 0 … lines/2 − 1.
    max_step : float
        Largest ξ spacing [m].
    ahead, behind : float
        How far the grid reaches ahead of and behind the train [m]; no material point may slip
        within the outer half of either (the ends assume none does beyond them).
    substeps : int
        March steps of a material line per grid cell, ≥ 1.

    The defaults are the finest level of :func:`solve_periodic` at the default 64 phases, on
    its first grid.
    """

    samples_per_period: int = 64 // SUBSTEPS  # the default phases (64) over the substeps
    lines: int = LINES
    max_step: float = 0.25
    ahead: float = FIRST_MARGIN
    behind: float = FIRST_MARGIN
    substeps: int = SUBSTEPS

    def __post_init__(self) -> None:
        if int(self.samples_per_period) != self.samples_per_period or self.samples_per_period < 4:
            raise ValueError("samples_per_period must be a whole number >= 4, got "
                             f"{self.samples_per_period!r}")
        if int(self.substeps) != self.substeps or self.substeps < 1:
            raise ValueError(f"substeps must be a whole number >= 1, got {self.substeps!r}")
        if int(self.lines) != self.lines or self.lines < 4 or self.lines % 2:
            raise ValueError(f"lines must be an even whole number >= 4, got {self.lines!r}")
        for name in ("max_step", "ahead", "behind"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value > 0):
                raise ValueError(f"{name} must be a finite number > 0 m, got {value!r}")

    def grid(self, half_length: float, imperfection_length: float) -> tuple[float, int]:
        """(spacing h [m], nodes) of the ξ grid for a train of half-length l_t [m]."""
        span = 2 * half_length + self.ahead + self.behind
        step = min(self.max_step, imperfection_length / self.samples_per_period)
        nodes = int(math.ceil(span / step)) + 1
        return span / (nodes - 1), nodes

    @property
    def depth(self) -> int:
        """Iterates the fixed point's Anderson mixing remembers (:data:`ANDERSON_DEPTH`)."""
        return max(ANDERSON_DEPTH, self.lines // 2)

    def memory(self, nodes: int) -> int:
        """Bytes a solve on *nodes* grid points takes at most (fields, history, harmonics)."""
        harmonics = self.lines // 2
        # the mixing's history, then (freed) Newton's Krylov basis and its few vectors; the
        # march's slip and its source (4 bytes) at every march point
        solver = max(2 * self.depth, NEWTON_BASIS + 4)
        fields = nodes * self.lines * (solver + 8 + 3 * self.substeps + self.substeps // 2)
        # complex per harmonic and node: the track's system and factors, the harmonics in
        # use, and the Newton steps' preconditioner (Track.slipping_inverse) with its factors
        systems = 8 + 4
        return 8 * fields + 16 * nodes * harmonics * systems + 8 * nodes * REFINE * self.lines


def periodic_problem(case: Cases, resolution: PeriodicResolution) -> str | None:
    """Why *case* cannot be solved at *resolution* within :data:`MAX_PERIODIC_BYTES`, or None."""
    kappa = float(case.imperfection_wavenumber[0])
    _, nodes = resolution.grid(float(case.half_length[0]), 2 * math.pi / kappa)
    memory = resolution.memory(nodes)
    if memory > MAX_PERIODIC_BYTES:
        return (f"the periodic solve would take {memory / 2**30:.1f} GiB on {nodes:,} nodes × "
                f"{resolution.lines} lines, more than {MAX_PERIODIC_BYTES / 2**30:g} GiB; "
                "lower samples_per_period or lines")
    return None


def _resonance(case: Cases) -> float:
    """ω_r = √(max(k, k_L)/m) [rad/s]: the track's own frequency on its stiffer foundation."""
    stiffness = max(float(case.foundation_stiffness[0]), float(case.loaded_stiffness[0]))
    return math.sqrt(stiffness / float(case.mass_per_length[0]))


def finest_lines(case: Cases) -> int:
    """Material lines at the finest level: the fewest, a power of two ≥ :data:`LINES`, whose
    harmonics reach a quarter beyond the track's own frequency ω_r = √(max(k, k_L)/m):
    (lines/2 − 1)·ω ≥ :data:`BEYOND_RESONANCE`·ω_r.

    A slip starts and stops abruptly in each period, so its harmonics P_n fall only as 1/n²;
    below ω_r the track answers each with its static gain, above it with 1/(m n²ω²): the
    response converges slowly until the harmonics pass ω_r, fast after.  At L_s = 20 m
    (k = 10 MN/m², ω_r/ω = 23.6) 16, 32 and 64 lines give max|u| = 22.30, 24.49 and
    24.889 mm, a settled passage 24.892 mm; at L_s = 5 m (ω_r/ω = 5.9) 16 and 32 lines differ
    by 1.7 %, so the harmonics go a quarter past ω_r; over the Fig. 2 band (ω_r/ω ≤ 1.2) 16
    lines reach it.  May exceed :data:`MAX_LINES` (:func:`lines_problem` says so)."""
    harmonic = BEYOND_RESONANCE * _resonance(case) / float(case.omega[0])
    lines = LINES
    while lines // 2 - 1 < harmonic:
        lines *= 2
    return lines


def lines_problem(case: Cases) -> str | None:
    """Why *case* needs more material lines than :data:`MAX_LINES` (its fixed point is not
    known to settle beyond: at L_s = 40 m on 128 lines it did not in 1500 iterations), or
    None."""
    lines = finest_lines(case)
    if lines <= MAX_LINES:
        return None
    return (f"the imperfection is too long for the periodic state: its harmonics must reach the "
            f"track's frequency √(k/m) = {_resonance(case):.4g} rad/s and a quarter beyond, "
            f"{lines} material lines at "
            f"ω = {float(case.omega[0]):.4g} rad/s, more than {MAX_LINES}; use the passage "
            "(nonlinear method time_domain)")
