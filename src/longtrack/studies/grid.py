"""Parametric studies: a validated config expanded into cases, solved in chunks, written to Parquet.

A study is the Cartesian product of its axes (the axis parameters of
:data:`longtrack.core.parameters.PARAMETERS`: ``speed_kmh`` [km/h], ``k_kN_m2`` [kN/m²],
``c_Ns_m2`` [N·s/m²], ``Ls_m`` [m] and ``mass``, names of ``mass_variants_kg_m``), in that
order, the last varying fastest.  Config keys carry their unit; the tables are SI.  Every case
is solved on its own, so the numbers do not depend on how the cases are chunked.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
import pyarrow as pa

from longtrack.api import SOLVERS, solve_case, summarise_cases
from longtrack.core.cases import Cases
from longtrack.core.foundations import FOUNDATIONS
from longtrack.core.model import (
    imperfection_wavenumber,
    load_frequency,
)
from longtrack.core.parameters import (
    PARAMETERS,
    axis_parameters,
    case_ids,
    cases_from_columns,
    complete_columns,
    parameter_units,
)
from longtrack.core.resistance import CHECK_FIELDS, code_checks
from longtrack.core.solution import SUMMARY_FIELDS
from longtrack.core.statuses import STATUS_CONTACT_LOSS, STATUS_OK
from longtrack.studies.arrow import arrow_array
from longtrack.studies.config import ConfigError, axis_values
from longtrack.studies.settings import case_method, solver_options, study_load, study_size

if TYPE_CHECKING:
    import pandas as pd

# A study's chunks are solved and written without pandas (its import is half a job's start-up:
# the tables are made from NumPy columns by arrow_array); the functions that return frames, for
# the experiments and the profiles, import it themselves.

__all__ = ["ConfigError", "study_size", "axis_values", "case_columns", "study_cases", "solve_table",
           "solve_range",
           "solve_chunk", "profiles_table", "study_units", "PROFILE_UNITS", "cases_from_frame",
           "solve_row", "solver_options", "study_load", "study_columns", "at_imperfection_length"]


def study_units(settings: dict) -> dict[str, str]:
    """Column → unit of the study's summary table, in column order: the case id, the
    parameters, ω₀, v_cr and the summary fields, the estimate columns of the study's solver
    (:meth:`Solver.estimate_units`), the foundation's own summary fields (the two-layer
    track's sleepers, fastenings and ballast), the code checks, the solver and the status."""
    foundation = FOUNDATIONS[settings["foundation"]]
    return {"case_id": "-", **parameter_units(settings), "omega0": "rad/s", "v_cr": "m/s",
            **{name: unit for name, (unit, _) in SUMMARY_FIELDS.items()},
            **SOLVERS[settings["solver"]].estimate_units(),
            **{name: unit for name, (unit, _) in foundation.fields.items()},
            **{name: unit for name, (unit, _) in CHECK_FIELDS.items()},
            "solver": "-", "status": "-"}


def study_columns(settings: dict) -> list[str]:
    """The columns of the study's summary table, in order."""
    return list(study_units(settings))


def case_columns(settings: dict, start: int = 0, stop: int | None = None
                 ) -> dict[str, np.ndarray]:
    """Parameter columns (:data:`~longtrack.core.parameters.PARAMETERS`) of cases start … stop − 1,
    with their ``case_id`` first."""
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
    return {"case_id": case_ids(columns, case_method(settings)), **columns}


def study_cases(settings: dict, start: int = 0, stop: int | None = None) -> pd.DataFrame:
    """:func:`case_columns` as a frame."""
    import pandas as pd

    return pd.DataFrame(case_columns(settings, start, stop))


def at_imperfection_length(frame: pd.DataFrame, length: float) -> pd.DataFrame:
    """A copy of the cases of *frame* with the imperfection length L_s [m] set to *length*, and
    what follows from it (ω = 2πv/L_s, κ = 2π/L_s) derived again."""
    frame = frame.copy()
    frame["Ls"] = length
    frame["omega"] = load_frequency(frame["v_m_s"], length)
    frame["kappa"] = imperfection_wavenumber(length)
    return frame


def cases_from_frame(frame) -> Cases:
    """The :class:`Cases` of a table (a frame or a dict of columns) with the parameter columns
    of :func:`study_cases`."""
    return cases_from_columns({column: np.asarray(frame[column]) for column in frame
                               if column in {p.column for p in PARAMETERS.values()}})


def _summarise_by_load(settings: dict, columns: dict) -> dict:
    """The summaries of the cases of *columns* (:func:`case_columns`), each load model of the
    study's load axis solved as one batch, put back in the cases' order."""
    loads = np.asarray(columns["load"])
    out = None
    for model in dict.fromkeys(loads.tolist()):
        rows = np.flatnonzero(loads == model)
        part = summarise_cases(cases_from_frame({name: np.asarray(values)[rows]
                                                 for name, values in columns.items()}),
                               settings["solver"], load=study_load(settings, model),
                               options=solver_options(settings))
        if out is None:
            out = {key: np.empty(loads.size, dtype=np.asarray(value).dtype)
                   for key, value in part.items()}
        for key, value in part.items():
            out[key][rows] = value
    return out


def solve_table(settings: dict, start: int, stop: int, name: str = "study") -> pa.Table:
    """Summary rows of the study's cases start … stop − 1, one row per case, in the columns
    of :func:`study_columns`, as its table file holds them."""
    table = case_columns(settings, start, stop)
    summary = _summarise_by_load(settings, table)
    results = ("omega0", "v_cr", *SUMMARY_FIELDS, *SOLVERS[settings["solver"]].estimates,
               *FOUNDATIONS[settings["foundation"]].fields)
    for key in results:
        table[key] = np.array(summary[key], dtype=float)
    count = table["case_id"].size
    table["solver"] = np.full(count, settings["solver"], dtype=object)
    status = np.asarray(summary["status"]).astype(str).astype(object)
    lost = np.asarray(table["contact_loss"], dtype=bool)
    status[lost] = STATUS_CONTACT_LOSS
    for key in results[2:]:
        table[key][lost] = np.nan
    table["status"] = status
    ok = status == STATUS_OK
    table.update(code_checks(table, ok))
    numbers = np.array([table[key][ok] for key in SUMMARY_FIELDS])
    if not np.all(np.isfinite(numbers)):
        raise FloatingPointError(f"studies.{name}: a case with status 'ok' has a non-finite "
                                 "result; this is a bug, please report the config")
    if settings.get("strict") and not ok.all():
        first = int(np.flatnonzero(~ok)[0])
        where = ", ".join(f"{p.axis}={table[p.column][first]}"
                          if isinstance(table[p.column][first], str)
                          else f"{p.axis}={table[p.column][first] / p.to_si:g}"
                          for p in axis_parameters() if p.column in table)
        raise ConfigError(
            f"studies.{name}: {int((~ok).sum())} case(s) have no steady state (strict: true), "
            f"first: status {status[first]!r} at {where}")
    columns = study_columns(settings)
    return pa.Table.from_arrays([arrow_array(table[column]) for column in columns], columns)


def solve_range(settings: dict, start: int, stop: int, name: str = "study") -> pd.DataFrame:
    """:func:`solve_table` as a frame (beyond_elastic_limit a nullable boolean)."""
    import pandas as pd

    frame = solve_table(settings, start, stop, name).to_pandas()
    return frame.astype({"beyond_elastic_limit": pd.BooleanDtype()})


def solve_chunk(settings: dict, index: int, name: str = "study") -> pa.Table:
    """Summary rows of chunk *index* (cases index·chunk_size … ), one row per case."""
    size = settings["chunk_size"]
    if not 0 <= index * size < study_size(settings):
        raise ConfigError(f"studies.{name}: chunk {index} is beyond the study's "
                          f"{study_size(settings)} cases")
    return solve_table(settings, index * size, (index + 1) * size, name)


def solve_row(row, **options):
    """:func:`longtrack.api.solve_case` for one row of a study table (a dict, a pandas Series
    or an ``itertuples`` row with the parameter columns of :func:`study_cases`); *options* go
    to ``solve_case`` (solver, xi, load, options)."""
    mapping = not hasattr(row, "_fields")  # a dict or a Series, not an itertuples row
    value = row.__getitem__ if mapping else lambda name: getattr(row, name)
    present = (lambda name: name in row) if mapping else (lambda name: hasattr(row, name))
    # (a one-layer table has no column of the two-layer track's parameters)
    cases = cases_from_columns({p.column: np.atleast_1d(value(p.column))
                                for p in PARAMETERS.values()
                                if p.field and (present(p.column) or not p.layered)})
    return solve_case(cases, **options)


def profiles_table(settings: dict) -> pd.DataFrame:
    """Long table of the profiles of every case: case_id, status, xi [m], u_static, U_c, U_s,
    envelope_upper, envelope_lower [m], N_static, N_c, N_s, N_envelope_upper,
    N_envelope_lower [N].  A case without an answer is one row with its status and NaN."""
    import pandas as pd

    frame = study_cases(settings)
    xi = (None if settings["profile_xi_m"] is None
          else axis_values(settings["profile_xi_m"], "profile_xi_m"))
    summary = _summarise_by_load(settings, dict(frame.items()))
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
