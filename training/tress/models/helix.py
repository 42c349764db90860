"""Curls as helices (ModelConfig.curl_helix): three numbers a strand, turned into l~^H exactly.

A curl is a helix around the strand's low-pass path: a radius r, a number of turns n over the
strand and a phase phi, each the strand's own. The curl decoder predicts r and n, the phase comes
from the strand's guide (tress.models.curl_vae.GuideCurls), and HelixCurl builds the offset

    o(t) = r ramp(t) (cos(phi + 2 pi n t) N(t) + sin(phi + 2 pi n t) B(t)),   t = i / 99,

in a frame (T, N, B) of the low-pass path, then takes its curl coefficients with the
representation's own linear operator (tress.spectral.operators: strand -> l~^H), so the output is
in the band and units every other stage reads. The coefficients are linear in r (cos phi, sin phi),
so the helix of given turns nearest any coefficients is a 2 x 2 least-squares solve (fit): that is
how a guide's phase is read from its curl, and the radius a strand's curl asks for. Why: predicting the 96 coefficients directly, a
decoder must find the phase, frequency and frame of every curl in coefficient space, where they
mix; measured here, neither the curl VAE nor a bare strand autoencoder through a few numbers got
clearly below predicting zero in hundreds of steps. With the helix the network's outputs are the
quantities that vary (radius, turns) and the rest is geometry.

The frame: T the path's tangent; N the projection onto the plane normal to T of a reference R
perpendicular to the strand's chord (root to tip), chosen per strand as chord x (the world axis
least aligned with the chord); B = T x N. It has no sequential transport, so it exports to ONNX
as a handful of vector operations, and it turns slowly wherever the path bends.
"""
from __future__ import annotations

import math

import torch
import torch.nn.functional as F
from torch import nn

from tress.spectral import DEFAULT, operators

RAMP_POINTS = 4.0  # the radius grows from 0 over the first points (a curl starts at the root)
EPS = 1e-12


def _unit(v: torch.Tensor) -> torch.Tensor:
    return v / (v.norm(dim=-1, keepdim=True) + EPS)


# cos and sin by + - * / and floor only. onnxruntime's Cos and Sin (and Softplus) run a vector
# path and a scalar one for an array's tail, so a strand's curl would depend, in the last bits, on
# how many strands share its chunk; basic arithmetic is the same in every lane.
_TAYLOR = 7  # terms of each series: on |a| <= pi / 4 the first left out is below 1e-9


def cos_sin_turns(u: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
    """cos(2 pi u), sin(2 pi u) of turns u, as tress.sampler.cos_sin_turns: quadrant, fold, Taylor."""
    x = (u - torch.floor(u)) * 4.0
    q = torch.floor(x)
    f = x - q
    swap = f > 0.5
    a = torch.where(swap, 1.0 - f, f) * (math.pi / 2)
    a2 = a * a
    sin_series, cos_series = torch.ones_like(a), torch.ones_like(a)
    for i in range(_TAYLOR - 1, 0, -1):  # Horner from the last term
        sin_series = 1.0 - a2 / ((2 * i) * (2 * i + 1)) * sin_series
        cos_series = 1.0 - a2 / ((2 * i - 1) * (2 * i)) * cos_series
    sin_a, cos_a = a * sin_series, cos_series
    cos_f, sin_f = torch.where(swap, sin_a, cos_a), torch.where(swap, cos_a, sin_a)
    cos = torch.where(q == 0, cos_f, torch.where(q == 1, -sin_f, torch.where(q == 2, -cos_f, sin_f)))
    sin = torch.where(q == 0, sin_f, torch.where(q == 1, cos_f, torch.where(q == 2, -sin_f, -cos_f)))
    return cos, sin


def smooth_relu(x: torch.Tensor) -> torch.Tensor:
    """(x + sqrt(x^2 + 1)) / 2: positive, ~x for large x, 1 / (4 |x|) for large negative x;
    Softplus's shape from + * / and sqrt (see cos_sin_turns for why not Softplus)."""
    return (x + torch.sqrt(x * x + 1.0)) * 0.5


class HelixCurl(nn.Module):
    """(low (..., 16, 3) metres, radius (...,) metres, turns (...,), phase (..., 2) unit vectors)
    -> (..., 32, 3) curl coefficients (dataset units). No parameters."""

    def __init__(self) -> None:
        super().__init__()
        ops = operators(DEFAULT)
        points = DEFAULT.n_points
        # Transposed, so every product below has the strands' rows on the left and a fixed matrix on
        # the right: onnxruntime then rounds each strand alike whatever the number of strands (with
        # the operator on the left, chunks of other sizes differed in the last bits).
        self.register_buffer("from_low_t", torch.tensor(ops.from_low.T, dtype=torch.float32), persistent=False)
        self.register_buffer("to_high_t", torch.tensor(ops.high.T, dtype=torch.float32), persistent=False)
        t = torch.arange(points, dtype=torch.float32) / (points - 1)
        self.register_buffer("t", t, persistent=False)
        self.register_buffer("ramp", (torch.arange(points, dtype=torch.float32) / RAMP_POINTS).clamp(max=1.0),
                             persistent=False)

    def frame(self, low: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        """(..., 16, 3) low curves -> N, B (..., 100, 3) of the low-pass path."""
        path = torch.matmul(low.transpose(-1, -2), self.from_low_t).transpose(-1, -2)  # (..., 100, 3)
        step = path[..., 1:, :] - path[..., :-1, :]
        tangent = _unit(torch.cat([step, step[..., -1:, :]], -2))
        chord = path[..., -1, :] - path[..., 0, :]  # (..., 3)
        axis = F.one_hot(chord.abs().argmin(-1), 3).to(low.dtype)
        reference = _unit(torch.cross(chord, axis, dim=-1))[..., None, :]  # (..., 1, 3)
        normal = _unit(reference - (reference * tangent).sum(-1, keepdim=True) * tangent)
        return normal, torch.cross(tangent, normal, dim=-1)

    def basis(self, low: torch.Tensor, turns: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        """The curl coefficients (..., 32, 3) of unit helices of phase 0 and pi / 2: a helix of
        radius r and phase phi is r (cos phi H0 + sin phi H1), linear in r (cos phi, sin phi)."""
        normal, binormal = self.frame(low)
        cos, sin = cos_sin_turns(turns[..., None] * self.t)  # (..., 100): of 2 pi n t
        c, s = (cos * self.ramp)[..., None], (sin * self.ramp)[..., None]
        band = lambda offset: torch.matmul(offset.transpose(-1, -2), self.to_high_t).transpose(-1, -2)  # noqa: E731
        return band(c * normal + s * binormal), band(c * binormal - s * normal)

    def forward(self, low: torch.Tensor, radius: torch.Tensor, turns: torch.Tensor,
                phase: torch.Tensor) -> torch.Tensor:
        h0, h1 = self.basis(low, turns)
        return radius[..., None, None] * (phase[..., 0:1, None] * h0 + phase[..., 1:2, None] * h1)

    def fit(self, low: torch.Tensor, high: torch.Tensor, turns: torch.Tensor) -> torch.Tensor:
        """The helix of `turns` nearest (..., 32, 3) coefficients, by least squares in the basis:
        (..., 2) = r (cos phi, sin phi). Its direction is the curl's phase, its length the
        radius in metres."""
        h0, h1 = self.basis(low, turns)
        dot = lambda a, b: (a * b).sum((-1, -2))  # noqa: E731
        a00, a01, a11 = dot(h0, h0), dot(h0, h1), dot(h1, h1)
        b0, b1 = dot(h0, high), dot(h1, high)
        det = a00 * a11 - a01 * a01 + EPS
        return torch.stack([(a11 * b0 - a01 * b1) / det, (a00 * b1 - a01 * b0) / det], -1)


def turns_of(high: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
    """(..., 32, 3) curl coefficients -> the helix turns their spectrum centres on (a curl of n
    turns peaks near derivative-DCT index 2 n) and their energy (..., ) as a weight."""
    energy = (high ** 2).sum(-1)  # (..., 32)
    index = torch.arange(DEFAULT.low_cut, DEFAULT.high_cut, dtype=high.dtype, device=high.device)
    total = energy.sum(-1)
    return (energy * index).sum(-1) / (total + EPS) / 2, total


def helix_loss(helix: HelixCurl, low: torch.Tensor, high: torch.Tensor, radius: torch.Tensor,
               turns: torch.Tensor, turns_weight: float) -> torch.Tensor:
    """The predicted (B, N) radius (metres) and turns of each strand against the helix nearest its
    true (B, N, 32, 3) coefficients on its true (B, N, 16, 3) low curve (turns_of, then
    HelixCurl.fit): L1 of the radius in millimetres plus turns_weight x L1 of the turns, the
    turns weighted by each strand's curl energy over the batch's mean (a straight strand's turns
    mean nothing; its radius, 0, does). The coefficient L1 is periodic in the turns and blind to
    the radius where the phase is off; these targets are neither."""
    target_turns, energy = turns_of(high)
    target_radius = helix.fit(low, high, target_turns).norm(dim=-1)
    weight = energy / (energy.mean() + EPS)
    return ((radius - target_radius).abs() * 1e3
            + turns_weight * weight * (turns - target_turns).abs()).mean()
