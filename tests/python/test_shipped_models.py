"""The model package the repository ships (web/public/models) and its golden vectors."""
import json
from pathlib import Path

import numpy as np

from tress.generate import Recipe, generate
from tress.package import ModelPackage, default_models_dir
from tress_export.vectors import decode

VECTORS = Path(__file__).resolve().parents[1] / "vectors"


def test_the_shipped_package_verifies_and_fits_the_budget():
    package = ModelPackage(default_models_dir())  # checks every sha256
    assert sum(f["bytes"] for f in package.manifest["files"].values()) <= 30 * 2**20
    assert package.manifest["model_card"] == "docs/model-card.md"
    assert (Path(__file__).resolve().parents[2] / package.manifest["model_card"]).is_file()


def test_golden_vectors_belong_to_the_shipped_models_and_reproduce():
    package = ModelPackage(default_models_dir())
    golden = json.loads((VECTORS / "onnx.json").read_text())
    assert golden["model_id"] == package.model_id, "rerun `tress vectors` after `tress export`"
    for name, graph in golden["graphs"].items():
        outputs = package.run(name, **{k: decode(v) for k, v in graph["inputs"].items()})
        for key, entry in graph["outputs"].items():
            np.testing.assert_allclose(outputs[key], decode(entry), atol=1e-6, err_msg=f"{name}.{key}")
    gen = generate(package, Recipe.from_json(golden["recipe"]))
    np.testing.assert_allclose(gen.strands, decode(golden["strands"]), atol=1e-6)
