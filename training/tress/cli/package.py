"""Commands that write the model package and the cross-language test vectors: export, vectors."""
from __future__ import annotations

from pathlib import Path

from tress.cli.command import command


def add_commands(sub) -> None:
    p = command(sub, "export", _export, "export a checkpoint as ONNX graphs + UV table + head + "
                "manifest (the model package the web app and `tress generate` load)")
    p.add_argument("--checkpoint", type=Path, required=True)
    p.add_argument("--out", type=Path, required=True, help="e.g. web/public/models")
    p.add_argument("--weights", choices=["float32", "float16"], default="float32",
                   help="how weights are stored (arithmetic is float32 either way)")
    p = command(sub, "vectors", _vectors, "write the cross-language test vectors (sampler, compose, "
                "ONNX golden outputs of the model package)")
    p.add_argument("--out", type=Path, default=Path("tests/vectors"))
    p.add_argument("--models", type=Path, help="the model package (default: as tress generate)")
    p.add_argument("--no-models", action="store_true", help="sampler and compose vectors only")


def _export(args):
    from tress_export.export import export_package

    manifest = export_package(args.checkpoint, args.out, weights=args.weights)
    total = sum(f.bytes for f in manifest.files.values())
    data = {"out": str(args.out), "model_id": manifest.model_id, "bytes": total,
            "files": {k: v.bytes for k, v in manifest.files.items()}}
    return data, f"wrote {len(manifest.files)} files ({total / 2**20:.1f} MB) and manifest.json to {args.out}"


def _vectors(args):
    from tress.runtime.package import ModelPackage
    from tress_export.vectors import write_vectors

    package = None if args.no_models else ModelPackage(args.models)
    written = write_vectors(args.out, package)
    return {"written": [str(p) for p in written]}, "wrote " + ", ".join(str(p) for p in written)
