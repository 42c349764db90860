"""The renderer's rasteriser: orthographic cameras, and hair segments and head triangles turned
into fragments of one numpy z-buffer (tress.tools.render draws with it).

Hair segments are sampled at under one pixel apart and head triangles are scan-converted; each
buffer cell keeps the nearest fragment.

Shape letters: N strands, S segments, F head faces, M fragments (pixel samples).
"""
from __future__ import annotations

import copy
import functools
import math
from dataclasses import dataclass

import numpy as np

from tress.core.hairstyle import Hairstyle
from tress.head.sdf import CANONICAL_HEAD, HeadMesh

# View name -> (yaw about +Y from the face direction, elevation), degrees.
VIEWS: dict[str, tuple[float, float]] = {
    "front": (0.0, 0.0),
    "three_quarter": (35.0, 12.0),
    "side": (90.0, 0.0),
    "back": (180.0, 0.0),
}
MARGIN = 0.04  # fraction of the view left free around the framed bounds
HEAD_RESOLUTION = 112  # marching-cubes voxels along the head's longest side


# ---------------------------------------------------------------------------------- camera
@dataclass(frozen=True)
class Camera:
    """Orthographic camera onto a square buffer of `cells` x `cells`.

    rotation: (3, 3) rows are screen right, screen up and toward the viewer (world -> camera).
    centre:   (2,) camera-frame xy at the buffer's centre.  scale: buffer cells per metre.
    """

    rotation: np.ndarray
    centre: np.ndarray
    scale: float
    cells: int

    def project(self, points: np.ndarray) -> np.ndarray:
        """(M, 3) float64 buffer coordinates (column, row, depth in metres toward the viewer)
        of (M, 3) world points; row 0 is the top."""
        cam = np.asarray(points, np.float64) @ self.rotation.T
        col = (cam[:, 0] - self.centre[0]) * self.scale + 0.5 * self.cells
        row = (self.centre[1] - cam[:, 1]) * self.scale + 0.5 * self.cells
        return np.column_stack([col, row, cam[:, 2]])


def view_rotation(view: str) -> np.ndarray:
    """(3, 3) world -> camera rotation of a named view (rows: right, up, toward the viewer)."""
    yaw, pitch = (math.radians(a) for a in VIEWS[view])
    back = np.array([math.sin(yaw) * math.cos(pitch), math.sin(pitch),
                     math.cos(yaw) * math.cos(pitch)])
    right = np.cross([0.0, 1.0, 0.0], back)
    right /= np.linalg.norm(right)
    return np.stack([right, np.cross(back, right), back])


def frame_camera(view: str, points: np.ndarray, cells: int) -> Camera:
    """Camera of `view` whose square buffer holds every one of the (M, 3) points with MARGIN."""
    rotation = view_rotation(view)
    cam = points.astype(np.float64) @ rotation[:2].T
    lo, hi = cam.min(axis=0), cam.max(axis=0)
    extent = max(float((hi - lo).max()), 1e-6)
    return Camera(rotation, 0.5 * (lo + hi), cells * (1 - 2 * MARGIN) / extent, cells)


# ---------------------------------------------------------------------------------- geometry
@functools.lru_cache(maxsize=1)
def head_mesh() -> HeadMesh:
    """The canonical head mesh, built once per process (marching cubes costs more than a view)."""
    return CANONICAL_HEAD.mesh(HEAD_RESOLUTION)


@dataclass(frozen=True)
class Segments:
    """Every segment of a hairstyle.

    start:  (S,) int64 index of the first point (the segment runs to start + 1).
    strand: (S,) int64 strand of each segment.
    along:  (S,) float32 position of the segment's first point along its strand, 0 root .. 1 tip.
    """

    start: np.ndarray
    strand: np.ndarray
    along: np.ndarray


def hair_segments(hair: Hairstyle) -> Segments:
    """The segments of `hair`: consecutive points of one strand (tip-to-root pairs excluded)."""
    per_strand = np.maximum(hair.counts - 1, 0)
    strand = np.repeat(np.arange(hair.n_strands), per_strand)
    first = np.repeat(np.cumsum(per_strand) - per_strand, per_strand)
    index = np.arange(len(strand)) - first  # segment number within its strand
    start = hair.offsets[strand] + index
    along = (index / np.maximum(per_strand[strand], 1)).astype(np.float32)
    return Segments(start, strand, along)


# ---------------------------------------------------------------------------------- z-buffer
class ZBuffer:
    """Nearest-fragment buffer of `cells` x `cells`: each cell keeps one int64 key.

    A key is (quantised distance from the nearest depth) << id_bits | fragment id, so one
    np.minimum.at keeps the nearest fragment per cell and, among equally near ones, the lowest
    id: the result does not depend on the order fragments arrive in.
    """

    EMPTY = np.iinfo(np.int64).max

    def __init__(self, cells: int, depth_range: tuple[float, float], n_ids: int):
        self.cells = cells
        self.id_bits = max(int(n_ids).bit_length(), 1)
        self.levels = float((1 << (62 - self.id_bits)) - 1)
        self.near, far = depth_range
        self.per_metre = self.levels / max(self.near - far, 1e-9)
        self.keys = np.full(cells * cells, self.EMPTY, np.int64)

    def quantise(self, depth: np.ndarray) -> np.ndarray:
        """(M,) int64 depth keys: 0 at the nearest depth, larger farther away."""
        q = np.clip((self.near - depth) * self.per_metre, 0.0, self.levels)
        return q.astype(np.int64)

    def add(self, cell: np.ndarray, depth: np.ndarray, ids: np.ndarray) -> None:
        """Offer (M,) fragments at flat cell indices with depths (metres) and ids."""
        np.minimum.at(self.keys, cell, (self.quantise(depth) << self.id_bits) | ids)

    def empty_like(self) -> ZBuffer:
        """An empty buffer with the same size, depth quantisation and id bits."""
        other = copy.copy(self)
        other.keys = np.full_like(self.keys, self.EMPTY)
        return other

    def ids(self) -> np.ndarray:
        """(cells^2,) int64 winning id per cell, -1 where empty."""
        ids = self.keys & ((1 << self.id_bits) - 1)
        return np.where(self.keys == self.EMPTY, -1, ids)

    def depth_keys(self) -> np.ndarray:
        """(cells^2,) int64 quantised depth per cell (huge where empty)."""
        return self.keys >> self.id_bits

    def depth(self) -> np.ndarray:
        """(cells^2,) float64 metres toward the viewer per cell, -inf where empty."""
        depth = self.near - self.depth_keys() / self.per_metre
        return np.where(self.keys == self.EMPTY, -np.inf, depth)


def line_samples(p0: np.ndarray, p1: np.ndarray) -> np.ndarray:
    """(S,) int64 samples per (S, 3) buffer-space segment: floor of its longest screen axis + 1."""
    return np.floor(np.abs(p1[:, :2] - p0[:, :2]).max(axis=1)).astype(np.int64) + 1


def line_fragments(p0: np.ndarray, p1: np.ndarray, ids: np.ndarray, cells: int,
                   width: int = 1) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Fragments of (S, 3) buffer-space segments p0 -> p1 as lines `width` cells wide.

    Each segment gets floor(L) + 1 samples at t = j / n (L its longest screen axis in cells), so
    consecutive samples are under a cell apart and the next segment's t = 0 closes the strand.
    Returns flat cell index, depth and id, each (M,), off-buffer fragments dropped.
    """
    # float32 and one coordinate at a time: this loop carries millions of fragments.
    start = np.ascontiguousarray(p0.T, np.float32)  # (3, S)
    delta = np.ascontiguousarray((p1 - p0).T, np.float32)
    n = line_samples(p0, p1)
    seg = np.repeat(np.arange(len(n)), n)
    t = (np.arange(len(seg)) - np.repeat(np.cumsum(n) - n, n)).astype(np.float32)
    t *= (1.0 / n).astype(np.float32)[seg]
    col, row, depth = (start[k][seg] + t * delta[k][seg] for k in range(3))
    col, row, ids = np.floor(col).astype(np.int64), np.floor(row).astype(np.int64), ids[seg]
    if width > 1:  # thick lines: the same sample in a width x width block of cells
        offsets = np.arange(width) - (width - 1) // 2
        dc, dr = (a.ravel() for a in np.meshgrid(offsets, offsets))
        col, row = (col[:, None] + dc).ravel(), (row[:, None] + dr).ravel()
        depth, ids = np.repeat(depth, len(dc)), np.repeat(ids, len(dc))
    inside = (col >= 0) & (col < cells) & (row >= 0) & (row < cells)
    return (row * cells + col)[inside], depth[inside], ids[inside]


@dataclass(frozen=True)
class ScreenFaces:
    """Front-facing head triangles in buffer space as affine functions of (x, y).

    face:    (F,) int64 index into the mesh's faces.
    weights: (F, 3, 3) float64; weights[f] @ (x, y, 1) is the barycentric weight of each vertex.
    depth:   (F, 3) float64; depth[f] @ (x, y, 1) is the depth in metres.
    lo, hi:  (F, 2) float64 screen bounding box (x, y).
    """

    face: np.ndarray
    weights: np.ndarray
    depth: np.ndarray
    lo: np.ndarray
    hi: np.ndarray


def screen_faces(v: np.ndarray, faces: np.ndarray) -> ScreenFaces:
    """ScreenFaces of the (F, 3) faces over (V, 3) buffer-space vertices facing the camera."""
    tri = v[faces]  # (F, 3, 3)
    x, y = tri[:, :, 0], tri[:, :, 1]
    # Rows grow downward, so counter-clockwise-from-outside faces have negative signed area.
    area2 = (x[:, 1] - x[:, 0]) * (y[:, 2] - y[:, 0]) - (y[:, 1] - y[:, 0]) * (x[:, 2] - x[:, 0])
    front = np.flatnonzero(area2 < -1e-9)
    x, y, z, d = x[front], y[front], tri[front, :, 2], area2[front]
    # The weight of vertex k is the edge function of the opposite edge (i, j) over twice the area.
    i, j = [1, 2, 0], [2, 0, 1]
    weights = np.stack([y[:, i] - y[:, j], x[:, j] - x[:, i],
                        x[:, i] * y[:, j] - x[:, j] * y[:, i]], axis=2) / d[:, None, None]
    depth = np.einsum("fk,fkc->fc", z, weights)
    return ScreenFaces(front, weights, depth, np.stack([x.min(1), y.min(1)], axis=1),
                       np.stack([x.max(1), y.max(1)], axis=1))


def triangle_fragments(faces: ScreenFaces, cells: int
                       ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Fragments of screen triangles: the cells whose centres lie inside (inclusive edges, so
    shared edges leave no cracks). Returns flat cell index, depth and index into `faces`, each
    (M,).

    Scanline spans: each (face, row) pair gets its covered column range from the three edge
    functions, so only covered cells are ever generated.
    """
    row0 = np.clip(np.ceil(faces.lo[:, 1] - 0.5), 0, cells).astype(np.int64)
    row1 = np.clip(np.floor(faces.hi[:, 1] - 0.5), -1, cells - 1).astype(np.int64)
    n_rows = np.maximum(row1 - row0 + 1, 0)
    which = np.repeat(np.arange(len(n_rows)), n_rows)
    row = row0[which] + np.arange(len(which)) - np.repeat(np.cumsum(n_rows) - n_rows, n_rows)
    y = row + 0.5
    w = faces.weights[which]  # (R, 3, 3): w_k(x) = a_k x + (b_k y + c_k) >= 0 for each k
    a, rest = w[:, :, 0], w[:, :, 1] * y[:, None] + w[:, :, 2] + 1e-9
    with np.errstate(divide="ignore", invalid="ignore"):
        bound = -rest / a
    left = np.max(np.where(a > 0, bound, -np.inf), axis=1)
    right = np.min(np.where(a < 0, bound, np.inf), axis=1)
    right = np.where(((a == 0) & (rest < 0)).any(axis=1), -np.inf, right)
    left = np.maximum(left, faces.lo[which, 0])  # the box also tames near-horizontal edges
    right = np.minimum(right, faces.hi[which, 0])
    col0 = np.clip(np.ceil(left - 0.5), 0, cells).astype(np.int64)
    col1 = np.clip(np.floor(right - 0.5), -1, cells - 1).astype(np.int64)
    n_cols = np.maximum(col1 - col0 + 1, 0)
    span = np.repeat(np.arange(len(n_cols)), n_cols)
    col = col0[span] + np.arange(len(span)) - np.repeat(np.cumsum(n_cols) - n_cols, n_cols)
    f = which[span]
    depth = faces.depth[f, 0] * (col + 0.5) + faces.depth[f, 1] * y[span] + faces.depth[f, 2]
    return row[span] * cells + col, depth, f
