"""Measures of groomed hair, shared by the tests, the docs and the benchmark."""
from __future__ import annotations

import numpy as np

from tress.core.hairstyle import Hairstyle
from tress.core.spectral import DEFAULT, derivative_spectrum


def curl_energy(hair: Hairstyle | np.ndarray, lo: int = DEFAULT.low_cut,
                hi: int = DEFAULT.high_cut) -> np.ndarray:
    """(N,) share of each strand's spectral energy in DCT coefficients [lo, hi) of its
    derivative: the curl band of the representation (tress.core.spectral keeps [8, 40) as l~^H).

    hair: a Hairstyle of equal-length strands or an (N, P, 3) array. 0 for a straight strand,
    near 1 for a tight coil.
    """
    x = hair.dense() if isinstance(hair, Hairstyle) else np.asarray(hair)
    coeffs = derivative_spectrum(x.astype(np.float64))
    energy = (coeffs ** 2).sum(axis=2)  # (N, P - 1)
    return energy[:, lo:hi].sum(axis=1) / np.maximum(energy.sum(axis=1), 1e-30)


def segment_deviation(hair: Hairstyle) -> np.ndarray:
    """(N,) largest |segment / mean segment - 1| of each strand: how far its segments stray
    from its own mean segment length (0: all equal)."""
    seg = np.linalg.norm(np.diff(hair.dense().astype(np.float64), axis=1), axis=2)
    return np.abs(seg / seg.mean(axis=1, keepdims=True) - 1).max(axis=1)
