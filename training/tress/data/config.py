"""The options of a dataset build (`tress dataset build`); plan.json records them."""
from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class BuildConfig:
    """Options of a build; plan.json records them."""

    count: int = 600  # synthetic hairstyles (the paper trained on 658 hairstyles)
    seed: int = 0  # base seed: style order, per-hairstyle seeds and the split
    strands: int = 10_000  # strands per synthetic hairstyle, as in the paper's data
    guides: int = 1024  # k-medoids guides stored per hairstyle (training subsamples 512)
    include: str | None = None  # a folder of real hairstyle files mixed in
    val_fraction: float = 0.05  # held out by hairstyle; 600 -> 30 val and 30 test, as the paper's
    test_fraction: float = 0.05

    def __post_init__(self) -> None:
        if not 0 <= self.count <= 100_000:
            raise ValueError(f"count must be between 0 and 100,000, got {self.count}")
        if not 1 <= self.strands <= 1_000_000:
            raise ValueError(f"strands must be between 1 and 1,000,000, got {self.strands}")
        if self.guides < 1:
            raise ValueError(f"guides must be at least 1, got {self.guides}")
        if not (0 <= self.val_fraction < 1 and 0 <= self.test_fraction < 1
                and self.val_fraction + self.test_fraction < 1):
            raise ValueError("val_fraction and test_fraction must be in [0, 1) and sum below 1")
