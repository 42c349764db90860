"""Generation from the model package, as the web app does it (docs/generation.md).

sampler.py         the seeded PCG32 draws Python and the browser share (docs/sampler.md)
style_prior.py     StylePrior: the per-style latent distribution a recipe draws from
package.py         ModelPackage: the exported folder (manifest, ONNX graphs, tables) and its checks
generate.py        Recipe and generate(): a hairstyle from a package with onnxruntime
keepout.py         the keep-out stage that pushes generated strands out of the head
edit.py            densify, recurl and vary: generation from a given hairstyle
torch_generate.py  the same generation path with the PyTorch model (evaluation, `tress sample`)
"""
