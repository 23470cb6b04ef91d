"""Foundation models, by name: how the longitudinal resistance k, c of the track is laid out.

The paper's foundation is linear and the same everywhere (section 2).  A study names its
foundation by key; each solver says which foundations it can solve
(:attr:`longtrack.solvers.base.Solver.foundations`).
"""

from __future__ import annotations

from dataclasses import dataclass

from longtrack.core.registry import Registry

__all__ = ["FoundationModel", "FOUNDATIONS"]


@dataclass(frozen=True)
class FoundationModel:
    """A foundation model.

    Attributes
    ----------
    description : str
        One line for the README and the report.
    linear : bool
        True if the resistance is linear in the displacement (superposition holds).
    """

    description: str
    linear: bool


FOUNDATIONS: Registry[FoundationModel] = Registry("foundation", {
    "uniform": FoundationModel("stiffness k and damping c the same everywhere (the paper)",
                               linear=True),
    "loaded_unloaded": FoundationModel(
        "k_L, c_L under the train, k, c outside it (UIC 774-3 loaded and unloaded track)",
        linear=True),
    "bilinear": FoundationModel(
        "elastic to u0, then slipping at r_max = k·u0 (k_L·u0 under the train; UIC 774-3); "
        "the constant load, moving-frame steady state (longtrack.solvers.bilinear)", linear=False),
})
