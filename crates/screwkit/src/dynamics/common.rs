//! What the book-form recursions share (MR §8.3): the link-frame quantities of a
//! [`DynamicsModel`], the spatial products, gravity as the base's acceleration, and the checks
//! of the state-taking calls.

use crate::error::{ensure_finite, Error, Result};
use crate::model::robot::DynamicsModel;
use crate::model::Robot;
use crate::rigid::{Se3, Twist, Wrench};
use nalgebra::{Matrix6, Vector3};

/// The book's link-frame quantities of the Newton-Euler recursions (MR §8.3.2).
impl DynamicsModel {
    /// T_{i,i−1}(θ_i) = e^{−[A_i]θ_i} M_{i−1,i}⁻¹.
    pub(super) fn transform(&self, i: usize, q: f64) -> Se3 {
        Se3::exp_screw(&self.a[i], -q) * self.m_inv[i]
    }
    /// A_i, joint i's screw axis in frame {i}.
    pub(super) fn axis(&self, i: usize) -> Twist {
        self.a[i]
    }
    /// G_i V.
    pub(super) fn inertia_times(&self, i: usize, v: &Twist) -> Wrench {
        times(&self.g[i], v)
    }
    /// G_i as a 6×6 matrix.
    pub(super) fn inertia(&self, i: usize) -> Matrix6<f64> {
        self.g[i]
    }
    /// T_{n+1,n}: from the last link frame to the end-effector.
    pub(super) fn tip(&self) -> Se3 {
        self.m_inv[self.a.len()]
    }
}

/// Gravity in {s} when none is given: 9.81 m/s² along −ẑ.
pub const DEFAULT_GRAVITY: [f64; 3] = [0.0, 0.0, -9.81];

/// [Ad_T]ᵀ F: (Rᵀ(m − p × f), Rᵀ f), the wrench F in frame {a} moved to frame {b} for T = T_ab.
pub(super) fn ad_transpose(t: &Se3, f: &Wrench) -> Wrench {
    let r_t = t.rotation().matrix().transpose();
    Wrench::new(r_t * (f.m - t.translation().cross(&f.f)), r_t * f.f)
}

/// [ad_V]ᵀ F = (−ω × m − v × f, −ω × f).
pub(super) fn ad_v_transpose(v: &Twist, f: &Wrench) -> Wrench {
    Wrench::new(-v.w.cross(&f.m) - v.v.cross(&f.f), -v.w.cross(&f.f))
}

pub(super) fn times(g: &Matrix6<f64>, v: &Twist) -> Wrench {
    Wrench::from_vector(&(g * v.to_vector()))
}

pub(super) fn dot(f: &Wrench, a: &Twist) -> f64 {
    f.power(a)
}

/// [Ad_T] as a 6×6, and the congruence [Ad_T]ᵀ X [Ad_T] used to move inertias between frames
/// (MR eq. 8.42).
pub(super) fn congruence(t: &Se3, x: &Matrix6<f64>) -> Matrix6<f64> {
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

pub(super) fn gravity_twist(gravity: &Vector3<f64>) -> Twist {
    // V̇_0 = (0, −g): the base accelerates upward, which gives every link its weight (MR §8.3.2).
    Twist::new(Vector3::zeros(), -gravity)
}

/// # Dynamics (Chapter 8): the model and the checks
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

    pub(super) fn check_vector(&self, what: &'static str, x: &[f64]) -> Result<()> {
        self.check_joints(what, x)
    }

    /// The checks of the state-taking dynamics calls: joint vectors (θ, θ̇, θ̈ or τ, as the call
    /// takes them), gravity, the tip wrench and an output of n entries; returns the dynamics model.
    pub(super) fn check_state(
        &self,
        inputs: &[(&'static str, &[f64])],
        gravity: &Vector3<f64>,
        f_tip: &Wrench,
        output: (&'static str, &[f64]),
    ) -> Result<&DynamicsModel> {
        // The common case in one pass: every length right and every value finite (a value is not
        // finite exactly when its exponent bits are all ones). Otherwise the checks one by one,
        // in order, find the first fault and say what it is.
        const EXPONENT: u64 = 0x7ff0_0000_0000_0000;
        let d = self.dynamics_model()?;
        let n = self.dof();
        let bad = |x: &[f64]| x.iter().fold(false, |b, v| b | (v.to_bits() & EXPONENT == EXPONENT));
        let tip = f_tip.to_vector();
        if inputs.iter().all(|(_, x)| x.len() == n)
            && !(inputs.iter().fold(false, |b, (_, x)| b | bad(x)) | bad(gravity.as_slice()) | bad(tip.as_slice()))
        {
            if output.1.len() == n {
                return Ok(d);
            }
        } else {
            for &(what, x) in inputs {
                self.check_vector(what, x)?;
            }
            ensure_finite("gravity", gravity.as_slice())?;
            ensure_finite("f_tip", f_tip.to_vector().as_slice())?;
        }
        if output.1.len() != self.dof() {
            return Err(Error::Shape {
                what: output.0,
                expected: format!("({},)", self.dof()),
                got: format!("({},)", output.1.len()),
            });
        }
        Ok(d)
    }
}

/// The seeded states and the gravity the dynamics tests share.
#[cfg(test)]
pub(super) mod test_state {
    use nalgebra::Vector3;

    /// (θ, θ̇, θ̈) of n joints, seeded.
    pub(crate) fn state(n: usize, seed: f64) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
        let f = |k: f64| {
            (0..n)
                .map(|i| ((i as f64 + 1.0) * k + seed).sin() * 1.3)
                .collect::<Vec<f64>>()
        };
        (f(0.7), f(1.9), f(2.3))
    }

    pub(crate) const G: Vector3<f64> = Vector3::new(0.0, 0.0, -9.81);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::load;
    use approx::assert_relative_eq;

    #[test]
    fn congruence_is_the_adjoint_form() {
        let t = Se3::exp(&Twist::new(Vector3::new(0.3, -0.2, 1.1), Vector3::new(0.5, 1.0, -0.7)));
        let mut x = Matrix6::from_fn(|i, j| ((i * 6 + j) as f64 * 0.37).sin());
        x = x + x.transpose();
        let ad = t.adjoint();
        assert_relative_eq!(congruence(&t, &x), ad.transpose() * x * ad, epsilon = 1e-13);
    }

    #[test]
    fn the_first_fault_of_a_state_is_the_one_reported() {
        const GOOD: [f64; 6] = [0.1; 6];
        const NAN: [f64; 6] = [0.1, f64::NAN, 0.1, 0.1, 0.1, 0.1];
        const SHORT: [f64; 5] = [0.1; 5];
        const DDQ: [f64; 6] = [0.2; 6];
        let r = load("ur5").unwrap();
        let (good, nan, short): (&'static [f64], &'static [f64], &'static [f64]) = (&GOOD, &NAN, &SHORT);
        let (g, tip) = (
            Vector3::new(0.0, 0.0, -9.81),
            Wrench::new(Vector3::zeros(), Vector3::zeros()),
        );
        let out = [0.0; 6];
        let fault = |inputs: &[(&'static str, &[f64])], g: &Vector3<f64>, tip: &Wrench, out: &[f64]| match r
            .check_state(inputs, g, tip, ("tau", out))
        {
            Ok(_) => "ok".to_string(),
            Err(Error::NonFinite { what, index, .. }) => format!("{what} not finite at {index}"),
            Err(Error::Shape { what, .. }) => format!("{what} shape"),
            Err(e) => format!("{e}"),
        };
        let state = |a: &'static [f64], b: &'static [f64]| [("q", a), ("dq", b), ("ddq", &DDQ[..])];
        assert_eq!(fault(&state(good, good), &g, &tip, &out), "ok");
        // A NaN in q comes before a wrong length of dq, and a wrong length before a later NaN.
        assert_eq!(fault(&state(nan, short), &g, &tip, &out), "q not finite at 1");
        assert_eq!(fault(&state(short, nan), &g, &tip, &out), "q shape");
        assert_eq!(fault(&state(good, nan), &g, &tip, &out), "dq not finite at 1");
        let bad_g = Vector3::new(0.0, f64::INFINITY, -9.81);
        assert_eq!(fault(&state(good, good), &bad_g, &tip, &out), "gravity not finite at 1");
        assert_eq!(fault(&state(nan, good), &bad_g, &tip, &out), "q not finite at 1");
        let bad_tip = Wrench::new(Vector3::zeros(), Vector3::new(0.0, 0.0, f64::NAN));
        assert_eq!(fault(&state(good, good), &g, &bad_tip, &out), "f_tip not finite at 5");
        assert_eq!(
            fault(&state(good, good), &bad_g, &bad_tip, &out),
            "gravity not finite at 1"
        );
        assert_eq!(fault(&state(good, good), &g, &tip, &out[..5]), "tau shape");
        assert_eq!(fault(&state(good, nan), &g, &tip, &out[..5]), "dq not finite at 1");
    }

    #[test]
    fn robots_without_inertias_say_so() {
        let r = crate::model::samples::kinematics_only(&load("panda").unwrap());
        assert!(matches!(r.mass_matrix(&[0.0; 7]), Err(Error::Model { .. })));
    }
}
