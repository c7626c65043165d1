//! numpy ↔ core: extracting arrays, checking batch shapes, running a per-item core function over
//! a batch (with the GIL released for large ones) and building the result arrays. No math here.

use crate::errors::{OrRaise, ScrewkitError};
use nalgebra::{Matrix3, Matrix4, Matrix6, Vector3, Vector4, Vector6};
use numpy::{
    AllowTypeChange, IntoPyArray, PyArray1, PyArrayDescrMethods, PyArrayDyn, PyArrayLikeDyn, PyArrayMethods,
    PyUntypedArray, PyUntypedArrayMethods,
};
use pyo3::prelude::*;
use pyo3::types::PyFloat;
use screwkit::batch::{self, PARALLEL_MIN_ITEMS};
use std::borrow::Cow;

/// An input array: its shape and a copy of its values, row-major.
///
/// Inputs are copied out of numpy at once: for the small arrays of single calls a copy is cheaper
/// than numpy's borrow bookkeeping, and large batches need data Rust owns anyway before the GIL is
/// released.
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

fn shape_of(lead: &[usize], item: &[usize]) -> Vec<usize> {
    lead.iter().chain(item).copied().collect()
}

/// Runs `f` on every `I`-item of `x`; large batches run without the GIL (the input is already a
/// copy that Rust owns).
pub(crate) fn run<const I: usize, O: Send>(
    py: Python<'_>,
    x: &Input,
    batched: bool,
    f: impl Fn(&[f64; I]) -> screwkit::Result<O> + Sync + Send,
) -> PyResult<Vec<O>> {
    let (values, what) = (&x.values[..], x.what);
    if values.len() / I.max(1) >= PARALLEL_MIN_ITEMS {
        py.detach(|| batch::map::<I, O>(what, values, batched, f)).or_raise()
    } else {
        batch::map::<I, O>(what, values, batched, f).or_raise()
    }
}

/// Shape (..., *item_in) → (..., *item_out) through a per-item function.
pub(crate) fn unary<'py, const I: usize, const O: usize>(
    py: Python<'py>,
    x: &Input,
    item_in: &[usize],
    item_out: &[usize],
    f: impl Fn(&[f64; I]) -> screwkit::Result<[f64; O]> + Sync + Send,
) -> PyResult<Bound<'py, PyAny>> {
    let lead = x.leading(item_in)?;
    let out = run::<I, [f64; O]>(py, x, !lead.is_empty(), f)?;
    to_array(py, out.into_flattened(), &shape_of(&lead, item_out))
}

/// Shape (..., *item_in) → a float, or an array of shape (...) for a batch.
pub(crate) fn unary_scalar<'py, const I: usize>(
    py: Python<'py>,
    x: &Input,
    item_in: &[usize],
    f: impl Fn(&[f64; I]) -> screwkit::Result<f64> + Sync + Send,
) -> PyResult<Bound<'py, PyAny>> {
    let lead = x.leading(item_in)?;
    let out = run::<I, f64>(py, x, !lead.is_empty(), f)?;
    to_array(py, out, &lead)
}

/// Shape (..., *item_in) → a bool, or a bool array of shape (...) for a batch.
pub(crate) fn unary_bool<'py, const I: usize>(
    py: Python<'py>,
    x: &Input,
    item_in: &[usize],
    f: impl Fn(&[f64; I]) -> screwkit::Result<bool> + Sync + Send,
) -> PyResult<Bound<'py, PyAny>> {
    let lead = x.leading(item_in)?;
    let out = run::<I, bool>(py, x, !lead.is_empty(), f)?;
    if lead.is_empty() {
        Ok(pyo3::types::PyBool::new(py, out[0]).to_owned().into_any())
    } else {
        Ok(PyArray1::from_vec(py, out).reshape(lead)?.into_any())
    }
}

/// Shape (..., *item_in) → a pair of arrays (..., *a) and (..., *b), from a per-item function
/// returning the `A` values of the first followed by the `B` values of the second.
pub(crate) fn unary_pair<'py, const I: usize, const A: usize, const B: usize>(
    py: Python<'py>,
    x: &Input,
    item_in: &[usize],
    (a, b): (&[usize], &[usize]),
    f: impl Fn(&[f64; I]) -> screwkit::Result<([f64; A], [f64; B])> + Sync + Send,
) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>)> {
    let lead = x.leading(item_in)?;
    let out = run::<I, ([f64; A], [f64; B])>(py, x, !lead.is_empty(), f)?;
    let (first, second): (Vec<[f64; A]>, Vec<[f64; B]>) = out.into_iter().unzip();
    let first = to_array(py, first.into_flattened(), &shape_of(&lead, a))?;
    let second = to_array(py, second.into_flattened(), &shape_of(&lead, b))?;
    Ok((first, second))
}

/// Two inputs paired item by item (one of them may be a single item) → (..., *item_out).
pub(crate) fn binary<'py, const I: usize, const J: usize, const O: usize>(
    py: Python<'py>,
    x: &Input,
    y: &Input,
    (item_x, item_y, item_out): (&[usize], &[usize], &[usize]),
    f: impl Fn(&[f64; I], &[f64; J]) -> screwkit::Result<[f64; O]> + Sync + Send,
) -> PyResult<Bound<'py, PyAny>> {
    let (lx, ly) = (x.leading(item_x)?, y.leading(item_y)?);
    if !lx.is_empty() && !ly.is_empty() && lx != ly {
        return Err(crate::errors::to_py(&screwkit::Error::Shape {
            what: y.what,
            expected: format!("batch dimensions {lx:?} (those of {}) or a single item", x.what),
            got: format!("batch dimensions {ly:?}"),
        }));
    }
    let lead = if lx.is_empty() { ly } else { lx };
    let batched = !lead.is_empty();
    let (vx, vy, what) = (&x.values[..], &y.values[..], (x.what, y.what));
    let out = if vx.len() / I + vy.len() / J >= PARALLEL_MIN_ITEMS {
        py.detach(|| batch::map2::<I, J, [f64; O]>(what, vx, vy, batched, f))
    } else {
        batch::map2::<I, J, [f64; O]>(what, vx, vy, batched, f)
    }
    .or_raise()?;
    to_array(py, out.into_flattened(), &shape_of(&lead, item_out))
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
