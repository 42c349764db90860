"""USC-HairSalon .data strands (Hu et al. 2015), read and write.

Layout, little endian: int32 n_strands; per strand int32 n_points, then n_points x 3 float32.
The dataset stores one strand per scalp cell and bald cells as single-point "empty roots";
those are dropped on read and counted in Hairstyle.dropped.
"""
from __future__ import annotations

from typing import BinaryIO

import numpy as np

from tress.core.hairstyle import Hairstyle
from tress.formats.assemble import assemble
from tress.formats.binary import read_counted_strands


def read(data: bytes, path) -> Hairstyle:
    strands = read_counted_strands(data, path, floats_per_point=3)
    return assemble(path, strands.points, strands.counts)


def write(f: BinaryIO, hairstyle: Hairstyle, path) -> None:
    # One int32/float32 word array for the whole file: counts sit before each strand's points.
    n, counts = hairstyle.n_strands, hairstyle.counts
    words = np.empty(1 + n + 3 * hairstyle.n_points, "<i4")
    count_at = 1 + np.arange(n) + 3 * hairstyle.offsets[:-1]
    is_point = np.ones(len(words), bool)
    is_point[0] = is_point[count_at] = False
    words[0] = n
    words[count_at] = counts
    words[is_point] = hairstyle.points.astype("<f4").reshape(-1).view("<i4")
    f.write(words.tobytes())
