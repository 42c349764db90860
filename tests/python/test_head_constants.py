"""What the page takes from Python: web/src/hair/head.json (alignment), web/src/constants.json
(recipe limits, streams, representation and the rest both languages use) and
tests/vectors/align.json are what the Python code writes today."""
import json
from pathlib import Path

import numpy as np
import pytest

from tress_export import head_constants, page_constants
from tress_export.align_vectors import align_vectors
from tress_export.vectors import decode

VECTORS = Path(__file__).resolve().parents[1] / "vectors"


def _close(stored, fresh, path="") -> None:
    """Equal JSON, floats to 1e-12 relative (the scalp table is integrated: another CPU may round
    its last bits otherwise), encoded arrays to their float32 rounding."""
    stale = f"{head_constants.PATH} is stale at {path or 'the top'}: python -m tress_export.head_constants rewrites it"
    if isinstance(fresh, dict) and "base64" in fresh:
        np.testing.assert_allclose(decode(stored), decode(fresh), rtol=1e-6, err_msg=stale)
    elif isinstance(fresh, dict):
        assert stored.keys() == fresh.keys(), stale
        for key in fresh:
            _close(stored[key], fresh[key], f"{path}.{key}")
    elif isinstance(fresh, list):
        assert len(stored) == len(fresh), stale
        for i, (a, b) in enumerate(zip(stored, fresh)):
            _close(a, b, f"{path}[{i}]")
    elif isinstance(fresh, float):
        assert stored == pytest.approx(fresh, rel=1e-12, abs=1e-15), stale
    else:
        assert stored == fresh, stale


def test_the_page_head_constants_are_current():
    _close(json.loads(head_constants.PATH.read_text()), json.loads(head_constants.render()))


def test_the_page_constants_are_current():
    stale = f"{page_constants.PATH} is stale: python -m tress_export.page_constants rewrites it"
    assert json.loads(page_constants.PATH.read_text()) == page_constants.page_constants(), stale


def test_align_vectors_are_current():
    stored = json.loads((VECTORS / "align.json").read_text())["cases"]
    fresh = align_vectors()["cases"]
    assert [c["name"] for c in stored] == [c["name"] for c in fresh]
    for old, new in zip(stored, fresh):
        assert (old["up"], old["front"], old["warnings"]) == (new["up"], new["front"], new["warnings"])
        assert old["coverage"] == new["coverage"]
        # Loose enough for another CPU's rounding in scipy's solver, far tighter than any change.
        np.testing.assert_allclose(old["scale"], new["scale"], rtol=1e-7)
        for key in ("points", "moved", "conformed", "root_uv"):
            np.testing.assert_allclose(decode(old[key]), decode(new[key]), atol=1e-7, err_msg=key)


def test_align_vectors_conform_as_align_does():
    from tress import formats
    from tress.placement.align import align

    case = json.loads((VECTORS / "align.json").read_text())["cases"][0]
    hair = formats.read(Path(__file__).resolve().parents[1] / "fixtures" / "hairutil" / case["name"])
    aligned = align(hair, up="auto", front="auto", conform=True).hairstyle
    np.testing.assert_array_equal(aligned.points, decode(case["conformed"]).astype(np.float32))
