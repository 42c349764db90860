"""tress.formats: round trips, the hairutil fixtures, and malformed input.

The messages of malformed files the page reads too are tests/vectors/errors.json's
(tress_export.error_vectors, checked in test_vectors.py); these tests are what else holds.
"""
from __future__ import annotations

import io
import pickle
import re
import struct
import tracemalloc
import zipfile
from pathlib import Path

import numpy as np
import pytest

from tress import formats
from tress.core.hairstyle import DEFAULT_WIDTH, Hairstyle, HairstyleError
from tress.formats import FormatError

FIXTURES = Path(__file__).parents[1] / "fixtures" / "hairutil"
BANGS = ["Bangs_100.data", "Bangs_100.hair", "Bangs_100.bin", "Bangs_100_ascii.ply",
         "Bangs_100_binary.ply"]
BINARY_FIXTURES = ["Bangs_100.data", "Bangs_100.hair", "Bangs_100.bin", "Bangs_100_binary.ply",
                   "Curly_100.ply"]


def _hairstyle(seed: int = 0, n: int = 12, extras: bool = True) -> Hairstyle:
    """n random strands of 2..30 points, optionally with every per-strand extra."""
    rng = np.random.default_rng(seed)
    counts = rng.integers(2, 31, n)
    points = rng.normal(size=(counts.sum(), 3)).astype(np.float32) * np.float32(0.1)
    more = dict(root_uv=rng.random((n, 2)), guide=rng.random(n) < 0.3,
                width=rng.random(n) * 1e-4 + 1e-5) if extras else {}
    return Hairstyle.from_counts(points, counts, drop_empty=False, **more)


def _raises(path: Path, **options) -> FormatError:
    """The FormatError reading path raises; its message must name the file."""
    with pytest.raises(FormatError) as info:
        formats.read(path, **options)
    assert str(path) in str(info.value)
    return info.value


def _write(path: Path, data: bytes) -> Path:
    path.write_bytes(data)
    return path


def _data_file(strands) -> bytes:
    """USC-HairSalon .data bytes for a list of (k, 3) arrays."""
    out = [struct.pack("<i", len(strands))]
    for s in strands:
        out += [struct.pack("<i", len(s)), np.asarray(s, "<f4").tobytes()]
    return b"".join(out)


_HAIR_HEADER = struct.Struct("<4sIIIIff3f88s")


# ---------------------------------------------------------------------------------- api
def test_format_lists():
    assert formats.READ_FORMATS == (".data", ".hair", ".obj", ".ply", ".bin", ".tfx", ".npz",
                                    ".usda", ".usdc", ".usdz")
    assert formats.WRITE_FORMATS == (".data", ".hair", ".obj", ".ply", ".usda", ".npz", ".abc")
    assert set(formats.__all__) == {"FormatError", "GUIDE_FORMATS", "READ_FORMATS", "WRITE_FORMATS",
                                    "read", "write"}
    assert formats.GUIDE_FORMATS == (".usda",)  # the page's GUIDE_FORMATS (web/src/io/formats.ts)


def test_format_error_fields_message_and_pickle():
    error = FormatError("Bangs.hair", 132, "declared 2147483648 strands need 25769803776 bytes "
                        "but the file has 20")
    assert str(error) == ("Bangs.hair: byte 132: declared 2147483648 strands need 25769803776 "
                          "bytes but the file has 20")
    assert (error.path, error.offset, error.unit) == ("Bangs.hair", 132, "byte")
    assert isinstance(error, ValueError)
    line = FormatError("a.obj", 7, "bad vertex", "line")
    assert str(line) == "a.obj: line 7: bad vertex"
    again = pickle.loads(pickle.dumps(line))
    assert (str(again), again.offset, again.unit, again.reason) == (str(line), 7, "line",
                                                                    "bad vertex")


def test_unknown_extensions(tmp_path):
    _raises(_write(tmp_path / "hair.abc", b"whatever"))
    with pytest.raises(FormatError, match="cannot write '.bin'"):
        formats.write(tmp_path / "out.bin", _hairstyle())


# ---------------------------------------------------------------------------------- round trips
@pytest.mark.parametrize("name, options", [
    ("out.data", {}), ("out.hair", {}), ("out.obj", {}), ("out.ply", {}),
    ("out_ascii.ply", {"ascii": True}), ("out.npz", {}),
])
def test_round_trip_is_exact(tmp_path, name, options):
    hairstyle = _hairstyle()
    formats.write(tmp_path / name, hairstyle, **options)
    back = formats.read(tmp_path / name)
    assert back.points.dtype == np.float32
    np.testing.assert_array_equal(back.points, hairstyle.points)
    np.testing.assert_array_equal(back.offsets, hairstyle.offsets)
    if name.endswith((".hair", ".npz")):
        np.testing.assert_array_equal(back.width, hairstyle.width)
    if name.endswith(".npz"):
        np.testing.assert_array_equal(back.root_uv, hairstyle.root_uv)
        np.testing.assert_array_equal(back.guide, hairstyle.guide)
    assert [p.name for p in tmp_path.iterdir()] == [name]  # no temp file left behind


def test_npz_round_trip_without_extras_keeps_dropped(tmp_path):
    hairstyle = _hairstyle(extras=False)
    hairstyle.dropped = 3
    formats.write(tmp_path / "h.npz", hairstyle)
    back = formats.read(tmp_path / "h.npz")
    assert back.root_uv is None and back.guide is None and back.width is None
    assert back.dropped == 3


def test_ascii_ply_and_obj_write_float32_exactly(tmp_path):
    # %.9g is enough digits for any float32, including awkward ones.
    points = np.array([[1 / 3, 1e-38, -3.4028235e38], [np.pi, 1e-45, 16777217.0]], np.float32)
    hairstyle = Hairstyle(points, [0, 2])
    for name, options in [("a.obj", {}), ("a.ply", {"ascii": True})]:
        formats.write(tmp_path / name, hairstyle, **options)
        np.testing.assert_array_equal(formats.read(tmp_path / name).points, points)


def test_hair_writer_refuses_strands_beyond_u16_segments(tmp_path):
    line = np.linspace(0, 1, 65537, dtype=np.float32)
    long = Hairstyle.from_strands([np.stack([line, line, line], axis=1), np.eye(3)[:2]])
    target = tmp_path / "long.hair"
    target.write_bytes(b"previous content")
    with pytest.raises(FormatError, match="strand 0 has 65537 points; .hair stores at most 65536"):
        formats.write(target, long)
    assert target.read_bytes() == b"previous content"  # the failed write replaced nothing
    assert [p.name for p in tmp_path.iterdir()] == ["long.hair"]
    formats.write(tmp_path / "ok.hair", long.subset([1]))


def test_write_validates_the_hairstyle(tmp_path):
    bad = Hairstyle(np.array([[0, 0, 0], [np.nan, 0, 0]], np.float32), [0, 2])
    with pytest.raises(HairstyleError):
        formats.write(tmp_path / "bad.data", bad)
    assert not list(tmp_path.iterdir())


def test_ply_writer_layout_is_vertex_plus_edge(tmp_path):
    hairstyle = _hairstyle(extras=False)
    formats.write(tmp_path / "h.ply", hairstyle)
    data = (tmp_path / "h.ply").read_bytes()
    header, body = data.split(b"end_header\n", 1)
    assert re.findall(rb"element (\w+) (\d+)", header) == [
        (b"vertex", str(hairstyle.n_points).encode()),
        (b"edge", str(hairstyle.n_points - hairstyle.n_strands).encode())]
    assert b"format binary_little_endian 1.0" in header
    edges = np.frombuffer(body[12 * hairstyle.n_points:], "<i4").reshape(-1, 2)
    np.testing.assert_array_equal(edges[:, 1], edges[:, 0] + 1)
    assert len(body) == 12 * hairstyle.n_points + 8 * len(edges)


# ---------------------------------------------------------------------------------- fixtures
def test_fixtures_agree_point_for_point():
    reference = formats.read(FIXTURES / BANGS[0])
    assert (reference.n_strands, reference.n_points) == (100, 1165)
    assert (reference.counts.min(), reference.counts.max()) == (5, 21)
    for name in BANGS[1:]:
        other = formats.read(FIXTURES / name)
        np.testing.assert_array_equal(other.points, reference.points, err_msg=name)
        np.testing.assert_array_equal(other.offsets, reference.offsets, err_msg=name)
    curly = formats.read(FIXTURES / "Curly_100.ply")
    assert (curly.n_strands, curly.counts.min(), curly.counts.max()) == (100, 10, 47)


def test_hair_fixture_defaults_give_width():
    # Bangs_100.hair has segments + points only (flags 3); default thickness 1 applies.
    hairstyle = formats.read(FIXTURES / "Bangs_100.hair")
    np.testing.assert_array_equal(hairstyle.width, np.ones(100, np.float32))


def test_ply_edges_alone_give_the_same_strands(tmp_path):
    # Drop the strand element from the hapPLY fixture: strands then come from edge chains.
    data = (FIXTURES / "Bangs_100_ascii.ply").read_bytes()
    header, body = data.split(b"end_header\n", 1)
    lines = body.split(b"\n")
    header = header.replace(b"element strand 100\nproperty ushort nsegs\n", b"")
    edges_only = header + b"end_header\n" + b"\n".join(lines[:1165] + lines[1265:])
    hairstyle = formats.read(_write(tmp_path / "edges.ply", edges_only))
    reference = formats.read(FIXTURES / "Bangs_100.data")
    np.testing.assert_array_equal(hairstyle.points, reference.points)
    np.testing.assert_array_equal(hairstyle.offsets, reference.offsets)


# ---------------------------------------------------------------------------------- formats
def test_data_drops_single_point_strands(tmp_path):
    strands = [np.eye(3), np.zeros((1, 3)), np.zeros((0, 3)), np.eye(3)[:2] * 2]
    hairstyle = formats.read(_write(tmp_path / "roots.data", _data_file(strands)))
    assert hairstyle.dropped == 2
    assert hairstyle.counts.tolist() == [3, 2]
    np.testing.assert_array_equal(hairstyle.strand(1), np.eye(3)[:2] * 2)


def test_zero_length_strands_are_dropped_and_counted(tmp_path):
    # Root-only strands of USC-HairSalon-derived files: all points equal, as single-point ones.
    strands = [np.eye(3), np.ones((4, 3)), np.zeros((1, 3)), np.eye(3)[:2] * 2]
    hairstyle = formats.read(_write(tmp_path / "flat.data", _data_file(strands)))
    assert hairstyle.dropped == 2 and hairstyle.counts.tolist() == [3, 2]
    np.testing.assert_array_equal(hairstyle.strand(1), np.eye(3)[:2] * 2)
    obj = b"v 0 0 0\nv 1 0 0\nv 5 5 5\nl 1 2\nl 3 3\n"
    hairstyle = formats.read(_write(tmp_path / "flat.obj", obj))
    assert (hairstyle.n_strands, hairstyle.dropped) == (1, 1)
    error = _raises(_write(tmp_path / "none.data", _data_file([np.ones((4, 3)), np.zeros((1, 3))])))
    assert error.offset is None and error.reason == ("no strands of nonzero length (2 strands in "
                                                     "the file, 2 of them single-point or zero-length)")


def test_hair_with_all_five_arrays(tmp_path):
    hairstyle = _hairstyle(extras=False)
    p, n, counts = hairstyle.n_points, hairstyle.n_strands, hairstyle.counts
    thickness = np.repeat(np.arange(n, dtype=np.float32) + 1, counts)
    thickness[hairstyle.offsets[:-1] + 1] = 99  # only the root thickness becomes the width
    data = b"".join([
        _HAIR_HEADER.pack(b"HAIR", n, p, 31, 0, 1, 0, 1, 1, 1, b"all arrays"),
        (counts - 1).astype("<u2").tobytes(),
        hairstyle.points.astype("<f4").tobytes(),
        thickness.astype("<f4").tobytes(),
        np.full(p, 0.5, "<f4").tobytes(),
        np.full((p, 3), 0.25, "<f4").tobytes(),
    ])
    back = formats.read(_write(tmp_path / "all.hair", data))
    np.testing.assert_array_equal(back.points, hairstyle.points)
    np.testing.assert_array_equal(back.offsets, hairstyle.offsets)
    np.testing.assert_array_equal(back.width, np.arange(n, dtype=np.float32) + 1)
    error = _raises(_write(tmp_path / "short.hair", data[:-12]))
    assert error.offset == 4 and "need" in error.reason


def test_hair_with_defaults_only(tmp_path):
    points = np.arange(2 * 4 * 3, dtype=np.float32).reshape(-1, 3)  # 2 strands of 3 segments
    data = _HAIR_HEADER.pack(b"HAIR", 2, 8, 2, 3, 0.02, 0, 1, 1, 1, b"") + points.tobytes()
    back = formats.read(_write(tmp_path / "defaults.hair", data))
    assert back.counts.tolist() == [4, 4]
    np.testing.assert_array_equal(back.points, points)
    np.testing.assert_array_equal(back.width, np.full(2, 0.02, np.float32))
    bad = _HAIR_HEADER.pack(b"HAIR", 2, 8, 2, 2, 0.02, 0, 1, 1, 1, b"") + points.tobytes()
    error = _raises(_write(tmp_path / "mismatch.hair", bad))
    assert error.offset == 16 and "2 default segments hold 6 points" in error.reason
    huge = _HAIR_HEADER.pack(b"HAIR", 2**32 - 1, 8, 2, 0, 0.02, 0, 1, 1, 1, b"") + points.tobytes()
    tracemalloc.start()
    try:
        assert _raises(_write(tmp_path / "huge.hair", huge)).offset == 16
        assert tracemalloc.get_traced_memory()[1] < 1 << 20
    finally:
        tracemalloc.stop()
    no_points = _HAIR_HEADER.pack(b"HAIR", 2, 8, 1, 3, 0.02, 0, 1, 1, 1, b"") + bytes(4)
    assert "no points array" in _raises(_write(tmp_path / "np.hair", no_points)).reason


def test_obj_pairs_chains_and_negative_indices(tmp_path):
    vertices = "".join(f"v {i} {i * i} 0\n" for i in range(7))
    expected = [[0, 1, 2, 3], [4, 5, 6]]
    files = {
        "chains.obj": vertices + "l 1 2 3 4\nl 5 6 7\n",
        "pairs.obj": vertices + "l 1 2\nl 2 3\nl 3 4\nl 5 6\nl 6 7\n",
        "mixed.obj": vertices + "l 1 2 3\nl 3 4\nl 5/1 6/2\nl 6 7\n",
        "negative.obj": vertices + "l -7 -6 -5 -4\nl -3 -2\nl -2 -1\n",
        # Negative indices count back from the vertices defined so far, per the OBJ spec.
        "interleaved.obj": "v 0 0 0\nv 1 1 0\nl -2 -1\nv 2 4 0\nl -2 -1\nv 3 9 0\nl 3 4\n"
                           "v 4 16 0\nv 5 25 0\nv 6 36 0\nl -3 -2 -1\n",
        # Faces, normals, comments and groups are ignored; forward references are allowed.
        "noise.obj": "# hair\nmtllib a.mtl\no hair\nl 1 2 3 4\n" + vertices +
                     "vn 0 1 0\nf 1 2 3\nusemtl m\ng g\nl 5 6 7\n",
    }
    for name, text in files.items():
        hairstyle = formats.read(_write(tmp_path / name, text.encode()))
        points = np.array([[i, i * i, 0] for i in range(7)], np.float32)
        assert [s.tolist() for s in hairstyle.strands()] == \
            [points[e].tolist() for e in expected], name


def _vertex_only_ply(points: np.ndarray, encoding: str = "binary_little_endian") -> bytes:
    header = (f"ply\nformat {encoding} 1.0\nelement vertex {len(points)}\n"
              "property float x\nproperty float y\nproperty float z\nend_header\n").encode()
    if encoding == "ascii":
        return header + "".join("%.9g %.9g %.9g\n" % tuple(p) for p in points.tolist()).encode()
    return header + points.astype("<f4" if "little" in encoding else ">f4").tobytes()


def test_haar_vertex_only_ply(tmp_path):
    dense = np.cumsum(np.random.default_rng(1).random((3, 100, 3)), axis=1).astype(np.float32)
    for encoding in ("binary_little_endian", "binary_big_endian", "ascii"):
        path = _write(tmp_path / f"haar_{encoding}.ply", _vertex_only_ply(dense.reshape(-1, 3),
                                                                          encoding))
        hairstyle = formats.read(path)
        np.testing.assert_array_equal(hairstyle.dense(), dense)
        assert formats.read(path, points_per_strand=50).counts.tolist() == [50] * 6
        assert "cannot hold strands of 7" in _raises(path, points_per_strand=7).reason
    odd = _write(tmp_path / "odd.ply", _vertex_only_ply(dense.reshape(-1, 3)[:150]))
    assert "pass points_per_strand" in _raises(odd).reason
    assert formats.read(odd, points_per_strand=75).n_strands == 2


def test_ply_skips_list_elements_it_does_not_need(tmp_path):
    ascii_ply = (b"ply\nformat ascii 1.0\ncomment a face we do not need\nelement vertex 3\n"
                 b"property float x\nproperty float y\nproperty float z\n"
                 b"element face 1\nproperty list uchar int vertex_indices\n"
                 b"element edge 2\nproperty int vertex1\nproperty int vertex2\nend_header\n"
                 b"0 0 0\n1 0 0\n1 1 0\n3 0 1 2\n0 1\n1 2\n")
    assert formats.read(_write(tmp_path / "face.ply", ascii_ply)).counts.tolist() == [3]
    binary = (b"ply\nformat binary_little_endian 1.0\nelement vertex 2\n"
              b"property float x\nproperty float y\nproperty float z\n"
              b"element edge 1\nproperty int vertex1\nproperty int vertex2\n"
              b"element face 1\nproperty list uchar int vertex_indices\nend_header\n"
              + np.eye(3, dtype="<f4")[:2].tobytes() + np.array([0, 1], "<i4").tobytes()
              + b"\x03" + bytes(12))
    assert formats.read(_write(tmp_path / "tail.ply", binary)).counts.tolist() == [2]
    before = binary.replace(b"element edge 1\nproperty int vertex1\nproperty int vertex2\n", b"")
    before = before.replace(b"end_header\n", b"element edge 1\nproperty int vertex1\n"
                            b"property int vertex2\nend_header\n")
    error = _raises(_write(tmp_path / "list_first.ply", before))
    assert "list properties ['vertex_indices']" in error.reason


def test_tfx_small_file(tmp_path):
    n, k = 3, 4
    xyz = np.cumsum(np.random.default_rng(2).random((n * k, 3)), axis=0).astype(np.float32)
    positions = np.concatenate([xyz, np.ones((n * k, 1), np.float32)], axis=1)
    uv_at = 160 + positions.nbytes
    header = struct.pack("<f7I32I", 4.0, n, k, 160, uv_at, 0, 0, 0, *[0] * 32)
    data = header + positions.astype("<f4").tobytes() + np.zeros((n, 2), "<f4").tobytes()
    hairstyle = formats.read(_write(tmp_path / "small.tfx", data))
    assert hairstyle.counts.tolist() == [k] * n
    np.testing.assert_array_equal(hairstyle.points, xyz)
    old = struct.pack("<f7I32I", 3.0, n, k, 160, 0, 0, 0, 0, *[0] * 32) + data[160:]
    assert "not a TressFX 4.x file" in _raises(_write(tmp_path / "v3.tfx", old)).reason
    bad = bytearray(data)
    bad[160 + 16 * 5 + 8:160 + 16 * 5 + 12] = struct.pack("<f", np.inf)
    error = _raises(_write(tmp_path / "inf.tfx", bytes(bad)))
    assert error.offset == 160 + 16 * 5 + 8 and "axis z" in error.reason


# ---------------------------------------------------------------------------------- malformed
def _absurd_files() -> dict[str, bytes]:
    """20-byte-ish files whose headers claim 2^31 strands (or rows)."""
    ply_header = (b"ply\nformat %s 1.0\nelement vertex 2147483648\nproperty float x\n"
                  b"property float y\nproperty float z\nend_header\n")
    return {
        "a.data": struct.pack("<i", 2**31 - 1) + bytes(16),
        "a.bin": struct.pack("<i", 2**31 - 1) + bytes(16),
        "b.data": struct.pack("<ii", 1, 2**31 - 1) + bytes(12),
        "b.bin": struct.pack("<ii", 1, 2**31 - 1) + bytes(12),
        "a.hair": _HAIR_HEADER.pack(b"HAIR", 2**31, 2**31, 3, 0, 1, 0, 1, 1, 1, b"") + bytes(20),
        "b.hair": _HAIR_HEADER.pack(b"HAIR", 2**32 - 1, 2**32 - 1, 31, 0, 1, 0, 1, 1, 1, b""),
        "a.tfx": struct.pack("<f7I32I", 4.0, 2**31, 64, 160, 0, 0, 0, 0, *[0] * 32) + bytes(20),
        "a.ply": ply_header % b"binary_little_endian" + bytes(20),
        "b.ply": ply_header % b"ascii" + b"0 0 0\n1 1 1\n",
    }


@pytest.mark.parametrize("name", list(_absurd_files()))
def test_absurd_counts_fail_before_allocating(tmp_path, name):
    path = _write(tmp_path / name, _absurd_files()[name])
    tracemalloc.start()
    try:
        error = _raises(path)
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert peak < 1 << 20, f"{name}: {peak} bytes allocated"
    assert error.offset is not None and re.search(r"need|declare", error.reason)


@pytest.mark.parametrize("suffix", [s for s in formats.READ_FORMATS if not s.startswith(".usd")])
def test_empty_files(tmp_path, suffix):  # USD, read by usd-core, has no offsets: test_usd.py
    error = _raises(_write(tmp_path / f"empty{suffix}", b""))
    assert error.offset is not None
    name = re.escape(str(tmp_path / f"empty{suffix}"))
    assert re.match(name + r": (byte|line) \d+: ", str(error))


def test_wrong_magic(tmp_path):
    hair = (FIXTURES / "Bangs_100.hair").read_bytes()
    assert _raises(_write(tmp_path / "x.hair", b"HAIX" + hair[4:])).reason.startswith("magic")
    ply = (FIXTURES / "Bangs_100_binary.ply").read_bytes()
    assert _raises(_write(tmp_path / "x.ply", b"plx" + ply[3:])).offset == 0
    assert _raises(_write(tmp_path / "y.ply", b"plyx" + ply[3:])).reason.startswith("first line")
    assert "zip" in _raises(_write(tmp_path / "x.npz", hair)).reason
    assert "TressFX" in _raises(_write(tmp_path / "x.tfx", hair + bytes(100))).reason


def test_npz_garbage(tmp_path):
    formats.write(tmp_path / "good.npz", _hairstyle())
    good = (tmp_path / "good.npz").read_bytes()
    error = _raises(_write(tmp_path / "cut.npz", good[: len(good) // 2]))
    assert error.offset == 0
    np.savez(tmp_path / "missing.npz", points=np.zeros((2, 3), np.float32))
    assert "no 'offsets' array" in _raises(tmp_path / "missing.npz").reason
    np.savez(tmp_path / "extra.npz", points=np.eye(3), offsets=[0, 3], colour=np.zeros(3))
    assert "unexpected entry 'colour.npy'" in _raises(tmp_path / "extra.npz").reason
    np.savez(tmp_path / "shape.npz", points=np.eye(3), offsets=[0, 3], width=np.ones(2))
    assert "Expected width of shape (1,)" in _raises(tmp_path / "shape.npz").reason
    np.savez(tmp_path / "dtype.npz", points=np.eye(3), offsets=np.array([0.0, 3.0]))
    assert "offsets has dtype float64" in _raises(tmp_path / "dtype.npz").reason
    np.savez_compressed(tmp_path / "deflated.npz", points=np.eye(3), offsets=[0, 3])
    assert "compressed" in _raises(tmp_path / "deflated.npz").reason
    # An entry whose .npy header declares far more data than it holds.
    npy = io.BytesIO()
    np.lib.format.write_array_header_1_0(npy, {"descr": "<f4", "fortran_order": False,
                                               "shape": (10**9, 3)})
    with zipfile.ZipFile(tmp_path / "huge.npz", "w") as archive:
        archive.writestr("points.npy", npy.getvalue() + bytes(36))
    tracemalloc.start()
    try:
        error = _raises(tmp_path / "huge.npz")
        assert tracemalloc.get_traced_memory()[1] < 1 << 20
    finally:
        tracemalloc.stop()
    assert "declares shape (1000000000, 3) of 12000000000 bytes" in error.reason


@pytest.mark.parametrize("name", BINARY_FIXTURES)
def test_truncated_binary_files_always_fail(tmp_path, name):
    data = (FIXTURES / name).read_bytes()
    cuts = sorted(set(range(0, 300)) | set(range(300, len(data), 97)) | {len(data) - 1})
    for cut in cuts:
        error = _raises(_write(tmp_path / name, data[:cut]))
        assert re.search(r": (byte|line) \d+: ", str(error)), (cut, str(error))


@pytest.mark.parametrize("name", ["Bangs_100_ascii.ply"])
def test_truncated_text_files_fail_or_read_a_prefix(tmp_path, name):
    # Cutting a text file inside its last, unused rows can leave a readable file.
    data = (FIXTURES / name).read_bytes()
    for cut in sorted(set(range(0, 400, 3)) | set(range(400, len(data), 211))):
        try:
            formats.read(_write(tmp_path / name, data[:cut])).validate()
        except FormatError as error:
            assert str(tmp_path / name) in str(error)


def test_nonfinite_coordinates_report_the_first_bad_value(tmp_path):
    data = bytearray((FIXTURES / "Bangs_100.data").read_bytes())
    struct.pack_into("<f", data, 4 + 4 + 12 * 3 + 4, np.nan)  # strand 0, point 3, y
    error = _raises(_write(tmp_path / "nan.data", bytes(data)))
    assert error.offset == 4 + 4 + 12 * 3 + 4 and "axis y" in error.reason

    data = bytearray((FIXTURES / "Bangs_100.bin").read_bytes())
    k0 = struct.unpack_from("<i", data, 4)[0]
    at = 4 + 4 + 28 * k0 + 4 + 28 * 2  # strand 1, point 2, x
    struct.pack_into("<f", data, at, -np.inf)
    assert _raises(_write(tmp_path / "inf.bin", bytes(data))).offset == at

    data = bytearray((FIXTURES / "Bangs_100.hair").read_bytes())
    at = 128 + 2 * 100 + 12 * 40 + 8
    struct.pack_into("<f", data, at, np.nan)
    assert _raises(_write(tmp_path / "nan.hair", bytes(data))).offset == at

    data = bytearray((FIXTURES / "Bangs_100_binary.ply").read_bytes())
    body = data.index(b"end_header\n") + len(b"end_header\n")
    at = body + 15 * 7 + 4  # vertex 7 of 15-byte rows (xyz + rgb), y
    struct.pack_into("<f", data, at, np.nan)
    error = _raises(_write(tmp_path / "nan.ply", bytes(data)))
    assert error.offset == at and "vertex 7" in error.reason

    text = (FIXTURES / "Bangs_100_ascii.ply").read_text().split("\n")
    row = text.index("end_header") + 1 + 7
    text[row] = "nan " + text[row].split(" ", 1)[1]
    error = _raises(_write(tmp_path / "nan_ascii.ply", "\n".join(text).encode()))
    assert (error.offset, error.unit) == (row + 1, "line")


def test_fuzzed_fixtures_parse_or_raise_format_error(tmp_path):
    """Random byte flips: a valid Hairstyle or a FormatError, never another exception."""
    formats.write(tmp_path / "w.npz", _hairstyle())
    formats.write(tmp_path / "w.obj", _hairstyle())
    sources = sorted(FIXTURES.glob("*.*"))
    sources = [p for p in sources if p.suffix in formats.READ_FORMATS]
    sources += [tmp_path / "w.npz", tmp_path / "w.obj"]
    rng = np.random.default_rng(2024)
    outcomes = {"read": 0, "FormatError": 0}
    for i in range(200):
        source = sources[i % len(sources)]
        data = bytearray(source.read_bytes())
        for _ in range(rng.integers(1, 6)):
            # Half the flips land in the first 256 bytes, where headers and counts live.
            at = rng.integers(min(256, len(data)) if rng.random() < 0.5 else len(data))
            data[at] ^= 1 << rng.integers(8)
        path = _write(tmp_path / f"fuzz{source.suffix}", bytes(data))
        try:
            formats.read(path).validate()
            outcomes["read"] += 1
        except FormatError as error:
            assert str(path) in str(error)
            outcomes["FormatError"] += 1
    assert outcomes["read"] and outcomes["FormatError"]


def test_ply_float_index_columns_with_nan_are_format_errors(tmp_path):
    header = ("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
              "property float z\nelement edge 2\nproperty float vertex1\nproperty float vertex2\n"
              "end_header\n")
    path = tmp_path / "nan.ply"
    path.write_text(header + "0 0 0\n1 0 0\n2 0 0\n0 1\nnan 2\n")
    with pytest.raises(FormatError, match="edge 1: vertex1 nan but there are 3 vertices"):
        formats.read(path)
    strand = ("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
              "property float z\nelement strand 2\nproperty float nsegs\nend_header\n"
              "0 0 0\n1 0 0\n2 0 0\n1\nnan\n")
    path.write_text(strand)
    with pytest.raises(FormatError, match="strand 1: nsegs nan is not a count"):
        formats.read(path)


def test_hair_keeps_one_width_in_its_header_and_gives_hair_a_real_width(tmp_path):
    """A .hair read without a thickness array gives every strand the header's width; saved
    again it must not grow a per-point array. A hairstyle without widths gets a real hair's."""
    plain = _hairstyle(extras=False)
    formats.write(tmp_path / "a.hair", plain)
    header = 128  # cyHair's header
    assert (tmp_path / "a.hair").stat().st_size == header + 2 * plain.n_strands + 12 * plain.n_points
    once = formats.read(tmp_path / "a.hair")
    np.testing.assert_array_equal(once.width, np.full(plain.n_strands, np.float32(DEFAULT_WIDTH)))
    formats.write(tmp_path / "b.hair", once)
    assert (tmp_path / "b.hair").read_bytes() == (tmp_path / "a.hair").read_bytes()
    varied = _hairstyle()
    formats.write(tmp_path / "c.hair", varied)
    np.testing.assert_array_equal(formats.read(tmp_path / "c.hair").width, varied.width)
