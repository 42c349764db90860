"""The guide strands of a look: grown in full (field, gravity, collision), then cut or tied.

A few hundred guides carry the hairstyle's shape; the dense strands are interpolated from them
(interpolate.py), as in an artist's groom.
"""
from __future__ import annotations

import numpy as np

from tress.core.curves import arc_lengths, cut, unit
from tress.head.grid import HeadGrid
from tress.head.sdf import CANONICAL_HEAD
from tress.synth import ponytail
from tress.synth.growth import Flow, Growth, grow
from tress.synth.look import Look
from tress.synth.roots import Roots

LAYER = 0.08  # metres of arc over which a strand's clearance builds to the style's volume
FRINGE_COMB = 1.5  # forward bias of a fringe's combing (against 1 for "away from the crown")
FRINGE_GRAVITY = 0.75  # a fringe falls onto the forehead
FRINGE_LIFT = 0.1  # radians: a fringe leaves the skin nearly flat, forward
FRINGE_VOLUME = 0.3  # share of the style's volume a fringe keeps: it lies on the forehead
TUCK_LENGTH = 0.05  # metres at a bob's ends that turn under
MIN_CUT = 0.01  # metres a cut leaves at least (nape hair under a bob's line): no stubs


def grow_guides(look: Look, roots: Roots, rng: np.random.Generator, grid: HeadGrid,
                n_points: int) -> tuple[np.ndarray, int | None]:
    """(K, P, 3) float32 guides from K roots, and for a ponytail the point index at which every
    guide passes the tie (else None)."""
    p = look.draw
    k = len(roots)
    fringe = look.fringe(roots.points)
    jitter = lambda lo, hi: rng.uniform(lo, hi, k)  # noqa: E731
    curl_room = look.curl()[0] if p.curl is not None else 0.0  # curls need their radius
    growth = Growth(
        lift=np.where(fringe, FRINGE_LIFT, p.lift * jitter(0.7, 1.3)),
        stiffness=p.stiffness * jitter(0.8, 1.2),
        gravity=np.where(fringe, FRINGE_GRAVITY, p.gravity),
        hang=p.hang,
        volume=np.where(fringe, FRINGE_VOLUME, 1.0) * p.volume * jitter(0.4, 1.0) + curl_room,
        layer=LAYER,
    )
    lengths = look.axis_length() * jitter(0.95, 1.05)
    x = grow(roots.points, roots.normals, lengths, _flow(look, roots.points, fringe), growth,
             grid, n_points, p.noise * _smooth_noise(rng, k, n_points))
    if p.cut is not None:
        x = _tuck(cut_below(x, look.cut_height), p.cut.tuck)
    if p.fringe is not None:
        x[fringe] = cut_below(x[fringe], lambda q: np.full(q.shape[:-1], p.fringe.y))
    tie_index = None
    if p.tie is not None:
        x, tie_index = ponytail.gather(x, lengths, p.tie, grid)
    return x.astype(np.float32), tie_index


def cut_below(x: np.ndarray, height) -> np.ndarray:
    """(N, P, 3) strands cut where they first drop below height(points) ((..., 3) -> (...)),
    resampled to P points; strands that never do keep their length."""
    s = arc_lengths(x)
    below = x[..., 1] < height(x)
    below[:, 0] = False
    crosses = below.any(axis=1)
    first = np.where(crosses, np.argmax(below, axis=1), x.shape[1] - 1)
    rows = np.arange(len(x))
    # The crossing, linearly between the last point above and the first below.
    y0 = x[rows, first - 1, 1] - height(x[rows, first - 1])
    y1 = x[rows, first, 1] - height(x[rows, first])
    frac = np.clip(y0 / np.maximum(y0 - y1, 1e-12), 0.0, 1.0)
    keep = s[rows, first - 1] + frac * (s[rows, first] - s[rows, first - 1])
    return cut(x, np.maximum(np.where(crosses, keep, s[:, -1]), MIN_CUT))


def _tuck(x: np.ndarray, tuck: float) -> np.ndarray:
    """(K, P, 3) guides whose last TUCK_LENGTH turns `tuck` metres in toward the neck's axis,
    horizontally and quadratically (the line of the cut keeps its height)."""
    s = arc_lengths(x)
    w = np.clip((s - (s[:, -1:] - TUCK_LENGTH)) / TUCK_LENGTH, 0.0, 1.0) ** 2  # (K, P)
    inward = np.array([CANONICAL_HEAD.x_c, 0.0, CANONICAL_HEAD.neck_axis_z]) - x
    inward[..., 1] = 0.0
    return x + tuck * w[..., None] * unit(inward)


def _smooth_noise(rng: np.random.Generator, k: int, n_points: int) -> np.ndarray:
    """(K, P, 3) random smooth curves: 1, 2 and 3 periods along the strand, amplitude ~1 / m."""
    t = np.linspace(0.0, 1.0, n_points)[None, :, None]
    return sum(rng.normal(size=(k, 1, 3)) / m
               * np.sin(2 * np.pi * m * t + rng.uniform(0, 2 * np.pi, (k, 1, 1)))
               for m in (1, 2, 3))


def _flow(look: Look, points: np.ndarray, fringe: np.ndarray) -> Flow:
    """The style field of the K guides rooted at (K, 3) points; fringe (K,) marks the bangs."""
    p = look.draw
    k = len(points)
    a, b = look.parting() if look.parted else (look.crown(), look.crown())
    a, b = np.tile(a, (k, 1)), np.tile(b, (k, 1))
    comb = np.tile([0.0, 0.0, -p.comb_back], (k, 1))
    a[fringe] = b[fringe] = look.crown()  # a fringe is combed forward from the crown
    comb[fringe] = [0.0, 0.0, FRINGE_COMB]
    # Away from the parting, or (radial) straight out of the head: toward its centre, negated.
    away, toward = np.full(k, 1 - p.radial), np.full(k, -p.radial)
    sink = np.tile(CANONICAL_HEAD.crown_centre, (k, 1))
    guard = np.where(fringe, 0.0, 1.0)
    side = np.where(points[:, 0] >= look.part_plane, 1.0, -1.0) * (look.parted & ~fringe)
    if p.tie is not None:  # pulled to the tie, and nothing else
        away, toward, guard, comb = np.zeros(k), np.ones(k), np.zeros(k), np.zeros((k, 3))
        sink = np.tile(ponytail.tie_point(p.tie.y, p.tie.lift), (k, 1))
    return Flow(a, b, away, sink, toward, comb, np.full(k, p.flat), guard, side,
                part_x=look.part_plane, lift_ears=p.tie is not None)
