"""Commands on one hairstyle file: inspect, convert, align, guides, render, and the head mesh."""
from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

from tress import formats
from tress.cli.command import command
from tress.cli.inputs import decomposed, guides_row, resampled

AXES = ["auto", "+x", "-x", "+y", "-y", "+z", "-z"]


def add_commands(sub) -> None:
    from tress.core.guides import METHODS

    p = command(sub, "inspect", _inspect, "strand and point counts, bounding box, mean length")
    p.add_argument("file", type=Path)
    p = command(sub, "convert", _convert, f"convert between formats (read: {', '.join(formats.READ_FORMATS)}; "
                f"write: {', '.join(formats.WRITE_FORMATS)})")
    p.add_argument("input", type=Path)
    p.add_argument("output", type=Path)
    p.add_argument("--resample", type=int, metavar="N", help="resample every strand to N points")
    p = command(sub, "align", _align, "fit a similarity transform putting the roots on the canonical "
                "scalp, then bring roots onto it and hair out of the head by smooth deformations")
    p.add_argument("input", type=Path)
    p.add_argument("output", type=Path)
    p.add_argument("--up", choices=AXES, default="auto",
                   help="the input axis pointing up (auto: against the way the hair hangs)")
    p.add_argument("--front", choices=AXES, default="auto",
                   help="the input axis the face looks along (auto: away from the nape)")
    p.add_argument("--yaw", action="store_true", help="also fit a rotation about +Y")
    p.add_argument("--no-snap", action="store_true",
                   help="keep the pure similarity: do not move roots onto the scalp nor push "
                        "hair out of the head")
    p = command(sub, "guides", _guides, "write k guide strands chosen by a guide method")
    p.add_argument("input", type=Path)
    p.add_argument("output", type=Path)
    p.add_argument("-k", type=int, default=512)
    p.add_argument("--method", choices=METHODS, default="kmedoids")
    p.add_argument("--seed", type=int, default=0)
    p = command(sub, "head", _head, "write the canonical head mesh (OBJ)")
    p.add_argument("output", type=Path)
    p.add_argument("--resolution", type=int, default=128, help="marching-cubes grid per axis")
    p = command(sub, "render", _render, "render a hairstyle to PNG (with the canonical head)")
    p.add_argument("file", type=Path)
    p.add_argument("--out", type=Path, required=True)
    p.add_argument("--views", nargs="+", default=["three_quarter", "side"],
                   choices=["front", "three_quarter", "side", "back"])
    p.add_argument("--color", choices=["tangent", "root"], default="tangent")
    p.add_argument("--max-strands", type=int, help="draw a seeded subset of this many strands")
    p.add_argument("--guides", choices=["show", "hide", "only"], default="show",
                   help="strands flagged as guides: drawn thick on top (show), left out (hide), "
                        "or drawn alone as hair (only)")


def _inspect(args):
    stats = formats.read(args.file).stats()
    lo, hi = stats.bbox_min, stats.bbox_max
    text = "\n".join([
        f"{args.file}",
        f"  strands        {stats.n_strands}" + (f" ({stats.dropped_strands} without length dropped)"
                                                 if stats.dropped_strands else ""),
        f"  points/strand  {stats.min_points}..{stats.max_points}",
        f"  points         {stats.n_points}",
        f"  bbox           ({lo[0]:.4g}, {lo[1]:.4g}, {lo[2]:.4g}) .. ({hi[0]:.4g}, {hi[1]:.4g}, {hi[2]:.4g})",
        f"  mean length    {stats.mean_length:.4g}",
    ])
    return {"file": str(args.file), **stats.as_dict()}, text


def _convert(args):
    hair = formats.read(args.input)
    if args.resample:
        hair = resampled(hair, args.resample)
    formats.write(args.output, hair)
    return {"input": str(args.input), "output": str(args.output), "strands": hair.n_strands,
            "points": hair.n_points}, f"wrote {args.output}: {hair.n_strands} strands"


def _align(args):
    from tress.placement.align import align
    from tress.placement.shape import shape_report

    source = formats.read(args.input)
    result = align(source, up=args.up, front=args.front, yaw=args.yaw, conform=not args.no_snap)
    hair = result.hairstyle
    for doubt in result.warnings:
        print(f"warning: {args.input} may not be a whole hairstyle: {doubt}", file=sys.stderr)
    before, after = shape_report(source, scale=result.scale), shape_report(hair)
    data = {"input": str(args.input), "output": str(args.output), **result.summary(),
            "kinked_before": round(before.kinked_fraction, 4),
            "kinked_after": round(after.kinked_fraction, 4),
            "curvature_ratio": round(after.mean_curvature / before.mean_curvature, 4),
            "root_max_mm_after": round(after.root_max_mm, 3)}
    formats.write(args.output, hair)
    text = "\n".join(f"{k:<22} {v}" for k, v in data.items())
    return data, text


def _guides(args):
    from tress.core.guides import select_guides

    hair = formats.read(args.input)
    spectrum = decomposed(hair)
    guides = select_guides(spectrum.world_low(), args.k, args.method, seed=args.seed,
                           root_uv=spectrum.root_uv)
    out = hair.subset(guides.index)
    out.guide = np.ones(out.n_strands, bool)
    formats.write(args.output, out)
    data = {"input": str(args.input), "output": str(args.output), **guides_row(guides)}
    return data, f"wrote {args.output}: {guides}"


def _head(args):
    from tress.head.sdf import CANONICAL_HEAD

    mesh = CANONICAL_HEAD.mesh(args.resolution)
    mesh.write_obj(args.output)
    return ({"output": str(args.output), "vertices": len(mesh.vertices), "faces": len(mesh.faces)},
            f"wrote {args.output}: {len(mesh.vertices)} vertices, {len(mesh.faces)} faces")


def _render(args):
    from tress.tools.render import render_hairstyle

    hair = formats.read(args.file)
    flagged = np.flatnonzero(hair.guide) if hair.guide is not None else np.zeros(0, np.int64)
    if args.guides != "show" and len(flagged):
        keep = flagged if args.guides == "only" else np.flatnonzero(~hair.guide)
        hair, flagged = hair.subset(keep), np.zeros(0, np.int64)
    render_hairstyle(hair, args.out, views=tuple(args.views), color=args.color,
                     max_strands=args.max_strands, title=args.file.name, guides=flagged)
    return {"file": str(args.file), "output": str(args.out)}, f"wrote {args.out}"
