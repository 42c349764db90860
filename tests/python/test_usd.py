"""USD grooms against Pixar's usd-core: what Tress writes opens, validates and holds the groom;
what Tress reads (.usda, .usdc, .usdz, other tools' stages) comes back as the hairstyle."""
import json

import numpy as np
import pytest
from pxr import Gf, Sdf, Usd, UsdGeom, UsdUtils, UsdValidation

from tress import formats
from tress.cli import main
from tress.core.closest_guides import closest_guides
from tress.core.hairstyle import DEFAULT_WIDTH, Hairstyle
from tress.formats.usda import TIP_WIDTH


def _groom(n: int = 40, guides: int = 6, seed: int = 0) -> Hairstyle:
    """n strands of 3..12 points with root uv, widths and `guides` of them flagged, interleaved."""
    rng = np.random.default_rng(seed)
    counts = rng.integers(3, 13, n)
    points = np.cumsum(rng.normal(0, 0.01, (counts.sum(), 3)), axis=0).astype(np.float32)
    return Hairstyle.from_counts(points, counts, drop_empty=False, root_uv=rng.random((n, 2)),
                                 guide=np.isin(np.arange(n), rng.choice(n, guides, replace=False)),
                                 width=rng.uniform(4e-5, 1e-4, n))


def validation_errors(stage) -> list[str]:
    """usdchecker's checks (usd-core's UsdValidation validators, all of them) on a stage."""
    registry = UsdValidation.ValidationRegistry()
    context = UsdValidation.ValidationContext(registry.GetOrLoadAllValidators())
    return [f"{e.GetName()}: {e.GetMessage()}" for e in context.Validate(stage)]


def primvar_size_errors(curves) -> list[str]:
    """Primvars and widths whose element count does not fit their interpolation."""
    sizes = {"constant": 1, "uniform": len(curves.GetCurveVertexCountsAttr().Get()),
             "vertex": len(curves.GetPointsAttr().Get())}
    values = [(p.GetName(), p.Get(), p.GetInterpolation()) for p in UsdGeom.PrimvarsAPI(curves).GetPrimvarsWithValues()]
    values.append(("widths", curves.GetWidthsAttr().Get(), curves.GetWidthsInterpolation()))
    return [f"{name}: {len(v)} values for {how}" for name, v, how in values if len(v) != sizes[how]]


def primvar(curves, name: str):
    return UsdGeom.PrimvarsAPI(curves).GetPrimvar(name)


def test_written_groom_opens_validates_and_holds_dense_and_guides(tmp_path):
    hair = _groom()
    formats.write(tmp_path / "groom.usda", hair)
    stage = Usd.Stage.Open(str(tmp_path / "groom.usda"))
    assert validation_errors(stage) == []
    assert UsdGeom.GetStageUpAxis(stage) == "Y" and UsdGeom.GetStageMetersPerUnit(stage) == 1
    groom = stage.GetDefaultPrim()
    assert groom.GetPath() == "/Groom" and groom.GetTypeName() == "Xform"
    assert list(groom.GetMetadata("apiSchemas").GetAddedOrExplicitItems()) == ["GroomAPI"]
    assert [(c.GetName(), c.GetTypeName()) for c in groom.GetChildren()] == [
        ("Strands", "BasisCurves"), ("Guides", "BasisCurves")]
    strands, guides = (UsdGeom.BasisCurves(c) for c in groom.GetChildren())
    is_guide = hair.guide
    for curves, flag in ((strands, 0), (guides, 1)):
        assert primvar_size_errors(curves) == []
        assert curves.GetTypeAttr().Get() == "linear" and curves.GetWrapAttr().Get() == "nonperiodic"
        ids = np.array(primvar(curves, "groom_id").Get())
        np.testing.assert_array_equal(ids, np.flatnonzero(is_guide == flag))
        part = hair.subset(ids)
        assert list(curves.GetCurveVertexCountsAttr().Get()) == part.counts.tolist()
        np.testing.assert_array_equal(np.array(curves.GetPointsAttr().Get()), part.points)
        assert set(primvar(curves, "groom_guide").Get()) == {flag}
        np.testing.assert_array_equal(np.array(primvar(curves, "groom_root_uv").Get()), part.root_uv)
        extent = curves.ComputeExtent(curves.GetPointsAttr().Get(), curves.GetWidthsAttr().Get())
        lo, hi = part.points.min(0), part.points.max(0)
        np.testing.assert_array_equal(np.array(curves.GetExtentAttr().Get()), [lo, hi])
        assert np.all(np.array(extent[0]) <= lo) and np.all(np.array(extent[1]) >= hi)
        widths = np.array(curves.GetWidthsAttr().Get())
        assert curves.GetWidthsInterpolation() == "vertex"
        starts = np.concatenate([[0], np.cumsum(part.counts)[:-1]])
        np.testing.assert_array_equal(widths[starts], part.width)  # the root: the strand's width
        np.testing.assert_allclose(widths[starts + part.counts - 1], part.width * TIP_WIDTH, rtol=1e-6)
        assert np.all(np.diff(widths)[np.diff(np.repeat(ids, part.counts)) == 0] < 0)  # tapering
    near = closest_guides(hair)
    closest = np.array(primvar(strands, "groom_closest_guides").Get())
    weights = np.array(primvar(strands, "groom_guide_weights").Get())
    for name in ("groom_closest_guides", "groom_guide_weights"):
        declared = primvar(strands, name)
        assert declared.GetTypeName() == Sdf.ValueTypeNames.Float3Array and declared.GetInterpolation() == "uniform"
        assert not primvar(guides, name)
    np.testing.assert_array_equal(closest, near.guides)
    assert set(closest.ravel()) <= set(primvar(guides, "groom_id").Get())  # refer to the guides' ids
    np.testing.assert_allclose(weights.sum(1), 1, rtol=1e-6)
    np.testing.assert_array_equal(weights, near.weights)


def test_without_guides_one_curves_prim_and_no_guide_attributes(tmp_path):
    plain = Hairstyle(_groom().points, _groom().offsets)
    formats.write(tmp_path / "plain.usda", plain)
    stage = Usd.Stage.Open(str(tmp_path / "plain.usda"))
    assert validation_errors(stage) == []
    (child,) = stage.GetDefaultPrim().GetChildren()
    curves = UsdGeom.BasisCurves(child)
    assert [p.GetPrimvarName() for p in UsdGeom.PrimvarsAPI(child).GetPrimvarsWithValues()] == ["groom_id"]
    widths = np.array(curves.GetWidthsAttr().Get())
    assert widths[0] == np.float32(DEFAULT_WIDTH)


def test_guides_alone_are_one_guides_prim(tmp_path):
    hair = _groom()
    guides = hair.subset(np.flatnonzero(hair.guide))
    formats.write(tmp_path / "guides.usda", guides)
    stage = Usd.Stage.Open(str(tmp_path / "guides.usda"))
    assert [c.GetName() for c in stage.GetDefaultPrim().GetChildren()] == ["Guides"]
    assert validation_errors(stage) == []


@pytest.mark.parametrize("ext", [".usda", ".usdc", ".usdz"])
def test_reads_back_every_usd_encoding(tmp_path, ext):
    hair = _groom()
    formats.write(tmp_path / "groom.usda", hair)
    if ext == ".usdc":
        Usd.Stage.Open(str(tmp_path / "groom.usda")).Export(str(tmp_path / "groom.usdc"))
    elif ext == ".usdz":
        assert UsdUtils.CreateNewUsdzPackage(Sdf.AssetPath(str(tmp_path / "groom.usda")),
                                             str(tmp_path / "groom.usdz"))
    back = formats.read(tmp_path / f"groom{ext}")
    np.testing.assert_array_equal(back.points, hair.points)  # groom_id restores the order
    np.testing.assert_array_equal(back.offsets, hair.offsets)
    np.testing.assert_array_equal(back.guide, hair.guide)
    np.testing.assert_array_equal(back.root_uv, hair.root_uv)
    np.testing.assert_array_equal(back.width, hair.width)


def test_reads_another_tools_stage_in_metres_and_y_up(tmp_path):
    """A Z-up centimetre stage (Blender's up axis, Maya's unit) with a transformed prim and
    constant widths, authored through usd-core: points come back in metres, +Y up."""
    stage = Usd.Stage.CreateNew(str(tmp_path / "other.usda"))
    UsdGeom.SetStageUpAxis(stage, UsdGeom.Tokens.z)
    UsdGeom.SetStageMetersPerUnit(stage, 0.01)
    xform = UsdGeom.Xform.Define(stage, "/Head")
    xform.AddTranslateOp().Set(Gf.Vec3d(10, 20, 30))
    curves = UsdGeom.NurbsCurves.Define(stage, "/Head/Hair")
    curves.CreateCurveVertexCountsAttr([3, 2])
    points = np.array([[0, 0, 0], [0, 0, 5], [1, 0, 9], [4, 4, 0], [4, 4, 8]], np.float32)
    curves.CreatePointsAttr(points.tolist())
    curves.CreateWidthsAttr([0.01])
    curves.SetWidthsInterpolation("constant")
    stage.Save()
    back = formats.read(tmp_path / "other.usda")
    world = (points + [10, 20, 30]) * 0.01
    np.testing.assert_allclose(back.points, np.stack([world[:, 0], world[:, 2], -world[:, 1]], 1), atol=1e-7)
    assert back.counts.tolist() == [3, 2] and back.guide is None and back.root_uv is None
    np.testing.assert_allclose(back.width, [1e-4, 1e-4])


def test_a_stage_without_curves_and_a_broken_file_are_format_errors(tmp_path):
    stage = Usd.Stage.CreateNew(str(tmp_path / "cube.usda"))
    UsdGeom.Cube.Define(stage, "/Cube")
    stage.Save()
    with pytest.raises(formats.FormatError, match=r"cube.usda: no curves in the stage \(no "
                       r"BasisCurves, NurbsCurves or HermiteCurves prim; it holds Cube\)"):
        formats.read(tmp_path / "cube.usda")
    (tmp_path / "broken.usda").write_text("#usda 1.0\ndef BasisCurves \"A\" {\n  int[] curveVertexCounts = [2\n")
    with pytest.raises(formats.FormatError, match="broken.usda: usd-core cannot open it"):
        formats.read(tmp_path / "broken.usda")
    (tmp_path / "short.usda").write_text('#usda 1.0\ndef BasisCurves "A" {\n  int[] curveVertexCounts = [3]\n'
                                         "  point3f[] points = [(0, 0, 0), (0, 1, 0)]\n}\n")
    with pytest.raises(formats.FormatError, match="/A: curveVertexCounts sum to 3 but there are 2 points"):
        formats.read(tmp_path / "short.usda")
    with pytest.raises(OSError):
        formats.read(tmp_path / "missing.usdc")
    for ext in (".usda", ".usdc", ".usdz"):
        (tmp_path / f"empty{ext}").write_bytes(b"")
        with pytest.raises(formats.FormatError, match=f"empty\\{ext}: "):
            formats.read(tmp_path / f"empty{ext}")


def test_cli_inspect_convert_and_guides_take_usd(tmp_path, capsys):
    hair = _groom()
    formats.write(tmp_path / "groom.usda", hair)
    assert main(["inspect", "--json", str(tmp_path / "groom.usda")]) == 0
    assert json.loads(capsys.readouterr().out)["n_strands"] == hair.n_strands
    assert main(["convert", str(tmp_path / "groom.usda"), str(tmp_path / "groom.hair")]) == 0
    np.testing.assert_array_equal(formats.read(tmp_path / "groom.hair").points, hair.points)
    assert main(["guides", str(tmp_path / "groom.usda"), str(tmp_path / "g.usda"), "-k", "4"]) == 0
    assert formats.read(tmp_path / "g.usda").n_strands == 4
    stage = Usd.Stage.CreateNew(str(tmp_path / "empty.usda"))
    stage.Save()
    capsys.readouterr()
    assert main(["convert", str(tmp_path / "empty.usda"), str(tmp_path / "x.hair")]) == 1
    assert "empty.usda: no curves in the stage" in capsys.readouterr().err
    assert not (tmp_path / "x.hair").exists()


def test_generate_writes_a_usda_with_its_guides_and_the_blends_closest_guides(tiny_package, tmp_path):
    """`tress generate --out x.usda` carries its guides, as the page's save does, and each strand's
    closest guides are the three the densifier's blend weighted most (not the uv rule)."""
    from tress.runtime.generate import Recipe, generate
    from tress.runtime.package import ModelPackage

    out = tmp_path / "gen.usda"
    assert main(["generate", "--models", str(tiny_package), "--seed", "5", "--strands", "300",
                 "--guides", "24", "--out", str(out)]) == 0
    gen = generate(ModelPackage(tiny_package), Recipe(seed=5, strands=300, guides=24))
    stage = Usd.Stage.Open(str(out))
    assert validation_errors(stage) == []
    strands, guides = (UsdGeom.BasisCurves(stage.GetPrimAtPath(f"/Groom/{name}")) for name in ("Strands", "Guides"))
    assert len(strands.GetCurveVertexCountsAttr().Get()) == 300
    assert list(primvar(guides, "groom_id").Get()) == list(range(300, 324))
    closest = np.array(primvar(strands, "groom_closest_guides").Get())
    weights = np.array(primvar(strands, "groom_guide_weights").Get())
    expected = gen.closest_guides()
    np.testing.assert_array_equal(closest, expected.guides)
    np.testing.assert_array_equal(weights, expected.weights)
    # the first is the guide of largest blend weight, and the weights are the blend's, rescaled
    np.testing.assert_array_equal(closest[:, 0], 300 + gen.blend.near[np.arange(300), gen.blend.weights.argmax(1)])
    top = -np.sort(-gen.blend.weights, 1)[:, :3]
    np.testing.assert_allclose(weights, top / top.sum(1, keepdims=True), rtol=1e-6)
    # not the rule's: a tiny model's sharp blend picks the rule's guides, with its own weights
    assert np.abs(weights - closest_guides(gen.hairstyle(with_guides=True)).weights).max() > 0.1
    # points as without guides: the strands are the generation's
    np.testing.assert_array_equal(np.array(strands.GetPointsAttr().Get()), gen.strands.reshape(-1, 3))


def test_generate_without_guides_and_with_guides_elsewhere(tiny_package, tmp_path):
    common = ["generate", "--models", str(tiny_package), "--seed", "5", "--strands", "200", "--guides", "16"]
    assert main([*common, "--without-guides", "--out", str(tmp_path / "plain.usda")]) == 0
    stage = Usd.Stage.Open(str(tmp_path / "plain.usda"))
    assert [p.GetName() for p in stage.GetDefaultPrim().GetChildren()] == ["Strands"]
    assert not primvar(UsdGeom.BasisCurves(stage.GetPrimAtPath("/Groom/Strands")), "groom_closest_guides")
    # formats that do not flag guides: the dense strands alone, unless asked for
    assert main([*common, "--out", str(tmp_path / "a.ply")]) == 0
    assert main([*common, "--with-guides", "--out", str(tmp_path / "b.ply")]) == 0
    assert formats.read(tmp_path / "a.ply").n_strands == 200 and formats.read(tmp_path / "b.ply").n_strands == 216
    with pytest.raises(SystemExit):
        main([*common, "--with-guides", "--without-guides", "--out", str(tmp_path / "c.usda")])
