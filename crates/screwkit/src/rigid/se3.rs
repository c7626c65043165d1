//! Rigid-body motions: the group SE(3) and its Lie algebra se(3) (MR §3.3).

use super::coefficients::{exp6_c, log6_d, rodrigues_ab};
use super::so3::{skew, So3};
use super::twist::{Twist, Wrench};
use crate::error::{ensure_finite, Error, Result};
use nalgebra::{Matrix3, Matrix4, Matrix6, Vector3, Vector4};
use std::ops::Mul;

/// How close ‖ω‖² must be to 1 for [`Se3::exp_screw`] to take its unit-axis form.
const UNIT_SCREW_TOLERANCE: f64 = 1e-12;

/// A homogeneous transformation T = (R, p) ∈ SE(3) (MR eq. 3.62).
///
/// Named with the book's frames: `t_sb` is the configuration of frame {b} in frame {s}, and
/// `t_sb * t_bc` is `t_sc`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Se3 {
    rotation: So3,
    translation: Vector3<f64>,
}

/// # Construction and validation
impl Se3 {
    /// The identity motion.
    #[must_use]
    pub fn identity() -> Self {
        Se3 {
            rotation: So3::identity(),
            translation: Vector3::zeros(),
        }
    }

    /// T from a rotation and a position (the book's `RpToTrans`).
    #[must_use]
    pub fn from_parts(rotation: So3, translation: Vector3<f64>) -> Self {
        Se3 { rotation, translation }
    }

    /// Validates a 4×4 matrix: its rotation block as in [`So3::from_matrix`] and its last row
    /// (0, 0, 0, 1) to `tol` in each entry.
    ///
    /// # Errors
    /// [`Error::NonFinite`], [`Error::NotARotation`] or [`Error::NotATransform`].
    ///
    /// # Example
    /// ```
    /// use screwkit::rigid::Se3;
    /// use nalgebra::Matrix4;
    /// let mut m = Matrix4::identity();
    /// assert!(Se3::from_matrix("T", &m, 1e-9).is_ok());
    /// m[(3, 2)] = 0.1;
    /// assert!(Se3::from_matrix("T", &m, 1e-9).is_err());
    /// ```
    pub fn from_matrix(what: &'static str, m: &Matrix4<f64>, tol: f64) -> Result<Self> {
        ensure_finite(what, m.as_slice())?;
        let row: Vector4<f64> = m.fixed_view::<1, 4>(3, 0).transpose();
        if (row - Vector4::w()).amax() > tol {
            return Err(Error::NotATransform {
                what,
                last_row: row.into(),
                tolerance: tol,
            });
        }
        let rotation = So3::from_matrix(what, &m.fixed_view::<3, 3>(0, 0).into(), tol)?;
        Ok(Se3 {
            rotation,
            translation: m.fixed_view::<3, 1>(0, 3).into(),
        })
    }

    /// Wraps a 4×4 matrix without checking it. The caller promises it is in SE(3).
    #[must_use]
    pub fn from_matrix_unchecked(m: &Matrix4<f64>) -> Self {
        Se3 {
            rotation: So3::from_matrix_unchecked(m.fixed_view::<3, 3>(0, 0).into()),
            translation: m.fixed_view::<3, 1>(0, 3).into(),
        }
    }

    /// The nearest transformation: the rotation block projected as in [`So3::project`], the
    /// translation kept and the last row set to (0, 0, 0, 1) (as the book's `ProjectToSE3`).
    ///
    /// # Errors
    /// [`Error::NonFinite`] for NaN or infinite entries.
    pub fn project(what: &'static str, m: &Matrix4<f64>) -> Result<Self> {
        ensure_finite(what, m.as_slice())?;
        let rotation = So3::project(what, &m.fixed_view::<3, 3>(0, 0).into())?;
        Ok(Se3 {
            rotation,
            translation: m.fixed_view::<3, 1>(0, 3).into(),
        })
    }
}

/// # Exponential and logarithm
impl Se3 {
    /// The matrix exponential of exponential coordinates Sθ = (ω, v) (MR Prop. 3.25, eq. 3.88):
    /// R = exp(\[ω\]), p = (I + (1 − cos θ)/θ²·\[ω\] + (θ − sin θ)/θ³·\[ω\]²) v with θ = ‖ω‖, by
    /// series below the thresholds of the coefficients (so no 1e-6 cut-off as in the book's
    /// library).
    ///
    /// # Example
    /// ```
    /// use screwkit::rigid::{Se3, Twist};
    /// use nalgebra::{Matrix4, Vector3};
    /// // The book library's MatrixExp6 example.
    /// let t = Se3::exp(&Twist::new(Vector3::new(1.57079632, 0.0, 0.0),
    ///                               Vector3::new(0.0, 2.35619449, 2.35619449)));
    /// approx::assert_relative_eq!(t.to_matrix(), Matrix4::new(
    ///     1.0, 0.0, 0.0, 0.0,  0.0, 0.0, -1.0, 0.0,  0.0, 1.0, 0.0, 3.0,  0.0, 0.0, 0.0, 1.0),
    ///     epsilon = 1e-7); // the example's inputs carry eight decimals
    /// ```
    #[must_use]
    pub fn exp(s_theta: &Twist) -> Self {
        let theta = s_theta.w.norm();
        let (a, b) = rodrigues_ab(theta);
        let c = exp6_c(theta);
        let w = skew(&s_theta.w);
        let w2 = w * w;
        let rotation = So3::from_matrix_unchecked(Matrix3::identity() + w * a + w2 * b);
        let translation = s_theta.v + w * (s_theta.v * b) + w2 * (s_theta.v * c);
        Se3 { rotation, translation }
    }

    /// exp(\[S\]θ) for a joint: a screw axis S scaled by a joint value θ (MR eq. 3.88), the form
    /// forward kinematics and Jacobians use. When ‖ω‖ = 1 (to 1e-12; every revolute joint of a
    /// normalised robot) it takes one `sin_cos`: R = I + sin θ \[ω\] + (1 − cos θ)\[ω\]²,
    /// p = (Iθ + (1 − cos θ)\[ω\] + (θ − sin θ)\[ω\]²) v, whose entries are exact to rounding in
    /// absolute terms at every θ. A pure translation (ω = 0) is (I, vθ). Anything else goes
    /// through [`Se3::exp`] of Sθ.
    ///
    /// # Example
    /// ```
    /// use screwkit::rigid::{Se3, Twist};
    /// use nalgebra::Vector3;
    /// let s = Twist::new(Vector3::new(0.0, 0.6, 0.8), Vector3::new(1.0, -0.4, 0.3));
    /// approx::assert_relative_eq!(Se3::exp_screw(&s, 1.3).to_matrix(), Se3::exp(&(s * 1.3)).to_matrix(),
    ///                             epsilon = 1e-15);
    /// ```
    #[must_use]
    pub fn exp_screw(s: &Twist, theta: f64) -> Self {
        let w2 = s.w.norm_squared();
        if (w2 - 1.0).abs() < UNIT_SCREW_TOLERANCE {
            let (sn, cs) = theta.sin_cos();
            let (w, k) = (&s.w, 1.0 - cs);
            // For a unit ω, [ω]² = ωωᵀ − I, so R = cos θ·I + sin θ·[ω] + (1 − cos θ)·ωωᵀ, written
            // entry by entry; [ω]v = ω × v and [ω]²v = ω × (ω × v).
            let (kx, ky, kz) = (k * w.x, k * w.y, k * w.z);
            let (sx, sy, sz) = (sn * w.x, sn * w.y, sn * w.z);
            let rotation = So3::from_matrix_unchecked(Matrix3::new(
                cs + kx * w.x,
                kx * w.y - sz,
                kx * w.z + sy,
                kx * w.y + sz,
                cs + ky * w.y,
                ky * w.z - sx,
                kx * w.z - sy,
                ky * w.z + sx,
                cs + kz * w.z,
            ));
            let wv = w.cross(&s.v);
            let translation = s.v * theta + wv * k + w.cross(&wv) * (theta - sn);
            Se3 { rotation, translation }
        } else if w2 == 0.0 {
            Se3 {
                rotation: So3::identity(),
                translation: s.v * theta,
            }
        } else {
            Se3::exp(&(*s * theta))
        }
    }

    /// The matrix logarithm as exponential coordinates Sθ = (ω, v) with ‖ω‖ = θ ∈ [0, π]
    /// (MR §3.3.3.2): ω from [`So3::log`], v = (I − ½\[ω\] + (1 − (θ/2)cot(θ/2))/θ²·\[ω\]²) p.
    ///
    /// # Example
    /// ```
    /// use screwkit::rigid::{Se3, Twist};
    /// use nalgebra::Vector3;
    /// let s = Twist::new(Vector3::new(0.4, -1.0, 2.2), Vector3::new(1.0, 2.0, -3.0));
    /// approx::assert_relative_eq!(Se3::exp(&s).log().to_vector(), s.to_vector(), epsilon = 1e-13);
    /// ```
    #[must_use]
    pub fn log(&self) -> Twist {
        let w = self.rotation.log();
        let d = log6_d(w.norm());
        let wm = skew(&w);
        let v = self.translation - wm * self.translation * 0.5 + wm * (wm * self.translation) * d;
        Twist { w, v }
    }
}

/// # Access, inversion, composition and adjoints
impl Se3 {
    /// The rotation R.
    #[must_use]
    pub fn rotation(&self) -> &So3 {
        &self.rotation
    }

    /// The position p.
    #[must_use]
    pub fn translation(&self) -> &Vector3<f64> {
        &self.translation
    }

    /// The 4×4 matrix [[R, p], [0, 1]].
    #[must_use]
    pub fn to_matrix(&self) -> Matrix4<f64> {
        let mut m = Matrix4::identity();
        m.fixed_view_mut::<3, 3>(0, 0).copy_from(self.rotation.matrix());
        m.fixed_view_mut::<3, 1>(0, 3).copy_from(&self.translation);
        m
    }

    /// T⁻¹ = (Rᵀ, −Rᵀp) (MR eq. 3.64), without a general matrix inverse.
    #[must_use = "inverse() returns a new transformation"]
    pub fn inverse(&self) -> Self {
        let r_t = self.rotation.inverse();
        Se3 {
            rotation: r_t,
            translation: -(r_t * self.translation),
        }
    }

    /// The 6×6 adjoint \[Ad_T\] = [[R, 0], [\[p\]R, R]] (MR Def. 3.20).
    ///
    /// # Example
    /// ```
    /// use screwkit::rigid::{Se3, So3, Twist};
    /// use nalgebra::Vector3;
    /// let t = Se3::from_parts(So3::exp(&Vector3::new(0.1, 0.2, 0.3)), Vector3::new(1.0, 2.0, 3.0));
    /// let v = Twist::new(Vector3::new(1.0, 0.0, 0.0), Vector3::new(0.0, 1.0, 0.0));
    /// approx::assert_relative_eq!(t.adjoint() * v.to_vector(), t.transform_twist(&v).to_vector(),
    ///                             epsilon = 1e-15);
    /// ```
    #[must_use]
    pub fn adjoint(&self) -> Matrix6<f64> {
        let r = self.rotation.matrix();
        let mut m = Matrix6::zeros();
        m.fixed_view_mut::<3, 3>(0, 0).copy_from(r);
        m.fixed_view_mut::<3, 3>(3, 3).copy_from(r);
        m.fixed_view_mut::<3, 3>(3, 0).copy_from(&(skew(&self.translation) * r));
        m
    }

    /// A twist changed of frame: with `self` = T_ab, V_a = \[Ad_T_ab\] V_b (MR eq. 3.83), computed
    /// as ω_a = Rω_b, v_a = p × Rω_b + Rv_b without building the 6×6 matrix.
    #[must_use]
    pub fn transform_twist(&self, v_b: &Twist) -> Twist {
        let w = *self.rotation.matrix() * v_b.w;
        Twist {
            w,
            v: self.translation.cross(&w) + self.rotation.matrix() * v_b.v,
        }
    }

    /// A wrench changed of frame: with `self` = T_ab, F_a = \[Ad_T_ba\]ᵀ F_b (MR eq. 3.95), computed
    /// as f_a = Rf_b, m_a = Rm_b + p × Rf_b. This keeps the power invariant: F_aᵀV_a = F_bᵀV_b.
    #[must_use]
    pub fn transform_wrench(&self, f_b: &Wrench) -> Wrench {
        let f = *self.rotation.matrix() * f_b.f;
        Wrench {
            m: self.rotation.matrix() * f_b.m + self.translation.cross(&f),
            f,
        }
    }

    /// T applied to a point: Rx + p.
    #[must_use]
    pub fn transform_point(&self, x: &Vector3<f64>) -> Vector3<f64> {
        self.rotation.matrix() * x + self.translation
    }
}

impl Mul for Se3 {
    type Output = Se3;
    fn mul(self, rhs: Se3) -> Se3 {
        Se3 {
            rotation: self.rotation * rhs.rotation,
            translation: self.rotation * rhs.translation + self.translation,
        }
    }
}

/// The distance from a 4×4 matrix to SE(3) in the Frobenius norm: ‖M − T*‖_F with T* the
/// nearest transformation ([`Se3::project`]).
///
/// # Errors
/// [`Error::NonFinite`] for NaN or infinite entries.
pub fn distance_to_se3(what: &'static str, m: &Matrix4<f64>) -> Result<f64> {
    Ok((m - Se3::project(what, m)?.to_matrix()).norm())
}

/// How far a 4×4 matrix is from SE(3) in the measure of the book's `DistanceToSE3`:
/// ‖[[RᵀR, 0], [last row]] − I‖_F, with det R returned beside it (the book reports a large
/// number when det R ≤ 0).
#[must_use]
pub fn se3_orthogonality_error(m: &Matrix4<f64>) -> (f64, f64) {
    let r: Matrix3<f64> = m.fixed_view::<3, 3>(0, 0).into();
    let row: Vector4<f64> = m.fixed_view::<1, 4>(3, 0).transpose();
    let e = super::so3::orthogonality_error(&r);
    ((e * e + (row - Vector4::w()).norm_squared()).sqrt(), r.determinant())
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;
    use std::f64::consts::PI;

    #[test]
    fn exp_log_round_trip_at_the_named_angles() {
        let axis = Vector3::new(-0.3, 0.8, 0.5).normalize();
        let v = Vector3::new(0.7, -1.2, 2.0);
        for &theta in &[0.0, 1e-12, 1e-8, 1e-6, 0.05, 0.1, 1.0, PI - 1e-6, PI - 1e-9] {
            let s = Twist::new(axis * theta, v);
            let t = Se3::exp(&s);
            assert_relative_eq!(t.log().to_vector(), s.to_vector(), epsilon = 1e-9);
            assert_relative_eq!(Se3::exp(&t.log()).to_matrix(), t.to_matrix(), epsilon = 1e-13);
        }
    }

    #[test]
    fn exp_of_a_pure_translation_is_a_translation() {
        let t = Se3::exp(&Twist::new(Vector3::zeros(), Vector3::new(1.0, 2.0, 3.0)));
        assert_eq!(t.to_matrix(), Matrix4::new_translation(&Vector3::new(1.0, 2.0, 3.0)));
    }

    #[test]
    fn adjoint_of_the_inverse_is_the_inverse_adjoint() {
        let t = Se3::exp(&Twist::new(Vector3::new(0.3, 0.1, -2.0), Vector3::new(1.0, 0.0, 4.0)));
        assert_relative_eq!(
            t.inverse().adjoint() * t.adjoint(),
            Matrix6::identity(),
            epsilon = 1e-14
        );
    }

    #[test]
    fn wrench_transform_preserves_power() {
        let t_ab = Se3::exp(&Twist::new(Vector3::new(0.3, 0.1, -2.0), Vector3::new(1.0, 0.0, 4.0)));
        let v_b = Twist::new(Vector3::new(1.0, -2.0, 0.5), Vector3::new(0.3, 0.2, 0.1));
        let f_b = Wrench::new(Vector3::new(0.1, 0.4, -1.0), Vector3::new(2.0, 0.0, 1.0));
        let (v_a, f_a) = (t_ab.transform_twist(&v_b), t_ab.transform_wrench(&f_b));
        assert_relative_eq!(f_a.power(&v_a), f_b.power(&v_b), epsilon = 1e-13);
        // and it is [Ad_T_ba]ᵀ F_b
        assert_relative_eq!(
            t_ab.inverse().adjoint().transpose() * f_b.to_vector(),
            f_a.to_vector(),
            epsilon = 1e-13
        );
    }
}
