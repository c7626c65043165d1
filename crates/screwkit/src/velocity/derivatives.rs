//! The derivatives of the Jacobians: J̇(θ, θ̇) for task-space dynamics and control, and
//! ∂J/∂θ, the second-order term of the forward kinematics, for Hessian-based IK.
//!
//! The space Jacobian's column i is S_i(θ) = [Ad_{e^{[S_1]θ_1}⋯e^{[S_{i−1}]θ_{i−1}}}] S_i, which
//! turns with the joints before it: ∂S_i/∂θ_j = [ad_{S_j}] S_i for j < i, else 0. The body
//! Jacobian's column i turns with the joints after it: ∂B_i/∂θ_j = [ad_{B_i}] B_j for j > i,
//! else 0. So J̇_s's column i is [ad_{V_{i−1}}] S_i with V_{i−1} = Σ_{j<i} S_j θ̇_j, and J̇_b's
//! is [ad_{B_i}] W_i with W_i = Σ_{j>i} B_j θ̇_j.

use crate::error::{Error, Result};
use crate::model::{Frame, Robot, Workspace};
use nalgebra::{Matrix6xX, Vector6};

/// [ad_x] y.
fn ad(x: &Vector6<f64>, y: &Vector6<f64>) -> Vector6<f64> {
    let (wx, vx) = (x.fixed_rows::<3>(0), x.fixed_rows::<3>(3));
    let (wy, vy) = (y.fixed_rows::<3>(0), y.fixed_rows::<3>(3));
    let w = wx.cross(&wy);
    let v = wx.cross(&vy) + vx.cross(&wy);
    Vector6::new(w.x, w.y, w.z, v.x, v.y, v.z)
}

/// `x` holds `len` values, else a shape error saying `expected` (written only then: this is on
/// every call's path).
fn check_len(what: &'static str, expected: impl FnOnce() -> String, len: usize, x: &[f64]) -> Result<()> {
    if x.len() == len {
        Ok(())
    } else {
        Err(Error::Shape {
            what,
            expected: expected(),
            got: format!("{} values", x.len()),
        })
    }
}

/// # Derivatives of the Jacobians (Chapter 5)
impl Robot {
    /// J̇ = dJ/dt at (θ, θ̇), 6×n in the given frame, written row-major into `out` (6n): column i
    /// of J̇_s is [ad_{V_{i−1}}] S_i (V_{i−1} = Σ_{j<i} S_j θ̇_j), of J̇_b it is [ad_{B_i}] W_i
    /// (W_i = Σ_{j>i} B_j θ̇_j). With it, the tip's acceleration is V̇ = J θ̈ + J̇ θ̇.
    ///
    /// # Errors
    /// As [`Robot::fk`] for θ and θ̇; [`Error::Shape`] unless `out` has 6n entries.
    ///
    /// # Example
    /// ```
    /// use screwkit::model::Frame;
    /// let r = screwkit::model::load("ur5").unwrap();
    /// let (q, dq) = ([0.1, -0.4, 0.9, 0.2, -1.0, 0.5], [0.3, -0.2, 0.5, 0.1, 0.0, -0.4]);
    /// let j_dot = r.jacobian_derivative(&q, &dq, Frame::Space).unwrap();
    /// // against the Jacobian a small step along θ̇ later
    /// let h = 1e-6;
    /// let later: Vec<f64> = q.iter().zip(&dq).map(|(a, b)| a + h * b).collect();
    /// let earlier: Vec<f64> = q.iter().zip(&dq).map(|(a, b)| a - h * b).collect();
    /// let diff = (r.jacobian(&later, Frame::Space).unwrap() - r.jacobian(&earlier, Frame::Space).unwrap()) / (2.0 * h);
    /// assert!((j_dot - diff).amax() < 1e-8);
    /// ```
    pub fn jacobian_derivative_into(
        &self,
        ws: &mut Workspace,
        q: &[f64],
        dq: &[f64],
        frame: Frame,
        out: &mut [f64],
    ) -> Result<()> {
        let n = self.dof();
        self.check_joints("dq", dq)?;
        check_len("J_dot", || format!("(6, {n})"), 6 * n, out)?;
        let j = self.jacobian_into(ws, q, frame)?;
        let mut sum = Vector6::zeros();
        let mut column = |i: usize, sum: &mut Vector6<f64>| {
            let c: Vector6<f64> = j.column(i).into_owned();
            let d = match frame {
                Frame::Space => ad(sum, &c),
                Frame::Body => ad(&c, sum),
            };
            for r in 0..6 {
                out[r * n + i] = d[r];
            }
            *sum += c * dq[i];
        };
        match frame {
            Frame::Space => (0..n).for_each(|i| column(i, &mut sum)),
            Frame::Body => (0..n).rev().for_each(|i| column(i, &mut sum)),
        }
        Ok(())
    }

    /// J̇ (allocating; see [`Robot::jacobian_derivative_into`]).
    ///
    /// # Errors
    /// As [`Robot::jacobian_derivative_into`].
    pub fn jacobian_derivative(&self, q: &[f64], dq: &[f64], frame: Frame) -> Result<Matrix6xX<f64>> {
        let n = self.dof();
        let mut out = vec![0.0; 6 * n];
        self.jacobian_derivative_into(&mut self.workspace(), q, dq, frame, &mut out)?;
        Ok(Matrix6xX::from_row_slice(&out))
    }

    /// The first and second derivatives of the forward kinematics: the Jacobian J (6×n, into
    /// `j`, row-major) and ∂J/∂θ as a (6, n, n) array into `h`, with h[r, i, k] = ∂J_ri/∂θ_k:
    /// [ad_{S_k}] S_i for k < i in the space frame, [ad_{B_i}] B_k for k > i in the body frame,
    /// zero elsewhere. The tip's twist to second order is then J Δθ + ½ Σ_k (∂J/∂θ_k Δθ) Δθ_k
    /// in the matching frame's sense (MR §5.1), as Hessian-based IK needs.
    ///
    /// # Errors
    /// As [`Robot::fk`]; [`Error::Shape`] unless `j` has 6n and `h` 6n² entries.
    pub fn fk_derivatives_into(
        &self,
        ws: &mut Workspace,
        q: &[f64],
        frame: Frame,
        j: &mut [f64],
        h: &mut [f64],
    ) -> Result<()> {
        let n = self.dof();
        check_len("J", || format!("(6, {n})"), 6 * n, j)?;
        check_len("H", || format!("(6, {n}, {n})"), 6 * n * n, h)?;
        let jac = self.jacobian_into(ws, q, frame)?;
        for r in 0..6 {
            for i in 0..n {
                j[r * n + i] = jac[(r, i)];
            }
        }
        h.fill(0.0);
        for i in 0..n {
            let ci: Vector6<f64> = jac.column(i).into_owned();
            let range = match frame {
                Frame::Space => 0..i,
                Frame::Body => i + 1..n,
            };
            for k in range {
                let ck: Vector6<f64> = jac.column(k).into_owned();
                let d = match frame {
                    Frame::Space => ad(&ck, &ci),
                    Frame::Body => ad(&ci, &ck),
                };
                for r in 0..6 {
                    h[(r * n + i) * n + k] = d[r];
                }
            }
        }
        Ok(())
    }

    /// (J, [∂J/∂θ_0, …, ∂J/∂θ_{n−1}]) (allocating; see [`Robot::fk_derivatives_into`]).
    ///
    /// # Errors
    /// As [`Robot::fk_derivatives_into`].
    pub fn fk_derivatives(&self, q: &[f64], frame: Frame) -> Result<(Matrix6xX<f64>, Vec<Matrix6xX<f64>>)> {
        let n = self.dof();
        let (mut j, mut h) = (vec![0.0; 6 * n], vec![0.0; 6 * n * n]);
        self.fk_derivatives_into(&mut self.workspace(), q, frame, &mut j, &mut h)?;
        let dj = (0..n)
            .map(|k| Matrix6xX::from_fn(n, |r, i| h[(r * n + i) * n + k]))
            .collect();
        Ok((Matrix6xX::from_row_slice(&j), dj))
    }
}

#[cfg(test)]
mod tests {
    use crate::model::samples::{mixed_robot, random_chain};
    use crate::model::{load, Frame};
    use nalgebra::Matrix6xX;

    #[test]
    fn the_jacobian_derivatives_are_those_of_central_differences() {
        let mut robots = vec![load("ur5").unwrap(), load("panda").unwrap(), mixed_robot()];
        robots.extend([1, 4, 8].map(random_chain));
        let h = 1e-6;
        for r in robots {
            let n = r.dof();
            let q: Vec<f64> = (0..n).map(|i| (0.7 * i as f64 + 0.3).sin()).collect();
            let dq: Vec<f64> = (0..n).map(|i| (1.3 * i as f64 - 0.2).cos()).collect();
            for frame in [Frame::Space, Frame::Body] {
                let jac = |x: &[f64]| r.jacobian(x, frame).unwrap();
                let step = |s: f64| q.iter().zip(&dq).map(|(a, b)| a + s * b).collect::<Vec<_>>();
                let rate = (jac(&step(h)) - jac(&step(-h))) / (2.0 * h);
                let j_dot = r.jacobian_derivative(&q, &dq, frame).unwrap();
                assert!(
                    (&j_dot - &rate).amax() < 1e-8,
                    "{} {frame:?}: {j_dot} vs {rate}",
                    r.name()
                );
                let (j, dj) = r.fk_derivatives(&q, frame).unwrap();
                assert_eq!(j, jac(&q));
                let mut sum = Matrix6xX::zeros(n);
                for (k, djk) in dj.iter().enumerate() {
                    let (mut qp, mut qm) = (q.clone(), q.clone());
                    qp[k] += h;
                    qm[k] -= h;
                    let diff = (jac(&qp) - jac(&qm)) / (2.0 * h);
                    assert!((djk - &diff).amax() < 1e-8, "{} {frame:?} k={k}", r.name());
                    sum += djk * dq[k];
                }
                // J̇ = Σ_k ∂J/∂θ_k θ̇_k
                assert!((sum - j_dot).amax() < 1e-12);
            }
        }
    }

    #[test]
    fn the_jacobian_derivatives_check_their_inputs() {
        let r = load("ur5").unwrap();
        let mut ws = r.workspace();
        let mut out = vec![0.0; 35];
        let err = r
            .jacobian_derivative_into(&mut ws, &[0.0; 6], &[0.0; 6], Frame::Space, &mut out)
            .unwrap_err();
        assert!(
            matches!(err, crate::error::Error::Shape { what: "J_dot", .. }),
            "{err:?}"
        );
        let err = r
            .jacobian_derivative(&[0.0; 6], &[f64::NAN; 6], Frame::Body)
            .unwrap_err();
        assert!(matches!(err, crate::error::Error::NonFinite { .. }), "{err:?}");
    }
}
