"""The config as a user writes it: the paper's defaults filled in, values checked before the
schema (one short message per mistake), axes expanded."""

from __future__ import annotations

import copy
import functools
import math
import re
from pathlib import Path

import numpy as np

from longtrack.core.layered import FASTENING_DEFAULTS
from longtrack.core.load_laws import vehicle_config
from longtrack.core.model import (
    MASS_VARIANTS,
    PAPER_IMPERFECTION,
    PAPER_TRACK,
    PAPER_TRAIN,
)
from longtrack.core.resistance import DEFAULT_ELASTIC_LIMIT
from longtrack.solvers.base import PAPER_DISCRETISATION
from longtrack.solvers.options import NonlinearOptions

__all__ = ["ConfigError", "paper_config", "complete_config", "RESERVED_NAMES", "MAX_NAME_LENGTH",
           "MAX_AXIS_VALUES",
           "load_schema", "check_values", "fill_defaults", "axis_values"]


class ConfigError(ValueError):
    """A config value that the schema cannot express a rule for (ranges, names, sizes)."""


def paper_config() -> dict:
    """The paper's section 5 values in the config's shape and units: the defaults of every
    config (from :mod:`longtrack.core.model` and the paper's λ, n; nowhere else), and the
    wheel–track law's typical vehicle and vertical track (:mod:`longtrack.core.wheel_track`)
    and the two-layer track's fastenings and sleepers (:mod:`longtrack.core.layered`), which
    the paper does not state."""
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
                   **NonlinearOptions.config_defaults()},
        "resistance": {"elastic_limit_m": DEFAULT_ELASTIC_LIMIT},
        "fastening": dict(FASTENING_DEFAULTS),
        **vehicle_config(),
    }


def complete_config(config: dict) -> dict:
    """Fill, in place, every value of the paper's model the config leaves out
    (:func:`paper_config`); the config's own values win.  Returns *config*."""
    defaults = paper_config()
    for section in ("track", "train", "imperfection", "vehicle", "track_vertical", "fastening"):
        config[section] = {**defaults[section], **config.get(section, {})}
    config.setdefault("mass_variants_kg_m", defaults["mass_variants_kg_m"])
    solver = config.setdefault("solver", {})
    for part in ("paper_mode", "time_domain", "nonlinear"):
        solver[part] = {**defaults["solver"][part], **solver.get(part, {})}
    config["resistance"] = {**defaults["resistance"], **config.get("resistance", {})}
    return config


#: Names a study may not have: folders of results/ that the pipeline writes itself.
RESERVED_NAMES = ("report", "figures", "irregularity", "logs", "experiments", "chunks",
                  "benchmarks")


#: Most values of one axis: an axis is built in memory (8 bytes a value) before the study's
#: size is checked against ``max_cases``.
MAX_AXIS_VALUES = 10**7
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


@functools.cache
def _parsed_schema(path: str, modified_ns: int) -> dict:
    """The schema file at *path* as parsed once per modification time [ns]."""
    import yaml

    # libyaml's loader where PyYAML has it: the same document as yaml.SafeLoader (tested),
    # 9 ms for the schema against 79 (every Snakemake start and every config test reads it)
    loader = getattr(yaml, "CSafeLoader", yaml.SafeLoader)
    return yaml.load(Path(path).read_text(encoding="utf-8"), Loader=loader)


def load_schema(schema: str | Path) -> dict:
    """The config schema at *schema*, read once per version of the file (a copy: the caller
    may change it)."""
    path = Path(schema).resolve()
    return copy.deepcopy(_parsed_schema(str(path), path.stat().st_mtime_ns))


def fill_defaults(config: dict, schema: str | Path) -> None:
    """Validate *config* against *schema*, in place filling every key the schema gives a
    default and the config leaves out (as ``snakemake.utils.validate`` does, with a copy of
    each default, so no two configs share one).  Raises ``jsonschema.ValidationError``."""
    from jsonschema import Draft202012Validator, validators

    properties = Draft202012Validator.VALIDATORS["properties"]

    def set_defaults(validator, subschemas, instance, schema):
        if isinstance(instance, dict):
            for name, subschema in subschemas.items():
                if "default" in subschema:
                    instance.setdefault(name, copy.deepcopy(subschema["default"]))
        yield from properties(validator, subschemas, instance, schema)

    filling = validators.extend(Draft202012Validator, {"properties": set_defaults})
    filling(load_schema(schema)).validate(config)


def check_values(config: dict, schema: str | Path) -> None:
    """Check a config against *schema* before anything reads it, with one short message per
    mistake: key path, value, what is allowed.  Beyond the schema: keys YAML did not read as
    text (``on:``, ``yes:``, ``123:``), NaN and infinities, numbers YAML read as text
    (``2.1e11``), whole numbers written with a decimal point.  Raises :class:`ConfigError`."""
    import jsonschema
    from jsonschema.exceptions import best_match

    rules = load_schema(schema)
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
    {start, stop, step} (start, start + step, … ≤ stop); its length is counted, and refused
    beyond :data:`MAX_AXIS_VALUES`, before anything is built."""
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
        _check_length(num, where)
        if num == 1:
            return np.array([start])
        return np.linspace(start, stop, num)
    step = float(spec["step"])
    if step <= 0:
        raise ConfigError(f"{where}.step: must be > 0, got {step}")
    count = (stop - start) / step * (1 + 1e-12) + 1e-9
    _check_length(count + 1, where)
    count = int(math.floor(count)) + 1
    return start + step * np.arange(count)


def _check_length(count: float, where: str) -> None:
    if not count <= MAX_AXIS_VALUES:
        raise ConfigError(f"{where}: {count:,.0f} values is more than {MAX_AXIS_VALUES:,} on "
                          "one axis (each axis is built in memory); use fewer")

