//! Chapter 9: trajectory generation — time scalings, joint and task-space paths, via points, and
//! the time-optimal time scaling of a path under the robot's dynamics.
//!
//! A trajectory is a path θ(s) (or X(s)) with s ∈ [0, 1] composed with a time scaling s(t)
//! (MR §9.1): θ̇ = θ' ṡ and θ̈ = θ' s̈ + θ'' ṡ².

mod path;
mod scaling;
mod time_optimal;

pub use path::{
    cartesian_path, screw_path, uniform_grid, waypoints_path, JointLine, JointPath, SampledPath, SplineEnds, ViaPoints,
};
pub use scaling::TimeScaling;
pub use time_optimal::{
    path_dynamics, path_dynamics_checked, time_optimal, time_optimal_checked, Limits, PathDynamics, TimeOptimal,
    CHECK_EVERY_SAMPLES, FEASIBILITY_SLACK, PARALLEL_MIN_SAMPLES, ZERO_INERTIA_TOLERANCE,
};
