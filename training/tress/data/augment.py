"""The paper's augmentation (appendix D): random horizontal flips and scales in [0.95, 1.1].

Both act on strands in the representation, so nothing is re-decomposed:
- mirror: reflect x about the head's symmetry plane. Roots go to their mirror images (still on
  the scalp, u -> 1 - u by construction of the scalp map); the root-centred low-pass curves and
  the DCT coefficients of the derivative are linear in the strand, so their x rows change sign.
- scale: the root-centred strand shapes (low curves and curl coefficients) scale by s; the roots
  stay where they are, on the scalp, so hair grows longer or shorter and curls wider or tighter.
"""
from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from tress.head.sdf import CANONICAL_HEAD

SCALE_RANGE = (0.95, 1.1)  # the paper's range


@dataclass(frozen=True)
class Strands:
    """A set of strands in the representation (S strands).

    root_uv (S, 2); root (S, 3); low (S, 16, 3); high (S, 32, 3); float32.
    """

    root_uv: np.ndarray
    root: np.ndarray
    low: np.ndarray
    high: np.ndarray


def mirror(strands: Strands) -> Strands:
    """Reflect x about the head's symmetry plane; mirror(mirror(s)) == s."""
    flip = np.array([-1.0, 1.0, 1.0], np.float32)
    uv = strands.root_uv.copy()
    uv[:, 0] = 1.0 - uv[:, 0]
    return Strands(root_uv=uv, root=CANONICAL_HEAD.mirror_x(strands.root).astype(np.float32),
                   low=strands.low * flip, high=strands.high * flip)


def scale(strands: Strands, factor: float) -> Strands:
    """Scale the strand shapes (not the roots) by `factor`."""
    if not np.isfinite(factor) or factor <= 0:
        raise ValueError(f"scale factor must be positive and finite, got {factor}")
    f = np.float32(factor)
    return replace(strands, low=strands.low * f, high=strands.high * f)


def random_augment(strands: list[Strands], rng: np.random.Generator,
                   allow_mirror: bool = True) -> list[Strands]:
    """One draw of (flip, scale) applied alike to every set of one hairstyle (the flip drawn
    either way, so the scales are the same with and without allow_mirror)."""
    flip = bool(rng.random() < 0.5) and allow_mirror
    factor = float(rng.uniform(*SCALE_RANGE))
    return [scale(mirror(s) if flip else s, factor) for s in strands]
