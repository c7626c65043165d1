//! The mass matrix M(θ) (MR §8.4, eq. 8.57; a composite-rigid-body sum M = Σ J_iᵀ G_i J_i), its
//! derivatives ∂M/∂θ_k, the Christoffel symbols and the Coriolis matrix (MR §8.1.2, eq. 8.4).

use super::common::{ad_transpose, congruence, dot, times};
use crate::error::{Error, Result};
use crate::model::robot::DynamicsModel;
use crate::model::{Robot, Workspace};
use crate::rigid::{Se3, Twist};
use nalgebra::{DMatrix, Matrix6, Matrix6xX, Vector6};

/// # The mass matrix and the Coriolis terms (Chapter 8)
impl Robot {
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

    /// The Jacobians of every link frame {i}, 6×n each (columns beyond i are zero):
    /// J_i[:, i] = A_i and J_i[:, j] = [Ad_{T_{i,i−1}}] J_{i−1}[:, j] for j < i.
    #[allow(clippy::needless_range_loop)] // i indexes A_i, θ_i and M_{i-1,i} together
    pub(super) fn link_jacobians(&self, d: &DynamicsModel, q: &[f64]) -> Vec<Matrix6xX<f64>> {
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
    pub(super) fn mass_matrix_derivatives(&self, q: &[f64]) -> Result<Vec<DMatrix<f64>>> {
        let d = self.dynamics_model()?;
        self.check_vector("q", q)?;
        let n = self.dof();
        let jac = self.link_jacobians(d, q);
        let mut dm = vec![DMatrix::zeros(n, n); n];
        for (i, ji) in jac.iter().enumerate() {
            // J_i's columns past i are zero. With X = J_iᵀ G_i ∂J_i/∂θ_k, X[a, c] is
            // (G_iᵀ J_i[:, a]) · ∂J_i[:, c]/∂θ_k, nonzero only for a ≤ i and c < k.
            let cols: Vec<Twist> = (0..=i)
                .map(|c| Twist::from_vector(&ji.column(c).into_owned()))
                .collect();
            let gt = d.g[i].transpose();
            let g_cols: Vec<Vector6<f64>> = (0..=i).map(|a| gt * ji.column(a)).collect();
            for (k, dmk) in dm.iter_mut().enumerate().take(i + 1) {
                for c in 0..k {
                    let dj = cols[c].bracket(&cols[k]).to_vector();
                    for (a, ga) in g_cols.iter().enumerate() {
                        // ∂M/∂θ_k += X + Xᵀ
                        let x = ga.dot(&dj);
                        dmk[(a, c)] += x;
                        dmk[(c, a)] += x;
                    }
                }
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
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dynamics::common::test_state::state;
    use crate::model::load;
    use crate::rigid::Wrench;
    use approx::assert_relative_eq;
    use nalgebra::Vector3;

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
}
