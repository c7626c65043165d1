//! The batches' lanes in 256-bit registers: [`V4`] as a [`Real`] and a [`Group`], so the generic
//! kernels, instantiated on it inside one function compiled for AVX2 and FMA ([`chunk`]), run on
//! `__m256d` values that the register allocator keeps whole. On [`crate::kernels::Lanes`] (four
//! `f64` in an array) LLVM's vectoriser chose the vectors itself: with AVX-512 it merged pairs of
//! lane values into 512-bit registers and split them again, and spilled more.
//!
//! Every operation is the one [`crate::kernels::Lanes`] does lane by lane (fused exactly where
//! [`Real::madd`] fuses, the sines as `sin_cos_reduced_lanes`), so results are equal bit for bit
//! (`kernels::tests`).

use super::avx2::{sin_cos_reduced, V4};
use crate::error::Result;
use crate::kernels::batch::{Chunk, Group, Rows, MAX_LANES};
use crate::kernels::build;
use crate::kernels::sincos::sin_cos;
use crate::kernels::Real;
use std::arch::x86_64::{
    _mm256_and_pd, _mm256_blendv_pd, _mm256_castsi256_pd, _mm256_cmp_pd, _mm256_div_pd, _mm256_loadu_pd,
    _mm256_permute2f128_pd, _mm256_set1_epi64x, _mm256_storeu_pd, _mm256_sub_pd, _mm256_unpackhi_pd,
    _mm256_unpacklo_pd, _CMP_GT_OQ,
};
use std::ops::{Add, AddAssign, Div, Mul, Neg, Sub, SubAssign};

/// `op.lanes` on [`V4`]: the kernels are `#[inline(always)]`, so they compile into this function.
/// Called only where [`crate::kernels::cpu::vector_path`] is true (the CPU has AVX2 and FMA).
// Never inlined: compiled with -C target-cpu=native, both lane widths' kernels fitted into the
// dispatching function, and the 4-lane RNEA there ran 7-10% slower than on its own.
#[inline(never)]
#[target_feature(enable = "avx2,fma")]
pub(crate) fn chunk(op: &impl Chunk, rows: Rows<'_>, first: usize, out: &mut [f64]) -> Result<()> {
    op.lanes::<V4>(rows, first, out)
}

// SAFETY (every `unsafe` block below): a `V4` exists only inside `simd`'s functions, which run
// only where `vector_path` is true (the type is private to `simd`; its one way out is `chunk`,
// whose caller checks), so the CPU has the AVX2 and FMA these intrinsics and methods need.
macro_rules! avx {
    ($e:expr) => {{
        #[allow(unsafe_code)]
        let v = unsafe { $e };
        v
    }};
}

impl Default for V4 {
    #[inline(always)]
    fn default() -> Self {
        avx!(V4::zero())
    }
}

impl Add for V4 {
    type Output = Self;
    #[inline(always)]
    fn add(self, o: Self) -> Self {
        avx!(V4::add(self, o))
    }
}
impl Sub for V4 {
    type Output = Self;
    #[inline(always)]
    fn sub(self, o: Self) -> Self {
        avx!(V4(_mm256_sub_pd(self.0, o.0)))
    }
}
impl Mul for V4 {
    type Output = Self;
    #[inline(always)]
    fn mul(self, o: Self) -> Self {
        avx!(V4::mul(self, o))
    }
}
impl Div for V4 {
    type Output = Self;
    #[inline(always)]
    fn div(self, o: Self) -> Self {
        avx!(V4(_mm256_div_pd(self.0, o.0)))
    }
}
impl Mul<f64> for V4 {
    type Output = Self;
    #[inline(always)]
    fn mul(self, c: f64) -> Self {
        avx!(V4::mul(self, V4::splat(c)))
    }
}
impl Neg for V4 {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        avx!(V4::neg(self))
    }
}
impl AddAssign for V4 {
    #[inline(always)]
    fn add_assign(&mut self, o: Self) {
        *self = *self + o;
    }
}
impl SubAssign for V4 {
    #[inline(always)]
    fn sub_assign(&mut self, o: Self) {
        *self = *self - o;
    }
}

impl Real for V4 {
    const COLUMN_ROWS: usize = 3;
    const PACKED_JOINTS: bool = false;
    #[inline(always)]
    fn abs_max_lanes(self, m: Self) -> Self {
        // As `Lanes` computes it: |x| where |x| > m, else m (NaN included).
        avx!({
            let a = _mm256_and_pd(self.0, _mm256_castsi256_pd(_mm256_set1_epi64x(i64::MAX)));
            V4(_mm256_blendv_pd(m.0, a, _mm256_cmp_pd::<_CMP_GT_OQ>(a, m.0)))
        })
    }
    #[inline(always)]
    fn splat(x: f64) -> Self {
        avx!(V4::splat(x))
    }
    #[inline(always)]
    fn madd(self, a: Self, b: Self) -> Self {
        avx!(V4::madd(self, a, b))
    }
    #[inline(always)]
    fn maddc(self, c: f64, b: Self) -> Self {
        avx!(V4::madd(self, V4::splat(c), b))
    }
    #[inline(always)]
    fn sin_cos(self) -> (Self, Self) {
        let x = self.to_lanes();
        let (mut s, mut c) = ([0.0; MAX_LANES], [0.0; MAX_LANES]);
        for k in 0..4 {
            (s[k], c[k]) = sin_cos(x[k]);
        }
        (V4::from_lanes(&s), V4::from_lanes(&c))
    }
    #[inline(always)]
    fn sin_cos_in_range(self) -> (Self, Self) {
        avx!(sin_cos_reduced(self))
    }
    #[inline(always)]
    fn abs_max(self) -> f64 {
        let mut m = 0.0_f64;
        for x in &self.to_lanes()[..4] {
            m = if x.abs() > m { x.abs() } else { m };
        }
        m
    }
    #[inline(always)]
    fn abs_min(self) -> f64 {
        let mut m = f64::INFINITY;
        for x in &self.to_lanes()[..4] {
            m = if x.abs() < m { x.abs() } else { m };
        }
        m
    }
}

impl Group for V4 {
    const LANES: usize = 4;
    #[inline(always)]
    fn from_lanes(x: &[f64; MAX_LANES]) -> Self {
        // Built in registers: a 256-bit load of values just stored one by one waits for the
        // stores to retire (the store-to-load forwarding fails).
        avx!(V4::new([x[0], x[1], x[2], x[3]]))
    }
    #[inline(always)]
    fn to_lanes(self) -> [f64; MAX_LANES] {
        let mut out = [0.0; MAX_LANES];
        avx!(_mm256_storeu_pd(out.as_mut_ptr(), self.0));
        out
    }
    #[inline(always)]
    fn load4(src: &[f64], stride: usize) -> [Self; 4] {
        transpose4(build(|l| load(&src[l * stride..l * stride + 4])))
    }
    #[inline(always)]
    fn store4(v: [Self; 4], dst: &mut [f64], stride: usize) {
        for (l, x) in transpose4(v).into_iter().enumerate() {
            store(x, &mut dst[l * stride..l * stride + 4]);
        }
    }
}

/// Four numbers from `a[..4]`.
#[inline(always)]
fn load(a: &[f64]) -> V4 {
    let a = &a[..4];
    // SAFETY: as every `avx!` block; `a` holds four numbers.
    avx!(V4(_mm256_loadu_pd(a.as_ptr())))
}

/// Into `out[..4]`.
#[inline(always)]
fn store(x: V4, out: &mut [f64]) {
    let out = &mut out[..4];
    // SAFETY: as every `avx!` block; `out` holds four numbers.
    avx!(_mm256_storeu_pd(out.as_mut_ptr(), x.0));
}

/// The 4×4 transpose: lane l of `out[i]` is lane i of `v[l]`.
#[inline(always)]
fn transpose4(v: [V4; 4]) -> [V4; 4] {
    // (a0 b0 a2 b2), (a1 b1 a3 b3), … then the 128-bit halves crossed.
    avx!({
        let ab0 = _mm256_unpacklo_pd(v[0].0, v[1].0);
        let ab1 = _mm256_unpackhi_pd(v[0].0, v[1].0);
        let cd0 = _mm256_unpacklo_pd(v[2].0, v[3].0);
        let cd1 = _mm256_unpackhi_pd(v[2].0, v[3].0);
        [
            V4(_mm256_permute2f128_pd::<0x20>(ab0, cd0)),
            V4(_mm256_permute2f128_pd::<0x20>(ab1, cd1)),
            V4(_mm256_permute2f128_pd::<0x31>(ab0, cd0)),
            V4(_mm256_permute2f128_pd::<0x31>(ab1, cd1)),
        ]
    })
}
