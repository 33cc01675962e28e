//! Validity of shells (a BRepCheck-like pass): every edge of a closed shell used by
//! exactly two faces, in opposite directions once the faces' orientations are applied,
//! and the Euler-Poincaré relation.

use super::ids::{EdgeId, ShellId};
use super::model::Model;
use crate::Result;
use std::collections::BTreeMap;

/// One thing wrong with a shell.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum ShellProblem {
    /// A closed shell needs every edge used exactly twice.
    EdgeUseCount { edge: EdgeId, uses: usize },
    /// The two uses run the same way: the faces' orientations disagree.
    EdgeSameDirection { edge: EdgeId },
    /// `V - E + F - (L - F) = 2 (S - G)` fails for a single closed shell of genus `G`
    /// (`L - F` counts the holes of faces).
    EulerPoincare { value: i64 },
}

impl std::fmt::Display for ShellProblem {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ShellProblem::EdgeUseCount { edge, uses } => {
                write!(
                    f,
                    "{edge} is used by {uses} face loops, a closed shell needs 2"
                )
            }
            ShellProblem::EdgeSameDirection { edge } => {
                write!(
                    f,
                    "{edge} is used twice in the same direction: face orientations disagree"
                )
            }
            ShellProblem::EulerPoincare { value } => write!(
                f,
                "V - E + F - (L - F) = {value}: not 2 - 2g for any genus g >= 0"
            ),
        }
    }
}

impl Model {
    /// The problems of a shell meant to be closed; empty when it is valid.
    pub fn check_closed_shell(&self, shell: ShellId) -> Result<Vec<ShellProblem>> {
        let sh = self.shell(shell)?;
        // per edge: the directions in which face loops run it
        let mut uses: BTreeMap<EdgeId, Vec<bool>> = BTreeMap::new();
        let (mut loops, mut vertices) = (0usize, std::collections::BTreeSet::new());
        for &fid in &sh.faces {
            let f = self.face(fid)?;
            for &l in std::iter::once(&f.outer).chain(&f.holes) {
                loops += 1;
                for c in &self.loop_(l)?.coedges {
                    let e = self.edge(c.edge)?;
                    vertices.insert(e.start);
                    vertices.insert(e.end);
                    // a degenerate edge (a pole) is used once and counts for nothing
                    if !self.is_degenerate(c.edge)? {
                        uses.entry(c.edge)
                            .or_default()
                            .push(c.reversed != f.reversed);
                    }
                }
            }
        }
        let mut problems = Vec::new();
        for (&edge, dirs) in &uses {
            if dirs.len() != 2 {
                problems.push(ShellProblem::EdgeUseCount {
                    edge,
                    uses: dirs.len(),
                });
            } else if dirs[0] == dirs[1] {
                problems.push(ShellProblem::EdgeSameDirection { edge });
            }
        }
        let (v, e, fc) = (
            vertices.len() as i64,
            uses.len() as i64,
            sh.faces.len() as i64,
        );
        let value = v - e + fc - (loops as i64 - fc);
        if value > 2 || value % 2 != 0 {
            problems.push(ShellProblem::EulerPoincare { value });
        }
        Ok(problems)
    }

    /// True when the edge's curve is a single point over its range (a pole).
    pub fn is_degenerate(&self, edge: EdgeId) -> Result<bool> {
        let e = self.edge(edge)?;
        let c = self.curve(e.curve)?;
        let p = c.point(e.range.0)?;
        let tol = self.tolerance().get();
        for k in 1..=8 {
            let t = e.range.0 + (e.range.1 - e.range.0) * k as f64 / 8.0;
            if (c.point(t)? - p).length() > tol {
                return Ok(false);
            }
        }
        Ok(true)
    }

    /// The volume enclosed by a closed shell (divergence theorem over its faces, about
    /// [`Model::shell_reference_point`]).
    pub fn shell_volume(&self, shell: ShellId) -> Result<f64> {
        let about = self.shell_reference_point(shell)?;
        let mut v = 0.0;
        for &f in &self.shell(shell)?.faces {
            v += self.face_volume_term(f, about)?;
        }
        Ok(v)
    }

    /// The centroid of the volume a closed shell encloses (divergence theorem).
    pub fn shell_centroid(&self, shell: ShellId) -> Result<crate::math::DVec3> {
        let about = self.shell_reference_point(shell)?;
        let (mut m, mut v) = (crate::math::DVec3::ZERO, 0.0);
        for &f in &self.shell(shell)?.faces {
            m += self.face_moment_term(f, about)?;
            v += self.face_volume_term(f, about)?;
        }
        if v == 0.0 || !v.is_finite() {
            return Err(crate::Error::Degenerate {
                what: "shell",
                why: "it encloses no volume",
            });
        }
        Ok(about + m / v)
    }

    /// The point the volume integrals of a shell are taken about: the mean of its edge
    /// uses' end vertices (each vertex as often as a loop's edge use ends at it, as OCCT
    /// weighs them). On a shell whose faces meet exactly any point gives the same volume;
    /// where they meet only within the tolerance, the gaps make the divergence integral
    /// depend on the point, and a point inside the body keeps that term small, the same
    /// wherever the body is placed, and equal to OCCT's convention.
    pub fn shell_reference_point(&self, shell: ShellId) -> Result<crate::math::DVec3> {
        let (mut sum, mut n) = (crate::math::DVec3::ZERO, 0usize);
        for &f in &self.shell(shell)?.faces {
            let face = self.face(f)?;
            for &l in std::iter::once(&face.outer).chain(&face.holes) {
                for c in &self.loop_(l)?.coedges {
                    let e = self.edge(c.edge)?;
                    sum += self.vertex(e.start)?.point + self.vertex(e.end)?.point;
                    n += 2;
                }
            }
        }
        Ok(if n == 0 { sum } else { sum / n as f64 })
    }

    /// The total area of a shell's faces.
    pub fn shell_area(&self, shell: ShellId) -> Result<f64> {
        let mut a = 0.0;
        for &f in &self.shell(shell)?.faces {
            a += self.face_area(f)?;
        }
        Ok(a)
    }
}
