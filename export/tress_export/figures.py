"""`python -m tress_export.figures`: the model card's pictures, from the shipped model package.

    docs/figures/samples.png          every style of the style prior as generated (seed 0), and
                                      the paper's N(0, I) prior beside them, 10,000 strands each
    docs/figures/sample_guides.png    seed 3 with its 512 guides drawn over the dense hair
    docs/figures/densify_vs_copy.png  seed 3's low-pass hair: learned densification vs
                                      nearest-guide copying (the paper's Fig. 7)
    docs/figures/recurl_styles.png    a long straight sample re-curled (tress recurl) with the
                                      curls its encoding asks for and with curly's and wavy's
    docs/figures/face_keep_out.png    a side-parted sample with the head's keep-out alone and with
                                      the face's, and the strands the face's turns, from the front
    docs/figures/curls_STYLE.png      one low-frequency hairstyle (a curly or coily test
                                      hairstyle's, as the model reconstructs it) with three curl
                                      draws, and at curliness 0, 1, 2 (the paper's Fig. 8); needs
                                      the dataset (data/synth450, docs/dataset.md)
"""
from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import torch

from tress.core.hairstyle import Hairstyle
from tress.core.spectral import compose
from tress.runtime.edit import recurl
from tress.runtime.generate import Recipe, generate, nearest_guide_low, package_keep_out
from tress.runtime.package import ModelPackage
from tress.tools.render import contact_sheet, render_hairstyle


CURLY = ("curly", "coily")  # the styles of the curls figures (each one's first test hairstyle)
DATA, CHECKPOINT = Path("data/synth450"), Path("checkpoints/small.pt")


def main(out: str = "docs/figures") -> int:
    out = Path(out)
    package = ModelPackage()
    styles = [*package.style_prior.names, "prior"] if package.style_prior else ["prior"]
    samples = [(style if style != "prior" else "N(0, I) prior", generate(package, Recipe(seed=0, style=style)).hairstyle())
               for style in styles]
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

    straight = generate(package, Recipe(seed=0, strands=6000, style="long_straight")).hairstyle()
    contact_sheet([("long_straight, seed 0", straight)]
                  + [(f"recurl --style {style}", recurl(package, straight, curl_seed=1, style=style))
                     for style in ("prior", "curly", "wavy")], out / "recurl_styles.png", columns=4, cell=300)

    parted = generate(package, Recipe(seed=1, style="side_part"))
    head_only = package_keep_out(package, compose(parted.dense_root, parted.dense_low, parted.dense_high))
    turned = np.flatnonzero(np.abs(head_only - parted.strands).max((1, 2)) > 0)
    contact_sheet([("side_part, seed 1: the head's keep-out", Hairstyle.from_dense(head_only)),
                   ("... and the face's", parted.hairstyle()),
                   ("the strands it turns, before", Hairstyle.from_dense(head_only[turned])),
                   ("... and after", Hairstyle.from_dense(parted.strands[turned]))],
                  out / "face_keep_out.png", columns=4, view="front", cell=300)

    for style in CURLY if DATA.exists() else ():
        contact_sheet(curl_draws(style), out / f"curls_{style}.png", columns=3, cell=360)
    if not DATA.exists():
        print(f"{DATA} is missing: the curls figures are left as they are", file=sys.stderr)
    return 0


@torch.no_grad()
def curl_draws(style: str) -> list[tuple[str, Hairstyle]]:
    """The first test hairstyle of `style` as the model reconstructs its low-frequency hair (posterior
    guide latent, densified at its true roots) with its fitted curl g: three draws of the guides'
    curl phases, then the first draw at curliness 0, 1 and 2."""
    from tress.data.loader import HairDataset
    from tress.head.grid import head_grid
    from tress.learn.train import load_model
    from tress.runtime.keepout import keep_out

    model, _ = load_model(CHECKPOINT)
    test = HairDataset(DATA, "test", n_guides=512, n_dense=8000, augment=False)
    picks = [i for i in range(len(test)) if test.styles[int(test[i]["style"])] == style]
    item = {k: v[None] for k, v in test[picks[0]].items()}
    field, _ = model.decode(model.encode(item)[0])
    guide_roots = model.roots(item["guide_uv"], item["guide_root"])
    guide_features = model.guide_features(field, guide_roots)
    dense = model.densify(field, model.roots(item["dense_uv"], item["dense_root"]),
                          item["guide_uv"], guide_features, model.curves(guide_features))
    features, low = dense.features, dense.low
    g = model.hairstyle_curl(item["dense_low"], item["dense_root"], item["dense_high"])

    def hair(codes: torch.Tensor, curliness: float) -> Hairstyle:
        high = model.curl_curves(g, item["dense_root"], low, features, dense.near[..., 0], codes)
        strands = compose(item["dense_root"][0].numpy(), low[0].numpy(), high[0].numpy(), curliness=curliness)
        return Hairstyle.from_dense(keep_out(strands.astype(np.float32), head_grid()))

    codes = [torch.randn(1, 512, 2, generator=torch.Generator().manual_seed(c)) for c in range(3)]
    return ([(f"{style}: curl draw {c}", hair(code, 1.0)) for c, code in enumerate(codes)]
            + [(f"curliness {c:g}", hair(codes[0], c)) for c in (0.0, 1.0, 2.0)])


if __name__ == "__main__":
    sys.exit(main(*sys.argv[1:]))
