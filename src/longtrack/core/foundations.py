"""Foundation models, by name: how the longitudinal resistance k, c of the track is laid out.

The paper's foundation is linear and the same everywhere (section 2).  A study names its
foundation by key; each solver says which foundations it can solve
(:attr:`longtrack.solvers.base.Solver.foundations`).
"""

from __future__ import annotations

from dataclasses import dataclass

from longtrack.core.registry import Registry

__all__ = ["FoundationModel", "FOUNDATIONS", "with_loaded_stretch"]


@dataclass(frozen=True)
class FoundationModel:
    """A foundation model.

    Attributes
    ----------
    description : str
        One line for the README and the report.
    loaded_stretch : bool
        True if the track under the train has a resistance of its own (k_L, c_L: the config's
        ``loaded_track``, the CLI's ``--k-loaded``, ``--c-loaded``).
    """

    description: str
    loaded_stretch: bool


FOUNDATIONS: Registry[FoundationModel] = Registry("foundation", {
    "uniform": FoundationModel("stiffness k and damping c the same everywhere (the paper)",
                               loaded_stretch=False),
    "loaded_unloaded": FoundationModel(
        "k_L, c_L under the train, k, c outside it (UIC 774-3 loaded and unloaded track)",
        loaded_stretch=True),
    "bilinear": FoundationModel(
        "elastic to u0, then slipping at r_max = k·u0 (k_L·u0 under the train; UIC 774-3); "
        "the constant load, moving-frame steady state (longtrack.solvers.bilinear)",
        loaded_stretch=True),
})


def with_loaded_stretch() -> list[str]:
    """The foundations whose track under the train has a resistance of its own."""
    return [name for name, model in FOUNDATIONS.items() if model.loaded_stretch]
