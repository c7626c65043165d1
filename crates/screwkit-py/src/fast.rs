//! The one place of unsafe code in the bindings: a single call's joint vector read straight from
//! a float64 array's buffer or a list's or tuple's items, and the cell that keeps a robot's
//! workspace between single calls ([`TryCell`]).
//!
//! The safe ways cost more than a small robot's whole core call. `cast::<PyArray1<f64>>()` then
//! `to_vec()` asks numpy for a dtype, compares two dtypes through its C API and allocates a
//! vector, about 150 instructions per argument. pyo3's list iterator, under the stable ABI (where
//! CPython's macros are functions), calls `PyList_Size`, `PyList_GetItem`, `Py_IncRef` and
//! `Py_DecRef` for every item, and a float check that walks the type's bases first. Here: one
//! pointer comparison for the type, then the reads; anything unusual falls back to the safe
//! converters.

#![allow(unsafe_code)] // audited: the blocks below, the only unsafe code of the bindings

use numpy::npyffi::{get_type_object, NpyTypes, PyArrayObject, PyArray_Check, NPY_TYPES};
use pyo3::ffi;
use pyo3::prelude::*;
use std::sync::atomic::{AtomicPtr, Ordering};

/// numpy's ndarray type, looked up once (`get_type_object` reads numpy's API table through a
/// once-cell on every call).
static ARRAY_TYPE: AtomicPtr<ffi::PyTypeObject> = AtomicPtr::new(std::ptr::null_mut());

/// Whether `obj` is an ndarray (or a subclass): the exact type by one comparison, else numpy's check.
#[inline(always)]
fn is_array(obj: &Bound<'_, PyAny>) -> bool {
    let ptr = obj.as_ptr();
    let mut ty = ARRAY_TYPE.load(Ordering::Relaxed);
    if ty.is_null() {
        // SAFETY: the GIL is held (`obj.py()`), which numpy's API table lookup requires; the
        // type object it returns lives as long as the interpreter (numpy is never unloaded).
        ty = unsafe { get_type_object(obj.py(), NpyTypes::PyArray_Type) };
        ARRAY_TYPE.store(ty, Ordering::Relaxed);
    }
    // SAFETY: `ptr` is a live object borrowed from `obj`, and the GIL is held, so its type may
    // be read and numpy's check may look at it.
    unsafe { ffi::Py_TYPE(ptr) == ty || PyArray_Check(obj.py(), ptr) != 0 }
}

/// Copies a 1-D float64 array of `out.len()` values, in native byte order and any strides, into
/// `out`; `None` (nothing written) for anything else.
#[inline(always)]
pub(crate) fn row_f64(obj: &Bound<'_, PyAny>, out: &mut [f64]) -> Option<()> {
    if !is_array(obj) {
        return None;
    }
    let ptr = obj.as_ptr();
    // SAFETY: `obj` is an ndarray (or a subclass; checked above), so it is read as numpy's
    // `PyArrayObject`, whose fields `nd`, `dimensions`, `strides`, `descr` and `data` have this
    // layout in numpy 1.x and 2.x; its descriptor's `byteorder` and `type_num` are at the same
    // offsets in both. The `out.len()` reads stay inside the array: its one dimension is exactly
    // that long, and each sits `stride` bytes after the last, as numpy lays them out (unaligned
    // reads: numpy allows unaligned arrays). Holding the GIL, nothing else writes the buffer
    // while it is copied.
    unsafe {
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
        if stride == 8 {
            // Contiguous: one copy (the values may be unaligned, so bytes).
            std::ptr::copy_nonoverlapping(data.cast::<u8>(), out.as_mut_ptr().cast::<u8>(), 8 * out.len());
        } else {
            for (k, o) in out.iter_mut().enumerate() {
                *o = data.offset(k as isize * stride).cast::<f64>().read_unaligned();
            }
        }
    }
    Some(())
}

/// Reads a list's or tuple's `out.len()` items into `out` when each is a Python float (not a
/// subclass) or an int; `None` (with `out` partly written) for another length, another kind of
/// sequence or any other item, for the safe converters to take over or to report.
#[inline(always)]
pub(crate) fn row_sequence(obj: &Bound<'_, PyAny>, out: &mut [f64]) -> Option<()> {
    let ptr = obj.as_ptr();
    // SAFETY: `ptr` is a live object borrowed from `obj`, and the GIL is held (`obj.py()`), so its
    // type may be compared. An exact list or tuple is then read through the stable ABI's own
    // functions: its size, and each item by index below that size as a borrowed reference, which
    // stays alive while it is read because nothing runs in between that could change the list
    // (no Python code: the GIL is held and `PyFloat_AsDouble` on an exact float, or
    // `PyLong_AsDouble` on an exact int, calls none).
    unsafe {
        let ty = ffi::Py_TYPE(ptr);
        let list = std::ptr::addr_of_mut!(ffi::PyList_Type);
        let tuple = std::ptr::addr_of_mut!(ffi::PyTuple_Type);
        let len = if ty == list {
            ffi::PyList_Size(ptr)
        } else if ty == tuple {
            ffi::PyTuple_Size(ptr)
        } else {
            return None;
        };
        if usize::try_from(len).ok()? != out.len() {
            return None;
        }
        let float = std::ptr::addr_of_mut!(ffi::PyFloat_Type);
        let int = std::ptr::addr_of_mut!(ffi::PyLong_Type);
        for (k, o) in out.iter_mut().enumerate() {
            let item = if ty == list {
                ffi::PyList_GetItem(ptr, k as ffi::Py_ssize_t)
            } else {
                ffi::PyTuple_GetItem(ptr, k as ffi::Py_ssize_t)
            };
            if item.is_null() {
                ffi::PyErr_Clear();
                return None;
            }
            let t = ffi::Py_TYPE(item);
            *o = if t == float {
                ffi::PyFloat_AsDouble(item)
            } else if t == int {
                let v = ffi::PyLong_AsDouble(item);
                if v == -1.0 && !ffi::PyErr_Occurred().is_null() {
                    // Too large for a float: the safe converters report it.
                    ffi::PyErr_Clear();
                    return None;
                }
                v
            } else {
                return None;
            };
        }
    }
    Some(())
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
