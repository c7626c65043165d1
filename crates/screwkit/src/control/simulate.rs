//! The simulation loop: the robot driven by constant torques, a table of them or a feedback law,
//! and the book library's `SimulateControl`.

use super::integrate::check_dt;
use super::{computed_torque_book, step, Controller, Integrator, Reference};
use crate::error::{ensure_finite, Error, Result};
use crate::model::Robot;
use crate::rigid::Wrench;
use nalgebra::{Vector3, Vector6};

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
    /// Where the run diverged, for [`simulate_partial`]: the rows above stop before that step.
    pub diverged: Option<Divergence>,
}

/// Where a simulation diverged: the first step whose end state is not finite or beyond
/// [`DIVERGENCE_BOUND`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Divergence {
    /// The step, from 1 (step k goes from t_{k-1} to t_k).
    pub step: usize,
    /// t_k = k dt (s).
    pub time: f64,
}

/// A joint value or velocity beyond this magnitude (or NaN, or infinite) counts as divergence:
/// no physical joint state comes near it, and one more step of the dynamics would overflow.
pub const DIVERGENCE_BOUND: f64 = 1e100;

/// A progress callback: called with the number of steps done; an error stops the run and is
/// returned (a caller's way to cancel, e.g. [`Error::Interrupted`]).
pub type Progress<'a> = &'a mut (dyn FnMut(usize) -> Result<()> + Send);

fn diverged(q: &[f64], dq: &[f64]) -> bool {
    q.iter().chain(dq).any(|x| x.is_nan() || x.abs() > DIVERGENCE_BOUND)
}

/// Simulates the robot from (θ_0, θ̇_0) for `steps` steps of `dt` under the torques (held over
/// each step) and the chosen integrator; `progress`, if given, is called with the number of
/// steps done after each step (and an error it returns stops the run).
///
/// # Errors
/// As [`step`] and the controller; [`Error::Shape`] for a torque vector or table of the wrong
/// size, [`Error::InvalidArgument`] for zero steps; [`Error::Diverged`] when the state blows up
/// (non-finite, or beyond [`DIVERGENCE_BOUND`]): [`simulate_partial`] returns the run up to there
/// instead; whatever `progress` returns.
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
    progress: Option<Progress<'_>>,
) -> Result<Simulation> {
    let sim = simulate_partial(robot, q0, dq0, torques, dt, steps, integrator, gravity, progress)?;
    match sim.diverged {
        Some(Divergence { step, time }) => Err(Error::Diverged { step, time }),
        None => Ok(sim),
    }
}

/// [`simulate`], but a run that diverges at step k returns `Ok` with the rows up to step k − 1
/// (the last finite state; t, θ, θ̇ of k rows, τ of k − 1) and `diverged` saying where.
///
/// # Errors
/// As [`simulate`], except divergence.
///
/// # Example
/// ```
/// use screwkit::control::{simulate_partial, Integrator, Torques};
/// use screwkit::model::load;
/// use nalgebra::Vector3;
/// let r = load("ur5").unwrap();
/// let g = Vector3::new(0.0, 0.0, -9.81);
/// // 1e12 N·m over steps of a second: the arm is thrown off at once.
/// let sim = simulate_partial(&r, &[0.3; 6], &[0.0; 6], Torques::Constant(&[1e12; 6]), 1.0, 100,
///                            Integrator::Euler, &g, None).unwrap();
/// let d = sim.diverged.unwrap();
/// assert_eq!(sim.t.len(), d.step);
/// ```
#[allow(clippy::too_many_arguments)] // as simulate
pub fn simulate_partial(
    robot: &Robot,
    q0: &[f64],
    dq0: &[f64],
    torques: Torques<'_>,
    dt: f64,
    steps: usize,
    integrator: Integrator,
    gravity: &Vector3<f64>,
    mut progress: Option<Progress<'_>>,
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
        diverged: None,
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
        // τ and gravity are checked finite, so a non-finite input to the dynamics inside the step
        // is an intermediate state that overflowed: divergence too (q, dq are then unchanged).
        let blew_up = match step(robot, &mut q, &mut dq, &tau, gravity, &none, dt, integrator) {
            Ok(()) => diverged(&q, &dq),
            Err(e) if matches!(e.root(), Error::NonFinite { .. }) => true,
            Err(e) => return Err(e),
        };
        if blew_up {
            out.diverged = Some(Divergence {
                step: k + 1,
                time: (k + 1) as f64 * dt,
            });
            break;
        }
        out.t.push((k + 1) as f64 * dt);
        out.q.extend_from_slice(&q);
        out.dq.extend_from_slice(&dq);
        out.tau.extend_from_slice(&tau);
        if let Some(p) = progress.as_mut() {
            p(k + 1)?;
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
///
/// [`computed_torque`]: super::computed_torque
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
    gains: [f64; 3],
    dt: f64,
    int_res: usize,
) -> Result<(Vec<f64>, Vec<f64>)> {
    simulate_control_book_checked(
        robot,
        model,
        q0,
        dq0,
        (gravity, gravity_model),
        f_tips,
        (q_d, dq_d, ddq_d),
        gains,
        (dt, int_res),
        &mut || Ok(()),
    )
}

/// [`simulate_control_book`], calling `check` after each row of the reference (from Python: a
/// look for Ctrl-C); an error of `check` stops the loop and is returned. The arguments are
/// grouped: `(gravity, gravity_model)`, `(q_d, dq_d, ddq_d)` and `(dt, int_res)`.
///
/// # Errors
/// As [`simulate_control_book`], or `check`'s.
#[allow(clippy::too_many_arguments)] // the book's signature, grouped
pub fn simulate_control_book_checked(
    robot: &Robot,
    model: &Robot,
    q0: &[f64],
    dq0: &[f64],
    (gravity, gravity_model): (&Vector3<f64>, &Vector3<f64>),
    f_tips: &[f64],
    (q_d, dq_d, ddq_d): (&[f64], &[f64], &[f64]),
    [kp, ki, kd]: [f64; 3],
    (dt, int_res): (f64, usize),
    check: &mut dyn FnMut() -> Result<()>,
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
        check()?;
    }
    Ok((taus, qs))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::load;

    const G: Vector3<f64> = Vector3::new(0.0, 0.0, -9.81);

    #[test]
    fn the_book_loop_calls_its_check_after_each_row_and_stops_on_its_error() {
        let r = load("three_link").unwrap();
        let g = Vector3::new(0.0, 0.0, -9.8);
        let rows = 40;
        let (q_d, zeros, tips) = (vec![0.1; 3 * rows], vec![0.0; 3 * rows], vec![0.0; 6 * rows]);
        let mut calls = 0;
        let checked = simulate_control_book_checked(
            &r,
            &r,
            &[0.0; 3],
            &[0.0; 3],
            (&g, &g),
            &tips,
            (&q_d, &zeros, &zeros),
            [20.0, 10.0, 18.0],
            (0.01, 5),
            &mut || {
                calls += 1;
                Ok(())
            },
        )
        .unwrap();
        let plain = simulate_control_book(
            &r,
            &r,
            &[0.0; 3],
            &[0.0; 3],
            &g,
            &g,
            &tips,
            &q_d,
            &zeros,
            &zeros,
            [20.0, 10.0, 18.0],
            0.01,
            5,
        )
        .unwrap();
        assert_eq!((checked, calls), (plain, rows));
        let mut calls = 0;
        let stopped = simulate_control_book_checked(
            &r,
            &r,
            &[0.0; 3],
            &[0.0; 3],
            (&g, &g),
            &tips,
            (&q_d, &zeros, &zeros),
            [20.0, 10.0, 18.0],
            (0.01, 5),
            &mut || {
                calls += 1;
                if calls == 7 {
                    Err(Error::Interrupted)
                } else {
                    Ok(())
                }
            },
        );
        assert!(matches!(stopped, Err(Error::Interrupted)) && calls == 7);
    }

    #[test]
    fn bad_simulations_are_refused() {
        let r = load("ur5").unwrap();
        let z = [0.0; 6];
        assert!(simulate(&r, &z, &z, Torques::Constant(&z), 0.0, 10, Integrator::Rk4, &G, None).is_err());
        assert!(simulate(&r, &z, &z, Torques::Table(&z), 0.01, 10, Integrator::Rk4, &G, None).is_err());
        assert!(simulate(&r, &z, &z, Torques::Constant(&z), 0.01, 0, Integrator::Euler, &G, None).is_err());
    }

    #[test]
    fn a_blow_up_is_an_error_and_the_partial_run_stops_before_it() {
        let r = load("ur5").unwrap();
        let (q0, tau) = ([0.3; 6], [1e12; 6]);
        let run = |partial: bool| {
            let (torques, dq0) = (Torques::Constant(&tau), [0.0; 6]);
            if partial {
                simulate_partial(&r, &q0, &dq0, torques, 1.0, 100, Integrator::Euler, &G, None)
            } else {
                simulate(&r, &q0, &dq0, torques, 1.0, 100, Integrator::Euler, &G, None)
            }
        };
        let Err(Error::Diverged { step, time }) = run(false) else {
            panic!("expected divergence")
        };
        assert!(step > 1 && step < 100 && time == step as f64);
        let part = run(true).unwrap();
        assert_eq!(part.diverged, Some(Divergence { step, time }));
        assert_eq!(
            (part.t.len(), part.q.len(), part.dq.len(), part.tau.len()),
            (step, 6 * step, 6 * step, 6 * (step - 1))
        );
        assert!(part.q.iter().chain(&part.dq).all(|x| x.abs() <= DIVERGENCE_BOUND));
        // a stable run is complete and says so
        let z = [0.0; 6];
        let calm = simulate_partial(&r, &z, &z, Torques::Constant(&z), 1e-3, 10, Integrator::Rk4, &G, None).unwrap();
        assert_eq!((calm.diverged, calm.t.len()), (None, 11));
    }

    #[test]
    fn an_error_from_the_progress_callback_stops_the_run() {
        let r = load("ur5").unwrap();
        let z = [0.0; 6];
        let mut calls = 0;
        let mut stop = |k: usize| {
            calls += 1;
            if k == 3 {
                Err(Error::Interrupted)
            } else {
                Ok(())
            }
        };
        let out = simulate(
            &r,
            &z,
            &z,
            Torques::Constant(&z),
            1e-3,
            100,
            Integrator::Rk4,
            &G,
            Some(&mut stop),
        );
        assert_eq!(out, Err(Error::Interrupted));
        assert_eq!(calls, 3);
    }
}
