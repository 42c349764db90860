"""`tress dataset build OUT`: groom (or read), decompose, choose guides, store one shard each.

The build is a plan of items fixed by the options (plan.json), then one shard per item written
atomically (shard.py), so it can be killed at any point, even by SIGKILL, and a rerun with the same
options finishes the remaining items; the shards are identical to an uninterrupted build's because
each depends only on its own (style, seed) or file. When every shard exists, dataset.json (the
card: counts, styles, splits, seeds, sizes, measured float16 error) is written, also atomically.

Layout of OUT:
  plan.json            the options and the item list; a rerun with other options is refused
  shards/NNNNN_style.npz
  dataset.json         the card, present once the build is complete
"""
from __future__ import annotations

import json
import os
from collections import Counter
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import asdict, dataclass
from multiprocessing import get_context
from pathlib import Path

import numpy as np
from tqdm import tqdm

from tress.atomic import write_text
from tress.core.hairstyle import Hairstyle
from tress.core.spectral import DEFAULT, decompose
from tress.data.config import BuildConfig
from tress.data.shard import FORMAT_VERSION, Shard

SPLITS = ("train", "val", "test")
FILE_STYLE = "file"  # style label of hairstyles read with --include
OFF_SCALP_M = 0.002  # a file whose roots lie a median 2 mm off the scalp is aligned first


@dataclass(frozen=True)
class Item:
    """One hairstyle of the plan: groomed from (style, seed), or read from `source`."""

    index: int
    style: str
    seed: int
    source: str  # "synth" or a file path

    @property
    def name(self) -> str:
        return f"{self.index:05d}_{self.style}"


def style_of(name: str) -> str:
    """The style of a shard name (Item.name), without opening the shard."""
    return name.split("_", 1)[1]


def plan(config: BuildConfig) -> list[Item]:
    """The items of a build: styles dealt round-robin in a seeded order, then included files."""
    from tress.synth import STYLES

    rng = np.random.default_rng(config.seed)
    styles = sorted(STYLES)
    order = rng.permutation(config.count) % len(styles)  # balanced histogram, shuffled order
    seeds = rng.choice(2**31 - 1, size=config.count, replace=False)
    items = [Item(i, styles[order[i]], int(seeds[i]), "synth") for i in range(config.count)]
    for path in _included_files(config.include):
        items.append(Item(len(items), FILE_STYLE, -1, str(path)))
    return items


def build(out: Path, config: BuildConfig, workers: int = 2, progress: bool = True) -> dict:
    """Build (or finish building) the dataset in `out`; returns the card."""
    if workers < 1:
        raise ValueError(f"workers must be at least 1, got {workers}")
    out = Path(out)
    shards = out / "shards"
    shards.mkdir(parents=True, exist_ok=True)
    items = plan(config)
    _write_plan(out, config, items)
    for stale in shards.glob(".*.tmp"):  # left by a killed worker; never renamed, never read
        stale.unlink()
    pending = [item for item in items if not (shards / f"{item.name}.npz").exists()]
    bar = tqdm(total=len(items), initial=len(items) - len(pending), desc="hairstyles",
               unit="hairstyle", disable=not progress)
    if workers == 1:
        for item in pending:
            make_shard(item, config, shards)
            bar.update()
    else:
        os.environ.setdefault("OMP_NUM_THREADS", "1")  # one BLAS thread per worker process
        with ProcessPoolExecutor(workers, mp_context=get_context("spawn")) as pool:
            for future in as_completed([pool.submit(make_shard, it, config, shards) for it in pending]):
                future.result()
                bar.update()
    bar.close()
    card = _card(out, config, items)
    _write_json(out / "dataset.json", card)
    return card


def make_shard(item: Item, config: BuildConfig, shards: Path) -> Path:
    """Groom or read one hairstyle, decompose it, choose its guides, save its shard."""
    from tress.core.guides import select_guides

    hair = _hairstyle(item, config)
    spectrum = decompose(hair)
    k = min(config.guides, len(spectrum))
    guides = select_guides(spectrum.world_low(), k, "kmedoids", seed=max(item.seed, 0))
    shard = Shard.from_spectrum(spectrum, guides.index, style=item.style, seed=item.seed,
                                source=item.source)
    path = shards / f"{item.name}.npz"
    shard.save(path)
    return path


def load_card(root: Path) -> dict:
    path = Path(root) / "dataset.json"
    if not path.exists():
        raise FileNotFoundError(f"{path} is missing: the dataset is not built (or not finished); "
                                f"run `tress dataset build {root}` to complete it")
    return json.loads(path.read_text())


# ---------------------------------------------------------------------- helpers
def _hairstyle(item: Item, config: BuildConfig) -> Hairstyle:
    if item.source == "synth":
        from tress.synth import groom

        return groom(item.style, item.seed, n_strands=config.strands)
    from tress import formats
    from tress.head.sdf import CANONICAL_HEAD

    hair = formats.read(item.source)
    if np.median(np.abs(CANONICAL_HEAD.sdf(hair.roots.astype(np.float64)))) > OFF_SCALP_M:
        from tress.placement.align import align

        hair = align(hair, up="auto", front="auto", yaw=True, conform=True).hairstyle
    return hair.resample(DEFAULT.n_points)


def _included_files(folder) -> list[Path]:
    if folder is None:
        return []
    from tress import formats

    folder = Path(folder)
    if not folder.is_dir():
        raise ValueError(f"--include {folder}: not a folder")
    return sorted(p for p in folder.iterdir() if p.suffix.lower() in formats.READ_FORMATS)


def _split(config: BuildConfig, items: list[Item]) -> dict[str, list[str]]:
    """Split by hairstyle with a seeded permutation (exact counts, fixed by the seed)."""
    names = [item.name for item in items]
    order = np.random.default_rng([config.seed, 1]).permutation(len(names))
    n_test = round(config.test_fraction * len(names))
    n_val = round(config.val_fraction * len(names))
    test, val = order[:n_test], order[n_test : n_test + n_val]
    train = order[n_test + n_val :]
    return {split: sorted(names[i] for i in idx) for split, idx in zip(SPLITS, (train, val, test))}


def _card(out: Path, config: BuildConfig, items: list[Item]) -> dict:
    splits = _split(config, items)
    style = {item.name: item.style for item in items}
    low_err, high_err, strands, size = 0.0, 0.0, Counter(), 0
    for item in items:
        path = out / "shards" / f"{item.name}.npz"
        shard = Shard.load(path)
        low_err, high_err = max(low_err, shard.low_f16_max_m), max(high_err, shard.high_f16_max)
        strands[len(shard)] += 1
        size += path.stat().st_size
    return {
        "format": FORMAT_VERSION,
        "config": asdict(config),
        "hairstyles": len(items),
        "strands_per_hairstyle": {str(k): v for k, v in sorted(strands.items())},
        "styles": dict(sorted(Counter(style.values()).items())),
        "splits": {s: {"count": len(names), "styles": dict(sorted(Counter(style[n] for n in names).items())),
                       "names": names} for s, names in splits.items()},
        "seeds": {item.name: item.seed for item in items},
        "representation": {"n_points": DEFAULT.n_points, "low_cut": DEFAULT.low_cut,
                           "high_cut": DEFAULT.high_cut, "low_points": DEFAULT.low_points},
        "float16": {"low_max_error_m": low_err, "high_max_error": high_err},
        "size_bytes": size,
    }


def _write_plan(out: Path, config: BuildConfig, items: list[Item]) -> None:
    plan_doc = {"format": FORMAT_VERSION, "config": asdict(config), "items": [asdict(i) for i in items]}
    path = out / "plan.json"
    if path.exists():
        old = json.loads(path.read_text())
        if old != json.loads(json.dumps(plan_doc)):
            raise ValueError(f"{out} holds a dataset planned with other options ({old['config']}); "
                             "build into a new folder, or pass the same options to resume")
        return
    _write_json(path, plan_doc)


def _write_json(path: Path, data: dict) -> None:
    write_text(path, json.dumps(data, indent=1))
