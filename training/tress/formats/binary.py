"""Bounded little-endian binary reading shared by the .data, .hair, .bin and .tfx readers.

Every read checks the bytes that remain before it parses or allocates, so a header that
declares 2^31 strands in a 20-byte file fails at once instead of allocating gigabytes.
"""
from __future__ import annotations

import struct
from typing import NamedTuple, NoReturn

import numpy as np

from tress.formats.assemble import first_nonfinite
from tress.formats.errors import FormatError


class Reader:
    """A cursor over a file's bytes that names the file and byte offset in every error."""

    def __init__(self, data: bytes, path) -> None:
        self.data = data
        self.path = path
        self.pos = 0

    @property
    def remaining(self) -> int:
        return len(self.data) - self.pos

    def fail(self, reason: str, offset: int | None = None) -> NoReturn:
        raise FormatError(self.path, self.pos if offset is None else offset, reason)

    def require(self, n_bytes: int, what: str) -> None:
        """Fail unless n_bytes remain after the cursor; `what` names the thing to be read."""
        if n_bytes > self.remaining:
            self.fail(f"need {n_bytes} bytes for {what} but the file has {self.remaining} left")

    def seek(self, pos: int, what: str) -> None:
        if pos > len(self.data):
            self.fail(f"{what} starts at byte {pos}, past the end of the "
                      f"{len(self.data)}-byte file")
        self.pos = pos

    def unpack(self, fmt: str, what: str) -> tuple:
        """struct.unpack of `fmt` (give the byte order, e.g. "<i") at the cursor, then advance."""
        size = struct.calcsize(fmt)
        self.require(size, what)
        values = struct.unpack_from(fmt, self.data, self.pos)
        self.pos += size
        return values

    def array(self, dtype: str, shape: tuple[int, ...], what: str) -> np.ndarray:
        """Read-only array view of `shape` items of `dtype` at the cursor, then advance."""
        dtype = np.dtype(dtype)
        count = int(np.prod(shape, dtype=object))  # Python ints: no overflow on absurd shapes
        self.require(count * dtype.itemsize, what)
        out = np.frombuffer(self.data, dtype, count, self.pos).reshape(shape)
        self.pos += count * dtype.itemsize
        return out


class CountedStrands(NamedTuple):
    """Strands of a file laid out as int32 n; per strand int32 k then k x F float32."""

    points: np.ndarray   # (P, 3) float32, the first three floats of every point
    counts: np.ndarray   # (N,) int64 points per strand
    starts: np.ndarray   # (N,) int64 byte offset of each strand's count


def read_counted_strands(data: bytes, path, floats_per_point: int) -> CountedStrands:
    """Parse the USC-HairSalon (.data, F = 3) / CT2Hair (.bin, F = 7) layout.

    The per-strand loop only reads counts and stops at the first count that does not fit in
    the bytes left; the points themselves are gathered in one vectorised step.
    """
    reader = Reader(data, path)
    (n,) = reader.unpack("<i", "the strand count")
    if n < 0:
        reader.fail(f"negative strand count {n}", 0)
    if 4 * n > reader.remaining:
        reader.fail(f"declared {n} strands need at least {4 * n} bytes but the file has "
                    f"{reader.remaining} left", 0)
    counts = np.empty(n, np.int64)
    starts = np.empty(n, np.int64)
    pos, size, stride = 4, len(data), 4 * floats_per_point
    for i in range(n):
        if pos + 4 > size:
            reader.fail(f"strand {i}: the point count needs 4 bytes but the file has "
                        f"{size - pos} left", pos)
        (k,) = struct.unpack_from("<i", data, pos)
        if k < 0:
            reader.fail(f"strand {i}: negative point count {k}", pos)
        if k * stride > size - pos - 4:
            reader.fail(f"strand {i}: declared {k} points need {k * stride} bytes but the file "
                        f"has {size - pos - 4} left", pos)
        counts[i], starts[i] = k, pos
        pos += 4 + k * stride
    if pos != size:
        reader.fail(f"{size - pos} unexpected bytes after the last strand", pos)
    # Everything but the strand count and the per-strand counts is point data, 4-byte words.
    words = np.ones(size // 4, bool)
    words[0] = False
    words[starts // 4] = False
    values = np.frombuffer(data, "<f4")[words].reshape(-1, floats_per_point)
    xyz = values[:, :3]
    bad = first_nonfinite(xyz)
    if bad is not None:
        j, c = bad
        word = np.flatnonzero(words)[j * floats_per_point + c]
        reader.fail(f"non-finite coordinate {xyz[j, c]} (point {j}, axis {'xyz'[c]})", 4 * word)
    return CountedStrands(np.ascontiguousarray(xyz, np.float32), counts, starts)
