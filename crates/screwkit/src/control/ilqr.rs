//! Trajectory optimisation by iterative LQR (Li and Todorov, 2004) with torque limits (the
//! clamped-gain form of Tassa, Mansard and Todorov, 2014), on the exact linearisation of the
//! integrator step ([`super::step_derivatives`]).
//!
//! The problem: from the state x_0 = (θ_0, θ̇_0), torques u_0 … u_{N−1} held over steps of dt,
//! minimise J = ½ Σ_k [(x_k − x_g)ᵀ Q (x_k − x_g) + u_kᵀ R u_k] + ½ (x_N − x_g)ᵀ Q_f (x_N − x_g)
//! with Q, R and Q_f diagonal, subject to x_{k+1} = step(x_k, u_k) and u_min ≤ u_k ≤ u_max.
//! Each iteration linearises the steps about the current trajectory, x_{k+1} ≈ A_k x_k + B_k u_k,
//! and solves the quadratic problem backwards from V_N = ½ δxᵀ Q_f δx:
//!
//!   Q_x = l_x + A_kᵀ V_x,   Q_u = l_u + B_kᵀ V_x,
//!   Q_xx = l_xx + A_kᵀ V_xx A_k,   Q_uu = l_uu + B_kᵀ V_xx B_k,   Q_ux = B_kᵀ V_xx A_k,
//!
//! with the step δu = k + K δx: k minimises ½ kᵀ Q_uu k + Q_uᵀ k within the limits (a projected
//! Newton step: the torques at a limit held there, the others solved), K = −Q_uu,ff⁻¹ Q_ux,f on
//! the free torques and 0 on the held ones. Q_uu gets μ 1 added (Levenberg-Marquardt: μ grows when
//! Q_uu is not positive definite or no step lowers J, and shrinks after each accepted one). The
//! forward pass tries α = 1, ½, ¼, … on u_k + α k_k + K_k (x̂_k − x_k), clamped to the limits, and
//! keeps the first that lowers J. It stops when an accepted step lowers J by less than
//! `tolerance` relative, or after `max_iterations`.

use super::integrate::{check_dt, step, Integrator};
use super::linearize::step_derivatives_with;
use crate::error::{Error, Result};
use crate::model::Robot;
use crate::rigid::Wrench;
use nalgebra::{DMatrix, DVector, Vector3};
use rayon::prelude::*;

/// The iterations [`ilqr`] allows when none are given.
pub const ILQR_MAX_ITERATIONS: usize = 100;

/// The relative decrease of the cost below which [`ilqr`] stops, when none is given.
pub const ILQR_TOLERANCE: f64 = 1e-6;

/// The regularisation μ past which [`ilqr`] gives up (no step lowers the cost).
const MU_MAX: f64 = 1e10;

/// The smallest line-search step tried.
const ALPHA_MIN: f64 = 1e-3;

/// A trajectory-optimisation problem for [`ilqr`]; vectors are per state entry (2n: θ then θ̇)
/// or per joint (n).
#[derive(Debug, Clone)]
pub struct IlqrProblem<'a> {
    /// The robot (with its dynamics).
    pub robot: &'a Robot,
    /// The step length, as in [`super::step`].
    pub dt: f64,
    /// The integrator of each step.
    pub integrator: Integrator,
    /// Gravity in {s}.
    pub gravity: Vector3<f64>,
    /// The goal state x_g = (θ_g, θ̇_g), 2n.
    pub goal: Vec<f64>,
    /// The diagonal of Q, the running cost's weights on the state's error (2n).
    pub state_weights: Vec<f64>,
    /// The diagonal of Q_f, the final state's (2n).
    pub final_weights: Vec<f64>,
    /// The diagonal of R, the torques' (n, each positive).
    pub torque_weights: Vec<f64>,
    /// The lower torque limits (n; −∞ for none).
    pub tau_min: Vec<f64>,
    /// The upper torque limits (n; ∞ for none).
    pub tau_max: Vec<f64>,
}

/// What [`ilqr`] found: the trajectory (θ and θ̇ at the N + 1 instants, the N torques, each
/// row-major), the feedback gains K_k (N of n × 2n, row-major) that keep a perturbed run near it,
/// the cost after each iteration (the first is the initial guess's), and whether it converged.
#[derive(Debug, Clone, PartialEq)]
pub struct IlqrResult {
    /// θ at the N + 1 instants, (N + 1) × n.
    pub q: Vec<f64>,
    /// θ̇ at the N + 1 instants, (N + 1) × n.
    pub dq: Vec<f64>,
    /// The N torques, N × n.
    pub tau: Vec<f64>,
    /// The feedback gains K_k, N × n × 2n: τ_k + K_k (x − x_k) keeps a perturbed run near.
    pub gains: Vec<f64>,
    /// The cost before the first iteration and after each accepted one.
    pub costs: Vec<f64>,
    /// The iterations run.
    pub iterations: usize,
    /// Whether the cost stopped falling (by `tolerance`) before `max_iterations`.
    pub converged: bool,
}

impl IlqrProblem<'_> {
    fn check(&self) -> Result<()> {
        let n = self.robot.dof();
        check_dt(self.dt)?;
        for (what, x, len) in [
            ("goal", &self.goal, 2 * n),
            ("state_weights", &self.state_weights, 2 * n),
            ("final_weights", &self.final_weights, 2 * n),
            ("torque_weights", &self.torque_weights, n),
            ("tau_min", &self.tau_min, n),
            ("tau_max", &self.tau_max, n),
        ] {
            if x.len() != len {
                return Err(Error::Shape {
                    what,
                    expected: format!("({len},)"),
                    got: format!("({},)", x.len()),
                });
            }
            if let Some(index) = x.iter().position(|v| v.is_nan()) {
                return Err(Error::NonFinite {
                    what,
                    index,
                    value: f64::NAN,
                });
            }
        }
        crate::error::ensure_finite("goal", &self.goal)?;
        for (what, w) in [
            ("state_weights", &self.state_weights),
            ("final_weights", &self.final_weights),
            ("torque_weights", &self.torque_weights),
        ] {
            crate::error::ensure_finite(what, w)?;
            if w.iter().any(|&v| v < 0.0) {
                return Err(Error::InvalidArgument {
                    what,
                    reason: "weights must be zero or positive".into(),
                });
            }
        }
        if self.torque_weights.iter().any(|&v| v <= 0.0) {
            return Err(Error::InvalidArgument {
                what: "torque_weights",
                reason: "each torque weight must be positive (R positive definite)".into(),
            });
        }
        if self
            .tau_min
            .iter()
            .zip(&self.tau_max)
            .any(|(lo, hi)| lo.partial_cmp(hi).is_none_or(|o| o == std::cmp::Ordering::Greater))
        {
            return Err(Error::InvalidArgument {
                what: "tau_min",
                reason: "each lower torque limit must be at most the upper one".into(),
            });
        }
        Ok(())
    }

    fn clamp(&self, u: &mut [f64]) {
        for ((x, lo), hi) in u.iter_mut().zip(&self.tau_min).zip(&self.tau_max) {
            *x = x.clamp(*lo, *hi);
        }
    }

    fn step_cost(&self, x: &[f64], u: &[f64]) -> f64 {
        let e: f64 = x
            .iter()
            .zip(&self.goal)
            .zip(&self.state_weights)
            .map(|((a, g), w)| w * (a - g) * (a - g))
            .sum();
        let r: f64 = u.iter().zip(&self.torque_weights).map(|(a, w)| w * a * a).sum();
        0.5 * (e + r)
    }

    fn final_cost(&self, x: &[f64]) -> f64 {
        0.5 * x
            .iter()
            .zip(&self.goal)
            .zip(&self.final_weights)
            .map(|((a, g), w)| w * (a - g) * (a - g))
            .sum::<f64>()
    }

    /// The states from x_0 under the torques `u` (N × n), and the cost; `None` if a step fails
    /// (the state overflowed).
    fn rollout(&self, x0: &[f64], u: &[f64]) -> Option<(Vec<f64>, f64)> {
        let n = self.robot.dof();
        let steps = u.len() / n;
        let mut xs = Vec::with_capacity((steps + 1) * 2 * n);
        xs.extend_from_slice(x0);
        let mut cost = 0.0;
        let (mut q, mut dq) = (x0[..n].to_vec(), x0[n..].to_vec());
        for k in 0..steps {
            let uk = &u[k * n..(k + 1) * n];
            cost += self.step_cost(&xs[k * 2 * n..(k + 1) * 2 * n], uk);
            step(
                self.robot,
                &mut q,
                &mut dq,
                uk,
                &self.gravity,
                &Wrench::default(),
                self.dt,
                self.integrator,
            )
            .ok()?;
            xs.extend_from_slice(&q);
            xs.extend_from_slice(&dq);
        }
        cost += self.final_cost(&xs[steps * 2 * n..]);
        cost.is_finite().then_some((xs, cost))
    }
}

/// The step within the limits: k minimising ½ kᵀ H k + gᵀ k with lo ≤ k ≤ hi (a few projected
/// Newton sweeps: the entries at a limit held, the free ones solved), and which entries are
/// free. `None` if H restricted to the free entries is not positive definite.
fn box_step(h: &DMatrix<f64>, g: &DVector<f64>, lo: &[f64], hi: &[f64]) -> Option<(DVector<f64>, Vec<bool>)> {
    let m = g.len();
    let mut free = vec![true; m];
    let mut k = DVector::zeros(m);
    for _ in 0..=m {
        let idx: Vec<usize> = (0..m).filter(|&i| free[i]).collect();
        if !idx.is_empty() {
            let hff = DMatrix::from_fn(idx.len(), idx.len(), |a, b| h[(idx[a], idx[b])]);
            let rhs = DVector::from_fn(idx.len(), |a, _| {
                -g[idx[a]] - (0..m).filter(|&j| !free[j]).map(|j| h[(idx[a], j)] * k[j]).sum::<f64>()
            });
            let solved = hff.cholesky()?.solve(&rhs);
            for (a, &i) in idx.iter().enumerate() {
                k[i] = solved[a];
            }
        }
        // Hold the entries that left the box at the limit they crossed; stop when none did.
        let mut changed = false;
        for i in 0..m {
            if free[i] && (k[i] < lo[i] || k[i] > hi[i]) {
                k[i] = k[i].clamp(lo[i], hi[i]);
                free[i] = false;
                changed = true;
            }
        }
        if !changed {
            break;
        }
    }
    Some((k, free))
}

/// Trajectory optimisation by iterative LQR with torque limits (see the module's notes): from
/// (θ_0, θ̇_0) and the initial torques `tau_init` (N × n, row-major; N steps), at most
/// `max_iterations` iterations until the cost falls by less than `tolerance` relative.
/// `report(iteration, cost)` is called after each iteration; an error it returns stops the
/// optimisation with that error (Ctrl-C from Python).
///
/// # Errors
/// [`Error::Shape`], [`Error::NonFinite`] or [`Error::InvalidArgument`] for bad inputs (weights
/// negative, R not positive, limits crossed, a zero step); [`Error::InvalidArgument`] if the
/// initial torques drive the state to overflow; whatever `report` returns. Not converging is
/// not an error: the result says so (`converged`), with the best trajectory found.
#[allow(clippy::too_many_lines, clippy::many_single_char_names)] // one algorithm, in the paper's names
pub fn ilqr(
    problem: &IlqrProblem,
    q0: &[f64],
    dq0: &[f64],
    tau_init: &[f64],
    max_iterations: usize,
    tolerance: f64,
    report: &mut dyn FnMut(usize, f64) -> Result<()>,
) -> Result<IlqrResult> {
    problem.check()?;
    let robot = problem.robot;
    let n = robot.dof();
    robot.check_joints("q0", q0)?;
    robot.check_joints("dq0", dq0)?;
    if n == 0 || tau_init.is_empty() || !tau_init.len().is_multiple_of(n) {
        return Err(Error::Shape {
            what: "tau_init",
            expected: format!("(steps, {n}) with steps ≥ 1"),
            got: format!("{} values", tau_init.len()),
        });
    }
    crate::error::ensure_finite("tau_init", tau_init)?;
    let steps = tau_init.len() / n;
    let nx = 2 * n;
    let x0: Vec<f64> = [q0, dq0].concat();
    let mut u = tau_init.to_vec();
    for uk in u.chunks_exact_mut(n) {
        problem.clamp(uk);
    }
    let (mut xs, mut cost) = problem.rollout(&x0, &u).ok_or_else(|| Error::InvalidArgument {
        what: "tau_init",
        reason: "the initial torques drive the state to overflow; start from smaller ones or a shorter step".into(),
    })?;
    let mut costs = vec![cost];
    let mut gains = vec![0.0; steps * n * nx];
    let mut feedforward = vec![0.0; steps * n];
    let (mut mu, mut converged, mut iterations) = (1e-6, false, 0);
    let q_diag = DMatrix::from_diagonal(&DVector::from_column_slice(&problem.state_weights));
    let qf_diag = DMatrix::from_diagonal(&DVector::from_column_slice(&problem.final_weights));
    let r_diag = DMatrix::from_diagonal(&DVector::from_column_slice(&problem.torque_weights));
    while iterations < max_iterations && !converged {
        iterations += 1;
        // The steps' linearisations about the current trajectory, in parallel.
        let lin: Vec<(DMatrix<f64>, DMatrix<f64>)> = (0..steps)
            .into_par_iter()
            .map_init(
                || robot.workspace(),
                |ws, k| {
                    let x = &xs[k * nx..(k + 1) * nx];
                    step_derivatives_with(
                        robot,
                        ws,
                        &x[..n],
                        &x[n..],
                        &u[k * n..(k + 1) * n],
                        &problem.gravity,
                        &Wrench::default(),
                        problem.dt,
                        problem.integrator,
                    )
                },
            )
            .collect::<Result<_>>()?;
        report(iterations, cost)?;
        // Backward, with μ raised until every Q_uu + μ1 is positive definite.
        let expected = loop {
            let dev = |k: usize| DVector::from_fn(nx, |i, _| xs[k * nx + i] - problem.goal[i]);
            let mut vx = &qf_diag * dev(steps);
            let mut vxx = qf_diag.clone();
            let (mut d1, mut d2) = (0.0, 0.0);
            let mut ok = true;
            for k in (0..steps).rev() {
                let (a, b) = &lin[k];
                let uk = DVector::from_column_slice(&u[k * n..(k + 1) * n]);
                let qx = &q_diag * dev(k) + a.tr_mul(&vx);
                let qu = &r_diag * &uk + b.tr_mul(&vx);
                let vxx_a = &vxx * a;
                let qxx = &q_diag + a.tr_mul(&vxx_a);
                let quu = &r_diag + b.tr_mul(&(&vxx * b));
                let qux = b.tr_mul(&vxx_a);
                let reg = &quu + DMatrix::identity(n, n) * mu;
                let lo: Vec<f64> = (0..n).map(|i| problem.tau_min[i] - uk[i]).collect();
                let hi: Vec<f64> = (0..n).map(|i| problem.tau_max[i] - uk[i]).collect();
                let Some((kk, free)) = box_step(&reg, &qu, &lo, &hi) else {
                    ok = false;
                    break;
                };
                let idx: Vec<usize> = (0..n).filter(|&i| free[i]).collect();
                let mut gain = DMatrix::zeros(n, nx);
                if !idx.is_empty() {
                    let hff = DMatrix::from_fn(idx.len(), idx.len(), |p, s| reg[(idx[p], idx[s])]);
                    let Some(chol) = hff.cholesky() else {
                        ok = false;
                        break;
                    };
                    let rhs = DMatrix::from_fn(idx.len(), nx, |p, c| -qux[(idx[p], c)]);
                    let kf = chol.solve(&rhs);
                    for (p, &i) in idx.iter().enumerate() {
                        gain.set_row(i, &kf.row(p));
                    }
                }
                d1 += kk.dot(&qu);
                d2 += 0.5 * kk.dot(&(&quu * &kk));
                let kt_quu = gain.tr_mul(&quu);
                vx = &qx + &kt_quu * &kk + gain.tr_mul(&qu) + qux.tr_mul(&kk);
                vxx = &qxx + &kt_quu * &gain + gain.tr_mul(&qux) + qux.tr_mul(&gain);
                vxx = (&vxx + vxx.transpose()) * 0.5;
                feedforward[k * n..(k + 1) * n].copy_from_slice(kk.as_slice());
                for i in 0..n {
                    for c in 0..nx {
                        gains[(k * n + i) * nx + c] = gain[(i, c)];
                    }
                }
            }
            if ok {
                break (d1, d2);
            }
            mu *= 10.0;
            if mu > MU_MAX {
                return Ok(result(n, &xs, u, gains, costs, iterations, false));
            }
        };
        // Forward: the line search.
        let mut alpha = 1.0;
        let mut accepted = None;
        while alpha >= ALPHA_MIN {
            let mut un = vec![0.0; steps * n];
            let mut x = x0.clone();
            let mut xn = Vec::with_capacity((steps + 1) * nx);
            xn.extend_from_slice(&x0);
            let mut c = 0.0;
            let mut failed = false;
            for k in 0..steps {
                let uk = &mut un[k * n..(k + 1) * n];
                for i in 0..n {
                    let fb: f64 = (0..nx)
                        .map(|j| gains[(k * n + i) * nx + j] * (x[j] - xs[k * nx + j]))
                        .sum();
                    uk[i] = u[k * n + i] + alpha * feedforward[k * n + i] + fb;
                }
                problem.clamp(uk);
                c += problem.step_cost(&x, uk);
                let (mut q, mut dq) = (x[..n].to_vec(), x[n..].to_vec());
                if step(
                    robot,
                    &mut q,
                    &mut dq,
                    uk,
                    &problem.gravity,
                    &Wrench::default(),
                    problem.dt,
                    problem.integrator,
                )
                .is_err()
                {
                    failed = true;
                    break;
                }
                x = [q, dq].concat();
                xn.extend_from_slice(&x);
            }
            if !failed {
                c += problem.final_cost(&x);
                let predicted = -(alpha * expected.0 + alpha * alpha * expected.1);
                if c.is_finite() && c < cost && (predicted <= 0.0 || (cost - c) >= 1e-4 * predicted) {
                    accepted = Some((xn, un, c));
                    break;
                }
            }
            alpha *= 0.5;
        }
        if let Some((xn, un, c)) = accepted {
            converged = (cost - c) <= tolerance * cost.abs().max(f64::MIN_POSITIVE);
            xs = xn;
            u = un;
            cost = c;
            costs.push(c);
            mu = (mu / 10.0).max(1e-9);
        } else {
            // No step lowers the cost: at a (local) minimum of the model, unless μ can still
            // shorten the step.
            mu *= 10.0;
            if mu > MU_MAX {
                converged = true;
            }
        }
    }
    report(iterations, cost)?;
    Ok(result(n, &xs, u, gains, costs, iterations, converged))
}

fn result(
    n: usize,
    xs: &[f64],
    tau: Vec<f64>,
    gains: Vec<f64>,
    costs: Vec<f64>,
    iterations: usize,
    converged: bool,
) -> IlqrResult {
    let (mut q, mut dq) = (Vec::with_capacity(xs.len() / 2), Vec::with_capacity(xs.len() / 2));
    for x in xs.chunks_exact(2 * n) {
        q.extend_from_slice(&x[..n]);
        dq.extend_from_slice(&x[n..]);
    }
    IlqrResult {
        q,
        dq,
        tau,
        gains,
        costs,
        iterations,
        converged,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::load;

    fn pendulum_problem(robot: &Robot, limit: f64) -> IlqrProblem<'_> {
        use std::f64::consts::FRAC_PI_2;
        IlqrProblem {
            robot,
            dt: 0.02,
            integrator: Integrator::Rk4,
            // In the plane of the joints: the double pendulum hangs along −y.
            gravity: Vector3::new(0.0, -9.81, 0.0),
            goal: vec![FRAC_PI_2, 0.0, 0.0, 0.0],
            state_weights: vec![0.0; 4],
            final_weights: vec![1000.0; 4],
            torque_weights: vec![1e-2; 2],
            tau_min: vec![-limit; 2],
            tau_max: vec![limit; 2],
        }
    }

    #[test]
    fn ilqr_swings_the_double_pendulum_up_within_its_torque_limits() {
        let r = load("planar_2r").unwrap();
        let limit = 6.0;
        let p = pendulum_problem(&r, limit);
        let steps = 200;
        let mut seen = Vec::new();
        let res = ilqr(
            &p,
            &[-std::f64::consts::FRAC_PI_2, 0.0],
            &[0.0, 0.0],
            &vec![0.0; steps * 2],
            200,
            1e-8,
            &mut |k, c| {
                seen.push((k, c));
                Ok(())
            },
        )
        .unwrap();
        assert!(res.converged, "{:?}", res.costs);
        // The cost only falls, and ends far below the start's.
        assert!(res.costs.windows(2).all(|w| w[1] < w[0]));
        assert!(res.costs.last().unwrap() < &(1e-2 * res.costs[0]), "{:?}", res.costs);
        // Upright at rest at the end, within the limits throughout.
        let end = &res.q[steps * 2..];
        assert!(
            (end[0] - std::f64::consts::FRAC_PI_2).abs() < 0.05 && end[1].abs() < 0.05,
            "{end:?}"
        );
        assert!(res.dq[steps * 2..].iter().all(|v| v.abs() < 0.3));
        assert!(res.tau.iter().all(|t| t.abs() <= limit));
        let peak = res.tau.iter().fold(0.0_f64, |a, t| a.max(t.abs()));
        assert!(peak > 0.99 * limit, "the limits should bind: {peak}");
        // The trajectory is the integrator's under its torques.
        let (mut q, mut dq) = (vec![-std::f64::consts::FRAC_PI_2, 0.0], vec![0.0, 0.0]);
        for k in 0..steps {
            step(
                &r,
                &mut q,
                &mut dq,
                &res.tau[2 * k..2 * k + 2],
                &p.gravity,
                &Wrench::default(),
                p.dt,
                p.integrator,
            )
            .unwrap();
        }
        assert_eq!(q, res.q[steps * 2..]);
        assert!(!seen.is_empty());
    }

    #[test]
    fn ilqr_refuses_bad_problems_and_stops_when_asked() {
        let r = load("planar_2r").unwrap();
        let mut p = pendulum_problem(&r, 5.0);
        p.torque_weights = vec![0.0, 1.0];
        let run = |p: &IlqrProblem| ilqr(p, &[0.0; 2], &[0.0; 2], &[0.0; 20], 10, 1e-6, &mut |_, _| Ok(()));
        assert!(matches!(
            run(&p),
            Err(Error::InvalidArgument {
                what: "torque_weights",
                ..
            })
        ));
        let mut p = pendulum_problem(&r, 5.0);
        p.tau_min = vec![1.0, 1.0];
        p.tau_max = vec![0.0, 0.0];
        assert!(matches!(run(&p), Err(Error::InvalidArgument { what: "tau_min", .. })));
        let p = pendulum_problem(&r, 5.0);
        assert!(matches!(
            ilqr(&p, &[0.0; 2], &[0.0; 2], &[0.0; 3], 10, 1e-6, &mut |_, _| Ok(())),
            Err(Error::Shape { what: "tau_init", .. })
        ));
        let stop = ilqr(&p, &[0.0; 2], &[0.0; 2], &[0.0; 20], 10, 1e-6, &mut |_, _| {
            Err(Error::InvalidArgument {
                what: "report",
                reason: "stop".into(),
            })
        });
        assert!(matches!(stop, Err(Error::InvalidArgument { what: "report", .. })));
    }
}
