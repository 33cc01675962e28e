import cadquery as cq
part = cq.Workplane("XY").box(20, 20, 10, centered=False).faces(">Z").workplane().center(10, 10).hole(6)
cq.exporters.export(part, "cut_box_cylinder.step")
