"""Vectorised load cases and the characteristic roots of the moving-frame equation (eq. 12).

A :class:`Cases` holds *n* load cases as 1-D arrays in SI units, so that every solver works on
many cases at once.  The steady response to a load ``θ(ξ)·e^{iωt}`` moving at speed *v* is
``u = Re(U(ξ)·e^{iωt})`` with

    −D·U'' − (c v + 2 i m v ω)·U' + (k − m ω² + i c ω)·U = θ(ξ),   D = EA − m v²       (eq. 12)

(the complex form of eq. 15, with U = U_c − i·U_s).  Its homogeneous solutions are e^{rξ} with
r a root of D r² + b r − a = 0, b = c v + 2 i m v ω, a = k − m ω² + i c ω.
"""

from __future__ import annotations

from dataclasses import dataclass, fields

import numpy as np

from longtrack.core.model import (
    Imperfection,
    Track,
    Train,
    critical_speed,
    cutoff_frequency,
    imperfection_wavenumber,
    load_frequency,
)
from longtrack.core.resistance import DEFAULT_ELASTIC_LIMIT
from longtrack.core.statuses import STATUS_OK, STATUS_RESONANT, STATUS_SUPERCRITICAL

__all__ = ["Cases", "Roots", "Prepared", "prepare", "validate_load", "characteristic_roots",
           "STATUS_OK",
           "STATUS_SUPERCRITICAL", "STATUS_RESONANT", "field_sign"]


_POSITIVE = ("youngs_modulus", "rail_area", "mass_per_length", "foundation_stiffness",
             "half_length", "loaded_stiffness", "elastic_limit")
_NONNEGATIVE = ("speed", "foundation_damping", "omega", "imperfection_wavenumber",
                "loaded_damping", "fastening_stiffness", "fastening_damping",
                "sleeper_layer_mass")


def field_sign(name: str) -> str:
    """What sign field *name* of :class:`Cases` may have: 'positive' (> 0), 'nonnegative'
    (≥ 0) or 'any' (the loads θ₀ and Δθ: braking or traction), the rule its constructor
    checks."""
    return "positive" if name in _POSITIVE else "nonnegative" if name in _NONNEGATIVE else "any"


@dataclass(frozen=True)
class Cases:
    """*n* load cases, each field a float64 array of shape (n,), SI units.

    Attributes
    ----------
    speed : v [m/s]
    youngs_modulus : E [Pa]
    rail_area : A, two rails [m²]
    mass_per_length : m [kg/m]
    foundation_stiffness : k [N/m²]
    foundation_damping : c [N·s/m²]
    half_length : l_t, half the train length [m]
    theta0 : θ₀, constant longitudinal load [N/m] (eq. 1)
    dtheta : Δθ, amplitude of the varying load [N/m] (eq. 2)
    omega : ω, circular frequency of the varying load [rad/s] (eq. 2)
    imperfection_wavenumber : κ = 2π/L_s, wavenumber of the imperfection [rad/m]; ω = κ v.
        Only loads whose points meet the imperfection at their own phase read it.
    loaded_stiffness : k_L, foundation stiffness under the train [N/m²] (UIC 774-3's loaded
        track, :mod:`longtrack.solvers.segmented`); None: the same as k (the paper's uniform track).
    loaded_damping : c_L, foundation damping under the train [N·s/m²]; None: the same as c.
    elastic_limit : u₀, elastic limit of the track's resistance [m] (UIC 774-3, default 2 mm):
        the bilinear track slips at r_max = k·u₀ (k_L·u₀ under the train); the linear
        foundations hold while max|u| ≤ u₀.
    fastening_stiffness : k_f, the fastenings' longitudinal stiffness per metre of track, both
        rails [N/m²]; 0 (the default): no fastening layer, the paper's one-layer track.  Where
        it is > 0 the track has two layers (:mod:`longtrack.core.layered`): k, c are then the
        sleeper–ballast interface's.
    fastening_damping : c_f, the fastenings' damping per metre of track [N·s/m²].
    sleeper_layer_mass : m_s, the sleeper layer's share of m [kg/m] (0 < m_s < m where the
        track has two layers: the rails carry m_r = m − m_s).
    """

    speed: np.ndarray
    youngs_modulus: np.ndarray
    rail_area: np.ndarray
    mass_per_length: np.ndarray
    foundation_stiffness: np.ndarray
    foundation_damping: np.ndarray
    half_length: np.ndarray
    theta0: np.ndarray
    dtheta: np.ndarray
    omega: np.ndarray
    imperfection_wavenumber: np.ndarray = 0.0
    loaded_stiffness: np.ndarray | None = None
    loaded_damping: np.ndarray | None = None
    elastic_limit: np.ndarray = DEFAULT_ELASTIC_LIMIT
    fastening_stiffness: np.ndarray = 0.0
    fastening_damping: np.ndarray = 0.0
    sleeper_layer_mass: np.ndarray = 0.0

    def __post_init__(self) -> None:
        if self.loaded_stiffness is None:
            object.__setattr__(self, "loaded_stiffness", self.foundation_stiffness)
        if self.loaded_damping is None:
            object.__setattr__(self, "loaded_damping", self.foundation_damping)
        arrays = np.broadcast_arrays(
            *(np.asarray(getattr(self, f.name), dtype=float) for f in fields(self))
        )
        for f, array in zip(fields(self), arrays, strict=True):
            array = np.ascontiguousarray(np.atleast_1d(array).ravel())
            bad = ~np.isfinite(array)
            if f.name in _POSITIVE:
                bad |= array <= 0
            elif f.name in _NONNEGATIVE:
                bad |= array < 0
            if bad.any():
                allowed = "> 0" if f.name in _POSITIVE else ">= 0" if f.name in _NONNEGATIVE \
                    else "finite"
                raise ValueError(
                    f"{f.name} must be finite{'' if allowed == 'finite' else ' and ' + allowed}"
                    f"; case {int(np.argmax(bad))} has {float(array[np.argmax(bad)])!r}"
                )
            object.__setattr__(self, f.name, array)
        layered = self.fastening_stiffness > 0
        split = layered & ~((self.sleeper_layer_mass > 0)
                            & (self.sleeper_layer_mass < self.mass_per_length))
        if split.any():
            case = int(np.argmax(split))
            raise ValueError(
                f"sleeper_layer_mass must be > 0 and below mass_per_length on a two-layer track "
                f"(fastening_stiffness > 0): case {case} has sleeper_layer_mass "
                f"{float(self.sleeper_layer_mass[case])!r} kg/m and mass_per_length "
                f"{float(self.mass_per_length[case])!r} kg/m")

    @classmethod
    def from_model(
        cls,
        track: Track,
        train: Train,
        speed,
        imperfection: Imperfection | None = None,
        *,
        omega=None,
        dtheta=None,
        theta0=None,
    ) -> Cases:
        """Cases for one track and train at one or more speeds [m/s].

        ω comes from *omega* [rad/s] if given, else from the imperfection (eq. 2), else 0; Δθ
        from *dtheta* [N/m], else from the imperfection (eq. 2), else 0; θ₀ from *theta0* [N/m]
        or the train (eq. 1); κ = 2π/L_s from the imperfection, else ω/v (0 at rest).
        """
        if imperfection is not None:
            kappa = imperfection_wavenumber(imperfection.length)
        else:
            with np.errstate(divide="ignore", invalid="ignore"):
                kappa = np.where(np.asarray(speed) > 0,
                                 np.divide(0.0 if omega is None else omega, speed), 0.0)
        if omega is None:
            omega = 0.0 if imperfection is None else load_frequency(speed, imperfection.length)
        if dtheta is None:
            dtheta = 0.0 if imperfection is None else imperfection.dtheta
        return cls(
            speed=speed,
            youngs_modulus=track.youngs_modulus,
            rail_area=track.rail_area,
            mass_per_length=track.mass_per_length,
            foundation_stiffness=track.foundation_stiffness,
            foundation_damping=track.foundation_damping,
            half_length=train.half_length,
            theta0=train.theta0 if theta0 is None else theta0,
            dtheta=dtheta,
            omega=omega,
            imperfection_wavenumber=kappa,
        )

    def __len__(self) -> int:
        return self.speed.shape[0]

    def subset(self, index) -> Cases:
        """The cases selected by *index* (boolean mask or integer array): the arrays were
        checked when these cases were made, so the selection is not checked again (a search
        subsets its cases many times)."""
        index = np.asarray(index)
        if index.ndim != 1:
            raise ValueError("a subset of cases is selected by a 1-D mask or index array")
        picked = object.__new__(Cases)
        for name in _FIELD_NAMES:
            object.__setattr__(picked, name, getattr(self, name)[index])
        return picked

    @property
    def segmented(self) -> np.ndarray:
        """Whether each case's foundation under the train differs from that outside it."""
        return ((self.loaded_stiffness != self.foundation_stiffness)
                | (self.loaded_damping != self.foundation_damping))

    @property
    def layered(self) -> np.ndarray:
        """Whether each case's track has two layers (fastenings on a sleeper layer)."""
        return self.fastening_stiffness > 0

    @property
    def rail_mass(self) -> np.ndarray:
        """m_r = m − m_s [kg/m]: the rails' mass (all of m on a one-layer track)."""
        return self.mass_per_length - self.sleeper_layer_mass

    @property
    def axial_stiffness(self) -> np.ndarray:
        """EA [N]."""
        return self.youngs_modulus * self.rail_area

    @property
    def effective_stiffness(self) -> np.ndarray:
        """D = EA − m v² [N]; positive below the critical speed (eqs. 5–7)."""
        return self.axial_stiffness - self.mass_per_length * self.speed**2

    @property
    def critical_speed(self) -> np.ndarray:
        """v_cr = √(EA/m) [m/s] (eq. 7)."""
        return critical_speed(self.axial_stiffness, self.mass_per_length)

    @property
    def cutoff_frequency(self) -> np.ndarray:
        """ω₀ = √(k/m) [rad/s]."""
        return cutoff_frequency(self.foundation_stiffness, self.mass_per_length)

    def status(self) -> np.ndarray:
        """Per-case status: 'ok', 'supercritical' (v ≥ v_cr) or 'resonant' (undamped, ω = ω_c)."""
        return prepare(self).status


#: The fields of :class:`Cases`, in order.
_FIELD_NAMES = tuple(f.name for f in fields(Cases))


@dataclass(frozen=True)
class Prepared:
    """Cases sorted out for a solver: the status of all, and the roots of those with status
    'ok' (each computed once).

    Attributes
    ----------
    status : object array (n,)
        'ok', 'supercritical' or 'resonant'.
    ok : int array
        Indices of the cases with status 'ok'.
    cases : Cases
        Those cases.
    static, dynamic : Roots
        Their characteristic roots for ω = 0 (constant part) and for their ω (varying part)
        (:class:`~longtrack.core.layered.LayeredRoots` on a two-layer track).
    """

    status: np.ndarray
    ok: np.ndarray
    cases: Cases
    static: Roots
    dynamic: Roots


def prepare(cases: Cases, load=None) -> Prepared:
    """Status of every case and the roots of the solvable ones; *load*, if given, is checked
    against every train length (its ``validate``).  The one-layer track's: on either,
    :func:`longtrack.core.layered.prepare_track`."""
    status = np.full(len(cases), STATUS_OK, dtype=object)
    subcritical = np.flatnonzero(cases.effective_stiffness > 0)
    status[cases.effective_stiffness <= 0] = STATUS_SUPERCRITICAL
    sub = cases.subset(subcritical)
    static = characteristic_roots(sub, np.zeros(len(sub)))
    dynamic = characteristic_roots(sub, sub.omega)
    resonant = static.degenerate | dynamic.degenerate
    status[subcritical[resonant]] = STATUS_RESONANT
    keep = np.flatnonzero(~resonant)
    prepared = Prepared(status=status, ok=subcritical[keep], cases=sub.subset(keep),
                        static=static.subset(keep), dynamic=dynamic.subset(keep))
    validate_load(prepared.cases, load)
    return prepared


def validate_load(cases: Cases, load) -> None:
    """*load*'s ``validate`` for every train length of *cases* (nothing if *load* is None)."""
    if load is not None:
        # Each train length once, in order (not np.unique: it loads numpy.ma, 40 ms a command).
        for half_length in dict.fromkeys(cases.half_length.tolist()):
            load.validate(half_length)


@dataclass(frozen=True)
class Roots:
    """Roots of D r² + b r − a = 0 for each case, split by the side they describe.

    Attributes
    ----------
    behind : complex (n,)
        r₊ with Re r₊ > 0: the solution e^{r₊ξ} behind the load (ξ → −∞).
    ahead : complex (n,)
        r₋ with Re r₋ < 0: the solution e^{r₋ξ} ahead of the load (ξ → +∞).
    effective_stiffness : float (n,)
        D = EA − m v² [N].
    dynamic_stiffness : complex (n,)
        a = k − m ω² + i c ω [N/m²]; the response to a uniform load far inside it is θ/a.
    first_order : complex (n,)
        b = c v + 2 i m v ω [N/m], the coefficient of U′ in eq. (12).
    degenerate : bool (n,)
        r₊ = r₋ within rounding (undamped resonance, ω = ω_c(v)): no bounded steady state.
    """

    behind: np.ndarray
    ahead: np.ndarray
    effective_stiffness: np.ndarray
    dynamic_stiffness: np.ndarray
    first_order: np.ndarray
    degenerate: np.ndarray

    def subset(self, index) -> Roots:
        """The roots of the cases selected by *index*."""
        return Roots(**{f.name: getattr(self, f.name)[index] for f in fields(self)})

    @property
    def green_amplitude(self) -> np.ndarray:
        """G(0) = 1/(D·(r₊ − r₋)) [m/N]: the Green's function of eq. (12) is
        G(x) = G(0)·e^{r₋x} for x > 0 and G(0)·e^{r₊x} for x < 0 (x = ξ − ξ_load)."""
        with np.errstate(divide="ignore", invalid="ignore"):
            return 1.0 / (self.effective_stiffness * (self.behind - self.ahead))

    @property
    def slowest_decay(self) -> np.ndarray:
        """min(Re r₊, −Re r₋) [1/m]: the slowest spatial decay of the response."""
        return np.minimum(self.behind.real, -self.ahead.real)

    @property
    def largest_wavenumber(self) -> np.ndarray:
        """max(|r₊|, |r₋|) [1/m]: the shortest length scale of the response."""
        return np.maximum(np.abs(self.behind), np.abs(self.ahead))


def characteristic_roots(cases: Cases, omega) -> Roots:
    """Roots of the characteristic equation of eq. (12) for frequency *omega* [rad/s].

    For c > 0 no root lies on the imaginary axis, so one decays on each side.  For c = 0 and
    ω > ω_c(v) both roots are imaginary (waves radiate); each is assigned to the side it moves
    to as c → 0⁺ (limiting absorption): with r = iκ, dr/dc = −(vκ − ω)/(2(Dκ + m v ω)) at c = 0.
    Must be called only for cases with v < v_cr.
    """
    omega = np.asarray(omega, dtype=float)
    v, m, c = cases.speed, cases.mass_per_length, cases.foundation_damping
    d = cases.effective_stiffness
    b = c * v + 2j * m * v * omega
    a = cases.foundation_stiffness - m * omega**2 + 1j * c * omega
    sqrt_disc = np.sqrt(b * b + 4 * d * a)
    # Stable quadratic formula: pick the sign that avoids cancellation in −b ∓ √disc.
    sign = np.where((np.conj(b) * sqrt_disc).real >= 0, 1.0, -1.0)
    q = -0.5 * (b + sign * sqrt_disc)
    first = q / d
    with np.errstate(divide="ignore", invalid="ignore"):
        second = np.where(q != 0, -a / q, -first)
    key_first = first.real
    key_second = second.real
    undamped = c == 0
    if undamped.any():
        # Limiting absorption: the sign of d(Re r)/dc at c = 0 decides the side.
        def absorption_key(root):
            kappa = root.imag
            with np.errstate(divide="ignore", invalid="ignore"):
                return -(v * kappa - omega) / (d * kappa + m * v * omega)

        on_axis = undamped & (np.abs(first.real) <= 1e-14 * np.abs(first))
        key_first = np.where(on_axis, absorption_key(first), key_first)
        key_second = np.where(on_axis, absorption_key(second), key_second)
    first_behind = key_first > key_second
    behind = np.where(first_behind, first, second)
    ahead = np.where(first_behind, second, first)
    # Coincident within rounding: the gap of two roots grows like the square root of the
    # discriminant, so rounding in it leaves them ~1e-8 apart; 1e-6 means |ω − ω_c| ≲ 1e-12 ω_c.
    degenerate = np.abs(behind - ahead) <= 1e-6 * np.maximum(np.abs(behind), np.abs(ahead))
    return Roots(behind=behind, ahead=ahead, effective_stiffness=d, dynamic_stiffness=a,
                 first_order=b, degenerate=degenerate)
