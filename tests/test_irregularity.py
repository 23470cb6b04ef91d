"""Random vertical irregularity: spectra and their conventions, the RMS response through the
phased transfer function, and a Monte Carlo check of it."""

import math

import numpy as np
import pytest
from accuracy import stated
from scipy import integrate

from longtrack.core.cases import Cases
from longtrack.core.model import PAPER_TRACK, PAPER_TRAIN, varying_load_amplitude
from longtrack.irregularity.rms import (
    rms_response,
    rms_responses,
    superposed_response,
    synthesise_profile,
    transfer,
)
from longtrack.irregularity.spectra import (
    BANDS,
    SPECTRA,
    Band,
    band,
    per_cycle_per_metre,
    two_sided,
)
from longtrack.loads.axles import AxleLoads, emu250_axle_positions
from longtrack.loads.models import LOADS
from longtrack.loads.phased import PhasedLoad
from longtrack.solvers.closed import summarise_closed

#: Δθ per metre of profile amplitude, the paper's law (eq. 3): μ_v·2·k_c.
PER_PROFILE = float(varying_load_amplitude(0.2, 1.0, 1.2e9))
SHORT = (0.3, 3.0)


def _case(speed_kmh=60.0, damping=9033.0):
    track = PAPER_TRACK.__class__(PAPER_TRACK.youngs_modulus, PAPER_TRACK.rail_area,
                                  PAPER_TRACK.mass_per_length, PAPER_TRACK.foundation_stiffness,
                                  damping)
    return Cases.from_model(track, PAPER_TRAIN, speed_kmh / 3.6)


@pytest.mark.parametrize("name", list(SPECTRA))
@pytest.mark.parametrize("band_name", ["D1", "D2", "short", "1-2 mm", "1-3 mm", "1 mm-300 m"])
def test_variance_closed_form_equals_quadrature(name, band_name):
    """The spectrum's variance over a band: its closed form against adaptive quadrature of the
    density (two independent ways), to 1e-14 (measured 1.3e-15), millimetre wavelengths
    included (where the partial fractions' primitives cancelled to 4e-4)."""
    spectrum = SPECTRA[name]
    given = {"1-2 mm": (1e-3, 2e-3), "1-3 mm": (1e-3, 3e-3), "1 mm-300 m": (1e-3, 300.0)}
    lower, upper = (Band(*given[band_name]) if band_name in given
                    else band(band_name, SHORT)).wavenumbers
    numeric, error = integrate.quad(spectrum.density, lower, upper, epsabs=0, epsrel=1e-13,
                                    limit=400, points=[spectrum.cutoff])
    assert spectrum.variance(lower, upper) == pytest.approx(numeric, rel=stated(1e-14), abs=0)


def test_german_total_variance_by_hand():
    """∫₀^∞ A_v Ω_c²/((Ω²+Ω_r²)(Ω²+Ω_c²)) dΩ = π A_v Ω_c / (2 Ω_r (Ω_c + Ω_r)), derived by hand
    from the partial fractions and ∫₀^∞ dΩ/(Ω²+a²) = π/(2a)."""
    spectrum = SPECTRA["german_low"]
    expected = math.pi * 4.032e-7 * 0.8246 / (2 * 0.0206 * (0.8246 + 0.0206))
    assert spectrum.variance(0.0, 1e12) == pytest.approx(expected, rel=1e-9)


def test_fra_units_and_value_by_hand():
    """FRA class 6 at Ω = Ω_c: k·A_v·Ω_c²/(Ω_c²·2Ω_c²) = 0.25·0.0339e-4 m²·rad/m/(2·0.8245²)."""
    value = float(SPECTRA["fra_6"].density(0.8245))
    assert value == pytest.approx(0.25 * 0.0339e-4 / (2 * 0.8245**2), rel=1e-12)
    # Classes ordered from the worst track (1) to the best (6).
    at = [float(SPECTRA[f"fra_{i}"].density(1.0)) for i in range(1, 7)]
    assert at == sorted(at, reverse=True)


@pytest.mark.parametrize("name", ["german_high", "fra_4"])
def test_conventions_give_the_same_variance(name):
    """Per cycle/m over f = Ω/2π, and two-sided over ±Ω: the same variance as one-sided rad/m;
    the rad/m formula read with f in cycle/m (a common slip) does not."""
    spectrum = SPECTRA[name]
    lower, upper = BANDS["D1"].wavenumbers
    expected = spectrum.variance(lower, upper)
    per_cycle, _ = integrate.quad(lambda f: per_cycle_per_metre(spectrum, f),
                                  lower / (2 * np.pi), upper / (2 * np.pi), epsrel=1e-12)
    both_sides = 2 * integrate.quad(lambda w: two_sided(spectrum, -w), lower, upper,
                                    epsrel=1e-12)[0]
    assert per_cycle == pytest.approx(expected, rel=stated(3e-10), abs=0)  # measured 9.5e-11
    assert both_sides == pytest.approx(expected, rel=stated(3e-10), abs=0)
    slip, _ = integrate.quad(spectrum.density, lower / (2 * np.pi), upper / (2 * np.pi))
    assert abs(slip / expected - 1) > 1.0


def test_bands():
    assert BANDS["D1"].wavenumbers == pytest.approx((2 * np.pi / 25, 2 * np.pi / 3))
    assert BANDS["D2"].wavenumbers == pytest.approx((2 * np.pi / 70, 2 * np.pi / 25))
    assert band("short", (0.5, 2.0)).wavenumbers == pytest.approx((np.pi, 4 * np.pi))
    with pytest.raises(ValueError, match="shortest < longest"):
        Band(3.0, 1.0)


def test_transfer_is_the_phased_closed_form():
    """|H| at one wavenumber, maximised over the train, equals the closed form's max|U| of the
    axles_phased case with L_s = 2π/Ω and Δθ = μ_v·2·k_c·(1 m) (a cosine of unit amplitude);
    the grid holds the axles, where the maximum sits."""
    load = PhasedLoad(AxleLoads(tuple(emu250_axle_positions(185.0))))
    wavelength = 7.0
    case = _case()
    xi = np.sort(np.concatenate([np.linspace(-92.5, 92.5, 40001), load.axle_positions]))
    value, _ = transfer(case, load, [2 * np.pi / wavelength], xi, PER_PROFILE)
    single = Cases.from_model(PAPER_TRACK, PAPER_TRAIN, case.speed,
                              omega=2 * np.pi * case.speed / wavelength, dtheta=PER_PROFILE)
    single = Cases(**{**{f: getattr(single, f) for f in single.__dataclass_fields__},
                      "imperfection_wavenumber": 2 * np.pi / wavelength})
    expected = summarise_closed(single, load)["u_dyn_amp_max"][0]
    assert np.max(np.abs(value)) == pytest.approx(expected, rel=1e-6)


def _wheels_by_hand(case, positions, wavenumbers, xi):
    """H_Ω(ξ) [m/m] without the transfer function under test: each wheel j a point load
    F = μ_v·2·k_c·(2 l_t/N) per metre of profile amplitude, varying like e^{i(ωt + Ωξ_j)},
    ω = Ωv, superposed.  One such load at ξ = 0 in the moving frame, u = U(ξ)e^{iωt}, gives
    (mv² − EA)U″ − v(c + 2imω)U′ + (k + icω − mω²)U = F δ(ξ) (eq. 11 with ξ = x − vt), so
    U = A e^{λ₋ξ} ahead (Re λ₋ < 0), A e^{λ₊ξ} behind (Re λ₊ > 0), and the jump of U′ at the
    load gives A = F/((mv² − EA)(λ₋ − λ₊)).  Derived by hand; roots by numpy."""
    ea, m, k, c, v = (float(getattr(case, name)[0]) for name in (
        "axial_stiffness", "mass_per_length", "foundation_stiffness", "foundation_damping",
        "speed"))
    force = PER_PROFILE * 2 * float(case.half_length[0]) / len(positions)
    response = np.zeros((len(wavenumbers), np.size(xi)), dtype=complex)
    for row, wavenumber in enumerate(wavenumbers):
        omega = wavenumber * v
        a = m * v**2 - ea
        roots = np.roots([a, -v * (c + 2j * m * omega), k + 1j * c * omega - m * omega**2])
        ahead, behind = sorted(roots, key=lambda r: r.real)
        amplitude = force / (a * (ahead - behind))
        for position in positions:
            distance = np.asarray(xi) - position
            shape = np.where(distance >= 0, np.exp(ahead * np.maximum(distance, 0)),
                             np.exp(behind * np.minimum(distance, 0)))
            response[row] += amplitude * np.exp(1j * wavenumber * position) * shape
    return response


def test_the_hand_derived_wheels_are_the_transfer_function():
    """The wheel-by-wheel response by hand equals the phased transfer function at wavelengths
    across D1 (to round-off, 2e-15 of its size; measured 4.4e-16), so the Monte Carlo below
    checks the integral against an independent response."""
    positions = emu250_axle_positions(185.0)
    load = PhasedLoad(AxleLoads(tuple(positions)))
    wavenumbers = 2 * np.pi / np.array([3.0, 7.0, 24.0])
    xi = np.linspace(-92.5, 92.5, 37)
    by_hand = _wheels_by_hand(_case(), positions, wavenumbers, xi)
    value, _ = transfer(_case(), load, wavenumbers, xi, PER_PROFILE)
    assert np.max(np.abs(value - by_hand)) <= stated(2e-15) * np.max(np.abs(by_hand))


def test_monte_carlo_matches_the_integral():
    """Profiles synthesised from the spectrum with random phases (seeded), the response to each
    by superposing the wheels' hand-derived responses (not the transfer function the integral
    uses): the sample variance of u at the point of the largest RMS matches ∫ S |H|² dΩ within
    4 standard errors of a sample variance (var(u²) ≤ 2σ⁴ for a random-phase sum, so
    SE ≤ σ²·√(2/M)) plus the midpoint rule's discretisation error (measured: the same sum
    without sampling)."""
    positions = emu250_axle_positions(185.0)
    load = LOADS["axles_phased"].build(185.0, None)
    spectrum, wavelengths = SPECTRA["german_high"], BANDS["D1"]
    case = _case()
    result = rms_response(case, load, [spectrum], wavelengths, PER_PROFILE, tolerance=1e-4)
    assert result.status == "ok"
    sigma2 = result.u_rms_max[0] ** 2
    wavenumbers, amplitudes = synthesise_profile(spectrum, wavelengths, 1500)
    values = _wheels_by_hand(case, positions, wavenumbers, [result.xi_u_rms_max[0]])[:, 0]
    discrete = float(np.sum(amplitudes**2 / 2 * np.abs(values) ** 2))
    discretisation = abs(discrete / sigma2 - 1)
    assert discretisation < 2e-3
    rng = np.random.default_rng(20261214)
    realisations = 16000
    samples = np.concatenate([
        superposed_response(values, amplitudes, rng.uniform(0, 2 * np.pi, (2000, 1500)))
        for _ in range(realisations // 2000)])
    profile = superposed_response(np.ones(1500), amplitudes,
                                  rng.uniform(0, 2 * np.pi, (4000, 1500)))
    standard_error = math.sqrt(2 / realisations)
    deviation = abs(np.mean(samples**2) / sigma2 - 1)
    assert deviation <= 4 * standard_error + discretisation  # the statistical bound, 4.5 %
    assert deviation <= stated(3e-3)  # these seeded realisations: measured 2.76e-3 (0.25 SE)
    # The synthesised profile itself has the spectrum's variance (same bound, fewer samples).
    expected = spectrum.variance(*wavelengths.wavenumbers)
    assert abs(np.mean(profile**2) / expected - 1) <= 4 * math.sqrt(2 / 4000) + 2e-3


def test_quadrature_and_search_estimates_are_honest():
    """The estimates the RMS reports bound the true error: at tolerances 1e-2 and 1e-3 the
    maxima of u and N agree with a 1e-6 reference within the reported estimates."""
    load = LOADS["axles_phased"].build(185.0, None)
    spectra = [SPECTRA["german_low"], SPECTRA["fra_5"]]
    case = _case(60.0)
    tight = rms_response(case, load, spectra, band("short", SHORT), PER_PROFILE,
                         tolerance=1e-6)
    assert tight.status == "ok"
    for tolerance in (1e-2, 1e-3):
        loose = rms_response(case, load, spectra, band("short", SHORT), PER_PROFILE,
                             tolerance=tolerance)
        assert loose.status == "ok" and loose.nodes < tight.nodes
        estimate = loose.quadrature_error_estimate + loose.search_error_estimate
        assert np.all(estimate <= tolerance)
        assert np.all(np.abs(loose.u_rms_max / tight.u_rms_max - 1) <= estimate)
        assert np.all(np.abs(loose.N_rms_max / tight.N_rms_max - 1) <= estimate)
    # One quadrature serves every spectrum: the RMS scales with √A_v between German spectra.
    both = rms_response(case, load, [SPECTRA["german_low"], SPECTRA["german_high"]],
                        band("short", SHORT), PER_PROFILE, tolerance=1e-5)
    assert both.u_rms_max[1] / both.u_rms_max[0] == pytest.approx(
        math.sqrt(1.080e-6 / 4.032e-7), rel=1e-12)


def test_laws_on_one_quadrature_give_each_the_answer_it_has_alone():
    """rms_responses (the RMS table's laws of one case, their transfer function computed once):
    each law's maxima and where are those of the law alone to rounding (10⁻¹² relative), its
    estimates (relative changes themselves) to 10⁻¹³, its nodes and status the same, also
    where the laws settle at different doublings (a law rising with ω needs more wavenumbers
    than the constant one)."""
    load = LOADS["axles_phased"].build(185.0, None)
    spectra = [SPECTRA["german_low"], SPECTRA["fra_5"]]
    case, wavelengths = _case(60.0), band("short", SHORT)

    def rising(omega):
        return PER_PROFILE * (1 + (omega / 40.0) ** 2)

    laws = [PER_PROFILE, rising]
    together = rms_responses(case, load, spectra, wavelengths, laws, tolerance=1e-4)
    alone = [rms_response(case, load, spectra, wavelengths, law, tolerance=1e-4)
             for law in laws]
    assert together[0].nodes != together[1].nodes
    for shared, single in zip(together, alone, strict=True):
        assert (shared.status, shared.nodes) == (single.status, single.nodes) == (
            "ok", single.nodes)
        for name in ("u_rms_max", "xi_u_rms_max", "N_rms_max", "xi_N_rms_max"):
            np.testing.assert_allclose(getattr(shared, name), getattr(single, name), rtol=1e-12)
        for name in ("quadrature_error_estimate", "search_error_estimate"):
            np.testing.assert_allclose(getattr(shared, name), getattr(single, name), rtol=0,
                                       atol=1e-13)


def test_distributed_phased_is_quasi_static_deep_inside():
    """Deep inside a long, well-damped train the distributed phased load stands still in the
    fixed frame: var u(0) → ∫ S (μ_v 2 k_c /(k + EA Ω²))² dΩ (hand-derived limit)."""
    load = LOADS["distributed_phased"].build(4000.0, None)
    spectrum, wavelengths = SPECTRA["german_low"], BANDS["D1"]
    base = _case(120.0, damping=75000.0)
    case = Cases(**{**{f: getattr(base, f) for f in base.__dataclass_fields__},
                    "half_length": 2000.0})
    k, ea = PAPER_TRACK.foundation_stiffness, PAPER_TRACK.axial_stiffness
    nodes, weights = np.polynomial.legendre.leggauss(200)
    lower, upper = wavelengths.wavenumbers
    omega = 0.5 * (lower + upper) + 0.5 * (upper - lower) * nodes
    weights = 0.5 * (upper - lower) * weights
    values, _ = transfer(case, load, omega, [0.0], PER_PROFILE)
    var_transfer = np.sum(weights * spectrum.density(omega) * np.abs(values[:, 0]) ** 2)
    expected, _ = integrate.quad(
        lambda w: spectrum.density(w) * (PER_PROFILE / (k + ea * w**2)) ** 2, lower, upper,
        epsrel=1e-12)
    assert var_transfer == pytest.approx(expected, rel=1e-6)


def test_refusals_and_statuses():
    spectra = [SPECTRA["german_low"]]
    with pytest.raises(ValueError, match="own phase"):
        rms_response(_case(), LOADS["axles"].build(185.0, None), spectra, BANDS["D1"],
                     PER_PROFILE)
    with pytest.raises(ValueError, match="speed must be > 0"):
        rms_response(_case(0.0), LOADS["axles_phased"].build(185.0, None), spectra,
                     BANDS["D1"], PER_PROFILE)
    supercritical = _case(2300 * 3.6)
    result = rms_response(supercritical, LOADS["axles_phased"].build(185.0, None), spectra,
                          BANDS["D1"], PER_PROFILE)
    assert result.status == "supercritical" and np.isnan(result.u_rms_max[0])
    assert result.profile_rms[0] == pytest.approx(
        math.sqrt(SPECTRA["german_low"].variance(*BANDS["D1"].wavenumbers)))


def test_the_rms_work_is_bounded_before_each_doubling(monkeypatch):
    """The quadrature's terms (wavenumbers × ξ points × axles, summed over its doublings) are
    counted before each doubling: past the cap the case is 'unresolved' with the nodes it had,
    where a millimetre band inside the node and grid caps ran for 11 minutes.  The same case
    under the real cap is 'ok' (the cap leaves ordinary bands alone)."""
    import longtrack.irregularity.rms as rms

    load = LOADS["axles_phased"].build(185.0, None)
    spectra = [SPECTRA["german_low"]]
    ordinary = rms_response(_case(), load, spectra, BANDS["D1"], PER_PROFILE)
    assert ordinary.status == "ok"
    monkeypatch.setattr(rms, "MAX_TERMS", ordinary.nodes * 10_000)
    capped = rms_response(_case(), load, spectra, BANDS["D1"], PER_PROFILE)
    assert capped.status == "unresolved" and 0 < capped.nodes < ordinary.nodes
    assert np.isnan(capped.u_rms_max[0])


@pytest.mark.parametrize("law", ["contact_spring", "wheel_track"])
def test_longtrack_rms_prints_the_irregularity_tables_row(law, capsys):
    """One RMS row function (studies.irregularity.rms_rows) for the table and the command: the
    default config's row at 120 km/h, short band, FRA class 5, and ``longtrack rms`` with the
    same inputs agree in every number to rounding (10⁻¹²: the command reaches its case's SI
    inputs by its own conversions, a few ulps apart)."""
    import json
    from pathlib import Path

    import yaml

    from longtrack.cli import main
    from longtrack.studies.irregularity import irregularity_settings, rms_table
    from longtrack.studies.kinds import prepare_config

    root = Path(__file__).resolve().parents[1]
    config = yaml.safe_load((root / "config" / "config.yaml").read_text())
    study = config["irregularity"]["rms"]
    study.update(speed_kmh=[120], band=["short"], load_law=[law])
    config["report"] = {}
    settings = irregularity_settings(prepare_config(config, root / "config" / "schema.yaml"),
                                     "rms")
    table = rms_table(settings)
    row = table[table["spectrum"] == "fra_5"].iloc[0]
    band_m = settings["short_wave_band_m"]
    code = main(["rms", "--speed-kmh", "120", "--k", repr(float(row["k"])),
                 "--c", repr(float(row["c"])), "--mass", repr(float(row["m"])),
                 "--spectrum", "fra_5", "--band", "short",
                 f"--short-wave-band={band_m[0]!r},{band_m[1]!r}", "--load", "axles_phased",
                 "--load-law", law, "--json"])
    printed = json.loads(capsys.readouterr().out)
    assert code == 0 and printed["status"] == row["status"] == "ok"
    # An error estimate is a difference of two nearly equal sums: to rounding of itself.
    for name, key, rel in (("u_rms_max", "u_rms_max_m", 1e-12), ("N_rms_max", "N_rms_max_N", 1e-12),
                           ("xi_u_rms_max", "xi_u_rms_max_m", 1e-12),
                           ("profile_rms", "profile_rms_m", 1e-12),
                           ("axle_force_rms", "axle_force_rms_N", 1e-12),
                           ("load_per_profile", "load_per_profile_N_m2", 1e-12),
                           ("quadrature_error_estimate", "quadrature_error_estimate", 1e-6)):
        if math.isnan(row[name]):  # unknown: null in the strict JSON
            assert printed[key] is None, name
        else:
            assert printed[key] == pytest.approx(float(row[name]), rel=rel, abs=0), name
