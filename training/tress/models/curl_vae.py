"""The curl VAE (paper section 3.3): high-frequency coefficients l~^H of the dense strands.

The guide VAE's dual-branch architecture on the (32, 3) curl coefficients, coded by the 1D codec
with one more resolution block, and conditioned twice: on the guide latent z (concatenated before
mu / log-variance in the encoder, and to the curl latent in the decoder) and on each dense
strand's local feature from the low-frequency model (its densification feature: concatenated to
the curl code in the PointNet branch and to the point decoder's input). So several curl details
can be drawn for one low-frequency hairstyle.
"""
from __future__ import annotations

import torch
from torch import nn

from tress.models.config import ModelConfig
from tress.models.dual import DualDecoder, DualEncoder, Field
from tress.models.strand import StrandDecoder, StrandEncoder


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

    def encode(self, high: torch.Tensor, roots: torch.Tensor, local: torch.Tensor,
               z_guide: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        """(B, D, 32, 3) coefficients at (B, D, R) roots with (B, D, F) local features and the
        (B, Z) guide latent -> mu, logvar (B, Z_c)."""
        codes = self.strand_encoder(high)  # (B, D, code)
        return self.encoder(codes, roots[..., :2], torch.cat([codes, local], -1), roots, z_guide)

    def field(self, z: torch.Tensor, z_guide: torch.Tensor) -> Field:
        """(B, Z_c) curl latent and (B, Z) guide latent -> the curl feature field."""
        return self.decoder(z, z_guide)

    def curves(self, field: Field, roots: torch.Tensor, local: torch.Tensor) -> torch.Tensor:
        """The field at (B, D, R) roots with (B, D, F) local features -> (B, D, 32, 3)
        coefficients; each strand on its own."""
        return self.strand_decoder(self.decoder.local_features(field, roots, local))

    def decode(self, z: torch.Tensor, z_guide: torch.Tensor, roots: torch.Tensor,
               local: torch.Tensor) -> torch.Tensor:
        """(B, Z_c) curl latent, (B, Z) guide latent, (B, D, R) roots, (B, D, F) local features
        -> (B, D, 32, 3) coefficients."""
        return self.curves(self.field(z, z_guide), roots, local)
