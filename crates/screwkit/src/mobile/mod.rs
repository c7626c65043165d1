//! Chapter 13: wheeled mobile robots — kinematic models of bases, odometry, mobile manipulation,
//! Lie brackets and controllability, and the course's youBot capstone.
//!
//! - [`WheeledBase`]: omnidirectional (any wheels, [`WheeledBase::mecanum`], [`WheeledBase::omni`]),
//!   [`WheeledBase::diff_drive`] and [`WheeledBase::car`]; H(φ), H(0), F and exact odometry
//!   (MR §13.2, §13.4).
//! - [`MobileManipulator`]: a base plus an arm, and J_e = [J_base J_arm] (MR §13.5).
//! - [`lie_bracket`], [`lie_algebra_rank`]: controllability of driftless systems (MR §13.3.2).
//! - [`capstone`]: NextState, TrajectoryGenerator, FeedbackControl for the youBot.

mod base;
pub mod capstone;
pub(crate) mod lie;
mod manipulator;

pub use base::{
    integrate_planar_twist, BaseKind, Wheel, WheeledBase, BASE_RANK_TOLERANCE, MAX_ROLLER_ANGLE,
    ODOMETRY_SERIES_THRESHOLD,
};
pub use lie::{bracket_step, lie_algebra_rank, lie_bracket, LieRank, VectorField, LIE_MAX_DEPTH, LIE_RANK_TOLERANCE};
pub use manipulator::MobileManipulator;
