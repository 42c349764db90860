"""Seconds to groom one 10,000-strand hairstyle of each style (`python -m tress.synth`).

The head grid and scalp map are built before timing (once per process, ~0.6 s together), so
each figure is one hairstyle's own cost.
"""
from __future__ import annotations

import time


def bench_styles(n_strands: int = 10_000, seed: int = 0, repeats: int = 1) -> dict[str, float]:
    """{style: best of `repeats` wall-clock seconds of groom(style, seed, n_strands)}."""
    from tress.synth import STYLES, groom

    groom(next(iter(STYLES)), seed, n_strands=10)  # builds the cached head grid and scalp map
    out = {}
    for style in STYLES:
        best = float("inf")
        for _ in range(repeats):
            start = time.perf_counter()
            groom(style, seed, n_strands=n_strands)
            best = min(best, time.perf_counter() - start)
        out[style] = best
    return out

