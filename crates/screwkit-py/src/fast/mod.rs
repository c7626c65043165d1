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

mod keep;
pub(crate) use keep::{Spares, TryCell};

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
    let d = &(*a.descr).fields;
    d.type_num == NPY_TYPES::NPY_DOUBLE as std::ffi::c_int && d.byteorder != b'>' as std::ffi::c_char
}

/// The kinds of array read here: float64, float32, and C's int and long long (numpy's int32 and
/// int64; its "long" is one of the two), all in native byte order. Integers are widened to
/// float64 as numpy's `astype(float)` does (to nearest).
#[derive(Clone, Copy, PartialEq, Eq)]
enum Number {
    F64,
    F32,
    I32,
    I64,
}

impl Number {
    /// The kind of an array's values, `None` for any other (safety as [`native_f64`]).
    unsafe fn of(a: &numpy::npyffi::PyArrayObject_fields) -> Option<Self> {
        let d = &(*a.descr).fields;
        if d.byteorder == b'>' as std::ffi::c_char {
            return None;
        }
        let long = if std::mem::size_of::<std::ffi::c_long>() == 8 {
            Number::I64
        } else {
            Number::I32
        };
        [
            (NPY_TYPES::NPY_DOUBLE, Number::F64),
            (NPY_TYPES::NPY_FLOAT, Number::F32),
            (NPY_TYPES::NPY_INT, Number::I32),
            (NPY_TYPES::NPY_LONG, long),
            (NPY_TYPES::NPY_LONGLONG, Number::I64),
        ]
        .into_iter()
        .find(|&(ty, _)| d.type_num == ty as std::ffi::c_int)
        .map(|(_, n)| n)
    }

    /// Bytes a value.
    fn size(self) -> isize {
        match self {
            Number::F64 | Number::I64 => 8,
            Number::F32 | Number::I32 => 4,
        }
    }

    /// The value at `at`, unaligned, as float64.
    ///
    /// # Safety
    /// `at` points to [`Number::size`] readable bytes of the array's buffer.
    #[inline(always)]
    #[allow(clippy::cast_precision_loss)] // as numpy's cast: to nearest
    unsafe fn read(self, at: *const u8) -> f64 {
        match self {
            Number::F64 => at.cast::<f64>().read_unaligned(),
            Number::F32 => f64::from(at.cast::<f32>().read_unaligned()),
            Number::I32 => f64::from(at.cast::<i32>().read_unaligned()),
            Number::I64 => at.cast::<i64>().read_unaligned() as f64,
        }
    }
}

/// Copies a 1-D float64, float32, int32 or int64 array of `out.len()` values, in native byte
/// order and any strides, into `out` (as float64); `None` (nothing written) for anything else.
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
        let stride = *a.strides;
        let data = a.data.cast::<u8>();
        // Float64 first, as before the other kinds were read here: the common case pays no more.
        if native_f64(a) {
            if stride == 8 {
                // Contiguous: one copy (the values may be unaligned, so bytes).
                std::ptr::copy_nonoverlapping(data, out.as_mut_ptr().cast::<u8>(), 8 * out.len());
            } else {
                for (k, o) in out.iter_mut().enumerate() {
                    *o = data.offset(k as isize * stride).cast::<f64>().read_unaligned();
                }
            }
            return Some(());
        }
        let number = Number::of(a)?;
        for (k, o) in out.iter_mut().enumerate() {
            *o = number.read(data.offset(k as isize * stride));
        }
    }
    Some(())
}

/// A float64, float32, int32 or int64 array's shape and values (as float64, in row-major order), whatever its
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
        let number = Number::of(a)?;
        let size = number.size();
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
            values.push(number.read(data));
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
        if c_order && number == Number::F64 {
            std::ptr::copy_nonoverlapping(data, values.as_mut_ptr().cast::<u8>(), 8 * total);
            values.set_len(total);
            return Some((shape, values));
        }
        if c_order {
            values.extend((0..total).map(|k| number.read(data.offset(k as isize * size))));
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
                values[to + j * put] = number.read(row.offset(j as isize * step));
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

/// A list or tuple of rows, each a list or tuple of as many numbers (floats or ints) as the first
/// or a 1-D array of them ([`row_f64`]'s kinds): its shape (rows, columns) and values, row-major;
/// `None` for anything else (an empty or ragged sequence, another kind of item), which numpy's
/// conversion then reads or refuses. numpy's own conversion of nested lists took about 50 ns a
/// value.
pub(crate) fn nested_values(obj: &Bound<'_, PyAny>) -> Option<(Vec<usize>, Vec<f64>)> {
    let py = obj.py();
    // SAFETY: as in `row_sequence`: exact lists or tuples, each row borrowed by index below the
    // sequence's size and read at once, with nothing run in between that could change it; a row
    // that is an array is read as in `row_f64`, through a borrowed `Bound` that does not outlive
    // the outer sequence's reference to it.
    unsafe {
        let ptr = obj.as_ptr();
        let (rows, get) = sequence(ptr)?;
        let first = Bound::from_borrowed_ptr(py, item(ptr, get, 0)?);
        let cols = match sequence(first.as_ptr()) {
            Some((cols, _)) => cols,
            None if is_array(&first) => {
                let a = &(*first.as_ptr().cast::<PyArrayObject>()).fields;
                if a.nd != 1 {
                    return None;
                }
                usize::try_from(*a.dimensions).ok()?
            }
            None => return None,
        };
        if cols == 0 {
            return None;
        }
        let mut values = vec![0.0; rows.checked_mul(cols)?];
        for (k, row) in values.chunks_exact_mut(cols).enumerate() {
            let r = item(ptr, get, k)?;
            if numbers_into(r, row).is_none() {
                row_f64(&Bound::from_borrowed_ptr(py, r), row)?;
            }
        }
        Some((vec![rows, cols], values))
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
