"""A voxel signed-distance grid of the canonical head: the collision queries of grooming.

`Head.sdf` and even `Head.field` evaluate several primitives per point, too slow for every point
of every relaxation round of a 10,000 x 100 hairstyle (docs/synth.md has the costs). The grid samples the head once per process (field at every
node, the exact sdf on nodes near the skin) and answers by trilinear interpolation: eight
gathers a point, with the interpolant's analytic gradient as the push-out direction.

Accuracy (within 3 mm of the skin, against Head.sdf): p99 0.36 mm, max ~1 mm at the neck's
flat bottom rim, far from any hair root. Grooming keeps hair SKIN_CLEARANCE (tress.head.sdf) above
the skin in the grid's distance, which covers that error (docs/synth.md has the measured penetration).
"""
from __future__ import annotations

import functools
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from tress.head.sdf import CANONICAL_HEAD, Head

STEP = 0.004  # metres between nodes; 3 mm nodes halve the error for three times the build
BAND = 3 * STEP  # nodes with |field| under this get the exact sdf: every node of every cell
# that a point within one step of the skin interpolates from (|field| <= |sdf| near the head)


@dataclass(frozen=True)
class HeadGrid:
    """Signed distance sampled on a regular grid.

    lo: (3,) float64 position of node (0, 0, 0); step: node spacing in metres;
    values: (nx, ny, nz) float32 signed distance, negative inside.
    A point outside the grid reads the value at the nearest grid point q plus |p - q|: the grid
    pads the head by 1.5 cm, so q is outside the head and p lies beyond q, nearly along the
    head's normal there.
    """

    lo: np.ndarray
    step: float
    values: np.ndarray

    def distance(self, points: np.ndarray) -> np.ndarray:
        """(M,) float64 signed distance of (M, 3) points (float32 grid coordinates)."""
        return self._interpolate(points, gradient=False)[0]

    def distance_and_normal(self, points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(M,) signed distance and (M, 3) unit outward normal, float64 (the cell offsets are)."""
        d, g = self._interpolate(points, gradient=True)
        return d, g / np.maximum(np.linalg.norm(g, axis=1, keepdims=True), 1e-12)

    def nearest(self, points: np.ndarray) -> np.ndarray:
        """(M,) float32 value of the nearest node: one gather, for culling far points.

        Off the true distance by at most step * sqrt(3) / 2 (the sdf is 1-Lipschitz) plus the
        node error.
        """
        shape = np.array(self.values.shape, np.int32)
        # In place and in int32: this runs over every point of a hairstyle (1M for 10,000 strands).
        g = np.asarray(points, np.float32) - self.lo.astype(np.float32)
        g /= np.float32(self.step)
        idx = np.rint(g, out=g).astype(np.int32)
        np.minimum(idx, shape - 1, out=idx)
        np.maximum(idx, 0, out=idx)
        return self.values.ravel()[(idx[:, 0] * shape[1] + idx[:, 1]) * shape[2] + idx[:, 2]]

    # -- as a file of the model package (docs/export.md), read by the browser's keep-out stage
    def spec(self, file: str) -> dict:
        """The manifest's description of this grid written as `file`."""
        return {"file": file, "shape": list(self.values.shape), "lo": self.lo.tolist(),
                "step": self.step, "dtype": "float32", "units": "metres",
                "layout": "row-major [x][y][z], node (i, j, k) at lo + step * (i, j, k); "
                          "trilinear; past the grid: the nearest grid point's value + distance"}

    def write(self, path) -> None:
        """Raw little-endian float32 values, (nx, ny, nz) row-major."""
        Path(path).write_bytes(self.values.astype("<f4").tobytes())

    @classmethod
    def read(cls, path, spec: dict) -> HeadGrid:
        shape = tuple(int(n) for n in spec["shape"])
        data = Path(path).read_bytes()
        if len(shape) != 3 or min(shape) < 2 or len(data) != 4 * np.prod(shape):
            raise ValueError(f"{path}: expected {4 * int(np.prod(shape))} bytes for a "
                             f"{' x '.join(map(str, shape))} head grid, found {len(data)}")
        values = np.frombuffer(data, "<f4").reshape(shape).astype(np.float32)
        return cls(np.asarray(spec["lo"], np.float64), float(spec["step"]), values)

    def _cell(self, points) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(M, 3) points -> the corner of their cell (M, 3) int, their place in it (M, 3) float64
        and how far past the grid they are (M,) float32 (0 inside it)."""
        shape = np.array(self.values.shape)
        g = (np.asarray(points, np.float32) - self.lo.astype(np.float32)) / np.float32(self.step)
        inside = np.clip(g, 0, shape - 1)
        beyond = np.float32(self.step) * np.linalg.norm(g - inside, axis=1)
        i = np.minimum(np.floor(inside), shape - 2).astype(np.int64)
        return i, inside - i, beyond

    def _interpolate(self, points, gradient: bool):
        i, f, beyond = self._cell(points)
        fx, fy, fz = f.T  # (M,) each
        c = _corners(self.values, i)  # the cell's 8 corner values
        # Along z, then y, then x; the gradient differentiates the same trilinear form.
        z00, z01, z10, z11, y0, y1 = _along_z_then_y(c, fy, fz)
        d = y0 + fx * (y1 - y0) + beyond
        if not gradient:
            return d, None
        dz = lambda a, b: c[a, b, 1] - c[a, b, 0]  # noqa: E731
        gz0 = dz(0, 0) + fy * (dz(0, 1) - dz(0, 0))
        gz1 = dz(1, 0) + fy * (dz(1, 1) - dz(1, 0))
        grad = np.column_stack([y1 - y0, (z01 - z00) + fx * ((z11 - z10) - (z01 - z00)),
                                gz0 + fx * (gz1 - gz0)])
        return d, grad / np.float32(self.step)


def _corners(table: np.ndarray, i: np.ndarray) -> dict:
    """The 8 corners (a, b, e) of cells i (M, 3) of an (nx, ny, nz, ...) table."""
    return {(a, b, e): table[i[:, 0] + a, i[:, 1] + b, i[:, 2] + e]
            for a in (0, 1) for b in (0, 1) for e in (0, 1)}


def _along_z_then_y(c: dict, fy: np.ndarray, fz: np.ndarray) -> tuple[np.ndarray, ...]:
    """The first two passes of the trilinear form: z00, z01, z10, z11 (along z), y0, y1 (along y)."""
    z00 = c[0, 0, 0] + fz * (c[0, 0, 1] - c[0, 0, 0])
    z01 = c[0, 1, 0] + fz * (c[0, 1, 1] - c[0, 1, 0])
    z10 = c[1, 0, 0] + fz * (c[1, 0, 1] - c[1, 0, 0])
    z11 = c[1, 1, 0] + fz * (c[1, 1, 1] - c[1, 1, 0])
    return z00, z01, z10, z11, z00 + fy * (z01 - z00), z10 + fy * (z11 - z10)


@dataclass(frozen=True)
class SmoothHeadGrid(HeadGrid):
    """A HeadGrid whose normals are continuous: the trilinear interpolation of the nodes' own
    gradients (np.gradient: central differences, one-sided at the grid's faces) rather than the
    gradient of the trilinear interpolant, which jumps across cell faces.

    What generation's keep-out stage reads (tress.runtime.keepout): a point pushed out of the head then
    moves continuously with where it was, so float differences between two runs (the browser's
    WebGPU and WASM, Python and TypeScript) stay small instead of sending a strand round the head
    another way.
    """

    def __post_init__(self) -> None:
        gradient = np.stack(np.gradient(self.values, np.float32(self.step)), axis=-1)  # (nx, ny, nz, 3)
        object.__setattr__(self, "node_gradient", gradient.astype(np.float32))

    def distance_and_normal(self, points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        d = self.distance(points)
        i, f, _ = self._cell(points)
        fx, fy, fz = f[:, :1], f[:, 1:2], f[:, 2:]  # (M, 1) each
        *_, y0, y1 = _along_z_then_y(_corners(self.node_gradient, i), fy, fz)  # (M, 3) corner gradients
        grad = y0 + fx * (y1 - y0)  # (M, 3)
        length = np.sqrt(grad[:, 0] * grad[:, 0] + grad[:, 1] * grad[:, 1] + grad[:, 2] * grad[:, 2])
        return d, grad / np.maximum(length, 1e-12)[:, None]


def build_grid(head: Head = CANONICAL_HEAD, step: float = STEP) -> HeadGrid:
    """Sample `head` over its bounds: field everywhere, exact sdf within BAND of the skin."""
    lo, hi = head.bounds
    counts = np.ceil((hi - lo) / step).astype(int) + 1
    axes = [lo[i] + step * np.arange(counts[i]) for i in range(3)]
    nodes = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, 3)
    values = head.field(nodes)
    near = np.abs(values) < BAND
    values[near] = head.sdf(nodes[near])
    return HeadGrid(lo, step, values.reshape(*counts).astype(np.float32))


@functools.lru_cache(maxsize=1)
def head_grid() -> HeadGrid:
    """The HeadGrid of CANONICAL_HEAD, built once per process (~0.25 s)."""
    return build_grid()
