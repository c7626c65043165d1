//! The one place where core errors become Python exceptions.
//!
//! Every class derives from `screwkit.ScrewkitError`, itself a `ValueError`, so `except ValueError`
//! still catches everything that screwkit refuses.

use pyo3::create_exception;
use pyo3::exceptions::{PyUserWarning, PyValueError};
use pyo3::prelude::*;
use screwkit::Error;

create_exception!(
    screwkit,
    ScrewkitError,
    PyValueError,
    "Base class of every error screwkit raises."
);
create_exception!(screwkit, ShapeError, ScrewkitError, "An argument has the wrong shape.");
create_exception!(
    screwkit,
    NonFiniteError,
    ScrewkitError,
    "An argument holds NaN or an infinity."
);
create_exception!(
    screwkit,
    NotARotationError,
    ScrewkitError,
    "A matrix that must be in SO(3) is not."
);
create_exception!(
    screwkit,
    NotATransformError,
    ScrewkitError,
    "A matrix that must be in SE(3) is not (its last row is not (0, 0, 0, 1))."
);
create_exception!(
    screwkit,
    NotSkewSymmetricError,
    ScrewkitError,
    "A matrix that must be in so(3) (or the rotation block of se(3)) is not skew-symmetric."
);
create_exception!(
    screwkit,
    ZeroVectorError,
    ScrewkitError,
    "A vector that must have a direction is zero."
);
create_exception!(
    screwkit,
    NotAUnitQuaternionError,
    ScrewkitError,
    "A quaternion that must have unit norm does not."
);

create_exception!(
    screwkit,
    UrdfError,
    ScrewkitError,
    "A URDF that is malformed or not a serial chain screwkit can represent."
);
create_exception!(
    screwkit,
    ModelError,
    ScrewkitError,
    "An inconsistent robot description (lengths, screw axes, frames, limits)."
);
create_exception!(
    screwkit,
    IkNotConvergedError,
    ScrewkitError,
    "Inverse kinematics that did not reach its tolerances; `best`, `error_omega` and `error_v` say how close it came."
);

create_exception!(
    screwkit,
    SimulationDivergedError,
    ScrewkitError,
    "A simulation whose state blew up (NaN, infinite, or beyond 1e100); `step` and `time` say where, \
     `result` holds the run up to the last finite state."
);

/// The Python exception for a core error; a batch item's error keeps its class and says its index.
pub(crate) fn to_py(e: &Error) -> PyErr {
    let msg = e.to_string();
    match e.root() {
        Error::Shape { .. } => ShapeError::new_err(msg),
        Error::NonFinite { .. } => NonFiniteError::new_err(msg),
        Error::NotARotation { .. } => NotARotationError::new_err(msg),
        Error::NotATransform { .. } => NotATransformError::new_err(msg),
        Error::NotSkewSymmetric { .. } => NotSkewSymmetricError::new_err(msg),
        Error::ZeroVector { .. } => ZeroVectorError::new_err(msg),
        Error::NotAUnitQuaternion { .. } => NotAUnitQuaternionError::new_err(msg),
        Error::Urdf { .. } => UrdfError::new_err(msg),
        Error::Model { .. } => ModelError::new_err(msg),
        Error::IkNotConverged { .. } => IkNotConvergedError::new_err(msg),
        Error::Diverged { .. } => SimulationDivergedError::new_err(msg),
        Error::Interrupted => pyo3::exceptions::PyKeyboardInterrupt::new_err(msg),
        _ => ScrewkitError::new_err(msg),
    }
}

/// `.or_raise()` turns a core `Result` into a `PyResult`.
pub(crate) trait OrRaise<T> {
    fn or_raise(self) -> PyResult<T>;
}

impl<T> OrRaise<T> for screwkit::Result<T> {
    fn or_raise(self) -> PyResult<T> {
        self.map_err(|e| to_py(&e))
    }
}

create_exception!(
    screwkit,
    ScrewkitWarning,
    PyUserWarning,
    "Something was accepted although it is doubtful, e.g. a robot model whose inertia misses \
     positive semi-definiteness by rounding, breaks the triangle inequality, or belongs to a link \
     that does not move on the chain; the message says what, where and by how much."
);

/// One `ScrewkitWarning` for each of the robot's [`ModelWarning`](screwkit::model::ModelWarning)s.
///
/// # Errors
/// Whatever Python's warning machinery raises (a warning filter set to "error" turns the warning
/// into an exception).
pub(crate) fn warn_model(py: Python<'_>, robot: &screwkit::model::Robot) -> PyResult<()> {
    let category = py.get_type::<ScrewkitWarning>();
    for w in robot.warnings() {
        let text = std::ffi::CString::new(w.to_string().replace('\0', " "))
            .map_err(|e| pyo3::exceptions::PyRuntimeError::new_err(e.to_string()))?;
        PyErr::warn(py, &category, &text, 1)?;
    }
    Ok(())
}

/// Adds the exception and warning classes to the module.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("ScrewkitError", py.get_type::<ScrewkitError>())?;
    m.add("ScrewkitWarning", py.get_type::<ScrewkitWarning>())?;
    m.add("ShapeError", py.get_type::<ShapeError>())?;
    m.add("NonFiniteError", py.get_type::<NonFiniteError>())?;
    m.add("NotARotationError", py.get_type::<NotARotationError>())?;
    m.add("NotATransformError", py.get_type::<NotATransformError>())?;
    m.add("NotSkewSymmetricError", py.get_type::<NotSkewSymmetricError>())?;
    m.add("ZeroVectorError", py.get_type::<ZeroVectorError>())?;
    m.add("UrdfError", py.get_type::<UrdfError>())?;
    m.add("ModelError", py.get_type::<ModelError>())?;
    m.add("NotAUnitQuaternionError", py.get_type::<NotAUnitQuaternionError>())?;
    m.add("IkNotConvergedError", py.get_type::<IkNotConvergedError>())?;
    m.add("SimulationDivergedError", py.get_type::<SimulationDivergedError>())?;
    Ok(())
}
