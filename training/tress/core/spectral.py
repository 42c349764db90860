"""The spectral split of strands (paper section 2.1 and 2.3).

A strand l (P = 100 points) becomes (r, l^L, l~^H):
  derivative d(t) = l(t+1) - l(t)                      (N, 99, 3)
  D = DCT-II(d), orthonormal, along t                   (N, 99, 3)
  l^L: D[:low_cut] -> iDCT -> cumsum -> root-centred curve (N, 100, 3), spline-sampled to
       2 * low_cut points                               (N, 16, 3)
  l~^H: D[low_cut:high_cut]                             (N, 32, 3)
Working on the derivative keeps the root fixed at the origin; the DCT's even extension avoids the
Gibbs oscillation a DFT shows on open curves (Fig. 2, 6). `compose` is the exact inverse recipe,
with a curliness factor on the high band; the TypeScript app implements it identically.
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from typing import Literal

import numpy as np
from scipy.fft import dct, idct, irfft, rfft
from scipy.interpolate import CubicSpline

from tress.core.hairstyle import Hairstyle


@dataclass(frozen=True)
class SpectralConfig:
    """Representation constants; the defaults are the paper's (section 2.3)."""

    n_points: int = 100  # points per strand after arc-length resampling (the datasets' 100)
    low_cut: int = 8  # DCT coefficients [0, low_cut) form the guide-level low-pass curve
    high_cut: int = 40  # [low_cut, high_cut) are kept as curl detail; above is noise

    def __post_init__(self) -> None:
        if not 1 <= self.low_cut <= self.high_cut <= self.n_points - 1:
            raise ValueError(
                f"Expected 1 <= low_cut <= high_cut <= n_points - 1, got low_cut={self.low_cut}, "
                f"high_cut={self.high_cut}, n_points={self.n_points}"
            )

    @property
    def low_points(self) -> int:
        """Points of the stored low-pass curve: twice the cut-off, Nyquist's rate (paper 2.3)."""
        return 2 * self.low_cut

    @property
    def high_coeffs(self) -> int:
        return self.high_cut - self.low_cut


DEFAULT = SpectralConfig()


@dataclass
class StrandSpectrum:
    """A hairstyle in the doubly hierarchical representation.

    root_uv: (N, 2) float32 scalp uv of each root.
    root:    (N, 3) float32 root position (world).
    low:     (N, 2 * low_cut, 3) float32 root-centred low-pass curve (low[:, 0] == 0).
    high:    (N, high_cut - low_cut, 3) float32 DCT coefficients of the derivative.
    """

    root_uv: np.ndarray
    root: np.ndarray
    low: np.ndarray
    high: np.ndarray
    config: SpectralConfig = DEFAULT

    def world_low(self) -> np.ndarray:
        """(N, 2 * low_cut, 3) low-pass curves placed at their roots: the space guides live in."""
        return self.low + self.root[:, None, :]

    def __len__(self) -> int:
        return len(self.root)


def decompose(hair: Hairstyle | np.ndarray, config: SpectralConfig = DEFAULT,
              root_uv: np.ndarray | None = None) -> StrandSpectrum:
    """Split strands into root, low-pass curve and high-frequency DCT coefficients.

    hair: a Hairstyle (resampled to config.n_points by arc length when needed) or a
          (N, n_points, 3) array of already resampled strands.
    root_uv: (N, 2) scalp uv of the roots; defaults to the hairstyle's own, else the canonical
          scalp map's projection of the roots.
    """
    strands = as_dense(hair, config.n_points)  # (N, P, 3)
    if root_uv is None and isinstance(hair, Hairstyle):
        root_uv = hair.root_uv
    root = strands[:, 0]
    if root_uv is None:
        from tress.head.scalp import canonical_scalp

        root_uv = canonical_scalp().to_uv(root)
    root_uv = np.asarray(root_uv, dtype=np.float32)
    if root_uv.shape != (len(strands), 2):
        raise ValueError(f"Expected root_uv of shape ({len(strands)}, 2), got {root_uv.shape}")
    ops = operators(config)
    return StrandSpectrum(
        root_uv=root_uv,
        root=root.astype(np.float32),
        low=_apply(ops.low, strands).astype(np.float32),  # (N, 2 * low_cut, 3)
        high=_apply(ops.high, strands).astype(np.float32),  # (N, high_cut - low_cut, 3)
        config=config,
    )


def compose(root: np.ndarray, low: np.ndarray, high: np.ndarray | None = None,
            curliness: float = 1.0, config: SpectralConfig = DEFAULT) -> np.ndarray:
    """Rebuild (N, n_points, 3) float32 strands from roots, low-pass curves and curl coefficients.

    root: (N, 3); low: (N, 2 * low_cut, 3) root-centred; high: (N, high_cut - low_cut, 3) or None
    (the low-pass hair). curliness scales the high band: 0 gives the low-pass hair, 1 the
    original, 2 doubles the curls.
    """
    root = np.asarray(root, dtype=np.float64)
    low = np.asarray(low, dtype=np.float64)
    n = len(root)
    if root.shape != (n, 3) or low.shape != (n, config.low_points, 3):
        raise ValueError(
            f"Expected root (N, 3) and low (N, {config.low_points}, 3), got {root.shape} and {low.shape}"
        )
    if not np.isfinite(curliness):
        raise ValueError(f"curliness must be finite, got {curliness}")
    ops = operators(config)
    strands = _apply(ops.from_low, low)  # (N, P, 3)
    if high is not None:
        high = np.asarray(high, dtype=np.float64)
        if high.shape != (n, config.high_coeffs, 3):
            raise ValueError(f"Expected high of shape (N, {config.high_coeffs}, 3), got {high.shape}")
        if curliness != 0.0:
            strands += _apply(ops.from_high, curliness * high)
    return (strands + root[:, None, :]).astype(np.float32)


def compose_spectrum(spectrum: StrandSpectrum, curliness: float = 1.0) -> np.ndarray:
    """compose() of a StrandSpectrum: (N, n_points, 3) float32."""
    return compose(spectrum.root, spectrum.low, spectrum.high, curliness, spectrum.config)


# ---------------------------------------------------------------------- the recipe
# Each step is written once, on (B, T, C) arrays along T, exactly as docs/representation.md
# states it. The whole split is linear in the strand, so `operators` runs the recipe on identity
# matrices once per configuration and decompose/compose become one matrix product each instead
# of a spline fitted per call.
def derivative_spectrum(curves: np.ndarray) -> np.ndarray:
    """(B, T, C) curves -> (B, T-1, C) orthonormal DCT-II of their derivative along T."""
    return dct(np.diff(curves, axis=1), type=2, norm="ortho", axis=1)


def decompose_recipe(strands: np.ndarray, config: SpectralConfig = DEFAULT):
    """Reference decomposition of (B, n_points, C) strands -> (low (B, 16, C), high (B, 32, C))."""
    coeffs = derivative_spectrum(strands)  # (B, P-1, C)
    low_band = np.zeros_like(coeffs)
    low_band[:, : config.low_cut] = coeffs[:, : config.low_cut]
    low_full = _integrate(idct(low_band, type=2, norm="ortho", axis=1))  # (B, P, C)
    low = resample_uniform(low_full, config.low_points)  # (B, 2 * low_cut, C)
    low = _exact_band(low, coeffs[:, : config.low_cut], config)
    return low, coeffs[:, config.low_cut : config.high_cut]


def compose_recipe(low: np.ndarray, high: np.ndarray | None, config: SpectralConfig = DEFAULT):
    """Reference composition: (B, 16, C) low and (B, 32, C) high -> (B, n_points, C), root at 0."""
    coeffs = derivative_spectrum(resample_uniform(low, config.n_points))  # (B, P-1, C)
    coeffs[:, config.low_cut :] = 0.0
    if high is not None:
        coeffs[:, config.low_cut : config.high_cut] = high
    return _integrate(idct(coeffs, type=2, norm="ortho", axis=1))


def _exact_band(low: np.ndarray, band: np.ndarray, config: SpectralConfig) -> np.ndarray:
    """Nudge the spline samples so compose's DCT of their spline is exactly `band`.

    A cubic spline through 2 * low_cut points is not band-limited, so plain samples would come
    back with their low band off by up to ~3e-5 m at the tip. The minimum-norm correction of the
    non-root points removes that, and compose(decompose(x)) is exact (tests/python/test_spectral.py).
    """
    band_of = _band_operator(config)  # (low_cut, low_points - 1): low[1:] -> low band
    residual = band - np.einsum("kp,bpc->bkc", band_of, low[:, 1:])
    out = low.copy()
    out[:, 1:] += np.einsum("pk,bkc->bpc", np.linalg.pinv(band_of), residual)
    return out


@lru_cache(maxsize=8)
def _band_operator(config: SpectralConfig) -> np.ndarray:
    eye = np.eye(config.low_points)[1:, :, None]  # (low_points - 1, low_points, 1), root fixed
    coeffs = derivative_spectrum(resample_uniform(eye, config.n_points))
    return coeffs[:, : config.low_cut, 0].T


@dataclass(frozen=True)
class Operators:
    low: np.ndarray  # (low_points, n_points): strand -> low-pass curve
    high: np.ndarray  # (high_coeffs, n_points): strand -> curl coefficients
    from_low: np.ndarray  # (n_points, low_points): low-pass curve -> root-centred strand
    from_high: np.ndarray  # (n_points, high_coeffs): curl coefficients -> strand offsets


@lru_cache(maxsize=8)
def operators(config: SpectralConfig) -> Operators:
    low, high = decompose_recipe(np.eye(config.n_points)[:, :, None], config)  # basis strands
    from_low = compose_recipe(np.eye(config.low_points)[:, :, None], None, config)
    from_high = compose_recipe(np.zeros((config.high_coeffs, config.low_points, 1)),
                               np.eye(config.high_coeffs)[:, :, None], config)
    return Operators(low=low[..., 0].T, high=high[..., 0].T,
                      from_low=from_low[..., 0].T, from_high=from_high[..., 0].T)


def _apply(operator: np.ndarray, curves: np.ndarray) -> np.ndarray:
    """(T_out, T_in) operator on (N, T_in, 3) curves -> (N, T_out, 3), as one matrix product."""
    n, t_in, c = curves.shape
    flat = np.asarray(curves, dtype=np.float64).transpose(1, 0, 2).reshape(t_in, n * c)
    return (operator @ flat).reshape(-1, n, c).transpose(1, 0, 2)


def resample_uniform(curves: np.ndarray, n: int) -> np.ndarray:
    """(B, T, C) curves -> (B, n, C) by a cubic spline through points uniform in t in [0, 1].

    The strand parameter, not arc length: compose and decompose are then linear maps, and the
    root (t = 0) and tip (t = 1) stay exactly where they are.
    """
    t = curves.shape[1]
    if t == n:
        return np.asarray(curves, dtype=np.float64).copy()
    return _apply(_spline_operator(t, n), curves)


@lru_cache(maxsize=16)
def _spline_operator(t_in: int, t_out: int) -> np.ndarray:
    """(t_out, t_in) matrix of the not-a-knot cubic spline through t_in uniform knots."""
    knots = np.linspace(0.0, 1.0, t_in)
    return CubicSpline(knots, np.eye(t_in), axis=0)(np.linspace(0.0, 1.0, t_out))


def _integrate(derivative: np.ndarray) -> np.ndarray:
    """(B, T-1, C) derivative -> (B, T, C) curve starting at the origin."""
    b, _, c = derivative.shape
    return np.concatenate([np.zeros((b, 1, c)), np.cumsum(derivative, axis=1)], axis=1)


def as_dense(hair, n_points: int) -> np.ndarray:
    """The (N, n_points, 3) float64 strands decompose reads: a Hairstyle resampled by arc length
    unless every strand has n_points already; an array checked."""
    if isinstance(hair, Hairstyle):
        counts = hair.counts
        if len(counts) == 0 or np.any(counts != n_points):
            hair = hair.resample(n_points)
        return hair.dense().astype(np.float64)
    strands = np.asarray(hair, dtype=np.float64)
    if strands.ndim != 3 or strands.shape[1:] != (n_points, 3):
        raise ValueError(f"Expected strands of shape (N, {n_points}, 3), got {strands.shape}")
    if not np.isfinite(strands).all():
        raise ValueError("Strands contain non-finite coordinates")
    return strands


# ---------------------------------------------------------------------- comparison filters (Fig. 6)
Transform = Literal["dct", "dft"]
Domain = Literal["position", "derivative"]


def lowpass(strands: np.ndarray, cut: int, transform: Transform = "dct",
            domain: Domain = "derivative") -> np.ndarray:
    """Keep the first `cut` frequency components of (N, P, 3) strands; returns (N, P, 3).

    The four filters compared in the paper's Fig. 6: DCT or DFT, on point positions or on the
    derivative (then integrated back from the root). Only the derivative form keeps the root
    exactly in place.
    """
    strands = np.asarray(strands, dtype=np.float64)
    if strands.ndim != 3 or strands.shape[2] != 3:
        raise ValueError(f"Expected strands of shape (N, P, 3), got {strands.shape}")
    if cut < 1:
        raise ValueError(f"cut must be at least 1, got {cut}")
    if domain not in ("position", "derivative"):
        raise ValueError(f"domain must be 'position' or 'derivative', got {domain!r}")
    signal = np.diff(strands, axis=1) if domain == "derivative" else strands
    length = signal.shape[1]
    if transform == "dct":
        c = dct(signal, type=2, norm="ortho", axis=1)
        c[:, cut:] = 0.0
        filtered = idct(c, type=2, norm="ortho", axis=1)
    elif transform == "dft":
        # DFT bin k oscillates at twice the rate of DCT coefficient k; keeping bins below cut / 2
        # compares the same frequency band with the same number of real coefficients.
        c = rfft(signal, axis=1)
        c[:, (cut + 1) // 2 :] = 0.0
        filtered = irfft(c, n=length, axis=1)
    else:
        raise ValueError(f"transform must be 'dct' or 'dft', got {transform!r}")
    if domain == "derivative":
        return _integrate(filtered) + strands[:, :1]
    return filtered


def lowpass_error(strands: np.ndarray, cut: int, transform: Transform = "dct",
                  domain: Domain = "derivative") -> float:
    """Mean Euclidean distance between the points of strands and their low-pass version (m)."""
    strands = np.asarray(strands, dtype=np.float64)
    return float(np.linalg.norm(lowpass(strands, cut, transform, domain) - strands, axis=2).mean())
