"""The bilinear track's periodic state in the moving frame (longtrack.solvers.periodic): the
elastic limit against the closed form, the constant load against the moving-frame steady state,
slipping cases against the time-domain passage, the estimates against the true error, the
transparent ends, the statuses and the caps."""

import dataclasses
import math

import numpy as np
import pytest
from accuracy import stated

import longtrack as lt
import longtrack.solvers.fixed_point as fixed_point
import longtrack.solvers.periodic as periodic
import longtrack.solvers.periodic_chain as periodic_chain
import longtrack.solvers.periodic_grid as periodic_grid
from longtrack.api import summarise_cases
from longtrack.core.cases import Cases
from longtrack.core.resistance import Bilinear
from longtrack.core.statuses import REASON_LOGGER
from longtrack.loads.models import LOADS
from longtrack.solvers.anderson import Anderson
from longtrack.solvers.bilinear import bilinear_steady_state
from longtrack.solvers.closed import summarise_closed
from longtrack.solvers.options import NonlinearOptions
from longtrack.solvers.periodic_track import Track
from longtrack.solvers.timedomain import integrate_passage

#: Each maximum of a row and the estimate that covers it.
ESTIMATED = (("u_total_max", "error_estimate"), ("u_dyn_amp_max", "error_estimate"),
             ("N_total_max", "force_error_estimate"), ("N_tension_max", "force_error_estimate"),
             ("N_compression_max", "force_error_estimate"),
             ("residual_creep", "creep_error_estimate"))


def ballast_case(length=0.48, damping=9033.0, stiffness=1e7, loaded=3e7, elastic_limit=0.002,
                 mass=653.3, **changes) -> Cases:
    """The bilinear study's track (UIC 774-3 ballast, 20/60 kN/m over 2 mm) at 60 km/h."""
    track = lt.Track(2.1e11, 0.015374, mass, stiffness, damping)
    case = Cases.from_model(track, lt.PAPER_TRAIN, 60 / 3.6,
                            lt.Imperfection(length, 10e-6, 1.2e9, 0.2))
    ones = np.ones(1)
    return dataclasses.replace(case, loaded_stiffness=loaded * ones,
                               elastic_limit=elastic_limit * ones, **changes)


def fig2_peak_case() -> Cases:
    """The paper's Fig. 2 peak (c = 9033 N·s/m², rails and sleepers, L_s = 1.08 m) on the bilinear
    track of its own k: r_max = 12 kN/m over 2 mm (the report's Fig. 2 on the bilinear track)."""
    return ballast_case(length=1.08, stiffness=6e6, loaded=6e6)


def resistances(case: Cases) -> tuple[Bilinear, Bilinear]:
    limit = float(case.elastic_limit[0])
    return (Bilinear(float(case.foundation_stiffness[0]) * limit, limit),
            Bilinear(float(case.loaded_stiffness[0]) * limit, limit))


def row(case, model="uniform", **options) -> dict:
    out = summarise_cases(case, "nonlinear", load=LOADS[model].build(185.0, None),
                          options=NonlinearOptions(**options))
    return {name: values[0] for name, values in out.items()}


@pytest.mark.parametrize("model", ["uniform", "axles", "axles_phased"])
@pytest.mark.parametrize(("length", "loaded"), [(0.48, 3e7), (5.0, 1e7)])
def test_elastic_limit_is_the_closed_form_within_its_estimates(model, length, loaded):
    """u₀ = 1 m: nothing slips, so the periodic state is the linear closed form of the
    loaded/unloaded track (an independent method: exponentials matched at the train's ends,
    point-load Green's functions for the axles).  Every maximum within the row's own estimate,
    max|u| within 3e-8 and max|N| within 1.5e-8 (measured: ≤ 2.4e-8, ≤ 1.1e-8; the issue asked
    1e-4 and 1e-3; the maxima over a period are parabola vertices on 256 phases, at every node
    and either side of every kink)."""
    case = ballast_case(length, loaded=loaded, elastic_limit=1.0)
    out = row(case, model)
    closed = summarise_closed(case, LOADS[model].build(185.0, None))
    assert out["status"] == "ok"
    for name, estimate in ESTIMATED[:-1]:
        error = abs(out[name] / closed[name][0] - 1)
        assert error <= out[estimate], (name, error, out[estimate])
    assert out["u_total_max"] == pytest.approx(closed["u_total_max"][0], rel=stated(3e-8),
                                               abs=0)
    assert out["N_total_max"] == pytest.approx(closed["N_total_max"][0], rel=stated(1.5e-8),
                                               abs=0)
    assert out["residual_creep"] == 0.0


@pytest.mark.parametrize("model", ["uniform", "axles"])
def test_constant_load_is_the_moving_frame_steady_state_creep_included(model):
    """Δθ = 0: every material line carries the same slip, and the periodic state is the
    constant load's steady state of longtrack.solvers.bilinear (one fixed point on a 1-D grid,
    differences for the whole response, where the periodic state has the closed form for the
    load's part).  A braking load of 20 kN/m on the Fig. 2 track slipping at 12 kN/m: the rail
    creeps 54 mm.  max|u|, max|N| and the creep within 3e-6 of the steady state on a 6.25 cm
    grid (measured: 1e-6, 2.6e-6, 1e-6; the steady state's own change from 12.5 to 6.25 cm:
    2e-4 under the axles)."""
    case = ballast_case(4.0, stiffness=6e6, loaded=6e6, theta0=np.array([20e3]),
                        dtheta=np.zeros(1))
    unloaded, loaded = resistances(case)
    load = LOADS[model].build(185.0, None)
    reason, state, _ = periodic_chain.solve_periodic(case, load, unloaded, loaded, 64)
    steady = bilinear_steady_state(
        axial_stiffness=float(case.axial_stiffness[0]), mass=653.3, speed=60 / 3.6,
        damping=9033.0, half_length=92.5, load=20e3, unloaded=unloaded, loaded=loaded,
        step=0.0625, axles=None if model == "uniform" else tuple(load.positions))
    assert reason is None and steady.status == "ok"
    assert steady.residual_creep > 0.05  # it slips
    assert state.u_dyn_amp_max == 0.0
    figure = stated(3e-6)
    assert state.u_total_max == pytest.approx(np.abs(steady.displacement).max(), rel=figure)
    assert state.N_total_max == pytest.approx(np.abs(steady.rail_force).max(), rel=figure)
    assert state.residual_creep == pytest.approx(steady.residual_creep, rel=figure)
    assert state.creep_range == pytest.approx(0.0, abs=1e-12)


def test_the_slips_response_has_transparent_ends():
    """The elastic track's response to the slip's force, harmonic by harmonic, on grids that
    reach 50 m and 400 m beyond the forcing (the same nodes where they overlap): equal to
    1e-9 of its size.  A reflecting end would send back the lightly damped waves above the
    cut-off (ω = 97 rad/s at L_s = 1.08 m, decay over hundreds of metres)."""
    case = fig2_peak_case()
    h = 1.08 / 16
    responses = []
    for margin in (round(50 / h) * h, round(400 / h) * h):
        nodes = int(round((185 + 2 * margin) / h)) + 1
        xi = -92.5 - margin + h * np.arange(nodes)
        track = Track(case, xi, (np.abs(xi) < 92.5) * 1.0, 8)
        force = np.zeros((8, nodes), dtype=complex)
        for n, centre in enumerate(np.linspace(-60, 60, 8)):
            force[n] = np.exp(-((xi - centre) / 5) ** 2)
        response = track.slip_response(force)
        inside = np.abs(xi) <= 92.5 + 20
        responses.append(response[:, inside])
    scale = np.abs(responses[1]).max()
    assert responses[0].shape == responses[1].shape
    assert np.abs(responses[0] - responses[1]).max() <= 1e-9 * scale


def test_the_newton_preconditioner_inverts_the_slipping_lines_derivative():
    """Track.slipping_inverse(f) is (f·R − I)⁻¹, R the slip's response per harmonic, f a share
    of the lines slipping at each node (here varying along the grid, 0 to 1): applied to
    (f·R − I)·x it gives x back to 3·10⁻¹¹ of its size (measured 4.8·10⁻¹²; x zero at the
    rear node, whose response keeps the frozen slip pattern), and with f = 0 it is −I."""
    case = fig2_peak_case()
    h = 1.08 / 16
    xi = -92.5 - 50 + h * np.arange(int(round(285 / h)) + 1)
    track = Track(case, xi, (np.abs(xi) < 92.5) * 1.0, 8)
    rng = np.random.default_rng(3)
    x = rng.standard_normal((8, xi.size)) + 1j * rng.standard_normal((8, xi.size))
    x[:, 0] = 0
    share = np.clip((xi + 142.5) / 200, 0, 1)
    image = share * track.slip_response(x.copy()) - x
    error = np.abs(track.slipping_inverse(share)(image) - x).max()
    assert error <= stated(3e-11) * np.abs(x).max()
    assert np.abs(track.slipping_inverse(np.zeros(xi.size))(x) + x).max() <= 1e-10 * np.abs(x).max()


def _passage(case, model, travel, dx=0.5):
    unloaded, loaded = resistances(case)
    return integrate_passage(case, travel=travel, load=LOADS[model].build(185.0, None),
                             unloaded=unloaded, loaded=loaded, dx=dx)


@pytest.mark.parametrize(("model", "amplitude"), [("uniform", 10e-6), ("axles_phased", 200e-6)])
def test_slipping_cases_are_the_passage_they_settle_to(model, amplitude):
    """Against the time-domain passage (an independent method: explicit differences in the
    fixed frame, each node's own slip), where it settles within its travel: the bilinear
    study's peak row (c = 9033 N·s/m², L_s = 0.48 m: the rail creeps 5 mm) over the train, and
    the axles at their own phases under an imperfection twenty times as deep (s₀ = 0.2 mm: the
    rail creeps 2.8 mm).  max|u|, max|N| and the creep within 1 % (measured: 0.45 %, 0.62 %,
    0.51 % over the train; 0.22 %, 0.065 %, 0.054 % on the phased axles)."""
    case = ballast_case(0.48)
    case = dataclasses.replace(case, dtheta=case.dtheta * amplitude / 10e-6)
    out = row(case, model)
    passage = _passage(case, model, 1000.0)
    assert out["status"] == "ok" and out["residual_creep"] > 1e-3
    assert passage.travel_change < 1e-2 and passage.period_change < 1e-3
    for name, value in (("u_total_max", passage.u_total_max),
                        ("N_total_max", passage.N_total_max),
                        ("residual_creep", passage.residual_creep)):
        assert out[name] == pytest.approx(value, rel=stated(1e-2)), name


@pytest.mark.parametrize("case", [ballast_case(0.48), fig2_peak_case()], ids=["study", "fig2"])
def test_every_estimate_bounds_the_error_of_its_number(case):
    """Each maximum and the creep at 32 and 64 samples per period against 256 (whose own
    estimate is 10× smaller): within the row's estimate of it.  A coarse row must not say
    'ok' with a wrong number (at 32 the study's peak row estimates 14 % and is
    'error_above_bound')."""
    reference = row(case, phases=256)
    assert reference["status"] == "ok"
    for phases in (32, 64):
        out = row(case, phases=phases)
        assert out["status"] == "ok" or phases == 32  # the study's peak row: 14 % at 32
        for name, estimate in ESTIMATED * (out["status"] == "ok"):
            error = abs(out[name] / reference[name] - 1)
            assert error <= out[estimate], (phases, name, error, out[estimate])


def test_the_fig2_peak_passage_approaches_the_periodic_state():
    """The light-damping Fig. 2 peak case, whose passage has no steady state within 600 m:
    after 200, 400, 800 and 1600 m (passages of 400 and 1600 m, each recording half-way too)
    its max|u| grows towards the periodic state's (at 256 samples per period), each nearer
    than the one before (measured, 1 m grid: 24.0 mm after 200 m, 36.24 after 1600 against
    36.30; 36.306 after 3200)."""
    case = fig2_peak_case()
    target = row(case, phases=256)["u_total_max"]
    values = []
    for travel in (400.0, 1600.0):
        passage = _passage(case, "uniform", travel, dx=1.0)
        values += [passage.earlier_u_max, passage.u_total_max]
    distances = np.abs(np.array(values) - target)
    assert np.all(np.diff(values) > 0)
    assert np.all(np.diff(distances) < 0)


def test_a_periodic_study_has_the_same_numbers_whatever_the_chunks():
    """The bilinear study's slipping peak row and three others, solved as one chunk and one
    row at a time: every column equal, bit for bit."""
    import yaml
    from test_workflow import ROOT

    from longtrack.studies.grid import solve_range
    from longtrack.studies.kinds import prepare_config
    from longtrack.studies.settings import study_settings

    config = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
    config["studies"] = {"slip": {**config["studies"]["bilinear"], "Ls_m": [0.46, 0.48],
                                  "c_Ns_m2": [9033]}}
    config["report"] = {}
    config.pop("irregularity", None)
    settings = study_settings(prepare_config(config, ROOT / "config" / "schema.yaml"), "slip")
    whole = solve_range(settings, 0, 4, "slip")
    parts = [solve_range(settings, index, index + 1, "slip") for index in range(4)]
    assert (whole["status"] == "ok").all() and whole["residual_creep"].max() > 1e-3
    for column in whole.columns:
        np.testing.assert_array_equal(whole[column].to_numpy(),
                                      [part[column].iloc[0] for part in parts], column)


def test_the_grid_grows_where_the_slip_reaches_and_the_answer_does_not_depend_on_it():
    """At the Fig. 2 peak case the rail slips 76 m ahead of the train: from 50 m the margin
    ahead doubles to 200 m, and the state is the one from a 400 m margin to rounding of the
    fixed point."""
    case = fig2_peak_case()
    unloaded, loaded = resistances(case)
    load = LOADS["uniform"].build(185.0, None)
    _, grown, _ = periodic_chain.solve_periodic(case, load, unloaded, loaded, 64)
    _, wide, _ = periodic_chain.solve_periodic(case, load, unloaded, loaded, 64, margin=400.0)
    assert grown.xi[-1] - 92.5 == pytest.approx(200.0, abs=0.1)
    assert grown.slip_reach[1] > 92.5 + 50
    for name in ("u_total_max", "N_total_max", "residual_creep"):
        assert getattr(grown, name) == pytest.approx(getattr(wide, name), rel=1e-2), name


def _mix_three_steps(monkeypatch) -> None:
    """Every periodic state the chain solves takes three steps of the mixing at most."""
    solve = periodic.periodic_state
    monkeypatch.setattr(periodic_chain, "periodic_state",
                        lambda *args, **kwargs: solve(*args, **{**kwargs, "max_iterations": 3}))


def test_newton_reaches_the_fixed_point_the_mixing_reaches(monkeypatch):
    """The Fig. 2 peak on the bilinear track, its mixing stopped after three steps at every
    level so that Newton's method finds each state from there: the same fixed point as the
    mixing's own (both to the residual 1e-9), max|u|, max|N| and the creep within 1e-8
    (measured ≤ 2.2e-9)."""
    case = fig2_peak_case()
    mixed = row(case, phases=32)
    _mix_three_steps(monkeypatch)
    newton = row(case, phases=32)
    assert mixed["status"] == newton["status"] == "ok"
    assert newton["fixed_point_iterations"] > 3
    for name in ("u_total_max", "N_total_max", "residual_creep"):
        assert newton[name] == pytest.approx(mixed[name], rel=stated(1e-8)), name


def _settled_limit(case) -> tuple[float, float]:
    """max|u| and the residual creep [m] the passage from rest tends to as it runs on: its
    max|u| after 500, 1000 and 2000 m (two passages: each records the response half-way too)
    approach a limit geometrically, L − A·q^(travel/500 m), so q solves
    (u₂₀₀₀ − u₁₀₀₀)/(u₁₀₀₀ − u₅₀₀) = q(1 + q) and L = u₂₀₀₀ + A·q⁴; the creep after 1000 and
    2000 m is extrapolated with the same q.  On 1 m cells: 0.5 m moves max|u| and the creep
    after 2000 m by ≤ 4·10⁻⁴ at a third of the cost."""
    short, long = (_passage(case, "uniform", travel, dx=1.0) for travel in (1000.0, 2000.0))
    assert short.period_change < 1e-3 and long.period_change < 1e-3
    early = short.earlier_u_max
    first, second = short.u_total_max - early, long.u_total_max - short.u_total_max
    ratio = second / first
    q = (math.sqrt(1 + 4 * ratio) - 1) / 2
    assert 0 < q < 0.5  # settling, and fast enough for the extrapolation to be a small step
    limit = long.u_total_max + first / (q * (1 - q)) * q**4
    creep_step = long.residual_creep - short.residual_creep
    return limit, long.residual_creep + creep_step * q**2 / (1 - q**2)


@pytest.mark.parametrize("name", ["braking at twice the resistance", "Fig. 2 peak, c = 1000"])
def test_where_the_mixing_stalls_newton_finds_the_state_the_passage_creeps_to(name):
    """Two cases of #31 whose fixed point the Anderson mixing (and the continuation in Δθ) could
    not find, answered now by Newton's method on the slip: braking at twice the track's
    resistance (θ₀ = 40 kN/m on r_max = 20 kN/m, L_s = 0.75 m: the rail creeps 348 mm), and
    the paper's Fig. 2 peak with c = 1000 N·s/m² (creep 47 mm).  Against the time-domain
    passage (an independent method: explicit differences in the fixed frame, from rest),
    extrapolated to the state it tends to (:func:`_settled_limit`: after 2000 m its max|u| and
    creep are still 0.60 % and 1.3 % short of it braking, 0.14 % and 0.40 % at c = 1000):
    max|u| and the creep within 0.5 % (measured on 32 phases: 0.16 %, 0.18 % braking; 0.32 %,
    0.48 % at c = 1000), each within the row's own estimate (1.7 %, 0.62 %; 1.4 %, 1.4 %).
    At c = 1000 the time-domain row too, through absorbing ends (#31)."""
    if name.startswith("braking"):
        case = dataclasses.replace(ballast_case(0.75, stiffness=1e7, loaded=1e7),
                                   theta0=np.array([40000.0]))
    else:
        damping = np.array([1000.0])
        case = dataclasses.replace(fig2_peak_case(), foundation_damping=damping,
                                   loaded_damping=damping)
    out = row(case, phases=32)
    assert out["status"] == "ok"
    displacement, creep = _settled_limit(case)
    for value, reference, estimate in (
            (out["u_total_max"], displacement, out["error_estimate"]),
            (out["residual_creep"], creep, out["creep_error_estimate"])):
        assert value == pytest.approx(reference, rel=stated(5e-3))
        assert abs(value - reference) <= estimate * abs(value)
    if name.startswith("Fig. 2"):
        # The solver's own passage, refused before (its echoes needed 4.5 km of margins),
        # through absorbing ends: 'ok', and the two methods agree within 0.5 % and within
        # the two rows' estimates (measured +0.31 %, +0.10 %).
        passage = row(case, nonlinear_method="time_domain", travel=2000.0, grid_spacing=1.0)
        assert passage["status"] == "ok"
        for quantity, estimate in (("u_total_max", "error_estimate"),
                                   ("residual_creep", "creep_error_estimate")):
            difference = abs(passage[quantity] - out[quantity])
            assert difference <= stated(5e-3) * out[quantity]
            assert difference <= (passage[estimate] * passage[quantity]
                                  + out[estimate] * out[quantity])


def test_statuses_where_no_periodic_state_is_found(monkeypatch, caplog):
    """The caps are checked before anything is allocated ('unresolved'); a fixed point that
    does not settle (three steps of the mixing, no Newton's method), or slip that reaches beyond
    the largest margin, is 'no_periodic_state',
    and the job's log says at which resolution and with what residual (#31: it said only
    'not_converged')."""
    case = fig2_peak_case()
    monkeypatch.setattr(periodic_grid, "MAX_PERIODIC_BYTES", 10**6)
    assert row(case)["status"] == "unresolved"
    monkeypatch.undo()
    monkeypatch.setattr(periodic_chain, "MAX_MARGIN", 100.0)
    with caplog.at_level("INFO", logger=REASON_LOGGER):
        assert row(case)["status"] == "no_periodic_state"
    assert "m ahead of its front, in the outer half of margins of 50 m behind and 100 m " \
           "ahead, as far as the periodic state's grid may grow (100 m)" in caplog.text
    monkeypatch.undo()
    caplog.clear()
    _mix_three_steps(monkeypatch)
    monkeypatch.setattr(fixed_point, "NEWTON_EVALUATIONS", 0)
    with caplog.at_level("INFO", logger=REASON_LOGGER):
        out = row(case)
    assert out["status"] == "no_periodic_state" and np.isnan(out["u_total_max"])
    assert ("did not settle at 16 phases, 4 lines, margins 50 m behind and 50 m ahead, even "
            "by continuation in the varying load: residual") in caplog.text
    assert "after 3 evaluations" in caplog.text


def test_the_fixed_points_derivative_is_its_maps(monkeypatch):
    """Newton's method takes the slip map's derivative from the march (a point's slip follows
    the displacement where its line last slipped, and is fixed where it has not): at the
    Fig. 2 peak's fixed point on its first level, J·δ matches the map's own change
    G(u_p + δ) − G(u_p) for random δ of 10⁻⁹ m, and for a uniform one, within 10⁻⁶ of its
    size (measured ≤ 2.6·10⁻⁷: the few points whose step changes between elastic and
    slipping), where neither J = I nor J = 0 comes within 10 %."""
    case = fig2_peak_case()
    unloaded, loaded = resistances(case)
    solved = []

    def keep(mapped, slip, *args):
        found = fixed_point.fixed_point(mapped, slip, *args)
        solved.append((mapped, found[0]))
        return found

    monkeypatch.setattr(periodic, "fixed_point", keep)
    state = periodic.periodic_state(case, LOADS["uniform"].build(185.0, None), unloaded,
                                    loaded, periodic.PeriodicResolution(4, 4, substeps=4))
    assert state.status == "ok"
    mapped, slip = solved[0]
    new, _, linearise = mapped(slip)
    product, _ = linearise()
    rng = np.random.default_rng(7)
    for direction in (*(rng.standard_normal(slip.shape) * 1e-9 for _ in range(3)),
                      np.full(slip.shape, 1e-9)):
        change = mapped(slip + direction)[0] - new
        size = np.max(np.abs(change))
        assert np.max(np.abs(product(direction) - change)) <= stated(1e-6) * size
        assert np.max(np.abs(direction - change)) > 0.1 * size and size > 0.1e-9


def test_anderson_mixing_solves_a_slow_linear_fixed_point():
    """x = A x + b with A's eigenvalues spread over 0 … 0.99: Picard needs 1307 steps to
    1e-8, the mixing (depth 8) 154 (asserted: under 200), to the solution of (I − A) x = b."""
    rng = np.random.default_rng(3)
    basis, _ = np.linalg.qr(rng.normal(size=(200, 200)))
    matrix = basis @ np.diag(np.linspace(0, 0.99, 200)) @ basis.T
    rhs = rng.normal(size=200)
    exact = np.linalg.solve(np.eye(200) - matrix, rhs)
    mixing, x = Anderson(200, 8), np.zeros(200)
    for steps in range(1, 201):  # noqa: B007 - the count is asserted
        mapped = matrix @ x + rhs
        if np.abs(mapped - x).max() <= 1e-8 * np.abs(exact).max():
            break
        x = mixing.step(mapped, mapped - x)
    assert steps < 200
    assert np.abs(x - exact).max() <= 1e-6 * np.abs(exact).max()


def long_imperfection(length: float) -> Cases:
    """#31's long imperfections: k = k_L = 10 MN/m², Δθ = 20 kN/m = r_max."""
    return ballast_case(length=length, loaded=1e7, dtheta=np.full(1, 20000.0))


def test_a_long_imperfection_is_the_passage_it_settles_to():
    """#31: at L_s = 20 m every level held 16 material lines and the row was 'ok' with
    max|u| 22.3 mm (−10 %) and an estimate of 3·10⁻⁶, then refused with 42 % on 16 against 8.
    Its slip's harmonics must pass the track's own frequency √(k/m) = 23.6·ω, so it is solved on
    64 lines: against a passage of 2000 m on 1 m cells that settled, max|u|, max|N| and the
    creep within 0.1 % (measured: −0.013 %, +0.021 %, +0.010 %; on 0.5 m cells −0.012 %,
    +0.19 %, +0.010 %, four times the work), each within the row's estimate."""
    case = long_imperfection(20.0)
    found = row(case)
    assert found["status"] == "ok"
    passage = _passage(case, "uniform", 2000.0, dx=1.0)
    assert passage.travel_change < 1e-2 and passage.period_change < 1e-3
    for value, estimate in (("u_total_max", "error_estimate"),
                            ("N_total_max", "force_error_estimate"),
                            ("residual_creep", "creep_error_estimate")):
        reference = getattr(passage, value)
        assert found[value] == pytest.approx(reference, rel=stated(1e-3)), value
        assert abs(found[value] - reference) <= found[estimate] * reference, value


def test_an_imperfection_of_metres_is_within_its_estimate_of_twice_its_lines(monkeypatch):
    """#31: at L_s = 2 m 16 lines against 8 differ by 13 % (the row was refused with 27 %);
    where the finest two levels differ by over half the error bound (5 % by default) the lines
    double, and the estimate then holds the change to half the lines and to half the phases:
    the row is 'ok' and within its estimates of the state on twice its lines.  Under a bound
    of 2 %, which its 32 lines miss, the lines double again and the row is 'ok' within it."""
    case = long_imperfection(2.0)
    found = row(case)
    assert found["status"] == "ok"
    tight = row(case, error_bound=0.02)
    assert max(found[estimate] for _, estimate in ESTIMATED) > 0.02
    assert tight["status"] == "ok"
    assert max(tight[estimate] for _, estimate in ESTIMATED) <= 0.02
    load, phases = LOADS["uniform"].build(185.0, None), NonlinearOptions().phases
    _, answer, _ = periodic_chain.solve_periodic(case, load, *resistances(case), phases)
    assert answer.lines == 2 * periodic_grid.LINES
    monkeypatch.setattr(periodic_grid, "LINES", 2 * answer.lines)
    reason, finer, _ = periodic_chain.solve_periodic(case, load, *resistances(case), phases)
    assert reason is None and finer.lines == 2 * answer.lines
    for value, estimate in ESTIMATED:
        assert abs(found[value] - getattr(finer, value)) <= (
            found[estimate] * getattr(finer, value)), value


def test_an_imperfection_too_long_for_its_lines_is_refused_naming_them(caplog):
    """At L_s = 100 m the harmonics must reach 1.25 × 118·ω: 512 lines, more than 64 (on 128
    the fixed point did not settle at 40 m): 'no_periodic_state', whose advice is the passage,
    and the log says why, before anything is allocated."""
    case = long_imperfection(100.0)
    assert periodic_grid.finest_lines(case) > periodic_grid.MAX_LINES
    with caplog.at_level("INFO", logger=REASON_LOGGER):
        found = row(case)
    assert found["status"] == "no_periodic_state"
    assert "512 material lines" in caplog.text and "time_domain" in caplog.text


def test_a_singular_harmonic_system_is_a_status_with_its_pivot_never_a_nan(monkeypatch):
    """The periodic state factors its harmonic systems without pivoting; a zero pivot (a
    harmonic at a resonance of the discrete track) divided through to NaN numbers.  With one
    pivot zeroed the row is 'resonant', its smallest_pivot 0, no numbers; unpatched, the
    Fig. 2 peak's smallest relative pivot is 1.1e-3, far above the 1e-10 limit."""
    import longtrack.solvers.periodic_track as periodic_track

    case = fig2_peak_case()
    plain = row(case)
    assert plain["status"] == "ok"
    assert plain["smallest_pivot"] == pytest.approx(1.1e-3, rel=0.05)
    factor = periodic_track._factor

    def singular(lower, diagonal, upper):
        ratio, pivot = factor(lower, diagonal, upper)
        pivot[1, pivot.shape[1] // 2] = 0.0
        return ratio, pivot

    monkeypatch.setattr(periodic_track, "_factor", singular)
    refused = row(case)
    assert refused["status"] == "resonant" and refused["smallest_pivot"] == 0.0
    assert np.isnan(refused["u_total_max"]) and np.isnan(refused["N_total_max"])


def test_the_fixed_point_iterations_are_a_column():
    """fixed_point_iterations is the most iterations any fixed point of the row took: the two
    steady states of the constant part and the periodic state's two finest levels (solved
    here on their own)."""
    case = fig2_peak_case()
    unloaded, loaded = resistances(case)
    load = LOADS["uniform"].build(185.0, None)
    _, fine, coarser = periodic_chain.solve_periodic(case, load, unloaded, loaded, 64)
    steady = [bilinear_steady_state(
        axial_stiffness=float(case.axial_stiffness[0]), mass=float(case.mass_per_length[0]),
        speed=float(case.speed[0]), damping=float(case.foundation_damping[0]),
        loaded_damping=float(case.loaded_damping[0]), half_length=92.5,
        load=float(case.theta0[0]), unloaded=unloaded, loaded=loaded, step=step)
        for step in (0.25, 0.5)]
    expected = max(fine.iterations, *(s.iterations for s in (*coarser, *steady)))
    assert row(case)["fixed_point_iterations"] == expected
    assert 1 < expected < 500


def test_a_fixed_point_that_diverges_is_reached_by_continuation_in_the_varying_load(
        monkeypatch):
    """#31: the Fig. 2 peak with c = 3000 N·s/m² (L_s = 1.08 m, k = 6 MN/m², 60 km/h) was
    'no_periodic_state': its fixed point on the slip diverged at the first level.  Stepping
    Δθ through 1/4, 1/2, 3/4 of itself, each from the last (or, since, by Newton's method where
    the mixing stalls: its first level alone is then 'ok'), the row is 'ok' and meets the
    tester's independent settled passage (43.04 mm, creep 41.04 mm, its last 1000 m unchanged
    to 1e-5) within its own estimates (8.2 %, 6.5 %), and within 1 % (measured +0.81 %,
    +0.85 % on the grid reaching 200 m either side; −0.24 %, −0.26 % on the chain's 50 m: the
    margins' share, 1.1 %, is in the estimate)."""
    case = ballast_case(length=1.08, stiffness=6e6, loaded=6e6, damping=3000.0)
    found = row(case)
    assert found["status"] == "ok"
    for name, estimate, passage in (("u_total_max", "error_estimate", 43.04e-3),
                                    ("residual_creep", "creep_error_estimate", 41.04e-3)):
        assert abs(found[name] / passage - 1) <= found[estimate], name
        assert found[name] == pytest.approx(passage, rel=stated(1e-2)), name
    solve = periodic.periodic_state
    unloaded, loaded = resistances(case)
    load = LOADS["uniform"].build(185.0, None)
    first = periodic.PeriodicResolution(4, 4, substeps=4)
    assert solve(case, load, unloaded, loaded, first).status == "ok"  # by Newton's method
    monkeypatch.setattr(fixed_point, "NEWTON_EVALUATIONS", 0)  # the mixing alone, no continuation
    assert solve(case, load, unloaded, loaded, first).status == "not_converged"


def test_the_answer_is_within_its_estimate_of_every_margin():
    """#31: at the Fig. 2 peak the rear margin alone moved max|u| by 0.5 % (50 → 200 m) and no
    estimate saw it.  The answer is now the finest level on a grid reaching 4 times as far
    (its change from the chain's grid a column, margin_change, and in the estimates): the
    first margins 100 and 400 m give answers within the row's own estimates (measured: the
    spread of 50–400 m is 1.0 %, the estimate 1.8 %)."""
    case = fig2_peak_case()
    found = row(case)
    assert found["status"] == "ok" and found["margin_change"] > 1e-3
    unloaded, loaded = resistances(case)
    load = LOADS["uniform"].build(185.0, None)
    for margin in (100.0, 400.0):
        _, other, _ = periodic_chain.solve_periodic(case, load, unloaded, loaded, 64, margin=margin)
        for name, estimate in (("u_total_max", "error_estimate"),
                               ("N_total_max", "force_error_estimate"),
                               ("residual_creep", "creep_error_estimate")):
            reference = getattr(other, name)
            assert abs(found[name] / reference - 1) <= found[estimate], (margin, name)
