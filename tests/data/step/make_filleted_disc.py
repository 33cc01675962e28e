# A disc (radius 10, height 4) with both rims filleted (radius 1.5), exported by OCCT:
# each fillet is a band round a torus, bounded by a FACE_BOUND marked reversed whose
# seam's pcurves pair with the uses as listed. The closed forms (Pappus) decide.
import cadquery as cq
part = cq.Workplane().cylinder(4, 10).edges().fillet(1.5)
cq.exporters.export(part, "filleted_disc.step")
