"""AMD TressFX 4 .tfx guide strands, read only.

Layout from GPUOpen-Effects/TressFX, src/TressFX/TressFXFileFormat.h (struct
TressFXTFXFileHeader) and src/TressFX/TressFXAsset.cpp (TressFXAsset::LoadHairData), little
endian:
    f32 version; u32 numHairStrands; u32 numVerticesPerStrand;
    u32 offsetVertexPosition; u32 offsetStrandUV; u32 offsetVertexUV;
    u32 offsetStrandThickness; u32 offsetVertexColor; u32 reserved[32]     (160 bytes)
Offsets are bytes from the start of the file. Positions are float4 per vertex (xyz, w = 0 for
pinned vertices), numHairStrands x numVerticesPerStrand of them, strand after strand. AMD's
loader refuses versions below 4; Tress reads 4.x. Strand UVs are texture coordinates of the
TressFX scalp mesh, not Tress's scalp map, so they, thickness and colour are not read.
"""
from __future__ import annotations

import math
import struct

import numpy as np

from tress.core.hairstyle import Hairstyle
from tress.formats.assemble import assemble, first_nonfinite
from tress.formats.binary import Reader

_HEADER = struct.Struct("<f7I32I")


def read(data: bytes, path) -> Hairstyle:
    reader = Reader(data, path)
    version, n, k, at = reader.unpack(_HEADER.format, "the header")[:4]
    if not (math.isfinite(version) and 4 <= version < 5):
        reader.fail(f"version {version} is not a TressFX 4.x file", 0)
    if k < 2:
        reader.fail(f"{k} vertices per strand; at least 2 are needed", 8)
    if at < _HEADER.size:
        reader.fail(f"vertex positions at byte {at} overlap the {_HEADER.size}-byte header", 12)
    if 16 * n * k > len(data) - at:
        reader.fail(f"declared {n} strands of {k} vertices need {16 * n * k} bytes of positions "
                    f"at byte {at} but the file has {max(len(data) - at, 0)} there", 4)
    reader.seek(at, "the vertex positions")
    positions = reader.array("<f4", (n * k, 4), "the vertex positions")
    xyz = positions[:, :3]
    bad = first_nonfinite(xyz)
    if bad is not None:
        reader.fail(f"non-finite coordinate {xyz[bad]} (vertex {bad[0]}, axis {'xyz'[bad[1]]})",
                    at + 16 * bad[0] + 4 * bad[1])
    return assemble(path, xyz, np.full(n, k))
