//! The batches' lanes in 512-bit registers: [`V8`], eight states at once, as a [`Real`] and a
//! [`Group`], where the CPU has AVX-512 (checked at run time by
//! [`crate::kernels::cpu::wide_path`]). The generic kernels, instantiated on it inside one
//! function compiled for AVX-512 ([`chunk`]), run on `__m512d` values. Where the CPU executes
//! 512-bit operations whole (AMD Zen 5, Intel's server cores) that is twice the work of the
//! 256-bit lanes per instruction: the kernels' arithmetic bounds the batches, not their loads.
//!
//! Every operation is the one [`crate::kernels::Lanes`] does lane by lane (fused exactly where
//! [`Real::madd`] fuses, the sines as `sin_cos_reduced_lanes`), so results are equal bit for bit
//! (`kernels::tests`), as on the 256-bit lanes.

use crate::error::Result;
use crate::kernels::batch::{Chunk, Group, Rows, MAX_LANES};
use crate::kernels::sincos::{sin_cos, COS_PAIRS, PIO2_1, PIO2_2, PIO2_2T, ROUND_MAGIC, SIN_PAIRS};
use crate::kernels::{build, Real};
use std::arch::x86_64::{
    __m256d, __m512d, _mm256_loadu_pd, _mm256_permute2f128_pd, _mm256_storeu_pd, _mm256_unpackhi_pd,
    _mm256_unpacklo_pd, _mm512_abs_pd, _mm512_add_epi64, _mm512_add_pd, _mm512_and_si512, _mm512_castpd256_pd512,
    _mm512_castpd512_pd256, _mm512_castpd_si512, _mm512_castsi512_pd, _mm512_cmp_pd_mask, _mm512_cmpeq_epi64_mask,
    _mm512_div_pd, _mm512_extractf64x4_pd, _mm512_insertf64x4, _mm512_loadu_pd, _mm512_mask_blend_pd, _mm512_mul_pd,
    _mm512_set1_epi64, _mm512_set1_pd, _mm512_setzero_pd, _mm512_slli_epi64, _mm512_storeu_pd, _mm512_sub_pd,
    _mm512_xor_si512, _CMP_GT_OQ,
};
use std::ops::{Add, AddAssign, Div, Mul, Neg, Sub, SubAssign};

/// Eight numbers in one register, one per state. Private to `simd`: a `V8` exists only inside
/// [`chunk`], which runs only where `wide_path` is true.
#[derive(Clone, Copy)]
pub(super) struct V8(__m512d);

/// `op.lanes` on [`V8`]: the kernels are `#[inline(always)]`, so they compile into this function.
/// Called only where [`crate::kernels::cpu::wide_path`] is true (the CPU has AVX-512F, AVX2 and
/// FMA).
// Never inlined, as `lanes::chunk`: each lane width's kernels in a function of their own.
#[inline(never)]
#[target_feature(enable = "avx512f,avx2,fma")]
pub(crate) fn chunk(op: &impl Chunk, rows: Rows<'_>, first: usize, out: &mut [f64]) -> Result<()> {
    op.lanes::<V8>(rows, first, out)
}

// SAFETY (every `unsafe` block below): a `V8` exists only inside `chunk`, whose caller checks
// `wide_path`, so the CPU has the AVX-512F, AVX2 and FMA these intrinsics need.
macro_rules! avx512 {
    ($e:expr) => {{
        #[allow(unsafe_code)]
        let v = unsafe { $e };
        v
    }};
}

/// Every lane `x`.
#[inline(always)]
fn splat(x: f64) -> __m512d {
    avx512!(_mm512_set1_pd(x))
}

/// a · b + c, fused where [`Real::madd`] fuses.
#[inline(always)]
fn fmadd(a: __m512d, b: __m512d, c: __m512d) -> __m512d {
    #[cfg(target_feature = "fma")]
    {
        avx512!(std::arch::x86_64::_mm512_fmadd_pd(a, b, c))
    }
    #[cfg(not(target_feature = "fma"))]
    {
        avx512!(_mm512_add_pd(_mm512_mul_pd(a, b), c))
    }
}

impl Default for V8 {
    #[inline(always)]
    fn default() -> Self {
        avx512!(V8(_mm512_setzero_pd()))
    }
}

macro_rules! binary {
    ($tr:ident, $f:ident, $op:ident) => {
        impl $tr for V8 {
            type Output = Self;
            #[inline(always)]
            fn $f(self, o: Self) -> Self {
                avx512!(V8($op(self.0, o.0)))
            }
        }
    };
}
binary!(Add, add, _mm512_add_pd);
binary!(Sub, sub, _mm512_sub_pd);
binary!(Mul, mul, _mm512_mul_pd);
binary!(Div, div, _mm512_div_pd);

impl Mul<f64> for V8 {
    type Output = Self;
    #[inline(always)]
    fn mul(self, c: f64) -> Self {
        avx512!(V8(_mm512_mul_pd(self.0, splat(c))))
    }
}
impl Neg for V8 {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        // A sign flip, as `-x` on f64.
        V8(xor(self.0, splat(-0.0)))
    }
}
impl AddAssign for V8 {
    #[inline(always)]
    fn add_assign(&mut self, o: Self) {
        *self = *self + o;
    }
}
impl SubAssign for V8 {
    #[inline(always)]
    fn sub_assign(&mut self, o: Self) {
        *self = *self - o;
    }
}

/// The bits of a and b exclusive-or'ed (AVX-512F alone has it on integers only).
#[inline(always)]
fn xor(a: __m512d, b: __m512d) -> __m512d {
    avx512!(_mm512_castsi512_pd(_mm512_xor_si512(
        _mm512_castpd_si512(a),
        _mm512_castpd_si512(b)
    )))
}

impl Real for V8 {
    const COLUMN_ROWS: usize = 3;
    const PACKED_JOINTS: bool = false;
    #[inline(always)]
    fn abs_max_lanes(self, m: Self) -> Self {
        // As `Lanes` computes it: |x| where |x| > m, else m (NaN included).
        avx512!({
            let a = _mm512_abs_pd(self.0);
            V8(_mm512_mask_blend_pd(_mm512_cmp_pd_mask::<_CMP_GT_OQ>(a, m.0), m.0, a))
        })
    }
    #[inline(always)]
    fn splat(x: f64) -> Self {
        V8(splat(x))
    }
    #[inline(always)]
    fn madd(self, a: Self, b: Self) -> Self {
        V8(fmadd(self.0, a.0, b.0))
    }
    #[inline(always)]
    fn maddc(self, c: f64, b: Self) -> Self {
        V8(fmadd(self.0, splat(c), b.0))
    }
    #[inline(always)]
    fn sin_cos(self) -> (Self, Self) {
        let x = self.to_lanes();
        let (mut s, mut c) = ([0.0; MAX_LANES], [0.0; MAX_LANES]);
        for k in 0..MAX_LANES {
            (s[k], c[k]) = sin_cos(x[k]);
        }
        (V8::from_lanes(&s), V8::from_lanes(&c))
    }
    #[inline(always)]
    fn sin_cos_in_range(self) -> (Self, Self) {
        sin_cos_reduced(self)
    }
    #[inline(always)]
    fn abs_max(self) -> f64 {
        let mut m = 0.0_f64;
        for x in self.to_lanes() {
            m = if x.abs() > m { x.abs() } else { m };
        }
        m
    }
    #[inline(always)]
    fn abs_min(self) -> f64 {
        let mut m = f64::INFINITY;
        for x in self.to_lanes() {
            m = if x.abs() < m { x.abs() } else { m };
        }
        m
    }
}

/// (sin x, cos x) lane by lane, as `sin_cos_reduced_lanes` operation for operation (equal bit for
/// bit), for |x| ≤ `SIN_COS_REDUCED_MAX` in every lane.
#[inline(always)]
fn sin_cos_reduced(x: V8) -> (V8, V8) {
    let x = x.0;
    let shifted = fmadd(x, splat(std::f64::consts::FRAC_2_PI), splat(ROUND_MAGIC));
    let quadrant = avx512!(_mm512_castpd_si512(shifted));
    let k = avx512!(_mm512_sub_pd(shifted, splat(ROUND_MAGIC)));
    let r2 = fmadd(k, splat(-PIO2_2), fmadd(k, splat(-PIO2_1), x));
    let r = fmadd(k, splat(-PIO2_2T), r2);
    let mul = |a: __m512d, b: __m512d| avx512!(_mm512_mul_pd(a, b));
    let z = mul(r2, r2);
    let z2 = mul(z, z);
    let z4 = mul(z2, z2);
    let pair = |(hi, lo): (f64, f64)| fmadd(splat(hi), z, splat(lo));
    let sp = fmadd(
        z4,
        fmadd(z2, pair(SIN_PAIRS[0]), pair(SIN_PAIRS[1])),
        fmadd(z2, pair(SIN_PAIRS[2]), pair(SIN_PAIRS[3])),
    );
    let s = fmadd(mul(r, z), sp, r);
    let cp = fmadd(
        z4,
        fmadd(z2, pair(COS_PAIRS[0]), pair(COS_PAIRS[1])),
        fmadd(z2, pair(COS_PAIRS[2]), pair(COS_PAIRS[3])),
    );
    let c = fmadd(xor(z, splat(-0.0)), cp, splat(1.0));
    // As the scalar form: odd quadrants swap the two, and bit 1 of q (of q + 1) signs sin (cos).
    avx512!({
        let (one, two) = (_mm512_set1_epi64(1), _mm512_set1_epi64(2));
        let odd = _mm512_cmpeq_epi64_mask(_mm512_and_si512(quadrant, one), one);
        let (a, b) = (_mm512_mask_blend_pd(odd, s, c), _mm512_mask_blend_pd(odd, c, s));
        let sin_sign = _mm512_slli_epi64::<62>(_mm512_and_si512(quadrant, two));
        let cos_sign = _mm512_slli_epi64::<62>(_mm512_and_si512(_mm512_add_epi64(quadrant, one), two));
        (
            V8(xor(a, _mm512_castsi512_pd(sin_sign))),
            V8(xor(b, _mm512_castsi512_pd(cos_sign))),
        )
    })
}

/// Four numbers from `a[..4]`.
#[inline(always)]
fn load(a: &[f64]) -> __m256d {
    let a = &a[..4];
    avx512!(_mm256_loadu_pd(a.as_ptr()))
}

/// The 4×4 transpose: lane l of `out[i]` is lane i of `v[l]`.
#[inline(always)]
fn transpose4(v: [__m256d; 4]) -> [__m256d; 4] {
    avx512!({
        let ab0 = _mm256_unpacklo_pd(v[0], v[1]);
        let ab1 = _mm256_unpackhi_pd(v[0], v[1]);
        let cd0 = _mm256_unpacklo_pd(v[2], v[3]);
        let cd1 = _mm256_unpackhi_pd(v[2], v[3]);
        [
            _mm256_permute2f128_pd::<0x20>(ab0, cd0),
            _mm256_permute2f128_pd::<0x20>(ab1, cd1),
            _mm256_permute2f128_pd::<0x31>(ab0, cd0),
            _mm256_permute2f128_pd::<0x31>(ab1, cd1),
        ]
    })
}

impl Group for V8 {
    const LANES: usize = 8;
    #[inline(always)]
    fn from_lanes(x: &[f64; MAX_LANES]) -> Self {
        avx512!(V8(_mm512_loadu_pd(x.as_ptr())))
    }
    #[inline(always)]
    fn to_lanes(self) -> [f64; MAX_LANES] {
        let mut out = [0.0; MAX_LANES];
        avx512!(_mm512_storeu_pd(out.as_mut_ptr(), self.0));
        out
    }
    #[inline(always)]
    fn load4(src: &[f64], stride: usize) -> [Self; 4] {
        // Rows 0-3 and 4-7 transposed as two 4×4 blocks, then each group's halves joined.
        let row = |l: usize| load(&src[l * stride..]);
        let lo = transpose4([row(0), row(1), row(2), row(3)]);
        let hi = transpose4([row(4), row(5), row(6), row(7)]);
        build(|i| avx512!(V8(_mm512_insertf64x4::<1>(_mm512_castpd256_pd512(lo[i]), hi[i]))))
    }
    #[inline(always)]
    fn store4(v: [Self; 4], dst: &mut [f64], stride: usize) {
        let half = |i: usize| avx512!((_mm512_castpd512_pd256(v[i].0), _mm512_extractf64x4_pd::<1>(v[i].0)));
        let h = [half(0), half(1), half(2), half(3)];
        let lo = transpose4([h[0].0, h[1].0, h[2].0, h[3].0]);
        let hi = transpose4([h[0].1, h[1].1, h[2].1, h[3].1]);
        for l in 0..4 {
            for (row, x) in [(l, lo[l]), (l + 4, hi[l])] {
                let out = &mut dst[row * stride..row * stride + 4];
                avx512!(_mm256_storeu_pd(out.as_mut_ptr(), x));
            }
        }
    }
}
