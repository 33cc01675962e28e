#!/usr/bin/env python3
"""OCCT reference fixtures for knotwork's NURBS core (OCP, the OpenCascade bindings that
cadquery uses; versions pinned in requirements.txt).

usage: generate.py OUT_DIR        write the fixtures into OUT_DIR
       generate.py --check DIR A B   compare two fixture dirs (1e-12 relative), exit 1 on a difference

Every case is seeded (random.Random(seed)), so a run reproduces the committed fixtures.
Knot vectors are written flat (every knot repeated by its multiplicity), control points
Cartesian, weights separately; derivatives are OCCT's D2 (curves) and D2 (surfaces).
"""
import json
import math
import random
import sys
from pathlib import Path

FIXTURES = ["curves.json", "surfaces.json", "conics.json", "analytic.json", "revolution.json",
            "ruled.json", "extrusion.json", "coons.json", "loft.json", "sweep.json", "brep.json",
            "boolean.json"]


def occ():
    from OCP import Geom, GeomConvert, TColgp, TColStd, gp  # noqa: F401

    return Geom, GeomConvert, TColgp, TColStd, gp


def arr1_pnt(TColgp, gp, pts):
    a = TColgp.TColgp_Array1OfPnt(1, len(pts))
    for i, p in enumerate(pts):
        a.SetValue(i + 1, gp.gp_Pnt(*p))
    return a


def arr1_real(TColStd, vals):
    a = TColStd.TColStd_Array1OfReal(1, len(vals))
    for i, v in enumerate(vals):
        a.SetValue(i + 1, float(v))
    return a


def arr1_int(TColStd, vals):
    a = TColStd.TColStd_Array1OfInteger(1, len(vals))
    for i, v in enumerate(vals):
        a.SetValue(i + 1, int(v))
    return a


def random_knots(rng, degree, count, clamped):
    """Distinct knots and multiplicities for `count` poles: clamped or simple ends,
    interior knots sometimes repeated (up to the degree)."""
    end = degree + 1 if clamped else 1
    interior = count + degree + 1 - 2 * end
    mults = []
    while sum(mults) < interior:
        m = 1 if rng.random() < 0.7 else rng.randint(1, degree)
        mults.append(min(m, interior - sum(mults)))
    mults = [end] + mults + [end]
    vals = [0.0]
    for _ in mults[1:]:
        vals.append(vals[-1] + rng.choice([0.25, 0.5, 0.75, 1.0, 0.3, 1.7]))
    if not clamped:
        # the domain [u_p, u_{n+1}] must be non-empty
        flat = flatten(vals, mults)
        if flat[degree] >= flat[count]:
            return random_knots(rng, degree, count, True)
    return vals, mults


def flatten(vals, mults):
    out = []
    for v, m in zip(vals, mults):
        out += [v] * m
    return out


def curve_record(Geom, TColgp, TColStd, gp, c):
    n = c.NbPoles()
    vals = [c.Knot(i) for i in range(1, c.NbKnots() + 1)]
    mults = [c.Multiplicity(i) for i in range(1, c.NbKnots() + 1)]
    return {
        "degree": c.Degree(),
        "knots": flatten(vals, mults),
        "control_points": [list(c.Pole(i).Coord()) for i in range(1, n + 1)],
        "weights": [c.Weight(i) for i in range(1, n + 1)],
    }


def make_curve(Geom, TColgp, TColStd, gp, degree, pts, weights, vals, mults):
    return Geom.Geom_BSplineCurve(
        arr1_pnt(TColgp, gp, pts),
        arr1_real(TColStd, weights),
        arr1_real(TColStd, vals),
        arr1_int(TColStd, mults),
        degree,
        False,
    )


def evaluations(c, params):
    out = []
    for u in params:
        p = __import__("OCP").gp.gp_Pnt()
        d1 = __import__("OCP").gp.gp_Vec()
        d2 = __import__("OCP").gp.gp_Vec()
        c.D2(u, p, d1, d2)
        out.append({"u": u, "point": list(p.Coord()), "d1": list(d1.Coord()), "d2": list(d2.Coord())})
    return out


def curves():
    Geom, GeomConvert, TColgp, TColStd, gp = occ()
    cases = []
    for seed in range(60):
        rng = random.Random(1000 + seed)
        degree = 1 + seed % 7
        count = degree + 1 + rng.randint(0, 9)
        clamped = seed % 3 != 2
        rational = seed % 2 == 1
        vals, mults = random_knots(rng, degree, count, clamped)
        pts = [[rng.uniform(-10, 10) for _ in range(3)] for _ in range(count)]
        weights = [rng.uniform(0.5, 2.0) if rational else 1.0 for _ in range(count)]
        c = make_curve(Geom, TColgp, TColStd, gp, degree, pts, weights, vals, mults)
        a, b = c.FirstParameter(), c.LastParameter()
        params = sorted({a, b} | {rng.uniform(a, b) for _ in range(6)} | {v for v in vals if a <= v <= b})
        case = {"seed": 1000 + seed, "curve": curve_record(Geom, TColgp, TColStd, gp, c), "clamped": clamped,
                "evaluations": evaluations(c, params)}
        # InsertKnot: one knot, multiplicity 1..degree (added to any existing one)
        u = rng.uniform(a, b)
        m = rng.randint(1, degree)
        ci = c.Copy()
        ci.InsertKnot(u, m, 0.0, True)
        case["insert_knot"] = {"u": u, "times": m, "result": curve_record(Geom, TColgp, TColStd, gp, ci)}
        # InsertKnots: several distinct new knots, multiplicity 1 each
        xs = sorted(rng.uniform(a, b) for _ in range(5))
        cr = c.Copy()
        cr.InsertKnots(arr1_real(TColStd, xs), arr1_int(TColStd, [1] * len(xs)), 0.0, True)
        case["insert_knots"] = {"knots": xs, "result": curve_record(Geom, TColgp, TColStd, gp, cr)}
        # IncreaseDegree by 1..3 (OCCT's limit is 25)
        by = rng.randint(1, 3)
        if clamped:
            ce = c.Copy()
            ce.IncreaseDegree(degree + by)
            case["increase_degree"] = {"degree": degree + by, "result": curve_record(Geom, TColgp, TColStd, gp, ce),
                                       "evaluations": evaluations(ce, params)}
        else:
            # OCCT 7.9's IncreaseDegree on unclamped (non-periodic) curves either raises
            # Standard_OutOfRange or returns poles and knots that do not fit together.
            case["increase_degree"] = {"degree": degree + by, "occt_skipped": "unclamped"}
        cases.append(case)
    return {"generator": "tests/reference/generate.py", "occt": occt_version(), "cases": cases}


def surface_record(s):
    nu, nv = s.NbUPoles(), s.NbVPoles()
    uv = [s.UKnot(i) for i in range(1, s.NbUKnots() + 1)]
    um = [s.UMultiplicity(i) for i in range(1, s.NbUKnots() + 1)]
    vv = [s.VKnot(i) for i in range(1, s.NbVKnots() + 1)]
    vm = [s.VMultiplicity(i) for i in range(1, s.NbVKnots() + 1)]
    return {
        "degree_u": s.UDegree(),
        "degree_v": s.VDegree(),
        "knots_u": flatten(uv, um),
        "knots_v": flatten(vv, vm),
        "control_points": [[list(s.Pole(i, j).Coord()) for j in range(1, nv + 1)] for i in range(1, nu + 1)],
        "weights": [[s.Weight(i, j) for j in range(1, nv + 1)] for i in range(1, nu + 1)],
    }


def surfaces():
    Geom, GeomConvert, TColgp, TColStd, gp = occ()
    cases = []
    for seed in range(35):
        rng = random.Random(5000 + seed)
        p = 1 + seed % 7
        q = 1 + (seed * 3) % 7
        nu = p + 1 + rng.randint(0, 4)
        nv = q + 1 + rng.randint(0, 4)
        clamped = seed % 4 != 3
        rational = seed % 2 == 0
        uvals, umults = random_knots(rng, p, nu, clamped)
        vvals, vmults = random_knots(rng, q, nv, clamped)
        poles = TColgp.TColgp_Array2OfPnt(1, nu, 1, nv)
        ws = TColStd.TColStd_Array2OfReal(1, nu, 1, nv)
        for i in range(nu):
            for j in range(nv):
                poles.SetValue(i + 1, j + 1, gp.gp_Pnt(i + rng.uniform(-0.4, 0.4), j + rng.uniform(-0.4, 0.4),
                                                       rng.uniform(-3, 3)))
                ws.SetValue(i + 1, j + 1, rng.uniform(0.5, 2.0) if rational else 1.0)
        s = Geom.Geom_BSplineSurface(poles, ws, arr1_real(TColStd, uvals), arr1_real(TColStd, vvals),
                                     arr1_int(TColStd, umults), arr1_int(TColStd, vmults), p, q, False, False)
        u0, u1, v0, v1 = s.Bounds()
        us = sorted({u0, u1} | {rng.uniform(u0, u1) for _ in range(3)} | {x for x in uvals if u0 <= x <= u1})
        vs = sorted({v0, v1} | {rng.uniform(v0, v1) for _ in range(3)} | {x for x in vvals if v0 <= x <= v1})
        ev = []
        for u in us:
            for v in vs:
                P = gp.gp_Pnt()
                du, dv, duu, dvv, duv = (gp.gp_Vec() for _ in range(5))
                s.D2(u, v, P, du, dv, duu, dvv, duv)
                ev.append({"u": u, "v": v, "point": list(P.Coord()), "du": list(du.Coord()),
                           "dv": list(dv.Coord()), "duu": list(duu.Coord()), "duv": list(duv.Coord()),
                           "dvv": list(dvv.Coord())})
        case = {"seed": 5000 + seed, "surface": surface_record(s), "clamped": clamped, "evaluations": ev}
        tu = rng.uniform(u0, u1)
        si = s.Copy()
        si.InsertUKnot(tu, 1, 0.0, True)
        tv = rng.uniform(v0, v1)
        si.InsertVKnot(tv, 1, 0.0, True)
        case["insert_knots"] = {"u": tu, "v": tv, "result": surface_record(si)}
        if clamped:
            se = s.Copy()
            se.IncreaseDegree(p + 1, q + 2)
            case["increase_degree"] = {"degree_u": p + 1, "degree_v": q + 2, "result": surface_record(se)}
        else:  # as for curves
            case["increase_degree"] = {"degree_u": p + 1, "degree_v": q + 2, "occt_skipped": "unclamped"}
        cases.append(case)
    return {"generator": "tests/reference/generate.py", "occt": occt_version(), "cases": cases}


def conics():
    """Circles and arcs: OCCT's Geom_Circle points, and its rational B-spline form."""
    Geom, GeomConvert, TColgp, TColStd, gp = occ()
    from OCP.Convert import Convert_ParameterisationType

    cases = []
    for seed in range(12):
        rng = random.Random(9000 + seed)
        c = [rng.uniform(-5, 5) for _ in range(3)]
        n = [rng.uniform(-1, 1) for _ in range(3)]
        r = rng.uniform(0.1, 20)
        sweep = [2 * math.pi, math.pi / 2, math.pi, 3 * math.pi / 2, 0.3, 5.9][seed % 6]
        start = rng.uniform(0, 2 * math.pi) if seed % 6 != 0 else 0.0
        circ = Geom.Geom_Circle(gp.gp_Ax2(gp.gp_Pnt(*c), gp.gp_Dir(*n)), r)
        ax = circ.Position()
        pts = []
        for k in range(9):
            t = start + sweep * k / 8
            pts.append({"angle": t, "point": list(circ.Value(t).Coord())})
        if seed % 6 == 0:
            bs = GeomConvert.GeomConvert.CurveToBSplineCurve_s(circ, Convert_ParameterisationType.Convert_TgtThetaOver2)
        else:
            tc = Geom.Geom_TrimmedCurve(circ, start, start + sweep)
            bs = GeomConvert.GeomConvert.CurveToBSplineCurve_s(tc, Convert_ParameterisationType.Convert_TgtThetaOver2)
        if bs.IsPeriodic():
            bs.SetNotPeriodic()  # the same curve with its flat knots written out
        a, b = bs.FirstParameter(), bs.LastParameter()
        params = [a + (b - a) * k / 10 for k in range(11)]
        cases.append({
            "seed": 9000 + seed,
            "center": c,
            "normal": list(ax.Direction().Coord()),
            "x_axis": list(ax.XDirection().Coord()),
            "radius": r,
            "start": start,
            "sweep": sweep,
            "points": pts,
            "bspline": curve_record(Geom, TColgp, TColStd, gp, bs),
            "bspline_evaluations": evaluations(bs, params),
        })
    return {"generator": "tests/reference/generate.py", "occt": occt_version(), "cases": cases}


def ax3(gp, o, n, x):
    return gp.gp_Ax3(gp.gp_Pnt(*o), gp.gp_Dir(*n), gp.gp_Dir(*x))


def frame_record(a):
    return {"origin": list(a.Location().Coord()), "z": list(a.Direction().Coord()),
            "x": list(a.XDirection().Coord())}


def surface_evals(s, params):
    from OCP import gp
    out = []
    for u, v in params:
        P = gp.gp_Pnt()
        du, dv, duu, dvv, duv = (gp.gp_Vec() for _ in range(5))
        s.D2(u, v, P, du, dv, duu, dvv, duv)
        out.append({"u": u, "v": v, "point": list(P.Coord()), "du": list(du.Coord()), "dv": list(dv.Coord()),
                    "duu": list(duu.Coord()), "duv": list(duv.Coord()), "dvv": list(dvv.Coord())})
    return out


def face_area(surface, u0, u1, v0, v1):
    """BRepGProp area of the face on `surface` over the given bounds (adaptive, asked for
    1e-12), with the relative error OCCT estimates for it."""
    from OCP import BRepBuilderAPI, BRepGProp, GProp
    face = BRepBuilderAPI.BRepBuilderAPI_MakeFace(surface, u0, u1, v0, v1, 1e-7).Face()
    props = GProp.GProp_GProps()
    err = BRepGProp.BRepGProp.SurfaceProperties_s(face, props, 1e-12)
    return props.Mass(), err


def gauss_nodes(n):
    """Gauss-Legendre nodes and weights on [-1, 1] (Golub-Welsch would need numpy; Newton
    on the Legendre recurrence is enough)."""
    xs, ws = [], []
    for i in range(n):
        z = math.cos(math.pi * (i + 0.75) / (n + 0.5))
        for _ in range(100):
            p0, p1 = 1.0, z
            for k in range(2, n + 1):
                p0, p1 = p1, ((2 * k - 1) * z * p1 - (k - 1) * p0) / k
            dp = n * (z * p1 - p0) / (z * z - 1)
            dz = p1 / dp
            z -= dz
            if abs(dz) < 1e-16:
                break
        xs.append(z)
        ws.append(2 / ((1 - z * z) * dp * dp))
    return xs, ws


def span_integral(c, f, n=16, rel=1e-14):
    """Integral over the curve's domain of f(u, P, C'(u)): adaptive n-point Gauss on every
    knot span (a cell is halved until its halves agree with it to `rel` of the span's
    value), so kinks of |f| are resolved."""
    xs, ws = gauss_nodes(n)

    def rule(lo, hi):
        s = 0.0
        for x, w in zip(xs, ws):
            u = 0.5 * (lo + hi) + 0.5 * (hi - lo) * x
            P, V = gp_objs()
            c.D1(u, P, V)
            s += 0.5 * (hi - lo) * w * f(u, P, V)
        return s

    def adapt(lo, hi, whole, tol, depth):
        mid = 0.5 * (lo + hi)
        a, b = rule(lo, mid), rule(mid, hi)
        if abs(a + b - whole) <= tol or depth > 40:
            return a + b
        return adapt(lo, mid, a, tol / 2, depth + 1) + adapt(mid, hi, b, tol / 2, depth + 1)

    total = 0.0
    for i in range(1, c.NbKnots()):
        lo, hi = c.Knot(i), c.Knot(i + 1)
        whole = rule(lo, hi)
        total += adapt(lo, hi, whole, rel * abs(whole) + 1e-300, 0)
    return total


def gp_objs():
    from OCP import gp
    return gp.gp_Pnt(), gp.gp_Vec()


def area_record(area_err):
    return {"area": area_err[0], "area_error": area_err[1]}


def random_bspline(rng, Geom, TColgp, TColStd, gp, degree, count, rational, offset=(0, 0, 0), scale=5.0):
    count = max(count, degree + 1)
    vals, mults = random_knots(rng, degree, count, True)
    pts = [[offset[k] + rng.uniform(-scale, scale) for k in range(3)] for _ in range(count)]
    ws = [rng.uniform(0.5, 2.0) if rational else 1.0 for _ in range(count)]
    return make_curve(Geom, TColgp, TColStd, gp, degree, pts, ws, vals, mults)


def analytic():
    """Plane, cylinder, cone, sphere and torus points and derivatives (OCCT's Geom_*)."""
    Geom, GeomConvert, TColgp, TColStd, gp = occ()
    cases = []
    for seed in range(10):
        rng = random.Random(12000 + seed)
        o = [rng.uniform(-5, 5) for _ in range(3)]
        n = [rng.uniform(-1, 1) for _ in range(3)]
        # any x direction not parallel to n: OCCT keeps its part orthogonal to n
        x = [rng.uniform(-1, 1) for _ in range(3)]
        a = ax3(gp, o, n, x)
        surfs = [
            ("plane", {}, Geom.Geom_Plane(a)),
            ("cylinder", {"radius": rng.uniform(0.5, 5)}, None),
            ("cone", {"radius": rng.uniform(0.5, 5), "semi_angle": rng.uniform(0.1, 1.2)}, None),
            ("sphere", {"radius": rng.uniform(0.5, 5)}, None),
            ("torus", {"major": rng.uniform(3, 6), "minor": rng.uniform(0.5, 2.5)}, None),
        ]
        for kind, prm, srf in surfs:
            if kind == "cylinder":
                srf = Geom.Geom_CylindricalSurface(a, prm["radius"])
            elif kind == "cone":
                srf = Geom.Geom_ConicalSurface(a, prm["semi_angle"], prm["radius"])
            elif kind == "sphere":
                srf = Geom.Geom_SphericalSurface(a, prm["radius"])
            elif kind == "torus":
                srf = Geom.Geom_ToroidalSurface(a, prm["major"], prm["minor"])
            params = [(rng.uniform(0, 2 * math.pi), rng.uniform(-1.5, 1.5)) for _ in range(6)]
            cases.append({"seed": 12000 + seed, "kind": kind, "frame": frame_record(srf.Position()),
                          **prm, "evaluations": surface_evals(srf, params)})
    return {"generator": "tests/reference/generate.py", "occt": occt_version(), "cases": cases}


def revolution():
    """Geom_SurfaceOfRevolution of B-spline profiles: points, and BRepGProp face areas."""
    Geom, GeomConvert, TColgp, TColStd, gp = occ()
    cases = []
    for seed in range(10):
        rng = random.Random(13000 + seed)
        degree = 1 + seed % 4
        # a profile in the xz plane, away from the z axis (x in [1, 6])
        count = degree + 1 + rng.randint(0, 5)
        vals, mults = random_knots(rng, degree, count, True)
        pts = [[rng.uniform(1, 6), 0.0, rng.uniform(-4, 4)] for _ in range(count)]
        ws = [rng.uniform(0.5, 2.0) if seed % 2 else 1.0 for _ in range(count)]
        prof = make_curve(Geom, TColgp, TColStd, gp, degree, pts, ws, vals, mults)
        axis = gp.gp_Ax1(gp.gp_Pnt(0, 0, 0), gp.gp_Dir(0, 0, 1))
        srf = Geom.Geom_SurfaceOfRevolution(prof, axis)
        angle = [2 * math.pi, math.pi / 2, 2.0, 4.5][seed % 4]
        a, b = prof.FirstParameter(), prof.LastParameter()
        params = [(rng.uniform(0, angle), rng.uniform(a, b)) for _ in range(12)]
        cases.append({"seed": 13000 + seed, "profile": curve_record(Geom, TColgp, TColStd, gp, prof),
                      "axis": {"origin": [0.0, 0.0, 0.0], "direction": [0.0, 0.0, 1.0]}, "angle": angle,
                      "evaluations": surface_evals(srf, params), **area_record(face_area(srf, 0.0, angle, a, b))})
    return {"generator": "tests/reference/generate.py", "occt": occt_version(), "cases": cases}


def ruled():
    """GeomFill::Surface (ruled B-spline surface) between two B-spline curves."""
    Geom, GeomConvert, TColgp, TColStd, gp = occ()
    from OCP import GeomFill
    cases = []
    for seed in range(10):
        rng = random.Random(14000 + seed)
        c1 = random_bspline(rng, Geom, TColgp, TColStd, gp, 1 + seed % 4, 5 + seed % 3, seed % 2 == 1)
        c2 = random_bspline(rng, Geom, TColgp, TColStd, gp, 1 + (seed * 2) % 5, 4 + seed % 4, seed % 3 == 1,
                            offset=(0, 0, 6))
        srf = GeomFill.GeomFill.Surface_s(c1, c2)
        u0, u1, v0, v1 = srf.Bounds()
        params = [(rng.uniform(u0, u1), rng.uniform(v0, v1)) for _ in range(12)]
        cases.append({"seed": 14000 + seed, "c1": curve_record(Geom, TColgp, TColStd, gp, c1),
                      "c2": curve_record(Geom, TColgp, TColStd, gp, c2), "bounds": [u0, u1, v0, v1],
                      "evaluations": surface_evals(srf, params)})
    return {"generator": "tests/reference/generate.py", "occt": occt_version(), "cases": cases}


def extrusion():
    """Geom_SurfaceOfLinearExtrusion: v is the distance along the unit direction."""
    Geom, GeomConvert, TColgp, TColStd, gp = occ()
    cases = []
    for seed in range(10):
        rng = random.Random(15000 + seed)
        c = random_bspline(rng, Geom, TColgp, TColStd, gp, 1 + seed % 5, 6, seed % 2 == 0)
        d = [rng.uniform(-1, 1) for _ in range(3)]
        length = rng.uniform(1, 10)
        srf = Geom.Geom_SurfaceOfLinearExtrusion(c, gp.gp_Dir(*d))
        a, b = c.FirstParameter(), c.LastParameter()
        params = [(rng.uniform(a, b), rng.uniform(0, length)) for _ in range(12)]
        # BRepGProp reports ~1e-16 error here yet misses the area of C0 (degree 1) curves
        # by up to 14%; so the reference is also integrated span by span over OCCT's own
        # derivatives: area = length * sum over knot spans of the integral of |C'(u) x d|.
        rec = area_record(face_area(srf, a, b, 0.0, length))
        rec = {"area_brepgprop": rec["area"], "area_brepgprop_error": rec["area_error"],
               "area_gauss": length * span_integral(c, lambda u, P, V: V.Crossed(gp.gp_Vec(gp.gp_Dir(*d))).Magnitude())}
        cases.append({"seed": 15000 + seed, "curve": curve_record(Geom, TColgp, TColStd, gp, c),
                      "direction": list(gp.gp_Dir(*d).Coord()), "length": length,
                      "evaluations": surface_evals(srf, params), **rec})
    return {"generator": "tests/reference/generate.py", "occt": occt_version(), "cases": cases}


def coons():
    """GeomFill_BSplineCurves in Coons style from four boundary curves."""
    Geom, GeomConvert, TColgp, TColStd, gp = occ()
    from OCP import GeomFill
    cases = []
    for seed in range(8):
        rng = random.Random(16000 + seed)
        corners = [[0, 0, rng.uniform(-1, 1)], [4, 0, rng.uniform(-1, 1)], [4, 3, rng.uniform(-1, 1)],
                   [0, 3, rng.uniform(-1, 1)]]

        def edge(p, q, k):
            inner = [[p[i] + (q[i] - p[i]) * t + (rng.uniform(-0.5, 0.5) if i == 2 else 0)
                      for i in range(3)] for t in (0.3, 0.7)]
            pts = [p] + inner + [q]
            deg = 1 + k % 3
            n = len(pts)
            if deg >= n:
                deg = n - 1
            vals, mults = random_knots(rng, deg, n, True)
            return make_curve(Geom, TColgp, TColStd, gp, deg, pts, [1.0] * n, vals, mults)

        # OCCT's boundary order: c1 (v=0), c2 (u=1), c3 (v=1, reversed), c4 (u=0, reversed)
        e = [edge(corners[0], corners[1], seed), edge(corners[1], corners[2], seed + 1),
             edge(corners[3], corners[2], seed + 2), edge(corners[0], corners[3], seed)]
        r3 = e[2].Reversed()
        r4 = e[3].Reversed()
        fill = GeomFill.GeomFill_BSplineCurves(e[0], e[1], r3, r4, GeomFill.GeomFill_CoonsStyle)
        srf = fill.Surface()
        u0, u1, v0, v1 = srf.Bounds()
        # OCCT's Coons style blends the control nets (GeomFill_Coons on poles), which is
        # not the bilinearly blended Coons surface inside; both interpolate the boundaries,
        # so the boundary points are the comparable ones, interior ones are kept for record.
        ts = [k / 10 for k in range(11)]
        params = ([(u0 + (u1 - u0) * t, v) for t in ts for v in (v0, v1)]
                  + [(u, v0 + (v1 - v0) * t) for t in ts for u in (u0, u1)])
        params += [(rng.uniform(u0, u1), rng.uniform(v0, v1)) for _ in range(6)]
        cases.append({"seed": 16000 + seed, "v0": curve_record(Geom, TColgp, TColStd, gp, e[0]),
                      "u1": curve_record(Geom, TColgp, TColStd, gp, e[1]),
                      "v1": curve_record(Geom, TColgp, TColStd, gp, e[2]),
                      "u0": curve_record(Geom, TColgp, TColStd, gp, e[3]), "bounds": [u0, u1, v0, v1],
                      "evaluations": surface_evals(srf, params)})
    return {"generator": "tests/reference/generate.py", "occt": occt_version(), "cases": cases}


def shape_area(shape):
    """BRepGProp area of every face of a shape, with OCCT's error estimate."""
    from OCP import BRepGProp, GProp
    props = GProp.GProp_GProps()
    err = BRepGProp.BRepGProp.SurfaceProperties_s(shape, props, 1e-12)
    return props.Mass(), err


def wire_of(curve):
    from OCP import BRepBuilderAPI
    edge = BRepBuilderAPI.BRepBuilderAPI_MakeEdge(curve).Edge()
    return BRepBuilderAPI.BRepBuilderAPI_MakeWire(edge).Wire()


def loft():
    """BRepOffsetAPI_ThruSections (smooth, not solid) through B-spline sections."""
    Geom, GeomConvert, TColgp, TColStd, gp = occ()
    from OCP import BRepOffsetAPI
    from OCP.Convert import Convert_ParameterisationType
    cases = []
    for seed in range(6):
        rng = random.Random(17000 + seed)
        kind = ["cone", "general"][seed % 2]
        sections = []
        if kind == "cone":
            # coaxial circles, radius linear in height: a frustum whatever the interpolant
            for k in range(2 + seed // 2):
                z = 2.0 * k
                r = 1.0 + 0.5 * k
                circ = Geom.Geom_Circle(gp.gp_Ax2(gp.gp_Pnt(0, 0, z), gp.gp_Dir(0, 0, 1)), r)
                bs = GeomConvert.GeomConvert.CurveToBSplineCurve_s(circ, Convert_ParameterisationType.Convert_QuasiAngular)
                bs = GeomConvert.GeomConvert.CurveToBSplineCurve_s(circ, Convert_ParameterisationType.Convert_TgtThetaOver2)
                if bs.IsPeriodic():
                    bs.SetNotPeriodic()
                sections.append(bs)
        else:
            # compatible sections (one knot vector) varying smoothly from one to the next,
            # so OCCT's reparametrization does not change which points correspond
            deg = 2 + seed % 2
            vals, mults = random_knots(rng, deg, 6, True)
            phase = rng.uniform(0, 1)
            for k in range(3 + seed % 3):
                pts = [[1.5 * i, 0.6 * math.sin(0.7 * k + 0.9 * i + phase), 3.0 * k + 0.3 * math.cos(i + k)]
                       for i in range(6)]
                sections.append(make_curve(Geom, TColgp, TColStd, gp, deg, pts, [1.0] * 6, vals, mults))
        ts = BRepOffsetAPI.BRepOffsetAPI_ThruSections(False, False, 1e-6)
        for c in sections:
            ts.AddWire(wire_of(c))
        try:
            ts.Build()
            area, err = shape_area(ts.Shape())
        except Exception as e:  # OCCT cannot loft some random sections; record that
            print(f"loft seed {17000 + seed}: OCCT failed ({type(e).__name__})", file=sys.stderr)
            continue
        cases.append({"seed": 17000 + seed, "kind": kind,
                      "sections": [curve_record(Geom, TColgp, TColStd, gp, c) for c in sections],
                      "area": area, "area_error": err})
    return {"generator": "tests/reference/generate.py", "occt": occt_version(), "cases": cases}


def sweep():
    """BRepOffsetAPI_MakePipe of a circle along a spine: a tube, area 2 pi r L exactly."""
    Geom, GeomConvert, TColgp, TColStd, gp = occ()
    from OCP import BRepOffsetAPI
    from OCP.Convert import Convert_ParameterisationType
    cases = []
    for seed in range(4):
        rng = random.Random(18000 + seed)
        r = 0.3 + 0.1 * seed
        # a gentle spine (curvature well below 1/r): interpolating a wavy line
        pts = [[3.0 * k, rng.uniform(-0.2, 0.2), rng.uniform(-0.2, 0.2)] for k in range(5)]
        spine = random_knots(rng, 3, 5, True)
        spine = make_curve(Geom, TColgp, TColStd, gp, 3, pts, [1.0] * 5, *spine)
        P, V = gp_objs()
        spine.D1(spine.FirstParameter(), P, V)
        circ = Geom.Geom_Circle(gp.gp_Ax2(P, gp.gp_Dir(V)), r)
        prof = GeomConvert.GeomConvert.CurveToBSplineCurve_s(circ, Convert_ParameterisationType.Convert_TgtThetaOver2)
        if prof.IsPeriodic():
            prof.SetNotPeriodic()
        pipe = BRepOffsetAPI.BRepOffsetAPI_MakePipe(wire_of(spine), wire_of(prof))
        pipe.Build()
        area, err = shape_area(pipe.Shape())
        length = span_integral(spine, lambda u, P, V: V.Magnitude())
        cases.append({"seed": 18000 + seed, "radius": r, "spine": curve_record(Geom, TColgp, TColStd, gp, spine),
                      "profile": curve_record(Geom, TColgp, TColStd, gp, prof), "spine_length": length,
                      "area": area, "area_error": err})
    return {"generator": "tests/reference/generate.py", "occt": occt_version(), "cases": cases}


def occt_version():
    try:
        from OCP.Standard import Standard_Version  # type: ignore
        return str(Standard_Version)
    except Exception:
        import importlib.metadata as md
        return "cadquery-ocp " + md.version("cadquery-ocp")


def props_record(shape, volume=True):
    """Area (and volume, centroid) by BRepGProp, asked for 1e-12, with OCCT's own error
    estimates; the bounding box by BRepBndLib's optimal box (no gap)."""
    from OCP import BRepGProp, GProp, Bnd, BRepBndLib
    rec = {}
    p = GProp.GProp_GProps()
    rec["area_error"] = BRepGProp.BRepGProp.SurfaceProperties_s(shape, p, 1e-12)
    rec["area"] = p.Mass()
    if volume:
        q = GProp.GProp_GProps()
        rec["volume_error"] = BRepGProp.BRepGProp.VolumeProperties_s(shape, q, 1e-12)
        rec["volume"] = q.Mass()
        rec["centroid"] = list(q.CentreOfMass().Coord())
    b = Bnd.Bnd_Box()
    BRepBndLib.BRepBndLib.AddOptimal_s(shape, b, False, False)
    lo, hi = b.CornerMin(), b.CornerMax()
    rec["bbox"] = [list(lo.Coord()), list(hi.Coord())]
    return rec


def spline_props(shape):
    """Area and volume where faces lie on extruded B-splines, on which BRepGProp's
    default integration misses by 4e-5 (a prism of a wavy profile: area 6840.8461
    against its caps and perimeter's 6840.5826, volume 24650.4147 against the profile's
    area times its height, 24650.9734). With every surface converted to a B-spline
    (BRepBuilderAPI_NurbsConvert) the area is right, and the Gauss-Kronrod volume rule
    gives the volume to 1e-15; the default rule's centroid is kept."""
    from OCP import BRepBuilderAPI, BRepGProp, GProp
    nurbs = BRepBuilderAPI.BRepBuilderAPI_NurbsConvert(shape, True).Shape()
    p = GProp.GProp_GProps()
    area_error = BRepGProp.BRepGProp.SurfaceProperties_s(nurbs, p, 1e-12)
    q = GProp.GProp_GProps()
    volume_error = BRepGProp.BRepGProp.VolumePropertiesGK_s(nurbs, q, 1e-12, False, True)
    return {"area": p.Mass(), "area_error": area_error, "volume": q.Mass(),
            "volume_error": volume_error}


def brep():
    """Faces and solids built the same way in knotwork: BRepGProp area, volume and
    centroid, and the optimal bounding box."""
    from OCP import (BRepBuilderAPI, BRepPrimAPI, BRepLib, Geom, Geom2d, TColgp, TColStd,
                     gp, GC)
    cases = []
    # the mesh_trimmed face: bicubic 8 x 8 sheet, three clockwise circle holes in uv
    p = TColgp.TColgp_Array2OfPnt(1, 8, 1, 8)
    for i in range(8):
        for j in range(8):
            p.SetValue(i + 1, j + 1, gp.gp_Pnt(10.0 * i / 7, 10.0 * j / 7,
                                               1.5 * math.sin(0.9 * i) * math.cos(0.7 * j)))
    k = arr1_real(TColStd, [0.0, 0.2, 0.4, 0.6, 0.8, 1.0])
    m = arr1_int(TColStd, [4, 1, 1, 1, 1, 4])
    srf = Geom.Geom_BSplineSurface(p, k, k, m, m, 3, 3)
    holes = [[0.3, 0.3, 0.12], [0.7, 0.35, 0.10], [0.5, 0.72, 0.15]]
    mf = BRepBuilderAPI.BRepBuilderAPI_MakeFace(srf, 1e-7)
    for (x, y, r) in holes:
        ax = gp.gp_Ax22d(gp.gp_Pnt2d(x, y), gp.gp_Dir2d(1, 0), gp.gp_Dir2d(0, -1))
        c = Geom2d.Geom2d_Circle(gp.gp_Circ2d(ax, r))
        e = BRepBuilderAPI.BRepBuilderAPI_MakeEdge(c, srf).Edge()
        mf.Add(BRepBuilderAPI.BRepBuilderAPI_MakeWire(e).Wire())
    face = mf.Face()
    BRepLib.BRepLib.BuildCurves3d_s(face)
    rec = {"name": "trimmed_sheet", "holes": holes}
    rec.update(props_record(face, volume=False))
    cases.append(rec)
    # primitives
    prims = [
        ("box_10_20_30", BRepPrimAPI.BRepPrimAPI_MakeBox(10.0, 20.0, 30.0).Shape()),
        ("cylinder_r5_h20", BRepPrimAPI.BRepPrimAPI_MakeCylinder(5.0, 20.0).Shape()),
        ("cone_r3_h4", BRepPrimAPI.BRepPrimAPI_MakeCone(3.0, 0.0, 4.0).Shape()),
        ("sphere_r10", BRepPrimAPI.BRepPrimAPI_MakeSphere(10.0).Shape()),
        ("torus_R10_r3", BRepPrimAPI.BRepPrimAPI_MakeTorus(10.0, 3.0).Shape()),
    ]
    for name, shape in prims:
        rec = {"name": name}
        rec.update(props_record(shape))
        cases.append(rec)
    # a plate with holes, extruded: 60 x 40 rectangle, circles (x, y, r), height 10
    plate_holes = [[15.0, 20.0, 6.0], [45.0, 20.0, 6.0], [30.0, 18.0, 3.0]]
    poly = BRepBuilderAPI.BRepBuilderAPI_MakePolygon(
        gp.gp_Pnt(0, 0, 0), gp.gp_Pnt(60, 0, 0), gp.gp_Pnt(60, 40, 0), gp.gp_Pnt(0, 40, 0), True)
    mf = BRepBuilderAPI.BRepBuilderAPI_MakeFace(poly.Wire(), True)
    for (x, y, r) in plate_holes:
        circ = gp.gp_Circ(gp.gp_Ax2(gp.gp_Pnt(x, y, 0), gp.gp_Dir(0, 0, -1)), r)
        e = BRepBuilderAPI.BRepBuilderAPI_MakeEdge(circ).Edge()
        mf.Add(BRepBuilderAPI.BRepBuilderAPI_MakeWire(e).Wire())
    prism = BRepPrimAPI.BRepPrimAPI_MakePrism(mf.Face(), gp.gp_Vec(0, 0, 10)).Shape()
    rec = {"name": "plate_with_holes", "holes": plate_holes}
    rec.update(props_record(prism))
    cases.append(rec)
    return {"generator": "tests/reference/generate.py", "occt": occt_version(), "cases": cases}


def booleans():
    """OCCT's Booleans (BRepAlgoAPI) of primitives, the reference of knotwork's: volume,
    area, solid and face counts, validity, and the face count after unifying coplanar
    pieces (ShapeUpgrade's UnifySameDomain: a box union sharing a face has 6 faces, not
    10). Each operand is a primitive with its placement, so knotwork builds the same
    solids; a difference is the first operand minus all the others, an intersection
    the common part of all."""
    from OCP import BRepAlgoAPI, BRepPrimAPI, BRepCheck, ShapeUpgrade, TopAbs, TopExp, gp
    from OCP.TopTools import TopTools_ListOfShape

    def box(lo, hi):
        return {"type": "box", "min": lo, "max": hi}

    def cyl(o, z, r, h, xdir=None):
        d = {"type": "cylinder", "origin": o, "axis": z, "radius": r, "height": h}
        if xdir is not None:
            # the frame's x axis: where the seam lies
            d["xdir"] = xdir
        return d

    def sph(c, r, axis=None, xdir=None):
        d = {"type": "sphere", "center": c, "radius": r}
        if axis is not None:
            # the poles' axis and the seam's side
            d["axis"], d["xdir"] = axis, xdir
        return d

    def cone(o, z, r1, r2, h):
        return {"type": "cone", "origin": o, "axis": z, "radius1": r1, "radius2": r2, "height": h}

    def tor(c, z, big, small):
        return {"type": "torus", "center": c, "axis": z, "major": big, "minor": small}

    def bspline(d):
        # a fixture curve (flat knots) as OCCT's curve
        from OCP import Geom, TColgp, TColStd
        vals, mults = [], []
        for k in d["knots"]:
            if vals and k == vals[-1]:
                mults[-1] += 1
            else:
                vals.append(k)
                mults.append(1)
        weights = d.get("weights") or [1.0] * len(d["control_points"])
        return make_curve(Geom, TColgp, TColStd, gp, d["degree"], d["control_points"], weights, vals, mults)

    def wire(curves):
        from OCP import BRepBuilderAPI
        w = BRepBuilderAPI.BRepBuilderAPI_MakeWire()
        for c in curves:
            w.Add(BRepBuilderAPI.BRepBuilderAPI_MakeEdge(bspline(c)).Edge())
        return w.Wire()

    def shape(d):
        t = d["type"]
        if t in ("union", "difference", "intersection"):
            # a Boolean operand: the result of an earlier operation
            inner = [shape(o) for o in d["operands"]]
            return boolean(t, inner[0], inner[1:])
        if t == "step":
            # one of OCCT's own STEP parts, as its reader reads it
            from OCP.STEPControl import STEPControl_Reader
            r = STEPControl_Reader()
            r.ReadFile(str(Path(__file__).parent / "fixtures" / "step" / d["file"]))
            r.TransferRoots()
            return r.OneShape()
        if t == "extruded":
            from OCP import BRepBuilderAPI
            face = BRepBuilderAPI.BRepBuilderAPI_MakeFace(wire(d["loops"][0]), True)
            for hole in d["loops"][1:]:
                face.Add(wire(hole))
            return BRepPrimAPI.BRepPrimAPI_MakePrism(face.Face(), gp.gp_Vec(*d["vector"])).Shape()
        if t == "revolved":
            from OCP import BRepBuilderAPI
            # lines and circular arcs as OCCT's lines and circles, so its sweep makes the
            # same analytic sides as knotwork's (planes, cylinders, cones, spheres, tori)
            w = BRepBuilderAPI.BRepBuilderAPI_MakeWire()
            for c in d["profile"]:
                pts = c["control_points"]
                if c["degree"] == 1 and len(pts) == 2:
                    e = BRepBuilderAPI.BRepBuilderAPI_MakeEdge(gp.gp_Pnt(*pts[0]), gp.gp_Pnt(*pts[1]))
                else:
                    from OCP.GC import GC_MakeArcOfCircle
                    b = bspline(c)
                    mid = b.Value(0.5 * (b.FirstParameter() + b.LastParameter()))
                    arc = GC_MakeArcOfCircle(gp.gp_Pnt(*pts[0]), mid, gp.gp_Pnt(*pts[-1])).Value()
                    e = BRepBuilderAPI.BRepBuilderAPI_MakeEdge(arc)
                w.Add(e.Edge())
            face = BRepBuilderAPI.BRepBuilderAPI_MakeFace(w.Wire(), True).Face()
            a = d["axis"]
            ax = gp.gp_Ax1(gp.gp_Pnt(*a["origin"]), gp.gp_Dir(*a["direction"]))
            return BRepPrimAPI.BRepPrimAPI_MakeRevol(face, ax, d["angle"]).Shape()
        if t == "lofted":
            from OCP import BRepOffsetAPI
            # ruled between the sections (degree 1 across them): one exact surface, the
            # same in both kernels
            loft = BRepOffsetAPI.BRepOffsetAPI_ThruSections(True, True)
            for c in d["sections"]:
                loft.AddWire(wire([c]))
            loft.Build()
            return loft.Shape()
        if t == "box":
            return BRepPrimAPI.BRepPrimAPI_MakeBox(gp.gp_Pnt(*d["min"]), gp.gp_Pnt(*d["max"])).Shape()
        if t == "sphere":
            if "axis" in d:
                ax = gp.gp_Ax2(gp.gp_Pnt(*d["center"]), gp.gp_Dir(*d["axis"]), gp.gp_Dir(*d["xdir"]))
                return BRepPrimAPI.BRepPrimAPI_MakeSphere(ax, d["radius"]).Shape()
            return BRepPrimAPI.BRepPrimAPI_MakeSphere(gp.gp_Pnt(*d["center"]), d["radius"]).Shape()
        if t == "torus":
            ax = gp.gp_Ax2(gp.gp_Pnt(*d["center"]), gp.gp_Dir(*d["axis"]))
            return BRepPrimAPI.BRepPrimAPI_MakeTorus(ax, d["major"], d["minor"]).Shape()
        ax = gp.gp_Ax2(gp.gp_Pnt(*d["origin"]), gp.gp_Dir(*d["axis"]))
        if "xdir" in d:
            ax = gp.gp_Ax2(gp.gp_Pnt(*d["origin"]), gp.gp_Dir(*d["axis"]), gp.gp_Dir(*d["xdir"]))
        if t == "cylinder":
            return BRepPrimAPI.BRepPrimAPI_MakeCylinder(ax, d["radius"], d["height"]).Shape()
        return BRepPrimAPI.BRepPrimAPI_MakeCone(ax, d["radius1"], d["radius2"], d["height"]).Shape()

    def count(s, kind):
        m = TopExp.TopExp_Explorer(s, kind)
        n = 0
        while m.More():
            n += 1
            m.Next()
        return n

    def boolean(op, first, others):
        algo = {"union": BRepAlgoAPI.BRepAlgoAPI_Fuse, "difference": BRepAlgoAPI.BRepAlgoAPI_Cut,
                "intersection": BRepAlgoAPI.BRepAlgoAPI_Common}[op]()
        args, tools = TopTools_ListOfShape(), TopTools_ListOfShape()
        args.Append(first)
        for s in others:
            tools.Append(s)
        algo.SetArguments(args)
        algo.SetTools(tools)
        algo.Build()
        if not algo.IsDone():
            raise RuntimeError(f"OCCT's {op} failed")
        return algo.Shape()

    def run(op, operands):
        shapes = [shape(d) for d in operands]
        if op == "intersection":
            # OCCT's Common with several tools is the first operand with the union of the
            # tools: the intersection of all is taken one operand at a time
            result = shapes[0]
            for s in shapes[1:]:
                result = boolean(op, result, [s])
        else:
            # the first operand with (or without) all the others, in one operation
            result = boolean(op, shapes[0], shapes[1:])
        rec = {"solids": count(result, TopAbs.TopAbs_SOLID),
               "faces": count(result, TopAbs.TopAbs_FACE),
               "valid": BRepCheck.BRepCheck_Analyzer(result).IsValid()}
        # coplanar pieces of one surface merged, as the face count a user expects
        # (UnifySameDomain also merges equal spheres about other centres, which breaks
        # the result: then there is no such count)
        unify = ShapeUpgrade.ShapeUpgrade_UnifySameDomain(result, True, True, False)
        unify.Build()
        unified = unify.Shape()
        ok = BRepCheck.BRepCheck_Analyzer(unified).IsValid()
        rec["faces_unified"] = count(unified, TopAbs.TopAbs_FACE) if ok else None
        spline = any(d["type"] in ("extruded", "lofted", "step") for d in operands)
        if rec["solids"] > 0:
            rec.update(props_record(result))
            if spline:
                rec.update(spline_props(result))
        # B-spline operands have no closed-form volume: OCCT's, to check knotwork builds
        # the same solid
        if spline:
            rec["operand_volumes"] = [spline_props(s)["volume"] for s in shapes]
        elif any(d["type"] in ("union", "difference", "intersection", "revolved") for d in operands):
            # an operand that is an earlier result or a revolved profile: its volume by
            # OCCT, to check knotwork builds the same operand
            rec["operand_volumes"] = [props_record(s)["volume"] for s in shapes]
        return rec

    z = [0.0, 0.0, 1.0]
    x = [1.0, 0.0, 0.0]
    y = [0.0, 1.0, 0.0]
    plate = box([0.0, 0.0, 0.0], [100.0, 100.0, 5.0])
    grid = [cyl([5.0 + 10.0 * i, 5.0 + 10.0 * j, -1.0], z, 2.0, 7.0) for i in range(10) for j in range(10)]
    def curve(degree, knots, pts, weights=None):
        c = {"degree": degree, "knots": knots, "control_points": pts}
        if weights:
            c["weights"] = weights
        return c

    def line(a, b):
        return curve(1, [0, 0, 1, 1], [a, b])

    def quarter(a, corner, b):
        return curve(2, [0, 0, 0, 1, 1, 1], [a, corner, b], [1, math.sqrt(0.5), 1])

    # a plate outlined by lines, quarter circles and a wavy cubic B-spline edge
    wavy = {"type": "extruded", "vector": [0.0, 0.0, 10.0], "loops": [[
        line([6, 0, 0], [54, 0, 0]), quarter([54, 0, 0], [60, 0, 0], [60, 6, 0]),
        line([60, 6, 0], [60, 34, 0]), quarter([60, 34, 0], [60, 40, 0], [54, 40, 0]),
        curve(3, [0, 0, 0, 0, 0.5, 1, 1, 1, 1], [[54, 40, 0], [42, 46, 0], [30, 36, 0], [18, 46, 0], [6, 40, 0]]),
        quarter([6, 40, 0], [0, 40, 0], [0, 34, 0]), line([0, 34, 0], [0, 6, 0]),
        quarter([0, 6, 0], [0, 0, 0], [6, 0, 0])]]}
    # a ruled loft from a circle to a closed cubic B-spline, a rounded square
    square = [[2, 0, 3], [2, 2, 3], [0, 2, 3], [-2, 2, 3], [-2, 0, 3], [-2, -2, 3], [0, -2, 3], [2, -2, 3], [2, 0, 3]]
    r = 1.5
    ring = [[r, 0, -1], [r, r, -1], [0, r, -1], [-r, r, -1], [-r, 0, -1], [-r, -r, -1], [0, -r, -1], [r, -r, -1], [r, 0, -1]]
    w = math.sqrt(0.5)
    loft = {"type": "lofted", "sections": [
        curve(2, [0, 0, 0, 0.25, 0.25, 0.5, 0.5, 0.75, 0.75, 1, 1, 1], ring, [1, w, 1, w, 1, w, 1, w, 1]),
        curve(3, [0, 0, 0, 0, 0.2, 0.3, 0.5, 0.7, 0.8, 1, 1, 1, 1], square)]}
    # a ruled tube from a circle to a rounded square, upright through the plate's wavy
    # edge: B-spline against B-spline
    def moved(pts, dx, dy, z):
        return [[p[0] + dx, p[1] + dy, z] for p in pts]

    tube = {"type": "lofted", "sections": [
        curve(2, loft["sections"][0]["knots"], moved(ring, 30, 41, -2), [1, w, 1, w, 1, w, 1, w, 1]),
        curve(3, loft["sections"][1]["knots"], moved(square, 30, 41, 12))]}
    def revolved(profile, angle, origin=(0.0, 0.0, 0.0), direction=(0.0, 0.0, 1.0)):
        # a closed profile of (r, h) points joined by lines, or by an arc where a point
        # is ("arc", centre, end): turned about the axis from the xz half-plane x > 0
        curves, at = [], profile[0]
        for p in profile[1:] + [profile[0]]:
            if p[0] == "arc":
                (cr, ch), (er, eh) = p[1], p[2]
                a0 = math.atan2(at[1] - ch, at[0] - cr)
                a1 = math.atan2(eh - ch, er - cr)
                sweep = a1 - a0
                while sweep <= -math.pi:
                    sweep += 2 * math.pi
                while sweep > math.pi:
                    sweep -= 2 * math.pi
                rad = math.hypot(at[0] - cr, at[1] - ch)
                # one rational quadratic span: the corner where the end tangents meet
                half = 0.5 * sweep
                mid = a0 + half
                k = rad / math.cos(half)
                corner = [cr + k * math.cos(mid), 0.0, ch + k * math.sin(mid)]
                curves.append(curve(2, [0, 0, 0, 1, 1, 1], [[at[0], 0.0, at[1]], corner, [er, 0.0, eh]],
                                    [1, math.cos(half), 1]))
                at = (er, eh)
            elif tuple(p) != tuple(at):
                curves.append(line([at[0], 0.0, at[1]], [p[0], 0.0, p[1]]))
                at = p
        return {"type": "revolved", "axis": {"origin": list(origin), "direction": list(direction)},
                "angle": angle, "profile": curves}

    washer = revolved([(2.0, 0.0), (4.0, 0.0), (4.0, 3.0), (2.0, 3.0)], 2 * math.pi)
    # a cylinder with a hemispherical dome, against the axis
    knob = revolved([(0.0, 0.0), (3.0, 0.0), (3.0, 2.0), ("arc", (0.0, 2.0), (0.0, 5.0))], 2 * math.pi)
    # half a ring torus: a circle of radius 1 about (4, 0), as two half circles
    half_ring = revolved([(3.0, 0.0), ("arc", (4.0, 0.0), (4.0, -1.0)), ("arc", (4.0, 0.0), (5.0, 0.0)),
                          ("arc", (4.0, 0.0), (4.0, 1.0)), ("arc", (4.0, 0.0), (3.0, 0.0))], math.pi)
    # a countersunk drill: a shank of radius 1, a 45-degree cone to radius 2 at h = 0
    drill = revolved([(0.0, -5.0), (1.0, -5.0), (1.0, -1.0), (2.0, 0.0), (2.0, 1.0), (0.0, 1.0)], 2 * math.pi)
    quarter_washer = revolved([(2.0, 0.0), (4.0, 0.0), (4.0, 1.0), (2.0, 1.0)], 0.5 * math.pi)
    specs = [
        ("fuse_boxes_sharing_a_face", "union", [box([0, 0, 0], [1, 1, 1]), box([1, 0, 0], [2, 1, 1])]),
        ("fuse_boxes_overlapping", "union", [box([0, 0, 0], [2, 2, 2]), box([1, 0.5, -1], [3, 1.5, 1])]),
        ("fuse_boxes_coplanar_tops", "union", [box([0, 0, 0], [2, 2, 1]), box([1, 1, 0], [3, 3, 1])]),
        ("common_boxes_overlapping", "intersection", [box([0, 0, 0], [2, 2, 2]), box([1, 0.5, -1], [3, 1.5, 1])]),
        ("common_boxes_touching", "intersection", [box([0, 0, 0], [1, 1, 1]), box([1, 0, 0], [2, 1, 1])]),
        ("cut_box_box_corner", "difference", [box([0, 0, 0], [2, 2, 2]), box([1, 1, 1], [3, 3, 3])]),
        ("cut_slot_in_two", "difference", [box([0, 0, 0], [3, 1, 1]), box([1, -1, -1], [2, 2, 2])]),
        ("cut_box_inner_void", "difference", [box([0, 0, 0], [3, 3, 3]), box([1, 1, 1], [2, 2, 2])]),
        ("cut_through_hole", "difference", [box([0, 0, 0], [4, 4, 2]), cyl([2, 2, -1], z, 1.0, 4.0)]),
        ("cut_blind_hole", "difference", [box([0, 0, 0], [4, 4, 2]), cyl([2, 2, 1], z, 1.0, 2.0)]),
        ("fuse_boss", "union", [box([0, 0, 0], [4, 4, 2]), cyl([2, 2, 2], z, 1.0, 1.5)]),
        ("fuse_boss_sunk", "union", [box([0, 0, 0], [4, 4, 2]), cyl([2, 2, 1], z, 1.0, 2.5)]),
        ("cut_tangent_cylinder", "difference", [box([0, 0, 0], [4, 4, 2]), cyl([1, 2, -1], z, 1.0, 4.0)]),
        ("common_box_sphere", "intersection", [box([0, 0, 0], [2, 2, 2]), sph([1, 1, 1], 1.2)]),
        ("cut_box_sphere_corner", "difference", [box([0, 0, 0], [2, 2, 2]), sph([2, 2, 2], 1.0)]),
        ("fuse_spheres", "union", [sph([0, 0, 0], 2.0), sph([3, 0, 0], 2.0)]),
        ("common_spheres_lens", "intersection", [sph([0, 0, 0], 2.0), sph([3, 0, 0], 2.0)]),
        ("cut_sphere_sphere", "difference", [sph([0, 0, 0], 2.0), sph([3, 0, 0], 2.0)]),
        ("common_spheres_touching", "intersection", [sph([0, 0, 0], 1.0), sph([2, 0, 0], 1.0)]),
        ("cut_sphere_pole_on_box", "difference", [box([-2, -2, -2], [2, 2, 1]), sph([0, 0, 2], 1.0)]),
        ("common_steinmetz", "intersection", [cyl([0, 0, -3], z, 1.0, 6.0), cyl([-3, 0, 0], x, 1.0, 6.0)]),
        ("common_cylinders_unequal", "intersection", [cyl([0, 0, -3], z, 1.0, 6.0), cyl([-3, 0, 0], x, 0.6, 6.0)]),
        ("common_tricylinder", "intersection", [cyl([0, 0, -3], z, 1.0, 6.0), cyl([-3, 0, 0], x, 1.0, 6.0),
                                                cyl([0, -3, 0], y, 1.0, 6.0)]),
        ("fuse_crossing_cylinders", "union", [cyl([0, 0, -3], z, 1.0, 6.0), cyl([-3, 0, 0], x, 1.0, 6.0)]),
        ("cut_box_cone_countersink", "difference", [box([-3, -3, -2], [3, 3, 0]), cone([0, 0, -1], z, 0.5, 1.5, 1.0)]),
        ("common_cone_cylinder", "intersection", [cone([0, 0, 0], z, 2.0, 0.0, 4.0), cyl([0, 0, -1], z, 1.0, 6.0)]),
        ("cut_box_torus", "difference", [box([-5, -5, -1], [5, 5, 1]), tor([0, 0, 1], z, 3.0, 1.0)]),
        ("common_torus_box_half", "intersection", [tor([0, 0, 0], z, 3.0, 1.0), box([-5, -5, 0], [5, 5, 5])]),
        ("cut_sphere_cylinder_coaxial", "difference", [sph([0, 0, 0], 2.0), cyl([0, 0, -3], z, 1.0, 6.0)]),
        # faces of two operands on one cylinder or sphere, their seams apart
        ("fuse_cylinders_coaxial", "union", [cyl([0, 0, 0], z, 1.0, 2.0), cyl([0, 0, 1], z, 1.0, 2.0, [0, 1, 0])]),
        ("common_cylinders_coaxial", "intersection",
         [cyl([0, 0, 0], z, 1.0, 2.0), cyl([0, 0, 1], z, 1.0, 2.0, [-1, 1, 0])]),
        ("fuse_plate_hole_rod", "union",
         [{"type": "difference", "operands": [box([-2, -2, 0], [2, 2, 1]), cyl([0, 0, -1], z, 1.0, 3.0)]},
          cyl([0, 0, -2], z, 1.0, 4.0, [0, -1, 0])]),
        ("common_spheres_equal", "intersection", [sph([0, 0, 0], 1.5), sph([0, 0, 0], 1.5, [1, 1, 1], [1, -1, 0])]),
        ("cut_sphere_hemisphere", "difference",
         [sph([0, 0, 0], 1.5),
          {"type": "intersection", "operands": [sph([0, 0, 0], 1.5, [0, 1, 0], [1, 0, 0]), box([-2, -2, 0], [2, 2, 2])]}]),
        ("common_wavy_prism_box", "intersection", [wavy, box([-5, -5, 2], [65, 42, 8])]),
        ("cut_wavy_prism_cross_hole", "difference", [wavy, cyl([30, 30, 5], y, 2.0, 30.0)]),
        # a slab on the prism's top: the B-spline side meets the slab's bottom along its
        # top edge, the top cap lies on it
        ("fuse_wavy_prism_slab_on_top", "union", [wavy, box([-5, -5, 10], [65, 50, 12])]),
        ("cut_box_loft", "difference", [box([-3, -3, 0], [3, 3, 2]), loft]),
        ("fuse_wavy_prism_tube", "union", [wavy, tube]),
        # OCCT's STEP of a 20 x 16 x 10 box with its edges filleted at radius 2 (cylinders,
        # and spheres at the corners), drilled through a corner's fillets
        ("cut_step_filleted_box_drill", "difference",
         [{"type": "step", "file": "filleted_box.step"}, cyl([8.5, 6.5, -6], z, 1.0, 12.0)]),
        # OCCT's STEP of a loft from a 10 x 6 rectangle to a circle of radius 4 (B-spline
        # faces), with a ball
        ("common_step_loft_ball", "intersection",
         [{"type": "step", "file": "loft.step"}, sph([0, 0, 4], 4.5)]),
        # revolved profiles: their sides on planes, cylinders, cones, spheres and tori
        ("cut_revolved_washer_box", "difference", [washer, box([0, 0, 1], [5, 5, 5])]),
        ("fuse_revolved_knob_pin", "union", [knob, cyl([-5, 0, 1], x, 0.5, 10.0)]),
        ("common_revolved_half_ring_box", "intersection", [half_ring, box([-6, -6, -2], [6, 2, 0.5])]),
        ("cut_box_revolved_countersunk_drill", "difference", [box([-3, -3, -3], [3, 3, 0]), drill]),
        ("fuse_revolved_quarter_washer_box", "union", [quarter_washer, box([2, -2, 0], [4, 0, 1])]),
        ("drill_plate_100", "difference", [plate] + grid),
    ]
    cases = []
    for name, op, operands in specs:
        rec = {"name": name, "operation": op, "operands": operands}
        rec.update(run(op, operands))
        cases.append(rec)
    return {"generator": "tests/reference/generate.py", "occt": occt_version(), "cases": cases}


def write(out):
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    for name, fn in [("curves.json", curves), ("surfaces.json", surfaces), ("conics.json", conics),
                     ("analytic.json", analytic), ("revolution.json", revolution), ("ruled.json", ruled),
                     ("extrusion.json", extrusion), ("coons.json", coons), ("loft.json", loft),
                     ("sweep.json", sweep), ("brep.json", brep), ("boolean.json", booleans)]:
        doc = fn()
        with open(out / name, "w") as f:
            # one case per line: compact, yet a diff still points at the case
            head = {k: v for k, v in doc.items() if k != "cases"}
            f.write(json.dumps(head)[:-1] + ', "cases": [\n')
            f.write(",\n".join(json.dumps(c, separators=(",", ":")) for c in doc["cases"]))
            f.write("\n]}\n")
        print(f"wrote {out / name}")


def close(a, b, path, errs, rel=1e-12):
    if isinstance(a, dict) and isinstance(b, dict):
        if a.keys() != b.keys():
            errs.append(f"{path}: keys differ")
            return
        for k in a:
            close(a[k], b[k], f"{path}.{k}", errs, rel)
    elif isinstance(a, list) and isinstance(b, list):
        if len(a) != len(b):
            errs.append(f"{path}: length {len(a)} vs {len(b)}")
            return
        for i, (x, y) in enumerate(zip(a, b)):
            close(x, y, f"{path}[{i}]", errs, rel)
    elif isinstance(a, float) or isinstance(b, float):
        if abs(a - b) > rel * max(1.0, abs(a), abs(b)):
            errs.append(f"{path}: {a!r} vs {b!r}")
    elif a != b:
        errs.append(f"{path}: {a!r} vs {b!r}")


def check(a, b):
    errs = []
    for name in FIXTURES:
        with open(Path(a) / name) as f:
            x = json.load(f)
        with open(Path(b) / name) as f:
            y = json.load(f)
        x.pop("occt", None)
        y.pop("occt", None)
        close(x, y, name, errs)
    for e in errs[:50]:
        print("DIFFERS", e)
    print(f"{len(errs)} differences between {a} and {b}")
    return 1 if errs else 0


if __name__ == "__main__":
    if len(sys.argv) == 4 and sys.argv[1] == "--check":
        sys.exit(check(sys.argv[2], sys.argv[3]))
    if len(sys.argv) != 2:
        print(__doc__)
        sys.exit(2)
    write(sys.argv[1])
