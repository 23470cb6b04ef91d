"""The curves a figure or a claim takes from a study table: one per combination of the study
axes in it (:func:`longtrack.core.parameters.axis_parameters`) but those it runs along, so
that an axis a study adds is a curve of its own, never merged into another's."""

from __future__ import annotations

from collections.abc import Iterator, Sequence

import pandas as pd

from longtrack.core.parameters import PARAMETERS, axis_parameters

__all__ = ["curve_keys", "curves", "same_curve", "other_axes"]


def curve_keys(frame: pd.DataFrame, along: Sequence[str] = ()) -> list[str]:
    """The columns that tell *frame*'s curves apart: every study axis in it but *along* (the
    columns a curve runs along, e.g. ``("Ls",)``), in axis order."""
    return [parameter.column for parameter in axis_parameters()
            if parameter.column in frame.columns and parameter.column not in along]


def curves(frame: pd.DataFrame, along: Sequence[str] = (), sort: bool = True
           ) -> Iterator[tuple[dict, pd.DataFrame]]:
    """(key, rows) of each curve of *frame* (:func:`curve_keys`), in sorted key order (or in
    the order of their first rows): key maps each of those columns to the curve's value."""
    keys = curve_keys(frame, along)
    for values, group in frame.groupby(keys, sort=sort):
        yield dict(zip(keys, values, strict=True)), group


def same_curve(frame: pd.DataFrame, key: dict) -> pd.DataFrame:
    """The rows of *frame* on the curve *key* (of another table): equal in every column of
    the key that *frame* has."""
    chosen = pd.Series(True, index=frame.index)
    for column, value in key.items():
        if column in frame.columns:
            chosen &= frame[column] == value
    return frame[chosen]


def other_axes(key: dict, frame: pd.DataFrame, shown: Sequence[str]) -> str:
    """The part of a curve's label for the axes its figure does not name (*shown* it does):
    ", <label> = <value>" for each column of *key* that takes more than one value in *frame*;
    empty for a study with no other axis."""
    return "".join(f", {PARAMETERS[column].label} = {_shown(column, key[column])}"
                   for column in key if column not in shown and frame[column].nunique() > 1)


def _shown(column: str, value) -> str:
    """An axis value with its unit (none for a name)."""
    unit = PARAMETERS[column].unit
    return f"{value:g} {unit}" if isinstance(value, float) and unit != "-" else str(value)
