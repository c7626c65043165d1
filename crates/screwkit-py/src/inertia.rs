//! Chapter 8 (§8.2) bindings: `screwkit.inertia`.
//!
//! Matrix arguments take one item or a batch with leading dimensions and return results stacked
//! the same way; the closed forms take plain floats. Each body only converts: items in, one core
//! call, items out.

use crate::convert::{
    arr6, m3, rotation_item, rows3, rows6, single_matrix6, to_array, tolerance, transform_item, v3, v6, Input,
};
use crate::errors::OrRaise;
use crate::items::{binary, run, unary, Item};
use nalgebra::Matrix6;
use pyo3::prelude::*;
use screwkit::dynamics::inertia::{self, INERTIA_TOLERANCE};
use screwkit::rigid::{Twist, DEFAULT_TOLERANCE};

const V3: &[usize] = &[3];
const V6: &[usize] = &[6];
const M3: &[usize] = &[3, 3];
const M4: &[usize] = &[4, 4];
const M6: &[usize] = &[6, 6];
const SCALAR: &[usize] = &[];

fn m6(x: &[f64; 36]) -> Matrix6<f64> {
    Matrix6::from_row_slice(x)
}

/// A 3×3 result as a (3, 3) array.
fn matrix3(py: Python<'_>, i: screwkit::Result<nalgebra::Matrix3<f64>>) -> PyResult<Bound<'_, PyAny>> {
    to_array(py, rows3(&i.or_raise()?).to_vec(), M3)
}

// ---------------------------------------------------------------- closed forms

/// box(mass, a, b, c) -> (3, 3): inertia about the centre of mass of a solid box with sides a, b,
/// c along x, y, z: m/12·diag(b² + c², a² + c², a² + b²) (MR §8.2.1).
///
/// Raises ScrewkitError naming a negative or non-finite parameter.
#[pyfunction]
pub(crate) fn inertia_box(py: Python<'_>, mass: f64, a: f64, b: f64, c: f64) -> PyResult<Bound<'_, PyAny>> {
    matrix3(py, inertia::solid_box(mass, a, b, c))
}

/// cylinder(mass, radius, height) -> (3, 3): inertia about the centre of mass of a solid
/// cylinder with axis z: diag(m(3r² + h²)/12, m(3r² + h²)/12, mr²/2) (MR §8.2.1).
#[pyfunction]
pub(crate) fn inertia_cylinder(py: Python<'_>, mass: f64, radius: f64, height: f64) -> PyResult<Bound<'_, PyAny>> {
    matrix3(py, inertia::solid_cylinder(mass, radius, height))
}

/// sphere(mass, radius) -> (3, 3): inertia of a solid sphere about its centre, (2/5)mr²·1.
#[pyfunction]
pub(crate) fn inertia_sphere(py: Python<'_>, mass: f64, radius: f64) -> PyResult<Bound<'_, PyAny>> {
    matrix3(py, inertia::solid_sphere(mass, radius))
}

/// hollow_sphere(mass, radius) -> (3, 3): inertia of a thin spherical shell about its centre,
/// (2/3)mr²·1.
#[pyfunction]
pub(crate) fn inertia_hollow_sphere(py: Python<'_>, mass: f64, radius: f64) -> PyResult<Bound<'_, PyAny>> {
    matrix3(py, inertia::hollow_sphere(mass, radius))
}

/// rod(mass, length) -> (3, 3): inertia of a thin rod along x about its centre,
/// diag(0, mL²/12, mL²/12).
#[pyfunction]
pub(crate) fn inertia_rod(py: Python<'_>, mass: f64, length: f64) -> PyResult<Bound<'_, PyAny>> {
    matrix3(py, inertia::thin_rod(mass, length))
}

// ---------------------------------------------------------------- change of point and axes

/// steiner(I, mass, q) -> (..., 3, 3): Steiner's theorem I_q = I + m(qᵀq·1 − qqᵀ) (MR eq. 8.49),
/// the inertia about the point q (in the body frame at the centre of mass, axes unchanged) from
/// the inertia I about the centre of mass.
#[pyfunction]
#[allow(non_snake_case)]
pub(crate) fn inertia_steiner<'py>(
    py: Python<'py>,
    I: &Bound<'py, PyAny>,
    mass: f64,
    q: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyAny>> {
    binary::<9, 3, 9>(py, Item(I, "I"), Item(q, "q"), (M3, V3, M3), |i, q| {
        Ok(rows3(&inertia::steiner(&m3(i), mass, &v3(q))?))
    })
}

/// rotate(I, R, *, tol=1e-6) -> (..., 3, 3): I_c = Rᵀ I R (MR eq. 8.48), the inertia I given in
/// the axes of {b} expressed in the axes of {c}, with R = R_bc the orientation of {c} in {b}
/// (same point). R is checked to be a rotation to tol.
#[pyfunction]
#[pyo3(signature = (I, R, *, tol = DEFAULT_TOLERANCE))]
#[allow(non_snake_case)]
pub(crate) fn inertia_rotate<'py>(
    py: Python<'py>,
    I: &Bound<'py, PyAny>,
    R: &Bound<'py, PyAny>,
    tol: f64,
) -> PyResult<Bound<'py, PyAny>> {
    let tol = tolerance(tol)?;
    binary::<9, 9, 9>(py, Item(I, "I"), Item(R, "R"), (M3, M3, M3), |i, r| {
        let r_bc = rotation_item("R", r, tol)?;
        Ok(rows3(&inertia::rotate_inertia(&m3(i), &r_bc)))
    })
}

// ---------------------------------------------------------------- spatial inertia

/// spatial(mass, I) -> (..., 6, 6): G_b = [[I, 0], [0, m·1]] (MR eq. 8.32), in a frame at the
/// centre of mass.
#[pyfunction]
#[allow(non_snake_case)]
pub(crate) fn inertia_spatial<'py>(py: Python<'py>, mass: f64, I: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
    unary::<9, 36>(py, Item(I, "I"), M3, M6, |i| {
        Ok(rows6(&inertia::spatial_inertia(mass, &m3(i))?))
    })
}

/// transform(G_b, T_ba, *, tol=1e-6) -> (..., 6, 6): G_a = [Ad_T_ba]ᵀ G_b [Ad_T_ba]
/// (MR eq. 8.42), T_ba the configuration of {a} in {b}, checked to be in SE(3) to tol.
#[pyfunction]
#[pyo3(signature = (G_b, T_ba, *, tol = DEFAULT_TOLERANCE))]
#[allow(non_snake_case)]
pub(crate) fn inertia_transform<'py>(
    py: Python<'py>,
    G_b: &Bound<'py, PyAny>,
    T_ba: &Bound<'py, PyAny>,
    tol: f64,
) -> PyResult<Bound<'py, PyAny>> {
    let tol = tolerance(tol)?;
    binary::<36, 16, 36>(py, Item(G_b, "G_b"), Item(T_ba, "T_ba"), (M6, M4, M6), |g, t| {
        let t_ba = transform_item("T_ba", t, tol)?;
        Ok(rows6(&inertia::transform_spatial_inertia(&m6(g), &t_ba)))
    })
}

// ---------------------------------------------------------------- validity

/// check(I, *, tol=1e-6) -> None: raises ScrewkitError unless I is symmetric, positive
/// semi-definite and its principal moments satisfy λ1 + λ2 ≥ λ3, each to tol·max|I_ij|
/// (MR §8.2.1). A rod or a point mass passes.
#[pyfunction]
#[pyo3(signature = (I, *, tol = INERTIA_TOLERANCE))]
#[allow(non_snake_case)]
pub(crate) fn inertia_check(py: Python<'_>, I: &Bound<'_, PyAny>, tol: f64) -> PyResult<()> {
    let (x, tol) = (Input::new(I, "I")?, tolerance(tol)?);
    let lead = x.leading(M3)?;
    run::<9, ()>(py, &x, !lead.is_empty(), |i| {
        inertia::check_rotational_inertia(&m3(i), tol)
    })?;
    Ok(())
}

/// check_spatial(G, *, tol=1e-6) -> None: raises ScrewkitError unless
/// G = [[I_c + m[r]ᵀ[r], m[r]], [m[r]ᵀ, m·1]] with m > 0 and I_c valid as in check, all to tol
/// relative (MR eqs. 8.32, 8.42).
#[pyfunction]
#[pyo3(signature = (G, *, tol = INERTIA_TOLERANCE))]
#[allow(non_snake_case)]
pub(crate) fn inertia_check_spatial(py: Python<'_>, G: &Bound<'_, PyAny>, tol: f64) -> PyResult<()> {
    let (x, tol) = (Input::new(G, "G")?, tolerance(tol)?);
    let lead = x.leading(M6)?;
    run::<36, ()>(py, &x, !lead.is_empty(), |g| {
        inertia::check_spatial_inertia(&m6(g), tol)
    })?;
    Ok(())
}

// ---------------------------------------------------------------- single-body dynamics

/// body_wrench(G, V, Vdot) -> (..., 6): F = G V̇ − [ad_V]ᵀ G V (MR eq. 8.41), the wrench (m, f)
/// on a body of spatial inertia G (one (6, 6) matrix) with twist V and acceleration V̇ (each
/// (..., 6)), all in the same body-fixed frame.
#[pyfunction]
#[allow(non_snake_case)]
pub(crate) fn inertia_body_wrench<'py>(
    py: Python<'py>,
    G: &Bound<'py, PyAny>,
    V: &Bound<'py, PyAny>,
    Vdot: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyAny>> {
    let g = single_matrix6(&Input::new(G, "G")?)?;
    binary::<6, 6, 6>(py, Item(V, "V"), Item(Vdot, "Vdot"), (V6, V6, V6), |v, vdot| {
        let (v, vdot) = (Twist::from_vector(&v6(v)), Twist::from_vector(&v6(vdot)));
        Ok(arr6(&inertia::body_wrench(&g, &v, &vdot).to_vector()))
    })
}

/// kinetic_energy(G, V) -> float: ½ Vᵀ G V (MR eq. 8.43), G (..., 6, 6) and V (..., 6) in the
/// same frame.
#[pyfunction]
#[allow(non_snake_case)]
pub(crate) fn inertia_kinetic_energy<'py>(
    py: Python<'py>,
    G: &Bound<'py, PyAny>,
    V: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyAny>> {
    binary::<36, 6, 1>(py, Item(G, "G"), Item(V, "V"), (M6, V6, SCALAR), |g, v| {
        Ok([inertia::kinetic_energy(&m6(g), &Twist::from_vector(&v6(v)))])
    })
}

/// Adds this module's functions.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    macro_rules! add {
        ($($f:ident),* $(,)?) => { $( m.add_function(wrap_pyfunction!($f, m)?)?; )* };
    }
    add!(
        inertia_box,
        inertia_cylinder,
        inertia_sphere,
        inertia_hollow_sphere,
        inertia_rod,
        inertia_steiner,
        inertia_rotate,
        inertia_spatial,
        inertia_transform,
        inertia_check,
        inertia_check_spatial,
        inertia_body_wrench,
        inertia_kinetic_energy,
    );
    m.add("INERTIA_TOLERANCE", INERTIA_TOLERANCE)?;
    Ok(())
}
