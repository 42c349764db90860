from pathlib import Path

import pytest

from tress.tools.parametric_hair import sample_hairstyle

FIXTURES = Path(__file__).resolve().parents[1] / "fixtures"


@pytest.fixture(scope="session")
def straight():
    """(400, 100, 3) straight sample strands."""
    return sample_hairstyle(400, seed=1).dense()


@pytest.fixture(scope="session")
def curly():
    """(400, 100, 3) strands with 8 mm curls."""
    return sample_hairstyle(400, seed=2, curl_radius=0.008).dense()


@pytest.fixture(scope="session")
def tiny_dataset(tmp_path_factory):
    """A 6-hairstyle dataset of 300-strand hairstyles: 4 train, 1 val, 1 test."""
    from tress.data.build import build
    from tress.data.config import BuildConfig

    out = tmp_path_factory.mktemp("tiny_dataset")
    build(out, BuildConfig(count=6, strands=300, guides=32, val_fraction=0.2, test_fraction=0.2),
          workers=1, progress=False)
    return out


@pytest.fixture()
def one_torch_thread():
    """Small tensors: one thread is as fast, and two threads on a shared 2-core machine slow
    down many times over when another process holds a core."""
    import torch

    threads = torch.get_num_threads()
    torch.set_num_threads(1)
    yield
    torch.set_num_threads(threads)


@pytest.fixture(scope="session")
def tiny_checkpoint(tiny_dataset, tmp_path_factory):
    """A `small` model trained 2 steps on the tiny dataset (untrained weights would do as well
    for the export tests; these have gone through the training code)."""
    import torch

    from tress.learn.config import TrainConfig
    from tress.learn.train import Trainer

    threads = torch.get_num_threads()
    torch.set_num_threads(1)
    out = tmp_path_factory.mktemp("tiny_run")
    Trainer(tiny_dataset, out, TrainConfig(steps=2, batch=2, guides=16, dense=16),
            progress=False).run()
    torch.set_num_threads(threads)
    return out / "checkpoint.pt"


@pytest.fixture(scope="session")
def tiny_package(tiny_checkpoint, tmp_path_factory):
    """The tiny checkpoint exported as a model package."""
    from tress_export.export import export_package

    out = tmp_path_factory.mktemp("tiny_package")
    export_package(tiny_checkpoint, out, progress=False)
    return out
