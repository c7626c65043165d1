//! Chapter 5: velocity kinematics and statics — space and body Jacobians, joint torques from
//! wrenches, manipulability and force ellipsoids, singularities.

mod derivatives;
mod statics;

use crate::error::Result;
use crate::model::{Frame, Robot, Workspace};
use crate::rigid::{Se3, Twist};
use nalgebra::{DMatrix, DVector, Matrix6xX, Vector6};

/// Default threshold on the smallest singular value of the Jacobian for
/// [`Robot::is_singular`].
pub const SINGULARITY_TOLERANCE: f64 = 1e-6;

fn set_column(j: &mut Matrix6xX<f64>, i: usize, t: &Twist) {
    let mut c = j.column_mut(i);
    c.fixed_rows_mut::<3>(0).copy_from(&t.w);
    c.fixed_rows_mut::<3>(3).copy_from(&t.v);
}

/// The space Jacobian of any screw list (MR eq. 5.11) into `j` (6×n, n = `screws.len()`):
/// J_s1 = S₁, J_si = [Ad_{e^{\[S₁\]θ₁}⋯e^{[S_{i−1}]θ_{i−1}}}] S_i.
pub fn jacobian_space_into(screws: &[Twist], q: &[f64], j: &mut Matrix6xX<f64>) {
    let mut t = Se3::identity();
    for (i, (s, &qi)) in screws.iter().zip(q).enumerate() {
        set_column(j, i, &t.transform_twist(s));
        t = t * Se3::exp_screw(s, qi);
    }
}

/// The body Jacobian of any screw list (MR eq. 5.18) into `j`:
/// J_bn = Bₙ, J_bi = [Ad_{e^{−\[Bₙ\]θₙ}⋯e^{−[B_{i+1}]θ_{i+1}}}] B_i.
pub fn jacobian_body_into(screws: &[Twist], q: &[f64], j: &mut Matrix6xX<f64>) {
    let mut t = Se3::identity();
    for i in (0..screws.len()).rev() {
        set_column(j, i, &t.transform_twist(&screws[i]));
        t = t * Se3::exp_screw(&screws[i], -q[i]);
    }
}

/// # Jacobians and statics (Chapter 5)
impl Robot {
    /// The space Jacobian J_s(θ) (MR eq. 5.11), 6×n, written into the workspace:
    /// J_s1 = S₁, J_si = [Ad_{e^{\[S₁\]θ₁}⋯e^{[S_{i−1}]θ_{i−1}}}] S_i.
    ///
    /// # Errors
    /// As [`Robot::fk`].
    pub fn jacobian_space_into<'w>(&self, ws: &'w mut Workspace, q: &[f64]) -> Result<&'w Matrix6xX<f64>> {
        self.check_joints("q", q)?;
        match &self.kinematic_chain {
            Some(chain) => {
                chain.jacobian_space_one(q, ws.jacobian.as_mut_slice());
            }
            None => jacobian_space_into(&self.screws_space, q, &mut ws.jacobian),
        }
        Ok(&ws.jacobian)
    }

    /// The body Jacobian J_b(θ) (MR eq. 5.18), 6×n, written into the workspace:
    /// J_bn = Bₙ, J_bi = [Ad_{e^{−\[Bₙ\]θₙ}⋯e^{−[B_{i+1}]θ_{i+1}}}] B_i.
    ///
    /// # Errors
    /// As [`Robot::fk`].
    pub fn jacobian_body_into<'w>(&self, ws: &'w mut Workspace, q: &[f64]) -> Result<&'w Matrix6xX<f64>> {
        self.check_joints("q", q)?;
        match &self.kinematic_chain {
            Some(chain) => {
                chain.jacobian_body_one(q, &mut ws.motions, ws.jacobian.as_mut_slice());
            }
            None => jacobian_body_into(&self.screws_body, q, &mut ws.jacobian),
        }
        Ok(&ws.jacobian)
    }

    /// The Jacobian in the given frame, 6×n (allocating; see the `_into` forms).
    ///
    /// # Errors
    /// As [`Robot::fk`].
    ///
    /// # Example
    /// ```
    /// use screwkit::model::{Frame, Robot, RobotDescription};
    /// use screwkit::rigid::{Se3, So3, Twist};
    /// use nalgebra::Vector3;
    /// let home = Se3::from_parts(So3::identity(), Vector3::new(2.0, 0.0, 0.0));
    /// let z = Vector3::z();
    /// let robot = Robot::new(RobotDescription {
    ///     screws: vec![Twist::new(z, Vector3::zeros()), Twist::new(z, Vector3::new(0.0, -1.0, 0.0))],
    ///     ..RobotDescription::new("2R", home, Frame::Space)
    /// }).unwrap();
    /// let q = [0.3, -0.8];
    /// // J_b = [Ad_T_bs] J_s (MR eq. 5.22)
    /// let (j_s, j_b) = (robot.jacobian(&q, Frame::Space).unwrap(), robot.jacobian(&q, Frame::Body).unwrap());
    /// let t_bs = robot.fk(&q).unwrap().inverse();
    /// approx::assert_relative_eq!(t_bs.adjoint() * j_s, j_b, epsilon = 1e-14);
    /// ```
    pub fn jacobian(&self, q: &[f64], frame: Frame) -> Result<Matrix6xX<f64>> {
        let mut ws = self.workspace();
        self.jacobian_into(&mut ws, q, frame)?;
        Ok(ws.jacobian)
    }

    /// The Jacobian in the given frame, written into the workspace (the space or body `_into`
    /// form).
    ///
    /// # Errors
    /// As [`Robot::fk`].
    pub fn jacobian_into<'w>(&self, ws: &'w mut Workspace, q: &[f64], frame: Frame) -> Result<&'w Matrix6xX<f64>> {
        match frame {
            Frame::Space => self.jacobian_space_into(ws, q),
            Frame::Body => self.jacobian_body_into(ws, q),
        }
    }

    /// The joint torques that resist a wrench at the end-effector: τ = Jᵀ(θ) F (MR eq. 5.26),
    /// with F = (m, f) and J in the same frame.
    ///
    /// # Errors
    /// As [`Robot::fk`], and [`Error::NonFinite`](crate::Error::NonFinite) for a NaN wrench.
    pub fn joint_torques(&self, q: &[f64], wrench: &Vector6<f64>, frame: Frame) -> Result<DVector<f64>> {
        crate::error::ensure_finite("wrench", wrench.as_slice())?;
        Ok(self.jacobian(q, frame)?.transpose() * wrench)
    }

    /// Whether the Jacobian loses rank at θ: its smallest singular value (of min(6, n)) is below
    /// `tol` (MR §5.3).
    ///
    /// # Errors
    /// As [`Robot::fk`].
    pub fn is_singular(&self, q: &[f64], tol: f64) -> Result<bool> {
        self.is_singular_with(&mut self.workspace(), q, tol)
    }

    /// [`Robot::is_singular`] with the Jacobian computed in `ws` (a workspace of this robot's,
    /// kept between calls).
    ///
    /// # Errors
    /// As [`Robot::fk`].
    pub fn is_singular_with(&self, ws: &mut Workspace, q: &[f64], tol: f64) -> Result<bool> {
        let s = self.jacobian_space_into(ws, q)?.singular_values();
        Ok(s.min() < tol)
    }
}

/// Which rows of the Jacobian an ellipsoid is built from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum EllipsoidPart {
    /// The three angular rows J_ω.
    Angular,
    /// The three linear rows J_v.
    Linear,
    /// All six rows (mixes units; use with care).
    Full,
}

/// A manipulability or force ellipsoid (MR §5.4): principal axes, semi-axis lengths and the three
/// measures of the book.
#[derive(Debug, Clone, PartialEq)]
pub struct Ellipsoid {
    /// Principal directions, one per column, in the order of `lengths` (longest first).
    pub axes: DMatrix<f64>,
    /// Semi-axis lengths √λ_i (manipulability) or 1/√λ_i (force), longest first.
    pub lengths: DVector<f64>,
    /// μ₁ = √(λ_max/λ_min) ≥ 1 (MR eq. 5.32): 1 for an isotropic ellipsoid, +∞ at a singularity.
    pub isotropy: f64,
    /// μ₂ = λ_max/λ_min (MR eq. 5.33), the condition number of A = JJᵀ.
    pub condition: f64,
    /// μ₃ = √(λ₁λ₂⋯) (MR eq. 5.34), proportional to the volume (its inverse for a force ellipsoid).
    pub volume: f64,
}

fn part_rows(j: &Matrix6xX<f64>, part: EllipsoidPart) -> DMatrix<f64> {
    let (start, rows) = match part {
        EllipsoidPart::Angular => (0, 3),
        EllipsoidPart::Linear => (3, 3),
        EllipsoidPart::Full => (0, 6),
    };
    DMatrix::from_iterator(
        rows,
        j.ncols(),
        (0..j.ncols())
            .flat_map(|c| (0..rows).map(move |r| (r, c)))
            .map(|(r, c)| j[(start + r, c)]),
    )
}

/// # Manipulability (Chapter 5)
impl Robot {
    /// The manipulability ellipsoid of A = J Jᵀ for the chosen rows of the Jacobian in `frame`
    /// (MR §5.4): axes = eigenvectors of A, lengths = √λ_i. Use the body frame (or the linear
    /// rows of the body Jacobian) for the end-effector point's linear velocity: the linear rows
    /// of J_s describe the velocity of the point at the space origin.
    ///
    /// # Errors
    /// As [`Robot::fk`].
    pub fn manipulability(&self, q: &[f64], part: EllipsoidPart, frame: Frame) -> Result<Ellipsoid> {
        self.ellipsoid_with(&mut self.workspace(), q, part, frame, false)
    }

    /// The force ellipsoid, of B = (J Jᵀ)⁻¹ (MR §5.4): the same axes as the manipulability
    /// ellipsoid, lengths 1/√λ_i (+∞ along a singular direction).
    ///
    /// # Errors
    /// As [`Robot::fk`].
    pub fn force_ellipsoid(&self, q: &[f64], part: EllipsoidPart, frame: Frame) -> Result<Ellipsoid> {
        self.ellipsoid_with(&mut self.workspace(), q, part, frame, true)
    }

    /// [`Robot::manipulability`] (`force` false) or [`Robot::force_ellipsoid`] (true) with the
    /// Jacobian computed in `ws` (a workspace of this robot's, kept between calls).
    ///
    /// # Errors
    /// As [`Robot::fk`].
    pub fn ellipsoid_with(
        &self,
        ws: &mut Workspace,
        q: &[f64],
        part: EllipsoidPart,
        frame: Frame,
        force: bool,
    ) -> Result<Ellipsoid> {
        let j = part_rows(self.jacobian_into(ws, q, frame)?, part);
        Ok(ellipsoid(&(&j * j.transpose()), force))
    }
}

fn ellipsoid(a: &DMatrix<f64>, force: bool) -> Ellipsoid {
    let eig = a.clone().symmetric_eigen();
    let mut order: Vec<usize> = (0..eig.eigenvalues.len()).collect();
    order.sort_by(|&x, &y| eig.eigenvalues[y].total_cmp(&eig.eigenvalues[x]));
    if force {
        order.reverse();
    }
    // Eigenvalues of a PSD matrix below rounding are zero.
    let scale = eig.eigenvalues.amax().max(f64::MIN_POSITIVE);
    let lambda: Vec<f64> = order
        .iter()
        .map(|&i| {
            if eig.eigenvalues[i] < 1e-14 * scale {
                0.0
            } else {
                eig.eigenvalues[i]
            }
        })
        .collect();
    let axes = DMatrix::from_columns(
        &order
            .iter()
            .map(|&i| eig.eigenvectors.column(i).into_owned())
            .collect::<Vec<_>>(),
    );
    let (max, min) = (
        lambda.iter().copied().fold(0.0, f64::max),
        lambda.iter().copied().fold(f64::INFINITY, f64::min),
    );
    let condition = if min > 0.0 { max / min } else { f64::INFINITY };
    let product: f64 = lambda.iter().product();
    let (lengths, volume) = if force {
        (
            lambda
                .iter()
                .map(|&l| if l > 0.0 { 1.0 / l.sqrt() } else { f64::INFINITY })
                .collect(),
            1.0 / product.sqrt(),
        )
    } else {
        (lambda.iter().map(|&l| l.sqrt()).collect(), product.sqrt())
    };
    Ellipsoid {
        axes,
        lengths: DVector::from_vec(lengths),
        isotropy: condition.sqrt(),
        condition,
        volume,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::RobotDescription;
    use crate::rigid::So3;
    use approx::assert_relative_eq;
    use nalgebra::Vector3;

    fn planar_2r() -> Robot {
        let home = Se3::from_parts(So3::identity(), Vector3::new(2.0, 0.0, 0.0));
        let z = Vector3::z();
        Robot::new(RobotDescription {
            screws: vec![
                Twist::new(z, Vector3::zeros()),
                Twist::new(z, Vector3::new(0.0, -1.0, 0.0)),
            ],
            ..RobotDescription::new("2R", home, Frame::Space)
        })
        .unwrap()
    }

    #[test]
    fn planar_2r_linear_ellipsoid_matches_the_closed_form() {
        // For unit links, the tip's linear Jacobian (in x, y) is
        // [[−s1 − s12, −s12], [c1 + c12, c12]] (MR Example 5.2); its JJᵀ has det = sin²θ₂.
        let r = planar_2r();
        let q = [0.4, 1.1];
        let e = r.manipulability(&q, EllipsoidPart::Linear, Frame::Body).unwrap();
        // planar: no z velocity, so one length is zero and the 3-D measures degenerate
        assert_eq!(e.lengths[2], 0.0);
        assert_eq!(e.volume, 0.0);
        assert!(e.isotropy.is_infinite());
        assert_relative_eq!(e.lengths[0] * e.lengths[1], q[1].sin().abs(), epsilon = 1e-12);
        assert!(!r.is_singular(&q, SINGULARITY_TOLERANCE).unwrap());
        // two joints on one axis: the Jacobian has rank 1 everywhere
        let z = Vector3::z();
        let coaxial = Robot::new(RobotDescription {
            screws: vec![Twist::new(z, Vector3::zeros()); 2],
            ..RobotDescription::new("coaxial", *r.home(), Frame::Space)
        })
        .unwrap();
        assert!(coaxial.is_singular(&q, SINGULARITY_TOLERANCE).unwrap());
    }
}
