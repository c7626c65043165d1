//! Appendix B: other representations of rotations — roll-pitch-yaw (ZYX) and ZXZ Euler angles,
//! and unit quaternions.

use super::so3::So3;
use crate::error::{ensure_finite, Error, Result};
use nalgebra::{Matrix3, Vector3, Vector4};

/// Below this value of cos(pitch) (resp. sin β for ZXZ) the angle set is at its singularity
/// (gimbal lock): the first angle is then set to zero and the last takes the whole rotation about
/// the aligned axes. It is a few rounding errors of a unit entry, so that a rotation built at the
/// singularity gets the convention, while any larger value keeps its information: the angles
/// read back reproduce R to within this threshold.
pub const GIMBAL_LOCK_THRESHOLD: f64 = 1e-15;

/// Default tolerance on |‖q‖ − 1| for a unit quaternion.
pub const QUATERNION_TOLERANCE: f64 = 1e-6;

/// sin and cos of `a`, exactly 0 and ±1 where `a` is a quarter turn k·π/2 (0 < |k| ≤ 8) to within
/// a few units in the last place: a URDF's `rpy="1.5707963267948966 0 0"` or a DH α of π/2 is
/// a quarter turn, and `cos` of the double nearest π/2 is 6.1e-17, not 0. The exact entries
/// keep such a frame's rotation a signed permutation, whose zeros the dynamics kernels skip;
/// results move by rounding only (the 6.1e-17 is itself the rounding of π/2).
fn sin_cos_exact(a: f64) -> (f64, f64) {
    let k = (a / std::f64::consts::FRAC_PI_2).round();
    if k != 0.0
        && k.abs() <= 8.0
        && (a - k * std::f64::consts::FRAC_PI_2).abs() <= 4.0 * f64::EPSILON * a.abs().max(1.0)
    {
        // k is an integer in [−8, 8]: exact in both casts.
        #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
        let quarter = (k as i64).rem_euclid(4) as usize;
        return [(0.0, 1.0), (1.0, 0.0), (0.0, -1.0), (-1.0, 0.0)][quarter];
    }
    a.sin_cos()
}

pub(crate) fn rot_x(a: f64) -> Matrix3<f64> {
    let (s, c) = sin_cos_exact(a);
    Matrix3::new(1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c)
}

fn rot_y(a: f64) -> Matrix3<f64> {
    let (s, c) = sin_cos_exact(a);
    Matrix3::new(c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c)
}

pub(crate) fn rot_z(a: f64) -> Matrix3<f64> {
    let (s, c) = sin_cos_exact(a);
    Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0)
}

/// # Appendix B: Euler angles and unit quaternions
impl So3 {
    /// The rotation of roll-pitch-yaw angles (MR App. B.2): R = Rot(ẑ, yaw)·Rot(ŷ, pitch)·Rot(x̂, roll),
    /// that is ZYX Euler angles (α, β, γ) = (yaw, pitch, roll) (MR eq. B.8), the convention of URDF.
    ///
    /// # Example
    /// ```
    /// use screwkit::rigid::So3;
    /// use nalgebra::Vector3;
    /// let r = So3::from_rpy(&Vector3::new(0.1, -0.4, 2.0));
    /// approx::assert_relative_eq!(r.to_rpy(), Vector3::new(0.1, -0.4, 2.0), epsilon = 1e-15);
    /// ```
    #[must_use]
    pub fn from_rpy(rpy: &Vector3<f64>) -> So3 {
        So3::from_matrix_unchecked(rot_z(rpy.z) * rot_y(rpy.y) * rot_x(rpy.x))
    }

    /// Roll, pitch, yaw of the rotation, with pitch ∈ [−π/2, π/2] and roll, yaw ∈ (−π, π].
    ///
    /// yaw = atan2(r₂₁, r₁₁); then, from M = Rot(ẑ, yaw)ᵀR = Rot(ŷ, pitch)·Rot(x̂, roll),
    /// pitch = atan2(−m₃₁, m₁₁) and roll = atan2(−m₂₃, m₂₂). Reading roll and pitch from M, not
    /// from R, keeps them exact near the singularity pitch = ±π/2, where the book's formula
    /// divides by cos(pitch). At the singularity itself (cos pitch < [`GIMBAL_LOCK_THRESHOLD`])
    /// yaw is set to 0 and roll takes the rotation.
    #[must_use]
    pub fn to_rpy(&self) -> Vector3<f64> {
        let r = self.matrix();
        let yaw = if r[(1, 0)].hypot(r[(0, 0)]) < GIMBAL_LOCK_THRESHOLD {
            0.0
        } else {
            r[(1, 0)].atan2(r[(0, 0)])
        };
        let m = rot_z(yaw).transpose() * r;
        Vector3::new((-m[(1, 2)]).atan2(m[(1, 1)]), (-m[(2, 0)]).atan2(m[(0, 0)]), yaw)
    }

    /// The rotation of ZXZ Euler angles (MR App. B.1 form with axes z, x, z):
    /// R = Rot(ẑ, α)·Rot(x̂, β)·Rot(ẑ, γ).
    ///
    /// # Example
    /// ```
    /// use screwkit::rigid::So3;
    /// use nalgebra::Vector3;
    /// let r = So3::from_zxz(&Vector3::new(0.3, 1.2, -2.5));
    /// approx::assert_relative_eq!(r.to_zxz(), Vector3::new(0.3, 1.2, -2.5), epsilon = 1e-14);
    /// ```
    #[must_use]
    pub fn from_zxz(angles: &Vector3<f64>) -> So3 {
        So3::from_matrix_unchecked(rot_z(angles.x) * rot_x(angles.y) * rot_z(angles.z))
    }

    /// ZXZ Euler angles (α, β, γ) of the rotation, with β ∈ [0, π] and α, γ ∈ (−π, π].
    ///
    /// α = atan2(r₁₃, −r₂₃); then, from M = Rot(ẑ, α)ᵀR = Rot(x̂, β)·Rot(ẑ, γ),
    /// β = atan2(−m₂₃, m₃₃) and γ = atan2(−m₁₂, m₁₁). At the singularity β ∈ {0, π}
    /// (sin β < [`GIMBAL_LOCK_THRESHOLD`]) α is set to 0 and γ takes the rotation.
    #[must_use]
    pub fn to_zxz(&self) -> Vector3<f64> {
        let r = self.matrix();
        let alpha = if r[(0, 2)].hypot(r[(1, 2)]) < GIMBAL_LOCK_THRESHOLD {
            0.0
        } else {
            r[(0, 2)].atan2(-r[(1, 2)])
        };
        let m = rot_z(alpha).transpose() * r;
        Vector3::new(alpha, (-m[(1, 2)]).atan2(m[(2, 2)]), (-m[(0, 1)]).atan2(m[(0, 0)]))
    }

    /// The rotation of a unit quaternion q = (q₀, q₁, q₂, q₃), scalar first (MR eq. B.10),
    /// q = (cos θ/2, ω̂ sin θ/2). The quaternion is normalised before use.
    ///
    /// # Errors
    /// [`Error::NonFinite`], or [`Error::NotAUnitQuaternion`] when |‖q‖ − 1| > `tol`.
    ///
    /// # Example
    /// ```
    /// use screwkit::rigid::So3;
    /// use nalgebra::{Vector3, Vector4};
    /// let h = std::f64::consts::FRAC_PI_4;
    /// let r = So3::from_quaternion("q", &Vector4::new(h.cos(), 0.0, 0.0, h.sin()), 1e-9).unwrap();
    /// approx::assert_relative_eq!(r.log(), Vector3::new(0.0, 0.0, 2.0 * h), epsilon = 1e-15);
    /// ```
    pub fn from_quaternion(what: &'static str, q: &Vector4<f64>, tol: f64) -> Result<So3> {
        ensure_finite(what, q.as_slice())?;
        let norm = q.norm();
        if (norm - 1.0).abs() > tol {
            return Err(Error::NotAUnitQuaternion {
                what,
                norm,
                tolerance: tol,
            });
        }
        let (w, x, y, z) = (q[0] / norm, q[1] / norm, q[2] / norm, q[3] / norm);
        Ok(So3::from_matrix_unchecked(Matrix3::new(
            w * w + x * x - y * y - z * z,
            2.0 * (x * y - w * z),
            2.0 * (x * z + w * y),
            2.0 * (x * y + w * z),
            w * w - x * x + y * y - z * z,
            2.0 * (y * z - w * x),
            2.0 * (x * z - w * y),
            2.0 * (y * z + w * x),
            w * w - x * x - y * y + z * z,
        )))
    }

    /// The unit quaternion (q₀, q₁, q₂, q₃) of the rotation, scalar first, with q₀ ≥ 0 (MR eq. B.11).
    ///
    /// Computed by the largest of the four candidates q₀², q₁², q₂², q₃² (each read from the
    /// diagonal), so no division by a small number occurs at any angle, including θ = π where
    /// the book's q₀-first formula divides by zero.
    #[must_use]
    pub fn to_quaternion(&self) -> Vector4<f64> {
        let r = self.matrix();
        let (r11, r22, r33) = (r[(0, 0)], r[(1, 1)], r[(2, 2)]);
        let cand = [
            1.0 + r11 + r22 + r33,
            1.0 + r11 - r22 - r33,
            1.0 - r11 + r22 - r33,
            1.0 - r11 - r22 + r33,
        ];
        let k = (0..4).fold(0, |best, i| if cand[i] > cand[best] { i } else { best });
        let s = 0.5 * cand[k].max(0.0).sqrt(); // = |q_k|
        let f = 0.25 / s;
        let q = match k {
            0 => Vector4::new(
                s,
                (r[(2, 1)] - r[(1, 2)]) * f,
                (r[(0, 2)] - r[(2, 0)]) * f,
                (r[(1, 0)] - r[(0, 1)]) * f,
            ),
            1 => Vector4::new(
                (r[(2, 1)] - r[(1, 2)]) * f,
                s,
                (r[(0, 1)] + r[(1, 0)]) * f,
                (r[(0, 2)] + r[(2, 0)]) * f,
            ),
            2 => Vector4::new(
                (r[(0, 2)] - r[(2, 0)]) * f,
                (r[(0, 1)] + r[(1, 0)]) * f,
                s,
                (r[(1, 2)] + r[(2, 1)]) * f,
            ),
            _ => Vector4::new(
                (r[(1, 0)] - r[(0, 1)]) * f,
                (r[(0, 2)] + r[(2, 0)]) * f,
                (r[(1, 2)] + r[(2, 1)]) * f,
                s,
            ),
        };
        let q = q.normalize();
        if q[0] < 0.0 {
            -q
        } else {
            q
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;
    use std::f64::consts::{FRAC_PI_2, PI};

    #[test]
    fn rpy_is_fixed_axes_x_then_y_then_z() {
        // Rolling 90° about x then yawing 90° about the fixed z maps ŷ to ẑ and x̂ to ŷ.
        let r = So3::from_rpy(&Vector3::new(FRAC_PI_2, 0.0, FRAC_PI_2));
        assert_relative_eq!(*r.matrix() * Vector3::x(), Vector3::y(), epsilon = 1e-15);
        assert_relative_eq!(*r.matrix() * Vector3::y(), Vector3::z(), epsilon = 1e-15);
    }

    /// Quarter turns give exact zeros and ones (the doubles nearest kπ/2, and within a few units
    /// in the last place of them); other angles, even 1e-12 off a quarter turn, are `sin_cos`'s.
    #[test]
    #[allow(clippy::approx_constant)] // the UR5 URDF's 11-digit quarter turn, on purpose
    fn quarter_turns_are_exact() {
        let ur5_quarter = 1.570_796_326_79;
        let r = So3::from_rpy(&Vector3::new(FRAC_PI_2, 0.0, 0.0));
        assert_eq!(*r.matrix(), Matrix3::new(1.0, 0.0, 0.0, 0.0, 0.0, -1.0, 0.0, 1.0, 0.0));
        let r = So3::from_rpy(&Vector3::new(-FRAC_PI_2, PI, 3.0 * FRAC_PI_2 + 4.0 * f64::EPSILON));
        assert!(
            r.matrix().iter().all(|x| [0.0, 1.0, -1.0].contains(x)),
            "{}",
            r.matrix()
        );
        assert_eq!(sin_cos_exact(-2.0 * PI), (0.0, 1.0));
        assert_eq!(sin_cos_exact(4.0 * PI), (0.0, 1.0));
        for a in [
            FRAC_PI_2 - 1e-12,
            ur5_quarter,
            0.3,
            -2.0,
            100.0 * FRAC_PI_2,
            1e-300,
            0.0,
        ] {
            assert_eq!(sin_cos_exact(a), a.sin_cos(), "{a}");
        }
        assert_ne!(sin_cos_exact(ur5_quarter).1, 0.0);
    }

    #[test]
    fn rpy_round_trips_at_and_near_gimbal_lock() {
        for &pitch in &[
            FRAC_PI_2,
            -FRAC_PI_2,
            FRAC_PI_2 - 1e-9,
            FRAC_PI_2 - 1e-6,
            -FRAC_PI_2 + 1e-7,
        ] {
            let r = So3::from_rpy(&Vector3::new(0.7, pitch, -1.3));
            let back = So3::from_rpy(&r.to_rpy());
            assert_relative_eq!(*back.matrix(), *r.matrix(), epsilon = 1e-14);
        }
        let locked = So3::from_rpy(&Vector3::new(0.7, FRAC_PI_2, -1.3)).to_rpy();
        assert_eq!(locked.z, 0.0);
    }

    #[test]
    fn zxz_round_trips_at_its_singularities() {
        for &beta in &[0.0, PI, 1e-9, PI - 1e-8, 0.5] {
            let r = So3::from_zxz(&Vector3::new(-0.4, beta, 2.9));
            let back = So3::from_zxz(&r.to_zxz());
            assert_relative_eq!(*back.matrix(), *r.matrix(), epsilon = 1e-14);
        }
    }

    #[test]
    fn quaternion_agrees_with_the_exponential_and_round_trips() {
        let axis = Vector3::new(1.0, -2.0, 0.5).normalize();
        for &theta in &[0.0, 1e-9, 0.3, 2.0, PI - 1e-7, PI] {
            let r = So3::exp(&(axis * theta));
            let q = r.to_quaternion();
            let h = 0.5 * theta;
            let expected = Vector4::new(h.cos(), axis.x * h.sin(), axis.y * h.sin(), axis.z * h.sin());
            // at θ = π, q₀ = 0 and ±q are the same rotation
            let err = if theta == PI {
                (q - expected).norm().min((q + expected).norm())
            } else {
                (q - expected).norm()
            };
            assert!(err < 1e-12, "θ = {theta}: {q} vs {expected}");
            let back = So3::from_quaternion("q", &q, QUATERNION_TOLERANCE).unwrap();
            assert_relative_eq!(*back.matrix(), *r.matrix(), epsilon = 1e-14);
        }
        assert!(So3::from_quaternion("q", &Vector4::new(1.0, 1.0, 0.0, 0.0), 1e-6).is_err());
    }
}
