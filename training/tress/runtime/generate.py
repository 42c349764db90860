"""Generation from the model package with onnxruntime: `tress generate`, recipes.

The path of docs/generation.md, the one the browser runs:

    seed -> z (stream 1) x temperature -> the style prior (stream 6) -> guide_field -> density
            maps, grid, context
         -> guide roots (stream 2, guide map) -> UV table -> guide_curves
         -> dense roots (stream 3, dense map) -> UV table -> densify      (in chunks)
         -> z_curl (curl seed, stream 4) -> curl_field -> curl (a style's: from its curls)
         -> guide curl codes (curl seed, stream 5), curl -> curl_curves    (in chunks)
         -> compose(curliness)                                             (in chunks)
         -> keep-out (head grid; the face too, for a style without a fringe) -> 100-point polylines

A Recipe holds everything that decides the result; with the same model package it gives the
same hairstyle here and in the browser.
"""
from __future__ import annotations

import json
import math
import time
from concurrent.futures import ThreadPoolExecutor
from dataclasses import asdict, dataclass, field, fields, replace
from pathlib import Path
from typing import NamedTuple

import numpy as np

from tress.atomic import write_text
from tress.core.closest_guides import ClosestGuides, from_blend
from tress.core.hairstyle import Hairstyle
from tress.runtime import sampler
from tress.runtime.keepout import keep_out
from tress.runtime.package import ModelPackage
from tress.runtime.style_prior import ANY, NAME, PRIOR, latents

RECIPE_FORMAT = "tress-recipe"
RECIPE_VERSION = 2  # 2: style (a version 1 recipe drew z from N(0, I): style "prior")
MAX_STRANDS = 1_000_000  # 100 points each: 400 MB of float32 output
MIN_GUIDES = 8  # densify's K nearest guides
MAX_GUIDES = 4096
MAX_CURLINESS = 4.0
MAX_TEMPERATURE = 4.0
CHUNK = 16_384  # most strands per densify / curl run: bounds the (N, G) neighbour search's memory


def _parts(n: int, workers: int) -> list[slice]:
    """At least one part per worker, none above CHUNK strands, sizes within one of each other."""
    count = max(min(workers, n), math.ceil(n / CHUNK))
    size = math.ceil(n / count)
    return [slice(start, min(start + size, n)) for start in range(0, n, size)]


class RecipeError(ValueError):
    """A recipe that cannot be run: malformed, out of range, or for other models."""


@dataclass(frozen=True)
class Recipe:
    seed: int = 0  # hairstyle: latent, guide roots, dense roots
    strands: int = 10_000
    curliness: float = 1.0  # scales the curl coefficients; 0 gives the low-pass hair
    curl_seed: int = 0  # the curl latent
    temperature: float = 1.0  # z ~ N(0, T^2 I)
    guides: int = 512
    style: str = ANY  # a style of the package's style prior, "any" of them, or "prior": N(0, I)
    model_id: str = ""  # the package it was made with ("" = whatever is installed)

    def __post_init__(self) -> None:
        _check_int("seed", self.seed, 0, sampler.MAX_SEED)
        _check_int("curl_seed", self.curl_seed, 0, sampler.MAX_SEED)
        _check_int("strands", self.strands, 1, MAX_STRANDS)
        _check_int("guides", self.guides, MIN_GUIDES, MAX_GUIDES)
        _check_float("curliness", self.curliness, MAX_CURLINESS)
        _check_float("temperature", self.temperature, MAX_TEMPERATURE)
        if not isinstance(self.style, str) or not NAME.match(self.style):
            raise RecipeError("style must be a style name (lowercase letters, digits and _, at most "
                              f"32), got {_shown(self.style)}")
        if not isinstance(self.model_id, str):
            raise RecipeError(f"model_id must be a string, got {_shown(self.model_id)}")

    def to_json(self) -> dict:
        return {"format": RECIPE_FORMAT, "version": RECIPE_VERSION, **asdict(self)}

    @classmethod
    def from_json(cls, data) -> Recipe:
        if not isinstance(data, dict) or data.get("format") != RECIPE_FORMAT:
            raise RecipeError("Not a Tress recipe (expected a JSON object with "
                              f"\"format\": \"{RECIPE_FORMAT}\")")
        version = data.get("version")
        if version not in (1, RECIPE_VERSION) or isinstance(version, bool):
            raise RecipeError(f"Recipe version {_shown(version)}; this Tress reads versions 1 and {RECIPE_VERSION}")
        known = {f.name for f in fields(cls)} - ({"style"} if version == 1 else set())
        unknown = sorted(set(data) - known - {"format", "version"})
        if unknown:
            raise RecipeError(f"Unknown recipe fields: {', '.join(unknown)}")
        defaults = {"style": PRIOR} if version == 1 else {}
        try:
            return cls(**{**defaults, **{k: v for k, v in data.items() if k in known}})
        except TypeError as exc:
            raise RecipeError(str(exc)) from exc

    @classmethod
    def read(cls, path) -> Recipe:
        path = Path(path)
        try:
            data = json.loads(path.read_text())
        except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
            raise RecipeError(f"{path}: cannot read a recipe: {exc}") from exc
        try:
            return cls.from_json(data)
        except RecipeError as exc:
            raise RecipeError(f"{path}: {exc}") from exc

    def write(self, path) -> None:
        write_text(path, json.dumps(self.to_json(), indent=2) + "\n")


def _check_int(name: str, value, lo: int, hi: int) -> None:
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or not lo <= value <= hi:
        raise RecipeError(f"{name} must be an integer in {lo}..{hi:,}, got {_shown(value)}")


def _check_float(name: str, value, hi: float) -> None:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value) \
            or not 0 <= value <= hi:
        raise RecipeError(f"{name} must be a number in 0..{hi:g}, got {_shown(value)}")


def _shown(value) -> str:
    """A bad value as the JSON a recipe file holds it in (compact, as the page's JSON.stringify
    writes it); repr for what JSON cannot hold (a numpy scalar passed to Recipe)."""
    try:
        return json.dumps(value, ensure_ascii=False, separators=(",", ":"))
    except TypeError:
        return repr(value)


class Blend(NamedTuple):
    """Each dense strand's (N, 8) nearest guides (indices into the guides, nearest first) and the
    (N, 8) weights densify blended its low curve with (densify's dense_near and
    dense_low_weights, or dense_blend_weights for exact guides)."""

    near: np.ndarray
    weights: np.ndarray


@dataclass
class Generation:
    """A generated hairstyle, its parts, and how long each stage took (seconds)."""

    recipe: Recipe
    guide_uv: np.ndarray  # (G, 2)
    guide_root: np.ndarray  # (G, 3)
    guide_low: np.ndarray  # (G, 16, 3) root-centred
    dense_uv: np.ndarray  # (N, 2)
    dense_root: np.ndarray  # (N, 3)
    dense_low: np.ndarray  # (N, 16, 3)
    dense_high: np.ndarray  # (N, 32, 3)
    strands: np.ndarray  # (N, 100, 3) composed with the recipe's curliness, kept out of the head
    blend: Blend  # which guides made each strand's low curve
    timings: dict[str, float] = field(default_factory=dict)
    notice: str = ""  # what the caller should tell the user: a recipe run on other models

    def hairstyle(self, with_guides: bool = False) -> Hairstyle:
        """The dense strands (and the guides' low-pass curves, flagged) as a Hairstyle."""
        guides = (self.guide_root, self.guide_low, self.guide_uv) if with_guides else None
        return dense_and_guides(self.strands, self.dense_uv, guides)

    def closest_guides(self) -> ClosestGuides:
        """Each dense strand's three guides of largest blend weight (tress.core.closest_guides.from_blend),
        in the indices of hairstyle(with_guides=True): the strands, then the guides."""
        n, g = len(self.strands), len(self.guide_uv)
        return from_blend(self.blend.near, self.blend.weights, np.arange(n), n + np.arange(g))

    def write(self, path, with_guides: bool | None = None) -> None:
        """Write the hairstyle to `path` (tress.formats): the dense strands and, with_guides, the
        guides after them; None: in the formats that flag guides (formats.GUIDE_FORMATS), where
        the page saves them too. A .usda with guides gets closest_guides(), not the rule a file's
        hair gets (docs/interop.md)."""
        from tress import formats

        suffix = Path(path).suffix.lower()
        if with_guides is None:
            with_guides = suffix in formats.GUIDE_FORMATS
        options = {"closest": self.closest_guides()} if with_guides and suffix == ".usda" else {}
        formats.write(path, self.hairstyle(with_guides=with_guides), **options)


def dense_and_guides(strands: np.ndarray, dense_uv: np.ndarray, guides=None) -> Hairstyle:
    """(N, P, 3) dense strands at (N, 2) uv, then, given guides = (root (G, 3), low (G, 16, 3),
    uv (G, 2)), the guides' low-pass curves flagged in Hairstyle.guide."""
    from tress.core.spectral import compose

    parts, uv = [strands], [dense_uv]
    if guides is not None:
        root, low, guide_uv = guides
        parts.append(compose(root, low))
        uv.append(guide_uv)
    points = np.concatenate(parts).astype(np.float32)
    flags = np.arange(len(points)) >= len(strands) if guides is not None else None
    return Hairstyle.from_dense(points, root_uv=np.concatenate(uv).astype(np.float32), guide=flags)


def package_keep_out(package: ModelPackage, strands: np.ndarray, clear_face: bool = False) -> np.ndarray:
    """tress.runtime.keepout with the package's head grid and settings, and its face's keep-out
    if clear_face."""
    spec = package.manifest.head_grid
    return keep_out(strands, package.head_grid, margin=spec.margin, ramp=spec.ramp, rounds=spec.rounds,
                    face=spec.face if clear_face else None)


def model_notice(recipe: Recipe, package: ModelPackage) -> str:
    """"" if the recipe runs on the models it was made with, else what to tell the user: it
    still runs, but the hairstyle is not the one the recipe was made as."""
    if not recipe.model_id or recipe.model_id == package.model_id:
        return ""
    return (f"The recipe was made with model {recipe.model_id[:12]}..., not the installed "
            f"{package.model_id[:12]}...: this is its hairstyle on the installed models, which "
            "differs from the one it was made as")


def generate(package: ModelPackage, recipe: Recipe) -> Generation:
    """Run `recipe` on `package` (docs/generation.md)."""
    spec = package.manifest.model
    z_curl = sampler.latent(recipe.curl_seed, spec.curl_latent, sampler.STREAM_CURL)
    try:
        z, curl, drawn = latents(package.style_prior, recipe.style, recipe.seed,
                                 sampler.latent(recipe.seed, spec.latent) * np.float32(recipe.temperature), z_curl)
    except ValueError as exc:
        raise RecipeError(str(exc)) from None
    return generate_from(package, recipe, z[None], curl, package.style_prior is not None
                         and package.style_prior.clears_face(drawn))


def generate_from(package: ModelPackage, recipe: Recipe, z: np.ndarray,
                  curl: np.ndarray | None = None, clear_face: bool = False) -> Generation:
    """The recipe's hairstyle from a given (1, Z) guide latent: roots, curls and curliness as the
    recipe says; curl (K,), the hairstyle's curl g (a style's), replaces curl_field's; clear_face:
    the face's keep-out too (a style without a fringe)."""
    spec = package.manifest.model
    timings: dict[str, float] = {}
    clock = time.perf_counter()

    def lap(stage: str) -> None:
        nonlocal clock
        now = time.perf_counter()
        timings[stage] = timings.get(stage, 0.0) + now - clock
        clock = now

    z_curl = sampler.latent(recipe.curl_seed, spec.curl_latent, sampler.STREAM_CURL)
    field = package.run("guide_field", z=z)
    lap("guide_field")
    guide_uv = sampler.roots(field["density"][0, 0], recipe.seed, recipe.guides,
                             sampler.STREAM_GUIDE_ROOTS)
    guide_root = package.uv_table.lookup(guide_uv)
    dense_uv = sampler.roots(field["density"][0, 1], recipe.seed, recipe.strands,
                             sampler.STREAM_DENSE_ROOTS)
    dense_root = package.uv_table.lookup(dense_uv)
    lap("roots")
    guides = package.run("guide_curves", grid=field["grid"], context=field["context"],
                         guide_uv=guide_uv[None], guide_root=guide_root[None])
    lap("guide_curves")

    curl = package.run("curl_field", z_curl=z_curl[None], z=z)["curl"] if curl is None else curl[None]
    codes = sampler.guide_codes(recipe.curl_seed, recipe.guides, spec.curl_code)[None]
    lap("curl_field")
    dense = strand_stages(package, field["grid"], guide_uv, guides, dense_uv, dense_root, curl, codes,
                          recipe.curliness, clear_face=clear_face)
    timings["total"] = sum(timings.values()) + dense.timings["strands"] + dense.timings["keep_out"]
    timings.update(dense.timings)
    return Generation(replace(recipe, model_id=package.model_id), guide_uv, guide_root,
                      guides["guide_low"][0], dense_uv, dense_root, dense.low, dense.high,
                      dense.strands, dense.blend, timings, model_notice(recipe, package))


@dataclass
class Strands:
    """What strand_stages made: (N, 16, 3) low curves, (N, 32, 3) curls, (N, 100, 3) strands,
    and the guides that blended the low curves (None where they were given: `low`)."""

    low: np.ndarray
    high: np.ndarray
    strands: np.ndarray
    blend: Blend | None
    timings: dict[str, float]


def strand_stages(package: ModelPackage, grid: np.ndarray, guide_uv: np.ndarray, guides: dict,
                  dense_uv: np.ndarray, dense_root: np.ndarray, curl: np.ndarray, codes: np.ndarray,
                  curliness: float, low: np.ndarray | None = None, exact: bool = False,
                  clear_face: bool = False) -> Strands:
    """The per-strand stages of docs/generation.md, in chunks on the package's workers: densify
    from the (G, 2) guide uv and `guides` (guide_features and guide_low, (1, G, ...): guide_curves'
    outputs, or a user's curves in place of its guide_low), curl_curves with the (1, 3) curl and
    (1, G, 2) codes, compose at `curliness`; then keep-out over all strands. `low` (N, 16, 3): the
    strands' own low curves, kept in place of densify's (re-curling a hairstyle). exact: the
    guide curves are a user's, so the dense curves are their blend alone (densify's dense_blend).
    clear_face: keep-out of the face too."""
    from tress.core.spectral import compose

    busy_stages = ("densify", "curl_curves", "compose")
    clock = time.perf_counter()

    def strands_of(part: slice) -> tuple[np.ndarray, ...]:
        """One chunk of strands, every per-strand stage; returns low, high, strands, the blend's
        neighbours and weights, and the seconds each stage took."""
        times = [time.perf_counter()]
        dense = package.run("densify", grid=grid, guide_uv=guide_uv[None],
                            guide_features=guides["guide_features"], guide_low=guides["guide_low"],
                            dense_uv=dense_uv[None, part], dense_root=dense_root[None, part])
        own = dense["dense_blend" if exact else "dense_low"][0] if low is None else low[part]
        weights = dense["dense_blend_weights" if exact else "dense_low_weights"][0]
        times.append(time.perf_counter())
        high = package.run("curl_curves", curl=curl, dense_root=dense_root[None, part], dense_low=own[None],
                           dense_features=dense["dense_features"], dense_near=dense["dense_near"],
                           guide_codes=codes)["dense_high"][0]
        times.append(time.perf_counter())
        # float32 before keep-out, as the browser's compose hands it over
        strands = compose(dense_root[part], own, high, curliness=curliness).astype(np.float32)
        times.append(time.perf_counter())
        return own, high, strands, dense["dense_near"][0], weights, np.diff(times).tolist()

    # Strands are independent: chunks run in parallel on one-threaded sessions (onnxruntime and
    # numpy release the GIL), which on small CPUs beats intra-op threading of each graph.
    with ThreadPoolExecutor(package.workers) as pool:
        results = list(pool.map(strands_of, _parts(len(dense_uv), package.workers)))
    middle = time.perf_counter()
    dense_low, dense_high, composed, near, weights = (np.concatenate([r[k] for r in results]) for k in range(5))
    # Once over all strands: its numpy calls are many and small, so chunks in threads would
    # queue on the GIL and take longer than one pass.
    strands = package_keep_out(package, composed, clear_face).astype(np.float32)
    timings = {"strands": middle - clock, "keep_out": time.perf_counter() - middle}
    # Summed over the parallel chunks: busy time, not wall time.
    timings.update({stage: sum(r[5][k] for r in results) for k, stage in enumerate(busy_stages)})
    blend = None if low is not None else Blend(near.astype(np.int64), weights)
    return Strands(dense_low, dense_high, strands, blend, timings)


def nearest_guide_low(gen: Generation) -> np.ndarray:
    """(N, 16, 3) each dense strand's nearest guide's low-pass curve (nearest in uv): the
    nearest-guide copy baseline (paper Fig. 7) of a generated hairstyle."""
    import torch

    from tress.models.densify import nearest_guide_copy

    copied = nearest_guide_copy(torch.from_numpy(gen.dense_uv)[None], torch.from_numpy(gen.guide_uv)[None],
                                torch.from_numpy(gen.guide_low)[None])
    return copied[0].numpy()
