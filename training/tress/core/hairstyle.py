"""A hairstyle: ragged strands stored as one flat point array plus offsets.

Shape letters used across Tress: N strands, P points per strand, K guides, C channels.
Strand i is ``points[offsets[i]:offsets[i + 1]]``, root first. Coordinates are metres in the
canonical frame of docs/architecture.md (+Y up, face toward +Z) once a hairstyle is aligned;
readers keep a file's own units and frame.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

DEFAULT_WIDTH = 1e-4  # metres, a strand's width where a hairstyle has none: a typical human hair
#   is 0.05-0.1 mm across (the .usda widths and the .hair header's default thickness)


class HairstyleError(ValueError):
    """A hairstyle whose content is invalid (non-finite values, too short or zero-length strands)."""


@dataclass(frozen=True)
class HairstyleStats:
    """Summary of a hairstyle, as `tress inspect` reports it."""

    n_strands: int
    n_points: int
    min_points: int
    max_points: int
    bbox_min: tuple[float, float, float]
    bbox_max: tuple[float, float, float]
    mean_length: float
    dropped_strands: int

    def as_dict(self) -> dict:
        return {k: (list(v) if isinstance(v, tuple) else v) for k, v in self.__dict__.items()}


@dataclass(eq=False)
class Hairstyle:
    """N ragged strands.

    points:  (P_total, 3) float32, every strand's points back to back, root first.
    offsets: (N + 1,) int64, strand i spans points[offsets[i]:offsets[i + 1]].
    root_uv: optional (N, 2) float32 scalp uv of each root (see tress.head.scalp.ScalpMap).
    guide:   optional (N,) bool, True where the strand is a guide strand.
    width:   optional (N,) float32 strand width in the file's units.
    dropped: how many strands without length (single-point "empty roots", or all points
             coinciding) the reader dropped.
    """

    points: np.ndarray
    offsets: np.ndarray
    root_uv: np.ndarray | None = None
    guide: np.ndarray | None = None
    width: np.ndarray | None = None
    dropped: int = field(default=0)

    def __post_init__(self) -> None:
        self.points = np.ascontiguousarray(self.points, dtype=np.float32)
        self.offsets = np.ascontiguousarray(self.offsets, dtype=np.int64)
        if self.points.ndim != 2 or self.points.shape[1] != 3:
            raise HairstyleError(f"Expected points of shape (P, 3), got {self.points.shape}")
        if self.offsets.ndim != 1 or len(self.offsets) < 1 or self.offsets[0] != 0:
            raise HairstyleError("Expected offsets of shape (N + 1,) starting at 0")
        if self.offsets[-1] != len(self.points) or np.any(np.diff(self.offsets) < 0):
            raise HairstyleError(
                f"Offsets must be non-decreasing and end at the point count {len(self.points)}"
            )
        n = self.n_strands
        self.root_uv = _optional(self.root_uv, np.float32, (n, 2), "root_uv")
        self.guide = _optional(self.guide, np.bool_, (n,), "guide")
        self.width = _optional(self.width, np.float32, (n,), "width")

    # ------------------------------------------------------------------ construction
    @classmethod
    def from_counts(cls, points, counts, *, drop_empty: bool = True, **extras) -> Hairstyle:
        """Build from points and per-strand point counts.

        With drop_empty, strands without length are dropped, together with their extras, and
        counted in `dropped`: those of fewer than two points (the "empty roots" USC-HairSalon
        files hold for bald scalp cells) and those whose points all coincide (root-only strands
        of files derived from them).
        """
        points = np.asarray(points, dtype=np.float32).reshape(-1, 3)
        counts = np.asarray(counts, dtype=np.int64)
        if np.any(counts < 0) or counts.sum() != len(points):
            raise HairstyleError(
                f"Strand counts sum to {counts.sum()} but there are {len(points)} points"
            )
        dropped = 0
        if drop_empty:
            keep = (counts >= 2) & ~zero_length(points, counts)
            dropped = int((~keep).sum())
            if dropped:
                point_keep = np.repeat(keep, counts)
                points, counts = points[point_keep], counts[keep]
                extras = {k: (None if v is None else np.asarray(v)[keep]) for k, v in extras.items()}
        offsets = np.concatenate([[0], np.cumsum(counts)])
        return cls(points, offsets, dropped=dropped, **extras)

    @classmethod
    def from_strands(cls, strands, **extras) -> Hairstyle:
        """Build from a sequence of (P_i, 3) arrays."""
        strands = [np.asarray(s, dtype=np.float32).reshape(-1, 3) for s in strands]
        counts = [len(s) for s in strands]
        points = np.concatenate(strands) if strands else np.zeros((0, 3), np.float32)
        return cls.from_counts(points, counts, drop_empty=False, **extras)

    @classmethod
    def from_dense(cls, strands: np.ndarray, **extras) -> Hairstyle:
        """Build from a (N, P, 3) array of equal-length strands."""
        strands = np.asarray(strands, dtype=np.float32)
        if strands.ndim != 3 or strands.shape[2] != 3:
            raise HairstyleError(f"Expected strands of shape (N, P, 3), got {strands.shape}")
        n, p, _ = strands.shape
        return cls(strands.reshape(-1, 3), np.arange(n + 1, dtype=np.int64) * p, **extras)

    # ------------------------------------------------------------------ views
    @property
    def n_strands(self) -> int:
        return len(self.offsets) - 1

    @property
    def n_points(self) -> int:
        return len(self.points)

    @property
    def counts(self) -> np.ndarray:
        """(N,) points per strand."""
        return np.diff(self.offsets)

    @property
    def roots(self) -> np.ndarray:
        """(N, 3) first point of every strand."""
        return self.points[self.offsets[:-1]]

    def __len__(self) -> int:
        return self.n_strands

    def strand(self, i: int) -> np.ndarray:
        """(P_i, 3) view of strand i."""
        return self.points[self.offsets[i] : self.offsets[i + 1]]

    def strands(self) -> list[np.ndarray]:
        return np.split(self.points, self.offsets[1:-1])

    def dense(self) -> np.ndarray:
        """(N, P, 3) array; every strand must have the same point count (see `resample`)."""
        counts = self.counts
        if len(counts) and np.any(counts != counts[0]):
            raise HairstyleError(
                f"Strands have {counts.min()}..{counts.max()} points; resample(n) first"
            )
        p = int(counts[0]) if len(counts) else 0
        return self.points.reshape(self.n_strands, p, 3)

    def subset(self, index) -> Hairstyle:
        """The strands at `index` (an int array or bool mask), in that order."""
        index = np.arange(self.n_strands)[index]
        counts = self.counts[index]
        take = np.concatenate(
            [np.arange(self.offsets[i], self.offsets[i + 1]) for i in index]
        ) if len(index) else np.zeros(0, np.int64)
        pick = lambda a: None if a is None else a[index]  # noqa: E731
        return Hairstyle(self.points[take], np.concatenate([[0], np.cumsum(counts)]),
                         root_uv=pick(self.root_uv), guide=pick(self.guide), width=pick(self.width))

    def with_points(self, points: np.ndarray) -> Hairstyle:
        """Same strands and extras, new point positions (e.g. after a transform)."""
        return Hairstyle(points, self.offsets.copy(), root_uv=self.root_uv, guide=self.guide,
                         width=self.width, dropped=self.dropped)

    # ------------------------------------------------------------------ geometry
    def segment_lengths(self) -> np.ndarray:
        """(P_total - N,) length of every segment, strand after strand."""
        seg = np.linalg.norm(np.diff(self.points.astype(np.float64), axis=0), axis=1)
        # diff also pairs the tip of strand i with the root of strand i+1: drop those.
        cross = self.offsets[1:-1] - 1
        keep = np.ones(len(seg), bool)
        keep[cross[(cross >= 0) & (cross < len(seg))]] = False
        return seg[keep]

    def lengths(self) -> np.ndarray:
        """(N,) arc length of every strand."""
        seg = self.segment_lengths()
        seg_offsets = self.offsets - np.arange(self.n_strands + 1)  # N_i - 1 segments each
        seg_offsets = np.maximum(seg_offsets, 0)
        total = np.concatenate([[0.0], np.cumsum(seg)])
        return total[seg_offsets[1:]] - total[seg_offsets[:-1]]

    def validate(self) -> Hairstyle:
        """Raise HairstyleError naming the first bad strand; return self when all are valid."""
        if self.n_strands == 0:
            raise HairstyleError("Hairstyle has no strands")
        bad = ~np.isfinite(self.points).all(axis=1)
        if bad.any():
            p = int(np.argmax(bad))
            s = int(np.searchsorted(self.offsets, p, side="right") - 1)
            raise HairstyleError(f"Strand {s} has a non-finite coordinate at point {p - self.offsets[s]}")
        for name in ("root_uv", "width"):
            extra = getattr(self, name)
            if extra is not None and not np.isfinite(extra).all():
                raise HairstyleError(f"{name} has a non-finite value")
        short = self.counts < 2
        if short.any():
            s = int(np.argmax(short))
            raise HairstyleError(f"Strand {s} has {self.counts[s]} point(s); at least 2 are needed")
        zero = self.lengths() <= 0.0
        if zero.any():
            s = int(np.argmax(zero))
            raise HairstyleError(f"Strand {s} has zero length (all its points coincide)")
        return self

    def resample(self, n: int = 100) -> Hairstyle:
        """Every strand resampled to n points equally spaced in arc length (cubic spline).

        Consecutive duplicate points are removed first; the spline is parameterised by chord
        length, then evaluated finely to place the n points at equal arc length along it
        (tress.core.resample, all strands of a point count at once).
        """
        from tress.core.resample import resample_strands  # scipy.linalg: only when resampling

        if n < 2:
            raise HairstyleError(f"Cannot resample to {n} points; at least 2 are needed")
        self.validate()
        out = resample_strands(self.points, self.offsets, n)
        return Hairstyle.from_dense(out, root_uv=self.root_uv, guide=self.guide, width=self.width)

    def stats(self) -> HairstyleStats:
        counts = self.counts
        lo = self.points.min(axis=0) if self.n_points else np.zeros(3)
        hi = self.points.max(axis=0) if self.n_points else np.zeros(3)
        return HairstyleStats(
            n_strands=self.n_strands,
            n_points=self.n_points,
            min_points=int(counts.min()) if len(counts) else 0,
            max_points=int(counts.max()) if len(counts) else 0,
            bbox_min=tuple(float(v) for v in lo),
            bbox_max=tuple(float(v) for v in hi),
            mean_length=float(self.lengths().mean()) if self.n_strands else 0.0,
            dropped_strands=self.dropped,
        )

    def __repr__(self) -> str:
        c = self.counts
        span = f"{c.min()}..{c.max()}" if len(c) else "0"
        return f"Hairstyle(strands={self.n_strands}, points={self.n_points}, points/strand={span})"


def zero_length(points: np.ndarray, counts: np.ndarray) -> np.ndarray:
    """(N,) bool: strands of 2+ points whose points all coincide. points (P, 3), counts (N,)."""
    strand = np.repeat(np.arange(len(counts)), counts)  # (P,) strand of each point
    first = np.concatenate([[0], np.cumsum(counts)[:-1]])[strand]  # (P,) its strand's root
    moves = np.any(points != points[first], axis=1)
    return (counts >= 2) & (np.bincount(strand, weights=moves, minlength=len(counts)) == 0)


def _optional(value, dtype, shape, name):
    if value is None:
        return None
    value = np.ascontiguousarray(value, dtype=dtype)
    if value.shape != shape:
        raise HairstyleError(f"Expected {name} of shape {shape}, got {value.shape}")
    return value
