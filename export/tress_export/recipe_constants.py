"""web/src/hair/recipe.json: the recipe's format, version and limits, the seeds' range and the
style names, written from the Python definitions (tress.runtime.generate, sampler, style_prior)
so the page's recipes (web/src/hair/recipe.ts) accept and refuse what `tress generate` does.

`python -m tress_export.recipe_constants` rewrites it; tests/python/test_head_constants.py fails
while it is stale.
"""
from __future__ import annotations

import json
from pathlib import Path

from tress.atomic import write_text
from tress.runtime import generate, sampler, style_prior

PATH = Path(__file__).resolve().parents[2] / "web" / "src" / "hair" / "recipe.json"


def recipe_constants() -> dict:
    return {
        "spec": "written by python -m tress_export.recipe_constants (export/tress_export/recipe_constants.py)",
        "format": generate.RECIPE_FORMAT, "version": generate.RECIPE_VERSION,
        "max_seed": sampler.MAX_SEED, "max_strands": generate.MAX_STRANDS,
        "min_guides": generate.MIN_GUIDES, "max_guides": generate.MAX_GUIDES,
        "max_curliness": generate.MAX_CURLINESS, "max_temperature": generate.MAX_TEMPERATURE,
        "style_name": style_prior.NAME.pattern, "any": style_prior.ANY, "prior": style_prior.PRIOR,
    }


def render() -> str:
    return json.dumps(recipe_constants(), indent=1) + "\n"


if __name__ == "__main__":
    write_text(PATH, render())
    print(PATH)
