"""The curl VAE (paper section 3.3): high-frequency coefficients l~^H of the dense strands.

The guide VAE's dual-branch architecture on the (32, 3) curl coefficients, coded by the 1D codec
with one more resolution block, and conditioned twice: on the guide latent z (concatenated before
mu / log-variance in the encoder, and to the curl latent in the decoder) and on each dense
strand's local feature from the low-frequency model (its densification feature: concatenated to
the curl code in the PointNet branch and to the point decoder's input). So several curl details
can be drawn for one low-frequency hairstyle.

With ModelConfig.curl_spatial the curl latent also has a spatial part (SpatialLatent): a curl's
phase is shared by a clump and drawn anew for the next one, detail a global vector cannot hold
for hundreds of clumps (with only the global latent the curl VAE learnt to predict ~zero curl).
z_curl is then [global (Z_c) | spatial (C, S, S) flattened].
"""
from __future__ import annotations

import math

import torch
import torch.nn.functional as F
from torch import nn

from tress.models.config import ModelConfig
from tress.models.dual import DualDecoder, DualEncoder, Field
from tress.models.layers import resolution_stack, scatter_mean
from tress.models.strand import StrandDecoder, StrandEncoder


LOGVAR_START = -6.0  # initial log-variance of the spatial curl posterior


class SpatialLatent(nn.Module):
    """A (C, S, S) latent over the scalp uv. Posterior: the curl codes scattered on the curl grid,
    halved down to S x S, a 1x1 conv to mean and log-variance per cell. Decoding: bilinear
    upsampling to the curl grid and a 1x1 conv, added to the decoder's feature grid, so a root's
    feature carries the latent of the cells around it."""

    def __init__(self, code: int, grid: int, cells: int, channels: int, width: int,
                 out_channels: int) -> None:
        super().__init__()
        self.grid, self.shape = grid, (channels, cells, cells)
        halvings = int(math.log2(grid // cells))
        self.down = resolution_stack(2, code + 1, [width] * halvings, "down")  # + occupancy
        self.head = nn.Conv2d(width if halvings else code + 1, 2 * channels, 1)
        # The posterior starts nearly deterministic (sigma ~0.05), so the decoder does not first
        # meet the latent as prior-sized noise (from sigma = 1 the curl KL was ~1 nat of 512
        # dims after 2,000 steps). Not enough on its own: without free bits the KL still pushed
        # it back to the prior, and even with them the decoder of the shipped model ignores it
        # (docs/model-card.md, "No curls").
        with torch.no_grad():
            self.head.weight[channels:].zero_()
            self.head.bias[channels:].fill_(LOGVAR_START)
        self.project = nn.Conv2d(channels, out_channels, 1)

    def encode(self, codes: torch.Tensor, uv: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        """(B, N, code) codes at (B, N, 2) uv -> mu, logvar (B, C S S)."""
        x = self.head(self.down(scatter_mean(codes, uv, self.grid)))  # (B, 2 C, S, S)
        mu, logvar = x.chunk(2, 1)
        return mu.flatten(1), logvar.flatten(1)

    def decode(self, z: torch.Tensor) -> torch.Tensor:
        """(B, C S S) -> (B, out_channels, grid, grid)."""
        up = F.interpolate(z.view(-1, *self.shape), size=(self.grid, self.grid), mode="bilinear",
                           align_corners=False)
        return self.project(up)


class CurlVAE(nn.Module):
    def __init__(self, cfg: ModelConfig) -> None:
        super().__init__()
        local = cfg.local_features
        self.strand_encoder = StrandEncoder(cfg.high_coeffs, cfg.curl_channels, cfg.curl_code)
        self.encoder = DualEncoder(cfg.curl_code, cfg.curl_grid, cfg.curl_conv_widths,
                                   cfg.curl_code + local, cfg.curl_point_widths, cfg.curl_latent,
                                   condition=cfg.latent)
        self.decoder = DualDecoder(cfg.curl_latent, cfg.curl_conv_widths, cfg.curl_point_widths,
                                   condition=cfg.latent, point_condition=local)
        self.strand_decoder = StrandDecoder(cfg.high_coeffs, cfg.curl_channels, cfg.curl_code,
                                            self.decoder.features)
        self.global_size = cfg.curl_latent
        self.spatial = SpatialLatent(cfg.curl_code, cfg.curl_grid, cfg.curl_spatial,
                                     cfg.curl_spatial_channels, cfg.curl_conv_widths[0],
                                     self.decoder.grid_features) if cfg.curl_spatial else None

    def encode(self, high: torch.Tensor, roots: torch.Tensor, local: torch.Tensor,
               z_guide: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        """(B, D, 32, 3) coefficients at (B, D, R) roots with (B, D, F) local features and the
        (B, Z) guide latent -> mu, logvar (B, |z_curl|)."""
        codes = self.strand_encoder(high)  # (B, D, code)
        mu, logvar = self.encoder(codes, roots[..., :2], torch.cat([codes, local], -1), roots, z_guide)
        if self.spatial is None:
            return mu, logvar
        mu_s, logvar_s = self.spatial.encode(codes, roots[..., :2])
        return torch.cat([mu, mu_s], -1), torch.cat([logvar, logvar_s], -1)

    def field(self, z: torch.Tensor, z_guide: torch.Tensor) -> Field:
        """(B, |z_curl|) curl latent and (B, Z) guide latent -> the curl feature field."""
        field = self.decoder(z[:, :self.global_size], z_guide)
        if self.spatial is None:
            return field
        return Field(field.grid + self.spatial.decode(z[:, self.global_size:]), field.context)

    def curves(self, field: Field, roots: torch.Tensor, local: torch.Tensor) -> torch.Tensor:
        """The field at (B, D, R) roots with (B, D, F) local features -> (B, D, 32, 3)
        coefficients; each strand on its own."""
        return self.strand_decoder(self.decoder.local_features(field, roots, local))

    def decode(self, z: torch.Tensor, z_guide: torch.Tensor, roots: torch.Tensor,
               local: torch.Tensor) -> torch.Tensor:
        """(B, |z_curl|) curl latent, (B, Z) guide latent, (B, D, R) roots, (B, D, F) local features
        -> (B, D, 32, 3) coefficients."""
        return self.curves(self.field(z, z_guide), roots, local)
