//! Per-item functions of fixed-size items (Chapter 3, §8.2: rotations, transforms, inertias):
//! [`unary`], [`binary`] and their variants map a core function over `(..., *item)` arrays, one
//! item or a batch, each item's values written into its rows of one result. Large batches run
//! without the GIL, in chunks with Ctrl-C checked between them ([`crate::interrupt`]).
//!
//! No math here: only shapes, the GIL and which core function runs.

use crate::convert::{to_array, Input};
use crate::errors::{to_py, OrRaise};
use numpy::{PyArray1, PyArrayMethods};
use pyo3::prelude::*;
use screwkit::batch::{self, PARALLEL_MIN_ITEMS};
use screwkit::Error;

/// An argument of a per-item function: the object given, and its name in messages.
pub(crate) struct Item<'a, 'py>(pub(crate) &'a Bound<'py, PyAny>, pub(crate) &'static str);

impl Item<'_, '_> {
    /// The argument as an [`Input`] (any array-like of numbers, as float64).
    fn input(&self) -> PyResult<Input> {
        Input::new(self.0, self.1)
    }

    /// One item of exactly `shape` read straight from a float64 array or nested lists of
    /// numbers, and checked finite; `None` for anything else (a batch, another dtype or kind of
    /// object), which [`Input`] then converts or refuses as it always did.
    #[inline]
    fn single<const I: usize>(&self, shape: &[usize]) -> Option<PyResult<[f64; I]>> {
        let mut v = [0.0; I];
        crate::fast::item_f64(self.0, shape, &mut v)?;
        Some(screwkit::ensure_finite(self.1, &v).or_raise().map(|()| v))
    }
}

/// Results of single items go out in arrays that are filled again once no one refers to them
/// (`fast::Spares`), kept for all per-item functions together.
static SPARES: crate::fast::TryCell<crate::fast::Spares> = crate::fast::TryCell::new(crate::fast::Spares::new());

/// A single item's result of `shape` (a float for no dimensions).
fn one_result<'py>(py: Python<'py>, values: &[f64], shape: &[usize]) -> PyResult<Bound<'py, PyAny>> {
    if shape.is_empty() {
        return Ok(pyo3::types::PyFloat::new(py, values[0]).into_any());
    }
    SPARES.with(|spares| match spares {
        Some(spares) => spares.array(py, values, shape),
        None => crate::convert::slice_to_array(py, values, shape),
    })
}

/// The leading (batch) dimensions followed by an item's.
pub(crate) fn shape_of(lead: &[usize], item: &[usize]) -> Vec<usize> {
    lead.iter().chain(item).copied().collect()
}

/// Runs `f` on every `I`-item of `x`; large batches run without the GIL (the input is already a
/// copy that Rust owns), in chunks of about 20 ms with Ctrl-C checked between them.
pub(crate) fn run<const I: usize, O: Send + 'static>(
    py: Python<'_>,
    x: &Input,
    batched: bool,
    f: impl Fn(&[f64; I]) -> screwkit::Result<O> + Sync + Send,
) -> PyResult<Vec<O>> {
    let (values, what) = (x.slice(), x.what);
    let items = values.len() / I.max(1);
    if I > 0 && items >= PARALLEL_MIN_ITEMS && values.len().is_multiple_of(I) {
        crate::interrupt::map_chunked::<I, O>(py, what, values, batched, f)
    } else {
        batch::map::<I, O>(what, values, batched, f).or_raise()
    }
}

/// Runs `f` on every `I`-item of `x`, each writing its `o` values into its rows of one result:
/// large batches without the GIL, in chunks of about 20 ms with Ctrl-C checked between them.
fn run_rows<const I: usize>(
    py: Python<'_>,
    x: &Input,
    batched: bool,
    o: usize,
    f: impl Fn(&[f64; I], &mut [f64]) -> screwkit::Result<()> + Sync + Send,
) -> PyResult<Vec<f64>> {
    let (values, what) = (x.slice(), x.what);
    if let (false, Some(item)) = (batched, values.first_chunk::<I>().filter(|_| values.len() == I)) {
        // One item: checked and computed here, without the batch's machinery.
        screwkit::ensure_finite(what, values).or_raise()?;
        let mut out = vec![0.0; o];
        f(item, &mut out).or_raise()?;
        return Ok(out);
    }
    if I > 0 && values.len() / I >= PARALLEL_MIN_ITEMS && values.len().is_multiple_of(I) {
        crate::interrupt::map_chunked_rows::<I>(py, what, values, batched, o, f)
    } else {
        let mut out = vec![0.0; values.len() / I.max(1) * o];
        crate::interrupt::rows_into::<I>(what, values, batched, &f, &mut out).or_raise()?;
        Ok(out)
    }
}

/// Shape (..., *item_in) → (..., *item_out) through a per-item function.
pub(crate) fn unary<'py, const I: usize, const O: usize>(
    py: Python<'py>,
    x: Item<'_, 'py>,
    item_in: &[usize],
    item_out: &[usize],
    f: impl Fn(&[f64; I]) -> screwkit::Result<[f64; O]> + Sync + Send,
) -> PyResult<Bound<'py, PyAny>> {
    if let Some(item) = x.single::<I>(item_in) {
        return one_result(py, &f(&item?).or_raise()?, item_out);
    }
    let x = &x.input()?;
    let lead = x.leading(item_in)?;
    batch::check_size("the result", &shape_of(&lead, item_out)).or_raise()?;
    let out = run_rows::<I>(py, x, !lead.is_empty(), O, |item, o| {
        o.copy_from_slice(&f(item)?);
        Ok(())
    })?;
    to_array(py, out, &shape_of(&lead, item_out))
}

/// Shape (..., *item_in) → a float, or an array of shape (...) for a batch.
pub(crate) fn unary_scalar<'py, const I: usize>(
    py: Python<'py>,
    x: Item<'_, 'py>,
    item_in: &[usize],
    f: impl Fn(&[f64; I]) -> screwkit::Result<f64> + Sync + Send,
) -> PyResult<Bound<'py, PyAny>> {
    if let Some(item) = x.single::<I>(item_in) {
        return Ok(pyo3::types::PyFloat::new(py, f(&item?).or_raise()?).into_any());
    }
    let x = &x.input()?;
    let lead = x.leading(item_in)?;
    let out = run_rows::<I>(py, x, !lead.is_empty(), 1, |item, o| {
        o[0] = f(item)?;
        Ok(())
    })?;
    to_array(py, out, &lead)
}

/// Shape (..., *item_in) → a bool, or a bool array of shape (...) for a batch.
pub(crate) fn unary_bool<'py, const I: usize>(
    py: Python<'py>,
    x: Item<'_, 'py>,
    item_in: &[usize],
    f: impl Fn(&[f64; I]) -> screwkit::Result<bool> + Sync + Send,
) -> PyResult<Bound<'py, PyAny>> {
    if let Some(item) = x.single::<I>(item_in) {
        return Ok(pyo3::types::PyBool::new(py, f(&item?).or_raise()?)
            .to_owned()
            .into_any());
    }
    let x = &x.input()?;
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
    x: Item<'_, 'py>,
    item_in: &[usize],
    (a, b): (&[usize], &[usize]),
    f: impl Fn(&[f64; I]) -> screwkit::Result<([f64; A], [f64; B])> + Sync + Send,
) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>)> {
    if let Some(item) = x.single::<I>(item_in) {
        let (first, second) = f(&item?).or_raise()?;
        return Ok((one_result(py, &first, a)?, one_result(py, &second, b)?));
    }
    let x = &x.input()?;
    let lead = x.leading(item_in)?;
    batch::check_size("the result", &shape_of(&lead, &[A + B])).or_raise()?;
    let out = run_rows::<I>(py, x, !lead.is_empty(), A + B, |item, o| {
        let (first, second) = f(item)?;
        o[..A].copy_from_slice(&first);
        o[A..].copy_from_slice(&second);
        Ok(())
    })?;
    let rows = out.len() / (A + B);
    let (mut first, mut second) = (Vec::with_capacity(rows * A), Vec::with_capacity(rows * B));
    for row in out.chunks_exact(A + B) {
        first.extend_from_slice(&row[..A]);
        second.extend_from_slice(&row[A..]);
    }
    let first = to_array(py, first, &shape_of(&lead, a))?;
    let second = to_array(py, second, &shape_of(&lead, b))?;
    Ok((first, second))
}

/// Two inputs paired item by item (one of them may be a single item) → (..., *item_out).
pub(crate) fn binary<'py, const I: usize, const J: usize, const O: usize>(
    py: Python<'py>,
    x: Item<'_, 'py>,
    y: Item<'_, 'py>,
    (item_x, item_y, item_out): (&[usize], &[usize], &[usize]),
    f: impl Fn(&[f64; I], &[f64; J]) -> screwkit::Result<[f64; O]> + Sync + Send,
) -> PyResult<Bound<'py, PyAny>> {
    let mut single = [0.0; I];
    if crate::fast::item_f64(x.0, item_x, &mut single).is_some() {
        if let Some(other) = y.single::<J>(item_y) {
            // Checked in order, as the general path does: x, then y.
            screwkit::ensure_finite(x.1, &single).or_raise()?;
            return one_result(py, &f(&single, &other?).or_raise()?, item_out);
        }
    }
    let (x, y) = (&x.input()?, &y.input()?);
    let (lx, ly) = (x.leading(item_x)?, y.leading(item_y)?);
    if !lx.is_empty() && !ly.is_empty() && lx != ly {
        return Err(to_py(&Error::Shape {
            what: y.what,
            expected: format!("batch dimensions {lx:?} (those of {}) or a single item", x.what),
            got: format!("batch dimensions {ly:?}"),
        }));
    }
    let lead = if lx.is_empty() { ly } else { lx };
    let batched = !lead.is_empty();
    batch::check_size("the result", &shape_of(&lead, item_out)).or_raise()?;
    let (vx, vy, what) = (x.slice(), y.slice(), (x.what, y.what));
    let (nx, ny) = (vx.len() / I.max(1), vy.len() / J.max(1));
    // numpy's rule: a single item pairs with each of the other side's, even with none of them.
    let pairs = if nx == 0 || ny == 0 { 0 } else { nx.max(ny) };
    let out = if pairs >= PARALLEL_MIN_ITEMS {
        // Without the GIL, in chunks of about 20 ms with Ctrl-C checked between them.
        crate::interrupt::map2_chunked_rows::<I, J, O>(py, what, vx, vy, batched, f)?
    } else {
        let mut out = vec![0.0; pairs * O];
        if nx + ny >= PARALLEL_MIN_ITEMS {
            py.detach(|| batch::map2_into::<I, J, O>(what, vx, vy, batched, f, &mut out))
        } else {
            batch::map2_into::<I, J, O>(what, vx, vy, batched, f, &mut out)
        }
        .or_raise()?;
        out
    };
    to_array(py, out, &shape_of(&lead, item_out))
}
