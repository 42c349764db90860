"""Commands that make hair to learn from: synth (one groomed hairstyle), dataset build and gallery."""
from __future__ import annotations

from pathlib import Path

import numpy as np
from tqdm import tqdm

from tress import formats
from tress.cli.command import command
from tress.core.hairstyle import Hairstyle
from tress.data.config import BuildConfig


def add_commands(sub) -> None:
    p = command(sub, "synth", _synth, "groom a synthetic hairstyle (tress.synth)")
    p.add_argument("--style", help="one of --list-styles")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--strands", type=int, default=10_000)
    p.add_argument("--out", type=Path, help="output file; any writable format")
    p.add_argument("--list-styles", action="store_true", help="list the styles and their parameters")

    dataset = command(sub, "dataset", None, "build and look at the training dataset", json_flag=False)
    dataset_sub = dataset.add_subparsers(dest="dataset_command")
    p = command(dataset_sub, "build", _dataset_build,
                "groom, decompose, choose guides, store shards (resumable)")
    p.add_argument("out", type=Path)
    p.add_argument("--count", type=int, default=BuildConfig.count, help="synthetic hairstyles")
    p.add_argument("--workers", type=int, default=2, help="processes")
    p.add_argument("--include", type=Path, help="a folder of hairstyle files to mix in")
    p.add_argument("--seed", type=int, default=BuildConfig.seed)
    p.add_argument("--strands", type=int, default=BuildConfig.strands, help="strands per synthetic hairstyle")
    p.add_argument("--guides", type=int, default=BuildConfig.guides, help="k-medoids guides stored per hairstyle")
    p = command(dataset_sub, "gallery", _dataset_gallery, "a contact sheet of the dataset's hairstyles")
    p.add_argument("dataset", type=Path)
    p.add_argument("--count", type=int, default=24)
    p.add_argument("--columns", type=int, default=6)
    p.add_argument("--out", type=Path, required=True)


def _synth(args):
    from tress import synth

    if args.list_styles:
        styles = {name: spec.describe() for name, spec in synth.STYLES.items()}
        text = "\n".join(f"{name:<16} {spec.get('description', '')}" for name, spec in styles.items())
        return {"styles": styles}, text
    if args.style is None or args.out is None:
        raise ValueError("give --style and --out (or --list-styles)")
    hair = synth.groom(args.style, args.seed, n_strands=args.strands)
    formats.write(args.out, hair)
    return ({"style": args.style, "seed": args.seed, "output": str(args.out), "strands": hair.n_strands,
             "points": hair.n_points, "mean_length": float(hair.lengths().mean())},
            f"wrote {args.out}: {args.style} seed {args.seed}, {hair.n_strands} strands")


def _dataset_build(args):
    from tress.data.build import build

    config = BuildConfig(count=args.count, seed=args.seed, strands=args.strands, guides=args.guides,
                         include=None if args.include is None else str(args.include))
    card = build(args.out, config, workers=args.workers)
    summary = {k: card[k] for k in ("hairstyles", "styles", "size_bytes", "float16")}
    summary["splits"] = {s: v["count"] for s, v in card["splits"].items()}
    text = (f"{args.out}: {card['hairstyles']} hairstyles "
            f"({', '.join(f'{s} {n}' for s, n in summary['splits'].items())}), "
            f"{card['size_bytes'] / 2**20:.0f} MB")
    return summary, text


def _dataset_gallery(args):
    from tress.core.spectral import compose
    from tress.data.build import load_card
    from tress.data.shard import Shard
    from tress.tools.render import contact_sheet

    card = load_card(args.dataset)
    names = sorted(card["seeds"])
    pick = [names[i] for i in np.linspace(0, len(names) - 1, min(args.count, len(names))).round().astype(int)]
    items = []
    for name in tqdm(pick, desc="gallery", unit="hairstyle", disable=None):
        shard = Shard.load(Path(args.dataset) / "shards" / f"{name}.npz")
        strands = compose(shard.root, shard.low.astype(np.float32), shard.high.astype(np.float32))
        items.append((name, Hairstyle.from_dense(strands, root_uv=shard.root_uv)))
    contact_sheet(items, args.out, columns=args.columns)
    return {"dataset": str(args.dataset), "output": str(args.out), "hairstyles": pick}, f"wrote {args.out}"
