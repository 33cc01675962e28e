# OCCT-written STEP files of primitives, for the reader's tests (run with cadquery):
#   python make_primitives.py
import cadquery as cq
from OCP.BRepBuilderAPI import BRepBuilderAPI_NurbsConvert

cq.exporters.export(cq.Workplane().sphere(5), "sphere_r5.step")
cq.exporters.export(cq.Workplane().add(cq.Solid.makeTorus(10, 2)), "torus_R10_r2.step")
cq.exporters.export(cq.Workplane().add(cq.Solid.makeCone(5, 2, 8)), "frustum_r5_r2_h8.step")
# the cut box with every face converted to B-splines (rational circles in the hole)
part = cq.Workplane("XY").box(20, 20, 10).faces(">Z").workplane().hole(6).val()
nurbs = BRepBuilderAPI_NurbsConvert(part.wrapped, True).Shape()
cq.exporters.export(cq.Workplane().add(cq.Shape.cast(nurbs)), "nurbs_cut_box.step")
