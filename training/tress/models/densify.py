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

Each query is computed on its own, so any number of strands at any density. Also here: the
nearest-guide copy baseline (Table 3).
"""
from __future__ import annotations

import torch
from torch import nn

from tress.models.layers import MLP


def nearest_guides(query_uv: torch.Tensor, guide_uv: torch.Tensor, k: int
                   ) -> tuple[torch.Tensor, torch.Tensor]:
    """(B, Q, 2) queries, (B, G, 2) guides -> uv distances and indices (B, Q, min(k, G)),
    nearest first. Squared distances are computed from the differences (not by the
    |a|^2 + |b|^2 - 2ab expansion, which rounds differently with the number of queries), ranked,
    and only the k kept are square-rooted: in ONNX this is Sub, Mul, ReduceSum, TopK, a third of
    what a full cdist costs."""
    diff = query_uv[:, :, None, :] - guide_uv[:, None, :, :]  # (B, Q, G, 2)
    squared, index = (diff * diff).sum(-1).topk(min(k, guide_uv.shape[1]), dim=-1, largest=False)
    return squared.sqrt(), index


def gather(values: torch.Tensor, index: torch.Tensor) -> torch.Tensor:
    """(B, G, C) values at (B, Q, K) indices -> (B, Q, K, C)."""
    b, g, _ = values.shape
    flat = index + g * torch.arange(b, device=index.device)[:, None, None]
    return values.flatten(0, 1)[flat]


class Densifier(nn.Module):
    """(query uv, guide uv, guide point features) -> query point features (B, Q, C_p)."""

    def __init__(self, point_features: int, width: int, neighbours: int, eps: float,
                 attention: bool = False) -> None:
        super().__init__()
        self.neighbours, self.eps = neighbours, eps
        self.message = MLP([2 + 2 + point_features, width, point_features])
        self.score = MLP([2 + 2 + point_features, width, 1]) if attention else None
        if self.score is not None:
            last = self.score.layers[-1]
            nn.init.zeros_(last.weight), nn.init.zeros_(last.bias)

    def forward(self, query_uv: torch.Tensor, guide_uv: torch.Tensor,
                guide_points: torch.Tensor) -> torch.Tensor:
        dist, near = nearest_guides(query_uv, guide_uv, self.neighbours)  # (B, Q, K)
        h = gather(guide_points, near)  # (B, Q, K, C_p)
        offset = gather(guide_uv, near) - query_uv[:, :, None]  # (B, Q, K, 2), r_j - r_i
        r_i = query_uv[:, :, None].expand_as(offset)
        inputs = torch.cat([r_i, offset, h], -1)  # (B, Q, K, 4 + C_p)
        if self.score is None:
            inverse = 1.0 / (dist + self.eps)
            w = inverse / inverse.sum(-1, keepdim=True)  # (B, Q, K)
        else:
            w = (self.score(inputs)[..., 0] - (dist + self.eps).log()).softmax(-1)  # (B, Q, K)
        messages = self.message(inputs) + h  # (B, Q, K, C_p)
        return (w[..., None] * messages).sum(2) / near.shape[-1]


def nearest_guide_copy(query_uv: torch.Tensor, guide_uv: torch.Tensor,
                       guide_low: torch.Tensor) -> torch.Tensor:
    """The baseline: each query gets its nearest guide's root-centred low curve (translated to
    the query's root when composed). (B, Q, 2), (B, G, 2), (B, G, P, 3) -> (B, Q, P, 3)."""
    _, near = nearest_guides(query_uv, guide_uv, 1)  # (B, Q, 1)
    b, g = guide_low.shape[:2]
    return gather(guide_low.reshape(b, g, -1), near)[:, :, 0].view(*near.shape[:2], *guide_low.shape[2:])
