//! numpy ↔ core: extracting arrays, checking shapes and building the result arrays (the batch
//! paths are in `dispatch`). No math here.

use crate::errors::{OrRaise, ScrewkitError};
use nalgebra::{Matrix3, Matrix4, Matrix6, Vector3, Vector4, Vector6};
use numpy::{
    AllowTypeChange, IntoPyArray, PyArray1, PyArrayDescrMethods, PyArrayDyn, PyArrayLikeDyn, PyArrayMethods,
    PyUntypedArray, PyUntypedArrayMethods,
};
use pyo3::prelude::*;
use pyo3::types::PyFloat;
use screwkit::batch;
use std::borrow::Cow;

/// An input array: its shape and a copy of its values, row-major.
///
/// Inputs are copied out of numpy at once: for the small arrays of single calls a copy is cheaper
/// than numpy's borrow bookkeeping, and large batches need data Rust owns anyway before the GIL is
/// released.
#[derive(Clone)]
pub(crate) struct Input {
    shape: Vec<usize>,
    values: Vec<f64>,
    pub(crate) what: &'static str,
}

impl Input {
    /// Any array-like of numbers, as float64.
    pub(crate) fn new(obj: &Bound<'_, PyAny>, what: &'static str) -> PyResult<Self> {
        // The common case: already a float64 array.
        if let Ok(a) = obj.cast::<PyArrayDyn<f64>>() {
            let shape = a.shape().to_vec();
            let values = match a.to_vec() {
                Ok(v) if a.is_c_contiguous() => v,
                // Fortran-ordered or strided: copy in logical (row-major) order.
                _ => a.to_owned_array().iter().copied().collect(),
            };
            return Ok(Input { shape, values, what });
        }
        // numpy would cast complex to float by dropping the imaginary part: refuse it instead.
        if let Ok(a) = obj.cast::<PyUntypedArray>() {
            if a.dtype().kind() == b'c' {
                return Err(ScrewkitError::new_err(format!(
                    "{what}: expected real numbers, got a complex array"
                )));
            }
        }
        match obj.extract::<PyArrayLikeDyn<'_, f64, AllowTypeChange>>() {
            Ok(a) => Ok(Input {
                shape: a.shape().to_vec(),
                values: a.as_array().iter().copied().collect(),
                what,
            }),
            Err(e) => Err(ScrewkitError::new_err(format!(
                "{what}: expected an array of real numbers ({})",
                e.value(obj.py())
            ))),
        }
    }

    /// An input made here (a default value), not from Python.
    pub(crate) fn from_values(what: &'static str, shape: Vec<usize>, values: Vec<f64>) -> Self {
        Input { shape, values, what }
    }

    pub(crate) fn shape(&self) -> &[usize] {
        &self.shape
    }

    /// The leading (batch) dimensions, after checking that the shape ends in `item`.
    pub(crate) fn leading(&self, item: &[usize]) -> PyResult<Vec<usize>> {
        batch::leading_dims(self.what, self.shape(), item).or_raise()
    }

    /// The values in row-major order.
    pub(crate) fn values(&self) -> Cow<'_, [f64]> {
        Cow::Borrowed(&self.values)
    }

    /// The values in row-major order, borrowed.
    pub(crate) fn slice(&self) -> &[f64] {
        &self.values
    }
}

/// A flat row-major buffer as an array of the given shape; a float for the empty shape.
pub(crate) fn to_array<'py>(py: Python<'py>, flat: Vec<f64>, shape: &[usize]) -> PyResult<Bound<'py, PyAny>> {
    if shape.is_empty() {
        return Ok(PyFloat::new(py, flat[0]).into_any());
    }
    // One array of the final shape, owning the buffer (a reshape would create a second object);
    // fixed-rank shapes for the common ranks, which numpy builds faster than dynamic ones.
    let bad = |e: numpy::ndarray::ShapeError| ScrewkitError::new_err(format!("internal shape error: {e}"));
    Ok(match *shape {
        [_] => numpy::ndarray::Array1::from_vec(flat).into_pyarray(py).into_any(),
        [a, b] => numpy::ndarray::Array2::from_shape_vec((a, b), flat)
            .map_err(bad)?
            .into_pyarray(py)
            .into_any(),
        [a, b, c] => numpy::ndarray::Array3::from_shape_vec((a, b, c), flat)
            .map_err(bad)?
            .into_pyarray(py)
            .into_any(),
        _ => numpy::ndarray::ArrayD::from_shape_vec(numpy::ndarray::IxDyn(shape), flat)
            .map_err(bad)?
            .into_pyarray(py)
            .into_any(),
    })
}

/// A row-major buffer copied into a new array of the given shape (1-D or 2-D; others as
/// [`to_array`]): numpy allocates the data itself, with no owner object for a Rust buffer.
#[inline]
pub(crate) fn slice_to_array<'py>(py: Python<'py>, flat: &[f64], shape: &[usize]) -> PyResult<Bound<'py, PyAny>> {
    use numpy::ToPyArray;
    match *shape {
        [_] => Ok(PyArray1::from_slice(py, flat).into_any()),
        [a, b] => Ok(numpy::ndarray::ArrayView2::from_shape((a, b), flat)
            .map_err(|e| ScrewkitError::new_err(format!("internal shape error: {e}")))?
            .to_pyarray(py)
            .into_any()),
        _ => to_array(py, flat.to_vec(), shape),
    }
}

// Items arrive and leave row-major; nalgebra stores column-major.

pub(crate) fn m3(x: &[f64; 9]) -> Matrix3<f64> {
    Matrix3::from_row_slice(x)
}

pub(crate) fn m4(x: &[f64; 16]) -> Matrix4<f64> {
    Matrix4::from_row_slice(x)
}

pub(crate) fn v3(x: &[f64; 3]) -> Vector3<f64> {
    Vector3::from_column_slice(x)
}

pub(crate) fn v4(x: &[f64; 4]) -> Vector4<f64> {
    Vector4::from_column_slice(x)
}

pub(crate) fn v6(x: &[f64; 6]) -> Vector6<f64> {
    Vector6::from_column_slice(x)
}

pub(crate) fn rows3(m: &Matrix3<f64>) -> [f64; 9] {
    let t = m.transpose();
    let mut out = [0.0; 9];
    out.copy_from_slice(t.as_slice());
    out
}

pub(crate) fn rows4(m: &Matrix4<f64>) -> [f64; 16] {
    let t = m.transpose();
    let mut out = [0.0; 16];
    out.copy_from_slice(t.as_slice());
    out
}

pub(crate) fn rows6(m: &Matrix6<f64>) -> [f64; 36] {
    let t = m.transpose();
    let mut out = [0.0; 36];
    out.copy_from_slice(t.as_slice());
    out
}

pub(crate) fn arr3(v: &Vector3<f64>) -> [f64; 3] {
    [v.x, v.y, v.z]
}

pub(crate) fn arr4(v: &Vector4<f64>) -> [f64; 4] {
    [v[0], v[1], v[2], v[3]]
}

pub(crate) fn arr6(v: &Vector6<f64>) -> [f64; 6] {
    [v[0], v[1], v[2], v[3], v[4], v[5]]
}

/// A tolerance argument: finite and non-negative.
pub(crate) fn tolerance(tol: f64) -> PyResult<f64> {
    if tol.is_finite() && tol >= 0.0 {
        Ok(tol)
    } else {
        Err(ScrewkitError::new_err(format!(
            "tol: must be finite and non-negative, got {tol}"
        )))
    }
}
