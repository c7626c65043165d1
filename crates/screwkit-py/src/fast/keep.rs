//! What a robot keeps between single calls: the result arrays it may fill again ([`Spares`]) and
//! the cell of its workspace ([`TryCell`]). Part of the audited unsafe module [`super`].

use super::{native_f64, ARRAY_TYPE};
use numpy::npyffi::PyArrayObject;
use pyo3::ffi;
use pyo3::prelude::*;
use std::sync::atomic::Ordering;

/// How many result arrays a robot keeps for reuse ([`Spares`]).
const SPARES: usize = 8;
/// The largest result (in values) kept for reuse: past it, numpy's allocation is a small part of
/// the call, and the robot would hold on to sizeable memory.
const SPARE_VALUES: usize = 4096;

/// Arrays a robot's single calls returned, kept so that a later call can fill one again once
/// nothing but this list refers to it: numpy makes and frees an array in about 50 ns (its
/// memory handler is looked up through a context variable and a capsule on each), a fifth of
/// an inverse dynamics call. The caller cannot tell the difference: an array is reused only when
/// its reference count is one (this list's), so no variable, container, view, buffer or weak
/// reference can still see it, and only while it is exactly as it was made (an exact ndarray,
/// float64, C-contiguous, aligned, writeable, owning its data, of the shape asked for).
pub(crate) struct Spares {
    arrays: Vec<Py<PyAny>>,
    next: usize,
}

impl Spares {
    pub(crate) const fn new() -> Self {
        Spares {
            arrays: Vec::new(),
            next: 0,
        }
    }

    /// An array of `shape` holding `values` (row-major): a kept one refilled, else a new one
    /// (then kept, in place of the oldest when the list is full).
    #[inline]
    pub(crate) fn array<'py>(
        &mut self,
        py: Python<'py>,
        values: &[f64],
        shape: &[usize],
    ) -> PyResult<Bound<'py, PyAny>> {
        for a in &self.arrays {
            // SAFETY: `a` is a live object this list owns a reference to, and the GIL is held.
            if unsafe { refill(a.as_ptr(), values, shape) } {
                return Ok(a.bind(py).clone());
            }
        }
        let fresh = crate::convert::slice_to_array(py, values, shape)?;
        if values.len() <= SPARE_VALUES {
            let kept = fresh.clone().unbind();
            if self.arrays.len() < SPARES {
                self.arrays.push(kept);
            } else {
                self.arrays[self.next] = kept;
                self.next = (self.next + 1) % SPARES;
            }
        }
        Ok(fresh)
    }
}

/// Writes `values` into the array `ptr` and says `true` when no one else refers to it and it is
/// still a float64 array of exactly `shape`, C-contiguous, aligned, writeable, owning its data,
/// with no base and no weak reference; else `false`, nothing written.
///
/// # Safety
/// `ptr` is a live object and the GIL is held.
unsafe fn refill(ptr: *mut ffi::PyObject, values: &[f64], shape: &[usize]) -> bool {
    use numpy::npyffi::flags::{
        NPY_ARRAY_ALIGNED, NPY_ARRAY_C_CONTIGUOUS, NPY_ARRAY_OWNDATA, NPY_ARRAY_WRITEABLE, NPY_ARRAY_WRITEBACKIFCOPY,
    };
    const NEED: std::ffi::c_int = NPY_ARRAY_C_CONTIGUOUS | NPY_ARRAY_OWNDATA | NPY_ARRAY_ALIGNED | NPY_ARRAY_WRITEABLE;
    // One reference (this list's) and the exact ndarray type: the type is the one `is_array`
    // looked up, which ran on every argument read before a result is made.
    if ffi::Py_REFCNT(ptr) != 1 || ffi::Py_TYPE(ptr) != ARRAY_TYPE.load(Ordering::Relaxed) {
        return false;
    }
    let a = &(*ptr.cast::<PyArrayObject>()).fields;
    if a.flags & (NEED | NPY_ARRAY_WRITEBACKIFCOPY) != NEED
        || !a.base.is_null()
        || !a.weakreflist.is_null()
        || !native_f64(a)
        || usize::try_from(a.nd).ok() != Some(shape.len())
    {
        return false;
    }
    let (dims, strides) = if shape.is_empty() {
        (&[][..], &[][..])
    } else {
        (
            std::slice::from_raw_parts(a.dimensions, shape.len()),
            std::slice::from_raw_parts(a.strides, shape.len()),
        )
    };
    let mut step = 8;
    for ((&d, &stride), &want) in dims.iter().zip(strides).zip(shape).rev() {
        if usize::try_from(d).ok() != Some(want) || (want > 1 && stride != step) {
            return false;
        }
        step *= d;
    }
    if shape.iter().product::<usize>() != values.len() {
        return false;
    }
    // The array owns `values.len()` aligned float64s from `data`, contiguous (checked above), and
    // nothing else can read or write them: no reference to it but this list's, under the GIL.
    std::ptr::copy_nonoverlapping(values.as_ptr(), a.data.cast::<f64>(), values.len());
    true
}

/// A value that one caller at a time borrows, with a fallback for the others: `std::sync::Mutex`'s
/// `try_lock` without its second atomic exchange on release and its poisoning checks (one locked
/// instruction instead of two, on the path of every single call).
pub(crate) struct TryCell<T> {
    busy: std::sync::atomic::AtomicBool,
    value: std::cell::UnsafeCell<T>,
}

// SAFETY: the value is only reached through `with`, which hands out at most one `&mut T` at
// a time (the `busy` flag, taken with acquire ordering and given back with release), so sharing
// the cell between threads shares `T` only as a `Mutex<T>` would, which needs `T: Send`.
unsafe impl<T: Send> Sync for TryCell<T> {}

impl<T> TryCell<T> {
    pub(crate) const fn new(value: T) -> Self {
        TryCell {
            busy: std::sync::atomic::AtomicBool::new(false),
            value: std::cell::UnsafeCell::new(value),
        }
    }

    /// `f` on the value, or on `None` while another caller has it (on this thread, a re-entered
    /// call, or another). A panic in `f` gives the value back.
    #[inline(always)]
    pub(crate) fn with<R>(&self, f: impl FnOnce(Option<&mut T>) -> R) -> R {
        if self
            .busy
            .compare_exchange(false, true, Ordering::Acquire, Ordering::Relaxed)
            .is_err()
        {
            return f(None);
        }
        struct Release<'a>(&'a std::sync::atomic::AtomicBool);
        impl Drop for Release<'_> {
            fn drop(&mut self) {
                self.0.store(false, Ordering::Release);
            }
        }
        let _release = Release(&self.busy);
        // SAFETY: `busy` was false and is now true for this caller alone (the exchange above), and
        // it stays true until `_release` drops after `f` returns or unwinds, so this is the only
        // reference to the value meanwhile.
        f(Some(unsafe { &mut *self.value.get() }))
    }
}
