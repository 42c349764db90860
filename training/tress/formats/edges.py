"""Strands from polyline edges, shared by the OBJ and PLY readers."""
from __future__ import annotations

from typing import NamedTuple

import numpy as np


class Chains(NamedTuple):
    index: np.ndarray       # (P,) vertex index of every strand point, strand after strand
    counts: np.ndarray      # (N,) points per strand


def chain_edges(a: np.ndarray, b: np.ndarray) -> Chains:
    """Join edges a[i] -> b[i], in file order, into strands.

    An edge whose first vertex is the previous edge's last vertex continues the strand; any
    other edge starts a new one. This is how the writers lay strands out (OBJ `l a b` pairs,
    PLY edge lists from Blender and Tress), root to tip.
    """
    a = np.asarray(a, np.int64)
    b = np.asarray(b, np.int64)
    starts = np.ones(len(a), bool)
    starts[1:] = a[1:] != b[:-1]
    first = np.flatnonzero(starts)
    index = np.insert(b, first, a[first])                 # each strand: a[first], b[first:end]
    counts = np.diff(np.append(first, len(a))) + 1
    return Chains(index, counts)
