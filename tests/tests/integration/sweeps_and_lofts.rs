//! Hermite and Ferguson patches, lofts, sweeps and parametric-curve approximations.

use knotwork::construct::*;
use knotwork::geometry::*;
use knotwork::math::{DVec3, Tolerance};
use knotwork::nurbs::{interpolate, NurbsCurve3, Parametrization};
use knotwork::Error;
use knotwork_tests::samples;
use std::f64::consts::{PI, TAU};

fn tol(t: f64) -> Tolerance {
    Tolerance::new(t).unwrap()
}

#[test]
fn hermite_patch_matches_its_corner_data() {
    let mk = |p: [f64; 3], du: [f64; 3], dv: [f64; 3], tw: [f64; 3]| HermiteCorner {
        point: DVec3::from_array(p),
        du: DVec3::from_array(du),
        dv: DVec3::from_array(dv),
        twist: DVec3::from_array(tw),
    };
    let c = [
        [
            mk([0., 0., 0.], [1., 0., 0.5], [0., 1., 0.], [0.2, 0., 0.1]),
            mk([0., 1., 0.3], [1., 0.2, 0.], [0., 1., -0.5], [0., 0., 0.]),
        ],
        [
            mk([1., 0., 0.2], [1., 0., -0.3], [0.1, 1., 0.], [0., 0.3, 0.]),
            mk([1., 1., 1.], [0.8, 0., 0.], [0., 1.2, 0.2], [-0.1, 0., 0.4]),
        ],
    ];
    let s = hermite_patch(c).unwrap();
    for i in 0..2 {
        for j in 0..2 {
            let d = s.derivatives(i as f64, j as f64, 2).unwrap();
            let k = &c[i][j];
            assert!((d[0][0] - k.point).length() < 1e-14);
            assert!((d[1][0] - k.du).length() < 1e-13);
            assert!((d[0][1] - k.dv).length() < 1e-13);
            assert!(
                (d[1][1] - k.twist).length() < 1e-12,
                "{} vs {}",
                d[1][1],
                k.twist
            );
        }
    }
}

#[test]
fn ferguson_surface_interpolates_with_zero_twists() {
    let (nu, nv) = (4, 3);
    let pt = |i: usize, j: usize| {
        DVec3::new(
            i as f64,
            j as f64,
            (i as f64 * 0.7).sin() * (j as f64).cos(),
        )
    };
    let points: Vec<Vec<DVec3>> = (0..nu)
        .map(|i| (0..nv).map(|j| pt(i, j)).collect())
        .collect();
    let du: Vec<Vec<DVec3>> = (0..nu)
        .map(|i| {
            (0..nv)
                .map(|j| DVec3::new(1.0, 0.0, 0.7 * (i as f64 * 0.7).cos() * (j as f64).cos()))
                .collect()
        })
        .collect();
    let dv: Vec<Vec<DVec3>> = (0..nu)
        .map(|i| {
            (0..nv)
                .map(|j| DVec3::new(0.0, 1.0, -(i as f64 * 0.7).sin() * (j as f64).sin()))
                .collect()
        })
        .collect();
    let s = ferguson_surface(&points, &du, &dv).unwrap();
    for i in 0..nu {
        for j in 0..nv {
            let d = s.derivatives(i as f64, j as f64, 2).unwrap();
            assert!((d[0][0] - points[i][j]).length() < 1e-13);
            assert!((d[1][0] - du[i][j]).length() < 1e-12);
            assert!((d[0][1] - dv[i][j]).length() < 1e-12);
            assert!(d[1][1].length() < 1e-12, "twist {}", d[1][1]);
        }
    }
    assert!(ferguson_surface(&points[..1], &du[..1], &dv[..1]).is_err());
    assert!(ferguson_surface(&points, &du[..2], &dv).is_err());
}

#[test]
fn lofts_pass_through_their_sections() {
    let secs: Vec<NurbsCurve3> = (0..5)
        .map(|k| {
            let z = k as f64 * 2.0;
            let r = 1.0 + 0.3 * (k as f64).sin();
            circle(
                &Frame::new(DVec3::new(0.1 * k as f64, 0.0, z), DVec3::Z, DVec3::X).unwrap(),
                r,
            )
            .unwrap()
        })
        .collect();
    let s = loft(&secs, 3, 1e-9).unwrap();
    assert_eq!(s.degree_v(), 3);
    // each section is an iso-curve: find its v from its start point, compare along u
    for sec in &secs {
        let p0 = sec.point(0.0).unwrap();
        let pr = s.closest_point(p0).unwrap();
        assert!(pr.distance < 1e-12);
        for u in samples(0.0, 1.0, 33) {
            assert!((s.point(u, pr.v).unwrap() - sec.point(u).unwrap()).length() < 1e-11);
        }
    }
    // two sections: degree 1 across, a ruled surface
    let two = loft(&secs[..2], 3, 1e-9).unwrap();
    assert_eq!(two.degree_v(), 1);
    let open = line_segment(DVec3::ZERO, DVec3::X).unwrap();
    assert!(matches!(
        loft(&[secs[0].clone(), open], 3, 1e-9),
        Err(Error::IncompatibleSections { index: 1, .. })
    ));
    assert!(loft(&secs[..1], 3, 1e-9).is_err());
}

fn path_points(f: impl Fn(f64) -> DVec3, n: usize) -> NurbsCurve3 {
    let pts: Vec<DVec3> = (0..=n).map(|i| f(i as f64 / n as f64)).collect();
    interpolate(&pts, 3, Parametrization::ChordLength).unwrap()
}

#[test]
fn sweeping_a_circle_around_a_circle_gives_a_torus() {
    let (big, r) = (6.0, 1.0);
    let path = circular_arc(&Frame::WORLD, big, 0.0, PI).unwrap();
    // the profile: a circle of radius r in the plane normal to the path at its start
    let prof = circle(
        &Frame::new(DVec3::new(big, 0.0, 0.0), DVec3::Y, DVec3::X).unwrap(),
        r,
    )
    .unwrap();
    let t = 1e-4;
    let (s, rep) = sweep(&prof, &path, FrameRule::RotationMinimizing, tol(t)).unwrap();
    assert!(rep.approximation.max_error <= t, "{rep:?}");
    assert!(rep.frenet_flips.is_empty());
    // every surface point within the tolerance (and a little: the error is sampled) of the torus
    let ((u0, u1), (v0, v1)) = s.domain();
    let mut worst: f64 = 0.0;
    for u in samples(u0, u1, 41) {
        for v in samples(v0, v1, 41) {
            let p = s.point(u, v).unwrap();
            let ring = DVec3::new(p.x, p.y, 0.0).normalize() * big;
            worst = worst.max(((p - ring).length() - r).abs());
        }
    }
    assert!(worst <= 2.0 * t, "torus deviation {worst}");
}

#[test]
fn straight_sweeps_are_exact_and_frenet_flips_are_reported() {
    let prof = circle(&Frame::WORLD, 0.5).unwrap();
    let line = line_segment(DVec3::ZERO, DVec3::new(0.0, 0.0, 3.0)).unwrap();
    let (s, rep) = sweep(&prof, &line, FrameRule::RotationMinimizing, tol(1e-9)).unwrap();
    assert!(rep.approximation.max_error <= 1e-9);
    let a = s.area().unwrap();
    assert!((a - TAU * 0.5 * 3.0).abs() <= 1e-9 * a, "{a}");
    // an S-shaped path in the xz plane has an inflection at its middle
    let path = path_points(|t| DVec3::new((t * TAU).sin(), 0.0, 4.0 * t), 32);
    let (_, frenet) = sweep(&prof, &path, FrameRule::Frenet, tol(1e-3)).unwrap();
    // x = sin(2 pi t) has its inflection (x'' = 0) at t = 1/2
    assert!(
        frenet.frenet_flips.iter().any(|f| (f - 0.5).abs() < 0.02),
        "flips {:?}",
        frenet.frenet_flips
    );
    let (_, rmf) = sweep(&prof, &path, FrameRule::RotationMinimizing, tol(1e-3)).unwrap();
    assert!(rmf.frenet_flips.is_empty());
    assert!(rmf.approximation.max_error <= 1e-3);
}

#[test]
fn parametric_curves_meet_their_tolerance() {
    let curves = [
        ParametricCurve::Helix {
            radius: 2.0,
            pitch: 1.0,
            turns: 3.0,
        },
        ParametricCurve::ArchimedesSpiral {
            a: 0.5,
            b: 0.3,
            turns: 2.0,
        },
        ParametricCurve::Viviani { a: 1.5 },
        ParametricCurve::Lissajous {
            amp_x: 3.0,
            amp_y: 2.0,
            a: 3.0,
            b: 2.0,
            delta: PI / 2.0,
        },
        ParametricCurve::Superquadric {
            a: 2.0,
            b: 1.0,
            n: 1.5,
        },
        ParametricCurve::Butterfly,
    ];
    for c in curves {
        let t = 1e-5;
        let (n, rep) = c.to_nurbs(tol(t)).unwrap();
        assert!(rep.max_error <= t, "{c:?}: {rep:?}");
        let (a, b) = c.range();
        assert_eq!(n.domain(), (a, b));
        // independent samples, off the measuring grid: the sampled bound holds closely
        let mut worst: f64 = 0.0;
        for k in 0..997 {
            let s = (k as f64 + 0.5) / 997.0;
            let x = a * (1.0 - s) + b * s;
            worst = worst.max((n.point(x).unwrap() - c.point(x)).length());
        }
        assert!(worst <= 1.5 * t, "{c:?}: {worst} at independent samples");
        // derivatives agree with finite differences of the formula
        let x = 0.3 * a + 0.7 * b;
        let h = 1e-6;
        let fd = (c.point(x + h) - c.point(x - h)) / (2.0 * h);
        assert!(
            (fd - c.derivative(x)).length() <= 1e-5 * fd.length().max(1.0),
            "{c:?}"
        );
    }
}

#[test]
fn sweeps_commute_with_rigid_motions() {
    let m = glam::DAffine3::from_rotation_translation(
        glam::DQuat::from_axis_angle(DVec3::new(1.0, 2.0, 3.0).normalize(), 0.7),
        DVec3::new(3.0, -1.0, 2.0),
    );
    let path = path_points(|t| DVec3::new(t * 5.0, (t * 3.0).sin(), 0.5 * t * t), 16);
    let d = path.derivatives(0.0, 1).unwrap()[1].normalize();
    let prof = circle(
        &Frame::new(path.point(0.0).unwrap(), d, d.any_orthogonal_vector()).unwrap(),
        0.4,
    )
    .unwrap();
    for rule in [FrameRule::RotationMinimizing, FrameRule::Frenet] {
        let (s, _) = sweep(&prof, &path, rule, tol(1e-5)).unwrap();
        let (t, _) = sweep(
            &prof.transformed(&m).unwrap(),
            &path.transformed(&m).unwrap(),
            rule,
            tol(1e-5),
        )
        .unwrap();
        let ((u0, u1), (v0, v1)) = s.domain();
        for u in samples(u0, u1, 9) {
            for v in samples(v0, v1, 9) {
                let want = m.transform_point3(s.point(u, v).unwrap());
                assert!((t.point(u, v).unwrap() - want).length() <= 1e-9, "{rule:?}");
            }
        }
    }
}
