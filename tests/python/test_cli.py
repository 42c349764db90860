import json

import numpy as np
import pytest

from conftest import FIXTURES
from tress import formats
from tress.cli import main
from tress.tools.parametric_hair import sample_hairstyle

BANGS = FIXTURES / "hairutil" / "Bangs_100.data"


def _json(capsys, argv):
    assert main(argv + ["--json"]) == 0
    return json.loads(capsys.readouterr().out)


def test_inspect_reports_counts_bbox_and_length(capsys):
    report = _json(capsys, ["inspect", str(BANGS)])
    assert report["n_strands"] == 100 and report["n_points"] == 1165
    assert (report["min_points"], report["max_points"]) == (5, 21)
    hair = formats.read(BANGS)
    assert report["mean_length"] == pytest.approx(hair.lengths().mean())
    assert report["bbox_min"] == pytest.approx(hair.points.min(axis=0).tolist())


def test_convert_with_resampling(tmp_path, capsys):
    out = tmp_path / "bangs.hair"
    assert main(["convert", str(BANGS), str(out), "--resample", "32"]) == 0
    hair = formats.read(out)
    assert hair.n_strands == 100 and set(hair.counts) == {32}


def test_guides_writes_k_guide_strands(tmp_path, capsys):
    src, out = tmp_path / "hair.npz", tmp_path / "guides.npz"
    formats.write(src, sample_hairstyle(300, seed=3))
    report = _json(capsys, ["guides", str(src), str(out), "-k", "20", "--method", "fps"])
    guides = formats.read(out)
    assert guides.n_strands == 20 and guides.guide.all()
    assert report["method"] == "fps" and report["chamfer"] > 0


def test_bench_guides_ranks_kmedoids_first(tmp_path, capsys):
    src, plot = tmp_path / "hair.npz", tmp_path / "guides.png"
    formats.write(src, sample_hairstyle(800, seed=4, curl_radius=0.004))
    report = _json(capsys, ["bench", "guides", str(src), "-k", "40", "--plot", str(plot)])
    chamfer = {row["method"]: row["chamfer"] for row in report["methods"]}
    assert set(chamfer) == {"kmedoids", "grid", "fps", "kmeans", "random"}
    assert min(chamfer, key=chamfer.get) == "kmedoids"
    assert plot.stat().st_size > 10_000


def test_bench_spectrum_table_and_plot(tmp_path, capsys):
    plot = tmp_path / "spectrum.png"
    report = _json(capsys, ["bench", "spectrum", str(FIXTURES / "hairutil" / "Curly_100.ply"),
                            "--plot", str(plot)])
    assert report["cuts"] == [4, 6, 8, 10, 12, 16, 20, 32]
    errors = report["mean_point_error"]
    assert set(errors) == {"dct-derivative", "dct-position", "dft-derivative", "dft-position"}
    assert np.all(np.diff(errors["dct-derivative"]) < 0)  # more coefficients, less error
    assert plot.stat().st_size > 10_000
    assert report["unit"] == "file units"  # a scan in millimetres, in its own frame
    canonical = tmp_path / "canonical.hair"
    formats.write(canonical, sample_hairstyle(200, seed=1))
    assert _json(capsys, ["bench", "spectrum", str(canonical)])["unit"] == "m"


def test_bad_input_fails_with_a_message_and_no_output(tmp_path, capsys):
    bad, out = tmp_path / "bad.hair", tmp_path / "out.data"
    bad.write_bytes(b"HAIR" + b"\xff" * 16)
    assert main(["convert", str(bad), str(out)]) == 1
    err = capsys.readouterr().err
    assert "bad.hair" in err and "tress convert" in err
    assert not out.exists()


def test_align_puts_the_millimetre_fixture_on_the_scalp(tmp_path, capsys):
    from tress.head.sdf import CANONICAL_HEAD

    out = tmp_path / "bangs.npz"
    report = _json(capsys, ["align", str(BANGS), str(out), "--yaw"])
    assert (report["up"], report["front"]) == ("+x", "-y")  # guessed from the hair
    hair = formats.read(out)
    assert np.abs(CANONICAL_HEAD.sdf(hair.roots.astype(np.float64))).max() < 2e-3
    assert report["inside_fraction"] < 0.01 and report["kinked_after"] <= 0.005
    assert report["warnings"] == []
    assert hair.root_uv is not None and hair.n_strands == 100


def test_head_writes_an_obj_mesh(tmp_path, capsys):
    out = tmp_path / "head.obj"
    report = _json(capsys, ["head", str(out), "--resolution", "48"])
    text = out.read_text()
    assert text.count("\nv ") + text.startswith("v ") >= report["vertices"] > 1000
    assert report["faces"] > 1000


def test_synth_lists_styles_and_writes_any_format(tmp_path, capsys):
    styles = _json(capsys, ["synth", "--list-styles"])["styles"]
    assert {"buzz", "bob", "ponytail", "curly", "coily"} <= set(styles)
    out = tmp_path / "wavy.hair"
    report = _json(capsys, ["synth", "--style", "wavy", "--seed", "3", "--strands", "500",
                            "--out", str(out)])
    hair = formats.read(out)
    assert hair.n_strands == report["strands"] == 500 and set(hair.counts) == {100}
    assert main(["synth", "--style", "mohawk", "--out", str(out)]) == 1
    assert "mohawk" in capsys.readouterr().err


def test_render_and_dataset_gallery(tmp_path, capsys):
    from matplotlib.image import imread

    src, png = tmp_path / "bob.npz", tmp_path / "bob.png"
    assert main(["synth", "--style", "bob", "--strands", "400", "--out", str(src)]) == 0
    assert main(["render", str(src), "--out", str(png), "--views", "front", "side"]) == 0
    assert imread(png).shape[:2] == (600, 1200)
    data, sheet = tmp_path / "ds", tmp_path / "sheet.png"
    assert main(["dataset", "build", str(data), "--count", "3", "--strands", "200", "--guides", "16",
                 "--workers", "1"]) == 0
    assert main(["dataset", "gallery", str(data), "--count", "3", "--columns", "3", "--out", str(sheet)]) == 0
    assert imread(sheet).shape[1] == 3 * 300
