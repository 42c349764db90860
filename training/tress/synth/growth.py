"""Guide growth: strands leave the scalp, follow the style field, fall and slide over the head.

A guide is integrated one segment at a time (vectorised across guides): its direction turns
toward the style field's target (the combing direction blended with gravity) at a rate set by
its stiffness, a new point is placed one rest length ahead, pushed out of the head to the
layer's clearance, and put back at the rest length from its predecessor. That is follow-the-
leader with the collision inside the step, so guides are length-exact and collision-free as
they grow, and they drape: a strand pulled into the skull by gravity slides along it.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from tress.core.curves import unit
from tress.head.grid import HeadGrid
from tress.head.sdf import CANONICAL_HEAD, SKIN_CLEARANCE
from tress.placement.relax import place

DOWN = np.array([0.0, -1.0, 0.0])
# The face: where hair other than a fringe must not hang. Half width from the symmetry plane
# (cheekbones), front (z) and top (y, just under the hairline) of a box, and the soft edge.
FACE_HALF_WIDTH = 0.085
FACE_FRONT = 0.015
FACE_TOP = 1.83
FACE_EDGE = 0.02
FREE_FALL = 0.02  # metres off the skin over which the combing field lets go: it lies flat only
# on the skin, and gravity takes over (by the style's hang) once the strand is off it
GUARD_PUSH = 4.0  # sideways weight in the face box, against 1 for the combing direction
GUARD_RATE = 0.3  # per-step turn rate in the face box: even stiff hair turns away in time
EAR_REACH = 0.04  # metres from an ear plate within which a ponytail's strands steer up
EAR_LIFT = 4.0  # against 1 for the pull toward the tie: over the ear, not around it


@dataclass(frozen=True)
class Flow:
    """The style field, per guide k: the direction a point p of guide k is combed toward,

        c = away_k unit(p - closest point of segment a_k b_k) + toward_k unit(sink_k - p) + comb_k

    with "away" seen from above (in x and z only), then laid, by flat_k, into the skin's
    tangent plane (normal n): c - flat_k (c . n) n.
    The segment is the parting, on the skin (hair is combed away from it on both sides; a
    zero-length segment is a crown whorl), the sink a tie point (ponytail), comb a fixed bias
    (back, forward). side_k (+1 or -1) pins guide k to its side of the parting: its "away"
    always points that way in x, so no swerve takes it across the parting (0: no parting, the
    field's own side). In front of the face the field turns sideways, away from the parting,
    by guard_k (0 for a fringe), and gravity lets go there, so hair is swept past the cheeks
    instead of hanging over the eyes.
    Arrays: a, b, sink, comb (K, 3); away, toward, flat, guard, side (K,).
    """

    a: np.ndarray
    b: np.ndarray
    away: np.ndarray
    sink: np.ndarray
    toward: np.ndarray
    comb: np.ndarray
    flat: np.ndarray
    guard: np.ndarray
    side: np.ndarray
    part_x: float = 0.0  # x of the parting plane: the face guard sweeps hair away from it
    lift_ears: bool = False  # steer over the ears instead of around them (a ponytail)

    @classmethod
    def constant(cls, direction: np.ndarray) -> Flow:
        """A field that combs K guides along fixed (K, 3) directions, nothing else."""
        zeros, k = np.zeros_like(direction), len(direction)
        return cls(zeros, zeros, np.zeros(k), zeros, np.zeros(k), direction, np.zeros(k),
                   np.zeros(k), np.zeros(k))

    def face(self, p: np.ndarray) -> np.ndarray:
        """(K,) in [0, 1]: how far each of the (K, 3) points is inside the face box."""
        side = np.clip((FACE_HALF_WIDTH - np.abs(p[:, 0] - CANONICAL_HEAD.x_c)) / FACE_EDGE,
                       0.0, 1.0)
        front = np.clip((p[:, 2] - FACE_FRONT) / FACE_EDGE, 0.0, 1.0)
        top = np.clip((FACE_TOP - p[:, 1]) / FACE_EDGE, 0.0, 1.0)
        return self.guard * side * front * top

    def target(self, p: np.ndarray, normal: np.ndarray, gravity: np.ndarray,
               on_skin: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(K, 3) unit target direction at (K, 3) points with skin normals (K, 3): combing
        blended with gravity (K,); and (K,) the face guard's weight there. on_skin (K,) in
        [0, 1]: how close the points are to the skin (see `combing`)."""
        w = self.face(p)
        sideways = np.zeros_like(p)
        sideways[:, 0] = np.where(self.side != 0, self.side,
                                  np.where(p[:, 0] >= self.part_x, 1.0, -1.0))
        comb = self.combing(p, normal, on_skin) + GUARD_PUSH * w[:, None] * sideways
        if self.lift_ears:
            near = np.clip(1 - CANONICAL_HEAD.ear_distance(p) / EAR_REACH, 0.0, 1.0)
            comb = comb + EAR_LIFT * near[:, None] * np.array([0.0, 1.0, 0.0])
        g = (gravity * (1 - w))[:, None]
        return unit((1 - g) * comb + g * DOWN), w

    def combing(self, p: np.ndarray, normal: np.ndarray, on_skin: np.ndarray) -> np.ndarray:
        """(K, 3) combing vector at (K, 3) points with skin normals (K, 3).

        Not normalised: its length is how firmly the hair is combed there. Where the field
        points into the skin (the back of the head, seen from a crown whorl) little is left
        after flattening, and gravity rules, instead of a sideways remainder blown up to unit
        length. The pull toward a tie lies flat only on the skin (on_skin (K,) in [0, 1]): a
        strand that has left the head must still be able to turn back to the tie.
        """
        # "Away" is measured seen from above (x, z): beside the parting it is purely sideways,
        # behind its end it is radial, whatever the segment's height against the skin.
        level = np.array([1.0, 0.0, 1.0])
        ab = (self.b - self.a) * level
        ap = (p - self.a) * level
        t = np.clip(np.einsum("kc,kc->k", ap, ab)
                    / np.maximum(np.einsum("kc,kc->k", ab, ab), 1e-12), 0.0, 1.0)

        def flatten(v, weight):
            return v - (weight * np.einsum("kc,kc->k", v, normal))[:, None] * normal

        away = unit(ap - t[:, None] * ab)
        away[:, 0] = np.where(self.side != 0, self.side * np.abs(away[:, 0]), away[:, 0])
        styled = self.away[:, None] * away + self.comb
        toward = self.toward[:, None] * unit(self.sink - p)
        return flatten(styled, self.flat) + flatten(toward, self.flat * on_skin)


@dataclass(frozen=True)
class Growth:
    """How guides grow (per guide (K,) arrays or scalars).

    lift: radians above the scalp's tangent plane at the root (0 lies flat, pi/2 stands up).
    stiffness: metres of arc over which the direction turns most of the way to its target.
    gravity: weight of straight down in the target, against the combing direction (0..1).
    hang: how far gravity takes over once the strand is off the skin, where no combing holds
      it (1: straight hair hangs plumb; springy coils keep their direction).
    volume: metres of clearance the strand reaches over the skin once it has travelled a few
      `layer` lengths: hair from far away lies over the hair rooted under it.
    layer: metres of arc over which the clearance builds up.
    """

    lift: np.ndarray
    stiffness: np.ndarray
    gravity: np.ndarray
    hang: np.ndarray
    volume: np.ndarray
    layer: float


def grow(roots: np.ndarray, normals: np.ndarray, lengths: np.ndarray, flow: Flow,
         growth: Growth, grid: HeadGrid, n_points: int,
         wander: np.ndarray | None = None) -> np.ndarray:
    """(K, n_points, 3) guides of arc length lengths (K,) from roots and normals (K, 3).

    wander: optional (K, n_points, 3) smooth bias added to the target direction (noise).
    """
    k = len(roots)
    h = (lengths / (n_points - 1))[:, None]  # (K, 1) rest length of every segment
    x = np.empty((k, n_points, 3))
    x[:, 0] = roots
    gravity = np.broadcast_to(growth.gravity, (k,))
    hang = np.broadcast_to(growth.hang, (k,))
    f, _ = flow.target(roots, normals, gravity, np.ones(k))
    f = unit(f - np.einsum("kc,kc->k", f, normals)[:, None] * normals)  # along the skin
    lift = np.broadcast_to(growth.lift, (k,))[:, None]
    d = np.cos(lift) * f + np.sin(lift) * normals  # (K, 3)
    rate = np.minimum(1.0, h / np.broadcast_to(growth.stiffness, (k,))[:, None])
    volume = np.broadcast_to(growth.volume, (k,))
    clearance = SKIN_CLEARANCE
    for i in range(n_points - 1):
        # The combing field holds hair on the skin; off it, gravity takes over (by hang).
        dist, normal = grid.distance_and_normal(x[:, i])
        off = np.clip((dist - clearance) / FREE_FALL, 0.0, 1.0)
        target, guard = flow.target(x[:, i], normal, gravity + (1 - gravity) * hang * off,
                                    1 - off)
        if wander is not None:
            target = target + wander[:, i]
        turn = np.maximum(rate, GUARD_RATE * guard[:, None])
        d = unit(d + turn * (unit(target) - d))
        clearance = SKIN_CLEARANCE + volume * (1 - np.exp(-(i + 1) * h[:, 0] / growth.layer))
        x[:, i + 1] = place(x[:, i], x[:, i] + h * d, h, grid, clearance)
        d = unit(x[:, i + 1] - x[:, i])
    return x
