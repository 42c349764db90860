"""Wavefront OBJ polylines (.obj), read and write.

Read: `v x y z` vertices (extra values such as w or colour ignored) and `l` line elements,
either one chain per strand (`l 1 2 3 4`) or pairs (`l 1 2`, `l 2 3`, ...): an element whose
first vertex is the previous element's last vertex continues that strand. Indices are 1-based;
negative ones count back from the last vertex defined so far, as the OBJ spec says; `v/vt`
forms keep the vertex. Other statements (faces, normals, groups, materials) are ignored, so a
file with a head mesh beside the hair reads as its hair. Errors give 1-based line numbers.
Write: all points as `v` lines with %.9g (exact for float32), then one `l` chain per strand.
"""
from __future__ import annotations

from typing import BinaryIO

import numpy as np

from tress.core.hairstyle import Hairstyle
from tress.formats.assemble import assemble, first_nonfinite
from tress.formats.edges import chain_edges
from tress.formats.errors import FormatError

_CHUNK = 65536  # lines per write, to bound the text held in memory


def read(data: bytes, path) -> Hairstyle:
    # Comments may hold any encoding; a broken byte only matters where a number should be.
    text = data.decode("utf-8", errors="replace")
    vertices: list[tuple[float, float, float]] = []
    vertex_lines: list[int] = []
    elements: list[list[int]] = []       # resolved 0-based indices of each `l`
    element_lines: list[int] = []
    lines = text.split("\n")
    for line_no, line in enumerate(lines, 1):
        tokens = line.split()
        if not tokens:
            continue
        if tokens[0] == "v":
            try:
                vertices.append((float(tokens[1]), float(tokens[2]), float(tokens[3])))
            except (IndexError, ValueError):
                raise FormatError(path, line_no, f"bad vertex {line.strip()!r}: expected "
                                  "'v x y z'", "line") from None
            vertex_lines.append(line_no)
        elif tokens[0] == "l":
            elements.append(_resolve(tokens[1:], len(vertices), path, line_no))
            element_lines.append(line_no)
    points = np.array(vertices, np.float64).reshape(-1, 3)
    bad = first_nonfinite(points)
    if bad is not None:
        raise FormatError(path, vertex_lines[bad[0]], f"coordinate {points[bad]} (axis "
                          f"{'xyz'[bad[1]]}) is not a finite float32", "line")
    points = points.astype(np.float32)
    if not elements:
        raise FormatError(path, len(lines), "no `l` line elements by the end of the file: not "
                          "an OBJ polyline file", "line")
    # Forward references are allowed, so positive indices are checked once all `v` are known.
    for element, line_no in zip(elements, element_lines):
        if max(element) >= len(points):
            raise FormatError(path, line_no, f"vertex index {max(element) + 1} but the file has "
                              f"{len(points)} vertices", "line")
    a = np.concatenate([e[:-1] for e in elements])
    b = np.concatenate([e[1:] for e in elements])
    chains = chain_edges(a, b)
    return assemble(path, points[chains.index], chains.counts, "line")


def _resolve(tokens: list[str], n_vertices: int, path, line_no: int) -> list[int]:
    """0-based vertex indices of an `l` element's tokens ("i", "-i" or "i/vt")."""
    if len(tokens) < 2:
        raise FormatError(path, line_no, "an `l` element needs at least two vertices", "line")
    out = []
    for token in tokens:
        try:
            i = int(token.split("/")[0])
        except ValueError:
            raise FormatError(path, line_no, f"bad vertex index {token!r}", "line") from None
        if i == 0 or i < -n_vertices:
            raise FormatError(path, line_no, f"vertex index {i} with {n_vertices} vertices "
                              "defined so far", "line")
        out.append(i - 1 if i > 0 else n_vertices + i)
    return out


def write(f: BinaryIO, hairstyle: Hairstyle, path) -> None:
    f.write(f"# Tress hairstyle: {hairstyle.n_strands} strands, {hairstyle.n_points} points\n"
            .encode())
    points = hairstyle.points.tolist()
    for start in range(0, len(points), _CHUNK):
        chunk = points[start:start + _CHUNK]
        f.write("".join("v %.9g %.9g %.9g\n" % tuple(p) for p in chunk).encode())
    offsets = hairstyle.offsets.tolist()
    for start in range(0, hairstyle.n_strands, _CHUNK):
        lines = (
            "l " + " ".join(map(str, range(offsets[i] + 1, offsets[i + 1] + 1))) + "\n"
            for i in range(start, min(start + _CHUNK, hairstyle.n_strands))
        )
        f.write("".join(lines).encode())
