//! Constrained dynamics: τ = M θ̈ + h + Aᵀ λ with A θ̇ = 0 (MR §8.7, eqs. 8.99-8.102), and the
//! projections that remove the constraint forces.

use crate::error::{ensure_finite, Error, Result};
use crate::model::{Robot, Workspace};
use crate::rigid::Wrench;
use nalgebra::{DMatrix, DVector, Vector3};

/// The result of [`Robot::constrained_dynamics`].
#[derive(Debug, Clone, PartialEq)]
pub struct ConstrainedDynamics {
    /// Joint accelerations θ̈ (n).
    pub ddq: DVector<f64>,
    /// Lagrange multipliers λ (k): τ = M θ̈ + h + Aᵀ λ (MR eq. 8.99).
    pub multipliers: DVector<f64>,
}

/// # Constrained dynamics (Chapter 8)
impl Robot {
    /// Dynamics under k Pfaffian constraints A(θ) θ̇ = 0 (MR §8.7): solves τ = M θ̈ + h + Aᵀλ
    /// together with A θ̈ = −Ȧ θ̇ (`a_dot_dq`, zero when `None`), for θ̈ and the multipliers λ.
    ///
    /// # Errors
    /// As [`Robot::forward_dynamics`]; [`Error::Shape`] for A not k×n; [`Error::InvalidArgument`]
    /// when the rows of A are dependent (A M⁻¹ Aᵀ singular).
    pub fn constrained_dynamics(
        &self,
        q: &[f64],
        dq: &[f64],
        tau: &[f64],
        a: &DMatrix<f64>,
        gravity: &Vector3<f64>,
        a_dot_dq: Option<&DVector<f64>>,
    ) -> Result<ConstrainedDynamics> {
        self.constrained_dynamics_with(&mut self.workspace(), q, dq, tau, a, gravity, a_dot_dq)
    }

    /// [`Robot::constrained_dynamics`] with M and h computed in `ws` (a workspace of this robot's,
    /// kept between calls: building one costs more than the two do).
    ///
    /// # Errors
    /// As [`Robot::constrained_dynamics`].
    #[allow(clippy::too_many_arguments)]
    pub fn constrained_dynamics_with(
        &self,
        ws: &mut Workspace,
        q: &[f64],
        dq: &[f64],
        tau: &[f64],
        a: &DMatrix<f64>,
        gravity: &Vector3<f64>,
        a_dot_dq: Option<&DVector<f64>>,
    ) -> Result<ConstrainedDynamics> {
        let n = self.dof();
        self.check_vector("tau", tau)?;
        let (_, minv, k) = self.constraint_setup(ws, q, a)?;
        let mut h = DVector::zeros(n);
        self.inverse_dynamics_into(ws, q, dq, &vec![0.0; n], gravity, &Wrench::default(), h.as_mut_slice())?;
        let rhs = DVector::from_column_slice(tau) - h;
        let adq = a_dot_dq.cloned().unwrap_or_else(|| DVector::zeros(k));
        if adq.len() != k {
            return Err(Error::Shape {
                what: "a_dot_dq",
                expected: format!("({k},)"),
                got: format!("({},)", adq.len()),
            });
        }
        ensure_finite("a_dot_dq", adq.as_slice())?;
        // λ = (A M⁻¹ Aᵀ)⁻¹ (A M⁻¹ (τ − h) + Ȧ θ̇), then θ̈ = M⁻¹ (τ − h − Aᵀ λ).
        let amat = a * &minv * a.transpose();
        let lambda = dependent_rows_guard(&amat)?.solve(&(a * &minv * &rhs + &adq));
        let ddq = &minv * (rhs - a.transpose() * &lambda);
        Ok(ConstrainedDynamics {
            ddq,
            multipliers: lambda,
        })
    }

    /// The projections of constrained dynamics (MR eq. 8.100-8.102): P = I − Aᵀ(AM⁻¹Aᵀ)⁻¹AM⁻¹ (on
    /// torques, P(τ − h) = P M θ̈) and P_θ̈ = M⁻¹ P M = I − M⁻¹Aᵀ(AM⁻¹Aᵀ)⁻¹A (on accelerations),
    /// both of rank n − k.
    ///
    /// # Errors
    /// As [`Robot::constrained_dynamics`].
    pub fn constraint_projections(&self, q: &[f64], a: &DMatrix<f64>) -> Result<(DMatrix<f64>, DMatrix<f64>)> {
        self.constraint_projections_with(&mut self.workspace(), q, a)
    }

    /// [`Robot::constraint_projections`] with M computed in `ws` (a workspace of this robot's).
    ///
    /// # Errors
    /// As [`Robot::constraint_projections`].
    pub fn constraint_projections_with(
        &self,
        ws: &mut Workspace,
        q: &[f64],
        a: &DMatrix<f64>,
    ) -> Result<(DMatrix<f64>, DMatrix<f64>)> {
        let n = self.dof();
        let (m, minv, _) = self.constraint_setup(ws, q, a)?;
        let amat = a * &minv * a.transpose();
        let inv = dependent_rows_guard(&amat)?.inverse();
        let p = DMatrix::identity(n, n) - a.transpose() * &inv * a * &minv;
        let p_ddq = &minv * &p * &m;
        Ok((p, p_ddq))
    }

    pub(super) fn constraint_setup(
        &self,
        ws: &mut Workspace,
        q: &[f64],
        a: &DMatrix<f64>,
    ) -> Result<(DMatrix<f64>, DMatrix<f64>, usize)> {
        let n = self.dof();
        if a.ncols() != n || a.nrows() == 0 || a.nrows() >= n {
            return Err(Error::Shape {
                what: "A",
                expected: format!("(k, {n}) with 1 ≤ k < {n}"),
                got: format!("({}, {})", a.nrows(), a.ncols()),
            });
        }
        ensure_finite("A", a.as_slice())?;
        // M is symmetric: its row-major values are its column-major ones.
        let mut m = DMatrix::zeros(n, n);
        self.mass_matrix_into(ws, q, m.as_mut_slice())?;
        let minv = m.clone().cholesky().map(|c| c.inverse()).ok_or_else(|| Error::Model {
            what: "mass matrix".into(),
            reason: "not positive definite at this configuration".into(),
        })?;
        Ok((m, minv, a.nrows()))
    }
}

fn dependent() -> Error {
    Error::InvalidArgument {
        what: "A",
        reason: "the constraint rows are dependent (A M⁻¹ Aᵀ is singular)".into(),
    }
}

/// The Cholesky factor of A M⁻¹ Aᵀ, or an error when the rows of A are (numerically) dependent.
fn dependent_rows_guard(amat: &DMatrix<f64>) -> Result<nalgebra::Cholesky<f64, nalgebra::Dyn>> {
    let s = amat.singular_values();
    if s.min() <= 1e-12 * s.max().max(f64::MIN_POSITIVE) {
        return Err(Error::InvalidArgument {
            what: "A",
            reason: format!(
                "the constraint rows are dependent (A M⁻¹ Aᵀ has singular values down to {:.3e}, largest {:.3e})",
                s.min(),
                s.max()
            ),
        });
    }
    amat.clone().cholesky().ok_or_else(dependent)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dynamics::common::test_state::{state, G};
    use crate::model::load;
    use approx::assert_relative_eq;

    #[test]
    fn constrained_dynamics_satisfy_the_constraints_and_the_projection() {
        let r = load("ur5").unwrap();
        let (q, dq, tau) = state(6, 0.8);
        let a = DMatrix::from_row_slice(2, 6, &[1.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, -1.0, 0.0, 0.5]);
        let c = r.constrained_dynamics(&q, &dq, &tau, &a, &G, None).unwrap();
        assert_relative_eq!(&a * &c.ddq, DVector::zeros(2), epsilon = 1e-10);
        let (p, p_ddq) = r.constraint_projections(&q, &a).unwrap();
        assert_eq!(p.rank(1e-9), 4);
        let m = r.mass_matrix(&q).unwrap();
        let h = r.inverse_dynamics(&q, &dq, &[0.0; 6], &G, &Wrench::default()).unwrap();
        let minv = m.clone().try_inverse().unwrap();
        let rhs = DVector::from_column_slice(&tau) - h;
        assert_relative_eq!(&p_ddq * &c.ddq, &p_ddq * (&minv * &rhs), epsilon = 1e-9);
        let dependent = DMatrix::from_row_slice(2, 6, &[1.0, 0.0, 1.0, 0.0, 0.0, 0.0, 2.0, 0.0, 2.0, 0.0, 0.0, 0.0]);
        assert!(matches!(
            r.constrained_dynamics(&q, &dq, &tau, &dependent, &G, None),
            Err(Error::InvalidArgument { .. })
        ));
    }
}
