"""PLY strands (.ply), read and write.

Read, in ascii, binary_little_endian and binary_big_endian, one of three layouts:
1. hapPLY strands (cyHair / hairutil): element vertex (x y z, any other properties ignored),
   element strand with an integer `nsegs` (points - 1 per strand, strands' vertices back to
   back), usually followed by the edges, which are then not needed.
2. vertex + edge (Blender's loose edges, Tress's writer): element edge with integer `vertex1`
   `vertex2`; strands are edge chains in file order (see tress.formats.edges).
3. vertex only, a fixed number of points per strand (HAAR): pass points_per_strand, or leave
   it None to use 100 when the vertex count is a multiple of 100.
The header is parsed here; binary bodies are read with numpy structured dtypes built from the
properties, after checking every element's declared size against the bytes left. List
properties are skipped in ascii and in binary elements after the ones needed; elsewhere (or in
vertex/strand/edge) they are refused with a FormatError, since their rows have no fixed size.
Ascii bodies are read one row per line, as every PLY writer lays them out. Errors give a byte
offset in binary files and a 1-based line number in the header and in ascii bodies.
Write: vertex (float x y z) + edge (int vertex1 vertex2), binary little endian, or ascii with
ascii=True (%.9g: exact for float32) -- the layout Blender imports as loose edges.
"""
from __future__ import annotations

import warnings
from dataclasses import dataclass
from typing import BinaryIO

import numpy as np

from tress.core.hairstyle import Hairstyle
from tress.formats.assemble import assemble, first_nonfinite
from tress.formats.edges import chain_edges
from tress.formats.errors import FormatError

_TYPES = {
    "char": "i1", "int8": "i1", "uchar": "u1", "uint8": "u1",
    "short": "i2", "int16": "i2", "ushort": "u2", "uint16": "u2",
    "int": "i4", "int32": "i4", "uint": "u4", "uint32": "u4",
    "float": "f4", "float32": "f4", "double": "f8", "float64": "f8",
}
_ENCODINGS = {"ascii": None, "binary_little_endian": "<", "binary_big_endian": ">"}
_NEEDED = ("vertex", "strand", "edge")
_DEFAULT_POINTS_PER_STRAND = 100  # HAAR's resampled strands


@dataclass
class _Property:
    name: str
    dtype: str          # numpy type code without byte order, e.g. "f4"
    is_list: bool


@dataclass
class _Element:
    name: str
    count: int
    properties: list[_Property]
    line: int           # header line that declares it


@dataclass
class _Table:
    """One element's rows: columns by property name, and where row i's property p lies."""

    columns: dict[str, np.ndarray]
    base: int                       # byte offset (binary) or line (ascii) of row 0
    row_size: int                   # bytes per row (binary) or 1 line (ascii)
    field_offsets: dict[str, int]   # byte offset of each property in a row (0 in ascii)

    def location(self, row: int, name: str) -> int:
        return self.base + row * self.row_size + self.field_offsets[name]


def read(data: bytes, path, points_per_strand: int | None = None) -> Hairstyle:
    encoding, elements, body_at, body_line = _parse_header(data, path)
    if encoding is None:
        tables, unit = _read_ascii(data, path, elements, body_at, body_line), "line"
    else:
        tables, unit = _read_binary(data, path, elements, body_at, encoding), "byte"
    if "vertex" not in tables:
        raise FormatError(path, body_line - 1, "no vertex element before end_header", "line")
    vertex = tables["vertex"]
    for axis in "xyz":
        if axis not in vertex.columns:
            raise FormatError(path, vertex.base, f"the vertex element has no {axis} property", unit)
    with np.errstate(invalid="ignore"):  # signalling NaNs in binary files: reported below
        xyz = np.stack([vertex.columns[a] for a in "xyz"], axis=1).astype(np.float64)
    bad = first_nonfinite(xyz)
    if bad is not None:
        raise FormatError(path, vertex.location(bad[0], "xyz"[bad[1]]), f"coordinate {xyz[bad]} "
                          f"(vertex {bad[0]}, axis {'xyz'[bad[1]]}) is not a finite float32", unit)
    xyz = xyz.astype(np.float32)
    if "strand" in tables:
        return _strands_from_nsegs(path, xyz, tables["strand"], unit)
    if "edge" in tables:
        return _strands_from_edges(path, xyz, tables["edge"], unit)
    return _strands_fixed(path, xyz, vertex, points_per_strand, unit)


def _strands_from_nsegs(path, xyz, strand: _Table, unit) -> Hairstyle:
    if "nsegs" not in strand.columns:
        raise FormatError(path, strand.base, "the strand element has no nsegs property", unit)
    nsegs = strand.columns["nsegs"]
    bad = ~np.isfinite(nsegs) | (nsegs < 0)  # a float-typed column may hold NaN
    if bad.any():
        row = int(np.argmax(bad))
        raise FormatError(path, strand.location(row, "nsegs"), f"strand {row}: nsegs "
                          f"{nsegs[row]} is not a count", unit)
    counts = nsegs.astype(np.int64) + 1
    if counts.sum() != len(xyz):
        raise FormatError(path, strand.base, f"{len(counts)} strands of nsegs + 1 points hold "
                          f"{counts.sum()} points but there are {len(xyz)} vertices", unit)
    return assemble(path, xyz, counts, unit)


def _strands_from_edges(path, xyz, edge: _Table, unit) -> Hairstyle:
    for name in ("vertex1", "vertex2"):
        if name not in edge.columns:
            raise FormatError(path, edge.base, f"the edge element has no {name} property", unit)
        column = edge.columns[name]
        bad = ~np.isfinite(column) | (column < 0) | (column >= len(xyz))  # float columns: NaN
        if bad.any():
            row = int(np.argmax(bad))
            raise FormatError(path, edge.location(row, name), f"edge {row}: {name} "
                              f"{column[row]} but there are {len(xyz)} vertices", unit)
    chains = chain_edges(edge.columns["vertex1"], edge.columns["vertex2"])
    return assemble(path, xyz[chains.index], chains.counts, unit)


def _strands_fixed(path, xyz, vertex: _Table, points_per_strand, unit) -> Hairstyle:
    k = points_per_strand
    if k is None:
        if len(xyz) % _DEFAULT_POINTS_PER_STRAND:
            raise FormatError(path, vertex.base, f"vertex-only PLY with {len(xyz)} vertices, not a "
                              f"multiple of {_DEFAULT_POINTS_PER_STRAND}: pass points_per_strand",
                              unit)
        k = _DEFAULT_POINTS_PER_STRAND
    if k < 2 or len(xyz) % k:
        raise FormatError(path, vertex.base, f"vertex-only PLY with {len(xyz)} vertices cannot "
                          f"hold strands of {k} points", unit)
    n = len(xyz) // k
    return assemble(path, xyz, np.full(n, k), unit)


# ---------------------------------------------------------------------------------- header
def _parse_header(data: bytes, path) -> tuple[str | None, list[_Element], int, int]:
    """(byte order or None for ascii, elements, body byte offset, body's first line number)."""
    if not data.startswith(b"ply"):
        raise FormatError(path, 0, f"magic {data[:3]!r} is not b'ply'")
    end = data.find(b"end_header")
    if end < 0:
        raise FormatError(path, 0, "no end_header line")
    body_at = data.find(b"\n", end)
    body_at = len(data) if body_at < 0 else body_at + 1
    try:
        header = data[:body_at].decode("ascii")
    except UnicodeDecodeError as error:
        raise FormatError(path, error.start, "non-ascii byte in the header") from None
    lines = header.split("\n")
    if lines[0].strip() != "ply":
        raise FormatError(path, 1, f"first line {lines[0].strip()!r} is not 'ply'", "line")
    encoding, elements = "unset", []
    for line_no, line in enumerate(lines[1:], 2):
        tokens = line.split()
        if not tokens or tokens[0] in ("comment", "obj_info"):
            continue
        if tokens[0] == "format":
            if len(tokens) != 3 or tokens[1] not in _ENCODINGS or tokens[2] != "1.0":
                raise _header_error(path, line_no, line, "unsupported format line")
            encoding = _ENCODINGS[tokens[1]]
        elif tokens[0] == "element":
            if len(tokens) != 3 or not tokens[2].isdigit():
                raise _header_error(path, line_no, line,
                                    "bad element line; expected 'element <name> <count>'")
            if any(e.name == tokens[1] for e in elements):
                raise _header_error(path, line_no, line, "duplicate element")
            elements.append(_Element(tokens[1], int(tokens[2]), [], line_no))
        elif tokens[0] == "property":
            if not elements:
                raise _header_error(path, line_no, line, "property before any element")
            if tokens[1:2] == ["list"]:
                if len(tokens) != 5 or tokens[2] not in _TYPES or tokens[3] not in _TYPES:
                    raise _header_error(path, line_no, line, "bad list property; expected "
                                        "'property list <type> <type> <name>'")
                prop = _Property(tokens[4], _TYPES[tokens[3]], True)
            else:
                if len(tokens) != 3 or tokens[1] not in _TYPES:
                    raise _header_error(path, line_no, line,
                                        "bad property; expected 'property <type> <name>'")
                prop = _Property(tokens[2], _TYPES[tokens[1]], False)
            if any(p.name == prop.name for p in elements[-1].properties):
                raise _header_error(path, line_no, line, "duplicate property")
            elements[-1].properties.append(prop)
        elif tokens[0] == "end_header":
            if encoding == "unset":
                raise _header_error(path, line_no, line, "no format line before end_header")
            return encoding, elements, body_at, line_no + 1
        else:
            raise _header_error(path, line_no, line, "unknown header line")
    raise FormatError(path, len(lines), "end_header is not on a line of its own", "line")


def _header_error(path, line_no: int, line: str, reason: str) -> FormatError:
    return FormatError(path, line_no, f"{reason}: {line.strip()!r}", "line")


def _needed_after(elements: list[_Element], i: int) -> bool:
    return any(e.name in _NEEDED for e in elements[i:])


# ---------------------------------------------------------------------------------- bodies
def _read_binary(data: bytes, path, elements, at: int, order: str) -> dict[str, _Table]:
    tables = {}
    for i, element in enumerate(elements):
        if not _needed_after(elements, i):
            break  # what follows (faces, lists...) is not needed and need not be sized
        lists = [p.name for p in element.properties if p.is_list]
        if lists:
            raise FormatError(path, at, f"binary element {element.name} has list properties "
                              f"{lists}: its rows have no fixed size, and it is or precedes "
                              "strand data")
        dtype = np.dtype([(p.name, order + p.dtype) for p in element.properties])
        size = element.count * dtype.itemsize
        if size > len(data) - at:
            raise FormatError(path, at, f"element {element.name}: declared {element.count} rows "
                              f"of {dtype.itemsize} bytes need {size} bytes but the file has "
                              f"{len(data) - at} left")
        if element.name in _NEEDED:
            # An element without properties has no bytes (and numpy no zero-size rows).
            rows = np.frombuffer(data, dtype, element.count, at) if dtype.itemsize else None
            tables[element.name] = _Table(
                {p.name: rows[p.name].astype(p.dtype) for p in element.properties},
                at, dtype.itemsize, {p.name: dtype.fields[p.name][1] for p in element.properties})
        at += size
    return tables


def _read_ascii(data: bytes, path, elements, at: int, line: int) -> dict[str, _Table]:
    try:
        lines = data[at:].decode("ascii").split("\n")
    except UnicodeDecodeError as error:
        raise FormatError(path, at + error.start, "non-ascii byte in an ascii body") from None
    tables, row0 = {}, 0
    for i, element in enumerate(elements):
        if not _needed_after(elements, i):
            break
        if element.count > len(lines) - row0:
            raise FormatError(path, line + row0, f"element {element.name}: declared "
                              f"{element.count} rows but only {len(lines) - row0} lines remain",
                              "line")
        if element.name in _NEEDED:
            if any(p.is_list for p in element.properties):
                raise FormatError(path, element.line, f"list properties in element "
                                  f"{element.name} are not supported", "line")
            values = _parse_rows(lines[row0:row0 + element.count], len(element.properties),
                                 path, line + row0)
            columns = {}
            for j, p in enumerate(element.properties):
                column = values[:, j]
                if p.dtype[0] in "iu":
                    # Integers beyond 2^53 (and NaN, inf) cannot be exact indices or counts.
                    bad = ~(np.abs(column) < 2.0**53) | (column != np.round(column))
                    if bad.any():
                        raise FormatError(path, line + row0 + int(np.argmax(bad)), f"element "
                                          f"{element.name}: {p.name} is not an integer", "line")
                    column = column.astype(np.int64)
                columns[p.name] = column
            same_line = {p.name: 0 for p in element.properties}
            tables[element.name] = _Table(columns, line + row0, 1, same_line)
        row0 += element.count
    return tables


def _parse_rows(lines: list[str], width: int, path, first_line: int) -> np.ndarray:
    """(len(lines), width) float64 from whitespace-separated rows, one per line."""
    if lines and width:
        # numpy's C parser. It skips blank lines (warning when all are), so a result of the
        # wrong shape also sends us to the slow path, which names the line.
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", UserWarning)
                values = np.loadtxt(lines, np.float64, comments=None, ndmin=2)
            if values.shape == (len(lines), width):
                return values
        except ValueError:
            pass
    # Slow path, only for a malformed element: find the first bad row and blame its line.
    values = np.empty((len(lines), width))
    for i, line in enumerate(lines):
        row = line.split()
        if len(row) != width:
            raise FormatError(path, first_line + i, f"{len(row)} values where {width} are "
                              "expected", "line")
        try:
            values[i] = [float(v) for v in row]
        except ValueError:
            raise FormatError(path, first_line + i, f"not a number in {line.strip()!r}",
                              "line") from None
    return values


# ---------------------------------------------------------------------------------- write
def write(f: BinaryIO, hairstyle: Hairstyle, path, ascii: bool = False) -> None:
    """Vertex + edge PLY; strand i's edges join its consecutive points, root to tip."""
    p = hairstyle.n_points
    # Every point but a strand's tip starts an edge to the next point.
    starts = np.delete(np.arange(p - 1), hairstyle.offsets[1:-1] - 1)
    edges = np.stack([starts, starts + 1], axis=1)
    header = (
        "ply\n"
        f"format {'ascii' if ascii else 'binary_little_endian'} 1.0\n"
        "comment Written by Tress\n"
        f"element vertex {p}\n"
        "property float x\nproperty float y\nproperty float z\n"
        f"element edge {len(edges)}\n"
        "property int vertex1\nproperty int vertex2\n"
        "end_header\n"
    )
    f.write(header.encode("ascii"))
    if ascii:
        f.write("".join("%.9g %.9g %.9g\n" % tuple(v) for v in hairstyle.points.tolist())
                .encode("ascii"))
        f.write("".join("%d %d\n" % tuple(e) for e in edges.tolist()).encode("ascii"))
    else:
        f.write(hairstyle.points.astype("<f4").tobytes())
        f.write(edges.astype("<i4").tobytes())
