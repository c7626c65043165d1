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
    step_derivatives_with(
        robot,
        &mut robot.workspace(),
        q,
        dq,
        tau,
        gravity,
        f_tip,
        dt,
        integrator,
    )
}

/// [`step_derivatives`] on a kept workspace (iLQR's linearisations, one workspace per thread).
#[allow(clippy::too_many_arguments)]
pub(crate) fn step_derivatives_with(
    robot: &Robot,
    ws: &mut crate::model::Workspace,
    q: &[f64],
    dq: &[f64],
    tau: &[f64],
    gravity: &Vector3<f64>,
    f_tip: &Wrench,
    dt: f64,
    integrator: Integrator,
) -> Result<(DMatrix<f64>, DMatrix<f64>)> {
    let total = linearize(robot, ws, q, dq, tau, gravity, f_tip, dt, integrator)?;
    let (n, w) = (robot.dof(), 3 * robot.dof());
    Ok((
        DMatrix::from_fn(2 * n, 2 * n, |i, k| total[i * w + k]),
        DMatrix::from_fn(2 * n, n, |i, k| total[i * w + 2 * n + k]),
    ))
}

/// [`step_derivatives`] on a kept workspace, into `a` (2n × 2n) and `b` (2n × n), both
/// row-major: for loops and batches of states, which then allocate no workspace per state.
///
/// # Errors
/// As [`super::step`]; [`crate::Error::Shape`] unless `a` has 4n² entries and `b` 2n².
#[allow(clippy::too_many_arguments)] // the state, the inputs, how to step, and the outputs
pub fn step_derivatives_into(
    robot: &Robot,
    ws: &mut crate::model::Workspace,
    q: &[f64],
    dq: &[f64],
    tau: &[f64],
    gravity: &Vector3<f64>,
    f_tip: &Wrench,
    dt: f64,
    integrator: Integrator,
    a: &mut [f64],
    b: &mut [f64],
) -> Result<()> {
    let n = robot.dof();
    for (what, out, len) in [("A", &*a, 4 * n * n), ("B", &*b, 2 * n * n)] {
        if out.len() != len {
            return Err(crate::Error::Shape {
                what,
                expected: format!("{len} values"),
                got: format!("{} values", out.len()),
            });
        }
    }
    let total = linearize(robot, ws, q, dq, tau, gravity, f_tip, dt, integrator)?;
    for (i, row) in total.chunks_exact(3 * n).enumerate() {
        a[i * 2 * n..(i + 1) * 2 * n].copy_from_slice(&row[..2 * n]);
        b[i * n..(i + 1) * n].copy_from_slice(&row[2 * n..]);
    }
    Ok(())
}

/// One stage's F = (θ̇, θ̈) and the blocks of its Jacobian: θ̈ into `ddq`, ∂θ̈/∂θ, ∂θ̈/∂θ̇ and
/// M⁻¹ (n × n each, row-major) into `fa`, `fb`, `fm`.
struct Stage {
    ddq: Vec<f64>,
    fa: Vec<f64>,
    fb: Vec<f64>,
    fm: Vec<f64>,
}

impl Stage {
    fn new(n: usize) -> Self {
        Self {
            ddq: vec![0.0; n],
            fa: vec![0.0; n * n],
            fb: vec![0.0; n * n],
            fm: vec![0.0; n * n],
        }
    }

    #[allow(clippy::too_many_arguments)]
    fn at(
        &mut self,
        robot: &Robot,
        ws: &mut crate::model::Workspace,
        q: &[f64],
        dq: &[f64],
        tau: &[f64],
        gravity: &Vector3<f64>,
        f_tip: &Wrench,
    ) -> Result<()> {
        robot.forward_dynamics_derivatives_into(
            ws,
            q,
            dq,
            tau,
            gravity,
            f_tip,
            &mut self.ddq,
            &mut self.fa,
            &mut self.fb,
            &mut self.fm,
        )
    }

    /// D = F_x Y + [0 F_u] (2n × 3n, row-major) for Y (2n × 3n): with F_x = [[0, 1],
    /// [∂θ̈/∂θ, ∂θ̈/∂θ̇]], D's θ rows are Y's θ̇ rows and its θ̇ rows [∂θ̈/∂θ ∂θ̈/∂θ̇] Y, half the
    /// product of the whole F_x.
    fn jacobian_times(&self, y: &[f64], d: &mut [f64], n: usize) {
        let w = 3 * n;
        d[..n * w].copy_from_slice(&y[n * w..2 * n * w]);
        for i in 0..n {
            let row = &mut d[(n + i) * w..(n + i + 1) * w];
            row.fill(0.0);
            for k in 0..n {
                let (a, b) = (self.fa[i * n + k], self.fb[i * n + k]);
                let (yq, yv) = (&y[k * w..(k + 1) * w], &y[(n + k) * w..(n + k + 1) * w]);
                for ((r, p), v) in row.iter_mut().zip(yq).zip(yv) {
                    *r = fused(b, *v, fused(a, *p, *r));
                }
            }
            for (r, m) in row[2 * n..].iter_mut().zip(&self.fm[i * n..(i + 1) * n]) {
                *r += m;
            }
        }
    }
}

/// a · b + c, fused where the target has FMA.
fn fused(a: f64, b: f64, c: f64) -> f64 {
    crate::linalg::fused(a, b, c)
}

/// [∂x'/∂x ∂x'/∂u] (2n × 3n, row-major) of one step (see [`step_derivatives`]), on flat buffers
/// allocated once per call.
#[allow(clippy::too_many_arguments)]
fn linearize(
    robot: &Robot,
    ws: &mut crate::model::Workspace,
    q: &[f64],
    dq: &[f64],
    tau: &[f64],
    gravity: &Vector3<f64>,
    f_tip: &Wrench,
    dt: f64,
    integrator: Integrator,
) -> Result<Vec<f64>> {
    check_dt(dt)?;
    let n = robot.dof();
    let w = 3 * n;
    // ∂x/∂(x, u) = [1 0], the identity on the state's 2n columns.
    let mut base = vec![0.0; 2 * n * w];
    for i in 0..2 * n {
        base[i * w + i] = 1.0;
    }
    let mut f = Stage::new(n);
    f.at(robot, ws, q, dq, tau, gravity, f_tip)?;
    let mut d = vec![0.0; 2 * n * w];
    f.jacobian_times(&base, &mut d, n);
    let mut total = base.clone();
    match integrator {
        Integrator::Euler => {
            for (t, x) in total.iter_mut().zip(&d) {
                *t += x * dt;
            }
        }
        Integrator::SemiImplicitEuler => {
            for (t, x) in total.iter_mut().zip(&d) {
                *t += x * dt;
            }
            // θ' = θ + dt θ̇': the θ rows plus dt times the θ̇' rows.
            let (position, velocity) = total.split_at_mut(n * w);
            for ((p, b), v) in position.iter_mut().zip(&base[..n * w]).zip(velocity.iter()) {
                *p = b + v * dt;
            }
        }
        Integrator::Rk4 => {
            // Σ w_i D_i with the weights 1, 2, 2, 1; stage i's state x + h k_{i−1}, its Jacobian
            // D_i = F_x(x_i) (base + h D_{i−1}) + [0 F_u(x_i)].
            let mut sum = d.clone();
            let (mut y, mut qs, mut vs) = (vec![0.0; 2 * n * w], vec![0.0; n], vec![0.0; n]);
            let mut k_prev = [dq.to_vec(), f.ddq.clone()];
            for (h, weight) in [(dt / 2.0, 2.0), (dt / 2.0, 2.0), (dt, 1.0)] {
                // θ = θ + h v_{i−1}, θ̇ = θ̇ + h a_{i−1}, as `step` forms it.
                for i in 0..n {
                    qs[i] = q[i] + h * k_prev[0][i];
                    vs[i] = dq[i] + h * k_prev[1][i];
                }
                f.at(robot, ws, &qs, &vs, tau, gravity, f_tip)?;
                for ((yy, b), x) in y.iter_mut().zip(&base).zip(&d) {
                    *yy = b + x * h;
                }
                f.jacobian_times(&y, &mut d, n);
                for (s, x) in sum.iter_mut().zip(&d) {
                    *s += weight * x;
                }
                k_prev = [vs.clone(), f.ddq.clone()];
            }
            for (t, s) in total.iter_mut().zip(&sum) {
                *t += s * (dt / 6.0);
            }
        }
    }
    Ok(total)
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
    fn the_into_form_equals_the_allocating_one_on_a_kept_workspace() {
        let g = Vector3::new(0.0, 0.0, -9.81);
        let r = load("ur5").unwrap();
        let mut ws = r.workspace();
        let (mut a, mut b) = (vec![0.0; 144], vec![0.0; 72]);
        for k in 0..3 {
            let q: Vec<f64> = (0..6).map(|i| (0.9 * f64::from(i) + f64::from(k)).sin()).collect();
            let dq: Vec<f64> = q.iter().map(|x| x.cos()).collect();
            let tau: Vec<f64> = q.iter().map(|x| 3.0 * x).collect();
            for integ in [Integrator::Euler, Integrator::SemiImplicitEuler, Integrator::Rk4] {
                let (ea, eb) = step_derivatives(&r, &q, &dq, &tau, &g, &Wrench::default(), 0.01, integ).unwrap();
                step_derivatives_into(
                    &r,
                    &mut ws,
                    &q,
                    &dq,
                    &tau,
                    &g,
                    &Wrench::default(),
                    0.01,
                    integ,
                    &mut a,
                    &mut b,
                )
                .unwrap();
                assert_eq!(DMatrix::from_row_slice(12, 12, &a), ea, "{integ:?}");
                assert_eq!(DMatrix::from_row_slice(12, 6, &b), eb, "{integ:?}");
            }
        }
        let err = step_derivatives_into(
            &r,
            &mut ws,
            &[0.0; 6],
            &[0.0; 6],
            &[0.0; 6],
            &g,
            &Wrench::default(),
            0.01,
            Integrator::Rk4,
            &mut a,
            &mut b[..71],
        )
        .unwrap_err();
        assert!(matches!(err, crate::Error::Shape { what: "B", .. }), "{err:?}");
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
