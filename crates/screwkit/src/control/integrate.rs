//! Fixed-step integrators of the forward dynamics θ̈ = FD(θ, θ̇, τ) (MR §8.5), and one step of
//! them.

use crate::error::{Error, Result};
use crate::model::Robot;
use crate::rigid::Wrench;
use nalgebra::Vector3;

/// A fixed-step integrator of θ̈ = FD(θ, θ̇, τ), with τ held constant over the step.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Integrator {
    /// The book library's `EulerStep`: θ ← θ + h θ̇, θ̇ ← θ̇ + h θ̈ (both from the old state).
    Euler,
    /// Semi-implicit (symplectic) Euler: θ̇ ← θ̇ + h θ̈, then θ ← θ + h θ̇ (the new θ̇).
    SemiImplicitEuler,
    /// The classical fourth-order Runge-Kutta method.
    Rk4,
}

impl Integrator {
    /// `"euler"`, `"semi-implicit-euler"` (or `"symplectic-euler"`) or `"rk4"`.
    ///
    /// # Errors
    /// [`Error::InvalidArgument`] for any other name.
    ///
    /// # Example
    /// ```
    /// use screwkit::control::Integrator;
    /// assert_eq!(Integrator::from_name("rk4").unwrap(), Integrator::Rk4);
    /// assert!(Integrator::from_name("leapfrog").is_err());
    /// ```
    pub fn from_name(name: &str) -> Result<Self> {
        match name {
            "euler" => Ok(Integrator::Euler),
            "semi-implicit-euler" | "semi-implicit" | "semi_implicit_euler" | "symplectic-euler" => {
                Ok(Integrator::SemiImplicitEuler)
            }
            "rk4" => Ok(Integrator::Rk4),
            _ => Err(Error::InvalidArgument {
                what: "integrator",
                reason: format!("expected \"euler\", \"semi-implicit-euler\" or \"rk4\", got {name:?}"),
            }),
        }
    }
}

pub(super) fn check_dt(dt: f64) -> Result<()> {
    if dt.is_finite() && dt > 0.0 {
        Ok(())
    } else {
        Err(Error::InvalidArgument {
            what: "dt",
            reason: format!("the time step must be positive and finite, got {dt}"),
        })
    }
}

/// One step of length `dt` of the joint state (`q`, `dq`, updated in place) under the torques
/// `tau` and a tip wrench, by forward dynamics (MR §8.5) and the chosen integrator.
///
/// # Errors
/// As [`Robot::forward_dynamics`]; [`Error::InvalidArgument`] unless dt > 0.
///
/// # Example
/// ```
/// use screwkit::control::{step, Integrator};
/// use screwkit::model::load;
/// use screwkit::rigid::Wrench;
/// use nalgebra::Vector3;
/// let r = load("ur5").unwrap();
/// let (mut q, mut dq) = (vec![0.0; 6], vec![0.0; 6]);
/// let g = Vector3::new(0.0, 0.0, -9.81);
/// let tau = r.gravity_forces(&q, &g).unwrap();
/// step(&r, &mut q, &mut dq, tau.as_slice(), &g, &Wrench::default(), 1e-3, Integrator::Rk4).unwrap();
/// assert!(dq.iter().all(|v| v.abs() < 1e-9)); // held still
/// ```
#[allow(clippy::too_many_arguments)] // the state, the inputs, and how to step
pub fn step(
    robot: &Robot,
    q: &mut [f64],
    dq: &mut [f64],
    tau: &[f64],
    gravity: &Vector3<f64>,
    f_tip: &Wrench,
    dt: f64,
    integrator: Integrator,
) -> Result<()> {
    check_dt(dt)?;
    let fd = |q: &[f64], dq: &[f64]| robot.forward_dynamics(q, dq, tau, gravity, f_tip);
    let n = q.len();
    match integrator {
        Integrator::Euler => {
            let ddq = fd(q, dq)?;
            crate::dynamics::euler_update(q, dq, ddq.as_slice(), dt);
        }
        Integrator::SemiImplicitEuler => {
            let ddq = fd(q, dq)?;
            for i in 0..n {
                dq[i] += dt * ddq[i];
                q[i] += dt * dq[i];
            }
        }
        Integrator::Rk4 => {
            let offset =
                |x: &[f64], k: &[f64], h: f64| -> Vec<f64> { x.iter().zip(k).map(|(a, b)| a + h * b).collect() };
            let a1 = fd(q, dq)?;
            let v1 = dq.to_vec();
            let (q2, v2) = (offset(q, &v1, dt / 2.0), offset(dq, a1.as_slice(), dt / 2.0));
            let a2 = fd(&q2, &v2)?;
            let (q3, v3) = (offset(q, &v2, dt / 2.0), offset(dq, a2.as_slice(), dt / 2.0));
            let a3 = fd(&q3, &v3)?;
            let (q4, v4) = (offset(q, &v3, dt), offset(dq, a3.as_slice(), dt));
            let a4 = fd(&q4, &v4)?;
            for i in 0..n {
                q[i] += dt / 6.0 * (v1[i] + 2.0 * v2[i] + 2.0 * v3[i] + v4[i]);
                dq[i] += dt / 6.0 * (a1[i] + 2.0 * a2[i] + 2.0 * a3[i] + a4[i]);
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::control::{simulate, Torques};
    use crate::model::load;

    const G: Vector3<f64> = Vector3::new(0.0, 0.0, -9.81);

    fn energy(r: &Robot, q: &[f64], dq: &[f64]) -> f64 {
        r.kinetic_energy(q, dq).unwrap() + r.potential_energy(q, &G).unwrap()
    }

    #[test]
    fn euler_steps_are_the_book_simulators_steps_bit_for_bit() {
        // One Euler update serves both: control's `step` and the book's ForwardDynamicsTrajectory.
        let r = load("ur5").unwrap();
        let (q0, dq0) = (
            vec![0.3, -0.8, 1.1, 0.2, -0.4, 0.9],
            vec![0.5, 0.1, -0.3, 0.0, 0.7, -0.2],
        );
        let taus = [0.4, -2.0, 1.5, 0.1, 0.0, 0.3, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
        let (dt, substeps) = (0.01, 4);
        let (qs, dqs) = r
            .simulate_euler(&q0, &dq0, &taus, &[0.0; 12], &G, dt, substeps)
            .unwrap();
        let (mut q, mut dq) = (q0.clone(), dq0.clone());
        for _ in 0..substeps {
            step(
                &r,
                &mut q,
                &mut dq,
                &taus[..6],
                &G,
                &Wrench::default(),
                dt / 4.0,
                Integrator::Euler,
            )
            .unwrap();
        }
        assert_eq!(&qs[6..], q.as_slice());
        assert_eq!(&dqs[6..], dq.as_slice());
        assert_ne!(q, q0);
    }

    #[test]
    fn integrators_converge_at_their_orders() {
        // Error at T against a fine RK4 reference: halving dt divides it by ~2 (Euler) or ~16 (RK4).
        let r = load("three_link").unwrap();
        let q0 = [0.3, -0.2, 0.5];
        let run = |integ, steps: usize| {
            let sim = simulate(
                &r,
                &q0,
                &[0.0; 3],
                Torques::Constant(&[0.0; 3]),
                0.2 / steps as f64,
                steps,
                integ,
                &G,
                None,
            )
            .unwrap();
            sim.q[sim.q.len() - 3..].to_vec()
        };
        let exact = run(Integrator::Rk4, 4000);
        let err = |x: Vec<f64>| x.iter().zip(&exact).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
        for (integ, ratio) in [
            (Integrator::Euler, 2.0),
            (Integrator::SemiImplicitEuler, 2.0),
            (Integrator::Rk4, 16.0),
        ] {
            let (e1, e2) = (err(run(integ, 50)), err(run(integ, 100)));
            assert!((e1 / e2 - ratio).abs() < 0.3 * ratio, "{integ:?}: {e1} {e2}");
        }
    }

    #[test]
    fn rk4_conserves_energy_of_a_free_swing() {
        let r = load("ur5").unwrap();
        let q0 = [0.0, -0.5, 0.8, 0.3, 1.0, 0.0];
        let sim = simulate(
            &r,
            &q0,
            &[0.0; 6],
            Torques::Constant(&[0.0; 6]),
            1e-3,
            1000,
            Integrator::Rk4,
            &G,
            None,
        )
        .unwrap();
        let e0 = energy(&r, &q0, &[0.0; 6]);
        let last = sim.q.len() - 6;
        let e1 = energy(&r, &sim.q[last..], &sim.dq[last..]);
        let kmax = (0..=1000)
            .map(|k| {
                r.kinetic_energy(&sim.q[k * 6..k * 6 + 6], &sim.dq[k * 6..k * 6 + 6])
                    .unwrap()
            })
            .fold(0.0, f64::max);
        assert!((e1 - e0).abs() < 1e-8 * kmax, "{e0} {e1} {kmax}");
    }
}
