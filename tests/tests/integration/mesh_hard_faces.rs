//! Faces that Booleans make and meshers choke on: corners of zero angle (boundary
//! curves tangent at a vertex), loops that touch themselves, holes nearly touching the
//! outer loop, slivers a tolerance wide, and whole Boolean results built in the kernel
//! (Viviani's window, Steinmetz's bicylinder). Each is meshed within the tolerance,
//! closed where the face is, and within the tessellator's budget.

use knotwork::geometry::{circle, Frame, Plane};
use knotwork::geometry::{CurveGeom, CurveOnSurface, Pcurve, SurfaceGeom};
use knotwork::math::{DVec2, DVec3, Tolerance};
use knotwork::nurbs::NurbsCurve2;
use knotwork::tessellate;
use knotwork::tessellate::{MeshOptions, MeshReport};
use knotwork::topology::check;
use knotwork::topology::mass;
use knotwork::topology::{Coedge, FaceId, LoopId, Model, VertexId};
use std::f64::consts::PI;

fn model() -> Model {
    Model::new(Tolerance::new(1e-7).unwrap())
}

/// A circle in uv from the point `start` on it, about `center`.
fn circle_from(center: DVec2, start: DVec2, clockwise: bool) -> NurbsCurve2 {
    let z = if clockwise { -DVec3::Z } else { DVec3::Z };
    let x = (start - center).normalize();
    let c = circle(
        &Frame::new(
            DVec3::new(center.x, center.y, 0.0),
            z,
            DVec3::new(x.x, x.y, 0.0),
        )
        .unwrap(),
        (start - center).length(),
    )
    .unwrap();
    NurbsCurve2::new(
        c.degree(),
        c.knots().as_slice().to_vec(),
        c.control_points()
            .iter()
            .map(|p| DVec2::new(p.x, p.y))
            .collect(),
        Some(c.weights()),
    )
    .unwrap()
}

fn segment(a: DVec2, b: DVec2) -> NurbsCurve2 {
    NurbsCurve2::new(1, vec![0.0, 0.0, 1.0, 1.0], vec![a, b], None).unwrap()
}

/// One loop of pcurves on `surface`, each an edge on its image `S(c(t))`, consecutive
/// ones sharing their vertex (pcurves starting within the model's tolerance of one
/// point in space share one vertex).
fn add_loop(m: &mut Model, surface: &SurfaceGeom, pcurves: &[NurbsCurve2]) -> LoopId {
    let mut vertices: Vec<VertexId> = Vec::new();
    let mut at: Vec<(DVec3, VertexId)> = Vec::new();
    for pc in pcurves {
        let uv = pc.point(pc.domain().0).unwrap();
        let p = surface.point(uv.x, uv.y).unwrap();
        let v = match at
            .iter()
            .find(|(q, _)| (*q - p).length() <= m.tolerance().get())
        {
            Some(&(_, v)) => v,
            None => {
                let v = m.add_vertex(p).unwrap();
                at.push((p, v));
                v
            }
        };
        vertices.push(v);
    }
    let mut coedges = Vec::new();
    for (k, pc) in pcurves.iter().enumerate() {
        let pcurve: Pcurve = pc.clone().into();
        let c = m.add_curve(CurveGeom::OnSurface(Box::new(CurveOnSurface {
            surface: surface.clone(),
            pcurve: pcurve.clone(),
        })));
        let (a, b) = (vertices[k], vertices[(k + 1) % vertices.len()]);
        let e = m.add_edge(c, pc.domain(), a, b).unwrap();
        coedges.push(Coedge {
            edge: e,
            reversed: false,
            pcurve,
        });
    }
    m.add_loop(coedges).unwrap()
}

fn face(m: &mut Model, surface: SurfaceGeom, loops: &[Vec<NurbsCurve2>]) -> FaceId {
    let ls: Vec<LoopId> = loops.iter().map(|l| add_loop(m, &surface, l)).collect();
    let s = m.add_surface(surface);
    m.add_face(s, ls[0], ls[1..].to_vec(), false).unwrap()
}

/// Meshes `f` at each tolerance: within it, manifold, of Euler characteristic `euler`,
/// the area within a share of the tolerance of the exact one; and the reports.
fn mesh_within(m: &Model, f: FaceId, tolerances: &[f64], euler: i64) -> Vec<MeshReport> {
    let exact = mass::face_area(m, f).unwrap();
    let mut out = Vec::new();
    for &tol in tolerances {
        let mesh = tessellate::mesh_faces(m, &[f], &MeshOptions::new(tol, 0.5).unwrap())
            .unwrap_or_else(|e| panic!("{tol}: {e}"));
        let r = mesh.report(m).unwrap();
        assert!(r.max_deviation <= tol, "{tol}: {r:?}");
        assert_eq!(r.edges_used_more, 0, "{tol}: {r:?}");
        let e = (3 * r.triangles + r.edges_used_once) / 2;
        let chi = r.vertices as i64 - e as i64 + r.triangles as i64;
        assert_eq!(chi, euler, "{tol}: {r:?}");
        let err = (r.area - exact).abs();
        assert!(
            err <= 0.5 * tol * exact.sqrt() * 8.0,
            "{tol}: area {} vs {exact}",
            r.area
        );
        out.push(r);
    }
    out
}

fn plane() -> SurfaceGeom {
    SurfaceGeom::Plane(Plane {
        frame: Frame::WORLD,
    })
}

#[test]
fn a_face_between_two_circles_tangent_at_a_vertex_meshes_within_the_tolerance() {
    // circles of radius 2 and 1 tangent at the origin, the region between them bounded
    // by one loop through the tangent point twice: two corners of zero angle
    let mut m = model();
    let outer = circle_from(DVec2::new(0.0, 2.0), DVec2::ZERO, false);
    let inner = circle_from(DVec2::new(0.0, 1.0), DVec2::ZERO, true);
    let f = face(&mut m, plane(), &[vec![outer, inner]]);
    assert!((mass::face_area(&m, f).unwrap() - 3.0 * PI).abs() < 1e-9);
    // an open disc whose boundary touches itself at one vertex: V - E + F = 1 - 2 + 1
    mesh_within(&m, f, &[0.1, 0.01, 0.001, 1e-4], 0);
}

#[test]
fn tangent_circles_on_a_curved_sheet_mesh_within_the_tolerance() {
    // the same pinched loop in the uv square of a bumpy bicubic sheet, where refinement
    // runs into both zero-angle corners
    let mut m = model();
    let s = SurfaceGeom::Nurbs(knotwork_tests::bumpy_sheet());
    let p = DVec2::new(0.5, 0.1);
    let outer = circle_from(DVec2::new(0.5, 0.5), p, false);
    let inner = circle_from(DVec2::new(0.5, 0.3), p, true);
    let f = face(&mut m, s, &[vec![outer, inner]]);
    mesh_within(&m, f, &[0.01, 0.001], 0);
}

#[test]
fn a_hole_a_hair_from_the_outer_loop_meshes_within_the_tolerance() {
    // a round hole whose rim passes 1e-6 from the square's side: chords of the two cross
    // in uv until they are split down to where the curves are apart
    let mut m = model();
    let s = SurfaceGeom::Nurbs(knotwork_tests::bumpy_sheet());
    let outer = knotwork_tests::rectangle_loop(DVec2::ZERO, DVec2::ONE);
    let r = 0.3;
    let hole = circle_from(
        DVec2::new(0.5, r + 1e-6),
        DVec2::new(0.5 + r, r + 1e-6),
        true,
    );
    let f = face(&mut m, s, &[outer, vec![hole]]);
    mesh_within(&m, f, &[0.01, 0.001], 0);
}

#[test]
fn a_sliver_one_tolerance_wide_meshes_within_it() {
    // a strip 1e-3 wide and 2 long round a cylinder of radius 1, meshed at 1e-3
    let mut m = model();
    let s = SurfaceGeom::Cylinder(knotwork::geometry::Cylinder::new(Frame::WORLD, 1.0).unwrap());
    let (w, l) = (1e-3, 2.0);
    let c = [
        DVec2::new(0.0, 0.0),
        DVec2::new(l, 0.0),
        DVec2::new(l, w),
        DVec2::new(0.0, w),
    ];
    let sides: Vec<NurbsCurve2> = (0..4).map(|k| segment(c[k], c[(k + 1) % 4])).collect();
    let f = face(&mut m, s, &[sides]);
    assert!((mass::face_area(&m, f).unwrap() - l * w).abs() < 1e-12);
    mesh_within(&m, f, &[1e-3, 1e-4], 1);
}

#[test]
fn a_vertex_whose_pcurve_ends_zigzag_a_hair_apart_meshes_within_the_tolerance() {
    // A triangle whose corner at (1, 1) is one vertex reached by three pcurves that
    // disagree by 1e-8 (a short edge from the vertex to itself between them), as exporters
    // write them: the chord leaving the corner passes just under it and crosses the one
    // arriving, 1e-8 from the vertex.
    let mut m = model();
    let (eps, delta) = (1e-9, 1e-8);
    let corner = DVec2::ONE;
    let off = corner - DVec2::new(eps, delta);
    let sides = vec![
        segment(DVec2::ZERO, corner),
        segment(corner, off),
        segment(off, DVec2::new(0.0, off.y)),
        segment(DVec2::new(0.0, off.y), DVec2::ZERO),
    ];
    let f = face(&mut m, plane(), &[sides]);
    let l = m.face(f).unwrap().outer;
    let c = &m.loop_(l).unwrap().coedges[1];
    let short = m.edge(c.edge).unwrap();
    assert_eq!(
        short.start, short.end,
        "the short edge runs from the corner to itself"
    );
    for r in mesh_within(&m, f, &[0.1, 1e-3, 1e-5], 1) {
        assert_eq!(r.vertices, 3, "one node for the corner: {r:?}");
    }
}

/// OCCT's Boolean results (`tests/reference/step_parts.py`), with their closed forms where
/// there are: read, then meshed closed and within the tolerance at each tolerance, the
/// mesh volume within a share of the tolerance times the area of the exact one.
#[test]
fn occt_boolean_results_mesh_closed_within_the_tolerance() {
    // two spheres fused: both less their caps beyond the section circle
    let spheres = {
        let (r1, r2, d) = (3.0f64, 2.0f64, 12.59f64.sqrt());
        let a = (d * d + r1 * r1 - r2 * r2) / (2.0 * d);
        let (h1, h2) = (r1 - a, r2 - (d - a));
        let cap = |r: f64, h: f64| PI * h * h * (3.0 * r - h) / 3.0;
        (
            4.0 * PI * (r1 * r1 + r2 * r2) - 2.0 * PI * (r1 * h1 + r2 * h2),
            4.0 / 3.0 * PI * (r1.powi(3) + r2.powi(3)) - cap(r1, h1) - cap(r2, h2),
        )
    };
    let cases: [(&str, Option<(f64, f64)>); 5] = [
        // Viviani's window: area 8 pi, volume 16 (3 pi - 4) / 9
        ("viviani", Some((8.0 * PI, 16.0 * (3.0 * PI - 4.0) / 9.0))),
        // Steinmetz's bicylinder: area 16 r^2, volume 16 r^3 / 3
        ("crossing_cylinders", Some((16.0, 16.0 / 3.0))),
        // two cylinders of length 4 less their common part: 20 pi - 16, 8 pi - 16 / 3
        (
            "crossing_cylinders_union",
            Some((20.0 * PI - 16.0, 8.0 * PI - 16.0 / 3.0)),
        ),
        ("sphere_box_cut", None),
        ("sphere_union", Some(spheres)),
    ];
    for (name, exact) in cases {
        let path = format!(
            "{}/reference/fixtures/step/{name}.step",
            env!("CARGO_MANIFEST_DIR")
        );
        let text = std::fs::read_to_string(path).unwrap();
        let r = knotwork_io::step::read_step(name, text).unwrap();
        let m = &r.model;
        let faces: Vec<FaceId> = (0..m.counts().faces).map(FaceId::from_index).collect();
        let area: f64 = faces.iter().map(|&f| mass::face_area(m, f).unwrap()).sum();
        let volume: f64 = r
            .solids
            .iter()
            .flat_map(|&s| m.solid(s).unwrap().shells.clone())
            .map(|sh| mass::shell_volume(m, sh).unwrap())
            .sum();
        if let Some((a, v)) = exact {
            assert!((area - a).abs() <= 1e-6 * a, "{name}: area {area} vs {a}");
            assert!(
                (volume - v).abs() <= 1e-6 * v,
                "{name}: volume {volume} vs {v}"
            );
        }
        meshes_closed(m, &faces, &[0.01, 0.001], area, volume, name);
    }
}

/// Meshes `faces` at each tolerance: within it, closed and manifold, the mesh volume
/// within the tolerance times `area` of `volume`, every face within its budget.
fn meshes_closed(
    m: &Model,
    faces: &[FaceId],
    tolerances: &[f64],
    area: f64,
    volume: f64,
    name: &str,
) {
    for &tol in tolerances {
        let mesh = tessellate::mesh_faces(m, faces, &MeshOptions::new(tol, 0.5).unwrap())
            .unwrap_or_else(|e| panic!("{name} at {tol}: {e}"));
        let rep = mesh.report(m).unwrap();
        assert!(rep.max_deviation <= tol, "{name} at {tol}: {rep:?}");
        assert_eq!(
            (rep.edges_used_once, rep.edges_used_more),
            (0, 0),
            "{name} at {tol}"
        );
        assert!(
            (rep.volume - volume).abs() <= tol * area,
            "{name} at {tol}: mesh volume {} vs {volume}",
            rep.volume
        );
        for f in &mesh.groups {
            assert!(f.work.passes <= 48 && f.work.inserted <= f.work.budget);
            assert_eq!(f.work.unmet, 0, "{name} at {tol}: {:?}", f.work);
        }
    }
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(16))]

    /// A round hole tangent to, or a hair's width from, a round outer loop somewhere on
    /// the bumpy sheet: the tessellator returns within its budget (passes and points
    /// counted, not timed) and either meets the tolerance, closed round its two loops,
    /// or says which face it could not mesh and why.
    #[test]
    fn nearly_tangent_loops_mesh_or_say_why_within_the_budget(
        angle in 0.0f64..std::f64::consts::TAU,
        r_outer in 0.25f64..0.45,
        share in 0.2f64..0.8,
        gap_exp in -9.0f64..-1.5,
        tangent in proptest::bool::ANY,
    ) {
        let mut m = model();
        let s = SurfaceGeom::Nurbs(knotwork_tests::bumpy_sheet());
        let c = DVec2::splat(0.5);
        let dir = DVec2::new(angle.cos(), angle.sin());
        let touch = c + dir * r_outer;
        let r_inner = share * r_outer;
        let gap = if tangent { 0.0 } else { 10f64.powf(gap_exp) };
        let inner_c = c + dir * (r_outer - r_inner - gap);
        let outer = circle_from(c, touch, false);
        let f = if tangent {
            let inner = circle_from(inner_c, touch, true);
            face(&mut m, s, &[vec![outer, inner]])
        } else {
            let inner = circle_from(inner_c, inner_c + dir * r_inner, true);
            face(&mut m, s, &[vec![outer], vec![inner]])
        };
        for tol in [0.01, 0.002] {
            match tessellate::mesh_faces(&m, &[f], &MeshOptions::new(tol, 0.5).unwrap()) {
                Ok(mesh) => {
                    let r = mesh.report(&m).unwrap();
                    proptest::prop_assert!(r.max_deviation <= tol, "{:?}", r);
                    proptest::prop_assert_eq!(r.edges_used_more, 0);
                    let e = (3 * r.triangles + r.edges_used_once) / 2;
                    proptest::prop_assert_eq!(r.vertices as i64 - e as i64 + r.triangles as i64, 0);
                    let w = mesh.groups[0].work;
                    proptest::prop_assert!(w.passes <= 48 && w.inserted <= w.budget, "{:?}", w);
                }
                Err(knotwork::Error::Tessellation { face, why }) => {
                    proptest::prop_assert_eq!(face, f.index());
                    proptest::prop_assert!(!tangent && gap < tol, "gap {}: {}", gap, why);
                }
                Err(e) => proptest::prop_assert!(false, "{}", e),
            }
        }
    }
}

/// A pcurve `(u(t), v(t))` over `range` fitted within 1e-12 (the parameter is the edge's
/// own, as a pcurve's must be), from the formula and its derivative.
fn fitted_pcurve(f: impl Fn(f64) -> DVec2, df: impl Fn(f64) -> DVec2, range: (f64, f64)) -> Pcurve {
    let (c, fit) = knotwork::construct::approximate_curve(
        |t| f(t).extend(0.0),
        |t| df(t).extend(0.0),
        range,
        Tolerance::new(1e-12).unwrap(),
    )
    .unwrap();
    assert!(fit.max_error <= 1e-12, "{fit:?}");
    let pts = c.control_points().iter().map(|p| p.truncate()).collect();
    NurbsCurve2::new(c.degree(), c.knots().as_slice().to_vec(), pts, None)
        .unwrap()
        .into()
}

fn line_pcurve(origin: DVec2, direction: DVec2, range: (f64, f64)) -> Pcurve {
    Pcurve::line(origin, direction, range).unwrap()
}

/// One use of an edge by a face: which edge, whether the loop runs it backwards, its
/// pcurve on that face's surface.
type Use = (knotwork::topology::EdgeId, bool, Pcurve);

/// The solid of one closed shell of single-loop faces, checked closed and valid; its
/// area and volume against the closed forms to 1e-9, and its mesh closed and within the
/// tolerance at each tolerance, the face meshes within their budgets.
fn check_built_solid(m: &mut Model, faces: Vec<(SurfaceGeom, Vec<Use>)>, area: f64, volume: f64) {
    let mut ids = Vec::new();
    for (surface, uses) in faces {
        let coedges = uses
            .into_iter()
            .map(|(edge, reversed, pcurve)| Coedge {
                edge,
                reversed,
                pcurve,
            })
            .collect();
        let l = m.add_loop(coedges).unwrap();
        let s = m.add_surface(surface);
        ids.push(m.add_face(s, l, vec![], false).unwrap());
    }
    let shell = m.add_shell(ids.clone()).unwrap();
    assert_eq!(check::check_closed_shell(m, shell).unwrap(), vec![]);
    let a: f64 = ids.iter().map(|&f| mass::face_area(m, f).unwrap()).sum();
    let v = mass::shell_volume(m, shell).unwrap();
    assert!((a - area).abs() <= 1e-9 * area, "area {a} vs {area}");
    assert!(
        (v - volume).abs() <= 1e-9 * volume,
        "volume {v} vs {volume}"
    );
    meshes_closed(m, &ids, &[0.1, 0.01, 0.001], area, volume, "built solid");
}

#[test]
fn viviani_window_built_in_the_kernel_is_valid_exact_and_meshes_closed() {
    // The sphere of radius 2 about the origin within the cylinder of radius 1 about the
    // line x = 1, y = 0. Viviani's curve (2 cos^2 s, sin 2s, 2 sin s) bounds it: a figure
    // eight through both poles with its double point D = (2, 0, 0), where sphere and
    // cylinder touch. With the sphere's x axis along -x, the curve's four arcs are straight
    // in the sphere's (longitude, latitude) plane, and the window is |u - pi| <= |v|:
    // two triangles whose top and bottom sides are the poles. On the cylinder the arcs
    // are v = +-2 sin(u / 2), a lens from D to D round the cylinder.
    let mut m = model();
    let h = std::f64::consts::FRAC_PI_2;
    let sphere = SurfaceGeom::Sphere(
        knotwork::geometry::Sphere::new(Frame::new(DVec3::ZERO, DVec3::Z, -DVec3::X).unwrap(), 2.0)
            .unwrap(),
    );
    let cylinder = SurfaceGeom::Cylinder(
        knotwork::geometry::Cylinder::new(Frame::new(DVec3::X, DVec3::Z, DVec3::X).unwrap(), 1.0)
            .unwrap(),
    );
    let d = m.add_vertex(DVec3::new(2.0, 0.0, 0.0)).unwrap();
    let n = m.add_vertex(DVec3::new(0.0, 0.0, 2.0)).unwrap();
    let s = m.add_vertex(DVec3::new(0.0, 0.0, -2.0)).unwrap();
    // each arc: its s range, ends, sphere pcurve (a line in s), cylinder u offset
    let arcs = [
        (
            (0.0, h),
            d,
            n,
            DVec2::new(PI, 0.0),
            DVec2::new(1.0, 1.0),
            0.0,
        ),
        (
            (h, PI),
            n,
            d,
            DVec2::new(0.0, PI),
            DVec2::new(1.0, -1.0),
            0.0,
        ),
        (
            (PI, 3.0 * h),
            d,
            s,
            DVec2::new(0.0, PI),
            DVec2::new(1.0, -1.0),
            -2.0 * PI,
        ),
        (
            (3.0 * h, 2.0 * PI),
            s,
            d,
            DVec2::new(-PI, -2.0 * PI),
            DVec2::new(1.0, 1.0),
            -2.0 * PI,
        ),
    ];
    let mut on_sphere = Vec::new();
    let mut on_cylinder = Vec::new();
    let mut edges = Vec::new();
    for &(range, a, b, o, dir, shift) in &arcs {
        let pc = line_pcurve(o, dir, range);
        let c = m.add_curve(CurveGeom::OnSurface(Box::new(CurveOnSurface {
            surface: sphere.clone(),
            pcurve: pc.clone(),
        })));
        edges.push(m.add_edge(c, range, a, b).unwrap());
        on_sphere.push(pc);
        on_cylinder.push(fitted_pcurve(
            |t| DVec2::new(2.0 * t + shift, 2.0 * t.sin()),
            |t| DVec2::new(2.0, 2.0 * t.cos()),
            range,
        ));
    }
    // a pole: the degenerate edge along v = +-pi/2, from u0 to u1 (t = +-u)
    let mut pole = |at: VertexId, v: f64, (u0, u1): (f64, f64)| -> Use {
        let sign = (u1 - u0).signum();
        let u = (sign * u0, sign * u1);
        let pc = line_pcurve(DVec2::new(0.0, v), DVec2::new(sign, 0.0), u);
        let c = m.add_curve(CurveGeom::OnSurface(Box::new(CurveOnSurface {
            surface: sphere.clone(),
            pcurve: pc.clone(),
        })));
        (m.add_edge(c, u, at, at).unwrap(), false, pc)
    };
    let north = pole(n, h, (3.0 * h, h));
    let south = pole(s, -h, (h, 3.0 * h));
    let use_of = |k: usize, reversed: bool, pcurves: &[Pcurve]| -> Use {
        (edges[k], reversed, pcurves[k].clone())
    };
    let faces = vec![
        (
            sphere.clone(),
            vec![
                use_of(0, false, &on_sphere),
                north,
                use_of(1, false, &on_sphere),
            ],
        ),
        (
            sphere.clone(),
            vec![
                use_of(3, true, &on_sphere),
                south,
                use_of(2, true, &on_sphere),
            ],
        ),
        (
            cylinder,
            vec![
                use_of(2, false, &on_cylinder),
                use_of(3, false, &on_cylinder),
                use_of(1, true, &on_cylinder),
                use_of(0, true, &on_cylinder),
            ],
        ),
    ];
    check_built_solid(&mut m, faces, 8.0 * PI, 16.0 * (3.0 * PI - 4.0) / 9.0);
}

#[test]
fn steinmetz_bicylinder_built_in_the_kernel_is_valid_exact_and_meshes_closed() {
    // The common part of the cylinders x^2 + z^2 <= 1 (A) and y^2 + z^2 <= 1 (B): four
    // faces, two on each cylinder, bounded by the half ellipses y = +-x through the
    // points (0, 0, +-1) where all four faces meet with one tangent plane. Each face is a
    // lens between v = cos t and v = -cos t in its cylinder's (angle, height) plane.
    let mut m = model();
    let top = m.add_vertex(DVec3::Z).unwrap();
    let bottom = m.add_vertex(-DVec3::Z).unwrap();
    let ellipse = |normal: DVec3, x: DVec3| {
        CurveGeom::Ellipse(
            knotwork::geometry::Ellipse::new(
                Frame::new(DVec3::ZERO, normal, x).unwrap(),
                2f64.sqrt(),
                1.0,
            )
            .unwrap(),
        )
    };
    // (cos t, cos t, sin t) and (cos t, -cos t, sin t)
    let e1 = m.add_curve(ellipse(
        DVec3::new(1.0, -1.0, 0.0),
        DVec3::new(1.0, 1.0, 0.0),
    ));
    let e2 = m.add_curve(ellipse(
        DVec3::new(-1.0, -1.0, 0.0),
        DVec3::new(1.0, -1.0, 0.0),
    ));
    let h = std::f64::consts::FRAC_PI_2;
    let (near, far) = ((-h, h), (h, 3.0 * h));
    // x > 0 halves from the bottom to the top, x < 0 halves from the top to the bottom
    let e1a = m.add_edge(e1, near, bottom, top).unwrap();
    let e1b = m.add_edge(e1, far, top, bottom).unwrap();
    let e2a = m.add_edge(e2, near, bottom, top).unwrap();
    let e2b = m.add_edge(e2, far, top, bottom).unwrap();
    let cylinder = |axis: DVec3, x: DVec3| {
        SurfaceGeom::Cylinder(
            knotwork::geometry::Cylinder::new(Frame::new(DVec3::ZERO, axis, x).unwrap(), 1.0)
                .unwrap(),
        )
    };
    // the pcurve (u0 + rate t, sign cos t), fitted
    let pc = |u0: f64, rate: f64, sign: f64, range: (f64, f64)| {
        fitted_pcurve(
            move |t| DVec2::new(u0 + rate * t, sign * t.cos()),
            move |t| DVec2::new(rate, -sign * t.sin()),
            range,
        )
    };
    // each face's frame puts it at u in [pi/2, 3 pi/2]; its loop runs the lower side
    // left to right, then the upper side back
    let faces = vec![
        (
            cylinder(DVec3::Y, -DVec3::X), // A, x > 0: (-cos u, v, sin u)
            vec![
                (e2a, true, pc(PI, -1.0, -1.0, near)),
                (e1a, false, pc(PI, -1.0, 1.0, near)),
            ],
        ),
        (
            cylinder(DVec3::Y, DVec3::X), // A, x < 0: (cos u, v, -sin u)
            vec![
                (e1b, true, pc(2.0 * PI, -1.0, 1.0, far)),
                (e2b, false, pc(2.0 * PI, -1.0, -1.0, far)),
            ],
        ),
        (
            cylinder(DVec3::X, -DVec3::Y), // B, y > 0: (v, -cos u, -sin u)
            vec![
                (e2b, true, pc(2.0 * PI, -1.0, 1.0, far)),
                (e1a, true, pc(PI, 1.0, 1.0, near)),
            ],
        ),
        (
            cylinder(DVec3::X, DVec3::Y), // B, y < 0: (v, cos u, sin u)
            vec![
                (e1b, false, pc(0.0, 1.0, 1.0, far)),
                (e2a, false, pc(PI, -1.0, 1.0, near)),
            ],
        ),
    ];
    check_built_solid(&mut m, faces, 16.0, 16.0 / 3.0);
}

#[test]
fn tangent_circles_the_property_test_found_mesh_within_the_tolerance() {
    // cases the property test above found: the triangulation plane stretches each axis
    // piecewise linearly, which bent the chords near the tangent point until two crossed
    // there, though they do not in uv; and the tangent point reached by the two circles'
    // pcurves a rounding apart, two nodes where there is one point
    for (angle, r_outer, share) in [
        (4.09853943940241f64, 0.37578408899543847, 0.6082842689261447),
        (2.3028591345709017, 0.4147083206368307, 0.54643621201917),
    ] {
        let mut m = model();
        let s = SurfaceGeom::Nurbs(knotwork_tests::bumpy_sheet());
        let c = DVec2::splat(0.5);
        let dir = DVec2::new(angle.cos(), angle.sin());
        let touch = c + dir * r_outer;
        let r_inner = share * r_outer;
        let outer = circle_from(c, touch, false);
        let inner = circle_from(c + dir * (r_outer - r_inner), touch, true);
        let f = face(&mut m, s, &[vec![outer, inner]]);
        mesh_within(&m, f, &[0.01, 0.002], 0);
    }
}
