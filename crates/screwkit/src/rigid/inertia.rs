//! The spatial inertia of a rigid body (MR §8.2): the one type the URDF importer, the robot model,
//! the compiled kernels and Chapter 8 share, its one validator, and the inertia tolerances.
//!
//! It sits in [`rigid`](super), the lowest layer, beside [`Se3`] and the [`Wrench`](super::Wrench)
//! it maps twists to (Pinocchio keeps its `Inertia` in `spatial/` for the same reason): the kernels
//! and [`model`](crate::model) must build from it, and both sit below
//! [`dynamics`](crate::dynamics), which re-exports it as [`crate::dynamics::inertia::SpatialInertia`].
//!
//! # The rigid-body form
//! With m the mass, c the centre of mass in a frame {b} and I_c the rotational inertia about the
//! centre of mass in the axes of {b}, the spatial inertia in {b} is
//!
//! G_b = [[I_c + m\[c\]ᵀ\[c\], m\[c\]], [m\[c\]ᵀ, m·1]]
//!
//! (MR eq. 8.32 at the centre of mass, moved by eq. 8.42; the upper-left block is Steiner's theorem,
//! eq. 8.49). Every 6×6 matrix of this form with m ≥ 0 and I_c physically valid is the spatial
//! inertia of some body, and sums and frame changes keep the form.
//!
//! # Tolerances
//! Two numbers, both relative to a scale s (the largest |entry| of the matrix judged; for a
//! spatial inertia, of its upper-left block): [`INERTIA_TOLERANCE`] (the input's own rounding) and
//! [`INERTIA_ROUNDING_TOLERANCE`] (the rounding of arithmetic).

use crate::error::{ensure_finite, Error, Result};
use crate::rigid::{skew, unskew, Se3};
use nalgebra::{Matrix3, Matrix6, Vector3};
use std::fmt;

/// How far a matrix may miss the rigid-body form and a physical inertia and still be taken as
/// one, relative to the largest entry s of what is checked (the input's own rounding).
///
/// It bounds: the asymmetry |G_ij − G_ji| and the symmetric part of the upper-right block (≤ tol·s),
/// the deviation of the lower-right block from m·1 (≤ tol·m), and by how much the principal
/// moments λ1 ≤ λ2 ≤ λ3 of I_c may fail λ1 ≥ 0 and λ1 + λ2 ≥ λ3 (≤ tol·s). It is the default of
/// [`SpatialInertia::from_matrix`], [`check_rotational_inertia`](crate::dynamics::inertia::check_rotational_inertia)
/// and [`check_spatial_inertia`](crate::dynamics::inertia::check_spatial_inertia); in
/// [`Robot::new`](crate::model::Robot::new) and the URDF importer, a negative λ1 within it loads with a
/// warning and one beyond it on a moving link is refused.
///
/// A thin disc or plate sits exactly on the triangle inequality λ1 + λ2 = λ3, and inertias typed
/// with six significant digits (as URDF files from CAD tools usually are) miss it by up to ~1e-6
/// relative; rounding of a few products and an eigenvalue solver stay below ~1e-15.
pub const INERTIA_TOLERANCE: f64 = 1e-6;

/// How far below zero λ1 of a rotational inertia may be and count as zero without a word, as
/// rounding of arithmetic: λ1 ≥ −tol·(s + 1 kg·m²), with s its largest |entry|.
///
/// The 1 kg·m² floor (an absolute allowance of 1e-12 kg·m²) keeps matrices of noise (entries such
/// as 1e-35) from being judged on their own scale. A rod's or a point mass's inertia, rotated or
/// moved, lands this close to zero; a defect larger than this is the input's, and
/// [`Robot::new`](crate::model::Robot::new) warns about it.
pub const INERTIA_ROUNDING_TOLERANCE: f64 = 1e-12;

/// The mass properties of one rigid body in a frame {b}: mass m, centre of mass c and rotational
/// inertia I_c about the centre of mass, in the axes of {b} (MR §8.2.1). Its matrix is the spatial
/// inertia G_b = [[I_c + m\[c\]ᵀ\[c\], m\[c\]], [m\[c\]ᵀ, m·1]] (MR eq. 8.32 at the centre of
/// mass, moved by eq. 8.42). Every 6×6 matrix of this form with m ≥ 0 and I_c physically valid is
/// the spatial inertia of some body, and sums and frame changes keep the form.
///
/// # Policy
/// [`SpatialInertia::from_matrix`] refuses a 6×6 matrix that is not of the rigid-body form (to
/// [`INERTIA_TOLERANCE`]). [`Robot::new`](crate::model::Robot::new) stores each G_i as given but
/// refuses it unless it has this form (unless
/// [`RobotDescription::allow_general_inertias`](crate::model::RobotDescription::allow_general_inertias)),
/// and judges I_c:
/// - λ1 ≥ −[`INERTIA_ROUNDING_TOLERANCE`]·(s + 1): valid;
/// - λ1 negative beyond rounding but within [`INERTIA_TOLERANCE`]·s: loaded with a
///   [`ModelWarning`](crate::model::ModelWarning) (positive semi-definite up to the rounding of
///   the input's digits);
/// - λ1 below −[`INERTIA_TOLERANCE`]·s: refused, as every G_i of a robot moves with its joint;
/// - λ1 + λ2 < λ3 by more than [`INERTIA_TOLERANCE`]·s: loaded with a warning, as Pinocchio loads
///   such inertias (placeholder values in many published URDFs).
///
/// The compiled dynamics kernels run on the rigid-body part of each G_i (this type, read by
/// [`SpatialInertia::from_matrix`]), which differs from the G_i stored by at most the input's own
/// rounding; a general G_i (allowed as above) takes the book-form recursions.
///
/// The URDF importer refuses a link's `<inertia>` that is clearly not positive semi-definite in
/// the same way (judged against the link's own largest entry), and leaves milder defects to
/// `Robot::new`, which judges the lumped bodies. But a link that does not move on the chosen chain
/// (the base, links fixed to it, links not below it) cannot make the dynamics wrong: a bad inertia
/// there is a warning, not a refusal.
///
/// # Example
/// ```
/// use screwkit::rigid::{SpatialInertia, Se3, So3};
/// use nalgebra::{Matrix3, Vector3};
/// let body = SpatialInertia { mass: 2.0, com: Vector3::new(0.1, 0.0, 0.0), i_c: Matrix3::identity() * 0.01 };
/// let g = body.matrix();
/// assert_eq!(g[(3, 3)], 2.0);
/// approx::assert_relative_eq!(SpatialInertia::from_matrix(&g).unwrap().com, body.com, epsilon = 1e-15);
/// // the same body seen from a frame {a} 0.1 m along x of {b}: its centre of mass is at the origin
/// let t_ba = Se3::from_parts(So3::identity(), Vector3::new(0.1, 0.0, 0.0));
/// approx::assert_relative_eq!(body.congruence(&t_ba).com, Vector3::zeros(), epsilon = 1e-15);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpatialInertia {
    /// Mass m ≥ 0 (kg).
    pub mass: f64,
    /// Centre of mass c in the body's frame (m).
    pub com: Vector3<f64>,
    /// Rotational inertia I_c about the centre of mass, in the axes of the body's frame (kg·m²).
    pub i_c: Matrix3<f64>,
}

impl SpatialInertia {
    /// No mass at all (G = 0).
    ///
    /// # Example
    /// ```
    /// assert_eq!(screwkit::rigid::SpatialInertia::zero().matrix(), nalgebra::Matrix6::zeros());
    /// ```
    #[must_use]
    pub fn zero() -> Self {
        SpatialInertia {
            mass: 0.0,
            com: Vector3::zeros(),
            i_c: Matrix3::zeros(),
        }
    }

    /// The rotational inertia about the frame's origin, I_c + m\[c\]ᵀ\[c\] (Steiner, MR eq. 8.49): the
    /// upper-left block of [`SpatialInertia::matrix`].
    ///
    /// # Example
    /// ```
    /// use screwkit::rigid::SpatialInertia;
    /// use nalgebra::{Matrix3, Vector3};
    /// let point = SpatialInertia { mass: 2.0, com: Vector3::x() * 3.0, i_c: Matrix3::zeros() };
    /// assert_eq!(point.inertia_about_origin(), Matrix3::from_diagonal(&Vector3::new(0.0, 18.0, 18.0)));
    /// ```
    #[must_use]
    pub fn inertia_about_origin(&self) -> Matrix3<f64> {
        let cx = skew(&self.com);
        self.i_c + cx.transpose() * cx * self.mass
    }

    /// G = [[I_c + m\[c\]ᵀ\[c\], m\[c\]], [m\[c\]ᵀ, m·1]] (MR eq. 8.32, moved to {b} by eq. 8.42), 6×6 in
    /// the (angular, linear) order of the book's twists and wrenches.
    ///
    /// # Example
    /// ```
    /// use screwkit::rigid::SpatialInertia;
    /// use nalgebra::{Matrix3, Matrix6, Vector3, Vector6};
    /// let at_com = SpatialInertia { mass: 5.0, com: Vector3::zeros(), i_c: Matrix3::identity() * 2.0 };
    /// assert_eq!(at_com.matrix(), Matrix6::from_diagonal(&Vector6::new(2.0, 2.0, 2.0, 5.0, 5.0, 5.0)));
    /// ```
    #[must_use]
    pub fn matrix(&self) -> Matrix6<f64> {
        let mut g = Matrix6::zeros();
        let mcx = skew(&self.com) * self.mass;
        g.fixed_view_mut::<3, 3>(0, 0).copy_from(&self.inertia_about_origin());
        g.fixed_view_mut::<3, 3>(0, 3).copy_from(&mcx);
        g.fixed_view_mut::<3, 3>(3, 0).copy_from(&mcx.transpose());
        g.fixed_view_mut::<3, 3>(3, 3)
            .copy_from(&(Matrix3::identity() * self.mass));
        g
    }

    /// The same body in another frame (MR eq. 8.42): with T_ba = (R, p) the configuration of {a}
    /// relative to {b}, G_a = \[Ad_T_ba\]ᵀ G_b \[Ad_T_ba\], that is c_a = Rᵀ(c_b − p) and
    /// I_c,a = Rᵀ I_c R (MR eq. 8.48).
    ///
    /// # Example
    /// ```
    /// use screwkit::rigid::{SpatialInertia, Se3, So3};
    /// use nalgebra::{Matrix3, Vector3};
    /// let body = SpatialInertia { mass: 1.5, com: Vector3::new(0.1, 0.2, 0.3), i_c: Matrix3::from_diagonal(&Vector3::new(0.1, 0.2, 0.25)) };
    /// let t_ba = Se3::from_parts(So3::exp(&Vector3::new(0.3, -0.2, 0.9)), Vector3::new(0.4, -0.1, 0.2));
    /// let ad = t_ba.adjoint();
    /// approx::assert_relative_eq!(body.congruence(&t_ba).matrix(), ad.transpose() * body.matrix() * ad, epsilon = 1e-14);
    /// ```
    #[must_use]
    pub fn congruence(&self, t_ba: &Se3) -> SpatialInertia {
        let rt = t_ba.rotation().matrix().transpose();
        SpatialInertia {
            mass: self.mass,
            com: rt * (self.com - t_ba.translation()),
            i_c: rt * self.i_c * rt.transpose(),
        }
    }

    /// The mass properties of rigidly joined bodies, all in the same frame: total mass, combined
    /// centre of mass, and I_c = Σ (I_c,k + m_k(‖d_k‖²·1 − d_k d_kᵀ)) with d_k the offset of body
    /// k's centre of mass from the combined one (Steiner, MR eq. 8.49). Massless in total: zero
    /// (the rotational inertia of massless parts is dropped).
    ///
    /// # Example
    /// ```
    /// use screwkit::rigid::SpatialInertia;
    /// use nalgebra::{Matrix3, Vector3};
    /// let point = |x: f64| SpatialInertia { mass: 1.0, com: Vector3::new(x, 0.0, 0.0), i_c: Matrix3::zeros() };
    /// let both = SpatialInertia::sum(&[point(-1.0), point(1.0)]);
    /// assert_eq!((both.mass, both.com), (2.0, Vector3::zeros()));
    /// assert_eq!(both.i_c, Matrix3::from_diagonal(&Vector3::new(0.0, 2.0, 2.0)));
    /// ```
    #[must_use]
    pub fn sum(parts: &[SpatialInertia]) -> SpatialInertia {
        let mass: f64 = parts.iter().map(|p| p.mass).sum();
        if mass == 0.0 {
            return SpatialInertia::zero();
        }
        let com = parts.iter().fold(Vector3::zeros(), |acc, p| acc + p.com * p.mass) / mass;
        let mut i_c = Matrix3::zeros();
        for p in parts {
            let d = p.com - com;
            i_c += p.i_c + (Matrix3::identity() * d.norm_squared() - d * d.transpose()) * p.mass;
        }
        SpatialInertia {
            mass,
            com,
            i_c: (i_c + i_c.transpose()) * 0.5,
        }
    }

    /// The mass properties of a 6×6 spatial inertia of the rigid-body form, to
    /// [`INERTIA_TOLERANCE`] (see [`SpatialInertia::from_matrix_with_tolerance`]).
    ///
    /// # Errors
    /// As [`SpatialInertia::from_matrix_with_tolerance`].
    ///
    /// # Example
    /// ```
    /// use screwkit::rigid::SpatialInertia;
    /// use nalgebra::{Matrix6, Vector6};
    /// let g = Matrix6::from_diagonal(&Vector6::new(0.1, 0.1, 0.2, 3.0, 3.0, 3.0));
    /// assert_eq!(SpatialInertia::from_matrix(&g).unwrap().mass, 3.0);
    /// let mut not_rigid = g;
    /// not_rigid[(3, 4)] = 0.5;
    /// not_rigid[(4, 3)] = 0.5;
    /// assert!(SpatialInertia::from_matrix(&not_rigid).is_err());
    /// ```
    pub fn from_matrix(g: &Matrix6<f64>) -> Result<SpatialInertia> {
        Self::from_matrix_with_tolerance(g, INERTIA_TOLERANCE)
    }

    /// The mass properties of a 6×6 spatial inertia G = [[A, B], [Bᵀ, D]] of the rigid-body form,
    /// checked in order, with s = max |G_ij|:
    /// 1. G is symmetric: |G_ij − G_ji| ≤ tol·s;
    /// 2. D = m·1 with m = trace(D)/3 ≥ 0, each entry to tol·m;
    /// 3. B is skew-symmetric, |B_ij + B_ji| ≤ tol·s, and gives c = unskew(½(B − Bᵀ))/m (0 when
    ///    m = 0, where B must vanish, to tol·s);
    /// 4. I_c = ½(A + Aᵀ) − m\[c\]ᵀ\[c\].
    ///
    /// I_c itself is not judged here (see the [policy](SpatialInertia#policy)); a massless G with a
    /// rotational inertia is accepted (m = 0, c = 0, I_c = A).
    ///
    /// # Errors
    /// [`Error::NonFinite`] naming `G` for NaN or infinite entries; [`Error::InvalidArgument`]
    /// naming `G` for the first failed condition, with the numbers.
    ///
    /// # Example
    /// ```
    /// use screwkit::rigid::SpatialInertia;
    /// use nalgebra::Matrix6;
    /// assert!(SpatialInertia::from_matrix_with_tolerance(&Matrix6::identity(), 0.0).is_ok());
    /// assert!(SpatialInertia::from_matrix_with_tolerance(&(Matrix6::identity() * -1.0), 1e-6).is_err());
    /// ```
    pub fn from_matrix_with_tolerance(g: &Matrix6<f64>, tol: f64) -> Result<SpatialInertia> {
        parse(g, tol, false).map_err(|reason| match reason {
            Refusal::NonFinite(e) => e,
            Refusal::Form(reason) => Error::InvalidArgument { what: "G", reason },
        })
    }
}

/// Why [`parse`] refused a matrix.
pub(crate) enum Refusal {
    NonFinite(Error),
    Form(String),
}

/// The rigid-body form of `g` to `tol`, as [`SpatialInertia::from_matrix_with_tolerance`]
/// documents; with `positive_mass`, m = 0 is refused too (a physical body, for
/// `check_spatial_inertia`).
pub(crate) fn parse(g: &Matrix6<f64>, tol: f64, positive_mass: bool) -> std::result::Result<SpatialInertia, Refusal> {
    ensure_finite("G", g.as_slice()).map_err(Refusal::NonFinite)?;
    let fail = |reason: String| Err(Refusal::Form(reason));
    let scale = g.amax();
    let allowed = tol * scale;
    let asymmetry = (g - g.transpose()).amax();
    if asymmetry > allowed {
        return fail(format!(
            "not symmetric: the largest |G_ij − G_ji| is {asymmetry:.3e} (allowed {allowed:.3e})"
        ));
    }
    let lower: Matrix3<f64> = g.fixed_view::<3, 3>(3, 3).into();
    let m = lower.trace() / 3.0;
    if m < 0.0 || (positive_mass && m == 0.0) {
        let bound = if positive_mass {
            "be positive"
        } else {
            "not be negative"
        };
        return fail(format!(
            "the mass m = trace of the lower-right block / 3 = {m:.6e} must {bound}"
        ));
    }
    let deviation = (lower - Matrix3::identity() * m).amax();
    if deviation > tol * m {
        return fail(format!(
            "the lower-right block must be m·1 (m = {m:.6e}): its largest deviation from it is \
             {deviation:.3e} (allowed {:.3e})",
            tol * m
        ));
    }
    let b: Matrix3<f64> = g.fixed_view::<3, 3>(0, 3).into();
    let not_skew = (b + b.transpose()).amax();
    if not_skew > allowed {
        return fail(format!(
            "the upper-right block must be m[r], skew-symmetric with r the centre of mass: its \
             largest |B_ij + B_ji| is {not_skew:.3e} (allowed {allowed:.3e})"
        ));
    }
    let mc = unskew(&((b - b.transpose()) * 0.5));
    let a: Matrix3<f64> = g.fixed_view::<3, 3>(0, 0).into();
    let a = (a + a.transpose()) * 0.5;
    if m == 0.0 {
        if mc.amax() > allowed {
            return fail(format!(
                "a massless body has no first moment, but the upper-right block holds m·r = \
                 ({:.6e}, {:.6e}, {:.6e})",
                mc.x, mc.y, mc.z
            ));
        }
        return Ok(SpatialInertia {
            mass: 0.0,
            com: Vector3::zeros(),
            i_c: a,
        });
    }
    let com = mc / m;
    let cx = skew(&com);
    Ok(SpatialInertia {
        mass: m,
        com,
        i_c: a - cx.transpose() * cx * m,
    })
}

// ---------------------------------------------------------------- validity of I_c

/// What is physically wrong with a rotational inertia, with its principal moments
/// λ1 ≤ λ2 ≤ λ3 (kg·m²) and the scale s its defect is measured against (the largest |entry| of
/// the matrix judged, kg·m²).
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum InertiaDefect {
    /// λ1 < 0: no mass distribution has a negative moment.
    NotPositiveSemiDefinite {
        /// λ1 ≤ λ2 ≤ λ3.
        moments: [f64; 3],
        /// The scale s.
        scale: f64,
    },
    /// λ1 + λ2 < λ3: impossible for a mass distribution, as λ1 + λ2 − λ3 = 2∫x₃² dm in principal
    /// axes.
    TriangleInequality {
        /// λ1 ≤ λ2 ≤ λ3.
        moments: [f64; 3],
        /// λ3 − λ1 − λ2 > 0.
        shortfall: f64,
        /// The scale s.
        scale: f64,
    },
}

impl fmt::Display for InertiaDefect {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            InertiaDefect::NotPositiveSemiDefinite {
                moments: [l1, l2, l3],
                scale,
            } => write!(
                f,
                "not positive semi-definite: the smallest principal moment λ1 = {l1:.6e} is \
                 negative (principal moments {l1:.6e}, {l2:.6e}, {l3:.6e}; λ1/s = {:.3e} with s = \
                 {scale:.3e} the largest entry)",
                l1 / scale
            ),
            InertiaDefect::TriangleInequality {
                moments: [l1, l2, l3],
                shortfall,
                scale,
            } => write!(
                f,
                "the principal moments violate the triangle inequality λ1 + λ2 ≥ λ3 by \
                 {shortfall:.3e} (principal moments {l1:.6e}, {l2:.6e}, {l3:.6e}; shortfall/s = \
                 {:.3e} with s = {scale:.3e} the largest entry)",
                shortfall / scale
            ),
        }
    }
}

/// How a rotational inertia fares under the [policy](SpatialInertia#policy).
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Verdict {
    /// Valid to the rounding of arithmetic.
    Valid,
    /// Loaded with a warning for each defect (positive semi-definite to [`INERTIA_TOLERANCE`], or
    /// the triangle inequality failing).
    Suspicious(Vec<InertiaDefect>),
    /// λ1 below −[`INERTIA_TOLERANCE`]·s: refused on a moving link.
    Invalid(InertiaDefect),
}

/// The sorted eigenvalues of the symmetric part of `i`.
fn principal_moments(i: &Matrix3<f64>) -> [f64; 3] {
    let mut l: [f64; 3] = ((i + i.transpose()) * 0.5).symmetric_eigenvalues().into();
    l.sort_by(f64::total_cmp);
    l
}

/// The [policy](SpatialInertia#policy) on a finite rotational inertia, its defects measured
/// against `scale`.
pub(crate) fn assess(i: &Matrix3<f64>, scale: f64) -> Verdict {
    let rounding = INERTIA_ROUNDING_TOLERANCE * (scale + 1.0);
    // I = tr(Σ)·1 − Σ with Σ = ½tr(I)·1 − I = ∫xxᵀdm, whose eigenvalues ½(λ1 + λ2 + λ3) − λk are
    // half the triangle margins and sum in pairs to the λk. So Σ + (ε/2)·1 positive definite gives
    // both λ1 + λ2 − λ3 > −ε and λ1 > −ε: a 3×3 Cholesky factor instead of an eigensolver for the
    // usual valid inertia.
    let sym = (i + i.transpose()) * 0.5;
    let sigma = Matrix3::identity() * (0.5 * sym.trace() + 0.5 * rounding) - sym;
    if sigma.cholesky().is_some() {
        return Verdict::Valid;
    }
    let moments = principal_moments(i);
    let [l1, l2, l3] = moments;
    let psd = InertiaDefect::NotPositiveSemiDefinite { moments, scale };
    if l1 < -rounding && l1 < -INERTIA_TOLERANCE * scale {
        return Verdict::Invalid(psd);
    }
    let mut defects = Vec::new();
    if l1 < -rounding {
        defects.push(psd);
    }
    let shortfall = l3 - (l1 + l2);
    if shortfall > rounding && shortfall > INERTIA_TOLERANCE * scale {
        defects.push(InertiaDefect::TriangleInequality {
            moments,
            shortfall,
            scale,
        });
    }
    if defects.is_empty() {
        Verdict::Valid
    } else {
        Verdict::Suspicious(defects)
    }
}

/// Why a rotational inertia (already finite) is not physically valid, if it is not: symmetric,
/// λ1 ≥ 0 and λ1 + λ2 ≥ λ3, each to `tol · scale` (the strict check of
/// `dynamics::inertia::check_rotational_inertia` and `check_spatial_inertia`).
pub(crate) fn rotational_inertia_defect(i: &Matrix3<f64>, tol: f64, scale: f64) -> Option<String> {
    let allowed = tol * scale;
    let asymmetry = (i - i.transpose()).amax();
    if asymmetry > allowed {
        return Some(format!(
            "not symmetric: the largest |I_ij − I_ji| is {asymmetry:.3e} (allowed {allowed:.3e})"
        ));
    }
    let [l1, l2, l3] = principal_moments(i);
    if l1 < -allowed {
        return Some(format!(
            "not positive semi-definite: the smallest principal moment λ1 = {l1:.6e} is negative \
             (principal moments {l1:.6e}, {l2:.6e}, {l3:.6e}; allowed {allowed:.3e})"
        ));
    }
    let shortfall = l3 - (l1 + l2);
    if shortfall > allowed {
        return Some(format!(
            "the principal moments violate the triangle inequality λ1 + λ2 ≥ λ3: \
             λ1 + λ2 = {:.6e} < λ3 = {l3:.6e} by {shortfall:.3e} (principal moments {l1:.6e}, \
             {l2:.6e}, {l3:.6e}; allowed {allowed:.3e})",
            l1 + l2
        ));
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rigid::So3;
    use approx::assert_relative_eq;

    fn diag(a: f64, b: f64, c: f64) -> Matrix3<f64> {
        Matrix3::from_diagonal(&Vector3::new(a, b, c))
    }

    fn body() -> SpatialInertia {
        let r = So3::exp(&Vector3::new(0.3, -0.7, 0.2));
        SpatialInertia {
            mass: 1.7,
            com: Vector3::new(0.2, -0.1, 0.35),
            i_c: r.matrix() * diag(0.02, 0.03, 0.04) * r.matrix().transpose(),
        }
    }

    #[test]
    fn the_matrix_round_trips_and_congruence_is_eq_8_42() {
        let b = body();
        let g = b.matrix();
        let back = SpatialInertia::from_matrix(&g).unwrap();
        assert_relative_eq!(back.mass, b.mass, epsilon = 1e-15);
        assert_relative_eq!(back.com, b.com, epsilon = 1e-15);
        assert_relative_eq!(back.i_c, b.i_c, epsilon = 1e-15);
        let t = Se3::from_parts(So3::exp(&Vector3::new(-0.4, 0.9, 0.1)), Vector3::new(0.3, 0.5, -0.2));
        let ad = t.adjoint();
        assert_relative_eq!(b.congruence(&t).matrix(), ad.transpose() * g * ad, epsilon = 1e-14);
        assert_relative_eq!(b.congruence(&t).congruence(&t.inverse()).matrix(), g, epsilon = 1e-14);
    }

    #[test]
    fn the_sum_is_the_matrix_sum() {
        let a = body();
        let b = SpatialInertia {
            mass: 0.4,
            com: Vector3::new(-0.5, 0.2, 0.0),
            i_c: diag(0.001, 0.002, 0.002),
        };
        assert_relative_eq!(
            SpatialInertia::sum(&[a, b]).matrix(),
            a.matrix() + b.matrix(),
            epsilon = 1e-14
        );
        assert_eq!(SpatialInertia::sum(&[]), SpatialInertia::zero());
    }

    #[test]
    fn from_matrix_refuses_other_forms() {
        let g = body().matrix();
        let refused = |g: Matrix6<f64>, word: &str| match SpatialInertia::from_matrix(&g) {
            Err(Error::InvalidArgument { what: "G", reason }) => assert!(reason.contains(word), "{reason}"),
            other => panic!("expected a refusal with {word:?}, got {other:?}"),
        };
        let mut bad = g;
        bad[(3, 4)] = 0.1;
        bad[(4, 3)] = 0.1;
        refused(bad, "m·1");
        let mut bad = g;
        bad[(0, 5)] += 0.1;
        refused(bad, "not symmetric");
        let mut bad = g;
        bad[(0, 3)] += 0.1;
        bad[(3, 0)] += 0.1;
        refused(bad, "skew-symmetric");
        refused(-g, "not be negative");
        let mut massless = Matrix6::zeros();
        massless[(0, 4)] = 0.1;
        massless[(4, 0)] = 0.1;
        massless[(1, 3)] = -0.1;
        massless[(3, 1)] = -0.1;
        refused(massless, "massless");
        // a massless body with a rotational inertia, and G = 0, are of the form
        let mut flywheel = Matrix6::zeros();
        flywheel.fixed_view_mut::<3, 3>(0, 0).copy_from(&Matrix3::identity());
        assert_eq!(SpatialInertia::from_matrix(&flywheel).unwrap().i_c, Matrix3::identity());
        assert_eq!(
            SpatialInertia::from_matrix(&Matrix6::zeros()).unwrap(),
            SpatialInertia::zero()
        );
        // rounding of the input's digits is accepted
        let mut typed = g;
        typed[(0, 4)] *= 1.0 + 1e-8;
        typed[(4, 0)] = typed[(0, 4)];
        assert!(SpatialInertia::from_matrix(&typed).is_ok());
    }

    #[test]
    fn the_policy_has_three_tiers() {
        assert_eq!(assess(&diag(1.0, 2.0, 2.5), 2.5), Verdict::Valid);
        // a rod, a disc and a point mass are valid
        assert_eq!(assess(&diag(0.0, 1.0, 1.0), 1.0), Verdict::Valid);
        assert_eq!(assess(&diag(0.5, 0.5, 1.0), 1.0), Verdict::Valid);
        assert_eq!(assess(&Matrix3::zeros(), 0.0), Verdict::Valid);
        // rounding of arithmetic, and noise
        assert_eq!(assess(&diag(-1e-14, 1.0, 1.0), 1.0), Verdict::Valid);
        assert_eq!(assess(&diag(-1e-35, 1e-35, 1e-35), 1e-35), Verdict::Valid);
        // positive semi-definite to the rounding of the input's digits: a warning
        let Verdict::Suspicious(d) = assess(&diag(-3.5e-8, 1.0, 1.0), 1.0) else {
            panic!("expected a warning")
        };
        assert!(matches!(d[..], [InertiaDefect::NotPositiveSemiDefinite { moments: [l1, _, _], .. }] if l1 == -3.5e-8));
        // the triangle inequality: a warning, with the shortfall
        let Verdict::Suspicious(d) = assess(&diag(0.1, 0.1, 1.0), 1.0) else {
            panic!("expected a warning")
        };
        let [InertiaDefect::TriangleInequality { shortfall, .. }] = d[..] else {
            panic!("{d:?}")
        };
        assert_relative_eq!(shortfall, 0.8, epsilon = 1e-12);
        // clearly not positive semi-definite
        assert!(matches!(assess(&diag(-0.02, 0.05, 0.1), 0.1), Verdict::Invalid(_)));
    }

    #[test]
    fn defects_say_their_numbers() {
        let Verdict::Invalid(d) = assess(&diag(-0.0213, 0.0521, 0.0990), 0.099) else {
            panic!()
        };
        let text = d.to_string();
        assert!(
            text.contains("λ1 = -2.130000e-2") && text.contains("s = 9.900e-2"),
            "{text}"
        );
    }
}
