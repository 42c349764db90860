"""`make bench`: speed and memory of the representation on a 10,000-strand, 100-point hairstyle,
and of a training step of each model configuration.

Every stage runs in a fresh spawned interpreter. Two memory figures: "work MB", the peak of
numpy allocations during the measured call alone (tracemalloc; numpy reports to it, the kmedoids
core's own buffers are not seen), and "peak MB", the process's peak resident memory (ru_maxrss),
which also holds the interpreter (~80 MB, "baseline") and making the input hairstyle.
Times are the best of a few runs where a stage is cheap.
"""
from __future__ import annotations

import json
import multiprocessing as mp
import platform
import resource
import sys
import time
import tracemalloc
from contextlib import contextmanager

import numpy as np

N_STRANDS = 10_000
K = 512


def _hair(n=N_STRANDS):
    from tress.tools.parametric_hair import sample_hairstyle

    return sample_hairstyle(n, seed=0, curl_radius=0.006)


def _features(n=N_STRANDS):
    from tress.core.spectral import decompose

    hair = _hair(n)
    return decompose(hair.dense(), root_uv=np.zeros((n, 2))).world_low()


def _peak_mb() -> float:
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024


@contextmanager
def _measured(result: dict):
    """Time the block and record its peak numpy allocation into `result`."""
    tracemalloc.start()
    start = time.perf_counter()
    yield
    result["seconds"] = time.perf_counter() - start
    result["work_mb"] = tracemalloc.get_traced_memory()[1] / 2**20
    tracemalloc.stop()
    result["peak_mb"] = _peak_mb()


def stage_baseline():
    _hair(10)
    return {"peak_mb": _peak_mb(), "work_mb": None}


def stage_spectral():
    from tress.core.spectral import compose_spectrum, decompose

    strands = _hair().dense()
    uv = np.zeros((len(strands), 2))
    compose_spectrum(decompose(strands[:8], root_uv=uv[:8]))  # builds the cached operators
    runs = []
    for _ in range(5):
        runs.append({})
        with _measured(runs[-1]):
            compose_spectrum(decompose(strands, root_uv=uv))
    return min(runs, key=lambda run: run["seconds"])


def stage_kmedoids(max_iter):
    from tress.core.guides import select_guides

    features, result = _features(), {}
    with _measured(result):
        result["chamfer"] = select_guides(features, K, "kmedoids", max_iter=max_iter).loss
    return result


def stage_kmedoids_package_default():
    """FasterPAM as the kmedoids package runs it by default: random start, to convergence."""
    import kmedoids

    from tress.core.metrics import chamfer_one_way, pairwise_distance

    features, result = _features(), {}
    with _measured(result):
        dist = pairwise_distance(features, features, np.float32)
        medoids = kmedoids.fasterpam(dist, K, init="random", random_state=0, n_cpu=1).medoids
    result["chamfer"] = chamfer_one_way(features, features[medoids])
    return result


def stage_kmedoids_sampled(n, max_exact):
    from tress.core.guides import select_guides

    features, result = _features(n), {}
    with _measured(result):
        result["chamfer"] = select_guides(features, K, "kmedoids", max_exact=max_exact).loss
    return result


def stage_chamfer_100k():
    from tress.core.metrics import chamfer

    dense, guides, result = _features(100_000), _features(N_STRANDS), {}
    with _measured(result):
        chamfer(dense, guides)
    return result


RESAMPLE = (11_400, 16, 100)  # strands, points in, points out: a TressFX groom's size


def stage_resample():
    """Hairstyle.resample against the one-scipy-spline-a-strand loop it replaced (the baseline,
    same machine and run)."""
    from scipy.interpolate import CubicSpline

    from tress.core.hairstyle import Hairstyle

    n_strands, p, n = RESAMPLE
    hair = Hairstyle.from_dense(_features(n_strands)[:, :p])
    result = {}
    with _measured(result):  # tracemalloc slows the many small allocations: memory only
        out = hair.resample(n).dense()
    seconds = []
    for _ in range(5):
        start = time.perf_counter()
        hair.resample(n)
        seconds.append(time.perf_counter() - start)
    start = time.perf_counter()
    for i, strand in enumerate(hair.dense().astype(np.float64)):
        chord = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(strand, axis=0), axis=1))])
        spline = CubicSpline(chord, strand, axis=0)
        s = np.linspace(0.0, chord[-1], 8 * n)
        fine = spline(s)
        arc = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(fine, axis=0), axis=1))])
        assert np.abs(spline(np.interp(np.linspace(0.0, arc[-1], n), arc, s)) - out[i]).max() < 1e-6
    return {**result, "seconds": min(seconds), "baseline_seconds": time.perf_counter() - start}


def stage_synth():
    from tress.synth import bench_styles

    return bench_styles(N_STRANDS)


def stage_dataset_item():
    """One dataset shard: groom, decompose, 1024 k-medoids guides, save."""
    import tempfile
    from pathlib import Path

    from tress.data.build import Item, make_shard
    from tress.data.config import BuildConfig

    item, result = Item(0, "medium_straight", 1, "synth"), {}
    with tempfile.TemporaryDirectory() as tmp, _measured(result):
        make_shard(item, BuildConfig(), Path(tmp))
    return result


TRAIN_BATCH = (4, 512, 512)  # hairstyles, guides, dense strands: the training defaults


def stage_train(config, threads):
    """Training steps (forward, backward, AdamW) per second on a loader-shaped batch."""
    import torch

    from tress.models.hair import HairModel
    from tress.tools.parametric_hair import sample_batch

    torch.set_num_threads(threads)
    torch.manual_seed(0)
    model = HairModel(config)
    optimizer = torch.optim.AdamW(model.parameters(), lr=3e-4)
    batch = sample_batch(*TRAIN_BATCH)
    times = []
    for _ in range(12):
        start = time.perf_counter()
        loss = model(batch).losses.total
        optimizer.zero_grad()
        loss.backward()
        optimizer.step()
        times.append(time.perf_counter() - start)
    seconds = float(np.median(times[2:]))  # two warm-up steps
    return {"seconds": seconds, "steps_per_second": 1 / seconds, "peak_mb": _peak_mb(),
            "work_mb": None}


GENERATION_STRANDS = (10_000, 100_000)
SHIPPED_CHECKPOINT = "checkpoints/small.pt"


def stage_generate_onnx(strands):
    """The ONNX generator on the shipped package: per-stage seconds, best of 3 after a warm-up."""
    from tress.runtime.generate import Recipe, generate
    from tress.runtime.package import ModelPackage

    package = ModelPackage()
    generate(package, Recipe(seed=0, strands=1000))  # sessions created, caches warm
    runs = [generate(package, Recipe(seed=0, strands=strands)).timings for _ in range(3)]
    best = min(runs, key=lambda t: t["total"])
    return {**best, "seconds": best["total"], "peak_mb": _peak_mb(), "work_mb": None}


def stage_generate_torch(strands):
    """The same path in PyTorch eager (tress.runtime.torch_generate.generate + compose), 2 threads."""
    from pathlib import Path

    import torch

    from tress.core.spectral import compose
    from tress.learn.train import load_model
    from tress.runtime.torch_generate import generate

    torch.set_num_threads(mp.cpu_count())
    model, _ = load_model(Path(__file__).resolve().parents[3] / SHIPPED_CHECKPOINT)

    def once():
        g = torch.Generator().manual_seed(0)
        start = time.perf_counter()
        gen = generate(model, torch.randn(1, model.cfg.latent, generator=g), 512, strands, g)
        middle = time.perf_counter()
        compose(gen.dense_root[0].numpy(), gen.dense_low[0].numpy(), gen.dense_high[0].numpy())
        end = time.perf_counter()
        return {"model": middle - start, "compose": end - middle, "total": end - start}

    once()
    best = min((once() for _ in range(3)), key=lambda t: t["total"])
    return {**best, "seconds": best["total"], "peak_mb": _peak_mb(), "work_mb": None}


def _run(ctx, fn, *args):
    with ctx.Pool(1) as pool:
        return pool.apply(fn, args)


def main() -> int:
    ctx = mp.get_context("spawn")
    machine = f"{platform.processor() or platform.machine()}, {mp.cpu_count()} cores, Python {platform.python_version()}"
    print(f"Tress representation benchmark: {N_STRANDS} strands x 100 points, k = {K}\n{machine}\n")
    r = {
        "baseline": _run(ctx, stage_baseline),
        "spectral": _run(ctx, stage_spectral),
        "kmedoids": _run(ctx, stage_kmedoids, 3),
        "kmedoids_converged": _run(ctx, stage_kmedoids, 100),
        "kmedoids_package_default": _run(ctx, stage_kmedoids_package_default),
        "kmedoids_sampled_10k": _run(ctx, stage_kmedoids_sampled, N_STRANDS, 5000),
        "kmedoids_sampled_100k": _run(ctx, stage_kmedoids_sampled, 100_000, 12_000),
        "chamfer_100k_x_10k": _run(ctx, stage_chamfer_100k),
    }
    r["resample"] = _run(ctx, stage_resample)
    synth = _run(ctx, stage_synth)
    r["dataset_item"] = _run(ctx, stage_dataset_item)
    train = {f"{config}, {threads} thread{'s' * (threads > 1)}": _run(ctx, stage_train, config, threads)
             for config in ("small", "grid-baseline", "paper") for threads in (1, mp.cpu_count())}
    full = r["kmedoids_converged"]["chamfer"]
    rows = [
        ("interpreter + numpy/scipy (baseline)", "baseline"),
        ("decompose + compose, 10k strands", "spectral"),
        ("k-medoids k=512 (default: 3 passes)", "kmedoids"),
        ("k-medoids to convergence", "kmedoids_converged"),
        ("kmedoids package default (random init)", "kmedoids_package_default"),
        ("k-medoids sampled 5k of 10k + refine", "kmedoids_sampled_10k"),
        ("k-medoids 100k strands (sampled 12k)", "kmedoids_sampled_100k"),
        ("chamfer 100k x 10k strands", "chamfer_100k_x_10k"),
        ("dataset shard (groom + decompose + k=1024)", "dataset_item"),
    ]
    print(f"{'stage':<42} {'seconds':>8} {'chamfer x1e-4':>14} {'vs converged':>13} "
          f"{'work MB':>8} {'peak MB':>8}")
    for name, key in rows:
        row = r[key]
        seconds, loss, work = row.get("seconds"), row.get("chamfer"), row.get("work_mb")
        same_set = loss is not None and "100k" not in key  # the 100k row is another hairstyle
        print(f"{name:<42} "
              + (f"{seconds:8.3f} " if seconds is not None else " " * 9)
              + (f"{loss * 1e4:14.4f} " if loss is not None else " " * 15)
              + (f"{(loss / full - 1) * 100:+12.2f}% " if same_set else " " * 14)
              + (f"{work:8.0f} " if work is not None else " " * 9)
              + f"{row['peak_mb']:8.0f}")
    row, (n_strands, p, n) = r["resample"], RESAMPLE
    print(f"\nresample {n_strands} strands of {p} points to {n}: {row['seconds']:.3f} s, "
          f"{row['baseline_seconds'] / row['seconds']:.0f} x faster than a scipy spline a strand "
          f"({row['baseline_seconds']:.2f} s); work {row['work_mb']:.0f} MB")
    print(f"\ngroom one {N_STRANDS}-strand hairstyle (seconds, one process):")
    for style, seconds in synth.items():
        print(f"  {style:<18} {seconds:6.3f}")
    r["synth"] = synth
    b, g, d = TRAIN_BATCH
    print(f"\ntraining step (batch {b}, {g} guides + {d} dense strands; forward, backward, AdamW):")
    print(f"  {'config':<26} {'s/step':>7} {'steps/s':>8} {'peak MB':>8}")
    for name, row in train.items():
        print(f"  {name:<26} {row['seconds']:7.3f} {row['steps_per_second']:8.2f} {row['peak_mb']:8.0f}")
    r["train"] = train

    generation = {}
    for strands in GENERATION_STRANDS:
        generation[f"onnxruntime, {strands}"] = _run(ctx, stage_generate_onnx, strands)
        generation[f"pytorch eager, {strands}"] = _run(ctx, stage_generate_torch, strands)
    stages = ("guide_field", "roots", "guide_curves", "curl_field", "strands", "model",
              "compose", "total")
    print("\ngeneration, one hairstyle, 512 guides (seconds; onnxruntime from web/public/models, "
          "PyTorch from checkpoints/small.pt):")
    print(f"  {'path, strands':<24} " + " ".join(f"{s:>12}" for s in stages) + f" {'peak MB':>8}")
    for name, row in generation.items():
        cells = " ".join(f"{row[s]:12.3f}" if s in row else " " * 12 for s in stages)
        print(f"  {name:<24} {cells} {row['peak_mb']:8.0f}")
    r["generation"] = generation
    if "--json" in sys.argv:
        print(json.dumps(r, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
