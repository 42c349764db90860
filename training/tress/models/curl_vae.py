"""The curl VAE (paper section 3.3): high-frequency coefficients l~^H of the dense strands.

The guide VAE's dual-branch architecture on the (32, 3) curl coefficients, coded by the 1D codec
with one more resolution block, and conditioned twice: on the guide latent z (concatenated before
mu / log-variance in the encoder, and to the curl latent in the decoder) and on each dense
strand's local feature from the low-frequency model (its densification feature: concatenated to
the curl code in the PointNet branch and to the point decoder's input). So several curl details
can be drawn for one low-frequency hairstyle.

With ModelConfig.curl_guide_code each guide also carries a small curl code of its own
(GuideCodes), and every dense strand reads its nearest guide's: a curl's phase is shared by a
clump and drawn anew for the next one, detail no global vector can hold for hundreds of clumps
(with only the global latent, or a 16 x 16 spatial one beside it, the curl VAE learnt to predict
~zero curl).
"""
from __future__ import annotations

import torch
from torch import nn

from tress.models.config import ModelConfig
from tress.models.dual import DualDecoder, DualEncoder, Field
from tress.models.layers import MLP
from tress.models.strand import StrandDecoder, StrandEncoder


class GuideCodes(nn.Module):
    """A small curl code per guide (ModelConfig.curl_guide_code): the phase of a clump's curls.

    Posterior q(c_g | guide): an MLP of the guide's own curl code (the strand encoder on its
    coefficients; a guide is a k-medoids medoid, a member of its clump) and its local feature
    from the low-frequency model -> mean and log-variance per guide. Prior: N(0, I) per guide.
    A dense strand reads the code of its nearest guide in uv, so the strands of a clump share
    one and the decoder cannot predict their curls without it (docs/model.md, "Curl codes").
    """

    def __init__(self, code: int, local: int, size: int, width: int) -> None:
        super().__init__()
        self.size = size
        self.posterior = MLP([code + local, width, 2 * size])

    def encode(self, guide_codes: torch.Tensor, guide_local: torch.Tensor
               ) -> tuple[torch.Tensor, torch.Tensor]:
        """(B, G, code) strand codes and (B, G, F) local features -> mu, logvar (B, G, size)."""
        mu, logvar = self.posterior(torch.cat([guide_codes, guide_local], -1)).chunk(2, -1)
        return mu, logvar

    @staticmethod
    def read(codes: torch.Tensor, guide_uv: torch.Tensor, dense_uv: torch.Tensor) -> torch.Tensor:
        """(B, G, size) guide codes -> (B, N, size): each strand its nearest guide's (uv)."""
        diff = dense_uv[:, :, None, :] - guide_uv[:, None, :, :]  # (B, N, G, 2)
        nearest = (diff * diff).sum(-1).argmin(-1)  # (B, N)
        return torch.gather(codes, 1, nearest[..., None].expand(-1, -1, codes.shape[-1]))


class CurlVAE(nn.Module):
    def __init__(self, cfg: ModelConfig) -> None:
        super().__init__()
        local = cfg.local_features
        self.strand_encoder = StrandEncoder(cfg.high_coeffs, cfg.curl_channels, cfg.curl_code)
        self.encoder = DualEncoder(cfg.curl_code, cfg.curl_grid, cfg.curl_conv_widths,
                                   cfg.curl_code + local, cfg.curl_point_widths, cfg.curl_latent,
                                   condition=cfg.latent)
        codes = cfg.curl_guide_code
        self.decoder = DualDecoder(cfg.curl_latent, cfg.curl_conv_widths, cfg.curl_point_widths,
                                   condition=cfg.latent, point_condition=local + codes)
        self.strand_decoder = StrandDecoder(cfg.high_coeffs, cfg.curl_channels, cfg.curl_code,
                                            self.decoder.features)
        self.codes = GuideCodes(cfg.curl_code, local, codes, cfg.message_width) if codes else None

    def encode(self, high: torch.Tensor, roots: torch.Tensor, local: torch.Tensor,
               z_guide: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        """(B, D, 32, 3) coefficients at (B, D, R) roots with (B, D, F) local features and the
        (B, Z) guide latent -> mu, logvar (B, |z_curl|)."""
        codes = self.strand_encoder(high)  # (B, D, code)
        return self.encoder(codes, roots[..., :2], torch.cat([codes, local], -1), roots, z_guide)

    def encode_codes(self, guide_high: torch.Tensor, guide_local: torch.Tensor
                     ) -> tuple[torch.Tensor, torch.Tensor]:
        """(B, G, 32, 3) guide coefficients, (B, G, F) guide local features -> the guide curl
        codes' mu, logvar (B, G, curl_guide_code)."""
        return self.codes.encode(self.strand_encoder(guide_high), guide_local)

    def field(self, z: torch.Tensor, z_guide: torch.Tensor) -> Field:
        """(B, |z_curl|) curl latent and (B, Z) guide latent -> the curl feature field."""
        return self.decoder(z, z_guide)

    def curves(self, field: Field, roots: torch.Tensor, local: torch.Tensor,
               codes: torch.Tensor | None = None, guide_uv: torch.Tensor | None = None) -> torch.Tensor:
        """The field at (B, D, R) roots with (B, D, F) local features (and, with guide codes, the
        (B, G, size) codes at (B, G, 2) guide uv) -> (B, D, 32, 3) coefficients; each strand on
        its own."""
        if self.codes is not None:
            local = torch.cat([local, self.codes.read(codes, guide_uv, roots[..., :2])], -1)
        return self.strand_decoder(self.decoder.local_features(field, roots, local))

    def decode(self, z: torch.Tensor, z_guide: torch.Tensor, roots: torch.Tensor,
               local: torch.Tensor, codes: torch.Tensor | None = None,
               guide_uv: torch.Tensor | None = None) -> torch.Tensor:
        """(B, |z_curl|) curl latent, (B, Z) guide latent, (B, D, R) roots, (B, D, F) local features
        (and the guide codes) -> (B, D, 32, 3) coefficients."""
        return self.curves(self.field(z, z_guide), roots, local, codes, guide_uv)
