"""One hairstyle of the dataset on disk: an uncompressed .npz written atomically.

Arrays (N strands, K stored guides):
  root_uv (N, 2) float32   scalp uv of every root
  root    (N, 3) float32   root position, metres (float16 would cost ~1 mm at y = 1.7 m)
  low     (N, 16, 3) float16   root-centred low-pass curves, metres
  high    (N, 32, 3) float16   DCT coefficients [8, 40) of the strand derivative
  guides  (K,) int32       indices of the k-medoids guide strands, sorted
and scalars: style (str), seed (int; -1 for files), source (str), format (int), and the float16
rounding error measured on this shard (low_f16_max_m, high_f16_max).

float16 halves the size (2.9 MB instead of 5.8 MB per 10,000-strand hairstyle); the rounding
costs at most ~0.15 mm on a 60 cm strand, two orders below the chamfer distances the model is
evaluated at, and the card reports the measured maximum.
"""
from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from tress.atomic import atomic_path

FORMAT_VERSION = 1
_ARRAYS = {"root_uv": np.float32, "root": np.float32, "low": np.float16, "high": np.float16,
           "guides": np.int32}


@dataclass
class Shard:
    """A decomposed hairstyle with its guides; arrays as in the module docstring."""

    root_uv: np.ndarray
    root: np.ndarray
    low: np.ndarray
    high: np.ndarray
    guides: np.ndarray
    style: str
    seed: int
    source: str
    low_f16_max_m: float = 0.0
    high_f16_max: float = 0.0

    def __len__(self) -> int:
        return len(self.root)

    @classmethod
    def from_spectrum(cls, spectrum, guides: np.ndarray, *, style: str, seed: int,
                      source: str) -> Shard:
        """Round a StrandSpectrum's curves to float16 and record the rounding error."""
        low, high = spectrum.low.astype(np.float16), spectrum.high.astype(np.float16)
        return cls(
            root_uv=spectrum.root_uv.astype(np.float32), root=spectrum.root.astype(np.float32),
            low=low, high=high, guides=np.sort(guides).astype(np.int32),
            style=style, seed=seed, source=source,
            low_f16_max_m=float(np.abs(low.astype(np.float32) - spectrum.low).max()),
            high_f16_max=float(np.abs(high.astype(np.float32) - spectrum.high).max()),
        )

    def save(self, path: Path) -> None:
        """Write to a temp file beside `path`, then rename: a shard is whole or absent."""
        with atomic_path(path) as tmp, open(tmp, "wb") as f:
            np.savez(f, format=FORMAT_VERSION, style=self.style, seed=self.seed, source=self.source,
                     low_f16_max_m=self.low_f16_max_m, high_f16_max=self.high_f16_max,
                     **{name: getattr(self, name) for name in _ARRAYS})
            f.flush()
            os.fsync(f.fileno())

    @classmethod
    def load(cls, path: Path) -> Shard:
        with np.load(path, allow_pickle=False) as z:
            if int(z["format"]) != FORMAT_VERSION:
                raise ValueError(f"{path}: shard format {int(z['format'])}, this Tress reads "
                                 f"{FORMAT_VERSION}; rebuild the dataset")
            arrays = {name: z[name].astype(dtype, copy=False) for name, dtype in _ARRAYS.items()}
            return cls(**arrays, style=str(z["style"]), seed=int(z["seed"]), source=str(z["source"]),
                       low_f16_max_m=float(z["low_f16_max_m"]), high_f16_max=float(z["high_f16_max"]))
