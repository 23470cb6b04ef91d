"""Parametric studies: a validated config expanded into cases, solved in chunks, written to Parquet.

A study is the Cartesian product of its axes (the axis parameters of
:data:`longtrack.parameters.PARAMETERS`: ``speed_kmh`` [km/h], ``k_kN_m2`` [kN/m²],
``c_Ns_m2`` [N·s/m²], ``Ls_m`` [m] and ``mass``, names of ``mass_variants_kg_m``), in that
order, the last varying fastest.  Config keys carry their unit; the tables are SI.  Every case
is solved on its own, so the numbers do not depend on how the cases are chunked.
"""

from __future__ import annotations

import copy
import hashlib
import json
import math
import os
import re
import tempfile
import time
from pathlib import Path

import numpy as np
import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq

from .api import solve_case, summarise_cases
from .cases import STATUS_OK, Cases
from .loads import LOADS, LoadDistribution
from .method import SolverOptions
from .model import (
    MASS_VARIANTS,
    PAPER_IMPERFECTION,
    PAPER_TRACK,
    PAPER_TRAIN,
    imperfection_wavenumber,
    load_frequency,
)
from .parameters import (
    PARAMETERS,
    axis_parameters,
    case_ids,
    cases_from_columns,
    complete_columns,
    parameter_units,
)
from .resistance import CHECK_FIELDS, DEFAULT_ELASTIC_LIMIT, code_checks
from .solution import SUMMARY_FIELDS
from .solvers import SOLVERS
from .spectral import PAPER_DISCRETISATION, Discretisation

__all__ = [
    "ConfigError", "paper_config", "complete_config", "check_values",
    "study_settings",
    "study_size", "chunk_count", "axis_values", "study_cases", "solve_range", "solve_chunk",
    "profiles_table", "write_parquet", "merge_study", "write_chunk", "chunk_problem",
    "summary_problem", "config_fingerprint", "chunk_range", "study_units", "PROFILE_UNITS",
    "default_studies", "cases_from_frame", "solve_row", "solver_options", "study_load",
    "study_columns", "at_imperfection_length", "base_settings", "RESERVED_NAMES",
    "MAX_NAME_LENGTH",
]

#: Settings a study may override (the rest of its keys are its own).
OVERRIDABLE = ("track", "train", "imperfection", "mass_variants_kg_m", "tolerance",
               "error_bound", "paper_mode", "time_domain", "chunk_size", "resistance",
               "loaded_track")

#: Units of the columns every study's summary table starts with, and ends with; between them
#: the estimate columns of the study's solver (:meth:`Solver.estimate_units`).
_LEADING_UNITS = {
    "case_id": "-", **parameter_units(), "omega0": "rad/s", "v_cr": "m/s",
    **{name: unit for name, (unit, _) in SUMMARY_FIELDS.items()},
}
_TRAILING_UNITS = {**{name: unit for name, (unit, _) in CHECK_FIELDS.items()},
                   "solver": "-", "status": "-"}


def study_units(settings: dict) -> dict[str, str]:
    """Column → unit of the study's summary table, in column order."""
    return {**_LEADING_UNITS, **SOLVERS[settings["solver"]].estimate_units(),
            **_TRAILING_UNITS}


def study_columns(settings: dict) -> list[str]:
    """The columns of the study's summary table, in order."""
    return list(study_units(settings))


class ConfigError(ValueError):
    """A config value that the schema cannot express a rule for (ranges, names, sizes)."""


def paper_config() -> dict:
    """The paper's section 5 values in the config's shape and units: the defaults of every
    config (from :mod:`longtrack.model` and the paper's λ, n; nowhere else)."""
    return {
        "track": {"E_Pa": PAPER_TRACK.youngs_modulus, "A_m2": PAPER_TRACK.rail_area},
        "mass_variants_kg_m": dict(MASS_VARIANTS),
        "train": {"length_m": PAPER_TRAIN.length, "q0_N_m": PAPER_TRAIN.vertical_load,
                  "mu": PAPER_TRAIN.load_factor},
        "imperfection": {"amplitude_m": PAPER_IMPERFECTION.amplitude,
                         "contact_stiffness_N_m": PAPER_IMPERFECTION.contact_stiffness,
                         "mu_v": PAPER_IMPERFECTION.load_factor},
        "solver": {"paper_mode": {"period_m": PAPER_DISCRETISATION.period,
                                  "modes": PAPER_DISCRETISATION.modes},
                   "time_domain": {"travel_m": SolverOptions.travel,
                                   "dx_m": SolverOptions.grid_spacing}},
        "resistance": {"elastic_limit_m": DEFAULT_ELASTIC_LIMIT},
    }


def complete_config(config: dict) -> dict:
    """Fill, in place, every value of the paper's model the config leaves out
    (:func:`paper_config`); the config's own values win.  Returns *config*."""
    defaults = paper_config()
    for section in ("track", "train", "imperfection"):
        config[section] = {**defaults[section], **config.get(section, {})}
    config.setdefault("mass_variants_kg_m", defaults["mass_variants_kg_m"])
    solver = config.setdefault("solver", {})
    for part in ("paper_mode", "time_domain"):
        solver[part] = {**defaults["solver"][part], **solver.get(part, {})}
    config["resistance"] = {**defaults["resistance"], **config.get("resistance", {})}
    return config


#: Names a study may not have: folders of results/ that the pipeline writes itself.
RESERVED_NAMES = ("report", "figures", "convergence", "cancellation", "irregularity", "logs",
                  "chunks", "time_domain")
#: Longest study name (it becomes a folder and part of file names).
MAX_NAME_LENGTH = 64
#: YAML 1.1 (PyYAML) reads 2.1e11 as text: it wants a '.' and a signed exponent.
_NUMBER_AS_TEXT = re.compile(r"^[+-]?(\d+\.?\d*|\.\d+)[eE][+-]?\d+$")


def _shown(value, limit: int = 60) -> str:
    text = repr(value)
    return text if len(text) <= limit else text[:limit - 1] + "…"


def _integer_keys(schema, definitions=None) -> set[str]:
    """Names of the properties the schema declares as integers (directly or by $ref)."""
    definitions = schema.get("$defs", {}) if definitions is None else definitions
    found = set()
    if isinstance(schema, dict):
        for name, sub in (schema.get("properties") or {}).items():
            if isinstance(sub, dict) and "$ref" in sub:
                sub = {**definitions.get(sub["$ref"].rsplit("/", 1)[-1], {}), **sub}
            if isinstance(sub, dict) and sub.get("type") == "integer":
                found.add(name)
        for value in schema.values():
            found |= _integer_keys(value, definitions)
    elif isinstance(schema, list):
        for value in schema:
            found |= _integer_keys(value, definitions)
    return found


def check_values(config: dict, schema: str | Path) -> None:
    """Check a config against *schema* before anything reads it, with one short message per
    mistake: key path, value, what is allowed.  Beyond the schema: keys YAML did not read as
    text (``on:``, ``yes:``, ``123:``), NaN and infinities, numbers YAML read as text
    (``2.1e11``), whole numbers written with a decimal point.  Raises :class:`ConfigError`."""
    import jsonschema
    import yaml
    from jsonschema.exceptions import best_match

    rules = yaml.safe_load(Path(schema).read_text())
    integers = _integer_keys(rules)

    def walk(node, path):
        where = ".".join(path) or "(top level)"
        if isinstance(node, dict):
            for key, value in node.items():
                if not isinstance(key, str):
                    kind = "boolean" if isinstance(key, bool) else "number"
                    raise ConfigError(
                        f"{where}: the key {key!r} is a {kind} to YAML, not a name (YAML reads "
                        f"yes/no/on/off as booleans and digits as numbers); quote it: '{key}'")
                if key in integers and isinstance(value, float):
                    raise ConfigError(f"{'.'.join([*path, key])}: must be a whole number "
                                      f"written without a decimal point, got {value!r}")
                walk(value, [*path, key])
        elif isinstance(node, list):
            for index, value in enumerate(node):
                walk(value, [*path, str(index)])
        elif isinstance(node, float) and not math.isfinite(node):
            raise ConfigError(f"{where}: must be a finite number, got {node!r}")
        elif isinstance(node, str) and _NUMBER_AS_TEXT.match(node):
            mantissa, exponent = re.split("[eE]", node)
            sign = "" if exponent[0] in "+-" else "+"
            mantissa += "" if "." in mantissa else ".0"
            raise ConfigError(f"{where}: YAML reads {node!r} as text, not a number; write "
                              f"{mantissa}e{sign}{exponent}")

    walk(config, [])
    error = best_match(jsonschema.Draft202012Validator(rules).iter_errors(config))
    if error is not None:
        where = ".".join(str(key) for key in error.absolute_path) or "(top level)"
        if error.validator in ("oneOf", "anyOf") and "description" in error.schema:
            message = (f"got {_shown(error.instance)}; allowed: "
                       f"{error.schema['description']}")
        else:
            message = error.message if len(error.message) <= 200 else \
                error.message[:199] + "…"
        raise ConfigError(f"{where}: {message}")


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


#: Config sections every kind of study reads, each overridable key by key per study.
SHARED_SECTIONS = ("track", "train", "imperfection", "mass_variants_kg_m", "resistance")


def base_settings(config: dict, study: dict) -> dict:
    """The config's :data:`SHARED_SECTIONS` with *study*'s overrides on top, key by key."""
    settings = {key: dict(config[key]) for key in SHARED_SECTIONS}
    for key in settings:
        settings[key].update(study.get(key, {}))
    return settings


def study_settings(config: dict, name: str) -> dict:
    """The settings of study *name*: top-level values with the study's overrides on top."""
    if name not in config.get("studies", {}):
        raise ConfigError(f"studies.{name}: no such study; known: "
                          f"{', '.join(sorted(config.get('studies', {})))}")
    study = config["studies"][name]
    settings = {
        **base_settings(config, study),
        "tolerance": config["solver"]["tolerance"],
        "error_bound": config["solver"]["error_bound"],
        "paper_mode": dict(config["solver"]["paper_mode"]),
        "time_domain": dict(config["solver"]["time_domain"]),
        "chunk_size": config["chunk_size"],
        "strict": config.get("strict", False),
        "loaded_track": dict(config.get("loaded_track") or {}),
    }
    for key in OVERRIDABLE:
        if key in study and key not in SHARED_SECTIONS:
            value = study[key]
            settings[key] = {**settings[key], **value} if isinstance(value, dict) else value
    for key in ("solver", "profiles", "profile_xi_m", "default", "spectral_paper_mode", "load",
                "foundation", "axle_positions_m"):
        settings[key] = copy.deepcopy(study.get(key))
    settings["solver"] = settings["solver"] or "closed"
    loads = settings.pop("load") or "uniform"
    settings["foundation"] = settings["foundation"] or "uniform"
    axes = {**study, "load": [loads] if isinstance(loads, str) else loads}
    settings["axes"] = {parameter.axis: axis_values(axes[parameter.axis], "studies", name,
                                                    parameter.axis)
                        for parameter in axis_parameters()}
    return settings


def default_studies(config: dict) -> list[str]:
    """Names of the studies that ``rule all`` builds."""
    return [name for name, study in config["studies"].items() if study.get("default", True)]


def study_size(settings: dict) -> int:
    """Number of cases of a study (product of the axis lengths)."""
    return math.prod(len(values) for values in settings["axes"].values())


def chunk_count(settings: dict) -> int:
    """Number of chunks of ``chunk_size`` cases."""
    return max(1, -(-study_size(settings) // settings["chunk_size"]))


def _discretisation(settings) -> Discretisation | None:
    """The fixed λ, n for the paper solver and for spectral in paper mode; else None (auto)."""
    if settings["solver"] == "paper" or (settings["solver"] == "spectral"
                                         and settings.get("spectral_paper_mode")):
        return Discretisation(settings["paper_mode"]["period_m"], settings["paper_mode"]["modes"])
    return None


def solver_options(settings: dict) -> SolverOptions:
    """The study's :class:`~longtrack.method.SolverOptions`."""
    return SolverOptions(tolerance=settings["tolerance"], discretisation=_discretisation(settings),
                         error_bound=settings["error_bound"],
                         travel=settings["time_domain"]["travel_m"],
                         grid_spacing=settings["time_domain"]["dx_m"])


def study_load(settings: dict, model: str, train_length: float | None = None
               ) -> LoadDistribution:
    """The load distribution of the study's load *model* (a name of
    :data:`longtrack.loads.LOADS` on its ``load`` axis), with its ``axle_positions_m`` if
    given."""
    positions = settings.get("axle_positions_m")
    load = LOADS[model].build(train_length or settings["train"]["length_m"],
                              None if positions is None else tuple(positions))
    load.validate((train_length or settings["train"]["length_m"]) / 2)
    return load


def _method(settings: dict) -> dict:
    """What, besides the parameters, decides a case's numbers (for its id)."""
    solver = SOLVERS[settings["solver"]]
    return {"solver": solver.name, "options": solver_options(settings).describe(solver.options),
            "axle_positions_m": settings.get("axle_positions_m"),
            "foundation": settings["foundation"]}


def study_cases(settings: dict, start: int = 0, stop: int | None = None) -> pd.DataFrame:
    """Parameter columns (:data:`~longtrack.parameters.PARAMETERS`) of cases start … stop − 1,
    with their ``case_id``."""
    axes = settings["axes"]
    shape = tuple(len(values) for values in axes.values())
    total = study_size(settings)
    stop = total if stop is None else min(stop, total)
    index = np.unravel_index(np.arange(start, stop), shape)
    given = {}
    for parameter, i in zip(axis_parameters(), index, strict=True):
        values = axes[parameter.axis][i]
        given[parameter.column] = (values.astype(str) if values.dtype.kind in "US"
                                   else values.astype(float) * parameter.to_si)
    columns = complete_columns(given, settings)
    return pd.DataFrame({"case_id": case_ids(columns, _method(settings)), **columns})


def at_imperfection_length(frame: pd.DataFrame, length: float) -> pd.DataFrame:
    """A copy of the cases of *frame* with the imperfection length L_s [m] set to *length*, and
    what follows from it (ω = 2πv/L_s, κ = 2π/L_s) derived again."""
    frame = frame.copy()
    frame["Ls"] = length
    frame["omega"] = load_frequency(frame["v_m_s"], length)
    frame["kappa"] = imperfection_wavenumber(length)
    return frame


def cases_from_frame(frame: pd.DataFrame) -> Cases:
    """The :class:`Cases` of a table with the parameter columns of :func:`study_cases`."""
    return cases_from_columns({column: frame[column].to_numpy() for column in frame.columns
                               if column in {p.column for p in PARAMETERS}})


def _summarise_by_load(settings: dict, frame: pd.DataFrame) -> dict:
    """The summaries of the cases of *frame*, each load model of the study's load axis solved
    as one batch, put back in the frame's order."""
    loads = frame["load"].to_numpy()
    out = None
    for model in pd.unique(loads):
        rows = np.flatnonzero(loads == model)
        part = summarise_cases(cases_from_frame(frame.iloc[rows]), settings["solver"],
                               load=study_load(settings, model),
                               options=solver_options(settings))
        if out is None:
            out = {key: np.empty(len(frame), dtype=np.asarray(value).dtype)
                   for key, value in part.items()}
        for key, value in part.items():
            out[key][rows] = value
    return out


def solve_range(settings: dict, start: int, stop: int, name: str = "study") -> pd.DataFrame:
    """Summary rows of the study's cases start … stop − 1, one row per case."""
    frame = study_cases(settings, start, stop)
    summary = _summarise_by_load(settings, frame)
    columns = study_columns(settings)
    for key in ("omega0", "v_cr", *SUMMARY_FIELDS, *SOLVERS[settings["solver"]].estimates):
        frame[key] = np.asarray(summary[key], dtype=float)
    frame["solver"] = settings["solver"]
    frame["status"] = np.asarray(summary["status"]).astype(str)
    ok = frame["status"] == STATUS_OK
    for key, values in code_checks(frame, ok.to_numpy()).items():
        frame[key] = values
    numbers = frame.loc[ok, list(SUMMARY_FIELDS)].to_numpy()
    if not np.all(np.isfinite(numbers)):
        raise FloatingPointError(f"studies.{name}: a case with status 'ok' has a non-finite "
                                 "result; this is a bug, please report the config")
    if settings.get("strict") and not ok.all():
        bad = frame.loc[~ok].iloc[0]
        where = ", ".join(f"{p.axis}={bad[p.column]}" if isinstance(bad[p.column], str)
                          else f"{p.axis}={bad[p.column] / p.to_si:g}"
                          for p in axis_parameters())
        raise ConfigError(
            f"studies.{name}: {int((~ok).sum())} case(s) have no steady state (strict: true), "
            f"first: status {bad['status']!r} at {where}")
    return frame[columns]


def solve_chunk(settings: dict, index: int, name: str = "study") -> pd.DataFrame:
    """Summary rows of chunk *index* (cases index·chunk_size … ), one row per case."""
    size = settings["chunk_size"]
    if not 0 <= index * size < study_size(settings):
        raise ConfigError(f"studies.{name}: chunk {index} is beyond the study's "
                          f"{study_size(settings)} cases")
    return solve_range(settings, index * size, (index + 1) * size, name)


def solve_row(row, **options):
    """:func:`longtrack.api.solve_case` for one row of a study table (a dict, a pandas Series
    or an ``itertuples`` row with the parameter columns of :func:`study_cases`); *options* go
    to ``solve_case`` (solver, xi, load, options)."""
    value = (row.__getitem__ if isinstance(row, dict | pd.Series)
             else lambda name: getattr(row, name))
    cases = cases_from_columns({p.column: np.atleast_1d(value(p.column))
                                for p in PARAMETERS if p.field})
    return solve_case(cases, **options)


def profiles_table(settings: dict) -> pd.DataFrame:
    """Long table of the profiles of every case: case_id, status, xi [m], u_static, U_c, U_s,
    envelope_upper, envelope_lower [m], N_static, N_c, N_s, N_envelope_upper,
    N_envelope_lower [N].  A case without an answer is one row with its status and NaN."""
    frame = study_cases(settings)
    xi = (None if settings["profile_xi_m"] is None
          else axis_values(settings["profile_xi_m"], "profile_xi_m"))
    summary = _summarise_by_load(settings, frame)
    parts = []
    for row, status in zip(frame.itertuples(index=False), summary["status"], strict=True):
        if status != STATUS_OK:
            parts.append(pd.DataFrame({"case_id": np.array([row.case_id], dtype=np.uint64),
                                       "status": [str(status)],
                                       **{name: [np.nan] for name in PROFILE_UNITS
                                          if name not in ("case_id", "status")}}))
            continue
        solution = solve_row(row, solver=settings["solver"], xi=xi,
                             options=solver_options(settings),
                             load=study_load(settings, row.load, row.train_length))
        parts.append(pd.DataFrame({
            "case_id": np.full(solution.xi.size, row.case_id, dtype=np.uint64),
            "status": STATUS_OK,
            "xi": solution.xi, "u_static": solution.u_static, "U_c": solution.U_c,
            "U_s": solution.U_s, "envelope_upper": solution.envelope_upper,
            "envelope_lower": solution.envelope_lower, "N_static": solution.normal_force_static,
            "N_c": solution.normal_force_dynamic.real, "N_s": -solution.normal_force_dynamic.imag,
            "N_envelope_upper": solution.force_envelope_upper,
            "N_envelope_lower": solution.force_envelope_lower,
        }))
    return pd.concat(parts, ignore_index=True)


PROFILE_UNITS = {"case_id": "-", "status": "-", "xi": "m", "u_static": "m", "U_c": "m",
                 "U_s": "m", "envelope_upper": "m", "envelope_lower": "m", "N_static": "N",
                 "N_c": "N", "N_s": "N", "N_envelope_upper": "N", "N_envelope_lower": "N"}


_UMASK = os.umask(0)
os.umask(_UMASK)

#: Rows per Parquet row group: column statistics per group let readers skip what a filter
#: excludes without loading the whole table.
ROW_GROUP_ROWS = 131072


def _schema_with_units(schema: pa.Schema, units: dict, metadata: dict | None) -> pa.Schema:
    """*schema* with each field's unit and the units and *metadata* in the schema metadata."""
    fields = [field.with_metadata({"unit": units.get(field.name, "-")}) for field in schema]
    schema_metadata = {b"longtrack.units": json.dumps(units).encode()}
    for key, value in (metadata or {}).items():
        schema_metadata[f"longtrack.{key}".encode()] = json.dumps(value).encode()
    return pa.schema(fields, metadata=schema_metadata)


def _string_columns(schema: pa.Schema) -> list[str]:
    return [field.name for field in schema
            if pa.types.is_string(field.type) or pa.types.is_large_string(field.type)]


def _temporary(path: Path) -> str:
    """A fresh temporary name beside *path*; leftovers of an earlier, killed write of the same
    file are removed first (only one job writes a given output)."""
    for leftover in path.parent.glob(f".{path.name}.*.tmp"):
        leftover.unlink(missing_ok=True)
    descriptor, temporary = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.",
                                             suffix=".tmp")
    os.close(descriptor)
    return temporary


def _publish(temporary: str, path: Path) -> None:
    os.chmod(temporary, 0o666 & ~_UMASK)  # mkstemp makes 0600; outputs are shared
    os.replace(temporary, path)


def write_parquet(table, path, units: dict, metadata: dict | None = None) -> None:
    """Write *table* (pandas DataFrame or Arrow table) to *path* atomically (temporary file,
    then rename), with each column's unit in the Parquet field metadata and the units, and
    *metadata*, in the schema metadata; column statistics for every row group."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    if isinstance(table, pd.DataFrame):
        table = pa.Table.from_pandas(table, preserve_index=False)
    table = table.cast(_schema_with_units(table.schema, units, metadata))
    temporary = _temporary(path)
    try:
        pq.write_table(table, temporary, use_dictionary=_string_columns(table.schema),
                       write_statistics=True, row_group_size=ROW_GROUP_ROWS)
        _publish(temporary, path)
    except BaseException:
        Path(temporary).unlink(missing_ok=True)
        raise


def config_fingerprint(study_json: str) -> str:
    """SHA-256 of a study's canonical config JSON (the jobs' params): the identity of the
    config a chunk or a summary was computed from."""
    return hashlib.sha256(study_json.encode()).hexdigest()


def chunk_range(settings: dict, index: int) -> tuple[int, int]:
    """Cases start … stop − 1 of chunk *index*."""
    size = settings["chunk_size"]
    return index * size, min((index + 1) * size, study_size(settings))


def write_chunk(settings: dict, index: int, name: str, fingerprint: str, path) -> int:
    """Solve chunk *index* of study *name* and write it with its identity (study, config
    fingerprint, index, case range) in the Parquet metadata; returns the number of rows."""
    start = time.perf_counter()
    rows = solve_chunk(settings, index, name)
    first, stop = chunk_range(settings, index)
    write_parquet(rows, path, study_units(settings),
                  {"study": name, "config_sha256": fingerprint, "chunk": index, "start": first,
                   "stop": stop, "solve_seconds": time.perf_counter() - start})
    return len(rows)


def _metadata(path) -> dict:
    raw = pq.read_schema(path).metadata or {}
    return {key.decode()[len("longtrack."):]: json.loads(value) for key, value in raw.items()
            if key.startswith(b"longtrack.")}


def chunk_problem(settings: dict, index: int, name: str, fingerprint: str, path) -> str | None:
    """Why the chunk file at *path* cannot be merged as chunk *index* of study *name* under
    the config *fingerprint*, or None if it can: unreadable or truncated, another study's,
    another config's, another chunk's, or rows that are not the chunk's cases."""
    try:
        metadata = _metadata(path)
        ids = pq.read_table(path, columns=["case_id"])["case_id"].to_numpy()
    except (OSError, pa.ArrowException, KeyError, ValueError) as error:
        return f"unreadable ({type(error).__name__}: {error})"
    first, stop = chunk_range(settings, index)
    expected = {"study": name, "config_sha256": fingerprint, "chunk": index, "start": first,
                "stop": stop}
    wrong = [f"{key} {metadata.get(key)!r} (expected {value!r})"
             for key, value in expected.items() if metadata.get(key) != value]
    if wrong:
        return "made for " + ", ".join(wrong)
    if not np.array_equal(ids, study_cases(settings, first, stop)["case_id"].to_numpy()):
        return f"its {len(ids)} rows are not the chunk's {stop - first} cases"
    return None


def merge_study(settings: dict, name: str, fingerprint: str, paths, output, log=None) -> dict:
    """Merge the chunk files *paths* (in chunk order) of study *name* into *output*, streamed
    row group by row group (memory does not grow with the study).

    Every chunk is verified first (:func:`chunk_problem`); one that is stale, foreign or
    truncated is solved again in place, and *log* (a callable) is told which and why.  Returns
    the summary's metadata (study, config fingerprint, chunks, cases, solve time [s]).
    """
    paths = [Path(path) for path in paths]
    if len(paths) != chunk_count(settings):
        raise ConfigError(f"studies.{name}: {len(paths)} chunk files for "
                          f"{chunk_count(settings)} chunks")
    seconds = 0.0
    for index, path in enumerate(paths):
        problem = chunk_problem(settings, index, name, fingerprint, path)
        if problem is not None:
            if log is not None:
                log(f"study {name}: chunk {index} ({path}) is {problem}: solving it again")
            write_chunk(settings, index, name, fingerprint, path)
        seconds += float(_metadata(path).get("solve_seconds", 0.0))
    metadata = {"study": name, "config_sha256": fingerprint, "chunks": len(paths),
                "cases": study_size(settings), "solve_seconds": seconds}
    output = Path(output)
    output.parent.mkdir(parents=True, exist_ok=True)
    schema = _schema_with_units(pq.read_schema(paths[0]).remove_metadata(),
                                study_units(settings), metadata)
    temporary = _temporary(output)
    try:
        with pq.ParquetWriter(temporary, schema, use_dictionary=_string_columns(schema),
                              write_statistics=True) as writer:
            pending, count = [], 0
            for path in paths:
                for batch in pq.ParquetFile(path).iter_batches(batch_size=ROW_GROUP_ROWS):
                    pending.append(batch)
                    count += batch.num_rows
                    if count >= ROW_GROUP_ROWS:
                        table = pa.Table.from_batches(pending).cast(schema)
                        writer.write_table(table.slice(0, ROW_GROUP_ROWS))
                        rest = table.slice(ROW_GROUP_ROWS)
                        pending, count = rest.to_batches(), rest.num_rows
            if count:
                writer.write_table(pa.Table.from_batches(pending).cast(schema))
        _publish(temporary, output)
    except BaseException:
        Path(temporary).unlink(missing_ok=True)
        raise
    return metadata


def summary_problem(path, fingerprint: str) -> str | None:
    """Why the summary at *path* is not the one of the config *fingerprint*, or None."""
    try:
        made_for = _metadata(path).get("config_sha256")
    except (OSError, pa.ArrowException) as error:
        return f"unreadable ({type(error).__name__}: {error})"
    if made_for != fingerprint:
        return (f"computed from another config (fingerprint {str(made_for)[:12]}…, this config "
                f"{fingerprint[:12]}…)")
    return None
