"""Cem Yuksel's HAIR format (.hair, cyHairFile), read and write.

Layout, little endian: a 128-byte header
    char[4] "HAIR"; u32 hair_count; u32 point_count; u32 arrays (bit flags);
    u32 default_segments; f32 default_thickness; f32 default_transparency;
    f32[3] default_color; char[88] info
then the arrays whose bits are set, in this order:
    1  u16 segments[hair_count]        (points per strand - 1)
    2  f32 points[point_count][3]
    4  f32 thickness[point_count]
    8  f32 transparency[point_count]
    16 f32 color[point_count][3]
Without the segments array every strand has default_segments segments. Tress keeps one width
per strand: on read, Hairstyle.width is each strand's root thickness (or default_thickness for
all when the file has no thickness array); transparency and colour are checked and skipped.
"""
from __future__ import annotations

import math
import struct
from typing import BinaryIO

import numpy as np

from tress.core.hairstyle import DEFAULT_WIDTH, Hairstyle
from tress.formats.assemble import assemble, first_nonfinite
from tress.formats.binary import Reader
from tress.formats.errors import FormatError

SEGMENTS, POINTS, THICKNESS, TRANSPARENCY, COLORS = 1, 2, 4, 8, 16
_HEADER = struct.Struct("<4sIIIIff3f88s")
_INFO = b"Tress"
_MAX_SEGMENTS = np.iinfo(np.uint16).max


def read(data: bytes, path) -> Hairstyle:
    reader = Reader(data, path)
    reader.require(_HEADER.size, "the header")
    (magic, n, p, arrays, default_segments, default_thickness, _transparency, *_color,
     _info) = _HEADER.unpack_from(data)
    if magic != b"HAIR":
        reader.fail(f"magic {magic!r} is not b'HAIR'", 0)
    if not arrays & POINTS:
        reader.fail(f"array flags {arrays:#x} have no points array (bit 2)", 12)
    if arrays & ~0x1F:
        reader.fail(f"array flags {arrays:#x} set unknown bits", 12)
    # All array sizes follow from the two header counts: check them before reading anything.
    sizes = {SEGMENTS: 2 * n, POINTS: 12 * p, THICKNESS: 4 * p, TRANSPARENCY: 4 * p, COLORS: 12 * p}
    need = sum(size for bit, size in sizes.items() if arrays & bit)
    reader.seek(_HEADER.size, "the arrays")
    if need != reader.remaining:
        reader.fail(f"declared {n} strands and {p} points need {need} bytes of arrays but the "
                    f"file has {reader.remaining} after the header", 4)
    if arrays & SEGMENTS:
        counts = reader.array("<u2", (n,), "the segments array").astype(np.int64) + 1
        if counts.sum() != p:
            reader.fail(f"the segments array's {n} strands hold {counts.sum()} points but the "
                        f"header declares {p}")
    else:
        # Check before allocating: n is bounded by the file size only through p.
        if n * (default_segments + 1) != p:
            reader.fail(f"{n} strands of {default_segments} default segments hold "
                        f"{n * (default_segments + 1)} points but the header declares {p}", 16)
        counts = np.full(n, default_segments + 1, np.int64)
    points_at = reader.pos
    points = reader.array("<f4", (p, 3), "the points array")
    bad = first_nonfinite(points)
    if bad is not None:
        reader.fail(f"non-finite coordinate {points[bad]} (point {bad[0]}, axis {'xyz'[bad[1]]})",
                    points_at + 12 * bad[0] + 4 * bad[1])
    offsets = np.concatenate([[0], np.cumsum(counts)])
    if arrays & THICKNESS:
        thickness_at = reader.pos
        thickness = reader.array("<f4", (p,), "the thickness array")
        bad = first_nonfinite(thickness)
        if bad is not None:
            reader.fail(f"non-finite thickness {thickness[bad]} at point {bad[0]}",
                        thickness_at + 4 * bad[0])
        width = thickness[offsets[:-1]]  # every strand has a point: counts are segments + 1
    else:
        if not math.isfinite(default_thickness):
            reader.fail(f"non-finite default thickness {default_thickness}", 20)
        width = np.full(n, default_thickness, np.float32)
    # Transparency and colour are not kept; their sizes were checked with the header.
    return assemble(path, points, counts, width=width)


def write(f: BinaryIO, hairstyle: Hairstyle, path) -> None:
    """Segments, points, and thickness (hairstyle.width repeated per point) when the strands'
    widths differ. One width for all (a file read without a thickness array gives that) goes in
    the header's default thickness instead, and no width DEFAULT_WIDTH, a real hair's: reading
    and saving a file again then keeps its size and its widths.

    path names the destination in the error for a strand of more than 65536 points.
    """
    counts = hairstyle.counts
    if counts.max() - 1 > _MAX_SEGMENTS:
        s = int(np.argmax(counts - 1 > _MAX_SEGMENTS))
        raise FormatError(path, None, f"strand {s} has {counts[s]} points; .hair stores at most "
                          f"{_MAX_SEGMENTS + 1} per strand (u16 segment counts)")
    width = hairstyle.width if hairstyle.width is not None and len(hairstyle.width) else None
    uniform = width is None or bool((width == width[0]).all())
    default = float(width[0]) if width is not None and uniform else DEFAULT_WIDTH
    arrays = SEGMENTS | POINTS | (0 if uniform else THICKNESS)
    f.write(_HEADER.pack(b"HAIR", hairstyle.n_strands, hairstyle.n_points, arrays,
                         0, default, 0.0, 1.0, 1.0, 1.0, _INFO))  # else cyHairFile's defaults
    f.write((counts - 1).astype("<u2").tobytes())
    f.write(hairstyle.points.astype("<f4").tobytes())
    if not uniform:
        f.write(np.repeat(width, counts).astype("<f4").tobytes())
