import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from tress.core.spectral import compose
from tress.data.augment import Strands, mirror, random_augment, scale
from tress.data.build import build
from tress.data.config import BuildConfig
from tress.data.loader import HairDataset
from tress.data.shard import Shard
from tress.head.scalp import canonical_scalp
from tress.head.sdf import CANONICAL_HEAD

TINY = BuildConfig(count=6, strands=300, guides=32)
TINY_ARGS = ["--count", "6", "--strands", "300", "--guides", "32"]


@pytest.fixture(scope="module")
def tiny(tmp_path_factory):
    out = tmp_path_factory.mktemp("tiny")
    return out, build(out, TINY, workers=1, progress=False)


def _shards(root: Path) -> dict[str, Shard]:
    return {p.stem: Shard.load(p) for p in sorted((root / "shards").glob("*.npz"))}


def test_card_counts_styles_and_shards(tiny):
    out, card = tiny
    assert card["hairstyles"] == 6 and sum(card["styles"].values()) == 6
    assert sum(s["count"] for s in card["splits"].values()) == 6
    names = [n for s in card["splits"].values() for n in s["names"]]
    assert sorted(names) == sorted(card["seeds"])  # every hairstyle in exactly one split
    shards = _shards(out)
    assert len(shards) == 6 and card["size_bytes"] == sum(p.stat().st_size for p in (out / "shards").iterdir())
    for shard in shards.values():
        assert shard.low.shape == (300, 16, 3) and shard.high.shape == (300, 32, 3)
        assert shard.low.dtype == np.float16 and shard.root.dtype == np.float32
        assert len(np.unique(shard.guides)) == 32 and np.all(np.diff(shard.guides) > 0)
    assert card["float16"]["low_max_error_m"] < 5e-4  # measured ~1e-4 m


def test_same_options_give_the_same_shards(tiny, tmp_path):
    out, _ = tiny
    build(tmp_path, TINY, workers=2, progress=False)  # and processes change nothing
    a, b = _shards(out), _shards(tmp_path)
    assert a.keys() == b.keys()
    for name in a:
        for field in ("root_uv", "root", "low", "high", "guides"):
            np.testing.assert_array_equal(getattr(a[name], field), getattr(b[name], field))


def test_killed_build_resumes_to_the_same_shards(tiny, tmp_path):
    out, _ = tiny
    cmd = [sys.executable, "-m", "tress.cli", "dataset", "build", str(tmp_path), *TINY_ARGS,
           "--workers", "1"]
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.monotonic() + 120
    while not list((tmp_path / "shards").glob("*.npz")) and time.monotonic() < deadline:
        time.sleep(0.05)
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    done = len(list((tmp_path / "shards").glob("*.npz")))
    assert 1 <= done < 6 and not (tmp_path / "dataset.json").exists()
    assert subprocess.run(cmd, capture_output=True).returncode == 0
    a, b = _shards(out), _shards(tmp_path)
    assert a.keys() == b.keys()
    for name in a:
        np.testing.assert_array_equal(a[name].low, b[name].low)
        np.testing.assert_array_equal(a[name].guides, b[name].guides)
    assert not list((tmp_path / "shards").glob(".*"))  # no temp file left behind
    assert json.loads((tmp_path / "dataset.json").read_text())["seeds"] == json.loads(
        (out / "dataset.json").read_text())["seeds"]


def test_other_options_are_refused(tiny):
    out, _ = tiny
    with pytest.raises(ValueError, match="planned with other options"):
        build(out, BuildConfig(count=7, strands=300, guides=32), workers=1, progress=False)


def test_loader_shapes_and_determinism(tiny):
    out, card = tiny
    ds = HairDataset(out, "train", n_guides=16, n_dense=24)
    assert len(ds) == card["splits"]["train"]["count"]
    item = ds[0]
    shapes = {k: tuple(v.shape) for k, v in item.items()}
    assert shapes == {"guide_uv": (16, 2), "guide_root": (16, 3), "guide_low": (16, 16, 3),
                      "dense_uv": (24, 2), "dense_root": (24, 3), "dense_low": (24, 16, 3),
                      "dense_high": (24, 32, 3), "style": ()}
    again = ds[0]
    assert all(np.array_equal(item[k], again[k]) for k in item)
    ds.set_epoch(1)
    assert not np.array_equal(item["guide_low"], ds[0]["guide_low"])


def test_loader_draws_guides_from_guides_and_dense_from_the_rest(tiny):
    out, _ = tiny
    ds = HairDataset(out, "train", n_guides=32, n_dense=200, augment=False)
    shard = ds.shard(0)
    item = ds[0]
    guide_roots = {tuple(r) for r in shard.root[shard.guides]}
    assert {tuple(r) for r in item["guide_root"].numpy()} == guide_roots  # all 32, no repeats
    assert not guide_roots & {tuple(r) for r in item["dense_root"].numpy()}


def _strands(tiny, n=50):
    shard = Shard.load(sorted((tiny[0] / "shards").glob("*.npz"))[0])
    f = lambda a: a[:n].astype(np.float32)  # noqa: E731
    return Strands(f(shard.root_uv), f(shard.root), f(shard.low), f(shard.high))


def test_mirror_twice_is_the_original_and_mirrors_the_composed_hair(tiny):
    s = _strands(tiny)
    twice = mirror(mirror(s))
    for field in ("root_uv", "root", "low", "high"):
        np.testing.assert_allclose(getattr(twice, field), getattr(s, field), atol=1e-6)
    m = mirror(s)
    hair = compose(s.root, s.low, s.high)  # (S, 100, 3)
    mirrored = CANONICAL_HEAD.mirror_x(hair.reshape(-1, 3)).reshape(hair.shape)
    np.testing.assert_allclose(compose(m.root, m.low, m.high), mirrored, atol=1e-5)
    np.testing.assert_allclose(m.root_uv, canonical_scalp().to_uv(m.root), atol=1e-4)


def test_scale_changes_shapes_not_roots(tiny):
    s = _strands(tiny)
    t = scale(s, 1.1)
    np.testing.assert_array_equal(t.root, s.root)
    np.testing.assert_allclose(t.low, 1.1 * s.low, rtol=1e-6)
    with pytest.raises(ValueError, match="positive"):
        scale(s, 0.0)
    a, b = random_augment([s, s], np.random.default_rng(3))
    np.testing.assert_array_equal(a.low, b.low)  # one draw for the whole hairstyle
