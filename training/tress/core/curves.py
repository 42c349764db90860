"""Polyline geometry on batches of equal-length strands, (N, P, 3) arrays.

Arc lengths, cutting a strand to a length (resampled back to P points), and the rotation-
minimising (parallel-transport) frame that curls and waves are built in.
"""
from __future__ import annotations

import numpy as np


def unit(v: np.ndarray) -> np.ndarray:
    """Rows of v (..., 3) scaled to unit length (zero rows stay zero)."""
    return v / np.maximum(np.linalg.norm(v, axis=-1, keepdims=True), 1e-12)


def arc_lengths(x: np.ndarray) -> np.ndarray:
    """(N, P) arc length from the root at every point of (N, P, 3) strands."""
    seg = np.sqrt(np.einsum("npc,npc->np", np.diff(x, axis=1), np.diff(x, axis=1)))
    return np.concatenate([np.zeros((len(x), 1), seg.dtype), np.cumsum(seg, axis=1)], axis=1)


def cut(x: np.ndarray, keep: np.ndarray) -> np.ndarray:
    """(N, P, 3) strands cut to arc length keep (N,) and resampled to P points uniform in arc
    length (piecewise linear: the points stay on the original polyline)."""
    s = arc_lengths(x)
    keep = np.clip(keep, 0.0, s[:, -1])
    return sample_arc(x, np.linspace(0.0, 1.0, x.shape[1])[None, :] * keep[:, None], s)


def sample_arc(x: np.ndarray, target: np.ndarray, s: np.ndarray | None = None) -> np.ndarray:
    """(N, T, 3) points of (N, P, 3) polylines at arc lengths target (N, T) from their roots
    (linear between points; clamped to each polyline's ends). s: their arc_lengths, if known."""
    n, p, _ = x.shape
    s = arc_lengths(x) if s is None else s  # (N, P)
    t_out = target.shape[1]
    # One searchsorted over all strands: offset each strand's arc lengths past the previous.
    shift = (np.arange(n, dtype=np.float64) * (s[:, -1].max() + 1.0))[:, None]
    flat = (s + shift).ravel()
    target = np.clip(target, 0.0, s[:, -1:])
    idx = np.searchsorted(flat, (target + shift).ravel(), side="right") - 1
    first = np.arange(n)[:, None] * p
    idx = np.clip(idx.reshape(n, t_out), first, first + p - 2)
    s0, s1 = s.ravel()[idx], s.ravel()[idx + 1]
    t = np.clip((target - s0) / np.maximum(s1 - s0, 1e-12), 0.0, 1.0)[..., None]
    flat_x = x.reshape(-1, 3)
    return ((1 - t) * flat_x[idx] + t * flat_x[idx + 1]).astype(x.dtype)


def tangents(x: np.ndarray) -> np.ndarray:
    """(N, P, 3) unit tangents: central differences inside, one-sided at the ends."""
    t = np.empty_like(x)
    t[:, 1:-1] = x[:, 2:] - x[:, :-2]
    t[:, 0], t[:, -1] = x[:, 1] - x[:, 0], x[:, -1] - x[:, -2]
    return t / np.maximum(np.linalg.norm(t, axis=2, keepdims=True), 1e-12)


def transport_frames(x: np.ndarray, first: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Rotation-minimising frames (U, V), each (N, P, 3), along (N, P, 3) strands.

    U starts as `first` (N, 3) made normal to the first tangent and is carried along by the
    double-reflection method (Wang et al. 2008, "Computation of rotation minimizing frames"):
    reflect the frame in the plane bisecting each segment, then in the plane that takes the
    reflected tangent onto the next one. V = T x U. The frame does not twist about the strand,
    so a curl built in it winds evenly however the strand bends.
    """
    t = tangents(x)
    u = np.empty_like(x)
    u0 = first - np.einsum("nc,nc->n", first, t[:, 0])[:, None] * t[:, 0]
    u[:, 0] = u0 / np.maximum(np.linalg.norm(u0, axis=1, keepdims=True), 1e-12)
    dot = lambda a, b: np.einsum("nc,nc->n", a, b)[:, None]  # noqa: E731
    for i in range(x.shape[1] - 1):
        v1 = x[:, i + 1] - x[:, i]
        c1 = np.maximum(dot(v1, v1), 1e-20)
        r_l = u[:, i] - (2 / c1) * dot(v1, u[:, i]) * v1
        t_l = t[:, i] - (2 / c1) * dot(v1, t[:, i]) * v1
        v2 = t[:, i + 1] - t_l
        c2 = np.maximum(dot(v2, v2), 1e-20)
        u[:, i + 1] = r_l - (2 / c2) * dot(v2, r_l) * v2
    return u, np.cross(t, u)
