"""Hair someone brings, through the model package: densify an artist's guides, re-curl a
hairstyle, vary one (`tress densify`, `tress recurl`, `tress vary`; docs/edit.md).

Every operation encodes what it is given with the guide_encoder graph (the guides, and for a whole
hairstyle an evenly strided sample of its strands) to the posterior mean z and runs the generation graphs
from there (docs/generation.md), with the given curves standing in for what the model would draw:

    densify  the guides' own curves (guide_low) and roots; dense roots from the decoded dense map,
             kept to the cells the guides cover; dense curves blended from the guides' curves
             (densify's dense_blend: the correction learned for the model's reconstructed guides
             would move exact ones); curls from p(g | z) at the curl seed
    recurl   every strand's root and low band kept; curls drawn anew at the curl seed (or the
             hairstyle's own curl band scaled, the detail above the band kept)
    vary     z + temperature x normals(seed) generated as a new hairstyle

Inputs are Hairstyles in Tress's frame (tress align brings other frames there).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from tress.core.hairstyle import Hairstyle
from tress.core.spectral import DEFAULT, StrandSpectrum, as_dense, compose, decompose
from tress.runtime import sampler
from tress.runtime.generate import MAX_GUIDES, MIN_GUIDES, Recipe, RecipeError, generate_from, strand_stages
from tress.runtime.package import ModelPackage
from tress.runtime.style_prior import PRIOR, latents

ENCODED = 512  # guides and dense strands the encoder reads, as in training (tress.learn.train)


class EditError(ValueError):
    """Hair or settings an edit cannot take."""


@dataclass(frozen=True)
class Encoded:
    """A hairstyle's guide set and latent: z (1, Z), the decoded field, the guides' features."""

    guides: StrandSpectrum
    z: np.ndarray
    field: dict
    guide_features: np.ndarray  # (1, G, F)


def encode(package: ModelPackage, guides: StrandSpectrum, dense: StrandSpectrum | None = None) -> Encoded:
    """The guide encoder's posterior mean for `guides` and extra `dense` strands (the guides
    themselves when there are none), decoded."""
    dense = dense or guides
    z = package.run("guide_encoder", guide_uv=guides.root_uv[None], guide_root=guides.root[None],
                    guide_low=guides.low[None], dense_uv=dense.root_uv[None],
                    dense_low=dense.low[None])["mu"]
    field = package.run("guide_field", z=z)
    features = package.run("guide_curves", grid=field["grid"], context=field["context"],
                           guide_uv=guides.root_uv[None], guide_root=guides.root[None])["guide_features"]
    return Encoded(guides, z, field, features)


def densify(package: ModelPackage, guides: Hairstyle, strands: int, *, seed: int = 0,
            curl_seed: int = 0, curliness: float = 1.0) -> Hairstyle:
    """A full hairstyle of `strands` dense strands grown from an artist's guide curves: the dense
    strands, then the guides as given, flagged."""
    if not MIN_GUIDES <= guides.n_strands <= MAX_GUIDES:
        raise EditError(f"Densifying takes {MIN_GUIDES}..{MAX_GUIDES} guide curves, got "
                        f"{guides.n_strands}" + (" (a whole groom? `tress guides` picks guides from it)"
                                                 if guides.n_strands > MAX_GUIDES else ""))
    _settings(strands=strands, seed=seed, curl_seed=curl_seed, curliness=curliness)
    given = decompose(guides)
    enc = encode(package, given)
    weights = enc.field["density"][0, 1] * _covered_cells(given.root_uv, enc.field["density"].shape[-1])
    dense_uv = sampler.roots(weights, seed, strands, sampler.STREAM_DENSE_ROOTS)
    made = _strands(package, enc, dense_uv, package.uv_table.lookup(dense_uv), curl_seed, curliness)
    return _with_guides(made.strands, dense_uv, guides, given.root_uv)


def recurl(package: ModelPackage, hair: Hairstyle, *, curliness: float = 1.0,
           curl_seed: int | None = 0, style: str = PRIOR) -> Hairstyle:
    """`hair` with every strand's root and low band kept and its curls drawn anew at `curl_seed`
    (None: its own curls), times `curliness`. The hairstyle's curl g comes from the curl prior of
    its encoding (`style` "prior"), or from a style of the package's style prior, drawn at
    `curl_seed` as generation draws a style's: a straight groom given "curly" gets curly hair's
    curls, where its own encoding asks for nearly none."""
    _settings(curl_seed=curl_seed or 0, curliness=curliness, style=style)
    spectrum = decompose(hair)
    if curl_seed is None:  # the curl band scaled, what lies above it (kinks, frizz) kept
        band = compose(spectrum.root, spectrum.low, spectrum.high) - compose(spectrum.root, spectrum.low)
        strands = as_dense(hair, DEFAULT.n_points) + (curliness - 1.0) * band
    else:
        enc = encode(package, *_sample(spectrum))
        strands = _strands(package, enc, spectrum.root_uv, spectrum.root, curl_seed, curliness,
                           low=spectrum.low, style=style).strands
    return Hairstyle.from_dense(strands.astype(np.float32), root_uv=spectrum.root_uv)


def vary(package: ModelPackage, hair: Hairstyle, *, temperature: float = 0.3, seed: int = 0,
         strands: int | None = None, curl_seed: int = 0, curliness: float = 1.0):
    """A new hairstyle near `hair`: z = its encoding + temperature x normals(seed), generated with
    `strands` strands (default: as many as `hair` has besides guides). Returns
    tress.runtime.generate.Generation."""
    own = hair.n_strands - (int(hair.guide.sum()) if hair.guide is not None else 0)
    recipe = _settings(seed=seed, strands=strands or own, curliness=curliness,
                       curl_seed=curl_seed, temperature=temperature, style="prior")
    spectrum = decompose(hair)
    enc = encode(package, *_sample(spectrum))
    z = enc.z + np.float32(temperature) * sampler.latent(seed, enc.z.shape[-1])[None]
    return generate_from(package, recipe, z.astype(np.float32))


def _strands(package: ModelPackage, enc: Encoded, dense_uv: np.ndarray, dense_root: np.ndarray,
             curl_seed: int, curliness: float, low: np.ndarray | None = None, style: str = PRIOR):
    """strand_stages from the encoded guides' own curves, with curls from p(g | z) (a style's
    curl in its place, but for "prior")."""
    spec = package.manifest.model
    z_curl = sampler.latent(curl_seed, spec.curl_latent, sampler.STREAM_CURL)
    _, styled, _ = latents(package.style_prior, style, curl_seed, enc.z[0], z_curl)
    curl = package.run("curl_field", z_curl=z_curl[None], z=enc.z)["curl"] if styled is None else styled[None]
    codes = sampler.guide_codes(curl_seed, len(enc.guides), spec.curl_code)[None]
    guides = {"guide_features": enc.guide_features, "guide_low": enc.guides.low[None]}
    return strand_stages(package, enc.field["grid"], enc.guides.root_uv, guides, dense_uv.astype(np.float32),
                         dense_root.astype(np.float32), curl, codes, curliness, low=low, exact=True)


def _sample(spectrum: StrandSpectrum) -> tuple[StrandSpectrum, StrandSpectrum]:
    """ENCODED guides and ENCODED other strands of a whole hairstyle, evenly strided through its
    strands (files list strands in scalp order, so a stride spreads over the scalp). Not
    k-medoids: 512 random strands of each test hairstyle in place of its k-medoids guides encode
    and densify to 1.02 x the chamfer, without seconds of clustering, and the page can pick the
    same strands."""
    n = len(spectrum)
    if n < MIN_GUIDES:
        raise EditError(f"A hairstyle of {n} strands is too few to encode (at least {MIN_GUIDES})")
    k = min(ENCODED, n)
    guides = np.arange(k) * n // k
    dense = (2 * np.arange(k) + 1) * n // (2 * k)  # halfway between, the guides themselves if n < 2k
    return _subset(spectrum, guides), _subset(spectrum, dense)


def _subset(spectrum: StrandSpectrum, index) -> StrandSpectrum:
    return StrandSpectrum(spectrum.root_uv[index], spectrum.root[index], spectrum.low[index],
                          spectrum.high[index], spectrum.config)


def _covered_cells(uv: np.ndarray, size: int) -> np.ndarray:
    """(size, size) 1 on the uv cells holding a guide root and their 8 neighbours, else 0: dense
    roots only where the guides are (a swatch stays a swatch)."""
    cells = np.zeros((size + 2, size + 2), np.float32)
    col, row = (np.clip(np.floor(uv * size), 0, size - 1).astype(int) + 1).T
    for dr in (-1, 0, 1):
        for dc in (-1, 0, 1):
            cells[row + dr, col + dc] = 1.0
    return cells[1:-1, 1:-1]


def _with_guides(strands: np.ndarray, dense_uv: np.ndarray, guides: Hairstyle,
                 guide_uv: np.ndarray) -> Hairstyle:
    """The (N, P, 3) dense strands, then the guides point for point as given, flagged."""
    counts = np.concatenate([np.full(len(strands), strands.shape[1]), guides.counts])
    return Hairstyle.from_counts(np.concatenate([strands.reshape(-1, 3), guides.points]), counts,
                                 drop_empty=False, root_uv=np.concatenate([dense_uv, guide_uv]),
                                 guide=np.arange(len(counts)) >= len(strands))


def _settings(**settings) -> Recipe:
    """The settings checked as a recipe's (the same ranges and messages)."""
    try:
        return Recipe(**settings)
    except RecipeError as exc:
        raise EditError(str(exc)) from None
