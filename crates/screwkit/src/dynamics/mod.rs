//! Chapter 8: dynamics of open chains — Newton-Euler inverse dynamics, the mass matrix, Coriolis
//! matrix and Christoffel symbols, gravity, forward dynamics by the articulated-body algorithm,
//! energies, task-space and constrained dynamics.
//!
//! Conventions as in the book (MR §8.3): link frames {i} (here at the links' centres of mass for
//! URDF robots), A_i the screw axis of joint i in {i}, twists (ω, v), wrenches (m, f), and the tip
//! wrench F_tip is the wrench the end-effector applies to the environment, in frame {n+1}.

mod chain;
pub mod inertia;

pub use chain::{euler_step, ConstrainedDynamics, TaskSpaceDynamics, DEFAULT_GRAVITY};
