//! Task-space motion control (MR §11.3): feedforward plus PI on the end-effector pose.

use super::integrate::check_dt;
use crate::error::{ensure_finite, Error, Result};
use crate::model::{Frame, Robot};
use crate::rigid::{Se3, Twist};
use nalgebra::{DVector, Vector6};

/// Below this singular value (relative to the largest) the Jacobian pseudoinverse of
/// [`TaskSpacePi::command`] treats a direction as singular.
pub const PSEUDOINVERSE_TOLERANCE: f64 = 1e-10;

/// Task-space kinematic control, feedforward plus PI (MR eq. 11.16):
/// V_b = [Ad_{X⁻¹X_d}] V_d + K_p X_e + K_i ∫X_e dt, with \[X_e\] = log(X⁻¹ X_d), the
/// end-effector pose X = T_sb(θ), and joint velocities θ̇ = J_b†(θ) V_b. Gains are per twist
/// component (6 each).
#[derive(Debug, Clone, PartialEq)]
pub struct TaskSpacePi {
    /// Proportional gains on (ω, v) of X_e.
    pub kp: [f64; 6],
    /// Integral gains.
    pub ki: [f64; 6],
    /// ∫X_e dt so far.
    pub integral: Vector6<f64>,
}

/// What [`TaskSpacePi::command`] returns.
#[derive(Debug, Clone, PartialEq)]
pub struct TaskSpaceCommand {
    /// The commanded end-effector twist V_b.
    pub v_b: Twist,
    /// The error twist X_e.
    pub x_err: Twist,
    /// The joint velocities θ̇ = J_b† V_b (n).
    pub dq: DVector<f64>,
}

impl TaskSpacePi {
    /// A controller with zero integral.
    #[must_use]
    pub fn new(kp: [f64; 6], ki: [f64; 6]) -> Self {
        TaskSpacePi {
            kp,
            ki,
            integral: Vector6::zeros(),
        }
    }

    /// The command at θ towards the desired pose X_d moving with the body twist V_d (in the
    /// frame of X_d); the integral grows by X_e dt.
    ///
    /// # Errors
    /// As [`Robot::fk`]; [`Error::InvalidArgument`] unless dt > 0.
    ///
    /// # Example
    /// ```
    /// use screwkit::control::TaskSpacePi;
    /// use screwkit::model::load;
    /// use screwkit::rigid::Twist;
    /// let r = load("ur5").unwrap();
    /// let q = [0.1, -1.0, 1.2, -0.5, 0.4, 0.3];
    /// let mut c = TaskSpacePi::new([1.0; 6], [0.0; 6]);
    /// let x_d = r.fk(&q).unwrap();
    /// let out = c.command(&r, &q, &x_d, &Twist::default(), 0.01).unwrap();
    /// assert!(out.dq.norm() < 1e-9); // already there
    /// ```
    pub fn command(&mut self, robot: &Robot, q: &[f64], x_d: &Se3, v_d: &Twist, dt: f64) -> Result<TaskSpaceCommand> {
        check_dt(dt)?;
        ensure_finite("v_d", v_d.to_vector().as_slice())?;
        let x = robot.fk(q)?;
        let rel = x.inverse() * *x_d;
        let x_err = rel.log().to_vector();
        self.integral += x_err * dt;
        let ff = rel.transform_twist(v_d).to_vector();
        let v_b = Vector6::from_fn(|i, _| ff[i] + self.kp[i] * x_err[i] + self.ki[i] * self.integral[i]);
        let j = robot.jacobian(q, Frame::Body)?;
        let s_max = j.singular_values().max();
        let pinv = j
            .pseudo_inverse(PSEUDOINVERSE_TOLERANCE * s_max.max(f64::MIN_POSITIVE))
            .map_err(|e| Error::InvalidArgument {
                what: "q",
                reason: format!("no Jacobian pseudoinverse here: {e}"),
            })?;
        let dq = pinv * v_b;
        Ok(TaskSpaceCommand {
            v_b: Twist::from_vector(&v_b),
            x_err: Twist::from_vector(&x_err),
            dq,
        })
    }
}
