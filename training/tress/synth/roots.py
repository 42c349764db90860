"""Hair roots: jittered stratified samples of the scalp, in its equal-area uv.

The scalp map preserves area exactly, so a uniform density in uv is a uniform density on the
skin. One jittered sample per cell of a square grid, kept where it falls inside the hairline,
is a stratified (blue-noise-like) set: no two roots crowd as uniform draws do. The grid is
sized so at least n samples land inside; the surplus (a few percent) is dropped at random.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from tress.head.scalp import ScalpMap, canonical_scalp


@dataclass(frozen=True)
class Roots:
    """uv: (N, 2) float64 scalp uv; points, normals: (N, 3) float64 on the canonical head."""

    uv: np.ndarray
    points: np.ndarray
    normals: np.ndarray

    def __len__(self) -> int:
        return len(self.uv)


def jittered_uv(n: int, rng: np.random.Generator, scalp: ScalpMap | None = None) -> np.ndarray:
    """(n, 2) uv inside the hairline: one jittered point per grid cell, surplus dropped."""
    scalp = scalp or canonical_scalp()
    side = int(np.ceil(np.sqrt(n / 0.70)))  # the scalp fills ~71 % of the square: a small surplus
    while True:
        cells = np.stack(np.meshgrid(np.arange(side), np.arange(side), indexing="ij"), -1)
        uv = (cells.reshape(-1, 2) + rng.uniform(0.0, 1.0, (side * side, 2))) / side
        uv = uv[scalp.is_scalp(uv)]
        if len(uv) >= n:
            return uv[np.sort(rng.choice(len(uv), n, replace=False))]
        side += 1


def jittered_roots(n: int, rng: np.random.Generator) -> Roots:
    """n jittered roots on the canonical scalp (points exactly on the skin)."""
    scalp = canonical_scalp()
    uv = jittered_uv(n, rng, scalp)
    surface = scalp.from_uv(uv)
    return Roots(uv, surface.points, surface.normals)
