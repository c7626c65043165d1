//! Forward dynamics θ̈ = M⁻¹(τ − h) by the articulated-body algorithm (MR §8.5; Featherstone's
//! ABA in the book's notation).

use super::common::{ad_transpose, ad_v_transpose, congruence, gravity_twist};
use crate::error::{massless_joint, Result};
use crate::model::robot::DynamicsModel;
use crate::model::{Robot, Workspace};
use crate::rigid::{Twist, Wrench};
use nalgebra::{DVector, Vector3, Vector6};

/// The articulated-body kernel's scratch: the motions, the per-joint quantities and the compiled
/// kernel's outputs.
type AbaScratch<'a> = (
    &'a mut [[f64; 3]],
    &'a mut [crate::kernels::dynamics::AbaJoint<f64>],
    &'a mut [f64],
);

/// # Forward dynamics (Chapter 8)
impl Robot {
    /// Forward dynamics by the articulated-body algorithm, O(n): θ̈ with
    /// M(θ)θ̈ = τ − c(θ, θ̇) − g(θ) − Jᵀ(θ) F_tip (MR §8.5, solved recursively as in Featherstone's
    /// ABA, in the book's frames and conventions).
    ///
    /// # Errors
    /// As [`Robot::inverse_dynamics_into`], and [`Error::Model`](crate::Error::Model) if an articulated inertia is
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
            &[("q", q), ("dq", dq), ("tau", tau)],
            gravity,
            f_tip,
            ("ddq", ddq.as_slice()),
        )?;
        match &d.kernel {
            Some(kernel) => {
                let mut scratch = vec![crate::kernels::dynamics::AbaJoint::zero(); n];
                let mut motions = vec![[0.0; 3]; n];
                let mut out = vec![0.0; crate::kernels::compiled::aba_outputs(n)];
                Self::aba_kernel(
                    kernel,
                    q,
                    dq,
                    tau,
                    gravity,
                    f_tip,
                    (&mut motions, &mut scratch, &mut out),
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
    /// As [`Robot::forward_dynamics`]; [`Error::Shape`](crate::Error::Shape) unless `ddq` has n entries.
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
        let d = self.check_state(&[("q", q), ("dq", dq), ("tau", tau)], gravity, f_tip, ("ddq", ddq))?;
        if let Some(kernel) = &d.kernel {
            let scratch = (&mut ws.motions[..], &mut ws.aba[..], &mut ws.compiled[..]);
            Self::aba_kernel(kernel, q, dq, tau, gravity, f_tip, scratch, ddq)
        } else {
            ddq.copy_from_slice(Self::articulated_body(d, q, dq, tau, gravity, f_tip)?.as_slice());
            Ok(())
        }
    }

    /// The articulated-body algorithm in joint-aligned frames (crate::kernels::dynamics), compiled
    /// for the robot where it is (`crate::kernels::compiled`): θ̈ does
    /// not depend on the link frames, and there the joint transforms are cheap.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn aba_kernel(
        kernel: &crate::kernels::dynamics::DynamicsChain,
        q: &[f64],
        dq: &[f64],
        tau: &[f64],
        gravity: &Vector3<f64>,
        f_tip: &Wrench,
        (motions, scratch, out): AbaScratch<'_>,
        ddq: &mut [f64],
    ) -> Result<()> {
        let f = crate::kernels::dynamics::six_of(f_tip);
        let g = [gravity.x, gravity.y, gravity.z];
        let (worst, joint) = kernel.aba_one(q, dq, tau, g, &f, motions, scratch, out, ddq);
        if worst <= f64::EPSILON {
            return Err(massless_joint(joint));
        }
        Ok(())
    }

    /// The three passes of the articulated-body algorithm in the given link frames.
    pub(super) fn articulated_body(
        frames: &DynamicsModel,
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
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dynamics::common::test_state::{state, G};
    use crate::model::load;
    use approx::assert_relative_eq;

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
}
