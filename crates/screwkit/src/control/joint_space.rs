//! Joint-space control (MR §11.4): the reference a controller tracks, PID with gravity
//! compensation, and computed torque.

use super::Controller;
use crate::error::{ensure_finite, Error, Result};
use crate::model::Robot;
use crate::rigid::Wrench;
use nalgebra::{DVector, Vector3};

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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::control::{simulate, Integrator, Torques};
    use crate::model::load;
    use approx::assert_relative_eq;

    const G: Vector3<f64> = Vector3::new(0.0, 0.0, -9.81);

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
}
