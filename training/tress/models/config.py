"""Model configurations: every size the networks use, and why.

`paper` has the sizes of the paper's appendix D. `small` keeps the architecture and shrinks the
grids and the conv widths so a training step (batch 4, 512 guides + 512 dense strands) runs on a
2-core CPU (docs/model.md has the measured figures). `grid-baseline` is the
paper's grid-based comparison at `small`'s budget.
"""
from __future__ import annotations

from dataclasses import dataclass, replace

from tress.models.layers import GROUPS

CURL_LATENT = 4  # a hairstyle's curl: log turns per metre, log radius in millimetres, flatness,
#   log millimetres of path over which curls grow in from the root


@dataclass(frozen=True)
class ModelConfig:
    # -- representation (docs/representation.md): what the codecs read
    low_points: int = 16  # points of the low-pass curve l^L (2 x 8 DCT coefficients)
    high_coeffs: int = 32  # curl DCT coefficients l~^H, [8, 40)

    # -- 1D strand codecs (appendix D): 16 -> 8 -> 4, then two linears
    strand_channels: int = 16  # "the dimension of the latent feature is 16"
    strand_code: int = 32  # "two fully connected layers ... to 32"

    # -- guide VAE (appendix D)
    grid: int = 64  # W = H = 64 uv grid; must be 2 * 2^len(conv_widths)
    conv_widths: tuple[int, ...] = (32, 64, 128, 256, 256)  # five blocks, 64 -> 2; 2x2x256 = 1024
    point_widths: tuple[int, ...] = (32, 32, 64, 128)  # PointNet blocks; decoder reverses them;
    #   () removes the point branches and densification: the grid baseline
    latent: int = 1024  # z, the guide latent

    # -- densification (section 3.2, appendix D)
    neighbours: int = 8  # nearest guides in uv a query gathers
    message_width: int = 32  # hidden width of the two-layer message MLP
    distance_eps: float = 1e-6  # uv distance added before 1/d: a query on a guide gets ~all weight
    neighbour_attention: bool = False  # learned logits added to log(1/d) before normalising the
    #   weights (softmax), so a query can pick its own clump's guide instead of blending across
    #   clumps; False is the paper's fixed inverse-distance weights (docs/model.md)
    guide_blend: bool = False  # a dense strand's curve blended from its neighbouring guides' curves
    #   and corrected (tress.models.densify.GuideBlend) instead of decoded from its local feature;
    #   False is the paper's decoding (docs/model.md "Guide blend")

    # -- curls (section 3.3, as helices: tress.models.curl_vae, docs/model.md "Curls")
    curl_width: int = 128  # hidden width of the curl prior's and the curl shape's MLPs
    curl_fit_strands: int = 64  # the most curled strands of a hairstyle its pitch is fitted on

    # -- units: the networks see numbers of order 1, inputs and outputs stay in metres
    low_scale: float = 10.0  # low curves in decimetres (std ~0.07 m in the synthetic set -> ~0.7)
    high_scale: float = 100.0  # curl coefficients x 100 (std ~0.003 on curly styles -> ~0.3)
    curl_scale: float = 1000.0  # curl shapes (radii) in millimetres
    root_centre: tuple[float, float, float] = (0.0, 1.8, -0.025)  # mean root, metres
    root_scale: float = 10.0  # (root - centre) x 10: roots span about +-1.2

    # -- loss weights (appendix D; KL weights are ours, see docs/model.md)
    kl_weight: float = 1e-4  # on the guide KL, summed over the latent, mean over the batch
    curl_prior_weight: float = 0.1  # on the curl prior's negative log-likelihood (nats)
    dense_weight: float = 0.1  # "a discounting weight of 0.1" on the densification terms
    density_weight: float = 1.0  # on both root-density terms (the dense one also x dense_weight)
    face_weight: float = 10.0  # on hair over the face where the data has none (losses.face_loss):
    #   the few points it touches are also held by the curve MSE, which pulls them back to the middle

    def __post_init__(self) -> None:
        if self.grid != 2 * 2 ** len(self.conv_widths):
            raise ValueError(f"grid={self.grid} must be 2 * 2^(number of conv blocks) = "
                             f"{2 * 2 ** len(self.conv_widths)}: the conv branch ends at 2 x 2")
        widths = (self.strand_channels, self.strand_code, self.message_width, self.curl_width,
                  *self.conv_widths, *self.point_widths)
        if any(w % GROUPS for w in widths):
            raise ValueError(f"Every width must be a multiple of {GROUPS} (GroupNorm groups)")

    @property
    def curl_latent_size(self) -> int:
        """Length of z_curl: a hairstyle's curl (log pitch, log radius, flatness, log start), standardised."""
        return CURL_LATENT

    @property
    def local_features(self) -> int:
        """Width of a strand's local feature: grid feature + point feature."""
        return self.conv_widths[0] + (self.point_widths[0] if self.point_widths else 0)


PAPER = ModelConfig()

# Conv branches at 32 x 32 with a quarter of the widths (the 2D convs are most of the paper
# model's compute and parameters); 2 x 2 x 64 = 256 latent. Codecs, point branches and the
# message MLP keep the paper's widths: they are cheap, and point-wise GroupNorm needs at least
# 4 channels a group to keep the features' shape. One departure from the paper measured on our
# data (docs/model.md): learned neighbour attention in densification (our clumped hair is ill
# served by blending neighbours).
SMALL = ModelConfig(grid=32, conv_widths=(16, 32, 64, 64), latent=256, neighbour_attention=True,
                    guide_blend=True)

# The paper's Table 2 baseline: strands on the scalp uv grid, 2D convolutions only. `small` with
# the point branches (and so densification) removed: guides and dense strands are decoded from
# the bilinear grid feature at their roots. The last conv width grows 64 -> 88 to give the guide
# VAE the same parameter budget as `small`'s (1.24 M vs 1.25 M); the latent stays 256.
GRID_BASELINE = replace(SMALL, conv_widths=(16, 32, 64, 88), point_widths=())

CONFIGS: dict[str, ModelConfig] = {"paper": PAPER, "small": SMALL, "grid-baseline": GRID_BASELINE}


def get_config(name: str) -> ModelConfig:
    if name not in CONFIGS:
        raise KeyError(f"Unknown model config {name!r}; known: {sorted(CONFIGS)}")
    return CONFIGS[name]
