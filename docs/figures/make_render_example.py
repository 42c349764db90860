"""Draw docs/figures/render_example.png with tress.tools.render (docs/render.md).

    .venv/bin/python docs/figures/make_render_example.py

A 10,000-strand, 100-point sample with 6 mm curls, shoulder-short so the head shows, from
three sides; 12 strands in the guide colour.
"""
from pathlib import Path

import numpy as np

from tress.tools.parametric_hair import sample_hairstyle
from tress.tools.render import render_hairstyle

OUT = Path(__file__).resolve().parent / "render_example.png"

hair = sample_hairstyle(10_000, seed=0, curl_radius=0.006, length=0.15)
render_hairstyle(hair, OUT, views=("front", "three_quarter", "side"), size=300,
                 guides=np.arange(0, hair.n_strands, hair.n_strands // 12),
                 title="sample_hairstyle(10000, seed=0, curl_radius=0.006, length=0.15)")
