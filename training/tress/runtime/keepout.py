"""The keep-out stage of generation: composed strands pushed out of the head.

The networks put a few percent of their points inside the head (docs/model-card.md); this stage,
after compose, re-places each strand with a point inside from the root outward, sliding it along
the skin (tress.placement.relax.settle, follow-the-leader with push-out): roots stay, every segment
keeps its length. It reads the head as the model package's distance grid (head_grid.bin), as the
browser does (web/src/hair/keepOut.ts repeats the arithmetic in numpy's order and precisions),
and pushes a point d inside to min(SKIN_CLEARANCE, RAMP d) above the skin rather than straight
to SKIN_CLEARANCE, along the continuous normal of a SmoothHeadGrid: a point a rounding error
inside, or near a cell face, then moves by about that error, not by a millimetre, and two runs
that differ by rounding keep their strands together.
"""
from __future__ import annotations

import numpy as np

from tress.head.grid import HeadGrid, SmoothHeadGrid
from tress.head.sdf import SKIN_CLEARANCE
from tress.placement.relax import reaching_in, settle

RAMP = 10.0  # a point 0.1 mm inside goes 1 mm out; shallower ones go 10x their depth out
ROUNDS = 1  # passes over the strands (a second took seed 0 from 0.124 % to 0.116 % inside)


def keep_out(strands: np.ndarray, grid: HeadGrid, *, margin: float = SKIN_CLEARANCE, ramp: float = RAMP,
             rounds: int = ROUNDS) -> np.ndarray:
    """(N, P, 3) strands, metres -> (N, P, 3) float32 strands out of the head (a package's
    manifest names its margin, ramp and rounds)."""
    if not isinstance(grid, SmoothHeadGrid):
        grid = SmoothHeadGrid(grid.lo, grid.step, grid.values)
    out = np.array(strands, np.float32)  # a copy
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
