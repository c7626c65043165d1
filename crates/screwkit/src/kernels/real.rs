//! The number type the kernels are written over: [`Real`], implemented by `f64` (one state) and
//! [`Lanes`] (several states at once, structure of arrays), plus the loop helpers that keep
//! closures inlined.

use super::motions::MotionScales;
use super::sincos::{sin_cos, sin_cos_reduced, sin_cos_reduced_lanes};
use std::ops::{Add, AddAssign, Div, Mul, Neg, Sub, SubAssign};

/// A number the kernels compute with: `f64`, or [`Lanes`] of them.
pub(crate) trait Real:
    Copy
    + Default
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + AddAssign
    + SubAssign
    + Mul<f64, Output = Self>
{
    /// How many of a column's four entries the kinematics kernels compute
    /// ([`crate::kernels::kinematics::Columns`]): all four for one state, where the fourth (always
    /// zero) lets a column be one vector; three on lanes of states, where each entry already is one.
    const COLUMN_ROWS: usize;
    /// Whether a chunk of joints' sines run over all [`crate::kernels::CHUNK`] joints, padding
    /// included ([`MotionScales::chunk`]): for one state, where eight joints pack into vectors;
    /// on lanes of states each joint is a vector already, and only the chain's joints are computed.
    const PACKED_JOINTS: bool = true;
    /// Every lane equal to `x`.
    fn splat(x: f64) -> Self;
    /// `self · a + b`, fused where the target has FMA.
    fn madd(self, a: Self, b: Self) -> Self;
    /// `self · c + b` for a constant c, fused where the target has FMA.
    fn maddc(self, c: f64, b: Self) -> Self;
    /// (sin x, cos x) lane by lane.
    fn sin_cos(self) -> (Self, Self);
    /// (sin x, cos x) lane by lane, for |x| ≤ [`SIN_COS_REDUCED_MAX`] in every lane.
    fn sin_cos_in_range(self) -> (Self, Self);
    /// The largest |x| over the lanes.
    fn abs_max(self) -> f64;
    /// The smallest |x| over the lanes.
    fn abs_min(self) -> f64;
    /// Lane by lane, |x| where it exceeds `m`, else `m` (so `m` where x is NaN): folded over
    /// values, then [`Real::abs_max`], the largest |x| over values and lanes, one reduction.
    fn abs_max_lanes(self, m: Self) -> Self;
    /// The motions of every joint into `out` ([`MotionScales::fill`], equal bit for bit); for one
    /// state, four joints per vector where the CPU has AVX2.
    #[inline(always)]
    fn fill_motions(scales: &MotionScales, q: &[Self], out: &mut [[Self; 3]]) {
        scales.fill(q, out);
    }
}

impl Real for f64 {
    const COLUMN_ROWS: usize = 4;
    #[inline(always)]
    fn splat(x: f64) -> Self {
        x
    }
    #[inline(always)]
    fn madd(self, a: Self, b: Self) -> Self {
        fused(self, a, b)
    }
    #[inline(always)]
    fn maddc(self, c: f64, b: Self) -> Self {
        fused(self, c, b)
    }
    #[inline(always)]
    fn sin_cos(self) -> (Self, Self) {
        sin_cos(self)
    }
    #[inline(always)]
    fn sin_cos_in_range(self) -> (Self, Self) {
        sin_cos_reduced(self)
    }
    #[inline(always)]
    fn fill_motions(scales: &MotionScales, q: &[Self], out: &mut [[Self; 3]]) {
        scales.fill_one(q, out);
    }
    #[inline(always)]
    fn abs_max(self) -> f64 {
        self.abs()
    }
    #[inline(always)]
    fn abs_min(self) -> f64 {
        self.abs()
    }
    #[inline(always)]
    fn abs_max_lanes(self, m: Self) -> Self {
        if self.abs() > m {
            self.abs()
        } else {
            m
        }
    }
}

pub(crate) use crate::linalg::fused;

/// N states side by side, one per lane.
#[derive(Debug, Clone, Copy, PartialEq)]
#[repr(C, align(32))]
pub(crate) struct Lanes<const N: usize>(pub(crate) [f64; N]);

impl<const N: usize> Default for Lanes<N> {
    fn default() -> Self {
        Lanes([0.0; N])
    }
}

/// `[f(0), …, f(N − 1)]` as a plain loop: `std::array::from_fn` and `map` are not always inlined,
/// and then neither vectorised nor built for the caller's target features.
#[inline(always)]
pub(crate) fn build<T: Copy + Default, const N: usize>(mut f: impl FnMut(usize) -> T) -> [T; N] {
    let mut out = [T::default(); N];
    for (i, x) in out.iter_mut().enumerate() {
        *x = f(i);
    }
    out
}

/// Every constant of `a` splatted across the lanes.
#[inline(always)]
pub(crate) fn splat_all<S: Real, const N: usize>(a: &[f64; N]) -> [S; N] {
    build(|i| S::splat(a[i]))
}

/// `Lanes(out)` with `out[k] = body(k)`, as a plain loop (closures through `array::from_fn` or
/// `map` are not always inlined, and then neither vectorised nor built for the caller's target
/// features).
macro_rules! each_lane {
    ($n:expr, |$k:ident| $body:expr) => {{
        let mut out = [0.0; $n];
        for $k in 0..$n {
            out[$k] = $body;
        }
        Lanes(out)
    }};
}

macro_rules! lanewise {
    ($tr:ident, $f:ident, $op:tt) => {
        impl<const N: usize> $tr for Lanes<N> {
            type Output = Self;
            #[inline(always)]
            fn $f(self, o: Self) -> Self {
                each_lane!(N, |k| self.0[k] $op o.0[k])
            }
        }
    };
}
lanewise!(Add, add, +);
lanewise!(Sub, sub, -);
lanewise!(Mul, mul, *);
lanewise!(Div, div, /);

impl<const N: usize> Mul<f64> for Lanes<N> {
    type Output = Self;
    #[inline(always)]
    fn mul(self, c: f64) -> Self {
        each_lane!(N, |k| self.0[k] * c)
    }
}
impl<const N: usize> Neg for Lanes<N> {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        each_lane!(N, |k| -self.0[k])
    }
}
impl<const N: usize> AddAssign for Lanes<N> {
    #[inline(always)]
    fn add_assign(&mut self, o: Self) {
        *self = *self + o;
    }
}
impl<const N: usize> SubAssign for Lanes<N> {
    #[inline(always)]
    fn sub_assign(&mut self, o: Self) {
        *self = *self - o;
    }
}

impl<const N: usize> Real for Lanes<N> {
    const COLUMN_ROWS: usize = 3;
    const PACKED_JOINTS: bool = false;
    #[inline(always)]
    fn abs_max_lanes(self, m: Self) -> Self {
        each_lane!(N, |k| if self.0[k].abs() > m.0[k] {
            self.0[k].abs()
        } else {
            m.0[k]
        })
    }
    #[inline(always)]
    fn splat(x: f64) -> Self {
        Lanes([x; N])
    }
    #[inline(always)]
    fn madd(self, a: Self, b: Self) -> Self {
        each_lane!(N, |k| fused(self.0[k], a.0[k], b.0[k]))
    }
    #[inline(always)]
    fn maddc(self, c: f64, b: Self) -> Self {
        each_lane!(N, |k| fused(self.0[k], c, b.0[k]))
    }
    #[inline(always)]
    fn sin_cos(self) -> (Self, Self) {
        // Lane by lane as for one f64, so a lane equals the single computation bit for bit.
        let (mut s, mut c) = ([0.0; N], [0.0; N]);
        for k in 0..N {
            (s[k], c[k]) = sin_cos(self.0[k]);
        }
        (Lanes(s), Lanes(c))
    }
    #[inline(always)]
    fn sin_cos_in_range(self) -> (Self, Self) {
        let (s, c) = sin_cos_reduced_lanes(self.0);
        (Lanes(s), Lanes(c))
    }
    #[inline(always)]
    fn abs_max(self) -> f64 {
        let mut m = 0.0_f64;
        for x in self.0 {
            m = if x.abs() > m { x.abs() } else { m };
        }
        m
    }
    #[inline(always)]
    fn abs_min(self) -> f64 {
        let mut m = f64::INFINITY;
        for x in self.0 {
            m = if x.abs() < m { x.abs() } else { m };
        }
        m
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lanes_compute_lane_by_lane() {
        let x = Lanes([0.3, -2.0, 4.0, 1e7]);
        let y = Lanes([1.0, 2.0, -0.5, 3.0]);
        let (s, c) = x.sin_cos();
        for k in 0..4 {
            assert_eq!((x + y).0[k], x.0[k] + y.0[k]);
            assert_eq!((x * y).0[k], x.0[k] * y.0[k]);
            assert_eq!((x / y).0[k], x.0[k] / y.0[k]);
            assert_eq!(x.madd(y, y).0[k], fused(x.0[k], y.0[k], y.0[k]));
            assert_eq!((s.0[k], c.0[k]), sin_cos(x.0[k]));
        }
        assert_eq!(x.abs_max(), 1e7);
    }
}
