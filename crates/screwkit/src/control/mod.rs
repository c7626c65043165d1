//! Chapter 11: robot control — fixed-step integrators of the forward dynamics, joint-space
//! controllers (PID with gravity compensation, computed torque), task-space feedforward plus PI
//! control, and the simulation loop.

use crate::error::{ensure_finite, Error, Result};
use crate::model::{Frame, Robot};
use crate::rigid::{Se3, Twist, Wrench};
use nalgebra::{DVector, Vector3, Vector6};

/// A fixed-step integrator of θ̈ = FD(θ, θ̇, τ), with τ held constant over the step.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Integrator {
    /// The book library's `EulerStep`: θ ← θ + h θ̇, θ̇ ← θ̇ + h θ̈ (both from the old state).
    Euler,
    /// Semi-implicit (symplectic) Euler: θ̇ ← θ̇ + h θ̈, then θ ← θ + h θ̇ (the new θ̇).
    SemiImplicitEuler,
    /// The classical fourth-order Runge-Kutta method.
    Rk4,
}

impl Integrator {
    /// `"euler"`, `"semi-implicit-euler"` (or `"symplectic-euler"`) or `"rk4"`.
    ///
    /// # Errors
    /// [`Error::InvalidArgument`] for any other name.
    ///
    /// # Example
    /// ```
    /// use screwkit::control::Integrator;
    /// assert_eq!(Integrator::from_name("rk4").unwrap(), Integrator::Rk4);
    /// assert!(Integrator::from_name("leapfrog").is_err());
    /// ```
    pub fn from_name(name: &str) -> Result<Self> {
        match name {
            "euler" => Ok(Integrator::Euler),
            "semi-implicit-euler" | "semi_implicit_euler" | "symplectic-euler" => Ok(Integrator::SemiImplicitEuler),
            "rk4" => Ok(Integrator::Rk4),
            _ => Err(Error::InvalidArgument {
                what: "integrator",
                reason: format!("expected \"euler\", \"semi-implicit-euler\" or \"rk4\", got {name:?}"),
            }),
        }
    }
}

fn check_dt(dt: f64) -> Result<()> {
    if dt.is_finite() && dt > 0.0 {
        Ok(())
    } else {
        Err(Error::InvalidArgument {
            what: "dt",
            reason: format!("the time step must be positive and finite, got {dt}"),
        })
    }
}

/// One step of length `dt` of the joint state (`q`, `dq`, updated in place) under the torques
/// `tau` and a tip wrench, by forward dynamics (MR §8.5) and the chosen integrator.
///
/// # Errors
/// As [`Robot::forward_dynamics`]; [`Error::InvalidArgument`] unless dt > 0.
///
/// # Example
/// ```
/// use screwkit::control::{step, Integrator};
/// use screwkit::model::load;
/// use screwkit::rigid::Wrench;
/// use nalgebra::Vector3;
/// let r = load("ur5").unwrap();
/// let (mut q, mut dq) = (vec![0.0; 6], vec![0.0; 6]);
/// let g = Vector3::new(0.0, 0.0, -9.81);
/// let tau = r.gravity_forces(&q, &g).unwrap();
/// step(&r, &mut q, &mut dq, tau.as_slice(), &g, &Wrench::default(), 1e-3, Integrator::Rk4).unwrap();
/// assert!(dq.iter().all(|v| v.abs() < 1e-9)); // held still
/// ```
#[allow(clippy::too_many_arguments)] // the state, the inputs, and how to step
pub fn step(
    robot: &Robot,
    q: &mut [f64],
    dq: &mut [f64],
    tau: &[f64],
    gravity: &Vector3<f64>,
    f_tip: &Wrench,
    dt: f64,
    integrator: Integrator,
) -> Result<()> {
    check_dt(dt)?;
    let fd = |q: &[f64], dq: &[f64]| robot.forward_dynamics(q, dq, tau, gravity, f_tip);
    let n = q.len();
    match integrator {
        Integrator::Euler => {
            let ddq = fd(q, dq)?;
            for i in 0..n {
                q[i] += dt * dq[i];
                dq[i] += dt * ddq[i];
            }
        }
        Integrator::SemiImplicitEuler => {
            let ddq = fd(q, dq)?;
            for i in 0..n {
                dq[i] += dt * ddq[i];
                q[i] += dt * dq[i];
            }
        }
        Integrator::Rk4 => {
            let offset =
                |x: &[f64], k: &[f64], h: f64| -> Vec<f64> { x.iter().zip(k).map(|(a, b)| a + h * b).collect() };
            let a1 = fd(q, dq)?;
            let v1 = dq.to_vec();
            let (q2, v2) = (offset(q, &v1, dt / 2.0), offset(dq, a1.as_slice(), dt / 2.0));
            let a2 = fd(&q2, &v2)?;
            let (q3, v3) = (offset(q, &v2, dt / 2.0), offset(dq, a2.as_slice(), dt / 2.0));
            let a3 = fd(&q3, &v3)?;
            let (q4, v4) = (offset(q, &v3, dt), offset(dq, a3.as_slice(), dt));
            let a4 = fd(&q4, &v4)?;
            for i in 0..n {
                q[i] += dt / 6.0 * (v1[i] + 2.0 * v2[i] + 2.0 * v3[i] + v4[i]);
                dq[i] += dt / 6.0 * (a1[i] + 2.0 * a2[i] + 2.0 * a3[i] + a4[i]);
            }
        }
    }
    Ok(())
}

/// A desired joint trajectory at the control rate: rows k = 0, 1, … of θ_d, θ̇_d, θ̈_d (n each,
/// flat); a controller asked about a step beyond the last row holds the last row.
#[derive(Debug, Clone, PartialEq)]
pub struct Reference {
    n: usize,
    q: Vec<f64>,
    dq: Vec<f64>,
    ddq: Vec<f64>,
}

impl Reference {
    /// A reference of rows of n; `dq` and `ddq` default to zero (a set point).
    ///
    /// # Errors
    /// [`Error::Shape`] for lengths that are not the same whole number (≥ 1) of rows;
    /// [`Error::NonFinite`].
    ///
    /// # Example
    /// ```
    /// use screwkit::control::Reference;
    /// let r = Reference::new(2, vec![0.0, 1.0, 0.5, 1.5], None, None).unwrap();
    /// assert_eq!(r.rows(), 2);
    /// assert_eq!(r.row(7).0, &[0.5, 1.5]);
    /// ```
    pub fn new(n: usize, q: Vec<f64>, dq: Option<Vec<f64>>, ddq: Option<Vec<f64>>) -> Result<Self> {
        let rows = q.len().checked_div(n).unwrap_or(0);
        if rows == 0 || q.len() != rows * n {
            return Err(Error::Shape {
                what: "q_d",
                expected: format!("(steps, {n})"),
                got: format!("{} values", q.len()),
            });
        }
        let dq = dq.unwrap_or_else(|| vec![0.0; q.len()]);
        let ddq = ddq.unwrap_or_else(|| vec![0.0; q.len()]);
        for (what, x) in [("q_d", &q), ("dq_d", &dq), ("ddq_d", &ddq)] {
            if x.len() != q.len() {
                return Err(Error::Shape {
                    what,
                    expected: format!("({rows}, {n}) like q_d"),
                    got: format!("{} values", x.len()),
                });
            }
            ensure_finite(what, x)?;
        }
        Ok(Reference { n, q, dq, ddq })
    }

    /// The number of rows.
    #[must_use]
    pub fn rows(&self) -> usize {
        self.q.len() / self.n
    }

    /// Row k (the last row beyond the end) of θ_d, θ̇_d, θ̈_d.
    #[must_use]
    pub fn row(&self, k: usize) -> (&[f64], &[f64], &[f64]) {
        let k = k.min(self.rows() - 1);
        let r = k * self.n..(k + 1) * self.n;
        (&self.q[r.clone()], &self.dq[r.clone()], &self.ddq[r])
    }
}

/// A feedback law τ(k, t, θ, θ̇) called once per control step (`Send`, so a simulation can run
/// on another thread).
pub trait Controller: Send {
    /// Writes the torques for step k at time t and state (θ, θ̇) into `tau` (n); `dt` is the
    /// control period, for integral terms.
    ///
    /// # Errors
    /// Whatever the law's model computations return.
    fn torque(&mut self, k: usize, t: f64, q: &[f64], dq: &[f64], dt: f64, tau: &mut [f64]) -> Result<()>;
}

/// Per-joint gains K_p, K_i, K_d (diagonal gain matrices, n each).
#[derive(Debug, Clone, PartialEq)]
pub struct Gains {
    /// Proportional gains.
    pub kp: Vec<f64>,
    /// Integral gains.
    pub ki: Vec<f64>,
    /// Derivative gains.
    pub kd: Vec<f64>,
}

impl Gains {
    fn check(&self, n: usize) -> Result<()> {
        for (what, g) in [("kp", &self.kp), ("ki", &self.ki), ("kd", &self.kd)] {
            if g.len() != n {
                return Err(Error::Shape {
                    what,
                    expected: format!("({n},)"),
                    got: format!("({},)", g.len()),
                });
            }
            ensure_finite(what, g)?;
        }
        Ok(())
    }
}

fn check_reference(reference: &Reference, n: usize) -> Result<()> {
    if reference.n == n {
        Ok(())
    } else {
        Err(Error::Shape {
            what: "q_d",
            expected: format!("rows of {n} joints"),
            got: format!("rows of {}", reference.n),
        })
    }
}

/// PID control with gravity compensation (MR eq. 11.36 with the feedforward g̃(θ)):
/// τ = K_p θ_e + K_i ∫θ_e dt + K_d θ̇_e + g̃(θ), θ_e = θ_d − θ, with the gravity model of
/// `model` (none: plain PID). The integral is accumulated by rectangles, ∫θ_e ← ∫θ_e + θ_e dt,
/// before it is used.
#[derive(Debug, Clone)]
pub struct Pid<'a> {
    gains: Gains,
    reference: Reference,
    model: Option<(&'a Robot, Vector3<f64>)>,
    integral: Vec<f64>,
}

impl<'a> Pid<'a> {
    /// A PID controller tracking `reference`, with gravity compensation from `model` (a robot
    /// model and its gravity) if given.
    ///
    /// # Errors
    /// [`Error::Shape`] for gains or a reference of the wrong size.
    ///
    /// # Example
    /// ```
    /// use screwkit::control::{Controller, Gains, Pid, Reference};
    /// let gains = Gains { kp: vec![10.0], ki: vec![0.0], kd: vec![1.0] };
    /// let mut pid = Pid::new(gains, Reference::new(1, vec![1.0], None, None).unwrap(), None).unwrap();
    /// let mut tau = [0.0];
    /// pid.torque(0, 0.0, &[0.5], &[0.0], 0.01, &mut tau).unwrap();
    /// assert_eq!(tau[0], 5.0);
    /// ```
    pub fn new(gains: Gains, reference: Reference, model: Option<(&'a Robot, Vector3<f64>)>) -> Result<Self> {
        let n = reference.n;
        gains.check(n)?;
        if let Some((r, g)) = &model {
            check_reference(&reference, r.dof())?;
            ensure_finite("gravity", g.as_slice())?;
        }
        Ok(Pid {
            gains,
            reference,
            model,
            integral: vec![0.0; n],
        })
    }
}

impl Controller for Pid<'_> {
    fn torque(&mut self, k: usize, _t: f64, q: &[f64], dq: &[f64], dt: f64, tau: &mut [f64]) -> Result<()> {
        let (qd, dqd, _) = self.reference.row(k);
        let g = &self.gains;
        for i in 0..q.len() {
            let e = qd[i] - q[i];
            self.integral[i] += e * dt;
            tau[i] = g.kp[i] * e + g.ki[i] * self.integral[i] + g.kd[i] * (dqd[i] - dq[i]);
        }
        if let Some((model, gravity)) = &self.model {
            let comp = model.gravity_forces(q, gravity)?;
            for (t, c) in tau.iter_mut().zip(comp.iter()) {
                *t += c;
            }
        }
        Ok(())
    }
}

/// The computed-torque law with an explicit error integral (MR eq. 11.35):
/// τ = M̃(θ)(θ̈_d + K_p θ_e + K_i e_int + K_d θ̇_e) + h̃(θ, θ̇), one Newton-Euler pass of the
/// model `model` with gravity `gravity`. The book library's `ComputedTorque` passes
/// e_int = ∫θ_e + θ_e.
///
/// # Errors
/// As [`Robot::inverse_dynamics`], and [`Error::Shape`] for gains of the wrong size.
///
/// # Example
/// ```
/// use screwkit::control::{computed_torque, Gains};
/// use screwkit::model::load;
/// use nalgebra::Vector3;
/// // The book library's ComputedTorque example (Kp = 1.3, Ki = 1.2, Kd = 1.1, e_int = 0.2 + e).
/// let r = load("three_link").unwrap();
/// let (q, dq, qd) = ([0.1, 0.1, 0.1], [0.1, 0.2, 0.3], [1.0, 1.0, 1.0]);
/// let e_int: Vec<f64> = (0..3).map(|i| 0.2 + qd[i] - q[i]).collect();
/// let gains = Gains { kp: vec![1.3; 3], ki: vec![1.2; 3], kd: vec![1.1; 3] };
/// let tau = computed_torque(&r, &q, &dq, &e_int, &Vector3::new(0.0, 0.0, -9.8), &qd, &[2.0, 1.2, 2.0],
///                           &[0.1, 0.1, 0.1], &gains).unwrap();
/// approx::assert_relative_eq!(tau[0], 133.00525246, epsilon = 1e-7);
/// ```
#[allow(clippy::too_many_arguments)] // the state, the integral, gravity, the reference, the gains
pub fn computed_torque(
    model: &Robot,
    q: &[f64],
    dq: &[f64],
    e_int: &[f64],
    gravity: &Vector3<f64>,
    q_d: &[f64],
    dq_d: &[f64],
    ddq_d: &[f64],
    gains: &Gains,
) -> Result<DVector<f64>> {
    let n = model.dof();
    gains.check(n)?;
    for (what, x) in [
        ("thetalist", q),
        ("dthetalist", dq),
        ("eint", e_int),
        ("thetalistd", q_d),
        ("dthetalistd", dq_d),
        ("ddthetalistd", ddq_d),
    ] {
        model.check_joints(what, x)?;
    }
    let v: Vec<f64> = (0..n)
        .map(|i| ddq_d[i] + gains.kp[i] * (q_d[i] - q[i]) + gains.ki[i] * e_int[i] + gains.kd[i] * (dq_d[i] - dq[i]))
        .collect();
    model.inverse_dynamics(q, dq, &v, gravity, &Wrench::default())
}

/// The book library's `ComputedTorque`: [`computed_torque`] with e_int = `eint` + θ_e and the
/// same scalar gain for every joint.
///
/// # Errors
/// As [`computed_torque`].
///
/// # Example
/// ```
/// use screwkit::control::computed_torque_book;
/// use screwkit::model::load;
/// use nalgebra::Vector3;
/// let r = load("three_link").unwrap();
/// let tau = computed_torque_book(&r, &[0.1; 3], &[0.1, 0.2, 0.3], &[0.2; 3], &Vector3::new(0.0, 0.0, -9.8),
///                                &[1.0; 3], &[2.0, 1.2, 2.0], &[0.1; 3], [1.3, 1.2, 1.1]).unwrap();
/// approx::assert_relative_eq!(tau[1], -29.94223324, epsilon = 1e-7);
/// ```
#[allow(clippy::too_many_arguments)] // the book's signature
pub fn computed_torque_book(
    model: &Robot,
    q: &[f64],
    dq: &[f64],
    eint: &[f64],
    gravity: &Vector3<f64>,
    q_d: &[f64],
    dq_d: &[f64],
    ddq_d: &[f64],
    [kp, ki, kd]: [f64; 3],
) -> Result<DVector<f64>> {
    let n = model.dof();
    model.check_joints("eint", eint)?;
    model.check_joints("thetalistd", q_d)?;
    model.check_joints("thetalist", q)?;
    let e_int: Vec<f64> = (0..n).map(|j| eint[j] + q_d[j] - q[j]).collect();
    let gains = Gains {
        kp: vec![kp; n],
        ki: vec![ki; n],
        kd: vec![kd; n],
    };
    computed_torque(model, q, dq, &e_int, gravity, q_d, dq_d, ddq_d, &gains)
}

/// Computed-torque control (MR eq. 11.35) tracking a reference with the model `model`:
/// τ = M̃(θ)(θ̈_d + K_p θ_e + K_i ∫θ_e dt + K_d θ̇_e) + h̃(θ, θ̇), the integral accumulated by
/// rectangles before it is used. With an exact model the error obeys
/// θ̈_e + K_d θ̇_e + K_p θ_e + K_i ∫θ_e = 0 (MR eq. 11.34).
#[derive(Debug, Clone)]
pub struct ComputedTorque<'a> {
    model: &'a Robot,
    gravity: Vector3<f64>,
    gains: Gains,
    reference: Reference,
    integral: Vec<f64>,
}

impl<'a> ComputedTorque<'a> {
    /// A computed-torque controller.
    ///
    /// # Errors
    /// [`Error::Shape`] for gains or a reference of the wrong size; [`Error::NonFinite`].
    ///
    /// # Example
    /// ```
    /// use screwkit::control::{ComputedTorque, Controller, Gains, Reference};
    /// use screwkit::model::load;
    /// use nalgebra::Vector3;
    /// let r = load("ur5").unwrap();
    /// let g = Vector3::new(0.0, 0.0, -9.81);
    /// let gains = Gains { kp: vec![100.0; 6], ki: vec![0.0; 6], kd: vec![20.0; 6] };
    /// let mut ct = ComputedTorque::new(&r, g, gains, Reference::new(6, vec![0.0; 6], None, None).unwrap()).unwrap();
    /// let mut tau = [0.0; 6];
    /// ct.torque(0, 0.0, &[0.0; 6], &[0.0; 6], 1e-3, &mut tau).unwrap();
    /// approx::assert_relative_eq!(&tau[..], r.gravity_forces(&[0.0; 6], &g).unwrap().as_slice(), epsilon = 1e-12);
    /// ```
    pub fn new(model: &'a Robot, gravity: Vector3<f64>, gains: Gains, reference: Reference) -> Result<Self> {
        let n = model.dof();
        gains.check(n)?;
        check_reference(&reference, n)?;
        ensure_finite("gravity", gravity.as_slice())?;
        Ok(ComputedTorque {
            model,
            gravity,
            gains,
            reference,
            integral: vec![0.0; n],
        })
    }
}

impl Controller for ComputedTorque<'_> {
    fn torque(&mut self, k: usize, _t: f64, q: &[f64], dq: &[f64], dt: f64, tau: &mut [f64]) -> Result<()> {
        let (qd, dqd, ddqd) = self.reference.row(k);
        for i in 0..q.len() {
            self.integral[i] += (qd[i] - q[i]) * dt;
        }
        let out = computed_torque(
            self.model,
            q,
            dq,
            &self.integral,
            &self.gravity,
            qd,
            dqd,
            ddqd,
            &self.gains,
        )?;
        tau.copy_from_slice(out.as_slice());
        Ok(())
    }
}

/// Below this singular value (relative to the largest) the Jacobian pseudoinverse of
/// [`TaskSpacePi::command`] treats a direction as singular.
pub const PSEUDOINVERSE_TOLERANCE: f64 = 1e-10;

/// Task-space kinematic control, feedforward plus PI (MR eq. 11.16):
/// V_b = [Ad_{X⁻¹X_d}] V_d + K_p X_e + K_i ∫X_e dt, with [X_e] = log(X⁻¹ X_d), the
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

/// Where the torques of [`simulate`] come from.
pub enum Torques<'a> {
    /// The same torques (n) at every step.
    Constant(&'a [f64]),
    /// One row of n per step (at least `steps` rows).
    Table(&'a [f64]),
    /// A feedback law, called at the start of every step.
    Controller(&'a mut dyn Controller),
}

impl std::fmt::Debug for Torques<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Torques::Constant(t) => f.debug_tuple("Constant").field(t).finish(),
            Torques::Table(t) => write!(f, "Table({} values)", t.len()),
            Torques::Controller(_) => write!(f, "Controller(..)"),
        }
    }
}

/// The result of [`simulate`]: `steps + 1` samples of t, θ, θ̇ (row 0 the initial state), and
/// the `steps` rows of torques, row k acting over [t_k, t_{k+1}]. Rows of n, flat.
#[derive(Debug, Clone, PartialEq)]
pub struct Simulation {
    /// t_k = k dt.
    pub t: Vec<f64>,
    /// θ(t_k).
    pub q: Vec<f64>,
    /// θ̇(t_k).
    pub dq: Vec<f64>,
    /// τ over each step.
    pub tau: Vec<f64>,
}

/// Simulates the robot from (θ_0, θ̇_0) for `steps` steps of `dt` under the torques (held over
/// each step) and the chosen integrator; `progress`, if given, is called with the number of
/// steps done after each step.
///
/// # Errors
/// As [`step`] and the controller; [`Error::Shape`] for a torque vector or table of the wrong
/// size, [`Error::InvalidArgument`] for zero steps.
///
/// # Example
/// ```
/// use screwkit::control::{simulate, Integrator, Torques};
/// use screwkit::model::load;
/// use nalgebra::Vector3;
/// let r = load("ur5").unwrap();
/// let g = Vector3::new(0.0, 0.0, -9.81);
/// let sim = simulate(&r, &[0.0; 6], &[0.0; 6], Torques::Constant(&[0.0; 6]), 1e-3, 100, Integrator::Rk4, &g,
///                    None).unwrap();
/// assert_eq!((sim.t.len(), sim.q.len(), sim.tau.len()), (101, 606, 600));
/// ```
#[allow(clippy::too_many_arguments)] // the robot, initial state, inputs, step, and reporting
pub fn simulate(
    robot: &Robot,
    q0: &[f64],
    dq0: &[f64],
    torques: Torques<'_>,
    dt: f64,
    steps: usize,
    integrator: Integrator,
    gravity: &Vector3<f64>,
    mut progress: Option<&mut (dyn FnMut(usize) + Send)>,
) -> Result<Simulation> {
    let n = robot.dof();
    robot.check_joints("q0", q0)?;
    robot.check_joints("dq0", dq0)?;
    check_dt(dt)?;
    ensure_finite("gravity", gravity.as_slice())?;
    if steps == 0 {
        return Err(Error::InvalidArgument {
            what: "steps",
            reason: "simulate at least one step".into(),
        });
    }
    let mut source = torques;
    match &source {
        Torques::Constant(tau) => robot.check_joints("tau", tau)?,
        Torques::Table(rows) => {
            if rows.len() < steps * n || rows.len() % n != 0 {
                return Err(Error::Shape {
                    what: "tau",
                    expected: format!("({steps}, {n}): one row per step"),
                    got: format!("{} values", rows.len()),
                });
            }
            ensure_finite("tau", rows)?;
        }
        Torques::Controller(_) => {}
    }
    let (mut q, mut dq) = (q0.to_vec(), dq0.to_vec());
    let mut out = Simulation {
        t: Vec::with_capacity(steps + 1),
        q: Vec::with_capacity((steps + 1) * n),
        dq: Vec::with_capacity((steps + 1) * n),
        tau: Vec::with_capacity(steps * n),
    };
    out.t.push(0.0);
    out.q.extend_from_slice(&q);
    out.dq.extend_from_slice(&dq);
    let mut tau = vec![0.0; n];
    let none = Wrench::default();
    for k in 0..steps {
        let t = k as f64 * dt;
        match &mut source {
            Torques::Constant(c) => tau.copy_from_slice(c),
            Torques::Table(rows) => tau.copy_from_slice(&rows[k * n..(k + 1) * n]),
            Torques::Controller(c) => {
                c.torque(k, t, &q, &dq, dt, &mut tau)?;
                ensure_finite("tau (from the controller)", &tau)?;
            }
        }
        step(robot, &mut q, &mut dq, &tau, gravity, &none, dt, integrator)?;
        out.t.push((k + 1) as f64 * dt);
        out.q.extend_from_slice(&q);
        out.dq.extend_from_slice(&dq);
        out.tau.extend_from_slice(&tau);
        if let Some(p) = progress.as_mut() {
            p(k + 1);
        }
    }
    Ok(out)
}

/// The book library's `SimulateControl` loop: for each row i of the reference, the
/// computed-torque law of the model `model` (gravity `gravity_model`, scalar gains, the book's
/// integral convention e_int = ∫θ_e + θ_e) gives τ_i, which drives the robot for `dt` in
/// `int_res` Euler steps under gravity `gravity` and the tip wrench `f_tips[i]`; then
/// ∫θ_e ← ∫θ_e + dt (θ_d,i − θ). Returns (τ rows, θ rows), N rows of n each, flat.
///
/// # Errors
/// As [`computed_torque`] and [`step`]; [`Error::Shape`] for tables of different lengths,
/// [`Error::InvalidArgument`] for `int_res` = 0.
///
/// # Example
/// ```
/// use screwkit::control::simulate_control_book;
/// use screwkit::model::load;
/// use nalgebra::Vector3;
/// let r = load("three_link").unwrap();
/// let g = Vector3::new(0.0, 0.0, -9.8);
/// let q_d = vec![0.1; 3 * 5];
/// let zeros = vec![0.0; 3 * 5];
/// let (taus, qs) = simulate_control_book(&r, &r, &[0.1; 3], &[0.0; 3], &g, &g, &vec![0.0; 30], &q_d, &zeros,
///                                        &zeros, [20.0, 10.0, 18.0], 0.01, 10).unwrap();
/// assert!(qs.iter().all(|q| (q - 0.1).abs() < 1e-9) && taus.len() == 15);
/// ```
#[allow(clippy::too_many_arguments)] // the book's signature
pub fn simulate_control_book(
    robot: &Robot,
    model: &Robot,
    q0: &[f64],
    dq0: &[f64],
    gravity: &Vector3<f64>,
    gravity_model: &Vector3<f64>,
    f_tips: &[f64],
    q_d: &[f64],
    dq_d: &[f64],
    ddq_d: &[f64],
    [kp, ki, kd]: [f64; 3],
    dt: f64,
    int_res: usize,
) -> Result<(Vec<f64>, Vec<f64>)> {
    let n = robot.dof();
    if model.dof() != n {
        return Err(Error::Shape {
            what: "Mtildelist",
            expected: format!("a model of {n} joints"),
            got: format!("{} joints", model.dof()),
        });
    }
    let reference = Reference::new(n, q_d.to_vec(), Some(dq_d.to_vec()), Some(ddq_d.to_vec()))?;
    let rows = reference.rows();
    if f_tips.len() != rows * 6 {
        return Err(Error::Shape {
            what: "Ftipmat",
            expected: format!("({rows}, 6)"),
            got: format!("{} values", f_tips.len()),
        });
    }
    ensure_finite("Ftipmat", f_tips)?;
    robot.check_joints("thetalist", q0)?;
    robot.check_joints("dthetalist", dq0)?;
    check_dt(dt)?;
    if int_res == 0 {
        return Err(Error::InvalidArgument {
            what: "intRes",
            reason: "at least one Euler step per row".into(),
        });
    }
    ensure_finite("Kp, Ki, Kd", &[kp, ki, kd])?;
    let (mut q, mut dq) = (q0.to_vec(), dq0.to_vec());
    let mut e_int = vec![0.0; n];
    let (mut taus, mut qs) = (Vec::with_capacity(rows * n), Vec::with_capacity(rows * n));
    let h = dt / int_res as f64;
    for i in 0..rows {
        let (qd, dqd, ddqd) = reference.row(i);
        let tau = computed_torque_book(model, &q, &dq, &e_int, gravity_model, qd, dqd, ddqd, [kp, ki, kd])?;
        let f_tip = Wrench::from_vector(&Vector6::from_column_slice(&f_tips[i * 6..(i + 1) * 6]));
        for _ in 0..int_res {
            step(
                robot,
                &mut q,
                &mut dq,
                tau.as_slice(),
                gravity,
                &f_tip,
                h,
                Integrator::Euler,
            )?;
        }
        taus.extend_from_slice(tau.as_slice());
        qs.extend_from_slice(&q);
        for j in 0..n {
            e_int[j] += dt * (qd[j] - q[j]);
        }
    }
    Ok((taus, qs))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::load;
    use approx::assert_relative_eq;

    const G: Vector3<f64> = Vector3::new(0.0, 0.0, -9.81);

    fn energy(r: &Robot, q: &[f64], dq: &[f64]) -> f64 {
        r.kinetic_energy(q, dq).unwrap() + r.potential_energy(q, &G).unwrap()
    }

    #[test]
    fn integrators_converge_at_their_orders() {
        // Error at T against a fine RK4 reference: halving dt divides it by ~2 (Euler) or ~16 (RK4).
        let r = load("three_link").unwrap();
        let q0 = [0.3, -0.2, 0.5];
        let run = |integ, steps: usize| {
            let sim = simulate(
                &r,
                &q0,
                &[0.0; 3],
                Torques::Constant(&[0.0; 3]),
                0.2 / steps as f64,
                steps,
                integ,
                &G,
                None,
            )
            .unwrap();
            sim.q[sim.q.len() - 3..].to_vec()
        };
        let exact = run(Integrator::Rk4, 4000);
        let err = |x: Vec<f64>| x.iter().zip(&exact).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
        for (integ, ratio) in [
            (Integrator::Euler, 2.0),
            (Integrator::SemiImplicitEuler, 2.0),
            (Integrator::Rk4, 16.0),
        ] {
            let (e1, e2) = (err(run(integ, 50)), err(run(integ, 100)));
            assert!((e1 / e2 - ratio).abs() < 0.3 * ratio, "{integ:?}: {e1} {e2}");
        }
    }

    #[test]
    fn rk4_conserves_energy_of_a_free_swing() {
        let r = load("ur5").unwrap();
        let q0 = [0.0, -0.5, 0.8, 0.3, 1.0, 0.0];
        let sim = simulate(
            &r,
            &q0,
            &[0.0; 6],
            Torques::Constant(&[0.0; 6]),
            1e-3,
            1000,
            Integrator::Rk4,
            &G,
            None,
        )
        .unwrap();
        let e0 = energy(&r, &q0, &[0.0; 6]);
        let last = sim.q.len() - 6;
        let e1 = energy(&r, &sim.q[last..], &sim.dq[last..]);
        let kmax = (0..=1000)
            .map(|k| {
                r.kinetic_energy(&sim.q[k * 6..k * 6 + 6], &sim.dq[k * 6..k * 6 + 6])
                    .unwrap()
            })
            .fold(0.0, f64::max);
        assert!((e1 - e0).abs() < 1e-8 * kmax, "{e0} {e1} {kmax}");
    }

    #[test]
    fn computed_torque_with_the_exact_model_tracks_exactly() {
        let r = load("ur5").unwrap();
        let steps = 200;
        let dt = 1e-3;
        // A set point with an initial error: e(t) follows ë + 20ė + 100e = 0, e(0) = 0.1, ė(0) = 0:
        // e(t) = 0.1 (1 + 10t) e^{−10t}.
        let q_d = vec![0.1; 6];
        let gains = Gains {
            kp: vec![100.0; 6],
            ki: vec![0.0; 6],
            kd: vec![20.0; 6],
        };
        let mut ct = ComputedTorque::new(&r, G, gains, Reference::new(6, q_d, None, None).unwrap()).unwrap();
        let sim = simulate(
            &r,
            &[0.0; 6],
            &[0.0; 6],
            Torques::Controller(&mut ct),
            dt,
            steps,
            Integrator::Rk4,
            &G,
            None,
        )
        .unwrap();
        let t = steps as f64 * dt;
        let predicted = 0.1 * (1.0 + 10.0 * t) * (-10.0 * t).exp();
        // The torque is held over each 1 ms step, which shifts the response by O(dt).
        for e in sim.q[steps * 6..].iter().map(|q| 0.1 - q) {
            assert_relative_eq!(e, predicted, epsilon = 2e-3 * 0.1);
        }
    }

    #[test]
    fn bad_simulations_are_refused() {
        let r = load("ur5").unwrap();
        let z = [0.0; 6];
        assert!(simulate(&r, &z, &z, Torques::Constant(&z), 0.0, 10, Integrator::Rk4, &G, None).is_err());
        assert!(simulate(&r, &z, &z, Torques::Table(&z), 0.01, 10, Integrator::Rk4, &G, None).is_err());
        assert!(simulate(&r, &z, &z, Torques::Constant(&z), 0.01, 0, Integrator::Euler, &G, None).is_err());
    }
}
