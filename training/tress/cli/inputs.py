"""What several commands do to the hairstyle file they read: resample it, split it, check its frame."""
from __future__ import annotations

import sys

import numpy as np

from tress.core.hairstyle import Hairstyle

OFF_SCALP_M = 0.01  # roots a median 1 cm or more off the canonical scalp: not in Tress's frame


def resampled(hair: Hairstyle, n: int) -> Hairstyle:
    if np.all(hair.counts == n):
        return hair
    return hair.resample(n)


def decomposed(hair: Hairstyle):
    from tress.core.spectral import DEFAULT, decompose

    hair = resampled(hair, DEFAULT.n_points)
    if hair.root_uv is None:
        _warn_if_off_scalp(hair)
    return decompose(hair)


def _scalp_offset(hair: Hairstyle) -> float:
    """Median distance of the roots from the canonical scalp, in the file's units."""
    from tress.head.sdf import CANONICAL_HEAD

    return float(np.median(np.abs(CANONICAL_HEAD.sdf(hair.roots.astype(np.float64)))))


def on_canonical_scalp(hair: Hairstyle) -> bool:
    """Whether the file is in Tress's frame (metres, roots on the scalp): only then are its
    distances known to be metres."""
    return _scalp_offset(hair) <= OFF_SCALP_M


def _warn_if_off_scalp(hair: Hairstyle) -> None:
    off = _scalp_offset(hair)
    if off > OFF_SCALP_M:
        print(f"warning: roots lie a median {off * 1e3:.0f} mm from the canonical scalp; "
              "scalp uv (and grid guides) are meaningful after `tress align`", file=sys.stderr)


def guides_row(guides) -> dict:
    return {"method": guides.method, "k": len(guides), "chamfer": guides.loss,
            "seconds": round(guides.seconds, 4), "exact": guides.exact}
