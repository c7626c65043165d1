//! A damped least-squares (Levenberg-Marquardt) inverse-kinematics solver that respects joint
//! limits, wraps revolute angles, restarts from seeded random configurations and, for redundant
//! robots, can pull toward a rest posture in the null space (MR §6.2, §6.3).
//!
//! # The method, and why
//! The error is the book's: the body twist \[V_b\] = log(T_sb(θ)⁻¹ T_sd), whose (ω, v) parts are
//! what the tolerances bound (MR §6.2.2). Each iteration takes the damped step
//! Δθ = J_bᵀ (J_b J_bᵀ + λ I)⁻¹ V_b (a 6×6 Cholesky solve for any n), with the damping
//! λ = μ (E + λ₀), E = ½‖V_b‖² (Sugihara's choice, IEEE T-RO 2011): large far from the target, where
//! Newton-Raphson's pseudo-inverse step overshoots and wanders, and vanishing at the target, where
//! the step becomes Gauss-Newton's and converges quadratically. A step that does not lower E is
//! refused and μ grows tenfold (classical Levenberg-Marquardt), so E never rises. Every iterate is
//! put back inside the joint limits (revolute joints first by whole turns, then by clamping), and a
//! joint pinned at a limit that the step would push further out is taken out of that step, so the
//! other joints do the work. An attempt that stalls (μ beyond [`MU_MAX`], or no progress) ends, and
//! the next starts from a random configuration inside the limits, drawn from a generator seeded by
//! `seed`: the same call always gives the same answer.

use super::Limits;
use crate::model::Robot;
use crate::rigid::{Se3, Twist};
use nalgebra::{Matrix6, Matrix6xX, Vector6};
use std::f64::consts::PI;

/// Default tolerance on ‖ω_b‖ (rad) and on ‖v_b‖ (m) of the error twist.
pub const DEFAULT_IK_TOLERANCE: f64 = 1e-6;
/// Default number of iterations per attempt.
pub const DEFAULT_MAX_ITERATIONS: usize = 100;
/// Default number of random restarts after the first attempt. A target with several joints near
/// their limits can take many: on a Panda pose with four joints within 2 % of a limit, 5 % of
/// random starts reach it (the rest stall on the limits), so 50 restarts missed it for 6 % of
/// seeds, 200 for none of 2000 (at most 199 were used). A target out of reach costs 2-3 ms.
pub const DEFAULT_RESTARTS: usize = 200;
/// Default gain of the pull toward the rest posture, per iteration, in the null space.
pub const DEFAULT_REST_GAIN: f64 = 0.5;
/// The damping floor λ₀ (in the units of E: rad² and m²), which keeps the step bounded at a
/// singularity.
pub const DAMPING_FLOOR: f64 = 1e-9;
/// The smallest (and first) damping multiplier μ in λ = μ (E + λ₀); tuned on the benchmark
/// protocol (UR5 and Panda: 0.05 takes the fewest iterations of 0.01 to 1).
pub const MU_MIN: f64 = 0.05;
/// An attempt is abandoned when the damping multiplier μ exceeds this: no step lowers the error.
pub const MU_MAX: f64 = 1e8;
/// An attempt is abandoned when E has not fallen below this fraction of its value
/// [`PROGRESS_WINDOW`] iterations earlier.
pub const PROGRESS_RATIO: f64 = 0.999;
/// See [`PROGRESS_RATIO`].
pub const PROGRESS_WINDOW: usize = 5;
/// The half-width (m) of the range that restarts draw a prismatic joint from when it has no limits.
pub const UNLIMITED_PRISMATIC_RANGE: f64 = 1.0;

/// The solver's settings; [`IkOptions::default`] gives the documented defaults.
#[derive(Debug, Clone, PartialEq)]
pub struct IkOptions {
    /// Tolerance on ‖ω_b‖ (rad).
    pub tol_omega: f64,
    /// Tolerance on ‖v_b‖ (m).
    pub tol_v: f64,
    /// Keep every iterate, and so the answer, inside the joint limits.
    pub respect_limits: bool,
    /// Iterations per attempt.
    pub max_iterations: usize,
    /// Random restarts after the first attempt.
    pub restarts: usize,
    /// Seed of the restarts' random configurations.
    pub seed: u64,
    /// A rest posture to stay near, through the null space of J_b (useful when n > 6).
    pub rest: Option<Vec<f64>>,
    /// Gain of the pull toward `rest`, from 0 to 1.
    pub rest_gain: f64,
}

impl Default for IkOptions {
    fn default() -> Self {
        IkOptions {
            tol_omega: DEFAULT_IK_TOLERANCE,
            tol_v: DEFAULT_IK_TOLERANCE,
            respect_limits: true,
            max_iterations: DEFAULT_MAX_ITERATIONS,
            restarts: DEFAULT_RESTARTS,
            seed: 0,
            rest: None,
            rest_gain: DEFAULT_REST_GAIN,
        }
    }
}

/// What a solve found: the best configuration, whether it meets the tolerances, and its errors.
#[derive(Debug, Clone, PartialEq)]
pub struct IkSolution {
    /// The joint values: the solution, or the best guess when `converged` is false.
    pub q: Vec<f64>,
    /// Whether ‖ω_b‖ ≤ `tol_omega` and ‖v_b‖ ≤ `tol_v` at `q`.
    pub converged: bool,
    /// Iterations over all attempts.
    pub iterations: usize,
    /// Attempts made (1 + restarts used).
    pub attempts: usize,
    /// ‖ω_b‖ at `q` (rad).
    pub error_omega: f64,
    /// ‖v_b‖ at `q` (m).
    pub error_v: f64,
}

/// SplitMix64 (Steele, Lea and Flood, OOPSLA 2014): a small, fast generator, deterministic for a
/// seed, good enough for restart points.
#[derive(Debug, Clone)]
pub(crate) struct SplitMix64(u64);

impl SplitMix64 {
    pub(crate) fn new(seed: u64) -> Self {
        SplitMix64(seed)
    }

    fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    /// Uniform in [0, 1).
    #[allow(clippy::cast_precision_loss)]
    pub(crate) fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }
}

/// Scratch space of one solve.
pub(crate) struct Scratch {
    js: Matrix6xX<f64>,
    jb: Matrix6xX<f64>,
    jb_trial: Matrix6xX<f64>,
    q: Vec<f64>,
    trial: Vec<f64>,
    step: Vec<f64>,
    best: Vec<f64>,
}

impl Scratch {
    pub(crate) fn new(n: usize) -> Self {
        Scratch {
            js: Matrix6xX::zeros(n),
            jb: Matrix6xX::zeros(n),
            jb_trial: Matrix6xX::zeros(n),
            q: vec![0.0; n],
            trial: vec![0.0; n],
            step: vec![0.0; n],
            best: vec![0.0; n],
        }
    }
}

/// T_sb(θ) and J_b(θ) (MR eqs. 4.14, 5.11 and J_b = [Ad_{T_sb⁻¹}] J_s), sharing the exponentials.
fn pose_and_jacobian(robot: &Robot, q: &[f64], js: &mut Matrix6xX<f64>, jb: &mut Matrix6xX<f64>) -> Se3 {
    let mut t = Se3::identity();
    for (i, (s, &qi)) in robot.screws_space.iter().zip(q).enumerate() {
        let c = t.transform_twist(s);
        js.column_mut(i).copy_from(&c.to_vector());
        t = t * Se3::exp_screw(s, qi);
    }
    let t_sb = t * robot.home;
    let t_bs = t_sb.inverse();
    for i in 0..q.len() {
        let c = Twist::from_vector(&js.column(i).into_owned());
        jb.column_mut(i).copy_from(&t_bs.transform_twist(&c).to_vector());
    }
    t_sb
}

/// The error twist V_b = log(T_sb⁻¹ T_sd) at a pose.
fn error_twist(t_sb: &Se3, t_sd: &Se3) -> Vector6<f64> {
    (t_sb.inverse() * *t_sd).log().to_vector()
}

fn norms(e: &Vector6<f64>) -> (f64, f64) {
    (e.fixed_rows::<3>(0).norm(), e.fixed_rows::<3>(3).norm())
}

/// Δθ = J_bᵀ (J_b J_bᵀ + λ I)⁻¹ V_b (with the null-space pull toward `rest` if given), over the
/// joints `free` allows; others get 0. Returns false if the 6×6 system could not be factored.
fn damped_step(
    jb: &Matrix6xX<f64>,
    e: &Vector6<f64>,
    lambda: f64,
    free: &[bool],
    rest_pull: Option<&[f64]>,
    step: &mut [f64],
) -> bool {
    let n = step.len();
    let mut a = Matrix6::from_diagonal_element(lambda);
    for i in (0..n).filter(|&i| free[i]) {
        let c = jb.fixed_view::<6, 1>(0, i);
        a += c * c.transpose();
    }
    let Some(chol) = a.cholesky() else {
        return false;
    };
    let y = chol.solve(e);
    for i in 0..n {
        step[i] = if free[i] { jb.column(i).dot(&y) } else { 0.0 };
    }
    if let Some(pull) = rest_pull {
        // (I − J⁺J) z with the damped J⁺ = Jᵀ (J Jᵀ + λ I)⁻¹, over the free joints.
        let mut jz = Vector6::zeros();
        for i in (0..n).filter(|&i| free[i]) {
            jz += jb.column(i) * pull[i];
        }
        let w = chol.solve(&jz);
        for i in (0..n).filter(|&i| free[i]) {
            step[i] += pull[i] - jb.column(i).dot(&w);
        }
    }
    true
}

/// One attempt from `scratch.q`; returns (converged, iterations used, E at the end) and leaves the
/// attempt's last accepted iterate in `scratch.q`.
fn attempt(robot: &Robot, t_sd: &Se3, opts: &IkOptions, limits: &Limits, s: &mut Scratch) -> (bool, usize, f64) {
    let n = robot.dof();
    limits.normalize(&mut s.q, opts.respect_limits);
    let t_sb = pose_and_jacobian(robot, &s.q, &mut s.js, &mut s.jb);
    let mut e = error_twist(&t_sb, t_sd);
    let mut energy = 0.5 * e.norm_squared();
    let mut mu = MU_MIN;
    let mut history = [f64::INFINITY; PROGRESS_WINDOW];
    let mut free = [true; 64];
    let mut free_vec;
    let free: &mut [bool] = if n <= 64 {
        &mut free[..n]
    } else {
        free_vec = vec![true; n];
        &mut free_vec
    };
    let mut pull = vec![0.0; if opts.rest.is_some() { n } else { 0 }];
    let mut iterations = 0;
    let mut converged_once = false;
    while iterations < opts.max_iterations {
        let (ew, ev) = norms(&e);
        let converged = ew <= opts.tol_omega && ev <= opts.tol_v;
        if converged && opts.rest.is_none() {
            return (true, iterations, energy);
        }
        converged_once |= converged;
        if history[iterations % PROGRESS_WINDOW] * PROGRESS_RATIO < energy && !converged_once {
            break; // no progress over the window
        }
        history[iterations % PROGRESS_WINDOW] = energy;
        iterations += 1;
        if let Some(rest) = &opts.rest {
            for i in 0..n {
                pull[i] = opts.rest_gain * limits.difference(i, rest[i], s.q[i]);
            }
        }
        let rest_pull = opts.rest.as_ref().map(|_| &pull[..]);
        // Joints pinned at a limit that the undamped direction pushes further out sit this step out.
        free.fill(true);
        let lambda = mu * (energy + DAMPING_FLOOR);
        if !damped_step(&s.jb, &e, lambda, free, rest_pull, &mut s.step) {
            break;
        }
        if opts.respect_limits
            && limits.pin(&s.q, &s.step, free)
            && !damped_step(&s.jb, &e, lambda, free, rest_pull, &mut s.step)
        {
            break;
        }
        for i in 0..n {
            s.trial[i] = s.q[i] + s.step[i];
        }
        limits.normalize(&mut s.trial, opts.respect_limits);
        let t_trial = pose_and_jacobian(robot, &s.trial, &mut s.js, &mut s.jb_trial);
        let e_trial = error_twist(&t_trial, t_sd);
        let energy_trial = 0.5 * e_trial.norm_squared();
        let (tw, tv) = norms(&e_trial);
        let trial_converged = tw <= opts.tol_omega && tv <= opts.tol_v;
        let accept = if converged_once {
            // Polishing toward the rest posture: stay within the tolerances.
            trial_converged
        } else {
            energy_trial < energy
        };
        if accept {
            std::mem::swap(&mut s.q, &mut s.trial);
            std::mem::swap(&mut s.jb, &mut s.jb_trial);
            e = e_trial;
            energy = energy_trial;
            mu = (mu * 0.5).max(MU_MIN);
            if converged_once && s.step.iter().map(|x| x * x).sum::<f64>().sqrt() < opts.tol_omega {
                break; // the pull toward rest has settled
            }
        } else {
            mu *= 10.0;
            if mu > MU_MAX {
                break;
            }
        }
    }
    let (ew, ev) = norms(&e);
    (ew <= opts.tol_omega && ev <= opts.tol_v, iterations, energy)
}

/// Runs attempts from `q0`, then from random configurations, until one converges or the
/// restarts run out; returns the converged one or the one with the least error.
pub(crate) fn solve(
    robot: &Robot,
    t_sd: &Se3,
    q0: &[f64],
    opts: &IkOptions,
    limits: &Limits,
    s: &mut Scratch,
) -> IkSolution {
    let mut rng = SplitMix64::new(opts.seed);
    let mut total = 0;
    let mut best_energy = f64::INFINITY;
    s.q.copy_from_slice(q0);
    for k in 0..=opts.restarts {
        if k > 0 {
            // Odd restarts draw uniformly in the joint box, even ones next to its faces.
            limits.random(&mut rng, &mut s.q, k % 2 == 0);
        }
        let (converged, iterations, energy) = attempt(robot, t_sd, opts, limits, s);
        total += iterations;
        if converged || energy < best_energy {
            best_energy = energy;
            s.best.copy_from_slice(&s.q);
        }
        if converged {
            return finish(robot, t_sd, opts, s, total, k + 1);
        }
    }
    finish(robot, t_sd, opts, s, total, opts.restarts + 1)
}

fn finish(robot: &Robot, t_sd: &Se3, opts: &IkOptions, s: &Scratch, iterations: usize, attempts: usize) -> IkSolution {
    // The errors are recomputed at the answer itself, so they are exactly what the caller gets.
    let e = error_twist(&crate::fk::fk_space(&robot.home, &robot.screws_space, &s.best), t_sd);
    let (error_omega, error_v) = norms(&e);
    IkSolution {
        q: s.best.clone(),
        converged: error_omega <= opts.tol_omega && error_v <= opts.tol_v,
        iterations,
        attempts,
        error_omega,
        error_v,
    }
}

/// Wraps an angle into (−π, π].
#[must_use]
pub(crate) fn wrap_to_pi(x: f64) -> f64 {
    let y = x.rem_euclid(2.0 * PI);
    if y > PI {
        y - 2.0 * PI
    } else {
        y
    }
}
