"""Parametric studies: a validated config expanded into cases, solved in chunks, written to Parquet.

A study is the Cartesian product of five axes — ``speed_kmh`` [km/h], ``k_kN_m2`` [kN/m²],
``c_Ns_m2`` [N·s/m²], ``Ls_m`` [m] and ``mass`` (names of ``mass_variants_kg_m``) — in that
order, the last varying fastest.  Config keys carry their unit; the tables are SI.  Every case is
solved on its own, so the numbers do not depend on how the cases are chunked.
"""

from __future__ import annotations

import copy
import json
import math
import os
import tempfile
from pathlib import Path

import numpy as np
import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq

from .api import solve, summarise_cases
from .cases import STATUS_OK, Cases
from .loads import AxleLoads, LoadDistribution, UniformLoad, emu250_axle_positions
from .model import Track, Train
from .solution import SUMMARY_FIELDS
from .spectral import Discretisation

__all__ = [
    "AXES", "ConfigError", "check_config", "study_settings", "study_size", "chunk_count",
    "axis_values", "study_cases", "solve_chunk", "profiles_table", "write_parquet",
    "COLUMN_UNITS", "default_studies", "cases_from_frame", "solve_row",
]

AXES = ("speed_kmh", "k_kN_m2", "c_Ns_m2", "Ls_m", "mass")
OVERRIDABLE = ("track", "train", "imperfection", "mass_variants_kg_m", "tolerance", "paper_mode",
               "chunk_size")
KMH = 1 / 3.6

#: Unit of every column of a study's summary table (written into the Parquet schema).
COLUMN_UNITS = {
    "case_id": "-", "speed_kmh": "km/h", "v_m_s": "m/s", "k": "N/m^2", "c": "N*s/m^2",
    "Ls": "m", "mass_variant": "-", "m": "kg/m", "E": "Pa", "A": "m^2", "train_length": "m",
    "theta0": "N/m", "dtheta": "N/m", "omega": "rad/s", "omega0": "rad/s", "v_cr": "m/s",
    **{name: unit for name, (unit, _) in SUMMARY_FIELDS.items()},
    "error_estimate": "relative", "solver": "-", "status": "-",
}


class ConfigError(ValueError):
    """A config value that the schema cannot express a rule for (ranges, names, sizes)."""


def _path(*keys) -> str:
    return ".".join(str(key) for key in keys)


def axis_values(spec, *key_path) -> np.ndarray:
    """Values of an axis: a list, or {start, stop, num} (inclusive linspace), or
    {start, stop, step} (start, start + step, … ≤ stop)."""
    where = _path(*key_path)
    if isinstance(spec, list):
        if not spec:
            raise ConfigError(f"{where}: an axis needs at least one value")
        return np.asarray(spec, dtype=float) if not isinstance(spec[0], str) else np.asarray(spec)
    start, stop = float(spec["start"]), float(spec["stop"])
    if start > stop:
        raise ConfigError(f"{where}: start ({start}) must not exceed stop ({stop})")
    if "num" in spec:
        num = int(spec["num"])
        if num < 1:
            raise ConfigError(f"{where}.num: must be >= 1, got {num}")
        if num == 1:
            return np.array([start])
        return np.linspace(start, stop, num)
    step = float(spec["step"])
    if step <= 0:
        raise ConfigError(f"{where}.step: must be > 0, got {step}")
    count = int(math.floor((stop - start) / step * (1 + 1e-12) + 1e-9)) + 1
    return start + step * np.arange(count)


def study_settings(config: dict, name: str) -> dict:
    """The settings of study *name*: top-level values with the study's overrides on top."""
    if name not in config.get("studies", {}):
        raise ConfigError(f"studies.{name}: no such study; known: "
                          f"{', '.join(sorted(config.get('studies', {})))}")
    study = config["studies"][name]
    settings = {
        "track": dict(config["track"]), "train": dict(config["train"]),
        "imperfection": dict(config["imperfection"]),
        "mass_variants_kg_m": dict(config["mass_variants_kg_m"]),
        "tolerance": config["solver"]["tolerance"],
        "paper_mode": dict(config["solver"]["paper_mode"]),
        "chunk_size": config["chunk_size"],
        "strict": config.get("strict", False),
    }
    for key in OVERRIDABLE:
        if key in study:
            value = study[key]
            settings[key] = {**settings[key], **value} if isinstance(value, dict) else value
    for key in ("solver", "profiles", "profile_xi_m", "default", "spectral_paper_mode", "load"):
        settings[key] = copy.deepcopy(study.get(key))
    settings["solver"] = settings["solver"] or "closed"
    settings["load"] = settings["load"] or "uniform"
    settings["axes"] = {axis: axis_values(study[axis], "studies", name, axis) for axis in AXES}
    return settings


def check_config(config: dict) -> None:
    """Checks the schema cannot make: axis ranges and mass variant names.  Raises
    :class:`ConfigError` naming the key path.  (Every axis has at least one value, so every
    study has cases; physics out of range, such as a period shorter than the train, is a
    per-case status, not a config error.)"""
    for name in config["studies"]:
        settings = study_settings(config, name)
        known = settings["mass_variants_kg_m"]
        for variant in settings["axes"]["mass"]:
            if variant not in known:
                raise ConfigError(
                    f"studies.{name}.mass: unknown mass variant {str(variant)!r}; known: "
                    f"{', '.join(sorted(known))} (define it under mass_variants_kg_m)")
        if settings["profile_xi_m"] is not None:
            axis_values(settings["profile_xi_m"], "studies", name, "profile_xi_m")


def default_studies(config: dict) -> list[str]:
    """Names of the studies that ``rule all`` builds."""
    return [name for name, study in config["studies"].items() if study.get("default", True)]


def study_size(settings: dict) -> int:
    """Number of cases of a study (product of the axis lengths)."""
    return int(np.prod([len(values) for values in settings["axes"].values()]))


def chunk_count(settings: dict) -> int:
    """Number of chunks of ``chunk_size`` cases."""
    return max(1, math.ceil(study_size(settings) / settings["chunk_size"]))


def _case_ids(columns: list[np.ndarray]) -> np.ndarray:
    """A stable 64-bit hash of each row's parameters (their float64 bit patterns, mixed by
    splitmix64), independent of the row's position, the chunking and the machine."""
    state = np.full(columns[0].shape, 0x9E3779B97F4A7C15, dtype=np.uint64)
    with np.errstate(over="ignore"):
        for column in columns:
            bits = np.ascontiguousarray(column, dtype="<f8").view("<u8")
            state = state ^ bits
            state = state + np.uint64(0x9E3779B97F4A7C15)
            state = (state ^ (state >> np.uint64(30))) * np.uint64(0xBF58476D1CE4E5B9)
            state = (state ^ (state >> np.uint64(27))) * np.uint64(0x94D049BB133111EB)
            state = state ^ (state >> np.uint64(31))
    return state


def study_cases(settings: dict, start: int = 0, stop: int | None = None) -> pd.DataFrame:
    """Parameter columns (SI, plus speed_kmh and mass_variant) of cases start … stop − 1."""
    axes = settings["axes"]
    shape = tuple(len(values) for values in axes.values())
    total = int(np.prod(shape))
    stop = total if stop is None else min(stop, total)
    index = np.unravel_index(np.arange(start, stop), shape)
    speed_kmh, k_kn, c, ls, mass = (values[i] for values, i in zip(axes.values(), index,
                                                                    strict=True))
    variants = settings["mass_variants_kg_m"]
    track, train, imp = settings["track"], settings["train"], settings["imperfection"]
    count = stop - start
    v = speed_kmh * KMH
    frame = {
        "speed_kmh": speed_kmh.astype(float), "v_m_s": v, "k": k_kn * 1e3, "c": c.astype(float),
        "Ls": ls.astype(float), "mass_variant": mass.astype(str),
        "m": np.array([variants[name] for name in mass], dtype=float),
        "E": np.full(count, float(track["E_Pa"])), "A": np.full(count, float(track["A_m2"])),
        "train_length": np.full(count, float(train["length_m"])),
        "theta0": np.full(count, train["mu"] * train["q0_N_m"]),
        "dtheta": np.full(count, imp["mu_v"] * 2 * imp["amplitude_m"]
                          * imp["contact_stiffness_N_m"]),
        "omega": 2 * np.pi * v / ls,
    }
    solver_code = float(("closed", "spectral", "paper").index(settings["solver"])
                        + 3 * bool(settings.get("spectral_paper_mode"))
                        + 6 * (settings.get("load") == "emu250_axles"))
    hashed = [frame[key] for key in ("v_m_s", "k", "c", "Ls", "m", "E", "A", "train_length",
                                     "theta0", "dtheta")] + [np.full(count, solver_code)]
    frame = {"case_id": _case_ids(hashed), **frame}
    return pd.DataFrame(frame)


def cases_from_frame(frame: pd.DataFrame) -> Cases:
    """The :class:`Cases` of a table with the parameter columns of :func:`study_cases`."""
    return Cases(speed=frame["v_m_s"].to_numpy(), youngs_modulus=frame["E"].to_numpy(),
                 rail_area=frame["A"].to_numpy(), mass_per_length=frame["m"].to_numpy(),
                 foundation_stiffness=frame["k"].to_numpy(),
                 foundation_damping=frame["c"].to_numpy(),
                 half_length=frame["train_length"].to_numpy() / 2,
                 theta0=frame["theta0"].to_numpy(), dtheta=frame["dtheta"].to_numpy(),
                 omega=frame["omega"].to_numpy())


def _load(settings, train_length: float | None = None) -> LoadDistribution:
    """The study's load distribution: 'uniform' (the paper) or 'emu250_axles' (28 axles)."""
    if settings.get("load", "uniform") == "uniform":
        return UniformLoad()
    return AxleLoads(tuple(emu250_axle_positions(train_length or settings["train"]["length_m"])))


def _discretisation(settings) -> Discretisation | None:
    """The fixed λ, n for the paper solver and for spectral in paper mode; else None (auto)."""
    if settings["solver"] == "paper" or (settings["solver"] == "spectral"
                                         and settings.get("spectral_paper_mode")):
        return Discretisation(settings["paper_mode"]["period_m"], settings["paper_mode"]["modes"])
    return None


def solve_chunk(settings: dict, index: int, name: str = "study") -> pd.DataFrame:
    """Summary rows of chunk *index* (cases index·chunk_size … ), one row per case."""
    size = settings["chunk_size"]
    frame = study_cases(settings, index * size, (index + 1) * size)
    if frame.empty:
        raise ConfigError(f"studies.{name}: chunk {index} is beyond the study's "
                          f"{study_size(settings)} cases")
    summary = summarise_cases(cases_from_frame(frame), settings["solver"], load=_load(settings),
                              tolerance=settings["tolerance"],
                              discretisation=_discretisation(settings))
    for key in ("omega0", "v_cr", *SUMMARY_FIELDS, "error_estimate"):
        frame[key] = np.asarray(summary[key], dtype=float)
    frame["solver"] = settings["solver"]
    frame["status"] = np.asarray(summary["status"]).astype(str)
    ok = frame["status"] == STATUS_OK
    numbers = frame.loc[ok, list(SUMMARY_FIELDS)].to_numpy()
    if not np.all(np.isfinite(numbers)):
        raise FloatingPointError(f"studies.{name}: a case with status 'ok' has a non-finite "
                                 "result; this is a bug, please report the config")
    if settings.get("strict") and not ok.all():
        bad = frame.loc[~ok].iloc[0]
        raise ConfigError(
            f"studies.{name}: {int((~ok).sum())} case(s) have no steady state (strict: true), "
            f"first: status {bad['status']!r} at speed_kmh={bad['speed_kmh']}, "
            f"k_kN_m2={bad['k'] / 1e3}, c_Ns_m2={bad['c']}, Ls_m={bad['Ls']}")
    return frame[list(COLUMN_UNITS)]


def solve_row(row, **options):
    """:func:`longtrack.solve` for one row of a study table (a dict, a pandas Series or an
    ``itertuples`` row with the parameter columns of :func:`study_cases`); *options* go to
    ``solve`` (solver, xi, load, …)."""
    value = (row.__getitem__ if isinstance(row, dict | pd.Series)
             else lambda name: getattr(row, name))
    track = Track(value("E"), value("A"), value("m"), value("k"), value("c"))
    train = Train(value("train_length"), vertical_load=value("theta0"), load_factor=1.0)
    return solve(track, train, value("v_m_s"), omega=value("omega"), dtheta=value("dtheta"),
                 **options)


def profiles_table(settings: dict) -> pd.DataFrame:
    """Long table of the profiles of every case: case_id, xi [m], u_static, U_c, U_s,
    envelope_upper, envelope_lower [m], N_static, N_c, N_s, N_envelope_upper,
    N_envelope_lower [N]."""
    frame = study_cases(settings)
    xi = (None if settings["profile_xi_m"] is None
          else axis_values(settings["profile_xi_m"], "profile_xi_m"))
    parts = []
    for row in frame.itertuples(index=False):
        solution = solve_row(row, solver=settings["solver"], xi=xi,
                             tolerance=settings["tolerance"],
                             discretisation=_discretisation(settings),
                             load=_load(settings, row.train_length))
        parts.append(pd.DataFrame({
            "case_id": np.full(solution.xi.size, row.case_id, dtype=np.uint64),
            "xi": solution.xi, "u_static": solution.u_static, "U_c": solution.U_c,
            "U_s": solution.U_s, "envelope_upper": solution.envelope_upper,
            "envelope_lower": solution.envelope_lower, "N_static": solution.normal_force_static,
            "N_c": solution.normal_force_dynamic.real, "N_s": -solution.normal_force_dynamic.imag,
            "N_envelope_upper": solution.force_envelope_upper,
            "N_envelope_lower": solution.force_envelope_lower,
        }))
    return pd.concat(parts, ignore_index=True)


PROFILE_UNITS = {"case_id": "-", "xi": "m", "u_static": "m", "U_c": "m", "U_s": "m",
                 "envelope_upper": "m", "envelope_lower": "m", "N_static": "N", "N_c": "N",
                 "N_s": "N", "N_envelope_upper": "N", "N_envelope_lower": "N"}


_UMASK = os.umask(0)
os.umask(_UMASK)

#: Rows per Parquet row group: column statistics per group let readers skip what a filter
#: excludes without loading the whole table.
ROW_GROUP_ROWS = 131072


def write_parquet(table, path, units: dict, metadata: dict | None = None) -> None:
    """Write *table* (pandas DataFrame or Arrow table) to *path* atomically (temporary file,
    then rename), with each column's unit in the Parquet field metadata and the units, and
    *metadata*, in the schema metadata; column statistics for every row group."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    if isinstance(table, pd.DataFrame):
        table = pa.Table.from_pandas(table, preserve_index=False)
    fields = [field.with_metadata({"unit": units.get(field.name, "-")}) for field in table.schema]
    schema_metadata = {b"longtrack.units": json.dumps(units).encode()}
    for key, value in (metadata or {}).items():
        schema_metadata[f"longtrack.{key}".encode()] = json.dumps(value).encode()
    table = table.cast(pa.schema(fields, metadata=schema_metadata))
    strings = [f.name for f in table.schema if pa.types.is_string(f.type)
               or pa.types.is_large_string(f.type)]
    descriptor, temporary = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.",
                                             suffix=".tmp")
    os.close(descriptor)
    try:
        pq.write_table(table, temporary, use_dictionary=strings, write_statistics=True,
                       row_group_size=ROW_GROUP_ROWS)
        os.chmod(temporary, 0o666 & ~_UMASK)  # mkstemp makes 0600; outputs are shared
        os.replace(temporary, path)
    except BaseException:
        Path(temporary).unlink(missing_ok=True)
        raise


def merge_chunks(paths) -> tuple[pa.Table, dict]:
    """Concatenate chunk tables in chunk order (Arrow, no copy through pandas); metadata: total
    solve time [s] and number of chunks."""
    tables = [pq.read_table(path) for path in paths]
    seconds = sum(float(json.loads(t.schema.metadata.get(b"longtrack.solve_seconds", b"0")))
                  for t in tables)
    table = pa.concat_tables([t.replace_schema_metadata(None) for t in tables])
    return table, {"solve_seconds": seconds, "chunks": len(tables)}
