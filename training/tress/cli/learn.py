"""Commands on the PyTorch model: train, sample, fit-styles, fit-exact and eval."""
from __future__ import annotations

from pathlib import Path

from tress import formats
from tress.cli.command import command
from tress.learn.config import EvalConfig, TrainConfig

TRAIN_OPTIONS = ("config", "steps", "batch", "lr", "final_lr", "guides", "dense", "seed",
                 "checkpoint_every", "log_every", "init", "init_fresh", "train_only", "repeat", "kl_weight", "mirror")


def add_commands(sub) -> None:
    _add_train(sub)
    p = command(sub, "sample", _sample, "generate a hairstyle from a checkpoint with PyTorch (guides "
                "flagged as guide strands)")
    p.add_argument("--checkpoint", type=Path, required=True)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--strands", type=int, default=10_000, help="dense strands")
    p.add_argument("--guides", type=int, default=512)
    p.add_argument("--curliness", type=float, default=1.0, help="scale of the curl detail")
    p.add_argument("--temperature", type=float, default=1.0, help="z ~ N(0, T^2 I)")
    p.add_argument("--no-guides", action="store_true", help="write the dense strands only")
    p.add_argument("--out", type=Path, required=True, help="any writable format")
    p = command(sub, "fit-styles", _fit_styles, "fit the style prior of a trained checkpoint on its "
                "dataset's training hairstyles and store it in the checkpoint (tress export ships it)")
    p.add_argument("--checkpoint", type=Path, required=True)
    p.add_argument("--data", type=Path, required=True)
    p.add_argument("--components", type=int, default=2, help="Gaussians per style")
    p = command(sub, "fit-exact", _fit_exact, "fit the exact-guide blend's sharpness (tress densify's) "
                "on the dataset's training hairstyles, their guides encoded alone, and store it")
    p.add_argument("--checkpoint", type=Path, required=True)
    p.add_argument("--data", type=Path, required=True)
    p.add_argument("--hairstyles", type=int, default=24, help="training hairstyles fitted on")
    _add_eval(sub)


def _add_train(sub) -> None:
    # TrainConfig's options default to None here so --resume can tell what was given.
    t = TrainConfig
    p = command(sub, "train", _train, "train a model on a dataset (checkpoints, log, loss plot in --out)")
    p.add_argument("--data", type=Path, required=True, help="a `tress dataset build` folder")
    p.add_argument("--out", type=Path, required=True, help="the run folder")
    p.add_argument("--resume", action="store_true",
                   help="continue the run in --out exactly (only --steps may change)")
    p.add_argument("--config", help=f"model configuration: paper, small, grid-baseline (default {t.config})")
    p.add_argument("--steps", type=int, help=f"optimiser steps (default {t.steps})")
    p.add_argument("--batch", type=int, help=f"hairstyles per step over all processes (default {t.batch})")
    p.add_argument("--lr", type=float, help=f"initial learning rate (default {t.lr:g})")
    p.add_argument("--final-lr", type=float, help=f"learning rate at the last step (default {t.final_lr:g})")
    p.add_argument("--guides", type=int, help=f"guides drawn per hairstyle (default {t.guides})")
    p.add_argument("--dense", type=int, help=f"dense strands drawn per hairstyle (default {t.dense})")
    p.add_argument("--seed", type=int, help=f"default {t.seed}")
    p.add_argument("--checkpoint-every", type=int, help=f"steps (default {t.checkpoint_every})")
    p.add_argument("--log-every", type=int, help=f"steps (default {t.log_every})")
    p.add_argument("--stop-at", type=int, metavar="STEP",
                   help="stop (with a checkpoint) at this step of the --steps schedule; "
                        "--resume goes on from there")
    p.add_argument("--init", help="start from this checkpoint's weights (fine-tuning: matching "
                   "parameters copied, new ones initialised, a fresh optimiser and schedule)")
    p.add_argument("--init-fresh", metavar="MODULES",
                   help="with --init: modules that start from scratch anyway, e.g. curls")
    p.add_argument("--train-only", metavar="MODULES",
                   help="train only these modules (e.g. curls); the rest stays frozen")
    p.add_argument("--repeat", metavar="STYLE=N,...",
                   help="hairstyles of these styles N times in each epoch's order (e.g. ponytail=4)")
    p.add_argument("--kl-weight", type=float,
                   help="guide KL weight in place of the model configuration's")
    p.add_argument("--no-mirror", dest="mirror", action="store_const", const=False,
                   help="no mirror augmentation (curls then keep the data's handedness)")
    p.add_argument("--threads", type=int, help="torch CPU threads (default: torch's)")
    p.add_argument("--device", help="cpu, cuda, cuda:1 (default: the local GPU if any)")


def _add_eval(sub) -> None:
    e = EvalConfig
    p = command(sub, "eval", _eval, "evaluate a checkpoint on the test split (paper Tables 2, 3, 5; "
                "prior-sample quality); writes eval.json and eval.md")
    p.add_argument("--checkpoint", type=Path, required=True)
    p.add_argument("--baseline", type=Path, help="a second checkpoint (e.g. grid-baseline) to "
                   "evaluate beside it")
    p.add_argument("--data", type=Path, required=True)
    p.add_argument("--out", type=Path, help="folder for eval.json / eval.md (default: the "
                   "checkpoint's folder)")
    p.add_argument("--guides", type=int, default=e.guides)
    p.add_argument("--dense", type=int, default=e.dense, help="held-out dense strands per hairstyle")
    p.add_argument("--sample-strands", type=int, default=e.sample_strands,
                   help="strands per hairstyle in the between-hairstyle chamfers")
    p.add_argument("--samples", type=int, default=e.samples, help="prior samples (0: one per test hairstyle)")
    p.add_argument("--style-samples", type=int, default=e.style_samples,
                   help="draws of each style (with a style prior)")
    p.add_argument("--draws", type=int, default=e.draws,
                   help="sets of `any` samples, and of training hairstyles, whose MMD / COV / 1-NNA are averaged")
    p.add_argument("--temperature", type=float, default=e.temperature)
    p.add_argument("--seed", type=int, default=e.seed)
    p = command(sub, "eval-curls", _eval_curls, "Table 5 by curly style over held-out hairstyles of "
                "several splits (synth450's test split has no wavy hairstyle)")
    p.add_argument("--checkpoint", type=Path, required=True)
    p.add_argument("--data", type=Path, required=True)
    p.add_argument("--splits", default="val,test", help="comma-separated splits")
    p.add_argument("--dense", type=int, default=2048, help="dense strands per hairstyle")


def _eval_curls(args):
    from tress.learn.evaluate import curl_table
    from tress.learn.train import load_model

    table = curl_table(load_model(args.checkpoint)[0], args.data, tuple(args.splits.split(",")), args.dense)
    lines = [f"{style}: {len(r['hairstyles'])} hairstyles, curl MAE {r['mae_over_zero']:.3f} x predicting zero "
             f"(hairstyles {min(r['per_hairstyle']):.2f}-{max(r['per_hairstyle']):.2f}), amplitude {r['amplitude']:.2f}"
             for style, r in table.items()]
    return table, "\n".join(lines)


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


def _save_checkpoint(ckpt: dict, path) -> None:
    import torch

    from tress.atomic import atomic_path

    with atomic_path(path) as tmp:
        torch.save(ckpt, tmp)


def _eval(args):
    from tress.learn.evaluate import evaluate
    from tress.learn.report import markdown, write_reports
    from tress.learn.train import load_model
    from tress.runtime.style_prior import StylePrior

    cfg = EvalConfig(guides=args.guides, dense=args.dense, sample_strands=args.sample_strands,
                     samples=args.samples, temperature=args.temperature, seed=args.seed,
                     style_samples=args.style_samples, draws=args.draws)
    reports = {}
    for path in [args.checkpoint, *([args.baseline] if args.baseline else [])]:
        model, ckpt = load_model(path)
        name = ckpt["train"]["config"] if ckpt["train"]["config"] not in reports else str(path)
        styles = StylePrior.from_state(ckpt["style_prior"]) if "style_prior" in ckpt else None
        reports[name] = {"checkpoint": str(path), "step": ckpt["step"],
                         **evaluate(model, args.data, cfg, styles)}
    json_path, md_path = write_reports(reports, args.out or Path(args.checkpoint).parent)
    return reports, f"{markdown(reports)}\nwrote {json_path} and {md_path}"
