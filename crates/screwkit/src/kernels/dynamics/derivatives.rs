//! The derivatives of Newton-Euler (∂τ/∂θ and ∂τ/∂θ̇, see `crate::dynamics`'s notes on
//! them) on the compiled chain, with every quantity in joint 0's frame {0'} as the mass matrix's
//! and the Coriolis matrix's kernels have them: at the instant {0'} is a fixed frame like {s},
//! and the sums hold in any one frame. Gravity and the tip wrench are moved there first.
//!
//! Per link, the inertia G = (m, b, A) from the mass matrix's pseudo-inertia, its rate Ġ = (ḃ, Ȧ) with ḃ the linear part of G V, the momentum
//! H = G V and the wrench F = G A − [ad_V]ᵀ H. Then B = Ġ + [H]˜, so B̂ y = Ġ̂ y + [Ĥ]˜ y and
//! B̂ᵀ y = Ġ̂ y − [Ĥ]˜ y from the composites (Ĝ, Ġ̂, Ĥ) alone.

use super::coriolis::{dot, link_in_base, put, six, LinkInBase};
use super::crba::{composite_times, crba_pose, mass_entry, moved_axis_of, IDENTITY};
use super::spatial6::{ad_joint, add3, cross, Six, V3};
use super::DynamicsChain;
use crate::kernels::kinematics::columns_of;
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
    /// ∂τ/∂θ and ∂τ/∂θ̇ (each n², row-major), and M when asked for, at (θ, θ̇, θ̈) with gravity g and the tip wrench
    /// (in {n+1}); `motions` and `scratch` hold n entries.
    #[allow(clippy::too_many_arguments, clippy::many_single_char_names)]
    pub(crate) fn rnea_derivatives(
        &self,
        q: &[f64],
        dq: &[f64],
        ddq: &[f64],
        gravity: [f64; 3],
        f_tip: &Six<f64>,
        motions: &mut [[f64; 3]],
        scratch: &mut [DerivativesScratch],
        dtau_dq: &mut [f64],
        dtau_ddq: &mut [f64],
        mut m: Option<&mut [f64]>,
    ) {
        let n = self.joints.len();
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
            acc = add6(&add6(&acc, &times6(&s, ddq[i])), &times6(&dv, dq[i]));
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
        // The tip wrench in {n'} (as Newton-Euler's), then in {0'} by the last link's pose X_n:
        // (R m + p × R f, R f).
        let tip = super::spatial6::ad_k_t(&self.tip, f_tip);
        let rot = |u: V3<f64>| -> V3<f64> { std::array::from_fn(|r| x[0][r] * u[0] + x[1][r] * u[1] + x[2][r] * u[2]) };
        let (rm, rf) = (rot(tip[0]), rot(tip[1]));
        let p = [x[3][0], x[3][1], x[3][2]];
        let mut sum = [0.0; DERIVATIVES_SCRATCH];
        put(&mut sum[F..], &[add3(rm, cross(p, rf)), rf]);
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
            for (i, li) in scratch.iter().enumerate().skip(k) {
                let (pi, ri) = (six(&li[P..]), six(&li[R..]));
                dtau_dq[i * n + k] = dot(&pi, &ak) + dot(&ri, &dv);
                dtau_ddq[i * n + k] = 2.0 * dot(&pi, &dv) + dot(&ri, &s);
            }
            for (i, li) in scratch[..k].iter().enumerate() {
                let si = six(&li[S..]);
                dtau_dq[i * n + k] = dot(&si, &u);
                dtau_ddq[i * n + k] = dot(&si, &w);
            }
            if let Some(m) = m.as_deref_mut() {
                // M_ik = S_iᵀ Ĝ_k S_k for i ≤ k, as the mass matrix's kernel sums it.
                for (i, li) in scratch[..=k].iter().enumerate() {
                    let e = mass_entry(&li[S..S + 6], &p, n);
                    m[k * n + i] = e;
                    m[i * n + k] = e;
                }
            }
        }
    }
}
