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


def strands_over_the_face(n: int = 12, points: int = 100) -> np.ndarray:
    """Strands from the front of the crown, either side of the midline, that go forward past the
    brow and hang straight down in front of the eyes (a parting's blurred front strands)."""
    x = np.linspace(-0.02, 0.02, n)
    roots = CANONICAL_HEAD.project(np.stack([x, np.full(n, 1.84), np.full(n, 0.08)], 1))
    t = np.linspace(0, 1, points)[None, :, None]
    bend = np.array([0.0, 0.0, 0.06])  # forward first, clear of the brow
    fall = np.array([0.0, -0.3, 0.0])
    path = np.where(t < 0.2, (t / 0.2) * bend, bend + ((t - 0.2) / 0.8) * fall)
    return (roots[:, None] + path).astype(np.float32)


def test_the_face_keep_out_turns_strands_aside_keeping_roots_lengths_and_sides():
    from tress.head.sdf import FACE_BOX
    from tress.runtime.keepout import Face

    over = strands_over_the_face()
    away = strands_through_the_head()[1::2]
    strands = np.concatenate([over, away])
    lo, hi = (np.array(c) for c in FACE_BOX)
    crossing = lambda s: ((s[:, 1:] > lo) & (s[:, 1:] < hi)).all(-1).any(1)  # noqa: E731
    grid = head_grid()
    assert crossing(keep_out(strands, grid))[:len(over)].all()  # the head's keep-out alone leaves them
    kept = keep_out(strands, grid, face=Face())
    assert not crossing(kept).any()
    np.testing.assert_array_equal(kept[:, 0], strands[:, 0])
    lengths = lambda x: np.linalg.norm(np.diff(np.asarray(x, np.float64), axis=1), axis=2)  # noqa: E731
    np.testing.assert_allclose(lengths(kept), lengths(strands), atol=1e-6)
    np.testing.assert_array_equal(kept[len(over):], strands[len(over):])
    # Each goes to the side its first point in the box is nearer, and stays there.
    tips = kept[:len(over), -1, 0]
    assert (np.sign(tips) == np.sign(over[:, 0, 0])).all() and (np.abs(tips) > 0.06).all()
    # Below the box the strand hangs as it did: its own segments, moved aside.
    np.testing.assert_allclose(np.diff(kept[:len(over), -10:], axis=1), np.diff(over[:, -10:], axis=1), atol=1e-6)


def test_the_face_keep_out_leaves_a_strand_rooted_in_its_box():
    from tress.runtime.keepout import Face

    strand = np.zeros((1, 100, 3), np.float32)
    strand[0, :, 1] = np.linspace(1.75, 1.65, 100)
    strand[0, :, 2] = 0.2  # in front of the face from the root on: nothing to turn it from
    np.testing.assert_array_equal(keep_out(strand, head_grid(), face=Face()), strand)


def test_the_face_keep_out_walks_a_strand_rooted_in_its_margin_out_of_the_face():
    # Rooted above FACE_BOX but within the keep-out box's margin, going down across the face: no
    # turn of its first segments leaves the grown box, so it goes sideways until past its side.
    from tress.head.sdf import FACE_BOX
    from tress.runtime.keepout import Face

    strand = (np.array([0.048, 1.7815, 0.10]) + np.linspace(0, 0.2, 100)[:, None] * np.array([0.6, -0.8, 0.0]))
    strand = strand[None].astype(np.float32)
    lo, hi = (np.array(c) for c in FACE_BOX)
    assert ((strand > lo) & (strand < hi)).all(-1).any()
    kept = keep_out(strand, head_grid(), face=Face())
    assert not ((kept > lo) & (kept < hi)).all(-1).any()
    assert kept[0, 0].tolist() == strand[0, 0].tolist()
