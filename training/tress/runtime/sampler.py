"""The seeded sampler Python and the browser share (docs/sampler.md is the specification).

PCG32 (O'Neill's pcg32_random_r: 64-bit LCG state, XSH-RR output) gives 32-bit words; a word w
becomes the uniform (w >> 8) * 2^-24 in [0, 1) (exact in float32 and float64); normals come from
Box-Muller on pairs of words, with its log, cos and sin evaluated by fixed sequences of IEEE-754
+ - * / (never the platform's libm, whose last bits differ between CPUs and languages), so every
draw is bit-identical on every machine and in the browser; roots are drawn from a density map by
inverse-CDF sampling of its cells and a uniform place inside the cell. Every draw of a hairstyle has its own stream, so
asking for more strands leaves the latent, the guides and the first strands as they were:

    stream 1  z, the guide latent         (seed)
    stream 2  guide roots                 (seed)
    stream 3  dense roots                 (seed)
    stream 4  z_curl, the curl latent     (curl seed)
    stream 5  the guides' curl codes      (curl seed)
    stream 6  the style prior's component (seed)

Words are generated in bulk with the LCG's jump-ahead (state_k = a^k s_0 + c (1 + a + ... +
a^(k-1)) mod 2^64, uint64 arithmetic wraps), so words come as whole arrays, not one at a time.
"""
from __future__ import annotations

import numpy as np

MULTIPLIER = np.uint64(6364136223846793005)
LN2 = 0.6931471805599453  # the float64 nearest ln 2 (the same literal in sampler.ts)
SQRT2 = 1.4142135623730951  # the float64 nearest sqrt 2
HALF_PI = 1.5707963267948966  # the float64 nearest pi / 2
# Series coefficients, each from the previous by one correctly rounded division, so both
# languages hold the same bits: atanh (1 / (2i + 1)), sin ((-1)^i / (2i + 1)!), cos ((-1)^i / (2i)!).
# Enough terms that the first left out is below 1e-17 on the reduced ranges (|s| <= 0.172 for
# the log, |a| <= pi / 4 for sin and cos).
LOG_TERMS, TRIG_TERMS = 12, 10
ATANH_SERIES = [1.0 / (2 * i + 1) for i in range(LOG_TERMS)]
SIN_SERIES, COS_SERIES = [1.0], [1.0]
for _i in range(1, TRIG_TERMS):
    SIN_SERIES.append(SIN_SERIES[-1] / -((2 * _i) * (2 * _i + 1)))
    COS_SERIES.append(COS_SERIES[-1] / -((2 * _i - 1) * (2 * _i)))

STREAM_Z, STREAM_GUIDE_ROOTS, STREAM_DENSE_ROOTS, STREAM_CURL, STREAM_CURL_CODES, STREAM_STYLE = 1, 2, 3, 4, 5, 6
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
        cos then sin of each pair; an odd n drops the last sine. Bit-identical everywhere:
        log_of_u1 and cos_sin_turns use only + - * / and sqrt (docs/sampler.md)."""
        w = self.words(2 * ((n + 1) // 2)).reshape(-1, 2)
        k = (w[:, 0] >> np.uint32(8)).astype(np.float64) + 1.0  # u1 = k 2^-24, k in 1 .. 2^24
        t = (w[:, 1] >> np.uint32(8)).astype(np.float64) * 2.0**-24  # u2
        r = np.sqrt(-2.0 * log_of_u1(k))
        cos, sin = cos_sin_turns(t)
        return np.stack([r * cos, r * sin], 1).reshape(-1)[:n]


def log_of_u1(k: np.ndarray) -> np.ndarray:
    """ln(k 2^-24) for integers k in 1 .. 2^24 held as float64.

    k = m 2^e with m in [1, 2) (exact: frexp moves the exponent), m halved once more when above
    sqrt 2, so m is in [0.707, 1.414]; ln m = 2 atanh(s), s = (m - 1) / (m + 1), |s| <= 0.172, by
    its series in s^2 (Horner, LOG_TERMS terms); ln(k 2^-24) = (e - 24) ln 2 + ln m.
    """
    m, e = np.frexp(k)  # k = m 2^e, m in [0.5, 1)
    m, e = m * 2.0, (e - 1).astype(np.float64)
    high = m > SQRT2
    m, e = np.where(high, m * 0.5, m), np.where(high, e + 1.0, e)
    s = (m - 1.0) / (m + 1.0)
    s2 = s * s
    series = np.full_like(s, ATANH_SERIES[-1])
    for c in reversed(ATANH_SERIES[:-1]):
        series = series * s2 + c
    return (e - 24.0) * LN2 + (2.0 * s) * series


def cos_sin_turns(t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """cos(2 pi t), sin(2 pi t) for t in [0, 1), multiples of 2^-24.

    4t = q + f exactly (q the quadrant, f in [0, 1)); g = min(f, 1 - f) in [0, 0.5], a = g pi/2
    in [0, pi/4]; sin a and cos a by their Taylor series in a^2 (Horner, TRIG_TERMS terms), swapped
    when f > 0.5 (cos(f pi/2) = sin((1 - f) pi/2)), then rotated by q quarter turns.
    """
    x = t * 4.0
    q = np.floor(x)
    f = x - q
    swap = f > 0.5
    a = np.where(swap, 1.0 - f, f) * HALF_PI
    a2 = a * a
    sin_series = np.full_like(a, SIN_SERIES[-1])
    cos_series = np.full_like(a, COS_SERIES[-1])
    for s, c in zip(reversed(SIN_SERIES[:-1]), reversed(COS_SERIES[:-1])):
        sin_series = sin_series * a2 + s
        cos_series = cos_series * a2 + c
    sin_a = a * sin_series
    cos_f, sin_f = np.where(swap, sin_a, cos_series), np.where(swap, cos_series, sin_a)
    cos = np.select([q == 0, q == 1, q == 2], [cos_f, -sin_f, -cos_f], sin_f)
    sin = np.select([q == 0, q == 1, q == 2], [sin_f, cos_f, -sin_f], -cos_f)
    return cos, sin


def density_roots(weights: np.ndarray, uniforms: np.ndarray) -> np.ndarray:
    """Roots from one (H, W) map of non-negative cell weights and (n, 3) uniforms: (n, 2) uv.

    Per root: target = u0 * total; the cell is the first (row-major, v * W + u) whose running
    float64 sum exceeds the target, never one of weight 0; then uv = ((col + u1) / W,
    (row + u2) / H). Same rule as tress.runtime.torch_generate.density_roots_torch.
    """
    weights = np.asarray(weights, np.float64)
    if weights.ndim != 2:
        raise ValueError(f"Expected an (H, W) map, got shape {weights.shape}")
    h, w = weights.shape
    flat = weights.reshape(-1)
    if not np.isfinite(flat).all() or (flat < 0).any() or not flat.sum() > 0:
        raise ValueError("Density weights must be finite, non-negative, with a positive total")
    cell = pick(flat, uniforms[:, 0])
    col, row = cell % w, cell // w
    return np.stack([(col + uniforms[:, 1]) / w, (row + uniforms[:, 2]) / h], 1)


def pick(weights: np.ndarray, u: np.ndarray) -> np.ndarray:
    """Indices drawn from float64 `weights` (non-negative, positive total) by uniforms `u`: the
    first index whose running sum exceeds u x total, never past the last positive weight."""
    cdf = np.cumsum(weights)
    return np.minimum(np.searchsorted(cdf, u * cdf[-1], side="right"), np.flatnonzero(weights > 0)[-1])


def style_component(weights: np.ndarray, seed: int) -> int:
    """The style prior's component of a hairstyle seed (stream 6), among candidates of these
    float64 weights."""
    return int(pick(np.asarray(weights, np.float64), PCG32(seed, STREAM_STYLE).uniforms(1))[0])


def latent(seed: int, size: int, stream: int = STREAM_Z) -> np.ndarray:
    """(size,) float32 latent draw of a seed."""
    return PCG32(seed, stream).normals(size).astype(np.float32)


def roots(weights: np.ndarray, seed: int, n: int, stream: int) -> np.ndarray:
    """(n, 2) float32 uv: the first n roots of `stream` (3 uniforms each)."""
    return density_roots(weights, PCG32(seed, stream).uniforms(3 * n).reshape(n, 3)).astype(np.float32)


def guide_codes(seed: int, guides: int, size: int) -> np.ndarray:
    """(guides, size) float32 curl codes of a curl seed, guide after guide (stream 5): more
    guides keep the first guides' codes."""
    return latent(seed, guides * size, STREAM_CURL_CODES).reshape(guides, size)
