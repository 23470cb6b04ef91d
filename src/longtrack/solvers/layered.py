"""Closed form of the two-layer track (:mod:`longtrack.core.layered`): every closed-form load
convolved with the rail's and the sleepers' Green's functions, each a sum of three one-layer
kernels, and the maxima of the rail, the sleeper layer, the fastening and the ballast.

The search grid resolves every root whose term can matter.  A sleeper root so fast that its
grid would need more than :data:`FAST_POINTS` points (a stiff fastening: |r| ∝ √k_f) is left
unresolved, and what its terms can add to any maximum is bounded and added to the row's
estimates: |term| ≤ |θ|·Σ|coefficient·Res_j·r_j^q|·L, L = 2l_t for point loads (their weights
sum to the train) and 2/min(|r_j|, |r_j − iκ|) for loads of uniform pieces (two edges, each
term a primitive of the exponential).  Rows whose bound exceeds :data:`MAX_NEGLECTED` of the
maximum are 'unresolved'.  Behind the train, where three exponentials of the roots behind may
interfere, the grid runs on until the sleeper roots have decayed (at most l_t), and beyond its
end every quantity is bounded by the sum of its terms' moduli there (each decays further).
"""

from __future__ import annotations

import numpy as np

from longtrack.core.cases import Cases
from longtrack.core.layered import LAYERED_FIELDS, LayeredRoots, prepare_layered
from longtrack.core.maxima import MAX_SEARCH_POINTS, maximise, search_grid
from longtrack.core.solution import SUMMARY_FIELDS, summarise
from longtrack.core.statuses import STATUS_OK, STATUS_UNRESOLVED
from longtrack.loads.shapes import LoadDistribution

__all__ = ["summarise_layered", "layered_evaluator", "FAST_POINTS", "LAYERED_ESTIMATES",
           "MAX_NEGLECTED", "QUANTITIES"]

#: Most search points per case a root may ask for before it is bounded instead of resolved.
FAST_POINTS = 2**16
#: Largest bound, relative to the maximum, of what the unresolved roots may add to an 'ok' row
#: (the spectral solver's default tolerance).
MAX_NEGLECTED = 1e-4
#: The estimates of a two-layer row (relative), each a column.
LAYERED_ESTIMATES = ("error_estimate", "force_error_estimate", "cancellation_estimate",
                     "layer_error_estimate")
_MIN_POINTS = 64
_SPACING = 0.5
_TAIL_DECAYS = 6.0
_BLOCK_VALUES = 2**17

#: Each quantity as coefficients of (u, u', w, w') for the constant part and for the varying
#: part: name → callable(cases) → (static (4, n), dynamic (4, n)).  A time derivative at a
#: fixed point is iω − v·d/dξ.
QUANTITIES = {
    "rail": lambda c: _linear(c, rail=(1, 0)),
    "sleeper": lambda c: _linear(c, sleeper=(1, 0)),
    "relative": lambda c: _linear(c, rail=(1, 0), sleeper=(-1, 0)),
    "fastening": lambda c: _linear(c, rail=_spring(c, c.fastening_stiffness,
                                                   c.fastening_damping),
                                   sleeper=_spring(c, -c.fastening_stiffness,
                                                   -c.fastening_damping)),
    "ballast": lambda c: _linear(c, sleeper=_spring(c, c.foundation_stiffness,
                                                    c.foundation_damping)),
}


def _spring(cases: Cases, stiffness, damping):
    """k·x + c·ẋ as (coefficient of x, of x') for the constant and the varying part."""
    return ((stiffness, -damping * cases.speed),
            (stiffness + 1j * cases.omega * damping, -damping * cases.speed))


def _linear(cases: Cases, rail=None, sleeper=None):
    n = len(cases)
    static = np.zeros((4, n), dtype=complex)
    dynamic = np.zeros((4, n), dtype=complex)
    for offset, pair in ((0, rail), (2, sleeper)):
        if pair is None:
            continue
        if np.ndim(pair[0]) == 0 and not isinstance(pair[0], tuple):
            pair = ((pair[0], pair[1]), (pair[0], pair[1]))
        for target, (value, slope) in zip((static, dynamic), pair, strict=True):
            target[offset] = value
            target[offset + 1] = slope
    return static, dynamic


def layered_evaluator(cases: Cases, static: LayeredRoots, dynamic: LayeredRoots,
                      load: LoadDistribution, quantity: str = "rail", *,
                      kernel: int | None = None):
    """evaluate(ξ, orders) → [(d^q Q₀/dξ^q, d^q Q_U/dξ^q)] of a :data:`QUANTITIES` entry, as
    :func:`longtrack.solvers.closed.closed_evaluator` gives u₀ and U on one layer; with
    *kernel* (0–2) only that kernel's terms (:meth:`LayeredRoots.kernels`)."""
    coefficients = QUANTITIES[quantity](cases)
    half = cases.half_length
    kappa = cases.imperfection_wavenumber
    fields = [field for field, columns in (("rail", (0, 1)), ("sleeper", (2, 3)))
              if any(np.any(part[list(columns)] != 0) for part in coefficients)]
    slopes = any(np.any(part[[1, 3]] != 0) for part in coefficients)
    chosen = slice(None) if kernel is None else slice(kernel, kernel + 1)
    kernels = {(part, field): roots.kernels(field)[chosen] for part, roots in
               (("static", static), ("dynamic", dynamic)) for field in fields}
    loads = {"static": cases.theta0[:, None], "dynamic": cases.dtheta[:, None]}

    def convolve(part, kernel, xi, orders):
        if part == "static":
            return load.green_convolution(kernel, half, xi, orders)
        return load.dynamic_green_convolution(kernel, half, kappa, xi, orders)

    def evaluate(xi, orders):
        needed = sorted(set(orders) | ({q + 1 for q in orders} if slopes else set()))
        out = {}
        for part, weights in zip(("static", "dynamic"), coefficients, strict=True):
            total = [np.zeros(xi.shape, dtype=complex) for _ in orders]
            for field in fields:
                values = [sum(terms) for terms in zip(*(convolve(part, kernel, xi, needed)
                                                        for kernel in kernels[part, field]),
                                                      strict=True)]
                by_order = dict(zip(needed, values, strict=True))
                first = 0 if field == "rail" else 2
                for total_q, q in zip(total, orders, strict=True):
                    total_q += weights[first][:, None] * by_order[q]
                    if slopes:
                        total_q += weights[first + 1][:, None] * by_order[q + 1]
            out[part] = [loads[part] * value for value in total]
        return [(a.real, b) for a, b in zip(out["static"], out["dynamic"], strict=True)]

    return evaluate


def _neglected_bound(cases: Cases, roots: LayeredRoots, load, resolved, weights, order):
    """Per case, the most the unresolved roots' terms can add to |d^q Q/dξ^q| [per unit
    load] anywhere (module docstring); *weights* the quantity's (4, n) coefficients of one
    part.  A root behind the load adds, at ξ, a term from every load point (axle) or edge
    ahead of ξ, each decaying as e^{Re r·(ξ − ξ_k)}: their sum is at most
    max_i Σ_{k ≥ i} e^{−Re r·(ξ_k − ξ_i)} times one term."""
    bound = np.zeros(len(cases))
    phase = load.phase_wavenumber(cases.imperfection_wavenumber)
    points = load.axle_positions
    for j in range(1, 4):
        r = roots.roots[:, j]
        coefficient = np.abs((weights[0] + weights[1] * r) * roots.rail[:, j]
                             + (weights[2] + weights[3] * r) * roots.sleeper[:, j]) \
            * np.abs(r) ** order
        if points is not None:
            per_point = 2 * cases.half_length / len(points) * _pile_up(np.asarray(points),
                                                                       r.real)
        else:
            edges = np.stack([load.breakpoints(h) for h in cases.half_length])
            per_point = _pile_up(edges, r.real) / np.minimum(np.abs(r), np.abs(r - 1j * phase))
        bound += np.where(resolved[:, j], 0.0, coefficient * per_point)
    return bound


def _pile_up(positions, decay) -> np.ndarray:
    """max_i Σ_{k ≥ i} e^{−decay·(ξ_k − ξ_i)} per case over sorted *positions* ((p,) or (n, p))."""
    positions = np.sort(np.atleast_2d(positions), axis=1)
    gaps = positions[:, None, :] - positions[:, :, None]  # [i, k] = ξ_k − ξ_i
    with np.errstate(over="ignore"):
        terms = np.where(gaps >= 0, np.exp(-decay[:, None, None] * np.maximum(gaps, 0.0)), 0.0)
    return np.max(np.sum(terms, axis=2), axis=1)


def _resolution(cases: Cases, static: LayeredRoots, dynamic: LayeredRoots, load,
                fast_points: int):
    """(points per case, tail behind the train [m], resolved (n, 4) per part): the grid
    resolves every root needing at most *fast_points* points, and the slow ones in any case."""
    phase = load.phase_wavenumber(cases.imperfection_wavenumber)
    resolved = {}
    scale = np.zeros(len(cases))
    decay = np.full(len(cases), np.inf)
    for part, roots in (("static", static), ("dynamic", dynamic)):
        size = np.abs(roots.roots) + phase[:, None]
        with np.errstate(over="ignore", invalid="ignore"):
            needed = 4 * cases.half_length[:, None] * size / _SPACING
        slow = np.argsort(np.abs(roots.roots[:, 1:]), axis=1)[:, :1] + 1
        keep = needed <= fast_points
        keep[:, 0] = True
        np.put_along_axis(keep, slow, True, axis=1)
        resolved[part] = keep
        scale = np.maximum(scale, np.max(np.where(keep, size, 0.0), axis=1))
        fast = keep.copy()
        np.put_along_axis(fast, slow, False, axis=1)
        fast[:, 0] = False
        decay = np.minimum(decay, np.min(np.where(fast, roots.roots.real, np.inf), axis=1))
    tail = np.where(np.isfinite(decay), np.minimum(_TAIL_DECAYS / decay, cases.half_length),
                    0.0)
    with np.errstate(over="ignore", invalid="ignore"):
        needed = np.maximum(np.ceil((2 * cases.half_length + tail) * scale / _SPACING) + 1,
                            _MIN_POINTS)
    fits = np.isfinite(needed) & (needed <= MAX_SEARCH_POINTS)
    points = np.where(fits, 2 ** np.ceil(np.log2(np.where(fits, needed, 1))), 0)
    return points.astype(np.int64), tail, resolved


def summarise_layered(cases: Cases, load: LoadDistribution) -> dict:
    """Summary scalars of every two-layer case, closed form, vectorised: the rail's
    :data:`~longtrack.core.solution.SUMMARY_FIELDS`, the :data:`LAYERED_FIELDS`, the estimates
    :data:`LAYERED_ESTIMATES` (``error_estimate`` of the rail's displacement maxima,
    ``force_error_estimate`` of its force maxima, ``layer_error_estimate`` of the
    :data:`LAYERED_FIELDS`, each with what the unresolved roots and the region behind the grid
    may add; ``cancellation_estimate`` 0: nothing is matched), and ``status``."""
    n = len(cases)
    out = {name: np.full(n, np.nan) for name in (*SUMMARY_FIELDS, *LAYERED_FIELDS,
                                                 *LAYERED_ESTIMATES)}
    prepared = prepare_layered(cases, load)
    status, ok, sub = prepared.status, prepared.ok, prepared.cases
    static, dynamic = prepared.static, prepared.dynamic
    solvable = np.arange(len(sub))
    # First with the fast sleeper roots bounded; the rows whose bound is too large again with
    # every root resolved (up to MAX_SEARCH_POINTS), else 'unresolved'.
    for fast_points in (FAST_POINTS, MAX_SEARCH_POINTS):
        points, tail, resolved = _resolution(sub.subset(solvable), static.subset(solvable),
                                             dynamic.subset(solvable), load, fast_points)
        status[ok[solvable[points == 0]]] = STATUS_UNRESOLVED
        retry = []
        for size in sorted(set(points[points > 0].tolist())):
            index = np.flatnonzero(points == size)
            per_block = max(1, _BLOCK_VALUES // int(size))
            for start in range(0, index.size, per_block):
                group = solvable[index[start:start + per_block]]
                local = index[start:start + per_block]
                neglected = _summarise_block(
                    out, ok[group], sub.subset(group), static.subset(group),
                    dynamic.subset(group), load, int(size), tail[local],
                    {part: keep[local] for part, keep in resolved.items()})
                retry.extend(group[~(neglected <= MAX_NEGLECTED)].tolist())
        out["cancellation_estimate"][ok[solvable[points > 0]]] = 0.0
        solvable = np.asarray(retry, dtype=np.int64)
        if not solvable.size:
            break
    status[ok[solvable]] = STATUS_UNRESOLVED
    bad = status != STATUS_OK
    for name in (*SUMMARY_FIELDS, *LAYERED_FIELDS):
        out[name][bad] = np.nan
    out["status"] = status
    return out


def _maxima(evaluate, grid, order=0):
    """(static, dynamic, total) maxima of |Q₀|, |Q_U| and |Q₀| + |Q_U| (or of their slopes)."""
    (values,) = evaluate(grid, (order,))
    return tuple(maximise(evaluate, grid, order=order, static=static, dynamic=dynamic,
                          grid_values=values)
                 for static, dynamic in ((True, False), (False, True), (True, True)))


def _summarise_block(out, rows, cases, static, dynamic, load, size, tail, resolved):
    """Fill *out* at *rows* for one block of cases sharing a grid size; returns the largest
    bound, relative to its maximum, of what the unresolved roots may add."""
    half = cases.half_length
    breakpoints = np.stack([load.search_points(h) for h in half])
    grid = search_grid(-half - tail, half, size, breakpoints)
    rail = summarise(layered_evaluator(cases, static, dynamic, load), grid,
                     cases.axial_stiffness)
    for name in SUMMARY_FIELDS:
        out[name][rows] = rail[name]
    changes = {"error_estimate": [rail["max_search_change"]],
               "force_error_estimate": [rail["force_search_change"]],
               "layer_error_estimate": []}
    found = {}
    for quantity in ("sleeper", "relative", "fastening", "ballast"):
        maxima = _maxima(layered_evaluator(cases, static, dynamic, load, quantity), grid)
        found[quantity] = maxima
        changes["layer_error_estimate"].append(
            np.max([m.change / np.where(m.value > 0, m.value, 1.0) for m in maxima], axis=0))
    sleeper = found["sleeper"]
    out["sleeper_u_static_max"][rows] = sleeper[0].value
    out["sleeper_u_dyn_amp_max"][rows] = sleeper[1].value
    out["sleeper_u_total_max"][rows] = sleeper[2].value
    out["fastening_relative_max"][rows] = found["relative"][2].value
    out["fastening_force_max"][rows] = found["fastening"][2].value
    out["ballast_force_max"][rows] = found["ballast"][2].value
    # What the unresolved roots and the region behind the grid may add, relative to each maximum.
    checks = (("rail", 0, rail["u_total_max"], "error_estimate"),
              ("rail", 1, rail["N_total_max"] / cases.axial_stiffness, "force_error_estimate"),
              *((quantity, 0, found[quantity][2].value, "layer_error_estimate")
                for quantity in found))
    rear = (-half - tail)[:, None]
    worst = np.zeros(len(cases))
    for quantity, order, maximum, estimate in checks:
        static_w, dynamic_w = QUANTITIES[quantity](cases)
        neglected = (np.abs(cases.theta0) * _neglected_bound(cases, static, load,
                                                              resolved["static"], static_w,
                                                              order)
                     + np.abs(cases.dtheta) * _neglected_bound(cases, dynamic, load,
                                                                resolved["dynamic"], dynamic_w,
                                                                order))
        beyond = _rear_bound(cases, static, dynamic, load, quantity, order, rear)
        scale = np.where(maximum > 0, maximum, 1.0)
        changes[estimate].append((neglected + np.maximum(beyond - maximum, 0.0)) / scale)
        worst = np.maximum(worst, neglected / scale)
    for estimate, parts in changes.items():
        out[estimate][rows] = np.max(parts, axis=0)
    return worst


def _rear_bound(cases, static, dynamic, load, quantity, order, rear):
    """Σ over the three kernels of |their terms| at ξ = *rear* (n, 1), behind every load: there
    each kernel is one exponential of a root behind, decaying further back, so
    |d^q Q₀/dξ^q + Re(d^q Q_U/dξ^q·e^{iωt})| stays below this sum behind the grid."""
    total = np.zeros(len(cases))
    for kernel in range(3):
        evaluate = layered_evaluator(cases, static, dynamic, load, quantity, kernel=kernel)
        ((constant, varying),) = evaluate(rear, (order,))
        total += np.abs(constant[:, 0]) + np.abs(varying[:, 0])
    return total
