//! Chapter 4-5 bindings: `screwkit.Robot` (construction, attributes, pickling), its kinematics
//! methods, `screwkit.robots`, and the screw-list functions `screwkit.mr` uses.
//!
//! Every method that takes joints takes one vector (n,) or a batch (..., n); batches run in
//! parallel with one workspace per thread (see `dispatch`).

use crate::convert::{
    self, ellipsoid_part, finite_vector, joint_kinds, rows_of, rows_of_se3, screw_columns, screws_to_array,
    spatial_inertias, to_array, tolerance, transform, transforms, vector, write_rows, write_se3, Input,
};
use crate::dispatch::{Arg, Method};
use crate::errors::OrRaise;
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::{PyList, PyTuple};
use screwkit::model::{self, DhRow, Frame, Robot, RobotDescription, Workspace};
use screwkit::rigid::DEFAULT_TOLERANCE;
use screwkit::velocity::{EllipsoidPart, SINGULARITY_TOLERANCE};
use screwkit::Error;
use std::sync::Arc;

/// A robot: an open chain in the book's terms (MR §4.1, §8.3). Build it with
/// `Robot.from_screws`, `Robot.from_urdf`, `Robot.from_dh` or `screwkit.robots.load`.
///
/// Joint arguments take one configuration of shape (n,) or a batch (..., n); results stack
/// along the leading dimensions. Robots are immutable, pickle, and are safe to share between
/// threads.
#[pyclass(name = "Robot", module = "screwkit", frozen)]
pub(crate) struct PyRobot {
    pub(crate) inner: Arc<Robot>,
    /// A workspace and buffers kept for single calls (building a workspace costs more than a
    /// small robot's dynamics; zeroing or allocating fresh buffers, a tenth of it).
    scratch: crate::fast::TryCell<Option<Kept>>,
}

impl PyRobot {
    fn wrap(r: Robot) -> Self {
        Self::of(Arc::new(r))
    }

    /// The robot, after one `ScrewkitWarning` per doubt it was loaded with.
    fn warned(py: Python<'_>, r: Robot) -> PyResult<Self> {
        crate::errors::warn_model(py, &r)?;
        Ok(Self::wrap(r))
    }

    pub(crate) fn of(inner: Arc<Robot>) -> Self {
        PyRobot {
            inner,
            scratch: crate::fast::TryCell::new(None),
        }
    }

    /// Runs `f` with the kept workspace and buffers (the arguments' values, the result's), or
    /// fresh ones while another thread, or a call re-entered from Python, holds them.
    #[inline]
    pub(crate) fn with_kept<T>(&self, f: impl FnOnce(&mut Kept) -> T) -> T {
        self.scratch.with(|kept| match kept {
            Some(kept) => f(kept.get_or_insert_with(|| Kept::new(&self.inner))),
            None => f(&mut Kept::new(&self.inner)),
        })
    }
}

/// What a robot keeps between single calls.
pub(crate) struct Kept {
    pub(crate) ws: Workspace,
    /// The arguments' values, side by side.
    pub(crate) values: Vec<f64>,
    /// The result's values.
    pub(crate) result: Vec<f64>,
    /// Result arrays returned before, filled again once the caller has let go of them.
    pub(crate) spares: crate::fast::Spares,
}

impl Kept {
    fn new(robot: &Robot) -> Self {
        Kept {
            ws: robot.workspace(),
            values: Vec::new(),
            result: Vec::new(),
            spares: crate::fast::Spares::new(),
        }
    }
}

#[pymethods]
impl PyRobot {
    /// Robot.from_screws(M, screws, frame="space", link_frames=None, inertias=None, lower=None,
    /// upper=None, joint_types=None, names=None, link_names=None, name="robot",
    /// allow_unnormalized=False, velocity_limits=None, effort_limits=None)
    ///
    /// The book's description: home pose M (4, 4); screw axes (6, n), one per column, in the
    /// space frame (Slist) or the body frame (Blist); optionally the link frames M_{i-1,i}
    /// (n + 1, 4, 4) whose product is M (Mlist), the spatial inertias G_i (n, 6, 6) (Glist), joint
    /// limits (n,), joint types ("revolute", "continuous", "prismatic"; default from the screws),
    /// names, and the largest joint speeds and efforts (n,) (default +∞). Raises ModelError for an
    /// inconsistent description.
    #[staticmethod]
    #[pyo3(signature = (M, screws, frame = "space", link_frames = None, inertias = None, lower = None, upper = None,
                        joint_types = None, names = None, link_names = None, name = "robot", allow_unnormalized = false,
                        velocity_limits = None, effort_limits = None))]
    #[allow(non_snake_case, clippy::too_many_arguments)]
    fn from_screws(
        py: Python<'_>,
        M: &Bound<'_, PyAny>,
        screws: &Bound<'_, PyAny>,
        frame: &str,
        link_frames: Option<&Bound<'_, PyAny>>,
        inertias: Option<&Bound<'_, PyAny>>,
        lower: Option<&Bound<'_, PyAny>>,
        upper: Option<&Bound<'_, PyAny>>,
        joint_types: Option<Vec<String>>,
        names: Option<Vec<String>>,
        link_names: Option<Vec<String>>,
        name: &str,
        allow_unnormalized: bool,
        velocity_limits: Option<&Bound<'_, PyAny>>,
        effort_limits: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let home = transform(M, "M", DEFAULT_TOLERANCE)?;
        let screws = screw_columns(&Input::new(screws, "screws")?)?;
        let n = screws.len();
        let link_frames = link_frames
            .map(|x| transforms(&Input::new(x, "link_frames")?, n + 1, DEFAULT_TOLERANCE))
            .transpose()?;
        let inertias = inertias
            .map(|x| spatial_inertias(&Input::new(x, "inertias")?, n))
            .transpose()?;
        let joint_kinds = joint_kinds(joint_types, |s| {
            format!("joint_types: {s:?} is not one of \"revolute\", \"continuous\", \"prismatic\"")
        })?;
        let lower = lower.map(|x| vector(x, "lower", n)).transpose()?;
        let upper = upper.map(|x| vector(x, "upper", n)).transpose()?;
        let velocity_limits = velocity_limits.map(|x| vector(x, "velocity_limits", n)).transpose()?;
        let effort_limits = effort_limits.map(|x| vector(x, "effort_limits", n)).transpose()?;
        Robot::new(RobotDescription {
            screws,
            link_frames,
            inertias,
            joint_kinds,
            lower,
            upper,
            velocity_limits,
            effort_limits,
            joint_names: names,
            link_names,
            allow_unnormalized,
            ..RobotDescription::new(name, home, convert::frame(frame)?)
        })
        .or_raise()
        .and_then(|r| PyRobot::warned(py, r))
    }

    /// Robot.from_urdf(urdf, base=None, tip=None)
    ///
    /// The serial chain from link `base` (default: the root) to link `tip` (default: the single
    /// leaf) of a URDF, given as a path or as the XML text. Fixed joints are merged and their
    /// inertias lumped; links off the chain ride rigidly on it at their joints' zero position.
    /// Link frames sit at the links' centres of mass. Raises UrdfError naming the element at fault.
    #[staticmethod]
    #[pyo3(signature = (urdf, base = None, tip = None))]
    fn from_urdf(py: Python<'_>, urdf: &Bound<'_, PyAny>, base: Option<&str>, tip: Option<&str>) -> PyResult<Self> {
        let text: String = match urdf.extract::<String>() {
            Ok(s) if s.contains('<') => s,
            _ => {
                let path: std::path::PathBuf = urdf.extract()?;
                std::fs::read_to_string(&path).map_err(|e| {
                    // errno, message and file name, so that Python picks the OSError subclass
                    // (FileNotFoundError, PermissionError, ...) as open() would.
                    // A string reaches here only because it holds no '<', so it says so: a
                    // mistyped XML string then does not read as a missing file only.
                    let message = match urdf.extract::<String>() {
                        Ok(_) => format!(
                            "cannot read URDF: {e} (the string holds no '<', so it was read as a path to a \
                             URDF file, not as URDF XML text)"
                        ),
                        Err(_) => format!("cannot read URDF: {e}"),
                    };
                    pyo3::exceptions::PyOSError::new_err((
                        e.raw_os_error().unwrap_or(0),
                        message,
                        path.display().to_string(),
                    ))
                })?
            }
        };
        let robot = Robot::from_urdf(&text, base, tip).or_raise()?;
        PyRobot::warned(py, robot)
    }

    /// Robot.from_dh(table, convention="standard", joint_types=None, tool=None)
    ///
    /// A robot from a Denavit-Hartenberg table (MR App. C) of shape (n, 4) with columns
    /// (a, alpha, d, theta): "standard" (distal) or "modified" (Craig's, the book's; row i holds
    /// a_{i-1}, alpha_{i-1}, d_i, theta_i). theta (revolute) or d (prismatic) are the values at
    /// q = 0. `tool` (4, 4) places the end-effector in the last DH frame.
    #[staticmethod]
    #[pyo3(signature = (table, convention = "standard", joint_types = None, tool = None))]
    fn from_dh(
        py: Python<'_>,
        table: &Bound<'_, PyAny>,
        convention: &str,
        joint_types: Option<Vec<String>>,
        tool: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let x = Input::new(table, "table")?;
        let shape = x.shape();
        if shape.len() != 2 || shape[1] != 4 {
            return Err(crate::errors::to_py(&Error::Shape {
                what: "table",
                expected: "(n, 4) with columns (a, alpha, d, theta)".into(),
                got: format!("{shape:?}"),
            }));
        }
        let rows: Vec<DhRow> = x
            .values()
            .chunks_exact(4)
            .map(|r| DhRow {
                a: r[0],
                alpha: r[1],
                d: r[2],
                theta: r[3],
            })
            .collect();
        let convention = convert::dh_convention(convention)?;
        let kinds = joint_kinds(joint_types, |s| format!("joint_types: unknown type {s:?}"))?;
        let tool = tool.map(|t| transform(t, "tool", DEFAULT_TOLERANCE)).transpose()?;
        Robot::from_dh(&rows, convention, kinds, tool)
            .or_raise()
            .and_then(|r| PyRobot::warned(py, r))
    }

    /// The number of joints n.
    #[getter]
    fn dof(&self) -> usize {
        self.inner.dof()
    }

    /// The robot's name.
    #[getter]
    fn name(&self) -> &str {
        self.inner.name()
    }

    /// Joint names, a list of n strings.
    #[getter]
    fn joint_names(&self) -> Vec<String> {
        self.inner.joint_names().to_vec()
    }

    /// Names of the link frames {1}, …, {n+1} (the last is the end-effector).
    #[getter]
    fn link_names(&self) -> Vec<String> {
        self.inner.link_names().to_vec()
    }

    /// Joint types: "revolute", "continuous" or "prismatic" for each joint.
    #[getter]
    fn joint_types(&self) -> Vec<&'static str> {
        self.inner.joint_kinds().iter().map(|k| k.name()).collect()
    }

    /// Lower joint limits (n,), -inf where there is none.
    #[getter]
    fn lower<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, self.inner.lower())
    }

    /// Upper joint limits (n,), +inf where there is none.
    #[getter]
    fn upper<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, self.inner.upper())
    }

    /// The largest joint speeds |θ̇_i| (n,), rad/s or m/s; inf where there is none.
    #[getter]
    fn velocity_limits<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, self.inner.velocity_limits())
    }

    /// The largest joint efforts |τ_i| (n,), N·m or N; inf where there is none.
    #[getter]
    fn effort_limits<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, self.inner.effort_limits())
    }

    /// The home pose M of the end-effector (4, 4).
    #[getter]
    fn home<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        convert::se3_to_array(py, self.inner.home())
    }

    /// Space screw axes S_i, one per column (6, n), as the book's Slist.
    #[getter]
    fn screws_space<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        screws_to_array(py, self.inner.screws_space())
    }

    /// Body screw axes B_i, one per column (6, n), as the book's Blist.
    #[getter]
    fn screws_body<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        screws_to_array(py, self.inner.screws_body())
    }

    /// Link frames M_{i-1,i} (n + 1, 4, 4), as the book's Mlist, or None.
    #[getter]
    fn link_frames<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyAny>>> {
        self.inner
            .link_frames()
            .map(|f| to_array(py, f.iter().flat_map(rows_of_se3).collect(), &[f.len(), 4, 4]))
            .transpose()
    }

    /// Spatial inertias G_i (n, 6, 6), each in its link frame, as the book's Glist, or None.
    #[getter]
    fn inertias<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyAny>>> {
        self.inner
            .inertias()
            .map(|g| to_array(py, g.iter().flat_map(rows_of).collect(), &[g.len(), 6, 6]))
            .transpose()
    }

    /// fk(q, frame="space") -> (..., 4, 4): the end-effector pose T_sb (MR eq. 4.14 or, with
    /// frame="body", eq. 4.16). The two forms give the same pose, so both frames return the same
    /// array, computed on the compiled chain (the book's products themselves: `screwkit.mr`'s
    /// FKinSpace and FKinBody).
    #[pyo3(signature = (q, frame = "space", *, out = None))]
    fn fk<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        frame: &str,
        out: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        // Checked, then unused: the body form's pose is the space form's (eq. 4.16 = eq. 4.14).
        convert::frame(frame)?;
        let n = self.inner.dof();
        let fk = move |r: &Robot, _: &mut Workspace, x: &[&[f64]], out: &mut [f64]| -> screwkit::Result<()> {
            write_se3(&r.fk(x[0])?, out);
            Ok(())
        };
        let method = Method::new(&[4, 4], fk).batch(|r, x, out| r.fk_batch(x[0], out));
        self.call_into(py, [Arg::rows(q, "q", n)], method, out)
    }

    /// link_poses(q) -> (..., n + 1, 4, 4): the poses of the link frames {1}, …, {n+1} (the last
    /// is the end-effector; for a URDF robot the frames sit at the links' centres of mass).
    #[pyo3(signature = (q, *, out = None))]
    fn link_poses<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        out: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let n = self.inner.dof();
        let method = Method::new(&[n + 1, 4, 4], |r, _, x, out| {
            r.link_poses_each(x[0], |i, t| write_se3(t, &mut out[16 * i..16 * (i + 1)]))
        });
        self.call_into(py, [Arg::rows(q, "q", n)], method, out)
    }

    /// jacobian_derivative(q, dq, frame="space") -> (..., 6, n): J̇ = dJ/dt at (θ, θ̇) in the
    /// space or body frame, so that the tip's acceleration is V̇ = J θ̈ + J̇ θ̇ (for task-space
    /// dynamics and control).
    #[pyo3(signature = (q, dq, frame = "space", *, out = None))]
    fn jacobian_derivative<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        dq: &Bound<'py, PyAny>,
        frame: &str,
        out: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let (frame, n) = (convert::frame(frame)?, self.inner.dof());
        let method = Method::new(&[6, n], move |r, ws, x, out| {
            r.jacobian_derivative_into(ws, x[0], x[1], frame, out)
        });
        self.call_into(py, [Arg::rows(q, "q", n), Arg::rows(dq, "dq", n)], method, out)
    }

    /// fk_derivatives(q, frame="space") -> (J (..., 6, n), H (..., 6, n, n)): the first and second
    /// derivatives of the forward kinematics, the Jacobian and H[..., r, i, k] = ∂J[r, i]/∂θ_k
    /// (space: [ad_{S_k}] S_i for k < i; body: [ad_{B_i}] B_k for k > i; zero elsewhere), for
    /// Hessian-based IK.
    #[pyo3(signature = (q, frame = "space"))]
    fn fk_derivatives<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        frame: &str,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>)> {
        let (frame, n) = (convert::frame(frame)?, self.inner.dof());
        let method = Method::new(&[6 * n + 6 * n * n], move |r, ws, x, out| {
            let (j, h) = out.split_at_mut(6 * n);
            r.fk_derivatives_into(ws, x[0], frame, j, h)
        });
        self.call_pair(py, [Arg::rows(q, "q", n)], method, (&[6, n], &[6, n, n]))
    }

    /// jacobian(q, frame="space") -> (..., 6, n): the space Jacobian J_s (MR eq. 5.11) or the
    /// body Jacobian J_b (eq. 5.18); rows are (ω, v).
    #[pyo3(signature = (q, frame = "space", *, out = None))]
    fn jacobian<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        frame: &str,
        out: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let (frame, n) = (convert::frame(frame)?, self.inner.dof());
        let method = Method::new(&[6, n], move |r, ws, x, out| {
            write_rows(r.jacobian_into(ws, x[0], frame)?, out);
            Ok(())
        })
        .batch(move |r, x, out| r.jacobian_batch(x[0], frame, out));
        self.call_into(py, [Arg::rows(q, "q", n)], method, out)
    }

    /// joint_torques(q, wrench, frame="space") -> (..., n): τ = Jᵀ F (MR eq. 5.26), the torques
    /// that balance a wrench F = (m, f) applied by the end-effector, in the same frame as J: one
    /// wrench for every state, or one per state of a batch.
    #[pyo3(signature = (q, wrench, frame = "space"))]
    fn joint_torques<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        wrench: &Bound<'py, PyAny>,
        frame: &str,
    ) -> PyResult<Bound<'py, PyAny>> {
        let (frame, n) = (convert::frame(frame)?, self.inner.dof());
        let method = Method::new(&[n], move |r, ws, x, out| {
            r.joint_torques_into(ws, x[0], &nalgebra::Vector6::from_column_slice(x[1]), frame, out)
        });
        self.call(
            py,
            [Arg::rows(q, "q", n), Arg::shared(Some(wrench), "wrench", &[0.0; 6])],
            method,
        )
    }

    /// is_singular(q, tol=1e-6) -> bool (or bool array): the Jacobian's smallest singular value
    /// is below tol (MR §5.3).
    #[pyo3(signature = (q, tol = SINGULARITY_TOLERANCE))]
    fn is_singular<'py>(&self, py: Python<'py>, q: &Bound<'py, PyAny>, tol: f64) -> PyResult<Bound<'py, PyAny>> {
        let tol = tolerance(tol)?;
        let out = self.per_q(py, q, &[], move |r, ws, q, out| {
            out[0] = if r.is_singular_with(ws, q, tol)? { 1.0 } else { 0.0 };
            Ok(())
        })?;
        out.call_method1("__gt__", (0.5,))
    }

    /// manipulability(q, part="linear", frame="body") -> Ellipsoid: the manipulability ellipsoid
    /// of A = J Jᵀ for the angular, linear or full rows of J (MR §5.4): principal axes, semi-axis
    /// lengths √λ, and μ1 (isotropy), μ2 (condition number), μ3 (volume). For a batch the fields
    /// stack along the leading dimensions.
    #[pyo3(signature = (q, part = "linear", frame = "body"))]
    fn manipulability<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        part: &str,
        frame: &str,
    ) -> PyResult<Bound<'py, PyAny>> {
        self.ellipsoid(py, q, part, frame, false)
    }

    /// force_ellipsoid(q, part="linear", frame="body") -> Ellipsoid: of B = (J Jᵀ)⁻¹ (MR §5.4):
    /// the same axes, lengths 1/√λ (inf along a singular direction).
    #[pyo3(signature = (q, part = "linear", frame = "body"))]
    fn force_ellipsoid<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        part: &str,
        frame: &str,
    ) -> PyResult<Bound<'py, PyAny>> {
        self.ellipsoid(py, q, part, frame, true)
    }

    fn __repr__(&self) -> String {
        let r = &*self.inner;
        let joints: Vec<String> = r
            .joint_names()
            .iter()
            .zip(r.joint_kinds())
            .zip(r.lower().iter().zip(r.upper()))
            .map(|((n, k), (lo, hi))| format!("  {n} ({}, [{lo:.4}, {hi:.4}])", k.name()))
            .collect();
        format!(
            "Robot {:?}: {} joints, dynamics {}\n{}",
            r.name(),
            r.dof(),
            if r.inertias().is_some() { "yes" } else { "no" },
            joints.join("\n")
        )
    }

    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyTuple>> {
        let py = slf.py();
        let r = &slf.get().inner;
        let from_screws = py.get_type::<PyRobot>().getattr("from_screws")?;
        // from_screws's arguments, in order.
        let args: Vec<Bound<'py, PyAny>> = vec![
            slf.getattr("home")?,
            slf.getattr("screws_space")?,
            "space".into_pyobject(py)?.into_any(),
            slf.getattr("link_frames")?,
            slf.getattr("inertias")?,
            slf.getattr("lower")?,
            slf.getattr("upper")?,
            slf.getattr("joint_types")?,
            PyList::new(py, r.joint_names())?.into_any(),
            PyList::new(py, r.link_names())?.into_any(),
            r.name().into_pyobject(py)?.into_any(),
            pyo3::types::PyBool::new(py, true).to_owned().into_any(),
            slf.getattr("velocity_limits")?,
            slf.getattr("effort_limits")?,
        ];
        PyTuple::new(py, [from_screws.into_any(), PyTuple::new(py, args)?.into_any()])
    }
}

impl PyRobot {
    fn ellipsoid<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        part: &str,
        frame: &str,
        force: bool,
    ) -> PyResult<Bound<'py, PyAny>> {
        let (part, frame) = (ellipsoid_part(part)?, convert::frame(frame)?);
        let k = if part == EllipsoidPart::Full { 6 } else { 3 };
        // One flat row per configuration: axes (k·k), lengths (k), μ1, μ2, μ3.
        let method = Method::new(&[k * k + k + 3], move |r, ws, x, out| {
            let e = r.ellipsoid_with(ws, x[0], part, frame, force)?;
            let mut row = rows_of(&e.axes);
            row.extend(e.lengths.iter());
            row.extend([e.isotropy, e.condition, e.volume]);
            out.copy_from_slice(&row);
            Ok(())
        });
        // The Python class, looked up once (an import costs about a microsecond).
        static ELLIPSOID: pyo3::sync::PyOnceLock<Py<PyAny>> = pyo3::sync::PyOnceLock::new();
        let ellipsoid = ELLIPSOID.import(py, "screwkit._ellipsoid", "Ellipsoid")?;
        let args = [Arg::rows(q, "q", self.inner.dof())];
        // One configuration: the fields made here (numpy's slicing in `_from_flat` costs more
        // than the ellipsoid itself).
        let single = self.one_row_fast_with(&args, &method, |out, spares| {
            let (axes, rest) = out.split_at(k * k);
            let (lengths, mu) = rest.split_at(k);
            let fields = (
                spares.array(py, axes, &[k, k])?,
                spares.array(py, lengths, &[k])?,
                mu[0],
                mu[1],
                mu[2],
            );
            ellipsoid.call1(fields)
        });
        if let Some(done) = single {
            return done;
        }
        ellipsoid.call_method1("_from_flat", (self.call(py, args, method)?, k))
    }
}

/// load_robot(name) -> Robot: a built-in robot (see robot_names()).
#[pyfunction]
pub(crate) fn load_robot(name: &str) -> PyResult<PyRobot> {
    model::load(name).map(PyRobot::wrap).or_raise()
}

/// robot_names() -> list[str]: the built-in robots.
#[pyfunction]
pub(crate) fn robot_names() -> Vec<&'static str> {
    model::names().to_vec()
}

// ------------------------------------------------------------ screw-list functions (screwkit.mr)

/// fk_screws(M, screws, thetalist, frame="space", *, tol=1e-6) -> (4, 4): the product of
/// exponentials for any screw list (6, n) (the book's FKinSpace / FKinBody).
#[pyfunction]
#[pyo3(signature = (M, screws, thetalist, frame = "space", *, tol = DEFAULT_TOLERANCE))]
#[allow(non_snake_case)]
pub(crate) fn fk_screws<'py>(
    py: Python<'py>,
    M: &Bound<'py, PyAny>,
    screws: &Bound<'py, PyAny>,
    thetalist: &Bound<'py, PyAny>,
    frame: &str,
    tol: f64,
) -> PyResult<Bound<'py, PyAny>> {
    let (home, s) = (
        transform(M, "M", tolerance(tol)?)?,
        screw_columns(&Input::new(screws, "screws")?)?,
    );
    let q = finite_vector(thetalist, "thetalist", s.len())?;
    let t = match convert::frame(frame)? {
        Frame::Space => screwkit::fk::fk_space(&home, &s, &q),
        Frame::Body => screwkit::fk::fk_body(&home, &s, &q),
    };
    convert::se3_to_array(py, &t)
}

/// jacobian_screws(screws, thetalist, frame="space") -> (6, n): the Jacobian of any screw list
/// (the book's JacobianSpace / JacobianBody).
#[pyfunction]
#[pyo3(signature = (screws, thetalist, frame = "space"))]
pub(crate) fn jacobian_screws<'py>(
    py: Python<'py>,
    screws: &Bound<'py, PyAny>,
    thetalist: &Bound<'py, PyAny>,
    frame: &str,
) -> PyResult<Bound<'py, PyAny>> {
    let s = screw_columns(&Input::new(screws, "screws")?)?;
    let q = finite_vector(thetalist, "thetalist", s.len())?;
    let mut j = nalgebra::Matrix6xX::zeros(s.len());
    match convert::frame(frame)? {
        Frame::Space => screwkit::velocity::jacobian_space_into(&s, &q, &mut j),
        Frame::Body => screwkit::velocity::jacobian_body_into(&s, &q, &mut j),
    }
    to_array(py, rows_of(&j), &[6, s.len()])
}

/// Adds this module's class and functions.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyRobot>()?;
    m.add_function(wrap_pyfunction!(load_robot, m)?)?;
    m.add_function(wrap_pyfunction!(robot_names, m)?)?;
    m.add_function(wrap_pyfunction!(fk_screws, m)?)?;
    m.add_function(wrap_pyfunction!(jacobian_screws, m)?)?;
    Ok(())
}
