"""Training (appendix D): AdamW, learning rate decaying exponentially from 3e-4 to 3e-6, the
loader's augmentation, 512 guides and 512 dense strands per hairstyle per step.

One CPU process by default; the same code runs on a GPU and under `torchrun` (one process per
GPU, DistributedDataParallel: each rank takes its share of every global batch). A run folder:

    checkpoint.pt   model, optimiser, step, RNG, configs, git revision (atomic writes)
    model.pt        the finished model: weights and configs only (a quarter the size)
    log.jsonl       one line per logged step: learning rate, gradient norm, every loss term;
                    validation lines carry "split": "val"
    loss.png        the curves of log.jsonl, redrawn at each checkpoint

Resuming is exact: the data order and each item's draws are functions of (seed, step), the model's
randomness comes from the torch RNG stored in the checkpoint, and the learning rate is a function
of the step. A non-finite loss stops training before the optimiser moves; the checkpoint on disk
is then the last good one.
"""
from __future__ import annotations

import json
import math
import os
import signal
import subprocess
import sys
import time
from dataclasses import asdict, dataclass, field, fields, replace
from pathlib import Path

import numpy as np
import torch

from tress.atomic import atomic_path, write_text
from tress.data.build import style_of
from tress.data.loader import HairDataset
from tress.learn.config import TrainConfig
from tress.models.config import ModelConfig, get_config
from tress.models.hair import HairModel
from tress.models.losses import Losses

CHECKPOINT = "checkpoint.pt"
MODEL = "model.pt"  # weights only, written when the schedule is complete: what ships
LOG = "log.jsonl"
PLOT = "loss.png"
FORMAT_VERSION = 1


class TrainingError(RuntimeError):
    """Training cannot go on (bad data, a non-finite loss, a run folder in the way)."""


@dataclass
class Distributed:
    """This process's place in a torchrun job (rank 0 of 1 without torchrun)."""

    rank: int = 0
    world: int = 1
    device: torch.device = field(default_factory=lambda: torch.device("cpu"))

    @classmethod
    def from_environment(cls, device: str | None = None) -> Distributed:
        world = int(os.environ.get("WORLD_SIZE", "1"))
        rank = int(os.environ.get("RANK", "0"))
        local = int(os.environ.get("LOCAL_RANK", "0"))
        if device is None:
            device = f"cuda:{local}" if torch.cuda.is_available() else "cpu"
        dev = torch.device(device)
        if dev.type == "cuda":
            torch.cuda.set_device(dev)
        if world > 1 and not torch.distributed.is_initialized():
            torch.distributed.init_process_group("nccl" if dev.type == "cuda" else "gloo")
        return cls(rank, world, dev)

    @property
    def main(self) -> bool:
        return self.rank == 0


def git_revision() -> str:
    try:
        out = subprocess.run(["git", "rev-parse", "HEAD"], capture_output=True, text=True,
                             cwd=Path(__file__).parent, timeout=10)
        return out.stdout.strip() or "unknown"
    except (OSError, subprocess.SubprocessError):
        return "unknown"


def atomic_save(obj, path: Path) -> None:
    with atomic_path(path) as tmp:
        torch.save(obj, tmp)


def load_checkpoint(path, map_location="cpu") -> dict:
    path = Path(path)
    if not path.is_file():
        raise TrainingError(f"No checkpoint at {path}")
    try:
        ckpt = torch.load(path, map_location=map_location, weights_only=True)
    except Exception as exc:  # torch raises many kinds for a damaged file
        raise TrainingError(f"{path} is not a readable checkpoint: {exc}") from exc
    if not isinstance(ckpt, dict) or ckpt.get("format") != FORMAT_VERSION:
        raise TrainingError(f"{path} is not a Tress checkpoint of format {FORMAT_VERSION}")
    return ckpt


def load_model(path, map_location="cpu") -> tuple[HairModel, dict]:
    """A checkpoint (full or weights-only) -> the model in eval mode and the checkpoint dict."""
    ckpt = load_checkpoint(path, map_location)
    known = {f.name for f in fields(ModelConfig)}
    if stale := sorted(set(ckpt["model_config"]) - known):
        raise TrainingError(
            f"{path} was written by an earlier Tress whose model had {', '.join(stale)} (the curl VAE "
            "before curls became helices); its low-frequency weights still serve: start a run from "
            "them with --init and --init-fresh curls")
    model = HairModel(ModelConfig(**ckpt["model_config"]))
    model.load_state_dict(ckpt["model"])
    return model.eval(), ckpt


def weights_only(ckpt: dict) -> dict:
    """The parts of a checkpoint a trained model needs (no optimiser or RNG): what ships."""
    keep = ("format", "train", "model_config", "step", "git", "seconds", "dataset", "model")
    return {k: ckpt[k] for k in keep if k in ckpt}


def _grown(old: torch.Tensor, new: torch.Tensor) -> bool:
    """Whether `new` is `old` with more rows (dim 0), the rest of its shape the same."""
    return old.dim() == new.dim() >= 1 and len(new) > len(old) and old.shape[1:] == new.shape[1:]


def collate(items: list[dict[str, torch.Tensor]], device: torch.device) -> dict[str, torch.Tensor]:
    return {k: torch.stack([item[k] for item in items]).to(device) for k in items[0]}


class Trainer:
    def __init__(self, data, out, cfg: TrainConfig | None = None, *, resume: bool = False,
                 dist: Distributed | None = None, progress: bool = True) -> None:
        self.out, self.progress = Path(out), progress
        self.dist = dist or Distributed()
        path = self.out / CHECKPOINT
        if resume:
            ckpt = load_checkpoint(path)
            stored = TrainConfig(**ckpt["train"])
            # Only the length of the run may change on resume; the rest defines the run.
            self.cfg = stored if cfg is None else _resumable(stored, cfg)
        else:
            if path.exists():
                raise TrainingError(f"{path} exists: pass --resume to continue that run, or "
                                    "choose another --out")
            ckpt, self.cfg = None, cfg or TrainConfig()

        torch.manual_seed(self.cfg.seed)
        model_cfg = get_config(self.cfg.config)
        if self.cfg.kl_weight:
            model_cfg = replace(model_cfg, kl_weight=self.cfg.kl_weight)
        self.model = HairModel(model_cfg).to(self.dist.device)
        self.optimizer = torch.optim.AdamW(self._trained_parameters(), lr=self.cfg.lr,
                                           weight_decay=self.cfg.weight_decay)
        self.net = self.model
        if self.dist.world > 1:
            self.net = torch.nn.parallel.DistributedDataParallel(self.model)
        self.data = Path(data)
        self.train_set = HairDataset(data, "train", n_guides=self.cfg.guides, n_dense=self.cfg.dense,
                                     seed=self.cfg.seed, mirror=self.cfg.mirror)
        self.val_set = HairDataset(data, "val", n_guides=self.cfg.guides, n_dense=self.cfg.dense,
                                   augment=False, seed=self.cfg.seed)
        self.epoch_items()  # a repeat naming no style of the data fails here
        self.step, self.seconds, self.saved_step = 0, 0.0, None
        if ckpt is not None:
            self._restore(ckpt)
        elif self.cfg.init:
            self.initialise(self.cfg.init)
        self._stop = False

    def _trained_parameters(self) -> list[torch.nn.Parameter]:
        """The parameters train_only names (all without it); the others stop requiring grad."""
        modules = [m.strip() for m in self.cfg.train_only.split(",") if m.strip()]
        known = {name for name, _ in self.model.named_children()}
        if unknown := sorted(set(modules) - known):
            raise TrainingError(f"train_only names {unknown}, not modules of the model "
                                f"({', '.join(sorted(known))})")
        # A frozen curl model's terms move nothing, and its target fits are most of a step.
        self.train_curls = not modules or "curls" in modules
        trained = []
        for name, parameter in self.model.named_parameters():
            parameter.requires_grad_(not modules or name.split(".")[0] in modules)
            if parameter.requires_grad:
                trained.append(parameter)
        return trained

    # -- data: a pure function of (seed, step)
    def epoch_items(self) -> np.ndarray:
        """The train split's indices an epoch goes through: each once, or as often as repeat says."""
        repeats = self.cfg.repeats()
        if unknown := sorted(set(repeats) - set(self.train_set.styles)):
            raise TrainingError(f"repeat names {unknown}, not styles of {self.data} "
                                f"({', '.join(self.train_set.styles)})")
        items = np.asarray([i for i, name in enumerate(self.train_set.names)
                            for _ in range(repeats.get(style_of(name), 1))], np.int64)
        if len(items) < self.cfg.batch:
            raise TrainingError(f"An epoch has {len(items)} hairstyles (the train split with "
                                f"repeat {self.cfg.repeat!r}), fewer than the batch of {self.cfg.batch}")
        return items

    def batch_indices(self, step: int) -> list[int]:
        """The global batch of `step`: consecutive slices of a per-epoch seeded permutation."""
        items = self.epoch_items()
        epoch, k = divmod(step, len(items) // self.cfg.batch)
        order = items[np.random.default_rng([self.cfg.seed, 2, epoch]).permutation(len(items))]
        return order[k * self.cfg.batch:(k + 1) * self.cfg.batch].tolist()

    def batch(self, step: int) -> dict[str, torch.Tensor]:
        """This rank's share of step's batch."""
        self.train_set.set_epoch(step // (len(self.epoch_items()) // self.cfg.batch))
        mine = self.batch_indices(step)[self.dist.rank::self.dist.world]
        return collate([self.train_set[i] for i in mine], self.dist.device)

    # -- one step
    def train_step(self, batch: dict[str, torch.Tensor]) -> tuple[Losses, float]:
        self.model.train()
        for group in self.optimizer.param_groups:
            group["lr"] = self.cfg.lr_at(self.step)
        losses = self.net(batch, curls=self.train_curls).losses
        self._check_finite(losses)
        self.optimizer.zero_grad(set_to_none=True)
        losses.total.backward()
        grad_norm = torch.nn.utils.clip_grad_norm_(
            [p for p in self.model.parameters() if p.requires_grad], self.cfg.clip)
        self.optimizer.step()
        self.step += 1
        return losses, float(grad_norm)

    def _check_finite(self, losses: Losses) -> None:
        finite = torch.isfinite(losses.total.detach()).to(torch.float32)
        if self.dist.world > 1:  # every rank stops together
            torch.distributed.all_reduce(finite, op=torch.distributed.ReduceOp.MIN)
        if finite.item() == 1.0:
            return
        bad = [k for k, v in losses.floats().items() if not math.isfinite(v) and k != "total"]
        where = (f"the last good checkpoint is {self.out / CHECKPOINT} (step {self.saved_step})"
                 if self.saved_step is not None else "no checkpoint was written yet")
        raise TrainingError(
            f"Non-finite loss at step {self.step} (terms: {', '.join(bad) or 'total'}); training "
            f"stopped before the optimiser step, so the weights were not touched; {where}. "
            "Check the data of this step, or resume with --resume and a lower --lr.")

    @torch.no_grad()
    def validate(self) -> dict[str, float]:
        """Mean loss terms over the validation split, posterior means (deterministic)."""
        if len(self.val_set) == 0:
            return {}
        self.model.eval()
        sums: dict[str, float] = {}
        for i in range(len(self.val_set)):
            terms = self.model(collate([self.val_set[i]], self.dist.device),
                               curls=self.train_curls).losses.floats()
            for k, v in terms.items():
                sums[k] = sums.get(k, 0.0) + v
        return {k: v / len(self.val_set) for k, v in sums.items()}

    # -- the loop
    def run(self, until: int | None = None) -> dict[str, float]:
        """Train to cfg.steps, or to step `until` of the same schedule (a run cut in sessions),
        with checkpoints on the way and at exit. Returns the last logged terms.
        SIGINT / SIGTERM stop at the next step boundary, checkpoint, then raise KeyboardInterrupt."""
        from tqdm import tqdm

        self.out.mkdir(parents=True, exist_ok=True)
        if self.dist.main:
            self._trim_log()
        previous = {s: signal.signal(s, self._request_stop) for s in (signal.SIGINT, signal.SIGTERM)}
        bar = tqdm(total=self.cfg.steps, initial=self.step, unit="step", dynamic_ncols=True,
                   disable=not (self.progress and self.dist.main))
        last: dict[str, float] = {}
        try:
            end = self.cfg.steps if until is None else min(until, self.cfg.steps)
            while self.step < end and not self._stop:
                start = time.perf_counter()
                losses, grad_norm = self.train_step(self.batch(self.step))
                self.seconds += time.perf_counter() - start
                bar.update(1)
                if self.step % self.cfg.log_every == 0 or self.step == self.cfg.steps:
                    last = losses.floats()
                    bar.set_postfix(loss=f"{last['total']:.4f}")
                    self._log({"step": self.step, "lr": self.cfg.lr_at(self.step - 1),
                               "grad_norm": grad_norm, "seconds": round(self.seconds, 3), **last})
                if self.step % self.cfg.checkpoint_every == 0:
                    self.checkpoint(validate=True)
        finally:
            bar.close()
            for s, handler in previous.items():
                signal.signal(s, handler)
        if self.saved_step != self.step:
            self.checkpoint(validate=not self._stop)
        if self.step >= self.cfg.steps and self.dist.main:
            atomic_save(weights_only(self.state()), self.out / MODEL)
        if self._stop:
            raise KeyboardInterrupt(f"stopped at step {self.step}; checkpoint written")
        return last

    def _request_stop(self, signum, frame) -> None:
        self._stop = True

    # -- checkpoints
    def state(self) -> dict:
        return {
            "format": FORMAT_VERSION, "train": asdict(self.cfg),
            "model_config": asdict(self.model.cfg), "step": self.step, "seconds": self.seconds,
            "git": git_revision(), "dataset": str(self.data),
            "model": self.model.state_dict(), "optimizer": self.optimizer.state_dict(),
            "rng": torch.get_rng_state(),
            "cuda_rng": torch.cuda.get_rng_state(self.dist.device) if self.dist.device.type == "cuda"
            else torch.zeros(0, dtype=torch.uint8),
        }

    def checkpoint(self, validate: bool = False) -> None:
        if self.dist.main:
            atomic_save(self.state(), self.out / CHECKPOINT)
            if validate:
                self._log({"step": self.step, "split": "val", **self.validate()})
            plot_log(self.out / LOG, self.out / PLOT)
        self.saved_step = self.step
        if self.dist.world > 1:
            torch.distributed.barrier()

    def initialise(self, path) -> list[str]:
        """Copy a checkpoint's weights of matching name and shape into the model; returns the
        names left at their initialisation (also printed, so a fine-tune says what is new).
        An output layer that has grown (more rows, the rest of its shape the same) keeps the
        checkpoint's rows and starts its new ones at zero: new outputs that add to what the
        model gives (the curls' overtones) then start as the checkpoint's model."""
        source = load_checkpoint(path, self.dist.device)["model"]
        own = self.model.state_dict()
        prefixes = tuple(f"{m.strip()}." for m in self.cfg.init_fresh.split(",") if m.strip())
        fresh = [k for k, v in own.items() if k not in source or source[k].shape != v.shape
                 or k.startswith(prefixes)]
        grown = [k for k in fresh if k in source and not k.startswith(prefixes) and _grown(source[k], own[k])]
        own.update({k: v for k, v in source.items() if k in own and k not in fresh})
        for k in grown:
            own[k] = torch.cat([source[k], own[k].new_zeros(len(own[k]) - len(source[k]), *own[k].shape[1:])])
        self.model.load_state_dict(own)
        if self.dist.main and fresh:
            print(f"initialised from {path}; new: {', '.join(k for k in fresh if k not in grown)}"
                  + (f"; grown, new rows zero: {', '.join(grown)}" if grown else ""), file=sys.stderr)
        return fresh

    def _restore(self, ckpt: dict) -> None:
        if TrainConfig(**ckpt["train"]).config != self.cfg.config:
            raise TrainingError("The checkpoint was trained with another model configuration")
        self.model.load_state_dict(ckpt["model"])
        self.optimizer.load_state_dict(ckpt["optimizer"])
        torch.set_rng_state(ckpt["rng"])
        if self.dist.device.type == "cuda" and ckpt["cuda_rng"].numel():
            torch.cuda.set_rng_state(ckpt["cuda_rng"], self.dist.device)
        self.step, self.seconds, self.saved_step = ckpt["step"], ckpt["seconds"], ckpt["step"]

    # -- the log
    def _log(self, record: dict) -> None:
        if self.dist.main:
            with open(self.out / LOG, "a") as f:
                f.write(json.dumps(record) + "\n")

    def _trim_log(self) -> None:
        """Drop lines past the checkpoint's step (written after it by an interrupted run)."""
        path = self.out / LOG
        if not path.exists():
            return
        keep = [line for line in path.read_text().splitlines()
                if line.strip() and json.loads(line)["step"] <= self.step]
        write_text(path, "".join(line + "\n" for line in keep))


def _resumable(stored: TrainConfig, given: TrainConfig) -> TrainConfig:
    changed = [f.name for f in fields(TrainConfig)
               if f.name != "steps" and getattr(stored, f.name) != getattr(given, f.name)]
    if changed:
        raise TrainingError(f"--resume continues the stored run; it cannot change {changed} "
                            "(only --steps)")
    return given


PLOTTED = ("total", "guide_curve", "dense_curve", "guide_density", "curl_shape", "curl_prior")


def plot_log(log: Path, out: Path) -> None:
    """loss.png: the main loss terms against the step, train lines and validation dots."""
    if not log.exists():
        return
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    records = [json.loads(line) for line in log.read_text().splitlines() if line.strip()]
    fig, ax = plt.subplots(figsize=(8, 4.5), dpi=100)
    for i, key in enumerate(PLOTTED):
        colour = f"C{i}"
        for split, style in (("train", "-"), ("val", "o")):
            rows = [r for r in records if r.get("split", "train") == split and key in r]
            if rows:
                ax.plot([r["step"] for r in rows], [r[key] for r in rows], style, color=colour,
                        ms=3, lw=1, label=key if split == "train" else None)
    ax.set_yscale("log")
    ax.set_xlabel("step")
    ax.set_ylabel("loss (model units); dots: validation")
    if ax.get_legend_handles_labels()[0]:
        ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    with atomic_path(out) as tmp:
        fig.savefig(tmp, format="png")
    plt.close(fig)
