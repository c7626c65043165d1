//! Kinetic and potential energy of an open chain (MR §8.1.1: K = ½ θ̇ᵀ M θ̇, P = −Σ m_i gᵀ p_i).

use crate::error::{ensure_finite, Result};
use crate::model::{Robot, Workspace};
use nalgebra::Vector3;

/// # Energies (Chapter 8)
impl Robot {
    /// The kinetic energy ½ θ̇ᵀ M(θ) θ̇ (MR eq. 8.59), with M(θ) θ̇ from one Newton-Euler pass
    /// (inverse dynamics with θ̇ = 0 and θ̈ = θ̇), so without forming M.
    ///
    /// # Errors
    /// As [`Robot::inverse_dynamics_into`].
    pub fn kinetic_energy_into(&self, ws: &mut Workspace, q: &[f64], dq: &[f64]) -> Result<f64> {
        let mut m_dq = std::mem::take(&mut ws.joint_vector);
        let done = self.mass_times_into(ws, q, dq, &mut m_dq);
        let k = 0.5 * dq.iter().zip(&m_dq).map(|(a, b)| a * b).sum::<f64>();
        ws.joint_vector = m_dq;
        done.map(|()| k)
    }

    /// The kinetic energy (see [`Robot::kinetic_energy_into`]).
    ///
    /// # Errors
    /// As [`Robot::inverse_dynamics_into`].
    pub fn kinetic_energy(&self, q: &[f64], dq: &[f64]) -> Result<f64> {
        self.kinetic_energy_into(&mut self.workspace(), q, dq)
    }

    /// The potential energy in a uniform gravity field: P(θ) = −Σ_i m_i gᵀ r_i, with r_i the
    /// centre of mass of link i in {s} (read from G_i, MR eq. 8.42's off-diagonal block), so that
    /// g(θ) = ∂P/∂θ.
    ///
    /// # Errors
    /// As [`Robot::inverse_dynamics_into`].
    pub fn potential_energy(&self, q: &[f64], gravity: &Vector3<f64>) -> Result<f64> {
        self.potential_energy_into(&mut self.workspace(), q, gravity)
    }

    /// The potential energy (see [`Robot::potential_energy`]) on a kept workspace: on the
    /// compiled chain, the links' first moments summed along one walk of the poses; else from
    /// the links' poses and centres of mass in the book's form. The two agree to rounding.
    ///
    /// # Errors
    /// As [`Robot::inverse_dynamics_into`].
    pub fn potential_energy_into(&self, ws: &mut Workspace, q: &[f64], gravity: &Vector3<f64>) -> Result<f64> {
        let d = self.dynamics_model()?;
        ensure_finite("gravity", gravity.as_slice())?;
        if let Some(kernel) = &d.kernel {
            self.check_vector("q", q)?;
            return Ok(kernel.potential_energy(q, [gravity.x, gravity.y, gravity.z], &mut ws.motions));
        }
        self.potential_energy_book(q, gravity)
    }

    /// P in the book's form: the links' poses, then their centres of mass read from G_i.
    pub(crate) fn potential_energy_book(&self, q: &[f64], gravity: &Vector3<f64>) -> Result<f64> {
        let d = self.dynamics_model()?;
        let mut p = 0.0;
        self.link_poses_each(q, |i, t| {
            let Some(g) = d.g.get(i) else { return };
            let m = g[(3, 3)];
            if m != 0.0 {
                // In a frame whose origin is not at the centre of mass, G = [[I_c − m[r]², m[r]],
                // [m[r]ᵀ, m·1]] (MR eq. 8.42 with T = (I, −r)), r the CoM in that frame.
                let b = g.fixed_view::<3, 3>(0, 3);
                let r = Vector3::new(b[(2, 1)], b[(0, 2)], b[(1, 0)]) / m;
                p -= m * gravity.dot(&t.transform_point(&r));
            }
        })?;
        Ok(p)
    }
}

#[cfg(test)]
mod tests {
    use crate::dynamics::common::test_state::{state, G};
    use crate::model::load;
    use crate::rigid::Wrench;
    use approx::assert_relative_eq;
    use nalgebra::DVector;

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
    fn the_potential_energy_kernel_equals_the_book_form() {
        use crate::model::samples::{mixed_robot, random_chain, sliding_first_robot};
        let mut robots: Vec<_> = ["ur5", "three_link", "planar_3r", "panda"]
            .iter()
            .map(|n| load(n).unwrap())
            .collect();
        robots.extend([
            mixed_robot(),
            sliding_first_robot(),
            random_chain(1),
            random_chain(9),
            random_chain(40),
        ]);
        for r in robots {
            assert!(r.dynamics_model().unwrap().kernel.is_some(), "{}", r.name());
            for seed in [0.3, 1.1, 2.9] {
                let (q, _, _) = state(r.dof(), seed);
                let fast = r.potential_energy(&q, &G).unwrap();
                let book = r.potential_energy_book(&q, &G).unwrap();
                assert!(
                    (fast - book).abs() <= 1e-12 * book.abs().max(1.0),
                    "{}: {fast} vs {book}",
                    r.name()
                );
            }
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
}
