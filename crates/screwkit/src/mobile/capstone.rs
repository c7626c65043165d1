//! The mobile-manipulation capstone of the *Modern Robotics* course (MR §13.5 and the course's
//! "Capstone Project"): the KUKA youBot picks a cube up and puts it down.
//!
//! Three pieces, named as in the course: [`next_state`] (the kinematic simulator: wheel and joint
//! speeds in, the next configuration out), [`trajectory_generator`] (the end-effector reference
//! for the pick and place, eight segments) and [`feedback_control`] (the feedforward-plus-PI
//! task-space law of MR eq. 11.16). [`simulate`] runs them together.
//!
//! A configuration has 3 + n + m values: chassis (φ, x, y), the arm's n joints, the base's m
//! wheel angles; speeds have m + n values, wheels first (the columns of J_e). For the youBot,
//! 12 and 9.

use crate::error::{Error, Result};
use crate::mobile::base::{positive, WheeledBase};
use crate::mobile::manipulator::MobileManipulator;
use crate::rigid::{Se3, So3, Twist};
use nalgebra::{DVector, Matrix4, Matrix6, Vector3, Vector6};

/// The youBot's wheel radius r (m).
pub const YOUBOT_WHEEL_RADIUS: f64 = 0.0475;
/// Half the youBot's wheelbase, l (m): front and rear axles at x_b = ±l.
pub const YOUBOT_HALF_LENGTH: f64 = 0.235;
/// Half the youBot's track, w (m): left and right wheels at y_b = ±w.
pub const YOUBOT_HALF_WIDTH: f64 = 0.15;
/// Height of the youBot's chassis frame {b} above the floor (m).
pub const YOUBOT_CHASSIS_HEIGHT: f64 = 0.0963;

/// The spacing (s) of the course's trajectory and simulation rows when k = 1.
pub const TRAJECTORY_DT: f64 = 0.01;

/// Default absolute tolerance on singular values in the pseudo-inverse of J_e for
/// [`feedback_control`]: directions with a smaller singular value get no speed, which keeps the
/// wheel and joint speeds bounded near singularities.
pub const CAPSTONE_PINV_TOLERANCE: f64 = 1e-4;

/// The youBot of the capstone: mecanum base (r = 0.0475, l = 0.235, w = 0.15), chassis 0.0963 m
/// up, T_b0 = (I, (0.1662, 0, 0.0026)), M_0e = (I, (0.033, 0, 0.6546)) and the five body screws
/// B₁ = (0, 0, 1, 0, 0.033, 0), B₂ = (0, −1, 0, −0.5076, 0, 0), B₃ = (0, −1, 0, −0.3526, 0, 0),
/// B₄ = (0, −1, 0, −0.2176, 0, 0), B₅ = (0, 0, 1, 0, 0, 0) (the course's capstone page).
///
/// # Panics
/// Never: the base's dimensions are positive constants, which [`WheeledBase::mecanum`] accepts.
///
/// # Example
/// ```
/// let youbot = screwkit::mobile::capstone::youbot();
/// assert_eq!(youbot.jacobian(&[0.0; 5]).unwrap().shape(), (6, 9));
/// ```
#[must_use]
pub fn youbot() -> MobileManipulator {
    let at = |x: f64, z: f64| Se3::from_parts(So3::identity(), Vector3::new(x, 0.0, z));
    let b = |w: [f64; 3], v: [f64; 3]| Twist::new(Vector3::from(w), Vector3::from(v));
    MobileManipulator {
        base: WheeledBase::mecanum(YOUBOT_WHEEL_RADIUS, YOUBOT_HALF_LENGTH, YOUBOT_HALF_WIDTH)
            .expect("the youBot's dimensions are positive"),
        t_b0: at(0.1662, 0.0026),
        m_0e: at(0.033, 0.6546),
        b_list: vec![
            b([0.0, 0.0, 1.0], [0.0, 0.033, 0.0]),
            b([0.0, -1.0, 0.0], [-0.5076, 0.0, 0.0]),
            b([0.0, -1.0, 0.0], [-0.3526, 0.0, 0.0]),
            b([0.0, -1.0, 0.0], [-0.2176, 0.0, 0.0]),
            b([0.0, 0.0, 1.0], [0.0, 0.0, 0.0]),
        ],
        chassis_height: YOUBOT_CHASSIS_HEIGHT,
    }
}

fn check_len(what: &'static str, x: &[f64], n: usize, meaning: &str) -> Result<()> {
    if x.len() != n {
        return Err(Error::Shape {
            what,
            expected: format!("({n},): {meaning}"),
            got: format!("({},)", x.len()),
        });
    }
    crate::ensure_finite(what, x)
}

impl MobileManipulator {
    fn config_meaning(&self) -> String {
        format!(
            "chassis (φ, x, y), {} arm joints, {} wheels",
            self.n_joints(),
            self.base.n_wheels()
        )
    }

    /// Splits a configuration into chassis q, arm θ and wheels.
    fn split<'a>(&self, config: &'a [f64]) -> Result<(Vector3<f64>, &'a [f64], &'a [f64])> {
        let n = self.n_joints();
        check_len("config", config, 3 + n + self.base.n_wheels(), &self.config_meaning())?;
        Ok((
            Vector3::new(config[0], config[1], config[2]),
            &config[3..3 + n],
            &config[3 + n..],
        ))
    }

    /// X = T_se of a full configuration (chassis, arm, wheels).
    ///
    /// # Errors
    /// [`Error::Shape`] unless `config` has 3 + n + m values; [`Error::NonFinite`] for NaN.
    ///
    /// # Example
    /// ```
    /// use nalgebra::Vector3;
    /// let youbot = screwkit::mobile::capstone::youbot();
    /// let x = youbot.end_effector_of(&[0.0; 12]).unwrap();
    /// assert_eq!(x, youbot.end_effector(&Vector3::zeros(), &[0.0; 5]).unwrap());
    /// ```
    pub fn end_effector_of(&self, config: &[f64]) -> Result<Se3> {
        let (q, theta, _) = self.split(config)?;
        self.end_effector(&q, theta)
    }
}

/// NextState: the configuration after `dt` seconds at the given speeds, each clamped to
/// ±`max_speed` (rad/s): joints and wheels by a first-order Euler step, the chassis by exact
/// odometry of the wheel increments u·dt (MR §13.4).
///
/// Shapes: `config` (3 + n + m,) = chassis (φ, x, y), arm, wheels; `speeds` (m + n,) = wheels,
/// then arm joints. For the youBot 12 and 9.
///
/// # Errors
/// [`Error::Shape`] for wrong lengths; [`Error::NonFinite`] for NaN;
/// [`Error::InvalidArgument`] unless dt > 0 and max_speed ≥ 0.
///
/// # Example
/// ```
/// use screwkit::mobile::capstone::{next_state, youbot};
/// // The course's test: all wheels at 10 rad/s for 1 s drive the chassis 0.475 m forward.
/// let robot = youbot();
/// let mut config = vec![0.0; 12];
/// for _ in 0..100 {
///     config = next_state(&robot, &config, &[10.0, 10.0, 10.0, 10.0, 0.0, 0.0, 0.0, 0.0, 0.0], 0.01, 20.0).unwrap();
/// }
/// approx::assert_relative_eq!(config[1], 0.475, epsilon = 1e-12);
/// ```
pub fn next_state(
    robot: &MobileManipulator,
    config: &[f64],
    speeds: &[f64],
    dt: f64,
    max_speed: f64,
) -> Result<Vec<f64>> {
    let (q, theta, wheels) = robot.split(config)?;
    let (m, n) = (robot.base.n_wheels(), robot.n_joints());
    check_len("speeds", speeds, m + n, "wheel speeds, then arm joint speeds")?;
    positive("dt", dt)?;
    if max_speed.is_nan() || max_speed < 0.0 {
        return Err(Error::InvalidArgument {
            what: "max_speed",
            reason: format!("must be non-negative, got {max_speed}"),
        });
    }
    let clamped: Vec<f64> = speeds.iter().map(|s| s.clamp(-max_speed, max_speed)).collect();
    let dwheels: Vec<f64> = clamped[..m].iter().map(|u| u * dt).collect();
    let q_next = robot.base.odometry(&q, &dwheels)?;
    let mut out = Vec::with_capacity(config.len());
    out.extend(q_next.iter());
    out.extend(theta.iter().zip(&clamped[m..]).map(|(t, s)| t + s * dt));
    out.extend(wheels.iter().zip(&dwheels).map(|(w, d)| w + d));
    Ok(out)
}

/// How long the segments of [`trajectory_generator`] take.
///
/// A move takes max(`min_move_time`, distance / `linear_speed`, angle / `angular_speed`), rounded
/// up to a multiple of [`TRAJECTORY_DT`]; opening or closing the gripper takes `gripper_time`
/// (the course's gripper needs 0.625 s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Timing {
    /// Average end-effector speed of a move (m/s).
    pub linear_speed: f64,
    /// Average end-effector angular speed of a move (rad/s).
    pub angular_speed: f64,
    /// The shortest move (s).
    pub min_move_time: f64,
    /// Time to open or close the gripper (s).
    pub gripper_time: f64,
}

impl Default for Timing {
    /// 0.25 m/s, 0.5 rad/s, moves of at least 1 s, 0.63 s for the gripper.
    fn default() -> Self {
        Timing {
            linear_speed: 0.25,
            angular_speed: 0.5,
            min_move_time: 1.0,
            gripper_time: 0.63,
        }
    }
}

impl Timing {
    fn check(&self) -> Result<()> {
        positive("linear_speed", self.linear_speed)?;
        positive("angular_speed", self.angular_speed)?;
        positive("min_move_time", self.min_move_time)?;
        positive("gripper_time", self.gripper_time)
    }

    fn steps(t: f64) -> usize {
        // Rounded up to the grid, with slack for rounding in t itself.
        let s = (t / TRAJECTORY_DT - 1e-9).ceil().max(1.0);
        // s is a small positive integer (a few thousand at most for any sensible motion).
        #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
        let s = s as usize;
        s
    }

    /// The number of 0.01 s steps of a move from a to b.
    fn move_steps(&self, a: &Se3, b: &Se3) -> usize {
        let d = (b.translation() - a.translation()).norm();
        let angle = (*a.rotation()).inverse() * *b.rotation();
        let t = self
            .min_move_time
            .max(d / self.linear_speed)
            .max(angle.angle() / self.angular_speed);
        Self::steps(t)
    }
}

/// The quintic time scaling s(τ) = 10τ³ − 15τ⁴ + 6τ⁵ (MR §9.2.2), zero velocity and
/// acceleration at both ends.
fn quintic(tau: f64) -> f64 {
    tau * tau * tau * (10.0 + tau * (-15.0 + 6.0 * tau))
}

/// A row of the course's CSV: r11, r12, r13, r21, r22, r23, r31, r32, r33, px, py, pz, gripper.
fn row(x: &Se3, gripper: f64) -> [f64; 13] {
    let r = x.rotation().matrix();
    let p = x.translation();
    [
        r[(0, 0)],
        r[(0, 1)],
        r[(0, 2)],
        r[(1, 0)],
        r[(1, 1)],
        r[(1, 2)],
        r[(2, 0)],
        r[(2, 1)],
        r[(2, 2)],
        p[0],
        p[1],
        p[2],
        gripper,
    ]
}

/// The pose of a row of the course's CSV (the inverse of the row layout of
/// [`trajectory_generator`]).
///
/// # Errors
/// [`Error::NotARotation`] when the 3 × 3 block is not a rotation to `tol`.
///
/// # Example
/// ```
/// use screwkit::mobile::capstone::row_pose;
/// let row = [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.5, 0.0, 0.2, 1.0];
/// assert_eq!(row_pose(&row, 1e-6).unwrap().translation()[0], 0.5);
/// ```
pub fn row_pose(row: &[f64; 13], tol: f64) -> Result<Se3> {
    let m = Matrix4::new(
        row[0], row[1], row[2], row[9], row[3], row[4], row[5], row[10], row[6], row[7], row[8], row[11], 0.0, 0.0,
        0.0, 1.0,
    );
    Se3::from_matrix("trajectory row", &m, tol)
}

/// TrajectoryGenerator: the end-effector reference for the pick and place, as rows of the
/// course's CSV (r11, r12, r13, r21, r22, r23, r31, r32, r33, px, py, pz, gripper), k rows per
/// [`TRAJECTORY_DT`].
///
/// The eight segments: (1) from `tse_initial` to the standoff above the cube,
/// T_sc,initial·T_ce,standoff; (2) down to the grasp, T_sc,initial·T_ce,grasp; (3) close the
/// gripper (state 1); (4) back up to the standoff; (5) to the standoff above the goal,
/// T_sc,final·T_ce,standoff; (6) down to T_sc,final·T_ce,grasp; (7) open the gripper (state 0);
/// (8) back up. Each move follows the screw path X(s) = X_start exp(log(X_start⁻¹X_end) s) with
/// the quintic time scaling (MR §9.2.2), timed by `timing`. The first row is `tse_initial`; each
/// segment adds its rows after its start, ending exactly on its end pose.
///
/// # Errors
/// [`Error::InvalidArgument`] for k = 0 or bad timing.
///
/// # Example
/// ```
/// use screwkit::mobile::capstone::{trajectory_generator, Timing};
/// use screwkit::rigid::Se3;
/// let rows = trajectory_generator(&Se3::identity(), &Se3::identity(), &Se3::identity(),
///                                 &Se3::identity(), &Se3::identity(), 1, &Timing::default()).unwrap();
/// // Eight segments of which six moves of 1 s and two gripper actions of 0.63 s, plus the first row.
/// assert_eq!(rows.len(), 1 + 6 * 100 + 2 * 63);
/// ```
pub fn trajectory_generator(
    tse_initial: &Se3,
    tsc_initial: &Se3,
    tsc_final: &Se3,
    tce_grasp: &Se3,
    tce_standoff: &Se3,
    k: usize,
    timing: &Timing,
) -> Result<Vec<[f64; 13]>> {
    if k == 0 {
        return Err(Error::InvalidArgument {
            what: "k",
            reason: "at least one reference configuration per 0.01 s".to_string(),
        });
    }
    timing.check()?;
    let standoff_1 = *tsc_initial * *tce_standoff;
    let grasp_1 = *tsc_initial * *tce_grasp;
    let standoff_2 = *tsc_final * *tce_standoff;
    let grasp_2 = *tsc_final * *tce_grasp;
    // (start, end, gripper during the segment, is a gripper action)
    let segments = [
        (*tse_initial, standoff_1, 0.0, false),
        (standoff_1, grasp_1, 0.0, false),
        (grasp_1, grasp_1, 1.0, true),
        (grasp_1, standoff_1, 1.0, false),
        (standoff_1, standoff_2, 1.0, false),
        (standoff_2, grasp_2, 1.0, false),
        (grasp_2, grasp_2, 0.0, true),
        (grasp_2, standoff_2, 0.0, false),
    ];
    let mut rows = vec![row(tse_initial, 0.0)];
    for (a, b, gripper, is_gripper) in segments {
        let steps = k * if is_gripper {
            Timing::steps(timing.gripper_time)
        } else {
            timing.move_steps(&a, &b)
        };
        let log = (a.inverse() * b).log();
        for i in 1..=steps {
            let s = quintic(i as f64 / steps as f64);
            let x = if i == steps { b } else { a * Se3::exp(&(log * s)) };
            rows.push(row(&x, gripper));
        }
    }
    Ok(rows)
}

/// The output of [`feedback_control`].
#[derive(Debug, Clone, PartialEq)]
pub struct Control {
    /// The commanded end-effector twist V(t) in {e}.
    pub v: Vector6<f64>,
    /// The wheel and joint speeds (u, θ̇) = J_e⁺ V, wheels first.
    pub speeds: DVector<f64>,
    /// X_err = log(X⁻¹X_d)∨, the error twist in {e}.
    pub x_err: Vector6<f64>,
    /// The running integral of X_err after this step: the `integral` passed in plus X_err·dt.
    pub integral: Vector6<f64>,
}

/// FeedbackControl: the task-space feedforward-plus-PI law (MR eq. 11.16, §13.5)
/// V = [Ad_{X⁻¹X_d}] V_d + K_p X_err + K_i ∫X_err dt, with V_d = log(X_d⁻¹X_d,next)∨ / Δt, and the
/// wheel and joint speeds J_e⁺(θ) V (pseudo-inverse with singular values below `pinv_tol` cut).
///
/// `config` gives θ for J_e (its chassis and wheels are not used; X is passed separately, as in
/// the course); `integral` is the running ∫X_err dt before this step (zero at the start).
///
/// # Errors
/// [`Error::Shape`] for a wrong `config` length; [`Error::NonFinite`] for NaN;
/// [`Error::InvalidArgument`] unless dt > 0 and `pinv_tol` ≥ 0.
///
/// # Example
/// ```
/// use nalgebra::{Matrix6, Vector6};
/// use screwkit::mobile::capstone::{feedback_control, youbot, CAPSTONE_PINV_TOLERANCE};
/// let robot = youbot();
/// let config = [0.0, 0.0, 0.0, 0.0, 0.0, 0.2, -1.6, 0.0, 0.0, 0.0, 0.0, 0.0];
/// let x = robot.end_effector_of(&config).unwrap();
/// // X_d = X_d,next = X: no error, no feedforward, no motion.
/// let c = feedback_control(&robot, &config, &x, &x, &x, &Matrix6::identity(), &Matrix6::zeros(), 0.01,
///                          &Vector6::zeros(), CAPSTONE_PINV_TOLERANCE).unwrap();
/// assert!(c.speeds.norm() < 1e-12);
/// ```
#[allow(clippy::too_many_arguments)]
pub fn feedback_control(
    robot: &MobileManipulator,
    config: &[f64],
    x: &Se3,
    xd: &Se3,
    xd_next: &Se3,
    kp: &Matrix6<f64>,
    ki: &Matrix6<f64>,
    dt: f64,
    integral: &Vector6<f64>,
    pinv_tol: f64,
) -> Result<Control> {
    let (_, theta, _) = robot.split(config)?;
    positive("dt", dt)?;
    crate::ensure_finite("Kp", kp.as_slice())?;
    crate::ensure_finite("Ki", ki.as_slice())?;
    crate::ensure_finite("integral", integral.as_slice())?;
    if !(pinv_tol.is_finite() && pinv_tol >= 0.0) {
        return Err(Error::InvalidArgument {
            what: "pinv_tol",
            reason: format!("must be finite and non-negative, got {pinv_tol}"),
        });
    }
    let x_inv_xd = x.inverse() * *xd;
    let x_err = x_inv_xd.log().to_vector();
    let vd = (xd.inverse() * *xd_next).log().to_vector() / dt;
    let integral = integral + x_err * dt;
    let v = x_inv_xd.adjoint() * vd + kp * x_err + ki * integral;
    let j = robot.jacobian(theta)?;
    crate::ensure_finite("V", v.as_slice())?;
    let pinv = crate::linalg::svd("J_e", &j, true, true)?
        .pseudo_inverse(pinv_tol)
        .map_err(|e| Error::InvalidArgument {
            what: "pinv_tol",
            reason: format!("no pseudo-inverse of J_e: {e}"),
        })?;
    let speeds = pinv * DVector::from_column_slice(v.as_slice());
    Ok(Control {
        v,
        speeds,
        x_err,
        integral,
    })
}

/// The result of [`simulate`].
#[derive(Debug, Clone, PartialEq)]
pub struct Simulation {
    /// One row per reference row: the configuration (3 + n + m) and the gripper state, the
    /// course's CSV for its simulator (for the youBot, 13 values).
    pub configs: Vec<Vec<f64>>,
    /// X_err at every control step (one fewer than `configs`).
    pub x_errs: Vec<Vector6<f64>>,
}

/// Runs the capstone loop: for each consecutive pair of reference rows (X_d, X_d,next), compute X
/// from the configuration, the speeds by [`feedback_control`], and the next configuration by
/// [`next_state`] over `dt` (the spacing of the rows: [`TRAJECTORY_DT`] / k). The gripper state
/// of each configuration row is that of its reference row.
///
/// # Errors
/// [`Error::InvalidArgument`] for fewer than two rows; the errors of the three pieces.
///
/// # Example
/// ```
/// use nalgebra::Matrix6;
/// use screwkit::mobile::capstone::{simulate, youbot, CAPSTONE_PINV_TOLERANCE};
/// let robot = youbot();
/// let config = [0.0, 0.0, 0.0, 0.0, 0.0, 0.2, -1.6, 0.0, 0.0, 0.0, 0.0, 0.0];
/// let x = robot.end_effector_of(&config).unwrap().to_matrix();
/// let r = [x[(0, 0)], x[(0, 1)], x[(0, 2)], x[(1, 0)], x[(1, 1)], x[(1, 2)], x[(2, 0)], x[(2, 1)], x[(2, 2)],
///          x[(0, 3)], x[(1, 3)], x[(2, 3)], 0.0];
/// let sim = simulate(&robot, &config, &[r, r, r], &Matrix6::identity(), &Matrix6::zeros(), 0.01, 20.0,
///                    CAPSTONE_PINV_TOLERANCE).unwrap();
/// assert_eq!((sim.configs.len(), sim.x_errs.len()), (3, 2));
/// ```
#[allow(clippy::too_many_arguments)]
pub fn simulate(
    robot: &MobileManipulator,
    config: &[f64],
    reference: &[[f64; 13]],
    kp: &Matrix6<f64>,
    ki: &Matrix6<f64>,
    dt: f64,
    max_speed: f64,
    pinv_tol: f64,
) -> Result<Simulation> {
    robot.split(config)?;
    if reference.len() < 2 {
        return Err(Error::InvalidArgument {
            what: "reference",
            reason: format!("at least two rows are needed, got {}", reference.len()),
        });
    }
    // A loose tolerance: the rows come from CSV files with a few decimals.
    let poses = reference
        .iter()
        .map(|r| {
            crate::ensure_finite("reference", r)?;
            row_pose(r, 1e-3)
        })
        .collect::<Result<Vec<_>>>()?;
    let mut current = config.to_vec();
    let mut integral = Vector6::zeros();
    let with_gripper = |c: &[f64], g: f64| {
        let mut row = c.to_vec();
        row.push(g);
        row
    };
    let mut configs = vec![with_gripper(&current, reference[0][12])];
    let mut x_errs = Vec::with_capacity(reference.len() - 1);
    for i in 0..reference.len() - 1 {
        let x = robot.end_effector_of(&current)?;
        let c = feedback_control(
            robot,
            &current,
            &x,
            &poses[i],
            &poses[i + 1],
            kp,
            ki,
            dt,
            &integral,
            pinv_tol,
        )?;
        integral = c.integral;
        x_errs.push(c.x_err);
        current = next_state(robot, &current, c.speeds.as_slice(), dt, max_speed)?;
        configs.push(with_gripper(&current, reference[i + 1][12]));
    }
    Ok(Simulation { configs, x_errs })
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn run(speeds: [f64; 9]) -> Vec<f64> {
        let robot = youbot();
        let mut c = vec![0.0; 12];
        for _ in 0..100 {
            c = next_state(&robot, &c, &speeds, 0.01, 5.0).unwrap();
        }
        c
    }

    #[test]
    fn next_state_reproduces_the_course_tests_with_clamping() {
        // The course: u = (10, 10, 10, 10) for 1 s gives x = 0.475; here clamped to 5 rad/s: 0.2375.
        let c = run([10.0, 10.0, 10.0, 10.0, 0.0, 0.0, 0.0, 0.0, 0.0]);
        assert_relative_eq!(c[1], 0.2375, epsilon = 1e-12);
        // u = (−10, 10, −10, 10): sideways.
        let c = run([-10.0, 10.0, -10.0, 10.0, 0.0, 0.0, 0.0, 0.0, 0.0]);
        assert_relative_eq!(c[2], 0.2375, epsilon = 1e-12);
        // u = (−10, 10, 10, −10): a turn in place by r·u/(l + w)·t = 0.0475·5/0.385.
        let c = run([-10.0, 10.0, 10.0, -10.0, 1.0, 0.0, 0.0, 0.0, 0.0]);
        assert_relative_eq!(c[0], 0.0475 * 5.0 / 0.385, epsilon = 1e-12);
        assert_relative_eq!(c[3], 1.0, epsilon = 1e-12); // joint 1 at 1 rad/s
        assert_relative_eq!(c[8], -5.0, epsilon = 1e-12); // wheel 1
    }

    #[test]
    fn feedforward_alone_follows_a_reference_exactly_at_first_order() {
        // Kp = Ki = 0 and X = X_d: V = V_d and J_e speeds reproduce it (J_e has full row rank).
        let robot = youbot();
        let config = [0.1, 0.2, -0.1, 0.3, -0.4, 0.5, -1.2, 0.2, 0.0, 0.0, 0.0, 0.0];
        let x = robot.end_effector_of(&config).unwrap();
        let vd = Twist::from_vector(&Vector6::new(0.1, -0.2, 0.05, 0.3, 0.1, -0.2));
        let xd_next = x * Se3::exp(&(vd * 0.01));
        let z = Matrix6::zeros();
        let c = feedback_control(&robot, &config, &x, &x, &xd_next, &z, &z, 0.01, &Vector6::zeros(), 1e-4).unwrap();
        assert_relative_eq!(c.v, vd.to_vector(), epsilon = 1e-12);
        let j = robot.jacobian(&config[3..8]).unwrap();
        assert_relative_eq!(
            j * &c.speeds,
            DVector::from_column_slice(vd.to_vector().as_slice()),
            epsilon = 1e-10
        );
    }
}

#[cfg(test)]
mod course_tests {
    use super::*;
    use approx::assert_relative_eq;
    use nalgebra::DMatrix;

    /// The course's FeedbackControl test (Capstone Project page), Kp = Ki = 0 and Kp = I; its
    /// published numbers carry three decimals, and its X is FK of the configuration rounded.
    #[test]
    fn feedback_control_matches_the_course_page() {
        let robot = youbot();
        let config = [0.0, 0.0, 0.0, 0.0, 0.0, 0.2, -1.6, 0.0, 0.0, 0.0, 0.0, 0.0];
        let m = |r: [f64; 12]| {
            Se3::from_matrix_unchecked(&Matrix4::new(
                r[0], r[1], r[2], r[3], r[4], r[5], r[6], r[7], r[8], r[9], r[10], r[11], 0.0, 0.0, 0.0, 1.0,
            ))
        };
        let xd = m([0.0, 0.0, 1.0, 0.5, 0.0, 1.0, 0.0, 0.0, -1.0, 0.0, 0.0, 0.5]);
        let xd_next = m([0.0, 0.0, 1.0, 0.6, 0.0, 1.0, 0.0, 0.0, -1.0, 0.0, 0.0, 0.3]);
        let x = robot.end_effector_of(&config).unwrap();
        let published_x = m([0.170, 0.0, 0.985, 0.387, 0.0, 1.0, 0.0, 0.0, -0.985, 0.0, 0.170, 0.570]);
        assert_relative_eq!(x.to_matrix(), published_x.to_matrix(), epsilon = 1e-3);
        let z = Matrix6::zeros();
        let c = feedback_control(
            &robot,
            &config,
            &x,
            &xd,
            &xd_next,
            &z,
            &z,
            0.01,
            &Vector6::zeros(),
            1e-4,
        )
        .unwrap();
        assert_relative_eq!(c.v, Vector6::new(0.0, 0.0, 0.0, 21.409, 0.0, 6.455), epsilon = 1e-3);
        assert_relative_eq!(
            c.x_err,
            Vector6::new(0.0, 0.171, 0.0, 0.080, 0.0, 0.107),
            epsilon = 1e-3
        );
        let speeds = DVector::from_vec(vec![157.2, 157.2, 157.2, 157.2, 0.0, -652.9, 1398.6, -745.7, 0.0]);
        assert_relative_eq!(c.speeds, speeds, epsilon = 0.1);
        let i = Matrix6::identity();
        let c = feedback_control(
            &robot,
            &config,
            &x,
            &xd,
            &xd_next,
            &i,
            &z,
            0.01,
            &Vector6::zeros(),
            1e-4,
        )
        .unwrap();
        assert_relative_eq!(c.v, Vector6::new(0.0, 0.171, 0.0, 21.488, 0.0, 6.562), epsilon = 1e-3);
        let j = robot.jacobian(&config[3..8]).unwrap();
        #[rustfmt::skip]
        let published = DMatrix::from_row_slice(6, 9, &[
            0.030, -0.030, -0.030, 0.030, -0.985, 0.0, 0.0, 0.0, 0.0,
            0.0, 0.0, 0.0, 0.0, 0.0, -1.0, -1.0, -1.0, 0.0,
            -0.005, 0.005, 0.005, -0.005, 0.170, 0.0, 0.0, 0.0, 1.0,
            0.002, 0.002, 0.002, 0.002, 0.0, -0.240, -0.214, -0.218, 0.0,
            -0.024, 0.024, 0.0, 0.0, 0.221, 0.0, 0.0, 0.0, 0.0,
            0.012, 0.012, 0.012, 0.012, 0.0, -0.288, -0.135, 0.0, 0.0,
        ]);
        assert_relative_eq!(j, published, epsilon = 1e-3);
    }
}
