"""Anderson mixing of a fixed point x = G(x) on large flat arrays (Walker & Ni 2011, type II).

Each step takes G(x) and the residual f = G(x) − x and returns the next iterate
G(x) − ΔG·γ, γ the least-squares weights min ‖f − ΔF·γ‖ over the last *depth* differences of
G and f, from their Gram matrix (updated by one row per step: the cost per step is *depth* dot
products, not a new least-squares problem of the arrays' length).
"""

from __future__ import annotations

import numpy as np

__all__ = ["Anderson"]


class Anderson:
    """Anderson mixing on arrays of *size* values remembering *depth* steps.

    Parameters
    ----------
    size : int
        Values of an iterate.
    depth : int
        Differences remembered (memory: 2·depth·size floats).
    """

    def __init__(self, size: int, depth: int) -> None:
        self.depth = depth
        self.mapped_changes = np.empty((depth, size))
        self.residual_changes = np.empty((depth, size))
        self.gram = np.zeros((depth, depth))
        self.steps = 0
        self.last: tuple[np.ndarray, np.ndarray] | None = None

    def step(self, mapped: np.ndarray, residual: np.ndarray) -> np.ndarray:
        """The next iterate from G(x) (*mapped*) and f = G(x) − x (*residual*), both flat."""
        if self.last is not None:
            slot = self.steps % self.depth
            np.subtract(mapped, self.last[0], out=self.mapped_changes[slot])
            np.subtract(residual, self.last[1], out=self.residual_changes[slot])
            self.steps += 1
            kept = min(self.steps, self.depth)
            row = self.residual_changes[:kept] @ self.residual_changes[slot]
            self.gram[slot, :kept] = row
            self.gram[:kept, slot] = row
        self.last = (mapped.copy(), residual.copy())
        kept = min(self.steps, self.depth)
        if kept == 0:
            return mapped
        gram = self.gram[:kept, :kept]
        regular = gram + np.eye(kept) * 1e-14 * np.trace(gram)
        weights = np.linalg.solve(regular, self.residual_changes[:kept] @ residual)
        return mapped - weights @ self.mapped_changes[:kept]
