//! The one place the bindings read numpy's memory themselves: a single call's float64 joint
//! vector, straight from the array's buffer.
//!
//! The safe way (`cast::<PyArray1<f64>>()` then `to_vec()`) asks numpy for a dtype, compares two
//! dtypes through its C API and allocates a vector, about 150 instructions per argument, which
//! was a fifth of a small robot's whole single call from Python. Here: one type check, three
//! field reads, and the copy. Everything else falls back to the safe converters.

#![allow(unsafe_code)] // audited: `row_f64` below, the only unsafe code of the bindings

use numpy::npyffi::{PyArrayObject, PyArray_Check, NPY_TYPES};
use pyo3::prelude::*;

/// Copies a 1-D float64 array of `out.len()` values, in native byte order and any strides, into
/// `out`; `None` (nothing written) for anything else.
#[inline(always)]
pub(crate) fn row_f64(obj: &Bound<'_, PyAny>, out: &mut [f64]) -> Option<()> {
    let ptr = obj.as_ptr();
    // SAFETY: `ptr` is a live object (borrowed from `obj`) and the GIL is held (`obj.py()`), so
    // numpy's type check may look at its type. Only when that says it is an ndarray (or a
    // subclass) is it read as numpy's `PyArrayObject`, whose fields `nd`, `dimensions`, `strides`,
    // `descr` and `data` have this layout in numpy 1.x and 2.x; its descriptor's `byteorder` and
    // `type_num` are at the same offsets in both. The `out.len()` reads stay inside the array: its
    // one dimension is exactly that long, and each sits `stride` bytes after the last, as numpy
    // lays them out (unaligned reads: numpy allows unaligned arrays). Holding the GIL, nothing
    // else writes the buffer while it is copied.
    unsafe {
        if PyArray_Check(obj.py(), ptr) == 0 {
            return None;
        }
        let a = &(*ptr.cast::<PyArrayObject>()).fields;
        if a.nd != 1 || usize::try_from(*a.dimensions).ok()? != out.len() {
            return None;
        }
        let d = &(*a.descr).fields;
        if d.type_num != NPY_TYPES::NPY_DOUBLE as std::ffi::c_int || d.byteorder == b'>' as std::ffi::c_char {
            return None;
        }
        let stride = *a.strides;
        let data = a.data;
        for (k, o) in out.iter_mut().enumerate() {
            *o = data.offset(k as isize * stride).cast::<f64>().read_unaligned();
        }
    }
    Some(())
}
