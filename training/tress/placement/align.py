"""Similarity alignment of a hairstyle onto the canonical scalp.

Hairstyles from other frames and units (CT2Hair in millimetres, Hair20k, TressFX grooms) are
brought into the canonical frame (metres, +Y up, face toward +Z; see tress.head.sdf) by a uniform
scale, a rotation and a translation fitted so the roots lie on the canonical head's surface.

The input's up and front axes are given (`up`, `front`, default +Y and +Z, the canonical frame);
an optional yaw about +Y is fitted on top. The fit is a least-squares problem (docs/head.md):

    roots on the surface      sdf(T(root)),                      every root
    hair outside the head     w_in  min(field(T(point)), 0),     a sample of all points
    roots on the scalp cap    w_cap min(T(root).y - 1.689, 0),   every root

A similarity cannot reshape the source's head into the canonical one: roots keep whatever
scatter they had about their own scalp plus the difference between the two heads' shapes
(measured on the fixtures in docs/head.md). `conform` then brings the roots onto the canonical
skin and the hair out of the head by smooth deformations that bend strands instead of kinking
them (tress.placement.conform), as the strand representation assumes.

A file that does not look like a whole hairstyle (its roots cover little of the scalp, or the
fit gives strands no human has) is still aligned, with warnings saying why the result is doubtful.
"""
from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np
from scipy.optimize import least_squares

from tress.core.hairstyle import Hairstyle
from tress.head.scalp import canonical_scalp
from tress.head.sdf import CANONICAL_HEAD, check_points
from tress.placement.conform import conform as conform_to_head
from tress.placement.shape import inside_fraction

_AXES = {"+x": (1, 0, 0), "-x": (-1, 0, 0), "+y": (0, 1, 0), "-y": (0, -1, 0),
         "+z": (0, 0, 1), "-z": (0, 0, -1)}
ROOT_Y_MIN = 1.689  # lowest root height in the canonical frame (USC-HairSalon)
CAP_WEIGHT = 0.3  # weak: real napes (the CT2Hair scans') can dip below USC's root range
INSIDE_WEIGHT = 1.0  # per sampled point, scaled so the sample weighs like the roots
COVERAGE_GRID = 8  # scalp uv cells a side for the roots' coverage
MIN_COVERAGE = 0.5  # share of scalp cells holding a root below which a file looks partial (the
#   100-strand fixtures cover 96-98 %, a 20-strand swatch of them 2-25 %)
LENGTH_RANGE = (0.003, 1.5)  # metres: median strand lengths of human hair


@dataclass(frozen=True)
class RootDistance:
    """Unsigned distance of the aligned roots to the head surface, millimetres."""

    median: float
    p95: float
    max: float


@dataclass(frozen=True)
class Alignment:
    """A hairstyle moved into the canonical frame: p' = scale * rotation @ p + translation.

    hairstyle:   the aligned Hairstyle (float32 metres), root_uv set on the canonical scalp
                 (and conformed to the head with conform).
    scale:       uniform scale (about 0.001 for millimetre files).
    rotation:    (3, 3) float64 proper rotation (the up/front axis change, then the yaw).
    translation: (3,) float64 metres.
    root_distance_mm: how far the transformed roots are from the head surface (before
                 conforming: the quality of the similarity fit).
    inside_fraction:  tress.placement.shape.inside_fraction of the result.
    coverage:    share of the scalp's uv cells (COVERAGE_GRID a side) holding a fitted root.
    warnings:    why the file may not be a whole hairstyle (empty when it looks like one).
    up, front:   the input axes used (given, or guessed with "auto").
    """

    hairstyle: Hairstyle
    scale: float
    rotation: np.ndarray
    translation: np.ndarray
    root_distance_mm: RootDistance
    inside_fraction: float
    coverage: float = 1.0
    warnings: tuple[str, ...] = ()
    up: str = "+y"
    front: str = "+z"

    def summary(self) -> dict:
        """JSON-ready numbers of the fit (what `tress align` prints)."""
        return {
            "up": self.up,
            "front": self.front,
            "scale": self.scale,
            "rotation": np.round(self.rotation, 6).tolist(),
            "translation_m": np.round(self.translation, 6).tolist(),
            "root_median_mm": round(self.root_distance_mm.median, 3),
            "root_p95_mm": round(self.root_distance_mm.p95, 3),
            "root_max_mm": round(self.root_distance_mm.max, 3),
            "inside_fraction": round(self.inside_fraction, 4),
            "coverage": round(self.coverage, 3),
            "warnings": list(self.warnings),
        }

    def apply(self, points) -> np.ndarray:
        """(M, 3) float64: the similarity applied to (M, 3) points in the input frame."""
        return self.scale * check_points(points) @ self.rotation.T + self.translation


def _basis(up: str, front: str) -> np.ndarray:
    """(3, 3) rotation taking the input frame to the canonical one: up -> +Y, front -> +Z."""
    if up not in _AXES or front not in _AXES:
        raise ValueError(f"Expected up and front among {sorted(_AXES)}, got {up!r}, {front!r}")
    u, f = np.array(_AXES[up], float), np.array(_AXES[front], float)
    if u @ f != 0:
        raise ValueError(f"Expected perpendicular up and front axes, got {up!r} and {front!r}")
    return np.stack([np.cross(u, f), u, f])  # rows: the input vectors that become X, Y, Z


@dataclass(frozen=True)
class Axes:
    """The input's up and front axes ("+x", "-y", ...), and how they were chosen."""

    up: str
    front: str
    guessed: bool


HANG_FRACTION = 0.1  # a strand hangs when its tip is this fraction of its length below its root
HANG_SHARE = 0.7  # ... and the hair hangs when this share of strands does
NAPE_QUANTILE = 15  # percent of lowest roots taken as the nape


def guess_axes(hairstyle: Hairstyle) -> Axes:
    """Guess up and front from the hair itself, snapped to the nearest signed axis.

    Up: against the mean root-to-tip direction, when the hair hangs (HANG_SHARE of the strands
    end HANG_FRACTION of their length below their root); short hair points outward instead, and
    then +Y is kept.
    Front: away from the nape, i.e. opposite the horizontal offset of the lowest roots (hair
    grows lower at the back of the head than on the forehead). Both fixtures of CT2Hair scans
    (+X up, face -Y and +Z) are guessed right; pass up/front explicitly for partial scalps.
    """
    roots = hairstyle.roots.astype(np.float64)
    tips = hairstyle.points[hairstyle.offsets[1:] - 1].astype(np.float64)
    up = _snap(-(tips - roots).mean(axis=0))
    u = np.array(_AXES[up], float)
    hanging = (tips - roots) @ u <= -HANG_FRACTION * hairstyle.lengths()
    if hanging.mean() < HANG_SHARE:  # short or outward-pointing hair says nothing about up
        up, u = "+y", np.array(_AXES["+y"], float)
    height = roots @ u
    nape = roots[height <= np.percentile(height, NAPE_QUANTILE)].mean(axis=0) - roots.mean(axis=0)
    nape -= (nape @ u) * u
    front = _snap(-nape) if np.linalg.norm(nape) > 0 else ("+z" if up in ("+y", "-y") else "+y")
    return Axes(up=up, front=front, guessed=True)


def _snap(direction: np.ndarray) -> str:
    axis = int(np.argmax(np.abs(direction)))
    return ("+" if direction[axis] > 0 else "-") + "xyz"[axis]


def _yaw(angle: float) -> np.ndarray:
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


@functools.lru_cache(maxsize=1)
def _scalp_box() -> np.ndarray:
    """(2, 3) bounding box of the canonical scalp (where roots can lie)."""
    scalp = canonical_scalp()
    axis = np.linspace(0.0, 1.0, 96)
    uv = np.stack(np.meshgrid(axis, axis, indexing="ij"), axis=-1).reshape(-1, 2)
    points = scalp.from_uv(uv[scalp.is_scalp(uv)]).points
    return np.stack([points.min(axis=0), points.max(axis=0)])


def align(hairstyle: Hairstyle, *, up: str = "+y", front: str = "+z", yaw: bool = False,
          conform: bool = False, max_points: int = 20000, seed: int = 0) -> Alignment:
    """Fit a similarity transform putting the hairstyle's roots on the canonical scalp.

    up, front: the input axes that point up and toward the face ("+x", "-y", ...), or "auto"
        (see guess_axes). The canonical default suits USC-HairSalon; the hairutil/CT2Hair
        fixtures are up="+x".
    yaw: also fit a rotation about +Y (for a front axis known only roughly).
    conform: after the fit, bring the roots onto the skin and the hair out of the head by
        smooth deformations (tress.placement.conform); root_uv is then that of the conformed roots.
    max_points: size of the seeded sample of hair points kept outside the head.

    Initialisation: the roots' horizontal extent against the scalp's gives the scale (so the
    units), the root bounding box's centre and top meet the scalp's. scipy least_squares then
    refines log scale, translation and yaw on the residuals in the module docstring.
    """
    if hairstyle.n_strands == 0:
        raise ValueError("Expected a hairstyle with at least one strand")
    if "auto" in (up, front):
        guess = guess_axes(hairstyle)
        up = guess.up if up == "auto" else up
        front = guess.front if front == "auto" else front
    head = CANONICAL_HEAD
    basis = _basis(up, front)
    roots = hairstyle.roots.astype(np.float64) @ basis.T  # (N, 3) canonical axes, input units
    points = np.delete(hairstyle.points, hairstyle.offsets[:-1], axis=0).astype(np.float64)
    rng = np.random.default_rng(seed)
    if len(points) > max_points:
        points = points[rng.choice(len(points), max_points, replace=False)]
    points = points @ basis.T

    centre = roots.mean(axis=0)
    lo, hi = roots.min(axis=0), roots.max(axis=0)
    box = _scalp_box()
    extent = np.maximum(hi - lo, 1e-12)
    scale0 = float(np.sqrt(np.prod((box[1] - box[0])[[0, 2]] / extent[[0, 2]])))
    target = np.array([0.5 * (box[0, 0] + box[1, 0]), box[1, 1], 0.5 * (box[0, 2] + box[1, 2])])
    source = np.array([0.5 * (lo[0] + hi[0]), hi[1], 0.5 * (lo[2] + hi[2])])
    t0 = target - scale0 * (source - centre)

    inside_weight = INSIDE_WEIGHT * np.sqrt(len(roots) / max(len(points), 1))

    def spin(x) -> np.ndarray:
        return _yaw(x[4]) if yaw else np.eye(3)

    def transform(x, p):
        return np.exp(x[0]) * (p - centre) @ spin(x).T + x[1:4]

    def residuals(x):
        r = transform(x, roots)
        on_surface = head.sdf(r)
        inside = inside_weight * np.minimum(head.field(transform(x, points)), 0.0)
        cap = CAP_WEIGHT * np.minimum(r[:, 1] - ROOT_Y_MIN, 0.0)
        return np.concatenate([on_surface, inside, cap])

    x0 = np.concatenate([[np.log(scale0)], t0, [0.0] if yaw else []])
    fit = least_squares(residuals, x0, x_scale=np.r_[0.1, 0.01, 0.01, 0.01, 0.1][: len(x0)])
    x = fit.x

    scale = float(np.exp(x[0]))
    rotation = spin(x) @ basis
    translation = x[1:4] - scale * (spin(x) @ centre)
    moved = scale * hairstyle.points.astype(np.float64) @ rotation.T + translation
    roots_fit = moved[hairstyle.offsets[:-1]]
    distance = np.abs(head.sdf(roots_fit)) * 1e3  # the fit's own quality, before any snapping
    scalp = canonical_scalp()
    width = None if hairstyle.width is None else hairstyle.width * scale
    aligned = Hairstyle(moved, hairstyle.offsets.copy(), guide=hairstyle.guide, width=width,
                        dropped=hairstyle.dropped)
    if conform:
        aligned = conform_to_head(aligned, head, seed=seed)
    aligned.root_uv = scalp.to_uv(aligned.roots.astype(np.float64)).astype(np.float32)
    coverage = _coverage(scalp, aligned.root_uv)
    return Alignment(
        hairstyle=aligned, scale=scale, rotation=rotation, translation=translation,
        root_distance_mm=RootDistance(float(np.median(distance)),
                                      float(np.percentile(distance, 95)), float(distance.max())),
        inside_fraction=inside_fraction(aligned, head),
        coverage=coverage,
        warnings=_doubts(coverage, float(np.median(aligned.lengths()))),
        up=up,
        front=front,
    )


def _coverage(scalp, root_uv: np.ndarray) -> float:
    """Share of the scalp's uv cells (those at least half inside the hairline) holding a root."""
    cells = scalp.coverage(COVERAGE_GRID) >= 0.5  # (G, G), rows v
    ij = np.clip((root_uv * COVERAGE_GRID).astype(int), 0, COVERAGE_GRID - 1)
    held = np.zeros_like(cells)
    held[ij[:, 1], ij[:, 0]] = True
    return float((held & cells).sum() / cells.sum())


def _doubts(coverage: float, median_length: float) -> tuple[str, ...]:
    """Why an aligned file may not be a whole hairstyle."""
    doubts = []
    if coverage < MIN_COVERAGE:
        doubts.append(f"the roots cover {coverage:.0%} of the scalp (a whole hairstyle covers "
                      f"{MIN_COVERAGE:.0%} or more): a partial hairstyle is scaled to fill the scalp")
    lo, hi = LENGTH_RANGE
    if not lo <= median_length <= hi:
        doubts.append(f"the fit gives strands a median length of {median_length:.3g} m (human "
                      f"hair: {lo:g} to {hi:g} m): the scale is implausible")
    return tuple(doubts)
