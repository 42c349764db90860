"""A ponytail: guides pulled over the scalp to a tie at the back of the head, one tail below.

The guides grow toward the tie (growth.Flow's sink); here each one is caught where it reaches
or passes the tie and continues along one shared tail, grown from the tie with gravity and
collision. The guides are then resampled so that they all pass the tie at the same point index:
dense strands, blended index by index from their guides, then pass through it too.
"""
from __future__ import annotations

import numpy as np

from tress.core.curves import arc_lengths, cut, sample_arc, unit
from tress.head.grid import HeadGrid
from tress.head.scalp import canonical_scalp
from tress.placement.relax import follow_the_leader
from tress.synth.growth import Flow, Growth, grow

CAPTURE = 1.2  # a guide joins the tail within this many bundle radii of the tie
PASS_BY = 0.05  # metres: a guide this near the tie that starts to move away from it joins it
MERGE = 0.015  # metres over which a guide's offset from the tie fades into the tail
TAIL_LEAVE = (0.0, 0.35, -1.0)  # a tail leaves the tie backward and a little up, then falls
TAIL_GRAVITY = 0.9  # the tail hangs nearly straight once it has left the tie
TAIL_STIFFNESS = 0.06  # metres: the tail springs out of the tie before it hangs
ROUND_REACH = 0.03  # metres either side of where a guide joins the tail that are smoothed
ROUND_PASSES = 20  # passes of the smoothing filter there
TAIL_POINTS = 120  # points of the shared tail curve the guides are sampled from (linearly)


def tie_point(y: float, lift: float) -> np.ndarray:
    """(3,) a tie: `lift` metres off the skin on the back of the head's midline at height y
    (the nearest of 256 samples down the midline, under 1 mm apart)."""
    scalp = canonical_scalp()
    v = np.linspace(0.0, scalp.origin[1], 256)
    surface = scalp.from_uv(np.column_stack([np.full_like(v, 0.5), v]))
    i = int(np.argmin(np.abs(surface.points[:, 1] - y)))
    return surface.points[i] + lift * surface.normals[i]


def gather(x: np.ndarray, lengths: np.ndarray, tie, grid: HeadGrid) -> tuple[np.ndarray, int]:
    """(K, P, 3) guides grown toward the tie (a Tie draw) -> the same guides continuing along
    the tail from where they meet it, and the point index where they all do."""
    centre = tie_point(tie.y, tie.lift)
    dist = np.linalg.norm(x - centre, axis=2)  # (K, P)
    # A guide joins the tail where it first comes close, or where it first passes the tie by
    # (its distance stops shrinking) rather than circle it.
    passing = np.zeros_like(dist, dtype=bool)
    passing[:, :-1] = (dist[:, 1:] > dist[:, :-1]) & (dist[:, :-1] < PASS_BY)
    joins = (dist < CAPTURE * tie.radius) | passing
    capture = np.where(joins.any(axis=1), np.argmax(joins, axis=1), np.argmin(dist, axis=1))
    rows = np.arange(len(x))
    s = arc_lengths(x)
    s_cap = s[rows, capture]
    tail = _tail(centre, float((s[:, -1] - s_cap).max()) + 1e-3, grid)  # (T, 3)
    tail_s = arc_lengths(tail[None])[0]
    along = np.maximum(s - s_cap[:, None], 0.0)  # (K, P) arc past the capture
    on_tail = np.stack([np.interp(along, tail_s, tail[:, c]) for c in range(3)], axis=-1)
    start = x[rows, capture] - centre  # (K, 3) where each guide met the tie, from its centre
    merged = on_tail + start[:, None] * np.exp(-along / MERGE)[..., None]
    after = np.arange(x.shape[1])[None] > capture[:, None]
    x = np.where(after[..., None], merged, x)
    x = _round_tie(x, np.abs(s - s_cap[:, None]) < ROUND_REACH)
    # Equal arc steps along each guide's own path before its length is restored: stretching
    # uneven steps to one length folds a guide back on itself.
    s = arc_lengths(x)
    share = s[rows, capture] / np.maximum(s[:, -1], 1e-9)  # where it joins, along its length
    x = cut(x, s[:, -1])
    follow_the_leader(x, lengths / (x.shape[1] - 1))

    # Resample: the way to the tie onto points 0..tie_index, the tail onto the rest.
    tie_index = int(np.median(capture))
    s = arc_lengths(x)
    s_cap = share[:, None] * s[:, -1:]
    before = np.linspace(0.0, 1.0, tie_index + 1)[None] * s_cap
    beyond = s_cap + np.linspace(0.0, 1.0, x.shape[1] - tie_index)[None, 1:] * (s[:, -1:] - s_cap)
    return sample_arc(x, np.concatenate([before, beyond], axis=1)), tie_index


def _round_tie(x: np.ndarray, near: np.ndarray) -> np.ndarray:
    """(K, P, 3) guides with their points where (K, P) near is set smoothed along the guide
    (ROUND_PASSES passes of the 1-2-1 filter): a guide meets the tail at an angle, and a
    corner there hooks the dense strands blended from it."""
    x = x.copy()
    inner = near[:, 1:-1, None]
    for _ in range(ROUND_PASSES):
        x[:, 1:-1] = np.where(inner, (x[:, :-2] + 2 * x[:, 1:-1] + x[:, 2:]) / 4, x[:, 1:-1])
    return x


def _tail(centre: np.ndarray, length: float, grid: HeadGrid) -> np.ndarray:
    """(TAIL_POINTS, 3) the tail's centre curve from the tie: out and back, then falling."""
    leave = unit(np.array([TAIL_LEAVE]))
    growth = Growth(lift=np.pi / 2, stiffness=TAIL_STIFFNESS, gravity=TAIL_GRAVITY, hang=1.0,
                    volume=0.0, layer=1.0)
    # With lift pi/2 the tail starts along the given "normal": the leaving direction.
    return grow(centre[None], leave, np.array([length]), Flow.constant(leave), growth, grid,
                TAIL_POINTS)[0]
