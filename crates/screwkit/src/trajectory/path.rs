//! Paths θ(s) and X(s), and via-point trajectories (MR §9.2.1, §9.3).

use crate::error::{ensure_finite, Error, Result};
use crate::rigid::{Se3, So3};

/// A joint-space path θ(s), s ∈ [0, 1], with its first two derivatives θ'(s) and θ''(s).
pub trait JointPath {
    /// The number of joints n.
    fn dof(&self) -> usize;
    /// Writes θ(s), θ'(s) and θ''(s) (n each).
    fn eval_into(&self, s: f64, q: &mut [f64], dq: &mut [f64], ddq: &mut [f64]);

    /// Samples the path on a grid of s values.
    ///
    /// # Errors
    /// As [`SampledPath::new`].
    fn sample(&self, s: &[f64]) -> Result<SampledPath> {
        let n = self.dof();
        let (mut q, mut dq, mut ddq) = (vec![0.0; s.len() * n], vec![0.0; s.len() * n], vec![0.0; s.len() * n]);
        for (k, &sk) in s.iter().enumerate() {
            let r = k * n..(k + 1) * n;
            self.eval_into(sk, &mut q[r.clone()], &mut dq[r.clone()], &mut ddq[r]);
        }
        SampledPath::new(n, s.to_vec(), q, dq, ddq)
    }
}

/// A path sampled on a grid 0 = s_0 < s_1 < ⋯ < s_N = 1: θ, θ', θ'' at each s_k, rows of n.
#[derive(Debug, Clone, PartialEq)]
pub struct SampledPath {
    /// The number of joints n.
    pub n: usize,
    /// The grid s_k (N + 1 values).
    pub s: Vec<f64>,
    /// θ(s_k), (N + 1) rows of n, flat.
    pub q: Vec<f64>,
    /// θ'(s_k), likewise.
    pub dq: Vec<f64>,
    /// θ''(s_k), likewise.
    pub ddq: Vec<f64>,
}

impl SampledPath {
    /// Checks and wraps sampled values.
    ///
    /// # Errors
    /// [`Error::Shape`] for arrays of the wrong length or fewer than 2 samples;
    /// [`Error::InvalidArgument`] unless s increases strictly from 0 to 1; [`Error::NonFinite`].
    ///
    /// # Example
    /// ```
    /// use screwkit::trajectory::SampledPath;
    /// let p = SampledPath::new(1, vec![0.0, 1.0], vec![0.0, 2.0], vec![2.0, 2.0], vec![0.0, 0.0]).unwrap();
    /// assert_eq!(p.len(), 2);
    /// ```
    pub fn new(n: usize, s: Vec<f64>, q: Vec<f64>, dq: Vec<f64>, ddq: Vec<f64>) -> Result<Self> {
        let m = s.len();
        if m < 2 || n == 0 {
            return Err(Error::Shape {
                what: "s",
                expected: "at least 2 samples of at least 1 joint".into(),
                got: format!("{m} samples of {n} joints"),
            });
        }
        for (what, x) in [("theta", &q), ("dtheta", &dq), ("ddtheta", &ddq)] {
            if x.len() != m * n {
                return Err(Error::Shape {
                    what,
                    expected: format!("({m}, {n})"),
                    got: format!("{} values", x.len()),
                });
            }
            ensure_finite(what, x)?;
        }
        ensure_finite("s", &s)?;
        // The ends are exact by contract (a grid made by linspace ends at exactly 0 and 1).
        #[allow(clippy::float_cmp)]
        let ends_ok = s[0] == 0.0 && s[m - 1] == 1.0;
        if !ends_ok || s.windows(2).any(|w| w[1] <= w[0]) {
            return Err(Error::InvalidArgument {
                what: "s",
                reason: "the grid must increase strictly from 0 to 1".into(),
            });
        }
        Ok(SampledPath { n, s, q, dq, ddq })
    }

    /// The number of samples N + 1.
    #[must_use]
    pub fn len(&self) -> usize {
        self.s.len()
    }

    /// Never true (a sampled path has at least two samples); for clippy's `len_without_is_empty`.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.s.is_empty()
    }

    /// Row k of θ, θ', θ''.
    #[must_use]
    pub fn row(&self, k: usize) -> (&[f64], &[f64], &[f64]) {
        let r = k * self.n..(k + 1) * self.n;
        (&self.q[r.clone()], &self.dq[r.clone()], &self.ddq[r])
    }
}

/// `s.len()` evenly spaced values from 0 to 1.
#[must_use]
pub fn uniform_grid(points: usize) -> Vec<f64> {
    let m = points.max(2);
    (0..m).map(|k| k as f64 / (m - 1) as f64).collect()
}

fn check_vec(what: &'static str, x: &[f64], n: usize) -> Result<()> {
    if x.len() != n {
        return Err(Error::Shape {
            what,
            expected: format!("({n},)"),
            got: format!("({},)", x.len()),
        });
    }
    ensure_finite(what, x)
}

/// The straight line in joint space θ(s) = θ_start + s(θ_end − θ_start) (MR eq. 9.1).
#[derive(Debug, Clone, PartialEq)]
pub struct JointLine {
    start: Vec<f64>,
    delta: Vec<f64>,
}

impl JointLine {
    /// The line from `start` to `end`.
    ///
    /// # Errors
    /// [`Error::Shape`] for lengths that differ or are zero; [`Error::NonFinite`].
    ///
    /// # Example
    /// ```
    /// use screwkit::trajectory::{JointLine, JointPath};
    /// let line = JointLine::new(&[0.0, 1.0], &[1.0, 3.0]).unwrap();
    /// let (mut q, mut dq, mut ddq) = ([0.0; 2], [0.0; 2], [0.0; 2]);
    /// line.eval_into(0.5, &mut q, &mut dq, &mut ddq);
    /// assert_eq!((q, dq, ddq), ([0.5, 2.0], [1.0, 2.0], [0.0, 0.0]));
    /// ```
    pub fn new(start: &[f64], end: &[f64]) -> Result<Self> {
        if start.is_empty() {
            return Err(Error::Shape {
                what: "q_start",
                expected: "(n,) with n ≥ 1".into(),
                got: "(0,)".into(),
            });
        }
        check_vec("q_start", start, start.len())?;
        check_vec("q_end", end, start.len())?;
        Ok(JointLine {
            start: start.to_vec(),
            delta: end.iter().zip(start).map(|(e, s)| e - s).collect(),
        })
    }
}

impl JointPath for JointLine {
    fn dof(&self) -> usize {
        self.start.len()
    }

    fn eval_into(&self, s: f64, q: &mut [f64], dq: &mut [f64], ddq: &mut [f64]) {
        for i in 0..self.start.len() {
            q[i] = self.start[i] + s * self.delta[i];
            dq[i] = self.delta[i];
            ddq[i] = 0.0;
        }
    }
}

/// How a cubic spline ends: θ'' = 0 (natural) or given end velocities (clamped).
#[derive(Debug, Clone, PartialEq)]
pub enum SplineEnds {
    /// Zero second derivative at both ends.
    Natural,
    /// The velocities at the first and last knot (n each).
    Clamped(Vec<f64>, Vec<f64>),
}

/// A via-point trajectory (MR §9.3): polynomial segments between knots t_0 < ⋯ < t_k through
/// given points, cubic (positions and velocities at the knots, MR eq. 9.27-9.30) or quintic
/// (positions, velocities and accelerations). Evaluated at t it gives (θ, θ̇, θ̈); with knots
/// from 0 to 1 it is also a [`JointPath`] in s.
#[derive(Debug, Clone, PartialEq)]
pub struct ViaPoints {
    n: usize,
    times: Vec<f64>,
    /// Polynomial coefficients per segment and joint: 6 per (segment, joint), a_0 … a_5 in
    /// powers of (t − t_j) (a_4 = a_5 = 0 for cubic segments).
    coef: Vec<[f64; 6]>,
}

fn check_knots(times: &[f64], points: &[f64], n: usize) -> Result<usize> {
    let k = times.len();
    if k < 2 || n == 0 || points.len() != k * n {
        return Err(Error::Shape {
            what: "points",
            expected: format!("at least 2 rows, one per time ({k} times), of n ≥ 1 joints"),
            got: format!("{} values for n = {n}", points.len()),
        });
    }
    ensure_finite("times", times)?;
    ensure_finite("points", points)?;
    if times.windows(2).any(|w| w[1] <= w[0]) {
        return Err(Error::InvalidArgument {
            what: "times",
            reason: "the via-point times must increase strictly".into(),
        });
    }
    Ok(k)
}

/// The velocities at the knots of the C² cubic spline through the points (a tridiagonal
/// system per joint, solved by the Thomas algorithm).
fn spline_velocities(times: &[f64], points: &[f64], n: usize, ends: &SplineEnds) -> Result<Vec<f64>> {
    let k = times.len();
    let mut out = vec![0.0; k * n];
    let h: Vec<f64> = times.windows(2).map(|w| w[1] - w[0]).collect();
    if let SplineEnds::Clamped(v0, v1) = ends {
        check_vec("v_start", v0, n)?;
        check_vec("v_end", v1, n)?;
    }
    for j in 0..n {
        let p = |i: usize| points[i * n + j];
        // Rows: sub a_i, diagonal b_i, super c_i, right-hand side d_i.
        let (mut a, mut b, mut c, mut d) = (vec![0.0; k], vec![0.0; k], vec![0.0; k], vec![0.0; k]);
        for i in 1..k - 1 {
            a[i] = 1.0 / h[i - 1];
            b[i] = 2.0 * (1.0 / h[i - 1] + 1.0 / h[i]);
            c[i] = 1.0 / h[i];
            d[i] = 3.0 * ((p(i) - p(i - 1)) / (h[i - 1] * h[i - 1]) + (p(i + 1) - p(i)) / (h[i] * h[i]));
        }
        match ends {
            SplineEnds::Natural => {
                b[0] = 2.0;
                c[0] = 1.0;
                d[0] = 3.0 * (p(1) - p(0)) / h[0];
                a[k - 1] = 1.0;
                b[k - 1] = 2.0;
                d[k - 1] = 3.0 * (p(k - 1) - p(k - 2)) / h[k - 2];
            }
            SplineEnds::Clamped(v0, v1) => {
                b[0] = 1.0;
                d[0] = v0[j];
                b[k - 1] = 1.0;
                d[k - 1] = v1[j];
            }
        }
        for i in 1..k {
            let w = a[i] / b[i - 1];
            b[i] -= w * c[i - 1];
            d[i] -= w * d[i - 1];
        }
        let mut v = vec![0.0; k];
        v[k - 1] = d[k - 1] / b[k - 1];
        for i in (0..k - 1).rev() {
            v[i] = (d[i] - c[i] * v[i + 1]) / b[i];
        }
        for i in 0..k {
            out[i * n + j] = v[i];
        }
    }
    Ok(out)
}

impl ViaPoints {
    /// Cubic segments through `points` (k rows of n, flat) at `times` with the given knot
    /// `velocities` (k rows of n), MR eq. 9.27-9.30; `None` takes those of the C² cubic spline
    /// with the given ends (a spline: continuous acceleration at the via points).
    ///
    /// # Errors
    /// [`Error::Shape`] for inconsistent lengths or fewer than 2 points; [`Error::InvalidArgument`]
    /// unless the times increase; [`Error::NonFinite`].
    ///
    /// # Example
    /// ```
    /// use screwkit::trajectory::{SplineEnds, ViaPoints};
    /// let ends = SplineEnds::Clamped(vec![0.0], vec![0.0]);
    /// let t = ViaPoints::cubic(&[0.0, 1.0, 3.0], &[0.0, 1.0, 0.0], 1, None, &ends).unwrap();
    /// let (q, dq, _) = t.eval(1.0);
    /// approx::assert_relative_eq!(q[0], 1.0, epsilon = 1e-15);
    /// # let _ = dq;
    /// ```
    pub fn cubic(
        times: &[f64],
        points: &[f64],
        n: usize,
        velocities: Option<&[f64]>,
        ends: &SplineEnds,
    ) -> Result<Self> {
        let k = check_knots(times, points, n)?;
        let v = match velocities {
            Some(v) => {
                check_vec("velocities", v, k * n)?;
                v.to_vec()
            }
            None => spline_velocities(times, points, n, ends)?,
        };
        let mut coef = Vec::with_capacity((k - 1) * n);
        for s in 0..k - 1 {
            let h = times[s + 1] - times[s];
            for j in 0..n {
                let (p0, p1, v0, v1) = (
                    points[s * n + j],
                    points[(s + 1) * n + j],
                    v[s * n + j],
                    v[(s + 1) * n + j],
                );
                let a2 = (3.0 * (p1 - p0) / h - 2.0 * v0 - v1) / h;
                let a3 = (2.0 * (p0 - p1) / h + v0 + v1) / (h * h);
                coef.push([p0, v0, a2, a3, 0.0, 0.0]);
            }
        }
        Ok(ViaPoints {
            n,
            times: times.to_vec(),
            coef,
        })
    }

    /// Quintic segments through `points` at `times` with the given knot `velocities` and
    /// `accelerations` (k rows of n each); `None` takes those of the C² cubic spline with the
    /// given ends (so the quintic is C² and smoother in jerk within segments).
    ///
    /// # Errors
    /// As [`ViaPoints::cubic`].
    ///
    /// # Example
    /// ```
    /// use screwkit::trajectory::{SplineEnds, ViaPoints};
    /// let t = ViaPoints::quintic(&[0.0, 2.0], &[0.0, 1.0], 1, Some(&[0.0, 0.0]), Some(&[0.0, 0.0]),
    ///                            &SplineEnds::Natural).unwrap();
    /// approx::assert_relative_eq!(t.eval(1.0).0[0], 0.5, epsilon = 1e-15); // the quintic time scaling
    /// ```
    pub fn quintic(
        times: &[f64],
        points: &[f64],
        n: usize,
        velocities: Option<&[f64]>,
        accelerations: Option<&[f64]>,
        ends: &SplineEnds,
    ) -> Result<Self> {
        let k = check_knots(times, points, n)?;
        let spline = ViaPoints::cubic(times, points, n, velocities, ends)?;
        let v: Vec<f64> = (0..k).flat_map(|i| spline.eval(times[i]).1).collect();
        let a = match accelerations {
            Some(a) => {
                check_vec("accelerations", a, k * n)?;
                a.to_vec()
            }
            None => (0..k).flat_map(|i| spline.eval(times[i]).2).collect(),
        };
        let mut coef = Vec::with_capacity((k - 1) * n);
        for s in 0..k - 1 {
            let h = times[s + 1] - times[s];
            for j in 0..n {
                let (i0, i1) = (s * n + j, (s + 1) * n + j);
                let (p0, p1, v0, v1, a0, a1) = (points[i0], points[i1], v[i0], v[i1], a[i0], a[i1]);
                // The quintic Hermite segment matching position, velocity and acceleration at
                // both ends.
                let dp = p1 - p0 - v0 * h - 0.5 * a0 * h * h;
                let dv = v1 - v0 - a0 * h;
                let da = a1 - a0;
                let (h2, h3) = (h * h, h * h * h);
                let a3 = (10.0 * dp - 4.0 * dv * h + 0.5 * da * h2) / h3;
                let a4 = (-15.0 * dp + 7.0 * dv * h - da * h2) / (h3 * h);
                let a5 = (6.0 * dp - 3.0 * dv * h + 0.5 * da * h2) / (h3 * h2);
                coef.push([p0, v0, 0.5 * a0, a3, a4, a5]);
            }
        }
        Ok(ViaPoints {
            n,
            times: times.to_vec(),
            coef,
        })
    }

    /// The number of joints n.
    #[must_use]
    pub fn dof(&self) -> usize {
        self.n
    }

    /// The knot times.
    #[must_use]
    pub fn times(&self) -> &[f64] {
        &self.times
    }

    /// Writes (θ, θ̇, θ̈) at t; before the first knot and after the last the end segments
    /// are held at their end values (at rest only if the end velocities are zero).
    pub fn eval_into(&self, t: f64, q: &mut [f64], dq: &mut [f64], ddq: &mut [f64]) {
        let k = self.times.len();
        let t = t.clamp(self.times[0], self.times[k - 1]);
        let seg = match self.times.partition_point(|&x| x <= t) {
            0 => 0,
            p => (p - 1).min(k - 2),
        };
        let x = t - self.times[seg];
        for j in 0..self.n {
            let c = &self.coef[seg * self.n + j];
            q[j] = c[0] + x * (c[1] + x * (c[2] + x * (c[3] + x * (c[4] + x * c[5]))));
            dq[j] = c[1] + x * (2.0 * c[2] + x * (3.0 * c[3] + x * (4.0 * c[4] + x * 5.0 * c[5])));
            ddq[j] = 2.0 * c[2] + x * (6.0 * c[3] + x * (12.0 * c[4] + x * 20.0 * c[5]));
        }
    }

    /// (θ, θ̇, θ̈) at t (allocating; see [`ViaPoints::eval_into`]).
    #[must_use]
    pub fn eval(&self, t: f64) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
        let (mut q, mut dq, mut ddq) = (vec![0.0; self.n], vec![0.0; self.n], vec![0.0; self.n]);
        self.eval_into(t, &mut q, &mut dq, &mut ddq);
        (q, dq, ddq)
    }
}

impl JointPath for ViaPoints {
    fn dof(&self) -> usize {
        self.n
    }

    fn eval_into(&self, s: f64, q: &mut [f64], dq: &mut [f64], ddq: &mut [f64]) {
        ViaPoints::eval_into(self, s, q, dq, ddq);
    }
}

/// A smooth joint path through waypoints (k rows of n, flat): the natural C² cubic spline with
/// knots evenly spaced in s ∈ [0, 1].
///
/// # Errors
/// As [`ViaPoints::cubic`].
///
/// # Example
/// ```
/// use screwkit::trajectory::{waypoints_path, JointPath};
/// let p = waypoints_path(&[0.0, 1.0, 0.0], 1).unwrap();
/// let (mut q, mut dq, mut ddq) = ([0.0], [0.0], [0.0]);
/// p.eval_into(0.5, &mut q, &mut dq, &mut ddq);
/// approx::assert_relative_eq!(q[0], 1.0, epsilon = 1e-15);
/// ```
pub fn waypoints_path(points: &[f64], n: usize) -> Result<ViaPoints> {
    let k = points.len().checked_div(n).unwrap_or(0);
    ViaPoints::cubic(&uniform_grid(k), points, n, None, &SplineEnds::Natural)
}

/// The constant screw motion X(s) = X_start exp(log(X_start⁻¹ X_end) s) (MR eq. 9.7): at s = 1
/// exactly X_end, including rotations by π (the logarithm is exact there).
///
/// # Example
/// ```
/// use screwkit::rigid::{Se3, Twist};
/// use screwkit::trajectory::screw_path;
/// use nalgebra::Vector3;
/// let a = Se3::identity();
/// let b = Se3::exp(&Twist::new(Vector3::new(0.0, 0.0, std::f64::consts::PI), Vector3::new(1.0, 0.0, 0.0)));
/// approx::assert_relative_eq!(screw_path(&a, &b, 1.0).to_matrix(), b.to_matrix(), epsilon = 1e-12);
/// ```
#[must_use]
pub fn screw_path(x_start: &Se3, x_end: &Se3, s: f64) -> Se3 {
    let log = (x_start.inverse() * *x_end).log();
    *x_start * Se3::exp(&(log * s))
}

/// The decoupled Cartesian motion (MR eq. 9.8-9.9): p(s) = p_start + s(p_end − p_start) and
/// R(s) = R_start exp(log(R_startᵀ R_end) s).
///
/// # Example
/// ```
/// use screwkit::rigid::{Se3, So3};
/// use screwkit::trajectory::cartesian_path;
/// use nalgebra::Vector3;
/// let a = Se3::identity();
/// let b = Se3::from_parts(So3::exp(&Vector3::new(0.0, 0.0, 1.0)), Vector3::new(2.0, 0.0, 0.0));
/// let mid = cartesian_path(&a, &b, 0.5);
/// approx::assert_relative_eq!(mid.translation().x, 1.0, epsilon = 1e-15);
/// ```
#[must_use]
pub fn cartesian_path(x_start: &Se3, x_end: &Se3, s: f64) -> Se3 {
    let (r0, r1) = (x_start.rotation(), x_end.rotation());
    let rel = So3::from_matrix_unchecked(r0.matrix().transpose() * r1.matrix());
    let r = So3::from_matrix_unchecked(r0.matrix() * So3::exp(&(rel.log() * s)).matrix());
    let p = x_start.translation() + (x_end.translation() - x_start.translation()) * s;
    Se3::from_parts(r, p)
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn cubic_spline_is_c2_and_quintic_matches_its_knots() {
        let times = [0.0, 0.5, 1.5, 2.0];
        let points = [0.0, 1.0, 1.0, -1.0, 0.5, 2.0, 0.0, 0.0];
        for ends in [SplineEnds::Natural, SplineEnds::Clamped(vec![0.0, 0.0], vec![0.0, 0.0])] {
            let c = ViaPoints::cubic(&times, &points, 2, None, &ends).unwrap();
            let q = ViaPoints::quintic(&times, &points, 2, None, None, &ends).unwrap();
            for (i, &t) in times.iter().enumerate() {
                for traj in [&c, &q] {
                    let (p, _, _) = traj.eval(t);
                    assert_relative_eq!(p[0], points[2 * i], epsilon = 1e-12);
                    assert_relative_eq!(p[1], points[2 * i + 1], epsilon = 1e-12);
                }
                if i > 0 && i + 1 < times.len() {
                    let (_, v0, a0) = c.eval(t - 1e-9);
                    let (_, v1, a1) = c.eval(t + 1e-9);
                    let (_, w0, b0) = q.eval(t - 1e-9);
                    let (_, w1, b1) = q.eval(t + 1e-9);
                    for j in 0..2 {
                        assert_relative_eq!(v0[j], v1[j], epsilon = 1e-6);
                        assert_relative_eq!(a0[j], a1[j], epsilon = 1e-6);
                        assert_relative_eq!(w0[j], w1[j], epsilon = 1e-6);
                        assert_relative_eq!(b0[j], b1[j], epsilon = 1e-6);
                    }
                }
            }
            if let SplineEnds::Natural = ends {
                assert_relative_eq!(c.eval(0.0).2[0], 0.0, epsilon = 1e-12);
            } else {
                assert_relative_eq!(c.eval(2.0).1[1], 0.0, epsilon = 1e-12);
            }
        }
    }

    #[test]
    fn bad_paths_are_refused() {
        assert!(JointLine::new(&[0.0], &[0.0, 1.0]).is_err());
        assert!(JointLine::new(&[], &[]).is_err());
        assert!(waypoints_path(&[0.0], 1).is_err());
        assert!(ViaPoints::cubic(&[0.0, 0.0], &[0.0, 1.0], 1, None, &SplineEnds::Natural).is_err());
        assert!(SampledPath::new(1, vec![0.0, 0.5], vec![0.0; 2], vec![0.0; 2], vec![0.0; 2]).is_err());
    }

    #[test]
    fn screw_path_ends_at_the_goal_near_pi() {
        use crate::rigid::Twist;
        use nalgebra::Vector3;
        let a = Se3::exp(&Twist::new(Vector3::new(0.1, 0.2, 0.3), Vector3::new(1.0, 0.0, 0.0)));
        for angle in [std::f64::consts::PI, std::f64::consts::PI - 1e-6, 1e-8, 0.0] {
            let b = a * Se3::exp(&Twist::new(Vector3::new(angle, 0.0, 0.0), Vector3::new(0.0, 1.0, 2.0)));
            assert_relative_eq!(screw_path(&a, &b, 1.0).to_matrix(), b.to_matrix(), epsilon = 1e-9);
            assert_relative_eq!(cartesian_path(&a, &b, 1.0).to_matrix(), b.to_matrix(), epsilon = 1e-9);
            assert_relative_eq!(screw_path(&a, &b, 0.0).to_matrix(), a.to_matrix(), epsilon = 1e-12);
        }
    }
}
