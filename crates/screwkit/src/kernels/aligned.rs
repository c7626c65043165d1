//! Joint-aligned link frames for the dynamics kernels: the same chain with each link frame {i} moved to
//! {i'} = {i}·N_i, whose z-axis is joint i's axis (through the origin for a revolute joint), at
//! the point of the axis that leaves the most zeros in the fixed shifts ([`slides`]).
//!
//! The mass matrix does not depend on where the link frames sit (M = Σ J_iᵀ G_i J_i is the same in
//! any frames), so the composite-rigid-body recursion may run in the frames where it is cheapest.
//! There the joint screw is Z = s(ẑ, h ẑ) (revolute, pitch h; s is ‖ω‖, 1 unless the screw is not
//! normalised) or Z = s(0, ẑ) (prismatic), and the joint transform T_{i',(i−1)'}(θ) = e^{−[Z]θ} K_i,
//! with K_i = N_i⁻¹ M_{i−1,i}⁻¹ N_{i−1} fixed, is a rotation about z (a sine and a cosine) applied
//! to K_i instead of a general screw exponential; G Z and Fᵀ Z pick out a column and an entry.

use super::kinematics::{align_screw, Axis};
use super::rigid_inertia::RigidInertia;
use crate::rigid::{Se3, So3, Twist};
use nalgebra::Vector3;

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
    let frames: Vec<(Se3, Axis)> = a.iter().map(align_screw).collect::<Option<_>>()?;
    let (t, length) = slides(&frames, m_inv.get(..a.len())?);
    let mut previous = Se3::identity(); // N_0: the base frame stays
    let joints = frames
        .iter()
        .zip(m_inv)
        .zip(rigid)
        .zip(&t)
        .map(|(((&(n, axis), m_inv), g), &t)| {
            let n = n * Se3::from_parts(So3::identity(), Vector3::new(0.0, 0.0, t));
            let joint = AlignedJoint {
                k: without_rounding(&(n.inverse() * *m_inv * previous), length),
                g: g.congruence(&n),
                axis,
                z: axis.twist(),
            };
            previous = n;
            joint
        })
        .collect();
    let tip = *m_inv.get(a.len())? * previous;
    Some(Aligned { joints, tip })
}

/// A shift's entries within rounding of zero (relative to the chain's `length`), as zeros.
fn without_rounding(k: &Se3, length: f64) -> Se3 {
    let p = k.translation();
    let tolerance = ROUNDING * length;
    Se3::from_parts(*k.rotation(), p.map(|x| if x.abs() <= tolerance { 0.0 } else { x }))
}

/// Rounding, relative: a few units in the last place.
const ROUNDING: f64 = 8.0 * f64::EPSILON;

/// Where along its axis each aligned frame sits, t_i from the point nearest {i}'s origin: any
/// point of the axis will do (the joint moves the same), and the kernels' work on K_i's shift
/// p_i grows with its entries that are not zero (each costs products in every transform of a
/// velocity, force or inertia). Moving frame i by t_i and frame i − 1 by t_{i−1} makes the shift
/// p_i + t_{i−1} r_i − t_i ẑ, with r_i = R_i ẑ the axis of joint i − 1 in frame i (the base
/// frame does not move). The t_i are chosen by dynamic programming over a few candidates each
/// (0, and the values that zero an entry of p_i or p_{i+1}) for the most zero entries, 0 first
/// where it ties (frame i nearest its link's origin), none longer than the longest shift. Also
/// the chain's length, the scale of the shifts' rounding: twice the longest shift's entry.
fn slides(frames: &[(Se3, Axis)], m_inv: &[Se3]) -> (Vec<f64>, f64) {
    let n = frames.len();
    // K_i unmoved: its shift p_i and r_i (zero for the first joint).
    let mut previous = Se3::identity();
    let mut shifts = Vec::with_capacity(n);
    for (i, (&(frame, _), m_inv)) in frames.iter().zip(m_inv).enumerate() {
        let k = frame.inverse() * *m_inv * previous;
        let r = if i == 0 {
            Vector3::zeros()
        } else {
            k.rotation().matrix().column(2).into_owned()
        };
        shifts.push((*k.translation(), r));
        previous = frame;
    }
    let zeros = |(p, r): &(Vector3<f64>, Vector3<f64>), before: f64, t: f64| -> usize {
        let q = p + r * before - Vector3::new(0.0, 0.0, t);
        let tolerance = ROUNDING * (p.amax() + before.abs() + t.abs());
        q.iter().filter(|x| x.abs() <= tolerance).count()
    };
    let reach = shifts.iter().map(|(p, _)| p.amax()).fold(0.0, f64::max);
    // best[i]: (t_i, most zeros in p_1..p_i, the candidate of t_{i−1} it came from).
    let mut best: Vec<Vec<(f64, usize, usize)>> = Vec::with_capacity(n);
    for i in 0..n {
        let before: Vec<(f64, usize)> = if i == 0 {
            vec![(0.0, 0)]
        } else {
            best[i - 1].iter().map(|&(t, z, _)| (t, z)).collect()
        };
        let (p, r) = &shifts[i];
        let mut candidates = vec![0.0];
        candidates.extend(before.iter().map(|&(t, _)| p.z + r.z * t));
        if let Some((p, r)) = shifts.get(i + 1) {
            for j in 0..2 {
                if r[j].abs() > ROUNDING {
                    candidates.push(-p[j] / r[j]);
                }
            }
        }
        let mut row: Vec<(f64, usize, usize)> = Vec::new();
        for t in candidates {
            // A slide longer than the chain's longest shift would put the frame far from its
            // link (an axis nearly parallel to the next shift's entry), and rounding with it.
            if t.abs() > reach {
                continue;
            }
            if row
                .iter()
                .any(|&(u, _, _)| (u - t).abs() <= ROUNDING * (u.abs() + t.abs()))
                || row.len() >= 32
            {
                continue;
            }
            let (from, total) = before
                .iter()
                .enumerate()
                .map(|(k, &(b, z))| (k, z + zeros(&shifts[i], b, t)))
                .fold((0, 0), |acc, x| if x.1 > acc.1 { x } else { acc });
            row.push((t, total, from));
        }
        best.push(row);
    }
    // The best last candidate (the first of the most: 0 where it ties), then back.
    let mut t = vec![0.0; n];
    let Some(last) = best.last() else {
        return (t, 2.0 * reach);
    };
    let mut k = last
        .iter()
        .enumerate()
        .fold((0, 0), |acc, (k, x)| if x.1 > acc.1 { (k, x.1) } else { acc })
        .0;
    for i in (0..n).rev() {
        t[i] = best[i][k].0;
        k = best[i][k].2;
    }
    (t, 2.0 * reach)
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

    /// A URDF's link frames, as the book puts them, sit at the centres of mass, away from the
    /// joints: the point of each axis nearest the centre of mass gives shifts with all three
    /// entries, where the joint origins (the Panda's first four here) give one or two. The frames
    /// slide along their axes to shifts with at least the joint origins' zeros, exact ones.
    #[test]
    fn frames_slide_along_their_axes_to_shifts_with_zeros() {
        let quarter = |roll: f64| So3::from_matrix_unchecked(crate::rigid::rot_x(roll));
        // Joint i's frame in joint i − 1's (z its axis), and link i's centre of mass in it.
        let joints = [
            Se3::from_parts(So3::identity(), Vector3::new(0.0, 0.0, 0.333)),
            Se3::from_parts(quarter(-std::f64::consts::FRAC_PI_2), Vector3::zeros()),
            Se3::from_parts(quarter(std::f64::consts::FRAC_PI_2), Vector3::new(0.0, -0.316, 0.0)),
            Se3::from_parts(quarter(std::f64::consts::FRAC_PI_2), Vector3::new(0.0825, 0.0, 0.0)),
        ];
        let coms = [
            Vector3::new(0.0039, 0.0021, -0.0476),
            Vector3::new(-0.0031, -0.0287, 0.0035),
            Vector3::new(0.0275, 0.0393, -0.0665),
            Vector3::new(-0.0532, 0.1044, 0.0275),
        ];
        let zeros_at_joints: usize = joints
            .iter()
            .map(|j| j.translation().iter().filter(|x| **x == 0.0).count())
            .sum();
        // M_i = J_1 ⋯ J_i T(c_i); the screws in {i}: ẑ through joint i's origin.
        let (mut joint, mut link) = (Se3::identity(), Se3::identity());
        let (mut screws, mut m_inv) = (Vec::new(), Vec::new());
        for (j, c) in joints.iter().zip(&coms) {
            joint = joint * *j;
            let next = joint * Se3::from_parts(So3::identity(), *c);
            screws.push(
                next.inverse()
                    .transform_twist(&(joint.transform_twist(&Twist::new(Vector3::z(), Vector3::zeros())))),
            );
            m_inv.push(next.inverse() * link);
            link = next;
        }
        m_inv.push(Se3::identity());
        let g = RigidInertia::from_matrix(
            &(nalgebra::Matrix6::from_diagonal(&nalgebra::Vector6::new(0.2, 0.3, 0.1, 1.5, 1.5, 1.5))),
        )
        .unwrap();
        let aligned = align(&screws, &m_inv, &[g; 4]).unwrap();
        let zeros = |k: &Se3| k.translation().iter().filter(|x| **x == 0.0).count();
        let slid: usize = aligned.joints.iter().map(|j| zeros(&j.k)).sum();
        assert!(
            slid >= zeros_at_joints,
            "{slid} zero entries, the joint origins have {zeros_at_joints}"
        );
        // Without the slides (each frame at the point nearest its centre of mass), fewer.
        let mut previous = Se3::identity();
        let nearest: usize = screws
            .iter()
            .zip(&m_inv)
            .map(|(s, m)| {
                let n = align_screw(s).unwrap().0;
                let k = n.inverse() * *m * previous;
                previous = n;
                k.translation().iter().filter(|x| x.abs() <= 1e-15).count()
            })
            .sum();
        assert!(nearest < zeros_at_joints, "{nearest}");
    }
}
