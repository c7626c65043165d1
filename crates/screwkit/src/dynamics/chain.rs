//! The algorithms on a robot (MR §8.3-8.7).

use crate::error::{ensure_finite, massless_joint, Error, Result};
use crate::model::robot::DynamicsModel;
use crate::model::{Frame, Robot, Workspace};
use crate::rigid::{Se3, Twist, Wrench};
use nalgebra::{DMatrix, DVector, Matrix6, Matrix6xX, Vector3, Vector6};

/// The link frames an algorithm runs in: the model's own {i}, or joint-aligned ones
/// ([`super::aligned`]), where the joint transforms are cheaper. Joint-space results are the same.
trait LinkFrames {
    /// T_{i,i−1}(θ_i).
    fn transform(&self, i: usize, q: f64) -> Se3;
    /// Joint i's screw axis in frame i.
    fn axis(&self, i: usize) -> Twist;
    /// G_i V.
    fn inertia_times(&self, i: usize, v: &Twist) -> Wrench;
    /// G_i as a 6×6 matrix.
    fn inertia(&self, i: usize) -> Matrix6<f64>;
    /// T_{n+1,n}: from the last link frame to the end-effector.
    fn tip(&self) -> Se3;
}

impl LinkFrames for DynamicsModel {
    fn transform(&self, i: usize, q: f64) -> Se3 {
        Se3::exp_screw(&self.a[i], -q) * self.m_inv[i]
    }
    fn axis(&self, i: usize) -> Twist {
        self.a[i]
    }
    fn inertia_times(&self, i: usize, v: &Twist) -> Wrench {
        times(&self.g[i], v)
    }
    fn inertia(&self, i: usize) -> Matrix6<f64> {
        self.g[i]
    }
    fn tip(&self) -> Se3 {
        self.m_inv[self.a.len()]
    }
}

/// Gravity in {s} when none is given: 9.81 m/s² along −ẑ.
pub const DEFAULT_GRAVITY: [f64; 3] = [0.0, 0.0, -9.81];

/// [Ad_T]ᵀ F: (Rᵀ(m − p × f), Rᵀ f), the wrench F in frame {a} moved to frame {b} for T = T_ab.
fn ad_transpose(t: &Se3, f: &Wrench) -> Wrench {
    let r_t = t.rotation().matrix().transpose();
    Wrench::new(r_t * (f.m - t.translation().cross(&f.f)), r_t * f.f)
}

/// [ad_V]ᵀ F = (−ω × m − v × f, −ω × f).
fn ad_v_transpose(v: &Twist, f: &Wrench) -> Wrench {
    Wrench::new(-v.w.cross(&f.m) - v.v.cross(&f.f), -v.w.cross(&f.f))
}

fn times(g: &Matrix6<f64>, v: &Twist) -> Wrench {
    Wrench::from_vector(&(g * v.to_vector()))
}

fn dot(f: &Wrench, a: &Twist) -> f64 {
    f.power(a)
}

/// [Ad_T] as a 6×6, and the congruence [Ad_T]ᵀ X [Ad_T] used to move inertias between frames
/// (MR eq. 8.42).
fn congruence(t: &Se3, x: &Matrix6<f64>) -> Matrix6<f64> {
    // Block by block, with Ad_T = [[R, 0], [P R, R]], P = [p], X = [[A, B], [Bᵀ, C]]:
    // Ad_Tᵀ X Ad_T = [[Rᵀ A' R, Rᵀ B' R], [(Rᵀ B' R)ᵀ, Rᵀ C R]] with B' = B + Pᵀ C and
    // A' = A + B P + Pᵀ Bᵀ + Pᵀ C P: 3×3 products only, about half the work of the 6×6 form.
    let r = t.rotation().matrix();
    let p = crate::rigid::skew(t.translation());
    let a = x.fixed_view::<3, 3>(0, 0);
    let b = x.fixed_view::<3, 3>(0, 3);
    let c = x.fixed_view::<3, 3>(3, 3);
    let pt_c = p.transpose() * c;
    let b2 = b + pt_c;
    let bp = b * p;
    let a2 = a + bp + bp.transpose() + pt_c * p;
    let (r_t, mut out) = (r.transpose(), Matrix6::zeros());
    let top_right = r_t * b2 * r;
    out.fixed_view_mut::<3, 3>(0, 0).copy_from(&(r_t * a2 * r));
    out.fixed_view_mut::<3, 3>(0, 3).copy_from(&top_right);
    out.fixed_view_mut::<3, 3>(3, 0).copy_from(&top_right.transpose());
    out.fixed_view_mut::<3, 3>(3, 3).copy_from(&(r_t * c * r));
    out
}

fn gravity_twist(gravity: &Vector3<f64>) -> Twist {
    // V̇_0 = (0, −g): the base accelerates upward, which gives every link its weight (MR §8.3.2).
    Twist::new(Vector3::zeros(), -gravity)
}

/// One Euler step of the joint state (the book's `EulerStep`): (θ + dt θ̇, θ̇ + dt θ̈).
///
/// # Errors
/// [`Error::Shape`] for vectors of different lengths; [`Error::NonFinite`] for NaN.
///
/// # Example
/// ```
/// let (q, dq) = screwkit::dynamics::euler_step(&[0.1], &[0.2], &[2.0], 0.1).unwrap();
/// approx::assert_relative_eq!(q[0], 0.12, epsilon = 1e-15);
/// approx::assert_relative_eq!(dq[0], 0.4, epsilon = 1e-15);
/// ```
pub fn euler_step(q: &[f64], dq: &[f64], ddq: &[f64], dt: f64) -> Result<(Vec<f64>, Vec<f64>)> {
    if dq.len() != q.len() || ddq.len() != q.len() {
        return Err(Error::Shape {
            what: "dthetalist",
            expected: format!("({},) like thetalist", q.len()),
            got: format!("({},) and ({},)", dq.len(), ddq.len()),
        });
    }
    for (what, x) in [
        ("thetalist", q),
        ("dthetalist", dq),
        ("ddthetalist", ddq),
        ("dt", &[dt][..]),
    ] {
        ensure_finite(what, x)?;
    }
    Ok((
        q.iter().zip(dq).map(|(a, b)| a + dt * b).collect(),
        dq.iter().zip(ddq).map(|(a, b)| a + dt * b).collect(),
    ))
}

/// The result of [`Robot::task_space_dynamics`]: F = Λ V̇ + η (MR eq. 8.90).
#[derive(Debug, Clone, PartialEq)]
pub struct TaskSpaceDynamics {
    /// Λ(θ) = J⁻ᵀ M J⁻¹, 6×6.
    pub lambda: Matrix6<f64>,
    /// η(θ, V) = J⁻ᵀ h − Λ J̇ θ̇, 6.
    pub eta: Vector6<f64>,
}

/// The result of [`Robot::constrained_dynamics`].
#[derive(Debug, Clone, PartialEq)]
pub struct ConstrainedDynamics {
    /// Joint accelerations θ̈ (n).
    pub ddq: DVector<f64>,
    /// Lagrange multipliers λ (k): τ = M θ̈ + h + Aᵀ λ (MR eq. 8.99).
    pub multipliers: DVector<f64>,
}

/// # Dynamics (Chapter 8)
impl Robot {
    pub(crate) fn dynamics_model(&self) -> Result<&DynamicsModel> {
        self.dynamics.as_ref().ok_or_else(|| Error::Model {
            what: "dynamics".into(),
            reason: match (self.link_frames.is_some(), self.inertias.is_some()) {
                (true, false) => "this robot has no inertias (the book's Glist); build it with them".into(),
                (false, true) => "this robot has no link frames (the book's Mlist); build it with them".into(),
                _ => {
                    "this robot has no link frames and inertias (the book's Mlist and Glist); build it with them".into()
                }
            },
        })
    }

    fn check_vector(&self, what: &'static str, x: &[f64]) -> Result<()> {
        self.check_joints(what, x)
    }

    /// The checks of the state-taking dynamics calls: three joint vectors, gravity, the tip wrench
    /// and an output of n entries; returns the dynamics model.
    fn check_state(
        &self,
        inputs: [(&'static str, &[f64]); 3],
        gravity: &Vector3<f64>,
        f_tip: &Wrench,
        output: (&'static str, &[f64]),
    ) -> Result<&DynamicsModel> {
        let d = self.dynamics_model()?;
        for (what, x) in inputs {
            self.check_vector(what, x)?;
        }
        ensure_finite("gravity", gravity.as_slice())?;
        ensure_finite("f_tip", f_tip.to_vector().as_slice())?;
        if output.1.len() != self.dof() {
            return Err(Error::Shape {
                what: output.0,
                expected: format!("({},)", self.dof()),
                got: format!("({},)", output.1.len()),
            });
        }
        Ok(d)
    }

    /// The forward pass of Newton-Euler (MR eq. 8.50-8.52), writing T_{i,i−1}, V_i and V̇_i into the
    /// workspace: T_{i,i−1} = e^{−[A_i]θ_i} M_{i−1,i}⁻¹, V_i = [Ad_{T_{i,i−1}}] V_{i−1} + A_i θ̇_i,
    /// V̇_i = [Ad_{T_{i,i−1}}] V̇_{i−1} + [ad_{V_i}] A_i θ̇_i + A_i θ̈_i, from V_0 = 0 and
    /// V̇_0 = (0, −g).
    fn forward_twists_accels(
        frames: &impl LinkFrames,
        ws: &mut Workspace,
        q: &[f64],
        dq: &[f64],
        ddq: &[f64],
        gravity: &Vector3<f64>,
    ) {
        let (mut v, mut vdot) = (Twist::default(), gravity_twist(gravity));
        for i in 0..q.len() {
            let a = frames.axis(i);
            let t = frames.transform(i, q[i]);
            v = t.transform_twist(&v) + a * dq[i];
            vdot = t.transform_twist(&vdot) + v.bracket(&a) * dq[i] + a * ddq[i];
            ws.t[i] = t;
            ws.v[i] = v;
            ws.vdot[i] = vdot;
        }
    }

    /// The backward pass (MR eq. 8.53-8.54): F_i = [Ad_{T_{i+1,i}}]ᵀ F_{i+1} + G_i V̇_i −
    /// [ad_{V_i}]ᵀ G_i V_i and τ_i = F_iᵀ A_i, from F_{n+1} = F_tip.
    fn backward_wrenches_torques(frames: &impl LinkFrames, ws: &Workspace, f_tip: &Wrench, tau: &mut [f64]) {
        let n = tau.len();
        let mut f = *f_tip;
        let mut t_next = frames.tip();
        for i in (0..n).rev() {
            let gv = frames.inertia_times(i, &ws.v[i]);
            let body = frames.inertia_times(i, &ws.vdot[i]);
            let pushed = ad_transpose(&t_next, &f);
            let bias = ad_v_transpose(&ws.v[i], &gv);
            f = Wrench::new(pushed.m + body.m - bias.m, pushed.f + body.f - bias.f);
            tau[i] = dot(&f, &frames.axis(i));
            t_next = ws.t[i];
        }
    }

    /// Inverse dynamics by the recursive Newton-Euler algorithm (MR §8.3.2, the seed's
    /// "Newton-Euler inverse dynamics"): τ = M(θ)θ̈ + c(θ, θ̇) + g(θ) + Jᵀ(θ) F_tip, with the
    /// tip wrench F_tip in the end-effector frame {n+1}, written into `tau` (n).
    ///
    /// # Errors
    /// [`Error::Model`] for a robot without link frames and inertias; [`Error::Shape`] or
    /// [`Error::NonFinite`] for bad joint vectors, gravity or tip wrench.
    #[allow(clippy::too_many_arguments)] // the state (θ, θ̇, θ̈), gravity, the tip wrench and the output
    pub fn inverse_dynamics_into(
        &self,
        ws: &mut Workspace,
        q: &[f64],
        dq: &[f64],
        ddq: &[f64],
        gravity: &Vector3<f64>,
        f_tip: &Wrench,
        tau: &mut [f64],
    ) -> Result<()> {
        let d = self.check_state([("q", q), ("dq", dq), ("ddq", ddq)], gravity, f_tip, ("tau", tau))?;
        // In joint-aligned frames when the chain has them (crate::kernels::dynamics): τ does not
        // depend on the link frames, and there the joint transforms are cheap.
        if let Some(kernel) = &d.kernel {
            let f = crate::kernels::dynamics::six_of(f_tip);
            kernel.rnea(
                q,
                dq,
                ddq,
                [gravity.x, gravity.y, gravity.z],
                &f,
                &mut ws.motions,
                &mut ws.rnea,
                tau,
            );
        } else {
            Self::forward_twists_accels(d, ws, q, dq, ddq, gravity);
            Self::backward_wrenches_torques(d, ws, f_tip, tau);
        }
        Ok(())
    }

    /// Inverse dynamics (allocating; see [`Robot::inverse_dynamics_into`]).
    ///
    /// # Errors
    /// As [`Robot::inverse_dynamics_into`].
    ///
    /// # Example
    /// ```
    /// use screwkit::model::load;
    /// use screwkit::rigid::Wrench;
    /// use nalgebra::Vector3;
    /// // The book library's InverseDynamics example (its 3-link robot).
    /// let r = load("three_link").unwrap();
    /// let f_tip = Wrench::new(Vector3::new(1.0, 1.0, 1.0), Vector3::new(1.0, 1.0, 1.0));
    /// let tau = r.inverse_dynamics(&[0.1, 0.1, 0.1], &[0.1, 0.2, 0.3], &[2.0, 1.5, 1.0],
    ///                              &Vector3::new(0.0, 0.0, -9.8), &f_tip).unwrap();
    /// approx::assert_relative_eq!(tau[0], 74.69616155, epsilon = 1e-7);
    /// approx::assert_relative_eq!(tau[1], -33.06766016, epsilon = 1e-7);
    /// approx::assert_relative_eq!(tau[2], -3.23057314, epsilon = 1e-7);
    /// ```
    pub fn inverse_dynamics(
        &self,
        q: &[f64],
        dq: &[f64],
        ddq: &[f64],
        gravity: &Vector3<f64>,
        f_tip: &Wrench,
    ) -> Result<DVector<f64>> {
        let mut tau = DVector::zeros(self.dof());
        self.inverse_dynamics_into(&mut self.workspace(), q, dq, ddq, gravity, f_tip, tau.as_mut_slice())?;
        Ok(tau)
    }

    /// The mass matrix M(θ) (MR eq. 8.57), n×n, by the composite-rigid-body algorithm: the
    /// composite inertias I^c_i = G_i + [Ad_{T_{i+1,i}}]ᵀ I^c_{i+1} [Ad_{T_{i+1,i}}] from the tip
    /// inward, then M_ij = A_jᵀ (the wrench I^c_i A_i moved to {j}) for j ≤ i. Equal to
    /// Σ_i J_ibᵀ G_i J_ib, with J_ib the Jacobian of link frame {i}.
    ///
    /// # Errors
    /// As [`Robot::inverse_dynamics_into`].
    pub fn mass_matrix(&self, q: &[f64]) -> Result<DMatrix<f64>> {
        let n = self.dof();
        let mut m = DMatrix::zeros(n, n);
        self.mass_matrix_into(&mut self.workspace(), q, m.as_mut_slice())?;
        Ok(m)
    }

    /// [`Robot::mass_matrix`] into `m` (n² entries, symmetric, so row- and column-major alike),
    /// with the link transforms in the workspace: nothing is allocated.
    ///
    /// # Errors
    /// As [`Robot::mass_matrix`]; [`Error::Shape`] unless `m` has n² entries.
    pub fn mass_matrix_into(&self, ws: &mut Workspace, q: &[f64], m: &mut [f64]) -> Result<()> {
        let d = self.dynamics_model()?;
        self.check_vector("q", q)?;
        let n = self.dof();
        if m.len() != n * n {
            return Err(Error::Shape {
                what: "M",
                expected: format!("({n}, {n})"),
                got: format!("{} entries", m.len()),
            });
        }
        let mut set = |i: usize, j: usize, x: f64| {
            m[i * n + j] = x;
            m[j * n + i] = x;
        };
        if let Some(kernel) = &d.kernel {
            // In joint-aligned frames (crate::kernels::dynamics).
            kernel.crba_one(q, &mut ws.motions, &mut ws.crba, &mut ws.crba_vector, m);
            return Ok(());
        }
        for ((t, (a, m_inv)), &qi) in ws.t.iter_mut().zip(d.a.iter().zip(&d.m_inv)).zip(q) {
            *t = Se3::exp_screw(a, -qi) * *m_inv;
        }
        let t = &ws.t;
        let mut composite = Matrix6::zeros();
        for i in (0..n).rev() {
            composite = if i + 1 < n {
                d.g[i] + congruence(&t[i + 1], &composite)
            } else {
                d.g[i]
            };
            let mut f = times(&composite, &d.a[i]);
            set(i, i, dot(&f, &d.a[i]));
            for j in (0..i).rev() {
                f = ad_transpose(&t[j + 1], &f);
                set(i, j, dot(&f, &d.a[j]));
            }
        }
        Ok(())
    }

    /// The velocity-product terms c(θ, θ̇) (MR eq. 8.58): inverse dynamics with θ̈ = 0, g = 0 and
    /// no tip wrench (the book's `VelQuadraticForces`).
    ///
    /// # Errors
    /// As [`Robot::inverse_dynamics_into`].
    pub fn velocity_forces(&self, q: &[f64], dq: &[f64]) -> Result<DVector<f64>> {
        let zeros = vec![0.0; self.dof()];
        self.inverse_dynamics(q, dq, &zeros, &Vector3::zeros(), &Wrench::default())
    }

    /// The gravity torques g(θ) (MR eq. 8.58): inverse dynamics with θ̇ = θ̈ = 0 (the book's
    /// `GravityForces`).
    ///
    /// # Errors
    /// As [`Robot::inverse_dynamics_into`].
    pub fn gravity_forces(&self, q: &[f64], gravity: &Vector3<f64>) -> Result<DVector<f64>> {
        let zeros = vec![0.0; self.dof()];
        self.inverse_dynamics(q, &zeros, &zeros, gravity, &Wrench::default())
    }

    /// The joint torques Jᵀ(θ) F_tip that resist a tip wrench F_tip in {n+1} (the book's
    /// `EndEffectorForces`).
    ///
    /// # Errors
    /// As [`Robot::inverse_dynamics_into`].
    pub fn end_effector_forces(&self, q: &[f64], f_tip: &Wrench) -> Result<DVector<f64>> {
        let zeros = vec![0.0; self.dof()];
        self.inverse_dynamics(q, &zeros, &zeros, &Vector3::zeros(), f_tip)
    }

    /// The Jacobians of every link frame {i}, 6×n each (columns beyond i are zero):
    /// J_i[:, i] = A_i and J_i[:, j] = [Ad_{T_{i,i−1}}] J_{i−1}[:, j] for j < i.
    #[allow(clippy::needless_range_loop)] // i indexes A_i, θ_i and M_{i-1,i} together
    fn link_jacobians(&self, d: &DynamicsModel, q: &[f64]) -> Vec<Matrix6xX<f64>> {
        let n = self.dof();
        let mut out: Vec<Matrix6xX<f64>> = Vec::with_capacity(n);
        for i in 0..n {
            let t = Se3::exp_screw(&d.a[i], -q[i]) * d.m_inv[i];
            let mut j = Matrix6xX::zeros(n);
            if let Some(prev) = out.last() {
                for c in 0..i {
                    let col = t.transform_twist(&Twist::from_vector(&prev.column(c).into_owned()));
                    j.set_column(c, &col.to_vector());
                }
            }
            j.set_column(i, &d.a[i].to_vector());
            out.push(j);
        }
        out
    }

    /// ∂M/∂θ_k for every k (n matrices of n×n), from M = Σ_i J_iᵀ G_i J_i and
    /// ∂J_i[:, j]/∂θ_k = [ad_{J_i[:, j]}] J_i[:, k] for j < k ≤ i (zero otherwise).
    fn mass_matrix_derivatives(&self, q: &[f64]) -> Result<Vec<DMatrix<f64>>> {
        let d = self.dynamics_model()?;
        self.check_vector("q", q)?;
        let n = self.dof();
        let jac = self.link_jacobians(d, q);
        let mut dm = vec![DMatrix::zeros(n, n); n];
        for (i, ji) in jac.iter().enumerate() {
            for (k, dmk) in dm.iter_mut().enumerate().take(i + 1) {
                let jk = Twist::from_vector(&ji.column(k).into_owned());
                let mut dj = Matrix6xX::zeros(n);
                for c in 0..k {
                    let col = Twist::from_vector(&ji.column(c).into_owned()).bracket(&jk);
                    dj.set_column(c, &col.to_vector());
                }
                let x = ji.transpose() * (d.g[i] * &dj);
                *dmk += &x + x.transpose();
            }
        }
        Ok(dm)
    }

    /// The Christoffel symbols of the first kind Γ_ijk(θ) = ½(∂M_ij/∂θ_k + ∂M_ik/∂θ_j −
    /// ∂M_jk/∂θ_i) (MR eq. 8.13), so that c(θ, θ̇) = θ̇ᵀ Γ_i θ̇ for each i. Returned as n matrices
    /// Γ_i (n×n, indexed [j, k]).
    ///
    /// # Errors
    /// As [`Robot::inverse_dynamics_into`].
    pub fn christoffel(&self, q: &[f64]) -> Result<Vec<DMatrix<f64>>> {
        let dm = self.mass_matrix_derivatives(q)?;
        let n = self.dof();
        Ok((0..n)
            .map(|i| DMatrix::from_fn(n, n, |j, k| 0.5 * (dm[k][(i, j)] + dm[j][(i, k)] - dm[i][(j, k)])))
            .collect())
    }

    /// The Coriolis matrix C(θ, θ̇) with C_ij = Σ_k Γ_ijk θ̇_k (MR eq. 8.14): c = C θ̇, and
    /// Ṁ − 2C is skew-symmetric.
    ///
    /// # Errors
    /// As [`Robot::inverse_dynamics_into`].
    pub fn coriolis_matrix(&self, q: &[f64], dq: &[f64]) -> Result<DMatrix<f64>> {
        self.check_vector("dq", dq)?;
        let gamma = self.christoffel(q)?;
        let n = self.dof();
        let dq = DVector::from_column_slice(dq);
        Ok(DMatrix::from_fn(n, n, |i, j| (gamma[i].row(j) * &dq)[0]))
    }

    /// Forward dynamics by the articulated-body algorithm, O(n): θ̈ with
    /// M(θ)θ̈ = τ − c(θ, θ̇) − g(θ) − Jᵀ(θ) F_tip (MR §8.5, solved recursively as in Featherstone's
    /// ABA, in the book's frames and conventions).
    ///
    /// # Errors
    /// As [`Robot::inverse_dynamics_into`], and [`Error::Model`] if an articulated inertia is
    /// singular (a joint moving no mass).
    pub fn forward_dynamics(
        &self,
        q: &[f64],
        dq: &[f64],
        tau: &[f64],
        gravity: &Vector3<f64>,
        f_tip: &Wrench,
    ) -> Result<DVector<f64>> {
        // Only the kernel's scratch, not a whole workspace: simulations call this every step.
        let n = self.dof();
        let mut ddq = DVector::zeros(n);
        let d = self.check_state(
            [("q", q), ("dq", dq), ("tau", tau)],
            gravity,
            f_tip,
            ("ddq", ddq.as_slice()),
        )?;
        match &d.kernel {
            Some(kernel) => {
                let mut scratch = vec![crate::kernels::dynamics::AbaJoint::zero(); n];
                let mut motions = vec![[0.0; 3]; n];
                Self::aba_kernel(
                    kernel,
                    q,
                    dq,
                    tau,
                    gravity,
                    f_tip,
                    &mut motions,
                    &mut scratch,
                    ddq.as_mut_slice(),
                )?;
                Ok(ddq)
            }
            None => Self::articulated_body(d, q, dq, tau, gravity, f_tip),
        }
    }

    /// [`Robot::forward_dynamics`] into `ddq` (n), with its scratch in the workspace: nothing is
    /// allocated.
    ///
    /// # Errors
    /// As [`Robot::forward_dynamics`]; [`Error::Shape`] unless `ddq` has n entries.
    ///
    /// # Example
    /// ```
    /// use screwkit::rigid::Wrench;
    /// use nalgebra::Vector3;
    /// let r = screwkit::model::load("ur5").unwrap();
    /// let (q, dq, ddq) = ([0.1, -0.4, 0.9, 0.2, -1.0, 0.5], [0.3; 6], [-0.2, 0.1, 0.4, 0.0, 0.3, -0.1]);
    /// let g = Vector3::new(0.0, 0.0, -9.81);
    /// let tau = r.inverse_dynamics(&q, &dq, &ddq, &g, &Wrench::default()).unwrap();
    /// let (mut ws, mut back) = (r.workspace(), [0.0; 6]);
    /// r.forward_dynamics_into(&mut ws, &q, &dq, tau.as_slice(), &g, &Wrench::default(), &mut back).unwrap();
    /// for k in 0..6 {
    ///     approx::assert_relative_eq!(back[k], ddq[k], epsilon = 1e-10);
    /// }
    /// ```
    #[allow(clippy::too_many_arguments)] // the state (θ, θ̇, τ), gravity, the tip wrench and the output
    pub fn forward_dynamics_into(
        &self,
        ws: &mut Workspace,
        q: &[f64],
        dq: &[f64],
        tau: &[f64],
        gravity: &Vector3<f64>,
        f_tip: &Wrench,
        ddq: &mut [f64],
    ) -> Result<()> {
        let d = self.check_state([("q", q), ("dq", dq), ("tau", tau)], gravity, f_tip, ("ddq", ddq))?;
        if let Some(kernel) = &d.kernel {
            Self::aba_kernel(kernel, q, dq, tau, gravity, f_tip, &mut ws.motions, &mut ws.aba, ddq)
        } else {
            ddq.copy_from_slice(Self::articulated_body(d, q, dq, tau, gravity, f_tip)?.as_slice());
            Ok(())
        }
    }

    /// The articulated-body algorithm in joint-aligned frames (crate::kernels::dynamics): θ̈ does
    /// not depend on the link frames, and there the joint transforms are cheap.
    #[allow(clippy::too_many_arguments)]
    fn aba_kernel(
        kernel: &crate::kernels::dynamics::DynamicsChain,
        q: &[f64],
        dq: &[f64],
        tau: &[f64],
        gravity: &Vector3<f64>,
        f_tip: &Wrench,
        motions: &mut [[f64; 3]],
        scratch: &mut [crate::kernels::dynamics::AbaJoint<f64>],
        ddq: &mut [f64],
    ) -> Result<()> {
        let f = crate::kernels::dynamics::six_of(f_tip);
        let (worst, joint) = kernel.aba(q, dq, tau, [gravity.x, gravity.y, gravity.z], &f, motions, scratch, ddq);
        if worst <= f64::EPSILON {
            return Err(massless_joint(joint));
        }
        Ok(())
    }

    /// The three passes of the articulated-body algorithm in the given link frames.
    fn articulated_body(
        frames: &impl LinkFrames,
        q: &[f64],
        dq: &[f64],
        tau: &[f64],
        gravity: &Vector3<f64>,
        f_tip: &Wrench,
    ) -> Result<DVector<f64>> {
        let n = q.len();
        let axis = |i: usize| frames.axis(i);
        // Pass 1: link twists V_i, velocity-product accelerations c_i = [ad_{V_i}] A_i θ̇_i and bias
        // wrenches p_i = −[ad_{V_i}]ᵀ G_i V_i.
        let mut t = Vec::with_capacity(n);
        let (mut c, mut ia, mut pa) = (Vec::with_capacity(n), Vec::with_capacity(n), Vec::with_capacity(n));
        let mut v = Twist::default();
        for i in 0..n {
            let a = axis(i);
            let ti = frames.transform(i, q[i]);
            v = ti.transform_twist(&v) + a * dq[i];
            c.push(v.bracket(&a) * dq[i]);
            let bias = ad_v_transpose(&v, &frames.inertia_times(i, &v));
            pa.push(Vector6::new(
                -bias.m.x, -bias.m.y, -bias.m.z, -bias.f.x, -bias.f.y, -bias.f.z,
            ));
            ia.push(frames.inertia(i));
            t.push(ti);
        }
        // The tip wrench acts on the last link like F_{n+1} in Newton-Euler.
        pa[n - 1] += ad_transpose(&frames.tip(), f_tip).to_vector();
        // Pass 2 (tip to base): articulated inertias and bias wrenches.
        let (mut u, mut dd, mut uu) = (vec![Vector6::zeros(); n], vec![0.0; n], vec![0.0; n]);
        for i in (0..n).rev() {
            let a = axis(i).to_vector();
            u[i] = ia[i] * a;
            dd[i] = a.dot(&u[i]);
            if dd[i].abs() <= f64::EPSILON * ia[i].amax().max(1.0) {
                return Err(massless_joint(i));
            }
            uu[i] = tau[i] - a.dot(&pa[i]);
            if i > 0 {
                let i_a = ia[i] - u[i] * u[i].transpose() / dd[i];
                let p_a = pa[i] + i_a * c[i].to_vector() + u[i] * (uu[i] / dd[i]);
                ia[i - 1] += congruence(&t[i], &i_a);
                pa[i - 1] += ad_transpose(&t[i], &Wrench::from_vector(&p_a)).to_vector();
            }
        }
        // Pass 3 (base to tip): accelerations.
        let mut ddq = DVector::zeros(n);
        let mut vdot = gravity_twist(gravity).to_vector();
        for i in 0..n {
            let a = axis(i).to_vector();
            let ap = t[i].transform_twist(&Twist::from_vector(&vdot)).to_vector() + c[i].to_vector();
            ddq[i] = (uu[i] - u[i].dot(&ap)) / dd[i];
            vdot = ap + a * ddq[i];
        }
        Ok(ddq)
    }

    /// Forward dynamics integrated by Euler steps, as the book library's
    /// `ForwardDynamicsTrajectory`: row 0 of the result is (q0, dq0); between rows i and i + 1 the
    /// torques `taus[i]` and tip wrenches `f_tips[i]` (rows of n and 6, flat) act for `dt`, split
    /// into `substeps` steps θ ← θ + h θ̇, θ̇ ← θ̇ + h θ̈ (the book's `EulerStep`). Returns the
    /// joint values and velocities, N rows of n, flat.
    ///
    /// # Errors
    /// As [`Robot::forward_dynamics`]; [`Error::Shape`] when `taus` and `f_tips` disagree in rows.
    #[allow(clippy::too_many_arguments)]
    pub fn simulate_euler(
        &self,
        q0: &[f64],
        dq0: &[f64],
        taus: &[f64],
        f_tips: &[f64],
        gravity: &Vector3<f64>,
        dt: f64,
        substeps: usize,
    ) -> Result<(Vec<f64>, Vec<f64>)> {
        let n = self.dof();
        let rows = taus.len() / n;
        if taus.len() != rows * n || f_tips.len() != rows * 6 || rows == 0 {
            return Err(Error::Shape {
                what: "f_tips",
                expected: format!("{rows} rows of torques (n = {n}) and as many tip wrenches (6)"),
                got: format!("{} torque values and {} wrench values", taus.len(), f_tips.len()),
            });
        }
        ensure_finite("taus", taus)?;
        ensure_finite("f_tips", f_tips)?;
        let h = dt / substeps as f64;
        let (mut q, mut dq) = (q0.to_vec(), dq0.to_vec());
        let (mut ws, mut ddq) = (self.workspace(), vec![0.0; n]);
        let (mut qs, mut dqs) = (Vec::with_capacity(rows * n), Vec::with_capacity(rows * n));
        qs.extend_from_slice(&q);
        dqs.extend_from_slice(&dq);
        for i in 0..rows - 1 {
            let tau = &taus[i * n..(i + 1) * n];
            let f_tip = Wrench::from_vector(&Vector6::from_column_slice(&f_tips[i * 6..(i + 1) * 6]));
            for _ in 0..substeps {
                self.forward_dynamics_into(&mut ws, &q, &dq, tau, gravity, &f_tip, &mut ddq)?;
                for k in 0..n {
                    q[k] += h * dq[k];
                    dq[k] += h * ddq[k];
                }
            }
            qs.extend_from_slice(&q);
            dqs.extend_from_slice(&dq);
        }
        Ok((qs, dqs))
    }

    /// The kinetic energy ½ θ̇ᵀ M(θ) θ̇ = Σ_i ½ V_iᵀ G_i V_i (MR eq. 8.59).
    ///
    /// # Errors
    /// As [`Robot::inverse_dynamics_into`].
    pub fn kinetic_energy(&self, q: &[f64], dq: &[f64]) -> Result<f64> {
        let d = self.dynamics_model()?;
        self.check_vector("q", q)?;
        self.check_vector("dq", dq)?;
        let mut ws = self.workspace();
        let zeros = vec![0.0; self.dof()];
        Self::forward_twists_accels(d, &mut ws, q, dq, &zeros, &Vector3::zeros());
        Ok(ws
            .v
            .iter()
            .zip(&d.g)
            .map(|(v, g)| 0.5 * v.to_vector().dot(&(g * v.to_vector())))
            .sum())
    }

    /// The potential energy in a uniform gravity field: P(θ) = −Σ_i m_i gᵀ r_i, with r_i the
    /// centre of mass of link i in {s} (read from G_i, MR eq. 8.42's off-diagonal block), so that
    /// g(θ) = ∂P/∂θ.
    ///
    /// # Errors
    /// As [`Robot::inverse_dynamics_into`].
    pub fn potential_energy(&self, q: &[f64], gravity: &Vector3<f64>) -> Result<f64> {
        let d = self.dynamics_model()?;
        ensure_finite("gravity", gravity.as_slice())?;
        let poses = self.link_poses(q)?;
        Ok(d.g
            .iter()
            .zip(&poses)
            .map(|(g, t)| {
                let m = g[(3, 3)];
                if m == 0.0 {
                    return 0.0;
                }
                // In a frame whose origin is not at the centre of mass, G = [[I_c − m[r]², m[r]],
                // [m[r]ᵀ, m·1]] (MR eq. 8.42 with T = (I, −r)), r the CoM in that frame.
                let b = g.fixed_view::<3, 3>(0, 3);
                let r = Vector3::new(b[(2, 1)], b[(0, 2)], b[(1, 0)]) / m;
                -m * gravity.dot(&t.transform_point(&r))
            })
            .sum())
    }

    /// Task-space dynamics in the end-effector frame (MR §8.6, eq. 8.90-8.91):
    /// F = Λ(θ) V̇ + η(θ, V) with Λ = J_b⁻ᵀ M J_b⁻¹ and η = J_b⁻ᵀ h − Λ J̇_b θ̇, for a robot with
    /// six joints and a nonsingular body Jacobian.
    ///
    /// # Errors
    /// As [`Robot::inverse_dynamics_into`]; [`Error::Model`] unless n = 6; and
    /// [`Error::InvalidArgument`] when J_b is singular at θ.
    pub fn task_space_dynamics(&self, q: &[f64], dq: &[f64], gravity: &Vector3<f64>) -> Result<TaskSpaceDynamics> {
        if self.dof() != 6 {
            return Err(Error::Model {
                what: "task-space dynamics".into(),
                reason: format!("needs a square (6×6) Jacobian; this robot has {} joints", self.dof()),
            });
        }
        let j = self.jacobian(q, Frame::Body)?;
        let j6 = Matrix6::from_fn(|r, c| j[(r, c)]);
        let smallest = j6.singular_values().min();
        let Some(j_inv) = j6
            .try_inverse()
            .filter(|_| smallest > crate::velocity::SINGULARITY_TOLERANCE)
        else {
            return Err(Error::InvalidArgument {
                what: "q",
                reason: format!(
                    "the body Jacobian is singular here (smallest singular value {smallest:.3e}), so Λ = J⁻ᵀMJ⁻¹ does not exist"
                ),
            });
        };
        let m = self.mass_matrix(q)?;
        let m6 = Matrix6::from_fn(|r, c| m[(r, c)]);
        let zeros = vec![0.0; 6];
        let h = self.inverse_dynamics(q, dq, &zeros, gravity, &Wrench::default())?;
        let h6 = Vector6::from_column_slice(h.as_slice());
        let lambda = j_inv.transpose() * m6 * j_inv;
        let jdot_dq = jacobian_dot_dq(&j, dq);
        let eta = j_inv.transpose() * h6 - lambda * jdot_dq;
        Ok(TaskSpaceDynamics { lambda, eta })
    }

    /// Dynamics under k Pfaffian constraints A(θ) θ̇ = 0 (MR §8.7): solves τ = M θ̈ + h + Aᵀλ
    /// together with A θ̈ = −Ȧ θ̇ (`a_dot_dq`, zero when `None`), for θ̈ and the multipliers λ.
    ///
    /// # Errors
    /// As [`Robot::forward_dynamics`]; [`Error::Shape`] for A not k×n; [`Error::InvalidArgument`]
    /// when the rows of A are dependent (A M⁻¹ Aᵀ singular).
    pub fn constrained_dynamics(
        &self,
        q: &[f64],
        dq: &[f64],
        tau: &[f64],
        a: &DMatrix<f64>,
        gravity: &Vector3<f64>,
        a_dot_dq: Option<&DVector<f64>>,
    ) -> Result<ConstrainedDynamics> {
        let n = self.dof();
        self.check_vector("tau", tau)?;
        let (_, minv, k) = self.constraint_setup(q, a)?;
        let zeros = vec![0.0; n];
        let h = self.inverse_dynamics(q, dq, &zeros, gravity, &Wrench::default())?;
        let rhs = DVector::from_column_slice(tau) - h;
        let adq = a_dot_dq.cloned().unwrap_or_else(|| DVector::zeros(k));
        if adq.len() != k {
            return Err(Error::Shape {
                what: "a_dot_dq",
                expected: format!("({k},)"),
                got: format!("({},)", adq.len()),
            });
        }
        ensure_finite("a_dot_dq", adq.as_slice())?;
        // λ = (A M⁻¹ Aᵀ)⁻¹ (A M⁻¹ (τ − h) + Ȧ θ̇), then θ̈ = M⁻¹ (τ − h − Aᵀ λ).
        let amat = a * &minv * a.transpose();
        let lambda = dependent_rows_guard(&amat)?.solve(&(a * &minv * &rhs + &adq));
        let ddq = &minv * (rhs - a.transpose() * &lambda);
        Ok(ConstrainedDynamics {
            ddq,
            multipliers: lambda,
        })
    }

    /// The projections of constrained dynamics (MR eq. 8.100-8.102): P = I − Aᵀ(AM⁻¹Aᵀ)⁻¹AM⁻¹ (on
    /// torques, P(τ − h) = P M θ̈) and P_θ̈ = M⁻¹ P M = I − M⁻¹Aᵀ(AM⁻¹Aᵀ)⁻¹A (on accelerations),
    /// both of rank n − k.
    ///
    /// # Errors
    /// As [`Robot::constrained_dynamics`].
    pub fn constraint_projections(&self, q: &[f64], a: &DMatrix<f64>) -> Result<(DMatrix<f64>, DMatrix<f64>)> {
        let n = self.dof();
        let (m, minv, _) = self.constraint_setup(q, a)?;
        let amat = a * &minv * a.transpose();
        let inv = dependent_rows_guard(&amat)?.inverse();
        let p = DMatrix::identity(n, n) - a.transpose() * &inv * a * &minv;
        let p_ddq = &minv * &p * &m;
        Ok((p, p_ddq))
    }

    fn constraint_setup(&self, q: &[f64], a: &DMatrix<f64>) -> Result<(DMatrix<f64>, DMatrix<f64>, usize)> {
        let n = self.dof();
        if a.ncols() != n || a.nrows() == 0 || a.nrows() >= n {
            return Err(Error::Shape {
                what: "A",
                expected: format!("(k, {n}) with 1 ≤ k < {n}"),
                got: format!("({}, {})", a.nrows(), a.ncols()),
            });
        }
        ensure_finite("A", a.as_slice())?;
        let m = self.mass_matrix(q)?;
        let minv = m.clone().cholesky().map(|c| c.inverse()).ok_or_else(|| Error::Model {
            what: "mass matrix".into(),
            reason: "not positive definite at this configuration".into(),
        })?;
        Ok((m, minv, a.nrows()))
    }
}

fn dependent() -> Error {
    Error::InvalidArgument {
        what: "A",
        reason: "the constraint rows are dependent (A M⁻¹ Aᵀ is singular)".into(),
    }
}

/// The Cholesky factor of A M⁻¹ Aᵀ, or an error when the rows of A are (numerically) dependent.
fn dependent_rows_guard(amat: &DMatrix<f64>) -> Result<nalgebra::Cholesky<f64, nalgebra::Dyn>> {
    let s = amat.singular_values();
    if s.min() <= 1e-12 * s.max().max(f64::MIN_POSITIVE) {
        return Err(Error::InvalidArgument {
            what: "A",
            reason: format!(
                "the constraint rows are dependent (A M⁻¹ Aᵀ has singular values down to {:.3e}, largest {:.3e})",
                s.min(),
                s.max()
            ),
        });
    }
    amat.clone().cholesky().ok_or_else(dependent)
}

/// J̇_b θ̇ for the body Jacobian: with ∂J_j/∂θ_k = [ad_{J_j}] J_k for k > j (zero otherwise),
/// J̇_b θ̇ = Σ_j Σ_{k>j} [ad_{J_j}] J_k θ̇_k θ̇_j.
fn jacobian_dot_dq(j: &Matrix6xX<f64>, dq: &[f64]) -> Vector6<f64> {
    let n = j.ncols();
    let cols: Vec<Twist> = (0..n).map(|c| Twist::from_vector(&j.column(c).into_owned())).collect();
    let mut out = Twist::default();
    for jj in 0..n {
        for k in (jj + 1)..n {
            out = out + cols[jj].bracket(&cols[k]) * (dq[k] * dq[jj]);
        }
    }
    out.to_vector()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::load;
    use approx::assert_relative_eq;

    fn state(n: usize, seed: f64) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
        let f = |k: f64| {
            (0..n)
                .map(|i| ((i as f64 + 1.0) * k + seed).sin() * 1.3)
                .collect::<Vec<f64>>()
        };
        (f(0.7), f(1.9), f(2.3))
    }

    const G: Vector3<f64> = Vector3::new(0.0, 0.0, -9.81);

    #[test]
    fn mass_matrix_is_the_inverse_dynamics_of_unit_accelerations() {
        for name in ["ur5", "three_link", "planar_3r"] {
            let r = load(name).unwrap();
            let n = r.dof();
            let (q, _, _) = state(n, 0.4);
            let m = r.mass_matrix(&q).unwrap();
            let zeros = vec![0.0; n];
            for k in 0..n {
                let mut e = zeros.clone();
                e[k] = 1.0;
                let col = r
                    .inverse_dynamics(&q, &zeros, &e, &Vector3::zeros(), &Wrench::default())
                    .unwrap();
                assert_relative_eq!(m.column(k).into_owned(), col, epsilon = 1e-12);
            }
        }
    }

    #[test]
    fn mass_matrix_is_the_sum_over_links_of_jt_g_j() {
        let r = load("ur5").unwrap();
        let d = r.dynamics_model().unwrap();
        let (q, _, _) = state(6, 1.1);
        let sum = r
            .link_jacobians(d, &q)
            .iter()
            .zip(&d.g)
            .fold(DMatrix::zeros(6, 6), |acc, (j, g)| acc + j.transpose() * g * j);
        assert_relative_eq!(r.mass_matrix(&q).unwrap(), sum, epsilon = 1e-12);
    }

    #[test]
    fn forward_dynamics_inverts_inverse_dynamics() {
        for name in ["ur5", "three_link", "planar_2r"] {
            let r = load(name).unwrap();
            let n = r.dof();
            let (q, dq, ddq) = state(n, 0.2);
            let f_tip = Wrench::new(Vector3::new(0.3, -0.2, 0.1), Vector3::new(1.0, 2.0, -0.5));
            let tau = r.inverse_dynamics(&q, &dq, &ddq, &G, &f_tip).unwrap();
            let back = r.forward_dynamics(&q, &dq, tau.as_slice(), &G, &f_tip).unwrap();
            assert_relative_eq!(back, DVector::from_column_slice(&ddq), epsilon = 1e-10);
        }
    }

    #[test]
    fn coriolis_matrix_gives_the_velocity_forces_and_mdot_minus_2c_is_skew() {
        let r = load("ur5").unwrap();
        let (q, dq, _) = state(6, 0.9);
        let c = r.coriolis_matrix(&q, &dq).unwrap();
        let dqv = DVector::from_column_slice(&dq);
        assert_relative_eq!(&c * &dqv, r.velocity_forces(&q, &dq).unwrap(), epsilon = 1e-11);
        // Ṁ by central differences along θ̇
        let h = 1e-6;
        let qp: Vec<f64> = q.iter().zip(&dq).map(|(a, b)| a + h * b).collect();
        let qm: Vec<f64> = q.iter().zip(&dq).map(|(a, b)| a - h * b).collect();
        let mdot = (r.mass_matrix(&qp).unwrap() - r.mass_matrix(&qm).unwrap()) / (2.0 * h);
        let s = &mdot - &c * 2.0;
        assert_relative_eq!(&s + s.transpose(), DMatrix::zeros(6, 6), epsilon = 1e-7);
    }

    #[test]
    fn gravity_is_the_gradient_of_the_potential_energy() {
        let r = load("ur5").unwrap();
        let (q, _, _) = state(6, 0.3);
        let g = r.gravity_forces(&q, &G).unwrap();
        let h = 1e-6;
        for k in 0..6 {
            let (mut qp, mut qm) = (q.clone(), q.clone());
            qp[k] += h;
            qm[k] -= h;
            let dp = (r.potential_energy(&qp, &G).unwrap() - r.potential_energy(&qm, &G).unwrap()) / (2.0 * h);
            assert_relative_eq!(dp, g[k], epsilon = 1e-7);
        }
    }

    #[test]
    fn power_is_the_rate_of_energy() {
        // d/dt (K + P) = τᵀ θ̇ along any motion (no tip wrench).
        let r = load("ur5").unwrap();
        let (q, dq, ddq) = state(6, 1.7);
        let tau = r.inverse_dynamics(&q, &dq, &ddq, &G, &Wrench::default()).unwrap();
        let h = 1e-6;
        let e = |s: f64| {
            let qs: Vec<f64> = (0..6).map(|i| q[i] + s * dq[i] + 0.5 * s * s * ddq[i]).collect();
            let dqs: Vec<f64> = (0..6).map(|i| dq[i] + s * ddq[i]).collect();
            r.kinetic_energy(&qs, &dqs).unwrap() + r.potential_energy(&qs, &G).unwrap()
        };
        let de = (e(h) - e(-h)) / (2.0 * h);
        assert_relative_eq!(de, tau.dot(&DVector::from_column_slice(&dq)), epsilon = 1e-6);
    }

    #[test]
    fn task_space_dynamics_reproduce_the_joint_torques() {
        // With F = Λ V̇ + η and V̇ = J θ̈ + J̇ θ̇: Jᵀ F = M θ̈ + h.
        let r = load("ur5").unwrap();
        let (q, dq, ddq) = state(6, 0.6);
        let ts = r.task_space_dynamics(&q, &dq, &G).unwrap();
        let j = r.jacobian(&q, Frame::Body).unwrap();
        let vdot =
            &j * DVector::from_column_slice(&ddq) + DVector::from_column_slice(jacobian_dot_dq(&j, &dq).as_slice());
        let f = ts.lambda * Vector6::from_column_slice(vdot.as_slice()) + ts.eta;
        let tau = r.inverse_dynamics(&q, &dq, &ddq, &G, &Wrench::default()).unwrap();
        assert_relative_eq!(j.transpose() * f, tau, epsilon = 1e-8);
    }

    #[test]
    fn constrained_dynamics_satisfy_the_constraints_and_the_projection() {
        let r = load("ur5").unwrap();
        let (q, dq, tau) = state(6, 0.8);
        let a = DMatrix::from_row_slice(2, 6, &[1.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, -1.0, 0.0, 0.5]);
        let c = r.constrained_dynamics(&q, &dq, &tau, &a, &G, None).unwrap();
        assert_relative_eq!(&a * &c.ddq, DVector::zeros(2), epsilon = 1e-10);
        let (p, p_ddq) = r.constraint_projections(&q, &a).unwrap();
        assert_eq!(p.rank(1e-9), 4);
        let m = r.mass_matrix(&q).unwrap();
        let h = r.inverse_dynamics(&q, &dq, &[0.0; 6], &G, &Wrench::default()).unwrap();
        let minv = m.clone().try_inverse().unwrap();
        let rhs = DVector::from_column_slice(&tau) - h;
        assert_relative_eq!(&p_ddq * &c.ddq, &p_ddq * (&minv * &rhs), epsilon = 1e-9);
        let dependent = DMatrix::from_row_slice(2, 6, &[1.0, 0.0, 1.0, 0.0, 0.0, 0.0, 2.0, 0.0, 2.0, 0.0, 0.0, 0.0]);
        assert!(matches!(
            r.constrained_dynamics(&q, &dq, &tau, &dependent, &G, None),
            Err(Error::InvalidArgument { .. })
        ));
    }

    #[test]
    fn congruence_is_the_adjoint_form() {
        let t = Se3::exp(&Twist::new(Vector3::new(0.3, -0.2, 1.1), Vector3::new(0.5, 1.0, -0.7)));
        let mut x = Matrix6::from_fn(|i, j| ((i * 6 + j) as f64 * 0.37).sin());
        x = x + x.transpose();
        let ad = t.adjoint();
        assert_relative_eq!(congruence(&t, &x), ad.transpose() * x * ad, epsilon = 1e-13);
    }

    #[test]
    fn robots_without_inertias_say_so() {
        let r = load("panda").unwrap();
        assert!(matches!(r.mass_matrix(&[0.0; 7]), Err(Error::Model { .. })));
    }
}
