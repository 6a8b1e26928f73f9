"""Blender (bpy, as a Python module) on hairmesh's USD, for tests/blender.rs.

  blender_usd.py import FILE          import FILE, print its Curves as JSON
  blender_usd.py export FILE OUT...   import FILE, export the scene to each OUT
                                      (.usdc, Blender's default, or .usda)

The JSON (the last line printed): per Curves object its name, curve count, every point's position
in the object's own space (the file's points; Blender puts the up axis and
units in the object's transform) and radius (USD width / 2)."""
import json
import sys

import bpy


def load(path):
    bpy.ops.wm.read_factory_settings(use_empty=True)
    result = bpy.ops.wm.usd_import(filepath=path)
    if result != {"FINISHED"}:
        sys.exit(f"Blender did not import {path}: {result}")


def curves_report():
    report = []
    for obj in bpy.data.objects:
        if obj.type != "CURVES":
            continue
        data = obj.data
        report.append({
            "name": obj.name,
            "curves": len(data.curves),
            "points": [list(p.position) for p in data.points],
            "radii": [p.radius for p in data.points],
        })
    return report


mode, path, *outs = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else sys.argv[1:]
load(path)
if mode == "import":
    # Blender prints its own lines to stdout: the report is the last one.
    print()
    print(json.dumps(curves_report()))
elif mode == "export":
    for out in outs:
        result = bpy.ops.wm.usd_export(filepath=out)
        if result != {"FINISHED"}:
            sys.exit(f"Blender did not export {out}: {result}")
else:
    sys.exit(f"unknown mode {mode!r}")
