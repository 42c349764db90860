"""The renderer's shading: Kajiya-Kay hair, Lambert skin and the hair's self-shadow, per pixel of
the z-buffer (docs/render.md).

Shape letters: M fragments (pixel samples), H x W pixels.
"""
from __future__ import annotations

import numpy as np
from matplotlib.colors import hsv_to_rgb
from scipy.ndimage import gaussian_filter, maximum_filter, uniform_filter

from tress.head.sdf import CANONICAL_HEAD

SKIN = np.array([0.90, 0.74, 0.63], np.float32)
HAIR = np.array([0.56, 0.37, 0.21], np.float32)
HAIR_SPECULAR = np.array([1.0, 0.92, 0.78], np.float32)
# Camera frame (x right, y up, z toward the viewer): key light from the viewer's upper left.
LIGHT = np.array([-0.40, 0.55, 0.73]) / np.linalg.norm([-0.40, 0.55, 0.73])
HALF = (LIGHT + [0.0, 0.0, 1.0]) / np.linalg.norm(LIGHT + [0.0, 0.0, 1.0])
SHININESS = 60.0  # Kajiya-Kay specular exponent
SHADOW_DEPTH = 0.015  # metres under fully covering hair at which light falls to 1/e
SHADOW_FLOOR = 0.25  # light left in the deepest shadow (ambient)


# ---------------------------------------------------------------------------------- shading
def strand_hash(index: np.ndarray, salt: int = 0) -> np.ndarray:
    """(N,) float32 in [0, 1): a fixed integer hash of strand indices (same input, same colour)."""
    x = (np.asarray(index, np.int64) * 2 + 1 + salt * 0x9E3779B9).astype(np.uint32)
    x ^= x >> np.uint32(16)
    x *= np.uint32(0x7FEB352D)
    x ^= x >> np.uint32(15)
    x *= np.uint32(0x846CA68B)
    x ^= x >> np.uint32(16)
    return (x >> np.uint32(8)).astype(np.float32) / np.float32(1 << 24)


def root_colours(roots: np.ndarray) -> np.ndarray:
    """(N, 3) float32 colours of (N, 3) roots: hue from the azimuth about the crown axis,
    saturation from the angle down from the crown, so distant roots get distinct colours."""
    d = roots.astype(np.float64) - CANONICAL_HEAD.crown_centre
    azimuth = np.arctan2(d[:, 2], d[:, 0])
    polar = np.arccos(np.clip(d[:, 1] / np.maximum(np.linalg.norm(d, axis=1), 1e-12), -1, 1))
    hsv = np.column_stack([(azimuth / (2 * np.pi)) % 1.0,
                           0.25 + 0.70 * np.clip(polar / (0.6 * np.pi), 0, 1),
                           np.full(len(d), 0.95)])
    return hsv_to_rgb(hsv).astype(np.float32)


def kajiya_kay(tangent: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(M,) diffuse sin(T, L) and specular sin(T, H)^SHININESS of (M, 3) unit camera-frame
    tangents: a thin cylinder is brightest lit side-on, its highlight where T is normal to H."""
    tl, th = tangent @ LIGHT, tangent @ HALF
    diffuse = np.sqrt(np.clip(1.0 - tl * tl, 0.0, 1.0))
    specular = np.clip(1.0 - th * th, 0.0, 1.0) ** (0.5 * SHININESS)
    return diffuse.astype(np.float32), specular.astype(np.float32)


def shade_hair(tangent: np.ndarray, strand: np.ndarray, along: np.ndarray, color: str,
               roots: np.ndarray) -> np.ndarray:
    """(M, 3) colours of hair fragments: (M, 3) camera-frame unit tangents, (M,) strand index
    and (M,) position along the strand; roots is (N, 3) for color="root"."""
    diffuse, specular = kajiya_kay(tangent)
    if color == "root":
        base = root_colours(roots[strand])
        return base * (0.45 + 0.55 * diffuse)[:, None] + 0.25 * specular[:, None]
    # Each strand a little lighter or darker and warmer or cooler: hair is never one colour.
    tone = 0.80 + 0.40 * strand_hash(strand)
    warm = 0.94 + 0.12 * strand_hash(strand, salt=1)
    base = HAIR * np.column_stack([tone * warm, tone, tone / warm])
    # Roots sit inside the hair volume and tips catch more light.
    base *= (0.55 + 0.65 * np.sqrt(along))[:, None]
    return base * (0.30 + 0.70 * diffuse)[:, None] + 0.35 * specular[:, None] * HAIR_SPECULAR


def shade_head(normal: np.ndarray) -> np.ndarray:
    """(M, 3) skin colours of (M, 3) unit camera-frame normals: wrapped Lambert key light, a
    dim fill from below and a faint Blinn highlight."""
    ln = normal @ LIGHT
    key = np.clip((ln + 0.25) / 1.25, 0.0, 1.0)
    fill = 0.15 * np.clip(-normal[:, 1] * 0.5 + 0.5, 0.0, 1.0)
    highlight = 0.10 * np.clip(normal @ HALF, 0.0, 1.0) ** 24
    return (SKIN * (0.25 + 0.70 * key + fill)[:, None] + highlight[:, None]).astype(np.float32)


def hair_shadow(is_hair: np.ndarray, hair_depth: np.ndarray, depth: np.ndarray,
                window: int) -> np.ndarray:
    """(cells, cells) light factor in (0, 1]: how deep each surface lies under nearby hair.

    is_hair: (cells, cells) bool, visible hair.  hair_depth: (cells, cells) metres toward the
    viewer of visible hair, -inf elsewhere.  depth: the same for every visible surface.
    The hair's local front is its nearest fragment within `window` cells, smoothed (a box
    maximum alone leaves visible tiles); light falls with depth below it times the local hair
    coverage, so hair seen through gaps and skin under thick hair darken (the layers a z-buffer
    would flatten separate) while skin beside one lone strand does not.
    """
    front = maximum_filter(hair_depth, size=window, mode="nearest")
    has = np.isfinite(front)
    weight = gaussian_filter(has.astype(np.float32), window / 3, mode="nearest")
    front = gaussian_filter(np.where(has, front, 0.0), window / 3, mode="nearest") / np.maximum(
        weight, 1e-6)
    ok = has & np.isfinite(depth)
    below = np.maximum(np.where(ok, front, 0.0) - np.where(ok, depth, 0.0), 0.0)
    coverage = uniform_filter(is_hair.astype(np.float32), size=window, mode="nearest")
    return (SHADOW_FLOOR + (1 - SHADOW_FLOOR) * np.exp(-coverage * below / SHADOW_DEPTH)
            ).astype(np.float32)
