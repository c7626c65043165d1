//! Chapter 3: rigid-body motions — SO(3), SE(3), twists, screws and wrenches, with the
//! representations of Appendix B; and the spatial inertia of a rigid body (MR §8.2), which the
//! model, the kernels and Chapter 8 share (see [`SpatialInertia`]).
//!
//! Conventions (MR §3.3.2, §3.4): twists are (ω, v) and wrenches (m, f), angular part first.
//! Exponential coordinates of a rotation are a 3-vector ω̂θ; of a rigid-body motion, a twist Sθ.

mod coefficients;
mod euler;
pub(crate) mod inertia;
mod se3;
mod so3;
mod twist;

pub(crate) use euler::{rot_x, rot_z};
pub use euler::{GIMBAL_LOCK_THRESHOLD, QUATERNION_TOLERANCE};
pub use inertia::{InertiaDefect, SpatialInertia, INERTIA_ROUNDING_TOLERANCE, INERTIA_TOLERANCE};
pub use se3::{distance_to_se3, se3_orthogonality_error, Se3};
pub use so3::{axis_angle, distance_to_so3, orthogonality_error, skew, unskew, unskew_checked, So3, DEFAULT_TOLERANCE};
pub use twist::{ScrewAxis, Twist, Wrench};

use crate::error::{Error, Result};

/// Which frame a screw list, a Jacobian or a wrench is expressed in: the fixed space frame {s}
/// or the end-effector (body) frame {b}.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Frame {
    /// The fixed frame {s} (the base link).
    Space,
    /// The end-effector frame {b}.
    Body,
}

impl Frame {
    /// `"space"` or `"body"`.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Frame::Space => "space",
            Frame::Body => "body",
        }
    }
}

/// A vector divided by its Euclidean norm (the book's `Normalize`), of any length.
///
/// # Errors
/// [`Error::ZeroVector`] for the zero vector, which has no direction.
///
/// # Example
/// ```
/// assert_eq!(screwkit::rigid::normalize("v", &[3.0, 0.0, 4.0]).unwrap(), vec![0.6, 0.0, 0.8]);
/// assert!(screwkit::rigid::normalize("v", &[0.0, 0.0]).is_err());
/// ```
pub fn normalize(what: &'static str, v: &[f64]) -> Result<Vec<f64>> {
    crate::error::ensure_finite(what, v)?;
    let norm = v.iter().map(|x| x * x).sum::<f64>().sqrt();
    if norm == 0.0 {
        return Err(Error::ZeroVector { what, norm });
    }
    Ok(v.iter().map(|x| x / norm).collect())
}
