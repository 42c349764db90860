"""CT2Hair .bin strands (Shen et al. 2023), read only.

Layout, little endian: int32 n; per strand int32 k, then k x 7 float32 (x, y, z, tangent
x, y, z, label). Only positions are kept; CT2Hair scans are in millimetres.
"""
from __future__ import annotations

from tress.core.hairstyle import Hairstyle
from tress.formats.assemble import assemble
from tress.formats.binary import read_counted_strands


def read(data: bytes, path) -> Hairstyle:
    strands = read_counted_strands(data, path, floats_per_point=7)
    return assemble(path, strands.points, strands.counts)
