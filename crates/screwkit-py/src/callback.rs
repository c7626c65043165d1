//! A Python callable as the core's callbacks see it (controllers, vector fields, torque
//! functions): numbers in, numbers out, and the first Python exception kept to re-raise.

use crate::convert::{type_name, Input};
use crate::errors::{OrRaise, ScrewkitError};
use nalgebra::{DMatrix, DVector};
use numpy::PyArray1;
use pyo3::prelude::*;
use screwkit::Error;
use std::cell::RefCell;

/// A Python callable q ↦ array used as a core vector field (or matrix field).
///
/// The core calls back with the GIL held; an exception raised inside the callable is kept and
/// re-raised to the caller as is ([`Callback::finish`]).
pub(crate) struct Callback<'py> {
    f: Bound<'py, PyAny>,
    what: &'static str,
    error: RefCell<Option<PyErr>>,
}

impl<'py> Callback<'py> {
    pub(crate) fn new(f: &Bound<'py, PyAny>, what: &'static str) -> PyResult<Self> {
        if !f.is_callable() {
            return Err(ScrewkitError::new_err(format!(
                "{what}: expected a callable taking q (n,), got {}",
                type_name(f)
            )));
        }
        Ok(Callback {
            f: f.clone(),
            what,
            error: RefCell::new(None),
        })
    }

    /// Calls f(q) and converts the result; a Python error is kept for [`Callback::finish`].
    fn call(&self, q: &[f64]) -> screwkit::Result<Input> {
        let py = self.f.py();
        let out = self
            .f
            .call1((PyArray1::from_slice(py, q),))
            .and_then(|v| Input::new(&v, self.what));
        out.map_err(|e| {
            self.error.borrow_mut().get_or_insert(e);
            Error::InvalidArgument {
                what: self.what,
                reason: "the callable raised an exception".into(),
            }
        })
    }

    /// The callable as a vector field: f(q) must have shape (n,).
    pub(crate) fn field(&self, q: &[f64]) -> screwkit::Result<DVector<f64>> {
        let x = self.call(q)?;
        if x.shape().len() != 1 {
            return Err(Error::Shape {
                what: self.what,
                expected: format!("({},): the field's value at q", q.len()),
                got: format!("{:?}", x.shape()),
            });
        }
        Ok(DVector::from_vec(x.values().into_owned()))
    }

    /// The callable as a matrix field: f(q) of shape (k, n), or (n,) for one row.
    pub(crate) fn matrix(&self, q: &[f64]) -> screwkit::Result<DMatrix<f64>> {
        let x = self.call(q)?;
        let (rows, cols) = match *x.shape() {
            [c] => (1, c),
            [r, c] => (r, c),
            _ => {
                return Err(Error::Shape {
                    what: self.what,
                    expected: format!("(k, {}): the constraint matrix at q", q.len()),
                    got: format!("{:?}", x.shape()),
                })
            }
        };
        Ok(DMatrix::from_row_slice(rows, cols, &x.values()))
    }

    /// The Python error a call raised, if any, takes precedence over the core's result.
    pub(crate) fn finish<T>(callbacks: &[&Callback<'_>], result: screwkit::Result<T>) -> PyResult<T> {
        for c in callbacks {
            if let Some(e) = c.error.borrow_mut().take() {
                return Err(e);
            }
        }
        result.or_raise()
    }
}
