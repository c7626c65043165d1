//! One state's forward kinematics, Jacobians and mass matrix with each column (or row) of a
//! transform as one 256-bit vector: a joint's step is a dozen vector multiply-adds. The joints'
//! sines and cosines, for these and for the single-state RNEA and ABA, go four joints per vector.
//!
//! The generic kernels leave this to LLVM's straight-line vectoriser, which vectorises the
//! product only while it lives in memory (a store and a reload on every joint's critical path)
//! and falls back to scalar code once it stays in registers. Here the vectors are explicit, as
//! `std::arch` types; their intrinsics need a function compiled for AVX2 and FMA, so the entry
//! points run where the CPU has both (checked at run time by [`super::cpu::vector_path`], as for
//! the batches) and fall back to the generic kernels elsewhere. The arithmetic is the generic
//! kernels', operation for operation (fused exactly where [`super::Real::madd`] fuses): results
//! are equal bit for bit (`kernels::tests`).

use super::dynamics::{CrbaScratch, DynamicsChain};
use super::kinematics::{Columns, KinematicChain};
use super::MotionScales;

/// The length of the vector mass matrix's scratch for n joints: the S_i as six rows of n padded to
/// a multiple of 4, then 20 numbers per joint (see `avx2::CRBA_SLOT`), padded likewise.
pub(crate) fn crba_vector_len(n: usize) -> usize {
    26 * n.div_ceil(4) * 4
}

impl DynamicsChain {
    /// The mass matrix (see [`DynamicsChain::crba`]), with the congruences and the n(n+1)/2 dot
    /// products as vector operations: `vector` holds [`crba_vector_len`] numbers, `motions` and
    /// `scratch` (for CPUs without AVX2) n entries.
    pub(crate) fn crba_one(
        &self,
        q: &[f64],
        motions: &mut [[f64; 3]],
        scratch: &mut [CrbaScratch<f64>],
        vector: &mut [f64],
        m: &mut [f64],
    ) {
        #[cfg(target_arch = "x86_64")]
        {
            if super::cpu::vector_path() {
                // SAFETY: as in `KinematicChain::fk_one`.
                #[allow(unsafe_code)]
                return unsafe { avx2::crba(self, q, motions, vector, m) };
            }
        }
        let _ = vector;
        self.crba(q, motions, scratch, m);
    }
}

impl MotionScales {
    /// The motions of every joint (as [`MotionScales::fill`], equal bit for bit).
    pub(crate) fn fill_one(&self, q: &[f64], out: &mut [[f64; 3]]) {
        #[cfg(target_arch = "x86_64")]
        {
            if super::cpu::vector_path() {
                // SAFETY: as in `KinematicChain::fk_one`.
                #[allow(unsafe_code)]
                return unsafe { avx2::fill_motions(self, q, out) };
            }
        }
        self.fill(q, out);
    }
}

impl KinematicChain {
    /// T_sb(θ) as columns (see [`KinematicChain::fk_columns`]).
    pub(crate) fn fk_one(&self, q: &[f64]) -> Columns<f64> {
        #[cfg(target_arch = "x86_64")]
        {
            if super::cpu::vector_path() {
                // SAFETY: `vector_path` is true only where the CPU has AVX2 and FMA, the features
                // `avx2::fk` is compiled with, which is all it requires of its caller.
                #[allow(unsafe_code)]
                return unsafe { avx2::fk(self, q) };
            }
        }
        self.fk_columns(q)
    }

    /// The body Jacobian (6×n, column-major into `j`) (see [`KinematicChain::jacobian_body`]);
    /// `motions` holds n entries.
    pub(crate) fn jacobian_body_one(&self, q: &[f64], motions: &mut [[f64; 3]], j: &mut [f64]) {
        #[cfg(target_arch = "x86_64")]
        {
            if super::cpu::vector_path() {
                // SAFETY: as in `fk_one`.
                #[allow(unsafe_code)]
                return unsafe { avx2::jacobian_body(self, q, motions, j) };
            }
        }
        self.jacobian_body(q, motions, j);
    }

    /// The space Jacobian (6×n, column-major into `j`) (see [`KinematicChain::jacobian_space`]).
    pub(crate) fn jacobian_space_one(&self, q: &[f64], j: &mut [f64]) {
        #[cfg(target_arch = "x86_64")]
        {
            if super::cpu::vector_path() {
                // SAFETY: as in `fk_one`.
                #[allow(unsafe_code)]
                return unsafe { avx2::jacobian_space(self, q, j) };
            }
        }
        self.jacobian_space(q, j);
    }
}

#[cfg(target_arch = "x86_64")]
mod avx2;
#[cfg(target_arch = "x86_64")]
pub(crate) mod avx512;
#[cfg(target_arch = "x86_64")]
pub(crate) mod lanes;
