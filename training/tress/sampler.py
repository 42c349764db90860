"""The seeded sampler Python and the browser share (docs/sampler.md is the specification).

PCG32 (O'Neill's pcg32_random_r: 64-bit LCG state, XSH-RR output) gives 32-bit words; a word w
becomes the uniform (w >> 8) * 2^-24 in [0, 1) (exact in float32 and float64); normals come from
Box-Muller on pairs of words; roots are drawn from a density map by inverse-CDF sampling of its
cells and a uniform place inside the cell. Every draw of a hairstyle has its own stream, so
asking for more strands leaves the latent, the guides and the first strands as they were:

    stream 1  z, the guide latent         (seed)
    stream 2  guide roots                 (seed)
    stream 3  dense roots                 (seed)
    stream 4  z_curl, the curl latent     (curl seed)

Words are generated in bulk with the LCG's jump-ahead (state_k = a^k s_0 + c (1 + a + ... +
a^(k-1)) mod 2^64, uint64 arithmetic wraps), so a million words take milliseconds.
"""
from __future__ import annotations

import numpy as np

MULTIPLIER = np.uint64(6364136223846793005)
STREAM_Z, STREAM_GUIDE_ROOTS, STREAM_DENSE_ROOTS, STREAM_CURL = 1, 2, 3, 4
MAX_SEED = 2**32 - 1  # seeds are 32-bit so links and JSON carry them exactly


def check_seed(seed, name: str = "seed") -> int:
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or not 0 <= seed <= MAX_SEED:
        raise ValueError(f"{name} must be an integer in 0..{MAX_SEED}, got {seed!r}")
    return int(seed)


class PCG32:
    """pcg32 seeded as pcg32_srandom_r(seed, stream)."""

    def __init__(self, seed: int, stream: int) -> None:
        self.inc = np.uint64((check_seed(stream, "stream") << 1) | 1)
        self.state = np.uint64(0)
        with np.errstate(over="ignore"):
            self.state = self.state * MULTIPLIER + self.inc
            self.state = self.state + np.uint64(check_seed(seed))
            self.state = self.state * MULTIPLIER + self.inc

    def words(self, n: int) -> np.ndarray:
        """The next n outputs, (n,) uint32."""
        if n < 0:
            raise ValueError(f"n must be non-negative, got {n}")
        if n == 0:
            return np.zeros(0, np.uint32)
        with np.errstate(over="ignore"):
            powers = np.empty(n, np.uint64)  # a^k, k = 0..n-1
            powers[0] = 1
            powers[1:] = MULTIPLIER
            np.multiply.accumulate(powers, out=powers)
            sums = np.cumsum(np.concatenate([[np.uint64(0)], powers[:-1]]), dtype=np.uint64)
            old = powers * self.state + sums * self.inc  # the states the outputs come from
            self.state = old[-1] * MULTIPLIER + self.inc
        xorshifted = (((old >> np.uint64(18)) ^ old) >> np.uint64(27)).astype(np.uint32)
        rot = (old >> np.uint64(59)).astype(np.uint32)
        return (xorshifted >> rot) | (xorshifted << ((np.uint32(32) - rot) & np.uint32(31)))

    def uniforms(self, n: int) -> np.ndarray:
        """(n,) float64 in [0, 1), multiples of 2^-24."""
        return (self.words(n) >> np.uint32(8)).astype(np.float64) * 2.0**-24

    def normals(self, n: int) -> np.ndarray:
        """(n,) float64 standard normals: Box-Muller on word pairs (u1 in (0, 1], u2 in [0, 1)),
        cos then sin of each pair; an odd n drops the last sine."""
        w = self.words(2 * ((n + 1) // 2)).reshape(-1, 2)
        u1 = ((w[:, 0] >> np.uint32(8)).astype(np.float64) + 1.0) * 2.0**-24
        u2 = (w[:, 1] >> np.uint32(8)).astype(np.float64) * 2.0**-24
        r = np.sqrt(-2.0 * np.log(u1))
        angle = 2.0 * np.pi * u2
        return np.stack([r * np.cos(angle), r * np.sin(angle)], 1).reshape(-1)[:n]


def sample_roots(weights: np.ndarray, uniforms: np.ndarray) -> np.ndarray:
    """Roots from one (H, W) map of non-negative cell weights and (n, 3) uniforms: (n, 2) uv.

    Per root: target = u0 * total; the cell is the first (row-major, v * W + u) whose running
    float64 sum exceeds the target, never one of weight 0; then uv = ((col + u1) / W,
    (row + u2) / H). Same rule as tress.models.sample.sample_roots.
    """
    weights = np.asarray(weights, np.float64)
    if weights.ndim != 2:
        raise ValueError(f"Expected an (H, W) map, got shape {weights.shape}")
    h, w = weights.shape
    flat = weights.reshape(-1)
    if not np.isfinite(flat).all() or (flat < 0).any() or not flat.sum() > 0:
        raise ValueError("Density weights must be finite, non-negative, with a positive total")
    cdf = np.cumsum(flat)
    cell = np.searchsorted(cdf, uniforms[:, 0] * cdf[-1], side="right")
    cell = np.minimum(cell, np.flatnonzero(flat > 0)[-1])
    col, row = cell % w, cell // w
    return np.stack([(col + uniforms[:, 1]) / w, (row + uniforms[:, 2]) / h], 1)


def latent(seed: int, size: int, stream: int = STREAM_Z) -> np.ndarray:
    """(size,) float32 latent draw of a seed."""
    return PCG32(seed, stream).normals(size).astype(np.float32)


def roots(weights: np.ndarray, seed: int, n: int, stream: int) -> np.ndarray:
    """(n, 2) float32 uv: the first n roots of `stream` (3 uniforms each)."""
    return sample_roots(weights, PCG32(seed, stream).uniforms(3 * n).reshape(n, 3)).astype(np.float32)
