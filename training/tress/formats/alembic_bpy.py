"""Run by a Python that has bpy (tress.formats.alembic): alembic_bpy.py GROOM.usda OUT.abc.

Blender's USD importer makes a hair Curves object of each BasisCurves; its Alembic exporter
writes them. Only bpy is needed here, not tress.
"""
import sys

import bpy


def main(groom: str, out: str) -> None:
    bpy.ops.wm.read_factory_settings(use_empty=True)
    if bpy.ops.wm.usd_import(filepath=groom) != {"FINISHED"}:
        sys.exit(f"Blender could not import {groom}")
    curves = [o for o in bpy.data.objects if o.type == "CURVES"]
    if not curves:
        sys.exit(f"Blender's USD import of {groom} made no Curves object")
    if bpy.ops.wm.alembic_export(filepath=out, selected=False, export_hair=True) != {"FINISHED"}:
        sys.exit(f"Blender could not export {out}")


if __name__ == "__main__":
    main(*sys.argv[1:3])
