import numpy as np
import pytest

from tress.core.closest_guides import EPS, K, closest_guides, from_blend
from tress.core.hairstyle import Hairstyle


def _naive(key: np.ndarray, guide: np.ndarray):
    """Per strand: a stable sort of the squared distances to every guide, the rule as written."""
    rows, weights = [], []
    g = np.flatnonzero(guide)
    for s in np.flatnonzero(~guide):
        d2 = ((key[g] - key[s]) ** 2).sum(1)
        order = np.argsort(d2, kind="stable")[:K]
        inverse = 1 / (np.sqrt(d2[order]) + EPS)
        pad = K - len(order)
        rows.append(np.concatenate([g[order], np.repeat(g[order[:1]], pad)]))
        weights.append(np.concatenate([inverse / inverse.sum(), np.zeros(pad)]))
    return np.array(rows), np.array(weights, np.float32)


@pytest.mark.parametrize("guides, with_uv", [(25, True), (25, False), (2, True), (1, False)])
def test_matches_the_naive_rule_with_ties(guides, with_uv):
    rng = np.random.default_rng(guides)
    n = 200
    uv = (rng.integers(0, 8, (n, 2)) / 7).astype(np.float32)  # a coarse grid: many ties
    strands = np.cumsum(rng.normal(0, 0.01, (n, 3, 3)), axis=1).astype(np.float32)
    flags = np.isin(np.arange(n), rng.choice(n, guides, replace=False))
    hair = Hairstyle.from_dense(strands, root_uv=uv if with_uv else None, guide=flags)
    near = closest_guides(hair)
    index, weights = _naive((uv if with_uv else hair.roots).astype(np.float64), flags)
    np.testing.assert_array_equal(near.strand, np.flatnonzero(~flags))
    np.testing.assert_array_equal(near.guides, index)
    np.testing.assert_allclose(near.weights, weights, rtol=1e-6)
    assert near.guides.dtype == np.int64 and near.weights.dtype == np.float32
    assert flags[near.guides].all()


def test_a_strand_on_a_guide_takes_it_and_no_guides_gives_none():
    strands = np.zeros((3, 2, 3), np.float32)
    strands[:, 1, 1] = 0.1
    uv = np.array([[0.5, 0.5], [0.5, 0.5], [0.9, 0.9]], np.float32)
    near = closest_guides(Hairstyle.from_dense(strands, root_uv=uv, guide=[False, True, True]))
    assert near.guides.tolist() == [[1, 2, 1]]
    assert near.weights[0, 0] > 0.9999 and near.weights[0, 2] == 0
    assert closest_guides(Hairstyle.from_dense(strands, root_uv=uv)) is None
    assert closest_guides(Hairstyle.from_dense(strands, root_uv=uv, guide=[False] * 3)) is None


def test_from_blend_keeps_the_three_largest_weights_against_a_naive_sort():
    rng = np.random.default_rng(3)
    m, b, g = 300, 8, 12
    near = np.stack([rng.permutation(g)[:b] for _ in range(m)]).astype(np.float32)  # as densify gives
    weights = rng.integers(0, 4, (m, b)).astype(np.float32) / 8  # many ties
    weights[:, 5] += 1 / 16  # none all zero
    strand, guide = np.arange(m), m + np.arange(g)
    got = from_blend(near, weights, strand, guide)
    for s in range(m):
        order = sorted(range(b), key=lambda j: (-weights[s, j], j))[:K]  # ties: the nearer first
        chosen = weights[s, order].astype(np.float64)
        np.testing.assert_array_equal(got.guides[s], guide[near[s, order].astype(int)])
        np.testing.assert_array_equal(got.weights[s], (chosen / chosen.sum()).astype(np.float32))
    np.testing.assert_array_equal(got.strand, strand)
    assert got.guides.dtype == np.int64 and got.weights.dtype == np.float32
    np.testing.assert_allclose(got.weights.sum(1), 1, rtol=1e-6)


def test_from_blend_names_what_does_not_fit():
    near, weights = np.tile(np.arange(8, dtype=np.float32), (2, 1)), np.full((2, 8), 0.125, np.float32)
    strand, guide = np.arange(2), 2 + np.arange(8)
    with pytest.raises(ValueError, match=r"Expected neighbours and weights of shape \(2, B >= 3\) for 2 "
                                         r"strands, got \(2, 2\) and \(2, 8\)"):
        from_blend(near[:, :2], weights, strand, guide)
    with pytest.raises(ValueError, match=r"Expected neighbours to be guide positions in 0..7"):
        from_blend(near + 1, weights, strand, guide)
    with pytest.raises(ValueError, match="Expected finite, non-negative blend weights"):
        from_blend(near, -weights, strand, guide)
