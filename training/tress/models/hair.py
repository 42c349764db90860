"""HairModel: the guide VAE, densification and the curl VAE, trained together.

forward(batch) takes the loader's batch (tress.data.loader; metres and uv) and returns the loss
terms and the reconstructions; the pieces forward chains (encode, decode, guide_features,
curves, densify, ...) are the ones generation (tress.runtime.torch_generate) and evaluation reuse.

Units: the networks work in model units, numbers of order one: low curves x low_scale, curl
coefficients x high_scale, roots as R = (u, v, (xyz - root_centre) x root_scale). Inputs and
outputs of HairModel are in the dataset's units (metres, raw coefficients); losses are in model
units.

The curl model is conditioned on the guide latent, the dense local features and low curves with
gradients stopped: it models p(l~^H | low-frequency hairstyle) without pulling the low-frequency
model toward features that serve the curls (the paper trains the two as separate models). Its
targets are fitted on the true low curves and curls (tress.models.curl_vae).
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import NamedTuple

import torch
from torch import nn

from tress.models.config import CURL_LATENT, ModelConfig, get_config
from tress.models.curl_vae import AMPLITUDE_RANGE, TURNS_WEIGHT, CurlVAE, clump_phases
from tress.models.densify import Densifier, GuideBlend, nearest_guides
from tress.models.dual import Field
from tress.models.guide_vae import GuideVAE
from tress.models.helix import unit
from tress.models.layers import sample_grid
from tress.models.losses import (Losses, curve_losses, density_loss, face_loss, gaussian_nll,
                                 kl_divergence, weighted_total)


@dataclass
class Reconstruction:
    """What forward rebuilt, in dataset units (metres; raw curl coefficients)."""

    guide_low: torch.Tensor  # (B, G, 16, 3)
    dense_low: torch.Tensor  # (B, D, 16, 3)
    dense_high: torch.Tensor  # (B, D, 32, 3)
    density: torch.Tensor  # (B, 2, H, W) logits: guides, dense strands
    mu: torch.Tensor  # (B, Z) guide posterior
    logvar: torch.Tensor
    curl: torch.Tensor  # (B, 4) the hairstyle's curl g (its posterior: a fit)


class Dense(NamedTuple):
    """Densified strands: (B, Q, F) local features and (B, Q, 16, 3) curves in metres, and which
    guides made them: each query's K nearest guides (B, Q, K) and their (B, Q, K) weights,
    summing to 1 over K (what a groom's closest guides are taken from: tress.core.closest_guides)."""

    features: torch.Tensor
    low: torch.Tensor  # the model's curves: blended from the guides' and corrected
    blend: torch.Tensor  # blended only, as for guides that are exact (an artist's), which the
    #   correction, learned on reconstructed guides, would move (docs/model.md "Guide blend")
    near: torch.Tensor | None  # int64 guide indices, nearest first (None: the grid baseline,
    #   which has no densification)
    low_weights: torch.Tensor | None  # low's blend weights (without the blend: the densifier's message
    #   weights, the neighbours' shares of the feature its curve is decoded from)
    blend_weights: torch.Tensor | None  # blend's weights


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
        self.blend = GuideBlend(self.cfg.point_widths[0], self.cfg.local_features, self.cfg.low_points,
                                self.cfg.message_width, self.cfg.distance_eps
                                ) if self.cfg.guide_blend and self.densifier is not None else None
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

    def densify(self, field: Field, roots: torch.Tensor, guide_uv: torch.Tensor,
                guide_features: torch.Tensor, guide_low: torch.Tensor,
                exact_low: torch.Tensor | None = None) -> Dense:
        """(B, Q, R) query roots and the guides' (B, G, 2) uv, (B, G, F) local features and
        (B, G, 16, 3) curves in metres -> the queries' local features (grid feature at the
        query and the point feature densified from the guides) and curves. exact_low: other
        (B, G, 16, 3) curves the exact-guide blend takes (training: the true ones)."""
        features = sample_grid(field.grid, roots[..., :2])  # (B, Q, C)
        if self.densifier is None:  # no guide takes part
            low = self.curves(features)
            return Dense(features, low, low, None, None, None)
        c = self.guides.decoder.grid_features
        dist, near = nearest_guides(roots[..., :2], guide_uv, self.cfg.neighbours)
        if self.blend is None:  # the curve is decoded from the feature the weights made
            points, weights = self.densifier.features_and_weights(roots[..., :2], guide_uv,
                                                                  guide_features[..., c:], dist, near)
            features = torch.cat([features, points], -1)
            low = self.curves(features)
            return Dense(features, low, low, near, weights, weights)
        points = self.densifier(roots[..., :2], guide_uv, guide_features[..., c:], dist, near)
        features = torch.cat([features, points], -1)
        s = self.cfg.low_scale
        blended = self.blend(roots[..., :2], features, guide_uv, guide_features[..., c:],
                             guide_low * s, dist, near, None if exact_low is None else exact_low * s)
        return Dense(features, blended.low / s, blended.exact / s, near, blended.weights,
                     blended.exact_weights)

    def curves(self, features: torch.Tensor) -> torch.Tensor:
        """(B, N, F) local features -> (B, N, 16, 3) low curves in metres."""
        return self.guides.curves(features) / self.cfg.low_scale

    # -- the curl model
    def hairstyle_curl(self, dense_low: torch.Tensor, dense_root: torch.Tensor,
                       dense_high: torch.Tensor) -> torch.Tensor:
        """(B, D, 16, 3) low curves at (B, D, 3) roots and (B, D, 32, 3) coefficients (dataset
        units) -> the hairstyle's curl g (B, 4), its posterior."""
        return self.curls.hairstyle_curl(dense_low, dense_root, dense_high)

    def curl_of(self, z_curl: torch.Tensor, z: torch.Tensor) -> torch.Tensor:
        """(B, 4) z_curl and (B, Z) guide latent -> the hairstyle's curl g under p(g | z)."""
        return self.curls.curl_of(z_curl, z)

    def curl_curves(self, g: torch.Tensor, dense_root: torch.Tensor, dense_low: torch.Tensor,
                    dense_features: torch.Tensor, near: torch.Tensor, codes: torch.Tensor) -> torch.Tensor:
        """The prior's curls: (B, 4) curl g; each dense strand at (B, D, 3) metres with its
        (B, D, 16, 3) low curve and (B, D, F) features curls at the phase of its nearest guide's
        of the (B, G, 2) curl codes, `near` (B, D) indexing that guide (densify's first
        neighbour, Dense.near[..., 0]) -> (B, D, 32, 3) coefficients."""
        return self.curls.curves(g, dense_low, dense_root, dense_features, clump_phases(near, codes))

    @staticmethod
    def nearest(dense: Dense, dense_uv: torch.Tensor, guide_uv: torch.Tensor) -> torch.Tensor:
        """Each strand's nearest guide (B, D): densify's first neighbour, or found here for a
        model without densification (the grid baseline)."""
        return dense.near[..., 0] if dense.near is not None else nearest_guides(dense_uv, guide_uv, 1)[1][..., 0]

    # -- training
    def forward(self, batch: dict[str, torch.Tensor], curls: bool = True) -> Output:
        """Loss terms and reconstructions of a loader batch. Training mode samples the latents
        by reparameterisation; eval mode decodes the posterior means (deterministic).
        curls=False skips the curl model (most of a step's time: its targets are fits): its terms
        are 0, the reconstructed curls 0 and g 0, for training the low-frequency stages alone."""
        cfg = self.cfg
        guide_roots = self.roots(batch["guide_uv"], batch["guide_root"])
        dense_roots = self.roots(batch["dense_uv"], batch["dense_root"])

        mu, logvar = self.encode(batch)
        z = reparameterise(mu, logvar) if self.training else mu
        field, density = self.decode(z)
        guide_features = self.guide_features(field, guide_roots)
        guide_low = self.curves(guide_features)
        dense = self.densify(field, dense_roots, batch["guide_uv"], guide_features, guide_low,
                             batch["guide_low"])
        dense_features, dense_low, exact = dense.features, dense.low, dense.blend

        if curls:
            dense_high, curl_terms, g = self.curl_losses(batch, dense_low.detach(),
                                                         dense_features.detach(), z.detach())
        else:
            dense_high, g = torch.zeros_like(batch["dense_high"]), z.new_zeros(z.shape[0], CURL_LATENT)
            curl_terms = dict(curl_shape=z.new_zeros(()), curl_prior=z.new_zeros(()))

        s, t = cfg.low_scale, cfg.high_scale
        guide_curve, guide_derivative = curve_losses(guide_low * s, batch["guide_low"] * s)
        dense_curve, dense_derivative = curve_losses(dense_low * s, batch["dense_low"] * s)
        # Exact guides' blend, from the true guides (0 without a blend: nothing to train)
        exact_curve = (sum(curve_losses(exact * s, batch["dense_low"] * s)) if self.blend is not None
                       else dense_curve.new_zeros(()))
        terms = dict(
            guide_curve=guide_curve, guide_derivative=guide_derivative,
            guide_density=density_loss(density[:, 0], batch["guide_uv"]),
            guide_kl=kl_divergence(mu, logvar),
            dense_curve=dense_curve, dense_derivative=dense_derivative, dense_exact=exact_curve,
            dense_density=density_loss(density[:, 1], batch["dense_uv"]),
            guide_face=face_loss(batch["guide_root"], guide_low, batch["guide_low"], s),
            dense_face=face_loss(batch["dense_root"], dense_low, batch["dense_low"], s),
            **curl_terms,
        )
        losses = weighted_total(terms, kl_weight=cfg.kl_weight, curl_prior_weight=cfg.curl_prior_weight,
                                dense_weight=cfg.dense_weight, density_weight=cfg.density_weight,
                                face_weight=cfg.face_weight)
        recon = Reconstruction(guide_low, dense_low, dense_high, density, mu, logvar, g)
        return Output(losses, recon)

    def curl_losses(self, batch: dict[str, torch.Tensor], dense_low: torch.Tensor,
                    dense_features: torch.Tensor, z: torch.Tensor):
        """The curl terms, the reconstructed curls and the hairstyle's curl g. The networks read
        what generation gives them (the reconstructed low curves and features); g, the targets
        and each strand's posterior (its phase and turns factor) come from the true curves."""
        curls, true_low, true_high = self.curls, batch["dense_low"], batch["dense_high"]
        root = batch["dense_root"]
        with torch.no_grad():
            g = curls.hairstyle_curl(true_low, root, true_high)
            target_factor, target_shape, target_overtones = curls.targets(g, true_low, root, true_high)
            energy = (true_high * true_high).sum((-1, -2))
        factor, shape, overtones = curls.strand_curl(g, dense_low, root, dense_features)
        mu, logvar = curls.prior_of(z)
        with torch.no_grad():  # Table 5's reconstruction: the network's shape, the posterior's rest
            turns, ramp = curls.turns_and_ramp(g, true_low, target_factor)
            posterior = curls.helix.phase_fit(true_low, root, true_high, turns, ramp, shape)
            amplitude = torch.sqrt((posterior * posterior).sum(-1, keepdim=True))
            amplitude = amplitude.clamp(1 - AMPLITUDE_RANGE, 1 + AMPLITUDE_RANGE)
            dense_high = curls.helix(true_low, root, turns, ramp, shape * amplitude, overtones * amplitude,
                                     unit(posterior))
        # A straight strand's turns mean nothing: the factor's term is weighted by curl energy.
        weight = energy / (energy.mean() + 1e-12)
        terms = dict(curl_shape=((shape - target_shape).abs().mean()
                                 + (overtones - target_overtones).abs().mean()) * self.cfg.curl_scale
                     + TURNS_WEIGHT * (weight * (factor - target_factor).abs()).mean(),
                     curl_prior=gaussian_nll(g, mu, logvar))
        return dense_high, terms, g


def count_parameters(module: nn.Module) -> int:
    """Trainable parameters of a module."""
    return sum(p.numel() for p in module.parameters() if p.requires_grad)
