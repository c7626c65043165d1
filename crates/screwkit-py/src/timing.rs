//! `screwkit._core._native_ns`, doc-hidden, for `benches/methods.py`: the native time of a robot
//! method's core call, measured inside the very Python call that the benchmark times, so that
//! the binding's overhead (the Python call's time minus this) is taken at the same moment, with
//! the same arguments.
//!
//! While it runs, the single-call path of `dispatch` repeats the method's row form (the core's
//! `_into` call on the kept workspace, after the arguments are read and checked) `repeat` times
//! under a clock before computing the result as usual; otherwise the path reads one global
//! counter of timings under way, zero (a thread-local read costs a call into the dynamic
//! loader's `__tls_get_addr` in a shared library).

use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};
use std::cell::Cell;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

/// `_native_ns` calls under way on any thread: while zero, no thread-local is read.
static TIMINGS: AtomicUsize = AtomicUsize::new(0);

thread_local! {
    /// Repetitions asked of the next single call on this thread (0: none).
    static REPEAT: Cell<u32> = const { Cell::new(0) };
    /// The last timed call's nanoseconds per repetition (NaN: none ran).
    static NANOS: Cell<f64> = const { Cell::new(f64::NAN) };
}

/// Runs `row` once, after `REPEAT` timed repetitions when a timing was asked for.
#[inline(always)]
pub(crate) fn run_row<E>(mut row: impl FnMut() -> Result<(), E>) -> Result<(), E> {
    if TIMINGS.load(Ordering::Relaxed) == 0 {
        return row();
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

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(_native_ns, m)?)
}
