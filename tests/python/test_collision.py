import numpy as np
import pytest

from conftest import FIXTURES
from tress import formats
from tress.core.hairstyle import Hairstyle
from tress.head.scalp import canonical_scalp
from tress.head.sdf import CANONICAL_HEAD
from tress.placement.align import align
from tress.placement.collision import resolve_collisions


@pytest.fixture(scope="module")
def through_the_head():
    """Strands from scalp roots aimed straight through the cranium."""
    scalp = canonical_scalp()
    uv = np.random.default_rng(1).uniform(0.3, 0.7, (400, 2))
    surface = scalp.from_uv(uv[scalp.is_scalp(uv)][:100])
    t = np.linspace(0.0, 0.08, 30)[None, :, None]
    return Hairstyle.from_dense(surface.points[:, None] - t * surface.normals[:, None])


def test_pushes_hair_out_keeping_roots_and_lengths(through_the_head):
    result = resolve_collisions(through_the_head, iterations=16)
    assert result.inside_before > 0.9
    assert result.inside_after < 0.01 and result.max_depth_mm < 1.0
    out = result.hairstyle
    np.testing.assert_array_equal(out.roots, through_the_head.roots)
    np.testing.assert_allclose(out.segment_lengths(), through_the_head.segment_lengths(), rtol=1e-3)


def test_hair_already_outside_is_untouched():
    scalp = canonical_scalp()
    surface = scalp.from_uv(np.array([[0.5, 0.5], [0.45, 0.4]]))
    t = np.linspace(0.0, 0.05, 10)[None, :, None]
    hair = Hairstyle.from_dense(surface.points[:, None] + (t + 0.002) * surface.normals[:, None])
    result = resolve_collisions(hair)
    np.testing.assert_array_equal(result.hairstyle.points, hair.points)
    assert result.inside_before == 0.0


def test_aligned_fixture_ends_outside_the_head():
    aligned = align(formats.read(FIXTURES / "hairutil" / "Curly_100.ply"), up="+x", front="+z",
                    yaw=True).hairstyle
    result = resolve_collisions(aligned)
    # Roots the similarity left inside stay there, and hold their first points in: 15 % -> 1.9 %.
    assert result.inside_before > 0.05 and result.inside_after < 0.15 * result.inside_before
    np.testing.assert_array_equal(result.hairstyle.roots, aligned.roots)
