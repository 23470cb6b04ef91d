"""The cancellation map: hand-derivable limits and agreement with the phased studies."""

import numpy as np
import pytest

import longtrack as lt
from longtrack.core.cases import Cases
from longtrack.loads.axles import axle_layout
from longtrack.loads.phased import PhasedLoad
from longtrack.studies.cancellation import cancellation_map


def _case(length):
    return Cases.from_model(lt.PAPER_TRACK, lt.PAPER_TRAIN, 60 / 3.6,
                            lt.Imperfection(length, 10e-6, 1.2e9, 0.2))


def test_one_car_with_whole_multiples_of_the_imperfection_length_is_in_phase():
    # One car of length 30 m (a multiple of L_s = 0.75 m): with a and b whole multiples of
    # L_s every axle is at a whole number of L_s from the others, so the phases agree and
    # the ratio is 1 by hand; half a length off for the wheelbase, the two axles of a bogie
    # are in antiphase.
    length = 0.75
    table = cancellation_map(_case(length), 30.0, 1, [4.0, 4.5], [24.0])
    assert table["ratio"].iloc[0] == pytest.approx(1.0, rel=1e-9)
    assert table["ratio"].iloc[1] < 0.5


def test_the_map_at_the_emu_layout_is_the_phased_study():
    length = 0.75
    table = cancellation_map(_case(length), 185.0, 7, [2.7 / length], [19.0 / length])
    positions = tuple(axle_layout(185.0, 7, 19.0, 2.7))
    in_phase = lt.summarise_cases(_case(length), load=lt.AxleLoads(positions))
    phased = lt.summarise_cases(_case(length), load=PhasedLoad(lt.AxleLoads(positions)))
    assert table["ratio"].iloc[0] == pytest.approx(
        phased["u_dyn_amp_max"][0] / in_phase["u_dyn_amp_max"][0], rel=1e-12)
    assert np.array_equal(positions, lt.emu250_axle_positions(185.0))


def test_bogies_that_do_not_fit_are_nan():
    table = cancellation_map(_case(0.75), 185.0, 7, [2.0], [40.0])  # 30 m pivots in 26 m cars
    assert np.isnan(table["ratio"].iloc[0])
