"""Writes a groom the way a DCC's USD export would, with Pixar's USD
(usd-core): a Z-up stage in millimetres, an Xform with a translate and a
rotation, a scalp Mesh, a cubic B-spline curve (pinned, varying widths)
and a periodic linear one. Prints, as JSON, where USD itself puts each
curve's first control point in the world (file units), for the test to
compare with hairmesh's reader."""
import json
import sys

from pxr import Gf, Usd, UsdGeom, Vt

stage = Usd.Stage.CreateNew(sys.argv[1])
UsdGeom.SetStageUpAxis(stage, UsdGeom.Tokens.z)
UsdGeom.SetStageMetersPerUnit(stage, 0.001)
root = UsdGeom.Xform.Define(stage, "/groom")
root.AddTranslateOp().Set(Gf.Vec3d(10.0, -20.0, 30.0))
root.AddRotateXYZOp().Set(Gf.Vec3f(0.0, 0.0, 90.0))
scalp = UsdGeom.Mesh.Define(stage, "/groom/scalp")
scalp.CreatePointsAttr([(0, 0, 0), (1, 0, 0), (1, 1, 0)])
scalp.CreateFaceVertexCountsAttr([3])
scalp.CreateFaceVertexIndicesAttr([0, 1, 2])

cubic = UsdGeom.BasisCurves.Define(stage, "/groom/cubic")
cubic.CreateTypeAttr(UsdGeom.Tokens.cubic)
cubic.CreateBasisAttr(UsdGeom.Tokens.bspline)
cubic.CreateWrapAttr(UsdGeom.Tokens.pinned)
cubic.CreateCurveVertexCountsAttr([5, 4])
cubic.CreatePointsAttr(
    [(0, 0, 100), (0, 5, 90), (0, 10, 80), (0, 15, 70), (0, 20, 60),
     (50, 0, 100), (50, 5, 90), (50, 10, 80), (50, 15, 70)]
)
# Varying: USD sizes a pinned curve's varying data as a nonperiodic one's
# (n - 2 values for n points); renderers pad it to the pinned ends.
cubic.CreateWidthsAttr(Vt.FloatArray([0.2, 0.1, 0.05, 0.3, 0.2]))
cubic.SetWidthsInterpolation(UsdGeom.Tokens.varying)
assert cubic.ComputeVaryingDataSize(Usd.TimeCode.Default()) == 5, "USD counts the varying widths so"

loop = UsdGeom.BasisCurves.Define(stage, "/groom/loop")
loop.CreateTypeAttr(UsdGeom.Tokens.linear)
loop.CreateWrapAttr(UsdGeom.Tokens.periodic)
loop.CreateCurveVertexCountsAttr([3])
loop.CreatePointsAttr([(0, 0, 0), (5, 0, 0), (5, 5, 0)])
loop.CreateWidthsAttr(Vt.FloatArray([0.5]))
loop.SetWidthsInterpolation(UsdGeom.Tokens.constant)
stage.GetRootLayer().Save()

roots = []
cache = UsdGeom.XformCache()
for path, first_points in [("/groom/cubic", [0, 5]), ("/groom/loop", [0])]:
    prim = stage.GetPrimAtPath(path)
    world = cache.GetLocalToWorldTransform(prim)
    points = UsdGeom.BasisCurves(prim).GetPointsAttr().Get()
    for i in first_points:
        p = world.Transform(Gf.Vec3d(points[i]))
        roots.append([p[0], p[1], p[2]])
print(json.dumps({"roots": roots}))
