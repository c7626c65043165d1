//! The linearisation of one integrator step, for LQR, iLQR and MPC: with the state x = (θ, θ̇)
//! and the input u = τ (held over the step), x' ≈ A x + B u about (x, u), exactly the
//! derivatives of [`super::step`]'s arithmetic.
//!
//! With F(x, u) = (θ̇, FD(θ, θ̇, τ)), whose Jacobians are F_x = [[0, 1], [∂θ̈/∂θ, ∂θ̈/∂θ̇]] and
//! F_u = [[0], [M⁻¹]] (from [`Robot::forward_dynamics_derivatives_into`]):
//! - Euler, x' = x + dt F(x, u): A = 1 + dt F_x, B = dt F_u;
//! - semi-implicit Euler, θ̇' = θ̇ + dt θ̈ then θ' = θ + dt θ̇': the θ̇' rows as Euler's, the θ'
//!   rows (1, dt·1) plus dt times them;
//! - RK4, k_1 = F(x), k_2 = F(x + dt/2 k_1), k_3 = F(x + dt/2 k_2), k_4 = F(x + dt k_3) and
//!   x' = x + dt/6 (k_1 + 2k_2 + 2k_3 + k_4): each stage's Jacobian by the chain rule through the
//!   stage before, D_i = F_x(x_i) ∂x_i/∂(x, u) + [0, F_u(x_i)].

use super::integrate::{check_dt, Integrator};
use crate::error::Result;
use crate::model::Robot;
use crate::rigid::Wrench;
use nalgebra::{DMatrix, Vector3};

/// F at the state (θ, θ̇) and its Jacobian [F_x F_u] (2n × 3n).
fn stage(
    robot: &Robot,
    ws: &mut crate::model::Workspace,
    q: &[f64],
    dq: &[f64],
    tau: &[f64],
    gravity: &Vector3<f64>,
    f_tip: &Wrench,
) -> Result<(Vec<f64>, DMatrix<f64>)> {
    let n = q.len();
    let (mut ddq, mut a, mut b, mut minv) = (vec![0.0; n], vec![0.0; n * n], vec![0.0; n * n], vec![0.0; n * n]);
    robot.forward_dynamics_derivatives_into(ws, q, dq, tau, gravity, f_tip, &mut ddq, &mut a, &mut b, &mut minv)?;
    let mut d = DMatrix::zeros(2 * n, 3 * n);
    for i in 0..n {
        d[(i, n + i)] = 1.0;
        for k in 0..n {
            d[(n + i, k)] = a[i * n + k];
            d[(n + i, n + k)] = b[i * n + k];
            d[(n + i, 2 * n + k)] = minv[i * n + k];
        }
    }
    let mut f = dq.to_vec();
    f.extend_from_slice(&ddq);
    Ok((f, d))
}

/// The linearisation (A, B) of one step of `integrator` of length `dt` from the state (θ, θ̇)
/// under the torques τ (held over the step), gravity and the tip wrench as in
/// [`super::step`]: A (2n × 2n) = ∂x'/∂x and B (2n × n) = ∂x'/∂τ with x = (θ, θ̇) stacked.
///
/// # Errors
/// As [`super::step`].
///
/// # Example
/// ```
/// use screwkit::control::{step, step_derivatives, Integrator};
/// use screwkit::rigid::Wrench;
/// use nalgebra::Vector3;
/// let r = screwkit::model::load("three_link").unwrap();
/// let (q, dq, tau) = ([0.3, -0.2, 0.5], [0.1, 0.4, -0.3], [1.0, 0.5, -0.2]);
/// let g = Vector3::new(0.0, 0.0, -9.81);
/// let (a, b) = step_derivatives(&r, &q, &dq, &tau, &g, &Wrench::default(), 0.01, Integrator::Rk4).unwrap();
/// assert_eq!((a.shape(), b.shape()), ((6, 6), (6, 3)));
/// // a small change of τ₀ moves the next state by B's first column
/// let next = |tau: &[f64]| {
///     let (mut q1, mut dq1) = (q, dq);
///     step(&r, &mut q1, &mut dq1, tau, &g, &Wrench::default(), 0.01, Integrator::Rk4).unwrap();
///     [q1, dq1].concat()
/// };
/// let (up, down) = (next(&[1.0 + 1e-6, 0.5, -0.2]), next(&[1.0 - 1e-6, 0.5, -0.2]));
/// for i in 0..6 {
///     assert!(((up[i] - down[i]) / 2e-6 - b[(i, 0)]).abs() < 1e-8);
/// }
/// ```
#[allow(clippy::too_many_arguments)] // the state, the inputs, and how to step
pub fn step_derivatives(
    robot: &Robot,
    q: &[f64],
    dq: &[f64],
    tau: &[f64],
    gravity: &Vector3<f64>,
    f_tip: &Wrench,
    dt: f64,
    integrator: Integrator,
) -> Result<(DMatrix<f64>, DMatrix<f64>)> {
    check_dt(dt)?;
    let n = robot.dof();
    let mut ws = robot.workspace();
    // ∂x/∂(x, u) = [1 0].
    let mut base = DMatrix::zeros(2 * n, 3 * n);
    for i in 0..2 * n {
        base[(i, i)] = 1.0;
    }
    let total = match integrator {
        Integrator::Euler => {
            let (_, d) = stage(robot, &mut ws, q, dq, tau, gravity, f_tip)?;
            &base + d * dt
        }
        Integrator::SemiImplicitEuler => {
            let (_, d) = stage(robot, &mut ws, q, dq, tau, gravity, f_tip)?;
            let mut t = &base + d * dt;
            // θ' = θ + dt θ̇': the θ rows plus dt times the θ̇' rows.
            let velocity = t.rows(n, n).into_owned();
            let mut position = t.rows_mut(0, n);
            position.copy_from(&(base.rows(0, n) + velocity * dt));
            t
        }
        Integrator::Rk4 => {
            let offset =
                |x: &[f64], k: &[f64], h: f64| -> Vec<f64> { x.iter().zip(k).map(|(a, b)| a + h * b).collect() };
            let (k1, d1) = stage(robot, &mut ws, q, dq, tau, gravity, f_tip)?;
            // Stage i's state x + h k_{i−1}: θ = θ + h v_{i−1}, θ̇ = θ̇ + h a_{i−1}, as `step` forms it.
            let at = |k: &[f64], h: f64| (offset(q, &k[..n], h), offset(dq, &k[n..], h));
            let (q2, v2) = at(&k1, dt / 2.0);
            let (k2, f2) = stage(robot, &mut ws, &q2, &v2, tau, gravity, f_tip)?;
            let d2 = chain(&f2, &base, &d1, dt / 2.0, n);
            let (q3, v3) = at(&k2, dt / 2.0);
            let (k3, f3) = stage(robot, &mut ws, &q3, &v3, tau, gravity, f_tip)?;
            let d3 = chain(&f3, &base, &d2, dt / 2.0, n);
            let (q4, v4) = at(&k3, dt);
            let (_, f4) = stage(robot, &mut ws, &q4, &v4, tau, gravity, f_tip)?;
            let d4 = chain(&f4, &base, &d3, dt, n);
            &base + (d1 + (d2 + d3) * 2.0 + d4) * (dt / 6.0)
        }
    };
    Ok((
        total.columns(0, 2 * n).into_owned(),
        total.columns(2 * n, n).into_owned(),
    ))
}

/// D = F_x (base + h D_prev) + [0 F_u]: the Jacobian of F at a stage x + h k_prev.
fn chain(f: &DMatrix<f64>, base: &DMatrix<f64>, prev: &DMatrix<f64>, h: f64, n: usize) -> DMatrix<f64> {
    let fx = f.columns(0, 2 * n);
    let mut d = fx * (base + prev * h);
    let mut u = d.columns_mut(2 * n, n);
    u += f.columns(2 * n, n);
    d
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::control::step;
    use crate::model::load;
    use crate::model::samples::random_chain;

    #[test]
    fn step_derivatives_are_those_of_central_differences_of_the_step() {
        let g = Vector3::new(0.0, 0.0, -9.81);
        let f_tip = Wrench::new(Vector3::new(0.1, 0.2, -0.3), Vector3::new(1.0, -0.5, 2.0));
        for r in [load("ur5").unwrap(), load("three_link").unwrap(), random_chain(4)] {
            let n = r.dof();
            let q: Vec<f64> = (0..n).map(|i| (0.9 * i as f64 + 0.2).sin()).collect();
            let dq: Vec<f64> = (0..n).map(|i| (1.7 * i as f64).cos() * 0.5).collect();
            let tau: Vec<f64> = (0..n).map(|i| (0.4 * i as f64 - 1.0).sin() * 3.0).collect();
            for integ in [Integrator::Euler, Integrator::SemiImplicitEuler, Integrator::Rk4] {
                let dt = 0.01;
                let (a, b) = step_derivatives(&r, &q, &dq, &tau, &g, &f_tip, dt, integ).unwrap();
                let next = |x: &[f64], u: &[f64]| {
                    let (mut q1, mut dq1) = (x[..n].to_vec(), x[n..].to_vec());
                    step(&r, &mut q1, &mut dq1, u, &g, &f_tip, dt, integ).unwrap();
                    nalgebra::DVector::from_vec([q1, dq1].concat())
                };
                let x: Vec<f64> = [q.clone(), dq.clone()].concat();
                let h = 1e-6;
                for k in 0..2 * n {
                    let (mut xp, mut xm) = (x.clone(), x.clone());
                    xp[k] += h;
                    xm[k] -= h;
                    let col = (next(&xp, &tau) - next(&xm, &tau)) / (2.0 * h);
                    assert!((a.column(k) - &col).amax() < 1e-7, "{} {integ:?} A col {k}", r.name());
                }
                for k in 0..n {
                    let (mut up, mut um) = (tau.clone(), tau.clone());
                    up[k] += h;
                    um[k] -= h;
                    let col = (next(&x, &up) - next(&x, &um)) / (2.0 * h);
                    assert!((b.column(k) - &col).amax() < 1e-7, "{} {integ:?} B col {k}", r.name());
                }
            }
        }
    }

    #[test]
    fn a_bad_step_is_refused() {
        let r = load("three_link").unwrap();
        let g = Vector3::new(0.0, 0.0, -9.81);
        let err = step_derivatives(
            &r,
            &[0.0; 3],
            &[0.0; 3],
            &[0.0; 3],
            &g,
            &Wrench::default(),
            0.0,
            Integrator::Rk4,
        )
        .unwrap_err();
        assert!(
            matches!(err, crate::error::Error::InvalidArgument { what: "dt", .. }),
            "{err:?}"
        );
    }
}
