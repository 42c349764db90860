import numpy as np
import pytest

from tress.core.metrics import chamfer, chamfer_one_way, nearest, pairwise_distance, strand_distance


def _naive_chamfer_one_way(a, b):
    return np.mean([min(((x - y) ** 2).sum(axis=1).mean() for y in b) for x in a])


@pytest.fixture
def sets():
    rng = np.random.default_rng(0)
    # strands far from the origin but close to each other, as real hair is (cancellation check)
    base = np.array([0.0, 1.7, 0.0])
    a = base + rng.normal(scale=0.01, size=(37, 16, 3))
    b = base + rng.normal(scale=0.01, size=(23, 16, 3))
    return a, b


def test_strand_distance_is_mean_squared_point_distance():
    a = np.zeros((4, 3))
    b = np.array([[0, 0, 0], [1, 0, 0], [0, 2, 0], [0, 0, 0]], float)
    assert strand_distance(a, b) == pytest.approx((0 + 1 + 4 + 0) / 4)


def test_chamfer_matches_a_naive_loop(sets):
    a, b = sets
    expected = _naive_chamfer_one_way(a, b) + _naive_chamfer_one_way(b, a)
    assert chamfer(a, b) == pytest.approx(expected, rel=1e-9)
    assert chamfer(a, b, block=5) == pytest.approx(expected, rel=1e-9)  # blocks change nothing
    assert chamfer_one_way(a, a) == pytest.approx(0.0, abs=1e-15)


def test_nearest_and_pairwise_agree(sets):
    a, b = sets
    d = pairwise_distance(a, b)
    np.testing.assert_allclose(d[3, 4], strand_distance(a[3], b[4]), rtol=1e-9)
    near = nearest(a, b, block=8)
    np.testing.assert_array_equal(near.index, d.argmin(axis=1))
    np.testing.assert_allclose(near.distance, d.min(axis=1), rtol=1e-9)


def test_bad_sets_are_refused():
    with pytest.raises(ValueError, match=r"\(M, P, 3\) and \(K, P, 3\)"):
        chamfer(np.zeros((3, 16, 3)), np.zeros((3, 12, 3)))
    with pytest.raises(ValueError, match="non-empty"):
        chamfer(np.zeros((0, 16, 3)), np.zeros((3, 16, 3)))


def test_chamfer_memory_stays_within_the_block_budget(monkeypatch):
    import tracemalloc

    import tress.core.metrics as metrics

    monkeypatch.setattr(metrics, "BLOCK_ELEMENTS", 2**18)  # 2 MB of distances per block
    rng = np.random.default_rng(1)
    a, b = rng.normal(size=(4000, 4, 3)), rng.normal(size=(3000, 4, 3))  # full matrix: 96 MB
    expected = metrics.pairwise_distance(a[:500], b).min(axis=1).mean()
    tracemalloc.start()
    value = metrics.chamfer(a, b)
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    assert peak < 12 * 2**20
    assert metrics.chamfer_one_way(a[:500], b) == pytest.approx(expected, rel=1e-12)
    assert value > 0
