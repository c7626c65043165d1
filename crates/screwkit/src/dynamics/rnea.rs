//! Inverse dynamics by the recursive Newton-Euler algorithm (MR §8.3.2, eqs. 8.50-8.56), and
//! its parts: the velocity forces c(θ, θ̇), the gravity forces g(θ) and the tip's Jᵀ F_tip (MR §8.1.3).

use super::common::{ad_transpose, ad_v_transpose, dot, gravity_twist};
use crate::error::Result;
use crate::model::robot::DynamicsModel;
use crate::model::{Robot, Workspace};
use crate::rigid::{Twist, Wrench};
use nalgebra::{DVector, Vector3};

/// # Inverse dynamics (Chapter 8)
impl Robot {
    /// The forward pass of Newton-Euler (MR eq. 8.50-8.52), writing T_{i,i−1}, V_i and V̇_i into the
    /// workspace: T_{i,i−1} = e^{−[A_i]θ_i} M_{i−1,i}⁻¹, V_i = [Ad_{T_{i,i−1}}] V_{i−1} + A_i θ̇_i,
    /// V̇_i = [Ad_{T_{i,i−1}}] V̇_{i−1} + [ad_{V_i}] A_i θ̇_i + A_i θ̈_i, from V_0 = 0 and
    /// V̇_0 = (0, −g).
    pub(super) fn forward_twists_accels(
        frames: &DynamicsModel,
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
    pub(super) fn backward_wrenches_torques(frames: &DynamicsModel, ws: &Workspace, f_tip: &Wrench, tau: &mut [f64]) {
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
    /// [`Error::Model`](crate::Error::Model) for a robot without link frames and inertias; [`Error::Shape`](crate::Error::Shape) or
    /// [`Error::NonFinite`](crate::Error::NonFinite) for bad joint vectors, gravity or tip wrench.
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
        let d = self.check_state(&[("q", q), ("dq", dq), ("ddq", ddq)], gravity, f_tip, ("tau", tau))?;
        // In joint-aligned frames when the chain has them (crate::kernels::dynamics): τ does not
        // depend on the link frames, and there the joint transforms are cheap.
        if let Some(kernel) = &d.kernel {
            let f = crate::kernels::dynamics::six_of(f_tip);
            kernel.rnea_one(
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

    /// Inverse dynamics with θ̇ and θ̈ each given or zero (`None`), into `tau`: the shared body of
    /// the parts of τ below, without allocating.
    #[allow(clippy::too_many_arguments)] // the state, gravity, the tip wrench and the output
    fn inverse_dynamics_parts(
        &self,
        ws: &mut Workspace,
        q: &[f64],
        dq: Option<&[f64]>,
        ddq: Option<&[f64]>,
        gravity: &Vector3<f64>,
        f_tip: &Wrench,
        tau: &mut [f64],
    ) -> Result<()> {
        // A zero joint vector is the workspace's own: taken out for the call and put back.
        let zeros = std::mem::take(&mut ws.zeros);
        let done = self.inverse_dynamics_parts_with(ws, q, dq, ddq.unwrap_or(&zeros), &zeros, gravity, f_tip, tau);
        ws.zeros = zeros;
        done
    }

    /// [`Robot::inverse_dynamics_parts`] with its zeros given: without θ̇, on the kernel's
    /// Newton-Euler at rest (the velocity terms, exact zeros, left out).
    #[allow(clippy::too_many_arguments)]
    fn inverse_dynamics_parts_with(
        &self,
        ws: &mut Workspace,
        q: &[f64],
        dq: Option<&[f64]>,
        ddq: &[f64],
        zeros: &[f64],
        gravity: &Vector3<f64>,
        f_tip: &Wrench,
        tau: &mut [f64],
    ) -> Result<()> {
        if dq.is_none() {
            let d = self.check_state(&[("q", q), ("dq", zeros), ("ddq", ddq)], gravity, f_tip, ("tau", tau))?;
            if let Some(kernel) = &d.kernel {
                let f = crate::kernels::dynamics::six_of(f_tip);
                let g = [gravity.x, gravity.y, gravity.z];
                kernel.rnea_at_rest(q, ddq, g, &f, &mut ws.motions, &mut ws.rnea, tau);
                return Ok(());
            }
        }
        self.inverse_dynamics_into(ws, q, dq.unwrap_or(zeros), ddq, gravity, f_tip, tau)
    }

    /// The velocity-product terms c(θ, θ̇) (MR eq. 8.58), written into `c` (n): inverse dynamics
    /// with θ̈ = 0, g = 0 and no tip wrench (the book's `VelQuadraticForces`).
    ///
    /// # Errors
    /// As [`Robot::inverse_dynamics_into`].
    pub fn velocity_forces_into(&self, ws: &mut Workspace, q: &[f64], dq: &[f64], c: &mut [f64]) -> Result<()> {
        self.inverse_dynamics_parts(ws, q, Some(dq), None, &Vector3::zeros(), &Wrench::default(), c)
    }

    /// The velocity-product terms c(θ, θ̇) (allocating; see [`Robot::velocity_forces_into`]).
    ///
    /// # Errors
    /// As [`Robot::inverse_dynamics_into`].
    pub fn velocity_forces(&self, q: &[f64], dq: &[f64]) -> Result<DVector<f64>> {
        let mut c = DVector::zeros(self.dof());
        self.velocity_forces_into(&mut self.workspace(), q, dq, c.as_mut_slice())?;
        Ok(c)
    }

    /// The gravity torques g(θ) (MR eq. 8.58), written into `g` (n): inverse dynamics with
    /// θ̇ = θ̈ = 0 (the book's `GravityForces`).
    ///
    /// # Errors
    /// As [`Robot::inverse_dynamics_into`].
    pub fn gravity_forces_into(
        &self,
        ws: &mut Workspace,
        q: &[f64],
        gravity: &Vector3<f64>,
        g: &mut [f64],
    ) -> Result<()> {
        let d = self.check_state(&[("q", q)], gravity, &Wrench::default(), ("g", g))?;
        match &d.kernel {
            // Gravity's own pass: every link's acceleration is gravity's alone.
            Some(kernel) => {
                let gv = [gravity.x, gravity.y, gravity.z];
                kernel.gravity_torques(q, gv, &mut ws.motions, &mut ws.rnea, g);
                Ok(())
            }
            None => self.inverse_dynamics_parts(ws, q, None, None, gravity, &Wrench::default(), g),
        }
    }

    /// The gravity torques g(θ) (allocating; see [`Robot::gravity_forces_into`]).
    ///
    /// # Errors
    /// As [`Robot::inverse_dynamics_into`].
    pub fn gravity_forces(&self, q: &[f64], gravity: &Vector3<f64>) -> Result<DVector<f64>> {
        let mut g = DVector::zeros(self.dof());
        self.gravity_forces_into(&mut self.workspace(), q, gravity, g.as_mut_slice())?;
        Ok(g)
    }

    /// The joint torques Jᵀ(θ) F_tip that resist a tip wrench F_tip in {n+1} (the book's
    /// `EndEffectorForces`), written into `tau` (n).
    ///
    /// # Errors
    /// As [`Robot::inverse_dynamics_into`].
    pub fn end_effector_forces_into(
        &self,
        ws: &mut Workspace,
        q: &[f64],
        f_tip: &Wrench,
        tau: &mut [f64],
    ) -> Result<()> {
        self.inverse_dynamics_parts(ws, q, None, None, &Vector3::zeros(), f_tip, tau)
    }

    /// The joint torques Jᵀ(θ) F_tip (allocating; see [`Robot::end_effector_forces_into`]).
    ///
    /// # Errors
    /// As [`Robot::inverse_dynamics_into`].
    pub fn end_effector_forces(&self, q: &[f64], f_tip: &Wrench) -> Result<DVector<f64>> {
        let mut tau = DVector::zeros(self.dof());
        self.end_effector_forces_into(&mut self.workspace(), q, f_tip, tau.as_mut_slice())?;
        Ok(tau)
    }

    /// M(θ) x by one Newton-Euler pass: inverse dynamics with θ̇ = 0, θ̈ = x, no gravity and no
    /// tip wrench, written into `out` (n).
    pub(crate) fn mass_times_into(&self, ws: &mut Workspace, q: &[f64], x: &[f64], out: &mut [f64]) -> Result<()> {
        self.inverse_dynamics_parts(ws, q, None, Some(x), &Vector3::zeros(), &Wrench::default(), out)
    }
}
