"""Every file Tress writes for artists, opened in Blender itself (bpy 4.5 from PyPI, headless, on
the CPU, in its own venv and process: tests/interop/blender_checks.py), and Blender's own USD
read back by Tress. The groom is laid out as `tress generate` lays out a .usda: 2,000 dense
strands, then 64 guides (low-pass curves at their roots), root uv on every strand."""
import json
import os
import subprocess
from pathlib import Path

import numpy as np
import pytest

from tress import formats
from tress.cli import main
from tress.core.spectral import decompose
from tress.formats.alembic import blender_python
from tress.runtime.generate import dense_and_guides
from tress.core.hairstyle import DEFAULT_WIDTH
from tress.core.spectral import decompose
from tress.synth import groom

CHECKS = Path(__file__).resolve().parents[1] / "interop" / "blender_checks.py"
TOLERANCE = 1e-6  # metres, the round-trip target
N, G = 2000, 64


def _blender() -> str:
    try:
        return blender_python()
    except RuntimeError as exc:
        if os.environ.get("TRESS_REQUIRE_BLENDER"):
            raise
        pytest.skip(str(exc))


def _z_up(points: np.ndarray) -> np.ndarray:
    """Tress's +Y up points as Blender holds them after importing a Y-up stage (Z up)."""
    return np.stack([points[:, 0], -points[:, 2], points[:, 1]], 1)


def test_alembic_without_blender_says_what_to_do_and_writes_nothing(tmp_path, monkeypatch, capsys):
    monkeypatch.setenv("TRESS_BLENDER_PYTHON", str(tmp_path / "no-python"))
    formats.write(tmp_path / "h.hair", groom("buzz", 0, n_strands=10))
    assert main(["convert", str(tmp_path / "h.hair"), str(tmp_path / "h.abc")]) == 1
    assert "TRESS_BLENDER_PYTHON=" in capsys.readouterr().err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["h.hair"]


@pytest.fixture(scope="module")
def blender(tmp_path_factory):
    """(workdir, the groom written, Blender's report)."""
    python = _blender()
    work = tmp_path_factory.mktemp("blender")
    dense = groom("curly", 3, n_strands=N)
    spectrum = decompose(dense.subset(np.arange(G) * (N // G)))
    hair = dense_and_guides(dense.dense(), dense.root_uv, (spectrum.root, spectrum.low, spectrum.root_uv))
    for ext in (".usda", ".ply", ".obj", ".hair"):
        formats.write(work / f"groom{ext}", hair)
    # `tress convert` to Alembic, from a file without guides and from the groom with them
    assert main(["convert", str(work / "groom.hair"), str(work / "plain.abc")]) == 0
    assert main(["convert", str(work / "groom.usda"), str(work / "groom.abc")]) == 0
    done = subprocess.run([python, str(CHECKS), str(work)], capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr[-3000:]
    return work, hair, json.loads((work / "report.json").read_text())


def _objects(report: dict, label: str) -> dict:
    assert report[label]["imported"], label
    return {o["name"]: o for o in report[label]["objects"]}


def test_usd_imports_as_hair_curves_with_guides_apart(blender):
    work, hair, report = blender
    objects = _objects(report, "groom.usda")
    assert set(objects) == {"Strands", "Guides"}
    for name, flag in (("Strands", 0), ("Guides", 1)):
        part = hair.subset(np.flatnonzero(hair.guide == flag))
        got = objects[name]
        assert got["type"] == "CURVES"
        assert (got["curves"], got["points"]) == (part.n_strands, part.n_points)
        assert got["groom_guide"] == [flag]
        assert {"groom_id", "groom_root_uv"} <= set(got["attributes"])
        # under an Empty "Groom" turned +90 degrees about X (the Y-up stage in Z-up Blender), widths
        # as the radius, half of them (docs/interop.md, Blender step 1)
        assert got["parent"]["name"] == "Groom" and got["parent"]["type"] == "EMPTY"
        np.testing.assert_allclose(got["parent"]["rotation"], [np.pi / 2, 0, 0], atol=1e-6)
        assert got["attributes"]["radius"] == "POINT"
        assert got["root_radius"] == pytest.approx(DEFAULT_WIDTH / 2, rel=1e-6)
        np.testing.assert_allclose(np.load(work / f"groom.usda.{name}.npy"), _z_up(part.points), atol=TOLERANCE)
    assert objects["Strands"]["attributes"]["groom_closest_guides"] == "CURVE"
    assert objects["Strands"]["attributes"]["groom_guide_weights"] == "CURVE"


def test_round_trip_through_blender_keeps_strands_and_points(blender):
    """Tress -> USD -> Blender -> USD -> Tress."""
    work, hair, report = blender
    assert report["blender.usda"]
    back = formats.read(work / "blender.usda")
    assert back.n_strands == hair.n_strands
    np.testing.assert_array_equal(back.counts, hair.counts)
    assert np.abs(back.points - hair.points).max() <= TOLERANCE
    np.testing.assert_array_equal(back.guide, hair.guide)
    np.testing.assert_array_equal(back.root_uv, hair.root_uv)
    np.testing.assert_allclose(back.width, np.float32(1e-4), rtol=1e-6)


def test_a_curves_object_made_in_blender_reads_in_tress(blender):
    work, _, report = blender
    assert report["native.usda"]["exported"]
    back = formats.read(work / "native.usda")
    assert back.counts.tolist() == report["native.usda"]["counts"]
    world = np.load(work / "native.Native.npy")
    np.testing.assert_allclose(back.points, np.stack([world[:, 0], world[:, 2], -world[:, 1]], 1), atol=TOLERANCE)


@pytest.mark.parametrize("label", ["groom.ply", "groom.obj"])
def test_ply_and_obj_import_as_edge_meshes(blender, label):
    work, hair, report = blender
    (mesh,) = _objects(report, label).values()
    assert mesh["type"] == "MESH"
    assert (mesh["vertices"], mesh["edges"], mesh["faces"]) == (hair.n_points, hair.n_points - hair.n_strands, 0)


def test_alembic_from_tress_convert_imports_with_its_curves(blender):
    work, hair, report = blender
    (plain,) = _objects(report, "plain.abc").values()
    assert (plain["type"], plain["curves"], plain["points"]) == ("CURVES", hair.n_strands, hair.n_points)
    assert np.abs(np.load(work / f"plain.abc.{plain['name']}.npy") - _z_up(hair.points)).max() <= TOLERANCE
    objects = _objects(report, "groom.abc")
    assert {k: (v["curves"], v["points"]) for k, v in objects.items()} == {
        "Strands": (N, N * 100), "Guides": (G, G * 100)}
