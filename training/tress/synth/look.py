"""A drawn style placed on the canonical head: its parting, scalp regions and strand geometry.

The regions matter twice: the style field combs each side of a parting (and a fringe) its own
way, and interpolation never blends guides across their borders (interpolate.py), so a
parting stays a clean line instead of a row of strands standing up between two combings.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from tress.core.curves import unit
from tress.head.sdf import CANONICAL_HEAD
from tress.synth import detail
from tress.synth.styles import CURL_TURNS

FRONT_Z = 0.105  # z of the front hairline in the middle of the head (the scalp's front)
CROWN_Z = -0.03  # z of the crown whorl: a little behind the top of the head
PART_LEAD = 0.04  # metres the parting reaches forward past the hairline: the front hair beside
# it is combed sideways, not forward over the face
PART_TAIL = 0.02  # metres behind the parting's end where its two sides stop being separate


@dataclass(frozen=True)
class Look:
    """draw: one StyleSpec.draw(); part_x: the signed parting offset from the symmetry plane
    (metres; its sign drawn for a side parting)."""

    draw: Any
    part_x: float

    @property
    def parted(self) -> bool:
        return self.draw.part_back > 0.01

    @property
    def part_plane(self) -> float:
        """x of the parting."""
        return CANONICAL_HEAD.x_c + self.part_x

    def fringe(self, points: np.ndarray) -> np.ndarray:
        """(M,) bool: which of the (M, 3) roots are in the fringe (bangs) region."""
        f = self.draw.fringe
        if f is None:
            return np.zeros(len(points), bool)
        return ((np.abs(points[:, 0] - CANONICAL_HEAD.x_c) < f.width / 2)
                & (points[:, 2] > FRONT_Z - f.depth))

    def group(self, points: np.ndarray) -> np.ndarray:
        """(M,) int interpolation group of (M, 3) roots: 1 right of the parting (in front of
        its end, where the hair on its two sides parts), 2 the fringe, 0 elsewhere."""
        g = np.zeros(len(points), np.int64)
        if self.parted:
            _, end = self.parting()
            g = ((points[:, 0] >= self.part_plane)
                 & (points[:, 2] > end[2] - PART_TAIL)).astype(np.int64)
        return np.where(self.fringe(points), 2, g)

    def parting(self) -> tuple[np.ndarray, np.ndarray]:
        """(3,), (3,): the parting segment on the skin, front (PART_LEAD past the hairline) to
        back. Behind a fringe it starts at the fringe's back edge."""
        front_z = FRONT_Z - (self.draw.fringe.depth if self.draw.fringe is not None else 0.0)
        front = np.array([self.part_plane, skull_top(self.part_plane, front_z), front_z])
        back_z = front_z - self.draw.part_back
        back = np.array([self.part_plane, skull_top(self.part_plane, back_z), back_z])
        return front + PART_LEAD * unit(front - back), back

    def crown(self) -> np.ndarray:
        """(3,) the crown whorl, on the parting's plane."""
        return np.array([self.part_plane, skull_top(self.part_plane, CROWN_Z), CROWN_Z])

    def cut_height(self, points: np.ndarray) -> np.ndarray:
        """(...) height of the cut line under (..., 3) points: lower toward the face by the
        cut's slope."""
        c = self.draw.cut
        return c.y - c.slope * (points[..., 2] - CANONICAL_HEAD.cranium_centre[1])

    def axis_length(self) -> float:
        """Arc length of the strand's path before curls or waves add theirs to reach the drawn
        length."""
        p = self.draw
        if p.curl is not None:
            radius, turns = self.curl()
            return float(detail.helix_axis(p.length, radius, turns))
        if p.wave is not None:
            return p.length / float(detail.wave_stretch(p.wave.amplitude, p.wave.wavelength))
        return p.length

    def curl(self) -> tuple[float, float]:
        """Curl radius (metres) and turns along a strand of the drawn length: turns from the
        tightness, clamped to CURL_TURNS; the radius yields to the clamp."""
        p = self.draw
        turns = float(np.clip(p.length * p.curl.tightness / (2 * np.pi * p.curl.radius),
                              *CURL_TURNS))
        return p.length * p.curl.tightness / (2 * np.pi * turns), turns


def skull_top(x: float, z: float) -> float:
    """Height of the cranium ellipsoid's top at (x, z): where a parting lies on the skin."""
    h = CANONICAL_HEAD
    rx, ry, rz = h.cranium_radii
    cy, cz = h.cranium_centre
    q = 1 - ((x - h.x_c) / rx) ** 2 - ((z - cz) / rz) ** 2
    return float(cy + ry * np.sqrt(max(q, 0.0)))
