"""Follow-the-leader (tress.placement.relax.follow_the_leader): grooming's equal segments."""
import numpy as np

from tress.placement.relax import follow_the_leader


def test_follow_the_leader_sets_every_segment_and_keeps_roots_and_directions():
    rng = np.random.default_rng(3)
    x = np.cumsum(rng.normal(size=(20, 12, 3)) * 0.01, axis=1)
    before = x.copy()
    follow_the_leader(x, np.full(20, 0.005))
    np.testing.assert_array_equal(x[:, 0], before[:, 0])
    np.testing.assert_allclose(np.linalg.norm(np.diff(x, axis=1), axis=2), 0.005, rtol=1e-12)
    # The first segment keeps its direction: only its length changes.
    first, was = x[:, 1] - x[:, 0], before[:, 1] - before[:, 0]
    np.testing.assert_allclose(first / np.linalg.norm(first, axis=1)[:, None],
                               was / np.linalg.norm(was, axis=1)[:, None], atol=1e-12)


def test_follow_the_leader_takes_a_length_per_segment_and_zero_lengths():
    x = np.array([[[0.0, 0, 0], [1, 0, 0], [1, 1, 0], [2, 1, 0]]])
    follow_the_leader(x, np.array([[2.0, 0.0, 1.0]]))
    np.testing.assert_allclose(x[0], [[0, 0, 0], [2, 0, 0], [2, 0, 0], [2, 1, 0]])
