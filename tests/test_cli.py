"""The command line: defaults, JSON keys, errors naming the option."""

import json
import subprocess
import sys
from dataclasses import replace

import numpy as np
import pytest

import longtrack as lt
from longtrack.cli import main


def test_json_output_has_si_keys_and_matches_library(capsys):
    assert main(["solve", "--speed-kmh", "200", "--Ls", "0.9", "--json"]) == 0
    result = json.loads(capsys.readouterr().out)
    expected = lt.solve(lt.PAPER_TRACK, lt.PAPER_TRAIN, 200 / 3.6,
                        lt.Imperfection(0.9, 10e-6, 1.2e9, 0.2))
    for key in ("v_cr_m_s", "omega_rad_s", "omega0_rad_s", "u_static_max_m", "u_dyn_amp_max_m",
                "u_total_max_m", "xi_at_max_m", "N_static_max_N", "N_total_max_N",
                "error_estimate", "solver"):
        assert key in result
    assert result["u_total_max_m"] == pytest.approx(expected.u_total_max, rel=1e-12)
    assert result["omega_rad_s"] == pytest.approx(2 * 3.141592653589793 * 200 / 3.6 / 0.9)


def test_human_output_is_labelled_in_engineering_units(capsys):
    assert main(["solve"]) == 0
    out = capsys.readouterr().out
    assert "km/h" in out and "mm" in out and "kN" in out


def test_dtheta_override_scales_the_varying_part(capsys):
    main(["solve", "--json"])
    base = json.loads(capsys.readouterr().out)
    main(["solve", "--json", "--dtheta", "9600"])
    doubled = json.loads(capsys.readouterr().out)
    assert doubled["u_dyn_amp_max_m"] == pytest.approx(2 * base["u_dyn_amp_max_m"], rel=1e-12)


@pytest.mark.parametrize("argv, option", [
    (["solve", "--k", "-5"], "--k"),
    (["solve", "--mass", "0"], "--mass"),
    (["solve", "--c", "nan"], "--c"),
    (["solve", "--solver", "fem"], "--solver"),
])
def test_bad_options_exit_nonzero_naming_the_option(argv, option):
    process = subprocess.run([sys.executable, "-m", "longtrack.cli", *argv],
                             capture_output=True, text=True)
    assert process.returncode != 0
    assert option in process.stderr
    assert len(process.stderr.strip().splitlines()) == 1


def test_supercritical_speed_is_a_clear_error(capsys):
    assert main(["solve", "--speed-kmh", "9000"]) == 10
    assert "critical speed" in capsys.readouterr().err


def test_critical_speed_command(capsys):
    assert main(["critical-speed"]) == 0
    out = capsys.readouterr().out
    assert "rails_and_sleepers" in out and "8003" in out and "18673" in out


def test_load_and_axle_positions_reach_the_json(capsys):
    from longtrack.loads.phased import PhasedLoad
    argv = ["solve", "--load", "axles_phased", "--axle-positions=-50,0,50", "--Ls", "1.1",
            "--json"]
    assert main(argv) == 0
    result = json.loads(capsys.readouterr().out)
    assert result["load"] == "axles_phased" and result["axle_positions_m"] == [-50, 0, 50]
    expected = lt.solve(lt.PAPER_TRACK, lt.PAPER_TRAIN, 60 / 3.6,
                        lt.Imperfection(1.1, 10e-6, 1.2e9, 0.2),
                        load=PhasedLoad(lt.AxleLoads((-50.0, 0.0, 50.0))))
    assert result["u_dyn_amp_max_m"] == pytest.approx(expected.u_dyn_amp_max, rel=1e-12)
    assert main(["solve", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["axle_positions_m"] is None


@pytest.mark.parametrize("argv, words", [
    (["solve", "--load", "distributed_phased", "--axle-positions", "1,2"], "axle load"),
    (["solve", "--load", "axles_phased", "--solver", "paper"], "in phase"),
    (["solve", "--load", "axles", "--axle-positions", "1,200"], "outside the train"),
])
def test_load_options_that_do_not_fit_are_errors(argv, words, capsys):
    assert main(argv) == 2
    assert words in capsys.readouterr().err


def test_rms_json_matches_the_library(capsys):
    """`longtrack rms` for one spectrum case: the library's numbers under SI keys, the stated
    peak the factor times the RMS, Δθ per metre of profile from μ_v and k_c."""
    from longtrack.irregularity.rms import rms_response
    from longtrack.irregularity.spectra import SPECTRA, band
    assert main(["rms", "--speed-kmh", "160", "--spectrum", "fra_5", "--band", "short",
                 "--short-wave-band", "0.5,2", "--c", "30000", "--mu-v", "0.1",
                 "--peak-factor", "2.5", "--json"]) == 0
    result = json.loads(capsys.readouterr().out)
    track = lt.Track(2.1e11, 2 * 7687e-6, 653.3, 6e6, 30000.0)
    case = lt.Cases.from_model(track, lt.PAPER_TRAIN, 160 / 3.6)
    expected = rms_response(case, lt.LOADS["axles_phased"].build(185.0, None),
                            [SPECTRA["fra_5"]], band("short", (0.5, 2.0)), 0.1 * 2 * 1.2e9)
    assert result["status"] == "ok" and result["band_m"] == [0.5, 2.0]
    assert result["load_per_profile_N_m2"] == pytest.approx(2.4e8)
    assert result["u_rms_max_m"] == pytest.approx(expected.u_rms_max[0], rel=1e-12)
    assert result["N_peak_N"] == pytest.approx(2.5 * expected.N_rms_max[0], rel=1e-12)
    assert result["profile_rms_m"] == pytest.approx(expected.profile_rms[0], rel=1e-12)


@pytest.mark.parametrize("argv, message", [
    (["rms", "--speed-kmh", "0"], "--speed-kmh: must be a finite number > 0"),
    (["rms", "--spectrum", "iso"], "invalid choice: 'iso'"),
    (["rms", "--load", "uniform"], "invalid choice: 'uniform'"),
    (["rms", "--band", "short", "--short-wave-band", "2,1"], "0.001 m ≤ shortest < longest"),
    (["rms", "--band", "short", "--short-wave-band=1e-300,1"], "0.001 m ≤ shortest < longest"),
    (["rms", "--tol", "0.5"], "--tol must lie in (0, 0.1)"),
    (["solve", "--solver", "spectral", "--tol", "0.5"],
     "argument --tol: tolerance must be a number in (0, 0.1), got 0.5"),
    # #31: a flag the solver does not take is refused, not dropped (the closed form has no
    # tolerance: it took --tol and ignored it)
    (["solve", "--tol", "1e-5"], "--tol goes with the spectral solver; the closed solver takes "
                                 "none of"),
    (["rms", "--load", "distributed_phased", "--axle-positions", "1,2"],
     "--axle-positions goes with --load axles or axles_phased, not distributed_phased"),
])
def test_rms_errors_name_the_option(argv, message, capsys):
    try:
        code = main(argv)
    except SystemExit as exit:  # argparse's own errors
        code = exit.code
    assert code == 2
    assert message in capsys.readouterr().err


@pytest.mark.parametrize("argv", [["--Ls", "1e-9"], ["--c", "1e12"]])
def test_an_unresolved_case_is_an_error_naming_its_status(argv, capsys):
    """A case the closed form cannot resolve within its caps comes back as its status, through
    the library (CaseStatusError with .status) and the command line (exit 16, one line)."""
    assert main(["solve", *argv]) == 16
    error = capsys.readouterr().err
    assert "unresolved" in error and "Traceback" not in error and len(error.splitlines()) == 1
    flag, value = argv
    track, imperfection = lt.PAPER_TRACK, lt.PAPER_IMPERFECTION
    if flag == "--Ls":
        imperfection = replace(imperfection, length=float(value))
    else:
        track = replace(track, foundation_damping=float(value))
    cases = lt.Cases.from_model(track, lt.PAPER_TRAIN, 60 / 3.6, imperfection)
    with pytest.raises(lt.CaseStatusError) as caught:
        lt.solve_case(cases)
    assert caught.value.status == "unresolved"


def _strict_json(text: str) -> dict:
    """Parse JSON as a strict parser would: NaN and Infinity are errors."""
    def refuse(constant):
        raise ValueError(f"not JSON: {constant}")
    return json.loads(text, parse_constant=refuse)


#: Inputs that give each status for real, through the solvers.
REAL_STATUSES = [
    (["--speed-kmh", "9000"], "supercritical"),
    (["--solver", "spectral", "--c", "0", "--speed-kmh", "4500"], "no_decay"),
    (["--solver", "spectral", "--paper-mode", "--train-length", "800"], "period_too_short"),
    (["--solver", "spectral", "--tol", "1e-12"], "tolerance_not_met"),
    (["--solver", "spectral", "--paper-mode", "--c", "100"], "error_above_bound"),
    (["--Ls", "1e-9"], "unresolved"),
    (["--foundation", "bilinear", "--speed-kmh", "0"], "at_rest"),
]


@pytest.mark.parametrize("argv, status", REAL_STATUSES, ids=[s for _, s in REAL_STATUSES])
def test_each_status_reaches_the_command_line_as_its_status(argv, status, capsys, monkeypatch):
    """A case without an answer: exit code of its status, one line naming the status and what
    to change; with --json one strict JSON object with the status and null numbers.  (The
    spectral solver's cap of modes is lowered to 2¹² for tolerance_not_met: the same path,
    without its 35 s of FFTs at 2¹⁷.)"""
    from longtrack.core.statuses import STATUS_ADVICE, STATUS_EXIT_CODES
    from longtrack.solvers import series

    if status == "tolerance_not_met":
        monkeypatch.setattr(series, "MAX_MODES", 2**12)
    assert main(["solve", *argv]) == STATUS_EXIT_CODES[status]
    captured = capsys.readouterr()
    error = captured.err.strip()
    assert len(error.splitlines()) == 1 and f"(status '{status}')" in error
    assert "give" in error or "use" in error  # what to change
    assert STATUS_ADVICE[status]
    assert main(["solve", *argv, "--json"]) == STATUS_EXIT_CODES[status]
    out = _strict_json(capsys.readouterr().out)
    assert out["status"] == status and out["u_total_max_m"] is None
    assert out["N_total_max_N"] is None


def test_no_periodic_state_says_which_of_its_causes_and_its_numbers(capsys):
    """#31: the line for 'no_periodic_state' listed its three possible causes; it now quotes
    the one the solver found, with its numbers (an imperfection of 100 m needs 512 material
    lines, more than the 64 the state may hold: refused before anything is allocated), then
    what to change."""
    from longtrack.core.statuses import STATUS_ADVICE, STATUS_EXIT_CODES

    argv = ["solve", "--foundation", "bilinear", "--k", "1e7", "--dtheta", "20000",
            "--Ls", "100"]
    assert main(argv) == STATUS_EXIT_CODES["no_periodic_state"]
    [line] = capsys.readouterr().err.strip().splitlines()
    assert "(status 'no_periodic_state'): the imperfection is too long" in line
    assert "512 material lines" in line and "ratcheting" not in line
    assert line.endswith(STATUS_ADVICE["no_periodic_state"])


def test_every_status_has_an_exit_code_of_its_own():
    from longtrack.core.statuses import STATUS_EXIT_CODES, STATUSES
    assert set(STATUS_EXIT_CODES) == set(STATUSES)
    codes = list(STATUS_EXIT_CODES.values())
    assert STATUS_EXIT_CODES["ok"] == 0 and len(set(codes)) == len(codes)
    assert not {1, 2} & set(codes)  # 2: input refused; 1: an unexpected failure


@pytest.mark.parametrize("status", ["resonant", "not_periodic", "error_above_tolerance",
                                    "supercritical"])
def test_statuses_no_input_here_reaches_still_reach_the_command_line(status, monkeypatch,
                                                                      capsys):
    """The statuses the real inputs above do not give (an exact resonance, a passage that keeps
    changing, an RMS search that does not settle) go through the same path: the command's
    solver call is made to return them."""
    import longtrack.cli.solve as cli
    from longtrack.core.statuses import STATUS_EXIT_CODES, CaseStatusError

    def no_answer(*args, **kwargs):
        raise CaseStatusError(status)

    def nonlinear(cases, solver, load, options):
        return {**{name: np.full(1, np.nan) for name in lt.SUMMARY_FIELDS},
                **{name: np.full(1, np.nan) for name in lt.SOLVERS["nonlinear"].estimates},
                "status": np.array([status], dtype=object), "omega0": cases.cutoff_frequency,
                "v_cr": cases.critical_speed}

    monkeypatch.setattr(cli, "solve_case", no_answer)
    monkeypatch.setattr(cli, "summarise_cases", nonlinear)
    for argv in (["solve"], ["solve", "--foundation", "bilinear"]):
        assert main([*argv, "--json"]) == STATUS_EXIT_CODES[status]
        out = _strict_json(capsys.readouterr().out)
        assert out["status"] == status and out["u_total_max_m"] is None
        assert out.get("beyond_elastic_limit") is None
        assert main(argv) == STATUS_EXIT_CODES[status]
        assert f"(status '{status}')" in capsys.readouterr().err


def test_the_command_line_refuses_a_travel_a_study_refuses(capsys):
    """A passage shorter than the train plus the 300 m where the creep is read came back 'ok'
    (and 56 % low) on the command line while a study refused it; the same rule refuses both."""
    assert main(["solve", "--foundation", "bilinear", "--nonlinear-method", "time_domain",
                 "--travel", "100"]) == 2
    error = capsys.readouterr().err
    assert ("--travel 100 m must be more than the train's length + 300 m = 485 m"
            in error) and len(error.splitlines()) == 1


def test_a_closed_form_solve_loads_neither_numba_scipy_nor_pandas():
    """One closed-form case from the command line pays only for what it uses: the nonlinear
    solver's marches (Numba), SciPy and pandas are not imported (they cost a second of CPU)."""
    script = ("import sys, io, contextlib; from longtrack.cli import main\n"
              "with contextlib.redirect_stdout(io.StringIO()):\n"
              "    code = main(['solve', '--solver', 'closed', '--json'])\n"
              "print(code, *sorted({name.split('.')[0] for name in sys.modules} & "
              "{'numba', 'scipy', 'pandas', 'pyarrow', 'llvmlite'}))")
    done = subprocess.run([sys.executable, "-c", script], check=True, capture_output=True,
                          text=True)
    assert done.stdout.split() == ["0"]


@pytest.mark.parametrize("argv, named", [
    (["--foundation", "bilinear", "--travel", "120"], "--travel goes with --nonlinear-method "
     "time_domain; the periodic method takes --phases"),
    (["--foundation", "bilinear", "--dx", "0.25"], "--dx goes with --nonlinear-method "
     "time_domain"),
    (["--foundation", "bilinear", "--nonlinear-method", "time_domain", "--phases", "32"],
     "--phases goes with --nonlinear-method periodic; the time_domain method takes --travel, "
     "--dx"),
    (["--travel", "120"], "--travel goes with the nonlinear solver (--foundation bilinear); "
     "the closed solver takes none of"),
    (["--phases", "128"], "--phases goes with the nonlinear solver"),
    (["--nonlinear-method", "time_domain"], "--nonlinear-method goes with the nonlinear solver"),
])
def test_a_flag_the_chosen_method_does_not_take_is_refused_naming_what_it_takes(
        argv, named, capsys):
    """#31: `--foundation bilinear --travel 120` ran the periodic state and printed ok with
    travel_m null; --phases, --travel and --nonlinear-method without the bilinear track exit 0."""
    assert main(["solve", *argv]) == 2
    error = capsys.readouterr().err
    assert named in error and len(error.strip().splitlines()) == 1


@pytest.mark.parametrize("argv, named", [
    (["--travel", "1e308"], "travel must lie in [0, 5000] m, got 1e+308"),
    (["--dx", "1e-320"], "grid_spacing must lie in [0.05, 5] m"),
    (["--dx", "0.01"], "grid_spacing must lie in [0.05, 5] m"),
])
def test_a_passage_out_of_every_range_is_refused_in_one_line(argv, named, capsys):
    """#31: --travel 1e308 overflowed the passage's step count (a traceback, exit 1); the
    flag's declared bound refuses it as the command line is read, naming the flag."""
    with pytest.raises(SystemExit) as refused:
        main(["solve", "--foundation", "bilinear", "--nonlinear-method", "time_domain", *argv])
    assert refused.value.code == 2
    error = capsys.readouterr().err
    assert f"argument {argv[0]}: " in error
    assert named in error and len(error.strip().splitlines()) == 1


def test_an_ok_linear_case_says_its_status_in_json(capsys):
    """#31: every JSON has its status (the linear one had none where the bilinear one had)."""
    assert main(["solve", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["status"] == "ok"


@pytest.mark.parametrize("argv, named", [
    (["wheel-force", "--Ls", "1e-300"], "--Ls 1e-300"),
    (["wheel-force", "--speed-kmh", "1e300"], "--speed-kmh 1e300"),
    (["wheel-force", "--body-mass", "1e300"], "--body-mass 1e300"),
    (["wheel-force", "--sleeper-mass", "1e308"], "--sleeper-mass 1e308"),
    (["wheel-force", "--speed-kmh", "0", "--json"], "--speed-kmh 0"),
    (["solve", "--theta0", "1e308"], "--theta0 1e308"),
    (["solve", "--foundation", "bilinear", "--k", "1e-300"], "--k 1e-300"),
    (["solve", "--load-law", "wheel_track", "--s0", "1e308"], "--s0 1e308"),
    (["solve", "--load-law", "wheel_track", "--mu-v", "1e308", "--json"], "--mu-v 1e308"),
    (["solve", "--load-law", "wheel_track", "--Ls=1e-200"], "--Ls 1e-200"),
    (["solve", "--E", "1e308", "--json"], "--E 1e308"),
    (["rms", "--speed-kmh", "1e300"], "--speed-kmh 1e300"),
])
def test_an_input_beyond_floating_point_is_refused_in_one_line_naming_it(argv, named, capsys):
    """Inputs a tester tried that once answered with nulls, infinities or a Δθ named for
    another option, behind up to 19 RuntimeWarnings, exit 0: now one line naming the option
    as given, nothing on standard output, no warning reaching the user, exit 2."""
    import warnings

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        code = main(argv)
    printed = capsys.readouterr()
    assert code == 2 and printed.out == ""
    assert printed.err.count("\n") == 1 and named in printed.err
    assert "beyond what the model computes in floating point" in printed.err
    assert not [item for item in caught if issubclass(item.category, RuntimeWarning)]


def test_braking_beyond_floating_point_on_the_bilinear_track_is_a_status_not_a_lapack_error(
        capfd):
    """θ₀ = 10³⁰⁸ on the bilinear track overflowed into SciPy's least squares (a LAPACK line on
    the terminal and 'SVD did not converge'): now the fixed point stops at the first
    non-finite iterate, status not_converged, in one line."""
    code = main(["solve", "--foundation", "bilinear", "--theta0", "1e308"])
    printed = capfd.readouterr()
    assert code == 20 and printed.err.count("\n") == 1
    assert "status 'not_converged'" in printed.err and "DLASCL" not in printed.err


def test_a_flag_takes_the_sign_its_parameter_allows(capsys):
    """Each case parameter's flag of ``longtrack solve`` refuses exactly what its parameter
    refuses (core.parameters: its own sign or its Cases field's): −1 unless it may take any
    sign, 0 where it must be positive; the loads θ₀ and Δθ take a negative value (traction
    against braking), whose response mirrors the positive one's bit for bit."""
    from longtrack.core.parameters import PARAMETERS

    signs = {}
    for parameter in PARAMETERS.values():
        if parameter.cli_flag is None:
            continue
        refused = []
        for value in ("-1", "0"):
            try:
                code = main(["solve", parameter.cli_flag, value, "--json"])
            except SystemExit as exit:
                code = exit.code
            said = capsys.readouterr().err
            if code == 2 and f"argument {parameter.cli_flag}: must be a finite number" in said:
                refused.append(value)
        signs[parameter.column] = refused
        expected = {"any": [], "nonnegative": ["-1"], "positive": ["-1", "0"]}
        assert refused == expected[parameter.allowed_sign], parameter.column
    assert signs["theta0"] == signs["dtheta"] == [] and signs["k"] == ["-1", "0"]
    assert signs["c"] == ["-1"]

    def solved(*loads):
        assert main(["solve", "--theta0", loads[0], "--dtheta", loads[1], "--json"]) == 0
        return json.loads(capsys.readouterr().out)

    braking, traction = solved("4840", "4800"), solved("-4840", "-4800")
    for key in ("u_total_max_m", "N_total_max_N", "u_static_max_m", "xi_at_max_m"):
        assert traction[key] == braking[key], key
    assert traction["N_compression_max_N"] == braking["N_tension_max_N"]
