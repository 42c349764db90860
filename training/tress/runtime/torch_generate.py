"""Generation with the PyTorch model (evaluation, `tress sample`): roots from density maps and
the whole generation path (docs/generation.md); tress.runtime.generate runs it from the exported
package with onnxruntime.

    z -> decode -> density maps + feature field
      -> n_guides roots from the guide map -> guide curves
      -> n_dense roots from the dense map  -> densified curves
      -> z_curl, the guides' curl codes -> curl coefficients l~^H

Randomness comes only from the arguments: a torch.Generator, or explicit uniforms for the roots
and an explicit curl latent and codes, so a specified PRNG (the one the browser shares) can drive
it. With a generator, draws happen in this order: guide-root uniforms (B, n_guides, 3), dense-root
uniforms (B, n_dense, 3), then the curl latent (B, 4) and the guides' curl codes (B, n_guides, 2),
each only if none is given.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import torch

from tress.models.curl_vae import CURL_CODE
from tress.models.hair import HairModel


def density_roots_torch(probs: torch.Tensor, n: int | None = None, *,
                        generator: torch.Generator | None = None,
                        uniform: torch.Tensor | None = None) -> torch.Tensor:
    """Roots from (B, H, W) cell weights (non-negative, any total): (B, n, 2) float32 uv.

    Each root takes three uniforms in [0, 1): the first picks a cell by the inverse of the
    cumulative distribution over the flat cells (row-major, v * W + u, in float64), the other two
    place the root uniformly inside the cell (u, then v). Cells of weight 0 are never picked.
    uniform: (B, n, 3) to use instead of drawing from `generator`.
    """
    b, h, w = probs.shape
    if uniform is None:
        if n is None:
            raise ValueError("Give n (with an optional generator) or the uniforms")
        uniform = torch.rand(b, n, 3, generator=generator, dtype=torch.float64, device=probs.device)
    weights = probs.detach().reshape(b, h * w).to(torch.float64)
    if (weights < 0).any() or not (weights.sum(-1) > 0).all():
        raise ValueError("Density weights must be non-negative with a positive total per map")
    cdf = weights.cumsum(-1)  # (B, H W)
    target = uniform[..., 0].to(torch.float64) * cdf[:, -1:]  # (B, n)
    cell = torch.searchsorted(cdf, target, right=True)  # first cell whose cdf exceeds the target
    last = torch.where(weights > 0, torch.arange(h * w, device=probs.device), 0).amax(-1)  # (B,)
    cell = torch.minimum(cell, last[:, None])  # only a target rounded up to the total lands past it
    col, row = cell % w, cell // w
    uv = torch.stack([(col + uniform[..., 1]) / w, (row + uniform[..., 2]) / h], -1)
    return uv.to(torch.float32)


def scalp_points(uv: torch.Tensor, scalp=None) -> torch.Tensor:
    """(B, N, 2) uv -> (B, N, 3) float32 points on the scalp (tress.head.scalp.ScalpMap.from_uv; uv
    outside the cap maps onto its rim)."""
    if scalp is None:
        from tress.head.scalp import canonical_scalp

        scalp = canonical_scalp()
    points = scalp.from_uv(uv.reshape(-1, 2).detach().cpu().double().numpy()).points
    return torch.from_numpy(points.astype(np.float32)).to(uv.device).view(*uv.shape[:-1], 3)


@dataclass
class Generated:
    """A generated hairstyle per batch row, in dataset units."""

    guide_uv: torch.Tensor  # (B, n_guides, 2)
    guide_root: torch.Tensor  # (B, n_guides, 3) metres
    guide_low: torch.Tensor  # (B, n_guides, 16, 3) metres, root-centred
    dense_uv: torch.Tensor  # (B, n_dense, 2)
    dense_root: torch.Tensor  # (B, n_dense, 3)
    dense_low: torch.Tensor  # (B, n_dense, 16, 3)
    dense_high: torch.Tensor  # (B, n_dense, 32, 3) curl DCT coefficients


def root_weights(density: torch.Tensor) -> torch.Tensor:
    """(B, 2, H, W) density logits -> the cell weights roots are drawn from: the softmax over the
    cells times each cell's share of scalp (ScalpMap.coverage), so no root is drawn from a cell
    outside the hairline and few from the part of a cell outside it. The exported guide_field
    graph outputs the same (tress_export.graphs)."""
    from tress.head.scalp import canonical_scalp

    probs = torch.softmax(density.flatten(2), -1).view_as(density)
    coverage = torch.from_numpy(canonical_scalp().coverage(density.shape[-1])).to(density)
    return probs * coverage


@torch.no_grad()
def generate(model: HairModel, z: torch.Tensor, n_guides: int, n_dense: int,
             generator: torch.Generator | None = None, *, z_curl: torch.Tensor | None = None,
             codes: torch.Tensor | None = None, guide_uniform: torch.Tensor | None = None, dense_uniform: torch.Tensor | None = None,
             curl: torch.Tensor | None = None, scalp=None) -> Generated:
    """Hairstyles from (B, Z) guide latents (z ~ N(0, I) for new ones).

    guide_uniform (B, n_guides, 3), dense_uniform (B, n_dense, 3), z_curl (B, 4) and codes
    (B, n_guides, 2) replace the generator's draws where given; curl (B, 4), the hairstyle's curl g
    drawn elsewhere (a style's, tress.runtime.style_prior), replaces p(g | z z_curl).
    """
    field, density = model.decode(z)
    probs = root_weights(density)  # (B, 2, H, W)
    guide_uv = density_roots_torch(probs[:, 0], n_guides, generator=generator, uniform=guide_uniform)
    dense_uv = density_roots_torch(probs[:, 1], n_dense, generator=generator, uniform=dense_uniform)
    guide_root, dense_root = scalp_points(guide_uv, scalp), scalp_points(dense_uv, scalp)

    guide_roots, dense_roots = model.roots(guide_uv, guide_root), model.roots(dense_uv, dense_root)
    guide_features = model.guide_features(field, guide_roots)
    guide_low = model.curves(guide_features)
    dense = model.densify(field, dense_roots, guide_uv, guide_features, guide_low)
    dense_features, dense_low = dense.features, dense.low
    if z_curl is None:
        z_curl = torch.randn(z.shape[0], model.cfg.curl_latent_size, generator=generator, device=z.device)
    if codes is None:
        codes = torch.randn(z.shape[0], n_guides, CURL_CODE, generator=generator, device=z.device)
    if curl is None:
        curl = model.curl_of(z_curl, z)
    dense_high = model.curl_curves(curl, dense_root, dense_low, dense_features,
                                   model.nearest(dense, dense_uv, guide_uv), codes)
    return Generated(guide_uv, guide_root, guide_low, dense_uv, dense_root, dense_low, dense_high)


def to_hairstyle(gen: Generated, row: int = 0, curliness: float = 1.0, *,
                 with_guides: bool = True):
    """Batch row `row` of `gen` as a tress Hairstyle of 100-point polylines: the dense strands
    with curl detail x curliness, kept out of the head (tress.runtime.keepout), then (with_guides) the
    guides as low-pass curves, flagged in Hairstyle.guide."""
    from tress.core.spectral import compose
    from tress.head.grid import head_grid
    from tress.runtime.generate import dense_and_guides
    from tress.runtime.keepout import keep_out

    dense = keep_out(compose(gen.dense_root[row].numpy(), gen.dense_low[row].numpy(),
                             gen.dense_high[row].numpy(), curliness=curliness).astype(np.float32),
                     head_grid())
    guides = (gen.guide_root[row].numpy(), gen.guide_low[row].numpy(),
              gen.guide_uv[row].numpy()) if with_guides else None
    return dense_and_guides(dense, gen.dense_uv[row].numpy(), guides)
