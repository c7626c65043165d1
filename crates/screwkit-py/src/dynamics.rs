//! Chapter 8 bindings: the dynamics methods of `screwkit.Robot`, and the list-based entry points
//! `screwkit.mr` uses. Every method takes one state or a batch; inputs of shape (n,) (or (6,) for
//! a tip wrench, (3,) for gravity) pair with every row of a batch.

use crate::convert::{dmatrix, link_frame_list, screw_columns, spatial_inertias, to_array, write_rows, Input};
use crate::dispatch::{Arg, BatchFn, Method, RowFn};
use crate::errors::OrRaise;
use crate::model::PyRobot;
use nalgebra::{Matrix6, Vector3, Vector6};
use pyo3::prelude::*;
use screwkit::dynamics::DEFAULT_GRAVITY;
use screwkit::model::Robot;
use screwkit::rigid::Wrench;
use screwkit::Error;

/// The tip wrench when none is given.
const NO_WRENCH: [f64; 6] = [0.0; 6];

/// `Robot.simulate` runs its first chunk over about this many Euler steps (a few milliseconds);
/// later chunks are scaled to about 20 ms each.
const SIMULATE_FIRST_STEPS: usize = 4096;

fn g3(x: &[f64]) -> Vector3<f64> {
    Vector3::new(x[0], x[1], x[2])
}

fn wrench(x: &[f64]) -> Wrench {
    Wrench::from_vector(&Vector6::from_column_slice(x))
}

/// Splits the last axis of `flat` (…, a + b) into two arrays (…, *shape_a) and (…, *shape_b).
pub(crate) fn split<'py>(
    py: Python<'py>,
    flat: &Bound<'py, PyAny>,
    a: &[usize],
    b: &[usize],
) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>)> {
    let arr = Input::new(flat, "result")?;
    let (la, lb): (usize, usize) = (a.iter().product(), b.iter().product());
    let lead = &arr.shape()[..arr.shape().len() - 1];
    let v = arr.values();
    let rows = v.len() / (la + lb).max(1);
    let (mut va, mut vb) = (Vec::with_capacity(rows * la), Vec::with_capacity(rows * lb));
    for row in v.chunks_exact(la + lb) {
        va.extend_from_slice(&row[..la]);
        vb.extend_from_slice(&row[la..]);
    }
    let sa: Vec<usize> = lead.iter().chain(a).copied().collect();
    let sb: Vec<usize> = lead.iter().chain(b).copied().collect();
    Ok((to_array(py, va, &sa)?, to_array(py, vb, &sb)?))
}

/// The three (…, n, n) matrices of a (…, 3, n, n) result, as views of it (for one state, by
/// the first index: the cheapest way numpy has to hand out three arrays).
fn three<'py>(flat: &Bound<'py, PyAny>) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>, Bound<'py, PyAny>)> {
    use numpy::PyUntypedArrayMethods;
    let py = flat.py();
    if flat.cast::<numpy::PyUntypedArray>().is_ok_and(|a| a.ndim() == 3) {
        return Ok((flat.get_item(0)?, flat.get_item(1)?, flat.get_item(2)?));
    }
    let all = pyo3::types::PySlice::full(py);
    let at = |i: usize| flat.get_item((py.Ellipsis(), i, all.clone(), all.clone()));
    Ok((at(0)?, at(1)?, at(2)?))
}

type Three<'py> = (Bound<'py, PyAny>, Bound<'py, PyAny>, Bound<'py, PyAny>);

impl PyRobot {
    /// [`PyRobot::call`] for a result of three (…, n, n) matrices side by side: one state's three
    /// made straight from the kept result's values (in kept arrays, `fast::Spares`), a batch's
    /// as views of its result.
    fn call_three<'py, const K: usize, R: RowFn, B: BatchFn>(
        &self,
        py: Python<'py>,
        args: [Arg<'_, 'py>; K],
        method: Method<R, B>,
    ) -> PyResult<Three<'py>> {
        let n = self.inner.dof();
        let parts = |out: &[f64], spares: &mut crate::fast::Spares| {
            let (a, rest) = out.split_at(n * n);
            let (b, c) = rest.split_at(n * n);
            Ok((
                spares.array(py, a, &[n, n])?,
                spares.array(py, b, &[n, n])?,
                spares.array(py, c, &[n, n])?,
            ))
        };
        if let Some(done) = self.one_row_fast_with(&args, &method, parts) {
            return done;
        }
        three(&self.call(py, args, method)?)
    }
}

#[pymethods]
impl PyRobot {
    /// inverse_dynamics(q, dq, ddq, gravity=(0, 0, -9.81), f_tip=None) -> (..., n): joint torques
    /// τ = M(θ)θ̈ + c(θ, θ̇) + g(θ) + Jᵀ F_tip by the Newton-Euler algorithm (MR §8.3.2); F_tip is
    /// the wrench the end-effector applies, in the end-effector frame. `out=`: an array of the
    /// result's shape to write into (returned), as on every array-valued method.
    #[pyo3(signature = (q, dq, ddq, gravity = None, f_tip = None, *, out = None))]
    #[allow(clippy::too_many_arguments)]
    fn inverse_dynamics<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        dq: &Bound<'py, PyAny>,
        ddq: &Bound<'py, PyAny>,
        gravity: Option<&Bound<'py, PyAny>>,
        f_tip: Option<&Bound<'py, PyAny>>,
        out: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let n = self.inner.dof();
        let args = [
            Arg::rows(q, "q", n),
            Arg::rows(dq, "dq", n),
            Arg::rows(ddq, "ddq", n),
            Arg::shared(gravity, "gravity", &DEFAULT_GRAVITY),
            Arg::shared(f_tip, "f_tip", &NO_WRENCH),
        ];
        let method = Method::new(&[n], |r, ws, x, out| {
            r.inverse_dynamics_into(ws, x[0], x[1], x[2], &g3(x[3]), &wrench(x[4]), out)
        })
        .batch(|r, x, out| r.inverse_dynamics_batch(x[0], x[1], x[2], &g3(x[3]), &wrench(x[4]), out));
        self.call_into(py, args, method, out)
    }

    /// mass_matrix(q) -> (..., n, n): M(θ) (MR eq. 8.57), by the composite-rigid-body algorithm.
    #[pyo3(signature = (q, *, out = None))]
    fn mass_matrix<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        out: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let n = self.inner.dof();
        let method = Method::new(&[n, n], |r, ws, x, out| r.mass_matrix_into(ws, x[0], out))
            .batch(|r, x, out| r.mass_matrix_batch(x[0], out));
        self.call_into(py, [Arg::rows(q, "q", n)], method, out)
    }

    /// velocity_forces(q, dq) -> (..., n): the Coriolis and centripetal terms c(θ, θ̇).
    #[pyo3(signature = (q, dq, *, out = None))]
    fn velocity_forces<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        dq: &Bound<'py, PyAny>,
        out: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let n = self.inner.dof();
        let args = [Arg::rows(q, "q", n), Arg::rows(dq, "dq", n)];
        let method = Method::new(&[n], |r, ws, x, out| r.velocity_forces_into(ws, x[0], x[1], out))
            .batch(|r, x, out| r.velocity_forces_batch(x[0], x[1], out));
        self.call_into(py, args, method, out)
    }

    /// gravity_forces(q, gravity=(0, 0, -9.81)) -> (..., n): the gravity torques g(θ).
    #[pyo3(signature = (q, gravity = None, *, out = None))]
    fn gravity_forces<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        gravity: Option<&Bound<'py, PyAny>>,
        out: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let n = self.inner.dof();
        let args = [Arg::rows(q, "q", n), Arg::shared(gravity, "gravity", &DEFAULT_GRAVITY)];
        let method = Method::new(&[n], |r, ws, x, out| r.gravity_forces_into(ws, x[0], &g3(x[1]), out))
            .batch(|r, x, out| r.gravity_forces_batch(x[0], &g3(x[1]), out));
        self.call_into(py, args, method, out)
    }

    /// end_effector_forces(q, f_tip) -> (..., n): Jᵀ(θ) F_tip, the torques that resist a tip wrench
    /// F_tip given in the end-effector frame.
    #[pyo3(signature = (q, f_tip, *, out = None))]
    fn end_effector_forces<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        f_tip: &Bound<'py, PyAny>,
        out: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let n = self.inner.dof();
        let args = [Arg::rows(q, "q", n), Arg::shared(Some(f_tip), "f_tip", &NO_WRENCH)];
        let method = Method::new(&[n], |r, ws, x, out| {
            r.end_effector_forces_into(ws, x[0], &wrench(x[1]), out)
        })
        .batch(|r, x, out| r.end_effector_forces_batch(x[0], &wrench(x[1]), out));
        self.call_into(py, args, method, out)
    }

    /// inverse_dynamics_derivatives(q, dq, ddq, *, gravity=(0, 0, -9.81), f_tip=None) ->
    /// (dtau_dq, dtau_ddq, M), each (..., n, n): ∂τ/∂θ, ∂τ/∂θ̇ and ∂τ/∂θ̈ = M(θ) of the inverse
    /// dynamics, entry [i, k] = ∂τ_i/∂x_k, analytic in O(n²) (the Newton-Euler recursion
    /// differentiated, not differences).
    #[pyo3(signature = (q, dq, ddq, *, gravity = None, f_tip = None))]
    fn inverse_dynamics_derivatives<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        dq: &Bound<'py, PyAny>,
        ddq: &Bound<'py, PyAny>,
        gravity: Option<&Bound<'py, PyAny>>,
        f_tip: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Three<'py>> {
        let n = self.inner.dof();
        let args = [
            Arg::rows(q, "q", n),
            Arg::rows(dq, "dq", n),
            Arg::rows(ddq, "ddq", n),
            Arg::shared(gravity, "gravity", &DEFAULT_GRAVITY),
            Arg::shared(f_tip, "f_tip", &NO_WRENCH),
        ];
        let method = Method::new(&[3, n, n], move |r, ws, x, out| {
            let (a, rest) = out.split_at_mut(n * n);
            let (b, m) = rest.split_at_mut(n * n);
            r.inverse_dynamics_derivatives_into(ws, x[0], x[1], x[2], &g3(x[3]), &wrench(x[4]), a, b, m)
        });
        self.call_three(py, args, method)
    }

    /// forward_dynamics_derivatives(q, dq, tau, *, gravity=(0, 0, -9.81), f_tip=None) ->
    /// (dddq_dq, dddq_ddq, Minv), each (..., n, n): ∂θ̈/∂θ, ∂θ̈/∂θ̇ and ∂θ̈/∂τ = M⁻¹ of the
    /// forward dynamics, from ∂θ̈/∂x = −M⁻¹ ∂τ/∂x at θ̈ = FD(θ, θ̇, τ).
    #[pyo3(signature = (q, dq, tau, *, gravity = None, f_tip = None))]
    fn forward_dynamics_derivatives<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        dq: &Bound<'py, PyAny>,
        tau: &Bound<'py, PyAny>,
        gravity: Option<&Bound<'py, PyAny>>,
        f_tip: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Three<'py>> {
        let n = self.inner.dof();
        let args = [
            Arg::rows(q, "q", n),
            Arg::rows(dq, "dq", n),
            Arg::rows(tau, "tau", n),
            Arg::shared(gravity, "gravity", &DEFAULT_GRAVITY),
            Arg::shared(f_tip, "f_tip", &NO_WRENCH),
        ];
        let method = Method::new(&[3, n, n], move |r, ws, x, out| {
            let (a, rest) = out.split_at_mut(n * n);
            let (b, minv) = rest.split_at_mut(n * n);
            let mut ddq = vec![0.0; n];
            r.forward_dynamics_derivatives_into(ws, x[0], x[1], x[2], &g3(x[3]), &wrench(x[4]), &mut ddq, a, b, minv)
        });
        self.call_three(py, args, method)
    }

    /// coriolis_matrix(q, dq) -> (..., n, n): C(θ, θ̇) from the Christoffel symbols (MR eq. 8.14),
    /// with c = C θ̇ and Ṁ − 2C skew-symmetric.
    #[pyo3(signature = (q, dq, *, out = None))]
    fn coriolis_matrix<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        dq: &Bound<'py, PyAny>,
        out: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let n = self.inner.dof();
        let args = [Arg::rows(q, "q", n), Arg::rows(dq, "dq", n)];
        let method = Method::new(&[n, n], |r, ws, x, out| r.coriolis_matrix_into(ws, x[0], x[1], out));
        self.call_into(py, args, method, out)
    }

    /// christoffel(q) -> (..., n, n, n): the Christoffel symbols Γ[i, j, k] of the first kind
    /// (MR eq. 8.13), so that c_i = Σ_jk Γ[i, j, k] θ̇_j θ̇_k.
    fn christoffel<'py>(&self, py: Python<'py>, q: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        let n = self.inner.dof();
        self.per_q(py, q, &[n, n, n], |r, _, q, out| {
            for (gi, o) in r.christoffel(q)?.iter().zip(out.chunks_exact_mut(n * n)) {
                write_rows(gi, o);
            }
            Ok(())
        })
    }

    /// forward_dynamics(q, dq, tau, gravity=(0, 0, -9.81), f_tip=None) -> (..., n): θ̈ by the
    /// articulated-body algorithm, O(n).
    #[pyo3(signature = (q, dq, tau, gravity = None, f_tip = None, *, out = None))]
    #[allow(clippy::too_many_arguments)]
    fn forward_dynamics<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        dq: &Bound<'py, PyAny>,
        tau: &Bound<'py, PyAny>,
        gravity: Option<&Bound<'py, PyAny>>,
        f_tip: Option<&Bound<'py, PyAny>>,
        out: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let n = self.inner.dof();
        let args = [
            Arg::rows(q, "q", n),
            Arg::rows(dq, "dq", n),
            Arg::rows(tau, "tau", n),
            Arg::shared(gravity, "gravity", &DEFAULT_GRAVITY),
            Arg::shared(f_tip, "f_tip", &NO_WRENCH),
        ];
        let method = Method::new(&[n], |r, ws, x, out| {
            r.forward_dynamics_into(ws, x[0], x[1], x[2], &g3(x[3]), &wrench(x[4]), out)
        })
        .batch(|r, x, out| r.forward_dynamics_batch(x[0], x[1], x[2], &g3(x[3]), &wrench(x[4]), out));
        self.call_into(py, args, method, out)
    }

    /// kinetic_energy(q, dq) -> float (or (...)): ½ θ̇ᵀ M(θ) θ̇.
    fn kinetic_energy<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        dq: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let n = self.inner.dof();
        let args = [Arg::rows(q, "q", n), Arg::rows(dq, "dq", n)];
        self.call(
            py,
            args,
            Method::new(&[], |r, ws, x, out| {
                out[0] = r.kinetic_energy_into(ws, x[0], x[1])?;
                Ok(())
            })
            .batch(|r, x, out| r.kinetic_energy_batch(x[0], x[1], out)),
        )
    }

    /// potential_energy(q, gravity=(0, 0, -9.81)) -> float (or (...)): −Σ m_i gᵀ r_i, so that
    /// gravity_forces = ∂P/∂θ.
    #[pyo3(signature = (q, gravity = None))]
    fn potential_energy<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        gravity: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let n = self.inner.dof();
        let args = [Arg::rows(q, "q", n), Arg::shared(gravity, "gravity", &DEFAULT_GRAVITY)];
        self.call(
            py,
            args,
            Method::new(&[], |r, ws, x, out| {
                out[0] = r.potential_energy_into(ws, x[0], &g3(x[1]))?;
                Ok(())
            }),
        )
    }

    /// task_space_dynamics(q, dq, gravity=(0, 0, -9.81), frame="body") -> (Lambda (..., 6, 6),
    /// eta (..., 6)): F = Λ V̇ + η with F, V and J in the end-effector ("body") or the space
    /// ("space") frame (MR eq. 8.90-8.91), for a 6-joint robot; a singular Jacobian raises
    /// ScrewkitError saying so.
    #[pyo3(signature = (q, dq, gravity = None, frame = "body"))]
    fn task_space_dynamics<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        dq: &Bound<'py, PyAny>,
        gravity: Option<&Bound<'py, PyAny>>,
        frame: &str,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>)> {
        let frame = crate::convert::frame(frame)?;
        let n = self.inner.dof();
        let args = [
            Arg::rows(q, "q", n),
            Arg::rows(dq, "dq", n),
            Arg::shared(gravity, "gravity", &DEFAULT_GRAVITY),
        ];
        let method = Method::new(&[42], |r, ws, x, out| {
            let t = r.task_space_dynamics_with(ws, x[0], x[1], &g3(x[2]), frame)?;
            let lambda: Matrix6<f64> = t.lambda.transpose(); // row-major
            out[..36].copy_from_slice(lambda.as_slice());
            out[36..].copy_from_slice(t.eta.as_slice());
            Ok(())
        });
        self.call_pair(py, args, method, (&[6, 6], &[6]))
    }

    /// constrained_dynamics(q, dq, tau, A, gravity=(0, 0, -9.81), a_dot_dq=None) ->
    /// (ddq (..., n), multipliers (..., k)): motion under k Pfaffian constraints A θ̇ = 0 (MR §8.7),
    /// τ = M θ̈ + h + Aᵀλ with A θ̈ = −Ȧθ̇ (a_dot_dq, default 0). Dependent rows of A raise.
    #[pyo3(signature = (q, dq, tau, A, gravity = None, a_dot_dq = None))]
    #[allow(non_snake_case, clippy::too_many_arguments)]
    fn constrained_dynamics<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        dq: &Bound<'py, PyAny>,
        tau: &Bound<'py, PyAny>,
        A: &Bound<'py, PyAny>,
        gravity: Option<&Bound<'py, PyAny>>,
        a_dot_dq: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>)> {
        let n = self.inner.dof();
        let a = dmatrix(A, "A")?;
        let k = a.nrows();
        let no_adq = vec![0.0; k];
        // Converted first, as it always was: its conversion error comes before the others'.
        let adq = a_dot_dq.map(|x| Input::new(x, "a_dot_dq")).transpose()?;
        let args = [
            Arg::rows(q, "q", n),
            Arg::rows(dq, "dq", n),
            Arg::rows(tau, "tau", n),
            Arg::shared(gravity, "gravity", &DEFAULT_GRAVITY),
            Arg::shared_input(adq.as_ref(), "a_dot_dq", &no_adq),
        ];
        let method = Method::new(&[n + k], |r, ws, x, out| {
            let c = r.constrained_dynamics_with(
                ws,
                x[0],
                x[1],
                x[2],
                &a,
                &g3(x[3]),
                Some(&nalgebra::DVector::from_column_slice(x[4])),
            )?;
            out[..n].copy_from_slice(c.ddq.as_slice());
            out[n..].copy_from_slice(c.multipliers.as_slice());
            Ok(())
        });
        self.call_pair(py, args, method, (&[n], &[k]))
    }

    /// constraint_projections(q, A) -> (P (..., n, n), P_ddq (..., n, n)): the projections of
    /// constrained dynamics (MR eq. 8.100-8.102), each of rank n − k.
    #[allow(non_snake_case)]
    fn constraint_projections<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        A: &Bound<'py, PyAny>,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>)> {
        let n = self.inner.dof();
        let a = dmatrix(A, "A")?;
        let flat = self.per_q(py, q, &[2 * n * n], |r, ws, q, out| {
            let (p, p_ddq) = r.constraint_projections_with(ws, q, &a)?;
            write_rows(&p, &mut out[..n * n]);
            write_rows(&p_ddq, &mut out[n * n..]);
            Ok(())
        })?;
        split(py, &flat, &[n, n], &[n, n])
    }

    /// simulate(q0, dq0, taus, dt, gravity=(0, 0, -9.81), f_tips=None, substeps=1) ->
    /// (qs (N, n), dqs (N, n)): forward dynamics integrated by Euler steps (the book's
    /// ForwardDynamicsTrajectory): row 0 is the initial state; between rows i and i + 1 the torques
    /// taus[i] and tip wrenches f_tips[i] act for dt, split into `substeps` Euler steps.
    #[pyo3(signature = (q0, dq0, taus, dt, gravity = None, f_tips = None, substeps = 1))]
    #[allow(clippy::too_many_arguments)]
    fn simulate<'py>(
        &self,
        py: Python<'py>,
        q0: &Bound<'py, PyAny>,
        dq0: &Bound<'py, PyAny>,
        taus: &Bound<'py, PyAny>,
        dt: f64,
        gravity: Option<&Bound<'py, PyAny>>,
        f_tips: Option<&Bound<'py, PyAny>>,
        substeps: usize,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>)> {
        let n = self.inner.dof();
        let (q0, dq0, taus) = (
            Input::new(q0, "q0")?,
            Input::new(dq0, "dq0")?,
            Input::new(taus, "taus")?,
        );
        let g = Input::or_default(gravity, "gravity", &DEFAULT_GRAVITY)?;
        if taus.shape().len() != 2 || taus.shape()[1] != n {
            return Err(crate::errors::to_py(&Error::Shape {
                what: "taus",
                expected: format!("(N, {n})"),
                got: format!("{:?}", taus.shape()),
            }));
        }
        let rows = taus.shape()[0];
        let f = match f_tips {
            Some(f) => Input::new(f, "f_tips")?,
            None => Input::from_values("f_tips", vec![rows, 6], vec![0.0; rows * 6]),
        };
        if f.shape() != [rows, 6] {
            return Err(crate::errors::to_py(&Error::Shape {
                what: "f_tips",
                expected: format!("({rows}, 6)"),
                got: format!("{:?}", f.shape()),
            }));
        }
        if !(dt.is_finite() && dt > 0.0) || substeps == 0 {
            return Err(crate::errors::to_py(&Error::InvalidArgument {
                what: "dt",
                reason: format!("need dt > 0 and substeps ≥ 1, got dt = {dt}, substeps = {substeps}"),
            }));
        }
        let (qv, dqv, tv, fv, gv) = (q0.values(), dq0.values(), taus.values(), f.values(), g.values());
        if qv.len() != n || dqv.len() != n || gv.len() != 3 {
            return Err(crate::errors::to_py(&Error::Shape {
                what: "q0",
                expected: format!("({n},), ({n},) and gravity (3,)"),
                got: format!("{:?}, {:?}", q0.shape(), dq0.shape()),
            }));
        }
        let robot = &*self.inner;
        let g = g3(&gv);
        if rows <= 1 {
            let (qs, dqs) = robot.simulate_euler(&qv, &dqv, &tv, &fv, &g, dt, substeps).or_raise()?;
            return Ok((to_array(py, qs, &[rows, n])?, to_array(py, dqs, &[rows, n])?));
        }
        // The rows' intervals in chunks of about 20 ms with the GIL released, Ctrl-C looked for
        // between them: each chunk resumes from the state the last one ended in, with the same
        // steps in the same order, so the result equals one call of the whole table bit for bit.
        let (mut qs, mut dqs) = (Vec::with_capacity(rows * n), Vec::with_capacity(rows * n));
        qs.extend_from_slice(&qv);
        dqs.extend_from_slice(&dqv);
        let first = (SIMULATE_FIRST_STEPS / substeps).max(1);
        crate::interrupt::chunked(
            py,
            rows - 1,
            (first, 1),
            |a, b| {
                // Rows a..=b: from the state at row a, the torques of rows a..b act.
                let (q, dq) = (qs[a * n..(a + 1) * n].to_vec(), dqs[a * n..(a + 1) * n].to_vec());
                let (tau, f) = (&tv[a * n..(b + 1) * n], &fv[a * 6..(b + 1) * 6]);
                let (q_part, dq_part) = robot.simulate_euler(&q, &dq, tau, f, &g, dt, substeps)?;
                qs.extend_from_slice(&q_part[n..]);
                dqs.extend_from_slice(&dq_part[n..]);
                Ok(())
            },
            |_, _| Ok(()),
        )?;
        Ok((to_array(py, qs, &[rows, n])?, to_array(py, dqs, &[rows, n])?))
    }
}

/// robot_from_lists(Mlist, Glist, Slist) -> Robot: the book's description (the link frames, the
/// spatial inertias and the space screw axes as columns), with M = M_01⋯M_n,n+1; screws need not
/// be normalised, as in the book's library. Every call builds a new robot (`screwkit.mr` keeps
/// the last one it built, see `mr._robot`).
#[pyfunction]
#[allow(non_snake_case)]
pub(crate) fn robot_from_lists(
    Mlist: &Bound<'_, PyAny>,
    Glist: &Bound<'_, PyAny>,
    Slist: &Bound<'_, PyAny>,
) -> PyResult<PyRobot> {
    let (s, m, g) = (
        Input::new(Slist, "Slist")?,
        Input::new(Mlist, "Mlist")?,
        Input::new(Glist, "Glist")?,
    );
    Ok(PyRobot::of(std::sync::Arc::new(build_from_lists(&s, &m, &g)?)))
}

/// The shapes and values of the book's three lists (Mlist, Glist, Slist) as one call passed them,
/// for `screwkit.mr` to tell, in one pass over them, that a later call passes the same robot and
/// its robot need not be built again (`mr._robot`).
#[pyclass(frozen, module = "screwkit._core")]
pub(crate) struct ListsKey {
    shapes: Vec<usize>,
    values: Vec<f64>,
}

impl ListsKey {
    /// Each list's number of levels, then its lengths, into `shapes`; every number into `sink`.
    /// `None` when a list is not nested lists, tuples and float64 arrays of numbers, is ragged, or
    /// `sink` stops.
    fn read(lists: [&Bound<'_, PyAny>; 3], shapes: &mut Vec<usize>, sink: &mut impl crate::fast::Sink) -> Option<()> {
        let mut shape = Vec::new();
        for x in lists {
            shape.clear();
            crate::fast::flatten(x, &mut shape, sink)?;
            shapes.push(shape.len());
            shapes.extend_from_slice(&shape);
        }
        Some(())
    }
}

#[pymethods]
impl ListsKey {
    /// Whether these lists have the same shapes and the same values, bit for bit (so the robot
    /// they describe is the same).
    #[allow(non_snake_case)]
    fn same(&self, Mlist: &Bound<'_, PyAny>, Glist: &Bound<'_, PyAny>, Slist: &Bound<'_, PyAny>) -> bool {
        let mut shapes = Vec::with_capacity(self.shapes.len());
        let mut compare = crate::fast::Compare {
            kept: &self.values,
            at: 0,
        };
        ListsKey::read([Mlist, Glist, Slist], &mut shapes, &mut compare).is_some()
            && compare.at == self.values.len()
            && shapes == self.shapes
    }
}

/// lists_key(Mlist, Glist, Slist) -> ListsKey | None: the lists' shapes and values, kept to be
/// compared with a later call's (`ListsKey.same`); None when they are not nested lists, tuples
/// and float64 arrays of numbers.
#[pyfunction]
#[allow(non_snake_case)]
pub(crate) fn lists_key(
    Mlist: &Bound<'_, PyAny>,
    Glist: &Bound<'_, PyAny>,
    Slist: &Bound<'_, PyAny>,
) -> Option<ListsKey> {
    let (mut shapes, mut values) = (Vec::new(), Vec::new());
    ListsKey::read([Mlist, Glist, Slist], &mut shapes, &mut values)?;
    Some(ListsKey { shapes, values })
}

fn build_from_lists(s: &Input, m: &Input, g: &Input) -> PyResult<Robot> {
    let screws = screw_columns(s)?;
    let n = screws.len();
    let frames = link_frame_list(m, n + 1, crate::MR_TOLERANCE)?;
    let inertias = spatial_inertias(g, n)?;
    Robot::from_book_lists(frames, inertias, screws).or_raise()
}

/// euler_step(thetalist, dthetalist, ddthetalist, dt) -> (thetalist, dthetalist): one Euler step
/// (θ + dt θ̇, θ̇ + dt θ̈) (the book's EulerStep).
#[pyfunction]
pub(crate) fn euler_step<'py>(
    py: Python<'py>,
    thetalist: &Bound<'py, PyAny>,
    dthetalist: &Bound<'py, PyAny>,
    ddthetalist: &Bound<'py, PyAny>,
    dt: f64,
) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>)> {
    let (q, dq, ddq) = (
        Input::new(thetalist, "thetalist")?,
        Input::new(dthetalist, "dthetalist")?,
        Input::new(ddthetalist, "ddthetalist")?,
    );
    if q.shape().len() != 1 {
        return Err(crate::errors::to_py(&Error::Shape {
            what: "thetalist",
            expected: "(n,)".into(),
            got: format!("{:?}", q.shape()),
        }));
    }
    let (a, b) = screwkit::dynamics::euler_step(&q.values(), &dq.values(), &ddq.values(), dt).or_raise()?;
    let n = a.len();
    Ok((to_array(py, a, &[n])?, to_array(py, b, &[n])?))
}

/// Adds this module's functions (the methods are on Robot).
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(robot_from_lists, m)?)?;
    m.add_function(wrap_pyfunction!(lists_key, m)?)?;
    m.add_class::<ListsKey>()?;
    m.add_function(wrap_pyfunction!(euler_step, m)?)?;
    Ok(())
}
