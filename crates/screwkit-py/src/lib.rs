//! `screwkit._core`: the native module behind the `screwkit` Python package.
//!
//! One file per core module, plus `errors` (the exception hierarchy), `convert` (every argument
//! converter, and the result arrays) and `dispatch` (one item or a batch: which core function
//! runs, and when the GIL is released). No math lives here: every function converts its inputs,
//! calls the core (a single call, its batch kernel, or row by row) and converts back.

mod callback;
mod capstone;
mod control;
mod convert;
mod dispatch;
mod dynamics;
mod errors;
mod fast;
mod ik;
mod inertia;
mod input;
mod interrupt;
mod items;
mod mechanisms;
mod mobile;
mod model;
mod rigid;
mod timing;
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
    timing::register(m)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
