"""web/src/hair/head.json: what the page's alignment (web/src/hair/align.ts, conform.ts, head.ts)
takes from Python, written from the Python definitions so the two cannot drift apart.

    head     CANONICAL_HEAD's parameters (tress.head.sdf.Head): the page evaluates the same field
    scalp    the scalp map's rho^2 table at every azimuth knot and every THETA_STEP-th polar
             one (uv within 2.4e-3 of ScalpMap.to_uv on the scalp, the coverage cells are
             0.125 wide), its origin, scale and ray centre,
             the uv cells a whole hairstyle's roots cover (coverage >= 0.5) and the scalp's box
    align    tress.placement.align's fit weights, axis-guessing thresholds and warning bounds
    conform  tress.placement.conform's constants

`python -m tress_export.head_constants` rewrites it; tests/python/test_head_constants.py fails
while it is stale.
"""
from __future__ import annotations

import dataclasses
import inspect
import json
from pathlib import Path

import numpy as np

from tress.atomic import write_text
from tress.head.scalp import canonical_scalp
from tress.head.sdf import CANONICAL_HEAD
from tress.placement import align, conform
from tress_export.vectors import encode

PATH = Path(__file__).resolve().parents[2] / "web" / "src" / "hair" / "head.json"
THETA_STEP = 8  # polar knots kept: 256 x 64 float32, 87 kB of base64 (thinning the azimuths
#   instead errs by 0.04 uv under the ears, where the grazing rays' q jumps between columns)


def head_constants() -> dict:
    scalp = canonical_scalp()
    q = scalp.q[:, ::THETA_STEP].astype(np.float32)  # (n_phi, n_theta) rho^2, m^2
    cells = scalp.coverage(align.COVERAGE_GRID) >= 0.5  # (G, G), rows v
    box = align._scalp_box()
    return {
        "spec": "written by python -m tress_export.head_constants (export/tress_export/head_constants.py)",
        "head": {k: list(v) if isinstance(v, tuple) else v
                 for k, v in dataclasses.asdict(CANONICAL_HEAD).items()},
        "scalp": {
            "centre": scalp.centre.tolist(), "origin": scalp.origin.tolist(),
            "scale": float(scalp.scale), "phi0": float(scalp.phi[0]),
            "theta_step": float(THETA_STEP * scalp._dtheta), "q": encode(q),
            "cells": [[int(c) for c in row] for row in cells],
            "box_min": box[0].tolist(), "box_max": box[1].tolist(),
        },
        "align": {
            "root_y_min": align.ROOT_Y_MIN, "cap_weight": align.CAP_WEIGHT,
            "inside_weight": align.INSIDE_WEIGHT,
            "max_points": inspect.signature(align.align).parameters["max_points"].default,
            "hang_fraction": align.HANG_FRACTION, "hang_share": align.HANG_SHARE,
            "nape_quantile": align.NAPE_QUANTILE / 100,
            "coverage_grid": align.COVERAGE_GRID, "min_coverage": align.MIN_COVERAGE,
            "length_range": list(align.LENGTH_RANGE),
        },
        "conform": {
            "warp_degrees": conform.WARP_DEGREES, "warp_height": conform.WARP_HEIGHT,
            "warp_grid": list(conform.WARP_GRID), "warp_roots": conform.WARP_ROOTS,
            "root_fade": conform.ROOT_FADE, "root_height": conform.ROOT_HEIGHT,
            "margin": conform.SKIN_CLEARANCE, "margin_ramp": conform.MARGIN_RAMP,
            "push_width": conform.PUSH_WIDTH, "push_slope": conform.PUSH_SLOPE,
            "push_rounds": conform.PUSH_ROUNDS,
        },
    }


def render() -> str:
    return json.dumps(head_constants(), indent=1) + "\n"


if __name__ == "__main__":
    write_text(PATH, render())
    print(PATH)
