"""tests/vectors/align.json: `tress align` (up and front guessed, no yaw: the page's fit) on the
hairutil fixtures and a partial swatch of one, for web/src/hair/align.ts and conform.ts to match.

Each case has the file's strands as read (float32, file units), the fit (axes, scale, rotation,
translation, roots' distance before conforming), the similarity-moved strands (float32, what
conform starts from), the conformed strands in float64 (tress.placement.conform's three steps on them, as
align(conform=True) runs them), their root uv, the coverage and the warnings.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from tress import formats
from tress.core.hairstyle import Hairstyle
from tress.head.sdf import CANONICAL_HEAD
from tress.placement import conform
from tress.placement.align import align
from tress_export.vectors import encode

FIXTURES = Path(__file__).resolve().parents[2] / "tests" / "fixtures" / "hairutil"
SWATCH = 20  # strands of the partial case: Curly_100's first root and its nearest neighbours


def _fixtures() -> dict[str, Hairstyle]:
    bangs = formats.read(FIXTURES / "Bangs_100.data")
    curly = formats.read(FIXTURES / "Curly_100.ply")
    near = np.argsort(np.linalg.norm(curly.roots - curly.roots[0], axis=1))[:SWATCH]
    return {"Bangs_100.data": bangs, "Curly_100.ply": curly,
            f"Curly_100.ply, {SWATCH} strands": curly.subset(np.sort(near))}


def _case(name: str, hair: Hairstyle) -> dict:
    fit = align(hair, up="auto", front="auto")
    moved = fit.hairstyle
    points = moved.points.astype(np.float64)
    points = conform.warp(points, moved.offsets, CANONICAL_HEAD)
    points = conform.place_roots(points, moved.offsets, CANONICAL_HEAD)
    points = conform.push_out(points, moved.offsets, CANONICAL_HEAD)
    conformed = align(hair, up="auto", front="auto", conform=True)
    return {
        "name": name, "offsets": [int(o) for o in hair.offsets], "points": encode(hair.points),
        "up": fit.up, "front": fit.front, "scale": fit.scale,
        "rotation": fit.rotation.ravel().tolist(), "translation": fit.translation.tolist(),
        "root_median_mm": fit.root_distance_mm.median, "root_p95_mm": fit.root_distance_mm.p95,
        "moved": encode(moved.points), "conformed": encode(points),
        "root_uv": encode(conformed.hairstyle.root_uv), "coverage": conformed.coverage,
        "warnings": list(conformed.warnings),
    }


def align_vectors() -> dict:
    return {"spec": "tress.placement.align (up, front auto; no yaw), tress.placement.conform",
            "cases": [_case(name, hair) for name, hair in _fixtures().items()]}
