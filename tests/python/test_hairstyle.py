import numpy as np
import pytest

from tress import Hairstyle, HairstyleError


def test_from_counts_drops_single_point_strands_with_their_extras():
    pts = np.arange(3 * 7, dtype=np.float32).reshape(7, 3)
    hair = Hairstyle.from_counts(pts, [3, 1, 2, 1], width=[1, 2, 3, 4])
    assert hair.n_strands == 2 and hair.dropped == 2
    np.testing.assert_array_equal(hair.counts, [3, 2])
    np.testing.assert_array_equal(hair.width, [1, 3])
    np.testing.assert_array_equal(hair.strand(1), pts[4:6])


def test_counts_must_match_points():
    with pytest.raises(HairstyleError, match="sum to 4 but there are 3 points"):
        Hairstyle.from_counts(np.zeros((3, 3)), [2, 2])


def test_lengths_ignore_the_gap_between_strands():
    a = np.array([[0, 0, 0], [1, 0, 0], [1, 2, 0]], np.float32)
    b = np.array([[5, 5, 5], [5, 5, 8]], np.float32)
    hair = Hairstyle.from_strands([a, b])
    np.testing.assert_allclose(hair.lengths(), [3.0, 3.0])


@pytest.mark.parametrize(
    "strands, message",
    [
        ([np.array([[0, 0, 0], [np.nan, 0, 0]])], "Strand 0 has a non-finite coordinate at point 1"),
        ([np.zeros((2, 3)) + [0, 1, 0]], "Strand 0 has zero length"),
        ([np.eye(3), np.zeros((1, 3))], "Strand 1 has 1 point"),
    ],
)
def test_validate_names_the_bad_strand(strands, message):
    with pytest.raises(HairstyleError, match=message):
        Hairstyle.from_strands(strands).validate()


def test_validate_rejects_an_empty_hairstyle():
    with pytest.raises(HairstyleError, match="no strands"):
        Hairstyle.from_strands([]).validate()


def test_resample_is_equal_arc_length_and_keeps_the_ends():
    t = np.linspace(0, np.pi, 13) ** 2 / np.pi  # uneven spacing along a circle arc
    arc = np.stack([np.cos(t), np.sin(t), np.zeros_like(t)], axis=1)
    line = np.array([[0, 0, 0], [0, 0, 0], [0, 0, 2.0]])  # with a duplicate point
    hair = Hairstyle.from_strands([arc, line]).resample(50)
    assert hair.counts.tolist() == [50, 50]
    dense = hair.dense()
    steps = np.linalg.norm(np.diff(dense[0], axis=0), axis=1)
    assert steps.std() / steps.mean() < 1e-3
    np.testing.assert_allclose(hair.lengths()[0], np.pi, rtol=1e-4)
    np.testing.assert_allclose(dense[:, 0], [arc[0], line[0]], atol=1e-6)
    np.testing.assert_allclose(dense[:, -1], [arc[-1], line[-1]], atol=1e-6)
    np.testing.assert_allclose(dense[1, :, 2], np.linspace(0, 2, 50), atol=1e-6)


def test_subset_keeps_order_and_extras():
    hair = Hairstyle.from_strands([np.eye(3) * i for i in range(1, 5)], guide=[0, 1, 0, 1])
    sub = hair.subset(np.array([3, 1]))
    np.testing.assert_array_equal(sub.strand(0), np.eye(3) * 4)
    np.testing.assert_array_equal(sub.guide, [True, True])


def test_dense_refuses_ragged_strands():
    hair = Hairstyle.from_strands([np.eye(3), np.eye(2, 3)])
    with pytest.raises(HairstyleError, match="resample"):
        hair.dense()


def test_stats():
    hair = Hairstyle.from_strands([np.eye(3), np.eye(2, 3)])
    stats = hair.stats()
    assert (stats.n_strands, stats.n_points, stats.min_points, stats.max_points) == (2, 5, 2, 3)
    assert stats.bbox_max == (1.0, 1.0, 1.0)
