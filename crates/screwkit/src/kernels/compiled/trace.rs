//! Recording a kernel's arithmetic: [`Traced`] is a [`Real`] whose operations append to a tape
//! instead of computing, with every constant of the chain folded in as it is recorded.
//!
//! The kernels' control flow depends only on the chain (a joint's kind, its fixed transform's
//! form), never on the state, so one run on traced numbers records every operation a call does,
//! in the order it does them. What is recorded is what `f64` would compute, less:
//! - operations on constants alone (computed now, with the same IEEE operations);
//! - products with 0 and ±1 and sums with 0 (x·0 = 0, x·1 = x, x + 0 = x, a·b + 0 = a·b, ...);
//! - an operation already recorded on the same operands (`a + b` and `b + a` are one);
//! - negations, moved into the operation that uses them: a + (−b) as a − b, (−a)·c as a·(−c)
//!   for a constant c, and with FMA (−a)·b + c, a·b + (−c) and −(a·b + c) as the fused forms
//!   −(a·b) + c, a·b − c and −(a·b) − c (`vfnmadd`, `vfmsub`, `vfnmsub`: one rounding each, of
//!   the same exact value).
//!
//! Each of these gives the same number as the operation it replaces for finite operands, up to
//! the sign of a zero: so the recording, replayed, equals the `f64` kernel bit for bit wherever
//! its result is not zero (a zero's sign reaches a result only if the result is itself a zero, or
//! through a division by zero, which the chains' divisions are not).

use crate::kernels::real::{fused, Real};
use crate::kernels::MotionScales;
use std::cell::RefCell;
use std::collections::HashMap;
use std::ops::{Add, AddAssign, Div, Mul, Neg, Sub, SubAssign};

/// Where an input is read: argument `arg` of the compiled function, entry `index` of it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub(super) struct Slot {
    pub(super) arg: u8,
    pub(super) index: u32,
}

/// One recorded operation; operands are indices of earlier operations.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub(super) enum Op {
    Input(Slot),
    /// A constant, by its bits.
    Const(u64),
    Add(u32, u32),
    Sub(u32, u32),
    Mul(u32, u32),
    Div(u32, u32),
    Neg(u32),
    /// a · b + c, rounded once.
    Fma(u32, u32, u32),
    /// a · b − c, rounded once.
    Fms(u32, u32, u32),
    /// −(a · b) + c, rounded once.
    Fnma(u32, u32, u32),
    /// −(a · b) − c, rounded once.
    Fnms(u32, u32, u32),
}

impl Op {
    /// A fused operation as (kind, a, b, c): kind's bit 0 negates c, bit 1 the product (so 0 is
    /// `Fma`, 1 `Fms`, 2 `Fnma`, 3 `Fnms`).
    pub(super) fn fused(&self) -> Option<(u8, u32, u32, u32)> {
        match *self {
            Op::Fma(a, b, c) => Some((0, a, b, c)),
            Op::Fms(a, b, c) => Some((1, a, b, c)),
            Op::Fnma(a, b, c) => Some((2, a, b, c)),
            Op::Fnms(a, b, c) => Some((3, a, b, c)),
            _ => None,
        }
    }

    /// The fused operation of `kind` (as [`Op::fused`] gives it).
    pub(super) fn of_fused(kind: u8, a: u32, b: u32, c: u32) -> Op {
        match kind & 3 {
            0 => Op::Fma(a, b, c),
            1 => Op::Fms(a, b, c),
            2 => Op::Fnma(a, b, c),
            _ => Op::Fnms(a, b, c),
        }
    }
}

/// The recording of one kernel call, in the order of its operations.
#[derive(Debug, Default)]
pub(super) struct Tape {
    pub(super) ops: Vec<Op>,
    memo: HashMap<Op, u32>,
    /// Set when the kernel did something a recording cannot hold (a sine of a traced number, a
    /// comparison of values): the recording is then not used.
    pub(super) unsupported: bool,
    /// Whether operations are folded and shared; without, the tape holds every operation the
    /// generic kernel does (the yardstick of [`super::worth_compiling`]).
    literal: bool,
}

thread_local! {
    static TAPE: RefCell<Option<Tape>> = const { RefCell::new(None) };
}

/// Runs `f` with a fresh tape, then returns what `f` returned and the tape.
pub(super) fn record<T>(literal: bool, f: impl FnOnce() -> T) -> (T, Tape) {
    let tape = Tape {
        literal,
        ..Tape::default()
    };
    let previous = TAPE.with(|t| t.replace(Some(tape)));
    // A panic inside `f` leaves the thread's tape set; the next recording replaces it.
    let out = f();
    let tape = TAPE.with(|t| t.replace(previous)).expect("the tape set above");
    (out, tape)
}

fn with_tape<T>(f: impl FnOnce(&mut Tape) -> T) -> T {
    TAPE.with(|t| {
        f(t.borrow_mut()
            .as_mut()
            .expect("traced numbers exist only while recording"))
    })
}

/// A number of a kernel being recorded: the index of the operation that makes it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Traced(pub(super) u32);

impl Traced {
    /// Input `index` of argument `arg`.
    pub(super) fn input(arg: u8, index: u32) -> Self {
        with_tape(|t| t.push(Op::Input(Slot { arg, index })))
    }

    pub(super) fn constant(x: f64) -> Self {
        with_tape(|t| t.push(Op::Const(x.to_bits())))
    }
}

impl Tape {
    fn constant_of(&self, i: u32) -> Option<f64> {
        match self.ops[i as usize] {
            Op::Const(bits) => Some(f64::from_bits(bits)),
            _ => None,
        }
    }

    fn is(&self, i: u32, x: f64) -> bool {
        self.constant_of(i) == Some(x)
    }

    /// x, where operation i is −x.
    fn negated(&self, i: u32) -> Option<u32> {
        match self.ops[i as usize] {
            Op::Neg(x) => Some(x),
            _ => None,
        }
    }

    fn konst(&mut self, x: f64) -> Traced {
        self.push(Op::Const(x.to_bits()))
    }

    /// `op`'s value where its operands are all constants (by the same IEEE operations).
    fn on_constants(&self, op: Op) -> Option<f64> {
        let c = |i: u32| self.constant_of(i);
        match op {
            Op::Add(a, b) => c(a).zip(c(b)).map(|(x, y)| x + y),
            Op::Sub(a, b) => c(a).zip(c(b)).map(|(x, y)| x - y),
            Op::Mul(a, b) => c(a).zip(c(b)).map(|(x, y)| x * y),
            Op::Div(a, b) => c(a).zip(c(b)).map(|(x, y)| x / y),
            Op::Neg(a) => c(a).map(|x| -x),
            Op::Fma(a, b, d) | Op::Fms(a, b, d) | Op::Fnma(a, b, d) | Op::Fnms(a, b, d) => {
                let kind = op.fused().map_or(0, |f| f.0);
                let sign = |negate: bool, x: f64| if negate { -x } else { x };
                match (c(a), c(b), c(d)) {
                    (Some(x), Some(y), Some(z)) => Some(fused(sign(kind & 2 != 0, x), y, sign(kind & 1 != 0, z))),
                    _ => None,
                }
            }
            Op::Input(_) | Op::Const(_) => None,
        }
    }

    /// `op`, folded where its operands allow, else recorded once.
    #[allow(clippy::float_cmp)] // 0 and ±1 are matched exactly
    fn push(&mut self, op: Op) -> Traced {
        if self.literal {
            let i = u32::try_from(self.ops.len()).expect("fewer than 2³² operations");
            self.ops.push(op);
            return Traced(i);
        }
        // Constants alone: computed now.
        let folded = self.on_constants(op);
        if let Some(x) = folded {
            return self.record(Op::Const(x.to_bits()));
        }
        let c = |i: u32| self.constant_of(i);
        let zero = |i: u32| c(i) == Some(0.0); // either sign
        match op {
            Op::Add(a, b) if zero(b) => Traced(a),
            Op::Add(a, b) if zero(a) => Traced(b),
            Op::Sub(a, b) if zero(b) => Traced(a),
            Op::Sub(a, b) if zero(a) => self.push(Op::Neg(b)),
            Op::Sub(a, b) if a == b => self.konst(0.0),
            Op::Mul(a, b) if zero(a) || zero(b) => self.konst(0.0),
            Op::Mul(a, b) if self.is(a, 1.0) => Traced(b),
            Op::Mul(a, b) if self.is(b, 1.0) => Traced(a),
            Op::Mul(a, b) if self.is(a, -1.0) => self.push(Op::Neg(b)),
            Op::Mul(a, b) if self.is(b, -1.0) => self.push(Op::Neg(a)),
            Op::Div(a, b) if self.is(b, 1.0) => Traced(a),
            Op::Div(a, _) if zero(a) => self.konst(0.0),
            // −(±a·b ± c) = ∓a·b ∓ c: one rounding either way, and rounding to nearest is
            // symmetric.
            Op::Neg(a) if self.ops[a as usize].fused().is_some() => {
                let (kind, x, y, z) = self.ops[a as usize].fused().unwrap_or_default();
                self.push(Op::of_fused(kind ^ 3, x, y, z))
            }
            Op::Neg(a) => match self.ops[a as usize] {
                Op::Neg(x) => Traced(x),
                // −(x − y) = y − x, as above.
                Op::Sub(x, y) => self.push(Op::Sub(y, x)),
                // −(x·c) = x·(−c): the sign goes into the constant
                Op::Mul(x, y) if c(y).is_some() => {
                    let k = self.konst(-c(y).unwrap_or_default());
                    self.push(Op::Mul(x, k.0))
                }
                Op::Mul(x, y) if c(x).is_some() => {
                    let k = self.konst(-c(x).unwrap_or_default());
                    self.push(Op::Mul(y, k.0))
                }
                _ => self.record(op),
            },
            // Signs moved into the operation: a + (−b) = a − b, a − (−b) = a + b, (−a)·(−b) = a·b,
            // (−a)·b + c with a constant b as a·(−b) + c (each the same IEEE operation).
            Op::Add(a, b) if self.negated(b).is_some() => self.push(Op::Sub(a, self.negated(b).unwrap_or(b))),
            Op::Add(a, b) if self.negated(a).is_some() => self.push(Op::Sub(b, self.negated(a).unwrap_or(a))),
            Op::Sub(a, b) if self.negated(b).is_some() => self.push(Op::Add(a, self.negated(b).unwrap_or(b))),
            Op::Mul(a, b) if self.negated(a).is_some() && self.negated(b).is_some() => {
                self.push(Op::Mul(self.negated(a).unwrap_or(a), self.negated(b).unwrap_or(b)))
            }
            Op::Mul(a, b) if self.negated(a).is_some() && c(b).is_some() => {
                let k = self.konst(-c(b).unwrap_or_default());
                self.push(Op::Mul(self.negated(a).unwrap_or(a), k.0))
            }
            Op::Mul(a, b) if self.negated(b).is_some() && c(a).is_some() => {
                let k = self.konst(-c(a).unwrap_or_default());
                self.push(Op::Mul(self.negated(b).unwrap_or(b), k.0))
            }
            Op::Fma(a, b, d) if self.negated(a).is_some() && c(b).is_some() => {
                let k = self.konst(-c(b).unwrap_or_default());
                self.push(Op::Fma(self.negated(a).unwrap_or(a), k.0, d))
            }
            Op::Fma(a, b, d) if self.negated(b).is_some() && c(a).is_some() => {
                let k = self.konst(-c(a).unwrap_or_default());
                self.push(Op::Fma(self.negated(b).unwrap_or(b), k.0, d))
            }
            Op::Fma(a, b, d) if zero(a) || zero(b) => Traced(d),
            Op::Fma(a, b, d) if zero(d) => self.push(Op::Mul(a, b)),
            Op::Fma(a, b, d) if self.is(a, 1.0) => self.push(Op::Add(b, d)),
            Op::Fma(a, b, d) if self.is(b, 1.0) => self.push(Op::Add(a, d)),
            Op::Fma(a, b, d) if self.is(a, -1.0) => self.push(Op::Sub(d, b)),
            Op::Fma(a, b, d) if self.is(b, -1.0) => self.push(Op::Sub(d, a)),
            // Signs of the operands moved into the fused operation (vfmsub, vfnmadd, vfnmsub):
            // (−a)·b = −(a·b) exactly, and a·b + (−c) = a·b − c.
            Op::Fma(a, b, d) | Op::Fms(a, b, d) | Op::Fnma(a, b, d) | Op::Fnms(a, b, d)
                if [a, b, d].iter().any(|&x| self.negated(x).is_some()) =>
            {
                let mut kind = op.fused().map_or(0, |f| f.0);
                let mut unsign = |x: u32, bit: u8| match self.negated(x) {
                    Some(y) => {
                        kind ^= bit;
                        y
                    }
                    None => x,
                };
                let (a, b, d) = (unsign(a, 2), unsign(b, 2), unsign(d, 1));
                self.push(Op::of_fused(kind, a, b, d))
            }
            // Commutative: one order recorded.
            Op::Add(a, b) if a > b => self.record(Op::Add(b, a)),
            Op::Mul(a, b) if a > b => self.record(Op::Mul(b, a)),
            Op::Fma(a, b, d) | Op::Fms(a, b, d) | Op::Fnma(a, b, d) | Op::Fnms(a, b, d) if a > b => {
                let kind = op.fused().map_or(0, |f| f.0);
                self.record(Op::of_fused(kind, b, a, d))
            }
            _ => self.record(op),
        }
    }

    fn record(&mut self, op: Op) -> Traced {
        if let Some(&i) = self.memo.get(&op) {
            return Traced(i);
        }
        let i = u32::try_from(self.ops.len()).expect("fewer than 2³² operations");
        self.ops.push(op);
        self.memo.insert(op, i);
        Traced(i)
    }
}

macro_rules! traced_op {
    ($tr:ident, $f:ident, $op:ident) => {
        impl $tr for Traced {
            type Output = Self;
            fn $f(self, o: Self) -> Self {
                with_tape(|t| t.push(Op::$op(self.0, o.0)))
            }
        }
    };
}
traced_op!(Add, add, Add);
traced_op!(Sub, sub, Sub);
traced_op!(Mul, mul, Mul);
traced_op!(Div, div, Div);

impl Mul<f64> for Traced {
    type Output = Self;
    fn mul(self, c: f64) -> Self {
        with_tape(|t| {
            let c = t.konst(c);
            t.push(Op::Mul(self.0, c.0))
        })
    }
}
impl Neg for Traced {
    type Output = Self;
    fn neg(self) -> Self {
        with_tape(|t| t.push(Op::Neg(self.0)))
    }
}
impl AddAssign for Traced {
    fn add_assign(&mut self, o: Self) {
        *self = *self + o;
    }
}
impl SubAssign for Traced {
    fn sub_assign(&mut self, o: Self) {
        *self = *self - o;
    }
}
impl Default for Traced {
    fn default() -> Self {
        Traced::constant(0.0)
    }
}

/// `self · a + b` as [`fused`] computes it: one rounding where the target has FMA, two otherwise.
fn fused_traced(x: Traced, a: Traced, b: Traced) -> Traced {
    if cfg!(target_feature = "fma") {
        with_tape(|t| t.push(Op::Fma(x.0, a.0, b.0)))
    } else {
        x * a + b
    }
}

fn unsupported() -> Traced {
    with_tape(|t| t.unsupported = true);
    Traced::constant(0.0)
}

impl Real for Traced {
    const COLUMN_ROWS: usize = 4;
    fn splat(x: f64) -> Self {
        Traced::constant(x)
    }
    fn madd(self, a: Self, b: Self) -> Self {
        fused_traced(self, a, b)
    }
    fn maddc(self, c: f64, b: Self) -> Self {
        fused_traced(self, Traced::constant(c), b)
    }
    fn sin_cos(self) -> (Self, Self) {
        (unsupported(), unsupported())
    }
    fn sin_cos_in_range(self) -> (Self, Self) {
        (unsupported(), unsupported())
    }
    fn abs_max(self) -> f64 {
        unsupported();
        0.0
    }
    fn abs_min(self) -> f64 {
        unsupported();
        0.0
    }
    fn abs_max_lanes(self, _m: Self) -> Self {
        unsupported()
    }
    /// The motions are the compiled function's first argument, computed before it is called
    /// (with `f64`'s [`MotionScales::fill_one`], so they are the plain call's bit for bit).
    fn fill_motions(_scales: &MotionScales, q: &[Self], out: &mut [[Self; 3]]) {
        for (i, m) in out.iter_mut().enumerate().take(q.len()) {
            let i = u32::try_from(3 * i).expect("a chain of fewer than 2³⁰ joints");
            *m = [Traced::input(0, i), Traced::input(0, i + 1), Traced::input(0, i + 2)];
        }
    }
}
