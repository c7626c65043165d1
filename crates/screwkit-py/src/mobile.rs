//! Chapter 13 bindings: `screwkit.mobile` (wheeled bases, odometry, mobile manipulation, Lie
//! brackets). The capstone functions are in `capstone`, as in the core.
//!
//! Python callables become core vector fields through [`Callback`]. Everything else only
//! converts.

use crate::convert::{
    chassis_q, count, finite_array, finite_transform, finite_vector_any, lie_rank_tuple, matrix_to_array, number,
    screw_columns, se3_to_array, type_name, vector_to_array, Callback, Input,
};
use crate::errors::{OrRaise, ScrewkitError};
use nalgebra::DMatrix;
use pyo3::prelude::*;
use pyo3::types::PyTuple;
use screwkit::mobile::{self, BaseKind, MobileManipulator, Wheel, WheeledBase, LIE_MAX_DEPTH, LIE_RANK_TOLERANCE};
use screwkit::rigid::DEFAULT_TOLERANCE;

/// lie_bracket(g1, g2, q, *, step=ε^(1/3)) -> (n,): [g1, g2](q) = (∂g2/∂q) g1 − (∂g1/∂q) g2
/// (MR §13.3.2) for callables g(q) -> (n,), by central differences along the other field with
/// step `step`·max(1, ‖q‖∞); relative error ≈ 1e-10 at the default step. An exception raised by
/// a callable propagates unchanged.
#[pyfunction]
#[pyo3(signature = (g1, g2, q, *, step = None))]
pub(crate) fn mobile_lie_bracket<'py>(
    py: Python<'py>,
    g1: &Bound<'py, PyAny>,
    g2: &Bound<'py, PyAny>,
    q: &Bound<'py, PyAny>,
    step: Option<f64>,
) -> PyResult<Bound<'py, PyAny>> {
    let (a, b) = (Callback::new(g1, "g1")?, Callback::new(g2, "g2")?);
    let q = finite_vector_any(q, "q")?;
    let step = step.unwrap_or_else(|| mobile::bracket_step(1, 0.0));
    let fa = |x: &[f64]| a.field(x);
    let fb = |x: &[f64]| b.field(x);
    let r = Callback::finish(&[&a, &b], mobile::lie_bracket(&fa, &fb, &q, step))?;
    vector_to_array(py, r.as_slice())
}

/// lie_algebra_rank(fields, q, *, depth=None (3), tol=1e-5) -> (rank, n, rank_by_depth, vectors): the Lie
/// algebra rank test for the driftless system q̇ = Σ g_i(q) u_i at q (MR §13.3.2), up to `depth`
/// nested brackets (at most 3), stopping at rank n.
#[pyfunction]
#[pyo3(signature = (fields, q, *, depth = None, tol = LIE_RANK_TOLERANCE))]
pub(crate) fn mobile_lie_algebra_rank<'py>(
    py: Python<'py>,
    fields: &Bound<'py, PyAny>,
    q: &Bound<'py, PyAny>,
    depth: Option<&Bound<'py, PyAny>>,
    tol: f64,
) -> PyResult<Bound<'py, PyTuple>> {
    let depth = depth.map_or(Ok(LIE_MAX_DEPTH), |d| count(d, "depth"))?;
    let items: Vec<Bound<'py, PyAny>> = fields
        .try_iter()
        .map_err(|_| ScrewkitError::new_err("fields: expected a sequence of callables"))?
        .collect::<PyResult<_>>()?;
    let callbacks = items
        .iter()
        .map(|f| Callback::new(f, "fields"))
        .collect::<PyResult<Vec<_>>>()?;
    let q = finite_vector_any(q, "q")?;
    let closures: Vec<_> = callbacks.iter().map(|c| move |x: &[f64]| c.field(x)).collect();
    let refs: Vec<&dyn mobile::VectorField> = closures.iter().map(|c| c as &dyn mobile::VectorField).collect();
    let r = mobile::lie_algebra_rank(&refs, &q, depth, tol);
    let refs: Vec<&Callback<'_>> = callbacks.iter().collect();
    let r = Callback::finish(&refs, r)?;
    lie_rank_tuple(py, &r)
}

// ---------------------------------------------------------------- bases

/// A wheeled mobile base (MR §13.2): H(0), F = H(0)⁺, H(φ) and exact odometry. Build one with
/// `screwkit.mobile.mecanum_base`, `omni_base`, `diff_drive`, `car` or `omnidirectional`.
#[pyclass(name = "WheeledBase", module = "screwkit.mobile", frozen)]
#[derive(Clone)]
pub(crate) struct PyWheeledBase {
    inner: WheeledBase,
}

#[pymethods]
#[allow(non_snake_case)]
impl PyWheeledBase {
    /// mecanum(r, l, w): four mecanum wheels in the youBot layout (MR eq. 13.10).
    #[staticmethod]
    fn mecanum(r: &Bound<'_, PyAny>, l: &Bound<'_, PyAny>, w: &Bound<'_, PyAny>) -> PyResult<Self> {
        WheeledBase::mecanum(number(r, "r")?, number(l, "l")?, number(w, "w")?)
            .or_raise()
            .map(|inner| Self { inner })
    }

    /// omni(r, d): three omniwheels at distance d, 120° apart (MR eq. 13.9).
    #[staticmethod]
    fn omni(r: &Bound<'_, PyAny>, d: &Bound<'_, PyAny>) -> PyResult<Self> {
        WheeledBase::omni(number(r, "r")?, number(d, "d")?)
            .or_raise()
            .map(|inner| Self { inner })
    }

    /// diff_drive(r, d): wheels of radius r at (0, ±d), left then right.
    #[staticmethod]
    fn diff_drive(r: &Bound<'_, PyAny>, d: &Bound<'_, PyAny>) -> PyResult<Self> {
        WheeledBase::diff_drive(number(r, "r")?, number(d, "d")?)
            .or_raise()
            .map(|inner| Self { inner })
    }

    /// car(r, d, wheelbase, max_steer): a car-like robot driving its rear axle.
    #[staticmethod]
    fn car(
        r: &Bound<'_, PyAny>,
        d: &Bound<'_, PyAny>,
        wheelbase: &Bound<'_, PyAny>,
        max_steer: &Bound<'_, PyAny>,
    ) -> PyResult<Self> {
        let (r, d) = (number(r, "r")?, number(d, "d")?);
        WheeledBase::car(r, d, number(wheelbase, "wheelbase")?, number(max_steer, "max_steer")?)
            .or_raise()
            .map(|inner| Self { inner })
    }

    /// omnidirectional(positions, betas, gammas, radii): wheels at positions (m, 2) in {b},
    /// driving directions β (m,), roller angles γ (m,), radii (m,) (MR eq. 13.5).
    #[staticmethod]
    fn omnidirectional(
        positions: &Bound<'_, PyAny>,
        betas: &Bound<'_, PyAny>,
        gammas: &Bound<'_, PyAny>,
        radii: &Bound<'_, PyAny>,
    ) -> PyResult<Self> {
        let beta = finite_vector_any(betas, "betas")?;
        let m = beta.len();
        let p = finite_array(positions, "positions", &[m, 2])?;
        let gamma = finite_array(gammas, "gammas", &[m])?;
        let radius = finite_array(radii, "radii", &[m])?;
        let wheels = (0..m)
            .map(|i| Wheel {
                position: [p[2 * i], p[2 * i + 1]],
                beta: beta[i],
                gamma: gamma[i],
                radius: radius[i],
            })
            .collect();
        WheeledBase::omnidirectional(wheels)
            .or_raise()
            .map(|inner| Self { inner })
    }

    /// "omnidirectional", "diff_drive" or "car".
    #[getter]
    fn kind(&self) -> &'static str {
        match self.inner.kind() {
            BaseKind::DiffDrive => "diff_drive",
            BaseKind::Car { .. } => "car",
            _ => "omnidirectional",
        }
    }

    /// The number of wheels m.
    #[getter]
    fn n_wheels(&self) -> usize {
        self.inner.n_wheels()
    }

    /// H(0), (m, 3): wheel speeds u = H(0) V_b for V_b = (ω_bz, v_bx, v_by).
    #[getter]
    fn H0<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        matrix_to_array(py, self.inner.h0())
    }

    /// F = H(0)⁺, (3, m): the odometry matrix, V_b = F Δθ.
    #[getter]
    fn F<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        matrix_to_array(py, self.inner.f())
    }

    /// F6 = [0; 0; F; 0], (6, m): the chassis twist (ω, v) in SE(3).
    #[getter]
    fn F6<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        matrix_to_array(py, &self.inner.f6())
    }

    /// H(phi) -> (m, 3): u = H(φ) q̇ for q = (φ, x, y).
    fn H<'py>(&self, py: Python<'py>, phi: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        matrix_to_array(py, &self.inner.h(number(phi, "phi")?).or_raise()?)
    }

    /// odometry(q, dtheta) -> (3,): the chassis q = (φ, x, y) after wheel increments dtheta (m,),
    /// V_b = F Δθ integrated exactly on SE(2) (MR §13.4).
    fn odometry<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        dtheta: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let q = chassis_q(q)?;
        let d = finite_vector_any(dtheta, "dtheta")?;
        let out = self.inner.odometry(&q, &d).or_raise()?;
        vector_to_array(py, out.as_slice())
    }

    /// car_twist(speed, steer) -> (3,): V_b = (v tan ψ / ℓ, v, 0) of a car.
    fn car_twist<'py>(
        &self,
        py: Python<'py>,
        speed: &Bound<'py, PyAny>,
        steer: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let v = self
            .inner
            .car_twist(number(speed, "speed")?, number(steer, "steer")?)
            .or_raise()?;
        vector_to_array(py, v.as_slice())
    }

    fn __repr__(&self) -> String {
        format!(
            "WheeledBase(kind={:?}, n_wheels={})",
            self.kind(),
            self.inner.n_wheels()
        )
    }
}

// ---------------------------------------------------------------- mobile manipulator

/// A mobile manipulator (MR §13.5): a base, T_b0, the arm's M_0e and body screws (6, n), and the
/// chassis height. `screwkit.mobile.youbot()` is the course's youBot.
#[pyclass(name = "MobileManipulator", module = "screwkit.mobile", frozen)]
pub(crate) struct PyMobileManipulator {
    pub(crate) inner: MobileManipulator,
}

#[pymethods]
#[allow(non_snake_case)]
impl PyMobileManipulator {
    #[new]
    #[pyo3(signature = (base, T_b0, M_0e, B_list, chassis_height = 0.0))]
    fn new(
        base: &Bound<'_, PyAny>,
        T_b0: &Bound<'_, PyAny>,
        M_0e: &Bound<'_, PyAny>,
        B_list: &Bound<'_, PyAny>,
        chassis_height: f64,
    ) -> PyResult<Self> {
        let t_b0 = finite_transform(T_b0, "T_b0", DEFAULT_TOLERANCE)?;
        let m_0e = finite_transform(M_0e, "M_0e", DEFAULT_TOLERANCE)?;
        let b = screw_columns(&Input::new(B_list, "B_list")?)?;
        let base = base
            .cast::<PyWheeledBase>()
            .map_err(|_| ScrewkitError::new_err(format!("base: expected a WheeledBase, got {}", type_name(base))))?;
        MobileManipulator::new(base.get().inner.clone(), t_b0, m_0e, b, chassis_height)
            .or_raise()
            .map(|inner| Self { inner })
    }

    /// The wheeled base.
    #[getter]
    fn base(&self) -> PyWheeledBase {
        PyWheeledBase {
            inner: self.inner.base.clone(),
        }
    }

    /// T_b0, (4, 4).
    #[getter]
    fn T_b0<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        se3_to_array(py, &self.inner.t_b0)
    }

    /// M_0e, (4, 4).
    #[getter]
    fn M_0e<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        se3_to_array(py, &self.inner.m_0e)
    }

    /// The body screws, (6, n).
    #[getter]
    fn B_list<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let n = self.inner.n_joints();
        let mut m = DMatrix::zeros(6, n);
        for (i, b) in self.inner.b_list.iter().enumerate() {
            m.column_mut(i).copy_from(&b.to_vector());
        }
        matrix_to_array(py, &m)
    }

    /// Height of the chassis frame above the floor (m).
    #[getter]
    fn chassis_height(&self) -> f64 {
        self.inner.chassis_height
    }

    /// The number of arm joints n.
    #[getter]
    fn n_joints(&self) -> usize {
        self.inner.n_joints()
    }

    /// jacobian(theta) -> (6, m + n): J_e = [J_base J_arm] in {e} (MR §13.5).
    fn jacobian<'py>(&self, py: Python<'py>, theta: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        let t = finite_vector_any(theta, "theta")?;
        matrix_to_array(py, &self.inner.jacobian(&t).or_raise()?)
    }

    /// chassis_pose(q) -> (4, 4): T_sb(q) for q = (φ, x, y).
    fn chassis_pose<'py>(&self, py: Python<'py>, q: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        let q = chassis_q(q)?;
        se3_to_array(py, &self.inner.chassis_pose(&q).or_raise()?)
    }

    /// end_effector(q, theta) -> (4, 4): X = T_sb(q) T_b0 T_0e(θ).
    fn end_effector<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        theta: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let q = chassis_q(q)?;
        let t = finite_vector_any(theta, "theta")?;
        se3_to_array(py, &self.inner.end_effector(&q, &t).or_raise()?)
    }

    fn __repr__(&self) -> String {
        format!(
            "MobileManipulator(base={}, n_joints={})",
            self.base().__repr__(),
            self.inner.n_joints()
        )
    }
}

/// Adds this module's functions and classes.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(mobile_lie_bracket, m)?)?;
    m.add_function(wrap_pyfunction!(mobile_lie_algebra_rank, m)?)?;
    m.add_class::<PyWheeledBase>()?;
    m.add_class::<PyMobileManipulator>()?;
    m.add("LIE_RANK_TOLERANCE", LIE_RANK_TOLERANCE)?;
    m.add("LIE_MAX_DEPTH", LIE_MAX_DEPTH)?;
    Ok(())
}
