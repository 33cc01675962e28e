#!/usr/bin/env python3
"""STEP reference parts and the live OCCT side of knotwork's STEP round trip (cadquery
and OCP, pinned in requirements.txt).

usage: step_parts.py OUT_DIR          export the parts as OUT_DIR/step/<name>.step and
                                      OCCT's numbers as OUT_DIR/step_parts.json
       step_parts.py --check A B      compare two step_parts.json (1e-9 relative)
       step_parts.py --import DIR     import every knotwork-written DIR/<name>.step in
                                      OCCT and check it against DIR/manifest.json: read
                                      and transferred, zero messages from the checks of
                                      load and transfer, valid (BRepCheck), area and
                                      volume equal to 1e-6; exit 1 on a failure

The parts cover planes, cylinders, cones (with and without an apex), spheres (whole
and cut, a corner cut away), tori (whole and cut by a box), fillets (cylinders, spheres
and tori between them), holes and a slot, a cylinder cut by a sphere, B-spline faces
from a loft and a sweep, extruded and revolved splines, and an assembly (one part placed
twice, turned).
"""
import json
import math
import sys
from pathlib import Path

# OCCT's reader forces every geometrically closed B-spline surface to be periodic and
# says so (StepToTopoDS_TranslateFace: "pdn to force bsplsurf to be periodic"). It does
# it to its own files of the same faces too (the fixture nurbs_cut_box records it), so
# this one warning says nothing about the file; every other message fails the import.
BENIGN = {"Surface forced to be periodic"}


def parts():
    import cadquery as cq

    out = {}
    out["plate_holes"] = (
        cq.Workplane("XY").box(60, 40, 10, centered=False)
        .faces(">Z").workplane(centerOption="ProjectedOrigin").pushPoints([(15, 20), (40, 25), (48, 12)]).hole(6)
    )
    out["frustum"] = cq.Workplane().add(cq.Solid.makeCone(5, 2, 8))
    out["cone_apex"] = cq.Workplane().add(cq.Solid.makeCone(4, 0, 6))
    out["sphere"] = cq.Workplane().sphere(7)
    out["sphere_cut"] = cq.Workplane().sphere(5).cut(cq.Workplane().box(20, 20, 10).translate((0, 0, 7)))
    out["torus"] = cq.Workplane().add(cq.Solid.makeTorus(12, 3))
    out["filleted_box"] = cq.Workplane().box(20, 16, 10).edges().fillet(2)
    out["loft"] = cq.Workplane("XY").rect(10, 6).workplane(offset=8).circle(4).loft()
    path = cq.Workplane("XZ").spline([(0, 0), (3, 6), (-2, 12), (1, 18)], includeCurrent=False)
    out["sweep"] = cq.Workplane("XY").circle(1.5).sweep(path)
    out["extruded_spline"] = (
        cq.Workplane("XY").spline([(0, 0), (10, 2), (12, 10), (3, 12), (-2, 6)], periodic=True)
        .close().extrude(5)
    )
    out["revolved_spline"] = (
        cq.Workplane("XZ").moveTo(0, 0).lineTo(4, 0)
        .spline([(5, 3), (3, 6), (4, 9)], includeCurrent=True).lineTo(0, 9).close()
        .revolve(360, (0, 0, 0), (0, 1, 0))
    )
    # parts of the kinds real files bring: spheres and tori cut by boxes (loops over
    # seams and through poles), a cylinder cut by a sphere, a slot cut through a plate
    out["sphere_corner_cut"] = cq.Workplane().sphere(5).cut(cq.Workplane().box(6, 6, 6, centered=False))
    out["torus_box_cut"] = (
        cq.Workplane().add(cq.Solid.makeTorus(10, 3))
        .cut(cq.Workplane().box(30, 30, 30, centered=False).translate((0, 0, -15)))
    )
    out["cylinder_sphere_cut"] = cq.Workplane().cylinder(12, 4).cut(cq.Workplane().sphere(3).translate((0, 0, 6)))
    out["slotted_plate"] = cq.Workplane().box(40, 20, 5).faces(">Z").workplane().slot2D(20, 6).cutThruAll()
    # Boolean results with what meshers choke on: Viviani's window (a sphere of radius 2
    # and a cylinder of radius 1 through its centre, tangent inside it, their section
    # edges meeting at a double point), crossing cylinders of equal radii (section
    # ellipses crossing where the surfaces are tangent), a sphere less a box through its
    # pole, two spheres fused
    sphere2 = cq.Solid.makeSphere(2.0, angleDegrees1=-90, angleDegrees2=90)
    out["viviani"] = cq.Workplane().add(sphere2.intersect(cq.Solid.makeCylinder(1.0, 6.0, pnt=cq.Vector(1, 0, -3))))
    out["crossing_cylinders"] = cq.Workplane().add(
        cq.Solid.makeCylinder(1.0, 4.0, pnt=cq.Vector(-2, 0, 0), dir=cq.Vector(1, 0, 0))
        .intersect(cq.Solid.makeCylinder(1.0, 4.0, pnt=cq.Vector(0, -2, 0), dir=cq.Vector(0, 1, 0)))
    )
    out["crossing_cylinders_union"] = cq.Workplane().add(
        cq.Solid.makeCylinder(1.0, 4.0, pnt=cq.Vector(-2, 0, 0), dir=cq.Vector(1, 0, 0))
        .fuse(cq.Solid.makeCylinder(1.0, 4.0, pnt=cq.Vector(0, -2, 0), dir=cq.Vector(0, 1, 0)))
    )
    out["sphere_box_cut"] = cq.Workplane().sphere(3).cut(cq.Workplane().box(2, 2, 8).translate((0.5, 0.5, 2)))
    # the union of two spheres: OCCT writes the smaller sphere's face, less its cap, as a
    # vertex loop at its pole beside the section circle
    out["sphere_union"] = cq.Workplane().sphere(3).union(cq.Workplane().sphere(2).translate((3.5, 0.5, 0.3)))
    shapes = {k: v.val() for k, v in out.items()}
    # an assembly: a plate and one pin part placed twice (moved, and turned about y)
    box = cq.Workplane().box(10, 10, 2)
    pin = cq.Workplane().cylinder(6, 1)
    a = cq.Assembly(name="top")
    a.add(box, name="base")
    a.add(pin, name="pin1", loc=cq.Location((3, 3, 4)))
    a.add(pin, name="pin2", loc=cq.Location((-3, -3, 4), (0, 1, 0), 90))
    shapes["assembly"] = a
    # OCCT's own B-spline faces (a hole's closed one among them): its reader warns on
    # them too, which is why BENIGN holds that one message
    from OCP.BRepBuilderAPI import BRepBuilderAPI_NurbsConvert

    cut = cq.Workplane().box(20, 20, 10).faces(">Z").workplane().hole(6).val()
    shapes["nurbs_cut_box"] = cq.Shape.cast(BRepBuilderAPI_NurbsConvert(cut.wrapped, True).Shape())
    return shapes


def counts(shape):
    from OCP.TopAbs import TopAbs_EDGE, TopAbs_FACE, TopAbs_SOLID, TopAbs_VERTEX
    from OCP.TopExp import TopExp
    from OCP.TopTools import TopTools_IndexedMapOfShape

    n = {}
    for key, t in (("solids", TopAbs_SOLID), ("faces", TopAbs_FACE), ("edges", TopAbs_EDGE),
                   ("vertices", TopAbs_VERTEX)):
        m = TopTools_IndexedMapOfShape()
        TopExp.MapShapes_s(shape, t, m)
        n[key] = m.Extent()
    return n


def props(shape):
    from OCP import Bnd, BRepBndLib, BRepGProp, GProp

    rec = {}
    p = GProp.GProp_GProps()
    BRepGProp.BRepGProp.SurfaceProperties_s(shape, p, 1e-12)
    rec["area"] = p.Mass()
    q = GProp.GProp_GProps()
    BRepGProp.BRepGProp.VolumeProperties_s(shape, q, 1e-12)
    rec["volume"] = q.Mass()
    b = Bnd.Bnd_Box()
    BRepBndLib.BRepBndLib.AddOptimal_s(shape, b, False, False)
    rec["bbox"] = [list(b.CornerMin().Coord()), list(b.CornerMax().Coord())]
    return rec


def fixed_order_props(shape):
    """Area and volume by BRepGProp's fixed-order Gauss on the trimmed faces (no error
    bound asked): a second opinion where its adaptive integration (props, eps 1e-12)
    goes wrong, on a sphere face with holes round both poles and one on its seam
    (boolean_common_box_sphere: 17.33362 adaptive, 17.3415914478386 fixed, against
    the closed form 4 pi 1.2^2 - 6 caps + 6 discs = 17.3415914478157)."""
    from OCP import BRepGProp, GProp

    p = GProp.GProp_GProps()
    BRepGProp.BRepGProp.SurfaceProperties_s(shape, p)
    q = GProp.GProp_GProps()
    BRepGProp.BRepGProp.VolumeProperties_s(shape, q)
    return {"area": p.Mass(), "volume": q.Mass()}


def swept(shape):
    """True when a face lies on a surface of extrusion or revolution."""
    from OCP.BRepAdaptor import BRepAdaptor_Surface
    from OCP.GeomAbs import GeomAbs_SurfaceOfExtrusion, GeomAbs_SurfaceOfRevolution
    from OCP.TopAbs import TopAbs_FACE
    from OCP.TopExp import TopExp_Explorer
    from OCP.TopoDS import TopoDS

    e = TopExp_Explorer(shape, TopAbs_FACE)
    while e.More():
        t = BRepAdaptor_Surface(TopoDS.Face_s(e.Current())).GetType()
        if t in (GeomAbs_SurfaceOfExtrusion, GeomAbs_SurfaceOfRevolution):
            return True
        e.Next()
    return False


def natural_faces_area(shape):
    """The area of a shape whose faces all cover their surfaces' whole parameter boxes,
    by 16-point Gauss on a 16 x 16 grid of cells per face (None for other shapes): a
    second opinion where BRepGProp is unreliable, at poles (the teapot's area moves by
    6e-5 between eps 1e-9, 1e-12 and 1e-14, with error estimates far below that)."""
    import numpy as np
    from OCP.BRep import BRep_Tool
    from OCP.BRepTools import BRepTools
    from OCP.gp import gp_Pnt, gp_Vec
    from OCP.TopAbs import TopAbs_FACE
    from OCP.TopExp import TopExp_Explorer
    from OCP.TopoDS import TopoDS

    x, w = np.polynomial.legendre.leggauss(16)
    total = 0.0
    e = TopExp_Explorer(shape, TopAbs_FACE)
    while e.More():
        f = TopoDS.Face_s(e.Current())
        srf = BRep_Tool.Surface_s(f)
        box = srf.Bounds()
        uv = BRepTools.UVBounds_s(f)
        if any(not math.isfinite(b) or abs(b - c) > 1e-9 * (1 + abs(b)) for b, c in zip(box, uv)):
            return None
        u0, u1, v0, v1 = box
        us, vs = np.linspace(u0, u1, 17), np.linspace(v0, v1, 17)
        p, du, dv = gp_Pnt(), gp_Vec(), gp_Vec()
        for ua, ub in zip(us[:-1], us[1:]):
            for va, vb in zip(vs[:-1], vs[1:]):
                for xi, wi in zip(x, w):
                    u = 0.5 * (ua + ub) + 0.5 * (ub - ua) * xi
                    for xj, wj in zip(x, w):
                        v = 0.5 * (va + vb) + 0.5 * (vb - va) * xj
                        srf.D1(u, v, p, du, dv)
                        total += wi * wj * 0.25 * (ub - ua) * (vb - va) * du.Crossed(dv).Magnitude()
        e.Next()
    return float(total)


def gauss_kronrod_volume(shape):
    """The volume by BRepGProp's Gauss-Kronrod rule, asked for 1e-12: a second opinion
    where its adaptive rule misses on faces of B-spline and extruded surfaces (see
    generate.py's spline_props)."""
    from OCP import BRepGProp, GProp

    q = GProp.GProp_GProps()
    BRepGProp.BRepGProp.VolumePropertiesGK_s(shape, q, 1e-12, False, True)
    return q.Mass()


def trimmed_faces_area(shape):
    """The area of a shape by Green's theorem in each face's parameter plane: the
    integral of |S_u x S_v| over the trimmed domain is the loop integral of G dv, with
    G(u, v) the integral of |S_u x S_v| from the face's least u to u, both by 8-point
    Gauss on every knot span of the pcurves and of the surface (and at least 16 and 4
    pieces). A second opinion where
    BRepGProp's area misses on faces bounded by long B-spline sections (a box less a
    loft: 5e-5 on its planar faces, against their edges' exact Green integral)."""
    import numpy as np
    from OCP.BRep import BRep_Tool
    from OCP.BRepTools import BRepTools
    from OCP.Geom import Geom_BSplineSurface
    from OCP.Geom2d import Geom2d_BSplineCurve
    from OCP.gp import gp_Pnt, gp_Pnt2d, gp_Vec, gp_Vec2d
    from OCP.TopAbs import TopAbs_EDGE, TopAbs_FACE, TopAbs_REVERSED
    from OCP.TopExp import TopExp_Explorer
    from OCP.TopoDS import TopoDS

    x, w = np.polynomial.legendre.leggauss(8)
    p, du, dv = gp_Pnt(), gp_Vec(), gp_Vec()
    q, dq = gp_Pnt2d(), gp_Vec2d()

    def breaks(lo, hi, knots, pieces):
        inner = [k for k in knots if lo < k < hi] if knots is not None else []
        return sorted(set([lo, hi] + inner + list(np.linspace(lo, hi, pieces + 1))))

    total = 0.0
    faces = TopExp_Explorer(shape, TopAbs_FACE)
    while faces.More():
        f = TopoDS.Face_s(faces.Current())
        srf = BRep_Tool.Surface_s(f)
        u_ref = BRepTools.UVBounds_s(f)[0]
        u_knots = None
        if isinstance(srf, Geom_BSplineSurface):
            u_knots = [srf.UKnot(i) for i in range(1, srf.NbUKnots() + 1)]

        def inner(u, v):
            g = 0.0
            b = breaks(min(u_ref, u), max(u_ref, u), u_knots, 4)
            for lo, hi in zip(b[:-1], b[1:]):
                for xi, wi in zip(x, w):
                    srf.D1(0.5 * (lo + hi) + 0.5 * (hi - lo) * xi, v, p, du, dv)
                    g += wi * 0.5 * (hi - lo) * du.Crossed(dv).Magnitude()
            return g if u >= u_ref else -g

        area = 0.0
        edges = TopExp_Explorer(f, TopAbs_EDGE)
        while edges.More():
            e = TopoDS.Edge_s(edges.Current())
            c = BRep_Tool.CurveOnSurface_s(e, f, 0.0, 0.0)
            a, b = BRep_Tool.Range_s(e, f)
            sign = -1.0 if e.Orientation() == TopAbs_REVERSED else 1.0
            knots = None
            if isinstance(c, Geom2d_BSplineCurve):
                knots = [c.Knot(i) for i in range(1, c.NbKnots() + 1)]
            t = breaks(a, b, knots, 16)
            for lo, hi in zip(t[:-1], t[1:]):
                for xi, wi in zip(x, w):
                    c.D1(0.5 * (lo + hi) + 0.5 * (hi - lo) * xi, q, dq)
                    if dq.Y() != 0.0:
                        area += sign * wi * 0.5 * (hi - lo) * inner(q.X(), q.Y()) * dq.Y()
            edges.Next()
        total += abs(area)
        faces.Next()
    return float(total)


def messages(it):
    out = []
    it.Start()
    while it.More():
        c = it.Value()
        out += ["fail: " + str(c.CFail(k)) for k in range(1, c.NbFails() + 1)]
        out += ["warning: " + str(c.CWarning(k)) for k in range(1, c.NbWarnings() + 1)]
        it.Next()
    return out


def import_step(path):
    """OCCT's reading of a STEP file: the shape and every message of its checks."""
    from OCP.IFSelect import IFSelect_RetDone
    from OCP.STEPControl import STEPControl_Reader

    r = STEPControl_Reader()
    status = r.ReadFile(str(path))
    if status != IFSelect_RetDone:
        return None, [f"fail: ReadFile returned {status}"]
    msgs = messages(r.WS().ModelCheckList())
    if r.TransferRoots() < 1:
        msgs.append("fail: nothing transferred")
    msgs += messages(r.WS().TransferReader().TransientProcess().CheckList(False))
    return r.OneShape(), msgs


def write(out):
    import cadquery as cq

    out = Path(out)
    (out / "step").mkdir(parents=True, exist_ok=True)
    cases = []
    for name, shape in parts().items():
        path = out / "step" / f"{name}.step"
        if isinstance(shape, cq.Assembly):
            shape.export(str(path))
        else:
            cq.exporters.export(cq.Workplane().add(shape), str(path))
        # the numbers are OCCT's for the file as it reads it back
        back, msgs = import_step(path)
        rec = {"name": name}
        rec.update(counts(back))
        rec.update(props(back))
        if swept(back):
            # BRepGProp integrates surfaces of extrusion poorly (the extruded spline's
            # side comes out 1.7e-3 short of its arc length times its height, both
            # from OCCT); the same faces as B-splines integrate right
            from OCP.BRepBuilderAPI import BRepBuilderAPI_NurbsConvert

            as_bspline = props(BRepBuilderAPI_NurbsConvert(back, True).Shape())
            rec["area"], rec["volume"] = as_bspline["area"], as_bspline["volume"]
            rec["integrated_as"] = "bspline"
        rec["messages"] = msgs
        cases.append(rec)
        print(f"wrote {path}")
    with open(out / "step_parts.json", "w") as f:
        f.write('{"generator": "tests/reference/step_parts.py", "cases": [\n')
        f.write(",\n".join(json.dumps(c, separators=(",", ":")) for c in cases))
        f.write("\n]}\n")


def close(a, b, rel):
    if isinstance(a, float) or isinstance(b, float):
        return abs(a - b) <= rel * max(1.0, abs(a), abs(b))
    if isinstance(a, list):
        return len(a) == len(b) and all(close(x, y, rel) for x, y in zip(a, b))
    return a == b


def check(a, b, file="step_parts.json", what="step parts"):
    """Compare the cases of two fixture files `file` (1e-9 relative); 1 on a difference."""
    x = {c["name"]: c for c in json.load(open(Path(a) / file))["cases"]}
    y = {c["name"]: c for c in json.load(open(Path(b) / file))["cases"]}
    errs = []
    if x.keys() != y.keys():
        errs.append(f"cases differ: {sorted(x)} vs {sorted(y)}")
    for name in x.keys() & y.keys():
        for k in x[name]:
            if not close(x[name][k], y[name].get(k), 1e-9):
                errs.append(f"{name}.{k}: {x[name][k]!r} vs {y[name].get(k)!r}")
    for e in errs:
        print("DIFFERS", e)
    print(f"{len(errs)} differences between {a} and {b} ({what})")
    return 1 if errs else 0


# knotwork's files whose OCCT reading is known to differ from knotwork's, and why; each
# must still differ (a file that now imports clean comes off the list)
KNOWN_DIFFERENCES = {
    # OCCT reads its own file of this union to 886.90 (its shell "incorrectly oriented,
    # corrected"), knotwork to the closed form 1791.68 (tests/tests/integration/step_deviations.rs),
    # and OCCT reads knotwork's file of it the way it reads its own
    "data_sphere_union_box": "OCCT misreads the sphere's face round both poles",
    # faces bounded by B-splines up to 0.08 mm off their surfaces (those edges keep
    # tolerances of their own): the areas agree, OCCT's volume is 1.6e-6 lower
    "corpus_catia5r19_s1_head_back": "volume of faces whose edges are off their surfaces",
    # edges up to 6e-3 mm off their faces (the file states 5e-3 mm) and no pcurves: OCCT
    # projects knotwork's edges again, and its area and volume come out 2e-6 off
    "corpus_catia5r19_s1_mainbody_back": "area and volume 2e-6 off: edges off their faces",
    "corpus_catia5r19_s1_mainbody_front": "area and volume 2e-6 off: edges off their faces",
    # area and volume agree; OCCT's shape healing reports intersecting edges in a loop
    # whose pcurves knotwork fitted to the file's 0.005 mm
    "corpus_catia5r19_s1_tail_turbine": "OCCT heals edges it finds intersecting",
}


def import_check(d):
    """OCCT imports knotwork's files: the live half of the round trip."""
    from OCP.BRepCheck import BRepCheck_Analyzer

    d = Path(d)
    manifest = json.load(open(d / "manifest.json"))
    bad = 0
    for case in manifest["cases"]:
        name = case["name"]
        shape, msgs = import_step(d / f"{name}.step")
        problems = [m for m in msgs if m.split(": ", 1)[-1] not in BENIGN]
        if shape is not None:
            if not BRepCheck_Analyzer(shape).IsValid():
                problems.append("BRepCheck: not valid")
            p = props(shape)
            n = counts(shape)
            if n["faces"] != case["faces"] or n["solids"] != case["solids"]:
                problems.append(f"counts {n} vs knotwork's {case}")
            off = lambda got, want: abs(got - want) > 1e-6 * max(abs(want), 1e-300)  # noqa: E731
            area_off = off(p["area"], case["area"])
            volume_off = case["volume"] is not None and off(p["volume"], case["volume"])
            fixed = fixed_order_props(shape) if area_off or volume_off else None
            if area_off:
                dense = natural_faces_area(shape)
                if not off(fixed["area"], case["area"]):
                    print(f"       {name}: BRepGProp's adaptive area {p['area']!r}, its fixed-order Gauss {fixed['area']!r}")
                elif dense is not None and not off(dense, case["area"]):
                    print(f"       {name}: BRepGProp's area {p['area']!r}, Gauss on the faces {dense!r}")
                else:
                    trimmed = trimmed_faces_area(shape)
                    if off(trimmed, case["area"]):
                        problems.append(f"area {p['area']!r} (second opinions {fixed['area']!r}, {dense!r}, {trimmed!r}) vs knotwork's {case['area']!r}")
                    else:
                        print(f"       {name}: BRepGProp's area {p['area']!r}, Green's theorem in the faces' parameters {trimmed!r}")
            if volume_off:
                kronrod = gauss_kronrod_volume(shape)
                if not off(fixed["volume"], case["volume"]):
                    print(f"       {name}: BRepGProp's adaptive volume {p['volume']!r}, its fixed-order Gauss {fixed['volume']!r}")
                elif not off(kronrod, case["volume"]):
                    print(f"       {name}: BRepGProp's adaptive volume {p['volume']!r}, its Gauss-Kronrod rule {kronrod!r}")
                else:
                    problems.append(f"volume {p['volume']!r} (second opinions {fixed['volume']!r}, {kronrod!r}) vs knotwork's {case['volume']!r}")
        else:
            problems.append("no shape")
        benign = len(msgs) - len([m for m in msgs if m.split(": ", 1)[-1] not in BENIGN])
        known = KNOWN_DIFFERENCES.get(name)
        if known is not None:
            if problems:
                print(f"known  {name}: {known}" + "".join(f"\n       {m}" for m in problems))
            else:
                print(f"FAILED {name} now imports clean: take it off KNOWN_DIFFERENCES")
                bad += 1
            continue
        status = "ok" if not problems else "FAILED"
        note = f" ({benign} x '{next(iter(BENIGN))}')" if benign else ""
        print(f"{status:6} {name}{note}" + "".join(f"\n       {m}" for m in problems))
        bad += bool(problems)
    total = len(manifest["cases"])
    known = sum(c["name"] in KNOWN_DIFFERENCES for c in manifest["cases"])
    print(f"{total - bad - known} of {total} knotwork files import clean in OCCT, {known} known to differ")
    return 1 if bad else 0


if __name__ == "__main__":
    if len(sys.argv) == 4 and sys.argv[1] == "--check":
        sys.exit(check(sys.argv[2], sys.argv[3]))
    if len(sys.argv) == 3 and sys.argv[1] == "--import":
        sys.exit(import_check(sys.argv[2]))
    if len(sys.argv) != 2:
        print(__doc__)
        sys.exit(2)
    write(sys.argv[1])
