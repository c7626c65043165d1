//! The Coriolis matrix C(θ, θ̇) (MR eq. 8.14) in O(n²) on the compiled chain: the form of
//! `crate::dynamics`'s Coriolis notes, with every quantity in joint 0's frame {0'} as the mass
//! matrix's kernel has them ([`DynamicsChain::crba`]: the poses X_i, the axes S_i = [Ad_{X_i}] Z_i
//! and the links' inertias moved there as pseudo-inertias).
//!
//! The sums hold in any one frame: at the instant, {0'} is a fixed frame like {s}, so with the
//! twists V_i = Σ_{j≤i} S_j θ̇_j in it, Ṡ_i = [ad_{V_i}] S_i and each inertia G = (m, b, A) has
//! the rate Ġ = (ḃ, Ȧ) with ḃ = ω × b + m v (the linear part of G V) and
//! Ȧ = [ω]A − A[ω] + 2(b·v) 1 − v bᵀ − b vᵀ. Summed from the tip: Ĝ = (m̂, b̂, Â), Ĥ = Σ G_i V_i
//! and the Ȧ, so that B̂ S = ½([Ĥ]˜ + Ġ) S and B̂ᵀ S = ½(Ġ − [Ĥ]˜) S, and
//! C_jk = S_jᵀ (Ĝ_k Ṡ_k + B̂_k S_k) for j ≤ k, C_kj = (Ĝ_k S_k)ᵀ Ṡ_j + (B̂_kᵀ S_k)ᵀ S_j for j < k.

use super::crba::{crba_pose, moved_axis_of, pseudo_in_base, IDENTITY};
use super::spatial6::{add3, cross, Six, V3};
use super::{DynamicsChain, Joint};
use crate::kernels::kinematics::{columns_of, Columns};
use crate::kernels::Real;

/// What the Coriolis matrix keeps per link: S (6), Ṡ (6), G V (6), m, b (3), A and Ȧ as
/// symmetric 3×3 (each: the diagonal, then the entries (0, 1), (1, 2), (2, 0)).
pub(crate) type CoriolisScratch = [f64; CORIOLIS_SCRATCH];

/// The length of [`CoriolisScratch`].
pub(crate) const CORIOLIS_SCRATCH: usize = 34;

const S: usize = 0;
const S_DOT: usize = 6;
const H: usize = 12;
const MASS: usize = 18;
const B: usize = 19;
const A: usize = 22;
const A_DOT: usize = 28;

pub(super) fn v3(x: &[f64]) -> V3<f64> {
    [x[0], x[1], x[2]]
}

pub(super) fn six(x: &[f64]) -> Six<f64> {
    [v3(x), v3(&x[3..])]
}

pub(super) fn put(out: &mut [f64], x: &Six<f64>) {
    out[..3].copy_from_slice(&x[0]);
    out[3..6].copy_from_slice(&x[1]);
}

pub(super) fn dot(a: &Six<f64>, b: &Six<f64>) -> f64 {
    (0..3).map(|k| a[0][k] * b[0][k] + a[1][k] * b[1][k]).sum()
}

pub(super) fn scale(a: V3<f64>, s: f64) -> V3<f64> {
    [a[0] * s, a[1] * s, a[2] * s]
}

/// X ω for X symmetric, given as (diagonal, (0, 1), (1, 2), (2, 0)).
pub(super) fn sym_times(x: &[f64], w: V3<f64>) -> V3<f64> {
    let (d, o) = (&x[..3], &x[3..6]);
    [
        d[0] * w[0] + o[0] * w[1] + o[2] * w[2],
        o[0] * w[0] + d[1] * w[1] + o[1] * w[2],
        o[2] * w[0] + o[1] * w[1] + d[2] * w[2],
    ]
}

/// G y = (A ω + b × v, ω × b + m v).
pub(super) fn rigid_times(m: f64, b: V3<f64>, a: &[f64], y: &Six<f64>) -> Six<f64> {
    let (w, v) = (y[0], y[1]);
    [add3(sym_times(a, w), cross(b, v)), add3(cross(w, b), scale(v, m))]
}

/// A link's inertia and its rate in {0'} (see the module's notes).
pub(super) struct LinkInBase {
    /// The pseudo-inertia packed as in [`super::CrbaScratch`]: Σ's diagonal, the entries beside
    /// it, h = b.
    pub(super) pseudo: [f64; 9],
    pub(super) m: f64,
    pub(super) b: V3<f64>,
    /// A = tr(Σ) 1 − Σ and its rate Ȧ, as symmetric 3×3 (the diagonal, then (0, 1), (1, 2), (2, 0)).
    pub(super) a: [f64; 6],
    pub(super) a_dot: [f64; 6],
    /// The momentum G V.
    pub(super) h: Six<f64>,
}

/// Joint j's link in {0'} at its pose `x` there (the first link's is the identity), moving
/// with the twist `v` (in {0'}).
#[inline(always)]
pub(super) fn link_in_base(j: &Joint, first: bool, x: &Columns<f64>, v: &Six<f64>) -> LinkInBase {
    let (w, lin) = (v[0], v[1]);
    // The pseudo-inertia (Σ, h) in {0'}, then A = tr(Σ) 1 − Σ and b = h.
    let mut pseudo = [0.0; 9];
    if first {
        let jc = &j.pseudo;
        for r in 0..3 {
            pseudo[r] = jc[r][r];
            pseudo[3 + r] = jc[(r + 1) % 3][r];
            pseudo[6 + r] = jc[3][r];
        }
    } else {
        pseudo_in_base(j, x, &mut pseudo);
    }
    let tr = pseudo[0] + pseudo[1] + pseudo[2];
    let a = [
        tr - pseudo[0],
        tr - pseudo[1],
        tr - pseudo[2],
        -pseudo[3],
        -pseudo[4],
        -pseudo[5],
    ];
    let (m, b) = (j.m, v3(&pseudo[6..]));
    let h = rigid_times(m, b, &a, v);
    // Ȧ = K + Kᵀ + 2(b·v) 1 − v bᵀ − b vᵀ with K = [ω]A, whose columns are ω × A's.
    let k: [V3<f64>; 3] = [
        cross(w, sym_times(&a, [1.0, 0.0, 0.0])),
        cross(w, sym_times(&a, [0.0, 1.0, 0.0])),
        cross(w, sym_times(&a, [0.0, 0.0, 1.0])),
    ];
    let bv = 2.0 * (b[0] * lin[0] + b[1] * lin[1] + b[2] * lin[2]);
    let mut a_dot = [0.0; 6];
    for r in 0..3 {
        let c1 = (r + 1) % 3;
        a_dot[r] = 2.0 * k[r][r] + bv - 2.0 * lin[r] * b[r];
        // entry (r, r + 1): K[r][c1] is row r of column c1.
        a_dot[3 + r] = k[c1][r] + k[r][c1] - lin[r] * b[c1] - b[r] * lin[c1];
    }
    LinkInBase {
        pseudo,
        m,
        b,
        a,
        a_dot,
        h,
    }
}

impl DynamicsChain {
    /// C(θ, θ̇), row-major into `c` (n²); `motions` and `scratch` hold n entries.
    pub(crate) fn coriolis(
        &self,
        q: &[f64],
        dq: &[f64],
        motions: &mut [[f64; 3]],
        scratch: &mut [CoriolisScratch],
        c: &mut [f64],
    ) {
        let n = self.joints.len();
        f64::fill_motions(&self.motions, q, motions);
        let mut x = columns_of::<f64>(&IDENTITY);
        let mut v: Six<f64> = [[0.0; 3]; 2];
        for (i, j) in self.joints.iter().enumerate() {
            let out = &mut scratch[i];
            if i > 0 {
                x = crba_pose(j, x, &motions[i]);
            }
            let s = moved_axis_of(j.axis, &x);
            v = [add3(v[0], scale(s[0], dq[i])), add3(v[1], scale(s[1], dq[i]))];
            let (w, lin) = (v[0], v[1]);
            // Ṡ = [ad_V] S = (ω × s_ω, ω × s_v + v × s_ω).
            let s_dot = [cross(w, s[0]), add3(cross(w, s[1]), cross(lin, s[0]))];
            let LinkInBase { m, b, a, h, a_dot, .. } = link_in_base(j, i == 0, &x, &v);
            put(&mut out[S..], &s);
            put(&mut out[S_DOT..], &s_dot);
            put(&mut out[H..], &h);
            out[MASS] = m;
            out[B..B + 3].copy_from_slice(&b);
            out[A..A + 6].copy_from_slice(&a);
            out[A_DOT..A_DOT + 6].copy_from_slice(&a_dot);
        }
        // Backward: the composites from the tip, then row k and column k of C.
        let mut sum = [0.0; CORIOLIS_SCRATCH];
        for k in (0..n).rev() {
            for (t, x) in sum[H..].iter_mut().zip(&scratch[k][H..]) {
                *t += *x;
            }
            let (s, s_dot) = (six(&scratch[k][S..]), six(&scratch[k][S_DOT..]));
            let (hm, hf) = (v3(&sum[H..]), v3(&sum[H + 3..]));
            let (w, lin) = (s[0], s[1]);
            // ½ [Ĥ]˜ S = ½ (−m̂ × ω − f̂ × v, −f̂ × ω); ½ Ġ S = ½ (Ȧ ω + ḃ × v, ω × ḃ), ḃ = f̂.
            let p = [
                scale(add3(cross(hm, w), cross(hf, lin)), -0.5),
                scale(cross(hf, w), -0.5),
            ];
            let qg = [
                scale(add3(sym_times(&sum[A_DOT..], w), cross(hf, lin)), 0.5),
                scale(cross(w, hf), 0.5),
            ];
            let (m, b, a) = (sum[MASS], v3(&sum[B..]), &sum[A..A + 6]);
            let g_sd = rigid_times(m, b, a, &s_dot);
            let xk = [add3(add3(g_sd[0], p[0]), qg[0]), add3(add3(g_sd[1], p[1]), qg[1])];
            let y = rigid_times(m, b, a, &s);
            let z = [
                [qg[0][0] - p[0][0], qg[0][1] - p[0][1], qg[0][2] - p[0][2]],
                [qg[1][0] - p[1][0], qg[1][1] - p[1][1], qg[1][2] - p[1][2]],
            ];
            for (jj, link) in scratch[..=k].iter().enumerate() {
                c[jj * n + k] = dot(&six(&link[S..]), &xk);
            }
            for (jj, link) in scratch[..k].iter().enumerate() {
                c[k * n + jj] = dot(&y, &six(&link[S_DOT..])) + dot(&z, &six(&link[S..]));
            }
        }
    }
}
