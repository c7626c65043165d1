//! Newton-Euler inverse dynamics, the composite-rigid-body mass matrix and the articulated-body
//! forward dynamics (MR §8.3-8.5) on the chain in joint-aligned frames ([`super::aligned`]).
//!
//! Joint i's transform is T_i = T_z(θ) K_i with K_i fixed and T_z = (R_z(−sθ), dẑ) (d = −shθ for a
//! revolute or helical joint, −sθ for a prismatic one), so [Ad_{T_i}] is [Ad_{K_i}] after a
//! rotation about z, and every congruence [Ad_T]ᵀ X [Ad_T] is a cheap one about z followed by one
//! with constants (for the articulated inertias, three turns about coordinate axes and a shift:
//! [`KTurns`]). Symmetric 3×3 blocks are stored as (xx, xy, xz, yy, yz, zz).
//!
//! One file per algorithm: `rnea`, `crba`, `aba`, on the spatial arithmetic of `spatial6` (6-vectors
//! as two 3-vectors, the symmetric 6×6 [`spatial6::Sym6`], the turns [`spatial6::KTurns`]).

mod aba;
mod coriolis;
mod crba;
mod derivatives;
mod rnea;
mod spatial6;

pub(crate) use aba::{AbaJoint, Pivots, Worst};
pub(crate) use coriolis::{CoriolisScratch, CORIOLIS_SCRATCH};
pub(crate) use crba::{CrbaScratch, CRBA_SCRATCH};
#[cfg(target_arch = "x86_64")]
pub(crate) use crba::{CRBA_PAIRS_MAX, IDENTITY};
pub(crate) use derivatives::{DerivativesScratch, DERIVATIVES_COLUMNS, DERIVATIVES_SCRATCH};
pub(crate) use spatial6::six_of;

use super::aligned::{align, Aligned, AlignedJoint};
use super::kinematics::{affine_of, Affine, Axis, Pose};
use super::rigid_inertia::RigidInertia;
use super::{build, MotionScales};
use crate::rigid::{Se3, So3};
use nalgebra::Matrix3;
use spatial6::{z_x_z, KTurns, V3};

/// One joint: K_i, Z_i and G_i = (m, b = m·c, A) in {i'}.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Joint {
    k: Pose<f64>,
    /// K_i's rotation and its transpose as signed permutations, when it is one.
    perm: Option<(spatial6::Perm, spatial6::Perm)>,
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
    /// RNEA and ABA compiled for this chain, when first called ([`super::compiled`]).
    pub(crate) compiled: super::compiled::Slots,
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
                    perm: spatial6::Perm::of(&pose.r).map(|p| (p, p.transposed())),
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
            compiled: super::compiled::Slots::default(),
        })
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
            let t = KTurns::of_angles(&k.p, super::z_x_z(&k.r), true);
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
                let k = crate::kernels::tests::pose_to_se3(j.k);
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
        use super::spatial6::ad_v_axis;
        use super::Axis;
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
