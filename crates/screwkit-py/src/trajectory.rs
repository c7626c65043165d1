//! Chapter 9 bindings: time scalings, paths, via points and the time-optimal time scaling.

use crate::convert::{self, matrix, rows4, times, to_array, transform, vector, Input};
use crate::errors::{to_py, OrRaise};
use crate::interrupt::Poll;
use crate::model::PyRobot;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use screwkit::rigid::Se3;
use screwkit::trajectory::{self as tr, JointPath, Limits, SampledPath, SplineEnds, TimeScaling, ViaPoints};
use screwkit::Error;

/// A time scaling s(t) from 0 to 1, at rest at both ends (MR §9.2.2). Build one with
/// `TimeScaling.cubic(T)`, `.quintic(T)`, `.trapezoidal(v=, a=, T=)` (any two) or
/// `.s_curve(v, a, j)`; call it with times to get (s, ṡ, s̈).
#[pyclass(name = "TimeScaling", module = "screwkit.trajectory", frozen)]
pub(crate) struct PyTimeScaling {
    inner: TimeScaling,
}

#[pymethods]
impl PyTimeScaling {
    /// cubic(T) -> TimeScaling: s = 3(t/T)² − 2(t/T)³ (MR eq. 9.4-9.5).
    #[staticmethod]
    #[pyo3(signature = (T))]
    #[allow(non_snake_case)]
    fn cubic(T: f64) -> PyResult<Self> {
        Ok(PyTimeScaling {
            inner: TimeScaling::cubic(T).or_raise()?,
        })
    }

    /// quintic(T) -> TimeScaling: s = 10(t/T)³ − 15(t/T)⁴ + 6(t/T)⁵ (MR §9.2.2.1).
    #[staticmethod]
    #[pyo3(signature = (T))]
    #[allow(non_snake_case)]
    fn quintic(T: f64) -> PyResult<Self> {
        Ok(PyTimeScaling {
            inner: TimeScaling::quintic(T).or_raise()?,
        })
    }

    /// trapezoidal(v=None, a=None, T=None) -> TimeScaling: from exactly two of the coasting
    /// velocity, the acceleration and the duration, with the book's feasibility checks
    /// (MR §9.2.2.2): v²/a ≤ 1, 1 < vT ≤ 2, aT² ≥ 4.
    #[staticmethod]
    #[pyo3(signature = (v = None, a = None, T = None))]
    #[allow(non_snake_case)]
    fn trapezoidal(v: Option<f64>, a: Option<f64>, T: Option<f64>) -> PyResult<Self> {
        Ok(PyTimeScaling {
            inner: TimeScaling::trapezoidal(v, a, T).or_raise()?,
        })
    }

    /// s_curve(v, a, j) -> TimeScaling: the shortest jerk-limited scaling with |ṡ| ≤ v,
    /// |s̈| ≤ a and |s⃛| ≤ j (MR §9.2.2.3).
    #[staticmethod]
    fn s_curve(v: f64, a: f64, j: f64) -> PyResult<Self> {
        Ok(PyTimeScaling {
            inner: TimeScaling::s_curve(v, a, j).or_raise()?,
        })
    }

    /// The duration T.
    #[getter]
    fn duration(&self) -> f64 {
        self.inner.duration()
    }

    /// The kind: "cubic", "quintic", "trapezoidal" or "s_curve".
    #[getter]
    fn kind(&self) -> &'static str {
        match self.inner {
            TimeScaling::Cubic { .. } => "cubic",
            TimeScaling::Quintic { .. } => "quintic",
            TimeScaling::Trapezoidal { .. } => "trapezoidal",
            _ => "s_curve",
        }
    }

    /// (s, ṡ, s̈) at t (a number or an array of times); (0, 0, 0) before 0, (1, 0, 0) after T.
    fn __call__<'py>(
        &self,
        py: Python<'py>,
        t: &Bound<'py, PyAny>,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>, Bound<'py, PyAny>)> {
        let x = Input::new(t, "t")?;
        let vals = x.values();
        screwkit::ensure_finite("t", &vals).or_raise()?;
        let (mut s, mut sd, mut sdd) = (
            Vec::with_capacity(vals.len()),
            Vec::with_capacity(vals.len()),
            Vec::new(),
        );
        for &ti in vals.iter() {
            let (a, b, c) = self.inner.eval(ti);
            s.push(a);
            sd.push(b);
            sdd.push(c);
        }
        let shape = x.shape().to_vec();
        Ok((
            to_array(py, s, &shape)?,
            to_array(py, sd, &shape)?,
            to_array(py, sdd, &shape)?,
        ))
    }

    fn __repr__(&self) -> String {
        format!("TimeScaling.{}(duration={})", self.kind(), self.inner.duration())
    }
}

type Triple<'py> = (Bound<'py, PyAny>, Bound<'py, PyAny>, Bound<'py, PyAny>);

fn eval_rows<'py>(
    py: Python<'py>,
    n: usize,
    t: &[f64],
    f: impl Fn(f64, &mut [f64], &mut [f64], &mut [f64]),
) -> PyResult<Triple<'py>> {
    // Refused before allocating: three (N, n) results that would not fit in memory.
    screwkit::batch::check_size("the samples", &[3, t.len(), n]).or_raise()?;
    let (mut q, mut dq, mut ddq) = (vec![0.0; t.len() * n], vec![0.0; t.len() * n], vec![0.0; t.len() * n]);
    for (k, &tk) in t.iter().enumerate() {
        let r = k * n..(k + 1) * n;
        f(tk, &mut q[r.clone()], &mut dq[r.clone()], &mut ddq[r]);
    }
    let shape = [t.len(), n];
    Ok((
        to_array(py, q, &shape)?,
        to_array(py, dq, &shape)?,
        to_array(py, ddq, &shape)?,
    ))
}

/// joint_line_sample(q_start, q_end, s) -> (theta, dtheta, ddtheta), each (N, n): the straight
/// line θ(s) = θ_start + s(θ_end − θ_start) (MR eq. 9.1) and its derivatives in s, at the
/// values s (N,).
#[pyfunction]
pub(crate) fn joint_line_sample<'py>(
    py: Python<'py>,
    q_start: &Bound<'py, PyAny>,
    q_end: &Bound<'py, PyAny>,
    s: &Bound<'py, PyAny>,
) -> PyResult<Triple<'py>> {
    let q0 = vector(q_start, "q_start", 0)?;
    let q1 = vector(q_end, "q_end", q0.len())?;
    let line = tr::JointLine::new(&q0, &q1).or_raise()?;
    let (s, _) = times(s, "s")?;
    screwkit::ensure_finite("s", &s).or_raise()?;
    eval_rows(py, q0.len(), &s, |x, a, b, c| line.eval_into(x, a, b, c))
}

/// via_points(times, points, t, order=3, velocities=None, accelerations=None, ends="natural")
/// -> (q, dq, ddq), each (N, n): the via-point trajectory through `points` (k, n) at `times`
/// (k,) (MR §9.3), cubic (order 3) or quintic (order 5), evaluated at t (N,). Velocities and
/// accelerations at the knots default to those of the C² cubic spline whose ends are "natural"
/// (zero second derivative) or "rest" (zero velocity).
#[pyfunction]
#[pyo3(signature = (times, points, t, order = 3, velocities = None, accelerations = None, ends = "natural"))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn via_points<'py>(
    py: Python<'py>,
    times: &Bound<'py, PyAny>,
    points: &Bound<'py, PyAny>,
    t: &Bound<'py, PyAny>,
    order: u32,
    velocities: Option<&Bound<'py, PyAny>>,
    accelerations: Option<&Bound<'py, PyAny>>,
    ends: &str,
) -> PyResult<Triple<'py>> {
    let knots = vector(times, "times", 0)?;
    let (p, _, n) = matrix(points, "points", knots.len(), 0)?;
    let opt = |x: Option<&Bound<'py, PyAny>>, what| x.map(|x| matrix(x, what, knots.len(), n).map(|m| m.0)).transpose();
    let (v, a) = (opt(velocities, "velocities")?, opt(accelerations, "accelerations")?);
    let ends = match ends {
        "natural" => SplineEnds::Natural,
        "rest" => SplineEnds::Clamped(vec![0.0; n], vec![0.0; n]),
        other => {
            return Err(to_py(&Error::InvalidArgument {
                what: "ends",
                reason: format!("expected \"natural\" or \"rest\", got {other:?}"),
            }))
        }
    };
    let traj = match order {
        3 if a.is_none() => ViaPoints::cubic(&knots, &p, n, v.as_deref(), &ends),
        3 => Err(Error::InvalidArgument {
            what: "accelerations",
            reason: "cubic segments take no knot accelerations; use order=5".into(),
        }),
        5 => ViaPoints::quintic(&knots, &p, n, v.as_deref(), a.as_deref(), &ends),
        _ => Err(Error::InvalidArgument {
            what: "order",
            reason: format!("expected 3 (cubic) or 5 (quintic), got {order}"),
        }),
    }
    .or_raise()?;
    let (t, _) = self::times(t, "t")?;
    screwkit::ensure_finite("t", &t).or_raise()?;
    eval_rows(py, n, &t, |x, a, b, c| traj.eval_into(x, a, b, c))
}

/// waypoints_sample(points, s) -> (theta, dtheta, ddtheta), each (N, n): the natural C² cubic
/// spline through the waypoints (k, n) with knots evenly spaced in s ∈ [0, 1], at s (N,).
#[pyfunction]
pub(crate) fn waypoints_sample<'py>(
    py: Python<'py>,
    points: &Bound<'py, PyAny>,
    s: &Bound<'py, PyAny>,
) -> PyResult<Triple<'py>> {
    let (p, _, n) = matrix(points, "qs", 0, 0)?;
    let path = tr::waypoints_path(&p, n).or_raise()?;
    let (s, _) = times(s, "s")?;
    screwkit::ensure_finite("s", &s).or_raise()?;
    eval_rows(py, n, &s, |x, a, b, c| JointPath::eval_into(&path, x, a, b, c))
}

fn pose_path<'py>(
    py: Python<'py>,
    x_start: &Bound<'py, PyAny>,
    x_end: &Bound<'py, PyAny>,
    s: &Bound<'py, PyAny>,
    tol: f64,
    f: fn(&Se3, &Se3, f64) -> Se3,
) -> PyResult<Bound<'py, PyAny>> {
    let (a, b) = (transform(x_start, "X_start", tol)?, transform(x_end, "X_end", tol)?);
    let (s, scalar) = times(s, "s")?;
    screwkit::ensure_finite("s", &s).or_raise()?;
    let flat: Vec<f64> = s.iter().flat_map(|&x| rows4(&f(&a, &b, x).to_matrix())).collect();
    if scalar {
        to_array(py, flat, &[4, 4])
    } else {
        to_array(py, flat, &[s.len(), 4, 4])
    }
}

/// screw_path(X_start, X_end, s, *, tol=1e-6) -> (4, 4) or (N, 4, 4): the constant screw
/// motion X(s) = X_start exp(log(X_start⁻¹ X_end) s) (MR eq. 9.7), exact at s = 1 also for
/// rotations by π.
#[pyfunction]
#[pyo3(signature = (X_start, X_end, s, *, tol = screwkit::rigid::DEFAULT_TOLERANCE))]
#[allow(non_snake_case)]
pub(crate) fn screw_path<'py>(
    py: Python<'py>,
    X_start: &Bound<'py, PyAny>,
    X_end: &Bound<'py, PyAny>,
    s: &Bound<'py, PyAny>,
    tol: f64,
) -> PyResult<Bound<'py, PyAny>> {
    pose_path(py, X_start, X_end, s, crate::convert::tolerance(tol)?, tr::screw_path)
}

/// cartesian_path(X_start, X_end, s, *, tol=1e-6) -> (4, 4) or (N, 4, 4): the decoupled
/// motion p(s) = p_start + s(p_end − p_start), R(s) = R_start exp(log(R_startᵀR_end) s)
/// (MR eq. 9.8-9.9).
#[pyfunction]
#[pyo3(signature = (X_start, X_end, s, *, tol = screwkit::rigid::DEFAULT_TOLERANCE))]
#[allow(non_snake_case)]
pub(crate) fn cartesian_path<'py>(
    py: Python<'py>,
    X_start: &Bound<'py, PyAny>,
    X_end: &Bound<'py, PyAny>,
    s: &Bound<'py, PyAny>,
    tol: f64,
) -> PyResult<Bound<'py, PyAny>> {
    pose_path(
        py,
        X_start,
        X_end,
        s,
        crate::convert::tolerance(tol)?,
        tr::cartesian_path,
    )
}

fn sampled_path(
    s: &Bound<'_, PyAny>,
    theta: &Bound<'_, PyAny>,
    dtheta: &Bound<'_, PyAny>,
    ddtheta: &Bound<'_, PyAny>,
) -> PyResult<SampledPath> {
    let s = vector(s, "s", 0)?;
    let (q, _, n) = matrix(theta, "theta", s.len(), 0)?;
    let (dq, _, _) = matrix(dtheta, "dtheta", s.len(), n)?;
    let (ddq, _, _) = matrix(ddtheta, "ddtheta", s.len(), n)?;
    SampledPath::new(n, s, q, dq, ddq).or_raise()
}

/// path_dynamics(robot, s, theta, dtheta, ddtheta, gravity=(0, 0, -9.81)) -> (m, c, g), each
/// (N, n): the path-constrained dynamics m(s)s̈ + c(s)ṡ² + g(s) = τ of a sampled path
/// θ(s), θ'(s), θ''(s) (MR eq. 9.32-9.33).
#[pyfunction]
#[pyo3(signature = (robot, s, theta, dtheta, ddtheta, gravity = None))]
pub(crate) fn path_dynamics<'py>(
    py: Python<'py>,
    robot: &PyRobot,
    s: &Bound<'py, PyAny>,
    theta: &Bound<'py, PyAny>,
    dtheta: &Bound<'py, PyAny>,
    ddtheta: &Bound<'py, PyAny>,
    gravity: Option<&Bound<'py, PyAny>>,
) -> PyResult<Triple<'py>> {
    let path = sampled_path(s, theta, dtheta, ddtheta)?;
    let g = convert::gravity(gravity)?;
    let r = &*robot.inner;
    let mut poll = Poll::new();
    let d = py.detach(|| tr::path_dynamics_checked(r, &path, &g, &mut || poll.check()));
    let d = poll.finish(d)?;
    let shape = [path.len(), path.n];
    Ok((
        to_array(py, d.m, &shape)?,
        to_array(py, d.c, &shape)?,
        to_array(py, d.g, &shape)?,
    ))
}

/// time_optimal(robot, s, theta, dtheta, ddtheta, tau_min, tau_max, dq_max=None, ddq_max=None,
/// gravity=(0, 0, -9.81)) -> dict of duration and the arrays t, s, s_dot, s_ddot, s_dot_limit (N,) and q,
/// dq, ddq, tau (N, n): the time-optimal, rest-to-rest time scaling of the sampled path
/// (MR §9.4). An infeasible path raises ScrewkitError saying at which s.
#[pyfunction]
#[pyo3(signature = (robot, s, theta, dtheta, ddtheta, tau_min, tau_max, dq_max = None, ddq_max = None, gravity = None))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn time_optimal<'py>(
    py: Python<'py>,
    robot: &PyRobot,
    s: &Bound<'py, PyAny>,
    theta: &Bound<'py, PyAny>,
    dtheta: &Bound<'py, PyAny>,
    ddtheta: &Bound<'py, PyAny>,
    tau_min: &Bound<'py, PyAny>,
    tau_max: &Bound<'py, PyAny>,
    dq_max: Option<&Bound<'py, PyAny>>,
    ddq_max: Option<&Bound<'py, PyAny>>,
    gravity: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let n = robot.inner.dof();
    let path = sampled_path(s, theta, dtheta, ddtheta)?;
    // Refused before allocating: the scaling's work and results, about sixteen (N, n) arrays,
    // where they would not fit in memory (a grid of 3e8 samples aborted the process).
    screwkit::batch::check_size("the time-optimal scaling", &[path.len(), n.max(1), 16]).or_raise()?;
    let limits = Limits {
        tau_min: vector(tau_min, "tau_min", n)?,
        tau_max: vector(tau_max, "tau_max", n)?,
        dq_max: dq_max.map(|x| vector(x, "dq_max", n)).transpose()?,
        ddq_max: ddq_max.map(|x| vector(x, "ddq_max", n)).transpose()?,
    };
    let g = convert::gravity(gravity)?;
    let r = &*robot.inner;
    // Ctrl-C is looked for every few thousand samples of each pass (about 0.4 s for 10⁵ samples).
    let mut poll = Poll::new();
    let out = py.detach(|| tr::time_optimal_checked(r, &path, &limits, &g, &mut || poll.check()));
    let out = poll.finish(out)?;
    let d = PyDict::new(py);
    let m = out.t.len();
    d.set_item("duration", out.duration)?;
    for (k, v) in [
        ("t", out.t),
        ("s", out.s),
        ("s_dot", out.s_dot),
        ("s_ddot", out.s_ddot),
        ("s_dot_limit", out.s_dot_limit),
    ] {
        d.set_item(k, to_array(py, v, &[m])?)?;
    }
    for (k, v) in [("q", out.q), ("dq", out.dq), ("ddq", out.ddq), ("tau", out.tau)] {
        d.set_item(k, to_array(py, v, &[m, n])?)?;
    }
    Ok(d)
}

/// time_optimal_check(robot, samples) -> None: raises ScrewkitError (a TooLarge error) when a
/// time-optimal scaling on `samples` samples of s would not fit in memory: the path's samples
/// (s, θ, θ', θ'', and their copies in the core) and the scaling's work and results, about 22
/// arrays (samples, n) in all. `trajectory.time_optimal` calls it before sampling the path.
#[pyfunction]
pub(crate) fn time_optimal_check(robot: &PyRobot, samples: usize) -> PyResult<()> {
    let n = robot.inner.dof().max(1);
    screwkit::batch::check_size("the time-optimal scaling", &[samples, n, 22]).or_raise()?;
    Ok(())
}

/// Adds this module's classes and functions.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyTimeScaling>()?;
    m.add_function(wrap_pyfunction!(joint_line_sample, m)?)?;
    m.add_function(wrap_pyfunction!(via_points, m)?)?;
    m.add_function(wrap_pyfunction!(waypoints_sample, m)?)?;
    m.add_function(wrap_pyfunction!(screw_path, m)?)?;
    m.add_function(wrap_pyfunction!(cartesian_path, m)?)?;
    m.add_function(wrap_pyfunction!(path_dynamics, m)?)?;
    m.add_function(wrap_pyfunction!(time_optimal, m)?)?;
    m.add_function(wrap_pyfunction!(time_optimal_check, m)?)?;
    Ok(())
}
