//! Input arrays: a numpy array (or any array-like of numbers) copied into a buffer Rust owns, in
//! slices with Ctrl-C looked for between them when it is large, and freed on a thread of its
//! own when large. Split from `convert`, which re-exports [`Input`].

use crate::errors::{OrRaise, ScrewkitError};
use numpy::{
    AllowTypeChange, PyArrayDescrMethods, PyArrayDyn, PyArrayLikeDyn, PyArrayMethods, PyUntypedArray,
    PyUntypedArrayMethods,
};
use pyo3::prelude::*;
use screwkit::batch;
use std::borrow::Cow;

/// Input arrays of twice this many bytes or more are copied this many at a time, Ctrl-C looked
/// for between the copies (about 8 ms each here).
pub(crate) const COPY_SLICE_BYTES: usize = 32 << 20;

/// An input array: its shape and a copy of its values, row-major.
///
/// Inputs are copied out of numpy (at once, or a slice at a time when large): for the small
/// arrays of single calls a copy is cheaper than numpy's borrow bookkeeping, and large batches
/// need data Rust owns anyway before the GIL is released.
#[derive(Clone)]
pub(crate) struct Input {
    shape: Vec<usize>,
    values: Vec<f64>,
    pub(crate) what: &'static str,
}

impl Input {
    /// Any array-like of numbers, as float64.
    pub(crate) fn new(obj: &Bound<'_, PyAny>, what: &'static str) -> PyResult<Self> {
        // An array (a broadcast view of 2**33 rows, say) whose copy would not fit in memory is
        // refused before copying.
        if let Ok(a) = obj.cast::<PyUntypedArray>() {
            batch::check_size(what, a.shape()).or_raise()?;
        }
        // A large array is copied a slice at a time, Ctrl-C looked for between slices.
        if let Some(input) = Input::in_slices(obj, what)? {
            return Ok(input);
        }
        // The common cases: a float64 or float32 array, in any order or strides.
        if let Some((shape, values)) = crate::fast::array_values(obj) {
            return Ok(Input { shape, values, what });
        }
        // A list or tuple of rows of numbers.
        if let Some((shape, values)) = crate::fast::nested_values(obj) {
            return Ok(Input { shape, values, what });
        }
        // Another float64 array (byte-swapped).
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

    /// A numpy array of [`COPY_SLICE_BYTES`] × 2 or more (as float64), copied along its first axis
    /// one slice of about [`COPY_SLICE_BYTES`] at a time (numpy casting each slice of another
    /// dtype), with signals checked between slices: the copy holds the GIL, and a copy of gigabytes
    /// takes a quarter of a second per gigabyte, too long to leave Ctrl-C waiting. `None` for
    /// anything else (small, not exactly an ndarray, complex, or one row), converted at once.
    ///
    /// # Errors
    /// As [`Input::new`], or the signal handler's exception (`KeyboardInterrupt`); the part copied
    /// so far is then freed on a thread of its own when large.
    fn in_slices(obj: &Bound<'_, PyAny>, what: &'static str) -> PyResult<Option<Self>> {
        let py = obj.py();
        let Ok(a) = obj.cast::<PyUntypedArray>() else {
            return Ok(None);
        };
        let shape = a.shape().to_vec();
        // Checked by batch::check_size above.
        let total: usize = shape.iter().product();
        // Small first: the type's look-up imports numpy's module, which costs more than a small
        // array's whole conversion.
        if total < 2 * COPY_SLICE_BYTES / 8 || shape[0] < 2 {
            return Ok(None);
        }
        let exact = obj.get_type().is(py.import("numpy")?.getattr("ndarray")?);
        if !exact || a.dtype().kind() == b'c' {
            return Ok(None);
        }
        let row: usize = shape[1..].iter().product();
        let per_slice = (COPY_SLICE_BYTES / 8 / row.max(1)).max(1);
        let contiguous = py.import("numpy")?.getattr("ascontiguousarray")?;
        let mut values = Vec::with_capacity(total);
        let mut start = 0;
        while start < shape[0] {
            let end = shape[0].min(start + per_slice);
            let part = obj.get_item(pyo3::types::PySlice::new(
                py,
                isize::try_from(start).unwrap_or(isize::MAX),
                isize::try_from(end).unwrap_or(isize::MAX),
                1,
            ))?;
            // A strided float64 slice (a transposed or broadcast view) is made contiguous by numpy
            // first, which copies strided memory several times faster than an element iterator.
            let part = match part.cast::<PyArrayDyn<f64>>() {
                Ok(p) if !p.is_c_contiguous() => contiguous.call1((p,))?,
                _ => part,
            };
            let copied = match part.cast::<PyArrayDyn<f64>>() {
                Ok(p) => match p.try_readonly() {
                    Ok(r) => match r.as_slice() {
                        Ok(s) => {
                            values.extend_from_slice(s);
                            Ok(())
                        }
                        Err(_) => {
                            values.extend(r.as_array().iter().copied());
                            Ok(())
                        }
                    },
                    Err(_) => {
                        values.extend(p.to_owned_array().iter().copied());
                        Ok(())
                    }
                },
                Err(_) => match part.extract::<PyArrayLikeDyn<'_, f64, AllowTypeChange>>() {
                    Ok(p) => {
                        values.extend(p.as_array().iter().copied());
                        Ok(())
                    }
                    Err(e) => Err(ScrewkitError::new_err(format!(
                        "{what}: expected an array of real numbers ({})",
                        e.value(py)
                    ))),
                },
            };
            if let Err(e) = copied.and_then(|()| py.check_signals()) {
                let bytes = values.len() * 8;
                crate::interrupt::free_later(values, bytes);
                return Err(e);
            }
            start = end;
        }
        Ok(Some(Input { shape, values, what }))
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

    /// `obj` if given, else one row of the `default` values.
    pub(crate) fn or_default(obj: Option<&Bound<'_, PyAny>>, what: &'static str, default: &[f64]) -> PyResult<Self> {
        match obj {
            Some(obj) => Input::new(obj, what),
            None => Ok(Input::from_values(what, vec![default.len()], default.to_vec())),
        }
    }
}

impl Drop for Input {
    /// A large copy (64 MB or more) is freed on a thread of its own: returning its pages takes
    /// tens of milliseconds, which a call interrupted by Ctrl-C (or any call) need not wait for.
    fn drop(&mut self) {
        let values = std::mem::take(&mut self.values);
        let bytes = values.len() * std::mem::size_of::<f64>();
        crate::interrupt::free_later(values, bytes);
    }
}
