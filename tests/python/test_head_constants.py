"""What the page's alignment takes from Python: web/src/hair/head.json and tests/vectors/align.json
are what the Python code writes today."""
import json
from pathlib import Path

import numpy as np

from tress_export import head_constants
from tress_export.align_vectors import align_vectors
from tress_export.vectors import decode

VECTORS = Path(__file__).resolve().parents[1] / "vectors"


def test_the_page_head_constants_are_current():
    stored = head_constants.PATH.read_text()
    assert stored == head_constants.render(), (
        f"{head_constants.PATH} is stale: python -m tress_export.head_constants rewrites it")


def test_align_vectors_are_current():
    stored = json.loads((VECTORS / "align.json").read_text())["cases"]
    fresh = align_vectors()["cases"]
    assert [c["name"] for c in stored] == [c["name"] for c in fresh]
    for old, new in zip(stored, fresh):
        assert (old["up"], old["front"], old["warnings"]) == (new["up"], new["front"], new["warnings"])
        assert old["coverage"] == new["coverage"]
        np.testing.assert_allclose(old["scale"], new["scale"], rtol=1e-9)
        for key in ("points", "moved", "conformed", "root_uv"):
            np.testing.assert_allclose(decode(old[key]), decode(new[key]), atol=1e-9, err_msg=key)


def test_align_vectors_conform_as_align_does():
    from tress import formats
    from tress.align import align

    case = json.loads((VECTORS / "align.json").read_text())["cases"][0]
    hair = formats.read(Path(__file__).resolve().parents[1] / "fixtures" / "hairutil" / case["name"])
    aligned = align(hair, up="auto", front="auto", conform=True).hairstyle
    np.testing.assert_array_equal(aligned.points, decode(case["conformed"]).astype(np.float32))
