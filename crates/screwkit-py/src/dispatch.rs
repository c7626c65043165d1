//! Batch dispatch: how a call with one item or a batch of items reaches the core.
//!
//! Two families of entry points:
//! - per-item functions of fixed-size items (Chapter 3, §8.2: rotations, transforms, inertias):
//!   `unary`, `binary` and their variants ([`crate::items`]) map a core function over
//!   `(..., *item)` arrays;
//! - the methods of `screwkit.Robot`, here: each declares its arguments ([`Arg`]) and its forms
//!   ([`Method`]: one row through the core, and optionally the core's batch kernel) once, and
//!   [`PyRobot::call`] picks the path. Every argument form (left out, given as a number array, a
//!   list, one row or a batch) goes through that one function, so no path is reserved for calls
//!   that leave their optional arguments out.
//!
//! No math here: only shapes, the GIL and which core function runs.

use crate::convert::{read_row, slice_to_array, to_array, Input};
use crate::errors::{to_py, OrRaise};
use crate::items::shape_of;
use crate::model::{Kept, PyRobot};
use numpy::{PyArrayMethods, PyUntypedArrayMethods};
use pyo3::prelude::*;
use screwkit::batch::{self, PARALLEL_MIN_ITEMS};
use screwkit::model::{Robot, Workspace};
use screwkit::Error;
use std::borrow::Cow;

/// Robot batches of at least this many rows run with the GIL released.
///
/// A robot row costs from about 100 ns (forward kinematics) to tens of µs (Christoffel symbols),
/// so at 64 rows the work outweighs releasing and retaking the GIL, and other Python threads
/// can run meanwhile. Releasing is not parallelism: the core splits a batch across threads
/// itself, later, and always with the GIL already released here, since this threshold is below
/// both of the core's: [`batch::PARALLEL_MIN_ROWS`] (512 rows, the SIMD batch kernels
/// behind [`Robot::fk_batch`] and the dynamics batches) and `PARALLEL_MIN_ITEMS / 8` (256 rows,
/// [`batch::map_rows_into`], the row-by-row path). Per-item functions ([`crate::items`]) keep
/// the GIL up to [`PARALLEL_MIN_ITEMS`] (2048) items, where their items (about 60 ns each) also
/// start running on several threads.
pub(crate) const GIL_RELEASE_MIN_ROWS: usize = 64;

const _: () =
    assert!(GIL_RELEASE_MIN_ROWS <= PARALLEL_MIN_ITEMS / 8 && GIL_RELEASE_MIN_ROWS <= batch::PARALLEL_MIN_ROWS);

// ---------------------------------------------------------------- robot methods

/// The most inputs a robot method takes per row (q, dq, τ, gravity, a tip wrench, Ȧθ̇).
const MAX_INPUTS: usize = 6;

/// Where an argument's values come from.
#[derive(Clone, Copy)]
enum Source<'a, 'py> {
    /// A Python object, converted here.
    Object(&'a Bound<'py, PyAny>),
    /// An input the method has already converted.
    Converted(&'a Input),
    /// The default of an argument left out: one row.
    Default(&'a [f64]),
}

/// One argument of a robot method: its name, where its values come from, the length of one row
/// of it, and how the core's batch kernel takes it.
#[derive(Clone, Copy)]
pub(crate) struct Arg<'a, 'py> {
    what: &'static str,
    source: Source<'a, 'py>,
    len: usize,
    /// The batch kernel takes one row of it for every item (gravity, a tip wrench); otherwise
    /// one row per item (q, dq, …).
    shared: bool,
}

impl<'a, 'py> Arg<'a, 'py> {
    /// Rows of `len` values (q, dq, ddq, tau: n), one row or a batch; a single row pairs with
    /// every row of the other arguments' batch.
    pub(crate) fn rows(obj: &'a Bound<'py, PyAny>, what: &'static str, len: usize) -> Self {
        Arg {
            what,
            source: Source::Object(obj),
            len,
            shared: false,
        }
    }

    /// A row that is the same for every item in the core's batch kernels (gravity, a tip
    /// wrench): `default` (its length the row's) when left out. Given as a batch of rows, it
    /// pairs row by row like [`Arg::rows`] (and the batch then goes row by row).
    pub(crate) fn shared(obj: Option<&'a Bound<'py, PyAny>>, what: &'static str, default: &'a [f64]) -> Self {
        Arg {
            what,
            source: obj.map_or(Source::Default(default), Source::Object),
            len: default.len(),
            shared: true,
        }
    }

    /// [`Arg::shared`] for an argument the method converted already (to fix the order in which
    /// conversion errors are reported).
    pub(crate) fn shared_input(x: Option<&'a Input>, what: &'static str, default: &'a [f64]) -> Self {
        Arg {
            what,
            source: x.map_or(Source::Default(default), Source::Converted),
            len: default.len(),
            shared: true,
        }
    }

    fn input(&self) -> PyResult<Cow<'a, Input>> {
        Ok(match self.source {
            Source::Object(obj) => Cow::Owned(Input::new(obj, self.what)?),
            Source::Converted(x) => Cow::Borrowed(x),
            Source::Default(d) => Cow::Owned(Input::from_values(self.what, vec![d.len()], d.to_vec())),
        })
    }
}

/// The row form of a robot method: the robot, a workspace, one row of each argument (in the
/// order of the [`Arg`]s), and the result's slice to write.
pub(crate) trait RowFn:
    Fn(&Robot, &mut Workspace, &[&[f64]], &mut [f64]) -> screwkit::Result<()> + Sync + Send
{
}
impl<F: Fn(&Robot, &mut Workspace, &[&[f64]], &mut [f64]) -> screwkit::Result<()> + Sync + Send> RowFn for F {}

/// The batch form of a robot method: the robot, every argument (the per-item ones as N rows
/// side by side, the shared ones as one row), and the N results to write.
/// Called once per chunk of rows (see [`crate::interrupt::chunked`]).
pub(crate) trait BatchFn: Fn(&Robot, &[&[f64]], &mut [f64]) -> screwkit::Result<()> + Send + Sync {}
impl<F: Fn(&Robot, &[&[f64]], &mut [f64]) -> screwkit::Result<()> + Send + Sync> BatchFn for F {}

/// A method without a batch kernel.
pub(crate) type NoBatch = fn(&Robot, &[&[f64]], &mut [f64]) -> screwkit::Result<()>;

/// How a robot method computes: the shape of one result, its row form (single calls, and batches
/// the kernel does not cover) and optionally the core's batch kernel (SIMD lanes across items,
/// threads across chunks), which must equal the row form item by item.
pub(crate) struct Method<R, B> {
    /// The result's shape (rank ≤ 3), first `rank` entries, and its number of values.
    item: [usize; 3],
    rank: usize,
    len: usize,
    row: R,
    batch: Option<B>,
}

impl<R, B> Method<R, B> {
    fn item(&self) -> &[usize] {
        &self.item[..self.rank]
    }
}

impl<R> Method<R, NoBatch>
where
    R: Fn(&Robot, &mut Workspace, &[&[f64]], &mut [f64]) -> screwkit::Result<()> + Sync + Send,
{
    /// A method whose items all go through `row`; results of shape `item` (of rank 3 at most).
    pub(crate) fn new(item: &[usize], row: R) -> Self {
        let mut dims = [0; 3];
        dims[..item.len()].copy_from_slice(item);
        Method {
            item: dims,
            rank: item.len(),
            len: item.iter().product(),
            row,
            batch: None,
        }
    }

    /// The same method with a batch kernel for batches of every per-item argument (with the same
    /// leading dimensions) and one row of every shared one.
    pub(crate) fn batch<B>(self, batch: B) -> Method<R, B>
    where
        B: BatchFn,
    {
        self.batch_if(true, batch)
    }

    /// [`Method::batch`] where the core has a kernel for these arguments only when `available`.
    pub(crate) fn batch_if<B>(self, available: bool, batch: B) -> Method<R, B>
    where
        B: BatchFn,
    {
        Method {
            item: self.item,
            rank: self.rank,
            len: self.len,
            row: self.row,
            batch: available.then_some(batch),
        }
    }
}

impl PyRobot {
    /// Runs a robot method on its arguments: one row of each (one result of shape `item`), or
    /// batches with the same leading dimensions, a single row pairing with every row of the
    /// others (results stacked along the leading dimensions).
    ///
    /// The paths, in order: every argument a float64 vector of its row length, or left out (one
    /// call: no conversion bookkeeping, the kept workspace); one row of each in any other form;
    /// the batch kernel, when the method has one and the batch is of its form; row by row.
    pub(crate) fn call<'py, const K: usize, R: RowFn, B: BatchFn>(
        &self,
        py: Python<'py>,
        args: [Arg<'_, 'py>; K],
        method: Method<R, B>,
    ) -> PyResult<Bound<'py, PyAny>> {
        self.call_into(py, args, method, None)
    }

    /// [`PyRobot::call`] for a method whose result is two arrays side by side in each item: of
    /// shapes (..., *a) and (..., *b). A single call's two are made straight from the kept
    /// result's values.
    pub(crate) fn call_pair<'py, const K: usize, R: RowFn, B: BatchFn>(
        &self,
        py: Python<'py>,
        args: [Arg<'_, 'py>; K],
        method: Method<R, B>,
        (a, b): (&[usize], &[usize]),
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>)> {
        let la: usize = a.iter().product();
        let pair = |out: &[f64], spares: &mut crate::fast::Spares| {
            Ok((spares.array(py, &out[..la], a)?, spares.array(py, &out[la..], b)?))
        };
        if let Some(done) = self.one_row_fast_with(&args, &method, pair) {
            return done;
        }
        crate::dynamics::split(py, &self.call(py, args, method)?, a, b)
    }

    /// [`PyRobot::call`] writing into `out` when given: a float64 array, C-contiguous and
    /// writeable, of exactly the result's shape (else a ShapeError saying what was expected),
    /// which is then returned. A loop of batches into one `out` so reuses its memory instead of
    /// touching fresh pages each time.
    pub(crate) fn call_into<'py, const K: usize, R: RowFn, B: BatchFn>(
        &self,
        py: Python<'py>,
        args: [Arg<'_, 'py>; K],
        method: Method<R, B>,
        out: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        if out.is_none() {
            if let Some(done) = self.one_row_fast(py, &args, &method) {
                return done;
            }
        }
        let inputs = args.iter().map(Arg::input).collect::<PyResult<Vec<_>>>()?;
        let n = self.inner.dof();
        let mut lead: Vec<usize> = Vec::new();
        let mut leads = Vec::with_capacity(args.len());
        for (x, a) in inputs.iter().zip(args) {
            let l = x.leading(&[a.len])?;
            if !l.is_empty() {
                if !lead.is_empty() && l != lead {
                    return Err(to_py(&Error::Shape {
                        what: x.what,
                        expected: format!("batch dimensions {lead:?} (those of the other inputs) or a single row"),
                        got: format!("{:?}", x.shape()),
                    }));
                }
                lead.clone_from(&l);
            }
            leads.push(l);
        }
        let values: Vec<&[f64]> = inputs.iter().map(|x| x.slice()).collect();
        if lead.is_empty() && out.is_none() {
            return self.one_row(py, &values, &args, &method);
        }
        let kernel_form = !lead.is_empty() && n > 0 && args.iter().zip(&leads).all(|(a, l)| l.is_empty() == a.shared);
        let shape = shape_of(&lead, method.item());
        // Refused before allocating: a result that would not fit in memory (or whose size overflows).
        let total = batch::check_size("the result", &shape).or_raise()?;
        let rows = batch::check_size("the batch", &lead).or_raise()?;
        let mut target = Target::new(out, &shape, total)?;
        let out = target.slice()?;
        if lead.is_empty() {
            self.one_row_into(&values, &args, &method, out)?;
            return target.finish(py, &shape);
        }
        let (robot, item_len) = (&*self.inner, method.len);
        let Method { row, batch, .. } = method;
        let lens: Vec<usize> = args.iter().map(|a| a.len).collect();
        let what = inputs.first().map_or("q", |x| x.what);
        // Rows a..b of every argument (a single row stays whole: it pairs with every row).
        let part = |a: usize, b: usize| -> Vec<&[f64]> {
            values
                .iter()
                .zip(&lens)
                .map(|(v, len)| if v.len() == *len { *v } else { &v[a * len..b * len] })
                .collect()
        };
        let kernel = batch.filter(|_| kernel_form);
        let mut work = |a: usize, b: usize| -> screwkit::Result<()> {
            let (vals, o) = (part(a, b), &mut out[a * item_len..b * item_len]);
            match &kernel {
                Some(k) => k(robot, &vals, o),
                None => by_rows(robot, what, &vals, &lens, b - a, item_len, o, &row),
            }
        };
        let done = if rows < GIL_RELEASE_MIN_ROWS {
            work(0, rows).or_raise()
        } else {
            // Long batches in chunks of about 20 ms, Ctrl-C checked between them.
            crate::interrupt::chunked(py, rows, (CHUNK_FIRST_ROWS, CHUNK_ALIGN_ROWS), work, |_, _| Ok(()))
        };
        if let Err(e) = done {
            // A batch stopped midway (Ctrl-C, a bad row): its buffers go without delaying the error.
            let owned: Vec<Input> = inputs
                .into_iter()
                .filter_map(|x| match x {
                    Cow::Owned(x) => Some(x),
                    Cow::Borrowed(_) => None,
                })
                .collect();
            let result = target.into_buffer();
            let bytes =
                8 * (owned.iter().map(|x| x.slice().len()).sum::<usize>() + result.as_ref().map_or(0, Vec::len));
            crate::interrupt::free_later((owned, result), bytes);
            return Err(e);
        }
        target.finish(py, &shape)
    }

    /// One row of each argument, read straight into the kept buffer from a 1-D float64 or
    /// float32 array (any strides), a list or a tuple of numbers, or its default; `None` when an
    /// argument is anything else (the general path then handles it, or reports what is wrong).
    #[inline(always)]
    fn one_row_fast<'py, const K: usize, R: RowFn, B>(
        &self,
        py: Python<'py>,
        args: &[Arg<'_, 'py>; K],
        method: &Method<R, B>,
    ) -> Option<PyResult<Bound<'py, PyAny>>> {
        self.one_row_fast_with(args, method, |out, spares| spares.array(py, out, method.item()))
    }

    /// [`PyRobot::one_row_fast`] with the result's values handed to `finish`.
    #[inline(always)]
    pub(crate) fn one_row_fast_with<'py, const K: usize, R: RowFn, B, T>(
        &self,
        args: &[Arg<'_, 'py>; K],
        method: &Method<R, B>,
        finish: impl FnOnce(&[f64], &mut crate::fast::Spares) -> PyResult<T>,
    ) -> Option<PyResult<T>> {
        self.with_kept(|kept| {
            let Kept {
                ws,
                values: buffer,
                result,
                spares,
            } = kept;
            let total: usize = args
                .iter()
                .filter(|a| matches!(a.source, Source::Object(_)))
                .map(|a| a.len)
                .sum();
            if buffer.len() < total {
                buffer.resize(total, 0.0);
            }
            let mut starts = [0; K];
            let mut used = 0;
            for (start, a) in starts.iter_mut().zip(args) {
                match a.source {
                    Source::Object(obj) => {
                        read_row(obj, &mut buffer[used..used + a.len])?;
                        *start = used;
                        used += a.len;
                    }
                    Source::Converted(x) if x.shape() != [a.len] => return None,
                    Source::Converted(_) | Source::Default(_) => {}
                }
            }
            let mut values: [&[f64]; K] = [&[]; K];
            for ((value, start), a) in values.iter_mut().zip(starts).zip(args) {
                *value = match a.source {
                    Source::Object(_) => &buffer[start..start + a.len],
                    Source::Converted(x) => x.slice(),
                    Source::Default(d) => d,
                };
            }
            if result.len() < method.len {
                result.resize(method.len, 0.0);
            }
            let out = &mut result[..method.len];
            Some(
                self.row_with(ws, &values, args, method, out)
                    .and_then(|()| finish(out, spares)),
            )
        })
    }

    /// One row of each argument: checked finite in order (the defaults are), then the row form
    /// with the kept workspace, into a new array.
    #[inline(always)]
    fn one_row<'py, R: RowFn, B>(
        &self,
        py: Python<'py>,
        values: &[&[f64]],
        args: &[Arg<'_, 'py>],
        method: &Method<R, B>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let mut out = vec![0.0; method.len];
        self.one_row_into(values, args, method, &mut out)?;
        slice_to_array(py, &out, method.item())
    }

    /// [`PyRobot::one_row`] into `out` (the result's values).
    #[inline(always)]
    fn one_row_into<R: RowFn, B>(
        &self,
        values: &[&[f64]],
        args: &[Arg<'_, '_>],
        method: &Method<R, B>,
        out: &mut [f64],
    ) -> PyResult<()> {
        self.with_kept(|kept| self.row_with(&mut kept.ws, values, args, method, out))
    }

    /// The row form with workspace `ws`, after checking each argument's values finite in order.
    #[inline(always)]
    fn row_with<R: RowFn, B>(
        &self,
        ws: &mut Workspace,
        values: &[&[f64]],
        args: &[Arg<'_, '_>],
        method: &Method<R, B>,
        out: &mut [f64],
    ) -> PyResult<()> {
        for (v, a) in values.iter().zip(args) {
            if !matches!(a.source, Source::Default(_)) {
                screwkit::ensure_finite(a.what, v).or_raise()?;
            }
        }
        crate::timing::run_row(|| (method.row)(&self.inner, ws, values, out)).or_raise()
    }

    /// A method of the joint values alone: `f(robot, workspace, q, result)` on each row of `q`.
    pub(crate) fn per_q<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        item: &[usize],
        f: impl Fn(&Robot, &mut Workspace, &[f64], &mut [f64]) -> screwkit::Result<()> + Sync + Send,
    ) -> PyResult<Bound<'py, PyAny>> {
        let n = self.inner.dof();
        self.call(
            py,
            [Arg::rows(q, "q", n)],
            Method::new(item, move |r, ws, x, out| f(r, ws, x[0], out)),
        )
    }
}

/// Where a result goes: a new array, or the caller's `out=`.
enum Target<'py> {
    New(Vec<f64>),
    Out(Bound<'py, PyAny>, numpy::PyReadwriteArrayDyn<'py, f64>),
}

impl<'py> Target<'py> {
    fn new(out: Option<&Bound<'py, PyAny>>, shape: &[usize], len: usize) -> PyResult<Self> {
        let Some(obj) = out else {
            return Ok(Target::New(vec![0.0; len]));
        };
        let wrong = |got: String| {
            to_py(&Error::Shape {
                what: "out",
                expected: format!("{shape:?} (a C-contiguous, writeable float64 array)"),
                got,
            })
        };
        let array = obj.cast::<numpy::PyArrayDyn<f64>>().map_err(|_| {
            wrong(match obj.cast::<numpy::PyUntypedArray>() {
                Ok(a) => format!("a {} array of shape {:?}", a.dtype(), a.shape()),
                Err(_) => format!(
                    "a {}",
                    obj.get_type().name().map_or_else(|_| "?".into(), |n| n.to_string())
                ),
            })
        })?;
        if array.shape() != shape || !array.is_c_contiguous() {
            let order = if array.is_c_contiguous() {
                ""
            } else {
                ", not C-contiguous"
            };
            return Err(wrong(format!("shape {:?}{order}", array.shape())));
        }
        let rw = array
            .try_readwrite()
            .map_err(|e| wrong(format!("an array that cannot be written ({e})")))?;
        Ok(Target::Out(obj.clone(), rw))
    }

    fn slice(&mut self) -> PyResult<&mut [f64]> {
        match self {
            Target::New(v) => Ok(v),
            Target::Out(_, rw) => rw
                .as_slice_mut()
                .map_err(|e| crate::errors::ScrewkitError::new_err(format!("out: {e}"))),
        }
    }

    /// The buffer of a new result, to be freed elsewhere.
    fn into_buffer(self) -> Option<Vec<f64>> {
        match self {
            Target::New(v) => Some(v),
            Target::Out(..) => None,
        }
    }

    fn finish(self, py: Python<'py>, shape: &[usize]) -> PyResult<Bound<'py, PyAny>> {
        match self {
            Target::New(v) => to_array(py, v, shape),
            Target::Out(obj, rw) => {
                drop(rw);
                Ok(obj)
            }
        }
    }
}

/// The first chunk of a long robot batch: about a millisecond of a 6-joint arm's dynamics.
const CHUNK_FIRST_ROWS: usize = 1024;
/// Chunks of robot batches are whole tasks of the core's batch kernels (their
/// `TASK_ROWS`), so no SIMD group of rows is split differently from the whole batch's.
const CHUNK_ALIGN_ROWS: usize = 128;

/// A batch row by row through the row form, one workspace per thread: the arguments side by side
/// in one combined row per item (a single row repeated), checked finite as a whole.
#[allow(clippy::too_many_arguments)]
fn by_rows(
    robot: &Robot,
    what: &'static str,
    values: &[&[f64]],
    lens: &[usize],
    rows: usize,
    item_len: usize,
    out: &mut [f64],
    row: &impl RowFn,
) -> screwkit::Result<()> {
    let width: usize = lens.iter().sum();
    let combined: Cow<'_, [f64]> = if let [only] = values {
        Cow::Borrowed(only)
    } else {
        let mut flat = Vec::with_capacity(rows * width);
        for r in 0..rows {
            for (v, len) in values.iter().zip(lens) {
                let k = if v.len() == *len { 0 } else { r };
                flat.extend_from_slice(&v[k * len..(k + 1) * len]);
            }
        }
        Cow::Owned(flat)
    };
    batch::map_rows_into(
        what,
        &combined,
        width,
        out,
        item_len,
        true,
        || robot.workspace(),
        |ws, combined_row, o| {
            // At most MAX_INPUTS arguments (the methods are fixed): an array, no allocation per row.
            let mut parts: [&[f64]; MAX_INPUTS] = [&[]; MAX_INPUTS];
            let mut start = 0;
            for (part, len) in parts.iter_mut().zip(lens) {
                *part = &combined_row[start..start + len];
                start += len;
            }
            row(robot, ws, &parts[..lens.len().min(MAX_INPUTS)], o)
        },
    )
}
