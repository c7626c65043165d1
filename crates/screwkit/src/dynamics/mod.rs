//! Chapter 8: dynamics of open chains — Newton-Euler inverse dynamics, the mass matrix, Coriolis
//! matrix and Christoffel symbols, gravity, forward dynamics by the articulated-body algorithm,
//! energies, task-space and constrained dynamics.
//!
//! Conventions as in the book (MR §8.3): link frames {i} (here at the links' centres of mass for
//! URDF robots), A_i the screw axis of joint i in {i}, twists (ω, v), wrenches (m, f), and the tip
//! wrench F_tip is the wrench the end-effector applies to the environment, in frame {n+1}.

//!
//! One file per algorithm, each holding its `impl Robot` block and its tests: `rnea` (inverse
//! dynamics, c, g, Jᵀ F), `crba` (M, ∂M/∂θ, Christoffel symbols), `coriolis` (C in O(n²)), `aba`
//! (forward dynamics), `energy`, `task_space`, `constrained`, `simulate` (Euler steps), on the
//! shared pieces of `common`. These book-form recursions are the reference: the compiled kernels
//! (`crate::kernels`) equal them to 1e-12, and they serve the inertias that are not of
//! rigid-body form, which the kernels do not take.

mod aba;
mod common;
mod constrained;
mod coriolis;
mod crba;
mod derivatives;
mod energy;
pub mod inertia;
mod rnea;
mod simulate;
mod task_space;

pub use common::DEFAULT_GRAVITY;
pub use constrained::ConstrainedDynamics;
pub use simulate::euler_step;
pub(crate) use simulate::euler_update;
pub use task_space::TaskSpaceDynamics;
