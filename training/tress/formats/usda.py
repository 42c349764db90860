"""USD ASCII (.usda) BasisCurves for Unreal Engine's groom importer, write only.

The stage holds one Xform "Groom" with the "GroomAPI" applied schema, which is how Unreal's
USD importer recognises a groom (UnrealIdentifiers::GroomAPI; FUsdGroomTranslator::IsGroomPrim),
and under it one BasisCurves "Strands":
    type "linear", wrap "nonperiodic", curveVertexCounts, points,
    widths            per vertex (interpolation "vertex"): hairstyle.width repeated along each
                      strand, else `default_width` (0.0001 m, a 0.1 mm hair);
    primvars:groom_guide    int per curve (interpolation "uniform"), 1 for guide strands;
    primvars:groom_root_uv  float2 per curve (interpolation "uniform"), the scalp uv.
Unreal's UsdToUnreal::ConvertGroomHierarchy (USDGroomConversion.cpp) reads widths from the
curves' widths attribute and takes every primvar named groom_* as the groom attribute of that
name, per strand for uniform interpolation, per vertex for vertex -- the same names as its
Alembic groom schema (groom_guide, groom_root_uv, groom_width). The guide and root-uv primvars
are written only when the hairstyle has them. The stage is upAxis "Y", metersPerUnit 1: Tress's
canonical frame, so align a hairstyle (metres, +Y up) before writing it.
"""
from __future__ import annotations

from typing import BinaryIO

import numpy as np

from tress.hairstyle import DEFAULT_WIDTH, Hairstyle


def write(f: BinaryIO, hairstyle: Hairstyle, path, default_width: float = DEFAULT_WIDTH) -> None:
    counts = hairstyle.counts
    width = np.full(hairstyle.n_strands, default_width, np.float32) if hairstyle.width is None \
        else hairstyle.width
    lo, hi = hairstyle.points.min(axis=0), hairstyle.points.max(axis=0)
    out = [
        "#usda 1.0\n(\n"
        '    defaultPrim = "Groom"\n'
        "    metersPerUnit = 1\n"
        '    upAxis = "Y"\n'
        '    doc = "Written by Tress"\n'
        ")\n\n"
        'def Xform "Groom" (\n    prepend apiSchemas = ["GroomAPI"]\n)\n{\n'
        '    def BasisCurves "Strands"\n    {\n'
        '        uniform token type = "linear"\n'
        '        uniform token wrap = "nonperiodic"\n',
        f"        float3[] extent = [{_tuple(lo)}, {_tuple(hi)}]\n",
        f"        int[] curveVertexCounts = [{', '.join(map(str, counts.tolist()))}]\n",
        f"        point3f[] points = [{', '.join(map(_tuple, hairstyle.points.tolist()))}]\n",
        f"        float[] widths = [{_floats(np.repeat(width, counts))}] (\n"
        '            interpolation = "vertex"\n        )\n',
    ]
    if hairstyle.guide is not None:
        guide = ", ".join(map(str, hairstyle.guide.astype(int).tolist()))
        out.append(f"        int[] primvars:groom_guide = [{guide}] (\n"
                   '            interpolation = "uniform"\n        )\n')
    if hairstyle.root_uv is not None:
        uv = ", ".join("(%.9g, %.9g)" % tuple(p) for p in hairstyle.root_uv.tolist())
        out.append(f"        float2[] primvars:groom_root_uv = [{uv}] (\n"
                   '            interpolation = "uniform"\n        )\n')
    out.append("    }\n}\n")
    f.write("".join(out).encode("ascii"))


def _tuple(p) -> str:
    return "(%.9g, %.9g, %.9g)" % tuple(p)


def _floats(values: np.ndarray) -> str:
    return ", ".join("%.9g" % v for v in values.tolist())
