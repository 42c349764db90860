"""The dual-branch (PVCNN-like) encoder and decoder both VAEs are built from (paper 3.1, app. D).

Encoder q(z | set): a conv branch scatter-averages per-strand codes into an H x W uv grid and
halves it down to 2 x 2; a PointNet branch runs residual blocks over the point set, each block's
input getting the root (uv, xyz) and, between blocks, the set's max-pooled feature; the 2 x 2 x C
conv feature, the pooled point feature and an optional condition give mu and log-variance.

Decoder p(set | z), the mirror: z (and a condition) -> a 2 x 2 grid seed and a global feature;
depth-to-space blocks grow the seed back to the H x W feature grid. A root's local feature is its
bilinear grid feature next to its point feature. The point decoder is the PointNet branch with
reversed widths and no pooling: an MLP on (grid feature, global feature, condition) with the root
concatenated at each block. Nothing is pooled over the roots, so the decoder is
permutation-equivariant, takes any number of roots, and decodes each root the same whether it is
asked alone or among thousands; the set-level context a pooled feature would carry is the global
feature from z (the decoder's counterpart of the encoder's max pool).
"""
from __future__ import annotations

from dataclasses import dataclass

import torch
from torch import nn

from tress.models.layers import MLP, ROOT_FEATURES, ResBlock, resolution_stack, sample_grid, scatter_mean

SEED = 2  # the conv branch's coarsest resolution: 2 x 2


class PointBranch(nn.Module):
    """Residual blocks on per-strand features, (B, N, c_in) -> (B, N, widths[-1]).

    Each block's input is the previous output with the root's R features concatenated; with
    pool, every block but the last also gets the set's max-pooled output (PointNet).
    """

    def __init__(self, c_in: int, widths: list[int] | tuple[int, ...], pool: bool) -> None:
        super().__init__()
        self.pool = pool
        blocks = []
        for i, w in enumerate(widths):
            blocks.append(ResBlock(0, c_in + ROOT_FEATURES, w))
            c_in = 2 * w if pool and i < len(widths) - 1 else w
        self.blocks = nn.ModuleList(blocks)

    def forward(self, h: torch.Tensor, roots: torch.Tensor) -> torch.Tensor:
        b, n, _ = h.shape
        for i, block in enumerate(self.blocks):
            h = block(torch.cat([h, roots], -1).flatten(0, 1)).view(b, n, -1)
            if self.pool and i < len(self.blocks) - 1:
                h = torch.cat([h, h.amax(1, keepdim=True).expand_as(h)], -1)  # (B, N, 2 C)
        return h


class DualEncoder(nn.Module):
    """(grid codes, point features, condition) -> (B, Z) mu and log-variance."""

    def __init__(self, code: int, grid: int, conv_widths: tuple[int, ...], point_in: int,
                 point_widths: tuple[int, ...], latent: int, condition: int = 0) -> None:
        super().__init__()
        self.grid = grid
        self.conv = resolution_stack(2, code + 1, conv_widths, "down")  # + occupancy channel
        # No point widths: the grid baseline, 2D convolutions only.
        self.points = PointBranch(point_in, point_widths, pool=True) if point_widths else None
        pooled = point_widths[-1] if point_widths else 0
        self.head = nn.Linear(conv_widths[-1] * SEED ** 2 + pooled + condition, 2 * latent)

    def forward(self, grid_codes: torch.Tensor, grid_uv: torch.Tensor, point_features: torch.Tensor,
                roots: torch.Tensor, condition: torch.Tensor | None = None
                ) -> tuple[torch.Tensor, torch.Tensor]:
        """grid_codes (B, N, code) at grid_uv (B, N, 2): the strands scattered on the grid;
        point_features (B, M, point_in) at roots (B, M, R): the PointNet's set;
        condition (B, condition) or None."""
        parts = [self.conv(scatter_mean(grid_codes, grid_uv, self.grid)).flatten(1)]  # (B, 4 C)
        if self.points is not None:
            parts.append(self.points(point_features, roots).amax(1))  # (B, C_p)
        if condition is not None:
            parts.append(condition)
        mu, logvar = self.head(torch.cat(parts, -1)).chunk(2, -1)
        return mu, logvar


@dataclass
class Field:
    """What the decoder makes of z: features (B, C, H, W) and the global feature (B, C_g)."""

    grid: torch.Tensor
    context: torch.Tensor


class DualDecoder(nn.Module):
    """z -> Field; Field and roots -> local features (B, N, C + C_p).

    conv_widths and point_widths are the encoder's; the decoder runs them in reverse. Without
    point widths (the grid baseline) a local feature is the bilinear grid feature alone.
    """

    def __init__(self, latent: int, conv_widths: tuple[int, ...],
                 point_widths: tuple[int, ...], condition: int = 0, point_condition: int = 0) -> None:
        super().__init__()
        self.top, self.context = conv_widths[-1], point_widths[-1] if point_widths else 0
        self.expand = MLP([latent + condition, self.top * SEED ** 2 + self.context], final_act=True)
        up_widths = [*reversed(conv_widths[:-1]), conv_widths[0]]  # 256 | 256 128 64 32 32
        self.conv = resolution_stack(2, self.top, up_widths, "up")  # 2 x 2 -> H x W
        self.points = PointBranch(conv_widths[0] + self.context + point_condition,
                                  tuple(reversed(point_widths)), pool=False) if point_widths else None
        self.grid_features = conv_widths[0]
        self.features = conv_widths[0] + (point_widths[0] if point_widths else 0)  # local feature

    def forward(self, z: torch.Tensor, condition: torch.Tensor | None = None) -> Field:
        x = self.expand(z if condition is None else torch.cat([z, condition], -1))
        seed, context = x.split([self.top * SEED ** 2, self.context], -1)
        grid = self.conv(seed.view(-1, self.top, SEED, SEED))  # (B, C, H, W)
        return Field(grid, context)

    def local_features(self, field: Field, roots: torch.Tensor,
                       condition: torch.Tensor | None = None) -> torch.Tensor:
        """(B, N, R) roots (and a (B, N, point_condition) condition) -> (B, N, C + C_p) local
        features: the bilinear grid feature, then the point feature."""
        grid_features = sample_grid(field.grid, roots[..., :2])  # (B, N, C)
        if self.points is None:
            return grid_features
        context = field.context[:, None].expand(-1, roots.shape[1], -1)  # (B, N, C_g)
        parts = [grid_features, context] if condition is None else [grid_features, context, condition]
        return torch.cat([grid_features, self.points(torch.cat(parts, -1), roots)], -1)
