//! Mobile manipulation (MR §13.5): a wheeled base carrying an arm, and the Jacobian
//! J_e = [J_base J_arm] from wheel and joint speeds to the end-effector twist.

use crate::error::{Error, Result};
use crate::fk::fk_body;
use crate::mobile::base::WheeledBase;
use crate::rigid::{Se3, So3, Twist};
use crate::velocity::jacobian_body_into;
use nalgebra::{DMatrix, Matrix6xX, Vector3};

/// A mobile manipulator: a base, the fixed offset T_b0 of the arm's base frame {0} in the chassis
/// frame {b}, the arm's home pose M_0e and body screws B_i (in {e}), and the height of {b} above
/// the floor (MR §13.5).
#[derive(Debug, Clone, PartialEq)]
pub struct MobileManipulator {
    /// The wheeled base.
    pub base: WheeledBase,
    /// T_b0: the arm's base frame {0} in the chassis frame {b}.
    pub t_b0: Se3,
    /// M_0e: the end-effector frame {e} in {0} at the arm's home configuration.
    pub m_0e: Se3,
    /// The arm's screw axes in {e} at home, B_1 … B_n.
    pub b_list: Vec<Twist>,
    /// Height z_b of {b} above the floor (m): T_sb(q) = (Rot(z, φ), (x, y, z_b)).
    pub chassis_height: f64,
}

impl MobileManipulator {
    /// A mobile manipulator from its parts (the fields).
    ///
    /// # Errors
    /// [`Error::InvalidArgument`] for an arm without joints or a non-finite height;
    /// [`Error::NonFinite`] for a screw with NaN.
    ///
    /// # Example
    /// ```
    /// let youbot = screwkit::mobile::capstone::youbot();
    /// assert_eq!((youbot.base.n_wheels(), youbot.b_list.len()), (4, 5));
    /// ```
    pub fn new(base: WheeledBase, t_b0: Se3, m_0e: Se3, b_list: Vec<Twist>, chassis_height: f64) -> Result<Self> {
        if b_list.is_empty() {
            return Err(Error::InvalidArgument {
                what: "B_list",
                reason: "the arm needs at least one joint".to_string(),
            });
        }
        for b in &b_list {
            crate::ensure_finite("B_list", b.to_vector().as_slice())?;
        }
        crate::ensure_finite("chassis_height", &[chassis_height])?;
        Ok(MobileManipulator {
            base,
            t_b0,
            m_0e,
            b_list,
            chassis_height,
        })
    }

    /// The number of arm joints n.
    #[must_use]
    pub fn n_joints(&self) -> usize {
        self.b_list.len()
    }

    fn check_arm(&self, theta: &[f64]) -> Result<()> {
        if theta.len() != self.n_joints() {
            return Err(Error::Shape {
                what: "theta",
                expected: format!("({},): one value per arm joint", self.n_joints()),
                got: format!("({},)", theta.len()),
            });
        }
        crate::ensure_finite("theta", theta)
    }

    /// T_sb(q): the chassis frame in the world for q = (φ, x, y) (MR §13.5).
    ///
    /// # Errors
    /// [`Error::NonFinite`] for NaN or infinities.
    ///
    /// # Example
    /// ```
    /// use nalgebra::Vector3;
    /// let youbot = screwkit::mobile::capstone::youbot();
    /// let t_sb = youbot.chassis_pose(&Vector3::new(0.0, 1.0, 2.0)).unwrap();
    /// assert_eq!(*t_sb.translation(), Vector3::new(1.0, 2.0, 0.0963));
    /// ```
    pub fn chassis_pose(&self, q: &Vector3<f64>) -> Result<Se3> {
        crate::ensure_finite("q", q.as_slice())?;
        let rotation = So3::exp(&Vector3::new(0.0, 0.0, q[0]));
        Ok(Se3::from_parts(rotation, Vector3::new(q[1], q[2], self.chassis_height)))
    }

    /// T_0e(θ) = M_0e e^{\[B₁\]θ₁} ⋯ e^{\[Bₙ\]θₙ} (MR eq. 4.16).
    ///
    /// # Errors
    /// [`Error::Shape`] unless θ has n values; [`Error::NonFinite`] for NaN.
    ///
    /// # Example
    /// ```
    /// let youbot = screwkit::mobile::capstone::youbot();
    /// assert_eq!(youbot.arm_pose(&[0.0; 5]).unwrap(), youbot.m_0e);
    /// assert!(youbot.arm_pose(&[0.0; 4]).is_err());
    /// ```
    pub fn arm_pose(&self, theta: &[f64]) -> Result<Se3> {
        self.check_arm(theta)?;
        Ok(fk_body(&self.m_0e, &self.b_list, theta))
    }

    /// X = T_se = T_sb(q) T_b0 T_0e(θ), the end-effector in the world (MR §13.5).
    ///
    /// # Errors
    /// As [`MobileManipulator::arm_pose`] and [`MobileManipulator::chassis_pose`].
    ///
    /// # Example
    /// ```
    /// use nalgebra::Vector3;
    /// let youbot = screwkit::mobile::capstone::youbot();
    /// let x = youbot.end_effector(&Vector3::zeros(), &[0.0; 5]).unwrap();
    /// // Home: 0.1662 + 0.033 ahead of the chassis, 0.0963 + 0.0026 + 0.6546 up.
    /// approx::assert_relative_eq!(*x.translation(), Vector3::new(0.1992, 0.0, 0.7535), epsilon = 1e-12);
    /// ```
    pub fn end_effector(&self, q: &Vector3<f64>, theta: &[f64]) -> Result<Se3> {
        Ok(self.chassis_pose(q)? * self.t_b0 * self.arm_pose(theta)?)
    }

    /// J_e(θ) = [J_base J_arm], 6 × (m + n), in the end-effector frame (MR §13.5):
    /// V_e = J_e (u, θ̇), with J_base = [Ad_{T_0e⁻¹(θ) T_b0⁻¹}] F₆ and J_arm the arm's body Jacobian.
    /// It does not depend on the chassis configuration.
    ///
    /// # Errors
    /// [`Error::Shape`] unless θ has n values; [`Error::NonFinite`] for NaN.
    ///
    /// # Example
    /// ```
    /// let youbot = screwkit::mobile::capstone::youbot();
    /// let j = youbot.jacobian(&[0.0, 0.0, 0.2, -1.6, 0.0]).unwrap();
    /// assert_eq!(j.shape(), (6, 9));
    /// ```
    pub fn jacobian(&self, theta: &[f64]) -> Result<DMatrix<f64>> {
        let t_0e = self.arm_pose(theta)?;
        let t_eb = (self.t_b0 * t_0e).inverse();
        let j_base = DMatrix::from_iterator(6, 6, t_eb.adjoint().iter().copied()) * self.base.f6();
        let n = self.n_joints();
        let mut j_arm = Matrix6xX::zeros(n);
        jacobian_body_into(&self.b_list, theta, &mut j_arm);
        let m = self.base.n_wheels();
        let mut j = DMatrix::zeros(6, m + n);
        j.columns_mut(0, m).copy_from(&j_base);
        j.columns_mut(m, n).copy_from(&j_arm);
        Ok(j)
    }
}
