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

from tress.hairstyle import Hairstyle
from tress.head import CANONICAL_HEAD, Head

MARGIN = 0.001  # metres kept between hair and skin: hair lies on the scalp, not in it


@dataclass(frozen=True)
class CollisionResult:
    """hairstyle: the resolved strands; inside_before / inside_after: fraction of non-root points
    with sdf < 0 before and after; max_depth_mm: deepest point left inside, millimetres."""

    hairstyle: Hairstyle
    inside_before: float
    inside_after: float
    max_depth_mm: float


def resolve_collisions(hair: Hairstyle, head: Head = CANONICAL_HEAD, *, margin: float = MARGIN,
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
        _follow_the_leader(padded, rest, valid)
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
    # Padding repeats each strand's tip, so its "segments" have zero rest length and stay put.
    tip = hair.points[hair.offsets[1:] - 1]
    padded[~valid] = np.repeat(tip, width - counts, axis=0)
    return padded, valid


def _follow_the_leader(padded: np.ndarray, rest: np.ndarray, valid: np.ndarray) -> None:
    for i in range(1, padded.shape[1]):
        step = padded[:, i] - padded[:, i - 1]
        norm = np.linalg.norm(step, axis=1, keepdims=True)
        direction = np.divide(step, norm, out=np.zeros_like(step), where=norm > 0)
        moved = padded[:, i - 1] + rest[:, i - 1, None] * direction
        padded[valid[:, i], i] = moved[valid[:, i]]
        padded[~valid[:, i], i] = padded[~valid[:, i], i - 1]


def _inside(head: Head, points: np.ndarray) -> float:
    return float(np.mean(head.sdf(points) < 0)) if len(points) else 0.0
