"""web/src/constants.json: the constants the page shares with Python, written from the Python
definitions so the two cannot drift apart (web/src/hair/head.json holds the alignment's).

    recipe          the recipe's format, version and ranges, the seeds' range, the style names
                    (tress.runtime.generate, sampler, style_prior): recipe.ts, sampler.ts, styles.ts
    streams         the sampler's streams (tress.runtime.sampler): sampler.ts
    representation  points per strand and the DCT cuts (tress.core.spectral.DEFAULT): compose.ts
    closest_guides  K and the weights' eps (tress.core.closest_guides): io/closestGuides.ts
    files           a strand's default width and the .usda tip width (tress.core.hairstyle,
                    tress.formats.usda): io/hairstyle.ts, io/usda.ts
    edit            strands the encoder reads of a whole hairstyle (tress.runtime.edit): worker/edit.ts

`python -m tress_export.page_constants` rewrites it; tests/python/test_head_constants.py fails
while it is stale.
"""
from __future__ import annotations

import json
from pathlib import Path

from tress.atomic import write_text
from tress.core import closest_guides, hairstyle
from tress.core.spectral import DEFAULT
from tress.formats import usda
from tress.runtime import edit, generate, sampler, style_prior

PATH = Path(__file__).resolve().parents[2] / "web" / "src" / "constants.json"


def page_constants() -> dict:
    return {
        "spec": "written by python -m tress_export.page_constants (export/tress_export/page_constants.py)",
        "recipe": {
            "format": generate.RECIPE_FORMAT, "version": generate.RECIPE_VERSION,
            "max_seed": sampler.MAX_SEED, "max_strands": generate.MAX_STRANDS,
            "min_guides": generate.MIN_GUIDES, "max_guides": generate.MAX_GUIDES,
            "max_curliness": generate.MAX_CURLINESS, "max_temperature": generate.MAX_TEMPERATURE,
            "style_name": style_prior.NAME.pattern, "any": style_prior.ANY, "prior": style_prior.PRIOR,
        },
        "streams": {"z": sampler.STREAM_Z, "guide_roots": sampler.STREAM_GUIDE_ROOTS,
                    "dense_roots": sampler.STREAM_DENSE_ROOTS, "curl": sampler.STREAM_CURL,
                    "curl_codes": sampler.STREAM_CURL_CODES, "style": sampler.STREAM_STYLE},
        "representation": {"n_points": DEFAULT.n_points, "low_cut": DEFAULT.low_cut,
                           "high_cut": DEFAULT.high_cut},
        "closest_guides": {"k": closest_guides.K, "eps": closest_guides.EPS},
        "files": {"default_width": hairstyle.DEFAULT_WIDTH, "tip_width": usda.TIP_WIDTH},
        "edit": {"encoded": edit.ENCODED},
    }


def render() -> str:
    return json.dumps(page_constants(), indent=1) + "\n"


if __name__ == "__main__":
    write_text(PATH, render())
    print(PATH)
