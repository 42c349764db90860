"""Training losses (appendix D, "Loss functions"), in model units.

Guides: MSE on the low-pass curve and on its derivative along the P points, the root-density term
and the KL of the guide latent. Densification, weighted 0.1: the same curve, derivative and density
terms for the dense strands. Beyond the paper, for both: points hung in front of the face where
the data's strand has none (face_loss). Curls (tress.models.curl_vae): L1 of each strand's helix shape
and overtones against those its true curl asks for (millimetres), and the negative log-likelihood of the
hairstyle's fitted curl under the prior the guide latent gives it.

The density term compares the softmax over the H x W cells of a density map with the normalised
histogram p of the true roots: the cross-entropy -sum p log q minus the histogram's own entropy,
i.e. KL(p || q). It has the cross-entropy's gradient, and is 0 for a perfect map, so the figure
reads as an error (the plain cross-entropy of a 512-root histogram never drops below ~6 nats).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, fields

import torch
import torch.nn.functional as F

from tress.head.sdf import FACE_BOX
from tress.models.layers import cell_index


def curve_losses(pred: torch.Tensor, true: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
    """(..., P, 3) curves -> (MSE, MSE of the derivative l(t + 1) - l(t)), means over elements."""
    derivative = lambda c: c[..., 1:, :] - c[..., :-1, :]  # noqa: E731
    return F.mse_loss(pred, true), F.mse_loss(derivative(pred), derivative(true))


def face_loss(root: torch.Tensor, pred: torch.Tensor, true: torch.Tensor, scale: float) -> torch.Tensor:
    """Hair over the face where the data has none: (B, N, 3) roots and (B, N, P, 3) root-centred
    predicted and true curves (metres) -> the mean over points of the squared sideways depth
    (model units) of predicted points inside FACE_BOX, counted only for strands whose true curve
    has no point there (a fringe's do, and keep theirs).

    Why: the curve MSE averages a parting's strands that go left and right into one that hangs
    straight down over the eyes; this pushes such a point out of the box through its nearer side,
    as the data's strands go, and is 0 for hair the data puts there."""
    lo, hi = (torch.tensor(c, dtype=pred.dtype) for c in FACE_BOX)
    world, target = root[..., None, :] + pred, root[..., None, :] + true
    clear = ~((target > lo) & (target < hi)).all(-1).any(-1, keepdim=True)  # (B, N, 1): off the face
    x = world[..., 0]
    depth = torch.minimum(x - lo[0], hi[0] - x).clamp(min=0)  # to the nearer side of the box
    in_front = ((world[..., 1:] > lo[1:]) & (world[..., 1:] < hi[1:])).all(-1)
    return ((depth * scale) ** 2 * (in_front & clear)).mean()


def root_histogram(uv: torch.Tensor, size: int) -> torch.Tensor:
    """(B, N, 2) roots -> (B, size * size) fraction of the roots in each cell (flat v * size + u)."""
    b, n, _ = uv.shape
    counts = uv.new_zeros(b, size * size).scatter_add_(1, cell_index(uv, size), uv.new_ones(b, n))
    return counts / n


def density_loss(logits: torch.Tensor, uv: torch.Tensor) -> torch.Tensor:
    """(B, H, W) density logits against the (B, N, 2) true roots: KL(histogram || softmax),
    mean over the batch."""
    log_q = F.log_softmax(logits.flatten(1), -1)  # (B, H W)
    p = root_histogram(uv, logits.shape[-1])
    return (torch.special.xlogy(p, p) - p * log_q).sum(-1).mean()


def kl_divergence(mu: torch.Tensor, logvar: torch.Tensor, free_bits: float = 0.0) -> torch.Tensor:
    """KL(N(mu, exp(logvar)) || N(0, I)) of (B, Z) posteriors: mean over B, summed over Z.

    free_bits: nats per dimension (batch mean) below which a dimension's KL is held at that
    floor, with no gradient ("free bits", Kingma et al. 2016): Adam scales even a tiny KL weight's
    gradient up to full steps, so without a floor a latent the decoder does not use yet is pushed
    back to the prior before it can be.
    """
    per_dim = (-0.5 * (1 + logvar - mu ** 2 - logvar.exp())).mean(0)  # (Z,)
    return per_dim.clamp(min=free_bits).sum() if free_bits else per_dim.sum()


def gaussian_nll(x: torch.Tensor, mu: torch.Tensor, logvar: torch.Tensor) -> torch.Tensor:
    """-log N(x; mu, exp(logvar)) of (B, Z) values: summed over Z, mean over B (nats)."""
    return (0.5 * (logvar + (x - mu) ** 2 * torch.exp(-logvar) + math.log(2 * math.pi))).sum(-1).mean()


@dataclass
class Losses:
    """Every term, unweighted, and the weighted total (all 0-d tensors)."""

    guide_curve: torch.Tensor
    guide_derivative: torch.Tensor
    guide_density: torch.Tensor
    guide_kl: torch.Tensor
    dense_curve: torch.Tensor
    dense_derivative: torch.Tensor
    dense_exact: torch.Tensor  # curve + derivative terms of the exact guides' blend
    dense_density: torch.Tensor
    guide_face: torch.Tensor  # face_loss of the guides
    dense_face: torch.Tensor  # ... and of the dense strands
    curl_shape: torch.Tensor
    curl_prior: torch.Tensor
    total: torch.Tensor

    def floats(self) -> dict[str, float]:
        """The terms as Python floats, for logs."""
        return {f.name: float(getattr(self, f.name).detach()) for f in fields(self)}


def weighted_total(terms: dict[str, torch.Tensor], *, kl_weight: float, curl_prior_weight: float,
                   dense_weight: float, density_weight: float, face_weight: float) -> Losses:
    """The terms above (all but `total`) -> Losses with the appendix-D weighting (and the face
    terms', which the paper has not)."""
    total = (terms["guide_curve"] + terms["guide_derivative"]
             + density_weight * terms["guide_density"] + kl_weight * terms["guide_kl"]
             + dense_weight * (terms["dense_curve"] + terms["dense_derivative"] + terms["dense_exact"]
                               + density_weight * terms["dense_density"])
             + face_weight * (terms["guide_face"] + dense_weight * terms["dense_face"])
             + terms["curl_shape"] + curl_prior_weight * terms["curl_prior"])
    return Losses(**terms, total=total)
