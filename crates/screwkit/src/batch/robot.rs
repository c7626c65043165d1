//! Batches of robot states: [`Robot`]'s `*_batch` methods, N states through the compiled kernels
//! at once (four or eight in SIMD lanes, chunks across threads), or row by row through the book-form
//! recursions for a robot the kernels do not cover.

use crate::error::{ensure_finite, Error, Result};
use crate::kernels::batch::{self as lanes, BatchPlan};
use crate::kernels::dynamics::{six_of, DynamicsChain};
use crate::model::{Robot, Workspace};
use crate::rigid::{Frame, Wrench};
use nalgebra::Vector3;
use rayon::prelude::*;

/// A compiled batch of state rows: [`lanes::rnea`] or [`lanes::aba`].
type StateKernel =
    fn(&DynamicsChain, usize, lanes::States<'_>, [f64; 3], lanes::Six, &mut [f64], BatchPlan) -> Result<()>;

/// Rows one at a time through `f` (a Robot method with its workspace), across threads as `plan`
/// says: for robots the kernels do not cover (inertias without the rigid-body form).
fn per_row(
    robot: &Robot,
    inputs: [&[f64]; 3],
    out: &mut [f64],
    item: usize,
    plan: BatchPlan,
    f: impl Fn(&mut Workspace, [&[f64]; 3], &mut [f64]) -> Result<()> + Sync,
) -> Result<()> {
    let n = robot.dof();
    let chunk = |(c, o): (usize, &mut [f64])| {
        let mut ws = robot.workspace();
        for (k, row) in o.chunks_mut(item).enumerate() {
            let r = c * lanes::TASK_ROWS + k;
            f(&mut ws, inputs.map(|x| &x[r * n..(r + 1) * n]), row).map_err(|e| Error::InBatch {
                index: r,
                source: Box::new(e),
            })?;
        }
        Ok(())
    };
    if plan.threads && out.len() / item >= lanes::PARALLEL_MIN_ROWS {
        out.par_chunks_mut(lanes::TASK_ROWS * item)
            .enumerate()
            .try_for_each(chunk)
    } else {
        out.chunks_mut(lanes::TASK_ROWS * item).enumerate().try_for_each(chunk)
    }
}

/// # Batches through the compiled kernels
///
/// N states side by side (row-major, N rows of n), results row-major per item, computed four (or,
/// where the CPU has AVX-512, eight) at a time in SIMD lanes and across threads (see the [module doc](crate::batch) for when). Item k
/// equals the single call on row k bit for bit. Each method has a `_with_plan` twin, hidden from
/// the docs, that the native benchmark uses to time the lanes and the threads apart.
impl Robot {
    /// N forward kinematics T_sb (4×4 row-major each, 16 values) into `out`.
    ///
    /// # Errors
    /// [`Error::Shape`] for buffers of other lengths; [`Error::InBatch`] around
    /// [`Error::NonFinite`] for a row with NaN or infinities.
    ///
    /// # Example
    /// ```
    /// let r = screwkit::model::load("ur5").unwrap();
    /// let q = [0.1, -0.5, 0.9, 0.0, 1.2, -0.3, 0.0, 0.2, 0.0, 0.0, 0.0, 0.0];
    /// let mut out = vec![0.0; 32];
    /// r.fk_batch(&q, &mut out).unwrap();
    /// let one = r.fk(&q[..6]).unwrap().to_matrix();
    /// assert_eq!(out[3], one[(0, 3)]);
    /// ```
    pub fn fk_batch(&self, q: &[f64], out: &mut [f64]) -> Result<()> {
        self.fk_batch_with_plan(q, out, BatchPlan::default())
    }

    #[doc(hidden)]
    pub fn fk_batch_with_plan(&self, q: &[f64], out: &mut [f64], plan: BatchPlan) -> Result<()> {
        let chain = self.kinematic_chain.as_ref().ok_or_else(no_joints)?;
        lanes::fk(chain, self.dof(), q, out, plan)
    }

    /// N Jacobians (6×n row-major each) in the given frame into `out`.
    ///
    /// # Errors
    /// As [`Robot::fk_batch`].
    pub fn jacobian_batch(&self, q: &[f64], frame: Frame, out: &mut [f64]) -> Result<()> {
        self.jacobian_batch_with_plan(q, frame, out, BatchPlan::default())
    }

    #[doc(hidden)]
    pub fn jacobian_batch_with_plan(&self, q: &[f64], frame: Frame, out: &mut [f64], plan: BatchPlan) -> Result<()> {
        let chain = self.kinematic_chain.as_ref().ok_or_else(no_joints)?;
        lanes::jacobian(chain, self.dof(), q, frame, out, plan)
    }

    /// N inverse dynamics τ (n each) into `out`, one gravity and tip wrench for all (MR §8.3.2).
    ///
    /// # Errors
    /// As [`Robot::fk_batch`]; [`Error::Model`] for a robot without link frames and inertias.
    /// (Robots whose inertias lack the rigid-body form run row by row through the general path.)
    ///
    /// # Example
    /// ```
    /// use screwkit::rigid::Wrench;
    /// use nalgebra::Vector3;
    /// let r = screwkit::model::load("ur5").unwrap();
    /// let q: Vec<f64> = (0..60).map(|k| (k as f64 * 0.37).sin()).collect(); // 10 states
    /// let (dq, ddq) = (vec![0.1; 60], vec![-0.2; 60]);
    /// let g = Vector3::new(0.0, 0.0, -9.81);
    /// let mut tau = vec![0.0; 60];
    /// r.inverse_dynamics_batch(&q, &dq, &ddq, &g, &Wrench::default(), &mut tau).unwrap();
    /// let one = r.inverse_dynamics(&q[54..], &dq[54..], &ddq[54..], &g, &Wrench::default()).unwrap();
    /// assert_eq!(&tau[54..], one.as_slice()); // item 9 is its single call, bit for bit
    /// ```
    pub fn inverse_dynamics_batch(
        &self,
        q: &[f64],
        dq: &[f64],
        ddq: &[f64],
        gravity: &Vector3<f64>,
        f_tip: &Wrench,
        out: &mut [f64],
    ) -> Result<()> {
        self.inverse_dynamics_batch_with_plan(q, dq, ddq, gravity, f_tip, out, BatchPlan::default())
    }

    #[doc(hidden)]
    #[allow(clippy::too_many_arguments)]
    pub fn inverse_dynamics_batch_with_plan(
        &self,
        q: &[f64],
        dq: &[f64],
        ddq: &[f64],
        gravity: &Vector3<f64>,
        f_tip: &Wrench,
        out: &mut [f64],
        plan: BatchPlan,
    ) -> Result<()> {
        let states = [("q", q), ("dq", dq), ("ddq", ddq)];
        self.state_batch(states, gravity, f_tip, out, plan, lanes::rnea, |ws, x, o| {
            self.inverse_dynamics_into(ws, x[0], x[1], x[2], gravity, f_tip, o)
        })
    }

    /// N mass matrices (n×n each) into `out`.
    ///
    /// # Errors
    /// As [`Robot::inverse_dynamics_batch`].
    pub fn mass_matrix_batch(&self, q: &[f64], out: &mut [f64]) -> Result<()> {
        self.mass_matrix_batch_with_plan(q, out, BatchPlan::default())
    }

    #[doc(hidden)]
    pub fn mass_matrix_batch_with_plan(&self, q: &[f64], out: &mut [f64], plan: BatchPlan) -> Result<()> {
        let n = self.dof();
        let Some(kernel) = &self.dynamics_model()?.kernel else {
            lanes::check_rows([("q", q); 3], n, out, n * n)?;
            return per_row(self, [q; 3], out, n * n, plan, |ws, x, o| {
                self.mass_matrix_into(ws, x[0], o)
            });
        };
        lanes::crba(kernel, n, q, out, plan)
    }

    /// N forward dynamics θ̈ (n each) into `out`, one gravity and tip wrench for all.
    ///
    /// # Errors
    /// As [`Robot::inverse_dynamics_batch`], and [`Error::InBatch`] around [`Error::Model`] for a
    /// row where a joint moves no mass.
    pub fn forward_dynamics_batch(
        &self,
        q: &[f64],
        dq: &[f64],
        tau: &[f64],
        gravity: &Vector3<f64>,
        f_tip: &Wrench,
        out: &mut [f64],
    ) -> Result<()> {
        self.forward_dynamics_batch_with_plan(q, dq, tau, gravity, f_tip, out, BatchPlan::default())
    }

    #[doc(hidden)]
    #[allow(clippy::too_many_arguments)]
    pub fn forward_dynamics_batch_with_plan(
        &self,
        q: &[f64],
        dq: &[f64],
        tau: &[f64],
        gravity: &Vector3<f64>,
        f_tip: &Wrench,
        out: &mut [f64],
        plan: BatchPlan,
    ) -> Result<()> {
        let states = [("q", q), ("dq", dq), ("tau", tau)];
        self.state_batch(states, gravity, f_tip, out, plan, lanes::aba, |ws, x, o| {
            self.forward_dynamics_into(ws, x[0], x[1], x[2], gravity, f_tip, o)
        })
    }

    /// N gravity torques g(θ) (n each) into `out`, by gravity's own pass on the kernels (else
    /// Newton-Euler at rest with θ̈ = 0); item k equals [`Robot::gravity_forces_into`] on row k
    /// bit for bit.
    ///
    /// # Errors
    /// As [`Robot::inverse_dynamics_batch`].
    pub fn gravity_forces_batch(&self, q: &[f64], gravity: &Vector3<f64>, out: &mut [f64]) -> Result<()> {
        ensure_finite("gravity", gravity.as_slice())?;
        match &self.dynamics_model()?.kernel {
            Some(chain) => {
                let g = [gravity.x, gravity.y, gravity.z];
                lanes::gravity_torques(chain, self.dof(), q, g, out, BatchPlan::default())
            }
            None => self.at_rest_batch(q, None, gravity, &Wrench::default(), out),
        }
    }

    /// Inverse dynamics at rest (θ̇ = 0) for rows of θ and of θ̈ (`ddq`, named as given; zeros
    /// when `None`), on the kernels' Newton-Euler at rest as the single calls of the parts of τ
    /// run, else row by row.
    fn at_rest_batch(
        &self,
        q: &[f64],
        ddq: Option<(&'static str, &[f64])>,
        gravity: &Vector3<f64>,
        f_tip: &Wrench,
        out: &mut [f64],
    ) -> Result<()> {
        ensure_finite("gravity", gravity.as_slice())?;
        ensure_finite("f_tip", f_tip.to_vector().as_slice())?;
        let zeros = vec![0.0; q.len()];
        let ddq = ddq.unwrap_or(("ddq", &zeros));
        match &self.dynamics_model()?.kernel {
            Some(chain) => {
                let g = [gravity.x, gravity.y, gravity.z];
                lanes::rnea_at_rest(
                    chain,
                    self.dof(),
                    ("q", q),
                    ddq,
                    g,
                    six_of(f_tip),
                    out,
                    BatchPlan::default(),
                )
            }
            None => self.inverse_dynamics_batch(q, &zeros, ddq.1, gravity, f_tip, out),
        }
    }

    /// N velocity forces c(θ, θ̇) (n each) into `out`, through the inverse-dynamics batch with
    /// θ̈ = 0 and no gravity.
    ///
    /// # Errors
    /// As [`Robot::inverse_dynamics_batch`].
    pub fn velocity_forces_batch(&self, q: &[f64], dq: &[f64], out: &mut [f64]) -> Result<()> {
        let zeros = vec![0.0; q.len()];
        self.inverse_dynamics_batch(q, dq, &zeros, &Vector3::zeros(), &Wrench::default(), out)
    }

    /// N torques Jᵀ(θ) F_tip (n each) into `out` for one tip wrench, by Newton-Euler at rest
    /// with θ̈ = 0 and no gravity.
    ///
    /// # Errors
    /// As [`Robot::inverse_dynamics_batch`].
    pub fn end_effector_forces_batch(&self, q: &[f64], f_tip: &Wrench, out: &mut [f64]) -> Result<()> {
        self.at_rest_batch(q, None, &Vector3::zeros(), f_tip, out)
    }

    /// N kinetic energies ½ θ̇ᵀ M(θ) θ̇ into `out` (one value each), with M(θ) θ̇ from
    /// Newton-Euler at rest (θ̈ = θ̇, no gravity); item k equals
    /// [`Robot::kinetic_energy_into`] on row k bit for bit.
    ///
    /// # Errors
    /// As [`Robot::inverse_dynamics_batch`].
    pub fn kinetic_energy_batch(&self, q: &[f64], dq: &[f64], out: &mut [f64]) -> Result<()> {
        let n = self.dof();
        for (what, x) in [("q", q), ("dq", dq)] {
            if x.len() != out.len() * n {
                return Err(Error::Shape {
                    what,
                    expected: format!("{} rows of {n} values", out.len()),
                    got: format!("{} values", x.len()),
                });
            }
        }
        // θ̇ goes in as θ̈: checked here so that an error names it.
        for (i, row) in dq.chunks_exact(n.max(1)).enumerate() {
            ensure_finite("dq", row).map_err(|e| Error::InBatch {
                index: i,
                source: Box::new(e),
            })?;
        }
        let mut m_dq = vec![0.0; q.len()];
        self.at_rest_batch(q, Some(("dq", dq)), &Vector3::zeros(), &Wrench::default(), &mut m_dq)?;
        for ((k, x), v) in out
            .iter_mut()
            .zip(dq.chunks_exact(n.max(1)))
            .zip(m_dq.chunks_exact(n.max(1)))
        {
            *k = 0.5 * x.iter().zip(v).map(|(a, b)| a * b).sum::<f64>();
        }
        Ok(())
    }

    /// N rows of three state vectors (n each) with one gravity and tip wrench for all, through
    /// `kernel` (the compiled batch), or `row` by row for a robot the kernels do not cover.
    #[allow(clippy::too_many_arguments)] // the batch, the shared inputs, and its two forms
    fn state_batch(
        &self,
        states: lanes::States<'_>,
        gravity: &Vector3<f64>,
        f_tip: &Wrench,
        out: &mut [f64],
        plan: BatchPlan,
        kernel: StateKernel,
        row: impl Fn(&mut Workspace, [&[f64]; 3], &mut [f64]) -> Result<()> + Sync,
    ) -> Result<()> {
        ensure_finite("gravity", gravity.as_slice())?;
        ensure_finite("f_tip", f_tip.to_vector().as_slice())?;
        let n = self.dof();
        let Some(chain) = &self.dynamics_model()?.kernel else {
            lanes::check_rows(states, n, out, n)?;
            return per_row(self, states.map(|x| x.1), out, n, plan, row);
        };
        let g = [gravity.x, gravity.y, gravity.z];
        kernel(chain, n, states, g, six_of(f_tip), out, plan)
    }
}

fn no_joints() -> Error {
    Error::Model {
        what: "joints".into(),
        reason: "a robot without joints has nothing to batch".into(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::load;

    fn rows(n: usize, count: usize, seed: f64) -> Vec<f64> {
        (0..n * count)
            .map(|k| ((k as f64) * 0.731 + seed).sin() * 2.0)
            .collect()
    }

    #[test]
    fn robots_outside_the_kernels_run_row_by_row() {
        let mut r = load("ur5").unwrap();
        r.dynamics.as_mut().unwrap().kernel = None;
        let q = rows(6, 600, 0.3);
        let (mut a, mut b) = (vec![0.0; 600 * 36], vec![0.0; 600 * 36]);
        r.mass_matrix_batch(&q, &mut a).unwrap();
        load("ur5").unwrap().mass_matrix_batch(&q, &mut b).unwrap();
        let worst = a.iter().zip(&b).fold(0.0_f64, |m, (x, y)| m.max((x - y).abs()));
        assert!(worst < 1e-12, "{worst}");
        let mut tau = vec![0.0; 600 * 6];
        let g = Vector3::new(0.0, 0.0, -9.81);
        let mut bad = q.clone();
        bad[599 * 6] = f64::INFINITY;
        let e = r.inverse_dynamics_batch(&bad, &q, &q, &g, &Wrench::default(), &mut tau);
        assert!(matches!(e, Err(Error::InBatch { index: 599, .. })), "{e:?}");
    }

    #[test]
    fn bad_rows_are_reported_with_their_index() {
        let r = load("ur5").unwrap();
        let mut q = rows(6, 20, 0.0);
        q[13 * 6 + 2] = f64::NAN;
        let mut out = vec![0.0; 20 * 16];
        let e = r.fk_batch(&q, &mut out).unwrap_err();
        assert!(matches!(e, Error::InBatch { index: 13, .. }), "{e}");
        let e = r.fk_batch(&q[..10], &mut out).unwrap_err();
        assert!(matches!(e, Error::Shape { .. }), "{e}");
        let panda = crate::model::samples::kinematics_only(&load("panda").unwrap()); // no inertias
        let e = panda.mass_matrix_batch(&[0.0; 7], &mut [0.0; 49]).unwrap_err();
        assert!(matches!(e, Error::Model { .. }), "{e}");
    }

    #[test]
    fn the_parts_of_the_inverse_dynamics_batch_equal_their_single_calls_bit_for_bit() {
        let g = Vector3::new(0.3, -0.2, -9.7);
        let f = Wrench::new(Vector3::new(0.5, -1.0, 0.2), Vector3::new(3.0, 1.0, -2.0));
        for r in [load("ur5").unwrap(), crate::model::samples::mixed_robot()] {
            let (n, count) = (r.dof(), 700); // above PARALLEL_MIN_ROWS: lanes and threads
            let (q, dq) = (rows(n, count, 0.1), rows(n, count, 0.7));
            let mut ws = r.workspace();
            let (mut grav, mut vel, mut eef, mut ke) = (
                vec![0.0; n * count],
                vec![0.0; n * count],
                vec![0.0; n * count],
                vec![0.0; count],
            );
            r.gravity_forces_batch(&q, &g, &mut grav).unwrap();
            r.velocity_forces_batch(&q, &dq, &mut vel).unwrap();
            r.end_effector_forces_batch(&q, &f, &mut eef).unwrap();
            r.kinetic_energy_batch(&q, &dq, &mut ke).unwrap();
            let mut one = vec![0.0; n];
            for k in [0, 1, 333, count - 1] {
                let (qk, dqk) = (&q[k * n..(k + 1) * n], &dq[k * n..(k + 1) * n]);
                r.gravity_forces_into(&mut ws, qk, &g, &mut one).unwrap();
                // bit for bit, the signs of zeros too (the same pass as the single call)
                let bits = |x: &[f64]| x.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
                assert_eq!(bits(&one), bits(&grav[k * n..(k + 1) * n]));
                r.velocity_forces_into(&mut ws, qk, dqk, &mut one).unwrap();
                assert_eq!(one, vel[k * n..(k + 1) * n]);
                r.end_effector_forces_into(&mut ws, qk, &f, &mut one).unwrap();
                assert_eq!(one, eef[k * n..(k + 1) * n]);
                assert_eq!(
                    r.kinetic_energy_into(&mut ws, qk, dqk).unwrap().to_bits(),
                    ke[k].to_bits()
                );
            }
        }
    }

    #[test]
    fn a_bad_velocity_in_the_kinetic_energy_batch_is_named_dq() {
        let r = load("ur5").unwrap();
        let (q, mut dq) = (rows(6, 4, 0.0), rows(6, 4, 0.5));
        dq[2 * 6 + 1] = f64::NAN;
        let e = r.kinetic_energy_batch(&q, &dq, &mut [0.0; 4]).unwrap_err();
        assert!(
            matches!(&e, Error::InBatch { index: 2, source } if matches!(**source, Error::NonFinite { what: "dq", .. })),
            "{e:?}"
        );
        let e = r.kinetic_energy_batch(&q, &dq[..18], &mut [0.0; 4]).unwrap_err();
        assert!(matches!(e, Error::Shape { what: "dq", .. }), "{e:?}");
    }
}
