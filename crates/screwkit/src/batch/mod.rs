//! Batches: one function applied to many items stored row-major in one flat buffer.
//!
//! Python hands screwkit arrays of shape `(..., a, b)`: leading batch dimensions followed by the
//! shape of one item. These helpers check that shape, split the flat buffer into items, check that
//! every entry is finite, and apply a per-item function, across threads with rayon once a batch is
//! large enough to pay for it. The first failing item (in row-major order) is reported with its
//! index.
//!
//! # When batches use threads
//! One policy, in three numbers, each the size below which handing work to rayon costs more than
//! it saves on a 2-core machine:
//! - [`PARALLEL_MIN_ITEMS`] (2048) items for the per-item maps here ([`map`], [`map2`]), whose
//!   items are cheap (an `se3::exp` is about 60 ns);
//! - [`PARALLEL_MIN_ROWS`] (512) robot states for the `Robot::*_batch` methods, whose rows cost
//!   100 ns to a few µs each and run four (with AVX-512 eight) at a time in SIMD lanes, in tasks
//!   of 128 rows;
//! - the Python bindings release the GIL for batches of 64 items or more (their own constant),
//!   which is about when the conversion in and out, not the math, stops dominating.

mod robot;

pub use crate::kernels::batch::{BatchPlan, PARALLEL_MIN_ROWS};

use crate::error::{Error, Result, ShapeDisplay};
use rayon::prelude::*;

/// Batches with fewer items than this run on the calling thread: below it, handing work to rayon
/// costs more than it saves (measured on a 2-core machine for `se3::exp`, about 60 ns an item).
pub const PARALLEL_MIN_ITEMS: usize = 2048;

/// The most bytes screwkit allocates for one array (an input's copy or a result), whatever the
/// memory available: 2⁴⁰ (1 TiB).
pub const MAX_BATCH_BYTES: usize = 1 << 40;

/// Arrays smaller than this (256 MiB) are not compared with the memory available (finding it
/// reads `/proc/meminfo`).
pub const CHECK_AVAILABLE_FROM: usize = 256 << 20;

/// The memory available for new allocations, in bytes: on Linux the smaller of `MemAvailable`
/// of `/proc/meminfo` and, under an address-space limit (`ulimit -v`, `RLIMIT_AS`), what the
/// limit leaves above the process's current virtual size (`VmSize` of `/proc/self/status`), an
/// allocation past which fails (and Rust's allocator then aborts the process);
/// [`MAX_BATCH_BYTES`] where neither can be read.
#[must_use]
pub fn available_memory() -> usize {
    let field = |path: &str, key: &str| -> Option<usize> {
        let text = std::fs::read_to_string(path).ok()?;
        let line = text.lines().find(|l| l.starts_with(key))?;
        let kib: usize = line[key.len()..].split_whitespace().next()?.parse().ok()?;
        kib.checked_mul(1024)
    };
    let physical = field("/proc/meminfo", "MemAvailable:").unwrap_or(MAX_BATCH_BYTES);
    let address_space = address_space_limit().map_or(MAX_BATCH_BYTES, |limit| {
        limit.saturating_sub(field("/proc/self/status", "VmSize:").unwrap_or(0))
    });
    physical.min(address_space).min(MAX_BATCH_BYTES)
}

/// The soft limit on the process's address space in bytes (`Max address space` of
/// `/proc/self/limits`), `None` when unlimited or unknown.
fn address_space_limit() -> Option<usize> {
    let text = std::fs::read_to_string("/proc/self/limits").ok()?;
    let line = text.lines().find(|l| l.starts_with("Max address space"))?;
    // "Max address space   <soft>   <hard>   bytes"
    line["Max address space".len()..]
        .split_whitespace()
        .next()?
        .parse()
        .ok()
}

/// The number of float64 values of an array of shape `dims`, after checking that it can be
/// allocated: the count and its size in bytes must not overflow, and the size must be at most
/// [`MAX_BATCH_BYTES`] and (from [`CHECK_AVAILABLE_FROM`] bytes) the memory available.
///
/// # Errors
/// [`Error::TooLarge`] naming `what`, the size and the limit, before anything is allocated.
///
/// # Example
/// ```
/// use screwkit::batch::check_size;
/// assert_eq!(check_size("q", &[1000, 6]).unwrap(), 6000);
/// assert!(check_size("q", &[1 << 35, 6]).is_err()); // 1.6 TiB
/// assert!(check_size("q", &[usize::MAX, 2]).is_err());
/// ```
pub fn check_size(what: &'static str, dims: &[usize]) -> Result<usize> {
    let elements = dims.iter().try_fold(1usize, |acc, &d| acc.checked_mul(d));
    let bytes = elements.and_then(|e| e.checked_mul(std::mem::size_of::<f64>()));
    let too_large = |limit| Error::TooLarge {
        what,
        elements: elements.unwrap_or(usize::MAX),
        bytes: bytes.unwrap_or(usize::MAX),
        limit,
    };
    match (elements, bytes) {
        (Some(e), Some(b)) if b <= MAX_BATCH_BYTES => {
            if b >= CHECK_AVAILABLE_FROM {
                let limit = available_memory();
                if b > limit {
                    return Err(too_large(limit));
                }
            }
            Ok(e)
        }
        _ => Err(too_large(MAX_BATCH_BYTES)),
    }
}

/// Splits `shape` into its leading (batch) dimensions and a trailing item shape `item`.
///
/// Returns the leading dimensions (empty for a single item).
///
/// # Errors
/// [`Error::Shape`] when `shape` does not end in `item`.
///
/// # Example
/// ```
/// use screwkit::batch::leading_dims;
/// assert_eq!(leading_dims("R", &[10, 2, 3, 3], &[3, 3]).unwrap(), vec![10, 2]);
/// assert!(leading_dims("R", &[3, 4], &[3, 3]).is_err());
/// ```
pub fn leading_dims(what: &'static str, shape: &[usize], item: &[usize]) -> Result<Vec<usize>> {
    let k = item.len();
    if shape.len() < k || shape[shape.len() - k..] != *item {
        let dims: Vec<String> = item.iter().map(ToString::to_string).collect();
        let expected = format!("(..., {})", dims.join(", "));
        return Err(Error::Shape {
            what,
            expected,
            got: ShapeDisplay(shape).to_string(),
        });
    }
    Ok(shape[..shape.len() - k].to_vec())
}

fn item_of<const I: usize>(chunk: &[f64]) -> &[f64; I] {
    // `chunks_exact(I)` yields slices of length exactly I, so this conversion cannot fail.
    chunk
        .try_into()
        .unwrap_or_else(|_| unreachable!("chunks_exact yields chunks of length I"))
}

fn checked<const I: usize, O>(
    what: &'static str,
    chunk: &[f64],
    f: &(impl Fn(&[f64; I]) -> Result<O> + Sync),
) -> Result<O> {
    crate::error::ensure_finite(what, chunk)?;
    f(item_of::<I>(chunk))
}

fn wrap(index: usize, batched: bool, e: Error) -> Error {
    if batched {
        Error::InBatch {
            index,
            source: Box::new(e),
        }
    } else {
        e
    }
}

/// Applies `f` to each `I`-long item of `input`, checking first that the item is finite.
///
/// `batched` says whether `input` came with leading dimensions: if so, an error is wrapped in
/// [`Error::InBatch`] with the item's index.
///
/// # Errors
/// The first item's error, in row-major order: [`Error::NonFinite`] for NaN or infinite entries,
/// or whatever `f` returns. An `input` whose length is not a multiple of `I` is an
/// [`Error::Shape`].
///
/// # Example
/// ```
/// use screwkit::batch::map;
/// let norms = map::<2, f64>("v", &[3.0, 4.0, 6.0, 8.0], true, |v| Ok(v[0].hypot(v[1]))).unwrap();
/// assert_eq!(norms, vec![5.0, 10.0]);
/// ```
pub fn map<const I: usize, O: Send>(
    what: &'static str,
    input: &[f64],
    batched: bool,
    f: impl Fn(&[f64; I]) -> Result<O> + Sync,
) -> Result<Vec<O>> {
    if I == 0 || !input.len().is_multiple_of(I) {
        return Err(Error::Shape {
            what,
            expected: format!("a multiple of {I} values"),
            got: format!("{} values", input.len()),
        });
    }
    let n = input.len() / I;
    if n < PARALLEL_MIN_ITEMS {
        input
            .chunks_exact(I)
            .enumerate()
            .map(|(i, c)| checked(what, c, &f).map_err(|e| wrap(i, batched, e)))
            .collect()
    } else {
        // rayon's collect into a Result keeps the order of items and stops early on an error;
        // which error is reported among several is then the first one found, so the sequential
        // pass below finds the first in row-major order for a deterministic message.
        let out: Result<Vec<O>> = input.par_chunks_exact(I).map(|c| checked(what, c, &f)).collect();
        out.or_else(|_| {
            input
                .chunks_exact(I)
                .enumerate()
                .map(|(i, c)| checked(what, c, &f).map_err(|e| wrap(i, batched, e)))
                .collect()
        })
    }
}

/// Applies `f` to pairs of items of `a` (`I`-long) and `b` (`J`-long).
///
/// Either side may be a single item, which is then paired with every item of the other (numpy's
/// broadcasting of one item); otherwise both must hold the same number of items. `batched` is as
/// in [`map`].
///
/// # Errors
/// [`Error::Shape`] when the item counts differ, then as [`map`].
///
/// # Example
/// ```
/// use screwkit::batch::map2;
/// let sums = map2::<1, 1, f64>(("a", "b"), &[1.0, 2.0], &[10.0], true, |a, b| Ok(a[0] + b[0]));
/// assert_eq!(sums.unwrap(), vec![11.0, 12.0]);
/// ```
pub fn map2<const I: usize, const J: usize, O: Send>(
    what: (&'static str, &'static str),
    a: &[f64],
    b: &[f64],
    batched: bool,
    f: impl Fn(&[f64; I], &[f64; J]) -> Result<O> + Sync,
) -> Result<Vec<O>> {
    let (na, nb, n) = pairs::<I, J>(what, a, b)?;
    let one = |i: usize| {
        let x = item_of::<I>(&a[(i % na) * I..(i % na + 1) * I]);
        let y = item_of::<J>(&b[(i % nb) * J..(i % nb + 1) * J]);
        f(x, y).map_err(|e| wrap(i, batched, e))
    };
    if n < PARALLEL_MIN_ITEMS {
        (0..n).map(one).collect()
    } else {
        (0..n).into_par_iter().map(one).collect()
    }
}

/// Both sides checked finite, and their item counts (`I`- and `J`-long items) and the number of
/// pairs they make: equal counts, or a single item on one side.
fn pairs<const I: usize, const J: usize>(
    what: (&'static str, &'static str),
    a: &[f64],
    b: &[f64],
) -> Result<(usize, usize, usize)> {
    crate::error::ensure_finite(what.0, a)?;
    crate::error::ensure_finite(what.1, b)?;
    let (na, nb) = (a.len() / I, b.len() / J);
    if !a.len().is_multiple_of(I) || !b.len().is_multiple_of(J) || (na != nb && na != 1 && nb != 1) {
        return Err(Error::Shape {
            what: what.1,
            expected: format!("{na} item(s) of {J} values to pair with {}", what.0),
            got: format!("{} values", b.len()),
        });
    }
    // numpy's rule: a single item pairs with each of the other side's, even with none of them.
    Ok((na, nb, if na == 0 || nb == 0 { 0 } else { na.max(nb) }))
}

/// Like [`map2`] for a function of `O` values, each pair's written into its own `O`-long slice
/// of `out` (which holds one per pair), so nothing is allocated per pair or per thread.
///
/// # Errors
/// As [`map2`]; [`Error::Shape`] when `out` does not hold one result per pair.
///
/// # Example
/// ```
/// use screwkit::batch::map2_into;
/// let mut out = vec![0.0; 4];
/// map2_into::<1, 1, 2>(("a", "b"), &[1.0, 2.0], &[10.0], true, |a, b| Ok([a[0] + b[0], a[0] * b[0]]), &mut out)
///     .unwrap();
/// assert_eq!(out, vec![11.0, 10.0, 12.0, 20.0]);
/// ```
pub fn map2_into<const I: usize, const J: usize, const O: usize>(
    what: (&'static str, &'static str),
    a: &[f64],
    b: &[f64],
    batched: bool,
    f: impl Fn(&[f64; I], &[f64; J]) -> Result<[f64; O]> + Sync,
    out: &mut [f64],
) -> Result<()> {
    let (na, nb, n) = pairs::<I, J>(what, a, b)?;
    if out.len() != n * O {
        return Err(Error::Shape {
            what: "out",
            expected: format!("{} values ({n} results of {O})", n * O),
            got: format!("{} values", out.len()),
        });
    }
    let one = |(i, o): (usize, &mut [f64])| {
        let x = item_of::<I>(&a[(i % na) * I..(i % na + 1) * I]);
        let y = item_of::<J>(&b[(i % nb) * J..(i % nb + 1) * J]);
        o.copy_from_slice(&f(x, y).map_err(|e| wrap(i, batched, e))?);
        Ok(())
    };
    if O == 0 {
        return (0..n).try_for_each(|i| one((i, &mut [])));
    }
    if n < PARALLEL_MIN_ITEMS {
        out.chunks_exact_mut(O).enumerate().try_for_each(one)
    } else {
        // As in `map`: the first error in order, whichever thread met one first.
        out.par_chunks_exact_mut(O)
            .enumerate()
            .try_for_each(one)
            .or_else(|_| out.chunks_exact_mut(O).enumerate().try_for_each(one))
    }
}

/// Applies `f` to each `len`-long row of `input`, with a per-thread scratch value made by `init`
/// (a robot's [`Workspace`](crate::model::Workspace), typically). Rows are checked finite first.
///
/// # Errors
/// As [`map`].
///
/// # Example
/// ```
/// use screwkit::batch::map_rows;
/// let sums = map_rows("q", &[1.0, 2.0, 3.0, 4.0, 5.0, 6.0], 3, true, || (), |_, r| Ok(r.iter().sum::<f64>()));
/// assert_eq!(sums.unwrap(), vec![6.0, 15.0]);
/// ```
pub fn map_rows<W, O: Send>(
    what: &'static str,
    input: &[f64],
    len: usize,
    batched: bool,
    init: impl Fn() -> W + Sync + Send,
    f: impl Fn(&mut W, &[f64]) -> Result<O> + Sync + Send,
) -> Result<Vec<O>> {
    if len == 0 || !input.len().is_multiple_of(len) {
        return Err(Error::Shape {
            what,
            expected: format!("a multiple of {len} values"),
            got: format!("{} values", input.len()),
        });
    }
    let one = |w: &mut W, (i, row): (usize, &[f64])| {
        crate::error::ensure_finite(what, row)
            .and_then(|()| f(w, row))
            .map_err(|e| wrap(i, batched, e))
    };
    if input.len() / len < PARALLEL_MIN_ITEMS / 8 {
        let mut w = init();
        input.chunks_exact(len).enumerate().map(|x| one(&mut w, x)).collect()
    } else {
        input.par_chunks_exact(len).enumerate().map_init(&init, one).collect()
    }
}

/// Like [`map_rows`], but each row's result is written into its own `out_len`-long slice of
/// `out` (which holds one such slice per row), so nothing is allocated per row.
///
/// # Errors
/// As [`map`]; [`Error::Shape`] when `out` does not hold one result per row.
///
/// # Example
/// ```
/// use screwkit::batch::map_rows_into;
/// let mut out = vec![0.0; 4];
/// map_rows_into("q", &[1.0, 2.0, 3.0, 4.0], 2, &mut out, 2, true, || (), |_, r, o| {
///     o[0] = r[0] + r[1];
///     o[1] = r[0] * r[1];
///     Ok(())
/// }).unwrap();
/// assert_eq!(out, vec![3.0, 2.0, 7.0, 12.0]);
/// ```
#[allow(clippy::too_many_arguments)]
pub fn map_rows_into<W>(
    what: &'static str,
    input: &[f64],
    len: usize,
    out: &mut [f64],
    out_len: usize,
    batched: bool,
    init: impl Fn() -> W + Sync + Send,
    f: impl Fn(&mut W, &[f64], &mut [f64]) -> Result<()> + Sync + Send,
) -> Result<()> {
    if len == 0 || !input.len().is_multiple_of(len) || out.len() != input.len() / len * out_len {
        return Err(Error::Shape {
            what,
            expected: format!("a multiple of {len} values"),
            got: format!("{} values", input.len()),
        });
    }
    let one = |w: &mut W, (i, (row, o)): (usize, (&[f64], &mut [f64]))| {
        crate::error::ensure_finite(what, row)
            .and_then(|()| f(w, row, o))
            .map_err(|e| wrap(i, batched, e))
    };
    if out_len == 0 {
        // Nothing to write (a robot function with an empty result): still check every row.
        let mut w = init();
        return input
            .chunks_exact(len)
            .enumerate()
            .try_for_each(|(i, row)| one(&mut w, (i, (row, &mut []))));
    }
    let in_order = |out: &mut [f64]| {
        let mut w = init();
        input
            .chunks_exact(len)
            .zip(out.chunks_exact_mut(out_len))
            .enumerate()
            .try_for_each(|x| one(&mut w, x))
    };
    if input.len() / len < PARALLEL_MIN_ITEMS / 8 {
        in_order(out)
    } else {
        // As in `map`: the threads stop at an error, not necessarily the first in row order,
        // so a sequential pass then finds the first for a deterministic message.
        input
            .par_chunks_exact(len)
            .zip(out.par_chunks_exact_mut(out_len))
            .enumerate()
            .try_for_each_init(&init, one)
            .or_else(|_| in_order(out))
    }
}
