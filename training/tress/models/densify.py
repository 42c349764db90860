"""Densification (paper section 3.2): strands at any query roots from the guides.

A query root r_i gathers the point features h_j of its K nearest guides in uv by one
message-passing step,

    h_i = 1/|N| sum_j w_j (MLP(r_i, r_j - r_i, h_j) + h_j),
    w_j = (1 / (|r_j - r_i| + eps)) / sum_j' (1 / (|r_j' - r_i| + eps)),

with a two-layer MLP. Next to the bilinear grid feature at r_i this is the query's local feature,
which the guide VAE's strand decoder turns into a curve.

With attention (ModelConfig.neighbour_attention) the weights are a softmax over the neighbours
of log(1 / (|r_j - r_i| + eps)) + s_j, s_j a second two-layer MLP of the message's inputs whose
last layer starts at zero: it starts as the paper's inverse-distance weights and can learn to
give a query to one guide (its clump's) instead of averaging across a clump boundary.

With the guide blend (ModelConfig.guide_blend) a query's curve is not decoded from that feature
but blended from its neighbours' decoded curves and corrected:

    l_i = m_i + MLP(f_i, m_i),    m_i = sum_j a_j l_j,
    a_j = softmax_j(t(r_j - r_i, h_j, f_i) - k log(|r_j - r_i| + eps)),

f_i the query's local feature, t a two-layer MLP and both last layers starting at zero, k a learned
sharpness starting at SHARPNESS: it starts close to copying the nearest guide, the Table 3
baseline decoding loses to, and learns where to average a clump and what to correct. Exact
guides (an artist's) take the blend alone, with their own sharpness k_exact, trained on the true
guide curves: the correction and the averaging that suit the model's reconstructed guides would
blur exact ones.

Each query is computed on its own, so any number of strands at any density. Also here: the
nearest-guide copy baseline (Table 3).
"""
from __future__ import annotations

from typing import NamedTuple

import torch
from torch import nn

from tress.models.layers import MLP

SHARPNESS = 8.0  # the blend's starting k: 1 / d^8 weights, nearly the nearest guide's curve alone


def nearest_guides(query_uv: torch.Tensor, guide_uv: torch.Tensor, k: int
                   ) -> tuple[torch.Tensor, torch.Tensor]:
    """(B, Q, 2) queries, (B, G, 2) guides -> uv distances and indices (B, Q, min(k, G)),
    nearest first. Squared distances are computed from the differences (not by the
    |a|^2 + |b|^2 - 2ab expansion, which rounds differently with the number of queries), ranked,
    and only the k kept are square-rooted. u and v are differenced apart, du^2 + dv^2 being the
    same float32 sum as a (B, Q, G, 2) difference's: onnxruntime broadcasts a Sub whose last axis
    is 2 an element at a time, most of the search's cost (web/README.md)."""
    du = query_uv[:, :, None, 0] - guide_uv[:, None, :, 0]  # (B, Q, G)
    dv = query_uv[:, :, None, 1] - guide_uv[:, None, :, 1]
    squared, index = (du * du + dv * dv).topk(min(k, guide_uv.shape[1]), dim=-1, largest=False)
    return squared.sqrt(), index


def gather(values: torch.Tensor, index: torch.Tensor) -> torch.Tensor:
    """(B, G, C) values at (B, Q, K) indices -> (B, Q, K, C)."""
    b, g, _ = values.shape
    flat = index + g * torch.arange(b, device=index.device)[:, None, None]
    return values.flatten(0, 1)[flat]


class Densifier(nn.Module):
    """(query uv, guide uv, guide point features) -> query point features (B, Q, C_p);
    features_and_weights() gives them with the (B, Q, K) weights each neighbour's message gets."""

    def __init__(self, point_features: int, width: int, neighbours: int, eps: float,
                 attention: bool = False) -> None:
        super().__init__()
        self.neighbours, self.eps = neighbours, eps
        self.message = MLP([2 + 2 + point_features, width, point_features])
        self.score = MLP([2 + 2 + point_features, width, 1]) if attention else None
        if self.score is not None:
            last = self.score.layers[-1]
            nn.init.zeros_(last.weight), nn.init.zeros_(last.bias)

    def forward(self, query_uv: torch.Tensor, guide_uv: torch.Tensor, guide_points: torch.Tensor,
                dist: torch.Tensor, near: torch.Tensor) -> torch.Tensor:
        """dist, near: the queries' nearest guides (nearest_guides with `neighbours`)."""
        return self.features_and_weights(query_uv, guide_uv, guide_points, dist, near)[0]

    def features_and_weights(self, query_uv: torch.Tensor, guide_uv: torch.Tensor,
                             guide_points: torch.Tensor, dist: torch.Tensor, near: torch.Tensor
                             ) -> tuple[torch.Tensor, torch.Tensor]:
        """forward's features and the (B, Q, K) neighbour weights, summing to 1 over K."""
        h = gather(guide_points, near)  # (B, Q, K, C_p)
        offset = gather(guide_uv, near) - query_uv[:, :, None]  # (B, Q, K, 2), r_j - r_i
        r_i = query_uv[:, :, None].expand_as(offset)
        inputs = torch.cat([r_i, offset, h], -1)  # (B, Q, K, 4 + C_p)
        messages = self.message(inputs) + h  # (B, Q, K, C_p)
        if self.score is None:
            inverse = 1.0 / (dist + self.eps)
            w = inverse / inverse.sum(-1, keepdim=True)  # (B, Q, K)
        else:
            w = (self.score(inputs)[..., 0] - (dist + self.eps).log()).softmax(-1)  # (B, Q, K)
        return (w[..., None] * messages).sum(2) / near.shape[-1], w


class Blended(NamedTuple):
    """GuideBlend's results: (B, Q, P, 3) curves and the (B, Q, K) softmax weights of the
    neighbours (nearest first, as `near` lists them) that blended them, summing to 1 over K."""

    low: torch.Tensor  # blended and corrected
    exact: torch.Tensor  # the exact guides' blend alone
    weights: torch.Tensor  # low's blend, before the correction
    exact_weights: torch.Tensor


class GuideBlend(nn.Module):
    """(query uv and features, guide uv, point features and curves) -> query curves (B, Q, P, 3)
    and the exact guides' blend of `exact_low` (default: the same curves), all in model units;
    curves root-centred; with the weights of both blends (Blended)."""

    def __init__(self, point_features: int, features: int, low_points: int, width: int,
                 eps: float) -> None:
        super().__init__()
        self.eps, curve = eps, low_points * 3
        self.score = MLP([2 + point_features + features, width, 1])
        self.correction = MLP([features + curve, 2 * width, curve])
        for last in (self.score.layers[-1], self.correction.layers[-1]):
            nn.init.zeros_(last.weight), nn.init.zeros_(last.bias)
        self.log_sharpness = nn.Parameter(torch.tensor(SHARPNESS).log())
        self.log_sharpness_exact = nn.Parameter(torch.tensor(SHARPNESS).log())

    def forward(self, query_uv: torch.Tensor, query_features: torch.Tensor, guide_uv: torch.Tensor,
                guide_points: torch.Tensor, guide_low: torch.Tensor, dist: torch.Tensor,
                near: torch.Tensor, exact_low: torch.Tensor | None = None) -> Blended:
        b, g, p, _ = guide_low.shape
        offset = gather(guide_uv, near) - query_uv[:, :, None]  # (B, Q, K, 2)
        f_i = query_features[:, :, None].expand(*near.shape, query_features.shape[-1])
        score = self.score(torch.cat([offset, gather(guide_points, near), f_i], -1))[..., 0]
        log_dist = (dist + self.eps).log()
        weights = (score - self.log_sharpness.exp() * log_dist).softmax(-1)  # (B, Q, K)
        exact_weights = (score - self.log_sharpness_exact.exp() * log_dist).softmax(-1)

        def blend(curves: torch.Tensor, w: torch.Tensor) -> torch.Tensor:
            return (w[..., None] * gather(curves.reshape(b, g, -1), near)).sum(2)  # (B, Q, P 3)

        mean = blend(guide_low, weights)
        low = (mean + self.correction(torch.cat([query_features, mean], -1))).view(*near.shape[:2], p, 3)
        exact = blend(guide_low if exact_low is None else exact_low, exact_weights)
        # the root stays on the root
        return Blended(low - low[..., :1, :], exact.view_as(low), weights, exact_weights)


def nearest_guide_copy(query_uv: torch.Tensor, guide_uv: torch.Tensor,
                       guide_low: torch.Tensor) -> torch.Tensor:
    """The baseline: each query gets its nearest guide's root-centred low curve (translated to
    the query's root when composed). (B, Q, 2), (B, G, 2), (B, G, P, 3) -> (B, Q, P, 3)."""
    _, near = nearest_guides(query_uv, guide_uv, 1)  # (B, Q, 1)
    b, g = guide_low.shape[:2]
    return gather(guide_low.reshape(b, g, -1), near)[:, :, 0].view(*near.shape[:2], *guide_low.shape[2:])
