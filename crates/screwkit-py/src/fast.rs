//! The one place of unsafe code in the bindings: a single call's joint vector read straight from
//! a float64 or float32 array's buffer or a list's or tuple's items, a batch's arrays copied out
//! in row-major order whatever their strides ([`array_values`]), and the cell that keeps a
//! robot's workspace between single calls ([`TryCell`]).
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

/// Whether an array's values are float64 in native byte order.
///
/// # Safety
/// `a` is a live ndarray's fields (its descriptor's `byteorder` and `type_num` are at the same
/// offsets in numpy 1.x and 2.x).
unsafe fn native_f64(a: &numpy::npyffi::PyArrayObject_fields) -> bool {
    native(a, NPY_TYPES::NPY_DOUBLE)
}

/// Whether an array's values are of `ty` in native byte order (safety as [`native_f64`]).
unsafe fn native(a: &numpy::npyffi::PyArrayObject_fields, ty: NPY_TYPES) -> bool {
    let d = &(*a.descr).fields;
    d.type_num == ty as std::ffi::c_int && d.byteorder != b'>' as std::ffi::c_char
}

/// The size of an array's values when they are float64 (8) or float32 (4) in native byte order
/// (safety as [`native_f64`]).
unsafe fn real_size(a: &numpy::npyffi::PyArrayObject_fields) -> Option<isize> {
    if native(a, NPY_TYPES::NPY_DOUBLE) {
        Some(8)
    } else if native(a, NPY_TYPES::NPY_FLOAT) {
        Some(4)
    } else {
        None
    }
}

/// The value at `at` of an array of float64 (`size` 8) or float32 (4) values, unaligned.
///
/// # Safety
/// `at` points to `size` readable bytes of the array's buffer.
#[inline(always)]
unsafe fn read_real(at: *const u8, size: isize) -> f64 {
    if size == 8 {
        at.cast::<f64>().read_unaligned()
    } else {
        f64::from(at.cast::<f32>().read_unaligned())
    }
}

/// Copies a 1-D float64 or float32 array of `out.len()` values, in native byte order and any
/// strides, into `out`; `None` (nothing written) for anything else.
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
        let size = real_size(a)?;
        let stride = *a.strides;
        let data = a.data.cast::<u8>();
        if size == 8 && stride == 8 {
            // Contiguous float64: one copy (the values may be unaligned, so bytes).
            std::ptr::copy_nonoverlapping(data, out.as_mut_ptr().cast::<u8>(), 8 * out.len());
        } else {
            for (k, o) in out.iter_mut().enumerate() {
                *o = read_real(data.offset(k as isize * stride), size);
            }
        }
    }
    Some(())
}

/// A float64 or float32 array's shape and values (as float64, in row-major order), whatever its
/// strides (C or Fortran order, a transposed, sliced or broadcast view), in native byte order;
/// `None` for anything else, or a size that does not fit in memory's addresses.
///
/// One pass over the values: a memory copy where the array is C-contiguous float64, else read in
/// the order they lie in memory (the axis of the smallest stride innermost), each written to its
/// row-major place. (ndarray's iterator over a Fortran-ordered view took about 15 ns a value.)
pub(crate) fn array_values(obj: &Bound<'_, PyAny>) -> Option<(Vec<usize>, Vec<f64>)> {
    if !is_array(obj) {
        return None;
    }
    let ptr = obj.as_ptr();
    // SAFETY: as in `row_f64`: `obj` is an ndarray, read as numpy's `PyArrayObject`, with `nd`
    // dimensions and strides. Every offset read is Σ index_k · stride_k with each index below
    // its dimension, which numpy guarantees inside the array's buffer (a zero stride repeats a
    // value); `total` values are read, the product of the dimensions, checked not to overflow.
    // Holding the GIL, nothing else writes the buffer while it is copied.
    unsafe {
        let a = &(*ptr.cast::<PyArrayObject>()).fields;
        let nd = usize::try_from(a.nd).ok()?;
        let size = real_size(a)?;
        let mut shape = Vec::with_capacity(nd);
        let mut strides = Vec::with_capacity(nd);
        for k in 0..nd {
            shape.push(usize::try_from(*a.dimensions.add(k)).ok()?);
            strides.push(*a.strides.add(k));
        }
        let total = shape.iter().try_fold(1_usize, |t, &d| t.checked_mul(d))?;
        let mut values: Vec<f64> = Vec::with_capacity(total);
        let data = a.data.cast::<u8>().cast_const();
        if total == 0 {
            return Some((shape, values));
        }
        let Some(last) = nd.checked_sub(1) else {
            values.push(read_real(data, size));
            return Some((shape, values));
        };
        // C-contiguous: each stride the product of the later dimensions times the size.
        let mut c_order = true;
        let mut expected = size;
        for k in (0..nd).rev() {
            if shape[k] > 1 && strides[k] != expected {
                c_order = false;
            }
            expected = expected.checked_mul(isize::try_from(shape[k]).ok()?)?;
        }
        if c_order && size == 8 {
            std::ptr::copy_nonoverlapping(data, values.as_mut_ptr().cast::<u8>(), 8 * total);
            values.set_len(total);
            return Some((shape, values));
        }
        if c_order {
            let floats = data.cast::<f32>();
            values.extend((0..total).map(|k| f64::from(floats.add(k).read_unaligned())));
            return Some((shape, values));
        }
        // The axes from the outer loop to the inner by decreasing stride, so that the values are
        // read in the order they lie in memory, each written to its row-major place.
        let mut order: Vec<usize> = (0..nd).collect();
        order.sort_by_key(|&k| std::cmp::Reverse(strides[k].unsigned_abs()));
        let mut place = vec![1_usize; nd];
        for k in (0..last).rev() {
            place[k] = place[k + 1] * shape[k + 1];
        }
        values.resize(total, 0.0);
        let inner = order[last];
        let (n, step, put) = (shape[inner], strides[inner], place[inner]);
        let mut index = vec![0_usize; last];
        loop {
            let (mut from, mut to) = (0_isize, 0_usize);
            for (i, &k) in index.iter().zip(&order) {
                from += *i as isize * strides[k];
                to += i * place[k];
            }
            let row = data.offset(from);
            for j in 0..n {
                values[to + j * put] = read_real(row.offset(j as isize * step), size);
            }
            // The next index of the outer axes, the inner ones fastest.
            let mut m = last;
            loop {
                if m == 0 {
                    return Some((shape, values));
                }
                m -= 1;
                index[m] += 1;
                if index[m] < shape[order[m]] {
                    break;
                }
                index[m] = 0;
            }
        }
    }
}

/// Reads a list's or tuple's `out.len()` items into `out` when each is a Python float (or
/// numpy's float64, a subclass) or an int; `None` (with `out` partly written) for another length,
/// another kind of sequence or any other item, for the safe converters to take over or to report.
#[inline(always)]
pub(crate) fn row_sequence(obj: &Bound<'_, PyAny>, out: &mut [f64]) -> Option<()> {
    let ptr = obj.as_ptr();
    // SAFETY: `ptr` is a live object borrowed from `obj`, and the GIL is held (`obj.py()`), so its
    // type may be compared. An exact list or tuple is then read through the stable ABI's own
    // functions: its size, and each item by index below that size as a borrowed reference, which
    // stays alive while it is read because nothing runs in between that could change the list
    // (no Python code: the GIL is held and `PyFloat_AsDouble` on a float or its subclass, or
    // `PyLong_AsDouble` on an exact int, calls none).
    unsafe { numbers_into(ptr, out) }
}

/// Reads one item of exactly `shape` (one or two dimensions) into `out`, row-major: a float64
/// array in native byte order and any strides, or a list or tuple of numbers (for two
/// dimensions, of such rows); `None` (with `out` partly written) for anything else, which the
/// general conversion then reads or refuses.
#[inline]
pub(crate) fn item_f64(obj: &Bound<'_, PyAny>, shape: &[usize], out: &mut [f64]) -> Option<()> {
    match *shape {
        [len] if len == out.len() => row_f64(obj, out).or_else(|| row_sequence(obj, out)),
        [rows, cols] if rows * cols == out.len() => {
            if is_array(obj) {
                matrix_f64(obj, rows, cols, out)
            } else {
                // SAFETY: as in `row_sequence`, each row borrowed by index below the sequence's
                // size and read at once, with nothing run in between that could change it.
                unsafe {
                    let ptr = obj.as_ptr();
                    let (len, get) = sequence(ptr)?;
                    if len != rows {
                        return None;
                    }
                    for (k, row) in out.chunks_exact_mut(cols).enumerate() {
                        numbers_into(item(ptr, get, k)?, row)?;
                    }
                }
                Some(())
            }
        }
        _ => None,
    }
}

/// A 2-D float64 array of exactly `rows` × `cols`, native byte order, any strides, copied into
/// `out` row-major; `None` for anything else.
fn matrix_f64(obj: &Bound<'_, PyAny>, rows: usize, cols: usize, out: &mut [f64]) -> Option<()> {
    // SAFETY: `obj` is an ndarray (the caller checked `is_array`), read as in `row_f64`: two
    // dimensions of exactly these lengths, each value at its index times the strides from the
    // data pointer (unaligned reads), under the GIL, so nothing writes the buffer meanwhile.
    unsafe {
        let a = &(*obj.as_ptr().cast::<PyArrayObject>()).fields;
        if a.nd != 2 || !native_f64(a) {
            return None;
        }
        let (dims, strides) = (
            std::slice::from_raw_parts(a.dimensions, 2),
            std::slice::from_raw_parts(a.strides, 2),
        );
        if usize::try_from(dims[0]).ok()? != rows || usize::try_from(dims[1]).ok()? != cols {
            return None;
        }
        let data = a.data;
        if strides[1] == 8 && strides[0] == 8 * cols as isize {
            std::ptr::copy_nonoverlapping(data.cast::<u8>(), out.as_mut_ptr().cast::<u8>(), 8 * out.len());
        } else {
            for (i, row) in out.chunks_exact_mut(cols).enumerate() {
                for (j, o) in row.iter_mut().enumerate() {
                    *o = data
                        .offset(i as isize * strides[0] + j as isize * strides[1])
                        .cast::<f64>()
                        .read_unaligned();
                }
            }
        }
    }
    Some(())
}

/// The numbers of an exact list or tuple of `out.len()` of them, as [`row_sequence`] reads them.
///
/// # Safety
/// `ptr` is a live object and the GIL is held.
#[inline(always)]
unsafe fn numbers_into(ptr: *mut ffi::PyObject, out: &mut [f64]) -> Option<()> {
    let (len, get) = sequence(ptr)?;
    if len != out.len() {
        return None;
    }
    for (k, o) in out.iter_mut().enumerate() {
        *o = number_of(item(ptr, get, k)?)??;
    }
    Some(())
}

/// The getter of an item by index.
type GetItem = unsafe extern "C" fn(*mut ffi::PyObject, ffi::Py_ssize_t) -> *mut ffi::PyObject;

/// An exact list's or tuple's length and item getter (`PyList_GetItem`, `PyTuple_GetItem`: a
/// borrowed reference); `None` for any other object.
///
/// # Safety
/// `ptr` is a live object and the GIL is held.
unsafe fn sequence(ptr: *mut ffi::PyObject) -> Option<(usize, GetItem)> {
    let ty = ffi::Py_TYPE(ptr);
    let (len, get): (_, GetItem) = if ty == std::ptr::addr_of_mut!(ffi::PyList_Type) {
        (ffi::PyList_Size(ptr), ffi::PyList_GetItem)
    } else if ty == std::ptr::addr_of_mut!(ffi::PyTuple_Type) {
        (ffi::PyTuple_Size(ptr), ffi::PyTuple_GetItem)
    } else {
        return None;
    };
    Some((usize::try_from(len).ok()?, get))
}

/// Item `k` of the sequence `ptr` read by `get`, borrowed; `None` (the error cleared) past its end.
///
/// # Safety
/// As for [`sequence`], with `get` the getter it gave for `ptr`.
unsafe fn item(ptr: *mut ffi::PyObject, get: GetItem, k: usize) -> Option<*mut ffi::PyObject> {
    let item = get(ptr, k as ffi::Py_ssize_t);
    if item.is_null() {
        ffi::PyErr_Clear();
        return None;
    }
    Some(item)
}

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

/// Where [`flatten`] puts the numbers it reads, in order: a vector collects them, [`Compare`]
/// checks them against numbers kept from before. `None` stops the reading.
pub(crate) trait Sink {
    fn value(&mut self, x: f64) -> Option<()>;
    fn values(&mut self, x: &[f64]) -> Option<()> {
        x.iter().try_for_each(|&v| self.value(v))
    }
}

impl Sink for Vec<f64> {
    fn value(&mut self, x: f64) -> Option<()> {
        self.push(x);
        Some(())
    }
    fn values(&mut self, x: &[f64]) -> Option<()> {
        self.extend_from_slice(x);
        Some(())
    }
}

/// Numbers checked, bit for bit, against `kept` from its start on; `at` is how many matched.
pub(crate) struct Compare<'a> {
    pub(crate) kept: &'a [f64],
    pub(crate) at: usize,
}

impl Sink for Compare<'_> {
    fn value(&mut self, x: f64) -> Option<()> {
        let k = self.kept.get(self.at)?;
        self.at += 1;
        (k.to_bits() == x.to_bits()).then_some(())
    }
    fn values(&mut self, x: &[f64]) -> Option<()> {
        let k = self.kept.get(self.at..self.at + x.len())?;
        self.at += x.len();
        // One pass without an early exit, which vectorises: the bits that differ, or'ed together.
        let differ = k.iter().zip(x).fold(0, |d, (a, b)| d | (a.to_bits() ^ b.to_bits()));
        (differ == 0).then_some(())
    }
}

/// Nested lists, tuples and float64 arrays read as one row-major block: `shape` gets each level's
/// length (checked the same across siblings) and `sink` the numbers in order. `None` for anything
/// else (a ragged nesting, another kind of sequence or item, another dtype) or when `sink` stops.
pub(crate) fn flatten(obj: &Bound<'_, PyAny>, shape: &mut Vec<usize>, sink: &mut impl Sink) -> Option<()> {
    let mut leaf = None;
    flatten_at(obj, 0, shape, &mut leaf, sink)
}

/// One level of [`flatten`]: the length of a container at `depth` must be the one recorded
/// there (or is recorded).
fn level(depth: usize, len: usize, shape: &mut Vec<usize>) -> Option<()> {
    match shape.get(depth) {
        Some(&l) if l == len => Some(()),
        None if shape.len() == depth => {
            shape.push(len);
            Some(())
        }
        _ => None,
    }
}

/// A number at `depth`: every number sits at the same depth, `leaf`.
fn leaf_at(depth: usize, leaf: &mut Option<usize>) -> Option<()> {
    match *leaf {
        None => {
            *leaf = Some(depth);
            Some(())
        }
        Some(d) => (d == depth).then_some(()),
    }
}

fn flatten_at(
    obj: &Bound<'_, PyAny>,
    depth: usize,
    shape: &mut Vec<usize>,
    leaf: &mut Option<usize>,
    sink: &mut impl Sink,
) -> Option<()> {
    if is_array(obj) {
        // SAFETY: as in `row_f64`: `obj` is an ndarray, read as numpy's `PyArrayObject` (the
        // same field layout in numpy 1.x and 2.x), its `nd` dimensions and strides as the slices
        // numpy keeps; every value read is at an index inside those dimensions times the strides
        // from its data pointer (unaligned reads, which numpy allows; a slice only when the data
        // is aligned), under the GIL, so nothing writes the buffer meanwhile.
        unsafe {
            let a = &(*obj.as_ptr().cast::<PyArrayObject>()).fields;
            if !native_f64(a) {
                return None;
            }
            let nd = usize::try_from(a.nd).ok()?;
            let (dims, strides) = if nd == 0 {
                (&[][..], &[][..])
            } else {
                (
                    std::slice::from_raw_parts(a.dimensions, nd),
                    std::slice::from_raw_parts(a.strides, nd),
                )
            };
            for (k, &len) in dims.iter().enumerate() {
                level(depth + k, usize::try_from(len).ok()?, shape)?;
            }
            let count: isize = dims.iter().product();
            if count == 0 {
                return Some(());
            }
            leaf_at(depth + nd, leaf)?;
            // Row-major and contiguous (the stride of a dimension of one counts for nothing).
            let mut step = 8isize;
            let contiguous = dims.iter().zip(strides).rev().all(|(&len, &stride)| {
                let ok = len <= 1 || stride == step;
                step *= len;
                ok
            });
            if contiguous && a.data.cast::<f64>().is_aligned() {
                sink.values(std::slice::from_raw_parts(a.data.cast::<f64>(), count as usize))?;
            } else {
                strided(a.data, dims, strides, sink)?;
            }
        }
        return Some(());
    }
    let ptr = obj.as_ptr();
    // SAFETY: as in `row_sequence`: the type is compared under the GIL; an exact list's or
    // tuple's items are borrowed by index below its size, and stay alive while they are read (the
    // recursion runs no Python code: only the type checks and the number reads of exact floats
    // and ints); the borrowed item is bound to a `Bound` only for the recursive call.
    unsafe {
        if let Some(v) = number_of(ptr) {
            leaf_at(depth, leaf)?;
            return sink.value(v?);
        }
        let (len, get) = sequence(ptr)?;
        level(depth, len, shape)?;
        for k in 0..len {
            let x = item(ptr, get, k)?;
            if let Some(v) = number_of(x) {
                leaf_at(depth + 1, leaf)?;
                sink.value(v?)?;
            } else {
                flatten_at(&Bound::from_borrowed_ptr(obj.py(), x), depth + 1, shape, leaf, sink)?;
            }
        }
    }
    Some(())
}

/// The values of an array of dimensions `dims` and byte strides `strides` at `data`, row-major.
///
/// # Safety
/// Every index inside `dims` times `strides` from `data` is a readable f64 (unaligned allowed).
unsafe fn strided(
    data: *const std::ffi::c_char,
    dims: &[isize],
    strides: &[isize],
    sink: &mut impl Sink,
) -> Option<()> {
    match (dims, strides) {
        ([], _) => sink.value(data.cast::<f64>().read_unaligned()),
        ([len, rest @ ..], [stride, inner @ ..]) => (0..*len).try_for_each(|k| {
            let at = data.offset(k * stride);
            if rest.is_empty() {
                sink.value(at.cast::<f64>().read_unaligned())
            } else {
                strided(at, rest, inner, sink)
            }
        }),
        _ => None,
    }
}

/// A Python float's (or its subclass's, like numpy's float64) or an exact int's value (`Some(None)`
/// for an int too large for a float);
/// `None` for any other object.
///
/// # Safety
/// `ptr` is a live object and the GIL is held.
unsafe fn number_of(ptr: *mut ffi::PyObject) -> Option<Option<f64>> {
    let (t, float) = (ffi::Py_TYPE(ptr), std::ptr::addr_of_mut!(ffi::PyFloat_Type));
    if t == std::ptr::addr_of_mut!(ffi::PyLong_Type) {
        let v = ffi::PyLong_AsDouble(ptr);
        if v == -1.0 && !ffi::PyErr_Occurred().is_null() {
            ffi::PyErr_Clear();
            return Some(None);
        }
        return Some(Some(v));
    }
    // A float's subclass (numpy's float64) holds its value as a float does, which
    // `PyFloat_AsDouble` reads without calling any Python code; the exact type is compared
    // first, as the subtype check is a call that walks the type's bases.
    (t == float || ffi::PyType_IsSubtype(t, float) != 0).then(|| Some(ffi::PyFloat_AsDouble(ptr)))
}
