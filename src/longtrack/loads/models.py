"""The load models a study names in ``load:``, by name (:data:`LOADS`): what each is and how
to build its distribution for a train."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from longtrack.core.registry import Registry
from longtrack.loads.axles import AxleLoads, emu250_axle_positions
from longtrack.loads.phased import PhasedLoad
from longtrack.loads.shapes import LoadDistribution, UniformLoad

__all__ = ["LOADS", "LoadModel", "LoadDistribution", "UniformLoad", "AxleLoads", "PhasedLoad",
           "emu250_axle_positions", "axle_load_names"]


@dataclass(frozen=True)
class LoadModel:
    """A load model a study names by key: what it is, and how to build its distribution.

    Attributes
    ----------
    description : str
        One line for the README and the report.
    build : callable
        build(train_length, axle_positions) → :class:`LoadDistribution` for a train 2·l_t [m]
        long; *axle_positions* [m] (moving frame, centre 0, + ahead) or None for the assumed
        EMU-250 layout; raises ``ValueError`` if the model does not fit such a train.
    in_phase : bool
        Whether the varying load is in phase along the train (the paper's eq. 13).
    """

    description: str
    build: Callable[[float, tuple | None], LoadDistribution]
    in_phase: bool = True


def _axles(train_length: float, positions=None) -> AxleLoads:
    return AxleLoads(tuple(emu250_axle_positions(train_length) if positions is None
                           else positions))


#: The load models of a study's ``load:`` key, by name.
LOADS: Registry[LoadModel] = Registry("load", {
    "uniform": LoadModel("load spread uniformly over the train, varying in phase (the paper, "
                         "eq. 13)", lambda train_length, positions=None: UniformLoad()),
    "axles": LoadModel("equal axle loads (the EMU-250 layout or axle_positions_m), same total, "
                       "varying in phase", _axles),
    "axles_phased": LoadModel("equal axle loads, each meeting the imperfection at its own "
                              "phase e^{iκξ_j}",
                              lambda train_length, positions=None:
                              PhasedLoad(_axles(train_length, positions)), in_phase=False),
    "distributed_phased": LoadModel("load spread uniformly over the train, each point at its "
                                    "own phase e^{iκξ}",
                                    lambda train_length, positions=None:
                                    PhasedLoad(UniformLoad()), in_phase=False),
})


def axle_load_names() -> list[str]:
    """The load models that are axle loads (they take ``axle_positions_m``), in registry order:
    those whose distribution for a train of the paper's length has axle positions."""
    return [name for name, model in LOADS.items()
            if model.build(185.0, None).axle_positions is not None]
