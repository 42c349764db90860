"""Tress: strand-based human hair with a doubly hierarchical representation.

The representation half (Chen et al., NeurIPS 2024, sections 2.1-2.3):
`Hairstyle` (ragged strands), `formats` (files), `head` (canonical head and scalp UV),
`spectral` (DCT low/high split), `guides` (k-medoids optimal guides), `metrics` (chamfer).
"""
from tress.core.hairstyle import Hairstyle, HairstyleError

__all__ = ["Hairstyle", "HairstyleError"]
__version__ = "0.1.0"
