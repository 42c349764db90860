"""ONNX export of a trained Tress model: graphs, UV table, head mesh, manifest (docs/export.md)."""
