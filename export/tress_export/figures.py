"""`python -m tress_export.figures`: the model card's pictures, from the shipped model package.

    docs/figures/samples.png          12 prior samples (seeds 0..11), 10,000 strands each
    docs/figures/sample_guides.png    seed 3 with its 512 guides drawn over the dense hair
    docs/figures/densify_vs_copy.png  seed 3's low-pass hair: learned densification vs
                                      nearest-guide copying (the paper's Fig. 7)
"""
from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

from tress.generate import Recipe, generate, nearest_guide_low
from tress.hairstyle import Hairstyle
from tress.package import ModelPackage
from tress.render import contact_sheet, render_hairstyle
from tress.spectral import compose


def main(out: str = "docs/figures") -> int:
    out = Path(out)
    package = ModelPackage()
    samples = [(f"seed {seed}", generate(package, Recipe(seed=seed)).hairstyle()) for seed in range(12)]
    contact_sheet(samples, out / "samples.png", columns=6, cell=260)

    gen = generate(package, Recipe(seed=3))
    hair = gen.hairstyle(with_guides=True)
    render_hairstyle(hair, out / "sample_guides.png", guides=np.flatnonzero(hair.guide),
                     max_strands=3000, title="seed 3: 512 guides over the dense hair")
    learned = compose(gen.dense_root, gen.dense_low)
    copied = compose(gen.dense_root, nearest_guide_low(gen))
    contact_sheet([("learned densification", Hairstyle.from_dense(learned)),
                   ("nearest-guide copy", Hairstyle.from_dense(copied))],
                  out / "densify_vs_copy.png", columns=2, cell=420)
    return 0


if __name__ == "__main__":
    sys.exit(main(*sys.argv[1:]))
