//! `screwkit._core._native_ns` and `_in_call_ns`, doc-hidden, for `benches/methods.py`: the
//! native time of a robot method's core call, measured inside the very Python call that the
//! benchmark times, so that the binding's overhead (the Python call's time minus this) is taken
//! at the same moment, with the same arguments.
//!
//! While `_native_ns` runs, the single-call path of `dispatch` repeats the method's row form
//! (the core's `_into` call on the kept workspace, after the arguments are read and checked)
//! `repeat` times under a clock before computing the result as usual: the core's time with its
//! code and data hot. While `_in_call_ns` runs, each call's one row is timed as it runs, between
//! the Python calls around it: the core's time as a loop of Python calls meets it, after
//! Python's own code has taken the caches (a compiled kernel of 10-15 KB is fetched again each
//! call). Otherwise the path reads one global counter of timings under way, zero (a
//! thread-local read costs a call into the dynamic loader's `__tls_get_addr` in a shared
//! library).

use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};
use std::cell::{Cell, RefCell};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

/// `_native_ns` calls under way on any thread: while zero, no thread-local is read.
static TIMINGS: AtomicUsize = AtomicUsize::new(0);

thread_local! {
    /// Repetitions asked of the next single call on this thread (0: none).
    static REPEAT: Cell<u32> = const { Cell::new(0) };
    /// The last timed call's nanoseconds per repetition (NaN: none ran).
    static NANOS: Cell<f64> = const { Cell::new(f64::NAN) };
    /// Whether each row on this thread is timed as it runs, into `IN_CALL`.
    static TIME_EACH: Cell<bool> = const { Cell::new(false) };
    static IN_CALL: RefCell<Vec<u64>> = const { RefCell::new(Vec::new()) };
}

/// Runs `row` once, after `REPEAT` timed repetitions when a timing was asked for.
#[inline(always)]
pub(crate) fn run_row<E>(mut row: impl FnMut() -> Result<(), E>) -> Result<(), E> {
    if TIMINGS.load(Ordering::Relaxed) == 0 {
        return row();
    }
    if TIME_EACH.with(Cell::get) {
        let start = Instant::now();
        let done = row();
        let nanos = u64::try_from(start.elapsed().as_nanos()).unwrap_or(u64::MAX);
        IN_CALL.with(|t| t.borrow_mut().push(nanos));
        return done;
    }
    let repeat = REPEAT.with(Cell::get);
    if repeat > 0 {
        let start = Instant::now();
        for _ in 0..repeat {
            row()?;
        }
        NANOS.with(|n| n.set(start.elapsed().as_secs_f64() * 1e9 / f64::from(repeat)));
    }
    row()
}

/// _native_ns(f, *args, repeat=10000, **kwargs) -> float: calls f(*args, **kwargs) (a single
/// call of a `Robot` method) and returns the nanoseconds per call of its core computation,
/// repeated `repeat` times inside it; NaN if no single-call row ran.
#[pyfunction]
#[pyo3(signature = (f, *args, repeat = 10_000, **kwargs))]
fn _native_ns(
    f: &Bound<'_, PyAny>,
    args: &Bound<'_, PyTuple>,
    repeat: u32,
    kwargs: Option<&Bound<'_, PyDict>>,
) -> PyResult<f64> {
    NANOS.with(|n| n.set(f64::NAN));
    REPEAT.with(|r| r.set(repeat));
    TIMINGS.fetch_add(1, Ordering::Relaxed);
    let called = f.call(args, kwargs);
    TIMINGS.fetch_sub(1, Ordering::Relaxed);
    REPEAT.with(|r| r.set(0));
    called?;
    Ok(NANOS.with(Cell::get))
}

/// The mean of the fastest 90 % of `times` (the rest: interrupts and the like), NaN for none.
/// A mean, not a median: the clock counts in steps of up to 10 ns here, which a mean of many
/// readings resolves and a median does not.
fn typical(times: &mut [u64]) -> f64 {
    if times.is_empty() {
        return f64::NAN;
    }
    times.sort_unstable();
    let kept = &times[..(times.len() * 9).div_ceil(10)];
    // u64 to f64: nanoseconds of one call and counts of calls, far below 2⁵³.
    #[allow(clippy::cast_precision_loss)]
    let mean = kept.iter().sum::<u64>() as f64 / kept.len() as f64;
    mean
}

/// _in_call_ns(f, calls=10000) -> float: calls f() (a single call of a `Robot` method) `calls`
/// times, timing the one core computation inside each call as it runs; returns its typical
/// nanoseconds ([`typical`]), less those of reading the clock twice; NaN if no single-call row
/// ran.
#[pyfunction]
#[pyo3(signature = (f, calls = 10_000))]
fn _in_call_ns(f: &Bound<'_, PyAny>, calls: u32) -> PyResult<f64> {
    IN_CALL.with(|t| t.borrow_mut().clear());
    TIME_EACH.with(|t| t.set(true));
    TIMINGS.fetch_add(1, Ordering::Relaxed);
    let mut called = Ok(());
    for _ in 0..calls {
        if let Err(e) = f.call0() {
            called = Err(e);
            break;
        }
    }
    TIMINGS.fetch_sub(1, Ordering::Relaxed);
    TIME_EACH.with(|t| t.set(false));
    called?;
    let mut times = IN_CALL.with(|t| std::mem::take(&mut *t.borrow_mut()));
    let mut clock: Vec<u64> = (0..calls.min(10_000))
        .map(|_| {
            let start = std::hint::black_box(Instant::now());
            u64::try_from(start.elapsed().as_nanos()).unwrap_or(u64::MAX)
        })
        .collect();
    Ok(typical(&mut times) - typical(&mut clock))
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(_native_ns, m)?)?;
    m.add_function(wrap_pyfunction!(_in_call_ns, m)?)
}
