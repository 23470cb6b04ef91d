"""Parquet tables of studies: atomic writes with units, chunk identities (the parameter grid's
and the other kinds' made by chunk), the streamed merge that refuses stale chunks, and the check
that a summary belongs to its config."""

from __future__ import annotations

import hashlib
import json
import os
import tempfile
import time
from pathlib import Path

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq

from longtrack.core.machine import cpu_model, simd_level
from longtrack.studies.arrow import numbers_of
from longtrack.studies.config import ConfigError
from longtrack.studies.grid import case_columns, solve_chunk, study_units
from longtrack.studies.settings import chunk_count, study_size

__all__ = ["ROW_GROUP_ROWS", "StaleChunks", "write_parquet", "config_fingerprint", "chunk_range",
           "write_chunk", "write_study", "chunk_problem", "merge_study", "summary_problem",
           "solved_on", "kind_chunk_identity", "write_kind_chunk", "merge_kind_chunks"]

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


def table_units(path: str | Path) -> dict[str, str]:
    """Column → unit of a table this module wrote (each field's ``unit``; '-' where none)."""
    return {field.name: (field.metadata or {}).get(b"unit", b"-").decode()
            for field in pq.read_schema(path)}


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
    if not isinstance(table, pa.Table):  # a frame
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


def _solve_into(settings: dict, index: int, name: str, path, metadata: dict) -> int:
    """Solve chunk *index* of study *name* and write it to *path* with *metadata* and its solve
    time [s]; returns the number of rows."""
    start = time.perf_counter()
    rows = solve_chunk(settings, index, name)
    write_parquet(rows, path, study_units(settings),
                  {**metadata, "solve_seconds": time.perf_counter() - start,
                   "machines": [solved_on()]})
    return len(rows)


def solved_on() -> str:
    """The machine a chunk is solved on, as the metadata names it: its CPU and NumPy's SIMD
    level (what chooses how the numbers round)."""
    return f"{cpu_model()}, NumPy SIMD {simd_level()}"


def write_chunk(settings: dict, index: int, name: str, fingerprint: str, path) -> int:
    """Solve chunk *index* of study *name* and write it with its identity (study, config
    fingerprint, index, case range) in the Parquet metadata; returns the number of rows."""
    first, stop = chunk_range(settings, index)
    return _solve_into(settings, index, name, path,
                       {"study": name, "config_sha256": fingerprint, "chunk": index,
                        "start": first, "stop": stop})


def write_study(settings: dict, name: str, fingerprint: str, path) -> int:
    """Solve study *name*, a study of one chunk, and write its summary to *path* directly:
    the table and metadata (study, config fingerprint, chunks, cases, solve time [s]) that
    :func:`merge_study` makes of its one chunk, without the chunk file and the job between."""
    if chunk_count(settings) != 1:
        raise ConfigError(f"studies.{name}: {chunk_count(settings)} chunks; only a study of "
                          "one chunk is solved straight into its summary")
    return _solve_into(settings, 0, name, path,
                       {"study": name, "config_sha256": fingerprint, "chunks": 1,
                        "cases": study_size(settings)})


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
        ids = numbers_of(pq.ParquetFile(path).read(columns=["case_id"])["case_id"])
    except (OSError, pa.ArrowException, KeyError, ValueError) as error:
        return f"unreadable ({type(error).__name__}: {error})"
    first, stop = chunk_range(settings, index)
    expected = {"study": name, "config_sha256": fingerprint, "chunk": index, "start": first,
                "stop": stop}
    wrong = [f"{key} {metadata.get(key)!r} (expected {value!r})"
             for key, value in expected.items() if metadata.get(key) != value]
    if wrong:
        return "made for " + ", ".join(wrong)
    if not np.array_equal(ids, case_columns(settings, first, stop)["case_id"]):
        return f"its {len(ids)} rows are not the chunk's {stop - first} cases"
    return None


class StaleChunks(ValueError):
    """Chunk files a merge cannot trust (stale, foreign or truncated): removed, so that the next
    run solves each again in its own job."""


def _remove_stale(problems: dict, paths: list[Path], what: str) -> None:
    """Remove the chunk files with *problems* (index → why) and raise :class:`StaleChunks`
    naming each; nothing where there are none."""
    if not problems:
        return
    for index in problems:
        paths[index].unlink(missing_ok=True)
    raise StaleChunks(
        f"{what}: {len(problems)} chunk file(s) cannot be merged, removed; run again and their "
        "jobs solve them again: " + "; ".join(f"chunk {index} ({paths[index]}) is {problem}"
                                              for index, problem in problems.items()))


def _concatenate(paths: list[Path], units: dict, metadata: dict, output) -> dict:
    """The verified chunk files *paths* into *output* with *units* and *metadata* (plus the
    chunks' solve time [s] and the machines they were solved on), streamed row group by row
    group (memory does not grow with the study); returns that metadata."""
    seconds, machines = 0.0, set()
    for path in paths:
        chunk = _metadata(path)
        seconds += float(chunk.get("solve_seconds", 0.0))
        machines.update(chunk.get("machines", []))
    metadata = {**metadata, "solve_seconds": seconds, "machines": sorted(machines)}
    output = Path(output)
    output.parent.mkdir(parents=True, exist_ok=True)
    schema = _schema_with_units(pq.read_schema(paths[0]).remove_metadata(), units, metadata)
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


def merge_study(settings: dict, name: str, fingerprint: str, paths, output) -> dict:
    """Merge the chunk files *paths* (in chunk order) of study *name* into *output*, streamed
    row group by row group (memory does not grow with the study).

    Every chunk is verified first (:func:`chunk_problem`); the merge solves nothing: chunks
    that are stale, foreign or truncated are removed and :class:`StaleChunks` names each and
    why (a rerun solves them again, each by its own job), and no summary is written.  Returns
    the summary's metadata (study, config fingerprint, chunks, cases, solve time [s], the
    machines its chunks were solved on).
    """
    paths = [Path(path) for path in paths]
    if len(paths) != chunk_count(settings):
        raise ConfigError(f"studies.{name}: {len(paths)} chunk files for "
                          f"{chunk_count(settings)} chunks")
    _remove_stale({index: problem for index, path in enumerate(paths)
                   if (problem := chunk_problem(settings, index, name, fingerprint, path))},
                  paths, f"study {name}")
    return _concatenate(paths, study_units(settings),
                        {"study": name, "config_sha256": fingerprint, "chunks": len(paths),
                         "cases": study_size(settings)}, output)


def kind_chunk_identity(kind: str, name: str, fingerprint: str, index: int, start: int,
                        stop: int) -> dict:
    """What a chunk file of study *name* of kind *kind* says it is in its metadata: rows
    *start* … *stop* − 1, chunk *index*, under the config *fingerprint*."""
    return {"kind": kind, "study": name, "config_sha256": fingerprint, "chunk": index,
            "start": start, "stop": stop}


def write_kind_chunk(table, path, units: dict, identity: dict, seconds: float) -> None:
    """A chunk of a study of a kind made by chunk, with its *identity*
    (:func:`kind_chunk_identity`) and its solve time *seconds* [s] in the metadata."""
    write_parquet(table, path, units,
                  {**identity, "solve_seconds": seconds, "machines": [solved_on()]})


def _kind_chunk_problem(path: Path, identity: dict) -> str | None:
    """Why the chunk file at *path* is not the chunk *identity* names, or None."""
    try:
        metadata = _metadata(path)
        rows = pq.ParquetFile(path).metadata.num_rows
    except (OSError, pa.ArrowException, ValueError) as error:
        return f"unreadable ({type(error).__name__}: {error})"
    wrong = [f"{key} {metadata.get(key)!r} (expected {value!r})"
             for key, value in identity.items() if metadata.get(key) != value]
    if wrong:
        return "made for " + ", ".join(wrong)
    if rows != identity["stop"] - identity["start"]:
        return f"its {rows} rows are not the chunk's {identity['stop'] - identity['start']}"
    return None


def merge_kind_chunks(identities: list[dict], paths, units: dict, output) -> dict:
    """Merge the chunk files *paths* of a study of a kind made by chunk, each verified against
    its identity (:func:`kind_chunk_identity`, in chunk order) first, as :func:`merge_study`
    does: a stale, foreign or truncated one is removed and :class:`StaleChunks` raised.
    Returns the table's metadata (kind, study, config fingerprint, chunks, rows, solve time
    [s], machines)."""
    paths = [Path(path) for path in paths]
    first = identities[0]
    _remove_stale({index: problem for index, (path, identity)
                   in enumerate(zip(paths, identities, strict=True))
                   if (problem := _kind_chunk_problem(path, identity))},
                  paths, f"{first['kind']}.{first['study']}")
    return _concatenate(paths, units,
                        {"kind": first["kind"], "study": first["study"],
                         "config_sha256": first["config_sha256"], "chunks": len(paths),
                         "rows": identities[-1]["stop"]}, output)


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

