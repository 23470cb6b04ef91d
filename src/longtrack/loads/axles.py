"""Axle loads: the EMU-250 layout the paper's train is taken to have, and equal point loads
at given axle positions (moving frame, train centre 0, + ahead)."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from longtrack.loads.shapes import LoadDistribution, point_load_convolver

__all__ = ["EMU250_LAYOUT", "emu250_axle_positions", "axle_layout", "AxleLoads"]

#: Assumed EMU-250 (ED250 / ETR 610 "Pendolino") layout: 7 cars of equal length, each on two
#: two-axle bogies.  Bogie pivot spacing 19.0 m and bogie wheelbase 2.7 m are the ETR 610 values;
#: the paper gives only the train length (185 m) and 28 axles, so this layout is an assumption.
EMU250_LAYOUT = {"cars": 7, "bogie_pivot_spacing_m": 19.0, "bogie_wheelbase_m": 2.7}


def emu250_axle_positions(train_length: float = 185.0) -> np.ndarray:
    """Positions ξ [m] of the 28 axles of the assumed EMU-250 layout, centred on the train.

    Parameters
    ----------
    train_length : float
        2·l_t [m]; the cars share it equally.
    """
    return axle_layout(train_length, EMU250_LAYOUT["cars"],
                       EMU250_LAYOUT["bogie_pivot_spacing_m"], EMU250_LAYOUT["bogie_wheelbase_m"])


def axle_layout(train_length: float, cars: int, bogie_pivot_spacing: float,
                bogie_wheelbase: float) -> np.ndarray:
    """Positions ξ [m] of the axles of *cars* equal cars over a train 2·l_t [m] long, each on
    two two-axle bogies whose pivots are *bogie_pivot_spacing* [m] apart, wheelbase
    *bogie_wheelbase* [m]; centred on the train."""
    car_length = train_length / cars
    pivot = bogie_pivot_spacing / 2
    wheel = bogie_wheelbase / 2
    if pivot + wheel >= car_length / 2:
        raise ValueError(
            f"train_length {train_length} m is too short for {cars} cars with bogie pivots "
            f"{2 * pivot} m apart; give the axles' own positions (axle_positions_m, or "
            "--axle-positions)"
        )
    centres = -train_length / 2 + car_length * (np.arange(cars) + 0.5)
    in_car = np.array([-pivot - wheel, -pivot + wheel, pivot - wheel, pivot + wheel])
    return (centres[:, None] + in_car[None, :]).ravel()


@dataclass(frozen=True)
class AxleLoads(LoadDistribution):
    """Equal point loads at the axles: g = (2 l_t / N)·Σ δ(ξ − ξ_j) (mean 1 over the train).

    Parameters
    ----------
    positions : tuple of float
        ξ_j [m] of the N axles relative to the train centre; all within |ξ| ≤ l_t.
    """

    positions: tuple[float, ...] = field(default_factory=lambda: tuple(emu250_axle_positions()))
    closed_form = True

    def __post_init__(self) -> None:
        positions = tuple(float(x) for x in self.positions)
        if not positions or not all(math.isfinite(x) for x in positions):
            raise ValueError("positions must be a non-empty sequence of finite axle positions [m]")
        object.__setattr__(self, "positions", positions)

    @property
    def axle_positions(self):
        return self.positions

    def validate(self, half_length):
        outside = [x for x in self.positions if abs(x) > half_length * (1 + 1e-12)]
        if outside:
            raise ValueError(
                f"axle positions {outside} m lie outside the train |xi| <= {half_length} m"
            )

    def _weight(self, half_length):
        return 2.0 * np.asarray(half_length, dtype=float) / len(self.positions)

    def fourier_transform(self, wavenumber, half_length):
        wavenumber = np.asarray(wavenumber, dtype=float)
        angles = wavenumber[..., None] * np.asarray(self.positions)
        # Σ e^{−iΩξ_j} from real cosines and sines (several times faster than complex exp).
        transform = np.cos(angles).sum(axis=-1) - 1j * np.sin(angles).sum(axis=-1)
        return self._weight(half_length) * transform

    def green_convolution(self, roots, half_length, xi, orders):
        return self.green_convolver(roots, half_length)(xi, orders)

    def green_convolver(self, roots, half_length):
        return point_load_convolver(roots, np.asarray(self.positions), None,
                                    self._weight(half_length))

    def breakpoints(self, half_length):
        return np.concatenate([[-half_length], np.asarray(self.positions), [half_length]])

    def search_points(self, half_length):
        return np.concatenate([self.breakpoints(half_length),
                               np.nextafter(np.asarray(self.positions), -np.inf)])

    def singular_part(self):
        return self

