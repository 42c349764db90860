"""USD ASCII (.usda) grooms for Unreal Engine's groom importer, Blender and usd-core (write).

The stage holds one Xform "Groom" with the "GroomAPI" applied schema, which is how Unreal's
USD importer recognises a groom (UnrealIdentifiers::GroomAPI; FUsdGroomTranslator::IsGroomPrim),
and under it a BasisCurves "Strands" with the dense strands and, when the hairstyle flags guide
strands, a BasisCurves "Guides" with those, each in hairstyle order:
    type "linear", wrap "nonperiodic", extent, curveVertexCounts, points,
    widths            per vertex: the strand's width (else `default_width`, a 0.1 mm hair) at
                      the root, tapering linearly to TIP_WIDTH of it at the tip;
    primvars:groom_id             int per curve, the strand's index in the hairstyle;
    primvars:groom_guide          int per curve, 1 in "Guides", 0 in "Strands" (with guides);
    primvars:groom_root_uv        float2 per curve, the scalp uv (when the hairstyle has it);
    primvars:groom_closest_guides float3 per dense curve, the groom_id of its closest guides,
    primvars:groom_guide_weights  float3 per dense curve, their weights (tress.core.closest_guides:
                                  `closest` where given, a generated hairstyle's blend weights;
                                  else the rule from the roots).
Per curve is interpolation "uniform". Unreal's UsdToUnreal::ConvertGroomHierarchy
(USDGroomConversion.cpp) walks the groom prim's children, reads the curves' widths attribute and
takes every primvar named groom_* as the groom attribute of that name, in the types int, float,
float2 and float3 only: the guide triplets are float3, which is the type its groom builder reads
them in (FVector3f, indices of groom_id) -- the Alembic groom schema's names and arity. The stage
is upAxis "Y", metersPerUnit 1: Tress's canonical frame, so align a hairstyle (metres, +Y up)
before writing it. web/src/io/usda.ts writes the same bytes.
"""
from __future__ import annotations

from typing import BinaryIO

import numpy as np

from tress.core.closest_guides import ClosestGuides, closest_guides
from tress.formats.errors import FormatError
from tress.core.hairstyle import DEFAULT_WIDTH, Hairstyle

TIP_WIDTH = 0.25  # tip width over root width: hair thins towards its tip


def write(f: BinaryIO, hairstyle: Hairstyle, path, default_width: float = DEFAULT_WIDTH,
          closest: ClosestGuides | None = None) -> None:
    """closest: the dense strands' closest guides (a generated hairstyle's, from its blend
    weights); None: tress.core.closest_guides' rule."""
    width = np.full(hairstyle.n_strands, default_width, np.float32) if hairstyle.width is None \
        else hairstyle.width
    near = closest_guides(hairstyle) if closest is None else _checked(closest, hairstyle, path)
    header = ("#usda 1.0\n(\n"
              '    defaultPrim = "Groom"\n'
              "    metersPerUnit = 1\n"
              '    upAxis = "Y"\n'
              '    doc = "Written by Tress"\n'
              ")\n\n"
              'def Xform "Groom" (\n    prepend apiSchemas = ["GroomAPI"]\n)\n{\n')
    prims = []
    if near is None:
        prims.append(_curves("Strands", hairstyle, np.arange(hairstyle.n_strands), width))
    else:
        if len(near.strand):  # `tress guides` writes guides alone
            prims.append(_curves("Strands", hairstyle, near.strand, width, near))
        prims.append(_curves("Guides", hairstyle, np.flatnonzero(hairstyle.guide), width))
    f.write((header + "\n".join(prims) + "}\n").encode("ascii"))


def _checked(closest: ClosestGuides, hairstyle: Hairstyle, path) -> ClosestGuides:
    """`closest`, after checking it describes this hairstyle's strands and guides."""
    guide = np.zeros(hairstyle.n_strands, bool) if hairstyle.guide is None else hairstyle.guide
    if not guide.any():
        raise FormatError(path, None, "closest guides were given for a hairstyle without guide strands")
    if not np.array_equal(closest.strand, np.flatnonzero(~guide)):
        raise FormatError(path, None, "closest guides must list every dense (not guide) strand, in order")
    m = len(closest.strand)
    if closest.guides.shape != (m, 3) or closest.weights.shape != (m, 3):
        raise FormatError(path, None, f"Expected closest guides and weights of shape ({m}, 3), got "
                          f"{closest.guides.shape} and {closest.weights.shape}")
    if np.any(closest.guides < 0) or np.any(closest.guides >= len(guide)) or not guide[closest.guides].all():
        raise FormatError(path, None, "closest guides must be indices of guide strands")
    return closest


def _curves(name: str, hairstyle: Hairstyle, index: np.ndarray, width: np.ndarray, near=None) -> str:
    """One BasisCurves of the strands at `index`; `near` (closest_guides) for dense strands."""
    part = hairstyle.subset(index)
    lo, hi = part.points.min(axis=0), part.points.max(axis=0)
    counts = part.counts
    out = [f'    def BasisCurves "{name}"\n    {{\n'
           '        uniform token type = "linear"\n'
           '        uniform token wrap = "nonperiodic"\n',
           f"        float3[] extent = [{_tuples(np.stack([lo, hi]))}]\n",
           f"        int[] curveVertexCounts = [{', '.join(map(str, counts.tolist()))}]\n",
           f"        point3f[] points = [{_tuples(part.points)}]\n",
           f"        float[] widths = [{_floats(tapered(width[index], counts))}] (\n"
           '            interpolation = "vertex"\n        )\n',
           _uniform("int[]", "groom_id", ", ".join(map(str, index.tolist())))]
    if hairstyle.guide is not None:
        out.append(_uniform("int[]", "groom_guide", ", ".join(map(str, part.guide.astype(int).tolist()))))
    if hairstyle.root_uv is not None:
        out.append(_uniform("float2[]", "groom_root_uv", _tuples(part.root_uv)))
    if near is not None:
        out.append(_uniform("float3[]", "groom_closest_guides", _tuples(near.guides)))
        out.append(_uniform("float3[]", "groom_guide_weights", _tuples(near.weights)))
    out.append("    }\n")
    return "".join(out)


def tapered(width: np.ndarray, counts: np.ndarray) -> np.ndarray:
    """(P,) float32 per-vertex widths: each strand's width at its root, falling linearly with
    the point index to TIP_WIDTH of it at the tip. width (N,), counts (N,)."""
    strand = np.repeat(np.arange(len(counts)), counts)
    start = np.concatenate([[0], np.cumsum(counts)[:-1]])
    t = (np.arange(counts.sum()) - start[strand]) / (counts[strand] - 1)
    return (width[strand].astype(np.float64) * (1 - (1 - TIP_WIDTH) * t)).astype(np.float32)


def _uniform(kind: str, name: str, values: str) -> str:
    return (f"        {kind} primvars:{name} = [{values}] (\n"
            '            interpolation = "uniform"\n        )\n')


def _tuples(rows: np.ndarray) -> str:
    """(n, d) values as "(a, b, c), ..." with %.9g; one % over all of them (a call per value
    would take most of the writer's time)."""
    rows = np.asarray(rows)
    row = "(" + ", ".join(["%.9g"] * rows.shape[1]) + ")"
    return ", ".join([row] * len(rows)) % tuple(rows.ravel().tolist())


def _floats(values: np.ndarray) -> str:
    return ", ".join(["%.9g"] * len(values)) % tuple(values.tolist())
