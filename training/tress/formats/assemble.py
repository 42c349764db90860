"""From parsed arrays to a checked Hairstyle, with errors that point into the file."""
from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager

import numpy as np

from tress.formats.errors import FormatError
from tress.hairstyle import Hairstyle, HairstyleError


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


def first_zero_length(points: np.ndarray, counts: np.ndarray) -> int | None:
    """Index of the first strand of 2+ points whose points all coincide, or None.

    points: (P, 3); counts: (N,) points per strand, summing to P. Single-point strands are not
    reported: readers drop them as "empty roots".
    """
    offsets = np.concatenate([[0], np.cumsum(counts)])
    multi = np.flatnonzero(counts >= 2)
    if len(multi) == 0:
        return None
    moves = np.any(points[1:] != points[:-1], axis=1)           # (P - 1,) segment has length
    moved = np.concatenate([[0], np.cumsum(moves)])             # (P,) moving segments before
    # Strand i's segments are offsets[i] .. offsets[i + 1] - 2.
    still = moved[offsets[multi + 1] - 1] == moved[offsets[multi]]
    return int(multi[np.argmax(still)]) if still.any() else None


def assemble(path, points: np.ndarray, counts: np.ndarray, locations: np.ndarray,
             unit: str = "byte", **extras) -> Hairstyle:
    """Hairstyle from (P, 3) points and (N,) counts; single-point strands are dropped and counted.

    locations: (N,) where each strand starts in the file (byte offset or line, per `unit`), for
    errors. extras: per-strand root_uv / guide / width, indexed like counts.
    Raises FormatError for a zero-length strand, a file without strands, or anything
    Hairstyle.validate rejects.
    """
    counts = np.asarray(counts, np.int64)
    zero = first_zero_length(points, counts)
    if zero is not None:
        raise FormatError(path, locations[zero], f"strand {zero} has zero length (its "
                          f"{counts[zero]} points coincide)", unit)
    with format_errors(path, unit):
        hairstyle = Hairstyle.from_counts(points, counts, drop_single=True, **extras)
        if hairstyle.n_strands == 0:
            raise FormatError(path, None, f"no strands of 2 or more points ({len(counts)} strands "
                              f"in the file, {hairstyle.dropped} of them single-point)", unit)
        return hairstyle.validate()


@contextmanager
def format_errors(path, unit: str = "byte") -> Iterator[None]:
    """Turn a HairstyleError raised in the block into a FormatError naming the file."""
    try:
        yield
    except HairstyleError as error:
        raise FormatError(path, None, str(error), unit) from error
