"""Evaluation on the test split: the paper's Tables 2, 3 and 5, and the quality of prior samples.

Strands are compared as world-space low-pass curves (root + l^L, 16 points) with the paper's
d(l, l') = 1/n sum_t |l(t) - l'(t)|^2 and the bidirectional chamfer between sets (tress.core.metrics),
reported x 1e-4 m^2 as in the paper.

- Table 2, guide reconstruction: encode the test hairstyle's guides (and dense strands), decode
  the posterior mean, decode guide curves at the true guide roots; chamfer to the input guides
  and to the whole dense hairstyle (every strand).
- Table 3, densification with oracle roots: the decoded field densified at the held-out dense
  strands' true roots, against nearest-guide copying of the same reconstructed guides (the
  paper's baseline; copying the true guides is listed too).
- Table 5: mean absolute error of the curl coefficients l~^H at the dense strands (posterior
  mean), in model units (x 100, the paper's scale is not stated); predicting zero is the floor
  any model must beat; and the ratio of mean |l~^H| reconstructed to true (how much curl
  survives).
- Generation: `samples` prior draws z ~ N(0, T^2 I) against the test hairstyles, chamfer between
  hairstyles on `sample_strands` strands each: MMD (mean over references of the distance to the
  nearest sample), COV (fraction of references that are some sample's nearest), 1-NNA (leave-one-
  out 1-nearest-neighbour accuracy of telling samples from references; 50 % is ideal), as in
  point-cloud generation papers; plus the fraction of generated points inside the head (curled,
  100-point strands, roots excluded) and of roots off the scalp (outside the hairline); and the
  curls of the samples against the test hairstyles': how alike neighbouring strands curl (a clump
  shares its phase) and how many hairstyles are curly (the median strand's share of energy in the
  curl band above 0.3). The same three figures for training hairstyles in place of samples
  (data_scores) say what real hair scores against a test split this small.
- Styles (with a style prior, tress.runtime.style_prior): `style_samples` draws of every style, each
  recognised as the style of its nearest training hairstyle (RECOGNISER: log chamfer of low-pass
  curves plus the curl-band share, which tells wavy from straight hair of the same shape; it
  recognises 44 of the 44 held-out val and test hairstyles), the share recognised as the style
  asked for; how many of the styles `any` reaches in 4 x 11 draws; and the generation figures
  above with z from `any` beside those from N(0, I). MMD, COV and 1-NNA, for either prior and for
  the training hairstyles, are the mean (and range) over EvalConfig.draws sets of samples: one
  set's 1-NNA is too noisy to hold to a target.
"""
from __future__ import annotations

from dataclasses import asdict

import numpy as np
import torch

from tress.core.metrics import chamfer, pairwise_distance
from tress.data.loader import HairDataset
from tress.head.sdf import FACE_BOX
from tress.learn.config import EvalConfig
from tress.learn.exact_blend import exact_from_guides
from tress.models.densify import nearest_guide_copy
from tress.models.hair import HairModel
from tress.runtime.torch_generate import generate

UNIT = 1e-4  # chamfer figures are reported x 1e-4 m^2, as in the paper


def world(root: torch.Tensor, low: torch.Tensor) -> np.ndarray:
    """(..., N, 3) roots and (..., N, 16, 3) root-centred curves -> (N, 16, 3) float64 world."""
    return (root[..., None, :] + low).reshape(-1, *low.shape[-2:]).double().cpu().numpy()


@torch.no_grad()
def reconstruction(model: HairModel, data: HairDataset, shards_low) -> dict:
    """Tables 2, 3 and 5, means over the test hairstyles (chamfers x 1e-4)."""
    rows: dict[str, list[float]] = {}

    def add(key: str, value: float) -> None:
        rows.setdefault(key, []).append(value)

    for i in range(len(data)):
        item = {k: v[None] for k, v in data[i].items()}
        recon = model(item).recon
        true_guides = world(item["guide_root"], item["guide_low"])
        guides = world(item["guide_root"], recon.guide_low)
        add("guide_to_input_guides", chamfer(guides, true_guides) / UNIT)
        add("guide_to_dense_hair", chamfer(guides, shards_low(i)) / UNIT)

        true_dense = world(item["dense_root"], item["dense_low"])
        add("dense_learned", chamfer(world(item["dense_root"], recon.dense_low), true_dense) / UNIT)
        copied = nearest_guide_copy(item["dense_uv"], item["guide_uv"], recon.guide_low)
        add("dense_nearest_guide", chamfer(world(item["dense_root"], copied), true_dense) / UNIT)
        copied_true = nearest_guide_copy(item["dense_uv"], item["guide_uv"], item["guide_low"])
        add("dense_nearest_true_guide", chamfer(world(item["dense_root"], copied_true), true_dense) / UNIT)
        add("dense_from_true_guides",
            chamfer(world(item["dense_root"], exact_from_guides(model, item)), true_dense) / UNIT)

        curl_rows(add, model, item, recon.dense_high, data.styles[int(item["style"])])
    report = {k: _summary(v) for k, v in rows.items()}
    # Over the split's strands together (predicting zero's error is the true amplitude): the
    # per-hairstyle ratio above is dominated by straight hairstyles, whose high band is a
    # hundredth of a curly one's.
    report["curl_amplitude_pooled"] = report["curl_amplitude"]["mean"] / report["curl_mae_zero"]["mean"]
    return report


def curl_rows(add, model: HairModel, item: dict, high: torch.Tensor, style: str) -> None:
    """Table 5's figures of one hairstyle's reconstructed curls `high`, overall and, for a curly
    style, under its style's name."""
    scale, true = model.cfg.high_scale, item["dense_high"]
    for key in ("", f"_{style}") if style in CURLY_STYLES else ("",):
        add(f"curl_mae{key}", float((high - true).abs().mean()) * scale)
        add(f"curl_mae_zero{key}", float(true.abs().mean()) * scale)
        # How much curl survives: 1 reproduces the data's amplitude, 0 is the low-pass hair.
        add(f"curl_amplitude_ratio{key}", float(high.abs().mean() / true.abs().mean()))
        add(f"curl_amplitude{key}", float(high.abs().mean()) * scale)


@torch.no_grad()
def curl_table(model: HairModel, data, splits=("val", "test"), dense: int = 2048, seed: int = 0) -> dict:
    """Table 5 by style over the curly hairstyles of other splits of `data`: for a dataset whose
    test split lacks a style (synth450's has no wavy hairstyle), its held-out hairstyles of the
    validation split too. For each style: the ratio of mean MAE to mean zero-MAE (Table 5's), the
    hairstyles' own ratios, and the amplitude reconstructed / true."""
    rows: dict[str, list[float]] = {}
    names: dict[str, list[str]] = {}

    def add(key: str, value: float) -> None:
        rows.setdefault(key, []).append(value)

    for split in splits:
        part = HairDataset(data, split, n_guides=512, n_dense=dense, augment=False, seed=seed)
        for i in range(len(part)):
            item = {k: v[None] for k, v in part[i].items()}
            style = part.styles[int(item["style"])]
            if style in CURLY_STYLES:
                curl_rows(add, model, item, model(item).recon.dense_high, style)
                names.setdefault(style, []).append(part.names[i])
    return {style: {"hairstyles": names[style],
                    "mae_over_zero": float(np.mean(rows[f"curl_mae_{style}"]) / np.mean(rows[f"curl_mae_zero_{style}"])),
                    "per_hairstyle": [a / b for a, b in zip(rows[f"curl_mae_{style}"], rows[f"curl_mae_zero_{style}"])],
                    "amplitude": float(np.mean(rows[f"curl_amplitude_{style}"]) / np.mean(rows[f"curl_mae_zero_{style}"]))}
            for style in names}


CURLY_STYLES = ("wavy", "curly", "coily")  # the groomer's styles with a high band (Table 5 by style)
CURLY_SHARE = 0.3  # a hairstyle whose median strand has this share of its energy in the curl band


def clump_similarity(high: np.ndarray, root: np.ndarray) -> float:
    """Mean cosine similarity of each strand's curl coefficients (N, 32, 3) with those of the
    strand whose root (N, 3) is nearest its own: near 1 where clumps share a curl phase, near 0
    for phases drawn strand by strand."""
    from scipy.spatial import cKDTree

    flat = high.reshape(len(high), -1).astype(np.float64)
    _, near = cKDTree(root).query(root, k=2)
    a, b = flat, flat[near[:, 1]]
    return float(((a * b).sum(1) / np.maximum(np.linalg.norm(a, axis=1) * np.linalg.norm(b, axis=1), 1e-30)).mean())


def curl_share(strands: np.ndarray) -> float:
    """The median strand's share of energy in the curl band, of one (N, 100, 3) hairstyle."""
    from tress.synth.measure import curl_energy

    return float(np.median(curl_energy(strands)))


def _summary(values: list[float]) -> dict[str, float]:
    a = np.asarray(values)
    return {"mean": float(a.mean()), "std": float(a.std()), "n": int(len(a))}


def _dense_low(data: HairDataset, i: int) -> np.ndarray:
    """Every strand of test hairstyle i as a world low-pass curve (N, 16, 3)."""
    shard = data.shard(i)
    return (shard.root[:, None, :] + shard.low.astype(np.float32)).astype(np.float64)


def _strand_sample(data: HairDataset, i: int, count: int, rng: np.random.Generator) -> np.ndarray:
    """`count` of hairstyle i's world low-pass curves, drawn without replacement: the strand set
    it stands for in the between-hairstyle chamfers."""
    strands = _dense_low(data, i)
    return strands[rng.choice(len(strands), count, replace=False)]


@torch.no_grad()
def prior_samples(model: HairModel, cfg: EvalConfig, count: int, g: torch.Generator):
    """`count` generated hairstyles (tress.runtime.torch_generate.Generated, batch rows)."""
    z = torch.randn(count, model.cfg.latent, generator=g) * cfg.temperature
    return generate(model, z, cfg.guides, cfg.sample_strands, g)


def set_distances(sets: list[np.ndarray]) -> np.ndarray:
    """Symmetric (S, S) matrix of the chamfer between every two strand sets."""
    from tqdm import tqdm

    n = len(sets)
    out = np.zeros((n, n))
    with tqdm(total=n * (n - 1) // 2, desc="hairstyle chamfers", unit="pair", disable=None) as bar:
        for i in range(n):
            for j in range(i + 1, n):
                out[i, j] = out[j, i] = set_chamfer(sets[i], sets[j])
                bar.update(1)
    return out


def set_chamfer(a: np.ndarray, b: np.ndarray) -> float:
    """The bidirectional chamfer of two sets small enough for one distance matrix (one pass,
    where tress.core.metrics.chamfer goes in blocks, once each way, for sets of any size)."""
    d = pairwise_distance(a, b)
    return float(d.min(1).mean() + d.min(0).mean())


def generation_scores(distance: np.ndarray, n_samples: int) -> dict[str, float]:
    """MMD, COV and 1-NNA from the distances among [samples..., references...]."""
    s = n_samples
    cross = distance[:s, s:]  # (samples, references)
    mmd = float(cross.min(0).mean()) / UNIT
    cov = float(len(np.unique(cross.argmin(1)))) / cross.shape[1]
    d = distance + np.diag(np.full(len(distance), np.inf))
    label = np.arange(len(d)) >= s
    one_nna = float((label[d.argmin(1)] == label).mean())
    return {"mmd": mmd, "cov": cov, "one_nna": one_nna}


def composed(gen) -> np.ndarray:
    """The generated dense strands composed (curls at curliness 1), before keep-out: (B, N, 100, 3)."""
    from tress.core.spectral import compose

    b, n = gen.dense_root.shape[:2]
    return compose(gen.dense_root.reshape(-1, 3).numpy(), gen.dense_low.reshape(-1, 16, 3).numpy(),
                   gen.dense_high.reshape(-1, 32, 3).numpy()).reshape(b, n, -1, 3)


def plausibility(gen, strands: np.ndarray) -> dict[str, float]:
    """Fraction of generated points inside the head (after the keep-out stage, as generation
    hands them out, and as the networks drew them: `strands`, composed()) and of roots off the
    scalp."""
    from tress.head.grid import head_grid
    from tress.head.scalp import canonical_scalp
    from tress.head.sdf import CANONICAL_HEAD
    from tress.runtime.keepout import keep_out

    raw = strands.reshape(-1, *strands.shape[2:])  # (B N, 100, 3)
    kept = keep_out(raw, head_grid())
    field = lambda strands: CANONICAL_HEAD.field(strands[:, 1:].reshape(-1, 3).astype(np.float64))  # noqa: E731
    inside, inside_raw = field(kept), field(raw)
    off = ~canonical_scalp().is_scalp(gen.dense_uv.reshape(-1, 2).double().numpy())
    return {"face_crossing": float(np.mean([face_crossing(s) for s in strands])),
            "inside_head": float((inside < 0).mean()), "inside_head_1mm": float((inside < -1e-3).mean()),
            "inside_head_raw": float((inside_raw < 0).mean()), "roots_off_scalp": float(off.mean())}


RECOGNISER_STRANDS = 256  # strands a hairstyle in the recogniser's chamfers
RECOGNISER_CURL = 5.0  # weight of |sqrt share - sqrt share'| beside the log chamfer


class Recogniser:
    """The style of a hairstyle: that of the nearest training hairstyle (module docstring)."""

    def __init__(self, data, seed: int = 0) -> None:
        from tress.core.spectral import compose

        train = HairDataset(data, "train", augment=False)
        rng = np.random.default_rng([seed, 5])
        self.styles, self.low, self.share, self.face, style = train.styles, [], [], [], []
        for i in range(len(train)):
            shard = train.shard(i)
            style.append(train.styles.index(shard.style))
            pick = rng.choice(len(shard), RECOGNISER_STRANDS, replace=False)
            low = shard.low[pick].astype(np.float32)
            self.low.append((shard.root[pick][:, None] + low).astype(np.float64))
            strands = compose(shard.root[pick], low, shard.high[pick].astype(np.float32))
            self.share.append(curl_share(strands))
            self.face.append(face_crossing(strands))  # the data's, to compare samples with
        self.share, self.style, self.face = np.sqrt(self.share), np.array(style), np.array(self.face)

    def face_of(self, style: str) -> float | None:
        """The training hairstyles' mean face_crossing of a style (None if there are none)."""
        mine = self.style == self.styles.index(style) if style in self.styles else []
        return float(self.face[mine].mean()) if np.any(mine) else None

    def __call__(self, gen, strands: np.ndarray) -> list[str]:
        """The style names of a batch of Generated hairstyles, with their strands (composed())."""
        low = world(gen.dense_root, gen.dense_low).reshape(len(strands), -1, 16, 3)
        out = []
        for i in range(len(strands)):
            d = np.array([set_chamfer(low[i, :RECOGNISER_STRANDS], ref) for ref in self.low])
            score = np.log(d) + RECOGNISER_CURL * np.abs(np.sqrt(curl_share(strands[i])) - self.share)
            out.append(self.styles[self.style[score.argmin()]])
        return out


def face_crossing(strands: np.ndarray) -> float:
    """Share of (N, P, 3) strands with a point in front of the face (FACE_BOX)."""
    lo, hi = (np.array(c) for c in FACE_BOX)
    return float(((strands > lo) & (strands < hi)).all(-1).any(-1).mean())


@torch.no_grad()
def style_samples(model: HairModel, prior, style: str, count: int, cfg: EvalConfig, g: torch.Generator):
    """`count` hairstyles of a style ("any": of a style drawn per hairstyle) from a StylePrior,
    and the style each was drawn as."""
    candidates = prior.candidates(style)
    weights = torch.from_numpy(prior.weight[candidates])
    c = candidates[torch.multinomial(weights, count, replacement=True, generator=g).numpy()]
    t = lambda a: torch.from_numpy(np.ascontiguousarray(a[c]))  # noqa: E731
    z = t(prior.z_mean) + t(prior.z_scale) * torch.randn(count, model.cfg.latent, generator=g) * cfg.temperature
    curl = t(prior.curl_mean) + t(prior.curl_scale) * torch.randn(count, prior.curl_mean.shape[1], generator=g)
    return generate(model, z, cfg.guides, cfg.sample_strands, g, curl=curl), [prior.names[prior.style[i]] for i in c]


def kept_face_crossing(strands: np.ndarray, prior, drawn: list[str]) -> float:
    """The mean face_crossing of (B, N, P, 3) strands drawn as the styles `drawn` once kept out
    as generation keeps them (the face too, for a style without a fringe)."""
    from tress.head.grid import head_grid
    from tress.runtime.keepout import Face, keep_out

    grid = head_grid()
    return float(np.mean([face_crossing(keep_out(s, grid, face=Face() if prior.clears_face(d) else None))
                          for s, d in zip(strands, drawn)]))


def style_report(model: HairModel, prior, data, cfg: EvalConfig, references: list[np.ndarray]) -> dict:
    """Recognition of every style's samples, the styles `any` reaches, and the generation
    figures of `any`."""
    recognise = Recogniser(data, cfg.seed)
    g = torch.Generator().manual_seed(cfg.seed + 1)
    recognised = {}
    for style in prior.names:
        gen, drawn = style_samples(model, prior, style, cfg.style_samples, cfg, g)
        strands = composed(gen)
        names = recognise(gen, strands)
        face = kept_face_crossing(strands, prior, drawn)
        recognised[style] = {"recognised": names.count(style) / len(names), "as": names,
                             "face_crossing": face,
                             "face_crossing_data": recognise.face_of(style)}
    gen, drawn = style_samples(model, prior, "any", 4 * len(prior.names), cfg, g)
    strands = composed(gen)
    reached = recognise(gen, strands)

    def any_set() -> list[np.ndarray]:
        sample = style_samples(model, prior, "any", len(references), cfg, g)[0]
        return list(world(sample.dense_root, sample.dense_low).reshape(len(references), -1, 16, 3))

    return {"recognition": recognised,
            "recognised_min": min(r["recognised"] for r in recognised.values()),
            "face_crossing": kept_face_crossing(strands, prior, drawn),
            "face_crossing_data": float(recognise.face.mean()),
            "any_styles_reached": len(set(reached)), "any_draws": len(reached),
            "any": drawn_scores(any_set, references, cfg.draws)}


def evaluate(model: HairModel, data, cfg: EvalConfig = EvalConfig(), styles=None) -> dict:
    """Every figure of the module docstring for one model on the test split of `data`."""
    model.eval()
    test = HairDataset(data, "test", n_guides=cfg.guides, n_dense=cfg.dense, augment=False,
                       seed=cfg.seed)
    if len(test) == 0:
        raise ValueError(f"{data} has no test split to evaluate on")
    report = {"config": asdict(cfg), "test_hairstyles": len(test),
              "reconstruction": reconstruction(model, test, lambda i: _dense_low(test, i))}

    count = cfg.samples or len(test)
    g = torch.Generator().manual_seed(cfg.seed)
    gen = prior_samples(model, cfg, count, g)
    rng = np.random.default_rng([cfg.seed, 3])
    references = [_strand_sample(test, i, cfg.sample_strands, rng) for i in range(len(test))]
    sets = [list(world(gen.dense_root, gen.dense_low).reshape(count, -1, 16, 3))]

    def prior_set() -> list[np.ndarray]:  # the first set is gen's, the others new
        if sets:
            return sets.pop()
        drawn = prior_samples(model, cfg, count, g)
        return list(world(drawn.dense_root, drawn.dense_low).reshape(count, -1, 16, 3))

    strands = composed(gen)
    report["generation"] = {"samples": count, **drawn_scores(prior_set, references, cfg.draws),
                            **plausibility(gen, strands), **curl_statistics(gen, strands, test, cfg, rng)}
    report["generation_data"] = data_scores(data, cfg, references)
    if styles is not None:
        report["styles"] = style_report(model, styles, data, cfg, references)
    return report


def drawn_scores(draw, references: list[np.ndarray], draws: int) -> dict:
    """MMD, COV and 1-NNA against `references` of `draws` sets from draw() (each a list of as
    many strand sets as there are references): the mean, least and greatest of each."""
    scores = [generation_scores(set_distances(draw() + references), len(references)) for _ in range(draws)]
    return {key: {"mean": float(np.mean([s[key] for s in scores])),
                  "min": float(min(s[key] for s in scores)), "max": float(max(s[key] for s in scores)),
                  "n": len(scores)} for key in scores[0]}


def data_scores(data, cfg: EvalConfig, references: list[np.ndarray]) -> dict:
    """What a generator whose samples are the data itself scores: MMD, COV and 1-NNA of as many
    training hairstyles as there are `references` (cfg.draws seeded draws) against the test
    split, the mean and range of each. With a test split of tens of hairstyles the figures are
    noisy and COV stays well under 1 even for real hair: the yardstick for the samples' figures."""
    train = HairDataset(data, "train", n_guides=cfg.guides, n_dense=cfg.dense, augment=False,
                        seed=cfg.seed)
    rng = np.random.default_rng([cfg.seed, 4])

    def training_set() -> list[np.ndarray]:
        return [_strand_sample(train, int(i), cfg.sample_strands, rng)
                for i in rng.choice(len(train), len(references), replace=False)]

    return drawn_scores(training_set, references, cfg.draws)


def curl_statistics(gen, strands: np.ndarray, test: HairDataset, cfg: EvalConfig,
                    rng: np.random.Generator) -> dict:
    """Curls of prior samples (`strands`, composed()) against the test hairstyles: clump
    coherence (clump_similarity) and the share of curly hairstyles (curl_share above
    CURLY_SHARE), each on sample_strands strands of every hairstyle."""
    from tress.core.spectral import compose

    generated = [(clump_similarity(gen.dense_high[i].numpy(), gen.dense_root[i].numpy()), curl_share(strands[i]))
                 for i in range(len(strands))]
    data = []
    for i in range(len(test)):
        shard = test.shard(i)
        pick = rng.choice(len(shard), min(cfg.sample_strands, len(shard)), replace=False)
        high = shard.high[pick].astype(np.float32)
        data.append((clump_similarity(high, shard.root[pick]),
                     curl_share(compose(shard.root[pick], shard.low[pick].astype(np.float32), high))))
    generated, data = np.asarray(generated), np.asarray(data)
    return {"clump_similarity": float(generated[:, 0].mean()),
            "clump_similarity_data": float(data[:, 0].mean()),
            "curly_share": float((generated[:, 1] > CURLY_SHARE).mean()),
            "curly_share_data": float((data[:, 1] > CURLY_SHARE).mean()),
            "curl_share_median": float(np.median(generated[:, 1]))}
