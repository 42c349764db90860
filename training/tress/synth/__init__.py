"""Procedural hairstyles: guide curves grown on the canonical scalp, interpolated to dense
strands, then clumped, waved, curled and frizzed (docs/synth.md).

    groom(style, seed, n_strands=10_000, n_points=100) -> Hairstyle
    STYLES: dict[str, StyleSpec]     the styles and the ranges each seed draws from
    bench_styles() -> {style: seconds} for a 10,000-strand hairstyle of each style
"""
from __future__ import annotations

from tress.core.hairstyle import Hairstyle
from tress.synth import pipeline
from tress.synth.bench import bench_styles
from tress.synth.measure import curl_energy
from tress.synth.styles import STYLES, StyleSpec

__all__ = ["STYLES", "StyleSpec", "groom", "bench_styles", "curl_energy"]


def groom(style: str, seed: int, n_strands: int = 10_000, n_points: int = 100) -> Hairstyle:
    """A (n_strands, n_points) Hairstyle of `style`, the same for the same (style, seed).

    root_uv holds each root's canonical scalp uv; guide is unset (the guides that shaped the
    hair are not among its strands). Raises ValueError for an unknown style or a strand or
    point count out of range.
    """
    if style not in STYLES:
        raise ValueError(f"Unknown style {style!r}; expected one of {', '.join(STYLES)}")
    if isinstance(n_strands, bool) or int(n_strands) != n_strands or not (
            1 <= n_strands <= pipeline.MAX_STRANDS):
        raise ValueError(f"n_strands must be an integer in [1, {pipeline.MAX_STRANDS:,}], "
                         f"got {n_strands}")
    if isinstance(n_points, bool) or int(n_points) != n_points or not 4 <= n_points <= 1000:
        raise ValueError(f"n_points must be an integer in [4, 1000], got {n_points}")
    return pipeline.groom(STYLES[style], style, int(seed), int(n_strands), int(n_points))
