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

FIXTURES = ["curves.json", "surfaces.json", "conics.json"]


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


def occt_version():
    try:
        from OCP.Standard import Standard_Version  # type: ignore
        return str(Standard_Version)
    except Exception:
        import importlib.metadata as md
        return "cadquery-ocp " + md.version("cadquery-ocp")


def write(out):
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    for name, fn in [("curves.json", curves), ("surfaces.json", surfaces), ("conics.json", conics)]:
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
