//! Which form of the kernels runs: the explicit vector forms (`simd`, and the batches compiled for
//! AVX2) where the CPU has AVX2 and FMA, the portable generic forms elsewhere, or everywhere when
//! the environment variable `SCREWKIT_PORTABLE` is set (to anything but `0` or the empty string).
//! The batches' lanes go eight states wide where the CPU also has AVX-512F ([`wide_path`]), unless
//! `SCREWKIT_NO_AVX512` is set (so that the four-wide lanes can be tested and timed there too).
//!
//! Every `#[target_feature]` function of the kernels is compiled with `avx2,fma` (the eight-wide
//! lanes' with `avx512f` too), so calling one is sound only where the CPU has them: [`vector_path`]
//! and [`wide_path`] check. The answers are read once and cached; the forms give equal results bit
//! for bit (`kernels::tests`), so switching is only a matter of speed, and of which code the tests
//! exercise.

// Elsewhere than on x86-64 the vector forms are not compiled, and nothing asks.
#![cfg_attr(not(target_arch = "x86_64"), allow(dead_code))]

use std::sync::atomic::{AtomicU8, Ordering};

/// The variable that forces the portable path.
pub(crate) const PORTABLE_VAR: &str = "SCREWKIT_PORTABLE";
/// The variable that keeps the batches' lanes four wide where the CPU has AVX-512.
pub(crate) const NO_AVX512_VAR: &str = "SCREWKIT_NO_AVX512";

/// 0: not yet known; 1: vector path; 2: portable path.
static PATH: AtomicU8 = AtomicU8::new(0);

/// Whether `SCREWKIT_PORTABLE` asks for the portable path.
pub(crate) fn portable_requested() -> bool {
    set(PORTABLE_VAR)
}

/// Whether the variable is set to anything but `0` or the empty string.
fn set(var: &str) -> bool {
    std::env::var_os(var).is_some_and(|v| !v.is_empty() && v != "0")
}

/// Whether `SCREWKIT_NO_AVX512` asks to leave AVX-512 unused (also by the compiled kernels).
pub(crate) fn avx512_declined() -> bool {
    set(NO_AVX512_VAR)
}

/// Whether this CPU has what the vector kernels are compiled for: AVX2 and FMA.
pub(crate) fn cpu_has_vector_features() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}

/// Whether the vector kernels run: the CPU has AVX2 and FMA and `SCREWKIT_PORTABLE` is not set.
/// A `true` here is what makes calling the `#[target_feature(enable = "avx2,fma")]` functions sound.
#[inline]
pub(crate) fn vector_path() -> bool {
    match PATH.load(Ordering::Relaxed) {
        1 => true,
        2 => false,
        _ => detect(),
    }
}

#[cold]
fn detect() -> bool {
    let vector = cpu_has_vector_features() && !portable_requested();
    PATH.store(if vector { 1 } else { 2 }, Ordering::Relaxed);
    vector
}

/// 0: not yet known; 1: eight-wide lanes; 2: not.
static WIDE: AtomicU8 = AtomicU8::new(0);

/// Whether the batches' lanes run eight wide: [`vector_path`], the CPU has AVX-512F, and
/// `SCREWKIT_NO_AVX512` is not set. A `true` here is what makes calling the
/// `#[target_feature(enable = "avx512f,avx2,fma")]` functions sound.
#[inline]
pub(crate) fn wide_path() -> bool {
    match WIDE.load(Ordering::Relaxed) {
        1 => true,
        2 => false,
        _ => detect_wide(),
    }
}

#[cold]
fn detect_wide() -> bool {
    #[cfg(target_arch = "x86_64")]
    let wide = vector_path() && std::arch::is_x86_feature_detected!("avx512f") && !avx512_declined();
    #[cfg(not(target_arch = "x86_64"))]
    let wide = false;
    WIDE.store(if wide { 1 } else { 2 }, Ordering::Relaxed);
    wide
}
