//! The one error type of the core: every fallible function returns [`Result<T>`].

use std::fmt;

/// Everything that can go wrong in screwkit, with the numbers that say how.
///
/// The enum is `#[non_exhaustive]`: later chapters add variants (IK that did not converge, URDF
/// errors, …) without breaking a `match`. The Python bindings map each variant onto its own
/// exception class under `screwkit.ScrewkitError`.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// An argument has the wrong shape.
    #[error("{what}: expected shape {expected}, got {got}")]
    Shape {
        /// The argument, by name.
        what: &'static str,
        /// The expected shape, e.g. `"(..., 3, 3)"`.
        expected: String,
        /// The shape that came.
        got: String,
    },
    /// An argument holds NaN or an infinity.
    #[error("{what}: value {value} at flat index {index} is not finite")]
    NonFinite {
        /// The argument, by name.
        what: &'static str,
        /// Index of the first offending entry in the flattened (row-major) input.
        index: usize,
        /// The offending value.
        value: f64,
    },
    /// A matrix that should be a rotation is not one.
    #[error(
        "{what}: not a rotation matrix (‖RᵀR − I‖_F = {orthogonality_error:.3e}, det = {det:.6}; \
         tolerance {tolerance:.1e}); use so3.project for the nearest rotation"
    )]
    NotARotation {
        /// The argument, by name.
        what: &'static str,
        /// ‖RᵀR − I‖ in the Frobenius norm.
        orthogonality_error: f64,
        /// det(R); a rotation has +1.
        det: f64,
        /// The tolerance that was applied to the orthogonality error.
        tolerance: f64,
    },
    /// A 4×4 matrix whose last row is not (0, 0, 0, 1).
    #[error(
        "{what}: the last row of a homogeneous transformation must be (0, 0, 0, 1), got \
         ({:.6}, {:.6}, {:.6}, {:.6}) (tolerance {tolerance:.1e})",
        last_row[0], last_row[1], last_row[2], last_row[3]
    )]
    NotATransform {
        /// The argument, by name.
        what: &'static str,
        /// The bottom row that came.
        last_row: [f64; 4],
        /// The tolerance that was applied to each entry.
        tolerance: f64,
    },
    /// A matrix that should be skew-symmetric (an element of so(3), or the rotation block of
    /// se(3)) is not.
    #[error("{what}: not skew-symmetric (‖A + Aᵀ‖_F = {asymmetry:.3e}, tolerance {tolerance:.1e})")]
    NotSkewSymmetric {
        /// The argument, by name.
        what: &'static str,
        /// ‖A + Aᵀ‖ in the Frobenius norm.
        asymmetry: f64,
        /// The tolerance that was applied.
        tolerance: f64,
    },
    /// A vector that must have a direction (to be normalised, or to give an axis) is zero.
    #[error("{what}: the zero vector has no direction (norm {norm:.3e})")]
    ZeroVector {
        /// The argument, by name.
        what: &'static str,
        /// Its norm, at or below the threshold.
        norm: f64,
    },
    /// A unit quaternion whose norm is not 1.
    #[error("{what}: not a unit quaternion (norm {norm:.9}, tolerance {tolerance:.1e})")]
    NotAUnitQuaternion {
        /// The argument, by name.
        what: &'static str,
        /// Its norm.
        norm: f64,
        /// The tolerance that was applied to |norm − 1|.
        tolerance: f64,
    },
    /// An argument outside its domain that no other variant describes.
    #[error("{what}: {reason}")]
    InvalidArgument {
        /// The argument, by name.
        what: &'static str,
        /// Why it is refused.
        reason: String,
    },
    /// A URDF document that screwkit cannot turn into a serial chain, or that is malformed.
    #[error("URDF {element}: {reason}")]
    Urdf {
        /// The element at fault, e.g. `joint "elbow"` or `link "tool0"` or `robot`.
        element: String,
        /// Why it is refused.
        reason: String,
    },
    /// A robot description that is inconsistent (lengths, screw axes, frames, limits).
    #[error("robot model: {what}: {reason}")]
    Model {
        /// The part of the description at fault.
        what: String,
        /// Why it is refused.
        reason: String,
    },
    /// An inverse-kinematics solve that did not reach its tolerances; carries the best guess.
    #[error(
        "inverse kinematics did not converge: ‖ω_b‖ = {error_omega:.3e} rad, ‖v_b‖ = {error_v:.3e} m \
         after {iterations} iterations (tolerances {tol_omega:.1e}, {tol_v:.1e}); best guess {best:?}"
    )]
    IkNotConverged {
        /// The configuration with the least error found.
        best: Vec<f64>,
        /// ‖ω_b‖ of the error twist there.
        error_omega: f64,
        /// ‖v_b‖ of the error twist there.
        error_v: f64,
        /// The tolerance on ‖ω_b‖.
        tol_omega: f64,
        /// The tolerance on ‖v_b‖.
        tol_v: f64,
        /// Iterations over all attempts.
        iterations: usize,
    },
    /// A result or a copy of an input too large to allocate: refused before allocating.
    #[error(
        "{what}: {elements} values ({bytes} bytes) would not fit in memory (limit {limit} bytes: \
         the memory available, at most 1 TiB); split the batch"
    )]
    TooLarge {
        /// The argument or result, by name.
        what: &'static str,
        /// Its number of float64 values (`usize::MAX` if the count itself overflows).
        elements: usize,
        /// Its size in bytes (`usize::MAX` if that overflows).
        bytes: usize,
        /// The most bytes screwkit allocates for one array.
        limit: usize,
    },
    /// A simulation whose state became non-finite or beyond
    /// [`DIVERGENCE_BOUND`](crate::control::DIVERGENCE_BOUND): it stopped there.
    #[error(
        "the simulation diverged at step {step} (t = {time} s): the state is no longer finite or \
         exceeds 1e100; lower the gains or the time step"
    )]
    Diverged {
        /// The step (from 1) whose end state diverged; the steps before it are valid.
        step: usize,
        /// Its end time t = step · dt (s).
        time: f64,
    },
    /// A long computation stopped at the caller's request (its progress callback said so).
    #[error("interrupted")]
    Interrupted,
    /// One item of a batch failed; `source` says how.
    #[error("item {index} of the batch: {source}")]
    InBatch {
        /// Row-major index of the item in the batch's leading dimensions.
        index: usize,
        /// The error of that item.
        source: Box<Error>,
    },
}

impl Error {
    /// The error itself, looking through [`Error::InBatch`] wrappers.
    #[must_use]
    pub fn root(&self) -> &Error {
        match self {
            Error::InBatch { source, .. } => source.root(),
            other => other,
        }
    }
}

/// `std::result::Result` with [`Error`].
pub type Result<T> = std::result::Result<T, Error>;

/// Checks that every entry of `values` is finite.
///
/// # Errors
/// [`Error::NonFinite`] naming `what` and the first offending entry.
///
/// # Example
/// ```
/// use screwkit::{ensure_finite, Error};
/// assert!(ensure_finite("x", &[1.0, 2.0]).is_ok());
/// assert!(matches!(ensure_finite("x", &[1.0, f64::NAN]), Err(Error::NonFinite { index: 1, .. })));
/// ```
#[inline]
pub fn ensure_finite(what: &'static str, values: &[f64]) -> Result<()> {
    // Every value at once, without a branch per value (the compiler vectorises the fold of the
    // exponent tests); the first offender is looked for only when there is one. A value is not
    // finite exactly when its exponent bits are all ones.
    const EXPONENT: u64 = 0x7ff0_0000_0000_0000;
    if !values
        .iter()
        .fold(false, |bad, x| bad | (x.to_bits() & EXPONENT == EXPONENT))
    {
        return Ok(());
    }
    match values.iter().position(|x| !x.is_finite()) {
        None => Ok(()),
        Some(index) => Err(Error::NonFinite {
            what,
            index,
            value: values[index],
        }),
    }
}

/// A shape written the way numpy prints it, for error messages.
pub(crate) struct ShapeDisplay<'a>(pub(crate) &'a [usize]);

impl fmt::Display for ShapeDisplay<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "(")?;
        for (i, d) in self.0.iter().enumerate() {
            if i > 0 {
                write!(f, ", ")?;
            }
            write!(f, "{d}")?;
        }
        if self.0.len() == 1 {
            write!(f, ",")?;
        }
        write!(f, ")")
    }
}

/// A joint whose articulated inertia along its axis vanishes (index from 0).
pub(crate) fn massless_joint(i: usize) -> Error {
    Error::Model {
        what: format!("joint {}", i + 1),
        reason: "its articulated inertia along its axis is zero: the joint moves no mass".into(),
    }
}
