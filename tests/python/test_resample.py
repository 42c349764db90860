"""Vectorised resampling (tress.core.resample) against the per-strand scipy CubicSpline results it
replaced, stored in tests/fixtures/resample/expected.json (also read by tests/web/resample.test.ts)."""
import json
import sys
from pathlib import Path

import numpy as np
import pytest

from tress import formats
from tress.core.hairstyle import Hairstyle

FIXTURES = Path(__file__).resolve().parents[1] / "fixtures"
sys.path.insert(0, str(FIXTURES.parents[1] / "export"))
from tress_export.vectors import decode  # noqa: E402

CASES = json.loads((FIXTURES / "resample" / "expected.json").read_text())["cases"]
METRE = {"edge": 1.0, "Curly_100.ply": 1e-3, "Bangs_100.data": 1e-3}  # file units in metres


def _input(case) -> Hairstyle:
    if "points" in case:
        return Hairstyle.from_counts(decode(case["points"]), decode(case["counts"]).astype(np.int64),
                                     drop_empty=False)
    return formats.read(FIXTURES / "hairutil" / case["name"])


@pytest.mark.parametrize("case", CASES, ids=[c["name"] for c in CASES])
def test_resample_matches_the_per_strand_splines(case):
    hair = _input(case)
    got = hair.resample(case["n"])
    assert got.counts.tolist() == [case["n"]] * hair.n_strands
    error_m = np.abs(got.points - decode(case["expected"])).max() * METRE[case["name"]]
    assert error_m <= 1e-6


def test_each_strand_is_resampled_on_its_own():
    # A strand's result does not depend on which others share its point count or come before it.
    hair = _input(CASES[1])
    alone = np.stack([hair.subset([i]).resample(20).points for i in (0, 7, 42)])
    together = hair.resample(20).dense()[[0, 7, 42]]
    np.testing.assert_allclose(alone, together, rtol=0, atol=1e-4)  # mm: 0.1 micrometre
