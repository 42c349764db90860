"""The scalp UV map as a table: what generation outside Python's ScalpMap (the browser, the
ONNX generator) uses to put a root's uv on the head.

A regular (S, S) grid of scalp points, point[j, i] = ScalpMap.from_uv((i, j) / (S - 1)), rows v
and columns u, read bilinearly (uv clamped to [0, 1]). At S = 256 the table is 768 KB of
float32 and within 0.03 mm of the exact map inside the hairline (docs/generation.md).
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

DEFAULT_SIZE = 256


@dataclass(frozen=True)
class UVTable:
    points: np.ndarray  # (S, S, 3) float32, [v index, u index, xyz]

    @classmethod
    def build(cls, size: int = DEFAULT_SIZE, scalp=None) -> UVTable:
        if scalp is None:
            from tress.head.scalp import canonical_scalp

            scalp = canonical_scalp()
        t = np.linspace(0.0, 1.0, size)
        u, v = np.meshgrid(t, t)  # (S, S): rows v, columns u
        points = scalp.from_uv(np.stack([u.ravel(), v.ravel()], 1)).points
        return cls(points.reshape(size, size, 3).astype(np.float32))

    @property
    def size(self) -> int:
        return self.points.shape[0]

    def lookup(self, uv) -> np.ndarray:
        """(N, 2) uv -> (N, 3) float32 scalp points, bilinear in float64."""
        uv = np.clip(np.asarray(uv, np.float64).reshape(-1, 2), 0.0, 1.0) * (self.size - 1)
        i = np.minimum(np.floor(uv).astype(np.int64), self.size - 2)  # (N, 2) cell corner
        t = uv - i  # (N, 2) place inside the cell
        p = self.points.astype(np.float64)
        iu, iv, tu, tv = i[:, 0], i[:, 1], t[:, :1], t[:, 1:]
        bottom = p[iv, iu] * (1 - tu) + p[iv, iu + 1] * tu
        top = p[iv + 1, iu] * (1 - tu) + p[iv + 1, iu + 1] * tu
        return (bottom * (1 - tv) + top * tv).astype(np.float32)

    def write(self, path) -> None:
        """Raw little-endian float32, (S, S, 3) row-major."""
        Path(path).write_bytes(self.points.astype("<f4").tobytes())

    @classmethod
    def read(cls, path, size: int) -> UVTable:
        data = Path(path).read_bytes()
        if len(data) != size * size * 3 * 4:
            raise ValueError(f"{path}: expected {size * size * 12} bytes for a {size} x {size} "
                             f"UV table, found {len(data)}")
        return cls(np.frombuffer(data, "<f4").reshape(size, size, 3).astype(np.float32))
