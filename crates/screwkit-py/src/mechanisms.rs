//! Chapter 2 bindings: `screwkit.mechanisms` (joint catalogue, Grübler's formula, Pfaffian
//! constraints). Conversion only.

use crate::convert::{count, finite_vector_any, joint_letter, lie_rank_tuple, space, Callback};
use crate::errors::{OrRaise, ScrewkitError};
use pyo3::prelude::*;
use pyo3::types::{PyString, PyTuple};
use screwkit::mechanisms::{self, Space};
use screwkit::mobile::{LIE_MAX_DEPTH, LIE_RANK_TOLERANCE};

/// mechanisms_joint(letter) -> (letter, freedoms, planar constraints or None, spatial
/// constraints): one row of MR Table 2.1.
#[pyfunction]
pub(crate) fn mechanisms_joint(letter: &Bound<'_, PyAny>) -> PyResult<(char, usize, Option<usize>, Option<usize>)> {
    let s = letter
        .cast::<PyString>()
        .map_err(|_| ScrewkitError::new_err("letter: expected a one-letter string"))?;
    let j = joint_letter(&s.to_cow()?)?;
    Ok((
        j.letter(),
        j.freedoms(),
        j.constraints(Space::Planar),
        j.constraints(Space::Spatial),
    ))
}

/// mechanisms_dof(n_links, joints, space="planar") -> (dof, m, N, J, Σf): Grübler's formula
/// dof = m(N − 1 − J) + Σ f_i (MR eq. 2.4), N counting the ground; `joints` is a string of
/// letters ("RRRP"), or a sequence of letters and/or freedoms. Exact only for independent
/// constraints.
#[pyfunction]
#[pyo3(signature = (n_links, joints, space = "planar"))]
pub(crate) fn mechanisms_dof(
    n_links: &Bound<'_, PyAny>,
    joints: &Bound<'_, PyAny>,
    space: &str,
) -> PyResult<(i64, usize, usize, usize, usize)> {
    let space = self::space(space)?;
    let n = count(n_links, "n_links")?;
    let items: Vec<Bound<'_, PyAny>> = if let Ok(s) = joints.cast::<PyString>() {
        let text = s.to_cow()?.into_owned();
        text.chars()
            .filter(|c| !c.is_whitespace())
            .map(|c| PyString::new(joints.py(), &c.to_string()).into_any())
            .collect()
    } else {
        joints
            .try_iter()
            .map_err(|_| ScrewkitError::new_err("joints: expected letters or freedoms"))?
            .collect::<PyResult<_>>()?
    };
    let mut freedoms = Vec::with_capacity(items.len());
    for item in &items {
        if let Ok(s) = item.cast::<PyString>() {
            let j = joint_letter(&s.to_cow()?)?;
            if j.constraints(space).is_none() {
                // The core refuses it, saying why.
                mechanisms::dof_of_joints(n, &[j], space).or_raise()?;
            }
            freedoms.push(j.freedoms());
        } else {
            freedoms.push(count(item, "joints")?);
        }
    }
    let m = mechanisms::dof(n, &freedoms, space).or_raise()?;
    Ok((m.dof, m.m, m.n_links, m.n_joints, m.freedoms))
}

/// mechanisms_pfaffian(A, q, *, depth=3, tol=1e-5) -> (n, constraints, holonomic, nonholonomic,
/// lie): classifies the Pfaffian constraints A(q) q̇ = 0 at q (MR §2.4) by the Lie algebra of the
/// null-space vector fields; `lie` is (rank, n, rank_by_depth, vectors) or None.
#[pyfunction]
#[pyo3(name = "mechanisms_pfaffian", signature = (A, q, *, depth = None, tol = LIE_RANK_TOLERANCE))]
#[allow(non_snake_case)]
pub(crate) fn mechanisms_pfaffian<'py>(
    py: Python<'py>,
    A: &Bound<'py, PyAny>,
    q: &Bound<'py, PyAny>,
    depth: Option<&Bound<'py, PyAny>>,
    tol: f64,
) -> PyResult<Bound<'py, PyTuple>> {
    let depth = depth.map_or(Ok(LIE_MAX_DEPTH), |d| count(d, "depth"))?;
    let a = Callback::new(A, "A")?;
    let q = finite_vector_any(q, "q")?;
    let f = |x: &[f64]| a.matrix(x);
    let c = Callback::finish(&[&a], mechanisms::classify_pfaffian(&f, &q, depth, tol))?;
    let lie = c.lie.as_ref().map(|l| lie_rank_tuple(py, l)).transpose()?;
    (c.n, c.constraints, c.holonomic, c.nonholonomic, lie).into_pyobject(py)
}

/// Adds this module's functions.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(mechanisms_joint, m)?)?;
    m.add_function(wrap_pyfunction!(mechanisms_dof, m)?)?;
    m.add_function(wrap_pyfunction!(mechanisms_pfaffian, m)?)?;
    Ok(())
}
