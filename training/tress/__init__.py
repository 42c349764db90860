"""Tress: strand-based human hair with a doubly hierarchical representation.

The folders are layers, lowest first (docs/architecture.md): head (canonical head and scalp UV),
core (the representation of sections 2.1-2.3: Hairstyle, the DCT low/high split, k-medoids
guides, chamfer), formats (files), placement (hair against the head), synth (the groomer),
data, models, runtime (generation from the model package), learn (training, evaluation), tools
(render, bench) and cli (the `tress` command).
"""
from tress.core.hairstyle import Hairstyle, HairstyleError

__all__ = ["Hairstyle", "HairstyleError"]
__version__ = "0.1.0"
