"""Dense strands from guides, as Blender's Interpolate Curves does it.

Each dense root takes the k nearest guide roots in scalp uv (never across a parting or a fringe
edge: each region is its own group) and copies their shapes relative to their roots, weighted.
The weights are Shepard's inverse distances with the (k + 1)-th neighbour as the cut-off,
w_j = (1 / d_j - 1 / d_(k+1))^2: a guide's weight falls to zero just as it leaves the neighbour
set, so the interpolated hair is continuous across the scalp.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.spatial import cKDTree

NEIGHBOURS = 4  # guides per dense strand: enough for a smooth blend, few enough to stay local
GROUP_GAP = 10.0  # uv units between groups in the search space: far past the unit square


@dataclass(frozen=True)
class GuideWeights:
    """index: (N, k) int64 guides of each dense strand; weight: (N, k) float32, rows sum to 1."""

    index: np.ndarray
    weight: np.ndarray

    def blend(self, values: np.ndarray) -> np.ndarray:
        """(N, ...) weighted sum over each strand's guides of per-guide (K, ...) values."""
        w = self.weight.reshape(self.weight.shape + (1,) * (values.ndim - 1))
        out = w[:, 0] * values[self.index[:, 0]]
        for j in range(1, self.index.shape[1]):
            out += w[:, j] * values[self.index[:, j]]
        return out


def guide_weights(uv: np.ndarray, group: np.ndarray, guide_uv: np.ndarray,
                  guide_group: np.ndarray, k: int = NEIGHBOURS) -> GuideWeights:
    """Weights of the k nearest guides of the same group for (N, 2) uv and (N,) int groups."""
    k = min(k, len(guide_uv) - 1) if len(guide_uv) > 1 else 1
    tree = cKDTree(np.column_stack([guide_uv, GROUP_GAP * guide_group]))
    dist, index = tree.query(np.column_stack([uv, GROUP_GAP * group]), k + 1)
    dist, index = dist.reshape(len(uv), -1), index.reshape(len(uv), -1)
    if dist.shape[1] == 1:  # a single guide: it is everyone's
        return GuideWeights(index, np.ones_like(dist, dtype=np.float32))
    inv = 1.0 / np.maximum(dist, 1e-9)
    w = np.maximum(inv[:, :k] - inv[:, k:], 0.0) ** 2
    w[w.sum(axis=1) == 0, 0] = 1.0  # k + 1 equidistant guides: take the first
    w /= w.sum(axis=1, keepdims=True)
    return GuideWeights(index[:, :k], w.astype(np.float32))


def interpolate(guides: np.ndarray, weights: GuideWeights, roots: np.ndarray,
                anchor: np.ndarray | None = None) -> np.ndarray:
    """(N, P, 3) float32 dense strands from (K, P, 3) guides (root first) and (N, 3) roots.

    Shapes are copied relative to the guide roots, so a strand starts at its own root.
    anchor: optional (N, P) in [0, 1]; where it is 1 the strand takes the guides' blended
    absolute positions instead (a ponytail's strands all pass through the tie).
    """
    guides = np.asarray(guides, np.float32)
    offset = roots.astype(np.float32) - weights.blend(guides[:, 0])  # (N, 3) own root - blended
    if anchor is not None:
        offset = offset[:, None] * (1 - anchor[..., None]).astype(np.float32)  # (N, P, 3)
    else:
        offset = offset[:, None]
    return weights.blend(guides) + offset
