"""The neural model of Tress (paper section 3, appendix D): docs/model.md.

HairModel joins the guide VAE (guide_vae), densification (densify) and the curl VAE (curl_vae),
built from the strand codec (strand), the dual-branch encoder/decoder (dual) and shared blocks
(layers); losses in losses, sizes in config. Generation with the model is
tress.runtime.torch_generate.
"""
from tress.models.config import CONFIGS, ModelConfig, get_config
from tress.models.hair import HairModel, Output, Reconstruction, count_parameters
from tress.models.losses import Losses

__all__ = ["CONFIGS", "HairModel", "Losses", "ModelConfig", "Output", "Reconstruction",
           "count_parameters", "get_config"]
