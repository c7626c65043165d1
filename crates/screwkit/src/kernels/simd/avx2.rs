//! The AVX2 and FMA forms, as `std::arch` intrinsics: every function here is compiled with
//! `avx2,fma` and called only where [`crate::kernels::cpu::vector_path`] is true.

use crate::kernels::dynamics::DynamicsChain;
use crate::kernels::dynamics::{CRBA_PAIRS_MAX, IDENTITY};
use crate::kernels::kinematics::{Affine, Axis, Columns, KinematicChain};
use crate::kernels::real::fused;
use crate::kernels::sincos::{
    sin_cos, COS_PAIRS, PIO2_1, PIO2_2, PIO2_2T, ROUND_MAGIC, SIN_COS_REDUCED_MAX, SIN_PAIRS,
};
use crate::kernels::{MotionScales, CHUNK};
use std::arch::x86_64::{
    __m256d, _mm256_add_epi64, _mm256_add_pd, _mm256_and_pd, _mm256_and_si256, _mm256_blend_pd, _mm256_blendv_pd,
    _mm256_castpd256_pd128, _mm256_castpd_si256, _mm256_castsi256_pd, _mm256_cmp_pd, _mm256_cmpeq_epi64,
    _mm256_extractf128_pd, _mm256_movemask_pd, _mm256_mul_pd, _mm256_permute2f128_pd, _mm256_permute4x64_pd,
    _mm256_set1_epi64x, _mm256_set1_pd, _mm256_setr_pd, _mm256_setzero_pd, _mm256_slli_epi64, _mm256_sub_pd,
    _mm256_unpackhi_pd, _mm256_unpacklo_pd, _mm256_xor_pd, _mm_cvtsd_f64, _mm_unpackhi_pd, _CMP_LE_OQ,
};

/// Four numbers in one register. Private to `simd`, whose functions all run only where
/// [`crate::kernels::cpu::vector_path`] is true: so a `V4` exists only on a CPU with AVX2 and FMA
/// (the batches' lanes, `simd::lanes`, rely on it).
#[derive(Clone, Copy)]
pub(super) struct V4(pub(super) __m256d);

impl V4 {
    #[inline]
    #[target_feature(enable = "avx2")]
    pub(super) fn new(a: [f64; 4]) -> Self {
        V4(_mm256_setr_pd(a[0], a[1], a[2], a[3]))
    }
    #[inline]
    #[target_feature(enable = "avx2")]
    pub(super) fn zero() -> Self {
        V4(_mm256_setzero_pd())
    }
    #[inline]
    #[target_feature(enable = "avx2")]
    pub(super) fn splat(x: f64) -> Self {
        V4(_mm256_set1_pd(x))
    }
    /// Lane 3 in every lane.
    #[inline]
    #[target_feature(enable = "avx2")]
    fn lane3(self) -> Self {
        V4(_mm256_permute4x64_pd::<0xFF>(self.0))
    }
    #[inline]
    #[target_feature(enable = "avx2")]
    pub(super) fn mul(self, o: Self) -> Self {
        V4(_mm256_mul_pd(self.0, o.0))
    }
    #[inline]
    #[target_feature(enable = "avx2")]
    pub(super) fn add(self, o: Self) -> Self {
        V4(_mm256_add_pd(self.0, o.0))
    }
    #[inline]
    #[target_feature(enable = "avx2")]
    pub(super) fn neg(self) -> Self {
        // A sign flip, as `-x` on f64.
        V4(_mm256_xor_pd(self.0, _mm256_set1_pd(-0.0)))
    }
    /// self · a + b, fused where [`crate::kernels::Real::madd`] fuses.
    #[inline]
    #[target_feature(enable = "avx2,fma")]
    pub(super) fn madd(self, a: Self, b: Self) -> Self {
        #[cfg(target_feature = "fma")]
        {
            V4(std::arch::x86_64::_mm256_fmadd_pd(self.0, a.0, b.0))
        }
        #[cfg(not(target_feature = "fma"))]
        {
            self.mul(a).add(b)
        }
    }
    #[inline]
    #[target_feature(enable = "avx2,fma")]
    fn maddc(self, c: f64, b: Self) -> Self {
        self.madd(V4::splat(c), b)
    }
    /// Into `out[..4]`.
    #[inline]
    #[target_feature(enable = "avx2")]
    fn store(self, out: &mut [f64]) {
        out[..4].copy_from_slice(&self.to_array());
    }
    /// Lane 0.
    #[inline]
    #[target_feature(enable = "avx2")]
    fn first(self) -> f64 {
        _mm_cvtsd_f64(_mm256_castpd256_pd128(self.0))
    }
    #[inline]
    #[target_feature(enable = "avx2")]
    pub(super) fn to_array(self) -> [f64; 4] {
        let lo = _mm256_castpd256_pd128(self.0);
        let hi = _mm256_extractf128_pd::<1>(self.0);
        [
            _mm_cvtsd_f64(lo),
            _mm_cvtsd_f64(_mm_unpackhi_pd(lo, lo)),
            _mm_cvtsd_f64(hi),
            _mm_cvtsd_f64(_mm_unpackhi_pd(hi, hi)),
        ]
    }
}

/// (sin x, cos x) lane by lane, as [`crate::kernels::sin_cos_reduced`] operation for operation
/// (equal bit for bit), for |x| ≤ [`SIN_COS_REDUCED_MAX`] in every lane.
#[inline]
#[target_feature(enable = "avx2,fma")]
pub(super) fn sin_cos_reduced(x: V4) -> (V4, V4) {
    let shifted = x.maddc(std::f64::consts::FRAC_2_PI, V4::splat(ROUND_MAGIC));
    let quadrant = _mm256_castpd_si256(shifted.0);
    let k = V4(_mm256_sub_pd(shifted.0, _mm256_set1_pd(ROUND_MAGIC)));
    let r2 = k.maddc(-PIO2_2, k.maddc(-PIO2_1, x));
    let r = k.maddc(-PIO2_2T, r2);
    let z = r2.mul(r2);
    let z2 = z.mul(z);
    let z4 = z2.mul(z2);
    let pair = |(hi, lo): (f64, f64)| V4::splat(hi).madd(z, V4::splat(lo));
    let sp = z4.madd(
        z2.madd(pair(SIN_PAIRS[0]), pair(SIN_PAIRS[1])),
        z2.madd(pair(SIN_PAIRS[2]), pair(SIN_PAIRS[3])),
    );
    let s = r.mul(z).madd(sp, r);
    let cp = z4.madd(
        z2.madd(pair(COS_PAIRS[0]), pair(COS_PAIRS[1])),
        z2.madd(pair(COS_PAIRS[2]), pair(COS_PAIRS[3])),
    );
    let c = z.neg().madd(cp, V4::splat(1.0));
    // As the scalar form: odd quadrants swap the two, and bit 1 of q (of q + 1) signs sin (cos).
    let (one, two) = (_mm256_set1_epi64x(1), _mm256_set1_epi64x(2));
    let odd = _mm256_castsi256_pd(_mm256_cmpeq_epi64(_mm256_and_si256(quadrant, one), one));
    let (a, b) = (_mm256_blendv_pd(s.0, c.0, odd), _mm256_blendv_pd(c.0, s.0, odd));
    let sin_sign = _mm256_slli_epi64::<62>(_mm256_and_si256(quadrant, two));
    let cos_sign = _mm256_slli_epi64::<62>(_mm256_and_si256(_mm256_add_epi64(quadrant, one), two));
    (
        V4(_mm256_xor_pd(a, _mm256_castsi256_pd(sin_sign))),
        V4(_mm256_xor_pd(b, _mm256_castsi256_pd(cos_sign))),
    )
}

/// q[at..at + 4], zeros past its end.
#[inline]
#[target_feature(enable = "avx2")]
fn load_or_zero(q: &[f64], at: usize) -> V4 {
    if let Some(a) = q.get(at..at + 4) {
        V4::new([a[0], a[1], a[2], a[3]])
    } else {
        let x = |k: usize| q.get(at + k).copied().unwrap_or(0.0);
        V4::new([x(0), x(1), x(2), x(3)])
    }
}

/// (sin, cos) lane by lane, as the scalar form (the standard library beyond the range): out of
/// line, the rare case's calls kept out of the hot function.
#[cold]
#[inline(never)]
fn sin_cos_lanes(t: [f64; 4]) -> ([f64; 4], [f64; 4]) {
    let sc = [sin_cos(t[0]), sin_cos(t[1]), sin_cos(t[2]), sin_cos(t[3])];
    (sc.map(|x| x.0), sc.map(|x| x.1))
}

/// The motions of chunk `c` (as [`MotionScales::chunk`], equal bit for bit), four joints per
/// vector.
#[inline]
#[target_feature(enable = "avx2,fma")]
fn motions_chunk(scales: &MotionScales, q: &[f64], c: usize) -> [[f64; 3]; CHUNK] {
    let mut out = [[0.0; 3]; CHUNK];
    for half in 0..CHUNK / 4 {
        let at = c * CHUNK + 4 * half;
        let qs = load_or_zero(q, at);
        let theta = qs.mul(load(&scales.angle, at));
        let d = qs.mul(load(&scales.shift, at)).to_array();
        let magnitude = _mm256_and_pd(theta.0, _mm256_set1_pd(f64::from_bits(!(1 << 63))));
        let in_range = _mm256_cmp_pd::<_CMP_LE_OQ>(magnitude, _mm256_set1_pd(SIN_COS_REDUCED_MAX));
        let (s, co) = if _mm256_movemask_pd(in_range) == 0b1111 {
            let (s, co) = sin_cos_reduced(theta);
            (s.to_array(), co.to_array())
        } else {
            sin_cos_lanes(theta.to_array())
        };
        for k in 0..4 {
            out[4 * half + k] = [co[k], s[k], d[k]];
        }
    }
    out
}

/// The motions of every joint into `out` (as [`MotionScales::fill`]).
#[inline]
#[target_feature(enable = "avx2,fma")]
pub(super) fn fill_motions(scales: &MotionScales, q: &[f64], out: &mut [[f64; 3]]) {
    let n = q.len();
    for c in 0..MotionScales::chunks(n) {
        let ms = motions_chunk(scales, q, c);
        let start = c * CHUNK;
        if start + CHUNK <= n {
            out[start..start + CHUNK].copy_from_slice(&ms);
        } else {
            for (k, m) in ms.iter().enumerate() {
                if start + k < n {
                    out[start + k] = *m;
                }
            }
        }
    }
}

/// x · E(θ) on columns (as `columns_times_motion`).
#[inline]
#[target_feature(enable = "avx2,fma")]
fn columns_times_motion(axis: Axis, x: &mut [V4; 4], m: &[f64; 3]) {
    let (c, s, t) = (V4::splat(m[0]), V4::splat(m[1]), V4::splat(m[2]));
    if axis.turn {
        let (a, b) = (x[0], x[1]);
        x[0] = a.madd(c, b.mul(s));
        x[1] = b.madd(c, a.mul(s).neg());
    }
    if !axis.turn || axis.pitch != 0.0 {
        x[3] = x[2].madd(t, x[3]);
    }
}

/// x · C for a constant C (as `columns_times_const`).
#[inline]
#[target_feature(enable = "avx2,fma")]
fn columns_times_const(x: &[V4; 4], c: &Affine<f64>) -> [V4; 4] {
    let col = |j: usize, acc: V4| x[2].maddc(c[2][j], x[1].maddc(c[1][j], x[0].maddc(c[0][j], acc)));
    [col(0, V4::zero()), col(1, V4::zero()), col(2, V4::zero()), col(3, x[3])]
}

/// x · E(θ) · C in one step (as `columns_times_joint`).
#[inline]
#[target_feature(enable = "avx2,fma")]
fn columns_times_joint(x: &[V4; 4], c: &Affine<f64>, m: &[f64; 3]) -> [V4; 4] {
    let [cs, sn, t] = *m;
    let col = |j: usize| {
        let alpha = fused(cs, c[0][j], -(sn * c[1][j]));
        let beta = fused(sn, c[0][j], cs * c[1][j]);
        let acc = if j == 3 {
            x[2].madd(V4::splat(t + c[2][3]), x[3])
        } else {
            x[2].mul(V4::splat(c[2][j]))
        };
        x[0].madd(V4::splat(alpha), x[1].madd(V4::splat(beta), acc))
    };
    [col(0), col(1), col(2), col(3)]
}

/// C · E(θ) · y in one step on rows (as `const_times_joint_rows`).
#[inline]
#[target_feature(enable = "avx2,fma")]
fn const_times_joint_rows(c: &Affine<f64>, y: &[V4; 3], m: &[f64; 3]) -> [V4; 3] {
    let [cs, sn, t] = *m;
    let row = |i: usize| {
        let alpha = fused(cs, c[i][0], sn * c[i][1]);
        let beta = fused(cs, c[i][1], -(sn * c[i][0]));
        let last = V4::new([0.0, 0.0, 0.0, fused(t, c[i][2], c[i][3])]);
        y[0].madd(V4::splat(alpha), y[1].madd(V4::splat(beta), y[2].maddc(c[i][2], last)))
    };
    [row(0), row(1), row(2)]
}

#[inline]
#[target_feature(enable = "avx2")]
fn columns_of(a: &Affine<f64>) -> [V4; 4] {
    let col = |j: usize| V4::new([a[0][j], a[1][j], a[2][j], 0.0]);
    [col(0), col(1), col(2), col(3)]
}

#[inline]
#[target_feature(enable = "avx2")]
fn to_columns(x: &[V4; 4]) -> Columns<f64> {
    [x[0].to_array(), x[1].to_array(), x[2].to_array(), x[3].to_array()]
}

/// T_sb as columns, and with `SPACE` the space Jacobian into `j` (which is not touched
/// otherwise): one walk down the chain for both.
#[inline]
#[target_feature(enable = "avx2,fma")]
fn walk<const SPACE: bool>(chain: &KinematicChain, q: &[f64], j: &mut [f64]) -> [V4; 4] {
    let mut x = columns_of(&chain.base);
    let n = chain.axes.len();
    // From the second chunk on, each chunk's sines come one chunk ahead of its products, so
    // that they run alongside the previous chunk's chain of products rather than after it.
    let chunks = MotionScales::chunks(n);
    let mut next = [[0.0; 3]; CHUNK];
    for chunk in 0..chunks {
        let ms = if chunk == 0 {
            motions_chunk(&chain.motions, q, 0)
        } else {
            next
        };
        if chunk + 1 < chunks {
            next = motions_chunk(&chain.motions, q, chunk + 1);
        }
        let start = chunk * CHUNK;
        for (k, m) in ms.iter().enumerate().take(n - start) {
            let i = start + k;
            if SPACE {
                moved_axis(chain.axes[i], &x, &mut j[6 * i..6 * i + 6]);
            }
            x = columns_times_joint(&x, &chain.c[i], m);
        }
    }
    x
}

#[target_feature(enable = "avx2,fma")]
pub(super) fn fk(chain: &KinematicChain, q: &[f64]) -> Columns<f64> {
    to_columns(&walk::<false>(chain, q, &mut []))
}

/// Four numbers from `a[at..at + 4]`.
#[inline]
#[target_feature(enable = "avx2")]
fn load(a: &[f64], at: usize) -> V4 {
    let a = &a[at..at + 4];
    V4::new([a[0], a[1], a[2], a[3]])
}

/// Lane k of `x` in every lane.
#[inline]
#[target_feature(enable = "avx2")]
fn lane<const K: i32>(x: V4) -> V4 {
    V4(_mm256_permute4x64_pd::<K>(x.0))
}

/// The lanes (y, z, x, w) and (z, x, y, w) of (x, y, z, w), for cross products.
#[inline]
#[target_feature(enable = "avx2")]
fn turned(x: V4) -> (V4, V4) {
    (
        V4(_mm256_permute4x64_pd::<0b11_00_10_01>(x.0)),
        V4(_mm256_permute4x64_pd::<0b11_01_00_10>(x.0)),
    )
}

/// a × b in lanes 0-2 (as the scalar `cross`: a_y b_z − a_z b_y, …).
#[inline]
#[target_feature(enable = "avx2,fma")]
fn cross(a: V4, b: V4) -> V4 {
    let ((a1, a2), (b1, b2)) = (turned(a), turned(b));
    a1.madd(b2, a2.mul(b1).neg())
}

/// S = Ad_X Z as (ω, v), each in lanes 0-2 (as `moved_axis_of`).
#[inline]
#[target_feature(enable = "avx2,fma")]
fn moved_axis_of(axis: Axis, x: &[V4; 4]) -> (V4, V4) {
    let (z, p) = (x[2], x[3]);
    let sc = V4::splat(axis.scale);
    if axis.turn {
        (z.mul(sc), z.maddc(axis.pitch, cross(p, z)).mul(sc))
    } else {
        (V4::zero(), z.mul(sc))
    }
}

/// Rows 0-2 of the 4×4 transpose: lane k of the four vectors, for k = 0, 1, 2.
#[inline]
#[target_feature(enable = "avx2")]
fn transpose3(a: V4, b: V4, c: V4, d: V4) -> [V4; 3] {
    let (ab_lo, ab_hi) = (_mm256_unpacklo_pd(a.0, b.0), _mm256_unpackhi_pd(a.0, b.0));
    let (cd_lo, cd_hi) = (_mm256_unpacklo_pd(c.0, d.0), _mm256_unpackhi_pd(c.0, d.0));
    [
        V4(_mm256_permute2f128_pd::<0x20>(ab_lo, cd_lo)),
        V4(_mm256_permute2f128_pd::<0x20>(ab_hi, cd_hi)),
        V4(_mm256_permute2f128_pd::<0x31>(ab_lo, cd_lo)),
    ]
}

/// Joint i's link added to the composite inertia (Σ_k X_k J_k X_kᵀ packed as its slot: Σ's
/// diagonal, the entries beside it, then h and the mass), from its slot, and F_i = I^c_i S_i (as
/// `composite_times`: (tr(Σ) ω − Σ ω + h × v, m v − h × ω)) as (moment, force), lanes 0-2.
#[inline]
#[target_feature(enable = "avx2,fma")]
fn composite_times_axis(composite: &mut [V4; 3], slot: &[f64]) -> (V4, V4) {
    for (c, sum) in composite.iter_mut().enumerate() {
        *sum = sum.add(load(slot, 4 * c));
    }
    let [d, o, hm] = *composite;
    let (w, v) = (load(slot, 12), load(slot, 16));
    // (Σ ω)_r = Σ_rr ω_r + Σ_r,r+1 ω_r+1 + Σ_r−1,r ω_r−1, as the generic form.
    let ((w_next, w_prev), (_, o_prev)) = (turned(w), turned(o));
    let sw = o_prev.madd(w_prev, o.madd(w_next, d.mul(w)));
    let tr = lane::<0x00>(d).add(lane::<0x55>(d)).add(lane::<0xAA>(d));
    (
        w.madd(tr, cross(hm, v).add(sw.neg())),
        v.madd(lane::<0xFF>(hm), cross(hm, w).neg()),
    )
}

/// F_i = I^c_i S_i from the tip (as `composite_times`) and M_ij = S_jᵀ F_i for j ≤ i, each as a
/// 6-vector product summed across lanes, into both triangles (as the generic kernel does for
/// n ≤ [`CRBA_PAIRS_MAX`]).
#[inline]
#[target_feature(enable = "avx2,fma")]
fn composites_and_pairs(slots: &[f64], n: usize, m: &mut [f64]) {
    let mut composite = [V4::zero(); 3];
    let no_lane3 = |x: V4| V4(_mm256_blend_pd::<0b1000>(x.0, _mm256_setzero_pd()));
    for (i, slot) in slots[..CRBA_SLOT * n].chunks_exact(CRBA_SLOT).enumerate().rev() {
        let (fm, fl) = composite_times_axis(&mut composite, slot);
        for (j, sj) in slots[..CRBA_SLOT * (i + 1)].chunks_exact(CRBA_SLOT).enumerate() {
            // Lane 3 +0, as the generic form's last term.
            let t = no_lane3(load(sj, 16).madd(fl, load(sj, 12).mul(fm)));
            // (t0 + t1) + (t2 + t3) in lane 0.
            let t = t.add(V4(_mm256_permute4x64_pd::<0b10_11_00_01>(t.0)));
            let x = t.add(V4(_mm256_permute4x64_pd::<0b01_00_11_10>(t.0))).first();
            m[i * n + j] = x;
            m[j * n + i] = x;
        }
    }
}

/// S_i (in each slot from 12 on) as six rows of `n4` numbers, four joints at a time (past n,
/// whatever the padding slots hold: those lanes are never stored).
#[inline]
#[target_feature(enable = "avx2")]
fn axes_as_rows(slots: &[f64], rows: &mut [f64], n4: usize) {
    let (r0, rest) = rows.split_at_mut(n4);
    let (r1, rest) = rest.split_at_mut(n4);
    let (r2, rest) = rest.split_at_mut(n4);
    let (r3, rest) = rest.split_at_mut(n4);
    let (r4, r5) = rest.split_at_mut(n4);
    let r = [r0, r1, r2, r3, r4, r5];
    for (b, block) in slots.chunks_exact(4 * CRBA_SLOT).enumerate() {
        let s = |t: usize, half: usize| load(block, t * CRBA_SLOT + 12 + 4 * half);
        for half in 0..2 {
            let t = transpose3(s(0, half), s(1, half), s(2, half), s(3, half));
            for (k, v) in t.iter().enumerate() {
                v.store(&mut r[3 * half + k][4 * b..]);
            }
        }
    }
}

/// What the vector mass matrix keeps per joint: X_i J_i X_iᵀ as Σ's diagonal, the entries
/// beside it (Σ_01, Σ_12, Σ_20) and h with the mass (X_i J_i's last column), then S_i's two
/// halves.
const CRBA_SLOT: usize = 20;

#[target_feature(enable = "avx2,fma")]
#[allow(clippy::many_single_char_names)] // the textbook's symbols
pub(super) fn crba(chain: &DynamicsChain, q: &[f64], motions: &mut [[f64; 3]], buf: &mut [f64], m: &mut [f64]) {
    let n = chain.joints.len();
    let n4 = n.div_ceil(4) * 4;
    fill_motions(&chain.motions, q, motions);
    let (rows, slots) = buf.split_at_mut(6 * n4);
    // X homogeneous: its last column's fourth lane 1 (it stays 1 through the products below),
    // so that P = X J comes out with J's last row in its fourth lanes.
    let mut x = columns_of(&IDENTITY);
    x[3] = V4::new([0.0, 0.0, 0.0, 1.0]);
    for (i, ((j, slot), m)) in chain
        .joints
        .iter()
        .zip(slots.chunks_exact_mut(CRBA_SLOT))
        .zip(&*motions)
        .enumerate()
    {
        if i == 0 {
            // In joint 0's frame (as `DynamicsChain::crba`): X_0 = 1.
            let (w, v) = moved_axis_of(j.axis, &x);
            // J'_0 = J_0, packed.
            let jc = &j.pseudo;
            V4::new([jc[0][0], jc[1][1], jc[2][2], 0.0]).store(&mut slot[0..4]);
            V4::new([jc[1][0], jc[2][1], jc[0][2], 0.0]).store(&mut slot[4..8]);
            V4::new(jc[3]).store(&mut slot[8..12]);
            w.store(&mut slot[12..16]);
            v.store(&mut slot[16..20]);
            continue;
        }
        x = columns_times_const(&x, &j.k_inv);
        let [c, s, d] = *m;
        columns_times_motion(j.axis, &mut x, &[c, s, -d]);
        // P = X J, then Σ''s diagonal and the entries beside it (as `DynamicsChain::crba`):
        // P's columns times X's, lane by lane, as they stand and turned by one lane.
        let jc = &j.pseudo;
        let p = |c: usize| {
            x[2].maddc(
                jc[c][2],
                x[1].maddc(jc[c][1], x[0].maddc(jc[c][0], x[3].mul(V4::splat(jc[c][3])))),
            )
        };
        let p = [p(0), p(1), p(2), p(3)];
        let diag = p[2].madd(x[2], p[1].madd(x[1], p[0].madd(x[0], p[3].mul(x[3]))));
        let next = |x: V4| turned(x).0;
        let beside = p[2].madd(
            next(x[2]),
            p[1].madd(next(x[1]), p[0].madd(next(x[0]), p[3].mul(next(x[3])))),
        );
        diag.store(&mut slot[0..4]);
        beside.store(&mut slot[4..8]);
        p[3].store(&mut slot[8..12]);
        let (w, v) = moved_axis_of(j.axis, &x);
        w.store(&mut slot[12..16]);
        v.store(&mut slot[16..20]);
    }
    if n <= CRBA_PAIRS_MAX {
        composites_and_pairs(slots, n, m);
        return;
    }
    axes_as_rows(slots, rows, n4);
    // The six rows, each cut into blocks of four joints: no bounds checks in the loops below.
    let (r0, rest) = rows.split_at(n4);
    let (r1, rest) = rest.split_at(n4);
    let (r2, rest) = rest.split_at(n4);
    let (r3, rest) = rest.split_at(n4);
    let (r4, r5) = rest.split_at(n4);
    let r = [r0, r1, r2, r3, r4, &r5[..n4]];
    let blocks = |k: usize| r[k].chunks_exact(4).map(|a| V4::new([a[0], a[1], a[2], a[3]]));
    let mut composite = [V4::zero(); 3];
    for (i, slot) in slots[..CRBA_SLOT * n].chunks_exact(CRBA_SLOT).enumerate().rev() {
        let (fm, fl) = composite_times_axis(&mut composite, slot);
        let (fm, fl) = (fm.to_array(), fl.to_array());
        let row = &mut m[i * n..(i + 1) * n];
        let six = blocks(0)
            .zip(blocks(1))
            .zip(blocks(2))
            .zip(blocks(3))
            .zip(blocks(4))
            .zip(blocks(5));
        for (block, (((((s0, s1), s2), s3), s4), s5)) in six.take(i / 4 + 1).enumerate() {
            let dot = s5.maddc(
                fl[2],
                s4.maddc(
                    fl[1],
                    s3.maddc(fl[0], s2.maddc(fm[2], s1.maddc(fm[1], s0.mul(V4::splat(fm[0]))))),
                ),
            );
            // Row i's entries j ≤ i; a whole block of four goes in at once, its entries right of
            // the diagonal (S_jᵀ F_i for j > i, not M_ij) overwritten by the mirror below.
            let at = 4 * block;
            if at + 4 <= n {
                dot.store(&mut row[at..at + 4]);
            } else {
                // Lane by lane (a copy of a variable length is a call to memcpy).
                for (t, &x) in dot.to_array().iter().enumerate() {
                    if at + t <= i {
                        row[at + t] = x;
                    }
                }
            }
        }
    }
    for i in 1..n {
        for jj in 0..i {
            m[jj * n + i] = m[i * n + jj];
        }
    }
}

/// Column i of the space Jacobian from T_{s,i'} (as `moved_axis`).
#[inline]
#[target_feature(enable = "avx2,fma")]
fn moved_axis(axis: Axis, x: &[V4; 4], out: &mut [f64]) {
    let (z, p) = (x[2].to_array(), x[3].to_array());
    let sc = axis.scale;
    if axis.turn {
        let pz = [
            fused(p[1], z[2], -(p[2] * z[1])),
            fused(p[2], z[0], -(p[0] * z[2])),
            fused(p[0], z[1], -(p[1] * z[0])),
        ];
        for k in 0..3 {
            out[k] = z[k] * sc;
            out[3 + k] = fused(z[k], axis.pitch, pz[k]) * sc;
        }
    } else {
        for k in 0..3 {
            out[k] = 0.0;
            out[3 + k] = z[k] * sc;
        }
    }
}

#[target_feature(enable = "avx2,fma")]
pub(super) fn jacobian_space(chain: &KinematicChain, q: &[f64], j: &mut [f64]) {
    walk::<true>(chain, q, j);
}

#[target_feature(enable = "avx2,fma")]
pub(super) fn jacobian_body(chain: &KinematicChain, q: &[f64], motions: &mut [[f64; 3]], j: &mut [f64]) {
    let n = chain.axes.len();
    fill_motions(&chain.motions, q, motions);
    let last = &chain.c[n - 1];
    let mut y = [V4::new(last[0]), V4::new(last[1]), V4::new(last[2])];
    for i in (0..n).rev() {
        // Column i is Ad_{Q_i⁻¹} Z_i (as in `jacobian_body`): R's third row, and
        // s(h Rᵀẑ + p_x R's second row − p_y R's first row).
        let axis = chain.axes[i];
        let col = &mut j[6 * i..6 * i + 6];
        let sc = V4::splat(axis.scale);
        if axis.turn {
            let (u0, u1) = (y[1].lane3().neg(), y[0].lane3());
            let w = y[2].mul(sc).to_array();
            let v = y[2].maddc(axis.pitch, y[1].madd(u1, u0.mul(y[0]))).mul(sc).to_array();
            col[..3].copy_from_slice(&w[..3]);
            col[3..].copy_from_slice(&v[..3]);
        } else {
            let v = y[2].mul(sc).to_array();
            col[..3].fill(0.0);
            col[3..].copy_from_slice(&v[..3]);
        }
        y = const_times_joint_rows(if i > 0 { &chain.c[i - 1] } else { &chain.base }, &y, &motions[i]);
    }
}
