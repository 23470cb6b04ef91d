"""Random vertical track irregularity: spectra and wavelength bands.

Conventions
-----------
Every spectrum here is stored **one-sided** over the wavenumber Ω ≥ 0 in **rad/m**, in
m²/(rad/m), so that the variance of the profile z(x) [m] over a band is

    σ_z² = ∫_{Ω₁}^{Ω₂} S(Ω) dΩ,            Ω = 2π/λ, λ the wavelength [m].

The same spectrum per cycle/m is S_f(f) = 2π·S(2πf) (:func:`per_cycle_per_metre`), and its
two-sided form over −∞ < Ω < ∞ is S(|Ω|)/2 (:func:`two_sided`); both integrate to the same
variance (tested).  What the sources use:

* German low/high-disturbance spectra (ORE B176 / ERRI, as written by Claus & Schiehlen, 1998,
  and the vehicle-dynamics literature after them): S(Ω) = A_v·Ω_c²/((Ω² + Ω_r²)(Ω² + Ω_c²)),
  Ω in rad/m, S in m²/(rad/m), A_v in m²·rad/m; one-sided.
* FRA track classes 1–6 (US Federal Railroad Administration, as given by Hamid & Yang, 1981, and
  Garg & Dukkipati, 1984): S(Ω) = k·A_v·Ω_c²/(Ω²(Ω² + Ω_c²)), Ω in rad/m, A_v in cm²·rad/m
  (stored here ×10⁻⁴ in m²·rad/m), k = 0.25; one-sided.  Public code often inserts the
  wavenumber in cycles/m into this rad/m formula, or drops the cm² → m² factor: both change the
  variance by orders of magnitude.

These conventions are taken from the secondary literature above; the original ORE and FRA
documents were not available to check them.  Each is one field of the spectrum's entry in
:data:`SPECTRA`, and a two-sided reading halves every variance here (RMS ÷ √2).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from longtrack.core.registry import Registry

__all__ = ["Spectrum", "GermanSpectrum", "FraSpectrum", "SPECTRA", "per_cycle_per_metre",
           "two_sided", "Band", "BANDS", "band"]


@dataclass(frozen=True)
class Spectrum:
    """A one-sided vertical-profile PSD over Ω [rad/m], in m²/(rad/m).

    Attributes
    ----------
    description : str
        What it is and where it comes from, with its convention.
    """

    description: str

    def density(self, wavenumber) -> np.ndarray:
        """S(Ω) [m²/(rad/m)] at Ω [rad/m] (one-sided)."""
        raise NotImplementedError

    def variance(self, lower: float, upper: float) -> float:
        """∫_lower^upper S(Ω) dΩ [m²] in closed form, Ω₁ = *lower*, Ω₂ = *upper* [rad/m]."""
        raise NotImplementedError


@dataclass(frozen=True)
class GermanSpectrum(Spectrum):
    """S(Ω) = A_v·Ω_c²/((Ω² + Ω_r²)(Ω² + Ω_c²)): A_v [m²·rad/m], Ω_c, Ω_r [rad/m]."""

    amplitude: float = 0.0
    cutoff: float = 0.8246
    low: float = 0.0206

    def density(self, wavenumber):
        omega2 = np.square(wavenumber)
        return self.amplitude * self.cutoff**2 / ((omega2 + self.low**2)
                                                  * (omega2 + self.cutoff**2))

    def variance(self, lower, upper):
        # Partial fractions: Ω_c²/((Ω²+Ω_r²)(Ω²+Ω_c²))
        #                    = Ω_c²/(Ω_c²−Ω_r²)·[1/(Ω²+Ω_r²) − 1/(Ω²+Ω_c²)],
        # integrated from Ω to ∞: (b²·g(b) − a²·g(a))/Ω, a = Ω_r/Ω, b = Ω_c/Ω (_tail).
        def tail(omega):
            if omega == 0:
                return math.pi / 2 / self.low - math.pi / 2 / self.cutoff
            a, b = self.low / omega, self.cutoff / omega
            return (b * b * _atan_excess(b) - a * a * _atan_excess(a)) / omega

        scale = self.amplitude * self.cutoff**2 / (self.cutoff**2 - self.low**2)
        return scale * (tail(lower) - tail(upper))


@dataclass(frozen=True)
class FraSpectrum(Spectrum):
    """S(Ω) = k·A_v·Ω_c²/(Ω²(Ω² + Ω_c²)): A_v [m²·rad/m], Ω_c [rad/m], k [–]."""

    amplitude: float = 0.0
    cutoff: float = 0.8245
    scale: float = 0.25

    def density(self, wavenumber):
        omega2 = np.square(wavenumber)
        return self.scale * self.amplitude * self.cutoff**2 / (omega2 * (omega2 + self.cutoff**2))

    def variance(self, lower, upper):
        # k·A_v·[1/Ω² − 1/(Ω²+Ω_c²)], integrated from Ω to ∞: b²·g(b)/Ω, b = Ω_c/Ω.
        def tail(omega):
            if omega == 0:
                return math.inf  # 1/Ω² at Ω → 0: no finite variance down to Ω = 0
            b = self.cutoff / omega
            return b * b * _atan_excess(b) / omega

        return self.scale * self.amplitude * (tail(lower) - tail(upper))


def _atan_excess(z: float) -> float:
    """g(z) = (z − atan z)/z³ without cancellation (its series below z = 0.1).

    The spectra's variances are differences of tails ∫_Ω^∞ written with it: the partial
    fractions' primitives, atan(Ω/Ω_r)/Ω_r − atan(Ω/Ω_c)/Ω_c, cancel to 10⁻⁴ relative at
    millimetre wavelengths; these lose no more than a few units of rounding (tested against
    numerical quadrature)."""
    if z < 0.1:
        square = z * z
        return sum((-square) ** n / (2 * n + 3) for n in range(8))
    return (z - math.atan(z)) / z**3


_GERMAN = ("German {} vertical profile (ORE B176; Claus & Schiehlen 1998): one-sided, "
           "Ω in rad/m, A_v = {} m²·rad/m")


_FRA = ("FRA class {} vertical profile (Hamid & Yang 1981): one-sided, Ω in rad/m, "
        "A_v = {} cm²·rad/m, k = 0.25")


_FRA_AMPLITUDES_CM2 = (1.2107, 1.0181, 0.6816, 0.5376, 0.2095, 0.0339)


#: The vertical-profile spectra, by name.
SPECTRA: Registry[Spectrum] = Registry("spectrum", {
    "german_low": GermanSpectrum(_GERMAN.format("low-disturbance", "4.032e-7"), 4.032e-7),
    "german_high": GermanSpectrum(_GERMAN.format("high-disturbance", "1.080e-6"), 1.080e-6),
    **{f"fra_{index}": FraSpectrum(_FRA.format(index, value), value * 1e-4)
       for index, value in enumerate(_FRA_AMPLITUDES_CM2, start=1)},
})


def per_cycle_per_metre(spectrum: Spectrum, frequency) -> np.ndarray:
    """S_f(f) = 2π·S(2πf) [m²/(cycle/m)] at spatial frequency f [cycle/m] (one-sided)."""
    return 2 * np.pi * spectrum.density(2 * np.pi * np.asarray(frequency, dtype=float))


def two_sided(spectrum: Spectrum, wavenumber) -> np.ndarray:
    """The two-sided S₂(Ω) = S(|Ω|)/2 [m²/(rad/m)] over −∞ < Ω < ∞."""
    return 0.5 * spectrum.density(np.abs(np.asarray(wavenumber, dtype=float)))


#: The shortest wavelength a band may reach [m]: 1 mm, below the contact patch that filters a
#: wheel's view of the rail (and where a band's wavenumbers would overflow the quadrature).
SHORTEST_WAVELENGTH = 1e-3


@dataclass(frozen=True)
class Band:
    """A wavelength band λ₁ ≤ λ ≤ λ₂ [m] (EN 13848: D1 3–25 m, D2 25–70 m)."""

    shortest: float
    longest: float

    def __post_init__(self) -> None:
        if not (math.isfinite(self.shortest) and math.isfinite(self.longest)
                and SHORTEST_WAVELENGTH <= self.shortest < self.longest):
            raise ValueError(f"a wavelength band needs {SHORTEST_WAVELENGTH:g} m ≤ shortest < "
                             f"longest [m], got {self.shortest!r}–{self.longest!r}")

    @property
    def wavenumbers(self) -> tuple[float, float]:
        """(Ω₁, Ω₂) = (2π/λ₂, 2π/λ₁) [rad/m]."""
        return 2 * math.pi / self.longest, 2 * math.pi / self.shortest


#: The fixed bands of EN 13848-1 for the longitudinal level; ``short`` (set by the user) is
#: added by :func:`band`.
BANDS: Registry[Band] = Registry("band", {"D1": Band(3.0, 25.0), "D2": Band(25.0, 70.0)})


def band(name: str, short_wave_band: Sequence[float]) -> Band:
    """The band *name*: D1, D2, or ``short`` = *short_wave_band* (λ₁, λ₂) [m]."""
    if name == "short":
        return Band(*map(float, short_wave_band))
    return BANDS[name]

