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
    EdgeUseCount {
        /// The edge.
        edge: EdgeId,
        /// How many loops use it.
        uses: usize,
    },
    /// The two uses run the same way: the faces' orientations disagree.
    EdgeSameDirection {
        /// The edge.
        edge: EdgeId,
    },
    /// `V - E + F - (L - F) = 2 (S - G)` fails for a single closed shell of genus `G`
    /// (`L - F` counts the holes of faces).
    EulerPoincare {
        /// `V - E + F - (L - F)` as counted.
        value: i64,
    },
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

/// The problems of a shell meant to be closed; empty when it is valid.
pub fn check_closed_shell(model: &Model, shell: ShellId) -> Result<Vec<ShellProblem>> {
    let sh = model.shell(shell)?;
    // per edge: the directions in which face loops run it
    let mut uses: BTreeMap<EdgeId, Vec<bool>> = BTreeMap::new();
    let (mut loops, mut vertices) = (0usize, std::collections::BTreeSet::new());
    for &fid in &sh.faces {
        let f = model.face(fid)?;
        for &l in std::iter::once(&f.outer).chain(&f.holes) {
            loops += 1;
            for c in &model.loop_(l)?.coedges {
                let e = model.edge(c.edge)?;
                vertices.insert(e.start);
                vertices.insert(e.end);
                // a degenerate edge (a pole) is used once and counts for nothing
                if !is_degenerate(model, c.edge)? {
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
pub fn is_degenerate(model: &Model, edge: EdgeId) -> Result<bool> {
    let e = model.edge(edge)?;
    let c = model.curve(e.curve)?;
    let p = c.point(e.range.0)?;
    let tol = model.tolerance().get();
    for k in 1..=8 {
        let t = e.range.0 + (e.range.1 - e.range.0) * k as f64 / 8.0;
        if (c.point(t)? - p).length() > tol {
            return Ok(false);
        }
    }
    Ok(true)
}
