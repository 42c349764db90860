"""`make bench`: speed and memory of the representation on a 10,000-strand, 100-point hairstyle.

Every stage runs in a fresh spawned interpreter so its peak resident memory (ru_maxrss) is its
own; that figure includes the ~100 MB of the interpreter with numpy and scipy loaded (reported as
"baseline"). Times are the best of a few runs where a stage is cheap.
"""
from __future__ import annotations

import json
import multiprocessing as mp
import platform
import resource
import sys
import time

import numpy as np

N_STRANDS = 10_000
K = 512


def _hair(n=N_STRANDS):
    from tress.samples import sample_hairstyle

    return sample_hairstyle(n, seed=0, curl_radius=0.006)


def _features(n=N_STRANDS):
    from tress.spectral import decompose

    hair = _hair(n)
    return decompose(hair.dense(), root_uv=np.zeros((n, 2))).world_low()


def _peak_mb() -> float:
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024


def stage_baseline():
    _hair(10)
    return {"peak_mb": _peak_mb()}


def stage_spectral():
    from tress.spectral import compose_spectrum, decompose

    strands = _hair().dense()
    uv = np.zeros((len(strands), 2))
    compose_spectrum(decompose(strands[:8], root_uv=uv[:8]))  # builds the cached operators
    best = np.inf
    for _ in range(5):
        start = time.perf_counter()
        compose_spectrum(decompose(strands, root_uv=uv))
        best = min(best, time.perf_counter() - start)
    return {"seconds": best, "peak_mb": _peak_mb()}


def stage_kmedoids(max_iter):
    from tress.guides import select_guides

    guides = select_guides(_features(), K, "kmedoids", max_iter=max_iter)
    return {"seconds": guides.seconds, "chamfer": guides.loss, "peak_mb": _peak_mb()}


def stage_kmedoids_package_default():
    """FasterPAM as the kmedoids package runs it by default: random start, to convergence."""
    import kmedoids

    from tress.metrics import nearest, pairwise_distance

    features = _features()
    start = time.perf_counter()
    dist = pairwise_distance(features, features, np.float32)
    medoids = kmedoids.fasterpam(dist, K, init="random", random_state=0, n_cpu=1).medoids
    seconds = time.perf_counter() - start
    loss = float(nearest(features, features[medoids]).distance.mean())
    return {"seconds": seconds, "chamfer": loss, "peak_mb": _peak_mb()}


def stage_kmedoids_sampled(n, max_exact):
    from tress.guides import select_guides

    guides = select_guides(_features(n), K, "kmedoids", max_exact=max_exact)
    return {"seconds": guides.seconds, "chamfer": guides.loss, "exact": guides.exact, "peak_mb": _peak_mb()}


def stage_chamfer_100k():
    from tress.metrics import chamfer

    dense, guides = _features(100_000), _features(N_STRANDS)
    start = time.perf_counter()
    chamfer(dense, guides)
    return {"seconds": time.perf_counter() - start, "peak_mb": _peak_mb()}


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
    full = r["kmedoids_converged"]["chamfer"]
    rows = [
        ("interpreter + numpy/scipy (baseline)", None, None, r["baseline"]["peak_mb"]),
        ("decompose + compose, 10k strands", r["spectral"]["seconds"], None, r["spectral"]["peak_mb"]),
        ("k-medoids k=512 (default: 3 passes)", r["kmedoids"]["seconds"], r["kmedoids"]["chamfer"], r["kmedoids"]["peak_mb"]),
        ("k-medoids to convergence", r["kmedoids_converged"]["seconds"], full, r["kmedoids_converged"]["peak_mb"]),
        ("kmedoids package default (random init)", r["kmedoids_package_default"]["seconds"],
         r["kmedoids_package_default"]["chamfer"], r["kmedoids_package_default"]["peak_mb"]),
        ("k-medoids sampled 5k of 10k + refine", r["kmedoids_sampled_10k"]["seconds"],
         r["kmedoids_sampled_10k"]["chamfer"], r["kmedoids_sampled_10k"]["peak_mb"]),
        ("k-medoids 100k strands (sampled 12k)", r["kmedoids_sampled_100k"]["seconds"],
         r["kmedoids_sampled_100k"]["chamfer"], r["kmedoids_sampled_100k"]["peak_mb"]),
        ("chamfer 100k x 10k strands", r["chamfer_100k_x_10k"]["seconds"], None, r["chamfer_100k_x_10k"]["peak_mb"]),
    ]
    print(f"{'stage':<42} {'seconds':>8} {'chamfer x1e-4':>14} {'vs converged':>13} {'peak MB':>8}")
    for name, seconds, loss, peak in rows:
        s = f"{seconds:8.3f}" if seconds is not None else f"{'':>8}"
        c = f"{loss * 1e4:14.4f}" if loss is not None else f"{'':>14}"
        same_set = loss is not None and "100k" not in name  # the 100k row is another hairstyle
        v = f"{(loss / full - 1) * 100:+12.2f}%" if same_set else f"{'':>13}"
        print(f"{name:<42} {s} {c} {v} {peak:8.0f}")
    if "--json" in sys.argv:
        print(json.dumps(r, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
