//! Layer 7: Boolean operations on solids, staged as OCCT's Boolean component is: first
//! everything is intersected, in increasing dimension, into one shared store, then faces
//! are split along the section edges, classified and selected per operation, and the
//! kept pieces assembled. The closed forms the intersection stages use are in
//! [`crate::geometry`] ([`crate::geometry::intersect_surfaces`],
//! [`crate::geometry::intersect_curve_surface`]).
//!
//! - [`broad_phase`]: which faces of two sets can meet, by boxes that surely hold them;
//! - [`section`]: the section edges of two faces, bounded by both faces' trims;
//! - [`paves`]: the shared store: every section end placed once as a vertex, and the
//!   parameters where operand edges are split;
//! - [`split`]: each face cut into pieces along its section edges, in its uv plane;
//! - [`classify`]: each piece inside, outside or on the other operand;
//! - [`assemble`]: the kept pieces made into faces, shells and solids, checked.
//!
//! ```
//! use knotwork::boolean::{boolean, Operation};
//! use knotwork::math::{DVec3, Tolerance};
//! use knotwork::topology::{mass, primitives, Model};
//!
//! let mut a = Model::new(Tolerance::new(1e-7)?);
//! let box_a = primitives::add_box(&mut a, DVec3::ZERO, DVec3::splat(2.0))?;
//! let mut b = Model::new(Tolerance::new(1e-7)?);
//! let box_b = primitives::add_box(&mut b, DVec3::ONE, DVec3::splat(3.0))?;
//! let common = boolean(Operation::Intersection, &[(&a, &[box_a]), (&b, &[box_b])])?;
//! let shell = common.solid(common.solids()[0])?.shells[0];
//! assert!((mass::shell_volume(&common, shell)? - 1.0).abs() < 1e-9);
//! # Ok::<(), knotwork::Error>(())
//! ```

pub mod assemble;
pub mod broad_phase;
pub mod classify;
pub mod paves;
mod same_domain;
pub mod section;
pub mod split;
mod touching;
mod unify;

use crate::geometry::Placement;
use crate::math::{DVec2, DVec3, Tolerance};
use crate::tessellate::PointClass;
use crate::topology::{bbox, check, placed, FaceId, Model, SolidId};
use crate::{Error, Result};
use assemble::Kept;
use classify::OperandClassifier;
use std::collections::BTreeMap;

/// A Boolean operation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Operation {
    /// Everything inside any operand.
    Union,
    /// What is inside the first operand and inside none of the others.
    Difference,
    /// What is inside every operand.
    Intersection,
}

/// The `op` of `operands`, each some solids of a model (taken together as one region),
/// combined left to right: a new model holding the result's solids (none when the
/// result is empty), valid and closed. Operands must be valid closed solids.
pub fn boolean(op: Operation, operands: &[(&Model, &[SolidId])]) -> Result<Model> {
    boolean_with_progress(op, operands, &|_, _| {})
}

/// [`boolean`], calling `progress(done, total)` after each pass: a pass combines the
/// result so far with one operand, or with several that lie apart (they go in one pass).
pub fn boolean_with_progress(
    op: Operation,
    operands: &[(&Model, &[SolidId])],
    progress: &dyn Fn(usize, usize),
) -> Result<Model> {
    let Some(((first, solids), rest)) = operands.split_first() else {
        return Err(Error::InvalidOperand {
            operand: 0,
            why: "a Boolean operation needs at least one operand".into(),
        });
    };
    for (k, (m, s)) in operands.iter().enumerate() {
        check_operand(m, s, k)?;
    }
    let mut acc: Option<Model> = None;
    let runs = batches(op, rest)?;
    let passes = runs.len();
    for (done, run) in runs.into_iter().enumerate() {
        let (m, tools): (&Model, Vec<SolidId>) = match &run {
            Run::One(m, s) => (m, s.to_vec()),
            Run::Merged(m) => (m, m.solids()),
        };
        let next = match &acc {
            Some(a) => combine(op, (a, &a.solids()), (m, &tools))?,
            None => combine(op, (first, solids), (m, &tools))?,
        };
        let empty = next.solids().is_empty();
        acc = Some(next);
        progress(done + 1, passes);
        if empty && op != Operation::Union {
            // nothing is left to take from or to share
            break;
        }
    }
    match acc {
        Some(a) => Ok(a),
        None => copy_solids(first, solids, first.tolerance()),
    }
}

/// A solid's box, its lowest and highest corners.
type SolidBox = (DVec3, DVec3);

/// A run of operands combined in one pass: one operand as it is, or several copied
/// into one model.
enum Run<'a> {
    One(&'a Model, &'a [SolidId]),
    Merged(Model),
}

/// The operands after the first, in order, gathered into runs whose solids' boxes are
/// apart (a union or difference with solids that cannot meet is one with all of them at
/// once: the drills of a plate are one operand), a run of several copied into one model.
fn batches<'a>(op: Operation, rest: &[(&'a Model, &'a [SolidId])]) -> Result<Vec<Run<'a>>> {
    // each run's operands (indices into `rest`) and its solids' boxes
    let mut runs: Vec<(Vec<usize>, Vec<SolidBox>)> = Vec::new();
    for (k, (m, solids)) in rest.iter().enumerate() {
        let tol = m.tolerance();
        let boxes = solids
            .iter()
            .map(|&s| solid_box(m, s))
            .collect::<Result<Vec<_>>>()?;
        let apart = |a: &SolidBox, b: &SolidBox| a.1.cmplt(b.0).any() || b.1.cmplt(a.0).any();
        let joins = op != Operation::Intersection
            && runs.last().is_some_and(|(members, run_boxes)| {
                rest[members[0]].0.tolerance() == tol
                    && run_boxes.iter().all(|r| boxes.iter().all(|b| apart(r, b)))
                    && boxes
                        .iter()
                        .enumerate()
                        .all(|(i, a)| boxes[i + 1..].iter().all(|b| apart(a, b)))
            });
        if !joins {
            runs.push((Vec::new(), Vec::new()));
        }
        let last = runs.len() - 1;
        runs[last].0.push(k);
        runs[last].1.extend(boxes);
    }
    let mut out = Vec::with_capacity(runs.len());
    for (members, _) in runs {
        if let [k] = members[..] {
            out.push(Run::One(rest[k].0, rest[k].1));
            continue;
        }
        let mut run = Model::new(rest[members[0]].0.tolerance());
        for k in members {
            let (m, solids) = rest[k];
            for &s in solids {
                placed::add_placed_solid(&mut run, m, s, &Placement::IDENTITY)?;
            }
        }
        out.push(Run::Merged(run));
    }
    Ok(out)
}

fn check_operand(m: &Model, solids: &[SolidId], k: usize) -> Result<()> {
    for &s in solids {
        for &sh in &m.solid(s)?.shells {
            if let Some(p) = check::check_closed_shell(m, sh)?.first() {
                return Err(Error::InvalidOperand {
                    operand: k,
                    why: format!("solid {}: {p}", s.index()),
                });
            }
        }
    }
    Ok(())
}

fn copy_solids(m: &Model, solids: &[SolidId], tol: Tolerance) -> Result<Model> {
    let mut out = Model::new(tol);
    for &s in solids {
        placed::add_placed_solid(&mut out, m, s, &Placement::IDENTITY)?;
    }
    Ok(out)
}

/// A box that holds the solid, widened by twice the model's tolerance: solids whose
/// boxes are apart cannot meet.
pub(crate) fn solid_box(m: &Model, solid: SolidId) -> Result<(DVec3, DVec3)> {
    let b = bbox::bounding_box(m, &faces_of(m, &[solid])?)?;
    let margin = DVec3::splat(2.0 * m.tolerance().get());
    Ok((b.min - margin, b.max + margin))
}

fn faces_of(m: &Model, solids: &[SolidId]) -> Result<Vec<FaceId>> {
    let mut out = Vec::new();
    for &s in solids {
        for &sh in &m.solid(s)?.shells {
            out.extend(m.shell(sh)?.faces.iter().copied());
        }
    }
    Ok(out)
}

/// Which pieces the operation keeps, by where each lies against the other operand:
/// `Some(flip)` to keep it (turned when `flip`), `None` to drop it.
fn keep(op: Operation, first: bool, class: PointClass) -> Option<bool> {
    use Operation::*;
    use PointClass::*;
    match (op, first, class) {
        (Union, _, Outside) | (Intersection, _, Inside) | (Difference, true, Outside) => {
            Some(false)
        }
        (Difference, false, Inside) => Some(true),
        _ => None,
    }
}

/// Two operands combined: both copied into one work model, intersected, split,
/// classified, selected and assembled.
fn combine(op: Operation, a: (&Model, &[SolidId]), b: (&Model, &[SolidId])) -> Result<Model> {
    let tol = if a.0.tolerance().get() >= b.0.tolerance().get() {
        a.0.tolerance()
    } else {
        b.0.tolerance()
    };
    let mut work = Model::new(tol);
    let mut copy = |(m, solids): (&Model, &[SolidId])| -> Result<Vec<SolidId>> {
        solids
            .iter()
            .map(|&s| placed::add_placed_solid(&mut work, m, s, &Placement::IDENTITY))
            .collect()
    };
    let (sa, sb) = (copy(a)?, copy(b)?);
    let (fa, fb) = (faces_of(&work, &sa)?, faces_of(&work, &sb)?);
    let paves = paves::fill(&work, &fa, &fb)?;
    let mut on_face: BTreeMap<FaceId, Vec<usize>> = BTreeMap::new();
    for (k, (sec, _)) in paves.sections.iter().enumerate() {
        on_face.entry(sec.faces.0).or_default().push(k);
        on_face.entry(sec.faces.1).or_default().push(k);
    }
    let mut partners: BTreeMap<FaceId, Vec<FaceId>> = BTreeMap::new();
    for &(x, y) in &paves.same_domain {
        partners.entry(x).or_default().push(y);
        partners.entry(y).or_default().push(x);
    }
    let classifiers_a = OperandClassifier::new(&work, &sa)?;
    let classifiers_b = OperandClassifier::new(&work, &sb)?;
    let mut kept = Vec::new();
    for (first, faces, others) in [(true, &fa, &classifiers_b), (false, &fb, &classifiers_a)] {
        for &f in faces {
            let sections = on_face.get(&f).map(Vec::as_slice).unwrap_or(&[]);
            for piece in split::split_face(&work, &paves, f, sections)? {
                let uv = classify::interior_point(&piece)?;
                let p = work.surface(work.face(f)?.surface)?.point(uv.x, uv.y)?;
                let on = partners.get(&f).map(Vec::as_slice).unwrap_or(&[]);
                let verdict = match coinciding(&work, f, uv, p, on)? {
                    Some(same_side) => keep_coinciding(op, first, same_side),
                    None => match others.classify(p)? {
                        PointClass::OnBoundary => {
                            return Err(Error::UnsupportedFace {
                                face: f.index(),
                                what: "a piece of a face on the other operand's boundary",
                                why: "only pieces of faces on one plane are merged",
                            })
                        }
                        class => keep(op, first, class),
                    },
                };
                if let Some(flip) = verdict {
                    kept.push(Kept { piece, flip });
                }
            }
        }
    }
    let kept = unify::merge_same_surface(&work, &paves, kept)?;
    assemble::assemble(&work, &paves, &kept)
}

/// Whether the piece of `face` at `uv` (the point `p`) lies on one of the faces of the
/// other operand on its surface, and if so whether their normals agree (the solids lie
/// on one side of it) or oppose.
fn coinciding(
    model: &Model,
    face: FaceId,
    uv: DVec2,
    p: DVec3,
    partners: &[FaceId],
) -> Result<Option<bool>> {
    for &q in partners {
        if section::inside_face(model, q, p)? {
            let sq = model.surface(model.face(q)?.surface)?;
            let Some(uq) = sq.analytic_parameters(p) else {
                continue;
            };
            let same = face_normal(model, face, uv)?.dot(face_normal(model, q, uq)?) > 0.0;
            return Ok(Some(same));
        }
    }
    Ok(None)
}

/// The outward normal of a face (its surface's, turned on a reversed face).
fn face_normal(model: &Model, face: FaceId, uv: DVec2) -> Result<DVec3> {
    let f = model.face(face)?;
    let d = model.surface(f.surface)?.derivatives2(uv.x, uv.y)?;
    let n = d[1][0].cross(d[0][1]);
    Ok(if f.reversed { -n } else { n })
}

/// Which of two coinciding pieces the operation keeps: with both solids on one side, a
/// union or intersection keeps one (the first operand's) and a difference neither;
/// with the solids on either side, only a difference keeps one (the first's).
fn keep_coinciding(op: Operation, first: bool, same_side: bool) -> Option<bool> {
    let keeps = match op {
        Operation::Union | Operation::Intersection => same_side,
        Operation::Difference => !same_side,
    };
    (keeps && first).then_some(false)
}
