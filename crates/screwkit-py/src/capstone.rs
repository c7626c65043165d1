//! Chapter 13 capstone bindings: `screwkit.mobile.capstone` (the course's youBot, NextState,
//! TrajectoryGenerator, FeedbackControl and the whole simulation), mirroring the core's
//! `mobile::capstone`.

use crate::convert::{
    count, finite_array, finite_matrix6, finite_transform, finite_vector_any, number, shape_error, to_array, type_name,
    vector_to_array, Input,
};
use crate::errors::{OrRaise, ScrewkitError};
use crate::mobile::PyMobileManipulator;
use nalgebra::Vector6;
use pyo3::prelude::*;
use pyo3::types::PyTuple;
use screwkit::mobile::capstone::{self, Timing, CAPSTONE_PINV_TOLERANCE};
use screwkit::rigid::DEFAULT_TOLERANCE;

/// youbot() -> MobileManipulator: the course's KUKA youBot (r = 0.0475, l = 0.235, w = 0.15).
#[pyfunction]
pub(crate) fn mobile_youbot() -> PyMobileManipulator {
    PyMobileManipulator {
        inner: capstone::youbot(),
    }
}

/// The `robot` argument: a MobileManipulator, else a ScrewkitError.
fn robot_arg<'a, 'py>(obj: &'a Bound<'py, PyAny>) -> PyResult<&'a Bound<'py, PyMobileManipulator>> {
    obj.cast::<PyMobileManipulator>().map_err(|_| {
        ScrewkitError::new_err(format!(
            "robot: expected a screwkit.mobile.MobileManipulator, got {}",
            type_name(obj)
        ))
    })
}

/// capstone_next_state(robot, config, speeds, dt, max_speed) -> (3 + n + m,): NextState.
#[pyfunction]
pub(crate) fn capstone_next_state<'py>(
    py: Python<'py>,
    robot: &Bound<'py, PyAny>,
    config: &Bound<'py, PyAny>,
    speeds: &Bound<'py, PyAny>,
    dt: &Bound<'py, PyAny>,
    max_speed: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyAny>> {
    let c = finite_vector_any(config, "config")?;
    let s = finite_vector_any(speeds, "speeds")?;
    let out = capstone::next_state(
        &robot_arg(robot)?.get().inner,
        &c,
        &s,
        number(dt, "dt")?,
        number(max_speed, "max_speed")?,
    )
    .or_raise()?;
    vector_to_array(py, &out)
}

/// capstone_trajectory_generator(Tse_initial, Tsc_initial, Tsc_final, Tce_grasp, Tce_standoff, k,
/// *, linear_speed=0.25, angular_speed=0.5, min_move_time=1.0, gripper_time=0.63) -> (N, 13).
#[pyfunction]
#[pyo3(signature = (Tse_initial, Tsc_initial, Tsc_final, Tce_grasp, Tce_standoff, k, *,
    linear_speed = 0.25, angular_speed = 0.5, min_move_time = 1.0, gripper_time = 0.63))]
#[allow(non_snake_case, clippy::too_many_arguments)]
pub(crate) fn capstone_trajectory_generator<'py>(
    py: Python<'py>,
    Tse_initial: &Bound<'py, PyAny>,
    Tsc_initial: &Bound<'py, PyAny>,
    Tsc_final: &Bound<'py, PyAny>,
    Tce_grasp: &Bound<'py, PyAny>,
    Tce_standoff: &Bound<'py, PyAny>,
    k: &Bound<'py, PyAny>,
    linear_speed: f64,
    angular_speed: f64,
    min_move_time: f64,
    gripper_time: f64,
) -> PyResult<Bound<'py, PyAny>> {
    let tol = DEFAULT_TOLERANCE;
    let timing = Timing {
        linear_speed,
        angular_speed,
        min_move_time,
        gripper_time,
    };
    let rows = capstone::trajectory_generator(
        &finite_transform(Tse_initial, "Tse_initial", tol)?,
        &finite_transform(Tsc_initial, "Tsc_initial", tol)?,
        &finite_transform(Tsc_final, "Tsc_final", tol)?,
        &finite_transform(Tce_grasp, "Tce_grasp", tol)?,
        &finite_transform(Tce_standoff, "Tce_standoff", tol)?,
        count(k, "k")?,
        &timing,
    )
    .or_raise()?;
    let n = rows.len();
    to_array(py, rows.into_flattened(), &[n, 13])
}

/// capstone_feedback_control(robot, config, X, Xd, Xd_next, Kp, Ki, dt, *, integral=None,
/// pinv_tol=1e-4) -> (V, speeds, X_err, integral).
#[pyfunction]
#[pyo3(signature = (robot, config, X, Xd, Xd_next, Kp, Ki, dt, *, integral = None, pinv_tol = CAPSTONE_PINV_TOLERANCE))]
#[allow(non_snake_case, clippy::too_many_arguments)]
pub(crate) fn capstone_feedback_control<'py>(
    py: Python<'py>,
    robot: &Bound<'py, PyAny>,
    config: &Bound<'py, PyAny>,
    X: &Bound<'py, PyAny>,
    Xd: &Bound<'py, PyAny>,
    Xd_next: &Bound<'py, PyAny>,
    Kp: &Bound<'py, PyAny>,
    Ki: &Bound<'py, PyAny>,
    dt: &Bound<'py, PyAny>,
    integral: Option<&Bound<'py, PyAny>>,
    pinv_tol: f64,
) -> PyResult<Bound<'py, PyTuple>> {
    let tol = DEFAULT_TOLERANCE;
    let c = finite_vector_any(config, "config")?;
    let integral = match integral {
        Some(i) => Vector6::from_row_slice(&finite_array(i, "integral", &[6])?),
        None => Vector6::zeros(),
    };
    let out = capstone::feedback_control(
        &robot_arg(robot)?.get().inner,
        &c,
        &finite_transform(X, "X", tol)?,
        &finite_transform(Xd, "Xd", tol)?,
        &finite_transform(Xd_next, "Xd_next", tol)?,
        &finite_matrix6(Kp, "Kp")?,
        &finite_matrix6(Ki, "Ki")?,
        number(dt, "dt")?,
        &integral,
        pinv_tol,
    )
    .or_raise()?;
    (
        vector_to_array(py, out.v.as_slice())?,
        vector_to_array(py, out.speeds.as_slice())?,
        vector_to_array(py, out.x_err.as_slice())?,
        vector_to_array(py, out.integral.as_slice())?,
    )
        .into_pyobject(py)
}

/// capstone_simulate(robot, config, reference, Kp, Ki, dt, max_speed, *, pinv_tol=1e-4) ->
/// (configs (N, 3 + n + m + 1), X_err (N − 1, 6)).
#[pyfunction]
#[pyo3(signature = (robot, config, reference, Kp, Ki, dt, max_speed, *, pinv_tol = CAPSTONE_PINV_TOLERANCE))]
#[allow(non_snake_case, clippy::too_many_arguments)]
pub(crate) fn capstone_simulate<'py>(
    py: Python<'py>,
    robot: &Bound<'py, PyAny>,
    config: &Bound<'py, PyAny>,
    reference: &Bound<'py, PyAny>,
    Kp: &Bound<'py, PyAny>,
    Ki: &Bound<'py, PyAny>,
    dt: &Bound<'py, PyAny>,
    max_speed: &Bound<'py, PyAny>,
    pinv_tol: f64,
) -> PyResult<Bound<'py, PyTuple>> {
    let c = finite_vector_any(config, "config")?;
    let x = Input::new(reference, "reference")?;
    if x.shape().len() != 2 || x.shape()[1] != 13 {
        return Err(shape_error(
            "reference",
            "(N, 13): rows of the course's CSV".into(),
            x.shape(),
        ));
    }
    let rows: Vec<[f64; 13]> = x
        .values()
        .chunks_exact(13)
        .map(|r| r.try_into().unwrap_or([f64::NAN; 13]))
        .collect();
    let sim = capstone::simulate(
        &robot_arg(robot)?.get().inner,
        &c,
        &rows,
        &finite_matrix6(Kp, "Kp")?,
        &finite_matrix6(Ki, "Ki")?,
        number(dt, "dt")?,
        number(max_speed, "max_speed")?,
        pinv_tol,
    )
    .or_raise()?;
    let width = c.len() + 1;
    let n = sim.configs.len();
    let configs = to_array(py, sim.configs.into_iter().flatten().collect(), &[n, width])?;
    let errs: Vec<f64> = sim.x_errs.iter().flat_map(|e| e.iter().copied()).collect();
    let errors = to_array(py, errs, &[n - 1, 6])?;
    (configs, errors).into_pyobject(py)
}

/// Adds this module's functions.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(mobile_youbot, m)?)?;
    m.add_function(wrap_pyfunction!(capstone_next_state, m)?)?;
    m.add_function(wrap_pyfunction!(capstone_trajectory_generator, m)?)?;
    m.add_function(wrap_pyfunction!(capstone_feedback_control, m)?)?;
    m.add_function(wrap_pyfunction!(capstone_simulate, m)?)?;
    m.add("CAPSTONE_PINV_TOLERANCE", CAPSTONE_PINV_TOLERANCE)?;
    m.add("TRAJECTORY_DT", capstone::TRAJECTORY_DT)?;
    Ok(())
}
