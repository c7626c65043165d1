//! Chapter 8 (§8.2): inertia of rigid bodies — rotational inertias of simple solids, their change
//! of reference point (Steiner) and of axes, spatial inertias and their change of frame, checks of
//! physical validity, and the dynamics of a single rigid body.
//!
//! Conventions as in the book: twists V = (ω, v), wrenches F = (m, f), and the spatial inertia of
//! a body in a frame {b} at its centre of mass G_b = [[I_b, 0], [0, m·1]] (MR eq. 8.32). SI units
//! (kg, m, kg·m²).
//!
//! # Spatial inertia in a frame away from the centre of mass
//! Let {a} be any frame, r the centre of mass in {a} coordinates and I_c the rotational inertia
//! about the centre of mass in the axes of {a}. A body twist V_a = (ω, v) moves the centre of mass
//! at v_c = v + ω × r = v − \[r\]ω, so the momentum about the origin of {a} is
//!
//! - angular: I_c ω + r × m v_c = (I_c + m\[r\]ᵀ\[r\]) ω + m\[r\] v (as \[r\]ᵀ = −\[r\]),
//! - linear: m v_c = m\[r\]ᵀ ω + m v,
//!
//! and therefore
//!
//! G_a = [[I_c + m\[r\]ᵀ\[r\], m\[r\]], [m\[r\]ᵀ, m·1]],
//!
//! which is also what \[Ad_T_ca\]ᵀ G_c \[Ad_T_ca\] (MR eq. 8.42) gives for the frame {c} at the
//! centre of mass with the axes of {a}. The upper-left block is Steiner's theorem (MR eq. 8.49,
//! m\[r\]ᵀ\[r\] = m(rᵀr·1 − rrᵀ)). [`SpatialInertia`] holds (m, r, I_c) and builds this matrix
//! ([`spatial_inertia`] is its r = 0 case); [`check_spatial_inertia`] reads m from the lower-right
//! block, r from the upper-right one and checks I_c, with the one validator of [`crate::rigid`].

use crate::error::{ensure_finite, Error, Result};
use crate::rigid::inertia::{parse, rotational_inertia_defect, Refusal};
use crate::rigid::{Se3, So3, Twist, Wrench};
use nalgebra::{Matrix3, Matrix6, Vector3};

/// The one spatial-inertia type, its defects and the inertia tolerances, defined in
/// [`crate::rigid`] (the lowest layer, so that the model and the kernels can use them) and
/// re-exported here where Chapter 8 looks for them. [`INERTIA_TOLERANCE`] is the default of
/// [`check_rotational_inertia`] and [`check_spatial_inertia`].
pub use crate::rigid::{InertiaDefect, SpatialInertia, INERTIA_ROUNDING_TOLERANCE, INERTIA_TOLERANCE};

/// A geometric or mass parameter: finite and non-negative.
fn parameter(what: &'static str, x: f64) -> Result<f64> {
    if x.is_finite() && x >= 0.0 {
        Ok(x)
    } else {
        Err(Error::InvalidArgument {
            what,
            reason: format!("must be finite and non-negative, got {x}"),
        })
    }
}

// ---------------------------------------------------------------- closed forms

/// Rotational inertia about the centre of mass of a uniform solid box of mass `mass` and side
/// lengths `a`, `b`, `c` along the body axes x, y, z (MR §8.2.1, Figure 8.5):
/// I_b = m/12 · diag(b² + c², a² + c², a² + b²).
///
/// Zero lengths are allowed (a plate, a rod); so is zero mass.
///
/// # Errors
/// [`Error::InvalidArgument`] naming the parameter (`mass`, `a`, `b` or `c`) that is negative,
/// NaN or infinite.
///
/// # Example
/// ```
/// use screwkit::dynamics::inertia::solid_box;
/// use nalgebra::Matrix3;
/// // a cube's inertia is isotropic: m·a²/6
/// approx::assert_relative_eq!(solid_box(6.0, 1.0, 1.0, 1.0).unwrap(), Matrix3::identity());
/// assert!(solid_box(1.0, -1.0, 1.0, 1.0).is_err());
/// ```
pub fn solid_box(mass: f64, a: f64, b: f64, c: f64) -> Result<Matrix3<f64>> {
    let (m, a, b, c) = (
        parameter("mass", mass)?,
        parameter("a", a)?,
        parameter("b", b)?,
        parameter("c", c)?,
    );
    let k = m / 12.0;
    Ok(Matrix3::from_diagonal(&Vector3::new(
        k * (b * b + c * c),
        k * (a * a + c * c),
        k * (a * a + b * b),
    )))
}

/// Rotational inertia about the centre of mass of a uniform solid circular cylinder of mass
/// `mass`, radius `radius` and height `height`, its axis along z (MR §8.2.1, Figure 8.5):
/// I_b = diag(m(3r² + h²)/12, m(3r² + h²)/12, mr²/2).
///
/// # Errors
/// [`Error::InvalidArgument`] naming the parameter (`mass`, `radius` or `height`) that is
/// negative, NaN or infinite.
///
/// # Example
/// ```
/// use screwkit::dynamics::inertia::solid_cylinder;
/// // with h = √3·r the cylinder's inertia is isotropic
/// let i = solid_cylinder(2.0, 1.0, 3f64.sqrt()).unwrap();
/// approx::assert_relative_eq!(i, nalgebra::Matrix3::identity(), epsilon = 1e-15);
/// ```
pub fn solid_cylinder(mass: f64, radius: f64, height: f64) -> Result<Matrix3<f64>> {
    let (m, r, h) = (
        parameter("mass", mass)?,
        parameter("radius", radius)?,
        parameter("height", height)?,
    );
    let side = m * (3.0 * r * r + h * h) / 12.0;
    Ok(Matrix3::from_diagonal(&Vector3::new(side, side, m * r * r / 2.0)))
}

/// Rotational inertia about its centre of a uniform solid sphere of mass `mass` and radius
/// `radius` (MR §8.2.1): I_b = (2/5)·mr²·1.
///
/// # Errors
/// [`Error::InvalidArgument`] naming `mass` or `radius` when negative, NaN or infinite.
///
/// # Example
/// ```
/// use screwkit::dynamics::inertia::solid_sphere;
/// use nalgebra::Matrix3;
/// assert_eq!(solid_sphere(5.0, 1.0).unwrap(), Matrix3::identity() * 2.0);
/// ```
pub fn solid_sphere(mass: f64, radius: f64) -> Result<Matrix3<f64>> {
    let (m, r) = (parameter("mass", mass)?, parameter("radius", radius)?);
    Ok(Matrix3::identity() * (0.4 * m * r * r))
}

/// Rotational inertia about its centre of a thin uniform spherical shell of mass `mass` and
/// radius `radius`: I_b = (2/3)·mr²·1 (each of x², y², z² averages r²/3 over the sphere, and
/// I_xx = ∫(y² + z²) dm).
///
/// # Errors
/// [`Error::InvalidArgument`] naming `mass` or `radius` when negative, NaN or infinite.
///
/// # Example
/// ```
/// use screwkit::dynamics::inertia::hollow_sphere;
/// use nalgebra::Matrix3;
/// assert_eq!(hollow_sphere(3.0, 1.0).unwrap(), Matrix3::identity() * 2.0);
/// ```
pub fn hollow_sphere(mass: f64, radius: f64) -> Result<Matrix3<f64>> {
    let (m, r) = (parameter("mass", mass)?, parameter("radius", radius)?);
    Ok(Matrix3::identity() * (2.0 * m * r * r / 3.0))
}

/// Rotational inertia about its centre of a thin uniform rod of mass `mass` and length `length`
/// along x: I_b = diag(0, mL²/12, mL²/12) (the box of [`solid_box`] with b = c = 0).
///
/// The result is only positive semi-definite, as a rod's inertia is; [`check_rotational_inertia`]
/// accepts it.
///
/// # Errors
/// [`Error::InvalidArgument`] naming `mass` or `length` when negative, NaN or infinite.
///
/// # Example
/// ```
/// use screwkit::dynamics::inertia::thin_rod;
/// use nalgebra::{Matrix3, Vector3};
/// assert_eq!(thin_rod(12.0, 1.0).unwrap(), Matrix3::from_diagonal(&Vector3::new(0.0, 1.0, 1.0)));
/// ```
pub fn thin_rod(mass: f64, length: f64) -> Result<Matrix3<f64>> {
    let (m, l) = (parameter("mass", mass)?, parameter("length", length)?);
    let k = m * l * l / 12.0;
    Ok(Matrix3::from_diagonal(&Vector3::new(0.0, k, k)))
}

// ---------------------------------------------------------------- change of point and axes

/// Steiner's theorem (the parallel-axis theorem, MR eq. 8.49): the rotational inertia about a
/// point q, with the axes of {b} unchanged, of a body of mass `mass` whose rotational inertia
/// about its centre of mass is `i_b`: I_q = I_b + m(qᵀq·1 − qqᵀ).
///
/// `i_b` is 3×3, in the axes of the frame {b} at the centre of mass; `q` is the point, in {b}
/// coordinates (its sign does not matter).
///
/// # Errors
/// [`Error::InvalidArgument`] naming `mass` when it is negative, NaN or infinite;
/// [`Error::NonFinite`] for NaN or infinite entries of `i_b` or `q`.
///
/// # Example
/// ```
/// use screwkit::dynamics::inertia::steiner;
/// use nalgebra::{Matrix3, Vector3};
/// // a point mass of 2 kg seen from 3 m along x: 18 kg·m² about y and z
/// let i = steiner(&Matrix3::zeros(), 2.0, &Vector3::new(3.0, 0.0, 0.0)).unwrap();
/// assert_eq!(i, Matrix3::from_diagonal(&Vector3::new(0.0, 18.0, 18.0)));
/// ```
pub fn steiner(i_b: &Matrix3<f64>, mass: f64, q: &Vector3<f64>) -> Result<Matrix3<f64>> {
    let m = parameter("mass", mass)?;
    ensure_finite("I", i_b.as_slice())?;
    ensure_finite("q", q.as_slice())?;
    Ok(i_b + (Matrix3::identity() * q.norm_squared() - q * q.transpose()) * m)
}

/// A rotational inertia expressed in rotated axes (MR eq. 8.48): with {c} a frame at the same
/// point as {b} and R_bc the orientation of {c} relative to {b},
/// I_c = R_bcᵀ I_b R_bc.
///
/// `i_b` is the inertia about that point in the axes of {b}, the result the same inertia in the
/// axes of {c}.
///
/// # Example
/// ```
/// use screwkit::dynamics::inertia::{rotate_inertia, solid_box};
/// use screwkit::rigid::So3;
/// use nalgebra::Vector3;
/// // a box long in x, turned a quarter turn about z: now it is long in the new y
/// let i_b = solid_box(12.0, 3.0, 1.0, 1.0).unwrap();
/// let r_bc = So3::exp(&(Vector3::z() * std::f64::consts::FRAC_PI_2));
/// let i_c = rotate_inertia(&i_b, &r_bc);
/// approx::assert_relative_eq!(i_c, solid_box(12.0, 1.0, 3.0, 1.0).unwrap(), epsilon = 1e-14);
/// ```
#[must_use]
pub fn rotate_inertia(i_b: &Matrix3<f64>, r_bc: &So3) -> Matrix3<f64> {
    let r = r_bc.matrix();
    r.transpose() * i_b * r
}

// ---------------------------------------------------------------- spatial inertia

/// The spatial inertia G_b = [[I_b, 0], [0, m·1]] (MR eq. 8.32) of a body of mass `mass` and
/// rotational inertia `i_b` (3×3) about its centre of mass, in a frame {b} at the centre of mass.
///
/// [`transform_spatial_inertia`] moves it to any other frame.
///
/// # Errors
/// [`Error::InvalidArgument`] naming `mass` when it is negative, NaN or infinite;
/// [`Error::NonFinite`] for NaN or infinite entries of `i_b`. The inertia itself is not checked:
/// [`check_rotational_inertia`] does that.
///
/// # Example
/// ```
/// use screwkit::dynamics::inertia::{solid_sphere, spatial_inertia};
/// use nalgebra::{Matrix6, Vector6};
/// let g = spatial_inertia(5.0, &solid_sphere(5.0, 1.0).unwrap()).unwrap();
/// assert_eq!(g, Matrix6::from_diagonal(&Vector6::new(2.0, 2.0, 2.0, 5.0, 5.0, 5.0)));
/// ```
pub fn spatial_inertia(mass: f64, i_b: &Matrix3<f64>) -> Result<Matrix6<f64>> {
    let mass = parameter("mass", mass)?;
    ensure_finite("I", i_b.as_slice())?;
    Ok(SpatialInertia {
        mass,
        com: Vector3::zeros(),
        i_c: *i_b,
    }
    .matrix())
}

/// A spatial inertia changed of frame (MR eq. 8.42): with T_ba the configuration of {a} relative
/// to {b}, G_a = \[Ad_T_ba\]ᵀ G_b \[Ad_T_ba\].
///
/// `g_b` is the 6×6 spatial inertia in {b}, which need not be at the centre of mass; the result
/// satisfies V_aᵀ G_a V_a = V_bᵀ G_b V_b for V_b = \[Ad_T_ba\] V_a (the kinetic energy does not
/// depend on the frame). With {b} at the centre of mass and T_ba = (R, p), the result is the
/// block form of the [module documentation](self) with I_c = Rᵀ I_b R and r = −Rᵀp.
///
/// # Example
/// ```
/// use screwkit::dynamics::inertia::{solid_box, spatial_inertia, steiner, transform_spatial_inertia};
/// use screwkit::rigid::{Se3, So3};
/// use nalgebra::Vector3;
/// let i_b = solid_box(2.0, 1.0, 2.0, 3.0).unwrap();
/// let p = Vector3::new(0.5, -1.0, 2.0);
/// let g_a = transform_spatial_inertia(&spatial_inertia(2.0, &i_b).unwrap(),
///                                     &Se3::from_parts(So3::identity(), p));
/// // a translated frame: the upper-left block is Steiner's
/// let upper_left: nalgebra::Matrix3<f64> = g_a.fixed_view::<3, 3>(0, 0).into();
/// approx::assert_relative_eq!(upper_left, steiner(&i_b, 2.0, &p).unwrap(), epsilon = 1e-14);
/// ```
#[must_use]
pub fn transform_spatial_inertia(g_b: &Matrix6<f64>, t_ba: &Se3) -> Matrix6<f64> {
    let ad = t_ba.adjoint();
    ad.transpose() * g_b * ad
}

// ---------------------------------------------------------------- validity

/// Checks that a 3×3 matrix is the rotational inertia of a physical body about some point
/// (MR §8.2.1): symmetric, positive semi-definite, and with principal moments λ1 ≤ λ2 ≤ λ3 that
/// satisfy the triangle inequality λ1 + λ2 ≥ λ3.
///
/// Each condition may fail by at most `tol · s`, with s = max |I_ij| (default
/// [`INERTIA_TOLERANCE`]): |I_ij − I_ji| ≤ tol·s, λ1 ≥ −tol·s and λ3 − λ1 − λ2 ≤ tol·s, the
/// eigenvalues taken of the symmetric part.
///
/// Semi-definite, not definite: a thin rod (λ1 = 0, see [`thin_rod`]) and a point mass about its
/// own position (I = 0) are valid. The triangle inequality holds for every mass distribution
/// because λ1 + λ2 − λ3 = 2∫x₃² dm ≥ 0 in principal axes, and for sorted λ it already implies
/// λ1 ≥ 0; the semi-definiteness check comes first only for a clearer message.
///
/// # Errors
/// [`Error::NonFinite`] for NaN or infinite entries; [`Error::InvalidArgument`] naming `I` for
/// the first failed condition, with the numbers (asymmetry, the principal moments, by how much
/// the triangle inequality fails).
///
/// # Example
/// ```
/// use screwkit::dynamics::inertia::{check_rotational_inertia, INERTIA_TOLERANCE};
/// use nalgebra::{Matrix3, Vector3};
/// assert!(check_rotational_inertia(&Matrix3::identity(), INERTIA_TOLERANCE).is_ok());
/// // principal moments 1, 1, 3: no body has them
/// let bad = Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, 3.0));
/// assert!(check_rotational_inertia(&bad, INERTIA_TOLERANCE).is_err());
/// ```
pub fn check_rotational_inertia(i: &Matrix3<f64>, tol: f64) -> Result<()> {
    ensure_finite("I", i.as_slice())?;
    match rotational_inertia_defect(i, tol, i.amax()) {
        None => Ok(()),
        Some(reason) => Err(Error::InvalidArgument { what: "I", reason }),
    }
}

/// Checks that a 6×6 matrix is the spatial inertia of a physical body with positive mass in some
/// frame {a}, that is of the form G = [[I_c + m\[r\]ᵀ\[r\], m\[r\]], [m\[r\]ᵀ, m·1]] (derived in the
/// [module documentation](self); MR eqs. 8.32, 8.42, 8.49), with I_c valid as in
/// [`check_rotational_inertia`].
///
/// In order, with s = max |G_ij| and `tol` relative (default [`INERTIA_TOLERANCE`]):
/// 1. G is symmetric: |G_ij − G_ji| ≤ tol·s;
/// 2. the lower-right block is m·1 with m = (its trace)/3 > 0, each entry to tol·m;
/// 3. the upper-right block B is skew-symmetric, |B_ij + B_ji| ≤ tol·s, and gives the centre of
///    mass r = unskew(½(B − Bᵀ))/m in {a};
/// 4. I_c = A − m\[r\]ᵀ\[r\], with A the symmetric part of the upper-left block, passes
///    [`check_rotational_inertia`]'s conditions to tol·max |A_ij|.
///
/// A massless body (G = 0, e.g. a URDF link that only carries a frame) is refused by 2: a caller
/// that allows one tests for G = 0 first.
///
/// # Errors
/// [`Error::NonFinite`] for NaN or infinite entries; [`Error::InvalidArgument`] naming `G` for
/// the first failed condition, with the numbers.
///
/// # Example
/// ```
/// use screwkit::dynamics::inertia::*;
/// use screwkit::rigid::{Se3, So3};
/// use nalgebra::{Matrix6, Vector3};
/// let g_b = spatial_inertia(2.0, &solid_box(2.0, 1.0, 2.0, 3.0).unwrap()).unwrap();
/// let t_ba = Se3::from_parts(So3::exp(&Vector3::new(0.3, -0.2, 1.0)), Vector3::new(1.0, 2.0, 3.0));
/// let g_a = transform_spatial_inertia(&g_b, &t_ba);
/// assert!(check_spatial_inertia(&g_a, INERTIA_TOLERANCE).is_ok());
/// assert!(check_spatial_inertia(&Matrix6::identity(), INERTIA_TOLERANCE).is_ok());
/// assert!(check_spatial_inertia(&-g_a, INERTIA_TOLERANCE).is_err());
/// ```
pub fn check_spatial_inertia(g: &Matrix6<f64>, tol: f64) -> Result<()> {
    let body = parse(g, tol, true).map_err(|r| match r {
        Refusal::NonFinite(e) => e,
        Refusal::Form(reason) => Error::InvalidArgument { what: "G", reason },
    })?;
    let a: Matrix3<f64> = g.fixed_view::<3, 3>(0, 0).into();
    let a = (a + a.transpose()) * 0.5;
    match rotational_inertia_defect(&body.i_c, tol, a.amax()) {
        None => Ok(()),
        Some(reason) => Err(Error::InvalidArgument {
            what: "G",
            reason: format!(
                "the rotational inertia about the centre of mass r = ({:.6e}, {:.6e}, {:.6e}), \
                 I_c = (upper-left block) − m[r]ᵀ[r] with m = {:.6e}, is {reason}",
                body.com.x, body.com.y, body.com.z, body.mass
            ),
        }),
    }
}

// ---------------------------------------------------------------- single-body dynamics

/// The wrench on a rigid body for a given twist and acceleration (MR eq. 8.41):
/// F_b = G_b V̇_b − \[ad_V_b\]ᵀ G_b V_b.
///
/// `g_b` is the 6×6 spatial inertia in {b}, `v_b` and `vdot_b` the body twist and its time
/// derivative in {b}, the result the wrench (m, f) applied to the body, in {b}. The equation holds
/// in any frame fixed to the body, not only at the centre of mass (MR §8.2.2, after eq. 8.42). At
/// the centre of mass it splits into Euler's equation I ω̇ + ω × Iω = m and, for ω = 0, Newton's
/// m v̇ = f.
///
/// # Example
/// ```
/// use screwkit::dynamics::inertia::{body_wrench, solid_box, spatial_inertia};
/// use screwkit::rigid::Twist;
/// use nalgebra::Vector3;
/// let i = solid_box(3.0, 1.0, 2.0, 3.0).unwrap();
/// let g = spatial_inertia(3.0, &i).unwrap();
/// let w = Vector3::new(0.1, 0.2, 0.3);
/// let wdot = Vector3::new(-1.0, 0.5, 2.0);
/// // spinning about the centre of mass: Euler's equation
/// let f = body_wrench(&g, &Twist::new(w, Vector3::zeros()), &Twist::new(wdot, Vector3::zeros()));
/// approx::assert_relative_eq!(f.m, i * wdot + w.cross(&(i * w)), epsilon = 1e-14);
/// assert_eq!(f.f, Vector3::zeros());
/// ```
#[must_use]
pub fn body_wrench(g_b: &Matrix6<f64>, v_b: &Twist, vdot_b: &Twist) -> Wrench {
    let v = v_b.to_vector();
    Wrench::from_vector(&(g_b * vdot_b.to_vector() - v_b.ad().transpose() * (g_b * v)))
}

/// The kinetic energy K = ½ Vᵀ G V of a rigid body (MR eq. 8.43) of spatial inertia `g` (6×6)
/// moving with twist `v`, both in the same frame (any frame: K does not depend on it).
///
/// # Example
/// ```
/// use screwkit::dynamics::inertia::{kinetic_energy, solid_sphere, spatial_inertia};
/// use screwkit::rigid::Twist;
/// use nalgebra::Vector3;
/// let g = spatial_inertia(5.0, &solid_sphere(5.0, 1.0).unwrap()).unwrap(); // I = 2·1
/// // ½mv² + ½ωᵀIω = ½·5·4 + ½·2·9
/// let k = kinetic_energy(&g, &Twist::new(Vector3::new(0.0, 0.0, 3.0), Vector3::new(2.0, 0.0, 0.0)));
/// assert_eq!(k, 19.0);
/// ```
#[must_use]
pub fn kinetic_energy(g: &Matrix6<f64>, v: &Twist) -> f64 {
    let x = v.to_vector();
    0.5 * x.dot(&(g * x))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rigid::skew;
    use approx::assert_relative_eq;
    use nalgebra::Vector6;

    fn diag(a: f64, b: f64, c: f64) -> Matrix3<f64> {
        Matrix3::from_diagonal(&Vector3::new(a, b, c))
    }

    /// A few point masses with their centre of mass at the origin (the mean is removed).
    fn point_masses() -> Vec<(f64, Vector3<f64>)> {
        let raw = [
            (1.0, Vector3::new(0.3, -1.2, 0.5)),
            (2.5, Vector3::new(-0.7, 0.4, 1.1)),
            (0.8, Vector3::new(1.5, 0.9, -0.6)),
            (1.7, Vector3::new(-0.2, -0.5, -1.4)),
        ];
        let total: f64 = raw.iter().map(|(m, _)| m).sum();
        let com = raw.iter().fold(Vector3::zeros(), |acc, (m, p)| acc + p * *m) / total;
        raw.iter().map(|(m, p)| (*m, p - com)).collect()
    }

    /// Σ m_i [p_i − q]ᵀ[p_i − q]: the inertia of point masses about q, by definition (MR eq. 8.24).
    fn inertia_about(points: &[(f64, Vector3<f64>)], q: &Vector3<f64>) -> Matrix3<f64> {
        points.iter().fold(Matrix3::zeros(), |acc, (m, p)| {
            let s = skew(&(p - q));
            acc + s.transpose() * s * *m
        })
    }

    fn some_transform() -> Se3 {
        Se3::from_parts(So3::exp(&Vector3::new(0.4, -1.1, 0.7)), Vector3::new(0.3, -0.8, 1.5))
    }

    fn invalid_reason(e: Result<()>) -> (&'static str, String) {
        match e {
            Err(Error::InvalidArgument { what, reason }) => (what, reason),
            other => panic!("expected InvalidArgument, got {other:?}"),
        }
    }

    // ------------------------------------------------------------ closed forms

    #[test]
    fn a_cube_has_isotropic_inertia() {
        let i = solid_box(3.0, 2.0, 2.0, 2.0).unwrap();
        assert_relative_eq!(i, Matrix3::identity() * 2.0, epsilon = 1e-15);
        assert_relative_eq!(
            solid_box(1.2, 0.3, 0.5, 0.7).unwrap(),
            diag(0.1 * (0.25 + 0.49), 0.1 * (0.09 + 0.49), 0.1 * (0.09 + 0.25)),
            epsilon = 1e-15
        );
    }

    #[test]
    fn a_cylinder_with_height_sqrt3_radius_has_isotropic_inertia() {
        let (m, r) = (1.7, 0.4);
        let i = solid_cylinder(m, r, 3f64.sqrt() * r).unwrap();
        assert_relative_eq!(i, Matrix3::identity() * (m * r * r / 2.0), epsilon = 1e-15);
        // a disc: (mr²/4, mr²/4, mr²/2), on the triangle inequality
        let disc = solid_cylinder(2.0, 1.0, 0.0).unwrap();
        assert_eq!(disc, diag(0.5, 0.5, 1.0));
        assert!(check_rotational_inertia(&disc, 0.0).is_ok());
    }

    #[test]
    fn spheres_and_rods() {
        assert_relative_eq!(
            solid_sphere(2.0, 0.5).unwrap(),
            Matrix3::identity() * 0.2,
            epsilon = 1e-16
        );
        assert_relative_eq!(
            hollow_sphere(2.0, 0.5).unwrap(),
            Matrix3::identity() * (1.0 / 3.0),
            epsilon = 1e-16
        );
        let rod = thin_rod(3.0, 2.0).unwrap();
        assert_eq!(rod, diag(0.0, 1.0, 1.0));
        assert_eq!(rod, solid_box(3.0, 2.0, 0.0, 0.0).unwrap());
        assert!(check_rotational_inertia(&rod, 0.0).is_ok());
    }

    #[test]
    fn bad_parameters_are_named() {
        let cases: [(Result<Matrix3<f64>>, &str); 9] = [
            (solid_box(-1.0, 1.0, 1.0, 1.0), "mass"),
            (solid_box(1.0, 1.0, f64::NAN, 1.0), "b"),
            (solid_box(1.0, 1.0, 1.0, f64::INFINITY), "c"),
            (solid_cylinder(1.0, -0.1, 1.0), "radius"),
            (solid_cylinder(1.0, 0.1, f64::NEG_INFINITY), "height"),
            (solid_sphere(f64::NAN, 1.0), "mass"),
            (hollow_sphere(1.0, -2.0), "radius"),
            (thin_rod(1.0, -1.0), "length"),
            (steiner(&Matrix3::zeros(), -1.0, &Vector3::x()), "mass"),
        ];
        for (result, name) in cases {
            match result {
                Err(Error::InvalidArgument { what, reason }) => {
                    assert_eq!(what, name);
                    assert!(reason.contains("non-negative"), "{reason}");
                }
                other => panic!("{name}: expected InvalidArgument, got {other:?}"),
            }
        }
        assert!(matches!(
            spatial_inertia(-2.0, &Matrix3::identity()),
            Err(Error::InvalidArgument { what: "mass", .. })
        ));
        assert!(matches!(
            steiner(&Matrix3::zeros(), 1.0, &Vector3::new(f64::NAN, 0.0, 0.0)),
            Err(Error::NonFinite { what: "q", .. })
        ));
    }

    // ------------------------------------------------------------ Steiner and rotation

    #[test]
    fn steiner_matches_a_sum_of_point_masses() {
        let points = point_masses();
        let total: f64 = points.iter().map(|(m, _)| m).sum();
        let i_c = inertia_about(&points, &Vector3::zeros());
        for q in [
            Vector3::new(1.0, 2.0, -0.5),
            Vector3::new(-3.0, 0.1, 0.0),
            Vector3::zeros(),
        ] {
            assert_relative_eq!(
                steiner(&i_c, total, &q).unwrap(),
                inertia_about(&points, &q),
                epsilon = 1e-13
            );
        }
    }

    #[test]
    fn rotation_matches_rotated_point_masses() {
        let points = point_masses();
        let r_bc = *some_transform().rotation();
        // the points in {c} coordinates: p_c = R_bcᵀ p_b
        let in_c: Vec<_> = points
            .iter()
            .map(|(m, p)| (*m, r_bc.matrix().transpose() * p))
            .collect();
        assert_relative_eq!(
            rotate_inertia(&inertia_about(&points, &Vector3::zeros()), &r_bc),
            inertia_about(&in_c, &Vector3::zeros()),
            epsilon = 1e-13
        );
    }

    // ------------------------------------------------------------ spatial inertia

    fn blocks(g: &Matrix6<f64>) -> (Matrix3<f64>, Matrix3<f64>, Matrix3<f64>, Matrix3<f64>) {
        (
            g.fixed_view::<3, 3>(0, 0).into(),
            g.fixed_view::<3, 3>(0, 3).into(),
            g.fixed_view::<3, 3>(3, 0).into(),
            g.fixed_view::<3, 3>(3, 3).into(),
        )
    }

    #[test]
    fn transform_of_a_translation_is_steiner() {
        let (m, i_b) = (2.0, solid_box(2.0, 0.4, 0.9, 1.3).unwrap());
        let g_b = spatial_inertia(m, &i_b).unwrap();
        let p = Vector3::new(0.5, -1.0, 2.0);
        let g_a = transform_spatial_inertia(&g_b, &Se3::from_parts(So3::identity(), p));
        let (a, b, c, d) = blocks(&g_a);
        // the centre of mass is at r = −p in {a}
        let r = -p;
        assert_relative_eq!(a, steiner(&i_b, m, &r).unwrap(), epsilon = 1e-14);
        assert_relative_eq!(b, skew(&r) * m, epsilon = 1e-14);
        assert_relative_eq!(c, skew(&r).transpose() * m, epsilon = 1e-14);
        assert_relative_eq!(d, Matrix3::identity() * m, epsilon = 1e-14);
    }

    #[test]
    fn transform_of_a_rotation_is_rotate() {
        let (m, i_b) = (2.0, solid_box(2.0, 0.4, 0.9, 1.3).unwrap());
        let r_ba = *some_transform().rotation();
        let g_a = transform_spatial_inertia(
            &spatial_inertia(m, &i_b).unwrap(),
            &Se3::from_parts(r_ba, Vector3::zeros()),
        );
        let expected = spatial_inertia(m, &rotate_inertia(&i_b, &r_ba)).unwrap();
        assert_relative_eq!(g_a, expected, epsilon = 1e-14);
    }

    #[test]
    fn transform_in_general_has_the_documented_block_form() {
        let (m, i_b) = (1.5, solid_cylinder(1.5, 0.2, 0.8).unwrap());
        let t_ba = some_transform();
        let g_a = transform_spatial_inertia(&spatial_inertia(m, &i_b).unwrap(), &t_ba);
        let r_ba = t_ba.rotation();
        let r = -(r_ba.matrix().transpose() * t_ba.translation());
        let i_c = rotate_inertia(&i_b, r_ba);
        let (a, b, _, d) = blocks(&g_a);
        assert_relative_eq!(a, steiner(&i_c, m, &r).unwrap(), epsilon = 1e-14);
        assert_relative_eq!(b, skew(&r) * m, epsilon = 1e-14);
        assert_relative_eq!(d, Matrix3::identity() * m, epsilon = 1e-14);
        assert!(check_spatial_inertia(&g_a, INERTIA_TOLERANCE).is_ok());
        // and back again
        assert_relative_eq!(
            transform_spatial_inertia(&g_a, &t_ba.inverse()),
            spatial_inertia(m, &i_b).unwrap(),
            epsilon = 1e-13
        );
    }

    #[test]
    fn kinetic_energy_is_invariant_and_splits_at_the_centre_of_mass() {
        let (m, i_b) = (1.5, solid_box(1.5, 0.3, 0.6, 0.2).unwrap());
        let g_b = spatial_inertia(m, &i_b).unwrap();
        let v_b = Twist::new(Vector3::new(0.3, -2.0, 1.0), Vector3::new(1.0, 0.5, -0.2));
        assert_relative_eq!(
            kinetic_energy(&g_b, &v_b),
            0.5 * m * v_b.v.norm_squared() + 0.5 * v_b.w.dot(&(i_b * v_b.w)),
            epsilon = 1e-15
        );
        let t_ba = some_transform();
        let g_a = transform_spatial_inertia(&g_b, &t_ba);
        let v_a = t_ba.inverse().transform_twist(&v_b);
        assert_relative_eq!(kinetic_energy(&g_a, &v_a), kinetic_energy(&g_b, &v_b), epsilon = 1e-14);
    }

    // ------------------------------------------------------------ single-body dynamics

    #[test]
    fn body_wrench_is_newton_for_a_pure_translation() {
        let m = 2.5;
        let g = spatial_inertia(m, &solid_box(m, 0.3, 0.4, 0.5).unwrap()).unwrap();
        let v = Twist::new(Vector3::zeros(), Vector3::new(1.0, -2.0, 3.0));
        let vdot = Twist::new(Vector3::zeros(), Vector3::new(0.5, 0.1, -9.81));
        let f = body_wrench(&g, &v, &vdot);
        assert_relative_eq!(f.f, vdot.v * m, epsilon = 1e-15);
        assert_eq!(f.m, Vector3::zeros());
    }

    #[test]
    fn body_wrench_is_euler_for_a_rotation_about_the_centre_of_mass() {
        let i = solid_cylinder(1.2, 0.1, 0.7).unwrap();
        let g = spatial_inertia(1.2, &i).unwrap();
        let w = Vector3::new(3.0, -1.0, 2.0);
        let wdot = Vector3::new(0.2, 0.7, -1.5);
        let f = body_wrench(
            &g,
            &Twist::new(w, Vector3::zeros()),
            &Twist::new(wdot, Vector3::zeros()),
        );
        assert_relative_eq!(f.m, i * wdot + w.cross(&(i * w)), epsilon = 1e-14);
        assert_relative_eq!(f.f, Vector3::zeros(), epsilon = 1e-15);
    }

    #[test]
    fn body_wrench_at_the_centre_of_mass_is_newton_euler() {
        // MR eq. 8.26 and 8.29 combined: m = Iω̇ + ω × Iω, f = m(v̇ + ω × v)
        let (mass, i) = (0.9, solid_box(0.9, 0.2, 0.5, 0.3).unwrap());
        let g = spatial_inertia(mass, &i).unwrap();
        let v = Twist::new(Vector3::new(0.5, 1.5, -1.0), Vector3::new(0.2, -0.3, 0.8));
        let vdot = Twist::new(Vector3::new(-0.4, 0.3, 0.6), Vector3::new(1.0, 0.0, -2.0));
        let f = body_wrench(&g, &v, &vdot);
        assert_relative_eq!(f.m, i * vdot.w + v.w.cross(&(i * v.w)), epsilon = 1e-14);
        assert_relative_eq!(f.f, (vdot.v + v.w.cross(&v.v)) * mass, epsilon = 1e-14);
    }

    #[test]
    fn body_wrench_changes_frame_as_a_wrench() {
        // The same motion seen from {a}, fixed to the body: F_a = [Ad_T_ba]ᵀ F_b.
        let g_b = spatial_inertia(1.1, &solid_box(1.1, 0.2, 0.5, 0.3).unwrap()).unwrap();
        let t_ba = some_transform();
        let t_ab = t_ba.inverse();
        let v_b = Twist::new(Vector3::new(0.5, 1.5, -1.0), Vector3::new(0.2, -0.3, 0.8));
        let vdot_b = Twist::new(Vector3::new(-0.4, 0.3, 0.6), Vector3::new(1.0, 0.0, -2.0));
        let f_b = body_wrench(&g_b, &v_b, &vdot_b);
        let f_a = body_wrench(
            &transform_spatial_inertia(&g_b, &t_ba),
            &t_ab.transform_twist(&v_b),
            &t_ab.transform_twist(&vdot_b),
        );
        assert_relative_eq!(
            f_a.to_vector(),
            t_ab.transform_wrench(&f_b).to_vector(),
            epsilon = 1e-13
        );
    }

    // ------------------------------------------------------------ validity

    #[test]
    fn valid_inertias_pass() {
        for i in [
            solid_box(1.0, 0.1, 0.2, 0.3).unwrap(),
            thin_rod(1.0, 2.0).unwrap(),
            Matrix3::zeros(),
            rotate_inertia(&solid_box(1.0, 0.1, 0.2, 0.0).unwrap(), some_transform().rotation()),
        ] {
            assert!(check_rotational_inertia(&i, INERTIA_TOLERANCE).is_ok(), "{i}");
        }
    }

    #[test]
    fn an_asymmetric_inertia_is_refused() {
        let mut i = Matrix3::identity();
        i[(0, 1)] = 0.01;
        let (what, reason) = invalid_reason(check_rotational_inertia(&i, INERTIA_TOLERANCE));
        assert_eq!(what, "I");
        assert!(
            reason.contains("not symmetric") && reason.contains("1.000e-2"),
            "{reason}"
        );
    }

    #[test]
    fn an_indefinite_inertia_is_refused() {
        let i = rotate_inertia(&diag(-0.5, 2.0, 2.0), some_transform().rotation());
        let (_, reason) = invalid_reason(check_rotational_inertia(&i, INERTIA_TOLERANCE));
        assert!(
            reason.contains("positive semi-definite") && reason.contains("-5.0000"),
            "{reason}"
        );
    }

    #[test]
    fn the_triangle_inequality_is_enforced() {
        let (_, reason) = invalid_reason(check_rotational_inertia(&diag(1.0, 2.0, 3.5), INERTIA_TOLERANCE));
        assert!(
            reason.contains("triangle inequality") && reason.contains("by 5.000e-1"),
            "{reason}"
        );
        // on the boundary, within the tolerance
        assert!(check_rotational_inertia(&diag(1.0, 2.0, 3.0 + 1e-7), INERTIA_TOLERANCE).is_ok());
        assert!(check_rotational_inertia(&diag(1.0, 2.0, 3.0 + 1e-5), INERTIA_TOLERANCE).is_err());
    }

    #[test]
    fn non_finite_inertias_are_refused() {
        let mut i = Matrix3::identity();
        i[(2, 2)] = f64::NAN;
        assert!(matches!(
            check_rotational_inertia(&i, INERTIA_TOLERANCE),
            Err(Error::NonFinite { what: "I", .. })
        ));
        let mut g = Matrix6::identity();
        g[(4, 1)] = f64::INFINITY;
        assert!(matches!(
            check_spatial_inertia(&g, INERTIA_TOLERANCE),
            Err(Error::NonFinite { what: "G", .. })
        ));
    }

    fn valid_spatial() -> Matrix6<f64> {
        transform_spatial_inertia(
            &spatial_inertia(2.0, &solid_box(2.0, 0.3, 0.4, 0.5).unwrap()).unwrap(),
            &some_transform(),
        )
    }

    #[test]
    fn valid_spatial_inertias_pass() {
        assert!(check_spatial_inertia(&valid_spatial(), INERTIA_TOLERANCE).is_ok());
        // a point mass 1 m away along x, and a rod
        let point = transform_spatial_inertia(
            &spatial_inertia(3.0, &Matrix3::zeros()).unwrap(),
            &Se3::from_parts(So3::identity(), Vector3::x()),
        );
        assert!(check_spatial_inertia(&point, INERTIA_TOLERANCE).is_ok());
        let rod = spatial_inertia(1.0, &thin_rod(1.0, 1.0).unwrap()).unwrap();
        assert!(check_spatial_inertia(&rod, INERTIA_TOLERANCE).is_ok());
    }

    #[test]
    fn an_asymmetric_spatial_inertia_is_refused() {
        let mut g = valid_spatial();
        g[(0, 4)] += 0.1;
        let (what, reason) = invalid_reason(check_spatial_inertia(&g, INERTIA_TOLERANCE));
        assert_eq!(what, "G");
        assert!(reason.contains("not symmetric"), "{reason}");
    }

    #[test]
    fn a_spatial_inertia_needs_a_positive_mass() {
        let mut g = Matrix6::zeros();
        g.fixed_view_mut::<3, 3>(0, 0).copy_from(&Matrix3::identity());
        let (_, reason) = invalid_reason(check_spatial_inertia(&g, INERTIA_TOLERANCE));
        assert!(reason.contains("must be positive"), "{reason}");
        let g = Matrix6::from_diagonal(&Vector6::new(1.0, 1.0, 1.0, -1.0, -1.0, -1.0));
        let (_, reason) = invalid_reason(check_spatial_inertia(&g, INERTIA_TOLERANCE));
        assert!(reason.contains("-1.000000e0"), "{reason}");
    }

    #[test]
    fn the_mass_block_must_be_isotropic() {
        let g = Matrix6::from_diagonal(&Vector6::new(1.0, 1.0, 1.0, 1.0, 2.0, 3.0));
        let (_, reason) = invalid_reason(check_spatial_inertia(&g, INERTIA_TOLERANCE));
        assert!(
            reason.contains("m·1 (m = 2.000000e0)") && reason.contains("1.000e0"),
            "{reason}"
        );
    }

    #[test]
    fn the_off_diagonal_block_must_be_skew() {
        let mut g = valid_spatial();
        // symmetric in G, but B gets a symmetric part
        g[(0, 3)] += 0.1;
        g[(3, 0)] += 0.1;
        let (_, reason) = invalid_reason(check_spatial_inertia(&g, INERTIA_TOLERANCE));
        assert!(reason.contains("skew-symmetric"), "{reason}");
    }

    #[test]
    fn the_inertia_about_the_centre_of_mass_must_be_valid() {
        // A point mass 1 m along x from the origin needs at least m = 2 about y and z at the
        // origin; give it less.
        let m = 2.0;
        let r = Vector3::x();
        let mut g = spatial_inertia(m, &diag(0.1, 1.0, 1.0)).unwrap();
        g.fixed_view_mut::<3, 3>(0, 3).copy_from(&(skew(&r) * m));
        g.fixed_view_mut::<3, 3>(3, 0).copy_from(&(skew(&r).transpose() * m));
        let (_, reason) = invalid_reason(check_spatial_inertia(&g, INERTIA_TOLERANCE));
        assert!(
            reason.contains("centre of mass r = (1.000000e0, 0.000000e0, 0.000000e0)")
                && reason.contains("positive semi-definite"),
            "{reason}"
        );
        // With the point mass's m[r]ᵀ[r] added, I_c = diag(0.1, 1, 1) is valid; diag(0.1, 0.5, 1)
        // is not (0.1 + 0.5 < 1).
        g.fixed_view_mut::<3, 3>(0, 0)
            .copy_from(&(diag(0.1, 1.0, 1.0) + skew(&r).transpose() * skew(&r) * m));
        assert!(check_spatial_inertia(&g, INERTIA_TOLERANCE).is_ok());
        g.fixed_view_mut::<3, 3>(0, 0)
            .copy_from(&(diag(0.1, 0.5, 1.0) + skew(&r).transpose() * skew(&r) * m));
        let (_, reason) = invalid_reason(check_spatial_inertia(&g, INERTIA_TOLERANCE));
        assert!(reason.contains("triangle inequality"), "{reason}");
    }
}
