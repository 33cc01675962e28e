//! The compiled form of a field expression: its operations in evaluation order (each
//! computed once, however often the DAG shares it), with the value columns assigned so
//! that a batch evaluation touches as few as it can.

use super::expr::{Expr, Node, Op};
use std::collections::HashMap;
use std::sync::Arc;

/// A field expression compiled for evaluation: single-assignment operations in
/// dependency order, the last one the field's value.
#[derive(Debug, Clone, PartialEq)]
pub struct Tape {
    /// The operations; operation `i` defines value `i`.
    pub(crate) ops: Vec<Op>,
    /// The operands of each operation (value ids; unused ones are 0).
    pub(crate) args: Vec<[u32; 2]>,
    /// The column each operation writes in a batch evaluation.
    pub(crate) slot: Vec<u32>,
    /// The number of columns.
    pub(crate) slots: usize,
}

/// How interval evaluation over a region resolved one min or max.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Choice {
    /// Both operands can win somewhere in the region (or the operation is not a min or
    /// max).
    Both,
    /// The first operand wins everywhere in the region.
    First,
    /// The second operand wins everywhere in the region.
    Second,
}

/// An operation's identity for merging: its kind and the bits of its parameters.
type OpKey = (u8, u64, u64);

impl Tape {
    /// Compiles an expression, merging structurally equal subexpressions.
    pub fn new(e: &Expr) -> Tape {
        let mut ops = Vec::new();
        let mut args = Vec::new();
        let mut by_node: HashMap<*const Node, u32> = HashMap::new();
        let mut by_key: HashMap<(OpKey, [u32; 2]), u32> = HashMap::new();
        let mut stack = vec![(e.clone(), false)];
        while let Some((n, expanded)) = stack.pop() {
            let ptr = Arc::as_ptr(&n.0);
            if by_node.contains_key(&ptr) {
                continue;
            }
            let operands: Vec<&Expr> = n.0.args.iter().flatten().collect();
            if !expanded && !operands.is_empty() {
                stack.push((n.clone(), true));
                for a in operands.iter().rev() {
                    stack.push(((*a).clone(), false));
                }
                continue;
            }
            let mut a = [0u32; 2];
            for (k, o) in operands.iter().enumerate() {
                a[k] = by_node[&Arc::as_ptr(&o.0)];
            }
            if matches!(n.0.op, Op::Add | Op::Mul | Op::Min | Op::Max) && a[1] < a[0] {
                a.swap(0, 1);
            }
            let id = *by_key.entry((n.0.op.key(), a)).or_insert_with(|| {
                ops.push(n.0.op);
                args.push(a);
                (ops.len() - 1) as u32
            });
            by_node.insert(ptr, id);
        }
        // The root may have been merged into an earlier node: move it last.
        let root = by_node[&Arc::as_ptr(&e.0)] as usize;
        let keep = vec![true; ops.len()];
        Tape::emit(
            &ops,
            &args,
            &keep,
            &(0..ops.len() as u32).collect::<Vec<_>>(),
            root,
        )
    }

    /// The number of operations.
    pub fn len(&self) -> usize {
        self.ops.len()
    }

    /// Whether the tape has no operations (never: a tape has at least its value).
    pub fn is_empty(&self) -> bool {
        self.ops.is_empty()
    }

    /// The field's value at one point (the batch evaluator is the fast path).
    pub fn value(&self, p: crate::math::DVec3) -> f64 {
        let mut v = vec![0.0; self.ops.len()];
        for (i, op) in self.ops.iter().enumerate() {
            let [a, b] = self.args[i].map(|k| k as usize);
            v[i] = match *op {
                Op::X => p.x,
                Op::Y => p.y,
                Op::Z => p.z,
                Op::Const(c) => c,
                op if op.arity() == 1 => op.unary(v[a]),
                op => op.binary(v[a], v[b]),
            };
        }
        v[self.ops.len() - 1]
    }

    /// The tape with each resolved min and max replaced by its winning operand and what
    /// only the losers used dropped; `None` when nothing was resolved.
    pub(crate) fn simplify(&self, choices: &[Choice]) -> Option<Tape> {
        if choices.iter().all(|&c| c == Choice::Both) {
            return None;
        }
        let n = self.ops.len();
        // What stands for each value once resolved operations forward their winner.
        let mut repr: Vec<u32> = (0..n as u32).collect();
        for i in 0..n {
            repr[i] = match choices[i] {
                Choice::Both => i as u32,
                Choice::First => repr[self.args[i][0] as usize],
                Choice::Second => repr[self.args[i][1] as usize],
            };
        }
        let root = repr[n - 1] as usize;
        let mut live = vec![false; n];
        live[root] = true;
        for i in (0..=root).rev() {
            if live[i] {
                for k in 0..self.ops[i].arity() {
                    live[repr[self.args[i][k] as usize] as usize] = true;
                }
            }
        }
        Some(Tape::emit(&self.ops, &self.args, &live, &repr, root))
    }

    /// A new tape of the kept operations up to `root` (operands read through `repr`),
    /// renumbered, with columns assigned.
    fn emit(ops: &[Op], args: &[[u32; 2]], keep: &[bool], repr: &[u32], root: usize) -> Tape {
        let mut id = vec![u32::MAX; ops.len()];
        let mut t = Tape {
            ops: Vec::new(),
            args: Vec::new(),
            slot: Vec::new(),
            slots: 0,
        };
        let order = (0..root).filter(|&i| keep[i]).chain(std::iter::once(root));
        for i in order {
            let mut a = [0u32; 2];
            for k in 0..ops[i].arity() {
                a[k] = id[repr[args[i][k] as usize] as usize];
            }
            id[i] = t.ops.len() as u32;
            t.ops.push(ops[i]);
            t.args.push(a);
        }
        t.assign_slots();
        t
    }

    /// Columns by liveness: an operation's column is freed after its last reader, and
    /// never shared with its own operands (so each batch loop reads and writes distinct
    /// columns).
    fn assign_slots(&mut self) {
        let n = self.ops.len();
        let mut last_use = vec![0usize; n];
        for i in 0..n {
            for k in 0..self.ops[i].arity() {
                last_use[self.args[i][k] as usize] = i;
            }
        }
        let mut free: Vec<u32> = Vec::new();
        self.slot = vec![0; n];
        self.slots = 0;
        for i in 0..n {
            self.slot[i] = free.pop().unwrap_or_else(|| {
                self.slots += 1;
                (self.slots - 1) as u32
            });
            for k in 0..self.ops[i].arity() {
                let a = self.args[i][k] as usize;
                if last_use[a] == i && (k == 0 || self.args[i][0] != self.args[i][1]) {
                    free.push(self.slot[a]);
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::DVec3;

    #[test]
    fn shared_and_equal_subexpressions_compile_once() {
        let [x, y, _] = Expr::axes();
        let r2 = x.square() + y.square();
        // the same sum built twice, and once with its operands swapped
        let other = y.square() + x.square();
        let e = r2.sqrt() + r2.sqrt() * 2.0 + other;
        let t = Tape::new(&e);
        // x, y, x^2, y^2, sum, sqrt, 2, sqrt*2, sqrt + sqrt*2, + sum
        assert_eq!(t.len(), 10);
        let p = DVec3::new(3.0, 4.0, 0.0);
        assert_eq!(t.value(p), 5.0 + 10.0 + 25.0);
        assert!(t.slots < t.len());
    }

    #[test]
    fn a_resolved_min_drops_the_losing_branch() {
        let [x, y, z] = Expr::axes();
        let e = (x.square() + y.square()).min(&(z - 100.0));
        let t = Tape::new(&e);
        let mut choices = vec![Choice::Both; t.len()];
        *choices.last_mut().unwrap() = Choice::Second;
        let s = t.simplify(&choices).unwrap();
        // z, 100, z - 100
        assert_eq!(s.len(), 3);
        assert_eq!(s.value(DVec3::new(1.0, 2.0, 3.0)), -97.0);
    }
}
