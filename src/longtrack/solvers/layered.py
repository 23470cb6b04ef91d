"""Closed form of the two-layer track (:mod:`longtrack.core.layered`): every closed-form load
convolved with the rail's and the sleepers' Green's functions, each a sum of three one-layer
kernels, and the maxima of the rail, the sleeper layer, the fastening and the ballast.

The search grid is coarse over the train, resolving the root ahead, the slowest root behind and
every root needing at most :data:`FAST_POINTS` points over the train; the sleeper layer's fast
roots are first bounded: |term| ≤ |θ|·|Σ coefficient·Res_j·r_j^q|·L, L the train's weight of
point loads (2l_t) or the edges' 1/min(|r_j|, |r_j − iκ|) for loads of uniform pieces, the
terms of several load points piled up by their decay.  Where a bound exceeds its group's
:data:`MAX_NEGLECTED` of the maximum (the rail's maxima, or the layers'), the case is solved
again with them resolved too, on patches: their terms start at an edge or an axle and decay
behind it, so a fine grid over :data:`_PATCH_DECAYS` decay lengths behind each holds them, and
beyond it they are bounded (or, where the patches would cost more, on a fine grid over the
whole train); a case whose bounds still exceed them is 'unresolved'.  The bounds are part of
the estimates.  Behind the train, where three exponentials of the roots behind may
interfere, the grid runs on over the patch behind the rear edge (at most l_t), and beyond its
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
           "MAX_ESTIMATE",
           "MAX_NEGLECTED", "QUANTITIES"]

#: Most search points per case a sleeper root may ask for on the first pass (bounded beyond).
FAST_POINTS = 2**12
#: Largest bound, relative to its maximum, of what unresolved roots may add to a maximum, by
#: estimate: the rail's 10⁻⁷, the layers' 10⁻⁴.
MAX_NEGLECTED = {"error_estimate": 1e-7, "force_error_estimate": 1e-7,
                 "layer_error_estimate": 1e-4}
#: Largest estimate of an 'ok' row: beyond it the maximum is not found (an undamped track whose
#: waves beat behind the train); at a kink under a point load the search's last Newton change
#: reaches 10⁻⁴ while the maximum is right (``tests/test_layered.py``, a dense grid's search).
MAX_ESTIMATE = 1e-2
#: The estimates of a two-layer row (relative), each a column.
LAYERED_ESTIMATES = ("error_estimate", "force_error_estimate", "cancellation_estimate",
                     "layer_error_estimate")
_MIN_POINTS = 64
_SPACING = 0.5
#: Decay lengths of the slowest resolved sleeper root a patch behind each edge or axle spans
#: (its terms beyond are below e⁻²⁵ ≈ 1.4·10⁻¹¹ of their start, and bounded).
_PATCH_DECAYS = 25.0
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
    """(static, dynamic) (4, n) coefficients of (u, u', w, w'); a field's (value, slope) pair
    the same in both parts, or a pair of such pairs (:func:`_spring`)."""
    static, dynamic = (np.zeros((4, len(cases)), dtype=complex) for _ in range(2))
    for offset, pair in ((0, rail), (2, sleeper)):
        if pair is not None:
            pair = pair if isinstance(pair[0], tuple) else (pair, pair)
            for target, (value, slope) in zip((static, dynamic), pair, strict=True):
                target[offset], target[offset + 1] = value, slope
    return static, dynamic


def kernel_convolutions(cases: Cases, static: LayeredRoots, dynamic: LayeredRoots,
                        load: LoadDistribution, xi, orders, kernels=(0, 1, 2)) -> dict:
    """{(part, j): {q: d^q/dξ^q (K_j * load)} for q in *orders*} at *xi* (n, p), part 'static' (the
    constant load's shape, ω = 0) or 'dynamic' (the varying load's), per unit load: every
    quantity of either layer is a combination of these (:func:`combine`)."""
    half = cases.half_length
    out = {}
    for part, roots in (("static", static), ("dynamic", dynamic)):
        units = roots.kernels()
        for j in kernels:
            if part == "static":
                values = load.green_convolution(units[j], half, xi, orders)
            else:
                values = load.dynamic_green_convolution(
                    units[j], half, cases.imperfection_wavenumber, xi, orders)
            out[part, j] = dict(zip(orders, values, strict=True))
    return out


def combine(cases: Cases, static: LayeredRoots, dynamic: LayeredRoots, convolutions: dict,
            quantity: str, orders) -> list[tuple[np.ndarray, np.ndarray]]:
    """[(d^q Q₀/dξ^q, d^q Q_U/dξ^q) for q in *orders*] of a :data:`QUANTITIES` entry from the
    kernels' convolutions (which must hold the orders q and q + 1), times θ₀ and Δθ: with
    Q = w₀u + w₁u' + w₂w + w₃w',
    Q⁽ᵠ⁾ = Σ_j [(w₀g_j^u + w₂g_j^w)·K_j⁽ᵠ⁾ + (w₁g_j^u + w₃g_j^w)·K_j⁽ᵠ⁺¹⁾]."""
    coefficients = QUANTITIES[quantity](cases)
    kernels = sorted({j for _, j in convolutions})
    out = {}
    for part, roots, weights, load in (("static", static, coefficients[0], cases.theta0),
                                       ("dynamic", dynamic, coefficients[1], cases.dtheta)):
        rail, sleeper = roots.weights("rail"), roots.weights("sleeper")
        value = (weights[0][:, None] * rail + weights[2][:, None] * sleeper)
        slope = (weights[1][:, None] * rail + weights[3][:, None] * sleeper)
        totals = []
        for q in orders:
            total = 0.0
            for j in kernels:
                by_order = convolutions[part, j]
                total = total + value[:, j:j + 1] * by_order[q]
                if np.any(slope[:, j] != 0):
                    total = total + slope[:, j:j + 1] * by_order[q + 1]
            totals.append(load[:, None] * total)
        out[part] = totals
    return [(a.real, b) for a, b in zip(out["static"], out["dynamic"], strict=True)]


def layered_evaluator(cases: Cases, static: LayeredRoots, dynamic: LayeredRoots,
                      load: LoadDistribution, quantity: str = "rail", *,
                      kernel: int | None = None):
    """evaluate(ξ, orders) → [(d^q Q₀/dξ^q, d^q Q_U/dξ^q)] of a :data:`QUANTITIES` entry, as
    :func:`longtrack.solvers.closed.closed_evaluator` gives u₀ and U on one layer; with
    *kernel* (0–2) only that kernel's terms (:meth:`LayeredRoots.kernels`)."""
    kernels = (0, 1, 2) if kernel is None else (kernel,)
    roots = static, dynamic

    def evaluate(xi, orders, static=True, dynamic=True):  # both parts, whatever is asked
        needed = sorted(set(orders) | {q + 1 for q in orders})
        convolutions = kernel_convolutions(cases, *roots, load, xi, needed, kernels)
        return combine(cases, *roots, convolutions, quantity, orders)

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
    edges = None if points is not None else np.stack([load.breakpoints(h)
                                                      for h in cases.half_length])
    for j in range(1, 4):
        r = roots.roots[:, j]
        coefficient = np.abs((weights[0] + weights[1] * r) * roots.rail[:, j]
                             + (weights[2] + weights[3] * r) * roots.sleeper[:, j]) \
            * np.abs(r) ** order
        if points is not None:
            per_point = 2 * cases.half_length / len(points) * _pile_up(np.asarray(points),
                                                                       r.real)
        else:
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
                fast_points: int) -> dict:
    """The search grid of each case: ``coarse`` points over [−l_t − ``length``, l_t] and
    ``patch`` points over ``length`` [m] behind each of the load's breakpoints (0: no
    patches), with ``resolved`` (n, 4) per part (the roots the grid follows), ``fast`` (n, 4)
    per part (those of them on the patches) and ``decay`` [1/m], the slowest decay of a fast
    root.  The coarse grid follows the roots of :func:`_slow`; a sleeper root needing at most
    *fast_points* points over the train is followed too, on patches: its terms start at an
    edge or an axle and decay behind it, so a patch of :data:`_PATCH_DECAYS` decay lengths
    holds them (beyond, they are bounded); where the patches would take more points than the
    train at their spacing, the coarse grid takes the patches' spacing and there are none."""
    resolved, fast_roots = {}, {}
    coarse = np.zeros(len(cases))
    fine = np.zeros(len(cases))
    decay = np.full(len(cases), np.inf)
    for part, roots in (("static", static), ("dynamic", dynamic)):
        size = np.abs(roots.roots) + load.phase_wavenumber(cases.imperfection_wavenumber)[:, None]
        with np.errstate(over="ignore", invalid="ignore"):
            needed = 4 * cases.half_length[:, None] * size / _SPACING  # points over the train
        slow = _slow(roots, needed)
        keep = slow | (needed <= fast_points)
        resolved[part] = keep
        coarse = np.maximum(coarse, np.max(np.where(slow, size, 0.0), axis=1))
        fast = fast_roots[part] = keep & ~slow
        fine = np.maximum(fine, np.max(np.where(fast, size, 0.0), axis=1))
        decay = np.minimum(decay, np.min(np.where(fast, roots.roots.real, np.inf), axis=1))
    count = len(load.breakpoints(float(cases.half_length[0]))) if len(cases) else 0
    with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
        length = np.where(np.isfinite(decay),
                          np.minimum(_PATCH_DECAYS / decay, cases.half_length), 0.0)
        span = 2 * cases.half_length + length
        patch = np.where(length > 0, _power_of_two(length * fine / _SPACING + 1), 0)
        whole = _power_of_two(span * np.maximum(coarse, fine) / _SPACING + 1)
        # patches only where they are cheaper than the train at their spacing
        patched = count * patch < whole
        coarse_points = np.where(patched, _power_of_two(span * coarse / _SPACING + 1), whole)
    patch = np.where(patched, patch, 0)
    fits = np.isfinite(coarse_points) & (coarse_points + count * patch <= MAX_SEARCH_POINTS)
    coarse_points, patch = (np.where(fits, points, 0).astype(np.int64)
                            for points in (coarse_points, patch))
    return {"coarse": coarse_points, "patch": patch, "points": coarse_points + count * patch,
            "length": length, "resolved": resolved, "fast": fast_roots, "decay": decay}


def _power_of_two(needed):
    """The next power of two of *needed* points, at least _MIN_POINTS (inf stays inf)."""
    needed = np.maximum(np.asarray(needed, dtype=float), _MIN_POINTS)
    with np.errstate(over="ignore", invalid="ignore"):
        return np.where(np.isfinite(needed), 2.0 ** np.ceil(np.log2(
            np.where(np.isfinite(needed), needed, 1.0))), np.inf)


def _patched_grid(cases: Cases, load, coarse: int, patch: int, length) -> np.ndarray:
    """(n, p) sorted search grid: *coarse* points over [−l_t − length, l_t], *patch* points
    over [ξ_k − length, ξ_k] behind each breakpoint ξ_k of the load, and the load's search
    points (:meth:`~longtrack.loads.shapes.LoadDistribution.search_points`)."""
    half = cases.half_length
    lower = -half - length
    parts = [search_grid(lower, half, coarse)]
    if patch:
        edges = np.stack([load.breakpoints(h) for h in half])
        steps = np.linspace(-1.0, 0.0, patch)
        parts.append((edges[:, :, None] + length[:, None, None] * steps).reshape(len(cases), -1))
    grid = np.concatenate(parts, axis=1)
    grid = np.maximum(grid, lower[:, None])
    search = np.stack([load.search_points(h) for h in half])
    return np.sort(np.concatenate([grid, search], axis=1), axis=1)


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
        plan = _resolution(sub.subset(solvable), static.subset(solvable),
                           dynamic.subset(solvable), load, fast_points)
        sizes = plan["points"]
        status[ok[solvable[sizes == 0]]] = STATUS_UNRESOLVED
        retry = []
        for coarse, patch in sorted({(int(c), int(p)) for c, p, size
                                     in zip(plan["coarse"], plan["patch"], sizes,
                                            strict=True) if size > 0}):
            index = np.flatnonzero((plan["coarse"] == coarse) & (plan["patch"] == patch))
            per_block = max(1, _BLOCK_VALUES // int(sizes[index[0]]))
            for start in range(0, index.size, per_block):
                local = index[start:start + per_block]
                group = solvable[local]
                within = _summarise_block(
                    out, ok[group], sub.subset(group), static.subset(group),
                    dynamic.subset(group), load, (coarse, patch),
                    {key: value[local] for key, value in plan.items()
                     if key not in ("resolved", "fast")},
                    {part: keep[local] for part, keep in plan["resolved"].items()},
                    {part: fast[local] for part, fast in plan["fast"].items()})
                retry.extend(group[~within].tolist())
        out["cancellation_estimate"][ok[solvable[sizes > 0]]] = 0.0
        solvable = np.asarray(retry, dtype=np.int64)
        if not solvable.size:
            break
    status[ok[solvable]] = STATUS_UNRESOLVED
    # A row is 'ok' only while every estimate is within MAX_ESTIMATE (NaN never is).
    worst = np.max([out[name] for name in LAYERED_ESTIMATES], axis=0)
    status[(status == STATUS_OK) & ~(worst <= MAX_ESTIMATE)] = STATUS_UNRESOLVED
    bad = status != STATUS_OK
    for name in (*SUMMARY_FIELDS, *LAYERED_FIELDS):
        out[name][bad] = np.nan
    out["status"] = status
    return out


def _slow(roots: LayeredRoots, needed: np.ndarray) -> np.ndarray:
    """(n, 4): the roots the coarse grid resolves: the root ahead, the slowest root behind and
    every other that takes at most :data:`FAST_POINTS` points over the train (*needed*; near
    the sleeper layer's resonance one of its roots is as slow as the rail's)."""
    slow = needed <= FAST_POINTS
    slow[:, 0] = True
    np.put_along_axis(slow, np.argsort(np.abs(roots.roots[:, 1:]), axis=1)[:, :1] + 1, True,
                      axis=1)
    return slow


def _maxima(evaluate, grid, values, parts):
    """The maxima of |Q₀|, |Q_U| and |Q₀| + |Q_U| (each where *parts* names it: 'static',
    'dynamic', 'total'), *values* (Q₀, Q_U) on the grid."""
    flags = {"static": (True, False), "dynamic": (False, True), "total": (True, True)}
    return {part: maximise(evaluate, grid, static=flags[part][0], dynamic=flags[part][1],
                           grid_values=values) for part in parts}


def _summarise_block(out, rows, cases, static, dynamic, load, sizes, plan, resolved, fast):
    """Fill *out* at *rows* for one block of cases sharing their grids' *sizes* (coarse,
    patch); returns whether each case's unresolved roots, and its *fast* roots beyond their
    patches, may add no more than :data:`MAX_NEGLECTED` to its maxima."""
    half = cases.half_length
    length = plan["length"]
    grid = _patched_grid(cases, load, *sizes, length)
    # beyond a patch a resolved sleeper root's terms are at most e^{−decay·length} of their most
    beyond = (np.exp(-plan["decay"] * length) if sizes[1] else np.zeros(len(cases)))
    # Every quantity's grid values from one set of the kernels' convolutions.
    on_grid = kernel_convolutions(cases, static, dynamic, load, grid, (0, 1))
    rail = summarise(layered_evaluator(cases, static, dynamic, load), grid,
                     cases.axial_stiffness,
                     grid_values=combine(cases, static, dynamic, on_grid, "rail", (0, 1)))
    for name in SUMMARY_FIELDS:
        out[name][rows] = rail[name]
    changes = {"error_estimate": [rail["max_search_change"]],
               "force_error_estimate": [rail["force_search_change"]],
               "layer_error_estimate": []}
    found = {}
    for quantity, parts in (("sleeper", ("static", "dynamic", "total")),
                            ("relative", ("total",)), ("fastening", ("total",)),
                            ("ballast", ("total",))):
        maxima = _maxima(layered_evaluator(cases, static, dynamic, load, quantity), grid,
                         combine(cases, static, dynamic, on_grid, quantity, (0,))[0], parts)
        found[quantity] = maxima
        changes["layer_error_estimate"].append(
            np.max([m.change / np.where(m.value > 0, m.value, 1.0) for m in maxima.values()],
                   axis=0))
    sleeper = found["sleeper"]
    out["sleeper_u_static_max"][rows] = sleeper["static"].value
    out["sleeper_u_dyn_amp_max"][rows] = sleeper["dynamic"].value
    out["sleeper_u_total_max"][rows] = sleeper["total"].value
    out["fastening_relative_max"][rows] = found["relative"]["total"].value
    out["fastening_force_max"][rows] = found["fastening"]["total"].value
    out["ballast_force_max"][rows] = found["ballast"]["total"].value
    # What the unresolved roots and the region behind the grid may add, relative to each maximum.
    checks = (("rail", 0, rail["u_total_max"], "error_estimate"),
              ("rail", 1, rail["N_total_max"] / cases.axial_stiffness, "force_error_estimate"),
              *((quantity, 0, found[quantity]["total"].value, "layer_error_estimate")
                for quantity in found))
    rear = (-half - length)[:, None]
    within = np.ones(len(cases), dtype=bool)
    for quantity, order, maximum, estimate in checks:
        static_w, dynamic_w = QUANTITIES[quantity](cases)
        neglected = sum(np.abs(amplitude) * (
            _neglected_bound(cases, roots, load, resolved[part], weights, order)
            + beyond * _neglected_bound(cases, roots, load, ~fast[part], weights, order))
            for part, roots, weights, amplitude in (
                ("static", static, static_w, cases.theta0),
                ("dynamic", dynamic, dynamic_w, cases.dtheta)))
        outside = _rear_bound(cases, static, dynamic, load, quantity, order, rear)
        scale = np.where(maximum > 0, maximum, 1.0)
        changes[estimate].append((neglected + np.maximum(outside - maximum, 0.0)) / scale)
        within &= neglected / scale <= MAX_NEGLECTED[estimate]
    for estimate, parts in changes.items():
        out[estimate][rows] = np.max(parts, axis=0)
    return within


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
