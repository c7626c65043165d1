//! Ctrl-C during long native work.
//!
//! Python runs a signal's handler (SIGINT raises `KeyboardInterrupt`) only when the main thread
//! checks for pending signals while holding the GIL. Native work that runs for seconds with the
//! GIL released would delay that until it ends, so long work is cut into pieces of about
//! [`POLL`] each: batches into chunks of rows ([`chunked`]), each run with the GIL released (and
//! in parallel inside), signals checked between chunks; a simulation checks from its progress
//! callback ([`Poll`]). On a signal the work stops at the next check, no rayon task is left
//! running, and the handler's exception (`KeyboardInterrupt`) is raised to the caller.

use crate::errors::OrRaise;
use pyo3::prelude::*;
use screwkit::batch::{self, PARALLEL_MIN_ITEMS};
use screwkit::Error;
use std::time::{Duration, Instant};

/// About how long native work runs between two looks for pending signals.
pub(crate) const POLL: Duration = Duration::from_millis(20);

/// Runs `work(start, end)` over the rows `0..total` in consecutive chunks, each with the GIL
/// released, checking Python's signals between chunks (and calling `after(start, end)`, with the
/// GIL, e.g. to advance a progress bar).
///
/// The first chunk has `first` rows; later ones are scaled so that each takes about [`POLL`]
/// (between half and four times the previous, a multiple of `align` rows). An error of `work`
/// stops the batch; an [`Error::InBatch`] index is made relative to the whole batch.
///
/// # Errors
/// The first chunk's error, or the exception a signal handler raised (`KeyboardInterrupt`).
pub(crate) fn chunked(
    py: Python<'_>,
    total: usize,
    (first, align): (usize, usize),
    mut work: impl FnMut(usize, usize) -> screwkit::Result<()> + Send,
    mut after: impl FnMut(usize, usize) -> PyResult<()>,
) -> PyResult<()> {
    let align = align.max(1);
    let mut size = first.max(align);
    let mut start = 0;
    while start < total {
        let end = total.min(start + size);
        let began = Instant::now();
        py.detach(|| work(start, end))
            .map_err(|e| match e {
                Error::InBatch { index, source } => Error::InBatch {
                    index: index + start,
                    source,
                },
                other => other,
            })
            .or_raise()?;
        py.check_signals()?;
        after(start, end)?;
        let took = began.elapsed().as_secs_f64().max(1e-6);
        let scale = (POLL.as_secs_f64() / took).clamp(0.5, 4.0);
        #[allow(
            clippy::cast_possible_truncation,
            clippy::cast_sign_loss,
            clippy::cast_precision_loss
        )]
        let next = (size as f64 * scale) as usize;
        size = (next / align * align).max(align);
        start = end;
    }
    Ok(())
}

/// [`batch::map`] of a per-item function over the `I`-items of `values` (at least
/// [`PARALLEL_MIN_ITEMS`] of them) in [`chunked`] pieces: whole multiples of that threshold, so
/// that every chunk but the last runs on several threads, the first about 2 ms of an
/// `se3.exp`. A partial result left by Ctrl-C is freed on a thread of its own.
///
/// # Errors
/// As [`batch::map`], or the signal handler's exception.
pub(crate) fn map_chunked<const I: usize, O: Send + 'static>(
    py: Python<'_>,
    what: &'static str,
    values: &[f64],
    batched: bool,
    f: impl Fn(&[f64; I]) -> screwkit::Result<O> + Sync + Send,
) -> PyResult<Vec<O>> {
    let items = values.len() / I.max(1);
    let mut out = Vec::with_capacity(items);
    let done = chunked(
        py,
        items,
        (16 * PARALLEL_MIN_ITEMS, PARALLEL_MIN_ITEMS),
        |a, b| {
            out.extend(batch::map::<I, O>(what, &values[a * I..b * I], batched, &f)?);
            Ok(())
        },
        |_, _| Ok(()),
    );
    kept_or_freed(done, out)
}

/// [`map_chunked`] for a per-item function that writes its `o` values, straight into the result's
/// buffer: no chunk of its own per thread to copy from, and each page of the result first
/// touched by the thread that fills it.
///
/// # Errors
/// As [`batch::map_rows_into`], or the signal handler's exception.
pub(crate) fn map_chunked_rows<const I: usize>(
    py: Python<'_>,
    what: &'static str,
    values: &[f64],
    batched: bool,
    o: usize,
    f: impl Fn(&[f64; I], &mut [f64]) -> screwkit::Result<()> + Sync + Send,
) -> PyResult<Vec<f64>> {
    let items = values.len() / I.max(1);
    // Zeroed by the allocator (fresh pages of a large block are zero without being written).
    let mut out = vec![0.0; items * o];
    let done = chunked(
        py,
        items,
        (16 * PARALLEL_MIN_ITEMS, PARALLEL_MIN_ITEMS),
        |a, b| rows_into(what, &values[a * I..b * I], batched, &f, &mut out[a * o..b * o]),
        |_, _| Ok(()),
    );
    kept_or_freed(done, out)
}

/// `f` on each `I`-item of `values`, writing its values into that item's rows of `out`
/// ([`batch::map_rows_into`]).
///
/// # Errors
/// As [`batch::map_rows_into`].
pub(crate) fn rows_into<const I: usize>(
    what: &'static str,
    values: &[f64],
    batched: bool,
    f: &(impl Fn(&[f64; I], &mut [f64]) -> screwkit::Result<()> + Sync + Send),
    out: &mut [f64],
) -> screwkit::Result<()> {
    let o = out.len() / (values.len() / I.max(1)).max(1);
    batch::map_rows_into(
        what,
        values,
        I,
        out,
        o,
        batched,
        || (),
        |(), row, out| {
            let item = row.first_chunk::<I>().ok_or_else(|| Error::Shape {
                what,
                expected: format!("{I} values"),
                got: format!("{} values", row.len()),
            })?;
            f(item, out)
        },
    )
}

/// [`batch::map2_into`] of a per-item function of `O` values over pairs of items of `a`
/// (`I`-long) and `b` (`J`-long), one side possibly a single item, at least
/// [`PARALLEL_MIN_ITEMS`] pairs, in [`chunked`] pieces as [`map_chunked_rows`]'s, into one result
/// buffer. Both arrays are checked finite first (a chunk at a
/// time, with the flat index of the whole array); a partial result left by Ctrl-C is freed on a
/// thread of its own.
///
/// # Errors
/// As [`batch::map2_into`], or the signal handler's exception.
pub(crate) fn map2_chunked_rows<const I: usize, const J: usize, const O: usize>(
    py: Python<'_>,
    what: (&'static str, &'static str),
    a: &[f64],
    b: &[f64],
    batched: bool,
    f: impl Fn(&[f64; I], &[f64; J]) -> screwkit::Result<[f64; O]> + Sync + Send,
) -> PyResult<Vec<f64>> {
    let (na, nb) = (a.len() / I.max(1), b.len() / J.max(1));
    if I == 0 || J == 0 || !a.len().is_multiple_of(I) || !b.len().is_multiple_of(J) || (na != nb && na != 1 && nb != 1)
    {
        // The shape error, as the whole batch reports it.
        return batch::map2::<I, J, [f64; O]>(what, a, b, batched, f)
            .map(Vec::into_flattened)
            .or_raise();
    }
    let items = na.max(nb);
    // The values of a side for the items start..end: all of a single item, else its slice.
    let rows = |x: &[f64], len: usize, count: usize, start: usize, end: usize| -> (usize, usize) {
        if count == 1 {
            (0, x.len())
        } else {
            (start * len, end * len)
        }
    };
    // Finite first, as map2 checks (all of a, then all of b), with the index in the whole array.
    for (name, x) in [(what.0, a), (what.1, b)] {
        chunked(
            py,
            x.len(),
            (16 * PARALLEL_MIN_ITEMS * 16, 1),
            |lo, hi| {
                screwkit::ensure_finite(name, &x[lo..hi]).map_err(|e| match e {
                    Error::NonFinite { what, index, value } => Error::NonFinite {
                        what,
                        index: index + lo,
                        value,
                    },
                    other => other,
                })
            },
            |_, _| Ok(()),
        )?;
    }
    let mut out = vec![0.0; items * O];
    let done = chunked(
        py,
        items,
        (16 * PARALLEL_MIN_ITEMS, PARALLEL_MIN_ITEMS),
        |s, e| {
            let (a0, a1) = rows(a, I, na, s, e);
            let (b0, b1) = rows(b, J, nb, s, e);
            batch::map2_into::<I, J, O>(what, &a[a0..a1], &b[b0..b1], batched, &f, &mut out[s * O..e * O])
        },
        |_, _| Ok(()),
    );
    kept_or_freed(done, out)
}

/// A batch's result when its chunks all ran; else `done`'s error, the partial result freed by
/// [`free_later`].
fn kept_or_freed<T: Send + 'static>(done: PyResult<()>, out: Vec<T>) -> PyResult<Vec<T>> {
    if let Err(e) = done {
        let bytes = out.len() * std::mem::size_of::<T>();
        free_later(out, bytes);
        return Err(e);
    }
    Ok(out)
}

/// Buffers of at least this many bytes, left by a batch stopped midway, are freed on another
/// thread ([`free_later`]).
pub(crate) const FREE_LATER_FROM: usize = 64 << 20;

/// Frees `buffers` (`bytes` in all) on a thread of their own when they are large: returning
/// gigabytes of pages to the system takes tens of milliseconds (about 20 ms per 240 MB here),
/// which a caller interrupted with Ctrl-C need not wait for. Small ones are freed at once.
pub(crate) fn free_later<T: Send + 'static>(buffers: T, bytes: usize) {
    if bytes >= FREE_LATER_FROM {
        // Should the thread not start, the closure (and the buffers) are dropped here instead.
        let _ = std::thread::Builder::new()
            .name("screwkit-free".into())
            .spawn(move || drop(buffers));
    }
}

/// A looker for pending signals from inside native work that holds no GIL (a simulation's
/// progress callback): [`Poll::check`] retakes the GIL at most every [`POLL`] to check, and
/// keeps the handler's exception for [`Poll::finish`].
pub(crate) struct Poll {
    last: Instant,
    pending: Option<PyErr>,
}

impl Poll {
    pub(crate) fn new() -> Self {
        Poll {
            last: Instant::now(),
            pending: None,
        }
    }

    /// `Err(Error::Interrupted)` (the exception kept) once a signal handler raised.
    pub(crate) fn check(&mut self) -> screwkit::Result<()> {
        if self.pending.is_some() {
            return Err(Error::Interrupted);
        }
        if self.last.elapsed() < POLL {
            return Ok(());
        }
        self.last = Instant::now();
        if let Err(e) = Python::attach(|py| py.check_signals()) {
            self.pending = Some(e);
            return Err(Error::Interrupted);
        }
        Ok(())
    }

    /// The kept exception, if a signal came, takes precedence over the work's result.
    pub(crate) fn finish<T>(self, result: screwkit::Result<T>) -> PyResult<T> {
        match self.pending {
            Some(e) => Err(e),
            None => result.or_raise(),
        }
    }
}
