//! Field expressions: a DAG of arithmetic over the coordinates, with shared
//! subexpressions, built by operators and compiled into a [`Tape`](super::Tape).
//!
//! Nodes are reference counted, so a subexpression used twice is one node; compiling also
//! merges nodes that are structurally equal. Constants are folded as the DAG is built.

use std::sync::Arc;

/// A monotone falloff of the squared distance `s = r^2` from a centre: the kernels of
/// the classic blobby models (each is largest at the centre and does not increase with
/// `s`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Falloff {
    /// Blinn's blobby molecule, `b e^(-a r^2)`.
    Blinn {
        /// The decay `a > 0`.
        a: f64,
        /// The height `b > 0`.
        b: f64,
    },
    /// Nishimura's metaball of height `a` and radius `b`: `a (1 - 3 r^2 / b^2)` for
    /// `r <= b/3`, `3a/2 (1 - r/b)^2` for `b/3 <= r <= b`, zero beyond.
    Nishimura {
        /// The height `a > 0`.
        a: f64,
        /// The radius `b > 0`.
        b: f64,
    },
    /// Wyvill's soft object of radius `R`: with `t = r^2/R^2`,
    /// `1 - 4/9 t^3 + 17/9 t^2 - 22/9 t` for `t <= 1`, zero beyond.
    Wyvill {
        /// The radius `R > 0`.
        radius: f64,
    },
}

impl Falloff {
    /// The value at squared distance `s >= 0`.
    pub fn value(self, s: f64) -> f64 {
        let s = s.max(0.0);
        match self {
            Falloff::Blinn { a, b } => b * (-a * s).exp(),
            Falloff::Nishimura { a, b } => {
                let b2 = b * b;
                if 9.0 * s <= b2 {
                    a * (1.0 - 3.0 * s / b2)
                } else if s < b2 {
                    let u = 1.0 - s.sqrt() / b;
                    1.5 * a * u * u
                } else {
                    0.0
                }
            }
            Falloff::Wyvill { radius } => {
                let t = s / (radius * radius);
                if t < 1.0 {
                    1.0 + t * (-22.0 / 9.0 + t * (17.0 / 9.0 - t * 4.0 / 9.0))
                } else {
                    0.0
                }
            }
        }
    }

    /// The derivative with respect to `s`.
    pub fn derivative(self, s: f64) -> f64 {
        let s = s.max(0.0);
        match self {
            Falloff::Blinn { a, b } => -a * b * (-a * s).exp(),
            Falloff::Nishimura { a, b } => {
                let b2 = b * b;
                if 9.0 * s <= b2 {
                    -3.0 * a / b2
                } else if s < b2 {
                    let r = s.sqrt();
                    -1.5 * a * (1.0 - r / b) / (b * r)
                } else {
                    0.0
                }
            }
            Falloff::Wyvill { radius } => {
                let r2 = radius * radius;
                let t = s / r2;
                if t < 1.0 {
                    (-22.0 / 9.0 + t * (34.0 / 9.0 - t * 4.0 / 3.0)) / r2
                } else {
                    0.0
                }
            }
        }
    }
}

/// One operation of the DAG (and of the tape).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Op {
    X,
    Y,
    Z,
    Const(f64),
    Neg,
    Abs,
    Square,
    /// The square root of `max(a, 0)`.
    Sqrt,
    Exp,
    Ln,
    Powi(i32),
    Falloff(Falloff),
    Add,
    Sub,
    Mul,
    Min,
    Max,
}

impl Op {
    /// How many operands it takes.
    pub(crate) fn arity(self) -> usize {
        match self {
            Op::X | Op::Y | Op::Z | Op::Const(_) => 0,
            Op::Add | Op::Sub | Op::Mul | Op::Min | Op::Max => 2,
            _ => 1,
        }
    }

    /// Whether the operands can be swapped.
    fn commutes(self) -> bool {
        matches!(self, Op::Add | Op::Mul | Op::Min | Op::Max)
    }

    /// A key equal for equal operations (constants by their bits).
    pub(crate) fn key(self) -> (u8, u64, u64) {
        match self {
            Op::X => (0, 0, 0),
            Op::Y => (1, 0, 0),
            Op::Z => (2, 0, 0),
            Op::Const(c) => (3, c.to_bits(), 0),
            Op::Neg => (4, 0, 0),
            Op::Abs => (5, 0, 0),
            Op::Square => (6, 0, 0),
            Op::Sqrt => (7, 0, 0),
            Op::Exp => (8, 0, 0),
            Op::Ln => (9, 0, 0),
            Op::Powi(n) => (10, n as u64, 0),
            Op::Falloff(Falloff::Blinn { a, b }) => (11, a.to_bits(), b.to_bits()),
            Op::Falloff(Falloff::Nishimura { a, b }) => (12, a.to_bits(), b.to_bits()),
            Op::Falloff(Falloff::Wyvill { radius }) => (13, radius.to_bits(), 0),
            Op::Add => (14, 0, 0),
            Op::Sub => (15, 0, 0),
            Op::Mul => (16, 0, 0),
            Op::Min => (17, 0, 0),
            Op::Max => (18, 0, 0),
        }
    }

    /// The value of a unary operation.
    pub(crate) fn unary(self, a: f64) -> f64 {
        match self {
            Op::Neg => -a,
            Op::Abs => a.abs(),
            Op::Square => a * a,
            Op::Sqrt => a.max(0.0).sqrt(),
            Op::Exp => a.exp(),
            Op::Ln => a.ln(),
            Op::Powi(n) => a.powi(n),
            Op::Falloff(f) => f.value(a),
            _ => f64::NAN,
        }
    }

    /// The value of a binary operation.
    pub(crate) fn binary(self, a: f64, b: f64) -> f64 {
        match self {
            Op::Add => a + b,
            Op::Sub => a - b,
            Op::Mul => a * b,
            Op::Min => a.min(b),
            Op::Max => a.max(b),
            _ => f64::NAN,
        }
    }
}

#[derive(Debug)]
pub(crate) struct Node {
    pub(crate) op: Op,
    pub(crate) args: [Option<Expr>; 2],
}

/// An expression over the coordinates `x`, `y`, `z`: a node of the field DAG.
///
/// Cloning shares the node. Arithmetic operators build new nodes (with `f64` on either
/// side), folding constants.
///
/// ```
/// use knotwork::implicit::{Expr, Tape};
/// let (x, y) = (Expr::x(), Expr::y());
/// let r = (x.square() + y.square()).sqrt() - 3.0;
/// let tape = Tape::new(&r);
/// assert_eq!(tape.value(knotwork::math::DVec3::new(3.0, 4.0, 0.0)), 2.0);
/// ```
#[derive(Debug, Clone)]
pub struct Expr(pub(crate) Arc<Node>);

impl Expr {
    fn leaf(op: Op) -> Expr {
        Expr(Arc::new(Node {
            op,
            args: [None, None],
        }))
    }

    fn unary(op: Op, a: &Expr) -> Expr {
        if let Some(c) = a.constant_value() {
            return Expr::constant(op.unary(c));
        }
        Expr(Arc::new(Node {
            op,
            args: [Some(a.clone()), None],
        }))
    }

    fn binary(op: Op, a: &Expr, b: &Expr) -> Expr {
        match (a.constant_value(), b.constant_value()) {
            (Some(p), Some(q)) => return Expr::constant(op.binary(p, q)),
            (Some(p), None) if op.commutes() => return Expr::binary(op, b, &Expr::constant(p)),
            (None, Some(q)) => match (op, q) {
                (Op::Add | Op::Sub, 0.0) | (Op::Mul, 1.0) => return a.clone(),
                // the mesher's points are finite, so a term times zero is zero
                (Op::Mul, 0.0) => return Expr::constant(0.0),
                (Op::Mul, -1.0) => return a.neg(),
                _ => {}
            },
            (Some(p), None) if op == Op::Sub && p == 0.0 => return b.neg(),
            _ => {}
        }
        Expr(Arc::new(Node {
            op,
            args: [Some(a.clone()), Some(b.clone())],
        }))
    }

    /// The coordinate `x`.
    pub fn x() -> Expr {
        Expr::leaf(Op::X)
    }

    /// The coordinate `y`.
    pub fn y() -> Expr {
        Expr::leaf(Op::Y)
    }

    /// The coordinate `z`.
    pub fn z() -> Expr {
        Expr::leaf(Op::Z)
    }

    /// The three coordinates.
    pub fn axes() -> [Expr; 3] {
        [Expr::x(), Expr::y(), Expr::z()]
    }

    /// A constant.
    pub fn constant(c: f64) -> Expr {
        Expr::leaf(Op::Const(c))
    }

    /// The constant this expression is, if it is one.
    pub fn constant_value(&self) -> Option<f64> {
        match self.0.op {
            Op::Const(c) => Some(c),
            _ => None,
        }
    }

    /// The negation.
    pub fn neg(&self) -> Expr {
        Expr::unary(Op::Neg, self)
    }

    /// The absolute value.
    pub fn abs(&self) -> Expr {
        Expr::unary(Op::Abs, self)
    }

    /// The square.
    pub fn square(&self) -> Expr {
        Expr::unary(Op::Square, self)
    }

    /// The square root of `max(self, 0)`.
    pub fn sqrt(&self) -> Expr {
        Expr::unary(Op::Sqrt, self)
    }

    /// The exponential.
    pub fn exp(&self) -> Expr {
        Expr::unary(Op::Exp, self)
    }

    /// The natural logarithm.
    pub fn ln(&self) -> Expr {
        Expr::unary(Op::Ln, self)
    }

    /// The integer power `n >= 0`.
    pub fn powi(&self, n: u32) -> Expr {
        match n {
            0 => Expr::constant(1.0),
            1 => self.clone(),
            2 => self.square(),
            _ => Expr::unary(Op::Powi(n as i32), self),
        }
    }

    /// A blobby falloff of this expression taken as a squared distance.
    pub fn falloff(&self, f: Falloff) -> Expr {
        Expr::unary(Op::Falloff(f), self)
    }

    /// The pointwise minimum.
    pub fn min(&self, o: &Expr) -> Expr {
        Expr::binary(Op::Min, self, o)
    }

    /// The pointwise maximum.
    pub fn max(&self, o: &Expr) -> Expr {
        Expr::binary(Op::Max, self, o)
    }

    /// `self` clamped to `[lo, hi]`.
    pub fn clamp(&self, lo: f64, hi: f64) -> Expr {
        self.max(&Expr::constant(lo)).min(&Expr::constant(hi))
    }

    /// This expression with `x`, `y`, `z` replaced by the given expressions (shared
    /// subexpressions stay shared).
    pub fn remap(&self, x: &Expr, y: &Expr, z: &Expr) -> Expr {
        let mut memo: std::collections::HashMap<*const Node, Expr> = Default::default();
        // Iterative post-order: deep chains (a sum of many blobs) must not overflow the
        // stack.
        let mut stack = vec![(self.clone(), false)];
        while let Some((e, expanded)) = stack.pop() {
            let key = Arc::as_ptr(&e.0);
            if memo.contains_key(&key) {
                continue;
            }
            let args: Vec<&Expr> = e.0.args.iter().flatten().collect();
            if !expanded && !args.is_empty() {
                stack.push((e.clone(), true));
                for a in args {
                    stack.push((a.clone(), false));
                }
                continue;
            }
            let mapped = match e.0.op {
                Op::X => x.clone(),
                Op::Y => y.clone(),
                Op::Z => z.clone(),
                Op::Const(_) => e.clone(),
                op => {
                    let a = &memo[&Arc::as_ptr(&args[0].0)];
                    match args.get(1) {
                        Some(b) => Expr::binary(op, a, &memo[&Arc::as_ptr(&b.0)]),
                        None => Expr::unary(op, a),
                    }
                }
            };
            memo.insert(key, mapped);
        }
        memo[&Arc::as_ptr(&self.0)].clone()
    }
}

macro_rules! binary_operator {
    ($trait:ident, $method:ident, $op:expr) => {
        impl std::ops::$trait<Expr> for Expr {
            type Output = Expr;
            fn $method(self, o: Expr) -> Expr {
                Expr::binary($op, &self, &o)
            }
        }
        impl std::ops::$trait<&Expr> for &Expr {
            type Output = Expr;
            fn $method(self, o: &Expr) -> Expr {
                Expr::binary($op, self, o)
            }
        }
        impl std::ops::$trait<&Expr> for Expr {
            type Output = Expr;
            fn $method(self, o: &Expr) -> Expr {
                Expr::binary($op, &self, o)
            }
        }
        impl std::ops::$trait<Expr> for &Expr {
            type Output = Expr;
            fn $method(self, o: Expr) -> Expr {
                Expr::binary($op, self, &o)
            }
        }
        impl std::ops::$trait<f64> for Expr {
            type Output = Expr;
            fn $method(self, o: f64) -> Expr {
                Expr::binary($op, &self, &Expr::constant(o))
            }
        }
        impl std::ops::$trait<f64> for &Expr {
            type Output = Expr;
            fn $method(self, o: f64) -> Expr {
                Expr::binary($op, self, &Expr::constant(o))
            }
        }
        impl std::ops::$trait<Expr> for f64 {
            type Output = Expr;
            fn $method(self, o: Expr) -> Expr {
                Expr::binary($op, &Expr::constant(self), &o)
            }
        }
        impl std::ops::$trait<&Expr> for f64 {
            type Output = Expr;
            fn $method(self, o: &Expr) -> Expr {
                Expr::binary($op, &Expr::constant(self), o)
            }
        }
    };
}

binary_operator!(Add, add, Op::Add);
binary_operator!(Sub, sub, Op::Sub);
binary_operator!(Mul, mul, Op::Mul);

impl std::ops::Neg for Expr {
    type Output = Expr;
    fn neg(self) -> Expr {
        Expr::neg(&self)
    }
}

impl std::ops::Neg for &Expr {
    type Output = Expr;
    fn neg(self) -> Expr {
        Expr::neg(self)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn falloffs_are_continuous_and_their_derivatives_match_differences() {
        let kernels = [
            Falloff::Blinn { a: 0.7, b: 1.3 },
            Falloff::Nishimura { a: 1.0, b: 2.0 },
            Falloff::Wyvill { radius: 1.5 },
        ];
        for f in kernels {
            let mut prev = f.value(0.0);
            for k in 1..400 {
                let s = k as f64 * 0.02;
                let v = f.value(s);
                assert!(v <= prev + 1e-15, "{f:?} increases at {s}");
                assert!((v - prev).abs() < 0.05, "{f:?} jumps at {s}");
                let h = 1e-6;
                let fd = (f.value(s + h) - f.value(s - h)) / (2.0 * h);
                assert!((fd - f.derivative(s)).abs() < 1e-5, "{f:?} at {s}");
                prev = v;
            }
        }
        // the closed values at the knots of the piecewise kernels
        let n = Falloff::Nishimura { a: 1.0, b: 3.0 };
        assert!((n.value(1.0) - 2.0 / 3.0).abs() < 1e-15);
        assert_eq!(n.value(9.0), 0.0);
        assert_eq!(Falloff::Wyvill { radius: 2.0 }.value(4.0), 0.0);
        assert!((Falloff::Wyvill { radius: 2.0 }.value(0.0) - 1.0).abs() < 1e-15);
    }

    #[test]
    fn constants_fold_and_remap_substitutes_the_coordinates() {
        let x = Expr::x();
        assert_eq!(
            (Expr::constant(2.0) * 3.0 + 1.0).constant_value(),
            Some(7.0)
        );
        assert!(Arc::ptr_eq(&(&x * 1.0).0, &x.0));
        assert!(Arc::ptr_eq(&(&x + 0.0).0, &x.0));
        let e = (&x * &x).remap(&Expr::constant(3.0), &Expr::y(), &Expr::z());
        assert_eq!(e.constant_value(), Some(9.0));
    }
}
