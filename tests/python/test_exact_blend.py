"""tress.learn.exact_blend: the exact-guide blend's sharpness fitted as `tress densify` uses it."""
import shutil

import pytest
import torch

from tress.cli import main
from tress.core.metrics import chamfer
from tress.data.loader import HairDataset
from tress.learn.evaluate import world
from tress.learn.exact_blend import GRID, exact_from_guides, fit_sharpness
from tress.learn.train import load_model


def _loss(model, data) -> float:
    """The fit's measure: chamfer of the exact blend to the true dense curves, summed."""
    train = HairDataset(data, "train", n_guides=16, n_dense=64, augment=False)
    total = 0.0
    with torch.no_grad():
        for i in range(len(train)):
            item = {k: v[None] for k, v in train[i].items()}
            total += chamfer(world(item["dense_root"], exact_from_guides(model, item)),
                             world(item["dense_root"], item["dense_low"]))
    return total


def test_fitted_sharpness_is_no_worse_and_on_the_grid(tiny_checkpoint, tiny_dataset, one_torch_thread):
    model, _ = load_model(tiny_checkpoint)
    model.blend.log_sharpness_exact.data.fill_(float(torch.tensor(GRID[1]).log()))  # the grid's end
    start = _loss(model, tiny_dataset)
    before, after = fit_sharpness(model, tiny_dataset, guides=16, dense=64)
    assert before == pytest.approx(GRID[1])
    assert GRID[0] * 0.999 <= after <= GRID[1] * 1.001
    assert _loss(model, tiny_dataset) <= start


def test_cli_stores_the_sharpness(tiny_checkpoint, tiny_dataset, tmp_path, one_torch_thread):
    path = tmp_path / "checkpoint.pt"
    shutil.copy(tiny_checkpoint, path)
    assert main(["fit-exact", "--checkpoint", str(path), "--data", str(tiny_dataset),
                 "--hairstyles", "2"]) == 0
    model, _ = load_model(path)
    k = float(model.blend.log_sharpness_exact.detach().exp())
    assert GRID[0] * 0.999 <= k <= GRID[1] * 1.001
    # the rest of the weights are the checkpoint's
    original, _ = load_model(tiny_checkpoint)
    assert torch.equal(model.blend.score.layers[-1].weight, original.blend.score.layers[-1].weight)


def test_a_model_without_a_blend_is_refused(tiny_dataset):
    from tress.models.hair import HairModel

    with pytest.raises(ValueError, match="no guide blend"):
        fit_sharpness(HairModel("paper"), tiny_dataset)
