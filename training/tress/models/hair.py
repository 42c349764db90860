"""HairModel: the guide VAE, densification and the curl VAE, trained together.

forward(batch) takes the loader's batch (tress.data.loader; metres and uv) and returns the loss
terms and the reconstructions; the pieces forward chains (encode, decode, guide_features,
dense_features, curves, ...) are the ones generation (tress.models.sample) and evaluation reuse.

Units: the networks work in model units, numbers of order one: low curves x low_scale, curl
coefficients x high_scale, roots as R = (u, v, (xyz - root_centre) x root_scale). Inputs and
outputs of HairModel are in the dataset's units (metres, raw coefficients); losses are in model
units.

The curl VAE is conditioned on the guide latent and the dense local features with gradients
stopped: it models p(l~^H | low-frequency hairstyle) without pulling the low-frequency model
toward features that serve the curls (the paper trains the two as separate models).
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import NamedTuple

import torch
from torch import nn

from tress.models.config import ModelConfig, get_config
from tress.models.curl_vae import CurlVAE
from tress.models.densify import Densifier
from tress.models.dual import Field
from tress.models.guide_vae import GuideVAE
from tress.models.layers import sample_grid
from tress.models.losses import Losses, curve_losses, density_loss, kl_divergence, weighted_total


@dataclass
class Reconstruction:
    """What forward rebuilt, in dataset units (metres; raw curl coefficients)."""

    guide_low: torch.Tensor  # (B, G, 16, 3)
    dense_low: torch.Tensor  # (B, D, 16, 3)
    dense_high: torch.Tensor  # (B, D, 32, 3)
    density: torch.Tensor  # (B, 2, H, W) logits: guides, dense strands
    mu: torch.Tensor  # (B, Z) guide posterior
    logvar: torch.Tensor
    curl_mu: torch.Tensor  # (B, Z_c) curl posterior
    curl_logvar: torch.Tensor


class Output(NamedTuple):
    losses: Losses
    recon: Reconstruction


def reparameterise(mu: torch.Tensor, logvar: torch.Tensor) -> torch.Tensor:
    return mu + torch.randn_like(mu) * (0.5 * logvar).exp()


class HairModel(nn.Module):
    def __init__(self, cfg: ModelConfig | str = "small") -> None:
        super().__init__()
        self.cfg = get_config(cfg) if isinstance(cfg, str) else cfg
        self.guides = GuideVAE(self.cfg)
        # The grid baseline has no point features to pass along: its dense strands are decoded
        # from the grid feature at their roots alone.
        self.densifier = Densifier(self.cfg.point_widths[0], self.cfg.message_width,
                                   self.cfg.neighbours, self.cfg.distance_eps,
                                   self.cfg.neighbour_attention) if self.cfg.point_widths else None
        self.curls = CurlVAE(self.cfg)
        self.register_buffer("root_centre", torch.tensor(self.cfg.root_centre), persistent=False)

    # -- units
    def roots(self, uv: torch.Tensor, root: torch.Tensor) -> torch.Tensor:
        """(B, N, 2) uv and (B, N, 3) metres -> (B, N, R) root features."""
        return torch.cat([uv, (root - self.root_centre) * self.cfg.root_scale], -1)

    # -- the low-frequency model
    def encode(self, batch: dict[str, torch.Tensor]) -> tuple[torch.Tensor, torch.Tensor]:
        """The batch's guides and dense strands -> guide posterior mu, logvar (B, Z)."""
        s = self.cfg.low_scale
        return self.guides.encode(self.roots(batch["guide_uv"], batch["guide_root"]),
                                  batch["guide_low"] * s, batch["dense_uv"], batch["dense_low"] * s)

    def decode(self, z: torch.Tensor) -> tuple[Field, torch.Tensor]:
        """(B, Z) -> the feature field and (B, 2, H, W) root-density logits."""
        return self.guides.decode(z)

    def guide_features(self, field: Field, roots: torch.Tensor) -> torch.Tensor:
        """(B, G, R) guide roots -> (B, G, F) local features."""
        return self.guides.local_features(field, roots)

    def dense_features(self, field: Field, roots: torch.Tensor, guide_uv: torch.Tensor,
                       guide_features: torch.Tensor) -> torch.Tensor:
        """(B, Q, R) query roots, the guides' (B, G, 2) uv and (B, G, F) local features ->
        (B, Q, F): grid feature at the query and the point feature densified from the guides."""
        grid_features = sample_grid(field.grid, roots[..., :2])  # (B, Q, C)
        if self.densifier is None:
            return grid_features
        c = self.guides.decoder.grid_features
        points = self.densifier(roots[..., :2], guide_uv, guide_features[..., c:])
        return torch.cat([grid_features, points], -1)

    def curves(self, features: torch.Tensor) -> torch.Tensor:
        """(B, N, F) local features -> (B, N, 16, 3) low curves in metres."""
        return self.guides.curves(features) / self.cfg.low_scale

    # -- the curl model
    def curl_encode(self, high: torch.Tensor, roots: torch.Tensor, dense_features: torch.Tensor,
                    z: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        """(B, D, 32, 3) coefficients (dataset units) -> curl posterior mu, logvar (B, Z_c)."""
        return self.curls.encode(high * self.cfg.high_scale, roots, dense_features, z)

    def curl_field(self, z_curl: torch.Tensor, z: torch.Tensor) -> Field:
        """(B, Z_c) curl latent and (B, Z) guide latent -> the curl feature field."""
        return self.curls.field(z_curl, z)

    def curl_curves(self, field: Field, roots: torch.Tensor, dense_features: torch.Tensor) -> torch.Tensor:
        """The curl field at (B, D, R) roots with their (B, D, F) dense features -> (B, D, 32, 3)
        curl coefficients in dataset units."""
        return self.curls.curves(field, roots, dense_features) / self.cfg.high_scale

    def curl_decode(self, z_curl: torch.Tensor, z: torch.Tensor, roots: torch.Tensor,
                    dense_features: torch.Tensor) -> torch.Tensor:
        """-> (B, D, 32, 3) curl coefficients in dataset units."""
        return self.curl_curves(self.curl_field(z_curl, z), roots, dense_features)

    # -- training
    def forward(self, batch: dict[str, torch.Tensor]) -> Output:
        """Loss terms and reconstructions of a loader batch. Training mode samples the latents
        by reparameterisation; eval mode decodes the posterior means (deterministic)."""
        cfg = self.cfg
        guide_roots = self.roots(batch["guide_uv"], batch["guide_root"])
        dense_roots = self.roots(batch["dense_uv"], batch["dense_root"])

        mu, logvar = self.encode(batch)
        z = reparameterise(mu, logvar) if self.training else mu
        field, density = self.decode(z)
        guide_features = self.guide_features(field, guide_roots)
        dense_features = self.dense_features(field, dense_roots, batch["guide_uv"], guide_features)
        guide_low, dense_low = self.curves(guide_features), self.curves(dense_features)

        condition, z_condition = dense_features.detach(), z.detach()  # see the module docstring
        curl_mu, curl_logvar = self.curl_encode(batch["dense_high"], dense_roots, condition, z_condition)
        z_curl = reparameterise(curl_mu, curl_logvar) if self.training else curl_mu
        dense_high = self.curl_decode(z_curl, z_condition, dense_roots, condition)

        s, t = cfg.low_scale, cfg.high_scale
        guide_curve, guide_derivative = curve_losses(guide_low * s, batch["guide_low"] * s)
        dense_curve, dense_derivative = curve_losses(dense_low * s, batch["dense_low"] * s)
        terms = dict(
            guide_curve=guide_curve, guide_derivative=guide_derivative,
            guide_density=density_loss(density[:, 0], batch["guide_uv"]),
            guide_kl=kl_divergence(mu, logvar),
            dense_curve=dense_curve, dense_derivative=dense_derivative,
            dense_density=density_loss(density[:, 1], batch["dense_uv"]),
            curl_l1=(dense_high * t - batch["dense_high"] * t).abs().mean(),
            curl_kl=kl_divergence(curl_mu, curl_logvar, cfg.curl_free_bits),
        )
        losses = weighted_total(terms, kl_weight=cfg.kl_weight, curl_kl_weight=cfg.curl_kl_weight,
                                dense_weight=cfg.dense_weight, density_weight=cfg.density_weight)
        recon = Reconstruction(guide_low, dense_low, dense_high, density, mu, logvar,
                               curl_mu, curl_logvar)
        return Output(losses, recon)


def count_parameters(module: nn.Module) -> int:
    """Trainable parameters of a module."""
    return sum(p.numel() for p in module.parameters() if p.requires_grad)
