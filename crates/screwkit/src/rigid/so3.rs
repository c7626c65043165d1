//! Rotations: the group SO(3) and its Lie algebra so(3) (MR §3.2).

use super::coefficients::{rodrigues_ab, SMALL_ANGLE};
use crate::error::{ensure_finite, Error, Result};
use nalgebra::{Matrix3, Vector3};
use std::ops::Mul;

/// Default tolerance on ‖RᵀR − I‖_F when a matrix is checked to be a rotation.
///
/// Products of a few hundred rotations stay far inside it (their drift is ~1e-14); a matrix typed
/// with four decimals does not pass, and `So3::project` is the named way to repair one.
pub const DEFAULT_TOLERANCE: f64 = 1e-6;

/// Above this cosine of the rotation angle (θ < 2π/3), `So3::log` reads the axis from the
/// skew-symmetric part R − Rᵀ = 2 sin θ [ω̂]; below it, from the symmetric part, whose accuracy
/// does not degrade as sin θ → 0 at θ = π.
const LOG_SYMMETRIC_BRANCH_COS: f64 = -0.5;

/// The 3×3 skew-symmetric matrix \[ω\] of a 3-vector, so that \[ω\]·x = ω × x (MR eq. 3.30).
///
/// # Example
/// ```
/// use screwkit::rigid::skew;
/// use nalgebra::Vector3;
/// let (w, x) = (Vector3::new(1.0, 2.0, 3.0), Vector3::new(-2.0, 0.5, 4.0));
/// assert_eq!(skew(&w) * x, w.cross(&x));
/// ```
#[inline]
#[must_use]
pub fn skew(w: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -w.z, w.y, w.z, 0.0, -w.x, -w.y, w.x, 0.0)
}

/// The 3-vector ω of a skew-symmetric matrix \[ω\], read from its lower triangle as the book's
/// `so3ToVec` does (MR eq. 3.30). [`unskew_checked`] also checks skew-symmetry.
///
/// # Example
/// ```
/// use screwkit::rigid::{skew, unskew};
/// use nalgebra::Vector3;
/// let w = Vector3::new(1.0, 2.0, 3.0);
/// assert_eq!(unskew(&skew(&w)), w);
/// ```
#[inline]
#[must_use]
pub fn unskew(m: &Matrix3<f64>) -> Vector3<f64> {
    Vector3::new(m[(2, 1)], m[(0, 2)], m[(1, 0)])
}

/// [`unskew`], after checking that ‖A + Aᵀ‖_F ≤ `tol`.
///
/// # Errors
/// [`Error::NotSkewSymmetric`] naming `what`.
///
/// # Example
/// ```
/// use screwkit::rigid::unskew_checked;
/// use nalgebra::Matrix3;
/// assert!(unskew_checked("m", &Matrix3::identity(), 1e-9).is_err());
/// ```
pub fn unskew_checked(what: &'static str, m: &Matrix3<f64>, tol: f64) -> Result<Vector3<f64>> {
    let asymmetry = (m + m.transpose()).norm();
    if asymmetry <= tol {
        Ok(unskew(m))
    } else {
        Err(Error::NotSkewSymmetric {
            what,
            asymmetry,
            tolerance: tol,
        })
    }
}

/// Splits exponential coordinates ω̂θ into a unit axis ω̂ and an angle θ ≥ 0 (MR §3.2.3.3, the
/// book's `AxisAng3`). The zero vector has no axis: `None`.
///
/// # Example
/// ```
/// use screwkit::rigid::axis_angle;
/// use nalgebra::Vector3;
/// let (axis, theta) = axis_angle(&Vector3::new(0.0, 0.0, 2.0)).unwrap();
/// assert_eq!((axis, theta), (Vector3::z(), 2.0));
/// assert!(axis_angle(&Vector3::zeros()).is_none());
/// ```
#[must_use]
pub fn axis_angle(omega_theta: &Vector3<f64>) -> Option<(Vector3<f64>, f64)> {
    let theta = omega_theta.norm();
    (theta > 0.0).then(|| (omega_theta / theta, theta))
}

/// ‖MᵀM − I‖_F: how far a 3×3 matrix is from orthogonal (zero for a rotation or a reflection).
///
/// # Example
/// ```
/// use screwkit::rigid::orthogonality_error;
/// use nalgebra::Matrix3;
/// assert_eq!(orthogonality_error(&Matrix3::identity()), 0.0);
/// assert!((orthogonality_error(&(Matrix3::identity() * 2.0)) - 27f64.sqrt()).abs() < 1e-15);
/// ```
#[must_use]
pub fn orthogonality_error(m: &Matrix3<f64>) -> f64 {
    (m.transpose() * m - Matrix3::identity()).norm()
}

/// A rotation matrix R ∈ SO(3): RᵀR = I and det R = +1 (MR §3.2.1).
///
/// Built by validating a matrix ([`So3::from_matrix`]), projecting one ([`So3::project`]), the
/// exponential map ([`So3::exp`]) or Appendix B's angle sets; [`So3::from_matrix_unchecked`] is
/// the explicit escape hatch.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct So3(Matrix3<f64>);

/// # Construction and validation
impl So3 {
    /// The identity rotation.
    #[must_use]
    pub fn identity() -> Self {
        So3(Matrix3::identity())
    }

    /// Validates a matrix as a rotation: entries finite, ‖RᵀR − I‖_F ≤ `tol` and det R > 0.
    ///
    /// The matrix is kept as given (not re-orthogonalised).
    ///
    /// # Errors
    /// [`Error::NonFinite`], or [`Error::NotARotation`] with the orthogonality error and the
    /// determinant.
    ///
    /// # Example
    /// ```
    /// use screwkit::rigid::{So3, DEFAULT_TOLERANCE};
    /// use nalgebra::Matrix3;
    /// let r = Matrix3::new(0.0, 0.0, 1.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0);
    /// assert!(So3::from_matrix("R", &r, DEFAULT_TOLERANCE).is_ok());
    /// let reflection = Matrix3::from_diagonal(&nalgebra::Vector3::new(1.0, 1.0, -1.0));
    /// assert!(So3::from_matrix("R", &reflection, DEFAULT_TOLERANCE).is_err());
    /// ```
    pub fn from_matrix(what: &'static str, m: &Matrix3<f64>, tol: f64) -> Result<Self> {
        ensure_finite(what, m.as_slice())?;
        let orthogonality_error = orthogonality_error(m);
        let det = m.determinant();
        if orthogonality_error <= tol && det > 0.0 {
            Ok(So3(*m))
        } else {
            Err(Error::NotARotation {
                what,
                orthogonality_error,
                det,
                tolerance: tol,
            })
        }
    }

    /// Wraps a matrix without checking it. The caller promises it is a rotation.
    #[must_use]
    pub fn from_matrix_unchecked(m: Matrix3<f64>) -> Self {
        So3(m)
    }

    /// The nearest rotation to a 3×3 matrix in the Frobenius norm (MR §3.2.1 via the SVD
    /// M = UΣVᵀ): R = U·diag(1, 1, det(UVᵀ))·Vᵀ, the sign flipped on the singular vector of the
    /// smallest singular value, which is the correct answer when det M < 0 too.
    ///
    /// # Errors
    /// [`Error::NonFinite`] for NaN or infinite entries.
    ///
    /// # Example
    /// ```
    /// use screwkit::rigid::So3;
    /// use nalgebra::{Matrix3, Vector3};
    /// // det < 0: the nearest rotation of diag(3, 2, −1) is the identity.
    /// let r = So3::project("M", &Matrix3::from_diagonal(&Vector3::new(3.0, 2.0, -1.0))).unwrap();
    /// approx::assert_relative_eq!(*r.matrix(), Matrix3::identity(), epsilon = 1e-14);
    /// ```
    pub fn project(what: &'static str, m: &Matrix3<f64>) -> Result<Self> {
        ensure_finite(what, m.as_slice())?;
        // The nearest rotation of s·M (s > 0) is that of M: scaled to a largest entry of 1, the
        // SVD neither overflows (entries near 1e308 gave NaN) nor loses subnormal entries.
        let largest = m.amax();
        let m = if largest > 0.0 { m / largest } else { *m };
        let svd = m.svd(true, true);
        let (Some(mut u), Some(v_t)) = (svd.u, svd.v_t) else {
            unreachable!("SVD was asked for both U and Vᵀ")
        };
        if (u * v_t).determinant() < 0.0 {
            let (smallest, _) = svd.singular_values.argmin();
            u.column_mut(smallest).neg_mut();
        }
        Ok(So3(u * v_t))
    }
}

/// # Exponential and logarithm
impl So3 {
    /// The matrix exponential of exponential coordinates ω̂θ (Rodrigues' formula, MR eq. 3.51):
    /// R = I + sin θ [ω̂] + (1 − cos θ)[ω̂]², with series for small θ (accurate at every angle,
    /// including θ < 1e-6 where the book's library returns I).
    ///
    /// # Example
    /// ```
    /// use screwkit::rigid::So3;
    /// use nalgebra::{Matrix3, Vector3};
    /// let r = So3::exp(&Vector3::new(0.0, 0.0, std::f64::consts::FRAC_PI_2));
    /// approx::assert_relative_eq!(*r.matrix(),
    ///     Matrix3::new(0.0, -1.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0), epsilon = 1e-15);
    /// ```
    #[must_use]
    pub fn exp(omega_theta: &Vector3<f64>) -> Self {
        let (a, b) = rodrigues_ab(omega_theta.norm());
        let w = skew(omega_theta);
        So3(Matrix3::identity() + w * a + w * w * b)
    }

    /// The matrix logarithm as exponential coordinates ω̂θ with θ ∈ [0, π] (MR §3.2.3.3).
    ///
    /// θ = atan2(‖vee(R − Rᵀ)‖/2, (tr R − 1)/2), exact at every angle. Up to θ = 2π/3 the axis
    /// comes from R − Rᵀ = 2 sin θ [ω̂]; beyond it from the symmetric part
    /// (R + Rᵀ)/2 − cos θ·I = (1 − cos θ) ω̂ω̂ᵀ (MR eq. 3.51), which stays accurate up to and at
    /// θ = π, where the book's trace test misses rotations within 1e-6 of π. At θ = π exactly
    /// both ±ω̂π are logarithms; the one returned has its largest component positive.
    ///
    /// # Example
    /// ```
    /// use screwkit::rigid::So3;
    /// use nalgebra::Vector3;
    /// let w = Vector3::new(0.3, -2.0, 1.4);
    /// approx::assert_relative_eq!(So3::exp(&w).log(), w, epsilon = 1e-14);
    /// ```
    #[must_use]
    pub fn log(&self) -> Vector3<f64> {
        let r = &self.0;
        let two_sin_axis = Vector3::new(r[(2, 1)] - r[(1, 2)], r[(0, 2)] - r[(2, 0)], r[(1, 0)] - r[(0, 1)]);
        let s = 0.5 * two_sin_axis.norm();
        let c = 0.5 * (r.trace() - 1.0);
        let theta = s.atan2(c);
        if c > LOG_SYMMETRIC_BRANCH_COS {
            // θ/(2 sin θ), with its series 1 + θ²/6 + 7θ⁴/360 below SMALL_ANGLE (where s may be 0).
            let k = if theta < SMALL_ANGLE {
                let t2 = theta * theta;
                0.5 * (1.0 + t2 / 6.0 * (1.0 + 7.0 * t2 / 60.0))
            } else {
                0.5 * theta / s
            };
            two_sin_axis * k
        } else {
            let one_minus_c = 1.0 - c;
            let sym = (r + r.transpose()) * 0.5 - Matrix3::identity() * c;
            let (k, _) = Vector3::new(sym[(0, 0)], sym[(1, 1)], sym[(2, 2)]).argmax();
            let wk = (sym[(k, k)] / one_minus_c).max(0.0).sqrt();
            let mut axis = sym.column(k) / (one_minus_c * wk);
            axis[k] = wk;
            if axis.dot(&two_sin_axis) < 0.0 {
                axis = -axis;
            }
            axis.normalize() * theta
        }
    }

    /// The rotation angle θ ∈ [0, π].
    #[must_use]
    pub fn angle(&self) -> f64 {
        let r = &self.0;
        let s = 0.5 * Vector3::new(r[(2, 1)] - r[(1, 2)], r[(0, 2)] - r[(2, 0)], r[(1, 0)] - r[(0, 1)]).norm();
        s.atan2(0.5 * (r.trace() - 1.0))
    }

    /// Unit axis and angle θ ∈ (0, π] of the rotation; `None` for the identity, which has no axis.
    #[must_use]
    pub fn axis_angle(&self) -> Option<(Vector3<f64>, f64)> {
        axis_angle(&self.log())
    }

    /// The geodesic distance to another rotation: the angle of R₁ᵀR₂, in [0, π].
    ///
    /// # Example
    /// ```
    /// use screwkit::rigid::So3;
    /// use nalgebra::Vector3;
    /// let (a, b) = (So3::exp(&Vector3::new(0.0, 0.0, 0.5)), So3::exp(&Vector3::new(0.0, 0.0, 2.0)));
    /// approx::assert_relative_eq!(a.distance(&b), 1.5, epsilon = 1e-15);
    /// ```
    #[must_use]
    pub fn distance(&self, other: &So3) -> f64 {
        (self.inverse() * *other).angle()
    }
}

/// # Access, inversion and composition
impl So3 {
    /// The matrix R.
    #[must_use]
    pub fn matrix(&self) -> &Matrix3<f64> {
        &self.0
    }

    /// The inverse R⁻¹ = Rᵀ (MR Prop. 3.2).
    #[must_use = "inverse() returns a new rotation"]
    pub fn inverse(&self) -> Self {
        So3(self.0.transpose())
    }
}

impl Mul for So3 {
    type Output = So3;
    fn mul(self, rhs: So3) -> So3 {
        So3(self.0 * rhs.0)
    }
}

impl Mul<Vector3<f64>> for So3 {
    type Output = Vector3<f64>;
    fn mul(self, rhs: Vector3<f64>) -> Vector3<f64> {
        self.0 * rhs
    }
}

/// The distance from a 3×3 matrix to SO(3) in the Frobenius norm: ‖M − R*‖_F with R* the nearest
/// rotation ([`So3::project`]).
///
/// # Errors
/// [`Error::NonFinite`] for NaN or infinite entries.
pub fn distance_to_so3(what: &'static str, m: &Matrix3<f64>) -> Result<f64> {
    Ok((m - So3::project(what, m)?.0).norm())
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;
    use std::f64::consts::PI;

    fn axis() -> Vector3<f64> {
        Vector3::new(0.2, -0.7, 0.4).normalize()
    }

    #[test]
    fn log_exp_round_trip_at_the_named_angles() {
        for &theta in &[
            0.0,
            1e-12,
            1e-8,
            1e-6,
            1e-3,
            0.1,
            1.0,
            2.0,
            2.1,
            PI - 1e-3,
            PI - 1e-6,
            PI - 1e-9,
            PI,
        ] {
            let w = axis() * theta;
            let r = So3::exp(&w);
            let back = r.log();
            assert_relative_eq!(So3::exp(&back).0, r.0, epsilon = 1e-14);
            if theta < PI - 1e-9 {
                assert_relative_eq!(back, w, epsilon = 1e-12 * theta.max(1e-300), max_relative = 1e-10);
            } else {
                // at π, ±ω̂π are both right
                assert!((back - w).norm() < 1e-8 || (back + w).norm() < 1e-8);
            }
        }
    }

    #[test]
    fn tiny_angles_are_not_rounded_to_identity() {
        let w = Vector3::new(1e-9, 0.0, 0.0);
        let r = So3::exp(&w);
        assert_eq!(r.0[(2, 1)], 1e-9);
        assert_eq!(r.log(), w);
    }

    #[test]
    fn log_at_pi_about_each_axis() {
        for k in 0..3 {
            let mut w = Vector3::zeros();
            w[k] = PI;
            let back = So3::exp(&w).log();
            assert_relative_eq!(back.norm(), PI, epsilon = 1e-15);
            assert_relative_eq!(back.abs(), w.abs(), epsilon = 1e-15);
        }
    }

    #[test]
    fn project_gives_a_rotation_that_is_nearest() {
        // M = Q1 diag(3, 2, −1) Q2 has det < 0; its nearest rotation is Q1·Q2.
        let q1 = So3::exp(&Vector3::new(0.3, 1.0, -0.2));
        let q2 = So3::exp(&Vector3::new(-1.1, 0.4, 0.9));
        let m = q1.0 * Matrix3::from_diagonal(&Vector3::new(3.0, 2.0, -1.0)) * q2.0;
        let r = So3::project("M", &m).unwrap();
        assert_relative_eq!(r.0, q1.0 * q2.0, epsilon = 1e-13);
        assert!(r.0.determinant() > 0.0);
    }

    #[test]
    fn non_rotations_are_refused_with_their_numbers() {
        let m = Matrix3::identity() * 1.1;
        match So3::from_matrix("R", &m, DEFAULT_TOLERANCE) {
            Err(Error::NotARotation {
                orthogonality_error,
                det,
                ..
            }) => {
                assert_relative_eq!(orthogonality_error, 0.21 * 3f64.sqrt(), epsilon = 1e-12);
                assert_relative_eq!(det, 1.331, epsilon = 1e-12);
            }
            other => panic!("{other:?}"),
        }
        let mut nan = Matrix3::identity();
        nan[(1, 2)] = f64::NAN;
        assert!(matches!(
            So3::from_matrix("R", &nan, 1e-6),
            Err(Error::NonFinite { .. })
        ));
    }
}
