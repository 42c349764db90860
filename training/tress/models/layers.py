"""Building blocks every model file uses: residual units, MLPs, depth-to-space and uv grids.

Shape letters, for all of tress.models:
  B batch (hairstyles)        G guides        D dense strands      N strands or rows of any kind
  Q query roots               K neighbours    P points along a strand (16 low-pass, 32 curl)
  C channels                  H, W uv grid rows (v) and columns (u)      Z latent width
A root is described to the networks by R = 5 numbers: its uv and its normalised 3D position.

Between every two adjacent linear or convolution layers sits GroupNorm (8 groups) and Swish
(SiLU), as the paper's appendix D says.
"""
from __future__ import annotations

from typing import Literal

import torch
import torch.nn.functional as F
from torch import nn

GROUPS = 8  # GroupNorm groups (appendix D); every normalised width is a multiple of it
ROOT_FEATURES = 5  # uv (2) and normalised xyz (3)

Resample = Literal["down", "up"] | None


def _layer(dims: int, c_in: int, c_out: int, *, kernel: int = 3, stride: int = 1) -> nn.Module:
    """A Linear (dims 0) or a same-padded Conv1d / Conv2d (dims 1, 2)."""
    if dims == 0:
        return nn.Linear(c_in, c_out)
    conv = nn.Conv1d if dims == 1 else nn.Conv2d
    return conv(c_in, c_out, kernel, stride=stride, padding=kernel // 2)


class DepthToSpace(nn.Module):
    """(N, C r^k, L) -> (N, C, L r) for k = 1, (N, C r^2, H, W) -> (N, C, H r, W r) for k = 2.

    The 1D case uses pixel_shuffle's channel order (channel c r + i lands at position l r + i).
    """

    def __init__(self, factor: int = 2) -> None:
        super().__init__()
        self.factor = factor

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        if x.dim() == 4:
            return F.pixel_shuffle(x, self.factor)
        n, c, length = x.shape
        r = self.factor
        return x.view(n, c // r, r, length).transpose(2, 3).reshape(n, c // r, length * r)


class ResBlock(nn.Module):
    """Two layers and a residual skip: act(norm(b(act(norm(a(x))))) + skip(x)).

    dims 0: Linear layers on (N, C) rows; 1: k=3 convs on (N, C, L); 2: 3x3 convs on (N, C, H, W).
    resample "down": `a` has stride 2 and the skip is a 1x1 stride-2 conv.
    resample "up": `a` and the 1x1 skip conv make 2^dims times the channels, then depth-to-space.
    Otherwise the skip is the identity, or a 1x1 layer when the width changes.
    """

    def __init__(self, dims: int, c_in: int, c_out: int, resample: Resample = None) -> None:
        super().__init__()
        if dims == 0 and resample is not None:
            raise ValueError("Linear blocks do not resample")
        stride = 2 if resample == "down" else 1
        expand = 2 ** dims if resample == "up" else 1
        self.a = _layer(dims, c_in, c_out * expand, stride=stride)
        self.norm_a = nn.GroupNorm(GROUPS, c_out)
        self.b = _layer(dims, c_out, c_out)
        self.norm_b = nn.GroupNorm(GROUPS, c_out)
        self.shuffle = DepthToSpace(2) if resample == "up" else nn.Identity()
        if c_in == c_out and resample is None:
            self.skip = nn.Identity()
        else:
            self.skip = _layer(dims, c_in, c_out * expand, kernel=1, stride=stride)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        h = F.silu(self.norm_a(self.shuffle(self.a(x))))
        return F.silu(self.norm_b(self.b(h)) + self.shuffle(self.skip(x)))


def resolution_stack(dims: int, c_in: int, widths: list[int] | tuple[int, ...],
                     direction: Literal["down", "up"]) -> nn.Sequential:
    """One block per width, each two ResBlocks (four convs) that halve or double the resolution.

    down: [ResBlock(c -> w), ResBlock(w -> w, stride 2)]: the third conv of the block strides.
    up, the mirror: [ResBlock(c -> w, depth-to-space), ResBlock(w -> w)].
    """
    blocks: list[nn.Module] = []
    for w in widths:
        if direction == "down":
            blocks += [ResBlock(dims, c_in, w), ResBlock(dims, w, w, "down")]
        else:
            blocks += [ResBlock(dims, c_in, w, "up"), ResBlock(dims, w, w)]
        c_in = w
    return nn.Sequential(*blocks)


class MLP(nn.Module):
    """Linear layers through the given widths, GroupNorm + SiLU between them (and after the last
    one too with final_act). Works on (..., widths[0]) and keeps the leading dimensions; each row
    is normalised on its own, so rows never influence each other."""

    def __init__(self, widths: list[int] | tuple[int, ...], final_act: bool = False) -> None:
        super().__init__()
        layers: list[nn.Module] = []
        for i, (c_in, c_out) in enumerate(zip(widths[:-1], widths[1:])):
            layers.append(nn.Linear(c_in, c_out))
            if i < len(widths) - 2 or final_act:
                layers += [nn.GroupNorm(GROUPS, c_out), nn.SiLU()]
        self.layers = nn.Sequential(*layers)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return self.layers(x.reshape(-1, x.shape[-1])).view(*x.shape[:-1], -1)


def cell_index(uv: torch.Tensor, size: int) -> torch.Tensor:
    """(B, N, 2) uv in [0, 1]^2 -> (B, N) int64 flat cell v_row * size + u_col of a size^2 grid.

    Cell (row j, column i) covers u in [i, i + 1) / size, v in [j, j + 1) / size; uv outside
    [0, 1) falls into the border cells.
    """
    cell = torch.floor(uv * size).long().clamp_(0, size - 1)
    return cell[..., 1] * size + cell[..., 0]


def scatter_mean(values: torch.Tensor, uv: torch.Tensor, size: int) -> torch.Tensor:
    """Average (B, N, C) per-strand values into the cells of their roots: (B, C + 1, H, W).

    Empty cells are zero; the last channel is the occupancy (1 where a cell holds a root).
    The sums are scatter-adds over the flat cells of the whole batch, so the result does not
    depend on the strands' order (up to float rounding).
    """
    b, n, c = values.shape
    cells = size * size
    index = (cell_index(uv, size) + cells * torch.arange(b, device=uv.device)[:, None]).flatten()
    # scatter_add_ rather than index_add_: it exports to ONNX ScatterElements with
    # reduction="add", which sums strands sharing a cell (index_add_'s export does not).
    sums = values.new_zeros(b * cells, c).scatter_add_(0, index[:, None].expand(-1, c),
                                                       values.reshape(b * n, c))
    counts = values.new_zeros(b * cells).scatter_add_(0, index, values.new_ones(b * n))
    grid = torch.cat([sums / counts.clamp(min=1)[:, None], (counts > 0).to(values.dtype)[:, None]], 1)
    return grid.view(b, size, size, c + 1).permute(0, 3, 1, 2)  # (B, C + 1, H, W)


def sample_grid(grid: torch.Tensor, uv: torch.Tensor) -> torch.Tensor:
    """Bilinear features of a (B, C, H, W) grid at (B, N, 2) uv: (B, N, C).

    uv [0, 1] maps to grid_sample's [-1, 1] with align_corners=False, so cell centres sit at
    (i + 0.5) / size, the cells `cell_index` uses; beyond the outer centres the border repeats.
    Each point is sampled on its own.
    """
    points = (uv * 2 - 1).unsqueeze(2)  # (B, N, 1, 2), x = u along W, y = v along H
    features = F.grid_sample(grid, points, mode="bilinear", padding_mode="border", align_corners=False)
    return features.squeeze(3).transpose(1, 2)  # (B, C, N, 1) -> (B, N, C)
