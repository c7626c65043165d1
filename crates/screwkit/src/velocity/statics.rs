//! Statics of open chains (MR §5.2): the joint torques that balance a wrench at the end-effector.

use crate::error::{ensure_finite, Result};
use crate::model::{Frame, Robot, Workspace};
use nalgebra::Vector6;

/// # Statics (Chapter 5)
impl Robot {
    /// The joint torques τ = Jᵀ(θ) F (MR eq. 5.26) that balance a wrench F = (m, f) applied by the
    /// end-effector, J and F in the same frame (space: J_s, F_s; body: J_b, F_b), written into
    /// `out` (n values) with the Jacobian in the workspace; [`Robot::joint_torques`] allocates.
    ///
    /// # Errors
    /// As [`Robot::fk`]; [`Error::NonFinite`](crate::Error::NonFinite) for a NaN or infinite
    /// wrench; [`Error::Shape`](crate::Error::Shape) when `out` does not hold n values.
    ///
    /// # Example
    /// ```
    /// use nalgebra::Vector6;
    /// use screwkit::model::{load, Frame};
    /// let r = load("planar_2r").unwrap();
    /// let mut ws = r.workspace();
    /// let mut tau = [0.0; 2];
    /// // A force f_y = 1 N at the tip of the stretched arm (links 1 m each, along x).
    /// let f_b = Vector6::new(0.0, 0.0, 0.0, 0.0, 1.0, 0.0);
    /// r.joint_torques_into(&mut ws, &[0.0, 0.0], &f_b, Frame::Body, &mut tau).unwrap();
    /// approx::assert_relative_eq!(tau[0], 2.0, epsilon = 1e-12); // lever arm 2 m
    /// approx::assert_relative_eq!(tau[1], 1.0, epsilon = 1e-12); // lever arm 1 m
    /// ```
    pub fn joint_torques_into(
        &self,
        ws: &mut Workspace,
        q: &[f64],
        wrench: &Vector6<f64>,
        frame: Frame,
        out: &mut [f64],
    ) -> Result<()> {
        ensure_finite("wrench", wrench.as_slice())?;
        let j = self.jacobian_into(ws, q, frame)?;
        if out.len() != j.ncols() {
            return Err(crate::Error::Shape {
                what: "out",
                expected: format!("({},)", j.ncols()),
                got: format!("({},)", out.len()),
            });
        }
        out.copy_from_slice((j.transpose() * wrench).as_slice());
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use crate::model::{load, Frame};
    use crate::rigid::{Se3, Twist};
    use approx::assert_relative_eq;
    use nalgebra::Vector6;

    /// τ·θ̇ = F·V (MR §5.2: power at the joints equals power at the end-effector), with the twist
    /// V taken by central differences of forward kinematics, independently of the Jacobian.
    #[test]
    fn joint_power_equals_tip_power_by_finite_differences() {
        let mut checked = 0;
        for name in ["ur5", "panda", "three_link", "planar_3r"] {
            let r = load(name).unwrap();
            let n = r.dof();
            let mut ws = r.workspace();
            let q: Vec<f64> = (0..n).map(|i| 0.3 + 0.4 * (i as f64).sin()).collect();
            let dq: Vec<f64> = (0..n).map(|i| 0.7 - 0.25 * i as f64).collect();
            let f = Vector6::new(0.3, -1.2, 0.5, 2.0, 0.7, -1.5);
            let h = 1e-6;
            let at = |s: f64| -> Se3 {
                let x: Vec<f64> = q.iter().zip(&dq).map(|(a, b)| a + s * b).collect();
                r.fk(&x).unwrap()
            };
            let (t_minus, t_plus) = (at(-h), at(h));
            // Space twist: [V_s] = Ṫ T⁻¹; body twist: [V_b] = T⁻¹ Ṫ, both by log over 2h.
            let v_s: Twist = (t_plus * t_minus.inverse()).log() * (1.0 / (2.0 * h));
            let v_b: Twist = (t_minus.inverse() * t_plus).log() * (1.0 / (2.0 * h));
            for (frame, v) in [(Frame::Space, v_s), (Frame::Body, v_b)] {
                let mut tau = vec![0.0; n];
                r.joint_torques_into(&mut ws, &q, &f, frame, &mut tau).unwrap();
                let joints: f64 = tau.iter().zip(&dq).map(|(a, b)| a * b).sum();
                assert_relative_eq!(joints, f.dot(&v.to_vector()), epsilon = 1e-7, max_relative = 1e-7);
                checked += 1;
            }
        }
        assert_eq!(checked, 8);
    }

    /// In the body frame, Jᵀ F is the torque that the Newton-Euler recursion needs to hold a tip
    /// wrench with no motion and no gravity (the book's EndEffectorForces).
    #[test]
    fn body_torques_match_the_newton_euler_tip_forces() {
        for name in ["ur5", "three_link"] {
            let r = load(name).unwrap();
            let n = r.dof();
            let mut ws = r.workspace();
            let q: Vec<f64> = (0..n).map(|i| 0.2 * i as f64 - 0.4).collect();
            let f = Vector6::new(1.0, -0.5, 0.25, 3.0, -2.0, 1.0);
            let mut tau = vec![0.0; n];
            r.joint_torques_into(&mut ws, &q, &f, Frame::Body, &mut tau).unwrap();
            let rnea = r
                .end_effector_forces(&q, &crate::rigid::Wrench::from_vector(&f))
                .unwrap();
            for (a, b) in tau.iter().zip(rnea.iter()) {
                assert_relative_eq!(*a, *b, epsilon = 1e-10, max_relative = 1e-10);
            }
        }
    }

    #[test]
    fn refuses_a_nan_wrench_and_a_short_output() {
        let r = load("ur5").unwrap();
        let mut ws = r.workspace();
        let mut tau = [0.0; 6];
        let nan = Vector6::new(f64::NAN, 0.0, 0.0, 0.0, 0.0, 0.0);
        assert!(r
            .joint_torques_into(&mut ws, &[0.0; 6], &nan, Frame::Space, &mut tau)
            .is_err());
        let f = Vector6::repeat(1.0);
        assert!(r
            .joint_torques_into(&mut ws, &[0.0; 6], &f, Frame::Space, &mut tau[..5])
            .is_err());
    }
}
