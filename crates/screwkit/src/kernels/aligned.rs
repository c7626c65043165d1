//! Joint-aligned link frames for the dynamics kernels: the same chain with each link frame {i} moved to
//! {i'} = {i}·N_i, whose z-axis is joint i's axis (through the origin for a revolute joint).
//!
//! The mass matrix does not depend on where the link frames sit (M = Σ J_iᵀ G_i J_i is the same in
//! any frames), so the composite-rigid-body recursion may run in the frames where it is cheapest.
//! There the joint screw is Z = s(ẑ, h ẑ) (revolute, pitch h; s is ‖ω‖, 1 unless the screw is not
//! normalised) or Z = s(0, ẑ) (prismatic), and the joint transform T_{i',(i−1)'}(θ) = e^{−[Z]θ} K_i,
//! with K_i = N_i⁻¹ M_{i−1,i}⁻¹ N_{i−1} fixed, is a rotation about z (a sine and a cosine) applied
//! to K_i instead of a general screw exponential; G Z and Fᵀ Z pick out a column and an entry.

use super::kinematics::{align_screw, Axis};
use super::rigid_inertia::RigidInertia;
use crate::rigid::{Se3, Twist};

/// The chain in aligned frames: its joints, and T_{n+1,n'} for the tip wrench.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Aligned {
    pub(crate) joints: Vec<AlignedJoint>,
    /// M_{n,n+1}⁻¹ N_n: from the last aligned frame to the end-effector frame {n+1}.
    pub(crate) tip: Se3,
}

/// One joint of the chain in aligned frames.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct AlignedJoint {
    /// K_i = N_i⁻¹ M_{i−1,i}⁻¹ N_{i−1}.
    k: Se3,
    /// G_i in {i'}: [Ad_{N_i}]ᵀ G_i [Ad_{N_i}].
    pub(crate) g: RigidInertia,
    /// How the joint moves: Z = s(ẑ, h ẑ) or s(0, ẑ).
    axis: Axis,
    /// Z as a twist.
    pub(crate) z: Twist,
}

/// The chain in aligned frames, from the screws A_i in {i}, the n + 1 M_{i−1,i}⁻¹ and the inertias.
pub(crate) fn align(a: &[Twist], m_inv: &[Se3], rigid: &[RigidInertia]) -> Option<Aligned> {
    let mut previous = Se3::identity(); // N_0: the base frame stays
    let joints = a
        .iter()
        .zip(m_inv)
        .zip(rigid)
        .map(|((s, m_inv), g)| {
            let (n, axis) = align_screw(s)?;
            let joint = AlignedJoint {
                k: n.inverse() * *m_inv * previous,
                g: g.congruence(&n),
                axis,
                z: axis.twist(),
            };
            previous = n;
            Some(joint)
        })
        .collect::<Option<Vec<_>>>()?;
    let tip = *m_inv.get(a.len())? * previous;
    Some(Aligned { joints, tip })
}

impl AlignedJoint {
    /// K_i and Z_i, for the compiled kernels.
    pub(crate) fn parts(&self) -> (Se3, Axis) {
        (self.k, self.axis)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kernels::tests::rigid_matrix;
    use crate::rigid::{So3, Wrench};
    use nalgebra::{Matrix3, Vector3};

    /// T_{i',(i−1)'}(θ) = e^{−[Z]θ} K_i, written out: the oracle for the kernels' joint steps.
    fn transform(j: &AlignedJoint, q: f64) -> Se3 {
        let r = j.k.rotation().matrix();
        let p = j.k.translation();
        let Axis { turn, scale, pitch } = j.axis;
        if turn {
            let theta = scale * q;
            let (sn, c) = theta.sin_cos();
            // R_z(−θ) = [[c, s, 0], [−s, c, 0], [0, 0, 1]] times K_i.
            let rot = Matrix3::new(
                c * r[(0, 0)] + sn * r[(1, 0)],
                c * r[(0, 1)] + sn * r[(1, 1)],
                c * r[(0, 2)] + sn * r[(1, 2)],
                c * r[(1, 0)] - sn * r[(0, 0)],
                c * r[(1, 1)] - sn * r[(0, 1)],
                c * r[(1, 2)] - sn * r[(0, 2)],
                r[(2, 0)],
                r[(2, 1)],
                r[(2, 2)],
            );
            let t = Vector3::new(c * p.x + sn * p.y, c * p.y - sn * p.x, p.z - pitch * theta);
            Se3::from_parts(So3::from_matrix_unchecked(rot), t)
        } else {
            Se3::from_parts(*j.k.rotation(), Vector3::new(p.x, p.y, p.z - scale * q))
        }
    }

    /// The wrench G Z of an inertia G = (m, b, A) in joint `j`'s frame:
    /// (A ω + b × v, ω × b + m v) with (ω, v) = Z.
    fn times(j: &AlignedJoint, g: &RigidInertia) -> Wrench {
        let (a, b, m) = (&g.a, &g.b, g.m);
        let b_cross_z = Vector3::new(b.y, -b.x, 0.0);
        let Axis { turn, scale, pitch } = j.axis;
        if turn {
            Wrench::new(
                (a.column(2).into_owned() + b_cross_z * pitch) * scale,
                Vector3::new(-b.y, b.x, m * pitch) * scale,
            )
        } else {
            Wrench::new(b_cross_z * scale, Vector3::new(0.0, 0.0, m * scale))
        }
    }

    /// Fᵀ Z.
    fn dot(j: &AlignedJoint, f: &Wrench) -> f64 {
        let Axis { turn, scale, pitch } = j.axis;
        if turn {
            scale * (f.m.z + pitch * f.f.z)
        } else {
            scale * f.f.z
        }
    }

    #[test]
    fn aligned_transforms_and_products_match_the_screw_forms() {
        let screws = [
            Twist::new(Vector3::new(0.0, 0.6, 0.8), Vector3::new(0.3, -0.4, 0.3)),
            Twist::new(Vector3::zeros(), Vector3::new(0.0, 0.0, 2.0)),
            Twist::new(Vector3::new(1.0, 1.0, 0.0), Vector3::new(0.0, 0.0, 0.5)),
        ];
        let m_inv = [
            Se3::from_parts(So3::exp(&Vector3::new(0.1, 0.2, 0.3)), Vector3::new(0.1, 0.0, -0.2)),
            Se3::from_parts(So3::exp(&Vector3::new(-0.4, 0.0, 0.2)), Vector3::new(0.0, 0.3, 0.1)),
            Se3::from_parts(So3::exp(&Vector3::new(0.0, 0.5, -0.1)), Vector3::new(0.2, 0.2, 0.0)),
        ];
        let g = RigidInertia::from_matrix(
            &(nalgebra::Matrix6::from_diagonal(&nalgebra::Vector6::new(0.2, 0.3, 0.1, 1.5, 1.5, 1.5))),
        )
        .unwrap();
        let mut frames = m_inv.to_vec();
        frames.push(Se3::identity());
        let joints = align(&screws, &frames, &[g; 3]).unwrap().joints;
        let mut previous = Se3::identity();
        for (i, j) in joints.iter().enumerate() {
            // N_i from K_i: N_i⁻¹ e^{−[A_i]θ} M⁻¹ N_{i−1} must equal e^{−[Z]θ} K_i for every θ.
            let n = (j.k * previous.inverse() * m_inv[i].inverse()).inverse();
            for q in [0.0, 0.7, -2.1] {
                let direct = n.inverse() * Se3::exp_screw(&screws[i], -q) * m_inv[i] * previous;
                assert!(
                    (transform(j, q).to_matrix() - direct.to_matrix()).amax() < 1e-12,
                    "joint {i} at {q}"
                );
            }
            // Z = [Ad_{N⁻¹}] A_i, and G Z and Fᵀ Z agree with the 6×6 forms.
            let z = n.inverse().transform_twist(&screws[i]);
            assert!((z.to_vector() - j.z.to_vector()).amax() < 1e-12);
            let gz = rigid_matrix(j.g) * z.to_vector();
            assert!((times(j, &j.g).to_vector() - gz).amax() < 1e-12);
            let f = Wrench::new(Vector3::new(0.3, -0.2, 0.5), Vector3::new(1.0, 0.4, -0.7));
            assert!((dot(j, &f) - f.power(&z)).abs() < 1e-12);
            previous = n;
        }
    }
}
