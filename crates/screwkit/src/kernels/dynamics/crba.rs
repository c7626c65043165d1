//! The composite-rigid-body mass matrix (MR §8.4) on the compiled chain.

use super::spatial6::{cross, Six, V3};
use super::{DynamicsChain, Joint};
use crate::kernels::kinematics::{columns_of, columns_times_const, columns_times_motion, Affine, Axis, Columns};
use crate::kernels::{build, Real};

/// Up to this many joints the mass matrix's entries are summed as the vector form's 6-vector
/// products with a sum across lanes (no transpose of the S_i into rows, which costs more than it
/// saves on short chains); from n = 9 on, as dot products four joints at a time.
pub(crate) const CRBA_PAIRS_MAX: usize = 8;

/// What the mass matrix keeps per joint: S_i, then the link's pseudo-inertia in {0'} packed by
/// its symmetry: Σ's diagonal (Σ_00, Σ_11, Σ_22), the entries beside it (Σ_01, Σ_12, Σ_20), and h
/// (see [`DynamicsChain::crba`]).
pub(crate) type CrbaScratch<S> = [S; CRBA_SCRATCH];

/// The length of [`CrbaScratch`].
pub(crate) const CRBA_SCRATCH: usize = 15;

impl DynamicsChain {
    /// The mass matrix (n², symmetric, into `m`) in one frame for all links, where each of its
    /// n(n+1)/2 entries is one 6-vector dot product (in link frames it would be a wrench
    /// transform each: slower from n = 6 up, measured). `motions` and `scratch` hold n entries.
    ///
    /// The frame is joint 0's, {0'}: M = Σ_k J_kᵀ G_k J_k is the same with every Jacobian in any
    /// one frame, and so does not depend on θ_0 either; in {0'} the first joint costs nothing.
    /// X_i the pose of {i'} in {0'} (4×4, X_0 = 1), S_i = [Ad_{X_i}] Z_i, and each link's
    /// inertia as its pseudo-inertia J_i = [[Σ, h], [hᵀ, m]] (Σ = ∫ r rᵀ dm = ½ tr(A) 1 − A,
    /// h = b = m c), which moves to {0'} as one congruence with the homogeneous matrix,
    /// J'_i = X_i J_i X_iᵀ: two 4×4 products, dense and regular, where the 6×6 form takes R A Rᵀ
    /// and a shift. Of the second, P Xᵀ with P = X J, only Σ''s six distinct entries are formed
    /// (h' is P's last column): Σ'_rc = Σ_l P_rl X_cl for c = r (the diagonal) and c = r + 1
    /// (mod 3), P's columns times X's columns lane by lane, as they stand and turned by one lane,
    /// which a vector machine forms without broadcasting X's entries. The composite inertias are
    /// sums from the tip, F_i = I^c_i S_i (with A = tr(Σ) 1 − Σ) and M_ij = S_jᵀ F_i for j ≤ i.
    #[inline(always)]
    #[allow(clippy::many_single_char_names)] // the textbook's symbols
    pub(crate) fn crba<S: Real>(&self, q: &[S], motions: &mut [[S; 3]], scratch: &mut [CrbaScratch<S>], m: &mut [S]) {
        let n = self.joints.len();
        S::fill_motions(&self.motions, q, motions);
        let mut x = columns_of::<S>(&IDENTITY);
        for (i, j) in self.joints.iter().enumerate() {
            let out = &mut scratch[i];
            if i == 0 {
                // The sums in joint 0's frame {0'}, not the base: M does not depend on the frame
                // (nor so on θ_0), and there X_0 = 1, so S_0 = Z_0 and J'_0 = J_0.
                let s = moved_axis_of(j.axis, &x);
                out[..6].copy_from_slice(&[s[0][0], s[0][1], s[0][2], s[1][0], s[1][1], s[1][2]]);
                let jc = &j.pseudo;
                for r in 0..3 {
                    out[6 + r] = S::splat(jc[r][r]);
                    out[9 + r] = S::splat(jc[(r + 1) % 3][r]);
                    out[12 + r] = S::splat(jc[3][r]);
                }
                continue;
            }
            x = crba_pose(j, x, &motions[i]);
            let s = moved_axis_of(j.axis, &x);
            out[..6].copy_from_slice(&[s[0][0], s[0][1], s[0][2], s[1][0], s[1][1], s[1][2]]);
            pseudo_in_base(j, &x, &mut out[6..]);
        }
        let zero = S::splat(0.0);
        let mut ic = [zero; 9];
        let mut mass = zero;
        for i in (0..n).rev() {
            for (c, g) in ic.iter_mut().zip(&scratch[i][6..]) {
                *c += *g;
            }
            mass += S::splat(self.joints[i].m);
            let s = &scratch[i];
            let f = composite_times(&ic, mass, &[[s[0], s[1], s[2]], [s[3], s[4], s[5]]]);
            for (jj, s) in scratch[..=i].iter().enumerate() {
                let x = mass_entry(s, &f, n);
                m[i * n + jj] = x;
                m[jj * n + i] = x;
            }
        }
    }
}

/// M_ij = S_jᵀ F_i for the axis S_j (the first 6 of `s`) and F_i = I^c_i S_i, summed in the
/// order the chain's length picks (see [`CRBA_PAIRS_MAX`]).
#[inline(always)]
pub(crate) fn mass_entry<S: Real>(s: &[S], f: &Six<S>, n: usize) -> S {
    if n <= CRBA_PAIRS_MAX {
        // As the vector form's 6-vector products: the three (ω, v) pairs, then summed.
        let t: V3<S> = build(|k| s[3 + k].madd(f[1][k], s[k] * f[0][k]));
        (t[0] + t[1]) + (t[2] + S::splat(0.0))
    } else {
        s[5].madd(
            f[1][2],
            s[4].madd(
                f[1][1],
                s[3].madd(f[1][0], s[2].madd(f[0][2], s[1].madd(f[0][1], s[0] * f[0][0]))),
            ),
        )
    }
}

/// X_i = X_{i−1} K_i⁻¹ T_z⁻¹ with T_z⁻¹ = (R_z(θ), −dẑ), on columns (see kinematics).
#[inline(always)]
pub(crate) fn crba_pose<S: Real>(j: &Joint, x: Columns<S>, motion: &[S; 3]) -> Columns<S> {
    let mut x = columns_times_const(&x, &j.k_inv);
    let [c, s, d] = *motion;
    columns_times_motion(j.axis, &mut x, &[c, s, -d]);
    x
}

/// Joint j's link's pseudo-inertia moved to {0'} by its pose `x` there, packed as in
/// [`CrbaScratch`] (Σ''s diagonal, the entries beside it, h') into `out` (9 entries): of
/// P Xᵀ with P = X J, only Σ''s six distinct entries are formed (h' is P's last column).
#[inline(always)]
pub(crate) fn pseudo_in_base<S: Real>(j: &Joint, x: &Columns<S>, out: &mut [S]) {
    // P = X J's rows (X's last row is (0, 0, 0, 1), so P's is J's), then
    // Σ'_rc = Σ_l P_rl X_cl for c = r and c = r + 1 (mod 3); h' is P's last column.
    let jc = &j.pseudo;
    let p_entry = |r: usize, c: usize| {
        x[2][r].maddc(
            jc[c][2],
            x[1][r].maddc(jc[c][1], x[0][r].maddc(jc[c][0], x[3][r] * jc[c][3])),
        )
    };
    let entry = |p: &[S; 4], c: usize| p[2].madd(x[2][c], p[1].madd(x[1][c], p[0].madd(x[0][c], p[3] * x[3][c])));
    // Where S holds lanes of states, a row of P is used up as it is formed: fewer values live at
    // once, so fewer spills to the stack. For one state, P whole first, which LLVM's
    // straight-line vectoriser forms column by column. The same operations either way.
    let lanes = std::mem::size_of::<S>() > std::mem::size_of::<f64>();
    let whole: [[S; 4]; 3] = if lanes {
        [[S::splat(0.0); 4]; 3]
    } else {
        build(|r| build(|c| p_entry(r, c)))
    };
    for r in 0..3 {
        let p = if lanes { build(|c| p_entry(r, c)) } else { whole[r] };
        out[r] = entry(&p, r);
        out[3 + r] = entry(&p, (r + 1) % 3);
        out[6 + r] = p[3];
    }
}

impl super::DynamicsChain {
    /// The potential energy P = −gᵀ Σ_i m_i c_i in a uniform field g (in the base frame {s}):
    /// each link's first moment m c = X (b, m), the last column of its pseudo-inertia moved by
    /// its pose X, with the poses walked from the base itself (joint 0's K and motion first), so
    /// the sum is in {s}. `motions` holds n entries.
    pub(crate) fn potential_energy(&self, q: &[f64], gravity: [f64; 3], motions: &mut [[f64; 3]]) -> f64 {
        f64::fill_motions(&self.motions, q, motions);
        let mut x = super::super::kinematics::columns_of::<f64>(&IDENTITY);
        let mut h = [0.0; 3];
        for (j, motion) in self.joints.iter().zip(motions.iter()) {
            x = crba_pose(j, x, motion);
            let b = j.pseudo[3];
            for (r, hr) in h.iter_mut().enumerate() {
                *hr += x[2][r].maddc(b[2], x[1][r].maddc(b[1], x[0][r].maddc(b[0], x[3][r] * b[3])));
            }
        }
        -(gravity[0] * h[0] + gravity[1] * h[1] + gravity[2] * h[2])
    }
}

/// The identity transform, as rows of [R p].
pub(crate) const IDENTITY: Affine<f64> = [[1.0, 0.0, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0]];

/// S = Ad_X Z for the transform X (as columns) that moves the joint's axis Z into the base.
#[inline(always)]
pub(crate) fn moved_axis_of<S: Real>(axis: Axis, x: &Columns<S>) -> Six<S> {
    let z = [x[2][0], x[2][1], x[2][2]];
    let p = [x[3][0], x[3][1], x[3][2]];
    let sc = axis.scale;
    if axis.turn {
        let pz = cross(p, z);
        [build(|k| z[k] * sc), build(|k| z[k].maddc(axis.pitch, pz[k]) * sc)]
    } else {
        [[S::splat(0.0); 3], build(|k| z[k] * sc)]
    }
}

/// F = I S for a composite inertia given by its pseudo-inertia packed as in [`CrbaScratch`] (`ic`:
/// Σ's diagonal, the entries beside it, h) and its mass: (A ω + h × v, m v − h × ω) with
/// A ω = tr(Σ) ω − Σ ω.
#[inline(always)]
pub(crate) fn composite_times<S: Real>(ic: &[S; 9], mass: S, s: &Six<S>) -> Six<S> {
    let (w, v) = (s[0], s[1]);
    let (d, o) = ([ic[0], ic[1], ic[2]], [ic[3], ic[4], ic[5]]);
    let h = [ic[6], ic[7], ic[8]];
    // (Σ ω)_r = Σ_rr ω_r + Σ_r,r+1 ω_r+1 + Σ_r−1,r ω_r−1 (indices mod 3).
    let sw: V3<S> = build(|r| o[(r + 2) % 3].madd(w[(r + 2) % 3], o[r].madd(w[(r + 1) % 3], d[r] * w[r])));
    let tr = d[0] + d[1] + d[2];
    let hv = cross(h, v);
    let fm: V3<S> = build(|r| w[r].madd(tr, hv[r] - sw[r]));
    let hw = cross(h, w);
    [fm, build(|r| v[r].madd(mass, -hw[r]))]
}
