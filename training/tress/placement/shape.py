"""How much an operation on a hairstyle (alignment, most of all) changed its shape, and where
the hair lies against the head: the figures `tress align` reports and its tests bound.

    kinked_fraction  share of strands with a turn of more than KINK_DEGREES between two
                     consecutive segments (a real strand rarely turns that sharply at one point)
    mean_curvature   mean over strands of total turning / length, 1/m (robust to very short
                     segments, whose angles are noise)
    inside_fraction  share of the hair's points, roots excluded, inside the head (sdf < 0): the
                     one definition Tress uses for alignment, the CLI and its tests
    root_distance    |sdf| of the roots, mm
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from tress.core.hairstyle import Hairstyle
from tress.head.sdf import CANONICAL_HEAD, Head

KINK_DEGREES = 60.0


@dataclass(frozen=True)
class ShapeReport:
    """A hairstyle's shape figures (module docstring); curvature in 1/m of the frame given."""

    kinked_fraction: float
    mean_curvature: float
    inside_fraction: float
    root_median_mm: float
    root_max_mm: float

    def as_dict(self) -> dict:
        return {k: round(float(v), 6) for k, v in self.__dict__.items()}


def turning(hair: Hairstyle) -> tuple[np.ndarray, np.ndarray]:
    """(N,) largest turning angle of each strand (radians) and (N,) its total turning."""
    step = np.diff(hair.points.astype(np.float64), axis=0)  # also tip -> next root: masked below
    norm = np.linalg.norm(step, axis=1)
    cos = np.einsum("ij,ij->i", step[:-1], step[1:]) / np.maximum(norm[:-1] * norm[1:], 1e-300)
    angle = np.arccos(np.clip(cos, -1.0, 1.0))  # at points 1 .. P - 2 of the flat array
    point = np.arange(1, len(hair.points) - 1)
    strand = np.searchsorted(hair.offsets, point, side="right") - 1
    interior = (point > hair.offsets[strand]) & (point < hair.offsets[strand + 1] - 1)
    interior &= (norm[:-1] > 0) & (norm[1:] > 0)
    angle, strand = angle[interior], strand[interior]
    largest = np.zeros(hair.n_strands)
    np.maximum.at(largest, strand, angle)
    return largest, np.bincount(strand, weights=angle, minlength=hair.n_strands)


def inside_fraction(hair: Hairstyle, head: Head = CANONICAL_HEAD) -> float:
    """Share of the hair's points, roots excluded, with sdf < 0 (metres, canonical frame)."""
    points = np.delete(hair.points, hair.offsets[:-1], axis=0).astype(np.float64)
    return float(np.mean(head.sdf(points) < 0.0)) if len(points) else 0.0


def shape_report(hair: Hairstyle, head: Head = CANONICAL_HEAD, *, scale: float = 1.0) -> ShapeReport:
    """The figures of a hairstyle; `scale` (metres per file unit) puts the curvature of a file
    not yet in metres in 1/m."""
    largest, total = turning(hair)
    roots = np.abs(head.sdf(hair.roots.astype(np.float64))) * 1e3
    return ShapeReport(
        kinked_fraction=float(np.mean(largest > np.radians(KINK_DEGREES))),
        mean_curvature=float(np.mean(total / (hair.lengths() * scale))),
        inside_fraction=inside_fraction(hair, head),
        root_median_mm=float(np.median(roots)),
        root_max_mm=float(roots.max()),
    )
