"""Style priors: where each style's training hairstyles lie in the model's latents, so a
hairstyle can be drawn by style name (docs/model.md, "Style priors"; sampling: docs/sampler.md).

The guide VAE is trained towards N(0, I), but its posteriors do not fill it: the training
hairstyles' means sit in a small region (variance ~0.2 a dimension) and N(0, I) draws land
between styles. A style prior is that region, per style, fitted after training:

- z: each style's posterior means split in `components` clusters (k-means; the groomer's
  either-side styles are two modes, a single Gaussian would average the two sides into a centre
  parting), each cluster a diagonal Gaussian of its means (its own spread, shrunk towards the
  mean spread of all clusters for the few hairstyles a cluster holds);
- curls: the style's fitted hairstyle curls g (HairModel.hairstyle_curl) as a diagonal Gaussian
  that g is drawn from in place of p(g | z), so a straight style keeps its curls small and a
  wavy one waves although its low band (all z sees) looks straight;
- fringe: the styles whose training hairstyles hang hair in front of the face; a hairstyle of
  any other style gets the face's keep-out (tress.runtime.keepout.Face).

`any` draws every style equally often; `prior` is the paper's N(0, I).
"""
from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from tress.runtime import sampler

ANY, PRIOR = "any", "prior"
NAME = re.compile(r"^[a-z0-9_]{1,32}$")  # a style name in recipes and links


class StyleError(ValueError):
    """A style the model package does not have."""


@dataclass(frozen=True)
class StylePrior:
    names: tuple[str, ...]  # the styles, in the dataset's order
    style: np.ndarray  # (C,) int: each component's style (index into names)
    weight: np.ndarray  # (C,) float64: a component's share of its style (a style's sum to 1)
    z_mean: np.ndarray  # (C, Z) float32
    z_scale: np.ndarray  # (C, Z) float32
    curl_mean: np.ndarray  # (C, K) float32: the style's curl g, mean
    curl_scale: np.ndarray  # (C, K) float32: and standard deviation
    fringe: tuple[str, ...] = ()  # the styles with hair over the face; the others' is kept out

    def choices(self) -> list[str]:
        return [ANY, *self.names, PRIOR]

    def candidates(self, style: str) -> np.ndarray:
        """Indices of the components `style` draws from (every component for `any`)."""
        if style == ANY:
            return np.arange(len(self.style))
        if style not in self.names:
            raise StyleError(f"Unknown style {style!r}; these models have: {', '.join(self.choices())}")
        return np.flatnonzero(self.style == self.names.index(style))

    # -- the package file: component after component, z_mean, z_scale, curl_mean, curl_scale
    def rows(self) -> np.ndarray:
        return np.concatenate([self.z_mean, self.z_scale, self.curl_mean, self.curl_scale], 1)

    def manifest(self, file: str) -> dict:
        z, k = self.z_mean.shape[1], self.curl_mean.shape[1]
        return {"file": file, "dtype": "float32", "names": list(self.names),
                "components": [{"style": self.names[s], "weight": float(w)}
                               for s, w in zip(self.style, self.weight)],
                "fringe": list(self.fringe),
                "layout": f"component after component: z_mean ({z}), z_scale ({z}), curl_mean ({k}), "
                          f"curl_scale ({k}); little-endian",
                "sampling": "docs/sampler.md, Style priors"}

    @classmethod
    def read(cls, path: Path, spec: dict, latent: int, curl_latent: int) -> StylePrior:
        comps = spec["components"]
        width = 2 * latent + 2 * curl_latent
        rows = np.fromfile(path, "<f4")
        if rows.size != len(comps) * width:
            raise ValueError(f"{path}: {rows.size} float32 values, expected {len(comps)} components x {width}")
        rows = rows.reshape(len(comps), width).astype(np.float32)
        names = tuple(spec["names"])
        at = np.cumsum([0, latent, latent, curl_latent])
        return cls(names, np.array([names.index(c["style"]) for c in comps]),
                   np.array([c["weight"] for c in comps], np.float64),
                   *(rows[:, a:b] for a, b in zip(at, [*at[1:], width])), tuple(spec["fringe"]))

    # -- the checkpoint entry (tress fit-styles writes it, tress export reads it)
    def state(self) -> dict:
        return {"names": list(self.names), "style": self.style.tolist(), "weight": self.weight.tolist(),
                **{k: getattr(self, k).tolist() for k in ("z_mean", "z_scale", "curl_mean", "curl_scale")},
                "fringe": list(self.fringe)}

    @classmethod
    def from_state(cls, state: dict) -> StylePrior:
        if "fringe" not in state:
            raise ValueError("The checkpoint's style prior does not say which styles have a fringe (fitted by "
                             "an older Tress): run `tress fit-styles` on it again")
        return cls(tuple(state["names"]), np.array(state["style"]), np.array(state["weight"], np.float64),
                   *(np.array(state[k], np.float32) for k in ("z_mean", "z_scale", "curl_mean", "curl_scale")),
                   tuple(state["fringe"]))

    def clears_face(self, style: str | None) -> bool:
        """Whether a hairstyle drawn as `style` (a component's style; None: from N(0, I)) gets the
        face's keep-out: every style but those with a fringe."""
        return style is not None and style not in self.fringe


def latents(prior: StylePrior | None, style: str, seed: int, z: np.ndarray,
            z_curl: np.ndarray) -> tuple[np.ndarray, np.ndarray | None, str | None]:
    """The guide latent, the hairstyle's curl g and the style drawn (that of `any`'s component)
    of a hairstyle seed under `style`, from the (Z,) float32 prior draw z (normals x temperature)
    and the (K,) curl latent z_curl (docs/sampler.md): g and the style are None for `prior`,
    whose curl comes from p(g | z) (curl_field)."""
    if style == PRIOR or (prior is None and style == ANY):
        return z, None, None
    if prior is None:
        raise StyleError(f"Unknown style {style!r}; these models have no style prior, only {PRIOR!r}")
    candidates = prior.candidates(style)
    c = candidates[sampler.style_component(prior.weight[candidates], seed)]
    # float32 operations, one rounding each, as the browser does them
    return (prior.z_mean[c] + prior.z_scale[c] * z).astype(np.float32), \
        (prior.curl_mean[c] + prior.curl_scale[c] * z_curl).astype(np.float32), prior.names[prior.style[c]]
