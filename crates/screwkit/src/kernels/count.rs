//! Operation counts of the kernels, by running them on counting numbers: a profiling
//! instrument for the benchmarks (`benches/native/`), not part of the library's API.

use super::dynamics::{AbaJoint, DynamicsChain, CRBA_SCRATCH};
use super::kinematics::KinematicChain;
use super::real::{fused, Real};
use super::sincos::sin_cos;
use std::ops::{AddAssign, Neg, SubAssign};

/// Floating-point operations of one kernel call: additions and subtractions, multiplications,
/// divisions (a fused multiply-add counts one of each), and sine-cosine pairs (evaluated in chunks
/// of 8 joints, so rounded up to a multiple of 8).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct OperationCount {
    /// Additions and subtractions.
    pub additions: u64,
    /// Multiplications.
    pub multiplications: u64,
    /// Divisions.
    pub divisions: u64,
    /// Sine-cosine pairs.
    pub sin_cos: u64,
}

impl OperationCount {
    /// Additions, multiplications and divisions together: the usual "flops".
    #[must_use]
    pub fn flops(&self) -> u64 {
        self.additions + self.multiplications + self.divisions
    }
}

thread_local! {
    static COUNT: std::cell::Cell<OperationCount> = const { std::cell::Cell::new(OperationCount {
        additions: 0,
        multiplications: 0,
        divisions: 0,
        sin_cos: 0,
    }) };
}

fn tally(f: impl FnOnce(&mut OperationCount)) {
    COUNT.with(|c| {
        let mut x = c.get();
        f(&mut x);
        c.set(x);
    });
}

/// An f64 that counts the operations done on it (per thread), for [`operation_counts`]; the
/// polynomial inside a sine-cosine counts as one pair, not as its operations.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub(crate) struct Counted(pub(crate) f64);

// The operator impls below count (`+= 1`) as well as compute.
#[allow(clippy::suspicious_arithmetic_impl)]
mod counted_ops {
    use super::{tally, Counted};
    use std::ops::{Add, Div, Mul, Sub};

    macro_rules! counted {
    ($tr:ident, $f:ident, $op:tt, $field:ident) => {
        impl $tr for Counted {
            type Output = Self;
            fn $f(self, o: Self) -> Self {
                tally(|c| c.$field += 1);
                Counted(self.0 $op o.0)
            }
        }
    };
}
    counted!(Add, add, +, additions);
    counted!(Sub, sub, -, additions);
    counted!(Mul, mul, *, multiplications);
    counted!(Div, div, /, divisions);

    impl Mul<f64> for Counted {
        type Output = Self;
        fn mul(self, c: f64) -> Self {
            tally(|x| x.multiplications += 1);
            Counted(self.0 * c)
        }
    }
}
impl Neg for Counted {
    type Output = Self;
    fn neg(self) -> Self {
        // A sign flip: free (it folds into the next subtraction or fused operation).
        Counted(-self.0)
    }
}
impl AddAssign for Counted {
    fn add_assign(&mut self, o: Self) {
        *self = *self + o;
    }
}
impl SubAssign for Counted {
    fn sub_assign(&mut self, o: Self) {
        *self = *self - o;
    }
}

impl Real for Counted {
    const COLUMN_ROWS: usize = 4;
    fn splat(x: f64) -> Self {
        Counted(x)
    }
    fn madd(self, a: Self, b: Self) -> Self {
        tally(|c| {
            c.multiplications += 1;
            c.additions += 1;
        });
        Counted(fused(self.0, a.0, b.0))
    }
    fn maddc(self, k: f64, b: Self) -> Self {
        tally(|c| {
            c.multiplications += 1;
            c.additions += 1;
        });
        Counted(fused(self.0, k, b.0))
    }
    fn sin_cos(self) -> (Self, Self) {
        tally(|c| c.sin_cos += 1);
        let (s, c) = sin_cos(self.0);
        (Counted(s), Counted(c))
    }
    fn sin_cos_in_range(self) -> (Self, Self) {
        self.sin_cos()
    }
    fn abs_max(self) -> f64 {
        self.0.abs()
    }
    fn abs_min(self) -> f64 {
        self.0.abs()
    }
    fn abs_max_lanes(self, m: Self) -> Self {
        Counted(self.0.abs_max_lanes(m.0))
    }
}

/// The operations each kernel does for one call on a chain, by name (`fk`, `jacobian`, `rnea`,
/// `crba`, `aba`), counted by running it on counting numbers; the kernels' control flow does
/// not depend on the values, so the counts hold for every state.
pub(crate) fn operation_counts(chain: &KinematicChain, kernel: &DynamicsChain) -> Vec<(&'static str, OperationCount)> {
    let n = kernel.joints.len();
    let q: Vec<Counted> = (0..n).map(|i| Counted(0.1 * i as f64 - 0.3)).collect();
    let zero = Counted(0.0);
    let measure = |f: &mut dyn FnMut()| {
        COUNT.with(|c| c.set(OperationCount::default()));
        f();
        COUNT.with(std::cell::Cell::get)
    };
    let mut motions = vec![[zero; 3]; n];
    let mut out = vec![zero; 6 * n];
    let fk = measure(&mut || {
        chain.fk(&q);
    });
    let jacobian = measure(&mut || {
        chain.jacobian_body(&q, &mut motions, &mut out);
    });
    let g = [zero, zero, Counted(-9.81)];
    let f_tip = [[zero; 3]; 2];
    let mut tau = vec![zero; n];
    let rnea = measure(&mut || kernel.rnea(&q, &q, &q, g, &f_tip, &mut motions, &mut vec![[zero; 6]; n], &mut tau));
    let mut m = vec![zero; n * n];
    let crba = measure(&mut || kernel.crba(&q, &mut motions, &mut vec![[zero; CRBA_SCRATCH]; n], &mut m));
    let aba = measure(&mut || {
        kernel.aba(
            &q,
            &q,
            &q,
            g,
            &f_tip,
            &mut motions,
            &mut vec![AbaJoint::zero(); n],
            &mut tau,
        );
    });
    vec![
        ("fk", fk),
        ("jacobian", jacobian),
        ("rnea", rnea),
        ("crba", crba),
        ("aba", aba),
    ]
}
