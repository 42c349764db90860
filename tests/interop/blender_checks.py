"""Run by the Python with bpy (tests/python/test_blender.py): blender_checks.py WORKDIR.

Opens what Tress wrote in WORKDIR in Blender the way an artist would (File > Import: USD, PLY,
OBJ, Alembic), exports the imported USD groom again and a hair Curves object made in Blender,
and writes WORKDIR/report.json with what Blender made of each file; every object's points, in
Blender's world frame, go to WORKDIR/<file>.<object>.npy. Only bpy and numpy are needed here.
"""
import json
import sys
from pathlib import Path

import bpy
import numpy as np


def fresh() -> None:
    bpy.ops.wm.read_factory_settings(use_empty=True)


def world_points(obj) -> np.ndarray:
    """(P, 3) float64 points of a Curves or Mesh object in world space."""
    data = obj.data
    items = data.points if obj.type == "CURVES" else data.vertices
    local = np.zeros(len(items) * 3, np.float32)
    items.foreach_get("position" if obj.type == "CURVES" else "co", local)
    matrix = np.array(obj.matrix_world, np.float64)
    return local.reshape(-1, 3).astype(np.float64) @ matrix[:3, :3].T + matrix[:3, 3]


def describe(work: Path, label: str) -> list:
    """Every Curves and Mesh object Blender made from the file `label`."""
    out = []
    for obj in sorted(bpy.data.objects, key=lambda o: o.name):
        if obj.type not in ("CURVES", "MESH"):
            continue
        entry = {"name": obj.name, "type": obj.type}
        if obj.type == "CURVES":
            attributes = obj.data.attributes
            entry.update(curves=len(obj.data.curves), points=len(obj.data.points),
                         attributes={a.name: a.domain for a in attributes})
            if "groom_guide" in attributes:
                entry["groom_guide"] = sorted({v.value for v in attributes["groom_guide"].data})
            if "radius" in attributes:  # the first strand's root, as docs/interop.md says
                entry["root_radius"] = attributes["radius"].data[0].value
        else:
            entry.update(vertices=len(obj.data.vertices), edges=len(obj.data.edges),
                         faces=len(obj.data.polygons))
        if obj.parent is not None:
            entry["parent"] = {"name": obj.parent.name, "type": obj.parent.type,
                               "rotation": list(obj.parent.rotation_euler)}
        np.save(work / f"{label}.{obj.name}.npy", world_points(obj))
        out.append(entry)
    return out


def native_curves(work: Path) -> dict:
    """A hair Curves object made in Blender (3 curves, moved and turned) exported to USD."""
    fresh()
    curves = bpy.data.hair_curves.new("Native")
    curves.add_curves([4, 5, 3])
    rng = np.random.default_rng(3)
    local = np.cumsum(rng.normal(0, 0.02, (12, 3)), axis=0).astype(np.float32)
    curves.attributes["position"].data.foreach_set("vector", local.ravel())
    obj = bpy.data.objects.new("Native", curves)
    bpy.context.scene.collection.objects.link(obj)
    obj.location = (0.1, -0.2, 1.5)
    obj.rotation_euler = (0.3, 0.0, 1.2)
    bpy.context.view_layer.update()
    np.save(work / "native.Native.npy", world_points(obj))
    ok = bpy.ops.wm.usd_export(filepath=str(work / "native.usda")) == {"FINISHED"}
    return {"exported": ok, "counts": [4, 5, 3]}


def main(work: Path) -> None:
    report = {"blender": bpy.app.version_string}
    for label, operator in (("groom.usda", bpy.ops.wm.usd_import), ("groom.ply", bpy.ops.wm.ply_import),
                            ("groom.obj", bpy.ops.wm.obj_import), ("plain.abc", bpy.ops.wm.alembic_import),
                            ("groom.abc", bpy.ops.wm.alembic_import)):
        fresh()
        finished = operator(filepath=str(work / label)) == {"FINISHED"}
        report[label] = {"imported": finished, "objects": describe(work, label)}
        if label == "groom.usda":
            report["blender.usda"] = bpy.ops.wm.usd_export(filepath=str(work / "blender.usda")) == {"FINISHED"}
    report["native.usda"] = native_curves(work)
    (work / "report.json").write_text(json.dumps(report, indent=1))


if __name__ == "__main__":
    main(Path(sys.argv[1]))
