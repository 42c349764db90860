"""From parsed arrays to a checked Hairstyle, with errors that point into the file."""
from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager

import numpy as np

from tress.core.hairstyle import Hairstyle, HairstyleError
from tress.formats.errors import FormatError


def first_nonfinite(values: np.ndarray) -> tuple[int, ...] | None:
    """Index of the first value (row-major) that is not a finite float32, or None.

    NaN, inf and, in float64 input parsed from text, values that round to inf as float32 all
    count.
    """
    with np.errstate(over="ignore", invalid="ignore"):  # overflow and (signalling) NaNs: sought
        bad = ~np.isfinite(values.astype(np.float32))
    if not bad.any():
        return None
    return tuple(int(i) for i in np.unravel_index(np.argmax(bad), bad.shape))


def assemble(path, points: np.ndarray, counts: np.ndarray, unit: str = "byte", **extras) -> Hairstyle:
    """Hairstyle from (P, 3) points and (N,) counts; strands without length (single-point, or
    all points coinciding) are dropped and counted.

    extras: per-strand root_uv / guide / width, indexed like counts. Raises FormatError for a
    file without strands of nonzero length, or anything Hairstyle.validate rejects.
    """
    counts = np.asarray(counts, np.int64)
    with format_errors(path, unit):
        hairstyle = Hairstyle.from_counts(points, counts, drop_empty=True, **extras)
        if hairstyle.n_strands == 0:
            raise FormatError(path, None, f"no strands of nonzero length ({len(counts)} strands "
                              f"in the file, {hairstyle.dropped} of them single-point or "
                              "zero-length)", unit)
        return hairstyle.validate()


@contextmanager
def format_errors(path, unit: str = "byte") -> Iterator[None]:
    """Turn a HairstyleError raised in the block into a FormatError naming the file."""
    try:
        yield
    except HairstyleError as error:
        raise FormatError(path, None, str(error), unit) from error
