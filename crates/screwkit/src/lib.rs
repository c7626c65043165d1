#![doc = include_str!("../../../README.md")]
//!
//! # Layout
//! The modules follow the chapters of *Modern Robotics* (Lynch & Park, 2017), cited "MR" with
//! section and equation numbers throughout.
//!
//! - [`rigid`]: Chapter 3 and Appendix B, rigid-body motions.
//! - [`model`]: Chapter 4, robot models ([`model::Robot`]) and their import from URDF and DH.
//! - [`fk`]: Chapter 4, forward kinematics.
//! - [`velocity`]: Chapter 5, Jacobians, statics, manipulability.
//! - [`ik`]: Chapter 6, inverse kinematics, numerical and analytic.
//! - [`dynamics`]: Chapter 8, rigid-body inertia and the dynamics of open chains.
//! - [`trajectory`]: Chapter 9, time scalings, paths and time-optimal time scaling.
//! - [`control`]: Chapter 11, controllers, integrators and simulation.
//! - [`mechanisms`]: Chapter 2, Grübler's formula and Pfaffian constraints.
//! - [`mobile`]: Chapter 13, wheeled mobile robots and mobile manipulation.
//! - [`batch`]: applying one function to many items, and batches of robot states, in parallel.
//! - [`Error`]: the one error type.
#![deny(missing_docs)]
#![warn(clippy::pedantic)]
// Short names such as `w`, `v`, `m`, `f` are the book's symbols.
#![allow(
    clippy::many_single_char_names,
    clippy::similar_names,
    clippy::module_name_repetitions
)]
// Indices into 3×3 and 4×4 matrices are small; casting them is exact.
#![allow(clippy::cast_precision_loss)]
// Matrix fields are named after the book's entries (r11, r22, …).
#![allow(clippy::doc_markdown)]
// Tests compare floats exactly where the answer is exact (limits at zero, first-order terms).
#![cfg_attr(test, allow(clippy::float_cmp))]

pub mod batch;
pub mod control;
pub mod dynamics;
mod error;
pub mod fk;
pub mod ik;
mod kernels;
mod linalg;
pub mod mechanisms;
pub mod mobile;
pub mod model;
#[doc(hidden)]
pub mod profiling;
pub mod rigid;
pub mod trajectory;
pub mod velocity;

pub use error::{ensure_finite, Error, Result};
