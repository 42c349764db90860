"""Hairstyle renderer: strands and the canonical head in one numpy z-buffer, written as PNG.

Every view is an orthographic camera framed on the union of the hair's and the head's bounds.
Hair segments are sampled at under one pixel apart and head triangles are scan-converted into
the same buffer at SUPERSAMPLE x the output resolution; each buffer cell keeps the nearest
fragment, then the image is shaded per pixel and box-filtered down, which antialiases the
strands into fine lines. The rasteriser is tress.tools.raster, the shading tress.tools.shading;
docs/render.md describes the shading and gives measured speeds.

Shape letters: N strands, S segments, F head faces, M fragments (pixel samples), H x W pixels.
"""
from __future__ import annotations

import os

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from tress.atomic import atomic_path
from tress.core.hairstyle import Hairstyle
from tress.head.sdf import HeadMesh
from tress.tools.raster import (VIEWS, Camera, ScreenFaces, Segments, ZBuffer, frame_camera, hair_segments,
                                head_mesh, line_fragments, line_samples, screen_faces, triangle_fragments)
from tress.tools.shading import hair_shadow, kajiya_kay, shade_hair, shade_head

COLORS = ("tangent", "root")

SUPERSAMPLE = 2  # buffer cells per output pixel along each axis
CHUNK_FRAGMENTS = 1 << 19  # fragments per batch: ~30 MB of work arrays, and faster than more

BACKGROUND = np.array([0.965, 0.962, 0.955], np.float32)
GUIDE = {"tangent": np.array([0.05, 0.80, 0.95], np.float32),
         "root": np.array([0.08, 0.08, 0.08], np.float32)}
SHADOW_WINDOW = 0.006  # metres: the neighbourhood that defines the hair's local front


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
