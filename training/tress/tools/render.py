"""Hairstyle renderer: strands and the canonical head in one numpy z-buffer, written as PNG.

Every view is an orthographic camera framed on the union of the hair's and the head's bounds.
Hair segments are sampled at under one pixel apart and head triangles are scan-converted into
the same buffer at SUPERSAMPLE x the output resolution; each buffer cell keeps the nearest
fragment, then the image is shaded per pixel and box-filtered down, which antialiases the
strands into fine lines. docs/render.md describes the shading and gives measured speeds.

Shape letters: N strands, S segments, F head faces, M fragments (pixel samples), H x W pixels.
"""
from __future__ import annotations

import copy
import functools
import math
import os
from dataclasses import dataclass

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.colors import hsv_to_rgb
from matplotlib.figure import Figure
from scipy.ndimage import gaussian_filter, maximum_filter, uniform_filter

from tress.atomic import atomic_path
from tress.core.hairstyle import Hairstyle
from tress.head.sdf import CANONICAL_HEAD, HeadMesh

# View name -> (yaw about +Y from the face direction, elevation), degrees.
VIEWS: dict[str, tuple[float, float]] = {
    "front": (0.0, 0.0),
    "three_quarter": (35.0, 12.0),
    "side": (90.0, 0.0),
    "back": (180.0, 0.0),
}
COLORS = ("tangent", "root")

SUPERSAMPLE = 2  # buffer cells per output pixel along each axis
MARGIN = 0.04  # fraction of the view left free around the framed bounds
HEAD_RESOLUTION = 112  # marching-cubes voxels along the head's longest side
CHUNK_FRAGMENTS = 1 << 19  # fragments per batch: ~30 MB of work arrays, and faster than more

BACKGROUND = np.array([0.965, 0.962, 0.955], np.float32)
SKIN = np.array([0.90, 0.74, 0.63], np.float32)
HAIR = np.array([0.56, 0.37, 0.21], np.float32)
HAIR_SPECULAR = np.array([1.0, 0.92, 0.78], np.float32)
GUIDE = {"tangent": np.array([0.05, 0.80, 0.95], np.float32),
         "root": np.array([0.08, 0.08, 0.08], np.float32)}
# Camera frame (x right, y up, z toward the viewer): key light from the viewer's upper left.
LIGHT = np.array([-0.40, 0.55, 0.73]) / np.linalg.norm([-0.40, 0.55, 0.73])
HALF = (LIGHT + [0.0, 0.0, 1.0]) / np.linalg.norm(LIGHT + [0.0, 0.0, 1.0])
SHININESS = 60.0  # Kajiya-Kay specular exponent
SHADOW_DEPTH = 0.015  # metres under fully covering hair at which light falls to 1/e
SHADOW_WINDOW = 0.006  # metres: the neighbourhood that defines the hair's local front
SHADOW_FLOOR = 0.25  # light left in the deepest shadow (ambient)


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
    """The canonical head mesh, built once per process (marching cubes takes ~0.2 s)."""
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


# ---------------------------------------------------------------------------------- shading
def strand_hash(index: np.ndarray, salt: int = 0) -> np.ndarray:
    """(N,) float32 in [0, 1): a fixed integer hash of strand indices (same input, same colour)."""
    x = (np.asarray(index, np.int64) * 2 + 1 + salt * 0x9E3779B9).astype(np.uint32)
    x ^= x >> np.uint32(16)
    x *= np.uint32(0x7FEB352D)
    x ^= x >> np.uint32(15)
    x *= np.uint32(0x846CA68B)
    x ^= x >> np.uint32(16)
    return (x >> np.uint32(8)).astype(np.float32) / np.float32(1 << 24)


def root_colours(roots: np.ndarray) -> np.ndarray:
    """(N, 3) float32 colours of (N, 3) roots: hue from the azimuth about the crown axis,
    saturation from the angle down from the crown, so distant roots get distinct colours."""
    d = roots.astype(np.float64) - CANONICAL_HEAD.crown_centre
    azimuth = np.arctan2(d[:, 2], d[:, 0])
    polar = np.arccos(np.clip(d[:, 1] / np.maximum(np.linalg.norm(d, axis=1), 1e-12), -1, 1))
    hsv = np.column_stack([(azimuth / (2 * np.pi)) % 1.0,
                           0.25 + 0.70 * np.clip(polar / (0.6 * np.pi), 0, 1),
                           np.full(len(d), 0.95)])
    return hsv_to_rgb(hsv).astype(np.float32)


def kajiya_kay(tangent: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(M,) diffuse sin(T, L) and specular sin(T, H)^SHININESS of (M, 3) unit camera-frame
    tangents: a thin cylinder is brightest lit side-on, its highlight where T is normal to H."""
    tl, th = tangent @ LIGHT, tangent @ HALF
    diffuse = np.sqrt(np.clip(1.0 - tl * tl, 0.0, 1.0))
    specular = np.clip(1.0 - th * th, 0.0, 1.0) ** (0.5 * SHININESS)
    return diffuse.astype(np.float32), specular.astype(np.float32)


def shade_hair(tangent: np.ndarray, strand: np.ndarray, along: np.ndarray, color: str,
               roots: np.ndarray) -> np.ndarray:
    """(M, 3) colours of hair fragments: (M, 3) camera-frame unit tangents, (M,) strand index
    and (M,) position along the strand; roots is (N, 3) for color="root"."""
    diffuse, specular = kajiya_kay(tangent)
    if color == "root":
        base = root_colours(roots[strand])
        return base * (0.45 + 0.55 * diffuse)[:, None] + 0.25 * specular[:, None]
    # Each strand a little lighter or darker and warmer or cooler: hair is never one colour.
    tone = 0.80 + 0.40 * strand_hash(strand)
    warm = 0.94 + 0.12 * strand_hash(strand, salt=1)
    base = HAIR * np.column_stack([tone * warm, tone, tone / warm])
    # Roots sit inside the hair volume and tips catch more light.
    base *= (0.55 + 0.65 * np.sqrt(along))[:, None]
    return base * (0.30 + 0.70 * diffuse)[:, None] + 0.35 * specular[:, None] * HAIR_SPECULAR


def shade_head(normal: np.ndarray) -> np.ndarray:
    """(M, 3) skin colours of (M, 3) unit camera-frame normals: wrapped Lambert key light, a
    dim fill from below and a faint Blinn highlight."""
    ln = normal @ LIGHT
    key = np.clip((ln + 0.25) / 1.25, 0.0, 1.0)
    fill = 0.15 * np.clip(-normal[:, 1] * 0.5 + 0.5, 0.0, 1.0)
    highlight = 0.10 * np.clip(normal @ HALF, 0.0, 1.0) ** 24
    return (SKIN * (0.25 + 0.70 * key + fill)[:, None] + highlight[:, None]).astype(np.float32)


def hair_shadow(is_hair: np.ndarray, hair_depth: np.ndarray, depth: np.ndarray,
                window: int) -> np.ndarray:
    """(cells, cells) light factor in (0, 1]: how deep each surface lies under nearby hair.

    is_hair: (cells, cells) bool, visible hair.  hair_depth: (cells, cells) metres toward the
    viewer of visible hair, -inf elsewhere.  depth: the same for every visible surface.
    The hair's local front is its nearest fragment within `window` cells, smoothed (a box
    maximum alone leaves visible tiles); light falls with depth below it times the local hair
    coverage, so hair seen through gaps and skin under thick hair darken (the layers a z-buffer
    would flatten separate) while skin beside one lone strand does not.
    """
    front = maximum_filter(hair_depth, size=window, mode="nearest")
    has = np.isfinite(front)
    weight = gaussian_filter(has.astype(np.float32), window / 3, mode="nearest")
    front = gaussian_filter(np.where(has, front, 0.0), window / 3, mode="nearest") / np.maximum(
        weight, 1e-6)
    ok = has & np.isfinite(depth)
    below = np.maximum(np.where(ok, front, 0.0) - np.where(ok, depth, 0.0), 0.0)
    coverage = uniform_filter(is_hair.astype(np.float32), size=window, mode="nearest")
    return (SHADOW_FLOOR + (1 - SHADOW_FLOOR) * np.exp(-coverage * below / SHADOW_DEPTH)
            ).astype(np.float32)


# ---------------------------------------------------------------------------------- one view
def render_view(hair: Hairstyle, view: str = "three_quarter", *, size: int = 600,
                color: str = "tangent", head: bool = True,
                guides: np.ndarray | None = None) -> np.ndarray:
    """(size, size, 3) float32 RGB image in [0, 1] of `hair` seen from `view`.

    guides: optional int indices of strands drawn on top of the hair as thicker lines in a
    distinct colour (still hidden by the head).
    """
    _check_hairstyle(hair)
    _check_options((view,), color, size)
    guides = _check_guides(guides, hair.n_strands)
    cells = size * SUPERSAMPLE
    mesh = head_mesh() if head else None
    bounds = hair.points if mesh is None else np.concatenate([hair.points, mesh.vertices])
    camera = frame_camera(view, bounds, cells)
    segments = hair_segments(hair)
    points = camera.project(hair.points)
    depth = points[:, 2]
    head_faces = None
    if mesh is not None:
        head_v = camera.project(mesh.vertices)
        head_faces = screen_faces(head_v, mesh.faces)
        depth = np.concatenate([depth, head_v[:, 2]])
    width = line_width(hair.n_strands)
    buffer, head_keys = _rasterise(points, segments, head_faces, (depth.max(), depth.min()),
                                   cells, width)
    image = _shade(hair, segments, camera, buffer, head_faces, mesh, color)
    if len(guides):
        _draw_guides(image, hair, guides, points, segments, camera.rotation, buffer.empty_like(),
                     head_keys, color, width)
    image = image.reshape(size, SUPERSAMPLE, size, SUPERSAMPLE, 3).mean(axis=(1, 3))
    return np.clip(image, 0.0, 1.0).astype(np.float32)


def _rasterise(points: np.ndarray, segments: Segments, head: ScreenFaces | None,
               depth_range: tuple[float, float], cells: int, width: int
               ) -> tuple[ZBuffer, np.ndarray | None]:
    """The z-buffer of hair segments (ids 0..S-1) and head faces (ids S + index into `head`)
    together, and the (cells^2,) depth keys of the head alone (None without a head).

    points: (P, 3) buffer-space hair points.  depth_range: (nearest, farthest) metres.
    """
    n_seg = len(segments.start)
    buffer = ZBuffer(cells, depth_range, n_seg + (len(head.face) if head is not None else 0))
    head_keys = None
    if head is not None:
        cell, z, face = triangle_fragments(head, cells)
        buffer.add(cell, z, face + n_seg)
        head_keys = buffer.depth_keys()
    p0, p1 = points[segments.start], points[segments.start + 1]
    for part in batches(line_samples(p0, p1) * width * width):
        buffer.add(*line_fragments(p0[part], p1[part], part, cells, width))
    return buffer, head_keys


def _shade(hair: Hairstyle, segments: Segments, camera: Camera, buffer: ZBuffer,
           head: ScreenFaces | None, mesh: HeadMesh | None, color: str) -> np.ndarray:
    """(cells^2, 3) float32 colours of the resolved buffer: hair, skin or background."""
    cells, n_seg = buffer.cells, len(segments.start)
    ids, depth = buffer.ids(), buffer.depth()
    is_hair, is_head = (ids >= 0) & (ids < n_seg), ids >= n_seg
    light = hair_shadow(is_hair.reshape(cells, cells),
                        np.where(is_hair, depth, -np.inf).reshape(cells, cells),
                        depth.reshape(cells, cells),
                        max(3, round(SHADOW_WINDOW * camera.scale))).ravel()
    image = np.broadcast_to(BACKGROUND, (cells * cells, 3)).copy()
    seg = ids[is_hair]
    tangents = segment_tangents(hair, segments.start[seg], camera.rotation)
    image[is_hair] = shade_hair(tangents, segments.strand[seg], segments.along[seg], color,
                                hair.roots) * light[is_hair, None]
    if head is not None:
        normals = _head_normals(head, mesh, camera.rotation, ids[is_head] - n_seg,
                                np.flatnonzero(is_head), cells)
        # Hair in front of the skin darkens it as it darkens deeper hair.
        image[is_head] = shade_head(normals) * light[is_head, None]
    return image


def line_width(n_strands: int) -> int:
    """Strand width in buffer cells: fine lines for full hairstyles, bolder ones for the
    sparse sets (guides, 100-strand fixtures) that would otherwise read as scratches."""
    return 1 if n_strands >= 2000 else 2 if n_strands >= 300 else 3


def batches(counts: np.ndarray):
    """Yield index arrays of consecutive items whose (N,) counts sum to about CHUNK_FRAGMENTS
    each: bounds the memory of fragment arrays however large the image or the hairstyle."""
    if not len(counts):
        return
    total = np.cumsum(counts)
    edges = np.searchsorted(total, np.arange(CHUNK_FRAGMENTS, total[-1], CHUNK_FRAGMENTS))
    for part in np.split(np.arange(len(counts)), edges):
        if len(part):
            yield part


def segment_tangents(hair: Hairstyle, start: np.ndarray, rotation: np.ndarray) -> np.ndarray:
    """(M, 3) float32 unit camera-frame tangents of the segments starting at (M,) point indices;
    only the visible segments' are needed, so this runs on the buffer's winners."""
    d = (hair.points[start + 1] - hair.points[start]).astype(np.float64) @ rotation.T
    return (d / np.maximum(np.linalg.norm(d, axis=1, keepdims=True), 1e-12)).astype(np.float32)


def _head_normals(faces: ScreenFaces, mesh: HeadMesh, rotation: np.ndarray, which: np.ndarray,
                  cell: np.ndarray, cells: int) -> np.ndarray:
    """(M, 3) unit camera-frame normals interpolated across the (M,) winning screen faces
    (indices into `faces`) at (M,) flat cells."""
    xy1 = np.column_stack([cell % cells + 0.5, cell // cells + 0.5, np.ones(len(cell))])
    w = np.clip(np.einsum("mkc,mc->mk", faces.weights[which], xy1), 0.0, 1.0)
    vertex_normals = mesh.normals[mesh.faces[faces.face[which]]]  # (M, 3, 3)
    n = np.einsum("mk,mkc->mc", w, vertex_normals) @ rotation.T
    return n / np.maximum(np.linalg.norm(n, axis=1, keepdims=True), 1e-12)


def _draw_guides(image: np.ndarray, hair: Hairstyle, guides: np.ndarray, points: np.ndarray,
                 segments: Segments, rotation: np.ndarray, own: ZBuffer,
                 head_keys: np.ndarray | None, color: str, width: int) -> None:
    """Paint the guide strands into the (cells^2, 3) image, 2 cells wider than the hair, over all
    hair (a guide is the thing to see) but behind the head where the head is nearer.

    own: an empty buffer quantised like the main one, so depth keys compare with head_keys."""
    seg_ids = np.flatnonzero(np.isin(segments.strand, guides))
    start = segments.start[seg_ids]
    own.add(*line_fragments(points[start], points[start + 1], seg_ids, own.cells, width + 2))
    hit = own.ids()
    visible = hit >= 0
    if head_keys is not None:
        visible &= own.depth_keys() < head_keys
    diffuse, specular = kajiya_kay(segment_tangents(hair, segments.start[hit[visible]], rotation))
    image[visible] = GUIDE[color] * (0.55 + 0.45 * diffuse)[:, None] + 0.3 * specular[:, None]


# ---------------------------------------------------------------------------------- figures
def render_hairstyle(hair: Hairstyle, out: str | os.PathLike, *,
                     views: tuple[str, ...] = ("three_quarter", "side"), color: str = "tangent",
                     head: bool = True, size: int = 600, max_strands: int | None = None,
                     title: str | None = None, guides: np.ndarray | None = None) -> None:
    """Write a PNG of len(views) square panels side by side: size x (size * len(views)) pixels.

    color: "tangent" (Kajiya-Kay shaded hair colour) or "root" (colour by root position).
    max_strands: draw at most this many strands (an even, deterministic subset; guides are
    always kept) and say so in the figure. guides: strand indices drawn thick in a distinct
    colour. title: text in the top-left corner.
    """
    _check_hairstyle(hair)
    _check_options(views, color, size)
    guides = _check_guides(guides, hair.n_strands)
    shown, guides, note = _subsample(hair, max_strands, guides)
    panels = [render_view(shown, v, size=size, color=color, head=head, guides=guides)
              for v in views]
    texts = [(i * size + 8, size - 6, v.replace("_", " "), "left", "bottom")
             for i, v in enumerate(views)]
    if title:
        texts.append((8, 6, title, "left", "top"))
    if note:
        texts.append((len(views) * size - 8, size - 6, note, "right", "bottom"))
    write_png(np.concatenate(panels, axis=1), out, texts, font_px=_font_px(size))


def contact_sheet(items: list[tuple[str, Hairstyle]], out: str | os.PathLike, *,
                  columns: int = 4, view: str = "three_quarter", cell: int = 300,
                  color: str = "tangent") -> None:
    """Write a PNG grid of labelled renders, one view each, cell x cell pixels per item.

    The grid is min(columns, len(items)) wide and ceil(len(items) / that) rows high:
    (rows * cell) x (columns * cell) pixels; the last row's free cells are left blank.
    """
    if not items:
        raise ValueError("contact_sheet needs at least one (label, Hairstyle) item")
    if not isinstance(columns, (int, np.integer)) or columns < 1:
        raise ValueError(f"Expected an int columns >= 1, got {columns!r}")
    _check_options((view,), color, cell)
    for label, hair in items:
        _check_hairstyle(hair, label)
    columns = min(columns, len(items))
    rows = -(-len(items) // columns)
    sheet = np.broadcast_to(BACKGROUND, (rows * cell, columns * cell, 3)).copy()
    texts = []
    for k, (label, hair) in enumerate(items):
        r, c = divmod(k, columns)
        sheet[r * cell:(r + 1) * cell, c * cell:(c + 1) * cell] = render_view(
            hair, view, size=cell, color=color)
        texts.append((c * cell + 6, r * cell + 4, f"{label} ({hair.n_strands:,})", "left", "top"))
    write_png(sheet, out, texts, font_px=_font_px(cell))


def write_png(image: np.ndarray, out: str | os.PathLike, texts=(), *,
              font_px: float = 12.0) -> None:
    """Write an (H, W, 3) float image in [0, 1] as an H x W PNG, atomically (a temp file
    beside `out`, then os.replace).

    texts: (x, y, text, ha, va) with x, y in pixels from the top-left corner, drawn over the
    image font_px pixels high.
    """
    h, w, _ = image.shape
    fig = Figure(figsize=(w / 100, h / 100), dpi=100)
    FigureCanvasAgg(fig)
    fig.figimage((np.clip(image, 0, 1) * 255 + 0.5).astype(np.uint8), 0, 0, origin="upper")
    for x, y, text, ha, va in texts:
        fig.text(x / w, 1 - y / h, text, ha=ha, va=va, fontsize=font_px * 0.72,
                 color="#444444")
    with atomic_path(out) as tmp:
        # No software/version metadata: the same image gives the same bytes everywhere.
        fig.savefig(tmp, format="png", dpi=100, metadata={"Software": None})


def _font_px(panel: int) -> float:
    """Label height in pixels for a panel `panel` pixels square: readable, never dominant."""
    return float(np.clip(0.028 * panel, 9.0, 16.0))


def _subsample(hair: Hairstyle, max_strands: int | None, guides: np.ndarray
               ) -> tuple[Hairstyle, np.ndarray, str | None]:
    """The strands to draw, the guides re-indexed into them, and a note when some are left out.

    An evenly spaced subset (deterministic) plus every guide."""
    if max_strands is None or hair.n_strands <= max_strands:
        return hair, guides, None
    if max_strands < 1:
        raise ValueError(f"Expected max_strands >= 1, got {max_strands}")
    keep = np.unique(np.concatenate([
        np.linspace(0, hair.n_strands - 1, max_strands).round().astype(np.int64), guides]))
    note = f"{len(keep):,} of {hair.n_strands:,} strands shown"
    return hair.subset(keep), np.searchsorted(keep, guides), note


# ---------------------------------------------------------------------------------- checks
def _check_hairstyle(hair: Hairstyle, label: str | None = None) -> None:
    name = f"Hairstyle {label!r}" if label else "Hairstyle"
    if not isinstance(hair, Hairstyle):
        raise ValueError(f"Expected a Hairstyle, got {type(hair).__name__}")
    if hair.n_strands == 0:
        raise ValueError(f"{name} has no strands: nothing to render")
    if not np.any(hair.counts >= 2):
        raise ValueError(f"{name} has no segments: every strand has fewer than 2 points")
    if not np.isfinite(hair.points).all():
        raise ValueError(f"{name} has non-finite coordinates; cannot frame or draw it")


def _check_options(views, color: str, size: int) -> None:
    if isinstance(views, str):
        raise ValueError(f"Expected a sequence of view names, got the string {views!r}")
    if not len(views):
        raise ValueError("Expected at least one view")
    unknown = [v for v in views if v not in VIEWS]
    if unknown:
        raise ValueError(f"Unknown view {unknown[0]!r}; expected one of {', '.join(VIEWS)}")
    if color not in COLORS:
        raise ValueError(f"Unknown color {color!r}; expected one of {', '.join(COLORS)}")
    if not isinstance(size, (int, np.integer)) or size < 32:
        raise ValueError(f"Expected a size of at least 32 pixels (an int), got {size!r}")


def _check_guides(guides, n_strands: int) -> np.ndarray:
    if guides is None:
        return np.zeros(0, np.int64)
    guides = np.asarray(guides)
    if guides.dtype == bool:
        raise ValueError("Expected guide strand indices, got a boolean mask; use np.flatnonzero")
    guides = guides.astype(np.int64).ravel()
    if len(guides) and (guides.min() < 0 or guides.max() >= n_strands):
        raise ValueError(f"Guide indices must lie in [0, {n_strands}), got "
                         f"{guides.min()}..{guides.max()}")
    return np.unique(guides)

