"""The keep-out stage: generated strands pushed out of the head, roots and lengths kept."""
import numpy as np

from tress.head.grid import head_grid
from tress.head.sdf import CANONICAL_HEAD
from tress.runtime.keepout import keep_out


def strands_through_the_head(n: int = 40, points: int = 100) -> np.ndarray:
    """Straight strands from scalp points on the crown, half aimed through the head's centre,
    half away from it."""
    rng = np.random.default_rng(0)
    centre = CANONICAL_HEAD.crown_centre
    direction = rng.normal(size=(n, 3)) * [1, 0.3, 1] + [0, 1, 0]
    roots = CANONICAL_HEAD.project(centre + 0.2 * direction / np.linalg.norm(direction, axis=1, keepdims=True))
    inward = np.where(np.arange(n)[:, None] % 2 == 0, centre - roots, roots - centre)
    inward /= np.linalg.norm(inward, axis=1, keepdims=True)
    t = np.linspace(0, 0.3, points)[None, :, None]
    return (roots[:, None] + t * inward[:, None]).astype(np.float32)


def test_strands_come_out_of_the_head_keeping_roots_and_lengths():
    strands = strands_through_the_head()
    kept = keep_out(strands, head_grid())
    sdf = lambda x: CANONICAL_HEAD.sdf(x[:, 1:].reshape(-1, 3).astype(np.float64))  # noqa: E731
    assert (sdf(strands) < 0).mean() > 0.3
    # Strands that slid along the skin lie on it: within the margin, which covers the grid's
    # error (tress/head/grid.py), of it.
    assert sdf(kept).min() > -1e-3
    np.testing.assert_array_equal(kept[:, 0], strands[:, 0])
    lengths = lambda x: np.linalg.norm(np.diff(np.asarray(x, np.float64), axis=1), axis=2)  # noqa: E731
    np.testing.assert_allclose(lengths(kept), lengths(strands), atol=1e-6)
    # The ones growing away from the head are left as they were, bit for bit.
    np.testing.assert_array_equal(kept[1::2], strands[1::2])


def test_keep_out_has_no_jumps():
    # Normals continuous across cell faces and pushes continuous in depth: strands that differ
    # by rounding are not sent a margin (1 mm) or a way round the head apart. The walk does
    # amplify (a strand aimed straight into the head turns on a short lever): 1e-7 m in, 1e-4 out.
    strands = strands_through_the_head()
    nudged = strands + np.float32(1e-7) * np.random.default_rng(1).normal(size=strands.shape).astype(np.float32)
    nudged[:, 0] = strands[:, 0]
    grid = head_grid()
    assert np.abs(keep_out(nudged, grid) - keep_out(strands, grid)).max() < 5e-4


def test_strands_all_outside_or_none_come_back_as_they_are():
    strands = strands_through_the_head()[1::2]  # all growing away from the head
    np.testing.assert_array_equal(keep_out(strands, head_grid()), strands)
    assert keep_out(np.zeros((0, 100, 3), np.float32), head_grid()).shape == (0, 100, 3)
