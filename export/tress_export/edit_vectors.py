"""tests/vectors/edit.json: tress.runtime.edit's densify, recurl and vary on the shipped package, for the
page's edits (web/src/worker/edit.ts) to match.

The inputs are the hairutil fixtures fitted as the page fits an opened file (tress align, up and
front guessed, conformed), ragged as read, so the page's resampling and decomposition run too:
Bangs_100 as a set of 100 guide curves to densify, Curly_100 as the hairstyle to re-curl and vary.
Each case holds its settings and tress.runtime.edit's result (points, offsets, root uv, guide flags); the
encoding z (the guide encoder's mu) is there too, for a failure to say which stage differs.

    python -m tress_export.edit_vectors [--out tests/vectors] [--models web/public/models]
"""
from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np

from tress import formats
from tress.atomic import write_text
from tress.core.hairstyle import Hairstyle
from tress.core.spectral import decompose
from tress.placement.align import align
from tress.runtime import edit
from tress.runtime.package import ModelPackage
from tress_export.vectors import encode

ROOT = Path(__file__).resolve().parents[2]
FIXTURES = ROOT / "tests" / "fixtures" / "hairutil"
DENSE = 100  # densified strands: few, but over the uv cells of 100 guides
VARIED = 60


def _fitted(name: str) -> Hairstyle:
    return align(formats.read(FIXTURES / name), up="auto", front="auto", conform=True).hairstyle


def _hair(hair: Hairstyle) -> dict:
    out = {"points": encode(hair.points.astype(np.float32)), "offsets": [int(o) for o in hair.offsets],
           "root_uv": encode(hair.root_uv.astype(np.float32))}
    if hair.guide is not None:
        out["guide"] = [bool(g) for g in hair.guide]
    return out


def _z(package: ModelPackage, hair: Hairstyle, whole: bool) -> np.ndarray:
    spectrum = decompose(hair)
    return edit.encode(package, *(edit._sample(spectrum) if whole else (spectrum,))).z[0]


def edit_vectors(package: ModelPackage) -> dict:
    guides, hair = _fitted("Bangs_100.data"), _fitted("Curly_100.ply")
    settings = {
        "densify": {"strands": DENSE, "seed": 3, "curl_seed": 2, "curliness": 1.2},
        "recurl": {"curl_seed": 5, "curliness": 1.5},
        "recurl_own": {"curl_seed": None, "curliness": 0.5},
        "recurl_style": {"curl_seed": 5, "curliness": 1.0, "style": "curly"},
        "vary": {"temperature": 0.4, "seed": 7, "strands": VARIED, "curl_seed": 1, "curliness": 1.0},
    }
    s = settings
    results = {
        "densify": edit.densify(package, guides, **s["densify"]),
        "recurl": edit.recurl(package, hair, **s["recurl"]),
        "recurl_own": edit.recurl(package, hair, **s["recurl_own"]),
        "recurl_style": edit.recurl(package, hair, **s["recurl_style"]),
        "vary": edit.vary(package, hair, **s["vary"]).hairstyle(with_guides=False),
    }
    cases = []
    for name, result in results.items():
        given = guides if name == "densify" else hair
        cases.append({"name": name, "input": "guides" if name == "densify" else "hair",
                      "settings": settings[name], "z": encode(_z(package, given, name != "densify")),
                      "output": _hair(result)})
    return {"spec": "tress.runtime.edit (docs/edit.md)", "model_id": package.model_id,
            "inputs": {"guides": _hair(guides), "hair": _hair(hair)}, "cases": cases}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=ROOT / "tests" / "vectors")
    parser.add_argument("--models", type=Path, default=ROOT / "web" / "public" / "models")
    args = parser.parse_args()
    path = args.out / "edit.json"
    write_text(path, json.dumps(edit_vectors(ModelPackage(args.models, workers=1)), indent=1) + "\n")
    print(f"wrote {path}")


if __name__ == "__main__":
    main()
