"""Commands that generate with onnxruntime from the model package: generate, and the edits
densify, recurl and vary."""
from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

from tress import formats
from tress.cli.command import command
from tress.core.hairstyle import Hairstyle
from tress.runtime.generate import Recipe


def add_commands(sub) -> None:
    r = Recipe
    p = command(sub, "generate", _generate, "generate a hairstyle with onnxruntime from the model "
                "package; writes FILE and FILE.recipe.json")
    p.add_argument("--recipe", type=Path, help="regenerate a recipe (other options ignored)")
    p.add_argument("--seed", type=int, default=r.seed)
    p.add_argument("--strands", type=int, default=r.strands)
    p.add_argument("--curliness", type=float, default=r.curliness)
    p.add_argument("--curl-seed", type=int, default=r.curl_seed)
    p.add_argument("--temperature", type=float, default=r.temperature)
    p.add_argument("--guides", type=int, default=r.guides)
    p.add_argument("--style", default=r.style, help="a style of the package (e.g. curly), any of "
                   "them, or prior: the paper's N(0, I)")
    p.add_argument("--models", type=Path, help="the model package (default: $TRESS_MODELS or "
                   "the repository's web/public/models)")
    guides = p.add_mutually_exclusive_group()
    guides.add_argument("--with-guides", dest="guides_out", action="store_const", const=True,
                        help="also write the guides in formats that do not flag them (after the "
                        "strands, as strands; .usda and the page's save write them by default)")
    guides.add_argument("--without-guides", dest="guides_out", action="store_const", const=False,
                        help="leave the guides out of a .usda (the dense strands alone)")
    p.add_argument("--workers", type=int, default=0,
                   help="strand chunks run in parallel (0: one per CPU core)")
    p.add_argument("--out", type=Path, required=True, help="any writable format")

    p = _edit_command(sub, "densify", "grow a full hairstyle from guide curves (a groom's flagged "
                      "guides, else every curve): dense strands from the model, the guides kept")
    p.add_argument("--strands", type=int, default=10_000)
    p.add_argument("--seed", type=int, default=0, help="the dense roots")
    p = _edit_command(sub, "recurl", "keep a hairstyle's strands without their curls and curl them anew")
    p.add_argument("--own-curls", action="store_true", help="keep the hairstyle's own curls, "
                   "scaled by --curliness, instead of new ones")
    p.add_argument("--style", default="prior", help="the new curls of a style of the package "
                   "(e.g. curly, coily, wavy; any: of a style drawn at --curl-seed), or prior: "
                   "the curls the hairstyle's own encoding asks for (default)")
    p = _edit_command(sub, "vary", "a new hairstyle near a given one: its encoding + temperature x noise")
    p.add_argument("--temperature", type=float, default=0.3)
    p.add_argument("--seed", type=int, default=0, help="the noise and the roots")
    p.add_argument("--strands", type=int, help="default: as many as the input")


def _edit_command(sub, name: str, help: str):
    """The options every edit shares: an input file, its output, the curls and the package."""
    p = command(sub, name, _edit, help)
    p.add_argument("input", type=Path, help="any readable format, in any frame (fitted to the "
                   "head first, as tress align)")
    p.add_argument("--out", type=Path, required=True, help="any writable format")
    p.add_argument("--curl-seed", type=int, default=0)
    p.add_argument("--curliness", type=float, default=1.0)
    p.add_argument("--no-align", action="store_true", help="the input is in Tress's frame already")
    p.add_argument("--models", type=Path, help="the model package (default: as tress generate)")
    p.add_argument("--workers", type=int, default=0, help="as tress generate")
    return p


def _generate(args):
    from tress.runtime.generate import Recipe, generate
    from tress.runtime.package import ModelPackage

    if args.recipe:
        recipe = Recipe.read(args.recipe)
    else:
        recipe = Recipe(seed=args.seed, strands=args.strands, curliness=args.curliness,
                        curl_seed=args.curl_seed, temperature=args.temperature, guides=args.guides,
                        style=args.style)
    result = generate(ModelPackage(args.models, workers=args.workers), recipe)
    if result.notice:
        print(f"note: {result.notice}", file=sys.stderr)
    result.write(args.out, with_guides=args.guides_out)
    recipe_path = args.out.with_name(args.out.name + ".recipe.json")
    result.recipe.write(recipe_path)
    timings = {k: round(v, 4) for k, v in result.timings.items()}
    data = {"output": str(args.out), "recipe": str(recipe_path), **result.recipe.to_json(),
            "seconds": timings}
    return data, (f"wrote {args.out} ({recipe.strands} strands) and {recipe_path}; "
                  f"{timings['total']:.2f} s")


def _edit_input(args) -> Hairstyle:
    """The file to edit, fitted to Tress's head unless --no-align (warnings printed)."""
    from tress.placement.align import align

    hair = formats.read(args.input)
    if args.no_align:
        return hair
    result = align(hair, up="auto", front="auto", conform=True)
    for doubt in result.warnings:
        print(f"warning: {args.input} may not be a whole hairstyle: {doubt}", file=sys.stderr)
    return result.hairstyle


def _edit(args):
    from tress.runtime import edit
    from tress.runtime.package import ModelPackage

    package, hair = ModelPackage(args.models, workers=args.workers), _edit_input(args)
    if args.command == "densify":
        if hair.guide is not None and hair.guide.any():  # a groom with its guides: those
            hair = hair.subset(np.flatnonzero(hair.guide))
        out = edit.densify(package, hair, args.strands, seed=args.seed, curl_seed=args.curl_seed,
                           curliness=args.curliness)
    elif args.command == "recurl":
        out = edit.recurl(package, hair, curliness=args.curliness,
                          curl_seed=None if args.own_curls else args.curl_seed, style=args.style)
    else:
        out = edit.vary(package, hair, temperature=args.temperature, seed=args.seed, strands=args.strands,
                        curl_seed=args.curl_seed, curliness=args.curliness).hairstyle()
    formats.write(args.out, out)
    data = {"input": str(args.input), "output": str(args.out), "strands": out.n_strands}
    return data, f"wrote {args.out}: {out.n_strands} strands"
