"""The package's folders are layers: no module imports one above its own (docs/architecture.md)."""
import ast
from pathlib import Path

import tress

# Lowest first. atomic is the one top-level module: whole-file writes, used by every layer.
LAYERS = ["atomic", "head", "core", "formats", "placement", "synth", "data", "models", "runtime", "learn",
          "tools", "cli"]
PACKAGE = Path(tress.__file__).parent


def _layer(module: str) -> int | None:
    parts = module.split(".")
    return LAYERS.index(parts[1]) if len(parts) > 1 and parts[1] in LAYERS else None


def _imports(path: Path):
    """(line, module) of every tress import in `path`, function-level ones included."""
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.ImportFrom) and node.module and node.module.startswith("tress"):
            names = [f"tress.{a.name}" for a in node.names] if node.module == "tress" else [node.module]
            yield from ((node.lineno, name) for name in names)
        elif isinstance(node, ast.Import):
            yield from ((node.lineno, a.name) for a in node.names if a.name.startswith("tress."))


def test_every_module_belongs_to_a_layer():
    top = {p.stem if p.is_file() else p.name for p in PACKAGE.iterdir()
           if (p.suffix == ".py" or (p / "__init__.py").is_file()) and p.stem != "__init__"}
    assert top == set(LAYERS)


def test_no_module_imports_a_layer_above_it():
    upward = []
    for path in PACKAGE.rglob("*.py"):
        here = _layer(".".join(("tress", *path.relative_to(PACKAGE).with_suffix("").parts)))
        if here is None:  # tress/__init__.py: the package's front door, above every layer
            continue
        upward += [f"{path.relative_to(PACKAGE)}:{line} imports {name}"
                   for line, name in _imports(path) if (_layer(name) or 0) > here]
    assert upward == []
