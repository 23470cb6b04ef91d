"""The study tables' Arrow arrays made from NumPy buffers are the ones pyarrow makes itself."""

import io

import numpy as np
import pandas as pd
import pyarrow as pa
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

from longtrack.studies.arrow import arrow_array, frame_csv, numbers_of

_NUMBERS = st.one_of(
    hnp.arrays(np.float64, st.integers(0, 40), elements=st.floats(allow_nan=True)),
    hnp.arrays(np.uint64, st.integers(0, 40)),
    hnp.arrays(np.int64, st.integers(0, 40)),
    hnp.arrays(np.bool_, st.integers(0, 40)))


@settings(max_examples=200, deadline=None)
@given(_NUMBERS, st.data())
def test_numbers_and_booleans_with_or_without_unknowns_are_pyarrows_arrays(values, data):
    mask = data.draw(hnp.arrays(np.bool_, values.shape))
    made = arrow_array(values)
    made.validate(full=True)
    assert made.type == pa.array(values).type
    assert _entries(made) == _entries(pa.array(values))
    masked = arrow_array(np.ma.MaskedArray(values, mask=mask))
    masked.validate(full=True)
    assert _entries(masked) == _entries(pa.array(values, mask=mask))
    assert masked.null_count == int(mask.sum())


def _entries(array: pa.Array) -> list:
    """The entries of *array*, NaN as a string (NaN equals nothing, not even itself)."""
    return ["nan" if isinstance(value, float) and value != value else value
            for value in array.to_pylist()]


@settings(max_examples=200, deadline=None)
@given(st.lists(st.text(), max_size=30), st.sampled_from([object, str]))
def test_text_is_pyarrows_large_strings(texts, dtype):
    values = np.array(texts, dtype=dtype) if texts else np.array([], dtype=dtype)
    if dtype is str and any(text != text.rstrip("\x00") for text in texts):
        return  # NumPy's fixed-width str drops trailing NULs: not the same texts
    made = arrow_array(values)
    made.validate(full=True)
    assert made.equals(pa.array(list(texts), type=pa.large_string()))


def test_a_strided_column_is_copied_to_its_own_layout():
    values = np.arange(10.0)[::3]
    assert arrow_array(values).to_pylist() == [0.0, 3.0, 6.0, 9.0]


def test_a_column_of_another_kind_is_refused_by_arrow():
    with pytest.raises((pa.ArrowNotImplementedError, pa.ArrowInvalid, TypeError)):
        arrow_array(np.array([1 + 2j]))


@settings(max_examples=100, deadline=None)
@given(st.lists(hnp.arrays(np.uint64, st.integers(0, 20)), max_size=4), st.integers(0, 3))
def test_a_chunked_column_of_slices_gives_back_its_numbers(parts, start):
    """Chunks that are slices (an offset into their buffer) give their own values only."""
    chunks = [pa.array(np.concatenate([np.zeros(start, np.uint64), part])).slice(start)
              for part in parts]
    column = pa.chunked_array(chunks, type=pa.uint64())
    values = numbers_of(column)
    assert values.dtype == np.uint64
    assert np.array_equal(values, np.concatenate([np.zeros(0, np.uint64), *parts]))


def test_a_column_with_nulls_has_no_numbers():
    with pytest.raises(ValueError, match="1 nulls"):
        numbers_of(pa.chunked_array([pa.array([1.0, None])]))


@settings(max_examples=100, deadline=None)
@given(hnp.arrays(np.float64, st.integers(1, 30), elements=st.floats(allow_nan=False)),
       st.data())
def test_a_frames_csv_reads_back_as_the_frame_exactly(numbers, data):
    """frame_csv (the figures' and the report's CSVs): every finite float read back by pandas
    to the same value exactly, 64-bit ids above 2⁶³ whole and unknown ones empty, text with
    commas and quotes intact, booleans as booleans, the header the column names."""
    size = len(numbers)
    ids = data.draw(hnp.arrays(np.uint64, size, elements=st.integers(2**63, 2**64 - 1)))
    known = data.draw(hnp.arrays(np.bool_, size))
    frame = pd.DataFrame({
        "u_total_max [m]": numbers,
        "case_id": pd.Series(ids, dtype="UInt64").where(known),
        "label": [f'case {i}, "{i}"' for i in range(size)],
        "ok": known})
    text = frame_csv(frame)
    assert text.splitlines()[0] == b'"u_total_max [m]","case_id","label","ok"'
    back = pd.read_csv(io.BytesIO(text), dtype={"case_id": "UInt64"})
    assert np.array_equal(back["u_total_max [m]"].to_numpy(), numbers)  # == on floats: exact
    assert back["case_id"].equals(frame["case_id"])
    assert back["label"].tolist() == frame["label"].tolist()
    assert back["ok"].tolist() == known.tolist()
