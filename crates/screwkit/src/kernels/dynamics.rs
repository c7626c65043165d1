//! Newton-Euler inverse dynamics, the composite-rigid-body mass matrix and the articulated-body
//! forward dynamics (MR §8.3-8.5) on the chain in joint-aligned frames ([`crate::dynamics::aligned`]).
//!
//! Joint i's transform is T_i = T_z(θ) K_i with K_i fixed and T_z = (R_z(−sθ), dẑ) (d = −shθ for a
//! revolute or helical joint, −sθ for a prismatic one), so [Ad_{T_i}] is [Ad_{K_i}] after a
//! rotation about z, and every congruence [Ad_T]ᵀ X [Ad_T] is a cheap one about z followed by one
//! with constants. Symmetric 3×3 blocks are stored as (xx, xy, xz, yy, yz, zz).

use super::kinematics::{
    affine_of, columns_of, columns_times_const, columns_times_motion, Affine, Axis, Columns, Pose,
};
use super::{build, splat_all, MotionScales, Real};
use crate::dynamics::aligned::Aligned;

type V3<S> = [S; 3];

/// One joint: K_i, Z_i and G_i = (m, b = m·c, A) in {i'}.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Joint {
    k: Pose<f64>,
    /// K_i⁻¹, as rows of [R p].
    pub(super) k_inv: Affine<f64>,
    pub(super) axis: Axis,
    pub(super) m: f64,
    b: V3<f64>,
    a: [f64; 6],
    /// The pseudo-inertia J = [[Σ, b], [bᵀ, m]] with Σ = ½ tr(A) 1 − A, by columns.
    pub(super) pseudo: [[f64; 4]; 4],
}

/// The chain for the dynamics kernels.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct DynamicsChain {
    pub(super) joints: Vec<Joint>,
    /// T_{n+1,n'}.
    tip: Pose<f64>,
    /// T_z(θ) = (R_z(−a_iθ), d_iθ ẑ).
    pub(super) motions: MotionScales,
}

impl DynamicsChain {
    pub(crate) fn of(aligned: &Aligned) -> Option<Self> {
        if aligned.joints.is_empty() {
            return None;
        }
        let joints: Vec<Joint> = aligned
            .joints
            .iter()
            .map(|j| {
                let (k, axis) = j.parts();
                let g = &j.g;
                let half_trace = 0.5 * (g.a[(0, 0)] + g.a[(1, 1)] + g.a[(2, 2)]);
                let sigma = |r: usize, c: usize| if r == c { half_trace - g.a[(r, c)] } else { -g.a[(r, c)] };
                let b = [g.b.x, g.b.y, g.b.z];
                let pseudo = build(|c| {
                    build(|r| match (r < 3, c < 3) {
                        (true, true) => sigma(r, c),
                        (true, false) => b[r],
                        (false, true) => b[c],
                        (false, false) => g.m,
                    })
                });
                Joint {
                    pseudo,
                    k: Pose::of(&k),
                    k_inv: affine_of(&Pose::of(&k.inverse())),
                    axis,
                    m: g.m,
                    b: [g.b.x, g.b.y, g.b.z],
                    a: [
                        g.a[(0, 0)],
                        g.a[(0, 1)],
                        g.a[(0, 2)],
                        g.a[(1, 1)],
                        g.a[(1, 2)],
                        g.a[(2, 2)],
                    ],
                }
            })
            .collect();
        let motions = MotionScales::new(joints.iter().map(|j: &Joint| {
            let a = j.axis;
            if a.turn {
                (a.scale, -a.scale * a.pitch)
            } else {
                (0.0, -a.scale)
            }
        }));
        Some(DynamicsChain {
            joints,
            tip: Pose::of(&aligned.tip),
            motions,
        })
    }
}

#[inline(always)]
fn cross<S: Real>(a: V3<S>, b: V3<S>) -> V3<S> {
    [
        a[1].madd(b[2], -(a[2] * b[1])),
        a[2].madd(b[0], -(a[0] * b[2])),
        a[0].madd(b[1], -(a[1] * b[0])),
    ]
}

#[inline(always)]
fn cross_c<S: Real>(p: &V3<f64>, b: V3<S>) -> V3<S> {
    [
        b[2].maddc(p[1], -(b[1] * p[2])),
        b[0].maddc(p[2], -(b[2] * p[0])),
        b[1].maddc(p[0], -(b[0] * p[1])),
    ]
}

#[inline(always)]
fn add3<S: Real>(a: V3<S>, b: V3<S>) -> V3<S> {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

#[inline(always)]
fn sub3<S: Real>(a: V3<S>, b: V3<S>) -> V3<S> {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

/// R x for a constant R.
#[inline(always)]
fn rot<S: Real>(r: &[f64; 9], x: V3<S>) -> V3<S> {
    build(|i| x[2].maddc(r[3 * i + 2], x[1].maddc(r[3 * i + 1], x[0] * r[3 * i])))
}

/// Rᵀ x for a constant R.
#[inline(always)]
fn rot_t<S: Real>(r: &[f64; 9], x: V3<S>) -> V3<S> {
    build(|j| x[2].maddc(r[6 + j], x[1].maddc(r[3 + j], x[0] * r[j])))
}

/// Twists and wrenches as (angular, linear).
type Six<S> = [V3<S>; 2];

/// A wrench as the kernels' numbers.
pub(crate) fn six_of(f: &crate::rigid::Wrench) -> Six<f64> {
    [[f.m.x, f.m.y, f.m.z], [f.f.x, f.f.y, f.f.z]]
}

/// [Ad_K] V = (R ω, p × Rω + R v).
#[inline(always)]
fn ad_k<S: Real>(k: &Pose<f64>, v: &Six<S>) -> Six<S> {
    let w = rot(&k.r, v[0]);
    [w, add3(rot(&k.r, v[1]), cross_c(&k.p, w))]
}

/// [Ad_K]ᵀ F = (Rᵀ(m − p × f), Rᵀ f).
#[inline(always)]
fn ad_k_t<S: Real>(k: &Pose<f64>, f: &Six<S>) -> Six<S> {
    [rot_t(&k.r, sub3(f[0], cross_c(&k.p, f[1]))), rot_t(&k.r, f[1])]
}

/// R_z(−θ) x.
#[inline(always)]
fn turn_fwd<S: Real>(cs: &[S; 3], x: V3<S>) -> V3<S> {
    [x[0].madd(cs[0], x[1] * cs[1]), x[1].madd(cs[0], -(x[0] * cs[1])), x[2]]
}

/// R_z(θ) x.
#[inline(always)]
fn turn_back<S: Real>(cs: &[S; 3], x: V3<S>) -> V3<S> {
    [x[0].madd(cs[0], -(x[1] * cs[1])), x[1].madd(cs[0], x[0] * cs[1]), x[2]]
}

/// [Ad_{T_i}] V with T_i = T_z K_i.
#[inline(always)]
fn ad_joint<S: Real>(j: &Joint, cs: &[S; 3], v: &Six<S>) -> Six<S> {
    let x = ad_k(&j.k, v);
    let (w, mut u) = if j.axis.turn {
        (turn_fwd(cs, x[0]), turn_fwd(cs, x[1]))
    } else {
        (x[0], x[1])
    };
    if j.axis.pitch != 0.0 || !j.axis.turn {
        // + dẑ × ω
        u[0] -= cs[2] * w[1];
        u[1] += cs[2] * w[0];
    }
    [w, u]
}

/// [Ad_{T_i}]ᵀ F with T_i = T_z K_i.
#[inline(always)]
fn ad_joint_t<S: Real>(j: &Joint, cs: &[S; 3], f: &Six<S>) -> Six<S> {
    let mut m = f[0];
    if j.axis.pitch != 0.0 || !j.axis.turn {
        // m − dẑ × f
        m[0] += cs[2] * f[1][1];
        m[1] -= cs[2] * f[1][0];
    }
    let x = if j.axis.turn {
        [turn_back(cs, m), turn_back(cs, f[1])]
    } else {
        [m, f[1]]
    };
    ad_k_t(&j.k, &x)
}

/// Fᵀ Z.
#[inline(always)]
fn dot_axis<S: Real>(axis: Axis, f: &Six<S>) -> S {
    if axis.turn {
        f[1][2].maddc(axis.pitch, f[0][2]) * axis.scale
    } else {
        f[1][2] * axis.scale
    }
}

/// Z θ̇ added to V, and [ad_V] Z θ̇ (V already including it).
#[inline(always)]
fn add_axis<S: Real>(axis: Axis, v: &mut Six<S>, x: S) {
    let sx = x * axis.scale;
    if axis.turn {
        v[0][2] += sx;
        if axis.pitch != 0.0 {
            v[1][2] = sx.maddc(axis.pitch, v[1][2]);
        }
    } else {
        v[1][2] += sx;
    }
}

/// [ad_V] Z θ̇ = (ω × Z_ω, ω × Z_v + v × Z_ω) θ̇, with ω × ẑ = (ω_y, −ω_x, 0).
#[inline(always)]
fn ad_v_axis<S: Real>(axis: Axis, v: &Six<S>, x: S) -> Six<S> {
    let sx = x * axis.scale;
    let zero = S::splat(0.0);
    let wz = [v[0][1] * sx, -(v[0][0] * sx), zero];
    if axis.turn {
        let mut lin = [v[1][1] * sx, -(v[1][0] * sx), zero];
        if axis.pitch != 0.0 {
            lin[0] = wz[0].maddc(axis.pitch, lin[0]);
            lin[1] = wz[1].maddc(axis.pitch, lin[1]);
        }
        [wz, lin]
    } else {
        [[zero; 3], wz]
    }
}

/// A symmetric 3×3 (xx, xy, xz, yy, yz, zz) times x.
#[inline(always)]
fn sym_times<S: Real>(a: &[S; 6], x: V3<S>) -> V3<S> {
    [
        a[2].madd(x[2], a[1].madd(x[1], a[0] * x[0])),
        a[4].madd(x[2], a[3].madd(x[1], a[1] * x[0])),
        a[5].madd(x[2], a[4].madd(x[1], a[2] * x[0])),
    ]
}

#[inline(always)]
fn symc_times<S: Real>(a: &[f64; 6], x: V3<S>) -> V3<S> {
    [
        x[2].maddc(a[2], x[1].maddc(a[1], x[0] * a[0])),
        x[2].maddc(a[4], x[1].maddc(a[3], x[0] * a[1])),
        x[2].maddc(a[5], x[1].maddc(a[4], x[0] * a[2])),
    ]
}

/// G V = (A ω + b × v, m v − b × ω) for the joint's own (constant) inertia.
#[inline(always)]
fn inertia_times<S: Real>(j: &Joint, v: &Six<S>) -> Six<S> {
    let bv = cross_c(&j.b, v[1]);
    let bw = cross_c(&j.b, v[0]);
    let aw = symc_times(&j.a, v[0]);
    [
        add3(aw, bv),
        [
            v[1][0].maddc(j.m, -bw[0]),
            v[1][1].maddc(j.m, -bw[1]),
            v[1][2].maddc(j.m, -bw[2]),
        ],
    ]
}

impl DynamicsChain {
    /// Newton-Euler: τ into `tau` for (θ, θ̇, θ̈), gravity g and the tip wrench; `scratch` holds n
    /// entries.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn rnea<S: Real>(
        &self,
        q: &[S],
        dq: &[S],
        ddq: &[S],
        gravity: V3<S>,
        f_tip: &Six<S>,
        motions: &mut [[S; 3]],
        scratch: &mut [[S; 6]],
        tau: &mut [S],
    ) {
        self.motions.fill(q, motions);
        let zero = S::splat(0.0);
        let mut v: Six<S> = [[zero; 3]; 2];
        let mut a: Six<S> = [[zero; 3], [-gravity[0], -gravity[1], -gravity[2]]];
        for (i, j) in self.joints.iter().enumerate() {
            let cs = &motions[i];
            v = ad_joint(j, cs, &v);
            add_axis(j.axis, &mut v, dq[i]);
            a = ad_joint(j, cs, &a);
            let c = ad_v_axis(j.axis, &v, dq[i]);
            a = [add3(a[0], c[0]), add3(a[1], c[1])];
            add_axis(j.axis, &mut a, ddq[i]);
            // G V̇ − [ad_V]ᵀ G V, with −[ad_V]ᵀ H = (ω × h_m + v × h_f, ω × h_f).
            let h = inertia_times(j, &v);
            let ga = inertia_times(j, &a);
            let m = add3(add3(ga[0], cross(v[0], h[0])), cross(v[1], h[1]));
            let f = add3(ga[1], cross(v[0], h[1]));
            scratch[i] = [m[0], m[1], m[2], f[0], f[1], f[2]];
        }
        let mut f = ad_k_t(&self.tip, f_tip);
        for (i, j) in self.joints.iter().enumerate().rev() {
            let s = &scratch[i];
            f = [add3(f[0], [s[0], s[1], s[2]]), add3(f[1], [s[3], s[4], s[5]])];
            tau[i] = dot_axis(j.axis, &f);
            if i > 0 {
                f = ad_joint_t(j, &motions[i], &f);
            }
        }
    }
}

/// Rᵀ A R for a symmetric A and a constant R, as (xx, xy, xz, yy, yz, zz).
#[inline(always)]
fn sym_rot_t<S: Real>(r: &[f64; 9], a: &[S; 6]) -> [S; 6] {
    // Columns of A R: A r_j with r_j R's column j; then entry (i, j) = r_i · (A r_j).
    let col = |j: usize| symc_col(a, [r[j], r[3 + j], r[6 + j]]);
    let (c0, c1, c2) = (col(0), col(1), col(2));
    let d = |i: usize, x: &V3<S>| x[2].maddc(r[6 + i], x[1].maddc(r[3 + i], x[0] * r[i]));
    [d(0, &c0), d(0, &c1), d(0, &c2), d(1, &c1), d(1, &c2), d(2, &c2)]
}

/// A x for a variable symmetric A and a constant x.
#[inline(always)]
fn symc_col<S: Real>(a: &[S; 6], x: V3<f64>) -> V3<S> {
    [
        a[2].maddc(x[2], a[1].maddc(x[1], a[0] * x[0])),
        a[4].maddc(x[2], a[3].maddc(x[1], a[1] * x[0])),
        a[5].maddc(x[2], a[4].maddc(x[1], a[2] * x[0])),
    ]
}

impl DynamicsChain {}

/// What the mass matrix keeps per joint: S_i, then the first three columns of the link's
/// pseudo-inertia in the base frame (see [`DynamicsChain::crba`]).
pub(crate) type CrbaScratch<S> = [S; 18];

/// The length of the vector mass matrix's rows of S_i: six rows of n padded to a multiple of 4.
pub(crate) fn crba_rows_len(n: usize) -> usize {
    6 * n.div_ceil(4) * 4
}

impl DynamicsChain {
    /// The mass matrix (n², symmetric, into `m`) in the base frame, where each of its n(n+1)/2
    /// entries is one 6-vector dot product (in link frames it would be a wrench transform each:
    /// slower from n = 6 up, measured). `motions` and `scratch` hold n entries.
    ///
    /// X_i the pose of {i'} in the base (4×4), S_i = [Ad_{X_i}] Z_i, and each link's inertia as
    /// its pseudo-inertia J_i = [[Σ, h], [hᵀ, m]] (Σ = ∫ r rᵀ dm = ½ tr(A) 1 − A, h = b = m c),
    /// which moves to the base as one congruence with the homogeneous matrix, J'_i = X_i J_i X_iᵀ:
    /// two 4×4 products, dense and regular, where the 6×6 form takes R A Rᵀ and a shift. The
    /// composite inertias are sums from the tip, F_i = I^c_i S_i (with A = tr(Σ) 1 − Σ) and
    /// M_ij = S_jᵀ F_i for j ≤ i (Σ_k J_kᵀ G_k J_k with every Jacobian in the base frame).
    #[inline(always)]
    #[allow(clippy::many_single_char_names)] // the textbook's symbols
    pub(crate) fn crba<S: Real>(&self, q: &[S], motions: &mut [[S; 3]], scratch: &mut [CrbaScratch<S>], m: &mut [S]) {
        let n = self.joints.len();
        self.motions.fill(q, motions);
        let mut x = columns_of::<S>(&IDENTITY);
        for (i, j) in self.joints.iter().enumerate() {
            x = crba_pose(j, x, &motions[i]);
            let out = &mut scratch[i];
            let s = moved_axis_of(j.axis, &x);
            out[..6].copy_from_slice(&[s[0][0], s[0][1], s[0][2], s[1][0], s[1][1], s[1][2]]);
            // P = X J (its last entries are J's last column: X's last row is (0, 0, 0, 1)), then
            // the first three columns of P Xᵀ.
            let jc = &j.pseudo;
            let p: [[S; 4]; 4] = build(|c| {
                build(|r| {
                    if r < 3 {
                        x[2][r].maddc(
                            jc[c][2],
                            x[1][r].maddc(jc[c][1], x[0][r].maddc(jc[c][0], x[3][r] * jc[c][3])),
                        )
                    } else {
                        S::splat(jc[c][3])
                    }
                })
            });
            for c in 0..3 {
                for r in 0..4 {
                    out[6 + 4 * c + r] =
                        p[2][r].madd(x[2][c], p[1][r].madd(x[1][c], p[0][r].madd(x[0][c], p[3][r] * x[3][c])));
                }
            }
        }
        let zero = S::splat(0.0);
        let mut ic = [zero; 12];
        let mut mass = zero;
        for i in (0..n).rev() {
            for (c, g) in ic.iter_mut().zip(&scratch[i][6..]) {
                *c += *g;
            }
            mass += S::splat(self.joints[i].m);
            let s = &scratch[i];
            let f = composite_times(&ic, mass, &[[s[0], s[1], s[2]], [s[3], s[4], s[5]]]);
            for (jj, s) in scratch[..=i].iter().enumerate() {
                let x = s[5].madd(
                    f[1][2],
                    s[4].madd(
                        f[1][1],
                        s[3].madd(f[1][0], s[2].madd(f[0][2], s[1].madd(f[0][1], s[0] * f[0][0]))),
                    ),
                );
                m[i * n + jj] = x;
                m[jj * n + i] = x;
            }
        }
    }
}

/// X_i = X_{i−1} K_i⁻¹ T_z⁻¹ with T_z⁻¹ = (R_z(θ), −dẑ), on columns (see kinematics).
#[inline(always)]
fn crba_pose<S: Real>(j: &Joint, x: Columns<S>, motion: &[S; 3]) -> Columns<S> {
    let mut x = columns_times_const(&x, &j.k_inv);
    let [c, s, d] = *motion;
    columns_times_motion(j.axis, &mut x, &[c, s, -d]);
    x
}

/// The identity transform, as rows of [R p].
pub(super) const IDENTITY: Affine<f64> = [[1.0, 0.0, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0]];

/// S = Ad_X Z for the transform X (as columns) that moves the joint's axis Z into the base.
#[inline(always)]
pub(super) fn moved_axis_of<S: Real>(axis: Axis, x: &Columns<S>) -> Six<S> {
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

/// F = I S for a composite inertia given by its pseudo-inertia's first three columns `ic`
/// (Σ's columns, each with h's entry last) and its mass: (A ω + h × v, m v − h × ω) with
/// A ω = tr(Σ) ω − Σ ω.
#[inline(always)]
pub(super) fn composite_times<S: Real>(ic: &[S; 12], mass: S, s: &Six<S>) -> Six<S> {
    let (w, v) = (s[0], s[1]);
    let h = [ic[3], ic[7], ic[11]];
    let sw: V3<S> = build(|r| ic[8 + r].madd(w[2], ic[4 + r].madd(w[1], ic[r] * w[0])));
    let tr = ic[0] + ic[5] + ic[10];
    let hv = cross(h, v);
    let fm: V3<S> = build(|r| w[r].madd(tr, hv[r] - sw[r]));
    let hw = cross(h, w);
    [fm, build(|r| v[r].madd(mass, -hw[r]))]
}

/// A symmetric 6×6 [[A, B], [Bᵀ, C]] (A, C symmetric, B row-major), acting on (ω, v).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Sym6<S> {
    a: [S; 6],
    b: [S; 9],
    c: [S; 6],
}

impl<S: Real> Sym6<S> {
    fn of(j: &Joint) -> Self {
        let zero = S::splat(0.0);
        let (bx, by, bz) = (S::splat(j.b[0]), S::splat(j.b[1]), S::splat(j.b[2]));
        let m = S::splat(j.m);
        // B = [b]
        Sym6 {
            a: splat_all(&j.a),
            b: [zero, -bz, by, bz, zero, -bx, -by, bx, zero],
            c: [m, zero, zero, m, zero, m],
        }
    }

    #[inline(always)]
    fn times(&self, x: &Six<S>) -> Six<S> {
        let b = &self.b;
        let bv: V3<S> = build(|i| b[3 * i + 2].madd(x[1][2], b[3 * i + 1].madd(x[1][1], b[3 * i] * x[1][0])));
        let btw: V3<S> = build(|j| b[6 + j].madd(x[0][2], b[3 + j].madd(x[0][1], b[j] * x[0][0])));
        [add3(sym_times(&self.a, x[0]), bv), add3(btw, sym_times(&self.c, x[1]))]
    }

    /// X Z for a joint axis.
    #[inline(always)]
    fn times_axis(&self, axis: Axis) -> Six<S> {
        let (a, b, c) = (&self.a, &self.b, &self.c);
        let sc = axis.scale;
        if axis.turn {
            // (A ẑ + h B ẑ, Bᵀ ẑ + h C ẑ) s
            let h = axis.pitch;
            if h == 0.0 {
                [[a[2] * sc, a[4] * sc, a[5] * sc], [b[6] * sc, b[7] * sc, b[8] * sc]]
            } else {
                [
                    [
                        b[2].maddc(h, a[2]) * sc,
                        b[5].maddc(h, a[4]) * sc,
                        b[8].maddc(h, a[5]) * sc,
                    ],
                    [
                        c[2].maddc(h, b[6]) * sc,
                        c[4].maddc(h, b[7]) * sc,
                        c[5].maddc(h, b[8]) * sc,
                    ],
                ]
            }
        } else {
            [[b[2] * sc, b[5] * sc, b[8] * sc], [c[2] * sc, c[4] * sc, c[5] * sc]]
        }
    }

    /// X − U Uᵀ / D.
    #[inline(always)]
    #[allow(clippy::needless_range_loop)] // B's rows and columns index U's two halves
    fn minus_outer(&mut self, u: &Six<S>, inv_d: S) {
        let (w, l) = (&u[0], &u[1]);
        let ws = [w[0] * inv_d, w[1] * inv_d, w[2] * inv_d];
        let ls = [l[0] * inv_d, l[1] * inv_d, l[2] * inv_d];
        let sym = |x: &mut [S; 6], p: &V3<S>, ps: &V3<S>| {
            x[0] -= p[0] * ps[0];
            x[1] -= p[0] * ps[1];
            x[2] -= p[0] * ps[2];
            x[3] -= p[1] * ps[1];
            x[4] -= p[1] * ps[2];
            x[5] -= p[2] * ps[2];
        };
        sym(&mut self.a, w, &ws);
        sym(&mut self.c, l, &ls);
        for i in 0..3 {
            for k in 0..3 {
                self.b[3 * i + k] -= ws[i] * l[k];
            }
        }
    }

    #[inline(always)]
    fn add(&mut self, o: &Self) {
        for k in 0..6 {
            self.a[k] += o.a[k];
            self.c[k] += o.c[k];
        }
        for k in 0..9 {
            self.b[k] += o.b[k];
        }
    }

    /// The shift of the congruence, T = (1, p): A' = A + B[p] + (B[p])ᵀ + [p]ᵀC[p],
    /// B' = B + [p]ᵀC, C' = C; as A' = A + B'[p] + (B[p])ᵀ.
    #[inline(always)]
    fn shifted(&self, p: &V3<S>) -> Self {
        let (a, b, c) = (&self.a, &self.b, &self.c);
        let full_c = [c[0], c[1], c[2], c[1], c[3], c[4], c[2], c[4], c[5]];
        // B' columns: B col j − p × (C col j)
        let mut b2 = *b;
        for j in 0..3 {
            let pc = cross(*p, [full_c[j], full_c[3 + j], full_c[6 + j]]);
            for i in 0..3 {
                b2[3 * i + j] -= pc[i];
            }
        }
        // rows of B[p] and B'[p]: (row × p)
        let row_x = |m: &[S; 9], i: usize| cross([m[3 * i], m[3 * i + 1], m[3 * i + 2]], *p);
        let (bp0, bp1, bp2) = (row_x(b, 0), row_x(b, 1), row_x(b, 2));
        let (b2p0, b2p1, b2p2) = (row_x(&b2, 0), row_x(&b2, 1), row_x(&b2, 2));
        Sym6 {
            a: [
                a[0] + b2p0[0] + bp0[0],
                a[1] + b2p0[1] + bp1[0],
                a[2] + b2p0[2] + bp2[0],
                a[3] + b2p1[1] + bp1[1],
                a[4] + b2p1[2] + bp2[1],
                a[5] + b2p2[2] + bp2[2],
            ],
            b: b2,
            c: *c,
        }
    }

    /// [Ad_{T_z}]ᵀ X [Ad_{T_z}]: shift along z, then every block R_z(θ) · R_z(θ)ᵀ.
    #[inline(always)]
    fn congruence_z(&self, axis: Axis, cs: &[S; 3]) -> Self {
        let zero = S::splat(0.0);
        let x = if axis.pitch != 0.0 || !axis.turn {
            self.shifted(&[zero, zero, cs[2]])
        } else {
            *self
        };
        if !axis.turn {
            return x;
        }
        let (c, s) = (cs[0], cs[1]);
        let (c2, s2) = (c.madd(c, -(s * s)), (c * s) * 2.0);
        let sym = |a: &[S; 6]| {
            let u = (a[0] + a[3]) * 0.5;
            let w = (a[0] - a[3]) * 0.5;
            [
                c2.madd(w, u) - s2 * a[1],
                s2.madd(w, c2 * a[1]),
                c.madd(a[2], -(s * a[4])),
                u - c2.madd(w, -(s2 * a[1])),
                s.madd(a[2], c * a[4]),
                a[5],
            ]
        };
        // B' = R B Rᵀ with R = R_z(θ): rows, then columns.
        let b = &x.b;
        let mut r = [zero; 9];
        for k in 0..3 {
            r[k] = c.madd(b[k], -(s * b[3 + k]));
            r[3 + k] = s.madd(b[k], c * b[3 + k]);
            r[6 + k] = b[6 + k];
        }
        let mut out = r;
        for i in 0..3 {
            out[3 * i] = c.madd(r[3 * i], -(s * r[3 * i + 1]));
            out[3 * i + 1] = s.madd(r[3 * i], c * r[3 * i + 1]);
        }
        Sym6 {
            a: sym(&x.a),
            b: out,
            c: sym(&x.c),
        }
    }

    /// [Ad_K]ᵀ X [Ad_K] for a constant K = (R, p): the shift, then Rᵀ · R on every block.
    #[inline(always)]
    fn congruence_k(&self, k: &Pose<f64>) -> Self {
        let x = self.shifted(&splat_all(&k.p));
        let r = &k.r;
        // Rᵀ B R: (B R) columns B r_j, then rows.
        let br: [V3<S>; 3] = build(|j| {
            let col = [r[j], r[3 + j], r[6 + j]];
            build(|i| x.b[3 * i + 2].maddc(col[2], x.b[3 * i + 1].maddc(col[1], x.b[3 * i] * col[0])))
        });
        let b = build(|e| {
            let (i, j) = (e / 3, e % 3);
            br[j][2].maddc(r[6 + i], br[j][1].maddc(r[3 + i], br[j][0] * r[i]))
        });
        Sym6 {
            a: sym_rot_t(r, &x.a),
            b,
            c: sym_rot_t(r, &x.c),
        }
    }
}

/// The scratch of one joint for the articulated-body algorithm.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct AbaJoint<S> {
    c: Six<S>,
    p: Six<S>,
    ia: Sym6<S>,
    u: Six<S>,
    inv_d: S,
    uu: S,
}

impl<S: Real> AbaJoint<S> {
    pub(crate) fn zero() -> Self {
        let z = S::splat(0.0);
        AbaJoint {
            c: [[z; 3]; 2],
            p: [[z; 3]; 2],
            ia: Sym6 {
                a: [z; 6],
                b: [z; 9],
                c: [z; 6],
            },
            u: [[z; 3]; 2],
            inv_d: z,
            uu: z,
        }
    }
}

impl DynamicsChain {
    /// The articulated-body algorithm: θ̈ into `ddq` for (θ, θ̇, τ), gravity and the tip wrench.
    /// Returns the smallest |D_i| / scale over the joints (D_i = Z_iᵀ I^A_i Z_i, which must not
    /// vanish) and that joint's index, so the caller can refuse a joint that moves no mass.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn aba<S: Real>(
        &self,
        q: &[S],
        dq: &[S],
        tau: &[S],
        gravity: V3<S>,
        f_tip: &Six<S>,
        motions: &mut [[S; 3]],
        scratch: &mut [AbaJoint<S>],
        ddq: &mut [S],
    ) -> (f64, usize) {
        let n = self.joints.len();
        self.motions.fill(q, motions);
        let zero = S::splat(0.0);
        let mut v: Six<S> = [[zero; 3]; 2];
        for (i, j) in self.joints.iter().enumerate() {
            v = ad_joint(j, &motions[i], &v);
            add_axis(j.axis, &mut v, dq[i]);
            let h = inertia_times(j, &v);
            let s = &mut scratch[i];
            s.c = ad_v_axis(j.axis, &v, dq[i]);
            s.p = [add3(cross(v[0], h[0]), cross(v[1], h[1])), cross(v[0], h[1])];
            s.ia = Sym6::of(j);
        }
        let tip = ad_k_t(&self.tip, f_tip);
        let last = &mut scratch[n - 1].p;
        *last = [add3(last[0], tip[0]), add3(last[1], tip[1])];
        let (mut worst, mut worst_joint) = (f64::INFINITY, 0);
        for i in (0..n).rev() {
            let j = &self.joints[i];
            let (head, tail) = scratch.split_at_mut(i);
            let s = &mut tail[0];
            let u = s.ia.times_axis(j.axis);
            let d = dot_axis(j.axis, &u);
            // The diagonal of a positive semi-definite matrix bounds all its entries.
            let ia = &s.ia;
            let diagonal = [ia.a[0], ia.a[3], ia.a[5], ia.c[0], ia.c[3], ia.c[5]];
            let scale = diagonal.iter().fold(1.0_f64, |m, x| m.max(x.abs_max()));
            if d.abs_min() / scale < worst {
                (worst, worst_joint) = (d.abs_min() / scale, i);
            }
            let inv_d = S::splat(1.0) / d;
            s.u = u;
            s.inv_d = inv_d;
            s.uu = tau[i] - dot_axis(j.axis, &s.p);
            if i > 0 {
                let mut ia = s.ia;
                ia.minus_outer(&u, inv_d);
                let icx = ia.times(&s.c);
                let k = s.uu * inv_d;
                let pa: Six<S> = build(|r| build(|e| u[r][e].madd(k, s.p[r][e] + icx[r][e])));
                let moved = ia.congruence_z(j.axis, &motions[i]).congruence_k(&j.k);
                let parent = &mut head[i - 1];
                parent.ia.add(&moved);
                let pm = ad_joint_t(j, &motions[i], &pa);
                parent.p = [add3(parent.p[0], pm[0]), add3(parent.p[1], pm[1])];
            }
        }
        let mut a: Six<S> = [[zero; 3], [-gravity[0], -gravity[1], -gravity[2]]];
        for (i, j) in self.joints.iter().enumerate() {
            let s = &scratch[i];
            let x = ad_joint(j, &motions[i], &a);
            a = [add3(x[0], s.c[0]), add3(x[1], s.c[1])];
            let ua = s.u[0][2].madd(
                a[0][2],
                s.u[0][1].madd(
                    a[0][1],
                    s.u[0][0].madd(
                        a[0][0],
                        s.u[1][2].madd(a[1][2], s.u[1][1].madd(a[1][1], s.u[1][0] * a[1][0])),
                    ),
                ),
            );
            let x = (s.uu - ua) * s.inv_d;
            ddq[i] = x;
            add_axis(j.axis, &mut a, x);
        }
        (worst, worst_joint)
    }
}
