"""Reads a .usda written by `hairmesh export` with Pixar's USD (usd-core) and
prints what the test compares, as JSON: stage metadata, then per
BasisCurves prim its type, counts, points, widths, extent (authored and as
USD computes it) and primvars."""
import json
import sys

from pxr import Usd, UsdGeom

stage = Usd.Stage.Open(sys.argv[1])
report = {
    "up_axis": UsdGeom.GetStageUpAxis(stage),
    "meters_per_unit": UsdGeom.GetStageMetersPerUnit(stage),
    "curves": [],
}
for prim in stage.Traverse():
    if not prim.IsA(UsdGeom.BasisCurves):
        continue
    curves = UsdGeom.BasisCurves(prim)
    points = curves.GetPointsAttr().Get()
    widths = curves.GetWidthsAttr().Get()
    primvars = UsdGeom.PrimvarsAPI(prim)
    st = primvars.GetPrimvar("st")
    color = primvars.GetPrimvar("displayColor")
    report["curves"].append({
        "path": str(prim.GetPath()),
        "type": curves.GetTypeAttr().Get(),
        "wrap": curves.GetWrapAttr().Get(),
        "counts": list(curves.GetCurveVertexCountsAttr().Get()),
        "points": [list(p) for p in points],
        "widths": list(widths),
        "widths_interpolation": curves.GetWidthsInterpolation(),
        "extent": [list(e) for e in curves.GetExtentAttr().Get()],
        "computed_extent": [list(e) for e in UsdGeom.Curves.ComputeExtent(points, widths)],
        "st_interpolation": st.GetInterpolation(),
        "st_count": len(st.Get()),
        "color_interpolation": color.GetInterpolation(),
        "colors": [list(c) for c in color.Get()],
    })
json.dump(report, sys.stdout)
