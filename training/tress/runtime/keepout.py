"""The keep-out stage of generation: composed strands pushed out of the head, and turned aside of
the face where the style has no fringe.

The networks put a few percent of their points inside the head (docs/model-card.md); this stage,
after compose, re-places each strand with a point inside from the root outward, sliding it along
the skin (tress.placement.relax.settle, follow-the-leader with push-out): roots stay, every segment
keeps its length. It reads the head as the model package's distance grid (head_grid.bin), as the
browser does (web/src/hair/keepOut.ts repeats the arithmetic in numpy's order and precisions),
and pushes a point d inside to min(SKIN_CLEARANCE, RAMP d) above the skin rather than straight
to SKIN_CLEARANCE, along the continuous normal of a SmoothHeadGrid: a point a rounding error
inside, or near a cell face, then moves by about that error, not by a millimetre, and two runs
that differ by rounding keep their strands together.

The face (`Face`): the model blurs a parting's front strands, which go left and right in the data,
into some that fall forward over the eyes. For a style whose training hairstyles have no fringe,
a strand that enters the box in front of the face (FACE_BOX, grown by a margin) is walked again
from the root with its own segments, each turned toward the strand's side of the box by the
least of a fixed set of turns that keeps it out: it sweeps aside at the box's edge and goes on
as it was, its segment lengths kept. The head's keep-out runs before and again after, on the
strands the face turned (the first can push a strand off the forehead into the box; the turn can
graze a cheek or the brow), and the face's once more on any of them that the head's slid back
into the box: the face's walk is the last word, as hair over the eyes is worse than a point a
fraction of a millimetre into the brow.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from tress.head.grid import HeadGrid, SmoothHeadGrid
from tress.head.sdf import FACE_BOX, SKIN_CLEARANCE
from tress.placement.relax import reaching_in, settle

RAMP = 10.0  # a point 0.1 mm inside goes 1 mm out; shallower ones go 10x their depth out
ROUNDS = 1  # passes over the strands (a second took seed 0 from 0.124 % to 0.116 % inside)
FACE_MARGIN = 0.002  # metres the face's keep-out box is grown by on every side past FACE_BOX
TURN_STEP = 0.125  # the turns a segment may take toward the side: tan = TURN_STEP x 1 .. TURNS,
TURNS = 32  # then straight sideways


@dataclass(frozen=True)
class Face:
    """The face's keep-out box (metres; FACE_BOX grown by `margin`) and the turns of its walk."""

    lo: tuple[float, float, float] = FACE_BOX[0]
    hi: tuple[float, float, float] = FACE_BOX[1]
    margin: float = FACE_MARGIN
    turn_step: float = TURN_STEP
    turns: int = TURNS

    def spec(self) -> dict:
        """The manifest's head_grid.face entry."""
        return {"lo": list(self.lo), "hi": list(self.hi), "margin": self.margin,
                "turn_step": self.turn_step, "turns": self.turns}

    @classmethod
    def from_spec(cls, spec: dict) -> Face:
        return cls(tuple(float(v) for v in spec["lo"]), tuple(float(v) for v in spec["hi"]),
                   float(spec["margin"]), float(spec["turn_step"]), int(spec["turns"]))

    def box(self) -> tuple[np.ndarray, np.ndarray]:
        """The grown box's (3,) float64 low and high corners."""
        return np.array(self.lo) - self.margin, np.array(self.hi) + self.margin

    def entering(self, x: np.ndarray) -> np.ndarray:
        """Indices of the (N, P, 3) strands with a point past the root inside the grown box and
        the root outside FACE_BOX itself (a root is never moved; one in the margin is walked
        out of it)."""
        lo, hi = self.box()  # float64: float32 points compare exactly against them, without a copy
        return np.flatnonzero(_inside(x[:, 1:], lo, hi).any(1) & ~_inside(x[:, 0], np.array(self.lo), np.array(self.hi)))

    def turn_aside(self, strands: np.ndarray) -> np.ndarray:
        """(R, P, 3) strands (their roots outside FACE_BOX) -> float32 strands walked from the
        root with their own segments, each that would end inside the grown box turned toward the
        strand's side (the nearer side where it first would; the side of FACE_BOX the point
        before is past, once it is) by the least turn that ends outside; straight sideways if
        none does, which keeps a point out of FACE_BOX where the one before is."""
        lo, hi = self.box()
        x = strands.astype(np.float64)
        step = np.diff(x, axis=1)
        rest = np.sqrt(step[..., 0] * step[..., 0] + step[..., 1] * step[..., 1] + step[..., 2] * step[..., 2])
        tangents = np.arange(1, self.turns + 1) * self.turn_step  # (K,)
        centre = (lo[0] + hi[0]) / 2
        side = np.zeros(len(x))  # 0 until the strand first meets the box
        for i in range(1, x.shape[1]):
            prev, d = x[:, i - 1], step[:, i - 1]
            q = prev + d
            hit = np.flatnonzero(_inside(q, lo, hi))
            if len(hit):
                side[hit] = np.where(side[hit] == 0, np.where(q[hit, 0] > centre, 1.0, -1.0), side[hit])
                p, dh, r = prev[hit], d[hit], rest[hit, i - 1, None]  # (H, 3), (H, 3), (H, 1)
                s = np.where(p[:, 0] >= self.hi[0], 1.0, np.where(p[:, 0] <= self.lo[0], -1.0, side[hit]))[:, None]
                wx = dh[:, :1] + s * (tangents * r)  # (H, K): the segment turned toward the side
                wy, wz = dh[:, 1:2], dh[:, 2:3]
                norm = np.sqrt(wx * wx + wy * wy + wz * wz)
                turned = np.stack([p[:, :1] + r * (wx / norm), np.broadcast_to(p[:, 1:2] + r * (wy / norm), wx.shape),
                                   np.broadcast_to(p[:, 2:3] + r * (wz / norm), wx.shape)], -1)  # (H, K, 3)
                sideways = np.concatenate([p[:, :1] + s * r, p[:, 1:]], 1)[:, None]
                turned = np.concatenate([turned, sideways], 1)
                out = ~_inside(turned, lo, hi)
                # the least turn out of the box; sideways (the last) where none is, the point before
                # being in the margin
                least = np.where(out.any(1), out.argmax(1), self.turns)
                q[hit] = turned[np.arange(len(hit)), least]
            x[:, i] = q
        return x.astype(np.float32)


def _inside(q: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
    return ((q > lo) & (q < hi)).all(-1)


def keep_out(strands: np.ndarray, grid: HeadGrid, *, margin: float = SKIN_CLEARANCE, ramp: float = RAMP,
             rounds: int = ROUNDS, face: Face | None = None) -> np.ndarray:
    """(N, P, 3) strands, metres -> (N, P, 3) float32 strands out of the head and, given `face`,
    out of the face's box (a package's manifest names its margin, ramp, rounds and face)."""
    if not isinstance(grid, SmoothHeadGrid):
        grid = SmoothHeadGrid(grid.lo, grid.step, grid.values)
    out = _out_of_head(np.array(strands, np.float32), grid, margin, ramp, rounds)  # a copy
    if face is not None:
        rows = face.entering(out)
        if len(rows):
            out[rows] = _out_of_head(face.turn_aside(out[rows]), grid, margin, ramp, rounds)
            again = rows[face.entering(out[rows])]  # the head's walk can slide a strand back in
            if len(again):
                out[again] = face.turn_aside(out[again])
    return out


def _out_of_head(out: np.ndarray, grid: SmoothHeadGrid, margin: float, ramp: float, rounds: int) -> np.ndarray:
    """The head's keep-out on float32 strands, in place."""
    # settle's own cull, on the float32 strands: most strands never reach into the head and stay
    # as they are, without a float64 copy. At 100,000 strands the copies of every point were
    # most of the time.
    rows = reaching_in(out, grid)
    if not len(rows):
        return out
    x = out[rows].astype(np.float64)  # (R, P, 3): settle works in place
    step = np.diff(x, axis=1)
    rest = np.sqrt(step[..., 0] * step[..., 0] + step[..., 1] * step[..., 1] + step[..., 2] * step[..., 2])
    out[rows] = settle(x, grid, rest, margin=margin, rounds=rounds, ramp=ramp)
    return out
