"""The curl VAE (paper section 3.3): high-frequency coefficients l~^H of the dense strands.

The guide VAE's dual-branch architecture on the (32, 3) curl coefficients, coded by the 1D codec
with one more resolution block, and conditioned twice: on the guide latent z (concatenated before
mu / log-variance in the encoder, and to the curl latent in the decoder) and on each dense
strand's local feature from the low-frequency model (its densification feature: concatenated to
the curl code in the PointNet branch and to the point decoder's input). So several curl details
can be drawn for one low-frequency hairstyle.

With ModelConfig.curl_helix the strand decoder predicts a helix per strand (tress.models.helix:
radius and turns) and each guide carries its clump's phase (a curl code: the phase of the helix
nearest its curl), which the strands nearest it share (read_phase): a curl's phase is shared by a clump and drawn anew for the next one, detail no global
vector can hold for hundreds of clumps (with only the global latent, or a 16 x 16 spatial one
beside it, the curl VAE learnt to predict ~zero curl).
"""
from __future__ import annotations

import torch
from torch import nn

from tress.models.config import ModelConfig
from tress.models.dual import DualDecoder, DualEncoder, Field
from tress.models.helix import HelixCurl, smooth_relu, turns_of
from tress.models.layers import MLP
from tress.models.strand import StrandDecoder, StrandEncoder


def read_phase(codes: torch.Tensor, guide_uv: torch.Tensor, dense_uv: torch.Tensor) -> torch.Tensor:
    """(B, G, 2) guide curl codes -> (B, N, 2) unit phase vectors: each strand its nearest
    guide's (uv), so the strands of a clump curl together and the next clump has its own."""
    diff = dense_uv[:, :, None, :] - guide_uv[:, None, :, :]  # (B, N, G, 2)
    nearest = (diff * diff).sum(-1).argmin(-1)  # (B, N)
    return phase_of(torch.gather(codes, 1, nearest[..., None].expand(-1, -1, codes.shape[-1])))


def phase_of(codes: torch.Tensor) -> torch.Tensor:
    """(..., 2) codes -> unit phase vectors (cos phi, sin phi)."""
    return codes / (codes.norm(dim=-1, keepdim=True) + 1e-6)


RADIUS_SCALE = 0.003  # metres: smooth_relu(0) x this = 1.5 mm, a start between waves and ringlets
TURNS_SCALE, TURNS_BIAS = 3.0, 2.0  # smooth_relu(0 + 2) x 3 ~ 6.4 turns a strand at the start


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
        self.high_scale = cfg.high_scale
        if cfg.curl_helix:  # per strand a radius and a number of turns, the phase from its guide
            self.helix_head = MLP([self.decoder.features, cfg.curl_code, 2])
            self.helix = HelixCurl()
        else:
            self.helix = None
            self.strand_decoder = StrandDecoder(cfg.high_coeffs, cfg.curl_channels, cfg.curl_code,
                                                self.decoder.features)

    def encode(self, high: torch.Tensor, roots: torch.Tensor, local: torch.Tensor,
               z_guide: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        """(B, D, 32, 3) coefficients at (B, D, R) roots with (B, D, F) local features and the
        (B, Z) guide latent -> mu, logvar (B, |z_curl|)."""
        codes = self.strand_encoder(high)  # (B, D, code)
        return self.encoder(codes, roots[..., :2], torch.cat([codes, local], -1), roots, z_guide)

    def encode_codes(self, guide_high: torch.Tensor, guide_low: torch.Tensor) -> torch.Tensor:
        """(B, G, 32, 3) guide coefficients (model units), (B, G, 16, 3) guide low curves (metres)
        -> the guides' curl codes (B, G, 2): the nearest helix's r (cos phi, sin phi), of the
        turns the guide's spectrum centres on. No parameters: a guide's phase is read, not learnt
        (learnt, with or without a KL, the decoder never came to use it)."""
        turns, _ = turns_of(guide_high)
        return self.helix.fit(guide_low, guide_high / self.high_scale, turns)

    def field(self, z: torch.Tensor, z_guide: torch.Tensor) -> Field:
        """(B, |z_curl|) curl latent and (B, Z) guide latent -> the curl feature field."""
        return self.decoder(z, z_guide)

    def helix_parameters(self, field: Field, roots: torch.Tensor, local: torch.Tensor
                         ) -> tuple[torch.Tensor, torch.Tensor]:
        """The field at (B, N, R) roots with (B, N, F) local features -> each strand's helix
        radius (metres) and turns, (B, N) each."""
        raw = self.helix_head(self.decoder.local_features(field, roots, local))
        return (smooth_relu(raw[..., 0]) * RADIUS_SCALE,
                smooth_relu(raw[..., 1] + TURNS_BIAS) * TURNS_SCALE)

    def curves(self, field: Field, roots: torch.Tensor, local: torch.Tensor,
               low: torch.Tensor | None = None, phase: torch.Tensor | None = None) -> torch.Tensor:
        """The field at (B, D, R) roots with (B, D, F) local features (and, for helix curls, the
        strands' (B, D, 16, 3) low curves in metres and (B, D, 2) unit phases) -> (B, D, 32, 3)
        coefficients in model units; each strand on its own."""
        if self.helix is None:
            return self.strand_decoder(self.decoder.local_features(field, roots, local))
        radius, turns = self.helix_parameters(field, roots, local)
        return self.helix(low, radius, turns, phase) * self.high_scale

    def decode(self, z: torch.Tensor, z_guide: torch.Tensor, roots: torch.Tensor,
               local: torch.Tensor, low: torch.Tensor | None = None,
               phase: torch.Tensor | None = None) -> torch.Tensor:
        """(B, |z_curl|) curl latent, (B, Z) guide latent, (B, D, R) roots, (B, D, F) local features
        (and the helix inputs of curves) -> (B, D, 32, 3) coefficients."""
        return self.curves(self.field(z, z_guide), roots, local, low, phase)
