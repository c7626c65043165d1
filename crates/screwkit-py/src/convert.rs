//! Python ↔ core: every argument converter of the bindings (arrays, numbers, counts, names,
//! rigid motions, screw lists, callables) and the builders of result arrays. No math here; the
//! batch paths are in `dispatch`.
//!
//! The converters keep the exact messages the bindings have always given, which is why a few
//! near-twins exist: [`vector`] and [`finite_vector_any`] differ in the lengths they accept and
//! in checking finiteness, and the `finite_*` family (Chapter 13) reports an expected shape as
//! a list, `[4, 4]`, where the others write `(4, 4)`.

use crate::errors::{to_py, OrRaise, ScrewkitError};
use nalgebra::{DMatrix, Dim, Matrix, Matrix3, Matrix4, Matrix6, RawStorage, Vector3, Vector4, Vector6};
use numpy::{IntoPyArray, PyArray1};
use pyo3::prelude::*;
use pyo3::types::PyFloat;
use pyo3::types::{PyBool, PyInt};
use screwkit::batch;
use screwkit::dynamics::DEFAULT_GRAVITY;
use screwkit::model::{DhConvention, Frame, JointKind};
use screwkit::rigid::{Se3, So3, Twist};
use screwkit::velocity::EllipsoidPart;
use screwkit::Error;

pub(crate) use crate::input::Input;

/// A flat row-major buffer as an array of the given shape; a float for the empty shape.
pub(crate) fn to_array<'py>(py: Python<'py>, flat: Vec<f64>, shape: &[usize]) -> PyResult<Bound<'py, PyAny>> {
    if shape.is_empty() {
        return Ok(PyFloat::new(py, flat[0]).into_any());
    }
    // One array of the final shape, owning the buffer (a reshape would create a second object);
    // fixed-rank shapes for the common ranks, which numpy builds faster than dynamic ones.
    let bad = |e: numpy::ndarray::ShapeError| ScrewkitError::new_err(format!("internal shape error: {e}"));
    Ok(match *shape {
        [_] => numpy::ndarray::Array1::from_vec(flat).into_pyarray(py).into_any(),
        [a, b] => numpy::ndarray::Array2::from_shape_vec((a, b), flat)
            .map_err(bad)?
            .into_pyarray(py)
            .into_any(),
        [a, b, c] => numpy::ndarray::Array3::from_shape_vec((a, b, c), flat)
            .map_err(bad)?
            .into_pyarray(py)
            .into_any(),
        _ => numpy::ndarray::ArrayD::from_shape_vec(numpy::ndarray::IxDyn(shape), flat)
            .map_err(bad)?
            .into_pyarray(py)
            .into_any(),
    })
}

/// A row-major buffer copied into a new array of the given shape (1-D to 3-D; others as
/// [`to_array`]): numpy allocates the data itself, with no owner object for a Rust buffer.
#[inline]
pub(crate) fn slice_to_array<'py>(py: Python<'py>, flat: &[f64], shape: &[usize]) -> PyResult<Bound<'py, PyAny>> {
    use numpy::ToPyArray;
    match *shape {
        [_] => Ok(PyArray1::from_slice(py, flat).into_any()),
        [a, b] => Ok(numpy::ndarray::ArrayView2::from_shape((a, b), flat)
            .map_err(|e| ScrewkitError::new_err(format!("internal shape error: {e}")))?
            .to_pyarray(py)
            .into_any()),
        [a, b, c] => Ok(numpy::ndarray::ArrayView3::from_shape((a, b, c), flat)
            .map_err(|e| ScrewkitError::new_err(format!("internal shape error: {e}")))?
            .to_pyarray(py)
            .into_any()),
        _ => to_array(py, flat.to_vec(), shape),
    }
}

// Items arrive and leave row-major; nalgebra stores column-major.

pub(crate) fn m3(x: &[f64; 9]) -> Matrix3<f64> {
    Matrix3::from_row_slice(x)
}

pub(crate) fn m4(x: &[f64; 16]) -> Matrix4<f64> {
    Matrix4::from_row_slice(x)
}

pub(crate) fn v3(x: &[f64; 3]) -> Vector3<f64> {
    Vector3::from_column_slice(x)
}

pub(crate) fn v4(x: &[f64; 4]) -> Vector4<f64> {
    Vector4::from_column_slice(x)
}

pub(crate) fn v6(x: &[f64; 6]) -> Vector6<f64> {
    Vector6::from_column_slice(x)
}

pub(crate) fn rows3(m: &Matrix3<f64>) -> [f64; 9] {
    let t = m.transpose();
    let mut out = [0.0; 9];
    out.copy_from_slice(t.as_slice());
    out
}

pub(crate) fn rows4(m: &Matrix4<f64>) -> [f64; 16] {
    let t = m.transpose();
    let mut out = [0.0; 16];
    out.copy_from_slice(t.as_slice());
    out
}

pub(crate) fn rows6(m: &Matrix6<f64>) -> [f64; 36] {
    let t = m.transpose();
    let mut out = [0.0; 36];
    out.copy_from_slice(t.as_slice());
    out
}

pub(crate) fn arr3(v: &Vector3<f64>) -> [f64; 3] {
    [v.x, v.y, v.z]
}

pub(crate) fn arr4(v: &Vector4<f64>) -> [f64; 4] {
    [v[0], v[1], v[2], v[3]]
}

pub(crate) fn arr6(v: &Vector6<f64>) -> [f64; 6] {
    [v[0], v[1], v[2], v[3], v[4], v[5]]
}

/// A shape error for an argument, the actual shape written as a list.
pub(crate) fn shape_error(what: &'static str, expected: String, got: &[usize]) -> PyErr {
    to_py(&Error::Shape {
        what,
        expected,
        got: format!("{got:?}"),
    })
}

// ---------------------------------------------------------------- numbers and counts

/// A Python object's type name, for messages.
pub(crate) fn type_name(obj: &Bound<'_, PyAny>) -> String {
    obj.get_type()
        .name()
        .map_or_else(|_| "?".to_string(), |n| n.to_string())
}

/// A Python number as a float; anything else is a ScrewkitError naming the argument.
pub(crate) fn number(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<f64> {
    if obj.is_instance_of::<PyBool>() {
        return Err(ScrewkitError::new_err(format!("{what}: expected a number, got a bool")));
    }
    obj.extract::<f64>()
        .map_err(|_| ScrewkitError::new_err(format!("{what}: expected a number, got {}", type_name(obj))))
}

/// A Python int ≥ 0; anything else is a ScrewkitError naming the argument.
pub(crate) fn count(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<usize> {
    if obj.is_instance_of::<PyBool>() || !obj.is_instance_of::<PyInt>() {
        return Err(ScrewkitError::new_err(format!(
            "{what}: expected an int, got {}",
            type_name(obj)
        )));
    }
    obj.extract::<usize>()
        .map_err(|_| ScrewkitError::new_err(format!("{what}: expected a non-negative int")))
}

/// An integer argument (already an int) of at least `min`, as a count.
pub(crate) fn count_at_least(what: &'static str, value: i64, min: i64) -> PyResult<usize> {
    if value < min {
        return Err(to_py(&Error::InvalidArgument {
            what,
            reason: format!("expected a whole number ≥ {min}, got {value}"),
        }));
    }
    usize::try_from(value).map_err(|_| {
        to_py(&Error::InvalidArgument {
            what,
            reason: "too large".into(),
        })
    })
}

/// A tolerance argument: finite and non-negative.
pub(crate) fn tolerance(tol: f64) -> PyResult<f64> {
    if tol.is_finite() && tol >= 0.0 {
        Ok(tol)
    } else {
        Err(ScrewkitError::new_err(format!(
            "tol: must be finite and non-negative, got {tol}"
        )))
    }
}

// ---------------------------------------------------------------- names

/// `frame`: "space" or "body".
pub(crate) fn frame(frame: &str) -> PyResult<Frame> {
    match frame {
        "space" => Ok(Frame::Space),
        "body" => Ok(Frame::Body),
        _ => Err(ScrewkitError::new_err(format!(
            "frame: expected \"space\" or \"body\", got {frame:?}"
        ))),
    }
}

/// `part` of an ellipsoid: "angular", "linear" or "full".
pub(crate) fn ellipsoid_part(part: &str) -> PyResult<EllipsoidPart> {
    match part {
        "angular" => Ok(EllipsoidPart::Angular),
        "linear" => Ok(EllipsoidPart::Linear),
        "full" => Ok(EllipsoidPart::Full),
        _ => Err(ScrewkitError::new_err(format!(
            "part: expected \"angular\", \"linear\" or \"full\", got {part:?}"
        ))),
    }
}

/// A Denavit-Hartenberg `convention`: "standard" or "modified".
pub(crate) fn dh_convention(convention: &str) -> PyResult<DhConvention> {
    match convention {
        "standard" => Ok(DhConvention::Standard),
        "modified" => Ok(DhConvention::Modified),
        _ => Err(ScrewkitError::new_err(format!(
            "convention: expected \"standard\" or \"modified\", got {convention:?}"
        ))),
    }
}

/// `joint_types`, each "revolute", "continuous" or "prismatic"; `unknown` words the message for
/// a name that is none of them.
pub(crate) fn joint_kinds(
    types: Option<Vec<String>>,
    unknown: impl Fn(&str) -> String,
) -> PyResult<Option<Vec<JointKind>>> {
    types
        .map(|t| {
            t.iter()
                .map(|s| JointKind::from_name(s).ok_or_else(|| ScrewkitError::new_err(unknown(s))))
                .collect::<PyResult<Vec<_>>>()
        })
        .transpose()
}

/// An integrator by name ("euler", "semi-implicit-euler", "rk4").
pub(crate) fn integrator(name: &str) -> PyResult<screwkit::control::Integrator> {
    screwkit::control::Integrator::from_name(name).or_raise()
}

/// `space`: "planar" or "spatial".
pub(crate) fn space(space: &str) -> PyResult<screwkit::mechanisms::Space> {
    use screwkit::mechanisms::Space;
    match space {
        "planar" => Ok(Space::Planar),
        "spatial" => Ok(Space::Spatial),
        other => Err(ScrewkitError::new_err(format!(
            "space: expected \"planar\" or \"spatial\", got {other:?}"
        ))),
    }
}

/// A joint letter of MR Table 2.1 (R, P, H, C, U, S).
pub(crate) fn joint_letter(s: &str) -> PyResult<screwkit::mechanisms::JointType> {
    let mut chars = s.chars();
    match (chars.next(), chars.next()) {
        (Some(c), None) => screwkit::mechanisms::JointType::from_letter(c).or_raise(),
        _ => Err(ScrewkitError::new_err(format!(
            "joints: expected a joint letter (R, P, H, C, U, S), got {s:?}"
        ))),
    }
}

// ---------------------------------------------------------------- vectors and matrices

/// A vector of exactly n values (n = 0: any length ≥ 1), not checked finite.
pub(crate) fn vector(obj: &Bound<'_, PyAny>, what: &'static str, n: usize) -> PyResult<Vec<f64>> {
    let x = Input::new(obj, what)?;
    if x.shape().len() != 1 || (n > 0 && x.shape()[0] != n) || x.shape()[0] == 0 {
        let expected = if n > 0 {
            format!("({n},)")
        } else {
            "(n,) with n ≥ 1".into()
        };
        return Err(shape_error(what, expected, x.shape()));
    }
    Ok(x.values().into_owned())
}

/// [`vector`], checked finite (the book's thetalist, gravity, an integral).
pub(crate) fn finite_vector(obj: &Bound<'_, PyAny>, what: &'static str, n: usize) -> PyResult<Vec<f64>> {
    let v = vector(obj, what, n)?;
    screwkit::ensure_finite(what, &v).or_raise()?;
    Ok(v)
}

/// Gravity g (3,), finite; (0, 0, −9.81) when left out.
pub(crate) fn gravity(g: Option<&Bound<'_, PyAny>>) -> PyResult<Vector3<f64>> {
    match g {
        None => Ok(Vector3::from_column_slice(&DEFAULT_GRAVITY)),
        Some(g) => Ok(Vector3::from_column_slice(&finite_vector(g, "gravity", 3)?)),
    }
}

/// A number (one value) or a 1-D array, and whether it was a number.
pub(crate) fn times(t: &Bound<'_, PyAny>, what: &'static str) -> PyResult<(Vec<f64>, bool)> {
    let x = Input::new(t, what)?;
    match x.shape().len() {
        0 => Ok((x.values().into_owned(), true)),
        1 => Ok((x.values().into_owned(), false)),
        _ => Err(shape_error(what, "a number or (N,)".into(), x.shape())),
    }
}

/// A number for every one of n entries, or n values (n,).
pub(crate) fn number_or_vector(obj: &Bound<'_, PyAny>, what: &'static str, n: usize) -> PyResult<Vec<f64>> {
    let v = Input::new(obj, what)?;
    match v.shape() {
        [] => Ok(vec![v.values()[0]; n]),
        [m] if *m == n => Ok(v.values().into_owned()),
        s => Err(shape_error(what, format!("a number or ({n},)"), s)),
    }
}

/// One row (n,) or rows (steps, n), flat.
pub(crate) fn row_or_rows(obj: &Bound<'_, PyAny>, what: &'static str, n: usize) -> PyResult<Vec<f64>> {
    let v = Input::new(obj, what)?;
    match v.shape() {
        [m] if *m == n => Ok(v.values().into_owned()),
        [_, m] if *m == n => Ok(v.values().into_owned()),
        s => Err(shape_error(what, format!("({n},) or (steps, {n})"), s)),
    }
}

/// A 2-D array of `rows` (0: any) rows of `cols` (0: any, but not none) columns: (values, rows,
/// cols).
pub(crate) fn matrix(
    obj: &Bound<'_, PyAny>,
    what: &'static str,
    rows: usize,
    cols: usize,
) -> PyResult<(Vec<f64>, usize, usize)> {
    let x = Input::new(obj, what)?;
    let s = x.shape();
    if s.len() != 2 || (rows > 0 && s[0] != rows) || (cols > 0 && s[1] != cols) || s[1] == 0 {
        let r = if rows > 0 { rows.to_string() } else { "N".into() };
        let c = if cols > 0 { cols.to_string() } else { "n".into() };
        return Err(shape_error(what, format!("({r}, {c})"), s));
    }
    Ok((x.values().into_owned(), s[0], s[1]))
}

/// Any 2-D array (k, n), as a matrix.
pub(crate) fn dmatrix(obj: &Bound<'_, PyAny>, what: &'static str) -> PyResult<DMatrix<f64>> {
    let x = Input::new(obj, what)?;
    let shape = x.shape().to_vec();
    if shape.len() != 2 {
        return Err(shape_error(what, "(k, n)".into(), &shape));
    }
    Ok(DMatrix::from_row_slice(shape[0], shape[1], &x.values()))
}

/// n spatial inertias (n, 6, 6) (the book's Glist).
pub(crate) fn spatial_inertias(x: &Input, n: usize) -> PyResult<Vec<Matrix6<f64>>> {
    if x.shape() != [n, 6, 6] {
        return Err(shape_error(x.what, format!("({n}, 6, 6)"), x.shape()));
    }
    Ok(x.slice().chunks_exact(36).map(Matrix6::from_row_slice).collect())
}

/// One finite 6×6 matrix, without batch dimensions.
pub(crate) fn single_matrix6(x: &Input) -> PyResult<Matrix6<f64>> {
    let lead = x.leading(&[6, 6])?;
    if !lead.is_empty() {
        return Err(to_py(&Error::Shape {
            what: x.what,
            expected: "(6, 6): one spatial inertia".to_string(),
            got: format!("batch dimensions {lead:?}"),
        }));
    }
    let values = x.values();
    screwkit::ensure_finite(x.what, &values[..]).or_raise()?;
    Ok(Matrix6::from_row_slice(&values[..]))
}

/// A finite 1-D array of any length.
pub(crate) fn finite_vector_any(obj: &Bound<'_, PyAny>, what: &'static str) -> PyResult<Vec<f64>> {
    let x = Input::new(obj, what)?;
    if x.shape().len() != 1 {
        return Err(shape_error(what, "(n,)".into(), x.shape()));
    }
    let v = x.values().into_owned();
    screwkit::ensure_finite(what, &v).or_raise()?;
    Ok(v)
}

/// A finite array of exactly the given shape, row-major.
pub(crate) fn finite_array(obj: &Bound<'_, PyAny>, what: &'static str, shape: &[usize]) -> PyResult<Vec<f64>> {
    let x = Input::new(obj, what)?;
    if x.shape() != shape {
        return Err(shape_error(what, format!("{shape:?}"), x.shape()));
    }
    let v = x.values().into_owned();
    screwkit::ensure_finite(what, &v).or_raise()?;
    Ok(v)
}

/// A finite 6×6 matrix (a gain matrix).
pub(crate) fn finite_matrix6(obj: &Bound<'_, PyAny>, what: &'static str) -> PyResult<Matrix6<f64>> {
    Ok(Matrix6::from_row_slice(&finite_array(obj, what, &[6, 6])?))
}

/// A chassis configuration q = (φ, x, y), finite.
pub(crate) fn chassis_q(obj: &Bound<'_, PyAny>) -> PyResult<Vector3<f64>> {
    let v = finite_vector_any(obj, "q")?;
    if v.len() != 3 {
        return Err(shape_error("q", "(3,): (φ, x, y)".into(), &[v.len()]));
    }
    Ok(Vector3::new(v[0], v[1], v[2]))
}

// ---------------------------------------------------------------- rigid motions and screws

/// A rotation item, validated to `tol`.
pub(crate) fn rotation_item(what: &'static str, m: &[f64; 9], tol: f64) -> screwkit::Result<So3> {
    So3::from_matrix(what, &m3(m), tol)
}

/// A transformation item, validated to `tol`.
pub(crate) fn transform_item(what: &'static str, m: &[f64; 16], tol: f64) -> screwkit::Result<Se3> {
    Se3::from_matrix(what, &m4(m), tol)
}

/// One 4×4 transformation argument, validated to `tol`.
pub(crate) fn transform(obj: &Bound<'_, PyAny>, what: &'static str, tol: f64) -> PyResult<Se3> {
    let x = Input::new(obj, what)?;
    if x.shape() != [4, 4] {
        return Err(shape_error(what, "(4, 4)".into(), x.shape()));
    }
    let item: &[f64; 16] = x.slice().try_into().unwrap_or(&[0.0; 16]);
    transform_item(what, item, tol).or_raise()
}

/// One 4×4 transformation, checked finite as given (row-major) before it is validated to `tol`.
pub(crate) fn finite_transform(obj: &Bound<'_, PyAny>, what: &'static str, tol: f64) -> PyResult<Se3> {
    let v = finite_array(obj, what, &[4, 4])?;
    let item: [f64; 16] = v[..].try_into().unwrap_or([0.0; 16]);
    transform_item(what, &item, tol).or_raise()
}

/// `count` transformations (count, 4, 4), each validated to `tol`.
pub(crate) fn transforms(x: &Input, count: usize, tol: f64) -> PyResult<Vec<Se3>> {
    let lead = x.leading(&[4, 4])?;
    if lead != [count] {
        return Err(shape_error(x.what, format!("({count}, 4, 4)"), x.shape()));
    }
    let what = x.what;
    batch::map::<16, Se3>(what, x.slice(), true, |m| transform_item(what, m, tol)).or_raise()
}

/// The book's Mlist: exactly `count` transformations (count, 4, 4), each validated to `tol`.
pub(crate) fn link_frame_list(x: &Input, count: usize, tol: f64) -> PyResult<Vec<Se3>> {
    if x.shape() != [count, 4, 4] {
        return Err(shape_error(x.what, format!("({count}, 4, 4)"), x.shape()));
    }
    let what = x.what;
    x.slice()
        .chunks_exact(16)
        .map(|c| transform_item(what, c.try_into().unwrap_or(&[0.0; 16]), tol))
        .collect::<screwkit::Result<_>>()
        .or_raise()
}

/// Targets T_sd (4, 4) or (..., 4, 4), each validated as a rigid motion; and the leading
/// dimensions. Millions of targets take a while to validate: in chunks with the GIL released,
/// Ctrl-C checked between them.
pub(crate) fn targets(t: &Bound<'_, PyAny>) -> PyResult<(Vec<Se3>, Vec<usize>)> {
    let x = Input::new(t, "T_sd")?;
    let lead = x.leading(&[4, 4])?;
    let (values, batched) = (x.slice(), !lead.is_empty());
    let valid = |m: &[f64; 16]| transform_item("T_sd", m, screwkit::rigid::DEFAULT_TOLERANCE);
    if values.len() / 16 <= TARGETS_FIRST_CHUNK {
        return Ok((batch::map::<16, Se3>("T_sd", values, batched, valid).or_raise()?, lead));
    }
    let mut items = Vec::with_capacity(values.len() / 16);
    crate::interrupt::chunked(
        t.py(),
        values.len() / 16,
        (TARGETS_FIRST_CHUNK, 1),
        |a, b| {
            let part = &values[a * 16..b * 16];
            items.extend(batch::map::<16, Se3>("T_sd", part, batched, valid)?);
            Ok(())
        },
        |_, _| Ok(()),
    )?;
    Ok((items, lead))
}

/// The first chunk of targets to validate: a few milliseconds.
const TARGETS_FIRST_CHUNK: usize = 16_384;

/// Twists from the columns of a (6, n) array, as the book's Slist/Blist (a flat 6-vector is one
/// axis, as the book's library also accepts).
pub(crate) fn screw_columns(x: &Input) -> PyResult<Vec<Twist>> {
    let shape = if x.shape() == [6] {
        vec![6, 1]
    } else {
        x.shape().to_vec()
    };
    if shape.len() != 2 || shape[0] != 6 || shape[1] == 0 {
        return Err(to_py(&Error::Shape {
            what: x.what,
            expected: "(6, n): one screw axis per column, as the book's Slist".into(),
            got: format!("{shape:?}"),
        }));
    }
    let n = shape[1];
    let v = x.slice();
    screwkit::ensure_finite(x.what, v).or_raise()?;
    Ok((0..n)
        .map(|i| Twist::from_vector(&Vector6::from_fn(|r, _| v[r * n + i])))
        .collect())
}

pub(crate) use crate::callback::Callback;

// ---------------------------------------------------------------- results

/// Any matrix's entries, row-major.
pub(crate) fn rows_of<R: Dim, C: Dim, S: RawStorage<f64, R, C>>(m: &Matrix<f64, R, C, S>) -> Vec<f64> {
    let (rows, cols) = m.shape();
    (0..rows).flat_map(|r| (0..cols).map(move |c| m[(r, c)])).collect()
}

/// Any matrix written row-major into `out`.
pub(crate) fn write_rows<R: Dim, C: Dim, S: RawStorage<f64, R, C>>(m: &Matrix<f64, R, C, S>, out: &mut [f64]) {
    let cols = m.ncols();
    for (c, col) in m.column_iter().enumerate() {
        for (r, v) in col.iter().enumerate() {
            out[r * cols + c] = *v;
        }
    }
}

/// Any matrix as a 2-D array.
pub(crate) fn matrix_to_array<'py, R: Dim, C: Dim, S: RawStorage<f64, R, C>>(
    py: Python<'py>,
    m: &Matrix<f64, R, C, S>,
) -> PyResult<Bound<'py, PyAny>> {
    to_array(py, rows_of(m), &[m.nrows(), m.ncols()])
}

/// A vector as a 1-D array.
pub(crate) fn vector_to_array<'py>(py: Python<'py>, v: &[f64]) -> PyResult<Bound<'py, PyAny>> {
    to_array(py, v.to_vec(), &[v.len()])
}

/// A transformation's 16 entries, row-major.
pub(crate) fn rows_of_se3(t: &Se3) -> Vec<f64> {
    rows4(&t.to_matrix()).to_vec()
}

/// A transformation written row-major into `out` (16 values).
pub(crate) fn write_se3(t: &Se3, out: &mut [f64]) {
    out.copy_from_slice(&rows4(&t.to_matrix()));
}

/// A transformation as a (4, 4) array.
pub(crate) fn se3_to_array<'py>(py: Python<'py>, t: &Se3) -> PyResult<Bound<'py, PyAny>> {
    to_array(py, rows_of_se3(t), &[4, 4])
}

/// Screw axes as the columns of a (6, n) array (the book's Slist).
pub(crate) fn screws_to_array<'py>(py: Python<'py>, s: &[Twist]) -> PyResult<Bound<'py, PyAny>> {
    let n = s.len();
    let a = numpy::ndarray::Array2::from_shape_fn((6, n), |(r, c)| s[c].to_vector()[r]);
    Ok(numpy::PyArray2::from_owned_array(py, a).into_any())
}

/// A Lie algebra rank test as (rank, n, rank_by_depth, vectors).
pub(crate) fn lie_rank_tuple<'py>(
    py: Python<'py>,
    r: &screwkit::mobile::LieRank,
) -> PyResult<Bound<'py, pyo3::types::PyTuple>> {
    (r.rank, r.n, r.rank_by_depth.clone(), matrix_to_array(py, &r.vectors)?).into_pyobject(py)
}

/// One row of numbers into `out` from a 1-D float64 or float32 array of its length (any
/// strides), or a list or tuple of that many Python numbers; `None` for anything else.
#[inline(always)]
pub(crate) fn read_row(obj: &Bound<'_, PyAny>, out: &mut [f64]) -> Option<()> {
    if crate::fast::row_f64(obj, out).is_some() || crate::fast::row_sequence(obj, out).is_some() {
        return Some(());
    }
    // Lists and tuples of other numbers (numpy scalars, subclasses of float) before numpy's
    // float32 arrays: their checks are one type-flag test each, and their items are read in
    // place (numpy's typed cast asks for two dtypes first).
    if let Ok(l) = obj.cast::<pyo3::types::PyList>() {
        if l.len() != out.len() {
            return None;
        }
        for (o, item) in out.iter_mut().zip(l.iter()) {
            *o = row_number(&item)?;
        }
        return (l.len() == out.len()).then_some(());
    }
    if let Ok(t) = obj.cast::<pyo3::types::PyTuple>() {
        if t.len() != out.len() {
            return None;
        }
        for (o, item) in out.iter_mut().zip(t.iter_borrowed()) {
            *o = row_number(&item)?;
        }
        return Some(());
    }
    let x = obj.cast::<numpy::PyArray1<f32>>().ok()?;
    if numpy::PyUntypedArrayMethods::len(x) != out.len() {
        return None;
    }
    out.iter_mut()
        .zip(numpy::PyArrayMethods::to_owned_array(x))
        .for_each(|(o, v)| *o = f64::from(v));
    Some(())
}

/// One Python number of a list or tuple: a float, an int or a numpy scalar; not a bool (numpy's
/// conversion decides what those mean), `None` for anything else.
#[inline(always)]
fn row_number(item: &Bound<'_, PyAny>) -> Option<f64> {
    match item.cast::<pyo3::types::PyFloat>() {
        Ok(f) => Some(f.value()),
        Err(_) if item.is_instance_of::<pyo3::types::PyBool>() => None,
        Err(_) => item.extract::<f64>().ok(),
    }
}
