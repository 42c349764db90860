"""The torch Dataset training reads: per hairstyle, guides and other dense strands (appendix D).

Each item draws n_guides of the hairstyle's stored k-medoids guides (1024 stored, 512 drawn:
half the set still captures the hairstyle and the subsampling keeps the model from overfitting)
and n_dense strands that are not guides, then augments (train split): one random mirror and one
scale in [0.95, 1.1] for the whole hairstyle. Draws are seeded by (seed, epoch, index), so a
resumed run sees exactly the data it would have seen (call set_epoch, as with
DistributedSampler); mirror=False keeps the scale and drops the mirror. A hairstyle with fewer
strands than asked for is drawn with replacement.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
import torch
from torch.utils.data import Dataset

from tress.data.augment import Strands, random_augment
from tress.data.build import SPLITS, load_card
from tress.data.shard import Shard


class HairDataset(Dataset):
    """Items are dicts of tensors (G = n_guides, D = n_dense):

    guide_uv (G, 2), guide_root (G, 3), guide_low (G, 16, 3)             float32
    dense_uv (D, 2), dense_root (D, 3), dense_low (D, 16, 3), dense_high (D, 32, 3)  float32
    style    () int64, index into `self.styles`
    """

    def __init__(self, root, split: str = "train", *, n_guides: int = 512, n_dense: int = 512,
                 augment: bool | None = None, mirror: bool = True, seed: int = 0,
                 cache: bool = True) -> None:
        if split not in SPLITS:
            raise ValueError(f"split must be one of {SPLITS}, got {split!r}")
        if n_guides < 1 or n_dense < 1:
            raise ValueError(f"n_guides and n_dense must be positive, got {n_guides}, {n_dense}")
        self.root = Path(root)
        card = load_card(self.root)
        self.names: list[str] = card["splits"][split]["names"]
        self.styles: list[str] = sorted(card["styles"])
        self.n_guides, self.n_dense = n_guides, n_dense
        self.augment = split == "train" if augment is None else augment
        self.mirror = mirror  # with augment: False scales only
        self.seed, self.epoch = seed, 0
        self._cache: dict[int, Shard] | None = {} if cache else None

    def __len__(self) -> int:
        return len(self.names)

    def set_epoch(self, epoch: int) -> None:
        self.epoch = epoch

    def shard(self, index: int) -> Shard:
        if self._cache is not None and index in self._cache:
            return self._cache[index]
        shard = Shard.load(self.root / "shards" / f"{self.names[index]}.npz")
        if self._cache is not None:
            self._cache[index] = shard
        return shard

    def __getitem__(self, index: int) -> dict[str, torch.Tensor]:
        shard = self.shard(index)
        rng = np.random.default_rng([self.seed, self.epoch, index])
        others = np.setdiff1d(np.arange(len(shard)), shard.guides, assume_unique=True)
        if len(others) == 0:  # a hairstyle made only of guides: its dense set is itself
            others = shard.guides
        guides = _draw(rng, shard.guides, self.n_guides)
        dense = _draw(rng, others, self.n_dense)
        sets = [_strands(shard, guides), _strands(shard, dense)]
        if self.augment:
            sets = random_augment(sets, rng, self.mirror)
        g, d = sets
        return {
            "guide_uv": torch.from_numpy(g.root_uv), "guide_root": torch.from_numpy(g.root),
            "guide_low": torch.from_numpy(g.low),
            "dense_uv": torch.from_numpy(d.root_uv), "dense_root": torch.from_numpy(d.root),
            "dense_low": torch.from_numpy(d.low), "dense_high": torch.from_numpy(d.high),
            "style": torch.tensor(self.styles.index(shard.style), dtype=torch.int64),
        }


def _draw(rng: np.random.Generator, pool: np.ndarray, n: int) -> np.ndarray:
    return rng.choice(pool, size=n, replace=len(pool) < n)


def _strands(shard: Shard, index: np.ndarray) -> Strands:
    return Strands(root_uv=shard.root_uv[index].astype(np.float32),
                   root=shard.root[index].astype(np.float32),
                   low=shard.low[index].astype(np.float32),
                   high=shard.high[index].astype(np.float32))
