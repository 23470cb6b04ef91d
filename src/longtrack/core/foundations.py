"""Foundation models, by name: how the longitudinal resistance k, c of the track is laid out.

The paper's foundation is linear and the same everywhere (section 2).  A study names its
foundation by key; each solver says which foundations it can solve
(:attr:`longtrack.solvers.base.Solver.foundations`).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field

from longtrack.core.layered import LAYERED_FIELDS
from longtrack.core.registry import Registry

__all__ = ["FoundationModel", "FOUNDATIONS", "with_loaded_stretch", "with_layers"]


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
    layered : bool
        True if the track has two layers, rail on fastenings on a sleeper layer
        (:mod:`longtrack.core.layered`): its cases carry k_f, c_f and m_s, and the parameters
        of :data:`~longtrack.core.parameters.PARAMETERS` marked ``layered`` go with it.
    fields : mapping
        Summary columns it adds to the rail's: name → (unit, meaning).
    sections : tuple of str
        Config sections its physics reads (a study of it depends on them, others not).
    """

    description: str
    loaded_stretch: bool
    layered: bool = False
    fields: Mapping[str, tuple[str, str]] = field(default_factory=dict)
    sections: tuple[str, ...] = ()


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
    "two_layer": FoundationModel(
        "rail on fastenings (k_f, c_f) on a sleeper layer (m_s) on the ballast (k, c), linear "
        "(longtrack.core.layered); the paper's track as k_f → ∞",
        loaded_stretch=False, layered=True, sections=("fastening",),
        fields={**LAYERED_FIELDS,
                "layer_error_estimate": ("relative", "estimate of the relative error of the "
                                                     "sleeper, fastening and ballast maxima")}),
})


def with_loaded_stretch() -> list[str]:
    """The foundations whose track under the train has a resistance of its own."""
    return [name for name, model in FOUNDATIONS.items() if model.loaded_stretch]


def with_layers() -> list[str]:
    """The foundations whose track has two layers (rail on fastenings on a sleeper layer)."""
    return [name for name, model in FOUNDATIONS.items() if model.layered]
