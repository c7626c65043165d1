//! Time scalings s(t): [0, T] → [0, 1] (MR §9.2.2).

use crate::error::{ensure_finite, Error, Result};

/// A time scaling s(t) from s(0) = 0 at rest to s(T) = 1 at rest (MR §9.2.2): cubic, quintic,
/// trapezoidal or jerk-limited S-curve. Before t = 0 it holds (0, 0, 0), after T (1, 0, 0).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum TimeScaling {
    /// s = 3(t/T)² − 2(t/T)³ (MR eq. 9.4-9.5).
    Cubic {
        /// The duration T.
        t_f: f64,
    },
    /// s = 10(t/T)³ − 15(t/T)⁴ + 6(t/T)⁵ (MR §9.2.2.1), zero acceleration at both ends.
    Quintic {
        /// The duration T.
        t_f: f64,
    },
    /// Constant acceleration a, coast at v, constant deceleration −a (MR §9.2.2.2, eq. 9.16-9.18).
    Trapezoidal {
        /// The coasting velocity v of s.
        v: f64,
        /// The acceleration a of s.
        a: f64,
        /// The duration T = (a + v²)/(va).
        t_f: f64,
    },
    /// Jerk-limited: seven phases of constant jerk ±j or 0 (MR §9.2.2.3, the "S-curve").
    SCurve {
        /// The durations of the seven phases.
        phases: [f64; 7],
        /// The jerk of each phase.
        jerks: [f64; 7],
    },
}

fn positive(what: &'static str, x: f64) -> Result<f64> {
    ensure_finite(what, &[x])?;
    if x > 0.0 {
        Ok(x)
    } else {
        Err(Error::InvalidArgument {
            what,
            reason: format!("must be positive, got {x}"),
        })
    }
}

impl TimeScaling {
    /// The cubic time scaling of duration T (MR eq. 9.4-9.5).
    ///
    /// # Errors
    /// [`Error::InvalidArgument`] unless T > 0; [`Error::NonFinite`] for NaN.
    ///
    /// # Example
    /// ```
    /// use screwkit::trajectory::TimeScaling;
    /// // The book library's CubicTimeScaling example: T = 2, t = 0.6.
    /// let (s, _, _) = TimeScaling::cubic(2.0).unwrap().eval(0.6);
    /// approx::assert_relative_eq!(s, 0.216, epsilon = 1e-15);
    /// ```
    pub fn cubic(t_f: f64) -> Result<Self> {
        Ok(TimeScaling::Cubic {
            t_f: positive("Tf", t_f)?,
        })
    }

    /// The quintic time scaling of duration T (MR §9.2.2.1).
    ///
    /// # Errors
    /// As [`TimeScaling::cubic`].
    ///
    /// # Example
    /// ```
    /// use screwkit::trajectory::TimeScaling;
    /// let (s, _, _) = TimeScaling::quintic(2.0).unwrap().eval(0.6);
    /// approx::assert_relative_eq!(s, 0.16308, epsilon = 1e-15);
    /// ```
    pub fn quintic(t_f: f64) -> Result<Self> {
        Ok(TimeScaling::Quintic {
            t_f: positive("Tf", t_f)?,
        })
    }

    /// The trapezoidal time scaling from any two of the coasting velocity v, the acceleration a
    /// and the duration T (MR §9.2.2.2), with the book's feasibility conditions: from (v, a),
    /// v²/a ≤ 1 and T = (a + v²)/(va); from (v, T), 1 < vT ≤ 2 and a = v²/(vT − 1); from (a, T),
    /// aT² ≥ 4 and v = (aT − √a √(aT² − 4))/2.
    ///
    /// # Errors
    /// [`Error::InvalidArgument`] unless exactly two are given, each positive, and the pair is
    /// feasible (the message says which condition fails).
    ///
    /// # Example
    /// ```
    /// use screwkit::trajectory::TimeScaling;
    /// let ts = TimeScaling::trapezoidal(Some(1.0), Some(2.0), None).unwrap();
    /// approx::assert_relative_eq!(ts.duration(), 1.5, epsilon = 1e-15);
    /// assert!(TimeScaling::trapezoidal(Some(2.0), Some(2.0), None).is_err()); // v²/a > 1
    /// ```
    pub fn trapezoidal(v: Option<f64>, a: Option<f64>, t_f: Option<f64>) -> Result<Self> {
        let infeasible = |reason: String| Error::InvalidArgument {
            what: "trapezoidal",
            reason,
        };
        let (v, a, t_f) = match (v, a, t_f) {
            (Some(v), Some(a), None) => {
                let (v, a) = (positive("v", v)?, positive("a", a)?);
                if v * v > a {
                    return Err(infeasible(format!(
                        "v²/a = {:.6} > 1: s never reaches v before it must slow down (use a larger a or a smaller v)",
                        v * v / a
                    )));
                }
                (v, a, (a + v * v) / (v * a))
            }
            (Some(v), None, Some(t_f)) => {
                let (v, t_f) = (positive("v", v)?, positive("Tf", t_f)?);
                if !(v * t_f > 1.0 && v * t_f <= 2.0) {
                    return Err(infeasible(format!(
                        "needs 1 < vT ≤ 2 (vT = {:.6}): below 1 the motion cannot cover s = 1, above 2 it cannot coast",
                        v * t_f
                    )));
                }
                (v, v * v / (v * t_f - 1.0), t_f)
            }
            (None, Some(a), Some(t_f)) => {
                let (a, t_f) = (positive("a", a)?, positive("Tf", t_f)?);
                if a * t_f * t_f < 4.0 {
                    return Err(infeasible(format!(
                        "needs aT² ≥ 4 (aT² = {:.6}): the acceleration cannot cover s = 1 in time T",
                        a * t_f * t_f
                    )));
                }
                let v = 0.5 * (a * t_f - a.sqrt() * (a * t_f * t_f - 4.0).sqrt());
                (v, a, t_f)
            }
            _ => {
                return Err(infeasible(
                    "give exactly two of the velocity v, the acceleration a and the duration T".into(),
                ))
            }
        };
        Ok(TimeScaling::Trapezoidal { v, a, t_f })
    }

    /// The jerk-limited (S-curve) time scaling with |ṡ| ≤ v, |s̈| ≤ a, |s⃛| ≤ j, of least
    /// duration: jerk +j, 0, −j to reach the coasting velocity, coast, and the mirror image
    /// (MR §9.2.2.3). When v or a cannot be reached within s = 1 the phases shorten to what is
    /// reachable (a peak velocity below v, or a peak acceleration below a).
    ///
    /// # Errors
    /// [`Error::InvalidArgument`] unless v, a and j are positive.
    ///
    /// # Example
    /// ```
    /// use screwkit::trajectory::TimeScaling;
    /// let ts = TimeScaling::s_curve(1.0, 2.0, 10.0).unwrap();
    /// let (s, sd, _) = ts.eval(ts.duration());
    /// approx::assert_relative_eq!(s, 1.0, epsilon = 1e-12);
    /// approx::assert_relative_eq!(sd, 0.0, epsilon = 1e-12);
    /// ```
    pub fn s_curve(v: f64, a: f64, j: f64) -> Result<Self> {
        let (v_max, a_max, j) = (positive("v", v)?, positive("a", a)?, positive("j", j)?);
        // The acceleration phase (0 → v): with a reached, T_acc = v/a + a/j; else a = √(vj) and
        // T_acc = 2√(v/j). Acceleration and deceleration together cover v·T_acc.
        let peak_accel = |v: f64| if v * j < a_max * a_max { (v * j).sqrt() } else { a_max };
        let dist = |v: f64, a: f64| v * (v / a + a / j);
        let (mut v, mut a) = (v_max, peak_accel(v_max));
        if dist(v, a) > 1.0 {
            // v is not reached: the largest peak velocity with a reached is the root of
            // v²/a + v a/j = 1; if that peak is below a²/j, a is not reached either and
            // 2 v √(v/j) = 1.
            v = 0.5 * a_max * (-a_max / j + (a_max * a_max / (j * j) + 4.0 / a_max).sqrt());
            if v * j < a_max * a_max {
                v = (j / 4.0).cbrt();
            }
            a = peak_accel(v);
        }
        let t_j = a / j;
        let t_a = (v / a - t_j).max(0.0);
        let t_v = ((1.0 - dist(v, a)) / v).max(0.0);
        Ok(TimeScaling::SCurve {
            phases: [t_j, t_a, t_j, t_v, t_j, t_a, t_j],
            jerks: [j, 0.0, -j, 0.0, -j, 0.0, j],
        })
    }

    /// The duration T.
    #[must_use]
    pub fn duration(&self) -> f64 {
        match *self {
            TimeScaling::Cubic { t_f } | TimeScaling::Quintic { t_f } | TimeScaling::Trapezoidal { t_f, .. } => t_f,
            TimeScaling::SCurve { phases, .. } => phases.iter().sum(),
        }
    }

    /// (s, ṡ, s̈) at time t; (0, 0, 0) before 0 and (1, 0, 0) after T.
    #[must_use]
    pub fn eval(&self, t: f64) -> (f64, f64, f64) {
        let t_f = self.duration();
        if t <= 0.0 {
            return (0.0, 0.0, 0.0);
        }
        if t >= t_f {
            return (1.0, 0.0, 0.0);
        }
        match *self {
            TimeScaling::Cubic { t_f } => {
                let x = t / t_f;
                (
                    x * x * (3.0 - 2.0 * x),
                    6.0 * x * (1.0 - x) / t_f,
                    (6.0 - 12.0 * x) / (t_f * t_f),
                )
            }
            TimeScaling::Quintic { t_f } => {
                let x = t / t_f;
                let x2 = x * x;
                (
                    x2 * x * (10.0 + x * (-15.0 + 6.0 * x)),
                    30.0 * x2 * (1.0 - x) * (1.0 - x) / t_f,
                    60.0 * x * (1.0 - x) * (1.0 - 2.0 * x) / (t_f * t_f),
                )
            }
            TimeScaling::Trapezoidal { v, a, t_f } => {
                let t_a = v / a;
                if t <= t_a {
                    (0.5 * a * t * t, a * t, a)
                } else if t <= t_f - t_a {
                    (v * t - 0.5 * v * v / a, v, 0.0)
                } else {
                    let r = t_f - t;
                    (1.0 - 0.5 * a * r * r, a * r, -a)
                }
            }
            TimeScaling::SCurve { phases, jerks } => {
                let (mut s, mut sd, mut sdd, mut start) = (0.0, 0.0, 0.0, 0.0);
                for (d, j) in phases.iter().zip(jerks) {
                    let tau = (t - start).min(*d);
                    if t - start <= *d {
                        return (
                            s + sd * tau + sdd * tau * tau / 2.0 + j * tau * tau * tau / 6.0,
                            sd + sdd * tau + j * tau * tau / 2.0,
                            sdd + j * tau,
                        );
                    }
                    s += sd * d + sdd * d * d / 2.0 + j * d * d * d / 6.0;
                    sd += sdd * d + j * d * d / 2.0;
                    sdd += j * d;
                    start += d;
                }
                (1.0, 0.0, 0.0)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn check_derivatives(ts: &TimeScaling) {
        let t_f = ts.duration();
        let h = 1e-6;
        for k in 1..50 {
            let t = t_f * f64::from(k) / 50.0;
            let (s, sd, sdd) = ts.eval(t);
            assert!((-1e-12..=1.0 + 1e-12).contains(&s));
            let (sp, sdp, _) = ts.eval(t + h);
            let (sm, sdm, _) = ts.eval(t - h);
            assert_relative_eq!((sp - sm) / (2.0 * h), sd, epsilon = 1e-5);
            assert_relative_eq!((sdp - sdm) / (2.0 * h), sdd, epsilon = 1e-3 * (1.0 + sdd.abs()));
        }
        let (s, sd, _) = ts.eval(t_f * (1.0 - 1e-12));
        assert_relative_eq!(s, 1.0, epsilon = 1e-9);
        assert_relative_eq!(sd, 0.0, epsilon = 1e-6 * (1.0 + 1.0 / t_f));
    }

    #[test]
    fn every_scaling_goes_from_0_to_1_with_consistent_derivatives() {
        for ts in [
            TimeScaling::cubic(2.0).unwrap(),
            TimeScaling::quintic(0.7).unwrap(),
            TimeScaling::trapezoidal(Some(1.0), Some(2.0), None).unwrap(),
            TimeScaling::trapezoidal(Some(1.2), None, Some(1.5)).unwrap(),
            TimeScaling::trapezoidal(None, Some(5.0), Some(1.0)).unwrap(),
            TimeScaling::s_curve(1.0, 2.0, 10.0).unwrap(),
            TimeScaling::s_curve(10.0, 2.0, 10.0).unwrap(),
            TimeScaling::s_curve(10.0, 20.0, 1.0).unwrap(),
        ] {
            check_derivatives(&ts);
        }
    }

    #[test]
    fn trapezoidal_from_any_two_agree() {
        let a = TimeScaling::trapezoidal(Some(0.8), Some(1.5), None).unwrap();
        let TimeScaling::Trapezoidal { v, a: acc, t_f } = a else {
            panic!()
        };
        let b = TimeScaling::trapezoidal(Some(v), None, Some(t_f)).unwrap();
        let c = TimeScaling::trapezoidal(None, Some(acc), Some(t_f)).unwrap();
        for x in [b, c] {
            let TimeScaling::Trapezoidal { v: v2, a: a2, t_f: t2 } = x else {
                panic!()
            };
            assert_relative_eq!(v2, v, epsilon = 1e-12);
            assert_relative_eq!(a2, acc, epsilon = 1e-12);
            assert_relative_eq!(t2, t_f, epsilon = 1e-12);
        }
        assert!(TimeScaling::trapezoidal(Some(1.0), None, Some(0.5)).is_err());
        assert!(TimeScaling::trapezoidal(None, Some(1.0), Some(1.0)).is_err());
        assert!(TimeScaling::trapezoidal(Some(1.0), Some(1.0), Some(1.0)).is_err());
        assert!(TimeScaling::cubic(0.0).is_err());
    }

    #[test]
    fn s_curve_respects_its_limits() {
        for (v, a, j) in [
            (1.0, 2.0, 10.0),
            (10.0, 2.0, 10.0),
            (10.0, 20.0, 1.0),
            (0.5, 100.0, 100.0),
        ] {
            let ts = TimeScaling::s_curve(v, a, j).unwrap();
            for k in 0..=1000 {
                let (_, sd, sdd) = ts.eval(ts.duration() * f64::from(k) / 1000.0);
                assert!(sd <= v * (1.0 + 1e-12) && sdd.abs() <= a * (1.0 + 1e-12));
            }
        }
    }
}
