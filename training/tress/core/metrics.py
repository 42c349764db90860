"""Distances between strands and between hairstyles (paper appendix D, "Evaluation metric").

strand distance   d(l, l') = 1/P sum_t |l(t) - l'(t)|^2          (squared metres)
one-way chamfer   C(A -> B) = 1/|A| sum_{a in A} min_{b in B} d(a, b)
chamfer           C(A, B) = C(A -> B) + C(B -> A)

Nearest-strand queries run in row blocks of at most BLOCK_ELEMENTS distances (2^24 float64,
134 MB) whatever the set sizes: 100,000 x 10,000 strands would be 8 GB at once.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

BLOCK_ELEMENTS = 2**24  # float64 distances alive at once (134 MB); rows per block = this / |B|


@dataclass(frozen=True)
class Nearest:
    """For each query strand, its nearest reference strand: index (M,) int64, distance (M,) float64."""

    index: np.ndarray
    distance: np.ndarray


def strand_distance(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """d(a, b) for strands paired elementwise: (..., P, 3) and (..., P, 3) -> (...,)."""
    a, b = np.asarray(a, dtype=np.float64), np.asarray(b, dtype=np.float64)
    if a.shape[-2:] != b.shape[-2:] or a.shape[-1] != 3:
        raise ValueError(f"Expected strands of shape (..., P, 3) with equal P, got {a.shape} and {b.shape}")
    return ((a - b) ** 2).sum(axis=-1).mean(axis=-1)


def pairwise_distance(a: np.ndarray, b: np.ndarray, dtype=np.float64,
                      block: int | None = None) -> np.ndarray:
    """(M, P, 3) x (K, P, 3) -> (M, K) matrix of d in `dtype`, computed in float64 row blocks.

    The result is dense: M x K x 4 bytes in float32 (400 MB for 10,000 x 10,000 strands).
    """
    fa, fb, scale = _flatten_pair(a, b)
    fb_sq = (fb * fb).sum(axis=1)
    block = block or _rows_per_block(len(fb))
    out = np.empty((len(fa), len(fb)), dtype=dtype)
    for start in range(0, len(fa), block):
        out[start : start + block] = _block_distance(fa[start : start + block], fb, fb_sq) * scale
    return out


def nearest(query: np.ndarray, reference: np.ndarray, block: int | None = None) -> Nearest:
    """Nearest reference strand of every query strand under d; (M, P, 3), (K, P, 3).

    block: query rows per block (default: BLOCK_ELEMENTS / K).
    """
    fq, fr, scale = _flatten_pair(query, reference)
    ref_sq = (fr * fr).sum(axis=1)
    block = block or _rows_per_block(len(fr))
    index = np.empty(len(fq), np.int64)
    distance = np.empty(len(fq), np.float64)
    for start in range(0, len(fq), block):
        d = _block_distance(fq[start : start + block], fr, ref_sq)  # (block, K)
        best = d.argmin(axis=1)
        index[start : start + block] = best
        distance[start : start + block] = d[np.arange(len(best)), best] * scale
    return Nearest(index=index, distance=distance)


def chamfer_one_way(a: np.ndarray, b: np.ndarray, block: int | None = None) -> float:
    """C(A -> B): mean over strands of A of the distance to the nearest strand of B."""
    return float(nearest(a, b, block).distance.mean())


def chamfer(a: np.ndarray, b: np.ndarray, block: int | None = None) -> float:
    """Bidirectional chamfer C(A -> B) + C(B -> A) between strand sets (M, P, 3) and (K, P, 3)."""
    return chamfer_one_way(a, b, block) + chamfer_one_way(b, a, block)


def _rows_per_block(columns: int) -> int:
    return max(1, BLOCK_ELEMENTS // max(columns, 1))


def _flatten_pair(a, b):
    a, b = np.asarray(a, dtype=np.float64), np.asarray(b, dtype=np.float64)
    if a.ndim != 3 or b.ndim != 3 or a.shape[1:] != b.shape[1:] or a.shape[2] != 3:
        raise ValueError(f"Expected strand sets of shape (M, P, 3) and (K, P, 3), got {a.shape} and {b.shape}")
    if len(a) == 0 or len(b) == 0:
        raise ValueError(f"Expected non-empty strand sets, got {len(a)} and {len(b)} strands")
    # Centring on a common point keeps |x|^2 small, so the expansion below loses no precision
    # to cancellation (strands sit ~1.7 m from the origin but differ by millimetres).
    centre = b.reshape(-1, 3).mean(axis=0)
    fa = (a - centre).reshape(len(a), -1)
    fb = (b - centre).reshape(len(b), -1)
    return fa, fb, 1.0 / a.shape[1]


def _block_distance(fa: np.ndarray, fb: np.ndarray, fb_sq: np.ndarray) -> np.ndarray:
    """Squared Euclidean distances |fa_i - fb_j|^2 via |a|^2 + |b|^2 - 2 a.b (one GEMM)."""
    d = fa @ fb.T
    d *= -2.0
    d += (fa * fa).sum(axis=1)[:, None]
    d += fb_sq[None, :]
    return np.maximum(d, 0.0, out=d)
