"""Alembic (.abc) grooms, written by Blender's bpy in a process of its own (write only).

No maintained Alembic writer installs from PyPI beside numpy 2 (Alembic's own Python binding
is not on PyPI; bpy, Blender as a module, pins numpy < 2 and Python 3.11), so the hairstyle goes
to Blender as the .usda groom (tress.formats.usda), Blender imports it as hair Curves objects
"Strands" and "Guides" and its Alembic exporter writes them: one ICurves per object with the
points and per-vertex widths, in Alembic's Y up, metres. Blender's Alembic exporter writes no
custom attributes, so the groom_* attributes of the .usda (guide flags, root uv, closest guides)
are not in the file; the guides are the curves of the "Guides" object. docs/interop.md.

The Python with bpy is $TRESS_BLENDER_PYTHON, else this interpreter when it has bpy, else the
.venv-blender beside this one (`make venv-blender`).
"""
from __future__ import annotations

import importlib.util
import os
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

from tress.core.hairstyle import DEFAULT_WIDTH, Hairstyle
from tress.formats import usda

ENV = "TRESS_BLENDER_PYTHON"
SCRIPT = Path(__file__).with_name("alembic_bpy.py")  # run as a script by the Python with bpy


def blender_python() -> str:
    """The interpreter that has bpy (see the module docstring); RuntimeError saying how to get
    one when there is none."""
    if os.environ.get(ENV):
        if not os.access(os.environ[ENV], os.X_OK):
            raise RuntimeError(f"{ENV}={os.environ[ENV]} is not an executable Python")
        return os.environ[ENV]
    if importlib.util.find_spec("bpy") is not None:
        return sys.executable
    beside = Path(sys.prefix).parent / ".venv-blender" / "bin" / "python"
    if beside.exists():
        return str(beside)
    raise RuntimeError(f"writing Alembic needs Blender's bpy module (PyPI bpy==4.5.*, Python "
                       f"3.11, numpy < 2): run `make venv-blender` or set {ENV} to a Python "
                       "that has it")


def write_path(target: Path, hairstyle: Hairstyle, path, default_width: float = DEFAULT_WIDTH) -> None:
    """Write `hairstyle` as Alembic to `target` (`path` names the file in errors)."""
    python = blender_python()
    with tempfile.TemporaryDirectory(prefix="tress-abc-") as work:
        groom, out = Path(work) / "groom.usda", Path(work) / "groom.abc"
        with open(groom, "wb") as f:
            usda.write(f, hairstyle, path, default_width)
        done = subprocess.run([python, str(SCRIPT), str(groom), str(out)], capture_output=True,
                              text=True)
        if done.returncode != 0 or not out.exists():
            tail = "\n".join((done.stderr or done.stdout).strip().splitlines()[-5:])
            raise RuntimeError(f"{path}: Blender ({python}) could not write Alembic: {tail}")
        shutil.copyfile(out, target)
