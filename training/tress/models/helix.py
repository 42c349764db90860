"""Curls as elliptic helices around the low-pass path, turned into l~^H exactly.

A strand's curl is the offset

    o(t) = ramp(t) [(p0 cos a + p1 sin a) N(t) + (p2 cos a + p3 sin a) B(t)],   a = 2 pi n t,

t = i / 99, in a frame (N, B) normal to the low-pass path, n the turns along the strand, and
ramp a smoothstep from 0 at the root to 1 at `start` metres along the path: curls and waves
grow in from the root over a length that differs by style (a wave's few centimetres, a coil's
millimetres), and a ramp of the wrong length puts its edge's broad spectrum into every
coefficient (measured on groomed hair, the best fit of one fixed 4-point linear ramp against a
smoothstep of the hairstyle's own length: wavy 0.44 / 0.64 -> 0.34 / 0.56 x the error of
predicting zero, curly 0.27 -> 0.18). In
complex form c_N = p0 - i p1, c_B = p2 - i p3 and a phase shift phi multiplies both by e^(i phi).
The part w = (c_N + i c_B) / 2 winds one way (a round helix of radius |w|), m = (c_N - i c_B) / 2
the other; a planar wave has |w| = |m|. So a curl is its turns, its phase arg w and a shape that
no phase changes: |w| and m e^(-i arg w). The curl coefficients are linear in (p0..p3), taken
with the representation's own operator (tress.core.spectral.operators: strand -> l~^H), so a helix of
given turns nearest any coefficients is a 4 x 4 least-squares solve, and the phase nearest them
for a given shape a 2 x 2 one. Why this form: predicting the 96 coefficients directly, networks
here never got clearly below predicting zero (docs/model-card.md); with the helix the networks'
outputs are the few quantities that vary and the rest is geometry.

The frame: T the path's tangent; N the projection onto the plane normal to T of a reference R
along the scalp and across the strand where it leaves it: R = T(0) x n, n the scalp's outward
direction at the root (from the cranium centre, tress.head.sdf); B = T x N. So hair waves in its
sheet, side to side along the scalp, at a shape the same for every strand (measured on the
groomer's wavy hair: the circular concentration of the wave's direction in the frame is 0.84-0.93
here, 0.03-0.3 with a reference from the chord alone), which a network can learn. Where T(0)
runs along n, R falls back on chord x (the world axis least aligned with the chord). It has no
sequential transport, so it exports to ONNX as a handful of vector operations (measured against a
rotation-minimising frame: the same fit to 0.01 of the coefficient error).

Overtones: a wave of the groomer's slopes (up to 1.3) is no sine in the strand's own arc length,
which the resampled points follow: the arc bunches where the wave is steep, which puts its second
harmonic along the strand (T) and its third across it. So a curl adds, under the same ramp,

    sum over h = 2, 3 of (q_hc cos ha' + q_hs sin ha') along each of N, B and T,   a' = a + phi,

12 numbers a strand in the curl's own phase frame: a phase shift phi turns harmonic h by h phi,
and the numbers stay (Helix.overtone_weights). Measured on 6 unseen wavy hairstyles, each
strand's best fit at its own turns leaves 0.54 x the error of predicting zero with the helix
alone and 0.38 x with the overtones beside it.
"""
from __future__ import annotations

import math

import torch
import torch.nn.functional as F
from torch import nn

from tress.core.spectral import DEFAULT, operators
from tress.head.sdf import CANONICAL_HEAD

FALLBACK = 0.05  # weight of the chord-based reference beside T(0) x n (|T(0) x n| <= 1)
EPS = 1e-12
TINY = 1e-37  # keeps a fit of an all-zero shape finite (0 / TINY = 0)
HARMONICS = (2, 3)  # the overtones a curl adds to its turns
OVERTONES = 2 * 3 * len(HARMONICS)  # numbers a strand's overtones take: harmonic x (N, B, T) x (cos, sin)


# Sums along the last axis are written out, component by component: onnxruntime's ReduceSum
# orders its additions by the tensor's shape, so a strand's curl would change in the last bits
# with the number of strands in its chunk (and keep-out magnifies those bits).
def dot(a: torch.Tensor, b: torch.Tensor) -> torch.Tensor:
    """(..., C) . (..., C) -> (..., 1), added in component order."""
    terms = a * b
    total = terms[..., 0:1]
    for i in range(1, terms.shape[-1]):
        total = total + terms[..., i:i + 1]
    return total


def unit(v: torch.Tensor) -> torch.Tensor:
    return v / (torch.sqrt(dot(v, v)) + EPS)


# cos and sin by + - * / and floor only. onnxruntime's Cos and Sin run a vector path and a scalar
# one for an array's tail, so a strand's curl would depend, in the last bits, on how many strands
# share its chunk; basic arithmetic is the same in every lane.
_TAYLOR = 7  # terms of each series: on |a| <= pi / 4 the first left out is below 1e-9


def cos_sin_turns(u: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
    """cos(2 pi u), sin(2 pi u) of turns u, as tress.runtime.sampler.cos_sin_turns: quadrant, fold, Taylor."""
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


def inner(a: torch.Tensor, b: torch.Tensor) -> torch.Tensor:
    """The inner product of two (..., 32, 3) coefficient sets -> (...,); for the fits, which
    no exported graph runs."""
    return (a * b).sum((-1, -2))


class Helix(nn.Module):
    """The geometry of curls; no parameters. Low curves (..., 16, 3) in metres, coefficients
    (..., 32, 3) in dataset units."""

    def __init__(self) -> None:
        super().__init__()
        ops = operators(DEFAULT)
        points = DEFAULT.n_points
        # Transposed, so every product below has the strands' rows on the left and a fixed matrix
        # on the right: onnxruntime then rounds each strand alike whatever the number of strands.
        self.register_buffer("from_low_t", torch.tensor(ops.from_low.T, dtype=torch.float32), persistent=False)
        self.register_buffer("to_high_t", torch.tensor(ops.high.T, dtype=torch.float32), persistent=False)
        self.register_buffer("ones", torch.ones(points - 1, 1), persistent=False)
        self.register_buffer("crown", torch.tensor(CANONICAL_HEAD.crown_centre, dtype=torch.float32),
                             persistent=False)
        self.register_buffer("t", torch.arange(points, dtype=torch.float32) / (points - 1), persistent=False)

    def path(self, low: torch.Tensor) -> torch.Tensor:
        """(..., 16, 3) -> the (..., 100, 3) low-pass path."""
        return torch.matmul(low.transpose(-1, -2), self.from_low_t).transpose(-1, -2)

    def length(self, low: torch.Tensor) -> torch.Tensor:
        """(..., 16, 3) -> (...,) arc length of the low-pass path, metres (the steps summed by a
        product with a ones column: the strands' rows on the left, as everywhere here)."""
        path = self.path(low)
        step = path[..., 1:, :] - path[..., :-1, :]
        return torch.matmul(torch.sqrt(dot(step, step))[..., 0], self.ones)[..., 0]

    def frame(self, low: torch.Tensor, root: torch.Tensor
              ) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor]:
        """(..., 16, 3) low curves at (..., 3) roots (metres) -> N, B, T (..., 100, 3) of the
        low-pass path."""
        path = self.path(low)
        step = path[..., 1:, :] - path[..., :-1, :]
        tangent = unit(torch.cat([step, step[..., -1:, :]], -2))
        chord = path[..., -1, :] - path[..., 0, :]  # (..., 3)
        axis = F.one_hot(chord.abs().argmin(-1), 3).to(low.dtype)
        across = torch.cross(tangent[..., 0, :], unit(root - self.crown), dim=-1)
        reference = unit(across + FALLBACK * unit(torch.cross(chord, axis, dim=-1)))[..., None, :]
        normal = unit(reference - dot(reference, tangent) * tangent)
        return normal, torch.cross(tangent, normal, dim=-1), tangent

    def ramp(self, length: torch.Tensor, start: torch.Tensor) -> torch.Tensor:
        """(...,) path lengths and (...,) ramp lengths (metres) -> the (..., 100) ramp: a
        smoothstep reaching 1 at `start` metres of path."""
        x = torch.clamp(self.t * (length / start)[..., None], max=1.0)
        return x * x * (3.0 - 2.0 * x)

    def band(self, offset: torch.Tensor) -> torch.Tensor:
        """(..., 100, 3) offsets from the low-pass path -> their (..., 32, 3) curl coefficients."""
        return torch.matmul(offset.transpose(-1, -2), self.to_high_t).transpose(-1, -2)

    def basis(self, low: torch.Tensor, root: torch.Tensor, turns: torch.Tensor, ramp: torch.Tensor,
              frame: tuple[torch.Tensor, ...] | None = None) -> list[torch.Tensor]:
        """The curl coefficients (..., 32, 3) of the four unit offsets cos N, sin N, cos B, sin B
        at (...,) turns under the (..., 100) ramp (`frame`: the low curves' frame where already
        computed)."""
        normal, binormal = (self.frame(low, root) if frame is None else frame)[:2]
        cos, sin = cos_sin_turns(turns[..., None] * self.t)  # (..., 100): of 2 pi n t
        c, s = (cos * ramp)[..., None], (sin * ramp)[..., None]
        return [self.band(c * normal), self.band(s * normal), self.band(c * binormal), self.band(s * binormal)]

    def overtone_basis(self, frame: tuple[torch.Tensor, ...], turns: torch.Tensor, ramp: torch.Tensor
                       ) -> list[torch.Tensor]:
        """The OVERTONES unit offsets' (..., 32, 3) coefficients, in Helix.overtone_weights' order:
        harmonic, then N, B, T, then cos, sin."""
        cos, sin = cos_sin_turns(turns[..., None] * self.t)
        basis = []
        for c, s in harmonics(cos, sin):
            c, s = (c * ramp)[..., None], (s * ramp)[..., None]
            for direction in frame:
                basis += [self.band(c * direction), self.band(s * direction)]
        return basis

    @staticmethod
    def combine(basis: list[torch.Tensor], p: torch.Tensor) -> torch.Tensor:
        """The basis coefficients weighted by (..., K) p -> (..., 32, 3)."""
        return sum(b * p[..., i, None, None] for i, b in enumerate(basis))

    @staticmethod
    def weights(shape: torch.Tensor, phase: torch.Tensor) -> torch.Tensor:
        """(..., 3) shape (|w|, Re m', Im m') and (..., 2) unit phase (cos, sin) -> (..., 4) p."""
        cos, sin = phase[..., 0], phase[..., 1]
        w_re, w_im = shape[..., 0] * cos, shape[..., 0] * sin
        m_re = shape[..., 1] * cos - shape[..., 2] * sin
        m_im = shape[..., 1] * sin + shape[..., 2] * cos
        # c_N = w + m, c_B = -i (w - m); p = (Re c_N, -Im c_N, Re c_B, -Im c_B)
        return torch.stack([w_re + m_re, -(w_im + m_im), w_im - m_im, w_re - m_re], -1)

    @staticmethod
    def overtone_weights(overtones: torch.Tensor, phase: torch.Tensor) -> torch.Tensor:
        """(..., OVERTONES) overtones in the curl's phase frame and its (..., 2) unit phase ->
        the (..., OVERTONES) weights of overtone_basis: harmonic h turned by h phi (by
        (cos, -sin), the frame's numbers of given weights)."""
        turned = []
        for i, (cos, sin) in enumerate(harmonics(phase[..., 0:1], phase[..., 1:2])):
            own = overtones[..., 6 * i:6 * i + 6]
            c, s = own[..., 0::2], own[..., 1::2]  # (..., 3): along N, B, T
            turned.append(torch.stack([c * cos + s * sin, s * cos - c * sin], -1).flatten(-2))
        return torch.cat(turned, -1)

    def forward(self, low: torch.Tensor, root: torch.Tensor, turns: torch.Tensor, ramp: torch.Tensor,
                shape: torch.Tensor, overtones: torch.Tensor, phase: torch.Tensor) -> torch.Tensor:
        """Coefficients of the curls of (...,) turns and (..., 100) ramp, (..., 3) shape and
        (..., OVERTONES) overtones (metres) at (..., 2) phases. The offsets along N, B and T are
        summed first and taken to coefficients once: one product with the band's operator."""
        normal, binormal, tangent = self.frame(low, root)
        cos, sin = cos_sin_turns(turns[..., None] * self.t)  # (..., 100)
        p, q = self.weights(shape, phase), self.overtone_weights(overtones, phase)
        w = lambda x, i: x[..., i:i + 1]  # noqa: E731  (..., 1): one weight, along the path
        along = [w(p, 0) * cos + w(p, 1) * sin, w(p, 2) * cos + w(p, 3) * sin, 0.0]
        for i, (c, s) in enumerate(harmonics(cos, sin)):
            along = [a + w(q, 6 * i + 2 * d) * c + w(q, 6 * i + 2 * d + 1) * s for d, a in enumerate(along)]
        offset = along[0][..., None] * normal + along[1][..., None] * binormal + along[2][..., None] * tangent
        return self.band(ramp[..., None] * offset)

    def fit(self, low: torch.Tensor, root: torch.Tensor, high: torch.Tensor, turns: torch.Tensor,
            ramp: torch.Tensor) -> torch.Tensor:
        """The curl of `turns` and `ramp` nearest (..., 32, 3) coefficients, by least squares in
        the basis: (..., 4) p."""
        return least_squares(self.basis(low, root, turns, ramp), high)

    def residual(self, frame: tuple[torch.Tensor, ...], high: torch.Tensor,
                 turns: torch.Tensor, ramp: torch.Tensor) -> torch.Tensor:
        """For curves of `frame` (N, B: (..., 100, 3)) and (..., 32, 3) coefficients, (..., K)
        candidate turns under ramps broadcastable to (..., K, 100) -> (..., K) squared residual of
        each candidate's best fit."""
        k = turns.shape[-1]
        grow = lambda x: x.unsqueeze(-3).expand(*x.shape[:-2], k, *x.shape[-2:])  # noqa: E731
        basis = self.basis(None, None, turns, ramp.expand(*turns.shape, ramp.shape[-1]),
                           tuple(grow(f) for f in frame[:2]))
        high_k = grow(high)
        fitted = self.combine(basis, least_squares(basis, high_k))
        return ((fitted - high_k) ** 2).sum((-1, -2))

    def phase_fit(self, low: torch.Tensor, root: torch.Tensor, high: torch.Tensor, turns: torch.Tensor,
                  ramp: torch.Tensor, shape: torch.Tensor) -> torch.Tensor:
        """The (..., 2) phase, times an amplitude, that brings the curl of `turns`, `ramp` and
        `shape` nearest `high`: the coefficients are linear in a (cos phi, sin phi), a 2 x 2
        least-squares solve. Its direction is the strand's phase, its length how much larger
        than `shape` the strand curls."""
        basis = self.basis(low, root, turns, ramp)
        one = torch.zeros(*shape.shape[:-1], 2, dtype=shape.dtype, device=shape.device)
        h0 = self.combine(basis, self.weights(shape, one + torch.tensor([1.0, 0.0])))
        h1 = self.combine(basis, self.weights(shape, one + torch.tensor([0.0, 1.0])))
        a00, a01, a11 = inner(h0, h0), inner(h0, h1), inner(h1, h1)
        b0, b1 = inner(h0, high), inner(h1, high)
        # Regularised relative to the shape's own size: a straight strand's shape is tiny, and
        # an absolute floor would take its amplitude to 0 where the fit asks for more.
        det = a00 * a11 - a01 * a01 + 1e-9 * (a00 + a11) ** 2 + TINY
        return torch.stack([(a11 * b0 - a01 * b1) / det, (a00 * b1 - a01 * b0) / det], -1)


def harmonics(cos: torch.Tensor, sin: torch.Tensor) -> list[tuple[torch.Tensor, torch.Tensor]]:
    """cos a, sin a -> (cos ha, sin ha) for each h of HARMONICS, by the angle sum's products
    (+ - * only, as cos_sin_turns)."""
    out, c, s = [], cos, sin
    for h in range(2, max(HARMONICS) + 1):
        c, s = c * cos - s * sin, s * cos + c * sin
        if h in HARMONICS:
            out.append((c, s))
    return out


def least_squares(basis: list[torch.Tensor], target: torch.Tensor, ridge: float = 1e-9,
                  scale: torch.Tensor | None = None) -> torch.Tensor:
    """The (..., K) weights of K (..., 32, 3) basis coefficient sets nearest (..., 32, 3)
    `target`, each weight's square costing `ridge` x `scale` (...,) (default: the basis' own
    mean square); for the fits, which no exported graph runs."""
    a = torch.stack([b.flatten(-2) for b in basis], -2)  # (..., K, 96)
    gram = torch.matmul(a, a.transpose(-1, -2))
    rhs = torch.matmul(a, target.flatten(-2)[..., None])[..., 0]
    scale = gram.diagonal(dim1=-2, dim2=-1).mean(-1) if scale is None else scale
    ridge = ridge * scale[..., None, None]
    return torch.linalg.solve(gram + ridge * torch.eye(len(basis), dtype=gram.dtype, device=gram.device), rhs)


def canonical(p: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
    """(..., 4) p -> the phase-free shape (..., 3) = (|w|, Re m', Im m') and the (..., 2) phase
    e^(i arg w) (Helix.weights inverts it)."""
    w_re, w_im = (p[..., 0] + p[..., 3]) / 2, (p[..., 2] - p[..., 1]) / 2
    m_re, m_im = (p[..., 0] - p[..., 3]) / 2, -(p[..., 1] + p[..., 2]) / 2
    radius = torch.sqrt(w_re * w_re + w_im * w_im)
    cos, sin = w_re / (radius + EPS), w_im / (radius + EPS)
    shape = torch.stack([radius, m_re * cos + m_im * sin, m_im * cos - m_re * sin], -1)
    return shape, torch.stack([cos, sin], -1)
