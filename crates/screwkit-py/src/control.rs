//! Chapter 11 bindings: integrator steps, controllers and the simulation loop.

use crate::convert::{
    self, finite_vector, matrix, number_or_vector, row_or_rows, shape_error, to_array, transform, vector, Input,
};
use crate::errors::{to_py, OrRaise};
use crate::interrupt::Poll;
use crate::model::PyRobot;
use nalgebra::Vector6;
use pyo3::prelude::*;
use screwkit::control::{self as ctl, Controller, Gains, Integrator, Reference, TaskSpacePi, Torques};
use screwkit::rigid::{Twist, Wrench};
use screwkit::Error;

type Pair<'py> = (Bound<'py, PyAny>, Bound<'py, PyAny>);
type Sim<'py> = (
    Bound<'py, PyAny>,
    Bound<'py, PyAny>,
    Bound<'py, PyAny>,
    Bound<'py, PyAny>,
);

/// integrate_step(robot, q, dq, tau, dt, integrator="rk4", gravity=(0, 0, -9.81), f_tip=None)
/// -> (q, dq): one step of length dt under the torques tau (held over the step), by forward
/// dynamics and "euler" (the book's EulerStep), "semi-implicit-euler" or "rk4".
#[pyfunction]
#[pyo3(signature = (robot, q, dq, tau, dt, integrator = "rk4", gravity = None, f_tip = None))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn integrate_step<'py>(
    py: Python<'py>,
    robot: &PyRobot,
    q: &Bound<'py, PyAny>,
    dq: &Bound<'py, PyAny>,
    tau: &Bound<'py, PyAny>,
    dt: f64,
    integrator: &str,
    gravity: Option<&Bound<'py, PyAny>>,
    f_tip: Option<&Bound<'py, PyAny>>,
) -> PyResult<Pair<'py>> {
    let n = robot.inner.dof();
    let (mut q, mut dq, tau) = (vector(q, "q", n)?, vector(dq, "dq", n)?, vector(tau, "tau", n)?);
    let f = match f_tip {
        Some(f) => Wrench::from_vector(&Vector6::from_column_slice(&vector(f, "f_tip", 6)?)),
        None => Wrench::default(),
    };
    let (g, integ) = (convert::gravity(gravity)?, convert::integrator(integrator)?);
    ctl::step(&robot.inner, &mut q, &mut dq, &tau, &g, &f, dt, integ).or_raise()?;
    Ok((to_array(py, q, &[n])?, to_array(py, dq, &[n])?))
}

/// step_derivatives(robot, q, dq, tau, dt, integrator="rk4", gravity=(0, 0, -9.81), f_tip=None)
/// -> (A (..., 2n, 2n), B (..., 2n, n)): the linearisation x' ≈ A x + B u of one step of
/// `integrate_step` (x = (θ, θ̇) stacked, u = τ held over the step), the exact derivatives of
/// its arithmetic from the analytic forward-dynamics derivatives, for LQR and iLQR.
#[pyfunction]
#[pyo3(signature = (robot, q, dq, tau, dt, integrator = "rk4", gravity = None, f_tip = None))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn step_derivatives<'py>(
    py: Python<'py>,
    robot: &PyRobot,
    q: &Bound<'py, PyAny>,
    dq: &Bound<'py, PyAny>,
    tau: &Bound<'py, PyAny>,
    dt: f64,
    integrator: &str,
    gravity: Option<&Bound<'py, PyAny>>,
    f_tip: Option<&Bound<'py, PyAny>>,
) -> PyResult<Pair<'py>> {
    use crate::dispatch::{Arg, Method};
    let n = robot.inner.dof();
    let integ = convert::integrator(integrator)?;
    let args = [
        Arg::rows(q, "q", n),
        Arg::rows(dq, "dq", n),
        Arg::rows(tau, "tau", n),
        Arg::shared(gravity, "gravity", &screwkit::dynamics::DEFAULT_GRAVITY),
        Arg::shared(f_tip, "f_tip", &[0.0; 6]),
    ];
    let method = Method::new(&[2 * n * 3 * n], move |r, ws, x, out| {
        let g = nalgebra::Vector3::new(x[3][0], x[3][1], x[3][2]);
        let f = Wrench::from_vector(&Vector6::from_column_slice(x[4]));
        // Row-major A, then row-major B.
        let (oa, ob) = out.split_at_mut(4 * n * n);
        ctl::step_derivatives_into(r, ws, x[0], x[1], x[2], &g, &f, dt, integ, oa, ob)
    });
    robot.call_pair(py, args, method, (&[2 * n, 2 * n], &[2 * n, n]))
}

/// ilqr(robot, q0, dq0, goal, tau_init, dt, integrator="rk4", gravity=(0, 0, -9.81),
/// state_weights, final_weights, torque_weights, tau_min, tau_max, max_iterations, tolerance)
/// -> (q, dq, tau, gains, costs, iterations, converged): trajectory optimisation by iterative LQR
/// with torque limits (`screwkit.control.ilqr` documents it). Runs with the GIL released; Ctrl-C
/// stops it between iterations (KeyboardInterrupt).
#[pyfunction]
#[pyo3(signature = (robot, q0, dq0, goal, tau_init, dt, integrator, gravity, state_weights, final_weights,
    torque_weights, tau_min, tau_max, max_iterations, tolerance))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn ilqr<'py>(
    py: Python<'py>,
    robot: &PyRobot,
    q0: &Bound<'py, PyAny>,
    dq0: &Bound<'py, PyAny>,
    goal: &Bound<'py, PyAny>,
    tau_init: &Bound<'py, PyAny>,
    dt: f64,
    integrator: &str,
    gravity: Option<&Bound<'py, PyAny>>,
    state_weights: &Bound<'py, PyAny>,
    final_weights: &Bound<'py, PyAny>,
    torque_weights: &Bound<'py, PyAny>,
    tau_min: &Bound<'py, PyAny>,
    tau_max: &Bound<'py, PyAny>,
    max_iterations: usize,
    tolerance: f64,
) -> PyResult<Bound<'py, pyo3::types::PyTuple>> {
    let r = &*robot.inner;
    let n = r.dof();
    let (q0, dq0) = (vector(q0, "q0", n)?, vector(dq0, "dq0", n)?);
    let limits = |x: &Bound<'py, PyAny>, what: &'static str| -> PyResult<Vec<f64>> {
        // ±∞ are allowed (no limit); NaN is refused by the core.
        let arr = Input::new(x, what)?;
        if arr.shape() != [n] {
            return Err(shape_error(what, format!("({n},)"), arr.shape()));
        }
        Ok(arr.values().to_vec())
    };
    let tau = Input::new(tau_init, "tau_init")?;
    if tau.shape().len() != 2 || tau.shape()[1] != n {
        return Err(shape_error("tau_init", format!("(steps, {n})"), tau.shape()));
    }
    let problem = ctl::IlqrProblem {
        robot: r,
        dt,
        integrator: convert::integrator(integrator)?,
        gravity: convert::gravity(gravity)?,
        goal: vector(goal, "goal", 2 * n)?,
        state_weights: vector(state_weights, "state_weights", 2 * n)?,
        final_weights: vector(final_weights, "final_weights", 2 * n)?,
        torque_weights: vector(torque_weights, "torque_weights", n)?,
        tau_min: limits(tau_min, "tau_min")?,
        tau_max: limits(tau_max, "tau_max")?,
    };
    let tau_init = tau.values().to_vec();
    let steps = tau_init.len() / n.max(1);
    let mut poll = Poll::new();
    let res = py.detach(|| {
        ctl::ilqr(
            &problem,
            &q0,
            &dq0,
            &tau_init,
            max_iterations,
            tolerance,
            &mut |_, _| poll.check(),
        )
    });
    let res = poll.finish(res)?;
    let iterations = res.iterations;
    let costs = res.costs.len();
    let items: Vec<Bound<'py, PyAny>> = vec![
        to_array(py, res.q, &[steps + 1, n])?,
        to_array(py, res.dq, &[steps + 1, n])?,
        to_array(py, res.tau, &[steps, n])?,
        to_array(py, res.gains, &[steps, n, 2 * n])?,
        to_array(py, res.costs, &[costs])?,
        iterations.into_pyobject(py)?.into_any(),
        pyo3::types::PyBool::new(py, res.converged).to_owned().into_any(),
    ];
    pyo3::types::PyTuple::new(py, items)
}

fn gains(kp: &Bound<'_, PyAny>, ki: &Bound<'_, PyAny>, kd: &Bound<'_, PyAny>, n: usize) -> PyResult<Gains> {
    // A number applies to every joint.
    Ok(Gains {
        kp: number_or_vector(kp, "kp", n)?,
        ki: number_or_vector(ki, "ki", n)?,
        kd: number_or_vector(kd, "kd", n)?,
    })
}

fn reference(
    q_d: &Bound<'_, PyAny>,
    dq_d: Option<&Bound<'_, PyAny>>,
    ddq_d: Option<&Bound<'_, PyAny>>,
    n: usize,
) -> PyResult<Reference> {
    // A single row (n,) is a set point.
    let q = row_or_rows(q_d, "q_d", n)?;
    let dq = dq_d.map(|x| row_or_rows(x, "dq_d", n)).transpose()?;
    let ddq = ddq_d.map(|x| row_or_rows(x, "ddq_d", n)).transpose()?;
    Reference::new(n, q, dq, ddq).or_raise()
}

/// Reports to `callback(k)` (a Python callable: `screwkit.simulate` passes a tqdm bar's) about
/// two hundred times in a run, taking the GIL back only for those calls. An exception the
/// callback raises is dropped: reporting never stops a simulation. Between reports it looks
/// for Ctrl-C every 20 ms ([`Poll`]), which does stop it.
fn progress_reporter(
    steps: usize,
    callback: Option<Py<PyAny>>,
    poll: &mut Poll,
) -> impl FnMut(usize) -> screwkit::Result<()> + Send + '_ {
    let every = (steps / 200).max(1);
    move |k| {
        if let Some(cb) = &callback {
            if k % every == 0 || k == steps {
                Python::attach(|py| {
                    let _ = cb.call1(py, (k,));
                });
            }
        }
        poll.check()
    }
}

#[allow(clippy::too_many_arguments)] // the robot, the start, the torques, the stepping, gravity, reporting
fn run<'py>(
    py: Python<'py>,
    robot: &PyRobot,
    q0: &[f64],
    dq0: &[f64],
    torques: Torques<'_>,
    (dt, steps, integ): (f64, usize, Integrator),
    g: &nalgebra::Vector3<f64>,
    progress: Option<Py<PyAny>>,
) -> PyResult<Sim<'py>> {
    let n = robot.inner.dof();
    let r = &*robot.inner;
    for (what, count) in [("q", (steps.saturating_add(1), n)), ("tau", (steps, n))] {
        screwkit::batch::check_size(what, &[count.0, count.1]).or_raise()?;
    }
    let mut poll = Poll::new();
    let mut reporter = progress_reporter(steps, progress, &mut poll);
    let sim = py.detach(|| ctl::simulate_partial(r, q0, dq0, torques, dt, steps, integ, g, Some(&mut reporter)));
    drop(reporter);
    let sim = poll.finish(sim)?;
    let done = sim.t.len() - 1;
    let arrays = (
        to_array(py, sim.t, &[done + 1])?,
        to_array(py, sim.q, &[done + 1, n])?,
        to_array(py, sim.dq, &[done + 1, n])?,
        to_array(py, sim.tau, &[done, n])?,
    );
    match sim.diverged {
        None => Ok(arrays),
        Some(d) => Err(diverged(py, d, arrays)),
    }
}

/// `SimulationDivergedError` with its `step`, `time` and the partial `result` (t, q, dq, tau).
fn diverged(py: Python<'_>, d: ctl::Divergence, partial: Sim<'_>) -> PyErr {
    let err = to_py(&Error::Diverged {
        step: d.step,
        time: d.time,
    });
    let value = err.value(py);
    let set = || -> PyResult<()> {
        value.setattr("step", d.step)?;
        value.setattr("time", d.time)?;
        value.setattr("result", partial)?;
        Ok(())
    };
    match set() {
        Ok(()) => err,
        Err(e) => e,
    }
}

/// simulate_torques(robot, q0, dq0, tau, dt, steps, integrator="rk4", gravity=(0, 0, -9.81),
/// progress=None) -> (t (steps+1,), q (steps+1, n), dq (steps+1, n), tau (steps, n)): the
/// motion under constant torques tau (n,) or one row per step (steps, n); `progress(k)`, if
/// given, is called with the steps done, about 200 times.
#[pyfunction]
#[pyo3(signature = (robot, q0, dq0, tau, dt, steps, integrator = "rk4", gravity = None, progress = None))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn simulate_torques<'py>(
    py: Python<'py>,
    robot: &PyRobot,
    q0: &Bound<'py, PyAny>,
    dq0: &Bound<'py, PyAny>,
    tau: &Bound<'py, PyAny>,
    dt: f64,
    steps: usize,
    integrator: &str,
    gravity: Option<&Bound<'py, PyAny>>,
    progress: Option<Py<PyAny>>,
) -> PyResult<Sim<'py>> {
    let n = robot.inner.dof();
    let (q0, dq0) = (vector(q0, "q0", n)?, vector(dq0, "dq0", n)?);
    let t = Input::new(tau, "tau")?;
    let vals = t.values().into_owned();
    let source = match t.shape() {
        [m] if *m == n => Torques::Constant(&vals),
        [r, m] if *m == n && *r == steps => Torques::Table(&vals),
        s => return Err(shape_error("tau", format!("({n},) or ({steps}, {n})"), s)),
    };
    let (g, integ) = (convert::gravity(gravity)?, convert::integrator(integrator)?);
    run(py, robot, &q0, &dq0, source, (dt, steps, integ), &g, progress)
}

/// simulate_controlled(robot, q0, dq0, kind, kp, ki, kd, q_d, dq_d, ddq_d, dt, steps,
/// integrator="rk4", gravity=(0, 0, -9.81), model=None, model_gravity=None, progress=None)
/// -> (t, q, dq, tau) as simulate_torques: the closed loop under "pid" (with gravity
/// compensation from `model` if given) or "computed_torque" (with `model`, default the robot).
/// The reference rows (steps, n) or a set point (n,); dq_d and ddq_d default to zero.
#[pyfunction]
#[pyo3(signature = (robot, q0, dq0, kind, kp, ki, kd, q_d, dq_d, ddq_d, dt, steps, integrator = "rk4",
                    gravity = None, model = None, model_gravity = None, progress = None))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn simulate_controlled<'py>(
    py: Python<'py>,
    robot: &PyRobot,
    q0: &Bound<'py, PyAny>,
    dq0: &Bound<'py, PyAny>,
    kind: &str,
    kp: &Bound<'py, PyAny>,
    ki: &Bound<'py, PyAny>,
    kd: &Bound<'py, PyAny>,
    q_d: &Bound<'py, PyAny>,
    dq_d: Option<&Bound<'py, PyAny>>,
    ddq_d: Option<&Bound<'py, PyAny>>,
    dt: f64,
    steps: usize,
    integrator: &str,
    gravity: Option<&Bound<'py, PyAny>>,
    model: Option<&PyRobot>,
    model_gravity: Option<&Bound<'py, PyAny>>,
    progress: Option<Py<PyAny>>,
) -> PyResult<Sim<'py>> {
    let n = robot.inner.dof();
    let (q0, dq0) = (vector(q0, "q0", n)?, vector(dq0, "dq0", n)?);
    let gains = self::gains(kp, ki, kd, n)?;
    let reference = self::reference(q_d, dq_d, ddq_d, n)?;
    let (g, integ) = (convert::gravity(gravity)?, convert::integrator(integrator)?);
    let g_model = match model_gravity {
        Some(x) => convert::gravity(Some(x))?,
        None => g,
    };
    if let Some(m) = model {
        if m.inner.dof() != n {
            return Err(to_py(&Error::Shape {
                what: "model",
                expected: format!("a model of {n} joints"),
                got: format!("{} joints", m.inner.dof()),
            }));
        }
    }
    let mut controller: Box<dyn Controller> = match kind {
        "pid" => Box::new(ctl::Pid::new(gains, reference, model.map(|m| (&*m.inner, g_model))).or_raise()?),
        "computed_torque" => {
            let m = model.map_or(&*robot.inner, |m| &*m.inner);
            Box::new(ctl::ComputedTorque::new(m, g_model, gains, reference).or_raise()?)
        }
        other => {
            return Err(to_py(&Error::InvalidArgument {
                what: "kind",
                reason: format!("expected \"pid\" or \"computed_torque\", got {other:?}"),
            }))
        }
    };
    run(
        py,
        robot,
        &q0,
        &dq0,
        Torques::Controller(&mut *controller),
        (dt, steps, integ),
        &g,
        progress,
    )
}

/// computed_torque(model, q, dq, e_int, gravity, q_d, dq_d, ddq_d, kp, ki, kd) -> (n,): the
/// computed-torque law τ = M̃(θ)(θ̈_d + K_p θ_e + K_i e_int + K_d θ̇_e) + h̃(θ, θ̇) (MR eq.
/// 11.35), gains numbers or per joint (n,). With book_integral=True it is the book library's
/// ComputedTorque: e_int = eint + θ_e, and scalar gains.
#[pyfunction]
#[pyo3(signature = (model, q, dq, e_int, gravity, q_d, dq_d, ddq_d, kp, ki, kd, *, book_integral = false))]
#[allow(clippy::too_many_arguments, clippy::fn_params_excessive_bools)]
pub(crate) fn computed_torque<'py>(
    py: Python<'py>,
    model: &PyRobot,
    q: &Bound<'py, PyAny>,
    dq: &Bound<'py, PyAny>,
    e_int: &Bound<'py, PyAny>,
    gravity: &Bound<'py, PyAny>,
    q_d: &Bound<'py, PyAny>,
    dq_d: &Bound<'py, PyAny>,
    ddq_d: &Bound<'py, PyAny>,
    kp: &Bound<'py, PyAny>,
    ki: &Bound<'py, PyAny>,
    kd: &Bound<'py, PyAny>,
    book_integral: bool,
) -> PyResult<Bound<'py, PyAny>> {
    let n = model.inner.dof();
    let v = |x: &Bound<'py, PyAny>, what| vector(x, what, n);
    let (q, dq, e, qd, dqd, ddqd) = (
        v(q, "thetalist")?,
        v(dq, "dthetalist")?,
        v(e_int, "eint")?,
        v(q_d, "thetalistd")?,
        v(dq_d, "dthetalistd")?,
        v(ddq_d, "ddthetalistd")?,
    );
    let g = convert::gravity(Some(gravity))?;
    let gains = self::gains(kp, ki, kd, n)?;
    let tau = if book_integral {
        ctl::computed_torque_book(
            &model.inner,
            &q,
            &dq,
            &e,
            &g,
            &qd,
            &dqd,
            &ddqd,
            [gains.kp[0], gains.ki[0], gains.kd[0]],
        )
    } else {
        ctl::computed_torque(&model.inner, &q, &dq, &e, &g, &qd, &dqd, &ddqd, &gains)
    }
    .or_raise()?;
    to_array(py, tau.as_slice().to_vec(), &[n])
}

/// simulate_control_book(robot, model, q0, dq0, gravity, gravity_model, f_tips, q_d, dq_d,
/// ddq_d, kp, ki, kd, dt, int_res) -> (taus (N, n), thetas (N, n)): the book library's
/// SimulateControl loop (computed torque with the model, int_res Euler steps per row); f_tips
/// None for no tip wrenches.
#[pyfunction]
#[allow(clippy::too_many_arguments)]
pub(crate) fn simulate_control_book<'py>(
    py: Python<'py>,
    robot: &PyRobot,
    model: &PyRobot,
    q0: &Bound<'py, PyAny>,
    dq0: &Bound<'py, PyAny>,
    gravity: &Bound<'py, PyAny>,
    gravity_model: &Bound<'py, PyAny>,
    f_tips: Option<&Bound<'py, PyAny>>,
    q_d: &Bound<'py, PyAny>,
    dq_d: &Bound<'py, PyAny>,
    ddq_d: &Bound<'py, PyAny>,
    kp: f64,
    ki: f64,
    kd: f64,
    dt: f64,
    int_res: usize,
) -> PyResult<Pair<'py>> {
    let n = robot.inner.dof();
    let (q0, dq0) = (vector(q0, "thetalist", n)?, vector(dq0, "dthetalist", n)?);
    let (qd, rows, _) = matrix(q_d, "thetamatd", 0, n)?;
    let (dqd, _, _) = matrix(dq_d, "dthetamatd", rows, n)?;
    let (ddqd, _, _) = matrix(ddq_d, "ddthetamatd", rows, n)?;
    let f = match f_tips {
        Some(f) => matrix(f, "Ftipmat", rows, 6)?.0,
        None => vec![0.0; rows * 6],
    };
    let (g, gm) = (convert::gravity(Some(gravity))?, convert::gravity(Some(gravity_model))?);
    let (r, m) = (&*robot.inner, &*model.inner);
    // Ctrl-C is looked for after each row (the GIL retaken at most every 20 ms to do so).
    let mut poll = Poll::new();
    let res = py.detach(|| {
        ctl::simulate_control_book_checked(
            r,
            m,
            &q0,
            &dq0,
            (&g, &gm),
            &f,
            (&qd, &dqd, &ddqd),
            [kp, ki, kd],
            (dt, int_res),
            &mut || poll.check(),
        )
    });
    let (taus, qs) = poll.finish(res)?;
    Ok((to_array(py, taus, &[rows, n])?, to_array(py, qs, &[rows, n])?))
}

/// task_space_command(robot, q, X_d, V_d, kp, ki, integral, dt) -> (V_b (6,), X_err (6,),
/// dq (n,), integral (6,)): task-space feedforward plus PI control (MR eq. 11.16),
/// V_b = [Ad_{X⁻¹X_d}]V_d + K_p X_e + K_i ∫X_e, θ̇ = J_b† V_b; the returned integral includes
/// X_e dt. Gains are numbers or per twist component (6,).
#[pyfunction]
#[pyo3(signature = (robot, q, X_d, V_d, kp, ki, integral, dt))]
#[allow(non_snake_case, clippy::too_many_arguments)]
pub(crate) fn task_space_command<'py>(
    py: Python<'py>,
    robot: &PyRobot,
    q: &Bound<'py, PyAny>,
    X_d: &Bound<'py, PyAny>,
    V_d: &Bound<'py, PyAny>,
    kp: &Bound<'py, PyAny>,
    ki: &Bound<'py, PyAny>,
    integral: &Bound<'py, PyAny>,
    dt: f64,
) -> PyResult<Sim<'py>> {
    let n = robot.inner.dof();
    let q = vector(q, "q", n)?;
    let x_d = transform(X_d, "X_d", screwkit::rigid::DEFAULT_TOLERANCE)?;
    let v_d = Twist::from_vector(&Vector6::from_column_slice(&vector(V_d, "V_d", 6)?));
    let g6 = self::gains(kp, ki, ki, 6)?;
    let integral = finite_vector(integral, "integral", 6)?;
    let arr = |v: &[f64]| -> [f64; 6] { [v[0], v[1], v[2], v[3], v[4], v[5]] };
    let mut c = TaskSpacePi::new(arr(&g6.kp), arr(&g6.ki));
    c.integral = Vector6::from_column_slice(&integral);
    let out = c.command(&robot.inner, &q, &x_d, &v_d, dt).or_raise()?;
    Ok((
        to_array(py, out.v_b.to_vector().as_slice().to_vec(), &[6])?,
        to_array(py, out.x_err.to_vector().as_slice().to_vec(), &[6])?,
        to_array(py, out.dq.as_slice().to_vec(), &[n])?,
        to_array(py, c.integral.as_slice().to_vec(), &[6])?,
    ))
}

/// Adds this module's functions.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(integrate_step, m)?)?;
    m.add_function(wrap_pyfunction!(step_derivatives, m)?)?;
    m.add_function(wrap_pyfunction!(ilqr, m)?)?;
    m.add_function(wrap_pyfunction!(simulate_torques, m)?)?;
    m.add_function(wrap_pyfunction!(simulate_controlled, m)?)?;
    m.add_function(wrap_pyfunction!(computed_torque, m)?)?;
    m.add_function(wrap_pyfunction!(simulate_control_book, m)?)?;
    m.add_function(wrap_pyfunction!(task_space_command, m)?)?;
    Ok(())
}
