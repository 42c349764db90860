"""Strand detail on dense hair, after Blender's hair node groups: Curl, Clump, Frizz.

Every operation takes and returns (N, P, 3) float32 strands and never moves a root. Curls,
waves and a ponytail's bundle spread are offsets in each strand's rotation-minimising frame
(curves.transport_frames), so they follow the strand wherever it bends.
"""
from __future__ import annotations

import numpy as np

from tress.core.curves import transport_frames


def ramp(s: np.ndarray, start: np.ndarray) -> np.ndarray:
    """Smoothstep from 0 at s = 0 to 1 at s = start: (N, P) from (N, P) s and a scalar or
    (N, 1) start."""
    t = np.clip(s / np.maximum(start, 1e-9), 0.0, 1.0)
    return t * t * (3 - 2 * t)


def frame_offset(x: np.ndarray, side: np.ndarray, offsets) -> np.ndarray:
    """x + sum of radius (cos(angle) U + sin(angle) V) over `offsets`, a list of (radius,
    angle) pairs of (N, P) arrays, in the transport frame whose U starts along side (N, 3).

    A turning angle is a curl (a helix around the path); a fixed angle with a signed,
    oscillating radius is a planar wave; a fixed angle and radius shifts the strand sideways.
    """
    u, v = transport_frames(x, side)
    for radius, angle in offsets:
        r = radius.astype(np.float32)[..., None]
        a = angle.astype(np.float32)[..., None]
        x = x + r * (np.cos(a) * u + np.sin(a) * v)
    return x


def helix_axis(length: np.ndarray, radius: np.ndarray, turns: np.ndarray) -> np.ndarray:
    """Axis length of a helix of arc `length` winding `turns` times at `radius` (all (N,)):
    the arc is sqrt(axis^2 + (2 pi r turns)^2)."""
    return np.sqrt(np.maximum(length ** 2 - (2 * np.pi * radius * turns) ** 2, 0.0))


def wave_stretch(amplitude, wavelength) -> np.ndarray:
    """Arc length per unit of axis of the planar wave a sin(2 pi s / wavelength): the mean of
    sqrt(1 + (a k cos)^2) over a period, k = 2 pi / wavelength (64-point midpoint rule, exact
    to 1e-6 for the slopes hair has)."""
    theta = (np.arange(64) + 0.5) * (2 * np.pi / 64)
    slope = 2 * np.pi * np.asarray(amplitude) / np.asarray(wavelength)
    return np.sqrt(1 + (np.multiply.outer(slope, np.cos(theta))) ** 2).mean(axis=-1)


def clump(x: np.ndarray, centre: np.ndarray, amount: np.ndarray) -> np.ndarray:
    """Pull each strand toward its clump's centre strand: x + amount (x[centre] - x).

    centre: (N,) index of each strand's centre strand; amount: (N, P) in [0, 1], zero at the
    root (Blender's Clump "shape": the tips gather, the roots stay spread)."""
    return x + amount.astype(np.float32)[..., None] * (x[centre] - x)


def frizz(x: np.ndarray, rng: np.random.Generator, amount: np.ndarray,
          along: np.ndarray) -> np.ndarray:
    """Fly-away tips: each strand bends toward its own random direction, by amount (N,)
    metres at the tip, growing with the square of `along` (N, P) in [0, 1] (0 at the root)."""
    direction = rng.normal(size=(len(x), 3)).astype(np.float32) / np.sqrt(3.0, dtype=np.float32)
    bend = (amount[:, None] * along ** 2).astype(np.float32)
    return x + bend[..., None] * direction[:, None]
