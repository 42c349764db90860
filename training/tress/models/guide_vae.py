"""The guide VAE (paper section 3.1): the optimal guide set {(r*, l^L*)} <-> a latent z.

Encoder: each guide's and each extra dense strand's low-pass curve becomes a code; the conv branch
scatter-averages the codes of both sets into the uv grid, the PointNet branch runs over the guides
only (the paper keeps dense strands out of it to bound memory). Decoder: z -> feature grid and two
root-density maps (guides, dense strands; logits over the H x W cells), and a guide curve at any
given root from its local feature, decoded by the 1D strand decoder.

All tensors here are in model units (tress.models.hair normalises): roots (B, N, R) are uv and
normalised xyz, curves are scaled.
"""
from __future__ import annotations

import torch
from torch import nn

from tress.models.config import ModelConfig
from tress.models.dual import DualDecoder, DualEncoder, Field
from tress.models.strand import StrandDecoder, StrandEncoder


class GuideVAE(nn.Module):
    def __init__(self, cfg: ModelConfig) -> None:
        super().__init__()
        self.strand_encoder = StrandEncoder(cfg.low_points, cfg.strand_channels, cfg.strand_code)
        self.encoder = DualEncoder(cfg.strand_code, cfg.grid, cfg.conv_widths, cfg.strand_code,
                                   cfg.point_widths, cfg.latent)
        self.decoder = DualDecoder(cfg.latent, cfg.conv_widths, cfg.point_widths)
        self.density = nn.Conv2d(cfg.conv_widths[0], 2, 1)  # guide and dense root-density logits
        self.strand_decoder = StrandDecoder(cfg.low_points, cfg.strand_channels, cfg.strand_code,
                                            self.decoder.features)

    def encode(self, guide_roots: torch.Tensor, guide_low: torch.Tensor, dense_uv: torch.Tensor,
               dense_low: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        """guides (B, G, R), (B, G, P, 3) and extra dense strands (B, D, 2), (B, D, P, 3)
        -> mu, logvar (B, Z)."""
        guide_codes = self.strand_encoder(guide_low)  # (B, G, code)
        dense_codes = self.strand_encoder(dense_low)  # (B, D, code)
        grid_codes = torch.cat([guide_codes, dense_codes], 1)  # (B, G + D, code)
        grid_uv = torch.cat([guide_roots[..., :2], dense_uv], 1)
        return self.encoder(grid_codes, grid_uv, guide_codes, guide_roots)

    def decode(self, z: torch.Tensor) -> tuple[Field, torch.Tensor]:
        """(B, Z) -> the field and (B, 2, H, W) density logits (channel 0 guides, 1 dense)."""
        field = self.decoder(z)
        return field, self.density(field.grid)

    def local_features(self, field: Field, roots: torch.Tensor) -> torch.Tensor:
        """(B, N, R) roots -> (B, N, F) local features; [..., grid_features:] is the point part."""
        return self.decoder.local_features(field, roots)

    def curves(self, local_features: torch.Tensor) -> torch.Tensor:
        """(B, N, F) -> (B, N, P, 3) root-centred curves (point 0 is exactly the root)."""
        curves = self.strand_decoder(local_features)
        return curves - curves[..., :1, :]
