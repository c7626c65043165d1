//! The derivatives of Newton-Euler (∂τ/∂θ and ∂τ/∂θ̇, see `crate::dynamics`'s notes on
//! them) on the compiled chain, with every quantity in joint 0's frame {0'} as the mass matrix's
//! and the Coriolis matrix's kernels have them: at the instant {0'} is a fixed frame like {s},
//! and the sums hold in any one frame. Gravity and the tip wrench are moved there first.
//!
//! Per link, the inertia G = (m, b, A) from the mass matrix's pseudo-inertia, its rate Ġ = (ḃ, Ȧ) with ḃ the linear part of G V, the momentum
//! H = G V and the wrench F = G A − [ad_V]ᵀ H. Then B = Ġ + [H]˜, so B̂ y = Ġ̂ y + [Ĥ]˜ y and
//! B̂ᵀ y = Ġ̂ y − [Ĥ]˜ y from the composites (Ĝ, Ġ̂, Ĥ) alone.

use super::coriolis::{dot, link_in_base, put, six, LinkInBase};
use super::crba::{composite_times, crba_pose, moved_axis_of, IDENTITY};
use super::spatial6::{ad_joint, add3, cross, Six, V3};
use super::DynamicsChain;
use crate::kernels::kinematics::{columns_of, Columns};
use crate::kernels::Real;

/// What the derivatives keep per link (see the offsets below).
pub(crate) type DerivativesScratch = [f64; DERIVATIVES_SCRATCH];

/// The length of [`DerivativesScratch`].
pub(crate) const DERIVATIVES_SCRATCH: usize = 57;

/// S, ΔV = [ad_{V_{i−1}}] S, a = [ad_{A_{i−1}}] S + [ad_{V_{i−1}}] ΔV, then Ĝ S and B̂ᵀ S (from
/// the backward pass), then the summed part: the pseudo-inertia packed as the mass matrix's (9),
/// H (6), Ȧ (6) and F (6).
const S: usize = 0;
const DV: usize = 6;
const AK: usize = 12;
const P: usize = 18;
const R: usize = 24;
const PSEUDO: usize = 30;
const H: usize = 39;
const A_DOT: usize = 45;
const F: usize = 51;

fn ad(x: &Six<f64>, y: &Six<f64>) -> Six<f64> {
    [cross(x[0], y[0]), add3(cross(x[0], y[1]), cross(x[1], y[0]))]
}

fn add6(a: &Six<f64>, b: &Six<f64>) -> Six<f64> {
    [add3(a[0], b[0]), add3(a[1], b[1])]
}

fn sub6(a: &Six<f64>, b: &Six<f64>) -> Six<f64> {
    [
        [a[0][0] - b[0][0], a[0][1] - b[0][1], a[0][2] - b[0][2]],
        [a[1][0] - b[1][0], a[1][1] - b[1][1], a[1][2] - b[1][2]],
    ]
}

fn times6(a: &Six<f64>, x: f64) -> Six<f64> {
    [
        [a[0][0] * x, a[0][1] * x, a[0][2] * x],
        [a[1][0] * x, a[1][1] * x, a[1][2] * x],
    ]
}

/// [F]˜ y = −[ad_y]ᵀ F = (ω × m + v × f, ω × f).
fn wrench_cross(f: &Six<f64>, y: &Six<f64>) -> Six<f64> {
    [add3(cross(y[0], f[0]), cross(y[1], f[1])), cross(y[0], f[1])]
}

/// Ġ y = (Ȧ ω + ḃ × v, ω × ḃ) for Ġ = (ḃ, Ȧ), ṁ = 0.
fn rate_times(a_dot: &[f64], b_dot: V3<f64>, y: &Six<f64>) -> Six<f64> {
    [
        add3(super::coriolis::sym_times(a_dot, y[0]), cross(b_dot, y[1])),
        cross(y[0], b_dot),
    ]
}

impl DynamicsChain {
    /// ∂τ/∂θ and ∂τ/∂θ̇ (each n², row-major) at (θ, θ̇, θ̈) with gravity g and the tip wrench
    /// (in {n+1}); `motions` and `scratch` hold n entries, `columns` [`DERIVATIVES_COLUMNS`] n.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn rnea_derivatives(
        &self,
        q: &[f64],
        dq: &[f64],
        ddq: &[f64],
        gravity: [f64; 3],
        f_tip: &Six<f64>,
        motions: &mut [[f64; 3]],
        scratch: &mut [DerivativesScratch],
        columns: &mut [f64],
        dtau_dq: &mut [f64],
        dtau_ddq: &mut [f64],
    ) {
        let x = self.derivatives_forward(q, dq, Some(ddq), gravity, motions, scratch);
        self.derivatives_backward(&self.tip_in_base(&x, f_tip), scratch, columns, false, dtau_dq, dtau_ddq);
    }

    /// The forward pass of the derivatives (S, ΔV, a and each link's inertia, momentum and
    /// wrench, into `scratch`), at θ̈ = 0 when `ddq` is `None`; the last link's pose X_n.
    #[allow(clippy::many_single_char_names)]
    pub(crate) fn derivatives_forward(
        &self,
        q: &[f64],
        dq: &[f64],
        ddq: Option<&[f64]>,
        gravity: [f64; 3],
        motions: &mut [[f64; 3]],
        scratch: &mut [DerivativesScratch],
    ) -> Columns<f64> {
        f64::fill_motions(&self.motions, q, motions);
        let mut x = columns_of::<f64>(&IDENTITY);
        let mut v: Six<f64> = [[0.0; 3]; 2];
        // V̇_0 = (0, −g), in {0'}.
        let mut acc = ad_joint(
            &self.joints[0],
            &motions[0],
            &[[0.0; 3], [-gravity[0], -gravity[1], -gravity[2]]],
        );
        for (i, j) in self.joints.iter().enumerate() {
            let out = &mut scratch[i];
            if i > 0 {
                x = crba_pose(j, x, &motions[i]);
            }
            let s = moved_axis_of(j.axis, &x);
            let dv = ad(&v, &s);
            let ak = add6(&ad(&acc, &s), &ad(&v, &dv));
            v = add6(&v, &times6(&s, dq[i]));
            // V̇_i = V̇_{i−1} + S θ̈ + [ad_{V_i}] S θ̇, and [ad_{V_i}] S = [ad_{V_{i−1}}] S = ΔV.
            if let Some(ddq) = ddq {
                acc = add6(&acc, &times6(&s, ddq[i]));
            }
            acc = add6(&acc, &times6(&dv, dq[i]));
            let LinkInBase {
                pseudo,
                m: mass,
                b,
                a,
                a_dot,
                h,
            } = link_in_base(j, i == 0, &x, &v);
            let ga = super::coriolis::rigid_times(mass, b, &a, &acc);
            // F = G V̇ − [ad_V]ᵀ H = G V̇ + [H]˜ V.
            let f = add6(&ga, &wrench_cross(&h, &v));
            put(&mut out[S..], &s);
            put(&mut out[DV..], &dv);
            put(&mut out[AK..], &ak);
            out[PSEUDO..PSEUDO + 9].copy_from_slice(&pseudo);
            put(&mut out[H..], &h);
            out[A_DOT..A_DOT + 6].copy_from_slice(&a_dot);
            put(&mut out[F..], &f);
        }
        x
    }

    /// The tip wrench (in {n+1}) in {0'}: in {n'} as Newton-Euler's, then by the last link's pose
    /// X_n, (R m + p × R f, R f).
    pub(crate) fn tip_in_base(&self, x: &Columns<f64>, f_tip: &Six<f64>) -> Six<f64> {
        let tip = super::spatial6::ad_k_t(&self.tip, f_tip);
        let rot = |u: V3<f64>| -> V3<f64> { std::array::from_fn(|r| x[0][r] * u[0] + x[1][r] * u[1] + x[2][r] * u[2]) };
        let (rm, rf) = (rot(tip[0]), rot(tip[1]));
        let p = [x[3][0], x[3][1], x[3][2]];
        [add3(rm, cross(p, rf)), rf]
    }

    /// After a forward pass at θ̈ = 0: the mass matrix M (n², row-major, if asked for) and the bias
    /// h = τ(θ, θ̇, 0), gravity and the tip wrench `tip` (in {0'}) included, from the composites
    /// (M_ik = S_kᵀ Ĝ_i S_i for i ≥ k, h_k = S_kᵀ Φ_k). Leaves Ĝ_k S_k in `scratch` as the
    /// backward pass does.
    pub(crate) fn mass_and_bias(
        &self,
        tip: &Six<f64>,
        scratch: &mut [DerivativesScratch],
        mut m: Option<&mut [f64]>,
        h: &mut [f64],
    ) {
        let n = self.joints.len();
        let (mut ic, mut mass, mut phi) = ([0.0; 9], 0.0, *tip);
        for k in (0..n).rev() {
            for (t, y) in ic.iter_mut().zip(&scratch[k][PSEUDO..PSEUDO + 9]) {
                *t += *y;
            }
            mass += self.joints[k].m;
            phi = add6(&phi, &six(&scratch[k][F..]));
            let s = six(&scratch[k][S..]);
            put(&mut scratch[k][P..], &composite_times(&ic, mass, &s));
            h[k] = dot(&s, &phi);
            if let Some(m) = m.as_deref_mut() {
                for i in k..n {
                    let mki = dot(&six(&scratch[i][P..]), &s);
                    m[k * n + i] = mki;
                    m[i * n + k] = mki;
                }
            }
        }
    }

    /// Adds θ̈'s part to a forward pass run at θ̈ = 0 (both are linear in it): with
    /// A_i = Σ_{j≤i} S_j θ̈_j, a_k gains [ad_{A_{k−1}}] S_k and F_i gains G_i A_i.
    pub(crate) fn add_accelerations(&self, ddq: &[f64], scratch: &mut [DerivativesScratch]) {
        let mut acc: Six<f64> = [[0.0; 3]; 2];
        for (i, out) in scratch.iter_mut().enumerate() {
            let s = six(&out[S..]);
            let ak = add6(&six(&out[AK..]), &ad(&acc, &s));
            put(&mut out[AK..], &ak);
            acc = add6(&acc, &times6(&s, ddq[i]));
            let pseudo: [f64; 9] = std::array::from_fn(|r| out[PSEUDO + r]);
            let f = add6(&six(&out[F..]), &composite_times(&pseudo, self.joints[i].m, &acc));
            put(&mut out[F..], &f);
        }
    }

    /// The backward pass of the derivatives, from the composites at the tip (whose wrench in
    /// {0'} is `tip`): per joint k from n − 1 down, Ĝ_k S_k and B̂_kᵀ S_k (into `scratch`) and
    /// the columns' vectors u_k and w_k; then ∂τ/∂θ and ∂τ/∂θ̇ row by row, from S, ΔV, a, u and
    /// w laid out one row of n per component in `columns` ([`DERIVATIVES_COLUMNS`] n), so that
    /// each output row is a short sum of contiguous rows (vector lanes across the row). With
    /// `negate`, −∂τ/∂θ and −∂τ/∂θ̇ (exactly).
    #[allow(clippy::many_single_char_names)]
    pub(crate) fn derivatives_backward(
        &self,
        tip: &Six<f64>,
        scratch: &mut [DerivativesScratch],
        columns: &mut [f64],
        negate: bool,
        dtau_dq: &mut [f64],
        dtau_ddq: &mut [f64],
    ) {
        let n = self.joints.len();
        let columns = &mut columns[..DERIVATIVES_COLUMNS * n];
        let sign = if negate { -1.0 } else { 1.0 };
        let mut sum = [0.0; DERIVATIVES_SCRATCH];
        put(&mut sum[F..], tip);
        let mut mass = 0.0;
        for k in (0..n).rev() {
            for (t, y) in sum[PSEUDO..].iter_mut().zip(&scratch[k][PSEUDO..]) {
                *t += *y;
            }
            mass += self.joints[k].m;
            let (s, dv, ak) = (six(&scratch[k][S..]), six(&scratch[k][DV..]), six(&scratch[k][AK..]));
            let ic: [f64; 9] = std::array::from_fn(|r| sum[PSEUDO + r]);
            let (hh, phi) = (six(&sum[H..]), six(&sum[F..]));
            let rate = |y: &Six<f64>| rate_times(&sum[A_DOT..A_DOT + 6], hh[1], y);
            // Ĝ S (the mass matrix's F_k), B̂ᵀ S, and the columns' vectors u and w.
            let p = composite_times(&ic, mass, &s);
            let r = sub6(&rate(&s), &wrench_cross(&hh, &s));
            let b_s = add6(&rate(&s), &wrench_cross(&hh, &s));
            let b_dv = add6(&rate(&dv), &wrench_cross(&hh, &dv));
            let g_dv = composite_times(&ic, mass, &dv);
            // −[ad_S]ᵀ Φ = [Φ]˜ S.
            let u = add6(&add6(&composite_times(&ic, mass, &ak), &b_dv), &wrench_cross(&phi, &s));
            let w = add6(&times6(&g_dv, 2.0), &b_s);
            put(&mut scratch[k][P..], &p);
            put(&mut scratch[k][R..], &r);
            if n < ROWS_MIN {
                // Short rows: column k at once, from the per-link scratch.
                for (i, li) in scratch.iter().enumerate().skip(k) {
                    let (pi, ri) = (six(&li[P..]), six(&li[R..]));
                    dtau_dq[i * n + k] = sign * (dot(&pi, &ak) + dot(&ri, &dv));
                    dtau_ddq[i * n + k] = sign * (2.0 * dot(&pi, &dv) + dot(&ri, &s));
                }
                for (i, li) in scratch[..k].iter().enumerate() {
                    let si = six(&li[S..]);
                    dtau_dq[i * n + k] = sign * dot(&si, &u);
                    dtau_ddq[i * n + k] = sign * dot(&si, &w);
                }
                continue;
            }
            for (block, x) in [s, dv, ak, u, w].iter().enumerate() {
                for c in 0..6 {
                    columns[(6 * block + c) * n + k] = x[c / 3][c % 3];
                }
            }
        }
        if n < ROWS_MIN {
            return;
        }
        let rows = |block: usize, len: usize, from: usize| -> [&[f64]; 6] {
            std::array::from_fn(|c| &columns[(6 * block + c) * n + from..(6 * block + c) * n + from + len])
        };
        for (i, li) in scratch.iter().enumerate() {
            // The sign on the coefficients: exact, as is the 2.
            let (p, r, s) = (flat6(&li[P..], sign), flat6(&li[R..], sign), flat6(&li[S..], sign));
            let twice_p: [f64; 6] = std::array::from_fn(|c| 2.0 * p[c]);
            let (row_q, row_v) = (&mut dtau_dq[i * n..(i + 1) * n], &mut dtau_ddq[i * n..(i + 1) * n]);
            // k ≤ i: Pᵢ·a_k + Rᵢ·ΔV_k and 2Pᵢ·ΔV_k + Rᵢ·S_k; k > i: Sᵢ·u_k and Sᵢ·w_k.
            let (low, high) = (i + 1, n - i - 1);
            combine(
                &mut row_q[..low],
                &p,
                rows(AK_ROWS, low, 0),
                Some((&r, rows(DV_ROWS, low, 0))),
            );
            combine(
                &mut row_v[..low],
                &twice_p,
                rows(DV_ROWS, low, 0),
                Some((&r, rows(S_ROWS, low, 0))),
            );
            combine(&mut row_q[low..], &s, rows(U_ROWS, high, low), None);
            combine(&mut row_v[low..], &s, rows(W_ROWS, high, low), None);
        }
    }
}

/// From this many joints on, the backward pass writes the outputs row by row from `columns`
/// (vector lanes along the rows); below it, column by column from the per-link scratch, which
/// is faster for short rows (UR5: 0.92 against 1.11 µs for the forward derivatives; at n = 12
/// the two are even).
const ROWS_MIN: usize = 12;

/// The rows per component of `columns` in [`DynamicsChain::derivatives_backward`]: S, ΔV, a,
/// u and w, six rows of n each.
pub(crate) const DERIVATIVES_COLUMNS: usize = 30;
const S_ROWS: usize = 0;
const DV_ROWS: usize = 1;
const AK_ROWS: usize = 2;
const U_ROWS: usize = 3;
const W_ROWS: usize = 4;

fn flat6(x: &[f64], sign: f64) -> [f64; 6] {
    std::array::from_fn(|c| sign * x[c])
}

/// out_k = Σ_c a_c x_c[k] (+ Σ_c b_c y_c[k]).
#[inline(always)]
fn combine(out: &mut [f64], a: &[f64; 6], x: [&[f64]; 6], b: Option<(&[f64; 6], [&[f64]; 6])>) {
    let len = out.len();
    let [x0, x1, x2, x3, x4, x5] = x.map(|r| &r[..len]);
    match b {
        Some((b, y)) => {
            let [y0, y1, y2, y3, y4, y5] = y.map(|r| &r[..len]);
            for k in 0..len {
                out[k] = a[0] * x0[k]
                    + a[1] * x1[k]
                    + a[2] * x2[k]
                    + a[3] * x3[k]
                    + a[4] * x4[k]
                    + a[5] * x5[k]
                    + (b[0] * y0[k] + b[1] * y1[k] + b[2] * y2[k] + b[3] * y3[k] + b[4] * y4[k] + b[5] * y5[k]);
            }
        }
        None => {
            for k in 0..len {
                out[k] = a[0] * x0[k] + a[1] * x1[k] + a[2] * x2[k] + a[3] * x3[k] + a[4] * x4[k] + a[5] * x5[k];
            }
        }
    }
}

impl DynamicsChain {
    /// Y ← M⁻¹ Y for each of the n × n matrices (row-major) in `mats`, in O(n²) each, from the
    /// axes and inertias that [`DynamicsChain::rnea_derivatives`] left in `scratch` (in {0'}): the
    /// articulated-body algorithm at rest and without gravity, θ̈ = M⁻¹ τ, run on all their
    /// columns as torques at once (with Y = 1 it is Carpentier's O(n²) inverse). Backward, the
    /// articulated inertias I^A_i, U_i = I^A_i S_i, D_i = S_iᵀ U_i and the bias forces F (6 per
    /// column), u_i = τ_i − S_iᵀ F, passed on as F + U_i u_i / D_i; forward, row i of the answer is
    /// (u_i − U_iᵀ A) / D_i with A = Σ_{k<i} S_k (row k). `buf` holds (12 k + 7) n for k matrices.
    /// `false` if a D_i is not positive (a joint that moves no mass).
    pub(crate) fn articulated_solve(
        &self,
        scratch: &[DerivativesScratch],
        buf: &mut [f64],
        mats: &mut [&mut [f64]],
    ) -> bool {
        let n = self.joints.len();
        let w = n * mats.len(); // the columns, matrix after matrix
        let (f, rest) = buf.split_at_mut(6 * w);
        let (acc, rest) = rest.split_at_mut(6 * w);
        let (u_all, d_all) = rest.split_at_mut(6 * n);
        f.fill(0.0);
        let mut ia = nalgebra::Matrix6::<f64>::zeros();
        for i in (0..n).rev() {
            let link = &scratch[i];
            // G_i from its pseudo-inertia: A = tr(Σ) 1 − Σ, b = h; G = [[A, [b]], [[b]ᵀ, m 1]].
            let ps = &link[PSEUDO..PSEUDO + 9];
            let tr = ps[0] + ps[1] + ps[2];
            let (m, b) = (self.joints[i].m, [ps[6], ps[7], ps[8]]);
            let skew = [[0.0, -b[2], b[1]], [b[2], 0.0, -b[0]], [-b[1], b[0], 0.0]];
            for r in 0..3 {
                ia[(r, r)] += tr - ps[r];
                let c1 = (r + 1) % 3;
                ia[(r, c1)] -= ps[3 + r];
                ia[(c1, r)] -= ps[3 + r];
                ia[(3 + r, 3 + r)] += m;
                for c in 0..3 {
                    ia[(r, 3 + c)] += skew[r][c];
                    ia[(3 + c, r)] += skew[r][c];
                }
            }
            let s = nalgebra::Vector6::from_column_slice(&link[S..S + 6]);
            let u = ia * s;
            let d = s.dot(&u);
            if d.is_nan() || d <= f64::EPSILON {
                return false;
            }
            u_all[6 * i..6 * i + 6].copy_from_slice(u.as_slice());
            d_all[i] = d;
            let k: [f64; 6] = std::array::from_fn(|c| u[c] / d);
            let s: [f64; 6] = std::array::from_fn(|c| s[c]);
            for (block, mat) in mats.iter_mut().enumerate() {
                // u_i = τ_i − Sᵀ F, then F += U u_i / D, in one pass over the columns.
                let f = six_rows(f, w, block * n, n);
                backward_columns(&mut mat[i * n..(i + 1) * n], f, &s, &k);
            }
            ia -= u * u.transpose() / d;
        }
        acc.fill(0.0);
        for i in 0..n {
            let (u, inv) = (&u_all[6 * i..6 * i + 6], 1.0 / d_all[i]);
            let u: [f64; 6] = std::array::from_fn(|c| u[c]);
            let s: [f64; 6] = std::array::from_fn(|c| scratch[i][S + c]);
            for (block, mat) in mats.iter_mut().enumerate() {
                // Row i = (u_i − Uᵀ A) / D, then A += S row i, in one pass over the columns.
                let a = six_rows(acc, w, block * n, n);
                forward_columns(&mut mat[i * n..(i + 1) * n], a, &u, inv, &s);
            }
        }
        true
    }
}

/// The six rows of a 6 × `w` buffer, each cut to the `len` columns from `start`.
fn six_rows(buf: &mut [f64], w: usize, start: usize, len: usize) -> [&mut [f64]; 6] {
    let mut rows = buf.chunks_exact_mut(w).map(|r| &mut r[start..start + len]);
    std::array::from_fn(|_| rows.next().expect("six rows"))
}

/// x ← x − Σ_c s_c f_c and then f_c += k_c x, column by column (the rows of the backward pass).
#[inline(always)]
fn backward_columns(row: &mut [f64], f: [&mut [f64]; 6], s: &[f64; 6], k: &[f64; 6]) {
    let len = row.len();
    let [f0, f1, f2, f3, f4, f5] = f;
    let (f0, f1, f2, f3, f4, f5) = (
        &mut f0[..len],
        &mut f1[..len],
        &mut f2[..len],
        &mut f3[..len],
        &mut f4[..len],
        &mut f5[..len],
    );
    for j in 0..len {
        let x = row[j] - (s[0] * f0[j] + s[1] * f1[j] + s[2] * f2[j] + s[3] * f3[j] + s[4] * f4[j] + s[5] * f5[j]);
        row[j] = x;
        f0[j] += k[0] * x;
        f1[j] += k[1] * x;
        f2[j] += k[2] * x;
        f3[j] += k[3] * x;
        f4[j] += k[4] * x;
        f5[j] += k[5] * x;
    }
}

/// x ← (x − Σ_c u_c a_c) · inv and then a_c += s_c x, column by column (the forward pass).
#[inline(always)]
fn forward_columns(row: &mut [f64], a: [&mut [f64]; 6], u: &[f64; 6], inv: f64, s: &[f64; 6]) {
    let len = row.len();
    let [a0, a1, a2, a3, a4, a5] = a;
    let (a0, a1, a2, a3, a4, a5) = (
        &mut a0[..len],
        &mut a1[..len],
        &mut a2[..len],
        &mut a3[..len],
        &mut a4[..len],
        &mut a5[..len],
    );
    for j in 0..len {
        let x =
            (row[j] - (u[0] * a0[j] + u[1] * a1[j] + u[2] * a2[j] + u[3] * a3[j] + u[4] * a4[j] + u[5] * a5[j])) * inv;
        row[j] = x;
        a0[j] += s[0] * x;
        a1[j] += s[1] * x;
        a2[j] += s[2] * x;
        a3[j] += s[3] * x;
        a4[j] += s[4] * x;
        a5[j] += s[5] * x;
    }
}
