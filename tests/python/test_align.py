"""Similarity alignment of hairstyles onto the canonical scalp."""
from pathlib import Path

import numpy as np
import pytest

from tress import formats
from tress.core.hairstyle import Hairstyle
from tress.head.scalp import canonical_scalp
from tress.placement.align import MIN_COVERAGE, ROOT_Y_MIN, _basis, _yaw, align, guess_axes
from tress.placement.shape import shape_report

HAIRUTIL = Path(__file__).resolve().parents[1] / "fixtures" / "hairutil"


@pytest.fixture(scope="module")
def bangs():
    return formats.read(HAIRUTIL / "Bangs_100.data")


@pytest.fixture(scope="module")
def curly():
    return formats.read(HAIRUTIL / "Curly_100.ply")


def _synthetic() -> Hairstyle:
    """300 strands growing from the canonical scalp: a hairstyle already in the frame."""
    scalp = canonical_scalp()
    uv = np.random.default_rng(0).uniform(0, 1, (2000, 2))
    surface = scalp.from_uv(uv[scalp.is_scalp(uv)][:300])
    t = np.linspace(0.0, 0.06, 10)[None, :, None]
    direction = 0.7 * surface.normals + 0.3 * np.array([0.0, -1.0, 0.0])
    return Hairstyle.from_dense(surface.points[:, None] + t * direction[:, None])


def test_fixtures_are_plus_x_up(bangs, curly):
    # The CT2Hair scans hang along -x: up is +x, not the canonical +Y (hence align(up="+x")).
    for hairstyle in (bangs, curly):
        tips = hairstyle.points[hairstyle.offsets[1:] - 1]
        drop = (tips - hairstyle.roots).mean(axis=0)
        assert np.argmax(np.abs(drop)) == 0 and drop[0] < 0


@pytest.mark.parametrize("yaw_degrees", [0.0, 12.0])
def test_recovers_a_known_similarity(yaw_degrees):
    truth = _synthetic()
    # Into a millimetre, +x-up, face-toward--y frame, turned by a yaw when one is fitted.
    spin = _yaw(np.radians(yaw_degrees))
    moved = ((truth.points.astype(np.float64) - [0.01, 1.7, 0.02]) @ spin) * 1000.0
    source = Hairstyle(moved @ _basis("+x", "-y"), truth.offsets)
    result = align(source, up="+x", front="-y", yaw=yaw_degrees != 0.0)
    assert result.scale == pytest.approx(0.001, rel=1e-6)
    assert np.abs(result.hairstyle.points - truth.points).max() < 1e-5
    assert result.root_distance_mm.max < 0.01
    np.testing.assert_allclose(result.apply(source.points), result.hairstyle.points, atol=1e-6)
    np.testing.assert_allclose(result.rotation @ result.rotation.T, np.eye(3), atol=1e-12)
    assert np.linalg.det(result.rotation) == pytest.approx(1.0)


def test_canonical_input_is_left_in_place():
    truth = _synthetic()
    result = align(truth)
    assert result.scale == pytest.approx(1.0, rel=1e-6)
    assert np.abs(result.hairstyle.points - truth.points).max() < 1e-5


@pytest.mark.parametrize("name, front, median_mm, p95_mm", [
    ("bangs", "-y", 5.0, 13.0),  # measured 4.45 and 11.9 mm
    ("curly", "+z", 3.0, 8.0),  # measured 2.27 and 7.2 mm
])
def test_fixture_roots_land_on_the_scalp(request, name, front, median_mm, p95_mm):
    hairstyle = request.getfixturevalue(name)
    result = align(hairstyle, up="+x", front=front, yaw=True)
    assert 0.0010 < result.scale < 0.0014  # millimetres to metres, for a head ~15% smaller
    # The scans' roots scatter about their own scalp (even a free ellipsoid leaves a 2-3 mm
    # median, 6-8 mm p95; docs/head.md), so the bounds are the fit's measured values plus a
    # margin; p95 is the 95th percentile of |sdf| over the roots.
    assert result.root_distance_mm.median < median_mm
    assert result.root_distance_mm.p95 < p95_mm
    y = result.hairstyle.roots[:, 1]
    assert np.mean(y >= ROOT_Y_MIN) >= 0.9 and y.min() > 1.65 and y.max() < 1.887
    # Aligned roots carry their canonical scalp uv, and most of them lie inside the hairline.
    uv = result.hairstyle.root_uv
    np.testing.assert_allclose(uv, canonical_scalp().to_uv(result.hairstyle.roots), atol=1e-6)
    assert canonical_scalp().is_scalp(uv).mean() > 0.85


@pytest.mark.parametrize("name, front", [("bangs", "-y"), ("curly", "+z")])
def test_conform_keeps_the_shape(request, name, front):
    # Issue 16's targets: kinks over 60 degrees <= 0.5 % of strands, mean curvature within 10 %
    # of the input, roots within 2 mm of the skin, < 1 % of points inside the head. Measured:
    # no kinked strand (a rigid snap and follow-the-leader push-out kinked 7 and 16 %), curvature
    # 1.04 and 1.02 x, roots on the skin, no point inside.
    source = request.getfixturevalue(name)
    result = align(source, up="+x", front=front, conform=True)
    before, after = shape_report(source, scale=result.scale), shape_report(result.hairstyle)
    assert before.kinked_fraction == 0.0 and after.kinked_fraction <= 0.005
    assert after.mean_curvature == pytest.approx(before.mean_curvature, rel=0.1)
    assert after.root_max_mm < 2.0
    assert after.inside_fraction < 0.01 and result.inside_fraction == after.inside_fraction
    np.testing.assert_allclose(result.hairstyle.root_uv,
                               canonical_scalp().to_uv(result.hairstyle.roots), atol=1e-6)
    # The similarity alone left hair inside: inside_fraction means the same thing for both.
    assert align(source, up="+x", front=front).inside_fraction > 0.05
    assert result.warnings == () and result.coverage > 0.9


@pytest.mark.parametrize("name, front", [("bangs", "-y"), ("curly", "+z")])
def test_a_partial_hairstyle_is_aligned_with_a_warning(request, name, front):
    source = request.getfixturevalue(name)
    near = np.argsort(np.linalg.norm(source.roots - source.roots[0], axis=1))[:20]
    result = align(source.subset(near), up="+x", front=front, conform=True)
    assert result.coverage < MIN_COVERAGE
    assert any("cover" in w and "partial" in w for w in result.warnings)
    assert np.isfinite(result.hairstyle.points).all()


def test_an_implausible_scale_is_named():
    # The roots on the scalp, the strands 2 m long: no human hair.
    hair = _synthetic()
    roots = np.repeat(hair.roots, hair.counts, axis=0)
    result = align(Hairstyle(roots + 50 * (hair.points - roots), hair.offsets))
    assert result.scale == pytest.approx(1.0, rel=1e-3)
    assert [w for w in result.warnings if "median length of 2.02 m" in w and "implausible" in w]


def test_summary_is_json_ready(curly):
    import json

    summary = align(curly, up="+x", front="+z").summary()
    assert json.loads(json.dumps(summary)) == summary
    assert set(summary) >= {"scale", "rotation", "translation_m", "root_median_mm", "root_p95_mm"}


def test_bad_axes_raise(bangs):
    with pytest.raises(ValueError, match="perpendicular"):
        align(bangs, up="+x", front="-x")
    with pytest.raises(ValueError, match="Expected up and front among"):
        align(bangs, up="x")
    with pytest.raises(ValueError, match=r"Expected points of shape \(M, 3\)"):
        align(bangs, up="+x", front="-y").apply(np.zeros(3))


@pytest.mark.parametrize("name, up, front", [("bangs", "+x", "-y"), ("curly", "+x", "+z")])
def test_guess_axes_on_the_fixtures(request, name, up, front):
    axes = guess_axes(request.getfixturevalue(name))
    assert (axes.up, axes.front) == (up, front)
    assert align(request.getfixturevalue(name), up="auto", front="auto").up == up


def test_guess_axes_on_canonical_hair():
    axes = guess_axes(_synthetic())
    assert (axes.up, axes.front) == ("+y", "+z")
