"""The additional rail stress along the track at the staged analysis's worst positions
(UIC 774-3, #34): the temperature stage's, and with the train where the combined compression
and where the combined tension are largest, the train's alone (the staged state minus the
temperature stage's) and combined, as the code asks them drawn along the track.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from longtrack.core.bridge import TrackBridge
from longtrack.solvers.track_bridge import bridge_system, solve_thermal
from longtrack.solvers.track_bridge_train import (
    LOAD_STEPS,
    Extreme,
    TrainEnvelope,
    TrainLoad,
    solve_position,
    train_envelope,
)

__all__ = ["StressProfiles", "worst_profiles", "WORST"]

#: The worst positions drawn: the combined envelope's extremes, by name.
WORST = ("compression", "tension")


@dataclass(frozen=True)
class StressProfiles:
    """The additional rail stress along the track of one bridge.

    Attributes
    ----------
    envelope : TrainEnvelope
        The staged analysis's envelopes (whose combined extremes name the positions).
    x : ndarray
        The middle of each rail element [m].
    thermal : ndarray
        The temperature stage's additional stress [Pa] (compression < 0).
    braking, combined : dict of str to ndarray
        Per worst position (:data:`WORST`), the train's alone and the combined additional
        stress [Pa] with the train where that combined extreme occurs.
    positions : dict of str to Extreme
        Per worst position, the combined extreme (its head [m] and direction).
    """

    envelope: TrainEnvelope
    x: np.ndarray
    thermal: np.ndarray
    braking: dict
    combined: dict
    positions: dict


def worst_profiles(model: TrackBridge, train_length: float = 300.0, case: str = "braking",
                   step: float = 5.0, spacing: float = 0.5, load: float | None = None
                   ) -> StressProfiles:
    """The additional rail stress of *model* along the track (:class:`StressProfiles`): the
    staged analysis of :func:`~longtrack.solvers.track_bridge_train.train_envelope` with its
    arguments, then the temperature stage and each worst position solved again (the same
    mesh, laws and load steps, so that each profile's extreme is its envelope's)."""
    envelope = train_envelope(model, train_length, case, step, spacing, LOAD_STEPS, load)
    system = bridge_system(model, spacing)
    thermal = solve_thermal(model, steps=LOAD_STEPS[0], system=system)
    braking, combined, positions = {}, {}, {}
    for name in WORST:
        worst: Extreme = envelope.combined[name]
        state = solve_position(system, thermal,
                               TrainLoad(worst.head, worst.direction, train_length, case, load),
                               LOAD_STEPS[1])
        combined[name] = state.additional_stress
        braking[name] = state.additional_stress - thermal.additional_stress
        positions[name] = worst
    return StressProfiles(envelope, thermal.x_middle, thermal.additional_stress, braking,
                          combined, positions)
