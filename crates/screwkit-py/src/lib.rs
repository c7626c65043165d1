//! `screwkit._core`: the native module behind the `screwkit` Python package.
//!
//! One file per core module, plus `errors` (the exception hierarchy) and `convert` (numpy in and
//! out). No math lives here: every function extracts its inputs, calls the core, converts back.

mod capstone;
mod control;
mod convert;
mod dispatch;
mod dynamics;
mod errors;
mod ik;
mod inertia;
mod mechanisms;
mod mobile;
mod model;
mod rigid;
mod trajectory;

use pyo3::prelude::*;

/// The book library's tolerance for "is a rotation" (its TestIfSO3), used by the entry points of
/// `screwkit.mr`.
pub(crate) const MR_TOLERANCE: f64 = 1e-3;

#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    errors::register(m)?;
    rigid::register(m)?;
    model::register(m)?;
    inertia::register(m)?;
    dynamics::register(m)?;
    ik::register(m)?;
    trajectory::register(m)?;
    control::register(m)?;
    mechanisms::register(m)?;
    mobile::register(m)?;
    capstone::register(m)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
