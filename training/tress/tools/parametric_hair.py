"""Parametric sample hairstyles for tests and benchmarks.

Not a groomer (tress.synth is): strands grow from uniform roots on the canonical scalp, fall
under a gravity-like bend (they may cross the head: no collision handling) and optionally wind around their own path in a helix. Enough structure
for the representation to be measured on (smooth bends, curls of a chosen radius, clusters of
similar strands), deterministic per seed, and cheap (vectorised over strands).
"""
from __future__ import annotations

import numpy as np

from tress.core.hairstyle import Hairstyle
from tress.head.scalp import canonical_scalp


def sample_hairstyle(n_strands: int = 10_000, seed: int = 0, *, n_points: int = 100,
                     length: float = 0.25, curl_radius: float = 0.0, curl_turns: float = 6.0,
                     clumps: int = 64) -> Hairstyle:
    """A (n_strands, n_points) Hairstyle.

    length: mean strand length in metres (each strand varies by +-20 %).
    curl_radius: helix radius in metres (0 for straight hair); curl_turns: turns along a strand.
    clumps: strands share the bend of one of this many clump centres, which makes the set
      clustered the way real hair is (and k-medoids has structure to find).
    """
    if n_strands < 1 or n_points < 2:
        raise ValueError(f"Expected n_strands >= 1 and n_points >= 2, got {n_strands}, {n_points}")
    rng = np.random.default_rng(seed)
    scalp = canonical_scalp()
    uv = np.empty((0, 2))
    while len(uv) < n_strands:  # uniform on the scalp: the uv map is equal-area
        draw = rng.uniform(0.0, 1.0, (2 * n_strands, 2))
        uv = np.concatenate([uv, draw[scalp.is_scalp(draw)]])
    surface = scalp.from_uv(uv[:n_strands])
    root, normal = surface.points, surface.normals

    clump = rng.integers(0, clumps, n_strands)
    clump_bend = rng.uniform(0.6, 1.4, clumps)[clump]  # how early a clump turns downward
    strand_len = length * rng.uniform(0.8, 1.2, n_strands) * rng.uniform(0.9, 1.1, clumps)[clump]

    s = np.linspace(0.0, 1.0, n_points)[None, :, None]  # (1, P, 1)
    down = np.array([0.0, -1.0, 0.0])
    # Out along the normal, then falling: the direction blends from normal to down.
    blend = 1 - np.exp(-4.0 * clump_bend[:, None, None] * s)
    tangent = (1 - blend) * normal[:, None] + blend * (down + 0.3 * normal[:, None])
    tangent /= np.linalg.norm(tangent, axis=2, keepdims=True)
    step = strand_len[:, None, None] / (n_points - 1)
    path = root[:, None] + np.concatenate(
        [np.zeros((n_strands, 1, 3)), np.cumsum(tangent[:, :-1] * step, axis=1)], axis=1
    )  # (N, P, 3)

    if curl_radius > 0:
        side = np.cross(tangent, np.array([0.0, 0.0, 1.0]) + 1e-3)
        side /= np.linalg.norm(side, axis=2, keepdims=True)
        up = np.cross(tangent, side)
        angle = 2 * np.pi * curl_turns * s + rng.uniform(0, 2 * np.pi, (n_strands, 1, 1))
        grow = np.minimum(1.0, 10 * s)  # curls start a little away from the root
        path = path + grow * curl_radius * (np.cos(angle) * side + np.sin(angle) * up)
    return Hairstyle.from_dense(path.astype(np.float32))


def sample_batch(batch: int = 2, guides: int = 64, dense: int = 64, seed: int = 0) -> dict:
    """A training batch in the loader's layout (tress.data.loader) from sample hairstyles, odd
    rows curly, for model tests and benchmarks: dict of float32 torch tensors (B, G | D, ...)."""
    import torch

    from tress.core.spectral import decompose

    items = []
    for i in range(batch):
        spectrum = decompose(sample_hairstyle(guides + dense, seed=seed + i,
                                              curl_radius=0.008 * (i % 2)))
        g, d = np.arange(guides), np.arange(guides, guides + dense)
        items.append({
            "guide_uv": spectrum.root_uv[g], "guide_root": spectrum.root[g], "guide_low": spectrum.low[g],
            "dense_uv": spectrum.root_uv[d], "dense_root": spectrum.root[d],
            "dense_low": spectrum.low[d], "dense_high": spectrum.high[d],
        })
    return {k: torch.from_numpy(np.stack([item[k] for item in items]).astype(np.float32))
            for k in items[0]}
