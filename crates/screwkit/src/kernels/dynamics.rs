//! Newton-Euler inverse dynamics, the composite-rigid-body mass matrix and the articulated-body
//! forward dynamics (MR §8.3-8.5) on the chain in joint-aligned frames ([`super::aligned`]).
//!
//! Joint i's transform is T_i = T_z(θ) K_i with K_i fixed and T_z = (R_z(−sθ), dẑ) (d = −shθ for a
//! revolute or helical joint, −sθ for a prismatic one), so [Ad_{T_i}] is [Ad_{K_i}] after a
//! rotation about z, and every congruence [Ad_T]ᵀ X [Ad_T] is a cheap one about z followed by one
//! with constants (for the articulated inertias, three turns about coordinate axes and a shift:
//! [`KTurns`]). Symmetric 3×3 blocks are stored as (xx, xy, xz, yy, yz, zz).

use super::aligned::{align, Aligned, AlignedJoint};
use super::kinematics::{
    affine_of, columns_of, columns_times_const, columns_times_motion, Affine, Axis, Columns, Pose,
};
use super::rigid_inertia::RigidInertia;
use super::{build, splat_all, MotionScales, Real};
use crate::rigid::{Se3, So3};
use nalgebra::Matrix3;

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
    /// K_i as turns about coordinate axes, for the articulated inertias.
    turns: KTurns,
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
    /// The chain of the screws A_i in their link frames {i}, the n + 1 M_{i−1,i}⁻¹ and the
    /// inertias G_i, compiled; `None` without joints, for a zero screw, or when a G_i does not
    /// have the rigid-body form.
    pub(crate) fn compile(a: &[crate::rigid::Twist], m_inv: &[Se3], g: &[nalgebra::Matrix6<f64>]) -> Option<Self> {
        let rigid: Vec<RigidInertia> = g.iter().map(RigidInertia::from_matrix).collect::<Option<_>>()?;
        Self::of(&align(a, m_inv, &rigid)?)
    }

    fn of(aligned: &Aligned) -> Option<Self> {
        if aligned.joints.is_empty() {
            return None;
        }
        let parts: Vec<(Se3, Axis)> = aligned.joints.iter().map(AlignedJoint::parts).collect();
        let angles: Vec<[(f64, f64); 3]> = parts.iter().map(|(k, _)| z_x_z(&Pose::of(k).r)).collect();
        // Link i's frame turned about its z-axis (joint i's axis, so the joint moves as before)
        // by e_i = c_{i+1}, the last turn of K_{i+1} = R_z(a) T R_x(b) R_z(c), which then has
        // none: K''_i = R_z(e_i) K_i R_z(e_{i−1})ᵀ = R_z(a_i + e_i) T R_x(b_i) from the second
        // joint on. That saves the articulated inertias one turn in three. The base frame and
        // the last link's stay, so gravity and the tip are as given.
        let frame_turn = |i: usize| angles.get(i + 1).map_or((1.0, 0.0), |t| t[2]);
        let rot_z = |(c, s): (f64, f64)| Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0);
        let joints: Vec<Joint> = aligned
            .joints
            .iter()
            .zip(&parts)
            .enumerate()
            .map(|(i, (j, &(k, axis)))| {
                let e = rot_z(frame_turn(i));
                let before = if i > 0 {
                    rot_z(frame_turn(i - 1))
                } else {
                    Matrix3::identity()
                };
                let k = Se3::from_parts(
                    So3::from_matrix_unchecked(e * k.rotation().matrix() * before.transpose()),
                    e * k.translation(),
                );
                let g = &j.g;
                let (m, b, a) = (g.m, e * g.b, e * g.a * e.transpose());
                let half_trace = 0.5 * (a[(0, 0)] + a[(1, 1)] + a[(2, 2)]);
                let sigma = |r: usize, c: usize| if r == c { half_trace - a[(r, c)] } else { -a[(r, c)] };
                let b = [b.x, b.y, b.z];
                let pseudo = build(|c| {
                    build(|r| match (r < 3, c < 3) {
                        (true, true) => sigma(r, c),
                        (true, false) => b[r],
                        (false, true) => b[c],
                        (false, false) => m,
                    })
                });
                let [(ca, sa), x, z_last] = angles[i];
                let (ce, se) = frame_turn(i);
                let z_first = (ce * ca - se * sa, se * ca + ce * sa);
                let pose = Pose::of(&k);
                Joint {
                    pseudo,
                    // K_i's shift follows its first turn, R_z(a)ᵀ p = R_z(a + e)ᵀ R_z(e) p.
                    turns: KTurns::of_angles(&Pose::of(&parts[i].0).p, [(ca, sa), x, z_last], i == 0)
                        .with_first(z_first),
                    k: pose,
                    k_inv: affine_of(&Pose::of(&k.inverse())),
                    axis,
                    m,
                    b,
                    a: [a[(0, 0)], a[(0, 1)], a[(0, 2)], a[(1, 1)], a[(1, 2)], a[(2, 2)]],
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

/// Fᵀ V as a sum of pairs (a shorter chain than one running sum).
#[inline(always)]
fn dot6<S: Real>(f: &Six<S>, v: &Six<S>) -> S {
    let w = f[0][1].madd(v[0][1], f[0][0] * v[0][0]);
    let l = f[1][1].madd(v[1][1], f[1][0] * v[1][0]);
    f[0][2].madd(v[0][2], f[1][2].madd(v[1][2], w + l))
}

/// Fᵀ c for a c whose z components are 0 (see [`Sym6::times_planar`]).
#[inline(always)]
fn dot6_planar<S: Real>(f: &Six<S>, c: &Six<S>) -> S {
    f[0][1].madd(c[0][1], f[0][0] * c[0][0]) + f[1][1].madd(c[1][1], f[1][0] * c[1][0])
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

/// A constant symmetric 3×3 (xx, xy, xz, yy, yz, zz) times x.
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
        S::fill_motions(&self.motions, q, motions);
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
            // P = X J's rows (X's last row is (0, 0, 0, 1), so P's is J's), then
            // Σ'_rc = Σ_l P_rl X_cl for c = r and c = r + 1 (mod 3); h' is P's last column.
            let jc = &j.pseudo;
            let p_entry = |r: usize, c: usize| {
                x[2][r].maddc(
                    jc[c][2],
                    x[1][r].maddc(jc[c][1], x[0][r].maddc(jc[c][0], x[3][r] * jc[c][3])),
                )
            };
            let entry =
                |p: &[S; 4], c: usize| p[2].madd(x[2][c], p[1].madd(x[1][c], p[0].madd(x[0][c], p[3] * x[3][c])));
            // Where S holds lanes of states, a row of P is used up as it is formed (fewer values
            // live at once: with P whole, 107 of the 455 instructions a joint of four lanes were
            // spills and reloads); for one state, P whole first, which LLVM's straight-line
            // vectoriser forms column by column. The same operations either way.
            let lanes = std::mem::size_of::<S>() > std::mem::size_of::<f64>();
            let whole: [[S; 4]; 3] = if lanes {
                [[S::splat(0.0); 4]; 3]
            } else {
                build(|r| build(|c| p_entry(r, c)))
            };
            for r in 0..3 {
                let p = if lanes { build(|c| p_entry(r, c)) } else { whole[r] };
                out[6 + r] = entry(&p, r);
                out[9 + r] = entry(&p, (r + 1) % 3);
                out[12 + r] = p[3];
            }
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
                let x = if n <= CRBA_PAIRS_MAX {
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
                };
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

/// F = I S for a composite inertia given by its pseudo-inertia packed as in [`CrbaScratch`] (`ic`:
/// Σ's diagonal, the entries beside it, h) and its mass: (A ω + h × v, m v − h × ω) with
/// A ω = tr(Σ) ω − Σ ω.
#[inline(always)]
pub(super) fn composite_times<S: Real>(ic: &[S; 9], mass: S, s: &Six<S>) -> Six<S> {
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

    /// X c for a c whose z components are 0, as [ad_V] Z θ̇ (ω × ẑ and v × ẑ lie in the xy-plane
    /// of the joint's frame): the products with its two z components, which are 0, left out.
    #[inline(always)]
    fn times_planar(&self, x: &Six<S>) -> Six<S> {
        let (a, b, c) = (&self.a, &self.b, &self.c);
        let sym = |m: &[S; 6], y: &V3<S>| {
            [
                m[1].madd(y[1], m[0] * y[0]),
                m[3].madd(y[1], m[1] * y[0]),
                m[4].madd(y[1], m[2] * y[0]),
            ]
        };
        let bv: V3<S> = build(|i| b[3 * i + 1].madd(x[1][1], b[3 * i] * x[1][0]));
        let btw: V3<S> = build(|j| b[3 + j].madd(x[0][1], b[j] * x[0][0]));
        [add3(sym(a, &x[0]), bv), add3(btw, sym(c, &x[1]))]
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

    /// Q X Qᵀ on every block for Q a rotation by (cos, sin) = (c, s) in the (y, z) plane with
    /// `X_PLANE` (about x), else in the (x, y) plane (about z).
    #[inline(always)]
    fn turned<const X_PLANE: bool>(&self, c: S, s: S) -> Self {
        // The plane's axes, as B's rows and columns.
        let (p, q) = if X_PLANE { (1, 2) } else { (0, 1) };
        let (c2, s2) = (c.madd(c, -(s * s)), (c * s) * 2.0);
        // Q B Qᵀ: rows p and q, then columns p and q.
        let mut b = self.b;
        for k in 0..3 {
            let (bp, bq) = (b[3 * p + k], b[3 * q + k]);
            b[3 * p + k] = c.madd(bp, -(s * bq));
            b[3 * q + k] = s.madd(bp, c * bq);
        }
        for i in 0..3 {
            let (bp, bq) = (b[3 * i + p], b[3 * i + q]);
            b[3 * i + p] = c.madd(bp, -(s * bq));
            b[3 * i + q] = s.madd(bp, c * bq);
        }
        Sym6 {
            a: sym_turned::<X_PLANE, S>(&self.a, c, s, c2, s2),
            b,
            c: sym_turned::<X_PLANE, S>(&self.c, c, s, c2, s2),
        }
    }

    /// [Ad_{T_i}]ᵀ X [Ad_{T_i}] for T_i = T_z(θ) K_i, with K_i's rotation as three turns about
    /// coordinate axes (see [`KTurns`]): the first merges with the joint's own turn about z, so
    /// the congruence is three cheap turns and one or two shifts where a general rotation would
    /// take Rᵀ · R on every block (about 2.5x the operations).
    #[inline(always)]
    fn congruence_joint(&self, j: &Joint, cs: &[S; 3]) -> Self {
        let zero = S::splat(0.0);
        let axis = j.axis;
        let t = &j.turns;
        let x = if axis.pitch != 0.0 || !axis.turn {
            self.shifted(&[zero, zero, cs[2]])
        } else {
            *self
        };
        // T_z's turn R_z(−φ) then R_z(a): (cos, sin) of φ − a for the turn Q = R_z(φ − a).
        let (ca, sa) = t.z_first;
        let mut x = if axis.turn {
            x.turned::<false>(cs[0].maddc(ca, cs[1] * sa), cs[1].maddc(ca, -(cs[0] * sa)))
        } else if t.z_first_turns {
            x.turned::<false>(S::splat(ca), S::splat(-sa))
        } else {
            x
        };
        if let Some(p) = &t.shift {
            x = x.shifted(&splat_all(p));
        }
        if let Some((c, s)) = t.x {
            x = x.turned::<true>(S::splat(c), S::splat(s));
        }
        if let Some((c, s)) = t.z_last {
            x = x.turned::<false>(S::splat(c), S::splat(s));
        }
        x
    }
}

/// Q A Qᵀ for a symmetric A (xx, xy, xz, yy, yz, zz) and Q a turn by (cos, sin) = (c, s), as in
/// [`Sym6::turned`]; (c2, s2) are the double angle's.
#[inline(always)]
fn sym_turned<const X_PLANE: bool, S: Real>(a: &[S; 6], c: S, s: S, c2: S, s2: S) -> [S; 6] {
    // The plane's axes p, q and the fixed one f, as indices into (xx, xy, xz, yy, yz, zz).
    let (pp, pq, qq, fp, fq) = if X_PLANE { (3, 4, 5, 1, 2) } else { (0, 1, 3, 2, 4) };
    let u = (a[pp] + a[qq]) * 0.5;
    let w = (a[pp] - a[qq]) * 0.5;
    let mut out = *a;
    out[pp] = c2.madd(w, u) - s2 * a[pq];
    out[pq] = s2.madd(w, c2 * a[pq]);
    out[qq] = u - c2.madd(w, -(s2 * a[pq]));
    out[fp] = c.madd(a[fp], -(s * a[fq]));
    out[fq] = s.madd(a[fp], c * a[fq]);
    out
}

/// K = (R, p) as T(p) R_z(a) R_x(b) R_z(c) = R_z(a) T(R_z(a)ᵀ p) R_x(b) R_z(c) (Euler angles
/// z-x-z), for [`Sym6::congruence_joint`]: each turn's congruence Q · Qᵀ with Q = R_z(−a),
/// R_x(−b), R_z(−c) in turn.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct KTurns {
    /// (cos a, sin a), and whether a ≠ 0.
    z_first: (f64, f64),
    z_first_turns: bool,
    /// R_z(a)ᵀ p, absent for p = 0.
    shift: Option<V3<f64>>,
    /// (cos b, −sin b), absent for b = 0.
    x: Option<(f64, f64)>,
    /// (cos c, −sin c), absent for c = 0.
    z_last: Option<(f64, f64)>,
}

/// R = R_z(a) R_x(b) R_z(c) as the (cos, sin) of a, b and c, each turn taken from what is left of
/// R after the ones before it, so that their product is R to rounding however close b is to 0 or
/// π (where a is taken as 0).
pub(super) fn z_x_z(r: &[f64; 9]) -> [(f64, f64); 3] {
    let unit = |c: f64, s: f64| {
        let h = c.hypot(s);
        if h > 0.0 {
            (c / h, s / h)
        } else {
            (1.0, 0.0)
        }
    };
    // R's third column is s_b (sin a, −cos a, ·).
    let (ca, sa) = unit(-r[5], r[2]);
    // M = R_z(a)ᵀ R = R_x(b) R_z(c): its third column is (0, −sin b, cos b).
    let m = |i: usize, j: usize| match i {
        0 => ca * r[j] + sa * r[3 + j],
        1 => -sa * r[j] + ca * r[3 + j],
        _ => r[6 + j],
    };
    let (cb, sb) = unit(m(2, 2), -m(1, 2));
    // N = R_x(b)ᵀ M = R_z(c): its first column is (cos c, sin c, 0).
    let n = |i: usize, j: usize| match i {
        0 => m(0, j),
        1 => cb * m(1, j) + sb * m(2, j),
        _ => -sb * m(1, j) + cb * m(2, j),
    };
    [(ca, sa), (cb, sb), unit(n(0, 0), n(1, 0))]
}

impl KTurns {
    /// K's factors, from its translation and its rotation's [`z_x_z`] angles; `last` is false
    /// where the link frame before K was turned to take R_z(c) (see [`DynamicsChain::of`]).
    #[allow(clippy::float_cmp)] // a turn or shift that is exactly the identity is skipped
    fn of_angles(p: &V3<f64>, [(ca, sa), (cb, sb), (cc, sc)]: [(f64, f64); 3], last: bool) -> Self {
        let turns = |c: f64, s: f64| s != 0.0 || c != 1.0;
        let turn = |c: f64, s: f64| turns(c, s).then_some((c, -s));
        KTurns {
            z_first: (ca, sa),
            z_first_turns: turns(ca, sa),
            shift: (*p != [0.0; 3]).then_some([ca * p[0] + sa * p[1], -sa * p[0] + ca * p[1], p[2]]),
            x: turn(cb, sb),
            z_last: if last { turn(cc, sc) } else { None },
        }
    }

    /// The same factors with the first turn's (cos, sin) replaced.
    #[allow(clippy::float_cmp)]
    fn with_first(self, (c, s): (f64, f64)) -> Self {
        KTurns {
            z_first: (c, s),
            z_first_turns: s != 0.0 || c != 1.0,
            ..self
        }
    }

    #[cfg(test)]
    fn of(k: &Pose<f64>) -> Self {
        Self::of_angles(&k.p, z_x_z(&k.r), true)
    }
}

/// The scratch of one joint for the articulated-body algorithm.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct AbaJoint<S> {
    c: Six<S>,
    p: Six<S>,
    ia: Sym6<S>,
    /// [Ad_{T_i}]ᵀ U_i.
    ut: Six<S>,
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
            ut: [[z; 3]; 2],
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
        S::fill_motions(&self.motions, q, motions);
        let zero = S::splat(0.0);
        let mut v: Six<S> = [[zero; 3]; 2];
        for (i, j) in self.joints.iter().enumerate() {
            v = ad_joint(j, &motions[i], &v);
            add_axis(j.axis, &mut v, dq[i]);
            let h = inertia_times(j, &v);
            let s = &mut scratch[i];
            // z components 0: see `Sym6::times_planar`.
            s.c = ad_v_axis(j.axis, &v, dq[i]);
            s.p = [add3(cross(v[0], h[0]), cross(v[1], h[1])), cross(v[0], h[1])];
            s.ia = Sym6::of(j);
        }
        let tip = ad_k_t(&self.tip, f_tip);
        let last = &mut scratch[n - 1].p;
        *last = [add3(last[0], tip[0]), add3(last[1], tip[1])];
        let (mut worst, mut worst_joint) = ((f64::INFINITY, 1.0), 0);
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
            // |D_i| / scale_i < |D_w| / scale_w, without a division on each joint.
            if d.abs_min() * worst.1 < worst.0 * scale {
                (worst, worst_joint) = ((d.abs_min(), scale), i);
            }
            let inv_d = S::splat(1.0) / d;
            // U moved to the parent, for both passes: U's rank-one terms are taken off after the
            // move (the move is linear), so that it need not wait for the division.
            let ut = ad_joint_t(j, &motions[i], &u);
            let uu = tau[i] - dot_axis(j.axis, &s.p);
            // u − Uᵀc, so that the last pass has θ̈ = (u − Uᵀc − (Ad_Tᵀ U)ᵀ a_parent) / D.
            s.uu = uu - dot6_planar(&u, &s.c);
            s.ut = ut;
            s.inv_d = inv_d;
            if i > 0 {
                // I^a = I^A − U Uᵀ/D and p^a = p + I^a c + U u/D = p + I^A c + U (u − Uᵀc)/D,
                // moved to the parent.
                let mut moved = s.ia.congruence_joint(j, &motions[i]);
                moved.minus_outer(&ut, inv_d);
                let iac = s.ia.times_planar(&s.c);
                let pm = ad_joint_t(j, &motions[i], &[add3(s.p[0], iac[0]), add3(s.p[1], iac[1])]);
                let k = s.uu * inv_d;
                let parent = &mut head[i - 1];
                parent.ia.add(&moved);
                parent.p = build(|r| build(|e| ut[r][e].madd(k, parent.p[r][e] + pm[r][e])));
            }
        }
        let mut a: Six<S> = [[zero; 3], [-gravity[0], -gravity[1], -gravity[2]]];
        for (i, j) in self.joints.iter().enumerate() {
            let s = &scratch[i];
            let x = (s.uu - dot6(&s.ut, &a)) * s.inv_d;
            let moved = ad_joint(j, &motions[i], &a);
            a = [add3(moved[0], s.c[0]), add3(moved[1], s.c[1])];
            ddq[i] = x;
            add_axis(j.axis, &mut a, x);
        }
        (worst.0 / worst.1, worst_joint)
    }
}

#[cfg(test)]
mod tests {
    use super::{KTurns, Pose};
    use crate::rigid::{Se3, So3};
    use nalgebra::{Matrix3, Vector3};

    fn turn(axis: usize, c: f64, s: f64) -> Matrix3<f64> {
        let mut m = Matrix3::identity();
        let (p, q) = [(1, 2), (2, 0), (0, 1)][axis];
        m[(p, p)] = c;
        m[(q, q)] = c;
        m[(p, q)] = -s;
        m[(q, p)] = s;
        m
    }

    /// R_z(a) R_x(b) R_z(c) and T(p) = R_z(a) T(shift) R_z(a)ᵀ rebuild K, also where b is 0, π
    /// or within rounding of them (the UR5's frames are off a quarter turn by 5e-12).
    #[test]
    fn k_turns_rebuild_the_rotation_and_the_shift() {
        let mut rotations = vec![Matrix3::identity(), turn(0, -1.0, 0.0), turn(2, 0.6, 0.8)];
        let (c, s) = (
            (std::f64::consts::FRAC_PI_2 - 4.9e-12).cos(),
            (std::f64::consts::FRAC_PI_2 - 4.9e-12).sin(),
        );
        rotations.push(turn(1, c, s));
        rotations.push(turn(0, (1e-13_f64).cos(), (1e-13_f64).sin()) * turn(2, 0.0, 1.0));
        for k in 0..20 {
            let x = f64::from(k);
            rotations.push(
                turn(2, (0.7 * x).cos(), (0.7 * x).sin())
                    * turn(0, (1.3 * x).cos(), (1.3 * x).sin())
                    * turn(1, (2.1 * x).cos(), (2.1 * x).sin()),
            );
        }
        for r in rotations {
            let p = Vector3::new(0.3, -0.2, 0.7);
            let k = Pose::of(&Se3::from_parts(So3::from_matrix_unchecked(r), p));
            let t = KTurns::of(&k);
            let za = turn(2, t.z_first.0, t.z_first.1);
            let xb = t.x.map_or(Matrix3::identity(), |(c, s)| turn(0, c, -s));
            let zc = t.z_last.map_or(Matrix3::identity(), |(c, s)| turn(2, c, -s));
            assert!((za * xb * zc - r).amax() < 1e-15, "{r}");
            assert!((za * Vector3::from(t.shift.unwrap()) - p).amax() < 1e-15);
        }
    }

    /// Each link frame turned to take the next K's last turn: the chain's K_i still equal their
    /// factors, and only the first has a last turn left.
    #[test]
    fn the_turned_link_frames_leave_k_its_first_two_turns_and_its_shift() {
        use crate::model::samples::{mixed_robot, random_chain};
        let mut robots = vec![mixed_robot(), random_chain(3), random_chain(13)];
        robots.extend(["ur5", "three_link", "planar_3r"].map(|name| crate::model::load(name).unwrap()));
        for robot in &robots {
            let chain = robot.dynamics.as_ref().and_then(|d| d.kernel.as_ref()).unwrap();
            for (i, j) in chain.joints.iter().enumerate() {
                let t = &j.turns;
                let za = turn(2, t.z_first.0, t.z_first.1);
                let xb = t.x.map_or(Matrix3::identity(), |(c, s)| turn(0, c, -s));
                let zc = t.z_last.map_or(Matrix3::identity(), |(c, s)| turn(2, c, -s));
                let k = j.k.to_se3();
                assert!(
                    (za * xb * zc - k.rotation().matrix()).amax() < 1e-14,
                    "{} joint {i}",
                    robot.name()
                );
                let shift = Vector3::from(t.shift.unwrap_or_default());
                assert!(
                    (za * shift - k.translation()).amax() < 1e-14,
                    "{} joint {i}",
                    robot.name()
                );
                assert!(i == 0 || t.z_last.is_none(), "{} joint {i}", robot.name());
            }
        }
    }

    /// `Sym6::times_planar` and `dot6_planar` drop c's z components: [ad_V] Z θ̇ has none, for
    /// every kind of joint.
    #[test]
    fn the_velocity_product_acceleration_has_no_z_components() {
        use super::{ad_v_axis, Axis};
        let v = [[0.3, -1.2, 0.7], [2.0, 0.4, -0.9]];
        for (turn, pitch) in [(true, 0.0), (true, 0.25), (false, 0.0)] {
            let axis = Axis {
                turn,
                scale: 1.5,
                pitch,
            };
            let c = ad_v_axis(axis, &v, 0.8);
            assert_eq!((c[0][2], c[1][2]), (0.0, 0.0), "{axis:?}");
        }
    }
}
