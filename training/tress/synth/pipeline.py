"""The grooming pipeline: style draw -> roots -> guides -> dense strands -> detail -> collision.

  1. draw the style's parameters from the seed (styles.py);
  2. jittered roots on the scalp for the dense strands and, separately, for the guides;
  3. grow the guides along the style field with gravity and head collision (growth.py), then
     cut them (a bob's line, a fringe at the brows) or gather them to a tie (guides.py,
     ponytail.py);
  4. interpolate the dense strands from the k nearest guides in uv (interpolate.py);
  5. clumping, then curls, waves or a ponytail's spread in the transport frame, frizz and
     uneven tips (detail.py);
  6. a last collision pass on the dense points with follow-the-leader (relax.settle), so every
     strand keeps equal segments (its own arc length / (P - 1)) and stays out of the head.

Every random draw comes from numpy Generators spawned from default_rng([seed, style key]), one
per stage (style draw, dense roots, guides, dense detail), so a (style, seed) gives the same
hair on every run; no step depends on hash order, threads or the clock.
"""
from __future__ import annotations

import zlib

import numpy as np
from scipy.spatial import cKDTree

from tress.core.curves import arc_lengths, cut
from tress.core.hairstyle import Hairstyle
from tress.head.grid import head_grid
from tress.head.scalp import canonical_scalp
from tress.placement.relax import follow_the_leader, settle
from tress.synth import detail
from tress.synth.guides import cut_below, grow_guides
from tress.synth.interpolate import GROUP_GAP, guide_weights, interpolate
from tress.synth.look import Look
from tress.synth.roots import Roots, jittered_roots, jittered_uv
from tress.synth.styles import StyleSpec

N_GUIDES = 300  # guides grown in full: ~1.8 cm apart on the scalp, enough for a fringe's edge
MAX_STRANDS = 1_000_000  # dense strands per hairstyle: 100 points each is ~1.2 GB of float32
WAVE_SHEET = 3.0  # cycles per uv unit (~12 cm on the scalp) of the wave phase field
TIE_SPREAD = (0.03, 0.01)  # metres before and after the tie over which a strand moves out to
#   its place in the bundle (gradually: a sideways step of the bundle's radius kinks it)


def style_key(style: str) -> int:
    """A stable integer per style name (crc32): seeds differ between styles."""
    return zlib.crc32(style.encode())


def groom(spec: StyleSpec, style: str, seed: int, n_strands: int, n_points: int) -> Hairstyle:
    """One hairstyle of `spec`; synth.groom checks the arguments and looks the spec up."""
    draw_rng, root_rng, guide_rng, dense_rng = np.random.default_rng(
        [seed, style_key(style)]).spawn(4)
    p = spec.draw(draw_rng)
    side = float(draw_rng.choice([-1.0, 1.0])) if spec.either_side else 1.0
    look = Look(p, side * p.part_x)
    grid = head_grid()

    roots = jittered_roots(n_strands, root_rng)
    guide_roots = jittered_roots(N_GUIDES, guide_rng)
    guides, tie_index = grow_guides(look, guide_roots, guide_rng, grid, n_points)

    weights = guide_weights(roots.uv, look.group(roots.points), guide_roots.uv,
                            look.group(guide_roots.points))
    anchor = None
    if tie_index is not None:  # ponytail: toward the tie, strands take the guides' positions
        anchor = detail.ramp(np.arange(n_points, dtype=np.float32)[None], max(tie_index, 1))
    x = interpolate(guides, weights, roots.points, anchor)  # (N, P, 3)
    tie = None
    if tie_index is not None:
        # Blended index by index, a strand rooted near the tie crowds its first tie_index
        # points into the few millimetres it has to go; equal segments forced on those fold
        # it back and forth. Its own path at equal arc steps first, so the lengths below only
        # stretch it; where it passes the tie is kept as a share of its length.
        s = arc_lengths(x)
        tie = s[:, tie_index:tie_index + 1] / np.maximum(s[:, -1:], 1e-9)
        x = cut(x, s[:, -1])
    # Blending guides that point different ways shortens the strand (a chord of their
    # directions): give it back the blend of their lengths.
    follow_the_leader(x, weights.blend(arc_lengths(guides)[:, -1]) / (n_points - 1))
    x = _detail(look, x, roots, tie, dense_rng)  # resampled to equal arc steps last
    # Equal segments: follow-the-leader evens out what chords at bends leave; the collision
    # pass keeps them equal.
    rest = (arc_lengths(x)[:, -1] / (n_points - 1)).astype(np.float32)
    follow_the_leader(x, rest)
    settle(x, grid, rest)
    return Hairstyle.from_dense(x, root_uv=roots.uv.astype(np.float32))


def _detail(look: Look, x: np.ndarray, roots: Roots, tie: np.ndarray | None,
            rng: np.random.Generator) -> np.ndarray:
    """Clumps, curls or waves, a ponytail's spread, frizz, then uneven tips, on (N, P, 3).

    Clumping comes before curling (as in Blender's node order), and on strands not yet cut to
    their uneven lengths: a clump's strands then coil in step, point for point, instead of
    their phases drifting apart and the blend of their coils flattening them. tie: for a
    ponytail, the (N, 1) share of each strand's length at which it passes the tie.
    """
    p = look.draw
    n = len(x)
    clumps = max(1, min(n, round(p.clumps * n / 10_000)))
    centre, member = _clumps(look, roots, clumps, rng)
    s = arc_lengths(x)  # (N, P)
    along = s / np.maximum(s[:, -1:], 1e-9)
    x = detail.clump(x, centre[member], p.clump * along ** p.clump_shape)

    s = arc_lengths(x)
    offsets = []  # (radius, angle), each (N, P), in the strand's transport frame
    if p.curl is not None:
        radius, turns = look.curl()
        # A clump coils together: one phase per clump.
        phase = rng.uniform(0.0, 2 * np.pi, clumps)[member] + rng.normal(0.0, 0.3, n)
        angle = phase[:, None] + 2 * np.pi * turns * s / look.axis_length()
        r = radius * rng.uniform(0.85, 1.15, n)[:, None] * detail.ramp(s, p.curl.start)
        offsets.append((r, angle))
    if p.wave is not None:
        # Hair waves in sheets: the phase is a smooth field over the scalp.
        phase = np.pi * _smooth_field(rng, roots.uv, WAVE_SHEET) + rng.normal(0.0, 0.2, n)
        wave = np.sin(phase[:, None] + 2 * np.pi * s / p.wave.wavelength)
        amp = p.wave.amplitude * rng.uniform(0.8, 1.2, n)[:, None] * detail.ramp(s, p.wave.start)
        offsets.append((amp * wave, np.zeros_like(s)))
    if tie is not None:  # each strand keeps its own place in the bundle below the tie
        before, after = TIE_SPREAD
        past = s - tie * s[:, -1:]
        before = np.minimum(before, tie * s[:, -1:])  # from the root at the earliest
        spread = np.sqrt(rng.uniform(0.0, 1.0, (n, 1))) * (p.tie.radius + p.tie.flare * np.maximum(past, 0.0))
        angle = np.broadcast_to(rng.uniform(0, 2 * np.pi, (n, 1)), s.shape)
        offsets.append((spread * detail.ramp(past + before, before + after), angle))
    if offsets:
        side = np.cross(x[:, 1] - x[:, 0], roots.normals.astype(np.float32))  # along the skin
        x = detail.frame_offset(x, side, offsets)

    x = detail.frizz(x, rng, p.frizz * rng.uniform(0.5, 1.5, n), along)
    x = cut(x, arc_lengths(x)[:, -1] * (1 - p.length_jitter * rng.uniform(0.0, 1.0, n)))
    return cut_below(x, look.cut_height) if p.cut is not None else x


def _smooth_field(rng: np.random.Generator, uv: np.ndarray, frequency: float) -> np.ndarray:
    """(N,) smooth random field over (N, 2) uv, about unit amplitude: four plane waves of
    `frequency` cycles per uv unit in random directions."""
    angle = rng.uniform(0.0, 2 * np.pi, 4)
    d = np.column_stack([np.cos(angle), np.sin(angle)])  # (4, 2)
    return np.cos(2 * np.pi * frequency * uv @ d.T + rng.uniform(0, 2 * np.pi, 4)).sum(1) / 2


def _clumps(look: Look, roots: Roots, count: int,
            rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    """(count,) clump centres (dense strand indices) at jittered scalp sites, and (N,) each
    strand's clump: the nearest centre in its own interpolation group."""
    sites = jittered_uv(count, rng)
    key = lambda uv, pts: np.column_stack([uv, GROUP_GAP * look.group(pts)])  # noqa: E731
    strands = key(roots.uv, roots.points)  # (N, 3)
    _, centre = cKDTree(strands).query(key(sites, canonical_scalp().from_uv(sites).points))
    _, member = cKDTree(strands[centre]).query(strands)
    return centre, member
