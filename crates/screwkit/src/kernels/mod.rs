//! The compiled forms of Chapters 4, 5 and 8: forward kinematics, the Jacobians, RNEA, the mass
//! matrix and ABA as straight-line arithmetic on a compiled chain, private to the crate.
//!
//! The chains are the robot's joints in joint-aligned frames (z along the joint axis, see
//! [`aligned`]): a joint's transform is a rotation about z (a sine and a cosine) and a fixed
//! transform, so each step is a handful of 3×3 products with constants. The kernels are written
//! once over a number type [`Real`]: `f64` for one robot state, [`Lanes`] for several states at
//! once (structure of arrays: lane k of every quantity belongs to state k), which the compiler
//! turns into SIMD instructions; [`simd`] holds explicit 256-bit forms of the single-state FK,
//! Jacobians, mass matrix and sines, the batches' lanes as 256-bit and 512-bit registers, and
//! [`cpu`] decides at run time which form runs.
//!
//! # The contract
//! The book forms (`crate::fk`, `crate::velocity`, the recursions of `crate::dynamics`) are the
//! oracle. Three equalities hold, and `kernels::tests` shows each on the sample robots
//! (`crate::model::samples`) and the built-in ones:
//! 1. generic kernel = book form, to 1e-12 relative;
//! 2. vector form (`simd`) = generic kernel, bit for bit;
//! 3. a batch's lanes = the single call, bit for bit.
//!
//! Everything on the hot path is `#[inline(always)]`: the batch entry points compiled with AVX2
//! or AVX-512 (`batch`) only get 256-bit (512-bit) code for what is inlined into them, and the
//! lane types must not be passed through calls.
#![allow(clippy::inline_always)]

pub(crate) mod aligned;
pub(crate) mod batch;
pub(crate) mod compiled;
pub(crate) mod count;
pub(crate) mod cpu;
pub(crate) mod dynamics;
pub(crate) mod kinematics;
mod motions;
mod real;
pub(crate) mod rigid_inertia;
pub(crate) mod simd;
mod sincos;
#[cfg(test)]
mod tests;

pub(crate) use motions::{MotionScales, CHUNK};
pub(crate) use real::{build, splat_all, Lanes, Real};
