"""The options of training and evaluation, torch-free so the command line reads their defaults
without importing the model."""
from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class TrainConfig:
    config: str = "small"  # model configuration (tress.models.CONFIGS)
    steps: int = 10_000  # optimiser steps; the learning rate reaches final_lr at the last one
    batch: int = 4  # hairstyles per step, summed over all ranks
    lr: float = 3e-4  # appendix D
    final_lr: float = 3e-6  # appendix D: exponential decay to this
    weight_decay: float = 0.01  # torch's AdamW default; the paper gives none
    clip: float = 1.0  # gradient-norm clip: a safety net for long unattended runs, rarely reached
    guides: int = 512  # guides drawn per hairstyle (of the 1024 stored)
    dense: int = 512  # dense strands drawn per hairstyle
    seed: int = 0  # model initialisation, data order, draws, reparameterisation
    checkpoint_every: int = 500  # steps between checkpoints (and validation, plot)
    log_every: int = 10  # steps between log lines
    init: str = ""  # a checkpoint to start from (fine-tuning): its weights of the same name and
    #   shape are copied in, parts it lacks (a changed module) keep their seeded initialisation;
    #   the optimiser and the schedule start fresh. "" starts from scratch.
    init_fresh: str = ""  # with init: comma-separated modules (e.g. "curls") that keep their seeded
    #   initialisation all the same, to retrain a part from scratch while the rest fine-tunes
    train_only: str = ""  # comma-separated modules (e.g. "curls") the optimiser moves; the rest is
    #   frozen and runs without autograd, so a stage trains on its own on the frozen stages'
    #   outputs (the paper trains the curl model apart). "" trains everything. Without "curls" the
    #   curl model is skipped altogether (its logged terms read 0)
    repeat: str = ""  # comma-separated style=N: each hairstyle of that style comes N times in
    #   every epoch's order, so a style the model reconstructs worst (ponytails) is drawn more
    #   often; N = 0 leaves a style out. "" draws every hairstyle once an epoch
    kl_weight: float = 0.0  # > 0: the guide KL weight instead of the model configuration's (a
    #   smaller one lets the latent carry more of each hairstyle; the style prior, fitted on the
    #   posteriors after training, follows it). 0 keeps the configuration's
    mirror: bool = True  # mirror augmentation; False for the curl model, whose helices wind one
    #   way as the data's do (a mirrored curl winds the other way, and its phase-free shape with it)

    def __post_init__(self) -> None:
        from tress.models.config import get_config  # torch: only once a config is made

        get_config(self.config)
        for name in ("steps", "batch", "guides", "dense", "checkpoint_every", "log_every"):
            if getattr(self, name) < 1:
                raise ValueError(f"{name} must be at least 1, got {getattr(self, name)}")
        if self.kl_weight < 0:
            raise ValueError(f"kl_weight must be >= 0 (0: the configuration's), got {self.kl_weight}")
        self.repeats()  # a malformed repeat fails here, before any training
        if not 0 < self.final_lr <= self.lr:
            raise ValueError(f"Need 0 < final_lr <= lr, got lr={self.lr}, final_lr={self.final_lr}")

    def repeats(self) -> dict[str, int]:
        """repeat as {style: times}."""
        out = {}
        for part in filter(None, (p.strip() for p in self.repeat.split(","))):
            style, _, times = part.partition("=")
            if not style.strip() or not times.strip().isdigit():
                raise ValueError(f"repeat takes style=N items (N a whole number >= 0), got {part!r}")
            out[style.strip()] = int(times)
        return out

    def lr_at(self, step: int) -> float:
        """Learning rate of optimiser step `step` (0-based): lr at 0, final_lr at steps - 1."""
        progress = min(step / max(self.steps - 1, 1), 1.0)
        return self.lr * (self.final_lr / self.lr) ** progress


@dataclass(frozen=True)
class EvalConfig:
    guides: int = 512  # guides per test hairstyle, drawn from the stored 1024 as in training
    dense: int = 4096  # held-out dense strands per test hairstyle (oracle roots for Table 3)
    sample_strands: int = 1024  # strands per hairstyle for the between-hairstyle chamfers
    samples: int = 0  # prior samples; 0: as many as test hairstyles
    temperature: float = 1.0  # z ~ N(0, T^2 I)
    seed: int = 0
    # Draws of each style for the recognition figures: the share recognised, which 10 draws
    # measured to +-0.15 (side_part 3 of 10 in one eval, 15 of 20 on other seeds).
    style_samples: int = 30
    # Independent sets of samples (and of training hairstyles in their place) whose MMD, COV
    # and 1-NNA against the test split are averaged: with a few tens of hairstyles a set, one
    # set's 1-NNA moves by 0.1 from one seed to the next.
    draws: int = 5
