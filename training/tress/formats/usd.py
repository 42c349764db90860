"""USD stages (.usda, .usdc, .usdz) read with Pixar's usd-core: every curves prim's strands.

Every prim of a UsdGeomCurves schema (BasisCurves, NurbsCurves, HermiteCurves) under the stage's
pseudo-root is read, in stage order, its points moved by the prim's local-to-world transform
at the earliest time code, then by the stage's metersPerUnit into metres and, on a "Z" up stage,
turned to +Y up: (x, y, z) -> (x, z, -y), the inverse of the turn a Z-up tool such as Blender
puts on an imported Y-up stage. So a Tress groom that went through Blender comes back in
Tress's frame. Control points are taken as the strand's points: exact for linear curves and
Catmull-Rom, the hull of B-spline and NURBS curves. Per strand, from the primvars of Unreal's
naming where present: groom_guide (guide flags), groom_root_uv (root_uv), and the root widths
(width, in metres). With groom_id on every curve, a permutation of 0..N-1 as Tress writes it,
the strands are put back in that order.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from tress.core.hairstyle import Hairstyle, HairstyleError
from tress.formats.errors import FormatError


def read_path(path) -> Hairstyle:
    """The hairstyle in the USD file at `path`; FormatError for one usd-core cannot open or
    one without curves."""
    from pxr import Tf, Usd, UsdGeom  # a slow import: only for USD files

    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"No such file: {path}")
    try:
        stage = Usd.Stage.Open(str(path), Usd.Stage.LoadAll)
    except Tf.ErrorException as exc:
        raise FormatError(path, None, f"usd-core cannot open it: {_first_line(exc)}") from None
    if stage is None:
        raise FormatError(path, None, "usd-core cannot open it")
    prims = [p for p in Usd.PrimRange.Stage(stage, Usd.TraverseInstanceProxies())
             if p.IsA(UsdGeom.Curves)]
    if not prims:
        kinds = sorted({p.GetTypeName() or "untyped" for p in stage.Traverse()})
        raise FormatError(path, None, "no curves in the stage (no BasisCurves, NurbsCurves or "
                          f"HermiteCurves prim; it holds {', '.join(kinds) or 'no prims'})")
    scale = UsdGeom.GetStageMetersPerUnit(stage)
    z_up = UsdGeom.GetStageUpAxis(stage) == UsdGeom.Tokens.z
    parts = [_curves(path, prim, Usd.TimeCode.EarliestTime(), scale, z_up) for prim in prims]
    counts = np.concatenate([p["counts"] for p in parts])
    extras = {}
    for name in ("guide", "root_uv", "width", "groom_id"):
        values = [p[name] for p in parts]
        if all(v is not None for v in values):
            extras[name] = np.concatenate(values)
    order = extras.pop("groom_id", None)
    try:
        hair = Hairstyle.from_counts(np.concatenate([p["points"] for p in parts]), counts,
                                     drop_empty=False, **extras)
        if order is not None and np.array_equal(np.sort(order), np.arange(len(order))):
            hair = hair.subset(np.argsort(order))
        return Hairstyle.from_counts(hair.points, hair.counts, root_uv=hair.root_uv,
                                     guide=hair.guide, width=hair.width).validate()
    except HairstyleError as exc:
        raise FormatError(path, None, str(exc)) from None


def _curves(path: Path, prim, time, scale: float, z_up: bool) -> dict:
    """One curves prim's counts, world points (metres, +Y up) and per-curve extras."""
    from pxr import UsdGeom

    curves = UsdGeom.Curves(prim)
    counts = np.asarray(curves.GetCurveVertexCountsAttr().Get(time) or [], np.int64)
    points = np.asarray(curves.GetPointsAttr().Get(time) or [], np.float64).reshape(-1, 3)
    where = f"{prim.GetPath()}"
    if counts.sum() != len(points) or np.any(counts < 0):
        raise FormatError(path, None, f"{where}: curveVertexCounts sum to {counts.sum()} but "
                          f"there are {len(points)} points")
    if not np.isfinite(points).all():
        raise FormatError(path, None, f"{where}: a point is not finite")
    matrix = np.asarray(UsdGeom.Xformable(prim).ComputeLocalToWorldTransform(time), np.float64)
    points = (points @ matrix[:3, :3] + matrix[3, :3]) * scale  # USD matrices act on row vectors
    if z_up:
        points = np.stack([points[:, 0], points[:, 2], -points[:, 1]], axis=1)
    primvars = UsdGeom.PrimvarsAPI(prim)
    guide = _per_curve(primvars, "groom_guide", counts)
    return {"counts": counts, "points": points.astype(np.float32),
            "guide": None if guide is None else guide.reshape(-1) == 1,
            "root_uv": _per_curve(primvars, "groom_root_uv", counts),
            "groom_id": _per_curve(primvars, "groom_id", counts),
            "width": _root_widths(curves, counts, time, scale)}


def _per_curve(primvars, name: str, counts: np.ndarray):
    """A uniform (or constant) primvar as one value per curve, else None."""
    primvar = primvars.GetPrimvar(name)
    if not primvar or not primvar.HasValue():
        return None
    values = np.asarray(primvar.ComputeFlattened())
    if primvar.GetInterpolation() == "constant" and len(values) == 1:
        return np.repeat(values, len(counts), axis=0)
    return values if len(values) == len(counts) else None


def _root_widths(curves, counts: np.ndarray, time, scale: float):
    """(N,) float32 width at each strand's root in metres, from widths of any interpolation."""
    widths = curves.GetWidthsAttr().Get(time)
    if widths is None or len(widths) == 0:
        return None
    widths = np.asarray(widths, np.float64) * scale
    interpolation = curves.GetWidthsInterpolation()
    if interpolation == "constant" or len(widths) == 1:
        return np.full(len(counts), widths[0], np.float32)
    if len(widths) == counts.sum():
        return widths[np.concatenate([[0], np.cumsum(counts)[:-1]])].astype(np.float32)
    return widths.astype(np.float32) if len(widths) == len(counts) else None


def _first_line(exc: Exception) -> str:
    return str(exc).strip().splitlines()[-1] if str(exc).strip() else type(exc).__name__
