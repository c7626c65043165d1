//! Chapter 6: inverse kinematics — the book's Newton-Raphson ([`newton`]), a damped solver that
//! respects joint limits and restarts until it succeeds ([`Robot::ik`], [`solver`]), and closed
//! forms: the planar 2R and 3R arms by the law of cosines and every solution of a UR-type arm
//! ([`Robot::ik_all`], [`analytic`]).

pub mod analytic;
pub mod newton;
pub mod solver;

pub use solver::{IkOptions, IkSolution, DEFAULT_IK_TOLERANCE, DEFAULT_MAX_ITERATIONS, DEFAULT_RESTARTS};

use crate::error::{ensure_finite, Error, Result};
use crate::model::{JointKind, Robot};
use crate::rigid::Se3;
use rayon::prelude::*;
use solver::{wrap_to_pi, SplitMix64};
use std::f64::consts::PI;

/// The part of a joint's range, at each end, that edge restarts draw from.
const EDGE_FRACTION: f64 = 0.05;

/// The joint limits as the solvers use them: which joints turn (and so wrap by whole turns).
#[derive(Debug, Clone)]
pub(crate) struct Limits {
    lo: Vec<f64>,
    hi: Vec<f64>,
    revolute: Vec<bool>,
}

impl Limits {
    pub(crate) fn of(robot: &Robot) -> Self {
        Limits {
            lo: robot.lower.clone(),
            hi: robot.upper.clone(),
            revolute: robot
                .joint_kinds
                .iter()
                .map(|k| matches!(k, JointKind::Revolute | JointKind::Continuous))
                .collect(),
        }
    }

    /// One joint value put into its range: a revolute joint by whole turns if that reaches the
    /// range (into (−π, π] when it has no limits or they are not respected), then by clamping.
    pub(crate) fn normalize_one(&self, i: usize, x: f64, respect: bool) -> f64 {
        let (lo, hi) = (self.lo[i], self.hi[i]);
        if self.revolute[i] {
            if !respect || (lo == f64::NEG_INFINITY && hi == f64::INFINITY) {
                return wrap_to_pi(x);
            }
            if x >= lo && x <= hi {
                return x;
            }
            if lo.is_finite() {
                // The smallest x + 2πk at or above lo.
                let y = x + 2.0 * PI * ((lo - x) / (2.0 * PI)).ceil();
                if y <= hi {
                    return y;
                }
                // Out of reach by whole turns: the nearer limit, measured around the circle.
                let to_lo = wrap_to_pi(lo - x).abs();
                let to_hi = wrap_to_pi(x - hi).abs();
                return if to_lo <= to_hi { lo } else { hi };
            }
            let y = x - 2.0 * PI * ((x - hi) / (2.0 * PI)).ceil();
            return y.max(lo).min(hi);
        }
        if respect {
            x.max(lo).min(hi)
        } else {
            x
        }
    }

    pub(crate) fn normalize(&self, q: &mut [f64], respect: bool) {
        for (i, x) in q.iter_mut().enumerate() {
            *x = self.normalize_one(i, *x, respect);
        }
    }

    /// a − b for joint i (around the circle for a revolute joint without limits).
    pub(crate) fn difference(&self, i: usize, a: f64, b: f64) -> f64 {
        if self.revolute[i] && !(self.lo[i].is_finite() && self.hi[i].is_finite()) {
            wrap_to_pi(a - b)
        } else {
            a - b
        }
    }

    /// Marks as not free the joints whose step would be clamped at a limit; true if any.
    pub(crate) fn pin(&self, q: &[f64], step: &[f64], free: &mut [bool]) -> bool {
        let mut any = false;
        for i in 0..q.len() {
            let x = q[i] + step[i];
            let y = self.normalize_one(i, x, true);
            let moved = if self.revolute[i] {
                let d = (y - x) / (2.0 * PI);
                (d - d.round()).abs() > 1e-12
            } else {
                (y - x).abs() > 0.0
            };
            if moved {
                free[i] = false;
                any = true;
            }
        }
        any
    }

    /// A random configuration inside the limits (see [`solver::UNLIMITED_PRISMATIC_RANGE`]).
    /// With `edges`, each joint with two finite limits is drawn, with probability 2/3, from the 5 %
    /// of its range next to one limit or the other: solutions on the boundary of the joint box
    /// have small basins that uniform draws rarely reach.
    pub(crate) fn random(&self, rng: &mut SplitMix64, q: &mut [f64], edges: bool) {
        for (i, x) in q.iter_mut().enumerate() {
            let (mut lo, mut hi) = (self.lo[i], self.hi[i]);
            let half = if self.revolute[i] {
                PI
            } else {
                solver::UNLIMITED_PRISMATIC_RANGE
            };
            match (lo.is_finite(), hi.is_finite()) {
                (true, true) => {}
                (true, false) => hi = lo + 2.0 * half,
                (false, true) => lo = hi - 2.0 * half,
                (false, false) => (lo, hi) = (-half, half),
            }
            let u = rng.uniform();
            *x = if edges && self.lo[i].is_finite() && self.hi[i].is_finite() {
                let w = rng.uniform() * EDGE_FRACTION;
                if u < 1.0 / 3.0 {
                    lo + w * (hi - lo)
                } else if u < 2.0 / 3.0 {
                    hi - w * (hi - lo)
                } else {
                    lo + rng.uniform() * (hi - lo)
                }
            } else {
                lo + u * (hi - lo)
            };
        }
    }
}

/// A target built without validation (`Se3::exp` of NaN, `Se3::from_matrix_unchecked`) can hold
/// NaN or infinities: the solvers would return a guess for it, and `ik_all` NaN joint values.
pub(crate) fn check_target(t_sd: &Se3) -> Result<()> {
    ensure_finite("T_sd", t_sd.to_matrix().as_slice())?;
    // Finite entries whose norm overflows (1.8e308 in two of them) made the error ‖v_b‖ NaN.
    if t_sd.translation().norm().is_finite() {
        Ok(())
    } else {
        Err(Error::InvalidArgument {
            what: "T_sd",
            reason: "the target's position is too far away: its norm overflows".into(),
        })
    }
}

fn check_options(opts: &IkOptions, n: usize) -> Result<()> {
    for (what, tol) in [("tol_omega", opts.tol_omega), ("tol_v", opts.tol_v)] {
        if !(tol.is_finite() && tol > 0.0) {
            return Err(Error::InvalidArgument {
                what,
                reason: format!("a tolerance must be positive and finite, got {tol}"),
            });
        }
    }
    if opts.max_iterations == 0 {
        return Err(Error::InvalidArgument {
            what: "max_iterations",
            reason: "at least one iteration is needed".into(),
        });
    }
    if !(opts.rest_gain.is_finite() && (0.0..=1.0).contains(&opts.rest_gain)) {
        return Err(Error::InvalidArgument {
            what: "rest_gain",
            reason: format!("expected a gain from 0 to 1, got {}", opts.rest_gain),
        });
    }
    if let Some(rest) = &opts.rest {
        if rest.len() != n {
            return Err(Error::Shape {
                what: "rest",
                expected: format!("({n},)"),
                got: format!("({},)", rest.len()),
            });
        }
        ensure_finite("rest", rest)?;
    }
    Ok(())
}

/// # Inverse kinematics (Chapter 6)
impl Robot {
    /// Solves T_sb(θ) = T_sd numerically (MR §6.2) by damped least squares with joint limits,
    /// angle wrapping and seeded random restarts (the method, and why, in [`solver`]).
    ///
    /// Starts from `q0` (default: the rest posture if `opts.rest` is set, else the middle of each
    /// joint's range, 0 where a limit is missing), then from up to `opts.restarts` random
    /// configurations. Not reaching the tolerances is not an error: the result says `converged: false` and holds the best guess
    /// with its errors; [`IkSolution::into_result`] turns that into [`Error::IkNotConverged`].
    /// With `opts.respect_limits`, the answer is always within the joint limits.
    ///
    /// # Errors
    /// [`Error::Shape`] or [`Error::NonFinite`] for a bad `q0` or rest posture;
    /// [`Error::NonFinite`] for a target with NaN or infinite entries;
    /// [`Error::InvalidArgument`] for bad options.
    ///
    /// # Example
    /// ```
    /// use screwkit::ik::IkOptions;
    /// let ur5 = screwkit::model::load("ur5").unwrap();
    /// let target = ur5.fk(&[0.3, -1.2, 1.5, -0.5, 1.1, 0.2]).unwrap();
    /// let sol = ur5.ik(&target, None, &IkOptions::default()).unwrap();
    /// assert!(sol.converged && sol.error_omega <= 1e-6 && sol.error_v <= 1e-6);
    /// let reached = ur5.fk(&sol.q).unwrap();
    /// assert!((reached.to_matrix() - target.to_matrix()).norm() < 1e-5);
    /// ```
    pub fn ik(&self, t_sd: &Se3, q0: Option<&[f64]>, opts: &IkOptions) -> Result<IkSolution> {
        let n = self.dof();
        check_options(opts, n)?;
        check_target(t_sd)?;
        let start = self.ik_start(q0, opts)?;
        let limits = Limits::of(self);
        let mut scratch = solver::Scratch::new(n);
        Ok(solver::solve(self, t_sd, &start, opts, &limits, &mut scratch))
    }

    /// [`Robot::ik`] for many targets in parallel (rayon), each from its own start (`q0` holds
    /// one start per target, or one for all, or none). Item i's answer is exactly what
    /// [`Robot::ik`] gives for target i.
    ///
    /// # Errors
    /// As [`Robot::ik`]; [`Error::Shape`] when `q0` holds neither 1 nor `targets.len()` starts.
    ///
    /// # Example
    /// ```
    /// use screwkit::ik::IkOptions;
    /// let ur5 = screwkit::model::load("ur5").unwrap();
    /// let targets: Vec<_> = (0..8).map(|k| ur5.fk(&[0.1 * f64::from(k), -1.0, 1.0, 0.5, 1.0, 0.0]).unwrap()).collect();
    /// let sols = ur5.ik_batch(&targets, &[], &IkOptions::default()).unwrap();
    /// assert!(sols.iter().all(|s| s.converged));
    /// ```
    pub fn ik_batch(&self, targets: &[Se3], q0: &[Vec<f64>], opts: &IkOptions) -> Result<Vec<IkSolution>> {
        let n = self.dof();
        check_options(opts, n)?;
        for (index, t) in targets.iter().enumerate() {
            check_target(t).map_err(|e| Error::InBatch {
                index,
                source: Box::new(e),
            })?;
        }
        if !(q0.is_empty() || q0.len() == 1 || q0.len() == targets.len()) {
            return Err(Error::Shape {
                what: "q0",
                expected: format!("one start, or one per target ({}), of {n} joints each", targets.len()),
                got: format!("{} starts", q0.len()),
            });
        }
        let starts: Vec<Vec<f64>> = q0
            .iter()
            .enumerate()
            .map(|(i, q)| {
                self.ik_start(Some(q), opts).map_err(|e| Error::InBatch {
                    index: i,
                    source: Box::new(e),
                })
            })
            .collect::<Result<_>>()?;
        let default = self.ik_start(None, opts)?;
        let limits = Limits::of(self);
        Ok(targets
            .par_iter()
            .enumerate()
            .map_init(
                || solver::Scratch::new(n),
                |scratch, (i, t)| {
                    let start = starts.get(if starts.len() == 1 { 0 } else { i }).unwrap_or(&default);
                    solver::solve(self, t, start, opts, &limits, scratch)
                },
            )
            .collect())
    }

    fn ik_start(&self, q0: Option<&[f64]>, opts: &IkOptions) -> Result<Vec<f64>> {
        match q0 {
            Some(q) => {
                self.check_joints("q0", q)?;
                Ok(q.to_vec())
            }
            None => Ok(opts.rest.clone().unwrap_or_else(|| {
                // The middle of each joint's range (0 where a limit is missing).
                self.lower
                    .iter()
                    .zip(&self.upper)
                    .map(|(l, u)| {
                        if l.is_finite() && u.is_finite() {
                            0.5 * (l + u)
                        } else {
                            0.0
                        }
                    })
                    .collect()
            })),
        }
    }
}

impl IkSolution {
    /// The joint values if the solve converged.
    ///
    /// # Errors
    /// [`Error::IkNotConverged`] with the best guess and its errors otherwise.
    pub fn into_result(self, opts: &IkOptions) -> Result<Vec<f64>> {
        if self.converged {
            Ok(self.q)
        } else {
            Err(Error::IkNotConverged {
                best: self.q,
                error_omega: self.error_omega,
                error_v: self.error_v,
                tol_omega: opts.tol_omega,
                tol_v: opts.tol_v,
                iterations: self.iterations,
            })
        }
    }
}
