"""The curl model (paper section 3.3): the high-frequency coefficients l~^H of the dense strands,
as helices (tress.models.helix) around the low-pass hair, with a two-level latent.

- A hairstyle's curl g = (log pitch, log radius, flatness, log start): pitch in turns per metre
  of low-pass path (a strand of length L makes pitch x L turns, so one number sets every
  strand's turns), radius in millimetres (the median round-helix radius of its most curled
  strands), flatness the median counter-winding part over that radius (0 for ringlets, 1 for
  planar waves: a wave and a curl of one pitch and radius are told apart by it alone), start
  the millimetres of path over which the curls grow in from the root. Its prior is
  conditioned on the low-frequency model: p(g | z) = N(mu(z), sigma(z)^2), an MLP of the guide
  latent, and z_curl is g standardised, g = mu + sigma z_curl with z_curl ~ N(0, I). Its
  posterior is a fit, not a network: the pitch and start whose helices best fit the
  hairstyle's curls (least squares over grids of both), and their radius.
- A strand's curl phase: the per-strand latent. The prior shares a phase by clump: each guide
  draws one (a unit vector from two normals) and each dense strand takes its nearest guide's, as
  the groomer coils a clump together. The posterior of a strand is the phase and amplitude
  nearest its own curl (a 2 x 2 least-squares solve, Helix.phase_fit: its direction the phase,
  its length how much more than the decoder's shape the strand curls, held within 1 +-
  AMPLITUDE_RANGE, as a straight strand's noise asks for any amplitude). The prior's amplitude is 1,
  the decoder's shape itself: the data's strands of one clump differ in amplitude (the groomer's
  +-20 %), which no condition tells, and generation leaves that spread out.
- The decoder: an MLP of the strand's local feature from the low-frequency model, its root, its
  low curve and g gives the phase-free shape (round radius and the counter-winding part: a
  planar wave has both), the overtones (harmonics 2 and 3 of its turns along N, B and T, in the
  same phase frame) and a factor on its turns; Helix turns them and the phase into l~^H.

Why not the paper's dual-branch VAE on the coefficients: measured here, it and every network
that had to find a curl's phase, frequency and frame in coefficient space learnt to predict
~zero curl (docs/model-card.md, "Curls"). Here the networks regress quantities that do not depend
on the random phase (the pitch and the shape), so a pointwise loss has nothing to average away.
"""
from __future__ import annotations

import math

import torch
from torch import nn

from tress.models.config import CURL_LATENT, ModelConfig
from tress.models.helix import OVERTONES, Helix, canonical, inner, least_squares, smooth_relu, unit
from tress.models.densify import gather
from tress.models.layers import MLP

PITCH_RANGE = (4.0, 250.0)  # turns per metre a hairstyle's fit tries (a wave ~10, coils ~150)
PITCH_STEPS = 32  # log-spaced pitches of the coarse fit; a finer pass then refines the best
REFINE = ((0.9, 1.1, 11), (0.98, 1.02, 9))  # finer passes: factors of the best so far, and how
#   many (to 0.5 %: a strand of 20 turns then ends within 0.1 turn of its phase)
CURL_CODE = 2  # numbers a guide's curl code has: a phase, from two normals
TURNS_RANGE = 0.15  # a strand's turns within +-15 % of its pitch times its length (tight coils
#   wind more per metre of low-pass path than loose ones, and cut strands differ)
AMPLITUDE_RANGE = 0.2  # a strand's posterior amplitude within 1 +- this of the decoder's shape
#   (the groomer draws each strand's amplitude in 1 +- 0.2)
TURNS_SEARCH = ((1 - TURNS_RANGE, 1 + TURNS_RANGE, 13), (0.975, 1.025, 5))  # the targets' grid
TURNS_WEIGHT = 10.0  # L1 weight of the turns factor against the shape's millimetres: 1 % ~ 0.1 mm
MIN_RADIUS_MM = 0.01  # a straight hairstyle's radius is floored here before the log
MIN_TURNS = 1.0  # a fit of fewer turns along the median strand is a bend, not a curl: the
#   hairstyle counts as straight (short hair's stray strands fitted radii of millimetres)
MAX_FLATNESS = 1.5  # |counter-winding| / |winding|: 0 a round helix, 1 a planar wave
START_MM = (1.0, 64.0, 13)  # starts (mm of low-pass path) a hairstyle's fit tries, log-spaced: a
#   coil's few millimetres of arc are 1-4 mm of its path, a wave's 3-6 cm nearly its own
OVERTONE_RIDGE = 1e-3  # the targets' ridge, x the bases' mean square (tress.models.helix.least_squares)
FIRST_START_MM = 16.0  # the start the coarse pitch search assumes, before the start's own search


class CurlVAE(nn.Module):
    def __init__(self, cfg: ModelConfig) -> None:
        super().__init__()
        self.cfg = cfg
        self.helix = Helix()
        width = cfg.curl_width
        self.prior = MLP([cfg.latent, width, width, 2 * CURL_LATENT])
        self.shape = MLP([cfg.local_features + 3 + 3 * cfg.low_points + CURL_LATENT, width, width,
                          4 + OVERTONES])
        self.register_buffer("root_centre", torch.tensor(cfg.root_centre), persistent=False)

    # -- the hairstyle's curl
    def prior_of(self, z: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        """(B, Z) guide latent -> mean and log-variance (B, 4) of p(g | z)."""
        mu, logvar = self.prior(z).chunk(2, -1)
        return mu, logvar

    def hairstyle_curl(self, low: torch.Tensor, root: torch.Tensor, high: torch.Tensor) -> torch.Tensor:
        """The posterior: (B, D, 16, 3) low curves at (B, D, 3) roots (metres) and (B, D, 32, 3)
        coefficients -> g (B, 4), fitted on the curl_fit_strands most curled strands."""
        energy = (high * high).sum((-1, -2))  # (B, D)
        keep = energy.topk(min(self.cfg.curl_fit_strands, energy.shape[1]), -1).indices
        pick = lambda x: x.gather(1, keep[..., None, None].expand(-1, -1, *x.shape[2:]))  # noqa: E731
        low, high = pick(low), pick(high)
        root = root.gather(1, keep[..., None].expand(-1, -1, 3))
        length = self.helix.length(low)  # (B, S)
        frame = self.helix.frame(low, root)
        coarse = torch.logspace(math.log10(PITCH_RANGE[0]), math.log10(PITCH_RANGE[1]), PITCH_STEPS)
        ramp = self.helix.ramp(length, torch.full_like(length, FIRST_START_MM / 1000))
        pitch = self._best_pitch(frame, high, length, ramp, coarse[None].expand(len(low), -1))
        pitch = self._refined_pitch(frame, high, length, ramp, pitch)
        # The start at that pitch, then the pitch again under the start's ramp
        start = self._best_start(frame, high, length, pitch)
        ramp = self.helix.ramp(length, start[:, None].expand_as(length))
        pitch = self._refined_pitch(frame, high, length, ramp, pitch)
        shape = canonical(self.helix.fit(low, root, high, pitch[:, None] * length, ramp))[0]
        radius = shape[..., 0].median(-1).values
        flatness = (shape[..., 1:].norm(dim=-1).median(-1).values / (radius + 1e-9)).clamp(max=MAX_FLATNESS)
        radius_mm = (radius * self.cfg.curl_scale).clamp(min=MIN_RADIUS_MM)
        bend = pitch * length.median(-1).values < MIN_TURNS
        radius_mm = torch.where(bend, torch.full_like(radius_mm, MIN_RADIUS_MM), radius_mm)
        return torch.stack([pitch.log(), radius_mm.log(), flatness, (start * 1000).log()], -1)

    def _best_pitch(self, frame, high, length, ramp, pitches: torch.Tensor) -> torch.Tensor:
        """Of (B, K) candidate pitches, the one whose helices under the (B, S, 100) ramps leave
        the least squared residual over the (B, S) strands -> (B,)."""
        turns = length[..., None] * pitches[:, None]  # (B, S, K)
        residual = self.helix.residual(frame, high, turns, ramp[..., None, :]).sum(1)  # (B, K)
        return pitches.gather(1, residual.argmin(-1, keepdim=True))[:, 0]

    def _refined_pitch(self, frame, high, length, ramp, pitch: torch.Tensor) -> torch.Tensor:
        """The (B,) pitch narrowed by the REFINE passes of candidate factors around it."""
        for factors in REFINE:
            pitch = self._best_pitch(frame, high, length, ramp, pitch[:, None] * torch.linspace(*factors))
        return pitch

    def _best_start(self, frame, high, length, pitch: torch.Tensor) -> torch.Tensor:
        """Of the START_MM grid, the start (metres, (B,)) whose helices at the (B,) pitch leave
        the least squared residual over the (B, S) strands."""
        starts = torch.logspace(math.log10(START_MM[0]), math.log10(START_MM[1]), START_MM[2]) / 1000
        turns = (length * pitch[:, None])[..., None].expand(-1, -1, len(starts))  # (B, S, K)
        ramp = self.helix.ramp(length[..., None], starts.expand(*turns.shape))  # (B, S, K, 100)
        residual = self.helix.residual(frame, high, turns, ramp).sum(1)  # (B, K)
        return starts[residual.argmin(-1)]

    def standardise(self, g: torch.Tensor, z: torch.Tensor) -> torch.Tensor:
        """g -> z_curl under the prior of z."""
        mu, logvar = self.prior_of(z)
        return (g - mu) * torch.exp(-0.5 * logvar)

    def curl_of(self, z_curl: torch.Tensor, z: torch.Tensor) -> torch.Tensor:
        """(B, 4) z_curl ~ N(0, I) and (B, Z) guide latent -> g = mu + sigma z_curl."""
        mu, logvar = self.prior_of(z)
        return mu + torch.exp(0.5 * logvar) * z_curl

    # -- the strands
    def turns_and_ramp(self, g: torch.Tensor, low: torch.Tensor, factor: torch.Tensor | None = None
                       ) -> tuple[torch.Tensor, torch.Tensor]:
        """(B, 4) g and (B, N, 16, 3) low curves -> the (B, N) turns, the pitch times each path's
        length (times a strand's (B, N) factor where given), and the (B, N, 100) ramp of the
        hairstyle's start; both from one length a path."""
        length = self.helix.length(low)
        turns = torch.exp(g[:, :1]) * length
        ramp = self.helix.ramp(length, (torch.exp(g[:, 3:4]) * 0.001).expand_as(length))
        return (turns if factor is None else turns * factor), ramp

    def strand_curl(self, g: torch.Tensor, low: torch.Tensor, root: torch.Tensor,
                    local: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor]:
        """(B, 4) g, (B, N, 16, 3) low curves and (B, N, 3) roots (metres), (B, N, F)
        local features -> the (B, N) turns factor in 1 +- TURNS_RANGE, the (B, N, 3)
        phase-free shape in metres (round radius >= 0, the counter-winding part) and the
        (B, N, OVERTONES) overtones in metres, in the same phase frame. The roots
        tell the network where on the head a strand grows, which a planar wave's direction in
        the strand's frame depends on."""
        c = self.cfg
        inputs = torch.cat([local, (root - self.root_centre) * c.root_scale, low.flatten(-2) * c.low_scale,
                            g[:, None].expand(-1, low.shape[1], -1)], -1)
        out = self.shape(inputs)
        x = out[..., 3]
        factor = 1.0 + TURNS_RANGE * x / torch.sqrt(x * x + 1.0)  # softsign by + * / sqrt
        # The counter-winding part starts as the hairstyle's flatness along N, where the frame
        # puts a wave (in the hair's sheet), and the network corrects it: a wave is then flat
        # from the first step, where a free output learnt it slowly or not at all (0.1 of the
        # target at step 400).
        radius = smooth_relu(out[..., :1])
        counter = g[:, None, 2:3] * radius * torch.cat([1.0 + out[..., 1:2], out[..., 2:3]], -1)
        return factor, torch.cat([radius, counter], -1) / c.curl_scale, out[..., 4:] / c.curl_scale

    def curves(self, g: torch.Tensor, low: torch.Tensor, root: torch.Tensor, local: torch.Tensor,
               phase: torch.Tensor) -> torch.Tensor:
        """-> (B, N, 32, 3) coefficients at (B, N, 2) unit phases."""
        factor, shape, overtones = self.strand_curl(g, low, root, local)
        return self.helix(low, root, *self.turns_and_ramp(g, low, factor), shape, overtones, phase)

    def targets(self, g: torch.Tensor, low: torch.Tensor, root: torch.Tensor, high: torch.Tensor
                ) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor]:
        """What each strand's curl asks for at its hairstyle's pitch: the (B, N) turns factor
        whose helix fits it best (two grid passes), the (B, N, 3) shape there and the
        (B, N, OVERTONES) overtones that fit what the helix leaves, in its phase frame; metres."""
        base, ramp = self.turns_and_ramp(g, low)
        factor = torch.ones_like(base)
        frame = self.helix.frame(low, root)
        for lo, hi, steps in TURNS_SEARCH:
            candidates = factor[..., None] * torch.linspace(lo, hi, steps)  # (B, N, K)
            residual = self.helix.residual(frame, high, base[..., None] * candidates, ramp[..., None, :])
            factor = candidates.gather(-1, residual.argmin(-1, keepdim=True))[..., 0]
        # The overtones fit what the helix leaves, so the helix's targets stay those of a helix
        # alone (fitted together, they bent coils' radii by up to 14 % where the turns grid
        # misses a little); one the band barely holds (a coil's harmonics lie past coefficient
        # 40) is held near 0 by a ridge on the helix's own scale instead of fitting noise.
        turns = base * factor
        basis = self.helix.basis(None, None, turns, ramp, frame)
        p = least_squares(basis, high)
        shape, phase = canonical(p)
        scale = sum(inner(b, b) for b in basis) / len(basis)
        rest = least_squares(self.helix.overtone_basis(frame, turns, ramp), high - Helix.combine(basis, p),
                             OVERTONE_RIDGE, scale)
        return factor, shape, Helix.overtone_weights(rest, phase * torch.tensor([1.0, -1.0]))


def clump_phases(near: torch.Tensor, codes: torch.Tensor) -> torch.Tensor:
    """The prior's phases: each of (B, D) strands takes the unit phase of its nearest guide's
    (`near`, indices into the guides) of the (B, G, 2) curl codes (two normals each, so the
    phase is uniform on the circle) -> (B, D, 2)."""
    return unit(gather(codes, near[..., None])[:, :, 0])
