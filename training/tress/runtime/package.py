"""The model package: the exported ONNX graphs, UV table and head, described by manifest.json.

`tress export` (export/tress_export) writes it; `ModelPackage` opens it for `tress generate` and
checks it first: a missing file, a changed byte (sha256) or an unknown manifest version is a
PackageError naming the file. The browser reads the same manifest (docs/export.md).
"""
from __future__ import annotations

import hashlib
import json
import os
from dataclasses import asdict
from pathlib import Path

from tress.atomic import write_text
from tress.head.sdf import SKIN_CLEARANCE
from tress.runtime import keepout
from tress.runtime.manifest import FORMAT, MANIFEST, VERSION, Manifest, PackageError

MODEL_CARD = "docs/model-card.md"


def sha256(path: Path) -> str:
    digest = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            digest.update(block)
    return digest.hexdigest()


def model_id(files: dict[str, dict]) -> str:
    """One hash for the whole package: sha256 over the sorted "name sha256" lines."""
    lines = "".join(f"{name} {files[name]['sha256']}\n" for name in sorted(files))
    return hashlib.sha256(lines.encode()).hexdigest()


def default_models_dir() -> Path:
    """$TRESS_MODELS, else the repository's web/public/models (what `tress export` ships)."""
    env = os.environ.get("TRESS_MODELS")
    return Path(env) if env else Path(__file__).resolve().parents[3] / "web" / "public" / "models"


def write_manifest(out: Path, model, ckpt: dict, graphs, *, weights: str, uv_size: int,
                   head_grid: dict, opset: int, styles: dict | None = None) -> Manifest:
    """manifest.json for the files already in `out` (written whole: temp file, then rename)."""
    from tress.core.spectral import DEFAULT
    from tress.models.curl_vae import CURL_CODE

    cfg = model.cfg
    names = [f"{g.name}.onnx" for g in graphs] + ["uv_table.bin", "head.obj", head_grid["file"]]
    names += [styles["file"]] if styles else []
    files = {name: {"sha256": sha256(out / name), "bytes": (out / name).stat().st_size}
             for name in names}
    tensor = lambda t: {"name": t.name, "shape": list(t.shape), "dtype": "float32"}  # noqa: E731
    document = {
        "format": FORMAT, "version": VERSION, "model_id": model_id(files),
        "model_card": MODEL_CARD,
        "source": {"config": ckpt["train"]["config"], "step": ckpt["step"], "git": ckpt.get("git"),
                   "dataset": ckpt.get("dataset")},
        "onnx": {"opset": opset, "weights": weights},
        "representation": {"n_points": DEFAULT.n_points, "low_cut": DEFAULT.low_cut,
                           "high_cut": DEFAULT.high_cut, "low_points": cfg.low_points,
                           "high_coeffs": cfg.high_coeffs},
        "model": {"grid": cfg.grid, "latent": cfg.latent, "curl_latent": cfg.curl_latent_size,
                  "curl_code": CURL_CODE, "local_features": cfg.local_features,
                  "neighbours": cfg.neighbours, "guides": ckpt["train"]["guides"],
                  "min_guides": cfg.neighbours, "config": asdict(cfg)},
        "sampler": {"spec": "docs/sampler.md", "generator": "pcg32",
                    "streams": {"z": 1, "guide_roots": 2, "dense_roots": 3, "z_curl": 4,
                                "curl_codes": 5, "style": 6}},
        "uv_map": {"file": "uv_table.bin", "size": uv_size, "dtype": "float32",
                   "layout": "row-major [v][u][xyz], grid point (i, j) at uv (i, j) / (size - 1), "
                             "bilinear, uv clamped to [0, 1]",
                   "map": "equal-area scalp map of the canonical head (docs/head.md)"},
        "head": {"file": "head.obj", "units": "metres", "frame": "+Y up, face toward +Z"},
        "head_grid": {**head_grid, "margin": SKIN_CLEARANCE, "ramp": keepout.RAMP, "rounds": keepout.ROUNDS,
                      "face": keepout.Face().spec(),
                      "use": "keep-out stage after compose (docs/generation.md)"},
        **({"styles": styles} if styles else {}),
        "graphs": {g.name: {"file": f"{g.name}.onnx", "inputs": [tensor(t) for t in g.inputs],
                            "outputs": [tensor(t) for t in g.outputs]} for g in graphs},
        "files": files,
    }
    manifest = Manifest.from_json(document, str(out / MANIFEST))
    write_text(out / MANIFEST, manifest.to_text())
    return manifest


class ModelPackage:
    """An opened, verified model package; ONNX sessions are made on first use."""

    def __init__(self, root=None, *, workers: int = 0) -> None:
        self.root = Path(root) if root is not None else default_models_dir()
        self.manifest = read_manifest(self.root)
        # Sessions run on one thread each and `workers` chunks of strands run side by side:
        # faster than onnxruntime's own intra-op threads (docs/generation.md has the measurements).
        self.workers = workers or os.cpu_count() or 1
        self._sessions: dict = {}
        self._uv_table = None
        self._head_grid = None
        self._styles = None

    @property
    def model_id(self) -> str:
        return self.manifest.model_id

    def session(self, name: str):
        if name not in self.manifest.graphs:
            raise PackageError(f"{self.root / MANIFEST} has no graph {name!r}")
        if name not in self._sessions:
            import onnxruntime as ort

            options = ort.SessionOptions()
            options.intra_op_num_threads = 1
            options.inter_op_num_threads = 1
            path = self.root / self.manifest.graphs[name].file
            self._sessions[name] = ort.InferenceSession(str(path), options,
                                                        providers=["CPUExecutionProvider"])
        return self._sessions[name]

    def run(self, name: str, **inputs) -> dict:
        """Run graph `name` on float32 arrays; returns its outputs by name."""
        import numpy as np

        spec = self.manifest.graphs[name]
        feed = {t.name: np.ascontiguousarray(inputs[t.name], np.float32) for t in spec.inputs}
        outputs = self.session(name).run(None, feed)
        return {t.name: value for t, value in zip(spec.outputs, outputs)}

    @property
    def uv_table(self):
        if self._uv_table is None:
            from tress.head.uvtable import UVTable

            self._uv_table = UVTable.read(self.root / self.manifest.uv_map_file, self.manifest.uv_map_size)
        return self._uv_table

    @property
    def head_grid(self):
        """The head's distance grid the keep-out stage uses (tress.head.grid.SmoothHeadGrid)."""
        if self._head_grid is None:
            from tress.head.grid import SmoothHeadGrid

            spec = self.manifest.document["head_grid"]  # the grid's own fields: HeadGrid.read types them
            self._head_grid = SmoothHeadGrid.read(self.root / spec["file"], spec)
        return self._head_grid

    @property
    def style_prior(self):
        """The package's tress.runtime.style_prior.StylePrior, or None for a package without styles."""
        spec = self.manifest.styles
        if spec is not None and self._styles is None:
            from tress.runtime.style_prior import StylePrior

            model = self.manifest.model
            self._styles = StylePrior.read(self.root / spec["file"], spec, model.latent, model.curl_latent)
        return self._styles


def read_manifest(root: Path) -> Manifest:
    """The manifest of `root`, after checking every listed file exists with its sha256."""
    path = root / MANIFEST
    if not path.is_file():
        raise PackageError(f"No model package at {root}: {MANIFEST} is missing (run `tress export "
                           f"--checkpoint C --out {root}`)")
    try:
        document = json.loads(path.read_text())
    except (json.JSONDecodeError, UnicodeDecodeError) as exc:
        raise PackageError(f"{path} is not valid JSON: {exc}") from exc
    manifest = Manifest.from_json(document, str(path))
    for name, entry in manifest.files.items():
        file = root / name
        if not file.is_file():
            raise PackageError(f"Model file {file} is missing (listed in {path})")
        actual = sha256(file)
        if actual != entry.sha256:
            raise PackageError(f"Model file {file} is corrupted: sha256 {actual}, the manifest "
                               f"says {entry.sha256}")
    if model_id(document["files"]) != manifest.model_id:
        raise PackageError(f"{path}: model_id does not match the listed files")
    return manifest
