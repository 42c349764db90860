"""`tress export`: a checkpoint -> the model package the browser and `tress generate` load.

    OUT/guide_field.onnx ... guide_encoder.onnx  (tress_export.graphs)
    OUT/uv_table.bin                             the scalp UV map as a point table (tress.head.uvtable)
    OUT/head.obj                                 the canonical head mesh the app draws
    OUT/head_grid.bin                            its distance grid, for keep-out (tress.runtime.keepout)
    OUT/manifest.json                            hashes, tensors, constants (tress.runtime.package)

ONNX opset 18, TorchScript exporter (GroupNorm becomes InstanceNormalization, which every
onnxruntime-web backend has), dynamic batch / guide / strand axes. Everything is written to a
temporary folder beside OUT first and moved in at the end, the manifest last, so an interrupted
export never leaves a manifest that describes files it did not write.
"""
from __future__ import annotations

import shutil
import tempfile
import warnings
from pathlib import Path

import numpy as np
import onnx
import torch
from onnx import helper, numpy_helper

from tress.head.grid import build_grid
from tress.head.sdf import CANONICAL_HEAD
from tress.head.uvtable import DEFAULT_SIZE, UVTable
from tress.learn.train import load_model
from tress.models.hair import HairModel
from tress.runtime.manifest import MANIFEST, Manifest
from tress.runtime.package import write_manifest
from tress.runtime.style_prior import StylePrior
from tress_export.graphs import Graph, graphs

OPSET = 18
HEAD_GRID = "head_grid.bin"
STYLE_PRIOR = "style_prior.bin"
HEAD_RESOLUTION = 96  # marching-cubes cells per axis: 20k vertices, 2.7 MB of OBJ
EXAMPLE_GUIDES, EXAMPLE_STRANDS = 16, 24  # trace sizes; the axes stay dynamic


def example_inputs(model: HairModel, graph: Graph, seed: int = 0) -> dict[str, torch.Tensor]:
    """Plausible random inputs for tracing and parity: uv in [0, 1), roots on the scalp."""
    from tress.runtime.torch_generate import scalp_points

    g = torch.Generator().manual_seed(seed)
    sizes = {"B": 1, "G": EXAMPLE_GUIDES, "N": EXAMPLE_STRANDS}
    uv = {k: torch.rand(1, sizes[k], 2, generator=g) * 0.8 + 0.1 for k in ("G", "N")}
    out = {}
    for t in graph.inputs:
        shape = tuple(sizes.get(s, s) for s in t.shape)
        if t.name.endswith("_uv"):
            out[t.name] = uv[t.shape[1]]
        elif t.name.endswith("_root"):
            out[t.name] = scalp_points(uv[t.shape[1]])
        elif t.name.endswith("_low"):
            out[t.name] = torch.randn(*shape, generator=g).cumsum(-2) * 0.01
        elif t.name == "dense_high":
            out[t.name] = torch.randn(*shape, generator=g) * 0.003
        else:
            out[t.name] = torch.randn(*shape, generator=g)
    return out


def export_graph(model: HairModel, graph: Graph, path: Path, weights: str = "float32") -> None:
    inputs = example_inputs(model, graph)
    dynamic = {t.name: {i: s for i, s in enumerate(t.shape) if isinstance(s, str)}
               for t in (*graph.inputs, *graph.outputs)}
    with warnings.catch_warnings(), torch.no_grad():
        # The exporter warns that topk's k = min(8, G) is fixed when traced: the generator
        # requires at least 8 guides, so k is always 8.
        warnings.simplefilter("ignore")
        torch.onnx.export(graph.module(model).eval(), tuple(inputs.values()), str(path),
                          input_names=[t.name for t in graph.inputs],
                          output_names=[t.name for t in graph.outputs],
                          dynamic_axes=dynamic, opset_version=OPSET, dynamo=False)
    proto = onnx.load(str(path))
    if weights == "float16":
        float16_weights(proto)
    onnx.checker.check_model(proto)
    onnx.save(proto, str(path))


def float16_weights(proto: onnx.ModelProto) -> None:
    """Store float32 weights of more than 16 elements as float16, cast back to float32 by a Cast
    node (onnxruntime folds it when the session starts): half the file, float32 arithmetic."""
    graph = proto.graph
    kept, casts = [], []
    for init in graph.initializer:
        array = numpy_helper.to_array(init)
        if array.dtype != np.float32 or array.size <= 16:
            kept.append(init)
            continue
        half = numpy_helper.from_array(array.astype(np.float16), init.name + "_f16")
        kept.append(half)
        casts.append(helper.make_node("Cast", [half.name], [init.name], to=onnx.TensorProto.FLOAT))
    del graph.initializer[:]
    graph.initializer.extend(kept)
    nodes = list(graph.node)
    del graph.node[:]
    graph.node.extend(casts + nodes)


def export_package(checkpoint, out, *, weights: str = "float32", progress: bool = True) -> Manifest:
    """Export every graph, the UV table and the head of `checkpoint` into `out`; returns the
    manifest."""
    from tqdm import tqdm

    if weights not in ("float32", "float16"):
        raise ValueError(f"weights must be float32 or float16, got {weights!r}")
    model, ckpt = load_model(checkpoint)
    if not model.cfg.point_widths:
        raise ValueError(f"{checkpoint} is a {ckpt['train']['config']} model without point "
                         "branches (the grid baseline): there is no densification to export")
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(prefix=".export-", dir=out))
    try:
        specs = graphs(model)
        for graph in tqdm(specs, desc="export", unit="graph", disable=not progress or None):
            export_graph(model, graph, tmp / f"{graph.name}.onnx", weights)
        UVTable.build(DEFAULT_SIZE).write(tmp / "uv_table.bin")
        CANONICAL_HEAD.mesh(HEAD_RESOLUTION).write_obj(tmp / "head.obj")
        head_grid = build_grid()
        head_grid.write(tmp / HEAD_GRID)
        styles = None
        if "style_prior" in ckpt:
            styles = StylePrior.from_state(ckpt["style_prior"])
            styles.rows().astype("<f4").tofile(tmp / STYLE_PRIOR)
        (out / MANIFEST).unlink(missing_ok=True)  # the old one would describe the old files
        for path in sorted(tmp.iterdir()):
            shutil.move(str(path), out / path.name)
        manifest = write_manifest(out, model, ckpt, specs, weights=weights,
                                  uv_size=DEFAULT_SIZE, head_grid=head_grid.spec(HEAD_GRID), opset=OPSET,
                                  styles=styles and styles.manifest(STYLE_PRIOR))
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    return manifest
