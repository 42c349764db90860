"""The model package the repository ships (web/public/models) and its golden vectors."""
import json
from pathlib import Path

import numpy as np

from tress.runtime.generate import Recipe, generate
from tress.runtime.package import ModelPackage, default_models_dir
from tress_export.vectors import decode

VECTORS = Path(__file__).resolve().parents[1] / "vectors"

# onnxruntime's float32 kernels (MLAS) pick SIMD paths by CPU, so graph outputs are promised only
# to a bound relative to each output's scale (docs/generation.md, "What a recipe reproduces").
# Measured: the vectors written on an Intel Xeon, run on an AMD EPYC, differ by at most 7.3e-7 x
# max|output| (the conv grids; the MLP outputs were bit-equal), so 1e-5 leaves a 14x margin.
GRAPH_RELATIVE = 1e-5
# Strands keep-out leaves alone differ as the graphs do (measured Xeon vs EPYC: 1.2e-7 m); the
# few it re-places walk along the skin and magnify that, to 1.1 mm between the page's WASM
# kernels and native ones (tests/e2e/app.test.ts), so 2 mm bounds every strand.
STRANDS_ATOL = 2e-3


def test_the_shipped_package_verifies_and_fits_the_budget():
    package = ModelPackage(default_models_dir())  # checks every sha256
    assert sum(f.bytes for f in package.manifest.files.values()) <= 30 * 2**20
    assert package.manifest.model_card == "docs/model-card.md"
    assert (Path(__file__).resolve().parents[2] / package.manifest.model_card).is_file()


def test_golden_vectors_belong_to_the_shipped_models_and_reproduce():
    package = ModelPackage(default_models_dir())
    golden = json.loads((VECTORS / "onnx.json").read_text())
    assert golden["model_id"] == package.model_id, "rerun `tress vectors` after `tress export`"
    for name, graph in golden["graphs"].items():
        outputs = package.run(name, **{k: decode(v) for k, v in graph["inputs"].items()})
        for key, entry in graph["outputs"].items():
            expected = decode(entry)
            np.testing.assert_allclose(outputs[key], expected, rtol=0,
                                       atol=GRAPH_RELATIVE * np.abs(expected).max(), err_msg=f"{name}.{key}")
    gen = generate(package, Recipe.from_json(golden["recipe"]))
    # Roots are exact: the sampler is, and a cell boundary within rounding of a root's target
    # is a one-in-millions event (docs/generation.md).
    np.testing.assert_array_equal(gen.guide_uv, decode(golden["guide_uv"]))
    np.testing.assert_array_equal(gen.dense_uv, decode(golden["dense_uv"]))
    np.testing.assert_allclose(gen.strands, decode(golden["strands"]), rtol=0, atol=STRANDS_ATOL)


def test_edit_vectors_belong_to_the_shipped_models_and_reproduce():
    # tests/vectors/edit.json, which the page's edits are held to (tests/web/edit.test.ts).
    from tress_export.edit_vectors import edit_vectors

    stored = json.loads((VECTORS / "edit.json").read_text())
    package = ModelPackage(default_models_dir())
    assert stored["model_id"] == package.model_id, "rerun `tress vectors` after `tress export`"
    fresh = edit_vectors(package)
    for case, again in zip(stored["cases"], fresh["cases"], strict=True):
        mine, theirs = decode(again["output"]["points"]), decode(case["output"]["points"])
        assert again["output"]["offsets"] == case["output"]["offsets"], case["name"]
        np.testing.assert_array_equal(decode(again["output"]["root_uv"]), decode(case["output"]["root_uv"]))
        np.testing.assert_allclose(mine, theirs, rtol=0, atol=STRANDS_ATOL, err_msg=case["name"])


def test_shipped_checkpoints_load_with_weights_only():
    # Checkpoints hold tensors and plain containers only (load_checkpoint refuses any pickled
    # class), so moving a module never breaks them.
    from tress.learn.config import TrainConfig
    from tress.learn.train import load_model

    root = Path(__file__).resolve().parents[2]
    _, ckpt = load_model(root / "checkpoints/small.pt")
    assert TrainConfig(**ckpt["train"]).config == "small" and ckpt["step"] > 0


def test_keep_out_vectors_are_current():
    # tests/vectors/keep_out.json, which the page's keep-out is held to (tests/web/keepOut.test.ts),
    # is what Python's keep-out and the shipped head grid give today.
    from tress.runtime.generate import package_keep_out

    stored = json.loads((VECTORS / "keep_out.json").read_text())
    package = ModelPackage(default_models_dir())
    distance, normal = package.head_grid.distance_and_normal(decode(stored["points"]))
    np.testing.assert_allclose(distance, decode(stored["distance"]), rtol=0, atol=stored["tolerance"])
    np.testing.assert_allclose(normal, decode(stored["normal"]), rtol=0, atol=stored["tolerance"])
    kept = package_keep_out(package, decode(stored["strands"])).astype(np.float32)
    np.testing.assert_allclose(kept, decode(stored["kept_out"]), rtol=0, atol=stored["tolerance"])
