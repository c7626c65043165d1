//! The hot loops of Chapters 4, 5 and 8 as straight-line arithmetic on a compiled chain, written
//! once over a number type [`Real`]: `f64` for one robot state, [`Lanes`] for several states at
//! once (structure of arrays: lane k of every quantity belongs to state k), which the compiler
//! turns into SIMD instructions.
//!
//! The chains are the robot's joints in joint-aligned frames (z along the joint axis, see
//! [`crate::dynamics::aligned`]): a joint's transform is a rotation about z (a sine and a cosine)
//! and a fixed transform, so each step is a handful of 3×3 products with constants. Every kernel
//! equals the book-form path it replaces to 1e-12 relative (tested in [`kinematics`] and
//! [`dynamics`]).
//!
//! Everything on the hot path is `#[inline(always)]`: the batch entry point compiled with AVX2
//! (`batch`) only gets 256-bit code for what is inlined into it, and the lane types must not be
//! passed through calls.
#![allow(clippy::inline_always)]

mod batch;
pub(crate) mod dynamics;
pub(crate) mod kinematics;
pub(crate) mod simd;

pub use batch::BatchPlan;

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
    /// The motions of every joint into `out` ([`MotionScales::fill`], equal bit for bit); for one
    /// state, four joints per vector where the CPU has AVX2.
    #[inline(always)]
    fn fill_motions(scales: &MotionScales, q: &[Self], out: &mut [[Self; 3]]) {
        scales.fill(q, out);
    }
}

impl Real for f64 {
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
}

#[inline(always)]
fn fused(a: f64, b: f64, c: f64) -> f64 {
    // Without FMA in the target, `mul_add` is a call into libm: far slower than two operations.
    #[cfg(target_feature = "fma")]
    {
        a.mul_add(b, c)
    }
    #[cfg(not(target_feature = "fma"))]
    {
        a * b + c
    }
}

/// N states side by side, one per lane.
#[derive(Debug, Clone, Copy, PartialEq)]
#[repr(C, align(64))]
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
        let (mut s, mut c) = ([0.0; N], [0.0; N]);
        for k in 0..N {
            (s[k], c[k]) = sin_cos_reduced(self.0[k]);
        }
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

/// Joints are prepared this many at a time: their sines and cosines in one vectorisable loop.
pub(crate) const CHUNK: usize = 8;

/// What turns the joint values θ_i into their motions (cos a_iθ_i, sin a_iθ_i, d_iθ_i): a rotation
/// about z by a_iθ_i (a_i = 0 for a prismatic joint) and a shift d_iθ_i along z. Padded with zeros
/// to whole chunks.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct MotionScales {
    pub(super) angle: Vec<f64>,
    pub(super) shift: Vec<f64>,
}

impl MotionScales {
    /// From (a_i, d_i) per joint.
    pub(crate) fn new(scales: impl Iterator<Item = (f64, f64)>) -> Self {
        let (mut angle, mut shift): (Vec<f64>, Vec<f64>) = scales.unzip();
        let padded = angle.len().div_ceil(CHUNK) * CHUNK;
        angle.resize(padded, 0.0);
        shift.resize(padded, 0.0);
        MotionScales { angle, shift }
    }

    /// The number of chunks of [`CHUNK`] joints for `n` joints.
    #[inline(always)]
    pub(crate) fn chunks(n: usize) -> usize {
        n.div_ceil(CHUNK)
    }

    /// The motions (cos aθ, sin aθ, dθ) of chunk `c`'s joints, the first `len` of them used
    /// (`len = min(CHUNK, n − c·CHUNK)`). A method per chunk rather than a closure per chunk: the
    /// caller's running product stays in registers (a closure capturing it by reference kept it in
    /// memory, a store and a reload on every joint's critical path).
    #[inline(always)]
    pub(crate) fn chunk<S: Real>(&self, q: &[S], c: usize) -> [[S; 3]; CHUNK] {
        let start = c * CHUNK;
        // A full chunk as a fixed-length copy; the last, partial one lane by lane with a fixed trip
        // count (a copy of a variable length, or a loop LLVM recognises as one, is a call to memcpy).
        let mut qs = [S::splat(0.0); CHUNK];
        if let Some(full) = q.get(start..start + CHUNK) {
            qs.copy_from_slice(full);
        } else {
            for (k, x) in qs.iter_mut().enumerate() {
                *x = q.get(start + k).copied().unwrap_or(S::splat(0.0));
            }
        }
        let mut theta = [S::splat(0.0); CHUNK];
        for k in 0..CHUNK {
            theta[k] = qs[k] * self.angle[start + k];
        }
        let mut in_range = true;
        for t in &theta {
            in_range &= t.abs_max() <= SIN_COS_REDUCED_MAX;
        }
        let (mut sin, mut cos) = ([S::splat(0.0); CHUNK], [S::splat(0.0); CHUNK]);
        if in_range {
            for k in 0..CHUNK {
                (sin[k], cos[k]) = theta[k].sin_cos_in_range();
            }
        } else {
            for k in 0..CHUNK {
                (sin[k], cos[k]) = theta[k].sin_cos();
            }
        }
        build(|k| [cos[k], sin[k], qs[k] * self.shift[start + k]])
    }

    /// The motions of every joint into `out` (at least as long as `q`).
    #[inline(always)]
    pub(crate) fn fill<S: Real>(&self, q: &[S], out: &mut [[S; 3]]) {
        for c in 0..Self::chunks(q.len()) {
            let ms = self.chunk(q, c);
            let start = c * CHUNK;
            // As in `chunk`: no copy of a variable length (a call to memmove).
            if start + CHUNK <= q.len() {
                out[start..start + CHUNK].copy_from_slice(&ms);
            } else {
                for (k, m) in ms.iter().enumerate() {
                    if start + k < q.len() {
                        out[start + k] = *m;
                    }
                }
            }
        }
    }
}

/// Up to this |x|, [`sin_cos`] reduces by π/2 in three exact parts (Cody and Waite) and evaluates
/// polynomials: within 2 ulp of the correctly rounded result (tested). Beyond it (and for NaN), it
/// calls the standard library.
pub(crate) const SIN_COS_REDUCED_MAX: f64 = 1.0e5;

/// π/2 as PIO2_1 + PIO2_2 + PIO2_2T: the first two of 33 bits each, so k·part is exact for
/// |k| < 2²⁰, and the rest rounded (fdlibm's `pio2_1`, `pio2_2`, `pio2_2t`).
pub(super) const PIO2_1: f64 = f64::from_bits(0x3FF9_21FB_5440_0000);
pub(super) const PIO2_2: f64 = f64::from_bits(0x3DD0_B461_1A60_0000);
pub(super) const PIO2_2T: f64 = f64::from_bits(0x3BA3_198A_2E03_7073);
/// 1.5·2⁵²: adding it rounds a float below 2⁵¹ in magnitude to an integer, whose low bits land
/// in the mantissa.
pub(super) const ROUND_MAGIC: f64 = 6_755_399_441_055_744.0;

/// sin r = r + r z P(z) with z = r²: P's Taylor coefficients (−1/3!, 1/5!, …) as the pairs
/// (hi, lo) of Estrin's scheme, hi z + lo, highest first.
#[allow(clippy::unreadable_literal)]
pub(super) const SIN_PAIRS: [(f64, f64); 4] = [
    (2.8114572543455206e-15, -7.647163731819816e-13),
    (1.6059043836821613e-10, -2.505210838544172e-8),
    (2.7557319223985893e-6, -1.984126984126984e-4),
    (8.333333333333333e-3, -1.6666666666666666e-1),
];
/// cos r = 1 − z Q(z): Q's Taylor coefficients (1/2!, −1/4!, …, −1/16!) as pairs, highest first
/// (the next term, r^18/18!, is below 2.1e-18 for |r| ≤ π/4: 0.02 ulp of cos r).
#[allow(clippy::unreadable_literal)]
pub(super) const COS_PAIRS: [(f64, f64); 4] = [
    (-4.779477332387385e-14, 1.1470745597729725e-11),
    (-2.08767569878681e-9, 2.755731922398589e-7),
    (-2.48015873015873e-5, 1.388888888888889e-3),
    (-4.1666666666666664e-2, 0.5),
];

/// (sin x, cos x), fast and branch-free for |x| ≤ [`SIN_COS_REDUCED_MAX`].
#[inline(always)]
pub(crate) fn sin_cos(x: f64) -> (f64, f64) {
    if x.abs() <= SIN_COS_REDUCED_MAX {
        sin_cos_reduced(x)
    } else {
        x.sin_cos()
    }
}

/// (sin x, cos x) for |x| ≤ [`SIN_COS_REDUCED_MAX`]: x = kπ/2 + r with |r| ≤ π/4 (to rounding),
/// Taylor polynomials in r to degree 17 and 16 (remainders below 1e-19 and 2.1e-18), and the
/// quadrant k mod 4 choosing and signing them.
#[inline(always)]
#[allow(clippy::cast_possible_truncation, clippy::unreadable_literal)]
pub(crate) fn sin_cos_reduced(x: f64) -> (f64, f64) {
    // Every step here is on the critical path of each kinematics kernel: one multiply-add for
    // the quadrant, π/2's parts as negated constants (no negation of k), and z from r before its
    // last part, one multiply-add sooner. That part, k PIO2_2T, is at most 1.3e-16 for
    // |x| ≤ 1e5 (1.3e-20 for |x| ≤ 10); it moves z by 2r times itself, so sin's r z P(z) by at
    // most 0.26 and cos's z Q(z) by 0.8 times itself: under an ulp over the whole range.
    let shifted = fused(x, std::f64::consts::FRAC_2_PI, ROUND_MAGIC);
    let quadrant = shifted.to_bits();
    let k = shifted - ROUND_MAGIC;
    let r2 = fused(k, -PIO2_2, fused(k, -PIO2_1, x));
    let r = fused(k, -PIO2_2T, r2);
    let z = r2 * r2;
    // sin r = r (1 − z/3! + z²/5! − …), cos r = 1 − z/2! + z²/4! − …; the polynomials in z by
    // Estrin's scheme (pairs, then pairs of pairs with z², then z⁴): 3 dependent multiply-adds
    // instead of Horner's 7, which sit on the critical path of every kinematics kernel.
    let z2 = z * z;
    let z4 = z2 * z2;
    let pair = |(hi, lo): (f64, f64)| fused(hi, z, lo);
    let sp = fused(
        z4,
        fused(z2, pair(SIN_PAIRS[0]), pair(SIN_PAIRS[1])),
        fused(z2, pair(SIN_PAIRS[2]), pair(SIN_PAIRS[3])),
    );
    let s = fused(r * z, sp, r);
    let cp = fused(
        z4,
        fused(z2, pair(COS_PAIRS[0]), pair(COS_PAIRS[1])),
        fused(z2, pair(COS_PAIRS[2]), pair(COS_PAIRS[3])),
    );
    let c = fused(-z, cp, 1.0);
    // Quadrant q: (sin, cos) = (s, c), (c, −s), (−s, −c), (−c, s) for q = 0, 1, 2, 3.
    let odd = quadrant & 1 == 1;
    let (a, b) = if odd { (c, s) } else { (s, c) };
    let sin_sign = (quadrant & 2) << 62;
    let cos_sign = (quadrant.wrapping_add(1) & 2) << 62;
    (
        f64::from_bits(a.to_bits() ^ sin_sign),
        f64::from_bits(b.to_bits() ^ cos_sign),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ulps(a: f64, b: f64) -> f64 {
        (a - b).abs() / (f64::EPSILON * b.abs().max(f64::MIN_POSITIVE))
    }

    #[test]
    fn sin_cos_is_within_two_ulps_of_the_standard_library_and_exact_at_the_special_points() {
        let mut state = 7_u64;
        let mut worst: f64 = 0.0;
        for i in 0..200_000 {
            state = state
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            let unit = (state >> 11) as f64 / (1u64 << 53) as f64;
            // Spread over magnitudes from 1e-9 to 1e5, both signs.
            let x = (2.0 * unit - 1.0) * 10f64.powf(f64::from(i % 15) - 9.0);
            let (s, c) = sin_cos(x);
            let (s0, c0) = x.sin_cos();
            // Near a zero of sin or cos the absolute error is what is bounded (by the reduction).
            let es = ulps(s, s0).min((s - s0).abs() / f64::EPSILON);
            let ec = ulps(c, c0).min((c - c0).abs() / f64::EPSILON);
            worst = worst.max(es).max(ec);
        }
        assert!(worst <= 2.0, "worst error {worst} ulp");
        assert_eq!(sin_cos(0.0), (0.0, 1.0));
        assert_eq!(sin_cos(-0.0).1, 1.0);
        let (s, c) = sin_cos(std::f64::consts::FRAC_PI_2);
        assert!((s - 1.0).abs() <= f64::EPSILON && c.abs() < 1e-16);
        let tiny = 1e-300;
        assert_eq!(sin_cos(tiny), (tiny, 1.0));
        // Beyond the reduced range, and NaN, the standard library answers.
        assert_eq!(sin_cos(1e9), 1e9_f64.sin_cos());
        assert!(sin_cos(f64::NAN).0.is_nan());
    }

    #[test]
    fn the_parts_of_pi_over_2_add_up() {
        assert_eq!(PIO2_1 + PIO2_2 + PIO2_2T, std::f64::consts::FRAC_PI_2);
        assert_eq!(PIO2_1.to_bits() & 0xF_FFFF, 0); // 33 significant bits
        assert_eq!(PIO2_2.to_bits() & 0xF_FFFF, 0);
        // sin of the double nearest π is π's remainder, 1.2246e-16, to full precision.
        let (s, _) = sin_cos(std::f64::consts::PI);
        assert!((s - std::f64::consts::PI.sin()).abs() <= f64::EPSILON * s.abs());
    }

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

/// Floating-point operations counted by running the kernels on counting numbers: additions
/// and subtractions, multiplications, divisions (a fused multiply-add counts one of each), and
/// sine-cosine pairs (evaluated in chunks of 8 joints, so rounded up to a multiple of 8).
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
}

/// The operations each kernel does for one call on `robot`, by name (`fk`, `jacobian`, `rnea`,
/// `crba`, `aba`), counted by running it on counting numbers; the kernels' control flow does
/// not depend on the values, so the counts hold for every state. `None` for a robot the kernels
/// do not cover.
///
/// # Example
/// ```
/// let r = screwkit::model::load("ur5").unwrap();
/// let counts = screwkit::kernels::operation_counts(&r).unwrap();
/// let rnea = counts.iter().find(|(name, _)| *name == "rnea").unwrap().1;
/// // Sines and cosines go in chunks of 8 joints (one vectorised pass): 8 for 6 joints.
/// assert_eq!(rnea.sin_cos, 8);
/// assert!(rnea.flops() > 6 * 100);
/// ```
#[must_use]
pub fn operation_counts(robot: &crate::model::Robot) -> Option<Vec<(&'static str, OperationCount)>> {
    let chain = robot.kinematic_chain.as_ref()?;
    let kernel = robot.dynamics.as_ref()?.kernel.as_ref()?;
    let n = robot.dof();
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
    let crba = measure(&mut || kernel.crba(&q, &mut motions, &mut vec![[zero; dynamics::CRBA_SCRATCH]; n], &mut m));
    let aba = measure(&mut || {
        kernel.aba(
            &q,
            &q,
            &q,
            g,
            &f_tip,
            &mut motions,
            &mut vec![dynamics::AbaJoint::zero(); n],
            &mut tau,
        );
    });
    Some(vec![
        ("fk", fk),
        ("jacobian", jacobian),
        ("rnea", rnea),
        ("crba", crba),
        ("aba", aba),
    ])
}
