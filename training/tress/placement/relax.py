"""Length-preserving relaxation of strands against the head grid: push-out and follow-the-leader.

follow-the-leader (Mueller et al. 2012, "Fast simulation of inextensible hair and fur"): from the
root outward, each point is put back at its rest distance from its (already placed) predecessor,
in the direction it now has. `follow_the_leader` is that pass over whole strands (grooming's
equal segments); `place` runs it point by point with the push-out inside each step, so a strand
that meets the head slides along it; every segment ends at its rest length and roots never move.

Strands are (N, P, 3) arrays; the loops run over the P points, vectorised across strands.
"""
from __future__ import annotations

import numpy as np

from tress.core.curves import unit
from tress.head.grid import HeadGrid
from tress.head.sdf import SKIN_CLEARANCE


def follow_the_leader(x: np.ndarray, rest: np.ndarray) -> None:
    """Restore segment lengths in place, from the root outward. x: (N, P, 3); rest: (N,) one
    length per strand or (N, P - 1) per segment. Never moves a root; a zero rest length puts a
    point on its predecessor."""
    rest = np.asarray(rest, x.dtype)
    rest = rest[:, None] if rest.ndim == 1 else rest  # (N, 1) or (N, P - 1)
    for i in range(1, x.shape[1]):
        step = x[:, i] - x[:, i - 1]  # (N, 3)
        norm = np.sqrt(np.einsum("nc,nc->n", step, step))[:, None]
        r = rest[:, min(i - 1, rest.shape[1] - 1), None]
        # A zero step (coincident points) has no direction: the point stays on its predecessor.
        x[:, i] = x[:, i - 1] + step * (r / np.maximum(norm, 1e-12))


def push_out(points: np.ndarray, grid: HeadGrid, clearance, trigger=None, ramp: float = 0.0) -> None:
    """Move (in place) those of the (M, 3) points closer than `trigger` (default: the clearance
    itself) to the skin out along the head normal to `clearance` (scalar or (M,)) metres above
    it. A `ramp` > 0 (with trigger 0) sends a point d inside to min(clearance, ramp d) above the
    skin instead, so a point that is only just inside moves only a little."""
    d, n = grid.distance_and_normal(points)
    clearance = np.broadcast_to(np.asarray(clearance, d.dtype), d.shape)
    if ramp:
        clearance = np.minimum(clearance, -ramp * d)
    inside = d < (clearance if trigger is None else trigger)
    points[inside] += ((clearance - d)[inside])[:, None] * n[inside]


def place(prev: np.ndarray, q: np.ndarray, rest: np.ndarray, grid: HeadGrid, clearance,
          trigger=None, ramp: float = 0.0) -> np.ndarray:
    """(M, 3) next points of M strands: the proposals q pushed out of the head (push_out) and
    put back at `rest` (M, 1) from their predecessors prev, twice (the length restore can dip a
    point back in a little). Done point after point from the root, this is follow-the-leader
    with collision: a strand that meets the head slides along it."""
    for _ in range(2):
        push_out(q, grid, clearance, trigger, ramp)
        q = prev + rest * unit(q - prev)
    return q


def reaching_in(x: np.ndarray, grid: HeadGrid) -> np.ndarray:
    """Indices of the (N, P, 3) strands with a point past the root inside the head. The
    nearest-node distance culls every point farther than one grid cell first; it reads all the
    points at once (a view of x, no copy) and drops the roots after."""
    n, p, _ = x.shape
    near = grid.nearest(x.reshape(-1, 3)).reshape(n, p)[:, 1:] < grid.step
    inside = np.zeros(near.shape, bool)
    inside[near] = grid.distance(x[:, 1:][near]) < 0
    return np.flatnonzero(inside.any(axis=1))


def settle(x: np.ndarray, grid: HeadGrid, rest: np.ndarray, *, margin: float = SKIN_CLEARANCE,
           rounds: int = 2, ramp: float = 0.0) -> np.ndarray:
    """Take (N, P, 3) strands out of the head, keeping their segment lengths rest, (N,) one a
    strand or (N, P - 1) one a segment; returns x (modified in place).

    Strands with a point inside the head are re-placed point after point from the root
    (`place`): a point that lands inside goes out to `margin` above the skin and the rest of
    the strand follows it. Points between the skin and the margin are left alone (every strand
    starts on the skin; hair lying on it is fine). Cheap for dense hair: the nearest-node
    distance culls every point farther than one grid cell, and only strands with a point
    inside are walked. `ramp` (push_out) is for generated hair (tress.runtime.keepout).
    """
    rest = np.asarray(rest)
    rest = rest[:, None] if rest.ndim == 1 else rest  # (N, 1) or (N, P - 1)
    for _ in range(rounds):
        rows = reaching_in(x, grid)
        if not len(rows):
            break
        sub = x[rows]  # (R, P, 3): the strands with a point inside the head
        r = rest[rows].astype(sub.dtype)
        for i in range(1, sub.shape[1]):
            prev, ri = sub[:, i - 1], r[:, min(i - 1, r.shape[1] - 1), None]
            sub[:, i] = place(prev, prev + ri * unit(sub[:, i] - prev), ri, grid, margin, 0.0, ramp)
        x[rows] = sub
    return x
