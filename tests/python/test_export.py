import json
import shutil

import numpy as np
import pytest
import torch

from tress.cli import main
from tress.learn.train import load_model
from tress.models.curl_vae import CURL_CODE
from tress.runtime.generate import Recipe, RecipeError, generate
from tress.runtime.manifest import MANIFEST, PackageError
from tress.runtime.package import ModelPackage, sha256
from tress_export.export import example_inputs
from tress_export.graphs import graphs

pytestmark = pytest.mark.usefixtures("one_torch_thread")

TOLERANCE = 1e-4  # metres (and raw curl coefficients): the parity bound
CURVES = ("guide_low", "dense_low", "dense_high")


def _sized(model, graph, guides, strands):
    """example_inputs at other guide / strand counts (same recipe: uv on the scalp, etc.)."""
    import tress_export.export as ex

    saved = ex.EXAMPLE_GUIDES, ex.EXAMPLE_STRANDS
    ex.EXAMPLE_GUIDES, ex.EXAMPLE_STRANDS = guides, strands
    try:
        return example_inputs(model, graph, seed=guides + strands)
    finally:
        ex.EXAMPLE_GUIDES, ex.EXAMPLE_STRANDS = saved


@pytest.mark.parametrize("guides,strands", [(16, 1), (16, 10_000), (512, 1), (512, 10_000)])
def test_every_graph_matches_pytorch(tiny_checkpoint, tiny_package, guides, strands):
    model, _ = load_model(tiny_checkpoint)
    package = ModelPackage(tiny_package)
    for graph in graphs(model):
        inputs = _sized(model, graph, guides, strands)
        with torch.no_grad():
            expected = graph.module(model)(*inputs.values())
        expected = (expected,) if isinstance(expected, torch.Tensor) else expected
        got = package.run(graph.name, **{k: v.numpy() for k, v in inputs.items()})
        for t, want in zip(graph.outputs, expected):
            have = got[t.name]
            assert have.shape == tuple(want.shape), (graph.name, t.name)
            error = np.abs(have - want.numpy()).max()
            # Curves are metres: the 1e-4 m. Features are model units of order one.
            bound = TOLERANCE if t.name in CURVES else 1e-3 * max(1.0, float(want.abs().max()))
            assert error <= bound, (graph.name, t.name, error)


def test_generation_matches_the_pytorch_path(tiny_checkpoint, tiny_package):
    """The ONNX generator against HairModel's own pieces on the same latents and roots."""
    from tress.core.spectral import compose
    from tress.runtime import sampler
    from tress.runtime.generate import package_keep_out
    from tress.runtime.torch_generate import root_weights

    model, _ = load_model(tiny_checkpoint)
    package = ModelPackage(tiny_package)
    # A seed whose hair keep-out leaves some strands alone (the tiny model's random curves
    # reach into the head on many seeds; with all strands moved the last check has nothing to test)
    seed = 2
    recipe = Recipe(seed=seed, strands=300, guides=64, curl_seed=9, curliness=1.3)
    gen = generate(package, recipe)
    t = lambda a: torch.from_numpy(np.asarray(a))[None]  # noqa: E731
    with torch.no_grad():
        z = t(sampler.latent(seed, model.cfg.latent))
        field, density = model.decode(z)
        probs = root_weights(density)  # what guide_field outputs
        uv = sampler.roots(probs[0, 1].numpy(), seed, 300, sampler.STREAM_DENSE_ROOTS)
        np.testing.assert_array_equal(uv, gen.dense_uv)  # same map -> same roots
        guide_roots = model.roots(t(gen.guide_uv), t(gen.guide_root))
        dense_roots = model.roots(t(gen.dense_uv), t(gen.dense_root))
        gf = model.guide_features(field, guide_roots)
        dense = model.densify(field, dense_roots, t(gen.guide_uv), gf, model.curves(gf))
        df, dense_low = dense.features, dense.low
        z_curl = t(sampler.latent(9, model.cfg.curl_latent_size, sampler.STREAM_CURL))
        codes = t(sampler.guide_codes(9, 64, CURL_CODE))
        high = model.curl_curves(model.curl_of(z_curl, z), t(gen.dense_root), dense_low, df,
                                 dense.near[..., 0], codes)[0].numpy()
        low = dense_low[0].numpy()
    assert np.abs(model.curves(gf)[0].detach().numpy() - gen.guide_low).max() <= TOLERANCE
    assert np.abs(low - gen.dense_low).max() <= TOLERANCE
    assert np.abs(high - gen.dense_high).max() <= TOLERANCE
    # The last stage, keep-out, on what the generator composed; strands it left alone are the
    # PyTorch pieces composed.
    composed = compose(gen.dense_root, gen.dense_low, gen.dense_high, curliness=1.3).astype(np.float32)
    np.testing.assert_array_equal(package_keep_out(package, composed).astype(np.float32), gen.strands)
    untouched = (composed == gen.strands).all(axis=(1, 2))
    assert untouched.any()
    strands = compose(gen.dense_root, low, high, curliness=1.3)
    assert np.abs(strands - gen.strands)[untouched].max() <= TOLERANCE


def test_encoders_match_on_a_test_split_hairstyle(tiny_checkpoint, tiny_package, tiny_dataset):
    from tress.data.loader import HairDataset

    model, _ = load_model(tiny_checkpoint)
    package = ModelPackage(tiny_package)
    item = {k: v[None] for k, v in HairDataset(tiny_dataset, "test", n_guides=32, n_dense=200)[0].items()}
    with torch.no_grad():
        mu, logvar = model.encode(item)
        out = model(item).recon
    got = package.run("guide_encoder", **{k: item[k].numpy() for k in
                                          ("guide_uv", "guide_root", "guide_low", "dense_uv", "dense_low")})
    assert np.abs(got["mu"] - mu.numpy()).max() <= 1e-3
    # The decoder from the same latent: the encoders' float differences above would otherwise
    # reach the curves through it.
    field = package.run("guide_field", z=mu.numpy())
    curves = package.run("guide_curves", grid=field["grid"], context=field["context"],
                         guide_uv=item["guide_uv"].numpy(), guide_root=item["guide_root"].numpy())
    assert np.abs(curves["guide_low"] - out.guide_low.numpy()).max() <= TOLERANCE
    assert "curl_encoder" not in package.manifest.graphs  # curls are encoded by a fit, in Python


def test_manifest_lists_every_file_with_its_hash(tiny_package):
    manifest = json.loads((tiny_package / MANIFEST).read_text())
    assert set(manifest["files"]) == {p.name for p in tiny_package.iterdir() if p.name != MANIFEST}
    for name, entry in manifest["files"].items():
        assert sha256(tiny_package / name) == entry["sha256"]
    assert manifest["onnx"]["opset"] == 18
    rep = manifest["representation"]
    assert (rep["n_points"], rep["low_cut"], rep["high_cut"]) == (100, 8, 40)
    graph = manifest["graphs"]["densify"]
    assert [t["name"] for t in graph["inputs"]] == ["grid", "guide_uv", "guide_features", "guide_low",
                                                   "dense_uv", "dense_root"]
    assert graph["inputs"][1]["shape"] == ["B", "G", 2] and graph["inputs"][1]["dtype"] == "float32"
    assert sum(e["bytes"] for e in manifest["files"].values()) <= 30 * 2**20


def test_corrupted_missing_or_foreign_packages_are_refused(tiny_package, tmp_path):
    broken = tmp_path / "pkg"
    shutil.copytree(tiny_package, broken)
    data = bytearray((broken / "densify.onnx").read_bytes())
    data[len(data) // 2] ^= 0xFF
    (broken / "densify.onnx").write_bytes(bytes(data))
    with pytest.raises(PackageError, match=r"densify.onnx is corrupted: sha256"):
        ModelPackage(broken)
    (broken / "densify.onnx").unlink()
    with pytest.raises(PackageError, match=r"densify.onnx is missing"):
        ModelPackage(broken)
    with pytest.raises(PackageError, match="manifest.json is missing"):
        ModelPackage(tmp_path / "nothing")
    (broken / MANIFEST).write_text("{not json")
    with pytest.raises(PackageError, match="not valid JSON"):
        ModelPackage(broken)
    manifest = json.loads((tiny_package / MANIFEST).read_text())
    (broken / MANIFEST).write_text(json.dumps({**manifest, "version": 99}))
    with pytest.raises(PackageError, match="manifest version 99"):
        ModelPackage(broken)


def test_recipe_round_trip_gives_identical_output(tiny_package, tmp_path, capsys):
    from tress import formats

    first = tmp_path / "a.hair"
    assert main(["generate", "--models", str(tiny_package), "--seed", "3", "--strands", "500",
                 "--guides", "32", "--curliness", "0.7", "--curl-seed", "8", "--out", str(first)]) == 0
    recipe = json.loads((tmp_path / "a.hair.recipe.json").read_text())
    assert recipe["model_id"] == ModelPackage(tiny_package).model_id and recipe["strands"] == 500
    second = tmp_path / "b.hair"
    assert main(["generate", "--models", str(tiny_package), "--recipe",
                 str(tmp_path / "a.hair.recipe.json"), "--out", str(second)]) == 0
    a, b = formats.read(first), formats.read(second)
    assert a.n_strands == 500 and np.array_equal(a.points, b.points)
    capsys.readouterr()
    # A recipe of other models still runs (links shared before a model update keep working), and says so.
    (tmp_path / "other.json").write_text(json.dumps({**recipe, "model_id": "f" * 64}))
    assert main(["generate", "--models", str(tiny_package), "--recipe", str(tmp_path / "other.json"),
                 "--out", str(tmp_path / "c.hair")]) == 0
    assert "note: The recipe was made with model ffffffffffff" in capsys.readouterr().err
    assert np.array_equal(formats.read(tmp_path / "c.hair").points, a.points)


def test_more_strands_keep_the_first_ones_and_curliness_keeps_roots(tiny_package):
    package = ModelPackage(tiny_package)
    few = generate(package, Recipe(seed=2, strands=100, guides=32))
    many = generate(package, Recipe(seed=2, strands=400, guides=32))
    np.testing.assert_array_equal(many.dense_uv[:100], few.dense_uv)
    np.testing.assert_allclose(many.strands[:100], few.strands, atol=1e-6)
    flat = generate(package, Recipe(seed=2, strands=100, guides=32, curliness=0.0))
    np.testing.assert_array_equal(flat.strands[:, 0], few.strands[:, 0])
    assert np.abs(flat.strands - few.strands).max() > 0


@pytest.mark.parametrize("field,value,message", [
    ("strands", 0, "strands must be an integer in 1..1,000,000"),
    ("strands", 10**9, "strands must be"),
    ("guides", 4, "guides must be an integer in 8.."),
    ("seed", -1, "seed must be an integer in 0..4,294,967,295"),
    ("seed", 1.5, "seed must be"),
    ("curliness", float("nan"), "curliness must be a number"),
    ("temperature", -1.0, "temperature must be"),
])
def test_bad_recipes_name_the_field(field, value, message):
    with pytest.raises(RecipeError, match=message):
        Recipe(**{field: value})


def test_recipe_files_are_checked(tmp_path):
    path = tmp_path / "r.json"
    path.write_text("[1, 2]")
    with pytest.raises(RecipeError, match="Not a Tress recipe"):
        Recipe.read(path)
    path.write_text(json.dumps({**Recipe().to_json(), "colour": "red"}))
    with pytest.raises(RecipeError, match="Unknown recipe fields: colour"):
        Recipe.read(path)
    path.write_text(json.dumps({**Recipe().to_json(), "version": 7}))
    with pytest.raises(RecipeError, match="Recipe version 7"):
        Recipe.read(path)
    path.write_text(json.dumps({**Recipe().to_json(), "seed": -3}))
    with pytest.raises(RecipeError, match=r"r.json: seed must be an integer"):
        Recipe.read(path)
    assert Recipe.from_json(Recipe(seed=5).to_json()) == Recipe(seed=5)


def test_float16_weights_halve_the_files_and_stay_close(tiny_checkpoint, tiny_package, tmp_path):
    from tress.core.spectral import compose
    from tress_export.export import export_package

    export_package(tiny_checkpoint, tmp_path, weights="float16", progress=False)
    half, full = ModelPackage(tmp_path), ModelPackage(tiny_package)
    size = lambda p: sum(f.bytes for n, f in p.manifest.files.items() if n.endswith(".onnx"))  # noqa: E731
    assert size(half) < 0.6 * size(full)
    recipe = Recipe(seed=3, strands=200, guides=32)
    # Before keep-out, which can reroute a strand through the head the other way round, and on
    # the strands whose root stayed in its cell (a root drawn near a cell's edge of the
    # cumulative weights can move to the next cell: docs/export.md), with every guide in its
    # cell (a moved guide moves the strands it densifies: seed 3's guides all stay).
    composed = lambda g: compose(g.dense_root, g.dense_low, g.dense_high, curliness=g.recipe.curliness)  # noqa: E731
    a, b = generate(half, recipe), generate(full, recipe)
    assert (a.guide_uv == b.guide_uv).all()
    same = (a.dense_uv == b.dense_uv).all(axis=1)
    assert same.mean() > 0.8
    error = np.abs(composed(a) - composed(b))[same].max()
    assert error < 5e-3  # the figure is measured on the shipped model in docs/export.md


def test_parallel_chunks_give_the_same_hairstyle(tiny_package):
    recipe = Recipe(seed=6, strands=700, guides=32)
    one = generate(ModelPackage(tiny_package, workers=1), recipe)
    three = generate(ModelPackage(tiny_package, workers=3), recipe)
    np.testing.assert_array_equal(one.strands, three.strands)
    assert {"strands", "densify", "curl_curves", "total"} <= set(three.timings)
