"""The `tress` command line. Every report command takes --json (one JSON object on stdout)."""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np
from tqdm import tqdm

from tress import formats
from tress.core.hairstyle import Hairstyle, HairstyleError

SPECTRUM_CUTS = (4, 6, 8, 10, 12, 16, 20, 32)  # Fig. 6 / Table 6 cut-offs


def main(argv: list[str] | None = None) -> int:
    parser = _parser()
    args = parser.parse_args(argv)
    if getattr(args, "run", None) is None:
        parser.print_help()
        return 2
    try:
        report = args.run(args)
    except (formats.FormatError, HairstyleError, ValueError, OSError, RuntimeError) as error:
        print(f"tress {args.command}: {error}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        # Every long job writes whole files only (temp file, then rename): rerunning resumes.
        print(f"tress {args.command}: interrupted; finished outputs are kept, rerun to resume",
              file=sys.stderr)
        return 130
    if report is not None:
        data, text = report
        print(json.dumps(data, indent=2) if getattr(args, "json", False) else text)
    return 0


# ---------------------------------------------------------------------- commands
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
        hair = _resampled(hair, args.resample)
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
    spectrum = _spectrum(hair)
    guides = select_guides(spectrum.world_low(), args.k, args.method, seed=args.seed,
                           root_uv=spectrum.root_uv)
    out = hair.subset(guides.index)
    out.guide = np.ones(out.n_strands, bool)
    formats.write(args.output, out)
    data = {"input": str(args.input), "output": str(args.output), **_guides_row(guides)}
    return data, f"wrote {args.output}: {guides}"


def _bench_guides(args):
    from tress.core.guides import select_guides

    spectrum = _spectrum(formats.read(args.input))
    features = spectrum.world_low()
    chosen = [select_guides(features, args.k, method, seed=args.seed, root_uv=spectrum.root_uv)
              for method in tqdm(args.methods, desc="guide methods", unit="method", disable=None)]
    rows = [_guides_row(g) for g in chosen]
    if args.plot:
        _plot_guides(args.plot, features, chosen)
    lines = [f"guides k={args.k} from {len(features)} strands "
             "(chamfer between guides and dense set, world-space low-pass curves, m^2)",
             f"{'method':<10} {'chamfer x1e-4':>14} {'seconds':>9}"]
    lines += [f"{r['method']:<10} {r['chamfer'] * 1e4:>14.4f} {r['seconds']:>9.2f}" for r in rows]
    return {"input": str(args.input), "k": args.k, "strands": len(features), "methods": rows}, "\n".join(lines)


def _bench_spectrum(args):
    from tress.core.spectral import DEFAULT, lowpass_error

    hair = formats.read(args.input)
    unit = "m" if _on_canonical_scalp(hair) else "file units"
    strands = _resampled(hair, DEFAULT.n_points).dense()
    filters = [(t, d) for t in ("dct", "dft") for d in ("derivative", "position")]
    errors = {f"{t}-{d}": [lowpass_error(strands, cut, t, d) for cut in args.cuts] for t, d in filters}
    if args.plot:
        _plot_spectrum(args.plot, args.cuts, errors, unit)
    lines = [f"mean point error of the low-pass strands ({unit}), {len(strands)} strands",
             f"{'cut-off':<18}" + "".join(f"{c:>10}" for c in args.cuts)]
    lines += [f"{name:<18}" + "".join(f"{e:>10.4g}" for e in errs) for name, errs in errors.items()]
    data = {"input": str(args.input), "strands": len(strands), "cuts": list(args.cuts),
            "unit": unit, "mean_point_error": errors}
    return data, "\n".join(lines)


def _head(args):
    from tress.head.sdf import CANONICAL_HEAD

    mesh = CANONICAL_HEAD.mesh(args.resolution)
    mesh.write_obj(args.output)
    return ({"output": str(args.output), "vertices": len(mesh.vertices), "faces": len(mesh.faces)},
            f"wrote {args.output}: {len(mesh.vertices)} vertices, {len(mesh.faces)} faces")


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


def _dataset_build(args):
    from tress.data.build import BuildConfig, build

    config = BuildConfig(count=args.count, seed=args.seed, strands=args.strands, guides=args.guides,
                         include=None if args.include is None else str(args.include))
    card = build(args.out, config, workers=args.workers)
    summary = {k: card[k] for k in ("hairstyles", "styles", "size_bytes", "float16")}
    summary["splits"] = {s: v["count"] for s, v in card["splits"].items()}
    text = (f"{args.out}: {card['hairstyles']} hairstyles "
            f"({', '.join(f'{s} {n}' for s, n in summary['splits'].items())}), "
            f"{card['size_bytes'] / 2**20:.0f} MB")
    return summary, text


TRAIN_OPTIONS = ("config", "steps", "batch", "lr", "final_lr", "guides", "dense", "seed",
                 "checkpoint_every", "log_every", "init", "init_fresh", "train_only", "mirror")


def _train(args):
    from dataclasses import replace

    import torch

    from tress.learn.train import CHECKPOINT, Distributed, TrainConfig, Trainer, load_checkpoint

    if args.threads:
        torch.set_num_threads(args.threads)
    given = {k: getattr(args, k) for k in TRAIN_OPTIONS if getattr(args, k) is not None}
    if args.resume:
        stored = TrainConfig(**load_checkpoint(args.out / CHECKPOINT)["train"])
        cfg = replace(stored, **given)
    else:
        cfg = TrainConfig(**given)
    trainer = Trainer(args.data, args.out, cfg, resume=args.resume,
                      dist=Distributed.from_environment(args.device))
    last = trainer.run(until=args.stop_at)
    if not trainer.dist.main:  # one report per torchrun job
        return None
    data = {"out": str(args.out), "step": trainer.step, "seconds": round(trainer.seconds, 1),
            "config": cfg.config, "losses": last}
    return data, (f"{args.out}: step {trainer.step} of {cfg.steps}, {trainer.seconds / 60:.1f} min, "
                  f"loss {last.get('total', float('nan')):.4f}")


def _eval(args):
    from tress.learn.evaluate import EvalConfig, evaluate, markdown, write_reports
    from tress.learn.train import load_model
    from tress.runtime.style_prior import StylePrior

    cfg = EvalConfig(guides=args.guides, dense=args.dense, sample_strands=args.sample_strands,
                     samples=args.samples, temperature=args.temperature, seed=args.seed,
                     style_samples=args.style_samples)
    reports = {}
    for path in [args.checkpoint, *([args.baseline] if args.baseline else [])]:
        model, ckpt = load_model(path)
        name = ckpt["train"]["config"] if ckpt["train"]["config"] not in reports else str(path)
        styles = StylePrior.from_state(ckpt["style_prior"]) if "style_prior" in ckpt else None
        reports[name] = {"checkpoint": str(path), "step": ckpt["step"],
                         **evaluate(model, args.data, cfg, styles)}
    json_path, md_path = write_reports(reports, args.out or Path(args.checkpoint).parent)
    return reports, f"{markdown(reports)}\nwrote {json_path} and {md_path}"


def _sample(args):
    import torch

    from tress.learn.train import load_model
    from tress.runtime.torch_generate import generate, to_hairstyle

    if not 1 <= args.strands <= 1_000_000 or not 1 <= args.guides <= 100_000:
        raise ValueError(f"--strands must be 1..1,000,000 and --guides 1..100,000, got "
                         f"{args.strands} and {args.guides}")
    model, ckpt = load_model(args.checkpoint)
    g = torch.Generator().manual_seed(args.seed)
    z = torch.randn(1, model.cfg.latent, generator=g) * args.temperature
    hair = to_hairstyle(generate(model, z, args.guides, args.strands, g), curliness=args.curliness,
                        with_guides=not args.no_guides)
    formats.write(args.out, hair)
    data = {"checkpoint": str(args.checkpoint), "step": ckpt["step"], "seed": args.seed,
            "strands": args.strands, "guides": 0 if args.no_guides else args.guides,
            "output": str(args.out)}
    return data, f"wrote {args.out}: {args.strands} strands + {data['guides']} guides"


def _save_checkpoint(ckpt: dict, path) -> None:
    import torch

    from tress.atomic import atomic_path

    with atomic_path(path) as tmp:
        torch.save(ckpt, tmp)


def _fit_styles(args):
    from tress.learn.style_fit import fit_model
    from tress.learn.train import load_model

    model, ckpt = load_model(args.checkpoint)
    prior = fit_model(model, args.data, guides=ckpt["train"]["guides"], components=args.components)
    ckpt["style_prior"] = prior.state()
    _save_checkpoint(ckpt, args.checkpoint)
    counts = {name: int((prior.style == i).sum()) for i, name in enumerate(prior.names)}
    return ({"checkpoint": str(args.checkpoint), "styles": list(prior.names), "components": counts},
            f"{args.checkpoint}: style prior of {len(prior.names)} styles, {len(prior.style)} components")


def _fit_exact(args):
    from tress.learn.exact_blend import fit_sharpness
    from tress.learn.train import load_model

    model, ckpt = load_model(args.checkpoint)
    before, after = fit_sharpness(model, args.data, hairstyles=args.hairstyles,
                                  guides=ckpt["train"]["guides"])
    ckpt["model"]["blend.log_sharpness_exact"] = model.blend.log_sharpness_exact.detach().clone()
    _save_checkpoint(ckpt, args.checkpoint)
    return ({"checkpoint": str(args.checkpoint), "sharpness_before": before, "sharpness": after},
            f"{args.checkpoint}: exact-guide blend sharpness {before:.3g} -> {after:.3g}")


def _export(args):
    from tress_export.export import export_package

    manifest = export_package(args.checkpoint, args.out, weights=args.weights)
    total = sum(f["bytes"] for f in manifest["files"].values())
    data = {"out": str(args.out), "model_id": manifest["model_id"], "bytes": total,
            "files": {k: v["bytes"] for k, v in manifest["files"].items()}}
    return data, f"wrote {len(manifest['files'])} files ({total / 2**20:.1f} MB) and manifest.json to {args.out}"


def _vectors(args):
    from tress.runtime.package import ModelPackage
    from tress_export.vectors import write_vectors

    package = None if args.no_models else ModelPackage(args.models)
    written = write_vectors(args.out, package)
    return {"written": [str(p) for p in written]}, "wrote " + ", ".join(str(p) for p in written)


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
    formats.write(args.out, result.hairstyle(with_guides=args.with_guides))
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
                          curl_seed=None if args.own_curls else args.curl_seed)
    else:
        out = edit.vary(package, hair, temperature=args.temperature, seed=args.seed, strands=args.strands,
                        curl_seed=args.curl_seed, curliness=args.curliness).hairstyle()
    formats.write(args.out, out)
    data = {"input": str(args.input), "output": str(args.out), "strands": out.n_strands}
    return data, f"wrote {args.out}: {out.n_strands} strands"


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


# ---------------------------------------------------------------------- helpers
def _resampled(hair: Hairstyle, n: int) -> Hairstyle:
    if np.all(hair.counts == n):
        return hair
    return hair.resample(n)


def _spectrum(hair: Hairstyle):
    from tress.core.spectral import DEFAULT, decompose

    hair = _resampled(hair, DEFAULT.n_points)
    if hair.root_uv is None:
        _warn_if_off_scalp(hair)
    return decompose(hair)


OFF_SCALP_M = 0.01  # roots a median 1 cm or more off the canonical scalp: not in Tress's frame


def _scalp_offset(hair: Hairstyle) -> float:
    """Median distance of the roots from the canonical scalp, in the file's units."""
    from tress.head.sdf import CANONICAL_HEAD

    return float(np.median(np.abs(CANONICAL_HEAD.sdf(hair.roots.astype(np.float64)))))


def _on_canonical_scalp(hair: Hairstyle) -> bool:
    """Whether the file is in Tress's frame (metres, roots on the scalp): only then are its
    distances known to be metres."""
    return _scalp_offset(hair) <= OFF_SCALP_M


def _warn_if_off_scalp(hair: Hairstyle) -> None:
    off = _scalp_offset(hair)
    if off > OFF_SCALP_M:
        print(f"warning: roots lie a median {off * 1e3:.0f} mm from the canonical scalp; "
              "scalp uv (and grid guides) are meaningful after `tress align`", file=sys.stderr)


def _guides_row(guides) -> dict:
    return {"method": guides.method, "k": len(guides), "chamfer": guides.loss,
            "seconds": round(guides.seconds, 4), "exact": guides.exact}


def _pyplot():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _save(fig, path) -> None:
    """Save a figure atomically: a temp file beside the target, then rename."""
    path = Path(path)
    tmp = path.with_name(f".{path.name}.tmp.png")
    fig.savefig(tmp)
    _pyplot().close(fig)
    tmp.replace(path)


def _plot_guides(path, features, chosen) -> None:
    """One side view per method: the dense low-pass strands in grey, the guides in colour."""
    from matplotlib.collections import LineCollection

    plt = _pyplot()
    fig, axes = plt.subplots(1, len(chosen), figsize=(3.2 * len(chosen), 4.0), dpi=120, squeeze=False)
    side = features[:, :, [2, 1]]  # (N, P, 2): z to the right (face), y up
    for ax, guides in zip(axes[0], chosen):
        ax.add_collection(LineCollection(side, colors="0.75", linewidths=0.3))
        ax.add_collection(LineCollection(side[guides.index], colors="C3", linewidths=0.8))
        ax.set_title(f"{guides.method}\nchamfer {guides.loss * 1e4:.3f}e-4", fontsize=9)
        ax.set_aspect("equal")
        ax.autoscale()
        ax.axis("off")
    fig.tight_layout()
    _save(fig, path)


def _plot_spectrum(path, cuts, errors, unit: str) -> None:
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(5.5, 3.6), dpi=120)
    for name, errs in errors.items():
        transform, domain = name.split("-")
        ax.plot(cuts, errs, marker="o", label=f"{transform.upper()} on {domain}s")
    ax.set(xlabel="low-pass cut-off (coefficients)", ylabel=f"mean point error ({unit})", yscale="log",
           title="Low-pass reconstruction error (paper Fig. 6)")
    ax.grid(alpha=0.3)
    ax.legend()
    fig.tight_layout()
    _save(fig, path)


def _parser() -> argparse.ArgumentParser:
    from tress.core.guides import METHODS

    parser = argparse.ArgumentParser(prog="tress", description=__doc__)
    sub = parser.add_subparsers(dest="command")

    def command(name, run, help, json_flag=True, parent=sub):
        p = parent.add_parser(name, help=help, description=help)
        p.set_defaults(run=run, command=name)
        if json_flag:
            p.add_argument("--json", action="store_true", help="print one JSON object")
        return p

    p = command("inspect", _inspect, "strand and point counts, bounding box, mean length")
    p.add_argument("file", type=Path)
    p = command("convert", _convert, f"convert between formats (read: {', '.join(formats.READ_FORMATS)}; "
                f"write: {', '.join(formats.WRITE_FORMATS)})")
    p.add_argument("input", type=Path)
    p.add_argument("output", type=Path)
    p.add_argument("--resample", type=int, metavar="N", help="resample every strand to N points")
    p = command("align", _align, "fit a similarity transform putting the roots on the canonical "
                "scalp, then bring roots onto it and hair out of the head by smooth deformations")
    p.add_argument("input", type=Path)
    p.add_argument("output", type=Path)
    axes = ["auto", "+x", "-x", "+y", "-y", "+z", "-z"]
    p.add_argument("--up", choices=axes, default="auto",
                   help="the input axis pointing up (auto: against the way the hair hangs)")
    p.add_argument("--front", choices=axes, default="auto",
                   help="the input axis the face looks along (auto: away from the nape)")
    p.add_argument("--yaw", action="store_true", help="also fit a rotation about +Y")
    p.add_argument("--no-snap", action="store_true",
                   help="keep the pure similarity: do not move roots onto the scalp nor push "
                        "hair out of the head")
    p = command("guides", _guides, "write k guide strands chosen by a guide method")
    p.add_argument("input", type=Path)
    p.add_argument("output", type=Path)
    p.add_argument("-k", type=int, default=512)
    p.add_argument("--method", choices=METHODS, default="kmedoids")
    p.add_argument("--seed", type=int, default=0)
    p = command("head", _head, "write the canonical head mesh (OBJ)")
    p.add_argument("output", type=Path)
    p.add_argument("--resolution", type=int, default=128, help="marching-cubes grid per axis")

    p = command("synth", _synth, "groom a synthetic hairstyle (tress.synth)")
    p.add_argument("--style", help="one of --list-styles")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--strands", type=int, default=10_000)
    p.add_argument("--out", type=Path, help="output file; any writable format")
    p.add_argument("--list-styles", action="store_true", help="list the styles and their parameters")
    p = command("render", _render, "render a hairstyle to PNG (with the canonical head)")
    p.add_argument("file", type=Path)
    p.add_argument("--out", type=Path, required=True)
    p.add_argument("--views", nargs="+", default=["three_quarter", "side"],
                   choices=["front", "three_quarter", "side", "back"])
    p.add_argument("--color", choices=["tangent", "root"], default="tangent")
    p.add_argument("--max-strands", type=int, help="draw a seeded subset of this many strands")
    p.add_argument("--guides", choices=["show", "hide", "only"], default="show",
                   help="strands flagged as guides: drawn thick on top (show), left out (hide), "
                        "or drawn alone as hair (only)")

    dataset = command("dataset", None, "build and look at the training dataset", json_flag=False)
    dataset_sub = dataset.add_subparsers(dest="dataset_command")
    p = command("build", _dataset_build, "groom, decompose, choose guides, store shards (resumable)",
                parent=dataset_sub)
    p.add_argument("out", type=Path)
    p.add_argument("--count", type=int, default=600, help="synthetic hairstyles")
    p.add_argument("--workers", type=int, default=2, help="processes")
    p.add_argument("--include", type=Path, help="a folder of hairstyle files to mix in")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--strands", type=int, default=10_000, help="strands per synthetic hairstyle")
    p.add_argument("--guides", type=int, default=1024, help="k-medoids guides stored per hairstyle")
    p = command("gallery", _dataset_gallery, "a contact sheet of the dataset's hairstyles",
                parent=dataset_sub)
    p.add_argument("dataset", type=Path)
    p.add_argument("--count", type=int, default=24)
    p.add_argument("--columns", type=int, default=6)
    p.add_argument("--out", type=Path, required=True)

    p = command("train", _train, "train a model on a dataset (checkpoints, log, loss plot in --out)")
    p.add_argument("--data", type=Path, required=True, help="a `tress dataset build` folder")
    p.add_argument("--out", type=Path, required=True, help="the run folder")
    p.add_argument("--resume", action="store_true",
                   help="continue the run in --out exactly (only --steps may change)")
    p.add_argument("--config", help="model configuration: paper, small (default), grid-baseline")
    p.add_argument("--steps", type=int, help="optimiser steps (default 10000)")
    p.add_argument("--batch", type=int, help="hairstyles per step over all processes (default 4)")
    p.add_argument("--lr", type=float, help="initial learning rate (default 3e-4)")
    p.add_argument("--final-lr", type=float, help="learning rate at the last step (default 3e-6)")
    p.add_argument("--guides", type=int, help="guides drawn per hairstyle (default 512)")
    p.add_argument("--dense", type=int, help="dense strands drawn per hairstyle (default 512)")
    p.add_argument("--seed", type=int, help="default 0")
    p.add_argument("--checkpoint-every", type=int, help="steps (default 500)")
    p.add_argument("--log-every", type=int, help="steps (default 10)")
    p.add_argument("--stop-at", type=int, metavar="STEP",
                   help="stop (with a checkpoint) at this step of the --steps schedule; "
                        "--resume goes on from there")
    p.add_argument("--init", help="start from this checkpoint's weights (fine-tuning: matching "
                   "parameters copied, new ones initialised, a fresh optimiser and schedule)")
    p.add_argument("--init-fresh", metavar="MODULES",
                   help="with --init: modules that start from scratch anyway, e.g. curls")
    p.add_argument("--train-only", metavar="MODULES",
                   help="train only these modules (e.g. curls); the rest stays frozen")
    p.add_argument("--no-mirror", dest="mirror", action="store_const", const=False,
                   help="no mirror augmentation (curls then keep the data's handedness)")
    p.add_argument("--threads", type=int, help="torch CPU threads (default: torch's)")
    p.add_argument("--device", help="cpu, cuda, cuda:1 (default: the local GPU if any)")

    p = command("sample", _sample, "generate a hairstyle from a checkpoint with PyTorch (guides "
                "flagged as guide strands)")
    p.add_argument("--checkpoint", type=Path, required=True)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--strands", type=int, default=10_000, help="dense strands")
    p.add_argument("--guides", type=int, default=512)
    p.add_argument("--curliness", type=float, default=1.0, help="scale of the curl detail")
    p.add_argument("--temperature", type=float, default=1.0, help="z ~ N(0, T^2 I)")
    p.add_argument("--no-guides", action="store_true", help="write the dense strands only")
    p.add_argument("--out", type=Path, required=True, help="any writable format")
    p = command("export", _export, "export a checkpoint as ONNX graphs + UV table + head + "
                "manifest (the model package the web app and `tress generate` load)")
    p.add_argument("--checkpoint", type=Path, required=True)
    p.add_argument("--out", type=Path, required=True, help="e.g. web/public/models")
    p.add_argument("--weights", choices=["float32", "float16"], default="float32",
                   help="how weights are stored (arithmetic is float32 either way)")
    p = command("fit-styles", _fit_styles, "fit the style prior of a trained checkpoint on its "
                "dataset's training hairstyles and store it in the checkpoint (tress export ships it)")
    p.add_argument("--checkpoint", type=Path, required=True)
    p.add_argument("--data", type=Path, required=True)
    p.add_argument("--components", type=int, default=2, help="Gaussians per style")
    p = command("fit-exact", _fit_exact, "fit the exact-guide blend's sharpness (tress densify's) "
                "on the dataset's training hairstyles, their guides encoded alone, and store it")
    p.add_argument("--checkpoint", type=Path, required=True)
    p.add_argument("--data", type=Path, required=True)
    p.add_argument("--hairstyles", type=int, default=24, help="training hairstyles fitted on")
    p = command("generate", _generate, "generate a hairstyle with onnxruntime from the model "
                "package; writes FILE and FILE.recipe.json")
    p.add_argument("--recipe", type=Path, help="regenerate a recipe (other options ignored)")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--strands", type=int, default=10_000)
    p.add_argument("--curliness", type=float, default=1.0)
    p.add_argument("--curl-seed", type=int, default=0)
    p.add_argument("--temperature", type=float, default=1.0)
    p.add_argument("--guides", type=int, default=512)
    p.add_argument("--style", default="any", help="a style of the package (e.g. curly), any of "
                   "them, or prior: the paper's N(0, I)")
    p.add_argument("--models", type=Path, help="the model package (default: $TRESS_MODELS or "
                   "the repository's web/public/models)")
    p.add_argument("--with-guides", action="store_true", help="also write the guides, flagged")
    p.add_argument("--workers", type=int, default=0,
                   help="strand chunks run in parallel (0: one per CPU core)")
    p.add_argument("--out", type=Path, required=True, help="any writable format")
    def edit_command(name, help):
        p = command(name, _edit, help)
        p.add_argument("input", type=Path, help="any readable format, in any frame (fitted to the "
                       "head first, as tress align)")
        p.add_argument("--out", type=Path, required=True, help="any writable format")
        p.add_argument("--curl-seed", type=int, default=0)
        p.add_argument("--curliness", type=float, default=1.0)
        p.add_argument("--no-align", action="store_true", help="the input is in Tress's frame already")
        p.add_argument("--models", type=Path, help="the model package (default: as tress generate)")
        p.add_argument("--workers", type=int, default=0, help="as tress generate")
        return p

    p = edit_command("densify", "grow a full hairstyle from guide curves (a groom's flagged guides, "
                     "else every curve): dense strands from the model, the guides kept")
    p.add_argument("--strands", type=int, default=10_000)
    p.add_argument("--seed", type=int, default=0, help="the dense roots")
    p = edit_command("recurl", "keep a hairstyle's strands without their curls and curl them anew")
    p.add_argument("--own-curls", action="store_true", help="keep the hairstyle's own curls, "
                   "scaled by --curliness, instead of new ones")
    p = edit_command("vary", "a new hairstyle near a given one: its encoding + temperature x noise")
    p.add_argument("--temperature", type=float, default=0.3)
    p.add_argument("--seed", type=int, default=0, help="the noise and the roots")
    p.add_argument("--strands", type=int, help="default: as many as the input")
    p = command("vectors", _vectors, "write the cross-language test vectors (sampler, compose, "
                "ONNX golden outputs of the model package)")
    p.add_argument("--out", type=Path, default=Path("tests/vectors"))
    p.add_argument("--models", type=Path, help="the model package (default: as tress generate)")
    p.add_argument("--no-models", action="store_true", help="sampler and compose vectors only")
    p = command("eval", _eval, "evaluate a checkpoint on the test split (paper Tables 2, 3, 5; "
                "prior-sample quality); writes eval.json and eval.md")
    p.add_argument("--checkpoint", type=Path, required=True)
    p.add_argument("--baseline", type=Path, help="a second checkpoint (e.g. grid-baseline) to "
                   "evaluate beside it")
    p.add_argument("--data", type=Path, required=True)
    p.add_argument("--out", type=Path, help="folder for eval.json / eval.md (default: the "
                   "checkpoint's folder)")
    p.add_argument("--guides", type=int, default=512)
    p.add_argument("--dense", type=int, default=4096, help="held-out dense strands per hairstyle")
    p.add_argument("--sample-strands", type=int, default=1024,
                   help="strands per hairstyle in the between-hairstyle chamfers")
    p.add_argument("--samples", type=int, default=0, help="prior samples (0: one per test hairstyle)")
    p.add_argument("--style-samples", type=int, default=10, help="draws of each style (with a style prior)")
    p.add_argument("--temperature", type=float, default=1.0)
    p.add_argument("--seed", type=int, default=0)

    bench = command("bench", None, "measurements on a hairstyle", json_flag=False)
    bench_sub = bench.add_subparsers(dest="bench")
    p = command("guides", _bench_guides, "chamfer and time of every guide method (paper Table 1)",
                parent=bench_sub)
    p.add_argument("input", type=Path)
    p.add_argument("-k", type=int, default=512)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--methods", nargs="+", choices=METHODS, default=list(METHODS))
    p.add_argument("--plot", type=Path, help="draw each method's guides over the dense set (PNG)")
    p = command("spectrum", _bench_spectrum, "low-pass error per cut-off, DCT/DFT x position/derivative "
                "(paper Fig. 6)", parent=bench_sub)
    p.add_argument("input", type=Path)
    p.add_argument("--plot", type=Path, help="write the curves as a PNG")
    p.add_argument("--cuts", type=int, nargs="+", default=list(SPECTRUM_CUTS))
    return parser


if __name__ == "__main__":
    sys.exit(main())
