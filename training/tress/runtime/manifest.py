"""manifest.json, typed: what a model package holds and the constants generation reads from it.

The TypeScript twin is `Manifest` in web/src/worker/pipeline.ts; docs/export.md lists every
field. A Manifest types the sections Python reads and keeps the whole document as written, so
writing it gives the bytes `tress export` always wrote and a reader can still reach a field
nothing here types (the sampler's streams, the model's full config).
"""
from __future__ import annotations

import json
from dataclasses import dataclass, field
from typing import Any

from tress.runtime.keepout import Face

MANIFEST = "manifest.json"
FORMAT = "tress-models"
VERSION = 5  # 2: head_grid.bin, the head the keep-out stage pushes strands out of; 3: curls as
#   helices (curl_field gives the curl g, curl_curves takes the guides' curl codes), no curl_encoder;
#   4: style priors (styles, style_prior.bin); 5: the face's keep-out (head_grid.face, styles.fringe)


class PackageError(ValueError):
    """The model package is missing, incomplete, corrupted or of another version."""


@dataclass(frozen=True)
class TensorSpec:
    """One input or output of a graph; a shape entry is a size or a named dynamic axis."""

    name: str
    shape: tuple[int | str, ...]
    dtype: str


@dataclass(frozen=True)
class GraphSpec:
    file: str
    inputs: tuple[TensorSpec, ...]
    outputs: tuple[TensorSpec, ...]


@dataclass(frozen=True)
class FileEntry:
    sha256: str
    bytes: int


@dataclass(frozen=True)
class Representation:
    """The spectral split the graphs were trained on (docs/representation.md)."""

    n_points: int
    low_cut: int
    high_cut: int
    low_points: int
    high_coeffs: int


@dataclass(frozen=True)
class ModelSpec:
    """The sizes generation needs: latent widths, the uv grid, guide counts."""

    grid: int
    latent: int
    curl_latent: int
    curl_code: int
    local_features: int
    neighbours: int
    guides: int
    min_guides: int


@dataclass(frozen=True)
class HeadGridSpec:
    """The head's distance grid and the keep-out stage's settings (docs/generation.md)."""

    file: str
    shape: tuple[int, int, int]
    lo: tuple[float, float, float]
    step: float
    margin: float
    ramp: float
    rounds: int
    face: Face  # the face's keep-out, for styles without a fringe


@dataclass(frozen=True)
class Manifest:
    """A model package's manifest. `document` is the JSON object itself, every field in the order
    written; the typed fields are read from it."""

    model_id: str
    model_card: str
    opset: int
    weights: str
    representation: Representation
    model: ModelSpec
    uv_map_file: str
    uv_map_size: int
    head_file: str
    head_grid: HeadGridSpec
    styles: dict | None  # the style prior's section, read by StylePrior.read; None without one
    graphs: dict[str, GraphSpec]
    files: dict[str, FileEntry]
    document: dict = field(repr=False, compare=False)

    @classmethod
    def from_json(cls, document: Any, where: str = MANIFEST) -> Manifest:
        """The Manifest of a parsed manifest.json; PackageError naming `where` if it is not one
        of this version or lacks a field."""
        if not isinstance(document, dict) or document.get("format") != FORMAT:
            raise PackageError(f"{where} is not a Tress model manifest")
        if document.get("version") != VERSION:
            raise PackageError(f"{where} has manifest version {document.get('version')}; this Tress "
                               f"reads version {VERSION}")
        try:
            return cls._typed(document)
        except (KeyError, TypeError, ValueError) as exc:
            raise PackageError(f"{where} is not a complete version {VERSION} manifest: {exc!r}") from None

    @classmethod
    def _typed(cls, d: dict) -> Manifest:
        tensors = lambda specs: tuple(TensorSpec(t["name"], tuple(t["shape"]), t["dtype"])  # noqa: E731
                                      for t in specs)
        grid = d["head_grid"]
        return cls(
            model_id=d["model_id"], model_card=d["model_card"],
            opset=int(d["onnx"]["opset"]), weights=d["onnx"]["weights"],
            representation=Representation(**{k: int(d["representation"][k]) for k in
                                             ("n_points", "low_cut", "high_cut", "low_points", "high_coeffs")}),
            model=ModelSpec(**{k: int(d["model"][k]) for k in
                               ("grid", "latent", "curl_latent", "curl_code", "local_features", "neighbours",
                                "guides", "min_guides")}),
            uv_map_file=d["uv_map"]["file"], uv_map_size=int(d["uv_map"]["size"]),
            head_file=d["head"]["file"],
            head_grid=HeadGridSpec(grid["file"], tuple(int(n) for n in grid["shape"]),
                                   tuple(float(x) for x in grid["lo"]), float(grid["step"]),
                                   float(grid["margin"]), float(grid["ramp"]), int(grid["rounds"]),
                                   Face.from_spec(grid["face"])),
            styles=d.get("styles"),
            graphs={name: GraphSpec(g["file"], tensors(g["inputs"]), tensors(g["outputs"]))
                    for name, g in d["graphs"].items()},
            files={name: FileEntry(f["sha256"], int(f["bytes"])) for name, f in d["files"].items()},
            document=d,
        )

    def to_text(self) -> str:
        """manifest.json's text: the document, indented by two."""
        return json.dumps(self.document, indent=2) + "\n"
