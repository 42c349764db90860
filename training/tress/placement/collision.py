"""Keep strands out of the head while keeping their segment lengths.

Alternates two steps over all strands at once (vectorised across strands, sequential along them):
  1. push every point closer than `margin` to the head out along the SDF gradient;
  2. follow-the-leader (Mueller et al. 2012, "Fast simulation of inextensible hair and fur"):
     from the root outward, put each point back at its original distance from its predecessor,
     in the direction it now has.
Roots never move. The last step is always a follow-the-leader pass, so segment lengths are exact
(to float precision) and the penetration left over is reported.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from tress.core.hairstyle import Hairstyle
from tress.head.sdf import CANONICAL_HEAD, SKIN_CLEARANCE, Head



@dataclass(frozen=True)
class CollisionResult:
    """hairstyle: the resolved strands; inside_before / inside_after: fraction of non-root points
    with sdf < 0 before and after; max_depth_mm: deepest point left inside, millimetres."""

    hairstyle: Hairstyle
    inside_before: float
    inside_after: float
    max_depth_mm: float


def resolve_collisions(hair: Hairstyle, head: Head = CANONICAL_HEAD, *, margin: float = SKIN_CLEARANCE,
                       iterations: int = 8) -> CollisionResult:
    """Push a hairstyle's points out of `head`, keeping roots and segment lengths."""
    if iterations < 1:
        raise ValueError(f"iterations must be at least 1, got {iterations}")
    padded, valid = _pad(hair)  # (N, Pmax, 3), (N, Pmax)
    rest = np.linalg.norm(np.diff(padded, axis=1), axis=2)  # (N, Pmax - 1) rest lengths
    movable = valid.copy()
    movable[:, 0] = False
    inside_before = _inside(head, padded[movable])
    for _ in range(iterations):
        p = padded[movable]
        depth = head.sdf(p)
        close = depth < margin
        if not close.any():
            break
        p[close] -= (depth[close] - margin)[:, None] * head.normal(p[close])
        padded[movable] = p
        follow_the_leader(padded, rest)
    remaining = -head.sdf(padded[movable])
    points = padded[valid].astype(np.float32)
    return CollisionResult(
        hairstyle=hair.with_points(points),
        inside_before=inside_before,
        inside_after=float(np.mean(remaining > 0)) if len(remaining) else 0.0,
        max_depth_mm=float(max(remaining.max(initial=0.0), 0.0) * 1e3),
    )


def _pad(hair: Hairstyle) -> tuple[np.ndarray, np.ndarray]:
    counts = hair.counts
    width = int(counts.max()) if len(counts) else 0
    valid = np.arange(width)[None, :] < counts[:, None]
    padded = np.zeros((hair.n_strands, width, 3))
    padded[valid] = hair.points
    # Padding repeats each strand's tip, so its "segments" have zero rest length and stay put
    # (follow_the_leader keeps a zero-length segment's point on its predecessor).
    tip = hair.points[hair.offsets[1:] - 1]
    padded[~valid] = np.repeat(tip, width - counts, axis=0)
    return padded, valid


def follow_the_leader(x: np.ndarray, rest: np.ndarray) -> None:
    """Restore segment lengths in place (step 2 above). x: (N, P, 3); rest: (N,) one length per
    strand or (N, P - 1) per segment. Never moves a root; a zero rest length puts a point on its
    predecessor."""
    rest = np.asarray(rest, x.dtype)
    rest = rest[:, None] if rest.ndim == 1 else rest  # (N, 1) or (N, P - 1)
    for i in range(1, x.shape[1]):
        step = x[:, i] - x[:, i - 1]  # (N, 3)
        norm = np.sqrt(np.einsum("nc,nc->n", step, step))[:, None]
        r = rest[:, min(i - 1, rest.shape[1] - 1), None]
        # A zero step (coincident points) has no direction: the point stays on its predecessor.
        x[:, i] = x[:, i - 1] + step * (r / np.maximum(norm, 1e-12))


def _inside(head: Head, points: np.ndarray) -> float:
    return float(np.mean(head.sdf(points) < 0)) if len(points) else 0.0
