"""Fitting the style prior (tress.runtime.style_prior) after training: `tress fit-styles`.

Each style's training hairstyles are encoded with the trained model; their posterior means are
split into clusters (k-means), each a diagonal Gaussian shrunk towards the mean spread of all
clusters, and their fitted curls become a diagonal Gaussian per style (docs/model.md, "Style
priors"). A style has a fringe when its training hairstyles hang hair in front of the face.
"""
from __future__ import annotations

import numpy as np

from tress.runtime.style_prior import StylePrior

SHRINK = 4.0  # a cluster's variance counts as this many hairstyles at the mean cluster variance
MIN_SCALE = 1e-3  # floor of a fitted standard deviation (z and curls alike)
FRINGE_SHARE = 0.01  # a style has a fringe if its hairstyles have this share of strands over the
#   face (tress.learn.evaluate.face_crossing), as a mean: the groomer's bangs 0.10, the rest <= 0.001


def fit(mu: np.ndarray, style: np.ndarray, curl: np.ndarray, face: np.ndarray, names, components: int = 2,
        seed: int = 0) -> StylePrior:
    """A StylePrior from the training hairstyles' (N, Z) posterior means, (N,) style indices,
    (N, K) fitted curls g and (N,) shares of strands over the face. A style gets as many
    components as it has pairs of hairstyles, up to `components`; one with fewer than 2
    hairstyles is left out, with a warning."""
    import warnings

    from scipy.cluster.vq import kmeans2

    clusters = []  # (style, members)
    kept = []
    for s in range(len(names)):
        members = np.flatnonzero(style == s)
        k = min(components, len(members) // 2)
        if k == 0:
            warnings.warn(f"Style {names[s]!r} has {len(members)} training hairstyles: left out of the style prior")
            continue
        kept.append(s)
        _, label = kmeans2(mu[members].astype(np.float64), k, seed=np.random.default_rng(seed), minit="++")
        clusters += [(s, members[label == c]) for c in range(k) if (label == c).sum() >= 2]
    if not clusters:
        raise ValueError("No style has 2 training hairstyles: there is no style prior to fit")
    variance = [mu[m].var(0, ddof=1) for _, m in clusters]
    pooled = np.mean(variance, 0)
    z_scale = [np.sqrt((len(m) * v + SHRINK * pooled) / (len(m) + SHRINK)) for (_, m), v in zip(clusters, variance)]
    curl_scale = {s: np.maximum(curl[style == s].std(0, ddof=1), MIN_SCALE) for s in kept}
    index = {s: i for i, s in enumerate(kept)}
    return StylePrior(
        tuple(names[s] for s in kept), np.array([index[s] for s, _ in clusters]),
        np.array([len(m) / sum(len(k) for t, k in clusters if t == s) for s, m in clusters], np.float64),
        np.stack([mu[m].mean(0) for _, m in clusters]).astype(np.float32),
        np.maximum(np.stack(z_scale), MIN_SCALE).astype(np.float32),
        np.stack([curl[style == s].mean(0) for s, _ in clusters]).astype(np.float32),
        np.stack([curl_scale[s] for s, _ in clusters]).astype(np.float32),
        tuple(names[s] for s in kept if face[style == s].mean() >= FRINGE_SHARE))


def fit_model(model, data, *, guides: int = 512, components: int = 2, dense: int = 2048) -> StylePrior:
    """Encode every training hairstyle of `data` (a dataset folder) with `model` (on `guides`
    guides, as it trained) and fit."""
    import torch
    from tqdm import tqdm

    from tress.core.spectral import compose
    from tress.data.loader import HairDataset
    from tress.learn.evaluate import face_crossing

    train = HairDataset(data, "train", n_guides=guides, n_dense=dense, augment=False)
    mu, style, curl, face = [], [], [], []
    model.eval()
    with torch.no_grad():
        for i in tqdm(range(len(train)), desc="encoding training hairstyles", unit="hairstyle", disable=None):
            item = {k: v[None] for k, v in train[i].items()}
            mu.append(model.encode(item)[0][0].numpy())
            curl.append(model.curls.hairstyle_curl(item["dense_low"], item["dense_root"], item["dense_high"])[0].numpy())
            style.append(int(item["style"]))
            face.append(face_crossing(compose(*(item[k][0].numpy() for k in ("dense_root", "dense_low", "dense_high")))))
    return fit(np.stack(mu), np.array(style), np.stack(curl), np.array(face), train.styles, components)
