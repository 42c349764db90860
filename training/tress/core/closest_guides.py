"""Each dense strand's closest guides and their weights, as Unreal's groom keeps them.

Unreal's groom asset interpolates its render strands from its simulation guides with, per
strand, three guide ids and weights (groom_closest_guides / groom_guide_weights). Two sources:

A generated hairstyle (`tress generate`, the page) has the weights its strands were made with:
the densify graph gives each strand's K = 8 nearest guides and the guide blend's softmax weights
over them (dense_near, dense_low_weights). from_blend keeps the three of largest weight:

    the K = 3 largest weights, largest first (ties: the nearer neighbour first), each divided by
    the three's sum (float64, added in that order; stored float32).

The blend's correction, added after it, is not a guide's and has no share. Hair opened from a
file has no model weights, so closest_guides gives the rule the densifier starts from
(tress.models.densify without attention), kept to the three nearest:

    the K = 3 guides nearest in root uv (squared distances in float64, ties to the lower strand
    index), w_j = 1 / (d_j + EPS) normalised to sum 1 (float64, stored float32).

Without root uv the roots' positions take its place. With fewer than three guides the last
slots repeat the nearest guide with weight 0. web/src/io/closestGuides.ts computes both the same
(tests/vectors/closest_guides.json); docs/interop.md says which a file gets.
"""
from __future__ import annotations

from typing import NamedTuple

import numpy as np

from tress.core.hairstyle import Hairstyle

K = 3  # Unreal's triplet of closest guides
EPS = 1e-6  # the densifier's distance_eps: a strand on a guide gets almost all its weight


class ClosestGuides(NamedTuple):
    """strand: (M,) hairstyle indices of the dense (not guide) strands, in order;
    guides: (M, K) int64 hairstyle indices of each one's closest guides, nearest first;
    weights: (M, K) float32, each row summing to 1."""

    strand: np.ndarray
    guides: np.ndarray
    weights: np.ndarray


def closest_guides(hairstyle: Hairstyle) -> ClosestGuides | None:
    """The rule above for a hairstyle with guide flags; None when it has no guide strand."""
    if hairstyle.guide is None or not hairstyle.guide.any():
        return None
    key = (hairstyle.root_uv if hairstyle.root_uv is not None else hairstyle.roots).astype(np.float64)
    guide = np.flatnonzero(hairstyle.guide)
    strand = np.flatnonzero(~hairstyle.guide)
    near_d2, near = nearest(key[strand], key[guide])
    inverse = 1.0 / (np.sqrt(near_d2) + EPS)  # 0 in the empty slots
    total = inverse[:, 0]
    for j in range(1, K):
        total = total + inverse[:, j]
    index = np.where(np.isinf(near_d2), near[:, :1], near)
    return ClosestGuides(strand, guide[index], (inverse / total[:, None]).astype(np.float32))


def nearest(query: np.ndarray, guides: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(M, D) queries, (G, D) guides -> squared distances (M, K) ascending (inf in empty slots)
    and guide positions (M, K). One pass over the guides keeping a sorted top K per query: a
    guide goes in front of a stored one only when strictly nearer, so ties keep the lower
    index, and memory stays O(M K) for any G."""
    m = len(query)
    best = np.full((m, K), np.inf)
    index = np.zeros((m, K), np.int64)
    for g, point in enumerate(guides):
        d2 = np.zeros(m)
        for c in range(query.shape[1]):
            diff = query[:, c] - point[c]
            d2 = d2 + diff * diff
        slot = (best <= d2[:, None]).sum(1)  # after every stored one not farther
        for j in range(K - 1, 0, -1):
            best[:, j] = np.where(slot < j, best[:, j - 1], np.where(slot == j, d2, best[:, j]))
            index[:, j] = np.where(slot < j, index[:, j - 1], np.where(slot == j, g, index[:, j]))
        best[:, 0] = np.where(slot == 0, d2, best[:, 0])
        index[:, 0] = np.where(slot == 0, g, index[:, 0])
    return best, index


def from_blend(near: np.ndarray, weights: np.ndarray, strand: np.ndarray, guide: np.ndarray) -> ClosestGuides:
    """The blend's three largest weights (the rule above) as ClosestGuides.

    near: (M, B) each strand's B >= K neighbours as positions in `guide`, nearest first (densify's
    dense_near); weights: (M, B) their blend weights (dense_low_weights or dense_blend_weights);
    strand: (M,) the strands' hairstyle indices; guide: (G,) the guides' hairstyle indices.
    """
    near, weights = _validate_blend(near, weights, strand, guide)
    top = np.argsort(-weights, axis=1, kind="stable")[:, :K]  # stable: ties keep the nearer
    chosen = np.take_along_axis(weights, top, 1).astype(np.float64)
    total = chosen[:, 0]
    for j in range(1, K):  # in order, as closestGuides.ts adds them
        total = total + chosen[:, j]
    return ClosestGuides(np.asarray(strand, np.int64), np.asarray(guide, np.int64)[np.take_along_axis(near, top, 1)],
                         (chosen / total[:, None]).astype(np.float32))


def _validate_blend(near, weights, strand, guide) -> tuple[np.ndarray, np.ndarray]:
    near, weights = np.asarray(near), np.asarray(weights, np.float32)
    m = len(strand)
    if near.ndim != 2 or near.shape[0] != m or near.shape[1] < K or weights.shape != near.shape:
        raise ValueError(f"Expected neighbours and weights of shape ({m}, B >= {K}) for {m} strands, "
                         f"got {near.shape} and {weights.shape}")
    index = near.astype(np.int64)
    if np.any(index != near) or np.any(index < 0) or np.any(index >= len(guide)):
        raise ValueError(f"Expected neighbours to be guide positions in 0..{len(guide) - 1}")
    if not np.all(np.isfinite(weights)) or np.any(weights < 0) or np.any(weights.max(1, initial=0) <= 0):
        raise ValueError("Expected finite, non-negative blend weights with a positive one per strand")
    return index, weights
