//! Twists, screw axes and wrenches (MR §3.3.2, §3.3.3, §3.4), ordered (ω, v) and (m, f).

use super::so3::skew;
use crate::error::{Error, Result};
use nalgebra::{Matrix4, Matrix6, Vector3, Vector6};

/// A twist V = (ω, v): angular velocity first, then linear velocity (MR eq. 3.70).
///
/// Also the type of exponential coordinates Sθ of a rigid-body motion.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Twist {
    /// Angular part ω.
    pub w: Vector3<f64>,
    /// Linear part v.
    pub v: Vector3<f64>,
}

/// A wrench F = (m, f): moment first, then force (MR eq. 3.92).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Wrench {
    /// Moment m.
    pub m: Vector3<f64>,
    /// Force f.
    pub f: Vector3<f64>,
}

/// # Construction and conversion
impl Twist {
    /// A twist from its angular and linear parts.
    #[must_use]
    pub fn new(w: Vector3<f64>, v: Vector3<f64>) -> Self {
        Twist { w, v }
    }

    /// A twist from a 6-vector (ω, v).
    #[must_use]
    pub fn from_vector(x: &Vector6<f64>) -> Self {
        Twist {
            w: x.fixed_rows::<3>(0).into(),
            v: x.fixed_rows::<3>(3).into(),
        }
    }

    /// The 6-vector (ω, v).
    #[must_use]
    pub fn to_vector(&self) -> Vector6<f64> {
        Vector6::new(self.w.x, self.w.y, self.w.z, self.v.x, self.v.y, self.v.z)
    }

    /// The 4×4 matrix \[V\] ∈ se(3) = [[ \[ω\], v ], [0, 0]] (MR eq. 3.71; the book's `VecTose3`).
    #[must_use]
    pub fn hat(&self) -> Matrix4<f64> {
        let mut m = Matrix4::zeros();
        m.fixed_view_mut::<3, 3>(0, 0).copy_from(&skew(&self.w));
        m.fixed_view_mut::<3, 1>(0, 3).copy_from(&self.v);
        m
    }

    /// The twist of a 4×4 matrix in se(3) (the book's `se3ToVec`), after checking that its rotation
    /// block is skew-symmetric to `tol` and its last row is zero to `tol`.
    ///
    /// # Errors
    /// [`Error::NotSkewSymmetric`], or [`Error::InvalidArgument`] for a nonzero last row.
    pub fn from_hat(what: &'static str, m: &Matrix4<f64>, tol: f64) -> Result<Self> {
        let w = super::so3::unskew_checked(what, &m.fixed_view::<3, 3>(0, 0).into(), tol)?;
        let last_row = m.fixed_view::<1, 4>(3, 0).norm();
        if last_row > tol {
            return Err(Error::InvalidArgument {
                what,
                reason: format!("the last row of an se(3) matrix must be zero (its norm is {last_row:.3e})"),
            });
        }
        Ok(Twist {
            w,
            v: m.fixed_view::<3, 1>(0, 3).into(),
        })
    }
}

/// # Lie bracket and screw form
impl Twist {
    /// The 6×6 matrix \[ad_V\] = [[ \[ω\], 0 ], [ \[v\], \[ω\] ]] (MR eq. 8.38), so that
    /// \[ad_V₁\] V₂ is the Lie bracket of V₁ and V₂.
    ///
    /// # Example
    /// ```
    /// use screwkit::rigid::Twist;
    /// use nalgebra::Vector3;
    /// let a = Twist::new(Vector3::new(1.0, 0.0, 0.0), Vector3::new(0.0, 1.0, 0.0));
    /// let b = Twist::new(Vector3::new(0.0, 1.0, 0.0), Vector3::new(0.0, 0.0, 1.0));
    /// // [ad_a] b = ([ω_a] ω_b, [v_a] ω_b + [ω_a] v_b)
    /// assert_eq!(a.ad() * b.to_vector(), a.bracket(&b).to_vector());
    /// ```
    #[must_use]
    pub fn ad(&self) -> Matrix6<f64> {
        let w = skew(&self.w);
        let mut m = Matrix6::zeros();
        m.fixed_view_mut::<3, 3>(0, 0).copy_from(&w);
        m.fixed_view_mut::<3, 3>(3, 3).copy_from(&w);
        m.fixed_view_mut::<3, 3>(3, 0).copy_from(&skew(&self.v));
        m
    }

    /// The Lie bracket \[ad_self\] other, without building the 6×6 matrix.
    #[must_use]
    pub fn bracket(&self, other: &Twist) -> Twist {
        Twist {
            w: self.w.cross(&other.w),
            v: self.v.cross(&other.w) + self.w.cross(&other.v),
        }
    }

    /// Splits exponential coordinates Sθ into a screw axis S and a distance θ ≥ 0 (MR §3.3.3.2,
    /// the book's `AxisAng6`): θ = ‖ω‖ when ω ≠ 0, else θ = ‖v‖. The zero twist has no axis:
    /// `None`.
    #[must_use]
    pub fn axis_angle(&self) -> Option<(ScrewAxis, f64)> {
        let wn = self.w.norm();
        let theta = if wn > 0.0 { wn } else { self.v.norm() };
        (theta > 0.0).then(|| {
            (
                ScrewAxis(Twist {
                    w: self.w / theta,
                    v: self.v / theta,
                }),
                theta,
            )
        })
    }
}

impl std::ops::Mul<f64> for Twist {
    type Output = Twist;
    fn mul(self, k: f64) -> Twist {
        Twist {
            w: self.w * k,
            v: self.v * k,
        }
    }
}

impl std::ops::Add for Twist {
    type Output = Twist;
    fn add(self, o: Twist) -> Twist {
        Twist {
            w: self.w + o.w,
            v: self.v + o.v,
        }
    }
}

/// # Construction and conversion
impl Wrench {
    /// A wrench from its moment and force.
    #[must_use]
    pub fn new(m: Vector3<f64>, f: Vector3<f64>) -> Self {
        Wrench { m, f }
    }

    /// A wrench from a 6-vector (m, f).
    #[must_use]
    pub fn from_vector(x: &Vector6<f64>) -> Self {
        Wrench {
            m: x.fixed_rows::<3>(0).into(),
            f: x.fixed_rows::<3>(3).into(),
        }
    }

    /// The 6-vector (m, f).
    #[must_use]
    pub fn to_vector(&self) -> Vector6<f64> {
        Vector6::new(self.m.x, self.m.y, self.m.z, self.f.x, self.f.y, self.f.z)
    }

    /// The power Fᵀ V of this wrench on a twist in the same frame (MR eq. 3.94).
    #[must_use]
    pub fn power(&self, v: &Twist) -> f64 {
        self.m.dot(&v.w) + self.f.dot(&v.v)
    }
}

/// A normalised screw axis S = (ω, v): either ‖ω‖ = 1, or ω = 0 and ‖v‖ = 1 (MR §3.3.2.2).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ScrewAxis(Twist);

impl ScrewAxis {
    /// The screw axis through point `q` along direction `s` with pitch `h` (MR eq. 3.72 and the
    /// book's `ScrewToAxis`): S = (ŝ, −ŝ × q + hŝ). `s` is normalised here.
    ///
    /// # Errors
    /// [`Error::ZeroVector`] when `s` is zero.
    ///
    /// # Example
    /// ```
    /// use screwkit::rigid::ScrewAxis;
    /// use nalgebra::{Vector3, Vector6};
    /// let s = ScrewAxis::from_point_direction_pitch(
    ///     &Vector3::new(3.0, 0.0, 0.0), &Vector3::z(), 2.0).unwrap();
    /// assert_eq!(s.twist().to_vector(), Vector6::new(0.0, 0.0, 1.0, 0.0, -3.0, 2.0));
    /// ```
    pub fn from_point_direction_pitch(q: &Vector3<f64>, s: &Vector3<f64>, h: f64) -> Result<Self> {
        let n = s.norm();
        if n == 0.0 {
            return Err(Error::ZeroVector { what: "s", norm: n });
        }
        let s_hat = s / n;
        Ok(ScrewAxis(Twist {
            w: s_hat,
            v: q.cross(&s_hat) + s_hat * h,
        }))
    }

    /// The screw axis of a pure translation along `v` (infinite pitch): S = (0, v̂).
    ///
    /// # Errors
    /// [`Error::ZeroVector`] when `v` is zero.
    pub fn pure_translation(v: &Vector3<f64>) -> Result<Self> {
        let n = v.norm();
        if n == 0.0 {
            return Err(Error::ZeroVector { what: "v", norm: n });
        }
        Ok(ScrewAxis(Twist {
            w: Vector3::zeros(),
            v: v / n,
        }))
    }

    /// Wraps a twist as a screw axis without checking its normalisation.
    #[must_use]
    pub fn from_twist_unchecked(t: Twist) -> Self {
        ScrewAxis(t)
    }

    /// The axis as a twist (the twist of unit speed along it).
    #[must_use]
    pub fn twist(&self) -> Twist {
        self.0
    }

    /// The pitch h = ωᵀv (for ‖ω‖ = 1), infinite for a pure translation.
    #[must_use]
    pub fn pitch(&self) -> f64 {
        if self.0.w == Vector3::zeros() {
            f64::INFINITY
        } else {
            self.0.w.dot(&self.0.v)
        }
    }
}
