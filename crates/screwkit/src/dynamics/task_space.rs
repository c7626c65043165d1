//! Dynamics in the task space: F = Λ(θ) V̇ + η(θ, V) (MR §8.6, eq. 8.90).

use crate::error::{Error, Result};
use crate::model::{Frame, Robot, Workspace};
use crate::rigid::{Twist, Wrench};
use nalgebra::{Matrix6, Matrix6xX, Vector3, Vector6};

/// The result of [`Robot::task_space_dynamics_in`]: F = Λ V̇ + η (MR eq. 8.90), with F, V and J
/// in one frame.
#[derive(Debug, Clone, PartialEq)]
pub struct TaskSpaceDynamics {
    /// Λ(θ) = J⁻ᵀ M J⁻¹, 6×6.
    pub lambda: Matrix6<f64>,
    /// η(θ, V) = J⁻ᵀ h − Λ J̇ θ̇, 6.
    pub eta: Vector6<f64>,
}

/// # Task-space dynamics (Chapter 8)
impl Robot {
    /// Task-space dynamics in the end-effector frame (MR §8.6, eq. 8.90-8.91):
    /// F = Λ(θ) V̇ + η(θ, V) with Λ = J_b⁻ᵀ M J_b⁻¹ and η = J_b⁻ᵀ h − Λ J̇_b θ̇, for a robot with
    /// six joints and a nonsingular body Jacobian.
    ///
    /// # Errors
    /// As [`Robot::inverse_dynamics_into`]; [`Error::Model`] unless n = 6; and
    /// [`Error::InvalidArgument`] when J_b is singular at θ.
    pub fn task_space_dynamics(&self, q: &[f64], dq: &[f64], gravity: &Vector3<f64>) -> Result<TaskSpaceDynamics> {
        self.task_space_dynamics_in(q, dq, gravity, Frame::Body)
    }

    /// Task-space dynamics with the wrench F, the twist V and the Jacobian J all in `frame`
    /// (MR §8.6 allows any one frame): F = Λ(θ) V̇ + η(θ, V), Λ = J⁻ᵀ M J⁻¹,
    /// η = J⁻ᵀ h − Λ J̇ θ̇, for a robot with six joints and a nonsingular J. In the space frame
    /// V = V_s = J_s θ̇ is the end effector's spatial twist and F = F_s the wrench on it expressed
    /// in {s}; Jᵀ F = τ in either frame.
    ///
    /// ```
    /// # use screwkit::model::{load, Frame};
    /// # use nalgebra::Vector3;
    /// let r = load("ur5").unwrap();
    /// let q = [0.1, -0.4, 0.8, 0.2, 0.5, -0.3];
    /// let g = Vector3::new(0.0, 0.0, -9.81);
    /// let space = r.task_space_dynamics_in(&q, &[0.0; 6], &g, Frame::Space).unwrap();
    /// let body = r.task_space_dynamics_in(&q, &[0.0; 6], &g, Frame::Body).unwrap();
    /// // Λ_b = [Ad_T]ᵀ Λ_s [Ad_T], T = T_sb: the same kinetic energy in either frame
    /// let ad = r.fk(&q).unwrap().adjoint();
    /// assert!((ad.transpose() * space.lambda * ad - body.lambda).norm() < 1e-8 * body.lambda.norm());
    /// ```
    ///
    /// # Errors
    /// As [`Robot::task_space_dynamics`], with J in `frame`.
    pub fn task_space_dynamics_in(
        &self,
        q: &[f64],
        dq: &[f64],
        gravity: &Vector3<f64>,
        frame: Frame,
    ) -> Result<TaskSpaceDynamics> {
        self.task_space_dynamics_with(&mut self.workspace(), q, dq, gravity, frame)
    }

    /// [`Robot::task_space_dynamics_in`] with the Jacobian, the mass matrix and the inverse
    /// dynamics computed in `ws` (a workspace of this robot's, kept between calls: building one
    /// costs more than these three do).
    ///
    /// # Errors
    /// As [`Robot::task_space_dynamics_in`].
    pub fn task_space_dynamics_with(
        &self,
        ws: &mut Workspace,
        q: &[f64],
        dq: &[f64],
        gravity: &Vector3<f64>,
        frame: Frame,
    ) -> Result<TaskSpaceDynamics> {
        if self.dof() != 6 {
            return Err(Error::Model {
                what: "task-space dynamics".into(),
                reason: format!("needs a square (6×6) Jacobian; this robot has {} joints", self.dof()),
            });
        }
        self.check_vector("dq", dq)?;
        let j = self.jacobian_into(ws, q, frame)?;
        let j6 = Matrix6::from_fn(|r, c| j[(r, c)]);
        let jdot_dq = jacobian_dot_dq(j, dq);
        let smallest = j6.singular_values().min();
        let Some(j_inv) = j6
            .try_inverse()
            .filter(|_| smallest > crate::velocity::SINGULARITY_TOLERANCE)
        else {
            return Err(Error::InvalidArgument {
                what: "q",
                reason: format!(
                    "the {} Jacobian is singular here (smallest singular value {smallest:.3e}), so Λ = J⁻ᵀMJ⁻¹ does not exist",
                    match frame {
                        Frame::Body => "body",
                        Frame::Space => "space",
                    }
                ),
            });
        };
        // M is symmetric: its row-major values are its column-major ones.
        let mut m6 = Matrix6::zeros();
        self.mass_matrix_into(ws, q, m6.as_mut_slice())?;
        let mut h6 = Vector6::zeros();
        self.inverse_dynamics_into(ws, q, dq, &[0.0; 6], gravity, &Wrench::default(), h6.as_mut_slice())?;
        let lambda = j_inv.transpose() * m6 * j_inv;
        let eta = j_inv.transpose() * h6 - lambda * jdot_dq;
        Ok(TaskSpaceDynamics { lambda, eta })
    }
}

/// J̇ θ̇ for the body or the space Jacobian. Body: ∂J_j/∂θ_k = [ad_{J_j}] J_k for k > j (zero
/// otherwise); space: ∂J_k/∂θ_j = [ad_{J_j}] J_k for j < k (zero otherwise). Both give
/// J̇ θ̇ = Σ_j Σ_{k>j} [ad_{J_j}] J_k θ̇_k θ̇_j.
pub(super) fn jacobian_dot_dq(j: &Matrix6xX<f64>, dq: &[f64]) -> Vector6<f64> {
    let n = j.ncols();
    let cols: Vec<Twist> = (0..n).map(|c| Twist::from_vector(&j.column(c).into_owned())).collect();
    let mut out = Twist::default();
    for jj in 0..n {
        for k in (jj + 1)..n {
            out = out + cols[jj].bracket(&cols[k]) * (dq[k] * dq[jj]);
        }
    }
    out.to_vector()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dynamics::common::test_state::{state, G};
    use crate::model::load;
    use approx::assert_relative_eq;
    use nalgebra::DVector;

    #[test]
    fn task_space_dynamics_reproduce_the_joint_torques() {
        // With F = Λ V̇ + η and V̇ = J θ̈ + J̇ θ̇: Jᵀ F = M θ̈ + h.
        let r = load("ur5").unwrap();
        let (q, dq, ddq) = state(6, 0.6);
        let ts = r.task_space_dynamics(&q, &dq, &G).unwrap();
        let j = r.jacobian(&q, Frame::Body).unwrap();
        let vdot =
            &j * DVector::from_column_slice(&ddq) + DVector::from_column_slice(jacobian_dot_dq(&j, &dq).as_slice());
        let f = ts.lambda * Vector6::from_column_slice(vdot.as_slice()) + ts.eta;
        let tau = r.inverse_dynamics(&q, &dq, &ddq, &G, &Wrench::default()).unwrap();
        assert_relative_eq!(j.transpose() * f, tau, epsilon = 1e-8);
    }

    #[test]
    fn space_frame_task_space_dynamics_reproduce_the_joint_torques() {
        // Jᵀ_s F_s = M θ̈ + h with V̇_s = J_s θ̈ + J̇_s θ̇, and J̇_s θ̇ against a central difference
        // of J_s along θ̇.
        let r = load("ur5").unwrap();
        let (q, dq, ddq) = state(6, 0.7);
        let ts = r.task_space_dynamics_in(&q, &dq, &G, Frame::Space).unwrap();
        let j = r.jacobian(&q, Frame::Space).unwrap();
        let h = 1e-6;
        let shifted = |sign: f64| -> Vec<f64> { q.iter().zip(&dq).map(|(a, b)| a + sign * h * b).collect() };
        let jdot = (r.jacobian(&shifted(1.0), Frame::Space).unwrap()
            - r.jacobian(&shifted(-1.0), Frame::Space).unwrap())
            / (2.0 * h);
        let jdot_dq = jdot * DVector::from_column_slice(&dq);
        assert_relative_eq!(
            Vector6::from_column_slice(jdot_dq.as_slice()),
            jacobian_dot_dq(&j, &dq),
            epsilon = 1e-7
        );
        let vdot = &j * DVector::from_column_slice(&ddq) + jdot_dq;
        let f = ts.lambda * Vector6::from_column_slice(vdot.as_slice()) + ts.eta;
        let tau = r.inverse_dynamics(&q, &dq, &ddq, &G, &Wrench::default()).unwrap();
        assert_relative_eq!(j.transpose() * f, tau, epsilon = 1e-6);
    }
}
