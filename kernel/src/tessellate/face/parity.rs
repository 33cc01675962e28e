//! Which triangles lie inside the trim loops, by parity of the constraint edges crossed.

use super::*;

/// Marks the triangles outside the loops: odd parity of the constraint edges crossed
/// from the outside is inside.
pub(super) fn mark_outside(cdt: &mut Cdt) {
    let depth = crossings_from_outside(cdt);
    for h in cdt.fixed_inner_faces() {
        let d = depth[h.index()];
        cdt.face_data_mut(h).0 = d == u32::MAX || d.is_multiple_of(2);
    }
}

/// Per face, the fewest constraint edges a path from the outside crosses to reach it
/// (`u32::MAX` where none reaches it).
fn crossings_from_outside(cdt: &Cdt) -> Vec<u32> {
    let n = cdt.num_all_faces();
    let mut depth = vec![u32::MAX; n];
    let mut queue: VecDeque<FixedFaceHandle<spade::handles::InnerTag>> = VecDeque::with_capacity(n);
    for f in cdt.inner_faces() {
        for e in f.adjacent_edges() {
            if e.rev().face().is_outer() {
                let d = e.is_constraint_edge() as u32;
                let i = f.fix().index();
                if d < depth[i] {
                    depth[i] = d;
                    if d == 0 {
                        queue.push_front(f.fix());
                    } else {
                        queue.push_back(f.fix());
                    }
                }
            }
        }
    }
    while let Some(fh) = queue.pop_front() {
        let f = cdt.face(fh);
        let d0 = depth[fh.index()];
        for e in f.adjacent_edges() {
            let Some(nb) = e.rev().face().as_inner() else {
                continue;
            };
            let step = e.is_constraint_edge() as u32;
            let d = d0 + step;
            let i = nb.fix().index();
            if d < depth[i] {
                depth[i] = d;
                if step == 0 {
                    queue.push_front(nb.fix());
                } else {
                    queue.push_back(nb.fix());
                }
            }
        }
    }
    depth
}
