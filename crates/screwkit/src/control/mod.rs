//! Chapter 11: robot control — fixed-step integrators of the forward dynamics, joint-space
//! controllers (PID with gravity compensation, computed torque), task-space feedforward plus PI
//! control, the simulation loop, the linearisation of its steps and trajectory optimisation by
//! iterative LQR.

mod ilqr;
mod integrate;
mod joint_space;
mod linearize;
mod simulate;
mod task_space;

pub use ilqr::{ilqr, IlqrProblem, IlqrResult, ILQR_MAX_ITERATIONS, ILQR_TOLERANCE};
pub use integrate::{step, Integrator};
pub use joint_space::{computed_torque, computed_torque_book, ComputedTorque, Gains, Pid, Reference};
pub use linearize::{step_derivatives, step_derivatives_into};
pub use simulate::{
    simulate, simulate_control_book, simulate_control_book_checked, simulate_partial, Divergence, Progress, Simulation,
    Torques, DIVERGENCE_BOUND,
};
pub use task_space::{TaskSpaceCommand, TaskSpacePi, PSEUDOINVERSE_TOLERANCE};

use crate::error::Result;

/// A feedback law τ(k, t, θ, θ̇) called once per control step (`Send`, so a simulation can run
/// on another thread).
pub trait Controller: Send {
    /// Writes the torques for step k at time t and state (θ, θ̇) into `tau` (n); `dt` is the
    /// control period, for integral terms.
    ///
    /// # Errors
    /// Whatever the law's model computations return.
    fn torque(&mut self, k: usize, t: f64, q: &[f64], dq: &[f64], dt: f64, tau: &mut [f64]) -> Result<()>;
}
