"""Equal-arc-length resampling of ragged strands, all strands of a point count at once.

Each strand is a cubic spline through its points, parameterised by chord length with scipy's
default not-a-knot ends (exactly scipy.interpolate.CubicSpline's, which a strand at a time used to
run); the spline is evaluated at FINE x n even chord steps, and the n output points are placed at
even arc length along that fine polyline. Consecutive duplicate points go first.

The spline's knot derivatives come from one tridiagonal system per strand; a chunk of strands of
one point count is stacked into one block-diagonal banded system, which a single LAPACK banded
solve takes (the zero couplings between blocks never become pivots, so each block is solved as on
its own). Chunks run in threads, one a core.
web/src/io/resample.ts is the same algorithm in the page.
"""
from __future__ import annotations

import os
from concurrent.futures import ThreadPoolExecutor

import numpy as np
from scipy.interpolate import CubicHermiteSpline
from scipy.linalg import solve_banded

FINE = 8  # evaluation points per output point when measuring the spline's arc length
DUPLICATE = 1e-9  # a segment shorter than this fraction of its strand repeats a point: dropped
CHUNK = 256  # strands fitted and evaluated together: (CHUNK, FINE n, 3) float64 work arrays
#   stay in cache, and the chunks share the cores


def resample_strands(points: np.ndarray, offsets: np.ndarray, n: int) -> np.ndarray:
    """(N, n, 3) float32: strands equally spaced in arc length.

    points: (P, 3) float32 or float64, root first; offsets: (N + 1,) int64. Every strand must
    have at least 2 points and nonzero length (Hairstyle.validate).
    """
    points = np.asarray(points, np.float64)
    counts = np.diff(offsets)
    keep = _not_repeated(points, offsets)
    kept = np.add.reduceat(keep, offsets[:-1], dtype=np.int64) if len(counts) else counts
    points = points[keep.astype(bool)]
    starts = np.concatenate([[0], np.cumsum(kept)[:-1]]).astype(np.int64)
    out = np.empty((len(counts), n, 3), np.float32)
    for m in np.unique(kept):
        rows = np.flatnonzero(kept == m)
        strands = points[starts[rows, None] + np.arange(m)]  # (B, m, 3)
        out[rows] = _line(strands, n) if m == 2 else _spline(strands, n)
    return out


def _not_repeated(points: np.ndarray, offsets: np.ndarray) -> np.ndarray:
    """(P,) int8, 1 for a strand's root and every point whose segment from its predecessor is
    longer than DUPLICATE of the strand's length."""
    seg = np.linalg.norm(np.diff(points, axis=0), axis=1)
    roots = offsets[:-1]
    seg[roots[1:] - 1] = 0.0  # the step from one strand's tip to the next root
    total = np.add.reduceat(np.append(seg, 0.0), roots)  # (N,) strand lengths
    strand = np.repeat(np.arange(len(roots)), np.diff(offsets))
    keep = np.empty(len(points), np.int8)
    keep[1:] = seg > DUPLICATE * total[strand[1:]]
    keep[roots] = 1
    return keep


def _line(strands: np.ndarray, n: int) -> np.ndarray:
    """(B, 2, 3) -> (B, n, 3): two-point strands, evenly along the segment."""
    t = np.linspace(0.0, 1.0, n)[None, :, None]
    return (1 - t) * strands[:, :1] + t * strands[:, 1:]


def _spline(strands: np.ndarray, n: int) -> np.ndarray:
    """(B, m, 3), m >= 3 -> (B, n, 3), CHUNK strands at a time on every core.

    Each chunk is fitted, measured and evaluated on its own (the banded solve treats each strand
    as on its own, so the chunking changes no bit); numpy, scipy's spline evaluation and LAPACK
    release the GIL for the work inside, so threads run the chunks in parallel.
    """
    out = np.empty((len(strands), n, 3))

    def run(rows: np.ndarray) -> None:
        out[rows] = _spline_chunk(strands[rows], n)

    chunks = np.array_split(np.arange(len(strands)), -(-len(strands) // CHUNK))
    if len(chunks) == 1:
        run(chunks[0])
    else:
        with ThreadPoolExecutor(min(len(chunks), _cores())) as pool:
            list(pool.map(run, chunks))  # list(): re-raises a chunk's error here
    return out


def _cores() -> int:
    return len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count() or 1


def _spline_chunk(strands: np.ndarray, n: int) -> np.ndarray:
    """(B, m, 3), m >= 3 -> (B, n, 3): one chunk."""
    chord, ds = _fit(strands)
    # All B splines as one piecewise cubic on one axis: strand i's knots shifted by `offset`, a
    # gap as long as the strand before the next one.
    b, m = chord.shape
    length = chord[:, -1]
    offset = np.concatenate([[0.0], np.cumsum(2.0 * length[:-1])])
    spline = CubicHermiteSpline((chord + offset[:, None]).ravel(), strands.reshape(-1, 3),
                                ds.reshape(-1, 3))
    pieces = spline.c[:, np.arange(b * m - 1) % m < m - 1]  # (4, B (m - 1), 3) without the gaps
    s, arc, first, last = _fine_arc(chord, pieces.reshape(4, b, m - 1, 3), FINE * n)
    target = np.linspace(arc[first], arc[last], n, axis=1)  # (B, n) even arc steps
    at = np.interp(target.ravel(), arc, s) + np.repeat(offset, n)
    return spline(at).reshape(b, n, 3)


def _fine_arc(chord: np.ndarray, pieces: np.ndarray, f: int):
    """The arc length of each spline's polyline through f samples at even chord steps.

    chord (B, m) knots; pieces (4, B, m - 1, 3) each piece's cubic in the offset from its knot.
    Returns s, arc (S,): the samples' chord parameter and the polyline's arc length there,
    strand after strand, with repeated samples (zero steps) and, between strands, a jump as long
    as the strand before; first, last (B,): each strand's first and last sample in them.

    The samples are evaluated a piece at a time: a piece's samples fill a row of `cap` slots (a
    long piece several rows; slots past a row's samples repeat its last one), so each row is one
    cubic in one variable, which numpy broadcasts without gathering coefficients per sample.
    """
    b, m = chord.shape
    step = chord[:, -1] / (f - 1)  # np.linspace's: sample j is at j * step, the last at the end
    # first[:, k]: the first sample at or past knot k. Sample j is in piece k for
    # first[k] <= j < first[k + 1], the end sample in the last piece.
    first = np.ceil(chord / step[:, None]).astype(np.int64)
    first -= (first - 1) * step[:, None] >= chord
    first += first * step[:, None] < chord
    first[:, 0], first[:, -1] = 0, f
    count = np.diff(first, axis=1).ravel()  # (B (m - 1),) samples per piece
    cap = -(-f // (m - 1)) + 1
    rows = -(-count // cap)  # rows per piece
    piece = np.repeat(np.arange(b * (m - 1)), rows)  # (R,) each row's piece
    row_start = np.cumsum(rows) - rows
    j0 = first[:, :-1].ravel()[piece] + (np.arange(len(piece)) - row_start[piece]) * cap
    j = np.minimum(j0[:, None] + np.arange(cap), first[:, 1:].ravel()[piece, None] - 1)  # (R, cap)
    strand = piece // (m - 1)
    s = j * step[strand, None]
    z = s - chord[:, :-1].ravel()[piece, None]
    c = pieces.reshape(4, -1, 3)[:, piece].transpose(0, 2, 1)[..., None]  # (4, 3, R, 1)
    # One axis at a time through preallocated (R, cap) buffers: three times less memory traffic
    # than the (3, R, cap) arrays at once, and the same sums in the same order.
    x, d, squares = np.empty(z.shape), np.empty(z.size - 1), np.zeros(z.size - 1)
    for axis in range(3):
        a = c[:, axis]
        np.multiply(a[0], z, out=x)  # Horner
        x += a[1]
        x *= z
        x += a[2]
        x *= z
        x += a[3]
        flat = x.ravel()
        np.subtract(flat[1:], flat[:-1], out=d)
        d *= d
        squares += d
    seg = np.zeros(z.size)
    np.sqrt(squares, out=seg[1:])
    slots = np.bincount(strand, minlength=b) * cap  # slots per strand
    start = np.cumsum(slots) - slots
    seg[start[1:]] = chord[:-1, -1]  # the jump from one strand's tip to the next one's root
    return s.ravel(), np.cumsum(seg), start, start + slots - 1


def _fit(y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Not-a-knot cubic splines through (B, m, 3) points against chord length, as
    scipy.interpolate.CubicSpline builds them: (B, m) knots and (B, m, 3) derivatives there."""
    b, m, _ = y.shape
    dx = np.sqrt(np.einsum("bmc,bmc->bm", *(2 * [np.diff(y, axis=1)])))  # (B, m - 1)
    chord = np.zeros((b, m))
    np.cumsum(dx, axis=1, out=chord[:, 1:])
    dx = np.diff(chord, axis=1)  # the knot spacing CubicSpline sees
    dxr = dx[..., None]
    slope = np.diff(y, axis=1) / dxr  # (B, m - 1, 3)
    # Banded storage (scipy.linalg.solve_banded): band[0, :, k] is row k - 1's entry in column
    # k, band[1] the diagonal, band[2, :, k] row k + 1's; the first column's upper and the last
    # column's lower entries couple neighbouring strands and stay 0.
    band = np.zeros((3, b, m))
    rhs = np.empty((b, m, 3))
    if m == 3:  # both not-a-knot ends coincide: CubicSpline's parabola through the points
        band[1, :, 0], band[0, :, 1] = 1.0, 1.0
        band[2, :, 0], band[1, :, 1], band[0, :, 2] = dx[:, 1], 2 * (dx[:, 0] + dx[:, 1]), dx[:, 0]
        band[2, :, 1], band[1, :, 2] = 1.0, 1.0
        rhs[:, 0] = 2 * slope[:, 0]
        rhs[:, 1] = 3 * (dxr[:, 0] * slope[:, 1] + dxr[:, 1] * slope[:, 0])
        rhs[:, 2] = 2 * slope[:, 1]
    else:
        band[1, :, 1:-1] = 2 * (dx[:, :-1] + dx[:, 1:])
        band[0, :, 2:] = dx[:, :-1]
        band[2, :, :-2] = dx[:, 1:]
        rhs[:, 1:-1] = 3 * (dxr[:, 1:] * slope[:, :-1] + dxr[:, :-1] * slope[:, 1:])
        d = chord[:, 2] - chord[:, 0]
        band[1, :, 0], band[0, :, 1] = dx[:, 1], d
        rhs[:, 0] = ((dxr[:, 0] + 2 * d[:, None]) * dxr[:, 1] * slope[:, 0]
                     + dxr[:, 0] ** 2 * slope[:, 1]) / d[:, None]
        d = chord[:, -1] - chord[:, -3]
        band[1, :, -1], band[2, :, -2] = dx[:, -2], d
        rhs[:, -1] = (dxr[:, -1] ** 2 * slope[:, -2]
                      + (2 * d[:, None] + dxr[:, -1]) * dxr[:, -2] * slope[:, -1]) / d[:, None]
    ds = solve_banded((1, 1), band.reshape(3, b * m), rhs.reshape(b * m, 3), overwrite_ab=True,
                      overwrite_b=True, check_finite=False).reshape(b, m, 3)
    return chord, ds
