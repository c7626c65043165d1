//! Forward dynamics integrated in time by Euler steps (the book library's `EulerStep` and
//! `ForwardDynamicsTrajectory`, MR §8.5).

use crate::error::{ensure_finite, Error, Result};
use crate::model::Robot;
use crate::rigid::Wrench;
use nalgebra::{Vector3, Vector6};

/// One Euler step of the joint state (the book's `EulerStep`): (θ + dt θ̇, θ̇ + dt θ̈).
///
/// # Errors
/// [`Error::Shape`] for vectors of different lengths; [`Error::NonFinite`] for NaN.
///
/// # Example
/// ```
/// let (q, dq) = screwkit::dynamics::euler_step(&[0.1], &[0.2], &[2.0], 0.1).unwrap();
/// approx::assert_relative_eq!(q[0], 0.12, epsilon = 1e-15);
/// approx::assert_relative_eq!(dq[0], 0.4, epsilon = 1e-15);
/// ```
pub fn euler_step(q: &[f64], dq: &[f64], ddq: &[f64], dt: f64) -> Result<(Vec<f64>, Vec<f64>)> {
    if dq.len() != q.len() || ddq.len() != q.len() {
        return Err(Error::Shape {
            what: "dthetalist",
            expected: format!("({},) like thetalist", q.len()),
            got: format!("({},) and ({},)", dq.len(), ddq.len()),
        });
    }
    for (what, x) in [
        ("thetalist", q),
        ("dthetalist", dq),
        ("ddthetalist", ddq),
        ("dt", &[dt][..]),
    ] {
        ensure_finite(what, x)?;
    }
    let (mut q, mut dq) = (q.to_vec(), dq.to_vec());
    euler_update(&mut q, &mut dq, ddq, dt);
    Ok((q, dq))
}

/// The Euler step in place: θ ← θ + h θ̇, θ̇ ← θ̇ + h θ̈, both from the old state. The one Euler
/// update of the crate: [`euler_step`], [`Robot::simulate_euler`] and
/// `control::Integrator::Euler` all take it.
pub(crate) fn euler_update(q: &mut [f64], dq: &mut [f64], ddq: &[f64], h: f64) {
    for ((q, dq), ddq) in q.iter_mut().zip(dq.iter_mut()).zip(ddq) {
        *q += h * *dq;
        *dq += h * ddq;
    }
}

/// # Simulation (Chapter 8)
impl Robot {
    /// Forward dynamics integrated by Euler steps, as the book library's
    /// `ForwardDynamicsTrajectory`: row 0 of the result is (q0, dq0); between rows i and i + 1 the
    /// torques `taus[i]` and tip wrenches `f_tips[i]` (rows of n and 6, flat) act for `dt`, split
    /// into `substeps` steps θ ← θ + h θ̇, θ̇ ← θ̇ + h θ̈ (the book's `EulerStep`). Returns the
    /// joint values and velocities, N rows of n, flat.
    ///
    /// # Errors
    /// As [`Robot::forward_dynamics`]; [`Error::Shape`] when `taus` and `f_tips` disagree in rows.
    #[allow(clippy::too_many_arguments)]
    pub fn simulate_euler(
        &self,
        q0: &[f64],
        dq0: &[f64],
        taus: &[f64],
        f_tips: &[f64],
        gravity: &Vector3<f64>,
        dt: f64,
        substeps: usize,
    ) -> Result<(Vec<f64>, Vec<f64>)> {
        let n = self.dof();
        let rows = taus.len() / n;
        if taus.len() != rows * n || f_tips.len() != rows * 6 || rows == 0 {
            return Err(Error::Shape {
                what: "f_tips",
                expected: format!("{rows} rows of torques (n = {n}) and as many tip wrenches (6)"),
                got: format!("{} torque values and {} wrench values", taus.len(), f_tips.len()),
            });
        }
        ensure_finite("taus", taus)?;
        ensure_finite("f_tips", f_tips)?;
        let h = dt / substeps as f64;
        let (mut q, mut dq) = (q0.to_vec(), dq0.to_vec());
        let (mut ws, mut ddq) = (self.workspace(), vec![0.0; n]);
        let (mut qs, mut dqs) = (Vec::with_capacity(rows * n), Vec::with_capacity(rows * n));
        qs.extend_from_slice(&q);
        dqs.extend_from_slice(&dq);
        for i in 0..rows - 1 {
            let tau = &taus[i * n..(i + 1) * n];
            let f_tip = Wrench::from_vector(&Vector6::from_column_slice(&f_tips[i * 6..(i + 1) * 6]));
            for _ in 0..substeps {
                self.forward_dynamics_into(&mut ws, &q, &dq, tau, gravity, &f_tip, &mut ddq)?;
                euler_update(&mut q, &mut dq, &ddq, h);
            }
            qs.extend_from_slice(&q);
            dqs.extend_from_slice(&dq);
        }
        Ok((qs, dqs))
    }
}
