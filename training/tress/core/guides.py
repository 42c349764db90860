"""Guide strands: k strands chosen from a hairstyle to stand for all of it (paper section 2.2).

Strands are compared as world-space low-pass curves (StrandSpectrum.world_low, (N, 16, 3)) with
d(l, l') = 1/P sum_t |l(t) - l'(t)|^2. By the paper's Theorem 1 the k-medoids medoids minimise the
chamfer distance between the guides and the dense set among all k-subsets, so `kmedoids` is the
method; `grid`, `fps`, `kmeans` and `random` are the baselines of Table 1.

Memory: exact k-medoids holds the N x N float32 distance matrix (4 N^2 bytes: 400 MB for 10,000
strands). Above `max_exact` strands it runs FasterPAM on a seeded sample of `max_exact` strands,
then refines on the full set by alternating assignment and per-cluster medoid updates (each step
lowers the full-set loss); memory is then 4 max_exact^2 bytes plus blocks of the nearest search.
"""
from __future__ import annotations

import time
import warnings
from dataclasses import dataclass
from typing import Literal

import kmedoids
import numpy as np

from tress.core.metrics import BLOCK_ELEMENTS, chamfer_one_way, nearest, pairwise_distance

Method = Literal["kmedoids", "grid", "fps", "kmeans", "random"]
METHODS: tuple[str, ...] = ("kmedoids", "grid", "fps", "kmeans", "random")

MAX_EXACT = 12_000  # 4 * 12,000^2 bytes = 576 MB of distance matrix; above it, sample
MAX_ITER = 3  # FasterPAM swap passes: from k-means++ seeds, 3 passes land within 0.1 % of the
# converged loss in half the time (10,000 strands, k = 512; docs/representation.md)
REFINE_ROUNDS = 10  # alternating refinement rounds after a sampled run (stops early when stable)


@dataclass(frozen=True)
class Guides:
    """Chosen guides: index (K,) int64 into the hairstyle's strands, sorted.

    loss: chamfer between the guides and the full strand set (squared metres). The guides are a
      subset, so the guides -> strands direction is 0 and this is also the one-way C(H -> G).
    exact: False when k-medoids ran on a sample (N > max_exact).
    """

    index: np.ndarray
    method: str
    loss: float
    seconds: float
    exact: bool = True

    def __len__(self) -> int:
        return len(self.index)

    def __repr__(self) -> str:
        kind = "" if self.exact else ", sampled"
        return (f"Guides(k={len(self.index)}, method={self.method}{kind}, "
                f"chamfer={self.loss:.4e}, seconds={self.seconds:.2f})")


def select_guides(features: np.ndarray, k: int, method: Method = "kmedoids", seed: int = 0,
                  root_uv: np.ndarray | None = None, *, max_iter: int = MAX_ITER,
                  max_exact: int = MAX_EXACT, restarts: int = 1) -> Guides:
    """Choose k guide strands.

    features: (N, P, 3) world-space low-pass curves (see StrandSpectrum.world_low).
    root_uv: (N, 2) scalp uv of the roots, needed by "grid" only.
    max_iter: FasterPAM swap passes (k-medoids only); max_exact: see the module docstring.
    restarts: FasterPAM runs from different k-means++ seeds, the lowest loss kept. FasterPAM stops
      at a local optimum of the swap neighbourhood; on small sets a few restarts reach the global
      one that Theorem 1 speaks of.
    """
    if restarts < 1:
        raise ValueError(f"restarts must be at least 1, got {restarts}")
    features = np.asarray(features, dtype=np.float64)
    n = _validate(features, k)
    rng = np.random.default_rng(seed)
    start = time.perf_counter()
    exact = True
    if method == "kmedoids":
        index, exact = _kmedoids(features, k, rng, max_iter, max_exact, restarts)
    elif method == "grid":
        if root_uv is None:
            raise ValueError("Grid sampling needs the roots' uv: pass root_uv of shape (N, 2)")
        index = _grid(np.asarray(root_uv, dtype=np.float64), k)
    elif method == "fps":
        index = _farthest_point(features, k, rng)
    elif method == "kmeans":
        index = _kmeans_projection(features, k, rng)
    elif method == "random":
        index = rng.choice(n, size=k, replace=False)
    else:
        raise ValueError(f"Unknown guide method {method!r}; choose one of {', '.join(METHODS)}")
    seconds = time.perf_counter() - start
    index = np.sort(np.asarray(index, dtype=np.int64))
    loss = chamfer_one_way(features, features[index])
    return Guides(index=index, method=method, loss=loss, seconds=seconds, exact=exact)


def _validate(features: np.ndarray, k: int) -> int:
    if features.ndim != 3 or features.shape[2] != 3:
        raise ValueError(f"Expected features of shape (N, P, 3), got {features.shape}")
    n = len(features)
    if not 1 <= k <= n:
        raise ValueError(f"Cannot choose k={k} guides from {n} strands; use 1 <= k <= N")
    if not np.isfinite(features).all():
        raise ValueError("Guide features contain non-finite values")
    return n


# ---------------------------------------------------------------------- k-medoids
def _kmedoids(features, k, rng, max_iter, max_exact, restarts):
    n = len(features)
    if n <= max_exact:
        dist = pairwise_distance(features, features, np.float32)
        return _fasterpam(dist, k, rng, max_iter, restarts), True
    sample = np.sort(rng.choice(n, size=max_exact, replace=False))
    dist = pairwise_distance(features[sample], features[sample], np.float32)
    medoids = sample[_fasterpam(dist, k, rng, max_iter, restarts)]
    del dist
    return _refine(features, medoids), False


def _fasterpam(dist: np.ndarray, k: int, rng, max_iter: int, restarts: int) -> np.ndarray:
    np.fill_diagonal(dist, 0.0)
    # n_cpu=1: the parallel variant was slower on 2 cores (docs/representation.md)
    runs = [kmedoids.fasterpam(dist, _kmeanspp_seeds(dist, k, rng), max_iter=max_iter, n_cpu=1)
            for _ in range(restarts)]
    return min(runs, key=lambda run: run.loss).medoids


def _kmeanspp_seeds(dist: np.ndarray, k: int, rng) -> np.ndarray:
    """k-means++ (D^2) seeding on a distance matrix of squared distances.

    FasterPAM from these seeds needs about half the swap passes of a random start for the same
    loss (10,000 strands, k = 512; docs/representation.md).
    """
    n = len(dist)
    seeds = [int(rng.integers(n))]
    closest = dist[seeds[0]].astype(np.float64)
    for _ in range(k - 1):
        total = closest.sum()
        if total <= 0:  # fewer distinct strands than k: take the next unused ones
            unused = np.setdiff1d(np.arange(n), seeds)
            seeds.extend(unused[: k - len(seeds)].tolist())
            break
        pick = int(rng.choice(n, p=closest / total))
        seeds.append(pick)
        np.minimum(closest, dist[pick], out=closest)
    return np.asarray(seeds, dtype=np.int64)


def _refine(features: np.ndarray, medoids: np.ndarray) -> np.ndarray:
    """Alternate full-set assignment and per-cluster medoid updates until the medoids settle."""
    medoids = medoids.copy()
    for _ in range(REFINE_ROUNDS):
        label = nearest(features, features[medoids]).index
        changed = False
        for c in range(len(medoids)):
            members = np.flatnonzero(label == c)
            if len(members) < 2:
                continue
            cost = _member_cost(features[members])
            best = members[int(np.argmin(cost))]
            if best != medoids[c]:
                medoids[c], changed = best, True
        if not changed:
            break
    return medoids


def _member_cost(cluster: np.ndarray) -> np.ndarray:
    """(M,) sum of distances from each member to all members, in row blocks."""
    block = max(1, BLOCK_ELEMENTS // len(cluster))
    cost = np.empty(len(cluster))
    for start in range(0, len(cluster), block):
        cost[start : start + block] = pairwise_distance(cluster[start : start + block], cluster).sum(axis=1)
    return cost


# ---------------------------------------------------------------------- baselines
def _grid(root_uv: np.ndarray, k: int) -> np.ndarray:
    """The strands nearest to the centres of a square uv grid: the common practice of GroomGen/HAAR.

    The grid is refined until its occupied cells yield at least k distinct strands; the k whose
    roots lie closest to their cell centre are kept.
    """
    lo, hi = root_uv.min(axis=0), root_uv.max(axis=0)
    span = np.maximum(hi - lo, 1e-9)
    for cells in range(int(np.ceil(np.sqrt(k))), 4 * int(np.ceil(np.sqrt(len(root_uv)))) + 2):
        cell = np.minimum(((root_uv - lo) / span * cells).astype(np.int64), cells - 1)
        flat = cell[:, 0] * cells + cell[:, 1]
        centre = (cell + 0.5) / cells * span + lo
        gap = ((root_uv - centre) ** 2).sum(axis=1)
        order = np.lexsort((gap, flat))  # by cell, then by closeness to its centre
        first = order[np.concatenate([[True], np.diff(flat[order]) != 0])]
        if len(first) >= k:
            return first[np.argsort(gap[first], kind="stable")[:k]]
    raise ValueError(f"Grid sampling found fewer than k={k} distinct strands")


def _farthest_point(features: np.ndarray, k: int, rng) -> np.ndarray:
    flat = features.reshape(len(features), -1)
    chosen = [int(rng.integers(len(flat)))]
    closest = ((flat - flat[chosen[0]]) ** 2).sum(axis=1)
    for _ in range(k - 1):
        pick = int(np.argmax(closest))
        chosen.append(pick)
        np.minimum(closest, ((flat - flat[pick]) ** 2).sum(axis=1), out=closest)
    return np.asarray(chosen)


def _kmeans_projection(features: np.ndarray, k: int, rng) -> np.ndarray:
    """k-means centroids, each projected to its nearest strand not already taken."""
    from scipy.cluster.vq import kmeans2  # a slow import (scipy.spatial): this baseline only

    flat = features.reshape(len(features), -1)
    with warnings.catch_warnings():
        # An empty cluster keeps its previous centroid, which still projects to a real strand.
        warnings.filterwarnings("ignore", message="One of the clusters is empty")
        centroids, _ = kmeans2(flat, k, iter=10, minit="++", seed=rng)
    dist = pairwise_distance(centroids.reshape(k, *features.shape[1:]), features)  # (K, N)
    taken = np.zeros(len(features), bool)
    chosen = np.empty(k, np.int64)
    for c in range(k):
        row = np.where(taken, np.inf, dist[c])
        chosen[c] = int(np.argmin(row))
        taken[chosen[c]] = True
    return chosen
