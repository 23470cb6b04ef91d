"""NumPy columns as Arrow arrays and back, through their buffers.

``pyarrow.array`` and ``to_numpy`` import pandas on their first call (to ask whether their
argument is a pandas object, or to convert through it): half a second of CPU in each study
job, which has no frame.  A study table's columns
are of three kinds, numbers, booleans (a masked array where some are unknown) and text; each is
laid out here as Arrow lays it out (a validity bitmap, packed booleans, or the offsets and
UTF-8 bytes of large strings), the array ``pyarrow.array`` would give.
"""

from __future__ import annotations

import numpy as np
import pyarrow as pa
import pyarrow.csv as pa_csv

__all__ = ["arrow_array", "frame_csv", "numbers_of"]


def _bits(flags: np.ndarray) -> pa.Buffer:
    """*flags* as an Arrow bitmap (least significant bit first)."""
    return pa.py_buffer(np.packbits(flags, bitorder="little"))


def arrow_array(values) -> pa.Array:
    """The Arrow array of a NumPy column *values*: numbers of their own type, booleans, or text
    (str or object dtype) as large strings; the masked entries of a masked array are null."""
    mask = np.ma.getmaskarray(values) if np.ma.isMaskedArray(values) else None
    values = np.ascontiguousarray(np.ma.getdata(values))
    validity = None if mask is None or not mask.any() else _bits(~mask)
    nulls = 0 if validity is None else int(mask.sum())
    if values.dtype.kind in "OU":
        encoded = [str(value).encode() for value in values]
        offsets = np.zeros(len(encoded) + 1, dtype=np.int64)
        np.cumsum([len(text) for text in encoded], out=offsets[1:])
        buffers = [validity, pa.py_buffer(offsets), pa.py_buffer(b"".join(encoded))]
        kind = pa.large_string()
    elif values.dtype.kind == "b":
        buffers, kind = [validity, _bits(values)], pa.bool_()
    else:
        buffers, kind = [validity, pa.py_buffer(values)], pa.from_numpy_dtype(values.dtype)
    return pa.Array.from_buffers(kind, len(values), buffers, null_count=nulls)


def numbers_of(column: pa.ChunkedArray) -> np.ndarray:
    """The values of a numeric Arrow *column* without nulls, as a NumPy array (a copy)."""
    if column.null_count:
        raise ValueError(f"a column of {column.null_count} nulls has no NumPy numbers")
    kind = column.type.to_pandas_dtype()
    return np.concatenate([np.zeros(0, dtype=kind), *(
        np.frombuffer(chunk.buffers()[1], dtype=kind)[chunk.offset:chunk.offset + len(chunk)]
        for chunk in column.chunks)])


def frame_csv(frame) -> bytes:
    """A pandas *frame* as CSV (UTF-8, a header row, no index) written by Arrow: text quoted,
    numbers in their shortest exact decimal (read back bit for bit), integers whole (nullable
    ones empty where unknown), booleans ``true``/``false``.  A tenth of ``DataFrame.to_csv``'s
    time, which formats each float in Python (3 of the figures job's 15 CPU-s)."""
    sink = pa.BufferOutputStream()
    pa_csv.write_csv(pa.Table.from_pandas(frame, preserve_index=False), sink)
    return sink.getvalue().to_pybytes()
