"""tests/vectors/errors.json: malformed files and recipes, with the message Python gives for each,
for the page's readers (web/src/io) and recipeFromJson to give word for word.

    files    {name, bytes (base64), message}: str(FormatError) of tress.formats.read on the bytes
             saved as `name`, in the formats the page reads too
    recipes  {recipe (any JSON value), message}: str(RecipeError) of Recipe.from_json

The messages are computed here, by running Python, so neither suite copies the other's text.
"""
from __future__ import annotations

import base64
import struct
import tempfile
from pathlib import Path

import numpy as np

from tress import formats
from tress.formats import FormatError
from tress.runtime.generate import Recipe, RecipeError
from tress_export.vectors import format_files

# The formats the page reads too (READ_FORMATS of web/src/io/formats.ts): the only ones here.
PAGE_FORMATS = (".data", ".hair", ".obj", ".ply", ".bin", ".tfx")
_HAIR_HEADER = struct.Struct("<4sIIIIff3f88s")
_EYE = np.eye(3)
_PLY_VERTICES = (b"ply\nformat %s 1.0\nelement vertex %s\nproperty float x\nproperty float y\n"
                 b"property float z\nend_header\n")


def _hair_header(n: int, p: int, flags: int, segments: int, thickness: float) -> bytes:
    return _HAIR_HEADER.pack(b"HAIR", n, p, flags, segments, thickness, 0, 1, 1, 1, b"")


def _tfx_header(version: float, n: int, k: int, at: int) -> bytes:
    """Version, strands, vertices per strand and where the positions start; the rest zero."""
    return struct.pack("<f7I32I", version, n, k, at, 0, 0, 0, 0, *[0] * 32)


def _data_file(strands) -> bytes:
    """USC-HairSalon .data bytes for a list of (k, 3) point lists."""
    out = [struct.pack("<i", len(strands))]
    for s in strands:
        out += [struct.pack("<i", len(s)), np.asarray(s, "<f4").tobytes()]
    return b"".join(out)


def _floats(values) -> bytes:
    return np.asarray(values, "<f4").tobytes()


def _with_float(data: bytes, at: int, value: float) -> bytes:
    out = bytearray(data)
    struct.pack_into("<f", out, at, value)
    return bytes(out)


def _samples() -> dict[str, bytes]:
    """tests/vectors/files' sample in the binary formats and .obj, and as ascii .ply."""
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        format_files(tmp)
        files = {ext: (tmp / f"sample{ext}").read_bytes() for ext in (".data", ".hair", ".obj", ".ply")}
        formats.write(tmp / "ascii.ply", formats.read(tmp / "sample.ply"), ascii=True)
        files["ascii.ply"] = (tmp / "ascii.ply").read_bytes()
    return files


def _count_cases() -> list[tuple[str, bytes]]:
    """Absurd, negative and mismatched counts: each would need gigabytes or more if allocated."""
    strands = struct.pack("<i", 2**31 - 1) + bytes(16)
    cases = [("Bangs.data", strands), ("a.bin", strands)]  # Bangs.data: docs/formats.md's example
    for ext in (".data", ".bin"):  # .bin (CT2Hair) counts strands and points as .data does
        cases += [(f"b{ext}", struct.pack("<ii", 1, 2**31 - 1) + bytes(12)),
                  (f"n{ext}", struct.pack("<i", -1)),
                  (f"m{ext}", struct.pack("<ii", 1, -5))]
    return cases + [
        ("trail.data", _data_file([_EYE]) + bytes(2)),
        ("a.hair", _hair_header(2**31, 2**31, 3, 0, 1) + bytes(20)),
        ("b.hair", _hair_header(2**32 - 1, 2**32 - 1, 31, 0, 1)),
        ("c.hair", _hair_header(2**32 - 1, 8, 2, 2**32 - 2, 1) + bytes(96)),
        ("a.tfx", _tfx_header(4, 2**31, 64, 160) + bytes(20)),
        ("b.tfx", _tfx_header(4, 2**32 - 1, 2**32 - 1, 160)),
        ("a.ply", _PLY_VERTICES % (b"binary_little_endian", b"2147483648") + bytes(20)),
        ("b.ply", _PLY_VERTICES % (b"ascii", b"2147483648") + b"0 0 0\n1 1 1\n"),
        ("c.ply", _PLY_VERTICES % (b"binary_big_endian", b"99999999999999999999") + bytes(20)),
    ]


def _empty_and_magic_cases(sample: dict[str, bytes]) -> list[tuple[str, bytes]]:
    empty = [(f"empty{ext}", b"") for ext in PAGE_FORMATS]
    return empty + [
        ("x.hair", b"HAIX" + sample[".hair"][4:]),
        ("x.ply", b"plx" + sample[".ply"][3:]),
        ("y.ply", b"plyx" + sample[".ply"][3:]),
        ("x.tfx", sample[".hair"] + bytes(100)),  # its first float, "HAIR", is no TressFX version
    ]


def _nonfinite_cases(sample: dict[str, bytes]) -> list[tuple[str, bytes]]:
    """The first bad value of a file is named: by byte, or by line in text."""
    body = sample[".ply"].index(b"end_header\n") + len(b"end_header\n")
    obj = sample[".obj"].split(b"\n")
    obj[5] = b"v 0 nan 0"
    ascii_ply = sample["ascii.ply"].split(b"\n")
    row = 11 + 7  # 11 header lines, vertex 7
    ascii_ply[row] = b" ".join(ascii_ply[row].split(b" ")[:2]) + b" -inf"
    return [
        ("nan.data", _with_float(sample[".data"], 48, np.nan)),
        ("nan.hair", _with_float(sample[".hair"], 302, -np.inf)),
        ("thick.hair", _with_float(sample[".hair"], 630, np.nan)),
        ("nan.ply", _with_float(sample[".ply"], body + 12 * 7 + 4, np.nan)),
        ("nan.obj", b"\n".join(obj)),
        ("inf.ply", b"\n".join(ascii_ply)),
        ("t.hair", _hair_header(2, 8, 2, 3, np.inf) + _floats(np.arange(24))),
    ]


def _obj_cases() -> list[tuple[str, bytes]]:
    sources = [
        "v 0 0 0\nv 1 0\nl 1 2\n", "v 0 0 0\nv 1 0 x\nl 1 2\n", "v 0 0 0\nv 1 0 0\nl 1\n",
        "v 0 0 0\nv 1 0 0\nl 1 0\n", "v 0 0 0\nv 1 0 0\nl 1 -3\n", "v 0 0 0\nv 1 0 0\nl 1 3\n",
        "v 0 0 0\nv 1 0 0\nl 1 two\n", "v 0 0 0\nv 1 0 0\nl 1 '2'\n", "v 0 0 0\nv 1 inf 0\nl 1 2\n",
        "v 0 0 0\nv 1 1e39 0\nl 1 2\n", "v 0 0 0\nv 1 0 0\n",
        "v 0 0 0\nv 1\t0 0\x85\nl 1 2\nl 2 99\n",  # Python's whitespace: a tab, and NEL in the text
        "\ufeffv 0 0 0\nv 1 0 0\nl 1 2\n",  # a BOM is kept, as utf-8 decoding keeps it: no `v` line
    ]
    return [("bad.obj", source.encode()) for source in sources]


def _ply_header_cases() -> list[tuple[str, bytes]]:
    """A line put into the header of a 2-vertex file (ply, format, element, 3 properties, end_header)."""
    body = _floats([[1, 0, 0], [0, 1, 0]])
    head = (_PLY_VERTICES % (b"binary_little_endian", b"2")).split(b"\n")
    lines = [(2, b"format binary_middle_endian 1.0"), (2, b"element vertex -3"), (2, b"property float x"),
             (6, b"property float"), (6, b"property quad w"), (6, b"property list uchar x"),
             (6, b"element vertex 2"), (6, b"property float x"), (6, b"banana"),
             (6, b"comment end_header\t\x01")]
    return [("bad.ply", b"\n".join(head[:at] + [line] + head[at:]) + body) for at, line in lines] + [
        ("nf.ply", b"\n".join(head[:1] + head[2:]) + body)]  # no format line


def _ply_body_cases(sample: dict[str, bytes]) -> list[tuple[str, bytes]]:
    edge = bytearray(sample[".ply"])
    vertices = edge.index(b"end_header\n") + len(b"end_header\n")
    struct.pack_into("<i", edge, vertices + 12 * 40 + 8 * 3 + 4, 40)  # edge 3's vertex2, of 40 vertices
    odd = _PLY_VERTICES % (b"binary_little_endian", b"150") + _floats(np.arange(450).reshape(150, 3))
    vertex = b"element vertex 2\nproperty float x\nproperty float y\nproperty float z\n"
    edges = b"element edge 1\nproperty int vertex1\nproperty int vertex2\n"
    face = b"element face 1\nproperty list uchar int vertex_indices\n"
    rows = _floats([[1, 0, 0], [0, 1, 0]]) + struct.pack("<ii", 0, 1) + b"\x03" + bytes(12)
    # A list element (no fixed row size) before the edges, which hold the strands.
    first = b"ply\nformat binary_little_endian 1.0\n" + vertex + face + edges + b"end_header\n" + rows
    return [("edge.ply", bytes(edge)), ("odd.ply", odd), ("first.ply", first)]


def _layout_cases() -> list[tuple[str, bytes]]:
    """Strands that leave nothing, and .hair and .tfx headers that disagree with their arrays."""
    grid = _floats(np.arange(24))
    positions = _floats(np.arange(48).reshape(12, 4))
    inf = bytearray(_tfx_header(4, 3, 4, 160) + positions)
    struct.pack_into("<f", inf, 160 + 16 * 5 + 8, np.inf)
    return [
        ("single.data", _data_file([[[1, 0, 0]], [[1, 1, 1], [1, 1, 1]]])),
        ("m.hair", _hair_header(2, 8, 2, 2, 0.02) + grid),
        ("np.hair", _hair_header(2, 8, 1, 3, 0.02) + bytes(4)),
        ("u.hair", _hair_header(2, 8, 0x22, 3, 0.02) + bytes(4)),
        ("s.hair", _hair_header(2, 8, 3, 3, 0.02) + struct.pack("<HH", 3, 2) + grid),
        ("v3.tfx", _tfx_header(3, 3, 4, 160) + positions),
        ("k.tfx", _tfx_header(4, 3, 1, 160) + positions),
        ("o.tfx", _tfx_header(4, 3, 4, 100) + positions),
        ("inf.tfx", bytes(inf)),
    ]


def _file_message(folder: Path, name: str, data: bytes) -> str:
    path = folder / name
    path.write_bytes(data)
    try:
        formats.read(path)
    except FormatError as error:
        # The file named as the page names it, by its name alone, not the temporary folder's path.
        return str(FormatError(name, error.offset, error.reason, error.unit))
    raise ValueError(f"{name} reads without a FormatError")


def file_vectors() -> list[dict]:
    sample = _samples()
    cases = (_count_cases() + _empty_and_magic_cases(sample) + _nonfinite_cases(sample) + _obj_cases()
             + _ply_header_cases() + _ply_body_cases(sample) + _layout_cases())
    with tempfile.TemporaryDirectory() as tmp:
        return [{"name": name, "bytes": base64.b64encode(data).decode(),
                 "message": _file_message(Path(tmp), name, data)} for name, data in cases]


def _recipe_cases() -> list:
    """Recipes as JSON values. The bad values shown are ones both languages print alike:
    strings, lists, objects, booleans, null, integers and floats with a fraction (a JSON 5.0 is
    the page's 5, an integer: no such values here)."""
    base = {"format": "tress-recipe", "version": 2}
    v1 = {"format": "tress-recipe", "version": 1, "seed": 4, "strands": 20, "curliness": 1,
          "curl_seed": 2, "temperature": 1, "guides": 64, "model_id": "abc"}
    bad_fields = [
        ("seed", -1), ("seed", 1.5), ("seed", "3"), ("seed", None), ("curl_seed", 2**32),
        ("strands", 0), ("strands", 1_000_001), ("strands", "10"), ("strands", True), ("strands", [10]),
        ("guides", 7), ("guides", 4097), ("curliness", -0.1), ("curliness", 4.5), ("curliness", "1"),
        ("temperature", 4.01), ("temperature", None), ("temperature", {}),
        ("style", "Curly"), ("style", 3), ("style", ""), ("style", "a" * 33), ("style", None),
        ("style", ["curly"]), ("style", "bouclé"), ("style", 'a"b\\c'),
        ("model_id", 3), ("model_id", None), ("model_id", ["a"]),
    ]
    return [
        None, [], "tress-recipe", {"format": "tress-models", "version": 2}, {"format": "tress-recipe"},
        {**base, "version": 3}, {**base, "version": "2"}, {**base, "version": True}, {**base, "version": 1.5},
        {**base, "colour": "red", "accent": 1}, {**v1, "style": "curly"},
        *({**base, field: value} for field, value in bad_fields),
    ]


def _recipe_message(recipe) -> str:
    try:
        Recipe.from_json(recipe)
    except RecipeError as error:
        return str(error)
    raise ValueError(f"{recipe!r} reads without a RecipeError")


def recipe_vectors() -> list[dict]:
    return [{"recipe": recipe, "message": _recipe_message(recipe)} for recipe in _recipe_cases()]


def error_vectors() -> dict:
    return {"spec": "tress.formats.FormatError, tress.runtime.generate.RecipeError",
            "files": file_vectors(), "recipes": recipe_vectors()}
