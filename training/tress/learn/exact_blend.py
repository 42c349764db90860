"""The exact-guide blend's sharpness, fitted after training as `tress densify` uses it.

`tress densify` (tress.runtime.edit) encodes an artist's guides alone and blends their own curves with
the guide blend's second sharpness (docs/model.md "Guide blend"). Training fits that sharpness
on features of guides and dense strands encoded together, and guides alone encode a smoother
field; so it is fitted again here the way densify uses it: over training hairstyles, the
sharpness whose blend of the true guides' curves comes nearest the true dense hair by chamfer
distance (Table 3's measure), from a grid in log k. Not by the training loss: a pointwise MSE
rewards averaging the neighbours (on the shipped model it picks k = 2.2, which loses to copying
the nearest guide by chamfer), while hair is many distinct strands.
"""
from __future__ import annotations

import math

import torch

from tress.core.metrics import chamfer
from tress.models.hair import HairModel

GRID = (2.0, 32.0, 25)  # k from, to, and how many, log-spaced (1 / d^k weights before the scores)


def guides_only(model: HairModel, item: dict[str, torch.Tensor]):
    """What `tress densify` has of a loader item: the field encoded from its guides alone and
    the guides' local features -> (field, guide features)."""
    alone = {**item, "dense_uv": item["guide_uv"], "dense_low": item["guide_low"]}
    field, _ = model.decode(model.encode(alone)[0])
    return field, model.guide_features(field, model.roots(item["guide_uv"], item["guide_root"]))


def exact_from_guides(model: HairModel, item: dict[str, torch.Tensor], field=None, features=None
                      ) -> torch.Tensor:
    """The item's dense curves (1, D, 16, 3) blended from its true guides as densify does
    (field and features: guides_only's, where already computed)."""
    if field is None:
        field, features = guides_only(model, item)
    roots = model.roots(item["dense_uv"], item["dense_root"])
    return model.densify(field, roots, item["guide_uv"], features, item["guide_low"]).blend


@torch.no_grad()
def fit_sharpness(model: HairModel, data, *, hairstyles: int = 24, guides: int = 512,
                  dense: int = 1024) -> tuple[float, float]:
    """Set model.blend.log_sharpness_exact to the best k of GRID on `hairstyles` training
    hairstyles of `data` (a dataset folder) -> (k before, k after)."""
    from tqdm import tqdm

    from tress.data.loader import HairDataset
    from tress.learn.evaluate import world

    if model.blend is None:
        raise ValueError("this model has no guide blend (config guide_blend is off): nothing to fit")
    train = HairDataset(data, "train", n_guides=guides, n_dense=dense, augment=False)
    picks = torch.linspace(0, len(train) - 1, min(hairstyles, len(train))).round().long().tolist()
    parameter = model.blend.log_sharpness_exact
    before = float(parameter.exp())
    grid = torch.logspace(math.log10(GRID[0]), math.log10(GRID[1]), GRID[2])
    loss = torch.zeros(len(grid), dtype=torch.float64)
    model.eval()
    for i in tqdm(picks, desc="fitting the exact blend", unit="hairstyle", disable=None):
        item = {k: v[None] for k, v in train[i].items()}
        field, features = guides_only(model, item)
        true = world(item["dense_root"], item["dense_low"])
        for j, k in enumerate(grid):
            parameter.fill_(float(k.log()))
            blend = exact_from_guides(model, item, field, features)
            loss[j] += chamfer(world(item["dense_root"], blend), true)
    parameter.fill_(float(grid[loss.argmin()].log()))
    return before, float(parameter.exp())
