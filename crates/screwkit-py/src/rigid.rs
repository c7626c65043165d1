//! Chapter 3 bindings: `screwkit.so3` and `screwkit.se3` (and the matrix forms `screwkit.mr` uses).
//!
//! Every function takes one item or a batch with leading dimensions and returns results stacked
//! the same way. Each body only converts: items in, one core call, items out.

use crate::convert::{
    arr3, arr4, arr6, m3, m4, rotation_item, rows3, rows4, rows6, tolerance, transform_item, v3, v4, v6, Input,
};
use crate::errors::OrRaise;
use crate::items::{binary, unary, unary_bool, unary_pair, unary_scalar, Item};
use pyo3::prelude::*;
use screwkit::rigid::{self, Se3, So3, Twist, Wrench, DEFAULT_TOLERANCE, QUATERNION_TOLERANCE};

const V3: &[usize] = &[3];
const V4: &[usize] = &[4];
const V6: &[usize] = &[6];
const M3: &[usize] = &[3, 3];
const M4: &[usize] = &[4, 4];
const M6: &[usize] = &[6, 6];
const SCALAR: &[usize] = &[];

fn rotation(m: &[f64; 9], tol: f64) -> screwkit::Result<So3> {
    rotation_item("R", m, tol)
}

fn transform(m: &[f64; 16], tol: f64) -> screwkit::Result<Se3> {
    transform_item("T", m, tol)
}

// ---------------------------------------------------------------- SO(3)

/// skew(omega) -> (..., 3, 3): the skew-symmetric matrix [ω] of 3-vectors ω (MR eq. 3.30).
#[pyfunction]
pub(crate) fn so3_skew<'py>(py: Python<'py>, omega: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
    unary::<3, 9>(py, Item(omega, "omega"), V3, M3, |w| Ok(rows3(&rigid::skew(&v3(w)))))
}

/// unskew(so3mat, *, tol=1e-6) -> (..., 3): the 3-vector ω of a skew-symmetric [ω].
///
/// Raises NotSkewSymmetricError when ‖A + Aᵀ‖_F > tol.
#[pyfunction]
#[pyo3(signature = (so3mat, *, tol = DEFAULT_TOLERANCE))]
pub(crate) fn so3_unskew<'py>(py: Python<'py>, so3mat: &Bound<'py, PyAny>, tol: f64) -> PyResult<Bound<'py, PyAny>> {
    let tol = tolerance(tol)?;
    unary::<9, 3>(py, Item(so3mat, "so3mat"), M3, V3, |m| {
        Ok(arr3(&rigid::unskew_checked("so3mat", &m3(m), tol)?))
    })
}

/// exp(omega_theta) -> (..., 3, 3): the rotation of exponential coordinates ω̂θ (Rodrigues,
/// MR eq. 3.51), exact at every angle.
#[pyfunction]
pub(crate) fn so3_exp<'py>(py: Python<'py>, omega_theta: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
    unary::<3, 9>(py, Item(omega_theta, "omega_theta"), V3, M3, |w| {
        Ok(rows3(So3::exp(&v3(w)).matrix()))
    })
}

/// log(R, *, tol=1e-6) -> (..., 3): exponential coordinates ω̂θ, θ ∈ [0, π], of rotations
/// (MR §3.2.3.3), exact up to and at θ = π.
///
/// Raises NotARotationError when ‖RᵀR − I‖_F > tol or det R ≤ 0.
#[pyfunction]
#[pyo3(signature = (R, *, tol = DEFAULT_TOLERANCE))]
#[allow(non_snake_case)]
pub(crate) fn so3_log<'py>(py: Python<'py>, R: &Bound<'py, PyAny>, tol: f64) -> PyResult<Bound<'py, PyAny>> {
    let tol = tolerance(tol)?;
    unary::<9, 3>(py, Item(R, "R"), M3, V3, |m| Ok(arr3(&rotation(m, tol)?.log())))
}

/// exp_hat(so3mat, *, tol=1e-6) -> (..., 3, 3): exp([ω]) from the matrix [ω] (the book's MatrixExp3).
#[pyfunction]
#[pyo3(signature = (so3mat, *, tol = DEFAULT_TOLERANCE))]
pub(crate) fn so3_exp_hat<'py>(py: Python<'py>, so3mat: &Bound<'py, PyAny>, tol: f64) -> PyResult<Bound<'py, PyAny>> {
    let tol = tolerance(tol)?;
    unary::<9, 9>(py, Item(so3mat, "so3mat"), M3, M3, |m| {
        Ok(rows3(So3::exp(&rigid::unskew_checked("so3mat", &m3(m), tol)?).matrix()))
    })
}

/// log_hat(R, *, tol=1e-6) -> (..., 3, 3): the matrix [ω̂θ] = log R (the book's MatrixLog3).
#[pyfunction]
#[pyo3(signature = (R, *, tol = DEFAULT_TOLERANCE))]
#[allow(non_snake_case)]
pub(crate) fn so3_log_hat<'py>(py: Python<'py>, R: &Bound<'py, PyAny>, tol: f64) -> PyResult<Bound<'py, PyAny>> {
    let tol = tolerance(tol)?;
    unary::<9, 9>(py, Item(R, "R"), M3, M3, |m| {
        Ok(rows3(&rigid::skew(&rotation(m, tol)?.log())))
    })
}

/// inverse(R, *, tol=1e-6) -> (..., 3, 3): R⁻¹ = Rᵀ of rotations, checked as in log.
#[pyfunction]
#[pyo3(signature = (R, *, tol = DEFAULT_TOLERANCE))]
#[allow(non_snake_case)]
pub(crate) fn so3_inverse<'py>(py: Python<'py>, R: &Bound<'py, PyAny>, tol: f64) -> PyResult<Bound<'py, PyAny>> {
    let tol = tolerance(tol)?;
    unary::<9, 9>(py, Item(R, "R"), M3, M3, |m| {
        Ok(rows3(rotation(m, tol)?.inverse().matrix()))
    })
}

/// axis_angle(omega_theta) -> (axis (..., 3), theta (...)): unit axis and angle of exponential
/// coordinates (the book's AxisAng3). Raises ZeroVectorError for the zero vector.
#[pyfunction]
pub(crate) fn so3_axis_angle<'py>(
    py: Python<'py>,
    omega_theta: &Bound<'py, PyAny>,
) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>)> {
    unary_pair::<3, 3, 1>(
        py,
        Item(omega_theta, "omega_theta"),
        V3,
        (V3, SCALAR),
        |w| match rigid::axis_angle(&v3(w)) {
            Some((axis, theta)) => Ok((arr3(&axis), [theta])),
            None => Err(screwkit::Error::ZeroVector {
                what: "omega_theta",
                norm: 0.0,
            }),
        },
    )
}

/// is_rotation(M, *, tol=1e-6) -> bool (or bool array): ‖MᵀM − I‖_F ≤ tol and det M > 0.
#[pyfunction]
#[pyo3(signature = (M, *, tol = DEFAULT_TOLERANCE))]
#[allow(non_snake_case)]
pub(crate) fn so3_is_rotation<'py>(py: Python<'py>, M: &Bound<'py, PyAny>, tol: f64) -> PyResult<Bound<'py, PyAny>> {
    let tol = tolerance(tol)?;
    unary_bool::<9>(py, Item(M, "M"), M3, |m| Ok(rotation(m, tol).is_ok()))
}

/// project(M) -> (..., 3, 3): the nearest rotation in the Frobenius norm, also for det M < 0.
#[pyfunction]
#[allow(non_snake_case)]
pub(crate) fn so3_project<'py>(py: Python<'py>, M: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
    unary::<9, 9>(py, Item(M, "M"), M3, M3, |m| {
        Ok(rows3(So3::project("M", &m3(m))?.matrix()))
    })
}

/// distance_to_so3(M) -> float: ‖M − project(M)‖_F, the Frobenius distance to SO(3).
#[pyfunction]
#[allow(non_snake_case)]
pub(crate) fn so3_distance_to_so3<'py>(py: Python<'py>, M: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
    unary_scalar::<9>(py, Item(M, "M"), M3, |m| rigid::distance_to_so3("M", &m3(m)))
}

/// orthogonality(M) -> (..., 2): (‖MᵀM − I‖_F, det M), the book's DistanceToSO3 ingredients.
#[pyfunction]
#[allow(non_snake_case)]
pub(crate) fn so3_orthogonality<'py>(py: Python<'py>, M: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
    unary::<9, 2>(py, Item(M, "M"), M3, &[2], |m| {
        let m = m3(m);
        Ok([rigid::orthogonality_error(&m), m.determinant()])
    })
}

/// distance(R1, R2, *, tol=1e-6) -> float: the geodesic distance, the angle of R1ᵀR2 in [0, π].
#[pyfunction]
#[pyo3(signature = (R1, R2, *, tol = DEFAULT_TOLERANCE))]
#[allow(non_snake_case)]
pub(crate) fn so3_distance<'py>(
    py: Python<'py>,
    R1: &Bound<'py, PyAny>,
    R2: &Bound<'py, PyAny>,
    tol: f64,
) -> PyResult<Bound<'py, PyAny>> {
    let tol = tolerance(tol)?;
    binary::<9, 9, 1>(py, Item(R1, "R1"), Item(R2, "R2"), (M3, M3, SCALAR), |a, b| {
        Ok([So3::from_matrix("R1", &m3(a), tol)?.distance(&So3::from_matrix("R2", &m3(b), tol)?)])
    })
}

/// from_rpy(rpy) -> (..., 3, 3): R = Rot(z, yaw)·Rot(y, pitch)·Rot(x, roll) of (roll, pitch, yaw)
/// (MR App. B.2; URDF's convention).
#[pyfunction]
pub(crate) fn so3_from_rpy<'py>(py: Python<'py>, rpy: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
    unary::<3, 9>(py, Item(rpy, "rpy"), V3, M3, |a| {
        Ok(rows3(So3::from_rpy(&v3(a)).matrix()))
    })
}

/// to_rpy(R, *, tol=1e-6) -> (..., 3): (roll, pitch, yaw), pitch ∈ [−π/2, π/2]; at gimbal lock
/// yaw = 0.
#[pyfunction]
#[pyo3(signature = (R, *, tol = DEFAULT_TOLERANCE))]
#[allow(non_snake_case)]
pub(crate) fn so3_to_rpy<'py>(py: Python<'py>, R: &Bound<'py, PyAny>, tol: f64) -> PyResult<Bound<'py, PyAny>> {
    let tol = tolerance(tol)?;
    unary::<9, 3>(py, Item(R, "R"), M3, V3, |m| Ok(arr3(&rotation(m, tol)?.to_rpy())))
}

/// from_zxz(angles) -> (..., 3, 3): R = Rot(z, α)·Rot(x, β)·Rot(z, γ) (MR App. B.1).
#[pyfunction]
pub(crate) fn so3_from_zxz<'py>(py: Python<'py>, angles: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
    unary::<3, 9>(py, Item(angles, "angles"), V3, M3, |a| {
        Ok(rows3(So3::from_zxz(&v3(a)).matrix()))
    })
}

/// to_zxz(R, *, tol=1e-6) -> (..., 3): (α, β, γ), β ∈ [0, π]; at β ∈ {0, π}, α = 0.
#[pyfunction]
#[pyo3(signature = (R, *, tol = DEFAULT_TOLERANCE))]
#[allow(non_snake_case)]
pub(crate) fn so3_to_zxz<'py>(py: Python<'py>, R: &Bound<'py, PyAny>, tol: f64) -> PyResult<Bound<'py, PyAny>> {
    let tol = tolerance(tol)?;
    unary::<9, 3>(py, Item(R, "R"), M3, V3, |m| Ok(arr3(&rotation(m, tol)?.to_zxz())))
}

/// from_quaternion(q, *, tol=1e-6) -> (..., 3, 3): the rotation of unit quaternions
/// (q0, q1, q2, q3), scalar first (MR App. B.3). Raises NotAUnitQuaternionError when |‖q‖ − 1| > tol.
#[pyfunction]
#[pyo3(signature = (q, *, tol = QUATERNION_TOLERANCE))]
pub(crate) fn so3_from_quaternion<'py>(
    py: Python<'py>,
    q: &Bound<'py, PyAny>,
    tol: f64,
) -> PyResult<Bound<'py, PyAny>> {
    let tol = tolerance(tol)?;
    unary::<4, 9>(py, Item(q, "q"), V4, M3, |a| {
        Ok(rows3(So3::from_quaternion("q", &v4(a), tol)?.matrix()))
    })
}

/// to_quaternion(R, *, tol=1e-6) -> (..., 4): unit quaternions (q0, q1, q2, q3) with q0 ≥ 0.
#[pyfunction]
#[pyo3(signature = (R, *, tol = DEFAULT_TOLERANCE))]
#[allow(non_snake_case)]
pub(crate) fn so3_to_quaternion<'py>(py: Python<'py>, R: &Bound<'py, PyAny>, tol: f64) -> PyResult<Bound<'py, PyAny>> {
    let tol = tolerance(tol)?;
    unary::<9, 4>(py, Item(R, "R"), M3, V4, |m| {
        Ok(arr4(&rotation(m, tol)?.to_quaternion()))
    })
}

// ---------------------------------------------------------------- SE(3)

/// from_rp(R, p, *, tol=1e-6) -> (..., 4, 4): T = [[R, p], [0, 1]] (the book's RpToTrans).
#[pyfunction]
#[pyo3(signature = (R, p, *, tol = DEFAULT_TOLERANCE))]
#[allow(non_snake_case)]
pub(crate) fn se3_from_rp<'py>(
    py: Python<'py>,
    R: &Bound<'py, PyAny>,
    p: &Bound<'py, PyAny>,
    tol: f64,
) -> PyResult<Bound<'py, PyAny>> {
    let tol = tolerance(tol)?;
    binary::<9, 3, 16>(py, Item(R, "R"), Item(p, "p"), (M3, V3, M4), |r, p| {
        Ok(rows4(&Se3::from_parts(rotation(r, tol)?, v3(p)).to_matrix()))
    })
}

/// to_rp(T, *, tol=1e-6) -> (R (..., 3, 3), p (..., 3)) (the book's TransToRp).
#[pyfunction]
#[pyo3(signature = (T, *, tol = DEFAULT_TOLERANCE))]
#[allow(non_snake_case)]
pub(crate) fn se3_to_rp<'py>(
    py: Python<'py>,
    T: &Bound<'py, PyAny>,
    tol: f64,
) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>)> {
    let tol = tolerance(tol)?;
    unary_pair::<16, 9, 3>(py, Item(T, "T"), M4, (M3, V3), |m| {
        let t = transform(m, tol)?;
        Ok((rows3(t.rotation().matrix()), arr3(t.translation())))
    })
}

/// inverse(T, *, tol=1e-6) -> (..., 4, 4): T⁻¹ = [[Rᵀ, −Rᵀp], [0, 1]] (MR eq. 3.64).
#[pyfunction]
#[pyo3(signature = (T, *, tol = DEFAULT_TOLERANCE))]
#[allow(non_snake_case)]
pub(crate) fn se3_inverse<'py>(py: Python<'py>, T: &Bound<'py, PyAny>, tol: f64) -> PyResult<Bound<'py, PyAny>> {
    let tol = tolerance(tol)?;
    unary::<16, 16>(py, Item(T, "T"), M4, M4, |m| {
        Ok(rows4(&transform(m, tol)?.inverse().to_matrix()))
    })
}

/// hat(V) -> (..., 4, 4): the se(3) matrix [V] of twists V = (ω, v) (MR eq. 3.71).
#[pyfunction]
#[allow(non_snake_case)]
pub(crate) fn se3_hat<'py>(py: Python<'py>, V: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
    unary::<6, 16>(py, Item(V, "V"), V6, M4, |v| {
        Ok(rows4(&Twist::from_vector(&v6(v)).hat()))
    })
}

/// vee(se3mat, *, tol=1e-6) -> (..., 6): the twist (ω, v) of an se(3) matrix.
#[pyfunction]
#[pyo3(signature = (se3mat, *, tol = DEFAULT_TOLERANCE))]
pub(crate) fn se3_vee<'py>(py: Python<'py>, se3mat: &Bound<'py, PyAny>, tol: f64) -> PyResult<Bound<'py, PyAny>> {
    let tol = tolerance(tol)?;
    unary::<16, 6>(py, Item(se3mat, "se3mat"), M4, V6, |m| {
        Ok(arr6(&Twist::from_hat("se3mat", &m4(m), tol)?.to_vector()))
    })
}

/// exp(twist) -> (..., 4, 4): the motion of exponential coordinates Sθ = (ω, v) (MR eq. 3.88),
/// exact at every angle.
#[pyfunction]
pub(crate) fn se3_exp<'py>(py: Python<'py>, twist: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
    unary::<6, 16>(py, Item(twist, "twist"), V6, M4, |v| {
        Ok(rows4(&Se3::exp(&Twist::from_vector(&v6(v))).to_matrix()))
    })
}

/// log(T, *, tol=1e-6) -> (..., 6): exponential coordinates Sθ = (ω, v), ‖ω‖ ∈ [0, π]
/// (MR §3.3.3.2).
#[pyfunction]
#[pyo3(signature = (T, *, tol = DEFAULT_TOLERANCE))]
#[allow(non_snake_case)]
pub(crate) fn se3_log<'py>(py: Python<'py>, T: &Bound<'py, PyAny>, tol: f64) -> PyResult<Bound<'py, PyAny>> {
    let tol = tolerance(tol)?;
    unary::<16, 6>(py, Item(T, "T"), M4, V6, |m| {
        Ok(arr6(&transform(m, tol)?.log().to_vector()))
    })
}

/// exp_hat(se3mat, *, tol=1e-6) -> (..., 4, 4): exp([S]θ) from the se(3) matrix (the book's MatrixExp6).
#[pyfunction]
#[pyo3(signature = (se3mat, *, tol = DEFAULT_TOLERANCE))]
pub(crate) fn se3_exp_hat<'py>(py: Python<'py>, se3mat: &Bound<'py, PyAny>, tol: f64) -> PyResult<Bound<'py, PyAny>> {
    let tol = tolerance(tol)?;
    unary::<16, 16>(py, Item(se3mat, "se3mat"), M4, M4, |m| {
        Ok(rows4(&Se3::exp(&Twist::from_hat("se3mat", &m4(m), tol)?).to_matrix()))
    })
}

/// log_hat(T, *, tol=1e-6) -> (..., 4, 4): the se(3) matrix [S]θ = log T (the book's MatrixLog6).
#[pyfunction]
#[pyo3(signature = (T, *, tol = DEFAULT_TOLERANCE))]
#[allow(non_snake_case)]
pub(crate) fn se3_log_hat<'py>(py: Python<'py>, T: &Bound<'py, PyAny>, tol: f64) -> PyResult<Bound<'py, PyAny>> {
    let tol = tolerance(tol)?;
    unary::<16, 16>(py, Item(T, "T"), M4, M4, |m| Ok(rows4(&transform(m, tol)?.log().hat())))
}

/// adjoint(T, *, tol=1e-6) -> (..., 6, 6): [Ad_T] = [[R, 0], [[p]R, R]] (MR Def. 3.20).
#[pyfunction]
#[pyo3(signature = (T, *, tol = DEFAULT_TOLERANCE))]
#[allow(non_snake_case)]
pub(crate) fn se3_adjoint<'py>(py: Python<'py>, T: &Bound<'py, PyAny>, tol: f64) -> PyResult<Bound<'py, PyAny>> {
    let tol = tolerance(tol)?;
    unary::<16, 36>(py, Item(T, "T"), M4, M6, |m| Ok(rows6(&transform(m, tol)?.adjoint())))
}

/// ad(V) -> (..., 6, 6): [ad_V] = [[[ω], 0], [[v], [ω]]], the Lie bracket of twists (MR eq. 8.38).
#[pyfunction]
#[allow(non_snake_case)]
pub(crate) fn se3_ad<'py>(py: Python<'py>, V: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
    unary::<6, 36>(py, Item(V, "V"), V6, M6, |v| {
        Ok(rows6(&Twist::from_vector(&v6(v)).ad()))
    })
}

/// screw_axis(q, s, h) -> (..., 6): the screw axis (ŝ, −ŝ × q + hŝ) through q along s (normalised)
/// with pitch h (MR eq. 3.72; the book's ScrewToAxis). Raises ZeroVectorError when s = 0.
#[pyfunction]
pub(crate) fn se3_screw_axis<'py>(
    py: Python<'py>,
    q: &Bound<'py, PyAny>,
    s: &Bound<'py, PyAny>,
    h: f64,
) -> PyResult<Bound<'py, PyAny>> {
    screwkit::ensure_finite("h", &[h]).or_raise()?;
    binary::<3, 3, 6>(py, Item(q, "q"), Item(s, "s"), (V3, V3, V6), |q, s| {
        Ok(arr6(
            &rigid::ScrewAxis::from_point_direction_pitch(&v3(q), &v3(s), h)?
                .twist()
                .to_vector(),
        ))
    })
}

/// screw_axis_translation(v) -> (..., 6): the screw axis (0, v̂) of a pure translation along v.
#[pyfunction]
pub(crate) fn se3_screw_axis_translation<'py>(py: Python<'py>, v: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
    unary::<3, 6>(py, Item(v, "v"), V3, V6, |v| {
        Ok(arr6(&rigid::ScrewAxis::pure_translation(&v3(v))?.twist().to_vector()))
    })
}

/// axis_angle(twist) -> (S (..., 6), theta (...)): screw axis and distance of exponential
/// coordinates Sθ (the book's AxisAng6): θ = ‖ω‖ if ω ≠ 0, else ‖v‖. Raises ZeroVectorError for 0.
#[pyfunction]
pub(crate) fn se3_axis_angle<'py>(
    py: Python<'py>,
    twist: &Bound<'py, PyAny>,
) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>)> {
    unary_pair::<6, 6, 1>(
        py,
        Item(twist, "twist"),
        V6,
        (V6, SCALAR),
        |v| match Twist::from_vector(&v6(v)).axis_angle() {
            Some((s, theta)) => Ok((arr6(&s.twist().to_vector()), [theta])),
            None => Err(screwkit::Error::ZeroVector {
                what: "twist",
                norm: 0.0,
            }),
        },
    )
}

/// transform_twist(T_ab, V_b, *, tol=1e-6) -> (..., 6): V_a = [Ad_T_ab] V_b (MR eq. 3.83).
#[pyfunction]
#[pyo3(signature = (T_ab, V_b, *, tol = DEFAULT_TOLERANCE))]
#[allow(non_snake_case)]
pub(crate) fn se3_transform_twist<'py>(
    py: Python<'py>,
    T_ab: &Bound<'py, PyAny>,
    V_b: &Bound<'py, PyAny>,
    tol: f64,
) -> PyResult<Bound<'py, PyAny>> {
    let tol = tolerance(tol)?;
    binary::<16, 6, 6>(py, Item(T_ab, "T_ab"), Item(V_b, "V_b"), (M4, V6, V6), |t, v| {
        Ok(arr6(
            &transform(t, tol)?
                .transform_twist(&Twist::from_vector(&v6(v)))
                .to_vector(),
        ))
    })
}

/// transform_wrench(T_ab, F_b, *, tol=1e-6) -> (..., 6): F_a = [Ad_T_ba]ᵀ F_b (MR eq. 3.95),
/// wrenches ordered (m, f).
#[pyfunction]
#[pyo3(signature = (T_ab, F_b, *, tol = DEFAULT_TOLERANCE))]
#[allow(non_snake_case)]
pub(crate) fn se3_transform_wrench<'py>(
    py: Python<'py>,
    T_ab: &Bound<'py, PyAny>,
    F_b: &Bound<'py, PyAny>,
    tol: f64,
) -> PyResult<Bound<'py, PyAny>> {
    let tol = tolerance(tol)?;
    binary::<16, 6, 6>(py, Item(T_ab, "T_ab"), Item(F_b, "F_b"), (M4, V6, V6), |t, f| {
        Ok(arr6(
            &transform(t, tol)?
                .transform_wrench(&Wrench::from_vector(&v6(f)))
                .to_vector(),
        ))
    })
}

/// is_transform(M, *, tol=1e-6) -> bool (or bool array): a rotation block and a last row
/// (0, 0, 0, 1), both to tol.
#[pyfunction]
#[pyo3(signature = (M, *, tol = DEFAULT_TOLERANCE))]
#[allow(non_snake_case)]
pub(crate) fn se3_is_transform<'py>(py: Python<'py>, M: &Bound<'py, PyAny>, tol: f64) -> PyResult<Bound<'py, PyAny>> {
    let tol = tolerance(tol)?;
    unary_bool::<16>(py, Item(M, "M"), M4, |m| Ok(transform(m, tol).is_ok()))
}

/// project(M) -> (..., 4, 4): the rotation block projected onto SO(3), p kept, last row (0, 0, 0, 1).
#[pyfunction]
#[allow(non_snake_case)]
pub(crate) fn se3_project<'py>(py: Python<'py>, M: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
    unary::<16, 16>(py, Item(M, "M"), M4, M4, |m| {
        Ok(rows4(&Se3::project("M", &m4(m))?.to_matrix()))
    })
}

/// distance_to_se3(M) -> float: ‖M − project(M)‖_F, the Frobenius distance to SE(3).
#[pyfunction]
#[allow(non_snake_case)]
pub(crate) fn se3_distance_to_se3<'py>(py: Python<'py>, M: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
    unary_scalar::<16>(py, Item(M, "M"), M4, |m| rigid::distance_to_se3("M", &m4(m)))
}

/// orthogonality(M) -> (..., 2): the book's DistanceToSE3 measure and det of the rotation block.
#[pyfunction]
#[allow(non_snake_case)]
pub(crate) fn se3_orthogonality<'py>(py: Python<'py>, M: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
    unary::<16, 2>(py, Item(M, "M"), M4, &[2], |m| {
        let (e, det) = rigid::se3_orthogonality_error(&m4(m));
        Ok([e, det])
    })
}

/// normalize(V) -> array: V / ‖V‖ for an array of any shape (the book's Normalize).
/// Raises ZeroVectorError for the zero vector.
#[pyfunction]
#[allow(non_snake_case)]
pub(crate) fn normalize<'py>(py: Python<'py>, V: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
    let x = Input::new(V, "V")?;
    let out = rigid::normalize("V", &x.values()).or_raise()?;
    crate::convert::to_array(py, out, x.shape())
}

/// Adds this module's functions.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    macro_rules! add {
        ($($f:ident),* $(,)?) => { $( m.add_function(wrap_pyfunction!($f, m)?)?; )* };
    }
    add!(
        so3_skew,
        so3_unskew,
        so3_exp,
        so3_log,
        so3_exp_hat,
        so3_log_hat,
        so3_inverse,
        so3_axis_angle,
        so3_is_rotation,
        so3_project,
        so3_distance_to_so3,
        so3_orthogonality,
        so3_distance,
        so3_from_rpy,
        so3_to_rpy,
        so3_from_zxz,
        so3_to_zxz,
        so3_from_quaternion,
        so3_to_quaternion,
        se3_from_rp,
        se3_to_rp,
        se3_inverse,
        se3_hat,
        se3_vee,
        se3_exp,
        se3_log,
        se3_exp_hat,
        se3_log_hat,
        se3_adjoint,
        se3_ad,
        se3_screw_axis,
        se3_screw_axis_translation,
        se3_axis_angle,
        se3_transform_twist,
        se3_transform_wrench,
        se3_is_transform,
        se3_project,
        se3_distance_to_se3,
        se3_orthogonality,
        normalize,
    );
    m.add("DEFAULT_TOLERANCE", DEFAULT_TOLERANCE)?;
    Ok(())
}
