//! The derivatives of the dynamics: ∂τ/∂θ, ∂τ/∂θ̇ and ∂τ/∂θ̈ = M of the Newton-Euler inverse
//! dynamics, and from them ∂θ̈/∂θ, ∂θ̈/∂θ̇ and ∂θ̈/∂τ = M⁻¹ of the forward dynamics, analytic and
//! in O(n²) (the book's Chapter 8 recursions, differentiated).
//!
//! Every quantity is in {s}, where a joint's motion is simple: moving θ_k turns every body from
//! link k on about S_k, so a twist X attached to them changes by [ad_{S_k}] X, a wrench F by
//! −[ad_{S_k}]ᵀ F and an inertia G by −[ad_{S_k}]ᵀ G − G [ad_{S_k}]. With S_i the screw axes in
//! {s} (the space Jacobian's columns), V_i = V_{i−1} + S_i θ̇_i the links' twists,
//! A_i = A_{i−1} + S_i θ̈_i + [ad_{V_i}] S_i θ̇_i their accelerations from A_0 = (0, −g), G_i
//! their inertias, F_i = G_i A_i − [ad_{V_i}]ᵀ G_i V_i their wrenches and
//! Φ_i = Σ_{j≥i} F_j + F_tip the wrench joint i carries, τ_i = S_iᵀ Φ_i. Of V_j and A_j (j ≥ k)
//! only the parts that come from the joints before k do not turn with the bodies; what that
//! leaves is, per joint k,
//!
//!   ΔV_k = [ad_{V_{k−1}}] S_k,   a_k = [ad_{A_{k−1}}] S_k + [ad_{V_{k−1}}] ΔV_k,
//!
//! and per link the 6×6 B_i = −G_i [ad_{V_i}] − [ad_{V_i}]ᵀ G_i + [G_i V_i]˜ (with
//! [F]˜ V = −[ad_V]ᵀ F), so that the change of F_j is −[ad_{S_k}]ᵀ F_j + G_j a_k + B_j ΔV_k.
//! Summed from the tip as the composites Ĝ_i = Σ_{j≥i} G_j and B̂_i = Σ_{j≥i} B_j (the turn of
//! S_i cancels the turn of Φ_i where i ≥ k):
//!
//!   ∂τ_i/∂θ_k = S_iᵀ (Ĝ_i a_k + B̂_i ΔV_k)                                    for i ≥ k,
//!   ∂τ_i/∂θ_k = S_iᵀ (Ĝ_k a_k + B̂_k ΔV_k − [ad_{S_k}]ᵀ Φ_k)                  for i < k,
//!   ∂τ_i/∂θ̇_k = S_iᵀ (2 Ĝ_m ΔV_k + B̂_m S_k),   M_ik = S_iᵀ Ĝ_m S_k,   m = max(i, k).
//!
//! This is the result of Carpentier and Mansard (RSS 2018) for Pinocchio's RNEA derivatives,
//! here derived and written in the book's conventions. The tip wrench turns with the last link,
//! so it enters through Φ only; gravity is A_0's, which does not turn.

use super::common::{congruence, gravity_twist};
use crate::error::{Error, Result};
use crate::model::robot::DynamicsModel;
use crate::model::DerivativeLink;
use crate::model::{Robot, Workspace};
use crate::rigid::{Se3, Wrench};
use nalgebra::{DMatrix, Matrix6, Vector3, Vector6};

/// [ad_x] y = (ω_x × ω_y, ω_x × v_y + v_x × ω_y).
fn ad(x: &Vector6<f64>, y: &Vector6<f64>) -> Vector6<f64> {
    let (wx, vx) = (x.fixed_rows::<3>(0), x.fixed_rows::<3>(3));
    let (wy, vy) = (y.fixed_rows::<3>(0), y.fixed_rows::<3>(3));
    let w = wx.cross(&wy);
    let v = wx.cross(&vy) + vx.cross(&wy);
    Vector6::new(w.x, w.y, w.z, v.x, v.y, v.z)
}

/// [ad_x]ᵀ F = (−ω × m − v × f, −ω × f).
fn ad_t(x: &Vector6<f64>, f: &Vector6<f64>) -> Vector6<f64> {
    let (w, v) = (x.fixed_rows::<3>(0), x.fixed_rows::<3>(3));
    let (m, ff) = (f.fixed_rows::<3>(0), f.fixed_rows::<3>(3));
    let a = -w.cross(&m) - v.cross(&ff);
    let b = -w.cross(&ff);
    Vector6::new(a.x, a.y, a.z, b.x, b.y, b.z)
}

/// [F]˜ for F = (m, f): the 6×6 with [F]˜ V = −[ad_V]ᵀ F.
fn wrench_cross(f: &Vector6<f64>) -> Matrix6<f64> {
    let m = crate::rigid::skew(&f.fixed_rows::<3>(0).into_owned());
    let ff = crate::rigid::skew(&f.fixed_rows::<3>(3).into_owned());
    let mut x = Matrix6::zeros();
    x.fixed_view_mut::<3, 3>(0, 0).copy_from(&-m);
    x.fixed_view_mut::<3, 3>(0, 3).copy_from(&-ff);
    x.fixed_view_mut::<3, 3>(3, 0).copy_from(&-ff);
    x
}

fn singular() -> Error {
    Error::Model {
        what: "mass matrix".into(),
        reason: "M(θ) is not positive definite here (a joint that moves no mass)".into(),
    }
}

/// The n × n identity into `x` (row-major).
fn unit_into(x: &mut [f64], n: usize) {
    x.fill(0.0);
    for i in 0..n {
        x[i * n + i] = 1.0;
    }
}

/// M⁻¹ from the recursion is symmetric to rounding; made exactly so.
fn symmetrize(x: &mut [f64], n: usize) {
    for i in 0..n {
        for j in i + 1..n {
            let y = 0.5 * (x[i * n + j] + x[j * n + i]);
            x[i * n + j] = y;
            x[j * n + i] = y;
        }
    }
}

fn check_square(what: &'static str, n: usize, x: &[f64]) -> Result<()> {
    if x.len() == n * n {
        Ok(())
    } else {
        Err(Error::Shape {
            what,
            expected: format!("({n}, {n})"),
            got: format!("{} values", x.len()),
        })
    }
}

/// From this many joints on, −M⁻¹ ∂τ/∂x goes through the articulated-body recursion (72 n²
/// multiply-adds for M⁻¹ and both) rather than two blocked products with M⁻¹ (2n³): the
/// recursion's short rows lose to the products below it (the native harness, random chains of
/// 12 to 96 joints: the products win to n = 48, the recursion at n = 96).
const ARTICULATED_COLUMNS_MIN: usize = 64;

/// From this many joints on, M⁻¹ itself comes from the articulated-body recursion (O(n²)) rather
/// than from the Cholesky factor of the mass matrix (O(n³), but with a smaller constant: on the
/// UR5 and the Panda, `make bench`'s paired rounds measured 0.48-0.6x Pinocchio with Cholesky
/// against 0.66-0.8x with the recursion; from n = 12 the recursion wins).
const ARTICULATED_INVERSE_MIN: usize = 12;

/// # Derivatives of the dynamics (Chapter 8)
impl Robot {
    /// The derivatives of the inverse dynamics τ(θ, θ̇, θ̈) (MR eq. 8.50-8.56) at one state, with
    /// gravity and the tip wrench F_tip in {n+1} as in [`Robot::inverse_dynamics_into`]: ∂τ/∂θ
    /// into `dtau_dq`, ∂τ/∂θ̇ into `dtau_ddq` and ∂τ/∂θ̈ = M(θ) into `m`, each n × n and
    /// row-major (entry (i, k) is ∂τ_i/∂x_k). Analytic, O(n²): the Newton-Euler recursion
    /// differentiated (see the module's notes), not differences.
    ///
    /// # Errors
    /// As [`Robot::inverse_dynamics_into`]; [`Error::Shape`] unless each output has n² entries.
    ///
    /// # Example
    /// ```
    /// use screwkit::rigid::Wrench;
    /// use nalgebra::Vector3;
    /// let r = screwkit::model::load("ur5").unwrap();
    /// let (q, dq, ddq) = ([0.1, -0.4, 0.9, 0.2, -1.0, 0.5], [0.3; 6], [0.0; 6]);
    /// let g = Vector3::new(0.0, 0.0, -9.81);
    /// let (dtau_dq, dtau_ddq, m) = r.inverse_dynamics_derivatives(&q, &dq, &ddq, &g, &Wrench::default()).unwrap();
    /// // ∂τ/∂θ̈ is the mass matrix
    /// assert!((m - r.mass_matrix(&q).unwrap()).amax() < 1e-12);
    /// // and ∂τ/∂θ̇ at θ̇ is 2C minus the part that is not symmetric in θ̇: (∂τ/∂θ̇) θ̇ = 2c
    /// let c = r.velocity_forces(&q, &dq).unwrap();
    /// let twice = dtau_ddq * nalgebra::DVector::from_column_slice(&dq);
    /// assert!((twice - 2.0 * c).amax() < 1e-12);
    /// # let _ = dtau_dq;
    /// ```
    #[allow(clippy::too_many_arguments, clippy::many_single_char_names)]
    pub fn inverse_dynamics_derivatives_into(
        &self,
        ws: &mut Workspace,
        q: &[f64],
        dq: &[f64],
        ddq: &[f64],
        gravity: &Vector3<f64>,
        f_tip: &Wrench,
        dtau_dq: &mut [f64],
        dtau_ddq: &mut [f64],
        m: &mut [f64],
    ) -> Result<()> {
        let n = self.dof();
        let d = self.check_state(
            &[("q", q), ("dq", dq), ("ddq", ddq)],
            gravity,
            f_tip,
            ("tau", &ws.zeros),
        )?;
        check_square("dtau_dq", n, dtau_dq)?;
        check_square("dtau_ddq", n, dtau_ddq)?;
        check_square("M", n, m)?;
        Self::derivatives_with(d, ws, q, dq, ddq, gravity, f_tip, dtau_dq, dtau_ddq, m);
        // ∂τ/∂θ̈ is M: the mass matrix's own numbers, bit for bit, on every path.
        self.mass_matrix_into(ws, q, m)
    }

    /// ∂τ/∂θ and ∂τ/∂θ̇ on checked inputs: on the compiled chain when the robot has one (in
    /// joint 0's frame), else in the book's form (which writes M into `m` too).
    #[allow(clippy::too_many_arguments)]
    fn derivatives_with(
        d: &DynamicsModel,
        ws: &mut Workspace,
        q: &[f64],
        dq: &[f64],
        ddq: &[f64],
        gravity: &Vector3<f64>,
        f_tip: &Wrench,
        dtau_dq: &mut [f64],
        dtau_ddq: &mut [f64],
        m: &mut [f64],
    ) {
        match &d.kernel {
            Some(kernel) => kernel.rnea_derivatives(
                q,
                dq,
                ddq,
                [gravity.x, gravity.y, gravity.z],
                &crate::kernels::dynamics::six_of(f_tip),
                &mut ws.motions,
                &mut ws.derivatives_kernel,
                &mut ws.derivatives_columns,
                dtau_dq,
                dtau_ddq,
            ),
            None => Self::derivatives_passes(d, &mut ws.derivatives, q, dq, ddq, gravity, f_tip, dtau_dq, dtau_ddq, m),
        }
    }

    /// The two passes of the derivatives (see the module's notes), on checked inputs.
    #[allow(clippy::too_many_arguments, clippy::many_single_char_names)]
    fn derivatives_passes(
        d: &DynamicsModel,
        links: &mut [DerivativeLink],
        q: &[f64],
        dq: &[f64],
        ddq: &[f64],
        gravity: &Vector3<f64>,
        f_tip: &Wrench,
        dtau_dq: &mut [f64],
        dtau_ddq: &mut [f64],
        m: &mut [f64],
    ) {
        let n = q.len();
        // Forward: T_{i,0}, S_i, ΔV_i, a_i, G_i, B_i and F_i in {s}.
        let mut t_i0 = Se3::identity();
        let (mut v, mut acc) = (Vector6::zeros(), gravity_twist(gravity).to_vector());
        for (i, link) in links.iter_mut().enumerate() {
            t_i0 = d.transform(i, q[i]) * t_i0;
            let s = t_i0.inverse().transform_twist(&d.axis(i)).to_vector();
            let dv = ad(&v, &s);
            link.a = ad(&acc, &s) + ad(&v, &dv);
            link.dv = dv;
            link.s = s;
            v += s * dq[i];
            acc += s * ddq[i] + ad(&v, &s) * dq[i];
            let g = congruence(&t_i0, &d.inertia(i));
            let gv = g * v;
            // [ad_V]ᵀ G column by column: each column of G is a wrench.
            let mut ad_t_g = Matrix6::zeros();
            for (mut out, col) in ad_t_g.column_iter_mut().zip(g.column_iter()) {
                out.copy_from(&ad_t(&v, &col.into_owned()));
            }
            link.b = wrench_cross(&gv) - ad_t_g - ad_t_g.transpose();
            link.f = g * acc - ad_t(&v, &gv);
            link.g = g;
        }
        // The tip wrench in {s}: [Ad_{T_{n+1,s}}]ᵀ F_tip.
        let t_tip = d.tip() * t_i0;
        let r_t = t_tip.rotation().matrix().transpose();
        let p = t_tip.translation();
        let (fm, ff) = (r_t * (f_tip.m - p.cross(&f_tip.f)), r_t * f_tip.f);
        let mut phi = Vector6::new(fm.x, fm.y, fm.z, ff.x, ff.y, ff.z);
        // Backward: the composites from the tip, then row and column k of each output.
        let (mut g_hat, mut b_hat) = (Matrix6::zeros(), Matrix6::zeros());
        for k in (0..n).rev() {
            g_hat += links[k].g;
            b_hat += links[k].b;
            phi += links[k].f;
            let (s, dv, a) = (links[k].s, links[k].dv, links[k].a);
            links[k].p = g_hat * s;
            links[k].r = b_hat.tr_mul(&s);
            let g_dv = g_hat * dv;
            let u = g_hat * a + b_hat * dv - ad_t(&s, &phi);
            let w = 2.0 * g_dv + b_hat * s;
            for (i, li) in links.iter().enumerate().skip(k) {
                dtau_dq[i * n + k] = li.p.dot(&a) + li.r.dot(&dv);
                dtau_ddq[i * n + k] = 2.0 * li.p.dot(&dv) + li.r.dot(&s);
                let mik = li.p.dot(&s);
                m[i * n + k] = mik;
                m[k * n + i] = mik;
            }
            for (i, li) in links[..k].iter().enumerate() {
                dtau_dq[i * n + k] = li.s.dot(&u);
                dtau_ddq[i * n + k] = li.s.dot(&w);
            }
        }
    }

    /// The derivatives of the inverse dynamics (allocating; see
    /// [`Robot::inverse_dynamics_derivatives_into`]): (∂τ/∂θ, ∂τ/∂θ̇, M).
    ///
    /// # Errors
    /// As [`Robot::inverse_dynamics_derivatives_into`].
    pub fn inverse_dynamics_derivatives(
        &self,
        q: &[f64],
        dq: &[f64],
        ddq: &[f64],
        gravity: &Vector3<f64>,
        f_tip: &Wrench,
    ) -> Result<(DMatrix<f64>, DMatrix<f64>, DMatrix<f64>)> {
        let n = self.dof();
        let (mut a, mut b, mut c) = (vec![0.0; n * n], vec![0.0; n * n], vec![0.0; n * n]);
        let mut ws = self.workspace();
        self.inverse_dynamics_derivatives_into(&mut ws, q, dq, ddq, gravity, f_tip, &mut a, &mut b, &mut c)?;
        Ok((
            DMatrix::from_row_slice(n, n, &a),
            DMatrix::from_row_slice(n, n, &b),
            DMatrix::from_row_slice(n, n, &c),
        ))
    }

    /// The derivatives of the forward dynamics θ̈(θ, θ̇, τ) (MR §8.5) at one state: ∂θ̈/∂θ into
    /// `dddq_dq`, ∂θ̈/∂θ̇ into `dddq_ddq` and ∂θ̈/∂τ = M⁻¹ into `minv` (each n × n, row-major),
    /// from ∂θ̈/∂x = −M⁻¹ ∂τ/∂x at θ̈ = FD(θ, θ̇, τ) (τ(θ, θ̇, FD(θ, θ̇, τ)) = τ, differentiated),
    /// where M⁻¹ comes from the articulated-body recursion in O(n²) (on chains of 12 joints or
    /// more; below, and for inertias not of rigid-body form, from M's Cholesky factor), and
    /// M⁻¹ ∂τ/∂x from two matrix products or, from 64 joints, the same recursion. The forward
    /// dynamics θ̈ itself is written into `ddq` (n): on the compiled chain it is
    /// M⁻¹ (τ − h) from the derivatives' own passes, equal to [`Robot::forward_dynamics_into`]'s
    /// to rounding (M's conditioning), not bit for bit.
    ///
    /// # Errors
    /// As [`Robot::forward_dynamics_into`]; [`Error::Shape`] unless each output has n² entries.
    #[allow(clippy::too_many_arguments)]
    pub fn forward_dynamics_derivatives_into(
        &self,
        ws: &mut Workspace,
        q: &[f64],
        dq: &[f64],
        tau: &[f64],
        gravity: &Vector3<f64>,
        f_tip: &Wrench,
        ddq: &mut [f64],
        dddq_dq: &mut [f64],
        dddq_ddq: &mut [f64],
        minv: &mut [f64],
    ) -> Result<()> {
        let n = self.dof();
        check_square("dddq_dq", n, dddq_dq)?;
        check_square("dddq_ddq", n, dddq_ddq)?;
        check_square("Minv", n, minv)?;
        let d = self.check_state(&[("q", q), ("dq", dq), ("tau", tau)], gravity, f_tip, ("ddq", ddq))?;
        match &d.kernel {
            Some(kernel) => {
                Self::forward_derivatives_kernel(kernel, ws, q, dq, tau, gravity, f_tip, ddq, dddq_dq, dddq_ddq, minv)
            }
            None => self.forward_derivatives_book(ws, q, dq, tau, gravity, f_tip, ddq, dddq_dq, dddq_ddq, minv),
        }
    }

    /// The forward-dynamics derivatives on the compiled chain, without a separate θ̈: the
    /// derivatives' forward pass at θ̈ = 0 gives M and the bias h = τ(θ, θ̇, 0) by the
    /// composites, then θ̈ = M⁻¹ (τ − h) with M⁻¹ from M's Cholesky factor (or, from
    /// [`ARTICULATED_INVERSE_MIN`] joints, the articulated-body recursion); θ̈'s part is added to
    /// the forward pass (it is linear in θ̈), then the backward pass and −M⁻¹ ∂τ/∂x. This spares
    /// the articulated-body algorithm and the mass matrix's own pass; θ̈ agrees with
    /// [`Robot::forward_dynamics_into`]'s to M's conditioning. −M⁻¹ ∂τ/∂x: two matrix products
    /// below [`ARTICULATED_COLUMNS_MIN`] joints, from it the recursion on the 2n columns.
    #[allow(clippy::too_many_arguments)]
    fn forward_derivatives_kernel(
        kernel: &crate::kernels::dynamics::DynamicsChain,
        ws: &mut Workspace,
        q: &[f64],
        dq: &[f64],
        tau: &[f64],
        gravity: &Vector3<f64>,
        f_tip: &Wrench,
        ddq: &mut [f64],
        dddq_dq: &mut [f64],
        dddq_ddq: &mut [f64],
        minv: &mut [f64],
    ) -> Result<()> {
        let n = q.len();
        let scratch = &mut ws.derivatives_kernel;
        let x = kernel.derivatives_forward(q, dq, None, [gravity.x, gravity.y, gravity.z], &mut ws.motions, scratch);
        let tip = kernel.tip_in_base(&x, &crate::kernels::dynamics::six_of(f_tip));
        // h into `ddq` for now.
        if n < ARTICULATED_INVERSE_MIN {
            kernel.mass_and_bias(&tip, scratch, Some(&mut *minv), ddq);
            let (l, inverse) = ws.dense.split_at_mut(n * n);
            if !crate::linalg::spd_inverse_into(minv, n, l, inverse) {
                return Err(singular());
            }
            minv.copy_from_slice(&inverse[..n * n]);
        } else {
            kernel.mass_and_bias(&tip, scratch, None, ddq);
            unit_into(minv, n);
            if !kernel.articulated_solve(scratch, &mut ws.articulated, &mut [&mut *minv]) {
                return Err(singular());
            }
            symmetrize(minv, n);
        }
        // θ̈ = M⁻¹ (τ − h).
        let r = &mut ws.dense[..n];
        for ((r, t), h) in r.iter_mut().zip(tau).zip(ddq.iter()) {
            *r = t - h;
        }
        for (i, out) in ddq.iter_mut().enumerate() {
            *out = minv[i * n..(i + 1) * n].iter().zip(r.iter()).map(|(a, b)| a * b).sum();
        }
        kernel.add_accelerations(ddq, scratch);
        if n < ARTICULATED_COLUMNS_MIN {
            kernel.derivatives_backward(&tip, scratch, &mut ws.derivatives_columns, false, dddq_dq, dddq_ddq);
            crate::linalg::negative_products_in_place(minv, dddq_dq, dddq_ddq, n, &mut ws.dense[..n * n]);
        } else {
            // −∂τ/∂x, then M⁻¹ on its 2n columns by the recursion.
            kernel.derivatives_backward(&tip, scratch, &mut ws.derivatives_columns, true, dddq_dq, dddq_ddq);
            if !kernel.articulated_solve(scratch, &mut ws.articulated, &mut [dddq_dq, dddq_ddq]) {
                return Err(singular());
            }
        }
        Ok(())
    }

    /// The forward-dynamics derivatives in the book's form (a robot without the compiled chain):
    /// θ̈ from the forward dynamics first, ∂τ/∂x at it (which writes M), then M⁻¹ from M's
    /// Cholesky factor and two products. Nothing is allocated.
    #[allow(clippy::too_many_arguments)]
    fn forward_derivatives_book(
        &self,
        ws: &mut Workspace,
        q: &[f64],
        dq: &[f64],
        tau: &[f64],
        gravity: &Vector3<f64>,
        f_tip: &Wrench,
        ddq: &mut [f64],
        dddq_dq: &mut [f64],
        dddq_ddq: &mut [f64],
        minv: &mut [f64],
    ) -> Result<()> {
        let n = self.dof();
        self.forward_dynamics_into(ws, q, dq, tau, gravity, f_tip, ddq)?;
        let d = self.dynamics_model()?;
        Self::derivatives_passes(
            d,
            &mut ws.derivatives,
            q,
            dq,
            ddq,
            gravity,
            f_tip,
            dddq_dq,
            dddq_ddq,
            minv,
        );
        let (l, inverse) = ws.dense.split_at_mut(n * n);
        if !crate::linalg::spd_inverse_into(minv, n, l, inverse) {
            return Err(singular());
        }
        minv.copy_from_slice(inverse);
        crate::linalg::negative_products_in_place(minv, dddq_dq, dddq_ddq, n, l);
        Ok(())
    }

    /// The derivatives of the forward dynamics (allocating; see
    /// [`Robot::forward_dynamics_derivatives_into`]): (∂θ̈/∂θ, ∂θ̈/∂θ̇, M⁻¹).
    ///
    /// # Errors
    /// As [`Robot::forward_dynamics_derivatives_into`].
    pub fn forward_dynamics_derivatives(
        &self,
        q: &[f64],
        dq: &[f64],
        tau: &[f64],
        gravity: &Vector3<f64>,
        f_tip: &Wrench,
    ) -> Result<(DMatrix<f64>, DMatrix<f64>, DMatrix<f64>)> {
        let n = self.dof();
        let (mut a, mut b, mut c) = (vec![0.0; n * n], vec![0.0; n * n], vec![0.0; n * n]);
        let (mut ws, mut ddq) = (self.workspace(), vec![0.0; n]);
        self.forward_dynamics_derivatives_into(&mut ws, q, dq, tau, gravity, f_tip, &mut ddq, &mut a, &mut b, &mut c)?;
        Ok((
            DMatrix::from_row_slice(n, n, &a),
            DMatrix::from_row_slice(n, n, &b),
            DMatrix::from_row_slice(n, n, &c),
        ))
    }
}

#[cfg(test)]
mod tests {
    use crate::dynamics::common::test_state::{state, G};
    use crate::model::load;
    use crate::model::samples::{mixed_robot, random_chain};
    use crate::model::Robot;
    use crate::rigid::Wrench;
    use nalgebra::{DMatrix, DVector, Vector3};

    fn robots() -> Vec<Robot> {
        let mut robots: Vec<_> = ["ur5", "three_link", "planar_3r", "panda"]
            .iter()
            .map(|n| load(n).unwrap())
            .collect();
        robots.push(mixed_robot());
        robots.extend([1, 2, 5, 9].map(random_chain));
        robots
    }

    fn tip() -> Wrench {
        Wrench::new(Vector3::new(0.3, -1.1, 0.4), Vector3::new(2.0, 0.5, -3.0))
    }

    /// Column k of ∂f/∂x by central differences of f along x_k.
    fn central(n: usize, x: &[f64], h: f64, f: impl Fn(&[f64]) -> DVector<f64>) -> DMatrix<f64> {
        let mut out = DMatrix::zeros(n, n);
        for k in 0..n {
            let (mut xp, mut xm) = (x.to_vec(), x.to_vec());
            xp[k] += h;
            xm[k] -= h;
            out.set_column(k, &((f(&xp) - f(&xm)) / (2.0 * h)));
        }
        out
    }

    fn close(a: &DMatrix<f64>, b: &DMatrix<f64>, rel: f64, what: &str) {
        let tol = rel * b.amax().max(1.0);
        assert!((a - b).amax() <= tol, "{what}: {a} vs {b}");
    }

    #[test]
    fn the_inverse_dynamics_derivatives_are_those_of_central_differences() {
        let g = Vector3::new(0.4, -1.0, -9.81);
        for r in robots() {
            let n = r.dof();
            for scale in [0.2, 1.0] {
                let (q, dq, ddq) = state(n, scale);
                let (a, b, m) = r.inverse_dynamics_derivatives(&q, &dq, &ddq, &g, &tip()).unwrap();
                let tau = |q: &[f64], dq: &[f64], ddq: &[f64]| r.inverse_dynamics(q, dq, ddq, &g, &tip()).unwrap();
                let name = r.name().to_string();
                close(
                    &a,
                    &central(n, &q, 1e-6, |x| tau(x, &dq, &ddq)),
                    1e-7,
                    &format!("{name} dtau/dq"),
                );
                close(
                    &b,
                    &central(n, &dq, 1e-6, |x| tau(&q, x, &ddq)),
                    1e-7,
                    &format!("{name} dtau/ddq"),
                );
                close(&m, &r.mass_matrix(&q).unwrap(), 1e-13, &format!("{name} M"));
            }
        }
    }

    #[test]
    fn the_forward_dynamics_derivatives_are_those_of_central_differences() {
        // With chains on each of the three routes: Cholesky (n < 12), the recursion's M⁻¹ and
        // products (12 ≤ n < 64), the recursion on all columns (n ≥ 64).
        let mut all = robots();
        all.extend([14, 70].map(random_chain));
        for r in all {
            let n = r.dof();
            let (q, dq, tau) = state(n, 0.6);
            let (a, b, minv) = r.forward_dynamics_derivatives(&q, &dq, &tau, &G, &tip()).unwrap();
            // θ̈ from the derivatives' passes is the forward dynamics' to rounding.
            let (mut ws, mut ddq) = (r.workspace(), vec![0.0; n]);
            let (mut x, mut y, mut z) = (vec![0.0; n * n], vec![0.0; n * n], vec![0.0; n * n]);
            r.forward_dynamics_derivatives_into(&mut ws, &q, &dq, &tau, &G, &tip(), &mut ddq, &mut x, &mut y, &mut z)
                .unwrap();
            let fd = r.forward_dynamics(&q, &dq, &tau, &G, &tip()).unwrap();
            let got = DVector::from_column_slice(&ddq);
            assert!(
                (&got - &fd).amax() <= 1e-10 * fd.amax().max(1.0),
                "{}: θ̈ {got} vs {fd}",
                r.name()
            );
            let fd = |q: &[f64], dq: &[f64], tau: &[f64]| r.forward_dynamics(q, dq, tau, &G, &tip()).unwrap();
            let name = r.name().to_string();
            close(
                &a,
                &central(n, &q, 1e-6, |x| fd(x, &dq, &tau)),
                1e-6,
                &format!("{name} dddq/dq"),
            );
            close(
                &b,
                &central(n, &dq, 1e-6, |x| fd(&q, x, &tau)),
                1e-6,
                &format!("{name} dddq/ddq"),
            );
            let identity = minv * r.mass_matrix(&q).unwrap();
            close(&identity, &DMatrix::identity(n, n), 1e-10, &format!("{name} Minv M"));
        }
    }

    #[test]
    fn the_derivatives_check_their_outputs_and_inputs() {
        let r = load("ur5").unwrap();
        let (q, dq, ddq) = state(6, 0.3);
        let mut ws = r.workspace();
        let (mut a, mut b, mut m) = (vec![0.0; 36], vec![0.0; 35], vec![0.0; 36]);
        let err = r
            .inverse_dynamics_derivatives_into(&mut ws, &q, &dq, &ddq, &G, &Wrench::default(), &mut a, &mut b, &mut m)
            .unwrap_err();
        assert!(
            matches!(err, crate::error::Error::Shape { what: "dtau_ddq", .. }),
            "{err:?}"
        );
        let mut bad = q.clone();
        bad[2] = f64::NAN;
        let err = r
            .inverse_dynamics_derivatives(&bad, &dq, &ddq, &G, &Wrench::default())
            .unwrap_err();
        assert!(matches!(err, crate::error::Error::NonFinite { .. }), "{err:?}");
    }
}
