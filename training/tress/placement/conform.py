"""Hair placed by a similarity fit, conformed to the canonical head without reshaping it.

A similarity cannot turn another head into the canonical one: roots stay a few millimetres off
the skin, and hair that lay on the source's scalp lies partly inside (docs/head.md). Three
smooth deformations follow, each of which bends strands gently instead of kinking them:

1. warp: space moves along the rays from the cranium centre by the roots' distance from the
   skin, smoothed over directions (a Gaussian kernel over the roots, WARP_DEGREES wide) and fading
   with height above the skin (to nothing at WARP_HEIGHT): the source's scalp, with the hair
   lying on it, becomes the canonical one.
2. roots: each strand's root goes onto the skin (its closest surface point) by a translation that
   fades along the strand to nothing at ROOT_FADE (or the strand's length), except where the
   strand still lies on or in the head: points less than ROOT_HEIGHT above the skin move with
   the root, so hair lying on the scalp moves with it rather than being pushed out after.
3. push-out: points still closer to the skin than the clearance (SKIN_CLEARANCE, ramping up
   from the root over MARGIN_RAMP) move along the head's normal by a smooth envelope of what each needs:
   a raised-cosine bump along the strand per point, at least PUSH_WIDTH wide and wide enough
   that its slope stays under PUSH_SLOPE, so the strand bends over a few centimetres instead of
   at one point. The root stays.
"""
from __future__ import annotations

import numpy as np

from tress.core.hairstyle import Hairstyle
from tress.head.sdf import CANONICAL_HEAD, SKIN_CLEARANCE, Head

WARP_DEGREES = 15.0  # angular width of the smoothing of root distances
WARP_HEIGHT = 0.06  # metres above the skin where the warp has faded out
WARP_GRID = (48, 96)  # polar x azimuth cells the smoothed distance is tabulated on
WARP_ROOTS = 4000  # roots the smoothing looks at, at most (a seeded sample)
ROOT_FADE = 0.03  # metres along the strand over which a root's move fades out
ROOT_HEIGHT = 0.01  # metres above the skin over which it fades out where the strand lies low
MARGIN_RAMP = 0.01  # metres from the root over which the clearance grows to SKIN_CLEARANCE
PUSH_WIDTH = 0.03  # metres: least half width of a push-out bump along the strand
PUSH_SLOPE = 0.25  # steepest rise of a bump (metres of push per metre along the strand)
PUSH_ROUNDS = 3


def conform(hair: Hairstyle, head: Head = CANONICAL_HEAD, *, seed: int = 0) -> Hairstyle:
    """The three steps of the module docstring on a hairstyle in the canonical frame (metres)."""
    points = hair.points.astype(np.float64)
    points = warp(points, hair.offsets, head, seed=seed)
    points = place_roots(points, hair.offsets, head)
    points = push_out(points, hair.offsets, head)
    return hair.with_points(points)


def _arc(points: np.ndarray, offsets: np.ndarray) -> np.ndarray:
    """(P,) arc length of every point from its strand's root."""
    step = np.linalg.norm(np.diff(points, axis=0), axis=1)
    total = np.concatenate([[0.0], np.cumsum(step)])
    return total - np.repeat(total[offsets[:-1]], np.diff(offsets))


def _fade(t: np.ndarray) -> np.ndarray:
    """1 at t <= 0 to 0 at t >= 1, with zero first and second derivatives at both ends."""
    t = np.clip(t, 0.0, 1.0)
    return 1.0 - t * t * t * (t * (6.0 * t - 15.0) + 10.0)


def warp(points: np.ndarray, offsets: np.ndarray, head: Head = CANONICAL_HEAD, *,
         seed: int = 0) -> np.ndarray:
    """Step 1: (P, 3) points moved along the rays so the roots' smoothed distance vanishes."""
    centre = head.crown_centre
    roots = points[offsets[:-1]]
    if len(roots) > WARP_ROOTS:
        roots = roots[np.random.default_rng(seed).choice(len(roots), WARP_ROOTS, replace=False)]
    table = _smoothed_distance(roots - centre, head.sdf(roots))
    ray = points - centre
    radius = np.maximum(np.linalg.norm(ray, axis=1), 1e-9)  # a point at the centre stays
    height = np.maximum(head.field(points), 0.0)
    move = -_lookup(table, ray / radius[:, None]) * _fade(height / WARP_HEIGHT)
    return points + (move / radius)[:, None] * ray


def _directions(shape: tuple[int, int]) -> np.ndarray:
    """(T, A, 3) unit vectors at the cell centres of a polar (from +Y) x azimuth grid."""
    theta = (np.arange(shape[0]) + 0.5) * np.pi / shape[0]
    phi = np.arange(shape[1]) * 2 * np.pi / shape[1]
    t, p = np.meshgrid(theta, phi, indexing="ij")
    return np.stack([np.sin(t) * np.sin(p), np.cos(t), np.sin(t) * np.cos(p)], axis=-1)


def _smoothed_distance(rays: np.ndarray, distance: np.ndarray) -> np.ndarray:
    """(T, A) Gaussian-kernel average of the roots' signed distances over directions, falling to
    0 away from the roots (a prior weight of a tenth of the kernel mass the roots typically
    see)."""
    d = rays / np.linalg.norm(rays, axis=1, keepdims=True)
    width = np.radians(WARP_DEGREES)
    grid = _directions(WARP_GRID).reshape(-1, 3)
    weight = np.exp((grid @ d.T - 1.0) / (width * width))  # (G, N)
    mass = weight.sum(axis=1).reshape(WARP_GRID)
    prior = 0.1 * np.median(_lookup(mass, d))
    return (weight @ distance).reshape(WARP_GRID) / (mass + prior)


def _lookup(table: np.ndarray, d: np.ndarray) -> np.ndarray:
    """(M,) bilinear value of a polar x azimuth table at (M, 3) unit directions."""
    rows, cols = table.shape
    theta = np.arccos(np.clip(d[:, 1], -1.0, 1.0)) * rows / np.pi - 0.5
    phi = np.mod(np.arctan2(d[:, 0], d[:, 2]), 2 * np.pi) * cols / (2 * np.pi)
    t0 = np.clip(np.floor(theta), 0, rows - 2).astype(int)
    ft = np.clip(theta - t0, 0.0, 1.0)
    p0 = np.floor(phi).astype(int) % cols
    fp = phi - np.floor(phi)
    p1 = (p0 + 1) % cols
    top = (1 - fp) * table[t0, p0] + fp * table[t0, p1]
    bottom = (1 - fp) * table[t0 + 1, p0] + fp * table[t0 + 1, p1]
    return (1 - ft) * top + ft * bottom


def place_roots(points: np.ndarray, offsets: np.ndarray, head: Head = CANONICAL_HEAD) -> np.ndarray:
    """Step 2: each root onto the skin, the move fading along its strand."""
    roots = points[offsets[:-1]]
    move = head.project(roots) - roots  # (N, 3)
    counts = np.diff(offsets)
    arc = _arc(points, offsets)
    length = np.repeat(arc[offsets[1:] - 1], counts)
    reach = np.maximum(np.minimum(ROOT_FADE, length), 1e-12)  # a collapsed fit: no NaN
    low = _fade(np.maximum(head.field(points), 0.0) / ROOT_HEIGHT)
    weight = np.maximum(_fade(arc / reach), low)
    return points + np.repeat(move, counts, axis=0) * weight[:, None]


def push_out(points: np.ndarray, offsets: np.ndarray, head: Head = CANONICAL_HEAD) -> np.ndarray:
    """Step 3: points out to the clearance along the normal by a smooth envelope per strand."""
    points = points.copy()
    counts = np.diff(offsets)
    for _ in range(PUSH_ROUNDS):
        arc = _arc(points, offsets)
        clearance = SKIN_CLEARANCE * (1.0 - _fade(arc / MARGIN_RAMP))
        need = np.maximum(clearance - head.sdf(points), 0.0)
        need[offsets[:-1]] = 0.0
        strands = np.flatnonzero(np.add.reduceat(need, offsets[:-1]) > 0)
        if not len(strands):
            break
        for s in strands:  # strands reaching in are few; each is a small (P, P) envelope
            a, b = offsets[s], offsets[s + 1]
            # A bump of height h and half width w rises at most h pi / (2 w).
            width = np.maximum(PUSH_WIDTH, need[a:b] * np.pi / (2 * PUSH_SLOPE))
            bump = np.clip(np.abs(arc[a:b, None] - arc[None, a:b]) / width[None], 0.0, 1.0)
            bump = 0.5 * (1.0 + np.cos(np.pi * bump))  # (P, P) raised cosine
            lift = (need[None, a:b] * bump).max(axis=1)
            # The root stays on the skin: the push grows from it over the first MARGIN_RAMP.
            lift *= 1.0 - _fade(arc[a:b] / MARGIN_RAMP)
            lift = np.maximum(lift, need[a:b])
            # Along the head's normals where the points need it, averaged by the same bumps:
            # per-point normals turn fast around the ears and would shear the strand.
            normal = head.normal(points[a:b])
            direction = (bump * need[None, a:b]) @ normal
            direction /= np.maximum(np.linalg.norm(direction, axis=1, keepdims=True), 1e-12)
            points[a:b] += lift[:, None] * direction
    return points
