"""The exported graphs: one small nn.Module per ONNX file, each a slice of HairModel.

Generation runs them in this order (docs/export.md has the contract):

    guide_field   z -> guide grid, guide context, density maps
    guide_curves  guide grid + context, guide roots -> guide features, guide low curves
    densify       guide grid, guides (uv, features, low curves), dense roots -> dense features, low curves
                  (and the blend of the guides' curves alone, for an artist's guides), and which
                  guides blended them: the K nearest guides' indices and both blends' weights
    curl_field    z_curl, z -> the hairstyle's curl g (log pitch, log radius, flatness, log start)
    curl_curves   g, dense roots + low curves + features + nearest guides (densify's), guides' curl
                  codes -> curl coefficients
                  (and the offsets they add at the strands' points, what the page composes from)
and, for import and edit, guide_encoder. Encoding curls is a least-squares fit
(HairModel.hairstyle_curl), in Python only.

Roots enter as uv and metres; the graphs normalise them as HairModel.roots does. Curves and
coefficients leave in dataset units (metres, raw DCT coefficients). Strand-wise graphs treat
every strand on its own, so callers may split a large strand count into chunks.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import torch
from torch import nn

from tress.core.spectral import DEFAULT, operators
from tress.models.curl_vae import CURL_CODE
from tress.models.dual import Field
from tress.models.hair import HairModel
from tress.runtime.torch_generate import root_weights


class GuideField(nn.Module):
    def __init__(self, model: HairModel) -> None:
        super().__init__()
        self.model = model

    def forward(self, z):
        field, density = self.model.decode(z)  # (B, C, H, W), (B, C_g), (B, 2, H, W) logits
        # cell probabilities x each cell's share of scalp (a constant of the graph)
        return field.grid, field.context, root_weights(density)


class GuideCurves(nn.Module):
    def __init__(self, model: HairModel) -> None:
        super().__init__()
        self.model = model

    def forward(self, grid, context, guide_uv, guide_root):
        features = self.model.guide_features(Field(grid, context), self.model.roots(guide_uv, guide_root))
        return features, self.model.curves(features)  # (B, G, F), (B, G, 16, 3)


class Densify(nn.Module):
    def __init__(self, model: HairModel) -> None:
        super().__init__()
        self.model = model

    def forward(self, grid, guide_uv, guide_features, guide_low, dense_uv, dense_root):
        field = Field(grid, grid.new_zeros(grid.shape[0], 0))  # the context is not used here
        dense = self.model.densify(field, self.model.roots(dense_uv, dense_root), guide_uv,
                                   guide_features, guide_low)
        # (B, N, F), (B, N, 16, 3) x 2, (B, N, K) x 3. The indices leave as float32, exact below
        # 2^24 guides (MAX_GUIDES is 4,096): every tensor of the package stays float32 (the
        # runners and vectors know one dtype), as groom_closest_guides is float3 in the file.
        return (dense.features, dense.low, dense.blend, dense.near.float(), dense.low_weights,
                dense.blend_weights)


class CurlField(nn.Module):
    def __init__(self, model: HairModel) -> None:
        super().__init__()
        self.model = model

    def forward(self, z_curl, z):
        return self.model.curl_of(z_curl, z)


class CurlCurves(nn.Module):
    """The curl coefficients, and the offsets they add at the strand's points at curliness 1:
    compose's operator (tress.core.spectral) on them, in float32. The page composes a strand as
    root + its low band + curliness x band_curl (web/src/hair/curlBands.ts); one matrix product
    here costs less than the same sums in JavaScript. The low band, metres where the curls are
    millimetres, stays a float64 sum on the page: its operator's cancellations would cost
    micrometres in float32."""

    def __init__(self, model: HairModel) -> None:
        super().__init__()
        self.model = model
        self.register_buffer("from_high", torch.from_numpy(operators(DEFAULT).from_high.T.astype(np.float32)),
                             persistent=False)

    def forward(self, curl, dense_root, dense_low, dense_features, dense_near, guide_codes):
        # densify's neighbours, nearest first (float32 indices, exact below 2^24)
        high = self.model.curl_curves(curl, dense_root, dense_low, dense_features, dense_near[..., 0].long(),
                                      guide_codes)
        # (B, N, 32, 3) -> (B, N, 100, 3) as one (B N 3, 32) x (32, 100) product
        return high, (high.transpose(-1, -2) @ self.from_high).transpose(-1, -2)


class GuideEncoder(nn.Module):
    def __init__(self, model: HairModel) -> None:
        super().__init__()
        self.model = model

    def forward(self, guide_uv, guide_root, guide_low, dense_uv, dense_low):
        return self.model.encode({"guide_uv": guide_uv, "guide_root": guide_root,
                                  "guide_low": guide_low, "dense_uv": dense_uv, "dense_low": dense_low})


@dataclass(frozen=True)
class Tensor:
    """One graph input or output: its name and shape (ints, or names of dynamic axes)."""

    name: str
    shape: tuple


@dataclass(frozen=True)
class Graph:
    name: str
    module: type[nn.Module]
    inputs: tuple[Tensor, ...]
    outputs: tuple[Tensor, ...]


def graphs(model: HairModel) -> list[Graph]:
    """The graphs of `model` with their tensors' shapes (B batch, G guides, N strands)."""
    c = model.cfg
    grid = ("B", c.conv_widths[0], c.grid, c.grid)
    context = ("B", c.point_widths[-1])
    f = c.local_features
    t = Tensor
    guide_uv, guide_root = t("guide_uv", ("B", "G", 2)), t("guide_root", ("B", "G", 3))
    dense_uv, dense_root = t("dense_uv", ("B", "N", 2)), t("dense_root", ("B", "N", 3))
    guide_features, dense_features = t("guide_features", ("B", "G", f)), t("dense_features", ("B", "N", f))
    z, z_curl = t("z", ("B", c.latent)), t("z_curl", ("B", c.curl_latent_size))
    curl = t("curl", ("B", c.curl_latent_size))
    return [
        Graph("guide_field", GuideField, (z,),
              (t("grid", grid), t("context", context), t("density", ("B", 2, c.grid, c.grid)))),
        Graph("guide_curves", GuideCurves, (t("grid", grid), t("context", context), guide_uv, guide_root),
              (guide_features, t("guide_low", ("B", "G", c.low_points, 3)))),
        Graph("densify", Densify, (t("grid", grid), guide_uv, guide_features,
                                   t("guide_low", ("B", "G", c.low_points, 3)), dense_uv, dense_root),
              (dense_features, t("dense_low", ("B", "N", c.low_points, 3)),
               t("dense_blend", ("B", "N", c.low_points, 3)), t("dense_near", ("B", "N", c.neighbours)),
               t("dense_low_weights", ("B", "N", c.neighbours)),
               t("dense_blend_weights", ("B", "N", c.neighbours)))),
        Graph("curl_field", CurlField, (z_curl, z), (curl,)),
        Graph("curl_curves", CurlCurves,
              (curl, dense_root, t("dense_low", ("B", "N", c.low_points, 3)), dense_features,
               t("dense_near", ("B", "N", c.neighbours)), t("guide_codes", ("B", "G", CURL_CODE))),
              (t("dense_high", ("B", "N", c.high_coeffs, 3)), t("band_curl", ("B", "N", DEFAULT.n_points, 3)))),
        Graph("guide_encoder", GuideEncoder,
              (guide_uv, guide_root, t("guide_low", ("B", "G", c.low_points, 3)), dense_uv,
               t("dense_low", ("B", "N", c.low_points, 3))),
              (t("mu", ("B", c.latent)), t("logvar", ("B", c.latent)))),
    ]
