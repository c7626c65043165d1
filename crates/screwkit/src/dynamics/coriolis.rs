//! The Coriolis matrix C(θ, θ̇) of MR eq. 8.14 in O(n²), from the links' twists and inertias in
//! {s} rather than from the Christoffel symbols (which cost O(n⁴) through ∂M/∂θ).
//!
//! With S_j(θ) the screw axes in {s} (the columns of the space Jacobian), V_i = Σ_{j≤i} S_j θ̇_j the
//! twist of link i in {s}, G_i its inertia in {s}, M = Σ_i J_iᵀ G_i J_i with J_i = [S_1 ⋯ S_i 0 ⋯].
//! The columns move as Ṡ_j = [ad_{V_j}] S_j, and G_i as Ġ_i = −[ad_{V_i}]ᵀ G_i − G_i [ad_{V_i}].
//! Then
//!
//!   C = Σ_i J_iᵀ (G_i J̇_i + B_i J_i),  B_i = ½ (−[ad_{V_i}]ᵀ G_i − G_i [ad_{V_i}] + [G_i V_i]˜),
//!
//! where [F]˜ is the 6×6 with [F]˜ V = −[ad_V]ᵀ F. B_i V_i = −[ad_{V_i}]ᵀ G_i V_i gives C θ̇ = c;
//! Ṁ − 2C = Σ_i (J̇_iᵀ G_i J_i − J_iᵀ G_i J̇_i − J_iᵀ [G_i V_i]˜ J_i) is skew-symmetric; and
//! C(θ, x) y = C(θ, y) x, which makes it the Christoffel form C_ij = Σ_k Γ_ijk θ̇_k (the form of
//! Echeandia and Wensing, 2021, which Pinocchio's `computeCoriolisMatrix` also computes). Summed
//! from the tip as composite quantities Ĝ_k = Σ_{i≥k} G_i and B̂_k = Σ_{i≥k} B_i:
//!
//!   C_jk = S_jᵀ (Ĝ_k Ṡ_k + B̂_k S_k) for j ≤ k,   C_jk = (Ĝ_j S_j)ᵀ Ṡ_k + (B̂_jᵀ S_j)ᵀ S_k for j > k.
//!
//! That is the book form, here with 6×6 matrices (for inertias of any form). For rigid bodies
//! the compiled kernel (`kernels::dynamics`) computes the same sums with each inertia, its rate
//! and the composites in their 10-number forms, in joint 0's frame.

use super::common::{ad_v_transpose, congruence};
use crate::error::{Error, Result};
use crate::model::{Robot, Workspace};
use crate::rigid::{skew, Se3, Twist, Wrench};
use nalgebra::{DMatrix, Matrix6, Vector6};

/// [F]˜ for F = (m, f): the 6×6 with [F]˜ V = −[ad_V]ᵀ F = [[−[m], −[f]], [−[f], 0]] V.
fn wrench_cross(f: &Vector6<f64>) -> Matrix6<f64> {
    let m = skew(&f.fixed_rows::<3>(0).into_owned());
    let ff = skew(&f.fixed_rows::<3>(3).into_owned());
    let mut x = Matrix6::zeros();
    x.fixed_view_mut::<3, 3>(0, 0).copy_from(&-m);
    x.fixed_view_mut::<3, 3>(0, 3).copy_from(&-ff);
    x.fixed_view_mut::<3, 3>(3, 0).copy_from(&-ff);
    x
}

/// # The Coriolis matrix (Chapter 8)
impl Robot {
    /// The Coriolis matrix C(θ, θ̇) with C_ij = Σ_k Γ_ijk θ̇_k (MR eq. 8.14), written row-major into
    /// `c` (n × n): c(θ, θ̇) = C θ̇, and Ṁ − 2C is skew-symmetric. O(n²), from the links'
    /// twists and inertias in {s} (see the module's notes); equal to the Christoffel form.
    ///
    /// # Errors
    /// As [`Robot::inverse_dynamics_into`]; [`Error::Shape`] unless `c` has n² entries.
    pub fn coriolis_matrix_into(&self, ws: &mut Workspace, q: &[f64], dq: &[f64], c: &mut [f64]) -> Result<()> {
        let d = self.dynamics_model()?;
        self.check_vector("q", q)?;
        self.check_vector("dq", dq)?;
        let n = self.dof();
        if c.len() != n * n {
            return Err(Error::Shape {
                what: "C",
                expected: format!("({n}, {n})"),
                got: format!("{} values", c.len()),
            });
        }
        if let Some(kernel) = &d.kernel {
            kernel.coriolis(q, dq, &mut ws.motions, &mut ws.coriolis_kernel, c);
            return Ok(());
        }
        let links = &mut ws.coriolis;
        // Forward: T_{i,0}, S_i, V_i, Ṡ_i, G_i and B_i in {s}.
        let (mut t_i0, mut v) = (Se3::identity(), Vector6::zeros());
        for (i, link) in links.iter_mut().enumerate() {
            t_i0 = d.transform(i, q[i]) * t_i0;
            let s = t_i0.inverse().transform_twist(&d.axis(i)).to_vector();
            v += s * dq[i];
            let twist = Twist::from_vector(&v);
            let g = congruence(&t_i0, &d.inertia(i));
            let gv = g * v;
            // [ad_V]ᵀ G column by column: each column of G is a wrench, moved by cross products
            // (half the work of the 6×6 product).
            let mut ad_t_g = Matrix6::zeros();
            for (mut out, col) in ad_t_g.column_iter_mut().zip(g.column_iter()) {
                let w = Wrench::new(col.fixed_rows::<3>(0).into_owned(), col.fixed_rows::<3>(3).into_owned());
                out.copy_from(&ad_v_transpose(&twist, &w).to_vector());
            }
            link.s = s;
            link.s_dot = twist.bracket(&Twist::from_vector(&s)).to_vector();
            link.b = 0.5 * (wrench_cross(&gv) - ad_t_g - ad_t_g.transpose());
            link.g = g;
        }
        // Backward: the composite Ĝ_k and B̂_k from the tip, then row k and column k of C.
        let (mut g_hat, mut b_hat) = (Matrix6::zeros(), Matrix6::zeros());
        for k in (0..n).rev() {
            g_hat += links[k].g;
            b_hat += links[k].b;
            let (s_k, s_dot_k) = (links[k].s, links[k].s_dot);
            let x = g_hat * s_dot_k + b_hat * s_k;
            for j in 0..=k {
                c[j * n + k] = links[j].s.dot(&x);
            }
            let (y, z) = (g_hat * s_k, b_hat.tr_mul(&s_k));
            for j in 0..k {
                c[k * n + j] = y.dot(&links[j].s_dot) + z.dot(&links[j].s);
            }
        }
        Ok(())
    }

    /// The Coriolis matrix (allocating; see [`Robot::coriolis_matrix_into`]).
    ///
    /// # Errors
    /// As [`Robot::coriolis_matrix_into`].
    pub fn coriolis_matrix(&self, q: &[f64], dq: &[f64]) -> Result<DMatrix<f64>> {
        let n = self.dof();
        let mut c = vec![0.0; n * n];
        self.coriolis_matrix_into(&mut self.workspace(), q, dq, &mut c)?;
        Ok(DMatrix::from_row_slice(n, n, &c))
    }
}

#[cfg(test)]
mod tests {
    use crate::dynamics::common::test_state::state;
    use crate::model::load;
    use crate::model::samples::{mixed_robot, random_chain};
    use approx::assert_relative_eq;
    use nalgebra::{DMatrix, DVector};

    /// C from the Christoffel symbols (MR eq. 8.14), the O(n⁴) reference.
    fn christoffel_form(r: &crate::model::Robot, q: &[f64], dq: &[f64]) -> DMatrix<f64> {
        let gamma = r.christoffel(q).unwrap();
        let n = r.dof();
        let dq = DVector::from_column_slice(dq);
        DMatrix::from_fn(n, n, |i, j| (gamma[i].row(j) * &dq)[0])
    }

    #[test]
    fn the_o_n2_coriolis_matrix_is_the_christoffel_form() {
        let mut robots: Vec<_> = ["ur5", "three_link", "planar_3r"]
            .iter()
            .map(|n| load(n).unwrap())
            .collect();
        robots.push(mixed_robot());
        robots.extend([2, 5, 7].map(random_chain));
        for r in robots {
            let n = r.dof();
            for scale in [0.3, 1.1] {
                let (q, dq, _) = state(n, scale);
                let c = r.coriolis_matrix(&q, &dq).unwrap();
                let reference = christoffel_form(&r, &q, &dq);
                let tol = 1e-12 * reference.amax().max(1.0);
                assert!((&c - &reference).amax() <= tol, "{}: {c} vs {reference}", r.name());
            }
        }
    }

    #[test]
    fn the_kernel_equals_the_book_form_and_general_inertias_take_the_book_form() {
        for r in [load("ur5").unwrap(), mixed_robot(), random_chain(7)] {
            let n = r.dof();
            let (q, dq, _) = state(n, 0.4);
            let mut general = r.clone();
            general.dynamics.as_mut().unwrap().kernel = None;
            let (a, b) = (
                r.coriolis_matrix(&q, &dq).unwrap(),
                general.coriolis_matrix(&q, &dq).unwrap(),
            );
            assert!(
                (&a - &b).amax() <= 1e-12 * b.amax().max(1.0),
                "{}: {a} vs {b}",
                r.name()
            );
        }
        // A G_i not of the rigid-body form (an extra 0.05 on one linear diagonal entry): the
        // robot has no compact form, and C is still the Christoffel form of its M.
        let ur5 = load("ur5").unwrap();
        let mut g = ur5.inertias().unwrap().to_vec();
        g[1][(4, 4)] += 0.05;
        let r =
            crate::model::Robot::from_book_lists(ur5.link_frames().unwrap().to_vec(), g, ur5.screws_space().to_vec())
                .unwrap();
        assert!(r.dynamics.as_ref().unwrap().kernel.is_none());
        let (q, dq, _) = state(6, 0.8);
        let (c, reference) = (r.coriolis_matrix(&q, &dq).unwrap(), christoffel_form(&r, &q, &dq));
        assert!((&c - &reference).amax() <= 1e-12 * reference.amax().max(1.0));
    }

    #[test]
    fn the_coriolis_matrix_is_symmetric_in_its_velocity_argument() {
        // C(θ, x) y = C(θ, y) x: the bilinear form of the Christoffel symbols.
        let r = load("ur5").unwrap();
        let (q, x, y) = state(6, 0.7);
        let cx = r.coriolis_matrix(&q, &x).unwrap() * DVector::from_column_slice(&y);
        let cy = r.coriolis_matrix(&q, &y).unwrap() * DVector::from_column_slice(&x);
        assert_relative_eq!(cx, cy, epsilon = 1e-12);
    }

    #[test]
    fn a_wrong_output_length_is_a_shape_error() {
        let r = load("ur5").unwrap();
        let (q, dq, _) = state(6, 0.3);
        let mut c = vec![0.0; 35];
        let err = r.coriolis_matrix_into(&mut r.workspace(), &q, &dq, &mut c).unwrap_err();
        assert!(matches!(err, crate::error::Error::Shape { what: "C", .. }), "{err:?}");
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
}
