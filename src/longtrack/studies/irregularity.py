"""The ``irregularity:`` studies: settings from the config and the RMS table, one row per
speed × track × load × band × spectrum."""

from __future__ import annotations

import itertools
from functools import partial

import numpy as np
import pandas as pd

from longtrack.core.load_laws import DEFAULT_LOAD_LAW, LOAD_LAWS, static_axle_load
from longtrack.core.parameters import cases_from_columns, complete_columns, parameter_units
from longtrack.core.statuses import STATUS_CONTACT_LOSS
from longtrack.irregularity.rms import RMS_CASE_FIELDS, band_rms, rms_responses
from longtrack.irregularity.spectra import SPECTRA, band
from longtrack.loads.models import LOADS
from longtrack.studies.config import ConfigError, axis_values
from longtrack.studies.settings import base_settings, fill_train_axles

__all__ = ["RMS_UNITS", "IRREGULARITY_ROLES", "irregularity_settings", "rms_table", "rms_units",
           "axle_force_rms", "band_load_per_profile"]

#: Units of the columns of an RMS table that are not case parameters.
RMS_UNITS = {
    "band": "-", "band_shortest_wavelength": "m", "band_longest_wavelength": "m",
    "spectrum": "-", "load_per_profile": "N/m^2", "profile_rms": "m", "u_rms_max": "m",
    "xi_u_rms_max": "m", "N_rms_max": "N", "xi_N_rms_max": "m", "peak_factor": "-",
    "u_peak": "m", "N_peak": "N", "quadrature_error_estimate": "-",
    "search_error_estimate": "-", "axle_force_rms": "N", "axle_force_error_estimate": "-",
    "nodes": "-", "status": "-",
}


#: Role → what the report expects of the ``irregularity:`` study bound to it.
IRREGULARITY_ROLES: dict[str, str] = {
    "rms": "RMS response to the vertical-profile spectra over speed and band (one track)",
}


def rms_units(settings: dict) -> dict[str, str]:
    """Units of an RMS table's columns: the case parameters' and :data:`RMS_UNITS`."""
    return {**parameter_units(), **RMS_UNITS}


#: Case-parameter columns that an RMS case does not have (ω and κ run over the band, and the
#: varying load with them; the track is uniform).
_NOT_RMS_COLUMNS = ("Ls", "omega", "kappa", "dtheta", "contact_loss", "k_loaded", "c_loaded")


def irregularity_settings(config: dict, name: str) -> dict:
    """The settings of the ``irregularity:`` study *name* of a validated config (schema defaults
    filled in), for :func:`rms_table`, its axes expanded."""

    studies = config.get("irregularity") or {}
    if name not in studies:
        raise ConfigError(f"irregularity.{name}: no such study; known: "
                          f"{', '.join(sorted(studies)) or 'none'}")
    study = studies[name]
    loads = study["load"]
    axes = {"load": [loads] if isinstance(loads, str) else list(loads),
            "band": list(study["band"]), "mass": list(study["mass"])}
    for axis in ("speed_kmh", "k_kN_m2", "c_Ns_m2"):
        axes[axis] = axis_values(study[axis], "irregularity", name, axis).tolist()
    laws = study.get("load_law") or DEFAULT_LOAD_LAW
    axes["load_law"] = [laws] if isinstance(laws, str) else list(laws)
    positions = study.get("axle_positions_m")
    settings = {**base_settings(config, study), "axes": axes,
                "spectra": list(study.get("spectrum") or SPECTRA),
                "short_wave_band_m": list(study["short_wave_band_m"]),
                "peak_factor": float(study["peak_factor"]),
                "tolerance": float(study["tolerance"]),
                "axle_positions_m": None if positions is None else tuple(positions)}
    fill_train_axles(settings, axes["load_law"], f"irregularity.{name}")
    return settings


def rms_table(settings: dict) -> pd.DataFrame:
    """The RMS table of an ``irregularity:`` study: one row per speed × track × load × band ×
    spectrum, SI columns (:data:`RMS_UNITS` and the case parameters).

    *settings* as :func:`irregularity_settings` makes them: ``axes`` (speed_kmh,
    k_kN_m2, c_Ns_m2, mass, load, band), ``spectra``, ``short_wave_band_m``, ``peak_factor``,
    ``tolerance`` and the config's track, train, imperfection and mass variants.  The load
    laws of one track, speed and band share its quadrature (:func:`rms_rows`); the rows come
    law by law.
    """

    axes = settings["axes"]
    laws = [LOAD_LAWS[name] for name in axes["load_law"]]
    rows = []
    for load_name in axes["load"]:
        load = LOADS[load_name].build(float(settings["train"]["length_m"]),
                                      settings.get("axle_positions_m"))
        by_law: list[list[dict]] = [[] for _ in laws]
        for mass, k, c, speed_kmh, band_name in itertools.product(
                axes["mass"], axes["k_kN_m2"], axes["c_Ns_m2"], axes["speed_kmh"],
                axes["band"]):
            columns = [complete_columns({
                "speed_kmh": np.array([speed_kmh]), "k": np.array([k * 1e3]),
                "c": np.array([c]), "mass_variant": np.array([mass]),
                "load": np.array([load_name]), "load_law": np.array([law_name]),
                "Ls": np.array([1.0])}, settings) for law_name in axes["load_law"]]
            cases = [cases_from_columns(law_columns) for law_columns in columns]
            if any(not np.array_equal(getattr(case, field), getattr(cases[0], field))
                   for case in cases for field in RMS_CASE_FIELDS):
                raise ValueError(f"the load laws {', '.join(axes['load_law'])} make different "
                                 f"tracks of one RMS case: they cannot share its quadrature")
            wavelengths = band(band_name, settings["short_wave_band_m"])
            made = rms_rows(cases[0], load, laws, settings, settings["spectra"], wavelengths,
                            settings["tolerance"], settings["peak_factor"])
            for law_rows, law_made, law_columns in zip(by_law, made, columns, strict=True):
                common = {name: values[0] for name, values in law_columns.items()
                          if name not in _NOT_RMS_COLUMNS}
                law_rows += [{**common, "band": band_name, **row} for row in law_made]
        rows += [row for law_rows in by_law for row in law_rows]
    return pd.DataFrame(rows)


def rms_rows(case, load, laws, settings, spectrum_names, wavelengths, tolerance: float,
             peak_factor: float) -> list[list[dict]]:
    """The RMS response of one *case* (one speed, track and mass) under *load* over one band
    (*wavelengths*), per load law of *laws* read with *settings* and per spectrum of
    *spectrum_names*, the laws on one quadrature (:func:`~longtrack.irregularity.rms.
    rms_responses`): per law, one row per spectrum (SI units, the irregularity table's columns
    from band_shortest on; a spectrum whose axle loses contact is 'contact_loss', without
    response numbers).  The one place an RMS row is made: the study table and
    ``longtrack rms``."""
    spectra = [SPECTRA[name] for name in spectrum_names]
    speed = float(case.speed[0])
    results = rms_responses(case, load, spectra, wavelengths,
                            [partial(law.per_amplitude, speed=speed, settings=settings)
                             for law in laws], tolerance=tolerance)
    return [_law_rows(law, result, settings, spectrum_names, spectra, wavelengths, speed,
                      tolerance, peak_factor) for law, result in zip(laws, results, strict=True)]


def _law_rows(law, result, settings, spectrum_names, spectra, wavelengths, speed: float,
              tolerance: float, peak_factor: float) -> list[dict]:
    """The rows of :func:`rms_rows` of one law, from its RMS *result*."""
    per_profile = band_load_per_profile(law, settings, wavelengths, speed)
    force, force_estimate, lost = axle_force_rms(law, settings, spectra, wavelengths, speed,
                                                 tolerance=tolerance, peak_factor=peak_factor)
    rows = []
    for index, name in enumerate(spectrum_names):
        status = STATUS_CONTACT_LOSS if lost[index] else result.status
        known = 1.0 if status == result.status else np.nan
        rows.append({
            "band_shortest_wavelength": wavelengths.shortest,
            "band_longest_wavelength": wavelengths.longest,
            "spectrum": name, "load_per_profile": per_profile,
            "profile_rms": result.profile_rms[index],
            "u_rms_max": known * result.u_rms_max[index],
            "xi_u_rms_max": known * result.xi_u_rms_max[index],
            "N_rms_max": known * result.N_rms_max[index],
            "xi_N_rms_max": known * result.xi_N_rms_max[index],
            "peak_factor": peak_factor,
            "u_peak": known * peak_factor * result.u_rms_max[index],
            "N_peak": known * peak_factor * result.N_rms_max[index],
            "quadrature_error_estimate": result.quadrature_error_estimate[index],
            "search_error_estimate": result.search_error_estimate[index],
            "axle_force_rms": force[index],
            "axle_force_error_estimate": force_estimate[index],
            "nodes": result.nodes, "status": status})
    return rows


def band_load_per_profile(law, settings, wavelengths, speed) -> float:
    """The largest Δθ per metre of profile amplitude [N/m per m] of *law* over the band at
    *speed* [m/s] (257 wavelengths; the constant of eq. 3 under the paper's law)."""
    probe = np.geomspace(*wavelengths.wavenumbers, 257) * speed
    return float(np.max(law.per_amplitude(probe, speed, settings)))


def axle_force_rms(law, settings, spectra, wavelengths, speed, *, tolerance, peak_factor):
    """(RMS of the axle's varying force [N], its quadrature estimate, contact lost) per
    spectrum at *speed* [m/s]: contact is lost where *peak_factor* × the RMS reaches the static
    axle load.  NaN and never lost under a law that gives no axle force (the paper's)."""
    if law.axle_force_per_amplitude is None:
        unknown = np.full(len(spectra), np.nan)
        return unknown, unknown, np.zeros(len(spectra), dtype=bool)
    force, estimate = band_rms(spectra, wavelengths, speed,
                               partial(law.axle_force_per_amplitude, speed=speed,
                                       settings=settings),
                               tolerance=tolerance)
    return force, estimate, peak_factor * force >= static_axle_load(settings)

