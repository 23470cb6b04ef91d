"""The solver of the bilinear track (longtrack.solvers.nonlinear) and the bilinear foundation in
a study:
the elastic limit against the closed forms, the estimates against the true error, statuses,
and the config checks."""

import dataclasses
import json
import math

import numpy as np
import pytest
import yaml
from accuracy import stated
from test_workflow import ROOT

import longtrack as lt
import longtrack.solvers.timedomain as timedomain
from longtrack.api import summarise_cases
from longtrack.core.cases import Cases
from longtrack.core.resistance import Bilinear
from longtrack.loads.models import LOADS
from longtrack.loads.shapes import UniformLoad
from longtrack.solvers.bilinear import bilinear_steady_state
from longtrack.solvers.closed import summarise_closed
from longtrack.solvers.options import NonlinearOptions
from longtrack.solvers.segmented import segmented_evaluator
from longtrack.studies.config import ConfigError
from longtrack.studies.grid import solve_range, study_units
from longtrack.studies.kinds import prepare_config
from longtrack.studies.settings import study_settings

SCHEMA = ROOT / "config" / "schema.yaml"
TRACK = lt.Track(2.1e11, 0.015374, 653.3, 6e6, 9033.0)
FAST = NonlinearOptions(travel=500.0, grid_spacing=1.0, nonlinear_method="time_domain")


def paper_case(speed_kmh=60.0, length=0.75, **changes) -> Cases:
    case = Cases.from_model(TRACK, lt.PAPER_TRAIN, speed_kmh / 3.6,
                            lt.Imperfection(length, 10e-6, 1.2e9, 0.2))
    return dataclasses.replace(case, **changes)


#: Each maximum of a row and the estimate that covers it.
ESTIMATED = (("u_static_max", "error_estimate"), ("u_total_max", "error_estimate"),
             ("u_dyn_amp_max", "error_estimate"), ("N_static_max", "force_error_estimate"),
             ("N_total_max", "force_error_estimate"), ("N_tension_max", "force_error_estimate"),
             ("N_compression_max", "force_error_estimate"))


@pytest.mark.parametrize(("model", "speed_kmh", "length"), [
    ("uniform", 60.0, 0.75), ("uniform", 200.0, 5.0), ("axles", 60.0, 0.75),
    ("axles_phased", 60.0, 0.75)])
def test_elastic_limit_is_the_closed_form_and_the_estimates_bound_the_error(model, speed_kmh,
                                                                           length):
    """u₀ = 1 m: the track never slips, so the passage is the linear problem, whose closed form
    (for axles: point-load Green's functions) is an independent method.  Every maximum of the
    row within the row's own estimate of it, max|u| also within 4e-4 and max|N| within 2.5 %
    (the README's figures at dx = 1 m); no slip left behind (exactly 0).  Measured at dx = 1 m
    — uniform (60, 200 km/h): max|u| 3e-4 / 5e-5, U 5e-4 /
    1.5e-4, max|N| 0.44 % / 1.4 % (estimate 0.66 % / 2.8 %: first order at the train's ends),
    the steady state's u₀, N₀ 4e-7, 4e-5; axles in phase / at their own phases: max|u| 3e-4 /
    9e-5, U 5e-4 / 1.5e-2 (estimate 1.1e-2 / 4.5e-2), u₀ 7e-4 (a peak at an axle between grid
    points), max|N| 2.2 % / 3.1 % (estimate 2.3 % / 7.6 %).  The response is periodic to
    1e-4 after 500 m (uniform)."""
    case = paper_case(speed_kmh, length, elastic_limit=1.0)
    load = LOADS[model].build(185.0, None)
    out = summarise_cases(case, "nonlinear", load=load, options=FAST)
    closed = summarise_closed(case, load)
    assert out["status"][0] == "ok"
    for name, estimate in ESTIMATED:
        error = abs(out[name][0] / closed[name][0] - 1)
        assert error <= out[estimate][0], (name, error, out[estimate][0])
    for name, figure in (("u_total_max", stated(4e-4)), ("N_total_max", stated(2.5e-2))):
        assert out[name][0] == pytest.approx(closed[name][0], rel=figure, abs=0), name
    assert out["residual_creep"][0] == 0.0
    if model == "uniform":
        for name in ("u_static_max", "N_static_max"):  # the train's ends are grid points
            assert out[name][0] == pytest.approx(closed[name][0], rel=1e-4)
        assert 0 < out["period_change"][0] <= 1e-4


@pytest.mark.parametrize("model", ["uniform", "axles", "axles_phased"])
def test_every_ok_passage_in_the_elastic_limit_is_within_its_estimates(model):
    """The issue's grid: damping (0, 100, 1000,) 9033, 75,000 N·s/m² × L_s 0.3, 1.08, 5, 500 m,
    u₀ = 1 m (the linear problem, whose closed form is independent): every 'ok' row within its
    own estimates of the closed form, the rest not 'ok'.  Lightly damped tracks send the waves
    the train radiates back from the passage's fixed ends (c = 100: max|u| 5.4 mm against the
    closed form's 2.0 mm, c = 1000: max|N| 16.5 % off, both 'ok' before the reflection
    estimate); through absorbing ends (#31) they are answered, undamped too (measured: each
    within 0.66 of its estimates); L_s = 500 m has a load period longer than half the
    passage."""
    load = LOADS[model].build(185.0, None)
    statuses = {}
    # (the light dampings, each passage through absorbing ends, on fewer loads: their cost)
    light = {"uniform": (0.0, 1000.0), "axles": (100.0,)}.get(model, ())
    for damping in (*light, 9033.0, 75000.0):
        for length in (0.3, 1.08, 5.0, 500.0):
            case = paper_case(60.0, length, elastic_limit=1.0, foundation_damping=damping,
                              loaded_damping=damping)
            out = summarise_cases(case, "nonlinear", load=load, options=FAST)
            statuses[damping, length] = out["status"][0]
            if out["status"][0] != "ok":
                assert out["status"][0] in ("error_above_bound", "not_periodic")
                continue
            closed = summarise_closed(case, load)
            for name, estimate in ESTIMATED:
                error = abs(out[name][0] / closed[name][0] - 1)
                assert error <= out[estimate][0], (damping, length, name, error)
    if model != "axles_phased":  # each axle at its own phase on a 1 m grid: not within 10 %
        for dampings in (light, (9033.0, 75000.0)):  # the light ones answered too
            assert "ok" in {statuses[damping, length] for damping in dampings
                            for length in (0.3, 1.08, 5.0)}
    assert statuses[9033.0, 500.0] == "not_periodic"


def test_the_rail_force_estimate_bounds_its_error_where_two_grids_agree_by_chance():
    """The Fig. 2 case in the elastic limit at the default dx = 0.5 m: max|N| on 1 m and 0.5 m
    differ by 5e-5 while the true error is 2.4e-3 (a study with error_bound 0.001 was 'ok'
    beyond its own bound); the third grid (0.75 m) exposes it: the estimate bounds the error,
    and under that bound the row is not 'ok'."""
    case = paper_case(60.0, 0.75, elastic_limit=1.0)
    options = NonlinearOptions(travel=500.0, grid_spacing=0.5, nonlinear_method="time_domain")
    out = summarise_cases(case, "nonlinear", options=options)
    closed = summarise_closed(case, UniformLoad())
    error = abs(out["N_total_max"][0] / closed["N_total_max"][0] - 1)
    assert error > 1e-3 and error <= out["force_error_estimate"][0]
    tight = summarise_cases(case, "nonlinear",
                            options=dataclasses.replace(options, error_bound=1e-3))
    assert tight["status"][0] == "error_above_bound"


def test_constant_load_is_the_steady_state_with_the_loaded_track_own_damping():
    """Δθ = 0 goes to the moving-frame steady state.  Elastic, with k_L, c_L under the train
    different from k, c, it converges to the loaded/unloaded closed form (an independent method)
    at second order: measured 1.1e-5 of the peak at 0.25 m, 2.8e-6 at 0.125 m; taking c for c_L
    would be 2.2e-4 off.  The solver's row: that peak, no oscillation, period_change 0."""
    case = paper_case(60.0, dtheta=0.0, foundation_stiffness=1e7, loaded_stiffness=3e7,
                      loaded_damping=40000.0, elastic_limit=1.0)
    errors = []
    for step in (0.25, 0.125):
        state = bilinear_steady_state(
            axial_stiffness=float(case.axial_stiffness[0]), mass=653.3, speed=60 / 3.6,
            damping=9033.0, loaded_damping=40000.0, half_length=92.5,
            load=float(case.theta0[0]), unloaded=Bilinear(1e7, 1.0),
            loaded=Bilinear(3e7, 1.0), step=step)
        (exact, _), = segmented_evaluator(case, UniformLoad())(state.xi[None, :], (0,))
        peak = np.max(np.abs(exact))
        errors.append(np.max(np.abs(state.displacement - exact[0].real)) / peak)
    assert errors[0] <= stated(1.2e-5)
    assert errors[1] <= errors[0] / 3.5  # second order: a quarter
    out = summarise_cases(case, "nonlinear", options=FAST)
    assert out["status"][0] == "ok"
    assert out["u_total_max"][0] == pytest.approx(peak, rel=stated(1.2e-5), abs=0)
    assert out["u_dyn_amp_max"][0] == 0.0
    assert out["period_change"][0] == 0.0


def test_a_track_still_slipping_its_way_to_a_new_state_is_not_periodic():
    """The Fig. 2 peak case on u₀ = 2 mm (r_max = 12 kN/m) slips at every load cycle and its
    peak keeps growing over hundreds of metres (24, 33, 36 mm after 200, 600, 1200 m of
    travel): consecutive periods differ by less than 1 %, but the record half-way through the
    travel by more than the 10 % bound, so it is 'not_periodic', NaN numbers, its estimates
    kept (it was 'ok' at every travel)."""
    out = summarise_cases(paper_case(60.0, 1.08), "nonlinear", options=FAST)
    assert out["status"][0] == "not_periodic"
    assert out["period_change"][0] < 1e-2 and out["travel_change"][0] > FAST.error_bound
    assert np.isnan(out["u_total_max"][0]) and np.isnan(out["residual_creep"][0])
    assert out["error_estimate"][0] == out["travel_change"][0]


def test_slipping_track_leaves_creep_and_tight_bound_says_not_periodic():
    """The default bilinear study's peak case (loaded/unloaded slopes, c = 9033 N·s/m²,
    L_s = 0.48 m) slips and settles over 1000 m: 'ok' within the default bound, the creep the
    slip left 300 m behind the train; a bound below its own estimates makes it not 'ok' with
    NaN numbers but its estimates kept: 'not_periodic', its settling above the bound, on
    margins long enough for that bound (its echo estimate, 3.9e-3 on 900 m, refused it before
    the passage ran until #31)."""
    case = paper_case(60.0, 0.48, foundation_stiffness=1e7, loaded_stiffness=3e7,
                      loaded_damping=9033.0)
    settled = dataclasses.replace(FAST, travel=1000.0)
    out = summarise_cases(case, "nonlinear", options=settled)
    assert out["status"][0] == "ok"
    assert out["u_total_max"][0] > 3 * 0.002  # well beyond u₀: the track slipped
    assert out["residual_creep"][0] > 0.002
    unsettled = max(out["period_change"][0], out["travel_change"][0],
                    out["creep_error_estimate"][0])
    tight = dataclasses.replace(settled, error_bound=unsettled / 2)
    strict = summarise_cases(case, "nonlinear", options=tight)
    assert out["reflection_estimate"][0] > tight.error_bound
    assert strict["status"][0] == "not_periodic"
    assert np.isnan(strict["u_total_max"][0]) and np.isnan(strict["residual_creep"][0])
    assert strict["reflection_estimate"][0] <= tight.error_bound / 2


def test_the_creep_estimate_bounds_the_creep_still_to_come():
    """The same case over 500 and 1000 m of travel against 1500 m (where the slip behind the
    train has settled to 2e-4): the creep read at the window's rear end after 500 m was ≈ 21 %
    short (the README's 4.1 mm) with no estimate; twice the change of the slip along the
    window bounds what is still to come, and over the 10 % bound the row is not 'ok'."""
    case = paper_case(60.0, 0.48, foundation_stiffness=1e7, loaded_stiffness=3e7,
                      loaded_damping=9033.0)
    unloaded, loaded = Bilinear(20e3), Bilinear(60e3)
    passages = {travel: timedomain.integrate_passage(case, travel=travel, unloaded=unloaded,
                                                     loaded=loaded, dx=1.0)
                for travel in (500.0, 1000.0, 1500.0)}
    reference = passages[1500.0].residual_creep
    assert 2 * passages[1500.0].creep_change <= 2e-4  # the reference itself has settled
    for travel in (500.0, 1000.0):
        error = abs(passages[travel].residual_creep / reference - 1)
        assert error <= 2 * passages[travel].creep_change, (travel, error)
    assert 2 * passages[500.0].creep_change > 0.1  # not ok under the default bound
    assert summarise_cases(case, "nonlinear", options=FAST)["status"][0] == "not_periodic"


def test_statuses_of_cases_the_solver_cannot_run(monkeypatch):
    cases = Cases.from_model(TRACK, lt.PAPER_TRAIN, np.array([0.0, 3000.0, 60 / 3.6]),
                             lt.PAPER_IMPERFECTION)
    monkeypatch.setattr(timedomain, "MAX_UPDATES", 1000)  # nothing fits: bounded before alloc
    out = summarise_cases(cases, "nonlinear", options=FAST)
    assert list(out["status"]) == ["at_rest", "supercritical", "unresolved"]
    assert np.isnan(out["u_total_max"]).all()
    with pytest.raises(ValueError, match="the time domain takes the loads uniform, axles, "
                                         "axles_phased, not PhasedLoad\\(UniformLoad\\)"):
        summarise_cases(cases, "nonlinear", options=FAST,
                        load=LOADS["distributed_phased"].build(185.0, None))


def bilinear_config(**study) -> dict:
    config = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
    config["studies"] = {"slip": {
        "speed_kmh": [60], "k_kN_m2": [6000], "c_Ns_m2": [9033], "Ls_m": [0.75, 1.08],
        "mass": ["rails_and_sleepers"], "solver": "nonlinear", "foundation": "bilinear",
        "time_domain": {"travel_m": 500.0, "dx_m": 1.0}, "nonlinear": {"method": "time_domain"},
        **study}}
    # A key given as None is left out (the periodic method takes no time_domain section).
    config["studies"]["slip"] = {key: value for key, value in config["studies"]["slip"].items()
                                 if value is not None}
    config["report"] = {}
    config.pop("irregularity", None)
    return prepare_config(config, SCHEMA)


def test_a_bilinear_study_has_its_columns_units_and_numbers_whatever_the_chunks():
    settings = study_settings(bilinear_config(loaded_track={"k_kN_m2": 9000}), "slip")
    units = study_units(settings)
    assert units["residual_creep"] == "m" and units["period_change"] == "relative"
    whole = solve_range(settings, 0, 2, "slip")
    parts = [solve_range(settings, i, i + 1, "slip") for i in (0, 1)]
    # Both still slipping their way after 500 m (not_periodic): their estimates are the
    # numbers to compare, bit for bit (NaN where unknown).
    assert whole["status"].tolist() == ["not_periodic", "not_periodic"]
    for column in ("status", "u_total_max", "residual_creep", "grid_change", "period_change",
                   "travel_change", "creep_error_estimate", "reflection_estimate"):
        np.testing.assert_array_equal(whole[column].to_numpy(),
                                      [part[column].iloc[0] for part in parts], column)
    assert whole["k_loaded"].iloc[0] == 9e6
    direct = summarise_cases(paper_case(60.0, 0.75, loaded_stiffness=9e6), "nonlinear",
                             options=FAST)
    assert whole["grid_change"].iloc[0] == direct["grid_change"][0]
    assert whole["travel_change"].iloc[0] == direct["travel_change"][0]


def test_the_case_id_holds_the_nonlinear_solvers_options():
    """A case's id changes with every option that changes its numbers (travel, grid spacing,
    error bound, the method and the periodic state's phases), not with how the study is cut
    into chunks."""
    from longtrack.studies.grid import study_cases

    def ids(**study):
        return tuple(study_cases(study_settings(bilinear_config(**study), "slip"))["case_id"])

    base = ids()
    assert len(set(base)) == 2
    changed = [ids(time_domain={"travel_m": 600.0, "dx_m": 1.0}),
               ids(time_domain={"travel_m": 500.0, "dx_m": 0.5}),
               ids(error_bound=0.01), ids(nonlinear={"method": "periodic"}, time_domain=None),
               ids(nonlinear={"method": "periodic", "phases": 128}, time_domain=None)]
    for other in changed:
        assert not set(other) & set(base)
    assert len({other for other in changed}) == 5
    assert ids(chunk_size=1) == base


@pytest.mark.parametrize(("study", "message"), [
    ({"load": "distributed_phased"}, "studies.slip.load: solver 'nonlinear' takes the load "
                                     "uniform, axles, axles_phased, not 'distributed_phased'"),
    ({"time_domain": {"travel_m": 400.0}}, "studies.slip.time_domain.travel_m .*400 m must be "
                                           "more than the train's length \\+ 300 m = 485 m"),
    ({"solver": "closed"}, "studies.slip.foundation: solver 'closed' cannot solve the "
                           "'bilinear' foundation"),
    ({"foundation": "uniform"}, "studies.slip.foundation: solver 'nonlinear' cannot solve the "
                                "'uniform' foundation"),
    # A section the study's method does not read is refused, not silently ignored (#31).
    ({"nonlinear": {"method": "periodic"}}, "studies.slip.time_domain.travel_m: goes with "
                                            "nonlinear.method: time_domain, not 'periodic'"),
    ({"nonlinear": {"method": "time_domain", "phases": 128}},
     "studies.slip.nonlinear.phases: goes with nonlinear.method: periodic, not 'time_domain'"),
])
def test_config_mistakes_name_the_key(study, message):
    with pytest.raises(ConfigError, match=message):
        bilinear_config(**study)


def test_a_passage_is_bounded_in_memory_before_it_allocates():
    """dx = 10 µm over a micrometre of travel passes the cap on node updates (few steps) but
    would take ≈ 14 GB of nodes and record: refused before anything is allocated, and through
    the solver the case is 'unresolved'."""
    import tracemalloc

    case = Cases.from_model(TRACK, lt.PAPER_TRAIN, 300 / 3.6, lt.PAPER_IMPERFECTION)
    tracemalloc.start()
    with pytest.raises(ValueError, match=r"would take 1\d\.\d GiB, more than 2 GiB"):
        timedomain.integrate_passage(case, travel=1e-6, dx=1e-5)
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    assert peak < 1e6  # bytes
    # The longest travel on the finest grid the options take: 2·10¹² node updates.
    options = lt.NonlinearOptions(travel=5000.0, grid_spacing=0.05,
                                  nonlinear_method="time_domain")
    assert list(summarise_cases(case, "nonlinear", options=options)["status"]) == ["unresolved"]


def test_a_load_period_the_passage_cannot_hold_is_not_ok():
    """L_s = 500 m at 60 km/h: a load period is 500 m of travel, so a 600 m passage cannot
    hold its record of two periods in its second half; it was 'ok' with u_dyn 65 % low, and is
    now 'not_periodic' with NaN numbers (the same case at L_s = 5 m stays 'ok')."""
    elastic = dataclasses.replace(lt.PAPER_IMPERFECTION, length=500.0)
    case = Cases.from_model(TRACK, lt.PAPER_TRAIN, 60 / 3.6, elastic)
    case = dataclasses.replace(case, elastic_limit=np.ones(1))  # the elastic limit: 1 m
    options = NonlinearOptions(travel=600.0, grid_spacing=1.0, nonlinear_method="time_domain")
    out = summarise_cases(case, "nonlinear", options=options)
    assert list(out["status"]) == ["not_periodic"] and np.isnan(out["u_total_max"][0])
    shorter = Cases.from_model(TRACK, lt.PAPER_TRAIN, 60 / 3.6,
                               dataclasses.replace(elastic, length=5.0))
    shorter = dataclasses.replace(shorter, elastic_limit=np.ones(1))
    assert list(summarise_cases(shorter, "nonlinear", options=options)["status"]) == ["ok"]


def test_light_damping_gets_the_ends_its_echoes_need():
    """passage_ends: 900 m where they damp the ends' echoes within the bound (the Fig. 2
    peak's own c = 9033 N·s/m²); at c = 3000 N·s/m² (0.19 on 900 m: refused before #31)
    1500 m, enough alone; at c = 300 and undamped, 1500 m whose outer 1200 m absorb, as
    steeply as the fixed ends' echo needs to be half the bound, and no more (1 % less steep
    leaves it above)."""
    from longtrack.solvers.passage import passage_ends, reflection_estimate

    peak = paper_case(60.0, 1.08)
    assert reflection_estimate(peak, 900.0, 900.0) <= 0.1
    assert passage_ends(peak, 0.1) == (900.0, 0.0, 0.0)

    def damped(damping):
        return dataclasses.replace(peak, foundation_damping=np.full(1, damping),
                                   loaded_damping=np.full(1, damping))

    light = damped(3000.0)
    assert reflection_estimate(light, 900.0, 900.0) == pytest.approx(0.19, abs=0.005)
    assert passage_ends(light, 0.1) == (1500.0, 0.0, 0.0)
    assert reflection_estimate(light, 1500.0, 1500.0) <= 0.05
    for damping in (300.0, 0.0):
        case = damped(damping)
        margin, layer, steepest = passage_ends(case, 0.1)
        assert (margin, layer) == (1500.0, 1200.0) and steepest > 0
        assert reflection_estimate(case, margin, margin) > 0.1
        assert reflection_estimate(case, margin, margin, layer, steepest) <= 0.05
        assert reflection_estimate(case, margin, margin, layer, 0.99 * steepest) > 0.05


def test_the_layer_profiles_mean_is_the_one_its_echo_estimate_takes():
    """The absorbing layer's damping profile (timedomain.layer_profile) averages over its
    length to LAYER_PROFILE_MEAN of its peak, the fraction reflection_estimate integrates it
    by before the passage runs: the trapezoid rule on 1 m nodes of a 1200 m layer, whose error
    for s² is (dx/L)²/6 of the peak."""
    from longtrack.solvers.options import LAYER_PROFILE_MEAN
    from longtrack.solvers.timedomain import layer_profile

    profile = layer_profile(1200.0, 2.0e4, 1.0)
    mean = (profile.sum() - 0.5 * (profile[0] + profile[-1])) / (profile.size - 1) / 2.0e4
    assert abs(mean - LAYER_PROFILE_MEAN) <= (1.0 / 1200.0) ** 2 / 6 * (1 + 1e-9)


@pytest.mark.parametrize(("damping", "elastic_limit"), [(300.0, 2e-3), (0.0, 1.0)])
def test_what_the_absorbing_ends_leave_is_within_the_reflection_estimate(damping, elastic_limit):
    """#31: the Fig. 2 peak on a lightly damped track (c = 300 N·s/m², slipping) and an
    undamped one (in the elastic limit), 200 m of travel through the absorbing ends of
    passage_ends, against the same passage on margins so long (14 km) that no echo can come
    back within it (the bar's waves at most at c_w = √(EA/m)): the same grid and time step, so
    the difference is the ends' echo alone.  It is within the row's reflection estimate (the
    layer twice as long on the coarsest grid, twice the change; measured 1.9 % of 5 % at
    c = 300, 9.3 % of 21.5 % undamped) for every value compared."""
    from longtrack.solvers.nonlinear import track_resistances
    from longtrack.solvers.passage import solve_passages
    from longtrack.solvers.timedomain import integrate_passage

    case = paper_case(60.0, 1.08, elastic_limit=elastic_limit, foundation_damping=damping,
                      loaded_damping=damping)
    options = NonlinearOptions(travel=200.0, grid_spacing=1.0, nonlinear_method="time_domain")
    unloaded, loaded = track_resistances(case)
    passages = solve_passages(case, UniformLoad(), options, unloaded, loaded)
    wave_speed = math.sqrt(float(case.axial_stiffness[0]) / float(case.mass_per_length[0]))
    causal = 0.5 * wave_speed * (200.0 / (60 / 3.6) + 0.3) + 200.0  # there and back in the run
    reference = integrate_passage(case, travel=200.0, unloaded=unloaded, loaded=loaded, dx=1.0,
                                  behind=causal, ahead=causal)
    errors = [abs(getattr(passages.results[0], name) / getattr(reference, name) - 1)
              for name in ("u_total_max", "u_dyn_amp_max", "N_total_max", "N_tension_max",
                           "N_compression_max")]
    assert max(errors) <= passages.reflection
    assert max(errors) > 1e-3  # an echo there is, and the estimate holds it


def test_the_fig2_peak_with_light_damping_is_answered_by_a_passage_on_longer_margins(capsys):
    """#31: `solve --foundation bilinear --Ls 1.08 --c 3000 --nonlinear-method time_domain`
    was refused (reflection estimate 0.19 on 900 m).  On the margins its echoes need, a
    passage of 2000 m on 1 m cells is 'ok' and within 0.5 % of the tester's own settled
    passage, max|u| 43.04 mm and residual creep 41.04 mm (measured −0.09 %, −0.27 %), each
    within the row's estimate."""
    from longtrack.cli import main

    assert main(["solve", "--foundation", "bilinear", "--Ls", "1.08", "--c", "3000",
                 "--nonlinear-method", "time_domain", "--travel", "2000", "--dx", "1",
                 "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["status"] == "ok" and out["reflection_estimate"] <= 0.05
    for found, reference, estimate in ((out["u_total_max_m"], 43.04e-3, out["error_estimate"]),
                                       (out["residual_creep_m"], 41.04e-3,
                                        out["creep_error_estimate"])):
        error = abs(found / reference - 1)
        assert error <= stated(5e-3) and error <= estimate


def test_where_scipys_newton_stalled_the_periodic_state_answers_and_the_passage_agrees(capsys):
    """#31: u₀ = 0.5 mm at L_s = 5 m (θ₀ = 4844 N/m over r_max = 3 kN/m: the rail slips far
    ahead of the train) was `no_periodic_state`: on 16 lines SciPy's Newton–Krylov stalled at
    a residual of 1.7·10⁻³.  Newton's method on the map's exact derivative reaches it: the
    periodic state (32 phases) is 'ok', its max|u| within 0.1 % of the tester's settled
    passage (79.9 mm, given to 0.06 %; measured −0.013 %) and within its own estimate
    (0.13 %).  The passage, no_periodic_state's advice, answers too: of 2000 m on 1 m cells,
    'ok', within 3 % (measured −2.0 %, the response still rising over the travel's second
    half) and within its estimate (9.8 %, that rise)."""
    from longtrack.cli import main
    from longtrack.core.statuses import STATUS_ADVICE

    case = ["solve", "--foundation", "bilinear", "--Ls", "5", "--u0", "0.0005", "--json"]
    assert main([*case, "--phases", "32"]) == 0
    out = json.loads(capsys.readouterr().out)
    error = abs(out["u_total_max_m"] / 79.9e-3 - 1)
    assert out["status"] == "ok"
    assert error <= stated(1e-3) and error <= out["error_estimate"]
    assert "as a passage (nonlinear_method time_domain)" in STATUS_ADVICE["no_periodic_state"]
    assert main([*case, "--nonlinear-method", "time_domain", "--travel", "2000",
                 "--dx", "1"]) == 0
    out = json.loads(capsys.readouterr().out)
    error = abs(out["u_total_max_m"] / 79.9e-3 - 1)
    assert out["status"] == "ok"
    assert error <= stated(3e-2) and error <= out["error_estimate"]
