//! The Boolean operations' stages on solids built in the kernel.

use knotwork::boolean::broad_phase::{candidate_pairs, face_box};
use knotwork::geometry::Frame;
use knotwork::math::{DVec3, Tolerance};
use knotwork::topology::{primitives, FaceId, Model};

fn faces(m: &Model, solid: knotwork::topology::SolidId) -> Vec<FaceId> {
    let shell = m.solid(solid).unwrap().shells[0];
    m.shell(shell).unwrap().faces.clone()
}

fn overlap((a, b): (DVec3, DVec3), (c, d): (DVec3, DVec3)) -> bool {
    a.cmple(d).all() && c.cmple(b).all()
}

#[test]
fn the_broad_phase_finds_exactly_the_pairs_whose_face_boxes_overlap() {
    let mut m = Model::new(Tolerance::new(1e-7).unwrap());
    let a = primitives::add_box(&mut m, DVec3::ZERO, DVec3::new(2.0, 2.0, 2.0)).unwrap();
    let b = primitives::add_box(
        &mut m,
        DVec3::new(1.0, 0.5, -1.0),
        DVec3::new(3.0, 1.5, 1.0),
    )
    .unwrap();
    let s = primitives::add_sphere(
        &mut m,
        Frame::new(DVec3::new(2.0, 2.0, 2.0), DVec3::Z, DVec3::X).unwrap(),
        0.7,
    )
    .unwrap();
    let t = primitives::add_torus(
        &mut m,
        Frame::new(DVec3::new(9.0, 0.0, 0.0), DVec3::Y, DVec3::X).unwrap(),
        2.0,
        0.5,
    )
    .unwrap();
    let (fa, mut fb) = (faces(&m, a), faces(&m, b));
    fb.extend(faces(&m, s));
    fb.extend(faces(&m, t));
    let pairs = candidate_pairs(&m, &fa, &fb).unwrap();
    let mut brute = Vec::new();
    for &x in &fa {
        for &y in &fb {
            if overlap(face_box(&m, x).unwrap(), face_box(&m, y).unwrap()) {
                brute.push((x, y));
            }
        }
    }
    brute.sort_unstable();
    assert_eq!(pairs, brute);
    // none reaches the torus 5 away
    let torus_faces = faces(&m, t);
    assert!(pairs.iter().all(|(_, y)| !torus_faces.contains(y)));
    assert!(!pairs.is_empty());
    // the boxes hold their faces: the sphere's box is its own, widened a hair
    let (lo, hi) = face_box(&m, faces(&m, s)[0]).unwrap();
    assert!((lo - DVec3::splat(1.3)).abs().max_element() < 1e-6, "{lo}");
    assert!((hi - DVec3::splat(2.7)).abs().max_element() < 1e-6, "{hi}");
    assert!(lo.cmple(DVec3::splat(1.3)).all() && hi.cmpge(DVec3::splat(2.7)).all());
}

#[test]
fn boxes_apart_have_no_candidates_and_touching_ones_do() {
    let mut m = Model::new(Tolerance::new(1e-7).unwrap());
    let a = primitives::add_box(&mut m, DVec3::ZERO, DVec3::ONE).unwrap();
    let b =
        primitives::add_box(&mut m, DVec3::new(1.5, 0.0, 0.0), DVec3::new(2.5, 1.0, 1.0)).unwrap();
    let c =
        primitives::add_box(&mut m, DVec3::new(1.0, 0.0, 0.0), DVec3::new(2.0, 1.0, 1.0)).unwrap();
    assert!(candidate_pairs(&m, &faces(&m, a), &faces(&m, b))
        .unwrap()
        .is_empty());
    let touching = candidate_pairs(&m, &faces(&m, a), &faces(&m, c)).unwrap();
    // A's face x = 1 touches the five faces of C that reach x = 1 (all but x = 2)
    let x1 = faces(&m, a)
        .into_iter()
        .find(|&f| {
            let (lo, hi) = face_box(&m, f).unwrap();
            lo.x > 0.5 && hi.x < 1.5
        })
        .unwrap();
    assert_eq!(touching.iter().filter(|(x, _)| *x == x1).count(), 5);
}

mod sections {
    use super::*;
    use knotwork::boolean::section::{section_edges, FaceSection, SectionEdge};
    use knotwork::geometry::{CurveGeom, SurfaceGeom};

    /// A prism whose side bulges on a cubic from (10, 0) to (10, 12), 5 high: its
    /// profile's area is 120 (the bulge's lobes cancel), so its volume is 600.
    fn bulging_prism(m: &mut Model) -> knotwork::topology::SolidId {
        use knotwork::geometry::line_segment;
        let p = |x: f64, y: f64| DVec3::new(x, y, 0.0);
        let bulge = knotwork::nurbs::NurbsCurve3::new(
            3,
            vec![0.0, 0.0, 0.0, 0.0, 1.0, 1.0, 1.0, 1.0],
            vec![p(10.0, 0.0), p(14.0, 4.0), p(6.0, 8.0), p(10.0, 12.0)],
            None,
        )
        .unwrap();
        let profile = vec![
            line_segment(p(0.0, 0.0), p(10.0, 0.0)).unwrap(),
            bulge,
            line_segment(p(10.0, 12.0), p(0.0, 12.0)).unwrap(),
            line_segment(p(0.0, 12.0), p(0.0, 0.0)).unwrap(),
        ];
        knotwork::topology::sweeps::add_extruded_solid(m, &[profile], DVec3::new(0.0, 0.0, 5.0))
            .unwrap()
    }

    /// A plane along an extruded B-spline side's rulings meets it in a line (a trace that
    /// runs straight is that line); a plane across them, in the profile slid onto the
    /// plane (closed form, no trace): both on both surfaces.
    #[test]
    fn planes_meet_an_extruded_bspline_side_in_lines_and_slid_profiles() {
        let mut m = Model::new(Tolerance::new(1e-7).unwrap());
        let prism = bulging_prism(&mut m);
        let side = m.shell(m.solid(prism).unwrap().shells[0]).unwrap().faces[3];
        let slab =
            primitives::add_box(&mut m, DVec3::new(-1.0, 6.0, 2.0), DVec3::splat(20.0)).unwrap();
        let slab_faces = m
            .shell(m.solid(slab).unwrap().shells[0])
            .unwrap()
            .faces
            .clone();
        let (mut lines, mut slid) = (0, 0);
        for f in slab_faces {
            let FaceSection::Edges(edges) = section_edges(&m, side, f).unwrap() else {
                panic!("not on one surface");
            };
            for e in edges {
                for g in [side, f] {
                    let s = m.surface(m.face(g).unwrap().surface).unwrap();
                    for k in 0..=4 {
                        let t = e.range.0 + (e.range.1 - e.range.0) * k as f64 / 4.0;
                        let p = e.curve.point(t).unwrap();
                        let uv = match s {
                            SurfaceGeom::Nurbs(n) => {
                                let foot = n.closest_point(p).unwrap();
                                knotwork::math::DVec2::new(foot.u, foot.v)
                            }
                            _ => s.analytic_parameters(p).unwrap(),
                        };
                        assert!((s.point(uv.x, uv.y).unwrap() - p).length() < 1e-9);
                    }
                }
                assert!(e.pcurves.is_none(), "{:?}", e.curve);
                match e.curve {
                    CurveGeom::Line(_) => lines += 1,
                    CurveGeom::Nurbs(_) => slid += 1,
                    other => panic!("{other:?}"),
                }
            }
        }
        // the wall y = 6 along the rulings from z = 2 up; the slab's bottom z = 2 across
        assert_eq!((lines, slid), (1, 1));
    }

    /// The prism and a block on its end wall y = 12: the B-spline side meets the block's
    /// face along its own edge there, and the union is the two volumes.
    #[test]
    fn a_block_on_the_end_wall_of_an_extruded_bspline_prism_fuses() {
        use knotwork::boolean::{boolean, Operation};
        use knotwork::topology::{check, mass};
        let mut a = Model::new(Tolerance::new(1e-7).unwrap());
        let prism = bulging_prism(&mut a);
        let mut b = Model::new(Tolerance::new(1e-7).unwrap());
        let block = primitives::add_box(
            &mut b,
            DVec3::new(-1.0, 12.0, -1.0),
            DVec3::new(20.0, 20.0, 10.0),
        )
        .unwrap();
        let r = boolean(Operation::Union, &[(&a, &[prism]), (&b, &[block])]).unwrap();
        let solids = r.solids();
        assert_eq!(solids.len(), 1);
        let shell = r.solid(solids[0]).unwrap().shells[0];
        assert!(check::check_closed_shell(&r, shell).unwrap().is_empty());
        let want = 600.0 + 21.0 * 8.0 * 11.0;
        let v = mass::shell_volume(&r, shell).unwrap();
        assert!((v - want).abs() <= 1e-9 * want, "{v} vs {want}");
    }

    /// The bulging sides of two extrusions of one profile, the second half a height up,
    /// lie on one B-spline surface over half their height: a typed refusal naming both
    /// faces, not a trace along the region (the fixture's B-spline cases, whose
    /// surfaces cross, are traced as before).
    #[test]
    fn faces_on_one_bspline_surface_are_refused_by_name() {
        use knotwork::geometry::line_segment;
        let mut m = Model::new(Tolerance::new(1e-7).unwrap());
        let mut sides = Vec::new();
        for z in [0.0, 5.0] {
            let o = DVec3::new(0.0, 0.0, z);
            let (a, b) = (
                o + DVec3::new(10.0, 0.0, 0.0),
                o + DVec3::new(0.0, 10.0, 0.0),
            );
            // a cubic bulging from a to b: no line or arc, so its side is a B-spline
            let bulge = knotwork::nurbs::NurbsCurve3::new(
                3,
                vec![0.0, 0.0, 0.0, 0.0, 1.0, 1.0, 1.0, 1.0],
                vec![
                    a,
                    a + DVec3::new(0.0, 6.0, 0.0),
                    b + DVec3::new(6.0, 0.0, 0.0),
                    b,
                ],
                None,
            )
            .unwrap();
            let profile = vec![
                line_segment(o, a).unwrap(),
                bulge,
                line_segment(b, o).unwrap(),
            ];
            let s = knotwork::topology::sweeps::add_extruded_solid(
                &mut m,
                &[profile],
                DVec3::new(0.0, 0.0, 10.0),
            )
            .unwrap();
            let faces = m
                .shell(m.solid(s).unwrap().shells[0])
                .unwrap()
                .faces
                .clone();
            // caps, then the sides in profile order: the bulge's is the fourth face
            sides.push(faces[3]);
        }
        match section_edges(&m, sides[0], sides[1]) {
            Err(knotwork::Error::UnsupportedFacePair { faces, what, .. }) => {
                assert_eq!(faces, (sides[0].index(), sides[1].index()));
                assert_eq!(what, "faces on one B-spline surface");
            }
            other => panic!("{other:?}"),
        }
    }

    /// Every section edge of two solids' faces, each checked to lie on both faces'
    /// surfaces at its ends and middle.
    fn all_sections(m: &Model, a: &[FaceId], b: &[FaceId]) -> Vec<SectionEdge> {
        let mut out = Vec::new();
        for (x, y) in candidate_pairs(m, a, b).unwrap() {
            if let FaceSection::Edges(e) = section_edges(m, x, y).unwrap() {
                out.extend(e);
            }
        }
        for e in &out {
            for f in [e.faces.0, e.faces.1] {
                let s = m.surface(m.face(f).unwrap().surface).unwrap();
                for t in [e.range.0, 0.5 * (e.range.0 + e.range.1), e.range.1] {
                    let p = e.curve.point(t).unwrap();
                    let uv = s.analytic_parameters(p).unwrap();
                    assert!((s.point(uv.x, uv.y).unwrap() - p).length() < 1e-9);
                }
            }
        }
        out
    }

    fn length(e: &SectionEdge) -> f64 {
        let (t0, t1) = e.range;
        match &e.curve {
            CurveGeom::Line(_) => t1 - t0,
            CurveGeom::Ellipse(c) => c.radii().0 * (t1 - t0),
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn two_boxes_meet_along_the_six_edges_of_their_common_box_that_join_their_faces() {
        let mut m = Model::new(Tolerance::new(1e-7).unwrap());
        let a = primitives::add_box(&mut m, DVec3::ZERO, DVec3::splat(2.0)).unwrap();
        let b = primitives::add_box(
            &mut m,
            DVec3::new(1.0, 0.5, -1.0),
            DVec3::new(3.0, 1.5, 1.0),
        )
        .unwrap();
        let s = all_sections(&m, &faces(&m, a), &faces(&m, b));
        // the common box [1, 2] x [0.5, 1.5] x [0, 1]: six of its unit edges run between
        // a face of A and a face of B
        assert_eq!(s.len(), 6, "{s:#?}");
        assert!(s
            .iter()
            .all(|e| (length(e) - 1.0).abs() < 1e-12 && !e.tangent));
    }

    #[test]
    fn a_cylinder_through_a_box_meets_its_top_and_bottom_in_whole_circles() {
        let mut m = Model::new(Tolerance::new(1e-7).unwrap());
        let a = primitives::add_box(&mut m, DVec3::ZERO, DVec3::splat(2.0)).unwrap();
        let frame = Frame::new(DVec3::new(1.0, 1.0, -1.0), DVec3::Z, DVec3::X).unwrap();
        let c = primitives::add_cylinder(&mut m, frame, 0.5, 4.0).unwrap();
        let s = all_sections(&m, &faces(&m, a), &faces(&m, c));
        let total: f64 = s.iter().map(length).sum();
        assert!(
            (total - 2.0 * std::f64::consts::PI).abs() < 1e-12,
            "{total}: {s:#?}"
        );
        assert!(s.iter().all(|e| matches!(e.curve, CurveGeom::Ellipse(_))));
    }

    #[test]
    fn boxes_sharing_a_face_plane_meet_on_one_domain() {
        let mut m = Model::new(Tolerance::new(1e-7).unwrap());
        let a = primitives::add_box(&mut m, DVec3::ZERO, DVec3::ONE).unwrap();
        let b = primitives::add_box(&mut m, DVec3::new(0.5, 0.0, 0.0), DVec3::new(1.5, 1.0, 1.0))
            .unwrap();
        let same = candidate_pairs(&m, &faces(&m, a), &faces(&m, b))
            .unwrap()
            .into_iter()
            .filter(|&(x, y)| section_edges(&m, x, y).unwrap() == FaceSection::SameDomain)
            .count();
        // the bottoms, tops, fronts and backs lie in common planes
        assert_eq!(same, 4);
    }
}

mod paves {
    use super::*;
    use knotwork::boolean::paves::{fill, VertexRef};
    use std::collections::BTreeMap;

    #[test]
    fn two_boxes_place_each_section_end_once_and_split_the_edges_that_pierce() {
        let mut m = Model::new(Tolerance::new(1e-7).unwrap());
        let a = primitives::add_box(&mut m, DVec3::ZERO, DVec3::splat(2.0)).unwrap();
        let b = primitives::add_box(
            &mut m,
            DVec3::new(1.0, 0.5, -1.0),
            DVec3::new(3.0, 1.5, 1.0),
        )
        .unwrap();
        let p = fill(&m, &faces(&m, a), &faces(&m, b)).unwrap();
        // the section loop round the common box: 6 edges through 6 new vertices, each the
        // end of two section edges
        assert_eq!(p.sections.len(), 6);
        assert_eq!(p.points.len(), 6);
        let mut uses: BTreeMap<VertexRef, usize> = BTreeMap::new();
        for (e, ends) in &p.sections {
            let [v0, v1] = *ends;
            for (v, t) in [(v0, e.range.0), (v1, e.range.1)] {
                *uses.entry(v).or_default() += 1;
                let VertexRef::New(i) = v else {
                    panic!("no operand vertex lies on the loop")
                };
                assert!((p.points[i] - e.curve.point(t).unwrap()).length() < 1e-12);
            }
        }
        assert_eq!(uses.len(), 6);
        assert!(uses.values().all(|&n| n == 2), "{uses:?}");
        // A's edge along y at x = 2, z = 0 is split twice; four edges of B once each
        let counts: Vec<usize> = p.splits.values().map(Vec::len).collect();
        assert_eq!(counts.iter().sum::<usize>(), 6, "{:?}", p.splits);
        assert_eq!(counts.iter().filter(|&&n| n == 2).count(), 1);
        // every pave lies on its edge at its parameter
        for (&e, paves) in &p.splits {
            let edge = m.edge(e).unwrap();
            for &(t, v) in paves {
                let VertexRef::New(i) = v else { panic!() };
                let q = m.curve(edge.curve).unwrap().point(t).unwrap();
                assert!((q - p.points[i]).length() < 1e-12);
            }
        }
        assert!(p.same_domain.is_empty());
    }

    #[test]
    fn a_cylinder_along_a_box_top_ends_each_section_line_at_its_own_crossings() {
        // the top plane z = 2 holds the axis: two section lines y = 1 and y = 3, whose
        // crossings with the box's edges must not cut each other; the line y = 3 is the
        // cylinder's seam (its frame's x is +y), so the seam's piece is that section
        // and cuts the top, split where the box's ends cross it
        let mut m = Model::new(Tolerance::new(1e-7).unwrap());
        let a = primitives::add_box(&mut m, DVec3::ZERO, DVec3::new(4.0, 4.0, 2.0)).unwrap();
        let frame = Frame::new(DVec3::new(-1.0, 2.0, 2.0), DVec3::X, DVec3::Y).unwrap();
        let c = primitives::add_cylinder(&mut m, frame, 1.0, 6.0).unwrap();
        let p = fill(&m, &faces(&m, a), &faces(&m, c)).unwrap();
        let mut total = 0.0;
        for (e, ends) in &p.sections {
            let [v0, v1] = *ends;
            for (v, t) in [(v0, e.range.0), (v1, e.range.1)] {
                let at = match v {
                    VertexRef::New(i) => p.points[i],
                    VertexRef::Operand(id) => m.vertex(id).unwrap().point,
                };
                assert!((at - e.curve.point(t).unwrap()).length() < 1e-9, "{e:?}");
            }
            let (t0, t1) = e.range;
            total += match &e.curve {
                knotwork::geometry::CurveGeom::Ellipse(k) => k.radii().0 * (t1 - t0),
                _ => t1 - t0,
            };
        }
        // one line of 4 on the top, two half circles on the ends
        assert!(
            (total - (4.0 + 2.0 * std::f64::consts::PI)).abs() < 1e-9,
            "{total}"
        );
        let top = faces(&m, a)
            .into_iter()
            .find(|&f| p.foreign.contains_key(&f))
            .unwrap();
        assert_eq!(p.foreign.len(), 1);
        let seam = p.foreign[&top][0];
        let c = m.curve(m.edge(seam).unwrap().curve).unwrap();
        let xs: Vec<f64> = p.splits[&seam]
            .iter()
            .map(|&(t, _)| c.point(t).unwrap().x)
            .collect();
        assert_eq!(xs.len(), 2);
        assert!(xs[0].abs() < 1e-9 && (xs[1] - 4.0).abs() < 1e-9, "{xs:?}");
    }

    #[test]
    fn a_cylinder_through_a_box_closes_each_circle_at_its_seam() {
        let mut m = Model::new(Tolerance::new(1e-7).unwrap());
        let a = primitives::add_box(&mut m, DVec3::ZERO, DVec3::splat(2.0)).unwrap();
        let frame = Frame::new(DVec3::new(1.0, 1.0, -1.0), DVec3::Z, DVec3::X).unwrap();
        let c = primitives::add_cylinder(&mut m, frame, 0.5, 4.0).unwrap();
        let p = fill(&m, &faces(&m, a), &faces(&m, c)).unwrap();
        // two circles, each from and back to the point where the seam pierces the face
        assert_eq!(p.sections.len(), 2);
        for (_, ends) in &p.sections {
            let [v0, v1] = *ends;
            assert_eq!(v0, v1);
        }
        assert_eq!(p.points.len(), 2);
        // the seam is the one edge split, at both piercings
        assert_eq!(p.splits.len(), 1);
        assert_eq!(p.splits.values().next().unwrap().len(), 2);
    }

    #[test]
    fn a_sphere_centred_on_a_box_corner_has_its_seam_as_the_section_in_a_box_face() {
        // the sphere's seam runs in the half plane y = 0, x > 0: along the box face
        // y = 0 it is the section itself, so it is no section edge of its own but an
        // edge that cuts the box face, split where the sections of z = 0 reach it
        let mut m = Model::new(Tolerance::new(1e-7).unwrap());
        let a = primitives::add_box(&mut m, DVec3::ZERO, DVec3::splat(10.0)).unwrap();
        let b = primitives::add_sphere(&mut m, Frame::WORLD, 8.0).unwrap();
        let p = fill(&m, &faces(&m, a), &faces(&m, b)).unwrap();
        let sphere = faces(&m, b)[0];
        let face = m.face(sphere).unwrap();
        let loop_ = m.loop_(face.outer).unwrap();
        let seam = loop_
            .coedges
            .iter()
            .map(|c| c.edge)
            .find(|&e| loop_.coedges.iter().filter(|c| c.edge == e).count() == 2)
            .unwrap();
        for (sec, _) in &p.sections {
            let mid = sec.curve.point(0.5 * (sec.range.0 + sec.range.1)).unwrap();
            assert!(mid.y.abs() > 1e-6, "a section along the seam: {sec:?}");
        }
        // the equator (z = 0) and the meridian in x = 0 are the sections
        assert_eq!(p.sections.len(), 2);
        let holders: Vec<_> = p
            .foreign
            .iter()
            .filter(|(_, e)| e.contains(&seam))
            .collect();
        assert_eq!(holders.len(), 1);
        let at_equator = &p.splits[&seam];
        assert_eq!(at_equator.len(), 1);
        let c = m.curve(m.edge(seam).unwrap().curve).unwrap();
        assert!((c.point(at_equator[0].0).unwrap() - DVec3::new(8.0, 0.0, 0.0)).length() < 1e-9);
    }

    #[test]
    fn boxes_sharing_planes_meet_along_their_edges_cut_at_each_others_corners() {
        let mut m = Model::new(Tolerance::new(1e-7).unwrap());
        let a = primitives::add_box(&mut m, DVec3::ZERO, DVec3::ONE).unwrap();
        let b = primitives::add_box(&mut m, DVec3::new(0.5, 0.0, 0.0), DVec3::new(1.5, 1.0, 1.0))
            .unwrap();
        let p = fill(&m, &faces(&m, a), &faces(&m, b)).unwrap();
        assert_eq!(p.same_domain.len(), 4);
        // every line where the boxes meet is an edge of one of them lying in the other's
        // face: no section edge, and no vertex placed anew
        assert!(p.sections.is_empty(), "{:?}", p.sections);
        assert!(p.points.is_empty(), "{:?}", p.points);
        // the four edges of each box along x, cut where the other's corners lie on them
        assert_eq!(p.splits.len(), 8);
        for (e, split) in &p.splits {
            assert_eq!(split.len(), 1, "{e:?}");
            let VertexRef::Operand(v) = split[0].1 else {
                panic!("{e:?} is cut at a new vertex")
            };
            let x = m.vertex(v).unwrap().point.x;
            assert!(x == 0.5 || x == 1.0, "{x}");
        }
        // and their pieces over 0.5 <= x <= 1 are one edge each, running the same way
        assert_eq!(p.coincident.len(), 4);
        for (&(eb, kb), &((ea, ka), same)) in &p.coincident {
            assert!(same);
            let (rb, ra) = (
                p.edge_pieces(&m, eb).unwrap()[kb].0,
                p.edge_pieces(&m, ea).unwrap()[ka].0,
            );
            let mid = |e, r: (f64, f64)| {
                let c = m.curve(m.edge(e).unwrap().curve).unwrap();
                c.point(0.5 * (r.0 + r.1)).unwrap()
            };
            assert!((mid(eb, rb) - mid(ea, ra)).length() < 1e-12);
            assert!((mid(ea, ra).x - 0.75).abs() < 1e-12);
        }
    }
}

/// The Boolean reference fixture (OCCT's BRepAlgoAPI through cadquery).
pub(crate) fn fixture_cases() -> Vec<serde_json::Value> {
    let path = format!(
        "{}/reference/fixtures/boolean.json",
        env!("CARGO_MANIFEST_DIR")
    );
    let doc: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    doc["cases"].as_array().unwrap().clone()
}

/// The complete elliptic integrals K(k) and E(k) of modulus `k`, by the arithmetic-
/// geometric mean: K = pi / (2 M(1, k')), E = K (1 - sum 2^(n-1) c_n^2).
fn complete_elliptic(k: f64) -> (f64, f64) {
    let (mut a, mut b) = (1.0f64, (1.0 - k * k).sqrt());
    let (mut sum, mut weight) = (0.5 * k * k, 0.5);
    // quadratic convergence: a few steps reach rounding, where a and b may trade ulps
    for _ in 0..16 {
        if (a - b).abs() <= 4.0 * f64::EPSILON * a {
            break;
        }
        let c = 0.5 * (a - b);
        (a, b) = (0.5 * (a + b), (a * b).sqrt());
        weight *= 2.0;
        sum += weight * c * c;
    }
    let big_k = std::f64::consts::PI / (2.0 * a);
    (big_k, big_k * (1.0 - sum))
}

/// The volume of the slab `z0 <= z <= z1` of a solid ruled between two closed
/// sections in the planes `z = za` and `z = zb` (on one parameter, as the loft pairs
/// them): the section at `s = (z - za) / (zb - za)` is `(1 - s) c0 + s c1`, its area a
/// quadratic in `s` (the area's bilinear form), so Simpson's rule is exact; each area is
/// Green's integral by Gauss-Legendre on every span of either curve.
fn ruled_slab_volume(
    c0: &knotwork::nurbs::NurbsCurve3,
    c1: &knotwork::nurbs::NurbsCurve3,
    (za, zb): (f64, f64),
    (z0, z1): (f64, f64),
) -> f64 {
    let mut breaks: Vec<f64> = c0
        .knots()
        .as_slice()
        .iter()
        .chain(c1.knots().as_slice())
        .copied()
        .collect();
    breaks.sort_by(f64::total_cmp);
    breaks.dedup();
    let (x, w) = knotwork::math::gauss_legendre(24);
    let area = |s: f64| -> f64 {
        let mut sum = 0.0;
        for span in breaks.windows(2) {
            let (a, b) = (span[0], span[1]);
            for (xi, wi) in x.iter().zip(&w) {
                let t = 0.5 * (a + b) + 0.5 * (b - a) * xi;
                let (d0, d1) = (c0.derivatives(t, 1).unwrap(), c1.derivatives(t, 1).unwrap());
                let p = d0[0] * (1.0 - s) + d1[0] * s;
                let dp = d0[1] * (1.0 - s) + d1[1] * s;
                sum += wi * 0.5 * (b - a) * 0.5 * (p.x * dp.y - p.y * dp.x);
            }
        }
        sum.abs()
    };
    let s = |z: f64| (z - za) / (zb - za);
    (z1 - z0) / 6.0 * (area(s(z0)) + 4.0 * area(s(0.5 * (z0 + z1))) + area(s(z1)))
}

/// The volumes of the fixture's results in closed form, where there is one.
fn closed_form_volumes() -> Vec<(&'static str, f64)> {
    use std::f64::consts::PI;
    let cap = |r: f64, h: f64| PI * h * h * (3.0 * r - h) / 3.0;
    let ball = |r: f64| 4.0 / 3.0 * PI * r * r * r;
    let lens = 11.0 * PI / 12.0;
    vec![
        ("fuse_boxes_sharing_a_face", 2.0),
        ("fuse_boxes_overlapping", 11.0),
        ("fuse_boxes_coplanar_tops", 7.0),
        ("common_boxes_overlapping", 1.0),
        ("cut_box_box_corner", 7.0),
        ("cut_slot_in_two", 2.0),
        ("cut_box_inner_void", 26.0),
        ("cut_through_hole", 32.0 - 2.0 * PI),
        ("cut_blind_hole", 32.0 - PI),
        ("fuse_boss", 32.0 + 1.5 * PI),
        ("fuse_boss_sunk", 32.0 + 1.5 * PI),
        ("cut_tangent_cylinder", 32.0 - 2.0 * PI),
        ("common_box_sphere", ball(1.2) - 6.0 * cap(1.2, 0.2)),
        ("cut_box_sphere_corner", 8.0 - ball(1.0) / 8.0),
        ("fuse_spheres", 2.0 * ball(2.0) - lens),
        ("common_spheres_lens", lens),
        ("cut_sphere_sphere", ball(2.0) - lens),
        ("cut_sphere_pole_on_box", 48.0),
        ("common_steinmetz", 16.0 / 3.0),
        // crossing cylinders of radii a < b at right angles: 8/3 b ((a²+b²) E − (b²−a²) K)
        // of modulus a/b
        ("common_cylinders_unequal", {
            let (a, b) = (0.6, 1.0);
            let (k, e) = complete_elliptic(a / b);
            8.0 / 3.0 * b * ((a * a + b * b) * e - (b * b - a * a) * k)
        }),
        ("common_tricylinder", 8.0 * (2.0 - 2f64.sqrt())),
        ("fuse_crossing_cylinders", 12.0 * PI - 16.0 / 3.0),
        ("cut_box_cone_countersink", 72.0 - PI * 3.25 / 3.0),
        ("common_cone_cylinder", 8.0 * PI / 3.0),
        ("cut_box_torus", 200.0 - 3.0 * PI * PI),
        ("common_torus_box_half", 3.0 * PI * PI),
        ("cut_sphere_cylinder_coaxial", ball(3f64.sqrt())),
        ("fuse_cylinders_coaxial", 3.0 * PI),
        ("common_cylinders_coaxial", PI),
        ("fuse_plate_hole_rod", 16.0 + 3.0 * PI),
        ("common_spheres_equal", ball(1.5)),
        ("cut_sphere_hemisphere", ball(1.5) / 2.0),
        ("drill_plate_100", 50_000.0 - 100.0 * PI * 4.0 * 5.0),
        // a washer of radii 2 and 4, 3 high, less a quarter of its top two thirds
        ("cut_revolved_washer_box", 36.0 * PI - 6.0 * PI),
        // a shank of radius 1 two deep below a frustum of radii 1 and 2, one deep
        (
            "cut_box_revolved_countersunk_drill",
            108.0 - 2.0 * PI - 7.0 * PI / 3.0,
        ),
        ("fuse_revolved_quarter_washer_box", 3.0 * PI + 4.0),
        // a 6 x 6 x 2 box less the slab 0 <= z <= 2 of the loft from z = -1 to z = 3
        ("cut_box_loft", {
            let c = fixture_cases()
                .into_iter()
                .find(|c| c["name"] == "cut_box_loft")
                .unwrap();
            let sections = c["operands"][1]["sections"].as_array().unwrap();
            let (c0, c1) = (
                crate::occt_reference::curve(&sections[0]),
                crate::occt_reference::curve(&sections[1]),
            );
            72.0 - ruled_slab_volume(&c0, &c1, (-1.0, 3.0), (0.0, 2.0))
        }),
    ]
}

/// The Boolean reference fixture agrees with the closed forms wherever there is one:
/// the cases the Boolean operations are checked against are right, mathematics first.
#[test]
fn the_boolean_fixture_agrees_with_the_closed_forms() {
    let cases = fixture_cases();
    assert!(cases.len() >= 30);
    let closed = closed_form_volumes();
    for &(name, want) in &closed {
        let c = cases
            .iter()
            .find(|c| c["name"] == name)
            .unwrap_or_else(|| panic!("{name}"));
        let got = c["volume"].as_f64().unwrap();
        assert!(
            (got - want).abs() <= 1e-6 * want,
            "{name}: OCCT {got} vs {want}"
        );
        assert_eq!(c["valid"], true, "{name}");
    }
    // results with no solid: touching boxes and touching spheres have an empty common part
    for name in ["common_boxes_touching", "common_spheres_touching"] {
        let c = cases.iter().find(|c| c["name"] == name).unwrap();
        assert_eq!(c["solids"], 0, "{name}");
    }
    // a slot cuts a bar in two; a box union sharing a face has 6 faces once unified
    let by = |name: &str| cases.iter().find(|c| c["name"] == name).unwrap();
    assert_eq!(by("cut_slot_in_two")["solids"], 2);
    assert_eq!(by("fuse_boxes_sharing_a_face")["faces_unified"], 6);
}

/// Builds an operand of the Boolean fixture in a model of its own, with knotwork's
/// constructors (or its STEP reader, for OCCT's STEP parts), and its volume in closed
/// form (`None` for the B-spline and STEP operands: OCCT's is in the case).
fn fixture_operand(d: &serde_json::Value) -> (Model, knotwork::topology::SolidId, Option<f64>) {
    if d["type"] == "step" {
        let name = d["file"].as_str().unwrap();
        let path = format!(
            "{}/reference/fixtures/step/{name}",
            env!("CARGO_MANIFEST_DIR")
        );
        let r = knotwork_io::step::read_step(name, std::fs::read(path).unwrap()).unwrap();
        assert_eq!(r.solids.len(), 1, "{name}");
        return (r.model, r.solids[0], None);
    }
    let mut model = Model::new(Tolerance::new(1e-7).unwrap());
    let (s, v) = built_operand(&mut model, d);
    (model, s, v)
}

/// An operand of the Boolean fixture built by knotwork's constructors in `m`.
fn built_operand(
    m: &mut Model,
    d: &serde_json::Value,
) -> (knotwork::topology::SolidId, Option<f64>) {
    use std::f64::consts::PI;
    let v = |k: &str| {
        let a = d[k].as_array().unwrap();
        DVec3::new(
            a[0].as_f64().unwrap(),
            a[1].as_f64().unwrap(),
            a[2].as_f64().unwrap(),
        )
    };
    let x = |k: &str| d[k].as_f64().unwrap();
    // OCCT's gp_Ax2: its x axis given, or picked from the normal
    let frame = |o: DVec3, z: DVec3| match d.get("xdir") {
        Some(_) => Frame::new(o, z, v("xdir")).unwrap(),
        None => Frame::from_normal(o, z).unwrap(),
    };
    match d["type"].as_str().unwrap() {
        "union" | "difference" | "intersection" => {
            // an earlier result as the operand
            let c = serde_json::json!({"operation": d["type"], "operands": d["operands"]});
            let (r, solids) = run_fixture_case(&c).unwrap();
            assert_eq!(solids.len(), 1);
            let place = knotwork::geometry::Placement::IDENTITY;
            let s = knotwork::topology::placed::add_placed_solid(m, &r, solids[0], &place).unwrap();
            (s, None)
        }
        "box" => {
            let (lo, hi) = (v("min"), v("max"));
            let s = primitives::add_box(m, lo, hi).unwrap();
            (s, Some((hi - lo).x * (hi - lo).y * (hi - lo).z))
        }
        "cylinder" => {
            let f = frame(v("origin"), v("axis"));
            let (r, h) = (x("radius"), x("height"));
            (
                primitives::add_cylinder(m, f, r, h).unwrap(),
                Some(PI * r * r * h),
            )
        }
        "sphere" => {
            let axis = if d.get("axis").is_some() {
                v("axis")
            } else {
                DVec3::Z
            };
            let f = frame(v("center"), axis);
            let r = x("radius");
            (
                primitives::add_sphere(m, f, r).unwrap(),
                Some(4.0 / 3.0 * PI * r * r * r),
            )
        }
        "torus" => {
            let f = Frame::from_normal(v("center"), v("axis")).unwrap();
            let (big, small) = (x("major"), x("minor"));
            let s = primitives::add_torus(m, f, big, small).unwrap();
            (s, Some(2.0 * PI * PI * big * small * small))
        }
        "cone" => {
            let (o, z) = (v("origin"), v("axis").normalize());
            let (r1, r2, h) = (x("radius1"), x("radius2"), x("height"));
            let volume = PI * h * (r1 * r1 + r1 * r2 + r2 * r2) / 3.0;
            // OCCT's MakeCone with two radii: a frustum on one conical surface
            let f = Frame::from_normal(o, z).unwrap();
            let s = primitives::add_frustum(m, f, r1, r2, h).unwrap();
            (s, Some(volume))
        }
        "extruded" => {
            let loops: Vec<Vec<_>> = d["loops"]
                .as_array()
                .unwrap()
                .iter()
                .map(|l| {
                    l.as_array()
                        .unwrap()
                        .iter()
                        .map(crate::occt_reference::curve)
                        .collect()
                })
                .collect();
            let s = knotwork::topology::sweeps::add_extruded_solid(m, &loops, v("vector")).unwrap();
            (s, None)
        }
        "lofted" => {
            let sections: Vec<_> = d["sections"]
                .as_array()
                .unwrap()
                .iter()
                .map(crate::occt_reference::curve)
                .collect();
            // degree 1 across the sections: OCCT's ruled loft
            let s = knotwork::topology::sweeps::add_lofted_solid(m, &sections, 1).unwrap();
            (s, None)
        }
        "revolved" => {
            let profile: Vec<_> = d["profile"]
                .as_array()
                .unwrap()
                .iter()
                .map(crate::occt_reference::curve)
                .collect();
            let a = &d["axis"];
            let p = |k: &str| {
                let v: Vec<f64> = a[k]
                    .as_array()
                    .unwrap()
                    .iter()
                    .map(|x| x.as_f64().unwrap())
                    .collect();
                DVec3::new(v[0], v[1], v[2])
            };
            let axis = knotwork::construct::Axis::new(p("origin"), p("direction")).unwrap();
            let s = knotwork::topology::sweeps::add_revolved_solid(m, &profile, &axis, x("angle"))
                .unwrap();
            (s, None)
        }
        other => panic!("unknown operand {other}"),
    }
}

/// Every operand of the Boolean fixture builds in knotwork into a valid closed solid of
/// its closed-form volume: the Boolean checks start from the same solids as OCCT's.
#[test]
fn the_boolean_fixture_operands_build_as_valid_solids_of_their_volume() {
    use knotwork::topology::{check, mass};
    let path = format!(
        "{}/reference/fixtures/boolean.json",
        env!("CARGO_MANIFEST_DIR")
    );
    let doc: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    let mut built = 0;
    for c in doc["cases"].as_array().unwrap() {
        for (k, d) in c["operands"].as_array().unwrap().iter().enumerate() {
            let (m, s, closed) = fixture_operand(d);
            let want = closed.unwrap_or_else(|| c["operand_volumes"][k].as_f64().unwrap());
            let shell = m.solid(s).unwrap().shells[0];
            assert!(
                check::check_closed_shell(&m, shell).unwrap().is_empty(),
                "{}",
                c["name"]
            );
            let got = mass::shell_volume(&m, shell).unwrap();
            assert!(
                (got - want).abs() <= 1e-9 * want,
                "{}: {got} vs {want}",
                c["name"]
            );
            built += 1;
        }
    }
    assert!(built >= 100, "{built}");
}

/// Runs a fixture case through knotwork: each operand built in its own model.
pub(crate) fn run_fixture_case(
    c: &serde_json::Value,
) -> knotwork::Result<(Model, Vec<knotwork::topology::SolidId>)> {
    use knotwork::boolean::{boolean, Operation};
    let op = match c["operation"].as_str().unwrap() {
        "union" => Operation::Union,
        "difference" => Operation::Difference,
        "intersection" => Operation::Intersection,
        other => panic!("{other}"),
    };
    let mut models = Vec::new();
    for d in c["operands"].as_array().unwrap() {
        let (m, s, _) = fixture_operand(d);
        models.push((m, [s]));
    }
    let operands: Vec<(&Model, &[knotwork::topology::SolidId])> =
        models.iter().map(|(m, s)| (m, &s[..])).collect();
    let out = boolean(op, &operands)?;
    let solids = out.solids();
    Ok((out, solids))
}

/// The fixture cases knotwork's Booleans compute: the rest must be refused with a
/// typed error that names the case (never a panic, never a wrong solid).
pub(crate) const COMPUTED: &[&str] = &[
    "fuse_boxes_sharing_a_face",
    "fuse_boxes_overlapping",
    "fuse_boxes_coplanar_tops",
    "common_boxes_overlapping",
    "common_boxes_touching",
    "cut_box_box_corner",
    "cut_slot_in_two",
    "cut_box_inner_void",
    "cut_through_hole",
    "cut_blind_hole",
    "fuse_boss",
    "fuse_boss_sunk",
    "cut_tangent_cylinder",
    "common_box_sphere",
    "cut_box_sphere_corner",
    "fuse_spheres",
    "common_spheres_lens",
    "cut_sphere_sphere",
    "common_spheres_touching",
    "cut_sphere_pole_on_box",
    "common_steinmetz",
    "common_cylinders_unequal",
    "common_tricylinder",
    "fuse_crossing_cylinders",
    "cut_box_cone_countersink",
    "common_cone_cylinder",
    "cut_box_torus",
    "common_torus_box_half",
    "cut_sphere_cylinder_coaxial",
    "fuse_cylinders_coaxial",
    "common_cylinders_coaxial",
    "fuse_plate_hole_rod",
    "common_spheres_equal",
    "cut_sphere_hemisphere",
    "common_wavy_prism_box",
    "cut_wavy_prism_cross_hole",
    "cut_box_loft",
    "fuse_wavy_prism_tube",
    "cut_step_filleted_box_drill",
    "common_step_loft_ball",
    "cut_revolved_washer_box",
    "fuse_revolved_knob_pin",
    "common_revolved_half_ring_box",
    "cut_box_revolved_countersunk_drill",
    "fuse_revolved_quarter_washer_box",
    "fuse_wavy_prism_slab_on_top",
];

/// Each computed fixture case gives OCCT's number of solids and faces (its pieces of one
/// plane merged, as ShapeUpgrade's UnifySameDomain merges them), a volume within
/// 1e-9 of the closed form (relative), OCCT's area within 1e-6, every shell valid and
/// closed, and a mesh at 1e-3 closed and within it; the others are typed refusals.
#[test]
fn boolean_results_match_the_closed_forms_and_occt() {
    use knotwork::topology::{check, mass};
    let closed = closed_form_volumes();
    for c in fixture_cases() {
        let name = c["name"].as_str().unwrap();
        if name == "drill_plate_100" {
            continue;
        }
        let result = run_fixture_case(&c);
        if !COMPUTED.contains(&name) {
            match result {
                Err(
                    knotwork::Error::Unsupported { .. }
                    | knotwork::Error::UnsupportedFace { .. }
                    | knotwork::Error::UnsupportedFacePair { .. },
                ) => {}
                Err(knotwork::Error::InvalidResult { why }) => {
                    println!("{name}: refused, the result fails its check: {why}")
                }
                Err(other) => panic!("{name}: an untyped refusal: {other}"),
                Ok(_) => panic!("{name} computes now: check it and add it to COMPUTED"),
            }
            continue;
        }
        let (m, solids) = result.unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(solids.len() as u64, c["solids"].as_u64().unwrap(), "{name}");
        let (mut volume, mut area, mut faces) = (0.0, 0.0, 0);
        for &s in &solids {
            for &sh in &m.solid(s).unwrap().shells {
                assert!(
                    check::check_closed_shell(&m, sh).unwrap().is_empty(),
                    "{name}"
                );
                volume += mass::shell_volume(&m, sh).unwrap();
                area += mass::shell_area(&m, sh).unwrap();
                faces += m.shell(sh).unwrap().faces.len();
            }
        }
        // OCCT's count with the pieces of one surface merged, where that count is valid
        // (UnifySameDomain breaks the lens of two spheres, whose result is two caps,
        // one per sphere, where OCCT's seam cuts one of them in two)
        let occt_faces = match name {
            "common_spheres_lens" => 2,
            // UnifySameDomain leaves each piece's torus cut in two where the tube's
            // pieces meet across its seam (v = 0); knotwork merges all four arcs' sides,
            // on one torus, into one face per piece
            "common_revolved_half_ring_box" => 8,
            _ => c["faces_unified"].as_u64().or(c["faces"].as_u64()).unwrap(),
        };
        assert_eq!(faces as u64, occt_faces, "{name}");
        // and it meshes closed, within the deflection; where the hole touches the wall
        // the solid pinches along a line, one straight mesh segment the wall's and the
        // hole's triangles on both sides share (four of them)
        let pinched = usize::from(name == "cut_tangent_cylinder");
        for &s in &solids {
            let options = knotwork::tessellate::MeshOptions::new(1e-3, 0.5).unwrap();
            let mesh = knotwork::tessellate::mesh_solid(&m, s, &options)
                .unwrap_or_else(|e| panic!("{name}: {e}"));
            let rep = mesh.report(&m).unwrap();
            assert_eq!(
                (rep.edges_used_once, rep.edges_used_more),
                (0, pinched),
                "{name}"
            );
            assert!(rep.max_deviation <= 1e-3, "{name}: {rep:?}");
        }
        match closed.iter().find(|(n, _)| *n == name) {
            Some(&(_, want)) => assert!(
                (volume - want).abs() <= 1e-9 * want,
                "{name}: volume {volume} vs {want}"
            ),
            // B-spline operands: OCCT's volume (its Gauss-Kronrod rule)
            None if c.get("operand_volumes").is_some() => {
                let occt = c["volume"].as_f64().unwrap();
                assert!(
                    (volume - occt).abs() <= 1e-6 * occt,
                    "{name}: volume {volume} vs OCCT {occt}"
                );
            }
            None => assert_eq!(c["solids"], 0, "{name}: no closed form"),
        }
        if let Some(occt) = c["area"].as_f64() {
            assert!(
                (area - occt).abs() <= 1e-6 * occt,
                "{name}: area {area} vs OCCT {occt}"
            );
        }
    }
}

/// Sections with no closed form are traced: crossing cylinders of unequal radii.
mod traced {
    use super::*;
    use knotwork::boolean::{boolean, Operation};
    use knotwork::geometry::{march_surfaces, Cylinder, MarchRegion, SurfaceGeom};
    use knotwork::math::DVec2;
    use knotwork::topology::{check, mass, SolidId};

    /// The volume of two cylinders of radii `a` < `b` crossing at right angles.
    fn crossing_volume(a: f64, b: f64) -> f64 {
        let (k, e) = complete_elliptic(a / b);
        8.0 / 3.0 * b * ((a * a + b * b) * e - (b * b - a * a) * k)
    }

    #[test]
    fn unequal_crossing_cylinders_meet_in_two_closed_curves_on_both_within_the_error() {
        let tol = Tolerance::new(1e-7).unwrap();
        let big = SurfaceGeom::Cylinder(
            Cylinder::new(Frame::from_normal(DVec3::ZERO, DVec3::Z).unwrap(), 1.0).unwrap(),
        );
        let small = SurfaceGeom::Cylinder(
            Cylinder::new(Frame::from_normal(DVec3::ZERO, DVec3::X).unwrap(), 0.6).unwrap(),
        );
        let tau = std::f64::consts::TAU;
        let region = MarchRegion {
            space: (DVec3::splat(-3.0), DVec3::splat(3.0)),
            windows: [
                (DVec2::new(0.0, -3.0), DVec2::new(tau, 3.0)),
                (DVec2::new(0.0, -3.0), DVec2::new(tau, 3.0)),
            ],
        };
        let curves = march_surfaces(&big, &small, &region, &[], tol).unwrap();
        assert_eq!(curves.len(), 2, "{curves:?}");
        let mut sides = Vec::new();
        for c in &curves {
            assert!(c.error <= 1e-3 * tol.get(), "{}", c.error);
            let knotwork::geometry::CurveGeom::Nurbs(n) = &c.curve else {
                panic!("{:?}", c.curve)
            };
            let (t0, t1) = n.domain();
            let ends = n.control_points();
            assert_eq!(ends.first(), ends.last(), "a closed loop");
            let pcurves = c.pcurves.as_ref().unwrap();
            for k in 0..=500 {
                let t = t0 + (t1 - t0) * k as f64 / 500.0;
                let p = n.point(t).unwrap();
                // on x² + y² = 1 and y² + z² = 0.36, the closed forms of the cylinders
                let on_big = (p.x.hypot(p.y) - 1.0).abs();
                let on_small = (p.y.hypot(p.z) - 0.6).abs();
                assert!(
                    on_big.max(on_small) <= 1e-3 * tol.get(),
                    "{p} {on_big} {on_small}"
                );
                for (s, pc) in [(&big, &pcurves[0]), (&small, &pcurves[1])] {
                    let uv = pc.point(t).unwrap();
                    let q = s.point(uv.x, uv.y).unwrap();
                    assert!((q - p).length() <= 1e-3 * tol.get(), "{q} {p}");
                }
            }
            sides.push(n.point(t0).unwrap().x.signum());
        }
        // one loop on each side of the big cylinder
        sides.sort_by(f64::total_cmp);
        assert_eq!(sides, [-1.0, 1.0]);
    }

    /// Two crossing cylinders of radii 1 (along `q z`) and 0.6 (along `q x`), `q` a
    /// rotation: the fixture's pair, turned, so the seams lie elsewhere.
    fn crossing_pair(q: glam::DQuat) -> [(Model, SolidId); 2] {
        let mut out = Vec::new();
        for (axis, r) in [(DVec3::Z, 1.0), (DVec3::X, 0.6)] {
            let mut m = Model::new(Tolerance::new(1e-7).unwrap());
            let z = q * axis;
            let f = Frame::from_normal(-3.0 * z, z).unwrap();
            let s = primitives::add_cylinder(&mut m, f, r, 6.0).unwrap();
            out.push((m, s));
        }
        let b = out.pop().unwrap();
        [out.pop().unwrap(), b]
    }

    fn volume_of(m: &Model) -> f64 {
        let mut v = 0.0;
        for s in m.solids() {
            for &sh in &m.solid(s).unwrap().shells {
                assert!(check::check_closed_shell(m, sh).unwrap().is_empty());
                v += mass::shell_volume(m, sh).unwrap();
            }
        }
        v
    }

    #[test]
    fn unequal_crossing_cylinders_give_the_closed_form_volumes_turned_and_swapped() {
        let common = crossing_volume(0.6, 1.0);
        let (va, vb) = (
            std::f64::consts::PI * 6.0,
            std::f64::consts::PI * 0.36 * 6.0,
        );
        let turns = [
            glam::DQuat::IDENTITY,
            glam::DQuat::from_euler(glam::EulerRot::XYZ, 0.3, -0.7, 1.1),
        ];
        for q in turns {
            let [(a, sa), (b, sb)] = crossing_pair(q);
            for (op, want) in [
                (Operation::Intersection, common),
                (Operation::Union, va + vb - common),
                (Operation::Difference, va - common),
            ] {
                let r = boolean(op, &[(&a, &[sa]), (&b, &[sb])])
                    .unwrap_or_else(|e| panic!("{op:?} {q}: {e}"));
                let v = volume_of(&r);
                assert!((v - want).abs() <= 1e-9 * want, "{op:?} {q}: {v} vs {want}");
            }
            let r = boolean(Operation::Intersection, &[(&b, &[sb]), (&a, &[sa])]).unwrap();
            let v = volume_of(&r);
            assert!((v - common).abs() <= 1e-9 * common, "swapped {q}: {v}");
        }
    }

    #[test]
    fn a_traced_section_edge_is_cut_by_the_next_operation() {
        // the common part, less everything at y >= 0: half of it, by symmetry; the plane
        // y = 0 crosses the traced loops
        let [(a, sa), (b, sb)] = crossing_pair(glam::DQuat::IDENTITY);
        let r = boolean(Operation::Intersection, &[(&a, &[sa]), (&b, &[sb])]).unwrap();
        let mut cutter = Model::new(Tolerance::new(1e-7).unwrap());
        let c = primitives::add_box(&mut cutter, DVec3::new(-2.0, 0.0, -2.0), DVec3::splat(2.0))
            .unwrap();
        let half = boolean(Operation::Difference, &[(&r, &r.solids()), (&cutter, &[c])]).unwrap();
        let want = 0.5 * crossing_volume(0.6, 1.0);
        let v = volume_of(&half);
        assert!((v - want).abs() <= 1e-9 * want, "{v} vs {want}");
    }
}

mod properties {
    use super::*;
    use knotwork::boolean::{boolean, Operation};
    use knotwork::topology::{check, mass};
    use proptest::prelude::*;

    /// A random solid: a box, a cylinder (axis along x, y or z) or a sphere (its seam
    /// turned about a random axis), in the cube [-1, 1]^3, at coordinates that make
    /// coincident faces improbable.
    fn solid() -> impl Strategy<Value = (u8, [f64; 3], [f64; 3], u8)> {
        (
            0u8..3,
            prop::array::uniform3(-1.0f64..1.0),
            prop::array::uniform3(0.3f64..1.2),
            0u8..3,
        )
    }

    fn build(d: &(u8, [f64; 3], [f64; 3], u8)) -> (Model, f64) {
        use std::f64::consts::PI;
        let (kind, c, s, axis) = *d;
        let c = DVec3::from_array(c);
        let mut m = Model::new(Tolerance::new(1e-7).unwrap());
        let volume = match kind {
            0 => {
                let h = DVec3::from_array(s) * 0.5;
                primitives::add_box(&mut m, c - h, c + h).unwrap();
                8.0 * h.x * h.y * h.z
            }
            1 => {
                let z = [DVec3::X, DVec3::Y, DVec3::Z][axis as usize];
                let (r, h) = (0.5 * s[0], 2.0 * s[1]);
                let f = Frame::from_normal(c - z * (0.5 * h), z).unwrap();
                primitives::add_cylinder(&mut m, f, r, h).unwrap();
                PI * r * r * h
            }
            _ => {
                let r = 0.6 * s[0];
                // the seam turned about a random axis, so it is nowhere special
                let f = Frame::from_normal(c, DVec3::new(s[1] - 0.7, s[2] - 0.7, 1.0)).unwrap();
                primitives::add_sphere(&mut m, f, r).unwrap();
                4.0 / 3.0 * PI * r * r * r
            }
        };
        (m, volume)
    }

    /// A cylinder along y whose side reaches 3e-4 through the end cap of one along x:
    /// the union has a sliver face thinner than the deflection, two points round its
    /// loop, whose mesh is the chord its neighbours share; the mesh is closed.
    #[test]
    fn a_sliver_face_thinner_than_the_deflection_meshes_closed() {
        all_mesh_closed(
            [0.6595474274889416, 0.0, 0.0],
            [-0.4593833192612851, 0.0, 0.0],
        );
    }

    /// Union, intersection and difference of a cylinder along x centred at `ca` and one
    /// along y centred at `cb` (the sizes of a property-test case) compute and mesh
    /// closed.
    fn all_mesh_closed(ca: [f64; 3], cb: [f64; 3]) {
        let a = build(&(1, ca, [0.797528693651817, 0.6417165090434535, 0.3], 0));
        let b = build(&(1, cb, [0.9547729630426002, 0.3, 0.3], 1));
        for op in [
            Operation::Union,
            Operation::Intersection,
            Operation::Difference,
        ] {
            assert!(volume(op, &a.0, &b.0).is_some(), "{op:?}");
        }
    }

    /// A cylinder along y whose side grazes the end cap and side of one along x: their
    /// common part is a lens whose two large faces lie closer than the deflection, each
    /// meshed as its boundary alone; where both pick one diagonal (a mesh edge of four
    /// triangles), a point in its middle parts them, and the mesh is closed.
    #[test]
    fn two_faces_closer_than_the_deflection_do_not_share_a_diagonal() {
        all_mesh_closed(
            [0.6595474274889416, 0.0, -0.2654098667646871],
            [-0.4593833192612851, 0.1549911524593662, 0.0],
        );
    }

    /// A sphere whose x extreme lies a hair off its seam (its frame turned about a
    /// random axis): its face's box is its centre plus and minus its radius, so the
    /// section with a cylinder whose wall it straddles is traced whole, and the
    /// difference computes and adds up.
    #[test]
    fn a_sphere_extreme_beside_its_seam_is_in_its_box() {
        let ball = (
            2,
            [0.012252046923666883, -0.6340518233839765, 0.0],
            [0.3, 0.3, 0.9491906216068237],
            0,
        );
        let (m, _) = build(&ball);
        let faces: Vec<FaceId> = (0..m.counts().faces).map(FaceId::from_index).collect();
        let b = knotwork::topology::bbox::bounding_box(&m, &faces).unwrap();
        let (c, r) = (DVec3::from_array(ball.1), 0.6 * ball.2[0]);
        assert!((b.min - (c - r)).abs().max_element() <= 1e-12, "{b:?}");
        assert!((b.max - (c + r)).abs().max_element() <= 1e-12, "{b:?}");
        let (a, va) = build(&(
            1,
            [-0.004898436510538073, -0.0875884254029443, 0.0],
            [1.1573484551246458, 0.8804137673766727, 0.3],
            2,
        ));
        let d = volume(Operation::Difference, &a, &m).expect("the difference computes");
        let i = volume(Operation::Intersection, &a, &m).expect("the intersection computes");
        assert!(
            i > 0.0 && (d - (va - i)).abs() <= 1e-9 * va,
            "{d} vs {va} - {i}"
        );
    }

    /// A small sphere reaching out of a cylinder's wall: the section runs high on the
    /// sphere, where a straight chord in uv between two of its mesh points bends far
    /// from the chord in space; the edge is cut finer there, so no point inside the uv
    /// chord lies outside the space chord (a folded triangle refinement cannot mend),
    /// and all three results mesh closed.
    #[test]
    fn a_section_high_on_a_small_sphere_meshes_closed() {
        let (a, _) = build(&(
            1,
            [
                -0.004898436510538073,
                -0.0875884254029443,
                -0.6140144594983915,
            ],
            [1.1573484551246458, 0.8804137673766727, 0.7312366886869185],
            2,
        ));
        let (b, _) = build(&(
            2,
            [
                0.012252046923666883,
                -0.6340518233839765,
                -0.18535811569863503,
            ],
            [0.43683719548968936, 1.1404336930590904, 0.9491906216068237],
            0,
        ));
        for op in [
            Operation::Union,
            Operation::Intersection,
            Operation::Difference,
        ] {
            assert!(volume(op, &a, &b).is_some(), "{op:?}");
        }
    }

    /// The volume of a result, its shells checked closed and its solids meshed closed
    /// within a deflection of 1e-2; `None` for a typed refusal.
    fn volume(op: Operation, a: &Model, b: &Model) -> Option<f64> {
        let (sa, sb) = (a.solids(), b.solids());
        match boolean(op, &[(a, &sa[..]), (b, &sb[..])]) {
            Ok(m) => {
                let mut v = 0.0;
                let options = knotwork::tessellate::MeshOptions::new(1e-2, 0.5).unwrap();
                for s in m.solids() {
                    for &sh in &m.solid(s).unwrap().shells {
                        assert_eq!(check::check_closed_shell(&m, sh).unwrap(), vec![]);
                        v += mass::shell_volume(&m, sh).unwrap();
                    }
                    let mesh = knotwork::tessellate::mesh_solid(&m, s, &options)
                        .unwrap_or_else(|e| panic!("{op:?}: {e}"));
                    let rep = mesh.report(&m).unwrap();
                    assert_eq!((rep.edges_used_once, rep.edges_used_more), (0, 0));
                    assert!(rep.max_deviation <= 1e-2, "{rep:?}");
                }
                Some(v)
            }
            Err(
                knotwork::Error::Unsupported { .. }
                | knotwork::Error::UnsupportedFace { .. }
                | knotwork::Error::UnsupportedFacePair { .. }
                | knotwork::Error::InvalidResult { .. },
            ) => None,
            Err(e) => panic!("an untyped failure: {e}"),
        }
    }

    /// A unit box and its copy moved by every offset with coordinates in {-1, -1/2, 0,
    /// 1/2, 1}: identical boxes, boxes sharing faces, half-overlapping ones, and boxes
    /// touching along a face, an edge or at a corner. The common part is the box of
    /// sides 1 - |o|, so every volume has a closed form. Where the boxes share volume or
    /// a face, all three operations compute, with 6 faces on every box-shaped result
    /// (the pieces of each plane merged); where they touch along an edge or at a corner
    /// the union is the two boxes, two solids of 6 faces each (the edge they touch along
    /// one edge per box, on the same line and vertices, so each shell is manifold).
    #[test]
    fn boxes_placed_on_a_half_unit_grid_give_the_closed_form_volumes() {
        let unit = |o: DVec3| {
            let mut m = Model::new(Tolerance::new(1e-7).unwrap());
            primitives::add_box(&mut m, o, o + DVec3::ONE).unwrap();
            m
        };
        let a = unit(DVec3::ZERO);
        let steps = [-1.0, -0.5, 0.0, 0.5, 1.0];
        for x in steps {
            for y in steps {
                for z in steps {
                    let o = DVec3::new(x, y, z);
                    let b = unit(o);
                    let common = (DVec3::ONE - o.abs()).element_product();
                    let touching = o.to_array().iter().filter(|c| c.abs() == 1.0).count();
                    for (op, want) in [
                        (Operation::Union, 2.0 - common),
                        (Operation::Intersection, common),
                        (Operation::Difference, 1.0 - common),
                    ] {
                        let got = volume(op, &a, &b);
                        match got {
                            Some(v) => {
                                assert!((v - want).abs() <= 1e-12, "{op:?} at {o}: {v} vs {want}")
                            }
                            None => panic!("{op:?} at {o} is refused"),
                        }
                    }
                    // a result that is one box has its six faces
                    let (sa, sb) = (a.solids(), b.solids());
                    let box_shaped = [
                        (Operation::Intersection, touching == 0),
                        (Operation::Difference, touching >= 1),
                        (
                            Operation::Union,
                            o.to_array().iter().filter(|c| **c != 0.0).count() <= 1
                                && touching <= 1,
                        ),
                    ];
                    if touching >= 2 {
                        let m = boolean(Operation::Union, &[(&a, &sa[..]), (&b, &sb[..])]).unwrap();
                        let faces: Vec<usize> = m
                            .solids()
                            .iter()
                            .flat_map(|&s| m.solid(s).unwrap().shells.clone())
                            .map(|sh| m.shell(sh).unwrap().faces.len())
                            .collect();
                        assert_eq!(faces, vec![6, 6], "union at {o}");
                    }
                    for (op, one_box) in box_shaped {
                        if !one_box {
                            continue;
                        }
                        let m = boolean(op, &[(&a, &sa[..]), (&b, &sb[..])]).unwrap();
                        let faces: usize = m
                            .solids()
                            .iter()
                            .flat_map(|&s| m.solid(s).unwrap().shells.clone())
                            .map(|sh| m.shell(sh).unwrap().faces.len())
                            .sum();
                        assert_eq!(faces, 6, "{op:?} at {o}");
                    }
                }
            }
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(std::env::var("PROPTEST_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(24)))]

        /// V(A u B) + V(A n B) = V(A) + V(B), V(A - B) = V(A) - V(A n B), the same
        /// with the operands swapped and with both moved by a rigid motion (which turns
        /// the seams and poles elsewhere), every result valid and closed; a case not
        /// handled is a typed refusal, never a panic.
        #[test]
        fn volumes_add_up_and_do_not_depend_on_operand_order_or_placement(
            a in solid(),
            b in solid(),
            motion in (
                prop::array::uniform3(-1.0f64..1.0),
                prop::array::uniform3(-1.0f64..1.0),
                -1.0f64..1.0,
            ),
        ) {
            let ((ma, va), (mb, vb)) = (build(&a), build(&b));
            let u = volume(Operation::Union, &ma, &mb);
            let i = volume(Operation::Intersection, &ma, &mb);
            let d = volume(Operation::Difference, &ma, &mb);
            let (u2, i2) = (
                volume(Operation::Union, &mb, &ma),
                volume(Operation::Intersection, &mb, &ma),
            );
            let tol = 1e-8 * (va + vb);
            if let (Some(u), Some(i)) = (u, i) {
                prop_assert!((u + i - va - vb).abs() <= tol, "{u} + {i} vs {va} + {vb}");
            }
            if let (Some(d), Some(i)) = (d, i) {
                prop_assert!((d - (va - i)).abs() <= tol, "{d} vs {va} - {i}");
            }
            if let (Some(u), Some(u2)) = (u, u2) {
                prop_assert!((u - u2).abs() <= tol, "{u} vs {u2}");
            }
            if let (Some(i), Some(i2)) = (i, i2) {
                prop_assert!((i - i2).abs() <= tol, "{i} vs {i2}");
            }
            // both moved: a turn about a random axis, and a shift
            let (origin, axis, hint) = motion;
            let to = Frame::new(
                DVec3::from_array(origin),
                DVec3::from_array(axis) + DVec3::new(0.0, 0.0, 1.5),
                DVec3::new(1.0, hint, 0.3),
            )
            .unwrap();
            let place = knotwork::geometry::Placement::new(Frame::WORLD, to);
            let moved = |m: &Model| {
                let mut out = Model::new(m.tolerance());
                for s in m.solids() {
                    knotwork::topology::placed::add_placed_solid(&mut out, m, s, &place).unwrap();
                }
                out
            };
            let (pa, pb) = (moved(&ma), moved(&mb));
            for (op, here) in [(Operation::Union, u), (Operation::Intersection, i)] {
                if let (Some(v), Some(w)) = (here, volume(op, &pa, &pb)) {
                    prop_assert!((v - w).abs() <= tol, "{op:?}: {v} here, {w} moved");
                }
            }
        }
    }
}

/// The operand classifier (a ray's crossings with the exact faces) agrees with each
/// primitive's closed-form inside test at points on a grid through it, away from its
/// boundary: a box, a tilted cylinder, a cone, a sphere and a torus.
#[test]
fn points_classify_as_the_closed_forms_of_the_primitives_say() {
    use knotwork::boolean::classify::OperandClassifier;
    use knotwork::tessellate::PointClass;
    let o = DVec3::new(0.1, -0.2, 0.3);
    let a = DVec3::new(1.0, 2.0, 2.0) / 3.0;
    let frame = Frame::from_normal(o, a).unwrap();
    let axial = move |p: DVec3| ((p - o).dot(a), ((p - o) - a * (p - o).dot(a)).length());
    type Inside = Box<dyn Fn(DVec3) -> f64>;
    // each solid and the signed distance-like margin of a point (positive inside)
    let cases: Vec<(Model, Inside)> = vec![
        {
            let mut m = Model::new(Tolerance::new(1e-7).unwrap());
            primitives::add_box(&mut m, DVec3::splat(-1.0), DVec3::new(1.0, 0.5, 2.0)).unwrap();
            let f: Inside = Box::new(|p: DVec3| {
                let lo = p - DVec3::splat(-1.0);
                let hi = DVec3::new(1.0, 0.5, 2.0) - p;
                lo.min(hi).min_element()
            });
            (m, f)
        },
        {
            let mut m = Model::new(Tolerance::new(1e-7).unwrap());
            primitives::add_cylinder(&mut m, frame, 1.0, 2.0).unwrap();
            let f: Inside = Box::new(move |p: DVec3| {
                let (h, r) = axial(p);
                h.min(2.0 - h).min(1.0 - r)
            });
            (m, f)
        },
        {
            let mut m = Model::new(Tolerance::new(1e-7).unwrap());
            primitives::add_cone(&mut m, frame, 1.0, 2.0).unwrap();
            let f: Inside = Box::new(move |p: DVec3| {
                let (h, r) = axial(p);
                h.min(1.0 - h / 2.0 - r)
            });
            (m, f)
        },
        {
            let mut m = Model::new(Tolerance::new(1e-7).unwrap());
            primitives::add_sphere(&mut m, frame, 1.5).unwrap();
            let f: Inside = Box::new(move |p: DVec3| 1.5 - (p - o).length());
            (m, f)
        },
        {
            let mut m = Model::new(Tolerance::new(1e-7).unwrap());
            primitives::add_torus(&mut m, frame, 1.5, 0.5).unwrap();
            let f: Inside = Box::new(move |p: DVec3| {
                let (h, r) = axial(p);
                0.5 - (h * h + (r - 1.5) * (r - 1.5)).sqrt()
            });
            (m, f)
        },
    ];
    for (k, (m, inside)) in cases.iter().enumerate() {
        let c = OperandClassifier::new(m, &m.solids()).unwrap();
        let mut counted = [0usize; 2];
        for i in 0..9 {
            for j in 0..9 {
                for l in 0..9 {
                    let p = DVec3::new(i as f64, j as f64, l as f64) * 0.5 - DVec3::splat(2.0)
                        + DVec3::new(0.013, 0.029, 0.007);
                    let margin = inside(p);
                    if margin.abs() < 1e-3 {
                        continue;
                    }
                    let want = if margin > 0.0 {
                        PointClass::Inside
                    } else {
                        PointClass::Outside
                    };
                    assert_eq!(c.classify(p).unwrap(), want, "solid {k} at {p}");
                    counted[usize::from(margin > 0.0)] += 1;
                }
            }
        }
        assert!(counted[0] > 0 && counted[1] > 0, "solid {k}: {counted:?}");
    }
}

/// A box face through a sphere's pole, across its meridians (the sphere's axis tilted
/// 45 degrees from the face's normal): the section circle runs through the pole, and
/// the cap and the rest have their closed-form volumes.
#[test]
fn a_plane_through_a_spheres_pole_off_its_meridians_cuts_a_closed_form_cap() {
    use knotwork::boolean::{boolean, Operation};
    use knotwork::topology::{check, mass};
    use std::f64::consts::PI;
    let axis = DVec3::new(1.0, 0.0, 1.0).normalize();
    let mut a = Model::new(Tolerance::new(1e-7).unwrap());
    let s = primitives::add_sphere(&mut a, Frame::from_normal(DVec3::ZERO, axis).unwrap(), 1.0)
        .unwrap();
    let mut b = Model::new(Tolerance::new(1e-7).unwrap());
    let x = axis.x;
    let bx = primitives::add_box(&mut b, DVec3::new(x, -2.0, -2.0), DVec3::splat(2.0)).unwrap();
    let h = 1.0 - x;
    let cap = PI * h * h * (3.0 - h) / 3.0;
    for (op, want) in [
        (Operation::Intersection, cap),
        (Operation::Difference, 4.0 / 3.0 * PI - cap),
    ] {
        let r = boolean(op, &[(&a, &[s]), (&b, &[bx])]).unwrap();
        let mut v = 0.0;
        for s in r.solids() {
            for &sh in &r.solid(s).unwrap().shells {
                assert!(check::check_closed_shell(&r, sh).unwrap().is_empty());
                v += mass::shell_volume(&r, sh).unwrap();
            }
        }
        assert!((v - want).abs() <= 1e-9 * want, "{op:?}: {v} vs {want}");
    }
}

/// Faces of the two operands on one curved surface: coaxial cylinders and cones whose
/// seams lie apart or whose axes run opposite ways, equal spheres and tori about other
/// frames, and a sphere whose seam lies in the other solid's face.
mod coincident {
    use super::*;
    use knotwork::boolean::{boolean, Operation};
    use knotwork::topology::{check, mass};
    use std::f64::consts::PI;

    /// Volume, face count and solid count of a valid result (every shell closed, the
    /// solids meshed closed within 1e-2).
    fn measure(
        op: Operation,
        a: &(Model, knotwork::topology::SolidId),
        b: &(Model, knotwork::topology::SolidId),
    ) -> (f64, usize, usize) {
        let m = boolean(op, &[(&a.0, &[a.1]), (&b.0, &[b.1])])
            .unwrap_or_else(|e| panic!("{op:?}: {e}"));
        let (mut v, mut faces) = (0.0, 0);
        let options = knotwork::tessellate::MeshOptions::new(1e-2, 0.5).unwrap();
        for s in m.solids() {
            for &sh in &m.solid(s).unwrap().shells {
                assert_eq!(check::check_closed_shell(&m, sh).unwrap(), vec![], "{op:?}");
                v += mass::shell_volume(&m, sh).unwrap();
                faces += m.shell(sh).unwrap().faces.len();
            }
            let rep = knotwork::tessellate::mesh_solid(&m, s, &options)
                .unwrap()
                .report(&m)
                .unwrap();
            assert_eq!((rep.edges_used_once, rep.edges_used_more), (0, 0), "{op:?}");
        }
        (v, faces, m.solids().len())
    }

    fn solid(
        build: impl FnOnce(&mut Model) -> knotwork::topology::SolidId,
    ) -> (Model, knotwork::topology::SolidId) {
        let mut m = Model::new(Tolerance::new(1e-7).unwrap());
        let s = build(&mut m);
        (m, s)
    }

    /// Checks the three operations (and the difference the other way) against the
    /// closed forms: `va`, `vb` the operands' volumes, `vi` their common part's, and
    /// the face count of the union and intersection.
    fn check_all(
        a: &(Model, knotwork::topology::SolidId),
        b: &(Model, knotwork::topology::SolidId),
        (va, vb, vi): (f64, f64, f64),
        faces: usize,
        what: &str,
    ) {
        let tol = 1e-9 * (va + vb);
        for (op, x, y, want) in [
            (Operation::Union, a, b, va + vb - vi),
            (Operation::Intersection, a, b, vi),
            (Operation::Difference, a, b, va - vi),
            (Operation::Difference, b, a, vb - vi),
            (Operation::Union, b, a, va + vb - vi),
        ] {
            let (v, f, solids) = measure(op, x, y);
            assert!((v - want).abs() <= tol, "{what} {op:?}: {v} vs {want}");
            if op != Operation::Difference && want > 0.0 {
                assert_eq!((f, solids), (faces, 1), "{what} {op:?}");
            }
        }
    }

    /// A cylinder of radius 1 over 0 <= z <= 2 with one over 1 <= z <= 3, its seam
    /// turned or its axis running down: one side face and two caps on every result.
    #[test]
    fn coaxial_cylinders_of_one_radius_give_the_closed_forms_and_three_faces() {
        let a = solid(|m| primitives::add_cylinder(m, Frame::WORLD, 1.0, 2.0).unwrap());
        for (origin, axis, x) in [
            (
                DVec3::new(0.0, 0.0, 1.0),
                DVec3::Z,
                DVec3::new(0.3, 1.0, 0.0),
            ),
            (
                DVec3::new(0.0, 0.0, 1.0),
                DVec3::Z,
                DVec3::new(-1.0, 0.0, 0.0),
            ),
            (
                DVec3::new(0.0, 0.0, 3.0),
                -DVec3::Z,
                DVec3::new(0.6, -0.8, 0.0),
            ),
            (DVec3::new(0.0, 0.0, 3.0), -DVec3::Z, DVec3::X),
        ] {
            let b = solid(|m| {
                primitives::add_cylinder(m, Frame::new(origin, axis, x).unwrap(), 1.0, 2.0).unwrap()
            });
            check_all(&a, &b, (2.0 * PI, 2.0 * PI, PI), 3, &format!("{axis} {x}"));
        }
    }

    /// Two frustums of one cone (radius 2 at z = 0 to 0.5 at z = 3), over 0 <= z <= 2
    /// and 1 <= z <= 3, the second's seam turned.
    #[test]
    fn frustums_of_one_cone_give_the_closed_forms() {
        let frustum = |z0: f64, z1: f64| {
            PI / 3.0 * (z1 - z0) * {
                let (r0, r1) = (2.0 - 0.5 * z0, 2.0 - 0.5 * z1);
                r0 * r0 + r0 * r1 + r1 * r1
            }
        };
        let a = solid(|m| primitives::add_frustum(m, Frame::WORLD, 2.0, 1.0, 2.0).unwrap());
        let f = Frame::new(
            DVec3::new(0.0, 0.0, 1.0),
            DVec3::Z,
            DVec3::new(-0.2, 1.0, 0.0),
        )
        .unwrap();
        let b = solid(|m| primitives::add_frustum(m, f, 1.5, 0.5, 2.0).unwrap());
        check_all(
            &a,
            &b,
            (frustum(0.0, 2.0), frustum(1.0, 3.0), frustum(1.0, 2.0)),
            3,
            "frustums",
        );
    }

    /// Equal spheres and equal tori about other frames: the union and the intersection
    /// are the solid, one face (the sphere) or one (the torus); the difference is empty.
    #[test]
    fn equal_spheres_and_tori_about_other_frames_are_the_solid_or_nothing() {
        let turned = Frame::new(
            DVec3::ZERO,
            DVec3::new(1.0, 1.0, 1.0),
            DVec3::new(1.0, -1.0, 0.0),
        )
        .unwrap();
        let a = solid(|m| primitives::add_sphere(m, Frame::WORLD, 1.5).unwrap());
        let b = solid(|m| primitives::add_sphere(m, turned, 1.5).unwrap());
        let ball = 4.0 / 3.0 * PI * 1.5f64.powi(3);
        check_all(&a, &b, (ball, ball, ball), 1, "spheres");
        // the torus turned about its axis
        let about = Frame::new(DVec3::ZERO, DVec3::Z, DVec3::new(0.4, 1.0, 0.0)).unwrap();
        let a = solid(|m| primitives::add_torus(m, Frame::WORLD, 3.0, 1.0).unwrap());
        let b = solid(|m| primitives::add_torus(m, about, 3.0, 1.0).unwrap());
        let ring = 2.0 * PI * PI * 3.0;
        check_all(&a, &b, (ring, ring, ring), 1, "tori");
    }

    /// An extruded rectangle (four lines) beside a box, sharing a wall: the lines'
    /// sides are planes, so the union is one box of 6 faces and the common part of the
    /// rectangle moved half into the box is a box too.
    #[test]
    fn an_extruded_polygon_shares_its_walls_with_a_box() {
        use knotwork::geometry::line_segment;
        let extruded = |x0: f64| {
            solid(|m| {
                let c = [
                    DVec3::new(x0, 0.0, 0.0),
                    DVec3::new(x0 + 2.0, 0.0, 0.0),
                    DVec3::new(x0 + 2.0, 1.0, 0.0),
                    DVec3::new(x0, 1.0, 0.0),
                ];
                let outer: Vec<_> = (0..4)
                    .map(|k| line_segment(c[k], c[(k + 1) % 4]).unwrap())
                    .collect();
                knotwork::topology::sweeps::add_extruded_solid(m, &[outer], DVec3::Z).unwrap()
            })
        };
        let block = solid(|m| {
            primitives::add_box(m, DVec3::new(2.0, 0.0, 0.0), DVec3::new(4.0, 1.0, 1.0)).unwrap()
        });
        let (v, faces, _) = measure(Operation::Union, &extruded(0.0), &block);
        assert!((v - 4.0).abs() <= 1e-12 && faces == 6, "{v} {faces}");
        let (v, faces, _) = measure(Operation::Intersection, &extruded(1.0), &block);
        assert!((v - 1.0).abs() <= 1e-12 && faces == 6, "{v} {faces}");
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(std::env::var("PROPTEST_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(16)))]

        /// Coaxial cylinders of one radius at random heights, seams and axis senses,
        /// both moved by a random turn: every volume is the closed form of the overlap
        /// along the axis, and the union and intersection have one side face.
        #[test]
        fn coaxial_cylinders_anywhere_give_the_closed_forms(
            start in 0.2f64..1.8,
            length in 0.3f64..2.5,
            seam in 0.0f64..std::f64::consts::TAU,
            down in proptest::bool::ANY,
            turn in proptest::array::uniform3(-1.0f64..1.0),
        ) {
            let q = glam::DQuat::from_euler(glam::EulerRot::XYZ, turn[0], turn[1], turn[2]);
            let (r, z) = (0.8, q * DVec3::Z);
            let a = solid(|m| {
                primitives::add_cylinder(m, Frame::new(DVec3::ZERO, z, q * DVec3::X).unwrap(), r, 2.0).unwrap()
            });
            let x = q * DVec3::new(seam.cos(), seam.sin(), 0.0);
            let (origin, axis) = if down {
                (z * (start + length), -z)
            } else {
                (z * start, z)
            };
            let b = solid(|m| {
                primitives::add_cylinder(m, Frame::new(origin, axis, x).unwrap(), r, length).unwrap()
            });
            let overlap = (2.0f64.min(start + length) - start).max(0.0);
            let area = PI * r * r;
            check_all(&a, &b, (2.0 * area, length * area, overlap * area), 3, "coaxial");
        }
    }

    /// A sphere of radius 1.5 cut by the box z >= 0 through its centre, its poles and
    /// seam placed every way: along the plane, across it, and the seam in it (the plane
    /// holds the seam's meridian: the section runs along the seam from pole to pole).
    #[test]
    fn a_sphere_whose_seam_lies_in_the_cutting_face_gives_the_hemisphere() {
        let half = 2.0 / 3.0 * PI * 1.5f64.powi(3);
        let slab = solid(|m| {
            primitives::add_box(m, DVec3::new(-2.0, -2.0, 0.0), DVec3::splat(2.0)).unwrap()
        });
        for (axis, x) in [
            (DVec3::Y, DVec3::X),
            (DVec3::X, DVec3::Y),
            (DVec3::Y, DVec3::new(1.0, 0.0, 1.0)),
            (DVec3::Y, DVec3::Z),
            (DVec3::Z, DVec3::X),
            (DVec3::new(1.0, 2.0, 3.0), DVec3::X),
        ] {
            let ball = solid(|m| {
                primitives::add_sphere(m, Frame::new(DVec3::ZERO, axis, x).unwrap(), 1.5).unwrap()
            });
            for op in [Operation::Intersection, Operation::Difference] {
                let (v, faces, _) = measure(op, &ball, &slab);
                assert!((v - half).abs() <= 1e-9 * half, "{axis} {x} {op:?}: {v}");
                assert_eq!(faces, 2, "{axis} {x} {op:?}");
            }
            let (v, _, _) = measure(Operation::Union, &ball, &slab);
            assert!((v - 32.0 - half).abs() <= 1e-9 * 32.0, "{axis} {x}: {v}");
        }
    }
}

/// A small sphere that pokes 0.003 into a cylinder's side: their section is a closed
/// loop about 0.07 across, finer than the seed grid on the cylinder and found on the
/// sphere's; the result is the same whichever operand comes first, and the volumes add
/// up.
#[test]
fn a_sphere_just_reaching_into_a_cylinder_is_found_in_either_order() {
    use knotwork::boolean::{boolean, Operation};
    use knotwork::topology::mass;
    use std::f64::consts::PI;
    let mut a = Model::new(Tolerance::new(1e-7).unwrap());
    let c = DVec3::new(0.0, -0.9028567611996415, 0.5537054379925153);
    let (r, h) = (0.5 * 0.7683746196294364, 0.6);
    let f = Frame::from_normal(c - DVec3::X * (0.5 * h), DVec3::X).unwrap();
    primitives::add_cylinder(&mut a, f, r, h).unwrap();
    let mut b = Model::new(Tolerance::new(1e-7).unwrap());
    let c = DVec3::new(0.0, -0.3412565437277566, 0.3962943694190089);
    let rs = 0.6 * 0.33719335275343015;
    let f = Frame::from_normal(c, DVec3::new(-0.4, -0.4, 1.0)).unwrap();
    primitives::add_sphere(&mut b, f, rs).unwrap();
    let sum = PI * r * r * h + 4.0 / 3.0 * PI * rs * rs * rs;
    let volume = |op: Operation, x: &Model, y: &Model| {
        let (sx, sy) = (x.solids(), y.solids());
        let m = boolean(op, &[(x, &sx[..]), (y, &sy[..])]).unwrap();
        m.solids()
            .iter()
            .flat_map(|&s| m.solid(s).unwrap().shells.clone())
            .map(|sh| mass::shell_volume(&m, sh).unwrap())
            .sum::<f64>()
    };
    let (i1, i2) = (
        volume(Operation::Intersection, &a, &b),
        volume(Operation::Intersection, &b, &a),
    );
    let (u1, u2) = (
        volume(Operation::Union, &a, &b),
        volume(Operation::Union, &b, &a),
    );
    assert!(i1 > 1e-6, "the lens is found: {i1}");
    assert!((i1 - i2).abs() <= 1e-9 * i1, "{i1} vs {i2}");
    assert!((u1 - u2).abs() <= 1e-12 * sum, "{u1} vs {u2}");
    assert!((u1 + i1 - sum).abs() <= 1e-12 * sum, "{u1} + {i1} vs {sum}");
}

/// A sphere reaching `depth` into the side of a cylinder of radius 1 (the sphere's
/// radius 0.3, its seam turned): the intersection is a lens the seed grids of both
/// surfaces step over once the depth is small, found by the descent from the grid's
/// nearest points; the same in either order, and the volumes add up.
#[test]
fn a_sphere_grazing_a_cylinder_is_found_however_shallow() {
    use knotwork::boolean::{boolean, Operation};
    use knotwork::topology::mass;
    use std::f64::consts::PI;
    for depth in [1e-3, 1e-4, 1e-5] {
        let mut a = Model::new(Tolerance::new(1e-7).unwrap());
        let f = Frame::from_normal(DVec3::new(-1.0, 0.0, 0.0), DVec3::X).unwrap();
        primitives::add_cylinder(&mut a, f, 1.0, 2.0).unwrap();
        let mut b = Model::new(Tolerance::new(1e-7).unwrap());
        let rs = 0.3;
        let c = DVec3::new(0.1, 0.6, 0.8) * ((1.0 + rs - depth) / 1.0);
        let f = Frame::from_normal(c, DVec3::new(-0.4, 0.3, 1.0)).unwrap();
        primitives::add_sphere(&mut b, f, rs).unwrap();
        let sum = PI * 2.0 + 4.0 / 3.0 * PI * rs * rs * rs;
        let volume = |op: Operation, x: &Model, y: &Model| {
            let (sx, sy) = (x.solids(), y.solids());
            let m = boolean(op, &[(x, &sx[..]), (y, &sy[..])]).unwrap();
            m.solids()
                .iter()
                .flat_map(|&s| m.solid(s).unwrap().shells.clone())
                .map(|sh| mass::shell_volume(&m, sh).unwrap())
                .sum::<f64>()
        };
        let (i1, i2) = (
            volume(Operation::Intersection, &a, &b),
            volume(Operation::Intersection, &b, &a),
        );
        let u1 = volume(Operation::Union, &a, &b);
        assert!(
            i1 > 0.0 && i2 > 0.0,
            "{depth}: the lens is found: {i1}, {i2}"
        );
        assert!((i1 - i2).abs() <= 1e-6 * i1, "{depth}: {i1} vs {i2}");
        assert!(
            (u1 + i1 - sum).abs() <= 1e-12 * sum,
            "{depth}: {u1} + {i1} vs {sum}"
        );
    }
}
