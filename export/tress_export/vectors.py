"""`tress vectors`: the cross-language test vectors in tests/vectors/, written by Python.

    sampler.json   PCG32 words, uniforms, the first 1,000 normals and roots per seed
    compose.json   strands composed from (root, l^L, l~^H) at several curliness values
    onnx.json      inputs and outputs of every generation graph of the shipped package, and one
                   whole recipe (its strands and closest guides), for onnxruntime-web (Node,
                   WASM) to match within 1e-4
    keep_out.json  the package's head grid at points around the head, and the keep-out stage on
                   composed strands that reach into the head, and with the face's keep-out on
                   strands that enter the face's box
    files/         one small hairstyle in every format Python writes (sample.hair, .data, .obj,
                   .ply, .usda) and its strands (sample.json), for the web writers and readers
    closest_guides.json  hairstyles' closest guides and weights (tress.core.closest_guides), with ties,
                   and a groom's from its blend weights (from_blend) with the .usda it gives
    align.json     tress align and tress.placement.conform on the hairutil fixtures and a partial swatch
                   (tress_export.align_vectors)
    edit.json      tress.runtime.edit's densify, recurl and vary on the fitted fixtures
                   (tress_export.edit_vectors)
    errors.json    malformed files and recipes, and the message tress.formats and Recipe.from_json
                   give for each, for the page's readers and recipes to give word for word
                   (tress_export.error_vectors)

Arrays travel as {"dtype", "shape", "base64"} of little-endian bytes: exact and compact.
"""
from __future__ import annotations

import base64
import json
import tempfile
from pathlib import Path

import numpy as np

from tress.atomic import write_text
from tress.runtime import sampler
from tress.runtime.generate import Recipe, generate
from tress.runtime.package import ModelPackage
from tress.runtime.style_prior import StylePrior, latents

SEEDS = (0, 1, 42, sampler.MAX_SEED)
COUNT = 1000
GOLDEN_GUIDES, GOLDEN_STRANDS = 16, 6
FACE_ENTERING = 32  # face keep-out vector strands entering the face's box
KEEP_OUT_INSIDE, KEEP_OUT_OUTSIDE = 48, 8  # keep-out vector strands reaching into the head, not


def encode(array: np.ndarray) -> dict:
    array = np.ascontiguousarray(array)
    dtype = {np.dtype(np.float32): "float32", np.dtype(np.float64): "float64",
             np.dtype(np.uint32): "uint32"}[array.dtype]
    return {"dtype": dtype, "shape": list(array.shape),
            "base64": base64.b64encode(array.astype(array.dtype.newbyteorder("<")).tobytes()).decode()}


def decode(entry: dict) -> np.ndarray:
    data = base64.b64decode(entry["base64"])
    return np.frombuffer(data, np.dtype(entry["dtype"]).newbyteorder("<")).reshape(entry["shape"]).copy()


def example_density() -> np.ndarray:
    """An (8, 16) float32 map with empty cells, a peak and a last-cell weight of zero."""
    rng = np.random.default_rng(7)
    weights = rng.random((8, 16)).astype(np.float32) ** 3
    weights[:, :3] = 0
    weights[2, 9] = 5.0
    weights[-1, -1] = 0
    return weights


def sampler_vectors() -> dict:
    reference = sampler.PCG32(42, 54).words(6)
    density = example_density()
    cases = []
    for seed in SEEDS:
        cases.append({
            "seed": seed,
            "words_stream_1": encode(sampler.PCG32(seed, 1).words(16)),
            "uniforms_stream_1": encode(sampler.PCG32(seed, 1).uniforms(16)),
            "normals_stream_1": encode(sampler.PCG32(seed, sampler.STREAM_Z).normals(COUNT)),
            "roots_stream_2": encode(sampler.roots(density, seed, COUNT, sampler.STREAM_GUIDE_ROOTS)),
        })
    return {"spec": "docs/sampler.md", "reference": {"seed": 42, "stream": 54, "words": encode(reference)},
            "density": encode(density), "cases": cases, "styles": style_vectors()}


def example_styles() -> StylePrior:
    """Three styles over five components (one of weight 0) of an 8-number latent, one with a fringe."""
    rng = np.random.default_rng(11)
    f32 = lambda *shape: rng.standard_normal(shape).astype(np.float32)  # noqa: E731
    return StylePrior(("bob", "curly", "wavy"), np.array([0, 0, 1, 2, 2]),
                      np.array([0.25, 0.75, 1.0, 0.0, 1.0]), f32(5, 8), np.abs(f32(5, 8)), f32(5, 3),
                      np.abs(f32(5, 3)), ("curly",))


STYLE_CURL_SEED = 7


def style_vectors() -> dict:
    """The style prior's draws (docs/sampler.md, Style priors) for an example prior."""
    prior = example_styles()
    cases = []
    for seed in SEEDS:
        for style in prior.choices():
            for temperature in (1.0, 0.7):
                e = sampler.latent(seed, 8) * np.float32(temperature)
                z, curl, drawn = latents(prior, style, seed, e, sampler.latent(STYLE_CURL_SEED, 3, sampler.STREAM_CURL))
                cases.append({"seed": seed, "curl_seed": STYLE_CURL_SEED, "style": style, "temperature": temperature,
                              "z": encode(z), "curl": None if curl is None else encode(curl), "drawn": drawn,
                              "clears_face": prior.clears_face(drawn)})
    return {"prior": {"manifest": prior.manifest("style_prior.bin"), "rows": encode(prior.rows())},
            "cases": cases}


def compose_vectors() -> dict:
    from tress.core.spectral import compose, decompose
    from tress.tools.parametric_hair import sample_hairstyle

    spectrum = decompose(sample_hairstyle(6, seed=3, curl_radius=0.006))
    cases = [{"curliness": c, "strands": encode(compose(spectrum.root, spectrum.low, spectrum.high,
                                                       curliness=c).astype(np.float32))}
             for c in (0.0, 1.0, 1.7)]
    return {"spec": "docs/representation.md (compose)", "root": encode(spectrum.root.astype(np.float32)),
            "low": encode(spectrum.low.astype(np.float32)), "high": encode(spectrum.high.astype(np.float32)),
            "cases": cases}


def onnx_vectors(package: ModelPackage) -> dict:
    """Each generation graph run on the inputs one small recipe gives it, and the recipe's
    composed strands."""
    recipe = Recipe(seed=11, strands=GOLDEN_STRANDS, guides=GOLDEN_GUIDES, curl_seed=5,
                    curliness=1.3, temperature=0.85, style="prior",  # every graph runs for N(0, I)
                    model_id=package.model_id)
    gen = generate(package, recipe)
    spec = package.manifest.model
    z_curl = sampler.latent(recipe.curl_seed, spec.curl_latent, sampler.STREAM_CURL)
    z = sampler.latent(recipe.seed, spec.latent)[None] * np.float32(recipe.temperature)
    z_curl = z_curl[None]
    field = package.run("guide_field", z=z)
    guides = package.run("guide_curves", grid=field["grid"], context=field["context"],
                         guide_uv=gen.guide_uv[None], guide_root=gen.guide_root[None])
    dense = package.run("densify", grid=field["grid"], guide_uv=gen.guide_uv[None],
                        guide_features=guides["guide_features"], guide_low=guides["guide_low"],
                        dense_uv=gen.dense_uv[None],
                        dense_root=gen.dense_root[None])
    curl = package.run("curl_field", z_curl=z_curl, z=z)["curl"]
    codes = sampler.guide_codes(recipe.curl_seed, recipe.guides, package.manifest.model.curl_code)[None]
    feeds = {
        "guide_field": {"z": z},
        "guide_curves": {"grid": field["grid"], "context": field["context"],
                         "guide_uv": gen.guide_uv[None], "guide_root": gen.guide_root[None]},
        "densify": {"grid": field["grid"], "guide_uv": gen.guide_uv[None],
                    "guide_features": guides["guide_features"], "guide_low": guides["guide_low"],
                    "dense_uv": gen.dense_uv[None],
                    "dense_root": gen.dense_root[None]},
        "curl_field": {"z_curl": z_curl, "z": z},
        "curl_curves": {"curl": curl, "dense_root": gen.dense_root[None], "dense_low": dense["dense_low"],
                        "dense_features": dense["dense_features"], "dense_near": dense["dense_near"],
                        "guide_codes": codes},
    }
    graphs = {}
    for name, feed in feeds.items():
        outputs = package.run(name, **feed)
        graphs[name] = {"inputs": {k: encode(np.asarray(v, np.float32)) for k, v in feed.items()},
                        "outputs": {k: encode(v) for k, v in outputs.items()}}
    closest = gen.closest_guides()
    return {"model_id": package.model_id, "tolerance": 1e-4, "recipe": recipe.to_json(),
            "graphs": graphs, "strands": encode(gen.strands),
            "guide_uv": encode(gen.guide_uv), "dense_uv": encode(gen.dense_uv),
            "closest_guides": encode(closest.guides.astype(np.uint32)),
            "closest_weights": encode(closest.weights)}


def keep_out_vectors(package: ModelPackage) -> dict:
    """The package's head grid read at points around the head, and the keep-out stage run on
    strands of a generated hairstyle as composed (the ones reaching into the head, and a few
    that do not)."""
    from tress.core.spectral import compose
    from tress.runtime.generate import package_keep_out

    gen = generate(package, Recipe(seed=2, strands=2000, model_id=package.model_id))
    composed = compose(gen.dense_root, gen.dense_low, gen.dense_high, curliness=1.0)
    grid = package.head_grid
    depth = grid.distance(composed[:, 1:].reshape(-1, 3)).reshape(len(composed), -1).min(1)
    order = np.argsort(depth)
    chosen = np.concatenate([order[:KEEP_OUT_INSIDE], order[-KEEP_OUT_OUTSIDE:]])  # outside ones last
    strands = composed[chosen].astype(np.float32)
    # Points in and around the grid's box, some past it (read by extrapolation).
    hi = grid.lo + grid.step * (np.array(grid.values.shape) - 1)
    points = np.random.default_rng(0).uniform(grid.lo - 0.02, hi + 0.02, (256, 3))
    distance, normal = grid.distance_and_normal(points.astype(np.float32))
    return {"spec": "tress.runtime.keepout, docs/generation.md", "tolerance": 1e-6,
            "points": encode(points.astype(np.float32)), "distance": encode(distance),
            "normal": encode(normal), "strands": encode(strands),
            "kept_out": encode(package_keep_out(package, strands).astype(np.float32)),
            "face": face_vectors(package)}


def face_vectors(package: ModelPackage) -> dict:
    """The face's keep-out on composed strands of side-parted hairstyles: those that enter the
    face's box (the first FACE_ENTERING found over seeds 0, 1, ...) and a few that do not."""
    from tress.core.spectral import compose
    from tress.runtime.generate import package_keep_out

    face = package.manifest.head_grid.face
    entering, clear = [], []
    for seed in range(16):
        gen = generate(package, Recipe(seed=seed, strands=4000, style="side_part", model_id=package.model_id))
        composed = compose(gen.dense_root, gen.dense_low, gen.dense_high, curliness=1.0).astype(np.float32)
        rows = face.entering(composed)
        entering.append(composed[rows])
        clear.append(composed[np.setdiff1d(np.arange(len(composed)), rows)[:KEEP_OUT_OUTSIDE]])
        if sum(map(len, entering)) >= FACE_ENTERING:
            break
    # One more rooted in the box's margin, above FACE_BOX, going down across it: its walk starts
    # inside the grown box, where no turn gets out and it goes sideways.
    margin = (np.array([0.048, 1.7815, 0.10]) + np.linspace(0, 0.2, 100)[:, None] * np.array([0.6, -0.8, 0.0]))
    strands = np.concatenate([np.concatenate(entering)[:FACE_ENTERING], margin[None].astype(np.float32),
                              clear[0]])  # clear ones last
    return {"strands": encode(strands), "entering": min(FACE_ENTERING, sum(map(len, entering))),
            "kept_out": encode(package_keep_out(package, strands, clear_face=True).astype(np.float32))}


FILE_FORMATS = (".hair", ".data", ".obj", ".ply", ".usda")


def format_files(out: Path) -> list[Path]:
    """A 5-strand hairstyle of varying point counts, with guides, widths and root uv, written in
    every format; sample.json holds what each file should read back as."""
    from tress import formats
    from tress.core.hairstyle import Hairstyle
    from tress.tools.parametric_hair import sample_hairstyle

    dense = sample_hairstyle(5, seed=8, n_points=12, curl_radius=0.005).dense()
    strands = [dense[i, : 12 - 2 * i] for i in range(5)]  # 12, 10, 8, 6, 4 points
    hair = Hairstyle.from_strands(strands, root_uv=np.linspace(0.1, 0.9, 10).reshape(5, 2).astype(np.float32),
                                  guide=np.array([True, False, False, True, False]),
                                  width=np.linspace(5e-5, 9e-5, 5).astype(np.float32))
    out.mkdir(parents=True, exist_ok=True)
    paths = []
    for ext in FILE_FORMATS:
        formats.write(out / f"sample{ext}", hair)
        paths.append(out / f"sample{ext}")
    doc = {"points": encode(hair.points), "offsets": [int(o) for o in hair.offsets],
           "root_uv": encode(hair.root_uv), "guide": [bool(g) for g in hair.guide],
           "width": encode(hair.width), "formats": list(FILE_FORMATS)}
    write_text(out / "sample.json", json.dumps(doc, indent=1) + "\n")
    return [*paths, out / "sample.json"]


def closest_guide_vectors() -> dict:
    """Three hairstyles' closest guides: 40 guides among 300 strands on a coarse uv grid (so
    many distances tie, and some strands sit on a guide), the same without root uv (roots in
    3D), and 2 guides (the padded slots)."""
    from tress.core.closest_guides import closest_guides
    from tress.core.hairstyle import Hairstyle

    rng = np.random.default_rng(17)
    cases = []
    for n, g, with_uv in ((300, 40, True), (300, 40, False), (30, 2, True)):
        uv = (rng.integers(0, 12, (n, 2)) / 11).astype(np.float32)
        strands = np.cumsum(rng.normal(0, 0.01, (n, 4, 3)), axis=1).astype(np.float32)
        strands[:, :, 1] += 1.6
        strands[:, 0, :2] = np.round(strands[:, 0, :2] * 50) / 50  # ties in 3D too
        hair = Hairstyle.from_dense(strands, root_uv=uv if with_uv else None,
                                    guide=np.isin(np.arange(n), rng.choice(n, g, replace=False)))
        near = closest_guides(hair)
        case = {"points": encode(hair.points), "offsets": [int(o) for o in hair.offsets],
                "guide": [bool(v) for v in hair.guide], "strand": encode(near.strand.astype(np.uint32)),
                "guides": encode(near.guides.astype(np.uint32)), "weights": encode(near.weights)}
        if with_uv:
            case["root_uv"] = encode(uv)
        cases.append(case)
    return {"spec": "tress.core.closest_guides", "cases": cases, "blend": blend_vector(rng)}


def blend_vector(rng: np.random.Generator) -> dict:
    """A generated groom's closest guides from its blend (closest_guides.from_blend) and the .usda
    written with them: 10 guides after 20 strands, each strand's 8 neighbours a random order of
    the guides and weights in sixteenths (ties)."""
    from tress import formats
    from tress.core.closest_guides import from_blend
    from tress.core.hairstyle import Hairstyle

    n, g, b = 20, 10, 8
    strands = np.cumsum(rng.normal(0, 0.01, (n + g, 5, 3)), axis=1).astype(np.float32)
    strands[:, :, 1] += 1.6
    hair = Hairstyle.from_dense(strands, root_uv=rng.random((n + g, 2)).astype(np.float32),
                                guide=np.arange(n + g) >= n)  # as Generation.hairstyle lays it out
    near = np.stack([rng.permutation(g)[:b] for _ in range(n)]).astype(np.float32)
    weights = rng.integers(0, 5, (n, b)).astype(np.float32) + np.eye(b, dtype=np.float32)[0]
    weights /= weights.sum(1, keepdims=True)
    closest = from_blend(near, weights, np.arange(n), n + np.arange(g))
    with tempfile.TemporaryDirectory() as tmp:
        formats.write(Path(tmp) / "blend.usda", hair, closest=closest)
        usda = (Path(tmp) / "blend.usda").read_text()
    return {"points": encode(hair.points), "offsets": [int(o) for o in hair.offsets],
            "guide": [bool(v) for v in hair.guide], "root_uv": encode(hair.root_uv),
            "near": encode(near), "weights": encode(weights.astype(np.float32)),
            "closest": encode(closest.guides.astype(np.uint32)), "closest_weights": encode(closest.weights),
            "usda": usda}


def write_vectors(out, package: ModelPackage | None = None) -> list[Path]:
    from tress_export.align_vectors import align_vectors  # they import from here
    from tress_export.edit_vectors import edit_vectors
    from tress_export.error_vectors import error_vectors

    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    written = format_files(out / "files")
    parts = {"sampler.json": sampler_vectors(), "compose.json": compose_vectors(),
             "closest_guides.json": closest_guide_vectors(), "align.json": align_vectors(),
             "errors.json": error_vectors()}
    if package is not None:
        parts["onnx.json"] = onnx_vectors(package)
        parts["keep_out.json"] = keep_out_vectors(package)
        parts["edit.json"] = edit_vectors(package)
    for name, data in parts.items():
        write_text(out / name, json.dumps(data, indent=1) + "\n")
        written.append(out / name)
    return written
