//! Chapter 6 bindings: `Robot.ik`, `Robot.ik_all`, the `IkResult` they return, the closed forms
//! of the planar arms, and the book's Newton-Raphson for `screwkit.mr`.

use crate::convert::{count_at_least, finite_vector, screw_columns, targets, to_array, tolerance, transform, Input};
use crate::errors::{to_py, IkNotConvergedError, OrRaise};
use crate::model::PyRobot;
use crate::MR_TOLERANCE;
use numpy::IntoPyArray;
use pyo3::prelude::*;
use pyo3::types::PyList;
use screwkit::ik::analytic::{self, ANALYTIC_TOLERANCE};
use screwkit::ik::newton::{self, BOOK_MAX_ITERATIONS};
use screwkit::ik::solver::DEFAULT_REST_GAIN;
use screwkit::ik::{IkOptions, IkSolution, DEFAULT_IK_TOLERANCE, DEFAULT_MAX_ITERATIONS, DEFAULT_RESTARTS};
use screwkit::model::Frame;
use screwkit::Error;

/// What `Robot.ik` found: `q`, whether it `converged`, the `iterations` and `attempts` it took,
/// and the errors ‖ω_b‖ (`error_omega`, rad) and ‖v_b‖ (`error_v`, m) of the twist
/// log(T_sb(q)⁻¹ T_sd) at `q`. When the solve did not converge, `q` is the best guess. For a
/// batch of targets every field is an array over the batch. `check()` raises
/// `IkNotConvergedError` unless every solve converged.
#[pyclass(name = "IkResult", module = "screwkit", frozen)]
pub(crate) struct PyIkResult {
    /// The joint values, (n,) or (..., n).
    #[pyo3(get)]
    q: Py<PyAny>,
    /// Whether the tolerances were met: a bool, or a bool array over the batch.
    #[pyo3(get)]
    converged: Py<PyAny>,
    /// Iterations over all attempts.
    #[pyo3(get)]
    iterations: Py<PyAny>,
    /// Attempts made: 1 plus the random restarts used.
    #[pyo3(get)]
    attempts: Py<PyAny>,
    /// ‖ω_b‖ at q (rad).
    #[pyo3(get)]
    error_omega: Py<PyAny>,
    /// ‖v_b‖ at q (m).
    #[pyo3(get)]
    error_v: Py<PyAny>,
    solutions: Vec<IkSolution>,
    batched: bool,
    tol: (f64, f64),
}

#[pymethods]
impl PyIkResult {
    /// Returns this result if every solve converged; otherwise raises `IkNotConvergedError`,
    /// whose `best`, `error_omega` and `error_v` attributes hold the (first) failure's best guess
    /// and errors, and `index` its position in the batch (None for a single target).
    fn check(slf: &Bound<'_, Self>) -> PyResult<Py<Self>> {
        let me = slf.get();
        let Some((index, failed)) = me.solutions.iter().enumerate().find(|(_, s)| !s.converged) else {
            return Ok(slf.clone().unbind());
        };
        let opts = IkOptions {
            tol_omega: me.tol.0,
            tol_v: me.tol.1,
            ..IkOptions::default()
        };
        let err = failed.clone().into_result(&opts).map(|_| ()).unwrap_err();
        let mut msg = err.to_string();
        if me.batched {
            msg = format!("item {index} of the batch: {msg}");
        }
        let py = slf.py();
        let exc = IkNotConvergedError::new_err(msg);
        let value = exc.value(py);
        value.setattr("best", failed.q.clone().into_pyarray(py))?;
        value.setattr("error_omega", failed.error_omega)?;
        value.setattr("error_v", failed.error_v)?;
        value.setattr("index", if me.batched { Some(index) } else { None })?;
        Err(exc)
    }

    fn __repr__(&self) -> String {
        if self.batched {
            let ok = self.solutions.iter().filter(|s| s.converged).count();
            format!("IkResult({} targets, {ok} converged)", self.solutions.len())
        } else {
            let s = &self.solutions[0];
            format!(
                "IkResult(converged={}, iterations={}, attempts={}, error_omega={:.2e}, error_v={:.2e}, q={:?})",
                if s.converged { "True" } else { "False" },
                s.iterations,
                s.attempts,
                s.error_omega,
                s.error_v,
                s.q.iter().map(|x| (x * 1e6).round() / 1e6).collect::<Vec<_>>()
            )
        }
    }

    /// Pickles (and so copies) as its solutions, batch shape and tolerances.
    #[allow(clippy::type_complexity)]
    fn __reduce__<'py>(
        slf: &Bound<'py, Self>,
    ) -> PyResult<(
        Bound<'py, PyAny>,
        (
            Vec<(Vec<f64>, bool, usize, usize, f64, f64)>,
            Vec<usize>,
            usize,
            (f64, f64),
        ),
    )> {
        let me = slf.get();
        let py = slf.py();
        let rebuild = py.import("screwkit._core")?.getattr("_ik_result_from_state")?;
        let q = me.q.bind(py).cast::<numpy::PyUntypedArray>()?;
        let shape = numpy::PyUntypedArrayMethods::shape(q).to_vec();
        let (lead, n) = (shape[..shape.len() - 1].to_vec(), shape[shape.len() - 1]);
        let sols = me
            .solutions
            .iter()
            .map(|s| {
                (
                    s.q.clone(),
                    s.converged,
                    s.iterations,
                    s.attempts,
                    s.error_omega,
                    s.error_v,
                )
            })
            .collect();
        Ok((rebuild, (sols, lead, n, me.tol)))
    }

    fn __bool__(&self) -> PyResult<bool> {
        Err(crate::errors::ScrewkitError::new_err(
            "an IkResult has no truth value: test result.converged (or call result.check())",
        ))
    }
}

#[pymethods]
impl PyRobot {
    /// ik(T_sd, q0=None, *, tol_omega=1e-6, tol_v=1e-6, respect_limits=True, max_iterations=100,
    /// restarts=200, seed=0, rest=None, rest_gain=0.5, progress=None) -> IkResult
    ///
    /// Inverse kinematics (MR §6.2): joint values q with T_sb(q) = T_sd, by damped least squares
    /// (Levenberg-Marquardt with damping that vanishes at the target), revolute angles wrapped,
    /// every iterate kept inside the joint limits when `respect_limits`, and up to `restarts`
    /// seeded random restarts (the same seed gives the same answer). `q0` defaults to the
    /// middle of the joint ranges (or `rest`). `rest` (n,) pulls a redundant arm toward that
    /// posture in the null space of its Jacobian, with gain `rest_gain`.
    ///
    /// A target it cannot reach is not an exception: the result has `converged=False` and the
    /// best guess with its errors; `result.check()` raises then. T_sd of shape (N, 4, 4) solves
    /// the N targets in parallel (q0 is then (n,) or (N, n)). A batch of at least
    /// `IK_PROGRESS_MIN_TARGETS` shows a tqdm bar on stderr when that is a terminal; `progress`
    /// forces it on or off. The bar advances between chunks of the batch, each solved in
    /// parallel with the GIL released; the answers are the same with or without it.
    #[pyo3(signature = (T_sd, q0 = None, *, tol_omega = DEFAULT_IK_TOLERANCE, tol_v = DEFAULT_IK_TOLERANCE,
        respect_limits = true, max_iterations = DEFAULT_MAX_ITERATIONS as i64, restarts = DEFAULT_RESTARTS as i64,
        seed = 0, rest = None, rest_gain = DEFAULT_REST_GAIN, progress = None))]
    #[allow(non_snake_case, clippy::too_many_arguments)]
    fn ik(
        &self,
        py: Python<'_>,
        T_sd: &Bound<'_, PyAny>,
        q0: Option<&Bound<'_, PyAny>>,
        tol_omega: f64,
        tol_v: f64,
        respect_limits: bool,
        max_iterations: i64,
        restarts: i64,
        seed: u64,
        rest: Option<&Bound<'_, PyAny>>,
        rest_gain: f64,
        progress: Option<bool>,
    ) -> PyResult<PyIkResult> {
        let n = self.inner.dof();
        let rest = rest.map(|r| finite_vector(r, "thetalist", n)).transpose()?;
        let opts = IkOptions {
            tol_omega,
            tol_v,
            respect_limits,
            max_iterations: count_at_least("max_iterations", max_iterations, 1)?,
            restarts: count_at_least("restarts", restarts, 0)?,
            seed,
            rest,
            rest_gain,
        };
        let (items, lead) = targets(T_sd)?;
        let starts: Vec<Vec<f64>> = match q0 {
            None => Vec::new(),
            Some(q) => {
                let x = Input::new(q, "q0")?;
                let q_lead = x.leading(&[n])?;
                if !(q_lead.is_empty() || q_lead == lead) {
                    return Err(to_py(&Error::Shape {
                        what: "q0",
                        expected: format!("({n},) or the targets' batch dimensions {lead:?} then {n}"),
                        got: format!("{:?}", x.shape()),
                    }));
                }
                x.values().chunks_exact(n).map(<[f64]>::to_vec).collect()
            }
        };
        let robot = &*self.inner;
        let solutions = if lead.is_empty() {
            vec![robot
                .ik(&items[0], starts.first().map(Vec::as_slice), &opts)
                .or_raise()?]
        } else {
            let solved = batch_with_progress(py, robot, &items, &starts, &opts, progress);
            if solved.is_err() {
                // stopped midway (Ctrl-C): millions of targets go without delaying the error
                let bytes = items.len() * std::mem::size_of::<screwkit::rigid::Se3>();
                crate::interrupt::free_later((items, starts), bytes);
            }
            solved?
        };
        result(py, solutions, &lead, n, (tol_omega, tol_v))
    }

    /// ik_all(T_sd, *, respect_limits=True, tol=1e-9) -> (k, n)
    ///
    /// Every closed-form solution of T_sb(q) = T_sd (MR §6.1), each checked by forward kinematics
    /// to `tol` on ‖ω_b‖ and ‖v_b‖: up to 8 for a UR-type arm (axes 2, 3, 4 parallel, axes 5 and
    /// 6 meeting), up to 2 for a planar 2R or 3R arm. Angles in (−π, π], or moved by whole turns
    /// into the limits (solutions outside them dropped) when `respect_limits`. An unreachable
    /// target gives shape (0, n). T_sd of shape (N, 4, 4) gives a list of N such arrays.
    /// Raises ModelError for a robot of another geometry.
    #[pyo3(signature = (T_sd, *, respect_limits = true, tol = ANALYTIC_TOLERANCE))]
    #[allow(non_snake_case)]
    fn ik_all<'py>(
        &self,
        py: Python<'py>,
        T_sd: &Bound<'py, PyAny>,
        respect_limits: bool,
        tol: f64,
    ) -> PyResult<Bound<'py, PyAny>> {
        let (items, lead) = targets(T_sd)?;
        let n = self.inner.dof();
        let tol = tolerance(tol)?;
        let mut arrays = Vec::with_capacity(items.len());
        for (i, t) in items.iter().enumerate() {
            // A few microseconds a target, with the GIL held: Ctrl-C is looked for every 1,024
            // (within about 10 ms), so that a long batch (a study's) stops when asked.
            if i % IK_ALL_SIGNAL_EVERY == IK_ALL_SIGNAL_EVERY - 1 {
                py.check_signals()?;
            }
            let sols = self.inner.ik_all(t, respect_limits, tol).or_raise()?;
            let k = sols.len();
            arrays.push(to_array(py, sols.concat(), &[k, n])?);
        }
        if lead.is_empty() {
            Ok(arrays.remove(0))
        } else {
            Ok(PyList::new(py, arrays)?.into_any())
        }
    }
}

/// Batches at least this long show a progress bar when stderr is a terminal.
const IK_PROGRESS_MIN_TARGETS: usize = 20_000;

/// `ik_all` over a batch looks for Ctrl-C after every this many targets.
const IK_ALL_SIGNAL_EVERY: usize = 1024;

/// `Robot::ik_batch` in chunks of about 20 ms ([`crate::interrupt::chunked`]: Ctrl-C stops it
/// between chunks), each solved in parallel with the GIL released, with a tqdm bar from
/// `screwkit._progress` (which decides, as for `simulate`, whether to show one) advancing
/// between them. Each target's solve depends only on its target, start and the options, so
/// chunks change no answer.
fn batch_with_progress(
    py: Python<'_>,
    robot: &screwkit::model::Robot,
    items: &[screwkit::rigid::Se3],
    starts: &[Vec<f64>],
    opts: &IkOptions,
    progress: Option<bool>,
) -> PyResult<Vec<IkSolution>> {
    let helpers = py.import("screwkit._progress")?;
    let show: bool = helpers
        .call_method1("wanted", (progress, items.len(), IK_PROGRESS_MIN_TARGETS))?
        .extract()?;
    let bar = if show {
        Some(helpers.call_method1("bar", (true, items.len(), "ik", "target"))?)
    } else {
        None
    };
    let mut out = Vec::with_capacity(items.len());
    let solved = crate::interrupt::chunked(
        py,
        items.len(),
        (IK_FIRST_CHUNK, 1),
        |a, b| {
            let s = if starts.len() > 1 { &starts[a..b] } else { starts };
            out.extend(robot.ik_batch(&items[a..b], s, opts)?);
            Ok(())
        },
        |a, b| match &bar {
            Some(bar) => bar.call_method1("update", (b - a,)).map(drop),
            None => Ok(()),
        },
    );
    if let Some(bar) = &bar {
        bar.call_method0("close")?;
    }
    if let Err(e) = solved {
        let bytes = out.len() * (std::mem::size_of::<IkSolution>() + 8 * robot.dof());
        crate::interrupt::free_later(out, bytes);
        return Err(e);
    }
    Ok(out)
}

/// The first chunk of a batched `Robot.ik`: a few milliseconds of a 6-joint arm's solves.
const IK_FIRST_CHUNK: usize = 64;

/// Rebuilds a pickled `IkResult` (see `IkResult.__reduce__`).
#[pyfunction]
#[allow(clippy::type_complexity)]
pub(crate) fn _ik_result_from_state(
    py: Python<'_>,
    solutions: Vec<(Vec<f64>, bool, usize, usize, f64, f64)>,
    lead: Vec<usize>,
    n: usize,
    tol: (f64, f64),
) -> PyResult<PyIkResult> {
    let solutions = solutions
        .into_iter()
        .map(
            |(q, converged, iterations, attempts, error_omega, error_v)| IkSolution {
                q,
                converged,
                iterations,
                attempts,
                error_omega,
                error_v,
            },
        )
        .collect();
    result(py, solutions, &lead, n, tol)
}

fn result(
    py: Python<'_>,
    solutions: Vec<IkSolution>,
    lead: &[usize],
    n: usize,
    tol: (f64, f64),
) -> PyResult<PyIkResult> {
    let batched = !lead.is_empty();
    let q: Vec<f64> = solutions.iter().flat_map(|s| s.q.iter().copied()).collect();
    let shape: Vec<usize> = lead.iter().copied().chain([n]).collect();
    let q = to_array(py, q, &shape)?.unbind();
    let field = |f: &dyn Fn(&IkSolution) -> f64| -> PyResult<Py<PyAny>> {
        let v: Vec<f64> = solutions.iter().map(f).collect();
        Ok(to_array(py, v, lead)?.unbind())
    };
    let ints = |f: &dyn Fn(&IkSolution) -> usize| -> PyResult<Py<PyAny>> {
        if batched {
            let v: Vec<i64> = solutions
                .iter()
                .map(|s| i64::try_from(f(s)).unwrap_or(i64::MAX))
                .collect();
            Ok(numpy::ndarray::Array::from_shape_vec(lead.to_vec(), v)
                .map_err(|e| crate::errors::ScrewkitError::new_err(e.to_string()))?
                .into_pyarray(py)
                .into_any()
                .unbind())
        } else {
            Ok(f(&solutions[0]).into_pyobject(py)?.into_any().unbind())
        }
    };
    let converged = if batched {
        let v: Vec<bool> = solutions.iter().map(|s| s.converged).collect();
        numpy::ndarray::Array::from_shape_vec(lead.to_vec(), v)
            .map_err(|e| crate::errors::ScrewkitError::new_err(e.to_string()))?
            .into_pyarray(py)
            .into_any()
            .unbind()
    } else {
        pyo3::types::PyBool::new(py, solutions[0].converged)
            .to_owned()
            .into_any()
            .unbind()
    };
    Ok(PyIkResult {
        q,
        converged,
        iterations: ints(&|s| s.iterations)?,
        attempts: ints(&|s| s.attempts)?,
        error_omega: field(&|s| s.error_omega)?,
        error_v: field(&|s| s.error_v)?,
        solutions,
        batched,
        tol,
    })
}

/// ik_newton(M, screws, T, thetalist0, eomg, ev, frame="body", max_iterations=20) ->
/// (thetalist, converged, iterations, error_omega, error_v)
///
/// The book's Newton-Raphson (MR §6.2.2; its IKinBody and IKinSpace): θ ← θ + J⁺V until
/// ‖ω‖ ≤ eomg and ‖v‖ ≤ ev of the error twist, or max_iterations steps. `screws` (6, n) are
/// body axes for frame="body", space axes for frame="space".
#[pyfunction]
#[pyo3(signature = (M, screws, T, thetalist0, eomg, ev, frame = "body", max_iterations = BOOK_MAX_ITERATIONS as i64))]
#[allow(non_snake_case, clippy::too_many_arguments)]
pub(crate) fn ik_newton(
    M: &Bound<'_, PyAny>,
    screws: &Bound<'_, PyAny>,
    T: &Bound<'_, PyAny>,
    thetalist0: &Bound<'_, PyAny>,
    eomg: f64,
    ev: f64,
    frame: &str,
    max_iterations: i64,
) -> PyResult<(Vec<f64>, bool, usize, f64, f64)> {
    let home = transform(M, "M", MR_TOLERANCE)?;
    let s = screw_columns(&Input::new(screws, "screws")?)?;
    let t = transform(T, "T", MR_TOLERANCE)?;
    let q0 = finite_vector(thetalist0, "thetalist", s.len())?;
    for (what, tol) in [("eomg", eomg), ("ev", ev)] {
        if tol.is_nan() || tol < 0.0 {
            return Err(to_py(&Error::InvalidArgument {
                what,
                reason: format!("expected a tolerance ≥ 0, got {tol}"),
            }));
        }
    }
    let max_iterations = count_at_least("max_iterations", max_iterations, 0)?;
    let r = match crate::convert::frame(frame)? {
        Frame::Body => newton::ik_body(&home, &s, &t, &q0, eomg, ev, max_iterations),
        Frame::Space => newton::ik_space(&home, &s, &t, &q0, eomg, ev, max_iterations),
    };
    Ok((r.q, r.converged, r.iterations, r.error_omega, r.error_v))
}

/// ik_planar_2r(l1, l2, x, y) -> (k, 2): both elbow solutions of a planar 2R arm reaching (x, y),
/// by the law of cosines (MR §6.1.1); elbow down first, none out of reach.
#[pyfunction]
pub(crate) fn ik_planar_2r<'py>(py: Python<'py>, l1: f64, l2: f64, x: f64, y: f64) -> PyResult<Bound<'py, PyAny>> {
    let sols = analytic::planar_2r(l1, l2, x, y).or_raise()?;
    let k = sols.len();
    to_array(py, sols.concat(), &[k, 2])
}

/// ik_planar_3r(l1, l2, l3, x, y, phi) -> (k, 3): both elbow solutions of a planar 3R arm
/// reaching the pose (x, y, φ), φ the last link's angle (MR §6.1).
#[pyfunction]
#[allow(clippy::too_many_arguments)]
pub(crate) fn ik_planar_3r<'py>(
    py: Python<'py>,
    l1: f64,
    l2: f64,
    l3: f64,
    x: f64,
    y: f64,
    phi: f64,
) -> PyResult<Bound<'py, PyAny>> {
    let sols = analytic::planar_3r(l1, l2, l3, x, y, phi).or_raise()?;
    let k = sols.len();
    to_array(py, sols.concat(), &[k, 3])
}

/// Adds this module's class and functions.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyIkResult>()?;
    m.add_function(wrap_pyfunction!(_ik_result_from_state, m)?)?;
    m.add_function(wrap_pyfunction!(ik_newton, m)?)?;
    m.add_function(wrap_pyfunction!(ik_planar_2r, m)?)?;
    m.add_function(wrap_pyfunction!(ik_planar_3r, m)?)?;
    Ok(())
}
