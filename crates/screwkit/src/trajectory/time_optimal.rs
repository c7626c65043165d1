//! Time-optimal time scaling along a path (MR §9.4).

use super::path::SampledPath;
use crate::error::{ensure_finite, Error, Result};
use crate::model::robot::DynamicsModel;
use crate::model::Robot;
use crate::rigid::{Se3, Twist, Wrench};
use nalgebra::Vector3;
use rayon::prelude::*;

/// Paths with at least this many samples compute their dynamics on several threads.
pub const PARALLEL_MIN_SAMPLES: usize = 256;

/// [`time_optimal_checked`] and [`path_dynamics_checked`] call their `check` after this many
/// samples of each pass (a few milliseconds of a 6-joint path's dynamics).
pub const CHECK_EVERY_SAMPLES: usize = 4096;

/// Below this fraction of the largest |m_i(s)| along the path, a coefficient m_i(s) counts as
/// zero: the constraint no longer bounds s̈, only ṡ² (a "zero-inertia point", MR §9.4.2).
pub const ZERO_INERTIA_TOLERANCE: f64 = 1e-10;

/// Relative slack on the bounds of ṡ² at a sample, so that rounding does not turn a tangency
/// (two bounds meeting, as on the velocity-limit curve) into an infeasibility; the bound taken is
/// always the conservative one.
pub const FEASIBILITY_SLACK: f64 = 1e-12;

/// The actuator and joint limits for [`time_optimal`]: τ_min ≤ τ ≤ τ_max, and optionally
/// |θ̇| ≤ θ̇_max and |θ̈| ≤ θ̈_max, each per joint (n).
#[derive(Debug, Clone, PartialEq)]
pub struct Limits {
    /// Lower torque limits (n), each below its upper limit.
    pub tau_min: Vec<f64>,
    /// Upper torque limits (n).
    pub tau_max: Vec<f64>,
    /// Joint speed limits (n, positive), or none.
    pub dq_max: Option<Vec<f64>>,
    /// Joint acceleration limits (n, positive), or none.
    pub ddq_max: Option<Vec<f64>>,
}

/// The path-constrained dynamics m(s) s̈ + c(s) ṡ² + g(s) = τ at the samples of a path
/// (MR eq. 9.32-9.33), rows of n, flat: m = M(θ)θ', c = M(θ)θ'' + θ'ᵀΓ(θ)θ', g = g(θ).
#[derive(Debug, Clone, PartialEq)]
pub struct PathDynamics {
    /// m(s_k).
    pub m: Vec<f64>,
    /// c(s_k).
    pub c: Vec<f64>,
    /// g(s_k).
    pub g: Vec<f64>,
}

/// A time-optimal motion along a path, sampled at the path's grid (N + 1 samples; arrays of
/// joint values are rows of n, flat).
#[derive(Debug, Clone, PartialEq)]
pub struct TimeOptimal {
    /// The total time T.
    pub duration: f64,
    /// The time at each sample.
    pub t: Vec<f64>,
    /// The path parameter s_k.
    pub s: Vec<f64>,
    /// ṡ at each sample.
    pub s_dot: Vec<f64>,
    /// s̈ at each sample (constant on [s_k, s_{k+1}], the value of the segment starting there).
    pub s_ddot: Vec<f64>,
    /// The velocity-limit curve ṡ_lim(s_k) (MR §9.4.1): the largest ṡ at which some s̈ satisfies
    /// every limit (+∞ where nothing bounds ṡ). The motion stays on or below it.
    pub s_dot_limit: Vec<f64>,
    /// θ(s_k).
    pub q: Vec<f64>,
    /// θ̇ = θ' ṡ.
    pub dq: Vec<f64>,
    /// θ̈ = θ' s̈ + θ'' ṡ².
    pub ddq: Vec<f64>,
    /// τ = m s̈ + c ṡ² + g.
    pub tau: Vec<f64>,
}

/// The path dynamics of a sampled path: per sample, the three Newton-Euler passes that give m, c
/// and g in one sweep of the chain sharing the link transforms (on several threads from
/// [`PARALLEL_MIN_SAMPLES`] samples).
///
/// # Errors
/// As [`Robot::inverse_dynamics`], and [`Error::Shape`] if the path is not of n joints.
///
/// # Example
/// ```
/// use screwkit::model::load;
/// use screwkit::trajectory::{path_dynamics, JointLine, JointPath, uniform_grid};
/// use nalgebra::Vector3;
/// let r = load("ur5").unwrap();
/// let path = JointLine::new(&[0.0; 6], &[1.0; 6]).unwrap().sample(&uniform_grid(3)).unwrap();
/// let d = path_dynamics(&r, &path, &Vector3::new(0.0, 0.0, -9.81)).unwrap();
/// assert_eq!(d.m.len(), 18);
/// ```
pub fn path_dynamics(robot: &Robot, path: &SampledPath, gravity: &Vector3<f64>) -> Result<PathDynamics> {
    path_dynamics_checked(robot, path, gravity, &mut || Ok(()))
}

/// [`path_dynamics`], calling `check` after every [`CHECK_EVERY_SAMPLES`] samples (a look for
/// Ctrl-C, say); its error stops the work and is returned. Samples are computed in the same way
/// whatever the chunks, so the result equals [`path_dynamics`]'s bit for bit.
///
/// # Errors
/// As [`path_dynamics`], or `check`'s.
pub fn path_dynamics_checked(
    robot: &Robot,
    path: &SampledPath,
    gravity: &Vector3<f64>,
    check: &mut dyn FnMut() -> Result<()>,
) -> Result<PathDynamics> {
    let n = robot.dof();
    if path.n != n {
        return Err(Error::Shape {
            what: "path",
            expected: format!("a path of {n} joints"),
            got: format!("{} joints", path.n),
        });
    }
    ensure_finite("gravity", gravity.as_slice())?;
    let Some(d) = robot.dynamics.as_ref() else {
        // No link frames or inertias: inverse dynamics says which.
        let (q, _, _) = path.row(0);
        robot.inverse_dynamics(q, q, q, gravity, &Wrench::default())?;
        unreachable!("inverse dynamics succeeded on a robot without a dynamics model")
    };
    let (mut m, mut c, mut g) = (
        vec![0.0; path.q.len()],
        vec![0.0; path.q.len()],
        vec![0.0; path.q.len()],
    );
    let scratch = || Scratch::new(n);
    let mut sc = scratch();
    let per = CHECK_EVERY_SAMPLES * n.max(1);
    for (part, ((m, c), g)) in m
        .chunks_mut(per)
        .zip(c.chunks_mut(per))
        .zip(g.chunks_mut(per))
        .enumerate()
    {
        let first = part * CHECK_EVERY_SAMPLES;
        let rows = m.chunks_mut(n).zip(c.chunks_mut(n)).zip(g.chunks_mut(n)).enumerate();
        if path.len() >= PARALLEL_MIN_SAMPLES {
            // Samples are independent: split them across threads, scratch space each.
            let rows: Vec<_> = rows.collect();
            rows.into_par_iter().for_each_init(scratch, |sc, (k, ((mk, ck), gk))| {
                fused_row(d, sc, path.row(first + k), gravity, mk, ck, gk);
            });
        } else {
            for (k, ((mk, ck), gk)) in rows {
                fused_row(d, &mut sc, path.row(first + k), gravity, mk, ck, gk);
            }
        }
        check()?;
    }
    Ok(PathDynamics { m, c, g })
}

/// Per-thread buffers of [`fused_row`].
struct Scratch {
    t: Vec<Se3>,
    v: Vec<Twist>,
    vdot_c: Vec<Twist>,
    vdot_g: Vec<Twist>,
}

impl Scratch {
    fn new(n: usize) -> Self {
        Scratch {
            t: vec![Se3::identity(); n],
            v: vec![Twist::default(); n],
            vdot_c: vec![Twist::default(); n],
            vdot_g: vec![Twist::default(); n],
        }
    }
}

/// [Ad_T]ᵀ F for T = T_{i+1,i}: the wrench of link i + 1 moved to frame {i}.
fn ad_transpose(t: &Se3, f: &Wrench) -> Wrench {
    let r_t = t.rotation().matrix().transpose();
    Wrench::new(r_t * (f.m - t.translation().cross(&f.f)), r_t * f.f)
}

fn add(a: &Wrench, b: &Wrench) -> Wrench {
    Wrench::new(a.m + b.m, a.f + b.f)
}

/// m, c and g at one sample in one sweep of the chain: the three Newton-Euler passes
/// ID(θ, 0, θ', 0) = m, ID(θ, θ', θ'', 0) = c and ID(θ, 0, 0, g) = g (MR eq. 8.50-8.54) share
/// the link transforms T_{i,i−1}, and the link twists V_i of θ̇ = θ' are also the accelerations of
/// the first pass (V̇_i = [Ad_{T_{i,i−1}}] V̇_{i−1} + A_i θ'_i, the same recursion with V = 0).
fn fused_row(
    d: &DynamicsModel,
    sc: &mut Scratch,
    (q, dq, ddq): (&[f64], &[f64], &[f64]),
    gravity: &Vector3<f64>,
    m: &mut [f64],
    c: &mut [f64],
    g: &mut [f64],
) {
    let n = q.len();
    let (mut v, mut vdot_c) = (Twist::default(), Twist::default());
    let mut vdot_g = Twist::new(Vector3::zeros(), -gravity);
    for i in 0..n {
        let a = &d.a[i];
        let t = Se3::exp_screw(a, -q[i]) * d.m_inv[i];
        v = t.transform_twist(&v) + *a * dq[i];
        vdot_c = t.transform_twist(&vdot_c) + v.bracket(a) * dq[i] + *a * ddq[i];
        vdot_g = t.transform_twist(&vdot_g);
        sc.t[i] = t;
        sc.v[i] = v;
        sc.vdot_c[i] = vdot_c;
        sc.vdot_g[i] = vdot_g;
    }
    let (mut fm, mut fc, mut fg) = (Wrench::default(), Wrench::default(), Wrench::default());
    for i in (0..n).rev() {
        let gi = &d.g[i];
        let body = |x: &Twist| Wrench::from_vector(&(gi * x.to_vector()));
        if i + 1 < n {
            let t_next = &sc.t[i + 1];
            fm = ad_transpose(t_next, &fm);
            fc = ad_transpose(t_next, &fc);
            fg = ad_transpose(t_next, &fg);
        }
        let vi = &sc.v[i];
        let gv = body(vi);
        // −[ad_V]ᵀ G V = (ω × m + v × f, ω × f) for G V = (m, f).
        let bias = Wrench::new(vi.w.cross(&gv.m) + vi.v.cross(&gv.f), vi.w.cross(&gv.f));
        fm = add(&fm, &gv);
        fc = add(&add(&fc, &body(&sc.vdot_c[i])), &bias);
        fg = add(&fg, &body(&sc.vdot_g[i]));
        m[i] = fm.power(&d.a[i]);
        c[i] = fc.power(&d.a[i]);
        g[i] = fg.power(&d.a[i]);
    }
}

/// One linear constraint lo ≤ a s̈ + b ṡ² + c ≤ hi.
#[derive(Debug, Clone, Copy)]
struct Row {
    a: f64,
    b: f64,
    c: f64,
    lo: f64,
    hi: f64,
}

/// The constraints at one sample, split into bounds on u = s̈ that are linear in x = ṡ²
/// (u ≥ p + q x, u ≤ r + t x) and direct bounds on x (α x ≤ β); a view into [`Stages`].
#[derive(Debug, Clone, Copy)]
struct Stage<'a> {
    lower: &'a [(f64, f64)],
    upper: &'a [(f64, f64)],
    direct: &'a [(f64, f64)],
    x_max: f64,
}

/// Every sample's [`Stage`], their bounds in three flat buffers (a million samples' bounds are
/// then three allocations, not two million, which took tens of milliseconds to free).
#[derive(Debug, Default)]
struct Stages {
    lower: Vec<(f64, f64)>,
    upper: Vec<(f64, f64)>,
    direct: Vec<(f64, f64)>,
    /// Per sample: where its lower/upper and its direct bounds end, and x_max.
    ends: Vec<(usize, usize, f64)>,
}

impl Stages {
    fn with_capacity(samples: usize, rows: usize) -> Stages {
        Stages {
            lower: Vec::with_capacity(samples * rows),
            upper: Vec::with_capacity(samples * rows),
            direct: Vec::new(),
            ends: Vec::with_capacity(samples),
        }
    }

    /// Adds the next sample's stage from its constraint rows.
    fn push(&mut self, rows: &[Row], x_max: f64, zero_a: f64) {
        for r in rows {
            if r.a.abs() <= zero_a {
                self.direct.push((r.b, r.hi - r.c));
                self.direct.push((-r.b, r.c - r.lo));
            } else {
                let hi = ((r.hi - r.c) / r.a, -r.b / r.a);
                let lo = ((r.lo - r.c) / r.a, -r.b / r.a);
                if r.a > 0.0 {
                    self.upper.push(hi);
                    self.lower.push(lo);
                } else {
                    self.upper.push(lo);
                    self.lower.push(hi);
                }
            }
        }
        self.ends.push((self.lower.len(), self.direct.len(), x_max));
    }

    /// Sample k's stage.
    fn get(&self, k: usize) -> Stage<'_> {
        let (b0, d0) = if k == 0 {
            (0, 0)
        } else {
            (self.ends[k - 1].0, self.ends[k - 1].1)
        };
        let (b1, d1, x_max) = self.ends[k];
        Stage {
            lower: &self.lower[b0..b1],
            upper: &self.upper[b0..b1],
            direct: &self.direct[d0..d1],
            x_max,
        }
    }
}

impl Stage<'_> {
    /// [L(x), U(x)], the admissible s̈ at ṡ² = x.
    fn u_bounds(&self, x: f64) -> (f64, f64) {
        let l = self
            .lower
            .iter()
            .map(|(p, q)| p + q * x)
            .fold(f64::NEG_INFINITY, f64::max);
        let u = self.upper.iter().map(|(r, t)| r + t * x).fold(f64::INFINITY, f64::min);
        (l, u)
    }

    /// The largest x ∈ [0, x_max] with some admissible u that also satisfies the extra bounds
    /// `extra_lower` and `extra_upper` (of the same linear form); None if there is none.
    fn max_x(&self, extra_lower: (f64, f64), extra_upper: (f64, f64)) -> Option<f64> {
        let (mut lo, mut hi) = (0.0_f64, self.x_max);
        let mut feasible = true;
        let mut half_line = |alpha: f64, beta: f64| {
            if alpha > 0.0 {
                hi = hi.min(beta / alpha);
            } else if alpha < 0.0 {
                lo = lo.max(beta / alpha);
            } else if beta < -FEASIBILITY_SLACK * (beta.abs() + 1.0) {
                feasible = false;
            }
        };
        for &(alpha, beta) in self.direct {
            half_line(alpha, beta);
        }
        for &(p, q) in self.lower.iter().chain(std::iter::once(&extra_lower)) {
            for &(r, t) in self.upper.iter().chain(std::iter::once(&extra_upper)) {
                // p + q x ≤ r + t x
                half_line(q - t, r - p);
            }
        }
        // A tangency (lo = hi in exact arithmetic) may come out with lo a rounding above hi: the
        // answer is then hi, the conservative end.
        let slack = FEASIBILITY_SLACK * lo.abs().max(hi.abs()).max(f64::MIN_POSITIVE);
        (feasible && lo <= hi + slack && hi >= -slack).then_some(hi.max(0.0))
    }
}

fn check_limit_vec(what: &'static str, x: &[f64], n: usize, positive: bool) -> Result<()> {
    if x.len() != n {
        return Err(Error::Shape {
            what,
            expected: format!("({n},)"),
            got: format!("({},)", x.len()),
        });
    }
    if x.iter().any(|v| v.is_nan()) || (positive && x.iter().any(|&v| v <= 0.0)) {
        return Err(Error::InvalidArgument {
            what,
            reason: format!(
                "limits must be {}, got {x:?}",
                if positive { "positive" } else { "numbers" }
            ),
        });
    }
    Ok(())
}

fn check_limits(l: &Limits, n: usize) -> Result<()> {
    check_limit_vec("tau_min", &l.tau_min, n, false)?;
    check_limit_vec("tau_max", &l.tau_max, n, false)?;
    if let Some(j) = l.tau_min.iter().zip(&l.tau_max).position(|(a, b)| a >= b) {
        return Err(Error::InvalidArgument {
            what: "tau_min",
            reason: format!(
                "joint {j}: tau_min = {} is not below tau_max = {}",
                l.tau_min[j], l.tau_max[j]
            ),
        });
    }
    if let Some(v) = &l.dq_max {
        check_limit_vec("dq_max", v, n, true)?;
    }
    if let Some(v) = &l.ddq_max {
        check_limit_vec("ddq_max", v, n, true)?;
    }
    Ok(())
}

/// The time-optimal time scaling of a path under torque limits (and optional joint speed and
/// acceleration limits), from rest to rest (MR §9.4).
///
/// The constraints τ_min ≤ m(s) s̈ + c(s) ṡ² + g(s) ≤ τ_max bound s̈ between L(s, ṡ) and
/// U(s, ṡ), and L ≤ U bounds ṡ by the velocity-limit curve (MR §9.4.1). The optimal motion is
/// bang-bang: maximum acceleration U, switching to maximum deceleration L at the switching
/// points on (or below) the velocity-limit curve (MR §9.4.2). Here the switching structure is
/// found on the path's grid without searching for switching points one by one: with s̈
/// constant between samples (so ṡ²_{k+1} = ṡ²_k + 2 s̈_k Δs_k), a backward pass from ṡ(1) = 0
/// computes at each sample the largest ṡ² from which the end can still be reached without
/// violating a limit: the envelope of the maximum-deceleration curves through every switching
/// point, clipped by the velocity-limit curve. A forward pass from ṡ(0) = 0 then accelerates
/// at U wherever that keeps it under the envelope, and follows the envelope (decelerating, or
/// sliding along the limit curve) where it does not. This is the discrete form of the book's
/// algorithm; the same two passes are TOPP-RA's (Pham and Pham, 2018). The constraints hold
/// exactly at every sample (with s̈ of the segment that starts there).
///
/// # Errors
/// [`Error::Shape`] or [`Error::InvalidArgument`] for limits of the wrong length, NaN,
/// τ_min ≥ τ_max or non-positive speed/acceleration limits; [`Error::InvalidArgument`] naming
/// the sample s and the joint when the robot cannot hold still somewhere on the path (the
/// gravity torque is outside the limits there), when the path cannot be traversed (the
/// envelope is empty at some s), or when nothing bounds ṡ somewhere (a path that does not move
/// there).
///
/// # Example
/// ```
/// use screwkit::model::load;
/// use screwkit::trajectory::{time_optimal, JointLine, JointPath, Limits, uniform_grid};
/// use nalgebra::Vector3;
/// let r = load("ur5").unwrap();
/// let path = JointLine::new(&[0.0, -1.0, 1.0, 0.0, 0.0, 0.0], &[1.0, -0.5, 0.5, 0.5, 0.5, 0.5]).unwrap()
///     .sample(&uniform_grid(201)).unwrap();
/// let limits = Limits { tau_min: vec![-150.0; 6], tau_max: vec![150.0; 6], dq_max: None, ddq_max: None };
/// let best = time_optimal(&r, &path, &limits, &Vector3::new(0.0, 0.0, -9.81)).unwrap();
/// assert!(best.duration > 0.0 && best.tau.iter().all(|t| t.abs() <= 150.0 + 1e-6));
/// ```
pub fn time_optimal(robot: &Robot, path: &SampledPath, limits: &Limits, gravity: &Vector3<f64>) -> Result<TimeOptimal> {
    time_optimal_checked(robot, path, limits, gravity, &mut || Ok(()))
}

/// [`time_optimal`], calling `check` every [`CHECK_EVERY_SAMPLES`] samples of each of its
/// passes (from Python: a look for Ctrl-C); an error of `check` stops the computation and is
/// returned. The result equals [`time_optimal`]'s bit for bit.
///
/// # Errors
/// As [`time_optimal`], or `check`'s.
#[allow(clippy::too_many_lines)] // the static check, the two passes and the sampling, in order
pub fn time_optimal_checked(
    robot: &Robot,
    path: &SampledPath,
    limits: &Limits,
    gravity: &Vector3<f64>,
    check: &mut dyn FnMut() -> Result<()>,
) -> Result<TimeOptimal> {
    let n = robot.dof();
    check_limits(limits, n)?;
    let pd = path_dynamics_checked(robot, path, gravity, check)?;
    // `check` every CHECK_EVERY_SAMPLES samples of a pass.
    let mut every = |k: usize| {
        if k % CHECK_EVERY_SAMPLES == CHECK_EVERY_SAMPLES - 1 {
            check()
        } else {
            Ok(())
        }
    };
    let samples = path.len();
    // The robot must at least be able to hold still anywhere on the path.
    for k in 0..samples {
        for j in 0..n {
            let g = pd.g[k * n + j];
            let (lo, hi) = (limits.tau_min[j], limits.tau_max[j]);
            let slack = FEASIBILITY_SLACK * (lo.abs().max(hi.abs()) + 1.0);
            if g < lo - slack || g > hi + slack {
                return Err(Error::InvalidArgument {
                    what: "path",
                    reason: format!(
                        "infeasible at s = {:.6} (sample {k}): joint {j} needs {g:.6} N·m to hold still against gravity, \
                         outside its limits [{lo}, {hi}]",
                        path.s[k]
                    ),
                });
            }
        }
    }
    let scale = pd.m.iter().chain(&path.dq).fold(0.0_f64, |a, b| a.max(b.abs()));
    let zero_a = ZERO_INERTIA_TOLERANCE * scale.max(f64::MIN_POSITIVE);
    let mut stages = Stages::with_capacity(samples, n);
    let mut rows: Vec<Row> = Vec::with_capacity(2 * n);
    for k in 0..samples {
        {
            let r = k * n..(k + 1) * n;
            let (m, c, g) = (&pd.m[r.clone()], &pd.c[r.clone()], &pd.g[r.clone()]);
            let (_, dq, ddq) = path.row(k);
            rows.clear();
            rows.extend((0..n).map(|j| Row {
                a: m[j],
                b: c[j],
                c: g[j],
                lo: limits.tau_min[j],
                hi: limits.tau_max[j],
            }));
            if let Some(amax) = &limits.ddq_max {
                rows.extend((0..n).map(|j| Row {
                    a: dq[j],
                    b: ddq[j],
                    c: 0.0,
                    lo: -amax[j],
                    hi: amax[j],
                }));
            }
            let x_max = limits.dq_max.as_ref().map_or(f64::INFINITY, |vmax| {
                (0..n)
                    .filter(|&j| dq[j] != 0.0)
                    .map(|j| (vmax[j] / dq[j]).powi(2))
                    .fold(f64::INFINITY, f64::min)
            });
            stages.push(&rows, x_max, zero_a);
        }
        every(k)?;
    }
    let infeasible = |k: usize, why: &str| Error::InvalidArgument {
        what: "path",
        reason: format!("infeasible at s = {:.6} (sample {k}): {why}", path.s[k]),
    };
    // Backward pass: the largest controllable ṡ² at each sample.
    let mut k_max = vec![0.0; samples];
    for k in (0..samples - 1).rev() {
        every(k)?;
        let h2 = 2.0 * (path.s[k + 1] - path.s[k]);
        // ṡ²_{k+1} = x + h2 u must lie in [0, k_max[k+1]].
        let lower = (0.0, -1.0 / h2);
        let upper = (k_max[k + 1] / h2, -1.0 / h2);
        k_max[k] = stages
            .get(k)
            .max_x(lower, upper)
            .ok_or_else(|| infeasible(k, "no admissible acceleration reaches the end of the path from here"))?;
        if !k_max[k].is_finite() {
            return Err(Error::InvalidArgument {
                what: "path",
                reason: format!(
                    "ṡ is unbounded at s = {:.6} (sample {k}): the path does not move there (θ' = θ'' = 0) and no \
                     limit bounds ṡ",
                    path.s[k]
                ),
            });
        }
    }
    // Forward pass: accelerate as hard as the envelope allows.
    let mut x = vec![0.0; samples];
    let mut u = vec![0.0; samples];
    for k in 0..samples - 1 {
        let h2 = 2.0 * (path.s[k + 1] - path.s[k]);
        let (_, upper) = stages.get(k).u_bounds(x[k]);
        let cap = (k_max[k + 1] - x[k]) / h2;
        // The largest admissible s̈ that stays under the envelope (and ṡ² ≥ 0); ṡ²_{k+1} follows
        // from it, so that (ṡ², s̈) at each sample are exactly what its torques are computed from.
        u[k] = upper.min(cap).max(-x[k] / h2);
        x[k + 1] = (x[k] + h2 * u[k]).max(0.0);
    }
    let (lo, hi) = stages.get(samples - 1).u_bounds(x[samples - 1]);
    u[samples - 1] = u[samples - 2].clamp(lo.min(hi), hi);
    // Times: constant s̈ between samples gives Δt = 2Δs/(ṡ_k + ṡ_{k+1}).
    let s_dot: Vec<f64> = x.iter().map(|v| v.sqrt()).collect();
    let unbounded = ((f64::NEG_INFINITY, 0.0), (f64::INFINITY, 0.0));
    let mut s_dot_limit: Vec<f64> = Vec::with_capacity(samples);
    for k in 0..samples {
        let st = stages.get(k);
        s_dot_limit.push(st.max_x(unbounded.0, unbounded.1).map_or(0.0, f64::sqrt));
        every(k)?;
    }
    let mut t = vec![0.0; samples];
    for k in 0..samples - 1 {
        let v = s_dot[k] + s_dot[k + 1];
        if v <= 0.0 {
            return Err(infeasible(
                k,
                "the path would have to stop here (ṡ = 0 on a whole segment)",
            ));
        }
        t[k + 1] = t[k] + 2.0 * (path.s[k + 1] - path.s[k]) / v;
    }
    let (mut dq, mut ddq, mut tau) = (vec![0.0; n * samples], vec![0.0; n * samples], vec![0.0; n * samples]);
    for k in 0..samples {
        let (_, d1, d2) = path.row(k);
        for j in 0..n {
            let i = k * n + j;
            dq[i] = d1[j] * s_dot[k];
            ddq[i] = d1[j] * u[k] + d2[j] * x[k];
            tau[i] = pd.m[i] * u[k] + pd.c[i] * x[k] + pd.g[i];
        }
    }
    Ok(TimeOptimal {
        duration: t[samples - 1],
        t,
        s: path.s.clone(),
        s_dot,
        s_ddot: u,
        s_dot_limit,
        q: path.q.clone(),
        dq,
        ddq,
        tau,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::load;
    use crate::trajectory::{uniform_grid, JointLine, JointPath};

    const G: Vector3<f64> = Vector3::new(0.0, 0.0, -9.81);

    fn limits(t: f64) -> Limits {
        Limits {
            tau_min: vec![-t; 6],
            tau_max: vec![t; 6],
            dq_max: None,
            ddq_max: None,
        }
    }

    #[test]
    fn torques_stay_within_limits_and_one_saturates() {
        let r = load("ur5").unwrap();
        let path = JointLine::new(&[0.0, -1.2, 1.0, 0.0, 0.3, 0.0], &[1.5, -0.4, -0.5, 1.0, -0.5, 1.0])
            .unwrap()
            .sample(&uniform_grid(301))
            .unwrap();
        let best = time_optimal(&r, &path, &limits(80.0), &G).unwrap();
        assert!(best.tau.iter().all(|t| t.abs() <= 80.0 * (1.0 + 1e-12)));
        let peak = best.tau.iter().fold(0.0_f64, |a, b| a.max(b.abs()));
        assert!(peak > 80.0 * (1.0 - 1e-6), "peak {peak}");
        assert!(best.s_dot[0] == 0.0 && best.s_dot[300] == 0.0);
        assert!(best
            .s_dot
            .iter()
            .zip(&best.s_dot_limit)
            .all(|(v, l)| *v <= l * (1.0 + 1e-9)));
        // Twice the torque (gravity aside) is faster.
        let faster = time_optimal(&r, &path, &limits(160.0), &G).unwrap();
        assert!(faster.duration < best.duration);
    }

    #[test]
    fn the_checked_forms_call_back_and_stop_on_its_error() {
        let r = load("planar_2r").unwrap();
        let samples = 3 * CHECK_EVERY_SAMPLES + 5;
        let path = JointLine::new(&[0.0, -1.2], &[1.5, -0.4])
            .unwrap()
            .sample(&uniform_grid(samples))
            .unwrap();
        let lim = Limits {
            tau_min: vec![-80.0; 2],
            tau_max: vec![80.0; 2],
            dq_max: Some(vec![3.0; 2]),
            ddq_max: Some(vec![50.0; 2]),
        };
        let mut calls = 0;
        let checked = time_optimal_checked(&r, &path, &lim, &G, &mut || {
            calls += 1;
            Ok(())
        })
        .unwrap();
        // The same answer, bit for bit (the chunks change no arithmetic).
        assert_eq!(checked, time_optimal(&r, &path, &lim, &G).unwrap());
        // path dynamics in 4 chunks, then 3 per pass of stages, k_max and the limit curve
        assert_eq!(calls, 4 + 3 * 3, "{calls}");
        let mut calls = 0;
        let d = path_dynamics_checked(&r, &path, &G, &mut || {
            calls += 1;
            Ok(())
        })
        .unwrap();
        assert_eq!((d, calls), (path_dynamics(&r, &path, &G).unwrap(), 4));
        // An error of the check stops the work there and is returned.
        for stop_at in [1, 2, 5, 9, 13] {
            let mut calls = 0;
            let err = time_optimal_checked(&r, &path, &lim, &G, &mut || {
                calls += 1;
                if calls == stop_at {
                    Err(Error::Interrupted)
                } else {
                    Ok(())
                }
            });
            assert!(
                matches!(err, Err(Error::Interrupted)) && calls == stop_at,
                "{stop_at}: {calls}"
            );
        }
    }

    #[test]
    fn fused_path_dynamics_are_three_newton_euler_passes() {
        for name in ["ur5", "three_link", "planar_2r"] {
            let r = load(name).unwrap();
            let n = r.dof();
            let q0: Vec<f64> = (0..n).map(|i| 0.3 * i as f64 - 0.4).collect();
            let q1: Vec<f64> = (0..n).map(|i| 1.1 - 0.5 * i as f64).collect();
            let via: Vec<f64> = q0.iter().chain(&q1).chain(&q0).copied().collect();
            let path = crate::trajectory::waypoints_path(&via, n).unwrap();
            for samples in [7, 300] {
                let p = path.sample(&uniform_grid(samples)).unwrap();
                let d = path_dynamics(&r, &p, &G).unwrap();
                let none = Wrench::default();
                let zeros = vec![0.0; n];
                for k in 0..samples {
                    let (q, dq, ddq) = p.row(k);
                    let rows = k * n..(k + 1) * n;
                    let m = r.inverse_dynamics(q, &zeros, dq, &Vector3::zeros(), &none).unwrap();
                    let c = r.inverse_dynamics(q, dq, ddq, &Vector3::zeros(), &none).unwrap();
                    let g = r.inverse_dynamics(q, &zeros, &zeros, &G, &none).unwrap();
                    for (ours, theirs) in [(&d.m, m), (&d.c, c), (&d.g, g)] {
                        approx::assert_relative_eq!(&ours[rows.clone()], theirs.as_slice(), epsilon = 1e-10);
                    }
                }
            }
        }
        let panda = crate::model::samples::kinematics_only(&load("panda").unwrap()); // no inertias: the error says so
        let p = JointLine::new(&[0.0; 7], &[1.0; 7])
            .unwrap()
            .sample(&uniform_grid(3))
            .unwrap();
        assert!(matches!(path_dynamics(&panda, &p, &G), Err(Error::Model { .. })));
    }

    #[test]
    fn speed_and_acceleration_limits_hold() {
        let r = load("ur5").unwrap();
        let path = JointLine::new(&[0.0; 6], &[1.0, -1.0, 0.5, 0.2, 0.0, 2.0])
            .unwrap()
            .sample(&uniform_grid(201))
            .unwrap();
        let l = Limits {
            dq_max: Some(vec![1.0; 6]),
            ddq_max: Some(vec![2.0; 6]),
            ..limits(1000.0)
        };
        let best = time_optimal(&r, &path, &l, &G).unwrap();
        assert!(best.dq.iter().all(|v| v.abs() <= 1.0 + 1e-9));
        assert!(best.ddq.iter().all(|v| v.abs() <= 2.0 + 1e-9));
        // Joint 6 moves 2 rad at ≤ 1 rad/s and ≤ 2 rad/s²: at least 2/1 + 1/2 = 2.5 s (a trapezoid).
        assert!(
            best.duration > 2.5 - 1e-6 && best.duration < 2.5 * 1.01,
            "{}",
            best.duration
        );
    }

    #[test]
    fn a_path_the_robot_cannot_hold_is_refused_with_its_place() {
        let r = load("ur5").unwrap();
        let path = JointLine::new(&[0.0; 6], &[0.0, -1.5, 0.0, 0.0, 0.0, 0.0])
            .unwrap()
            .sample(&uniform_grid(51))
            .unwrap();
        let err = time_optimal(&r, &path, &limits(5.0), &G).unwrap_err();
        assert!(err.to_string().contains("infeasible at s = "), "{err}");
        let still = JointLine::new(&[0.3; 6], &[0.3; 6])
            .unwrap()
            .sample(&uniform_grid(11))
            .unwrap();
        let err = time_optimal(&r, &still, &limits(150.0), &G).unwrap_err();
        assert!(err.to_string().contains("does not move"), "{err}");
        assert!(time_optimal(&r, &path, &limits(-1.0), &G).is_err());
    }
}
