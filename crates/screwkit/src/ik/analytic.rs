//! Closed-form inverse kinematics (MR §6.1): the planar 2R and 3R arms by the law of cosines,
//! and every solution of the arms whose geometry allows it, from their screw axes.
//!
//! [`Robot::ik_all`] works on the screw axes themselves, by rotating points and directions about
//! joint axes (the subproblems of Paden and Kahan), so it serves any robot of a supported
//! geometry whatever its frames and zero positions:
//! - **planar 2R and 3R:** every joint revolute about parallel axes;
//! - **UR type** (UR3, UR5, UR10 and others): six revolute joints, axes 2, 3 and 4 parallel, and
//!   axes 5 and 6 meeting in a point. Up to 8 solutions: two shoulder (θ₁), two wrist (θ₅) and two
//!   elbow (θ₃) choices.
//!
//! Each solution is polished by a few Newton steps and checked by forward kinematics; only those
//! within the tolerance are returned.

use super::newton;
use super::solver::wrap_to_pi;
use super::Limits;
use crate::error::{Error, Result};
use crate::model::{JointKind, Robot};
use crate::rigid::{Se3, Twist};
use nalgebra::{Matrix3, Vector2, Vector3};
use std::f64::consts::PI;

/// Default tolerance on ‖ω_b‖ and ‖v_b‖ of the error twist when checking each solution by FK.
pub const ANALYTIC_TOLERANCE: f64 = 1e-9;
/// Tolerance of the geometry tests (parallel axes, axes that meet), in radians and metres.
pub const GEOMETRY_TOLERANCE: f64 = 1e-9;
/// Newton steps that polish each closed-form solution to rounding.
pub const POLISH_ITERATIONS: usize = 3;
/// Solutions whose errors (‖ω_b‖, ‖v_b‖) are already below this are not polished.
pub const POLISH_THRESHOLD: f64 = 1e-13;
/// The values of θ₆ tried at a wrist singularity, where θ₆ is free within a range.
const SINGULAR_WRIST_SAMPLES: [f64; 4] = [0.0, 0.5 * PI, PI, -0.5 * PI];
/// Two solutions closer than this (rad, per joint) are the same one.
pub const DUPLICATE_TOLERANCE: f64 = 1e-7;

/// Both elbow solutions (θ₁, θ₂) of a planar 2R arm with link lengths `l1`, `l2` reaching the
/// point (x, y), by the law of cosines (MR §6.1.1): cos θ₂ = (x² + y² − l₁² − l₂²) / (2 l₁ l₂),
/// θ₁ = atan2(y, x) − atan2(l₂ sin θ₂, l₁ + l₂ cos θ₂). Elbow down (θ₂ ≥ 0) first; one solution
/// at the edge of the workspace, none beyond it.
///
/// # Errors
/// [`Error::InvalidArgument`] for link lengths that are not positive and finite, or a
/// non-finite point.
///
/// # Example
/// ```
/// use screwkit::ik::analytic::planar_2r;
/// let sols = planar_2r(1.0, 1.0, 1.0, 1.0).unwrap();
/// assert_eq!(sols.len(), 2);
/// let [t1, t2] = sols[0];
/// assert!((t1.cos() + (t1 + t2).cos() - 1.0).abs() < 1e-12 && (t1.sin() + (t1 + t2).sin() - 1.0).abs() < 1e-12);
/// assert!(planar_2r(1.0, 1.0, 3.0, 0.0).unwrap().is_empty());
/// ```
pub fn planar_2r(l1: f64, l2: f64, x: f64, y: f64) -> Result<Vec<[f64; 2]>> {
    check_lengths(&[("l1", l1), ("l2", l2)])?;
    crate::error::ensure_finite("point", &[x, y])?;
    let c2 = (x * x + y * y - l1 * l1 - l2 * l2) / (2.0 * l1 * l2);
    if c2.abs() > 1.0 + GEOMETRY_TOLERANCE {
        return Ok(Vec::new());
    }
    let t2 = c2.clamp(-1.0, 1.0).acos();
    let one = |t2: f64| [wrap_to_pi(y.atan2(x) - (l2 * t2.sin()).atan2(l1 + l2 * t2.cos())), t2];
    if t2 < GEOMETRY_TOLERANCE {
        return Ok(vec![one(t2)]);
    }
    Ok(vec![one(t2), one(-t2)])
}

/// Both elbow solutions (θ₁, θ₂, θ₃) of a planar 3R arm with links `l1`, `l2`, `l3` reaching the
/// pose (x, y, φ), φ the angle of the last link: the wrist point (x − l₃ cos φ, y − l₃ sin φ) by
/// [`planar_2r`], then θ₃ = φ − θ₁ − θ₂ (MR §6.1).
///
/// # Errors
/// As [`planar_2r`].
///
/// # Example
/// ```
/// use screwkit::ik::analytic::planar_3r;
/// let sols = planar_3r(1.0, 1.0, 0.5, 1.5, 0.5, 0.3).unwrap();
/// assert_eq!(sols.len(), 2);
/// assert!(sols.iter().all(|s| ((s[0] + s[1] + s[2]) - 0.3).abs() < 1e-12));
/// ```
pub fn planar_3r(l1: f64, l2: f64, l3: f64, x: f64, y: f64, phi: f64) -> Result<Vec<[f64; 3]>> {
    check_lengths(&[("l3", l3)])?;
    crate::error::ensure_finite("pose", &[x, y, phi])?;
    Ok(planar_2r(l1, l2, x - l3 * phi.cos(), y - l3 * phi.sin())?
        .into_iter()
        .map(|[t1, t2]| [t1, t2, wrap_to_pi(phi - t1 - t2)])
        .collect())
}

fn check_lengths(lengths: &[(&'static str, f64)]) -> Result<()> {
    for &(what, l) in lengths {
        if !(l.is_finite() && l > 0.0) {
            return Err(Error::InvalidArgument {
                what,
                reason: format!("a link length must be positive and finite, got {l}"),
            });
        }
    }
    Ok(())
}

/// A revolute joint's axis: its unit direction and the point on it nearest the origin.
#[derive(Debug, Clone, Copy)]
struct Axis {
    w: Vector3<f64>,
    p: Vector3<f64>,
}

impl Axis {
    /// The axis of a zero-pitch screw with ‖ω‖ = 1 (v = −ω × p, so p = ω × v).
    fn of(s: &Twist) -> Option<Axis> {
        ((s.w.norm() - 1.0).abs() < GEOMETRY_TOLERANCE && s.w.dot(&s.v).abs() < GEOMETRY_TOLERANCE).then(|| Axis {
            w: s.w,
            p: s.w.cross(&s.v),
        })
    }

    fn parallel(&self, other: &Axis) -> bool {
        self.w.cross(&other.w).norm() < GEOMETRY_TOLERANCE
    }

    /// Where two non-parallel axes meet, if they do.
    fn meet(&self, other: &Axis) -> Option<Vector3<f64>> {
        let n = self.w.cross(&other.w);
        if n.norm() < GEOMETRY_TOLERANCE {
            return None;
        }
        let d = other.p - self.p;
        if d.dot(&n).abs() / n.norm() > GEOMETRY_TOLERANCE {
            return None; // skew lines
        }
        // p + s w on this axis closest to the other: s = ((d × w₂) · n) / ‖n‖².
        let s = d.cross(&other.w).dot(&n) / n.norm_squared();
        Some(self.p + self.w * s)
    }
}

/// Rodrigues' formula for a direction: R(ω, θ) x (MR eq. 3.51).
fn rotate(w: &Vector3<f64>, theta: f64, x: &Vector3<f64>) -> Vector3<f64> {
    let (s, c) = theta.sin_cos();
    let par = w * w.dot(x);
    par + (x - par) * c + w.cross(x) * s
}

/// The angles φ with a cos φ + b sin φ = c: none, one, or two. When a = b = c = 0 every φ
/// solves it (a singular configuration); φ = 0 stands for the family.
fn cos_sin(a: f64, b: f64, c: f64) -> Vec<f64> {
    let r = a.hypot(b);
    if r < GEOMETRY_TOLERANCE {
        return if c.abs() < GEOMETRY_TOLERANCE {
            vec![0.0]
        } else {
            Vec::new()
        };
    }
    let ratio = c / r;
    if ratio.abs() > 1.0 + 1e-9 {
        return Vec::new();
    }
    let (base, delta) = (b.atan2(a), ratio.clamp(-1.0, 1.0).acos());
    if delta < GEOMETRY_TOLERANCE {
        vec![base]
    } else {
        vec![base + delta, base - delta]
    }
}

/// The signed angle about ω that turns a into b (their parts normal to ω); `None` when either is
/// along ω.
fn signed_angle(w: &Vector3<f64>, a: &Vector3<f64>, b: &Vector3<f64>) -> Option<f64> {
    let (a, b) = (a - w * w.dot(a), b - w * w.dot(b));
    (a.norm() > GEOMETRY_TOLERANCE && b.norm() > GEOMETRY_TOLERANCE).then(|| w.dot(&a.cross(&b)).atan2(a.dot(&b)))
}

/// Two rotations about parallel axes a then b (both along ±ω) that carry the point p to x:
/// R_a(α) R_b(β) p = x, angles about ω. Up to two (α, β): the two ways the circle of p about b,
/// turned about a, meets the circle of x about a.
fn parallel_pair(w: &Vector3<f64>, a: &Axis, b: &Axis, p: &Vector3<f64>, x: &Vector3<f64>) -> Vec<(f64, f64)> {
    let e1 = if w.x.abs() < 0.9 { Vector3::x() } else { Vector3::y() };
    let e1 = (e1 - w * w.dot(&e1)).normalize();
    let e2 = w.cross(&e1);
    let flat = |v: &Vector3<f64>| Vector2::new(v.dot(&e1), v.dot(&e2));
    let (ca, cb, pp, xx) = (flat(&a.p), flat(&b.p), flat(p), flat(x));
    let rb = (pp - cb).norm();
    let d = (xx - ca).norm();
    let dist = (cb - ca).norm();
    if dist < GEOMETRY_TOLERANCE {
        return Vec::new();
    }
    let along = (d * d - rb * rb + dist * dist) / (2.0 * dist);
    let h2 = d * d - along * along;
    let scale = (d + rb + dist).powi(2);
    if h2 < -1e-12 * scale {
        return Vec::new();
    }
    let h = h2.max(0.0).sqrt();
    let u = (cb - ca) / dist;
    let n = Vector2::new(-u.y, u.x);
    let cross = |p: Vector2<f64>, q: Vector2<f64>| (p.x * q.y - p.y * q.x).atan2(p.dot(&q));
    let mut out = Vec::with_capacity(2);
    for sign in [1.0, -1.0] {
        let y = ca + u * along + n * (sign * h);
        let beta = if rb < GEOMETRY_TOLERANCE {
            0.0
        } else {
            cross(pp - cb, y - cb)
        };
        let alpha = if d < GEOMETRY_TOLERANCE {
            0.0
        } else {
            cross(y - ca, xx - ca)
        };
        out.push((alpha, beta));
        if h < GEOMETRY_TOLERANCE {
            break;
        }
    }
    out
}

/// The angle about ω of a rotation about ω.
fn angle_about(w: &Vector3<f64>, r: &Matrix3<f64>) -> f64 {
    let e = if w.x.abs() < 0.9 { Vector3::x() } else { Vector3::y() };
    signed_angle(w, &e, &(r * e)).unwrap_or(0.0)
}

/// The geometries [`Robot::ik_all`] solves.
#[derive(Debug, Clone)]
#[allow(clippy::large_enum_variant)] // built once per call
enum Geometry {
    /// n = 2 or 3 revolute joints about parallel axes; `sign[i]` is ±1 as axis i is along ±ω.
    Planar {
        axes: Vec<Axis>,
        w: Vector3<f64>,
        sign: Vec<f64>,
    },
    /// Six revolute joints, axes 2‖3‖4, axes 5 and 6 meeting at `p56` (at home).
    Ur {
        axes: [Axis; 6],
        sign: [f64; 3],
        p56: Vector3<f64>,
    },
}

fn unsupported(reason: impl Into<String>) -> Error {
    Error::Model {
        what: "ik_all".into(),
        reason: format!(
            "{}; the closed forms cover planar 2R/3R arms (parallel revolute axes) and UR-type arms \
             (6 revolute joints, axes 2, 3, 4 parallel, axes 5 and 6 meeting); use ik for others",
            reason.into()
        ),
    }
}

fn geometry(robot: &Robot) -> Result<Geometry> {
    let n = robot.dof();
    if robot.joint_kinds.contains(&JointKind::Prismatic) {
        return Err(unsupported("the robot has a prismatic joint"));
    }
    let axes: Vec<Axis> = robot
        .screws_space
        .iter()
        .map(Axis::of)
        .collect::<Option<_>>()
        .ok_or_else(|| unsupported("a joint's screw is not a unit revolute axis"))?;
    let sign_of = |a: &Axis, w: &Vector3<f64>| a.w.dot(w).signum();
    if (n == 2 || n == 3) && axes.iter().all(|a| a.parallel(&axes[0])) {
        let w = axes[0].w;
        let sign = axes.iter().map(|a| sign_of(a, &w)).collect();
        return Ok(Geometry::Planar { axes, w, sign });
    }
    if n != 6 {
        return Err(unsupported(format!("no closed form for {n} joints of this geometry")));
    }
    if !(axes[1].parallel(&axes[2]) && axes[1].parallel(&axes[3])) {
        return Err(unsupported("axes 2, 3 and 4 are not parallel"));
    }
    if axes[0].parallel(&axes[1]) || axes[4].parallel(&axes[1]) {
        return Err(unsupported("axis 1 or axis 5 is parallel to axes 2-4"));
    }
    let p56 = axes[4]
        .meet(&axes[5])
        .ok_or_else(|| unsupported("axes 5 and 6 do not meet"))?;
    let w = axes[1].w;
    let axes: [Axis; 6] = [axes[0], axes[1], axes[2], axes[3], axes[4], axes[5]];
    Ok(Geometry::Ur {
        sign: [1.0, sign_of(&axes[2], &w), sign_of(&axes[3], &w)],
        axes,
        p56,
    })
}

/// The candidate solutions of a UR-type arm for g = T_sd M⁻¹ = e^{[S₁]θ₁} ⋯ e^{[S₆]θ₆}.
fn ur_candidates(robot: &Robot, axes: &[Axis; 6], sign: [f64; 3], p56: &Vector3<f64>, g: &Se3) -> Vec<Vec<f64>> {
    let s = &robot.screws_space;
    let w = axes[1].w;
    let mut out = Vec::with_capacity(8);
    // θ₁: e^{[S₅]θ₅} e^{[S₆]θ₆} fix p56, and rotations about axes 2-4 keep ω·x, so
    // ω · (e^{−[S₁]θ₁} g p56) = ω · p56: a cos φ + b sin φ = c in φ = −θ₁.
    let x = g.transform_point(p56);
    let rel = x - axes[0].p;
    let par = axes[0].w * axes[0].w.dot(&rel);
    let perp = rel - par;
    let c1 = w.dot(p56) - w.dot(&(axes[0].p + par));
    for phi in cos_sin(w.dot(&perp), w.dot(&axes[0].w.cross(&perp)), c1) {
        let t1 = -phi;
        let g1 = Se3::exp_screw(&s[0], -t1) * *g; // e^{[S₂]θ₂} ⋯ e^{[S₆]θ₆}
        let r1 = g1.rotation().matrix();
        // θ₅: R₂R₃R₄ keep ω, so ω · R₅(θ₅) ω₆ = ω · (R_{g1} ω₆).
        let (w5, w6) = (axes[4].w, axes[5].w);
        let w6_par = w5 * w5.dot(&w6);
        let c5 = w.dot(&(r1 * w6)) - w.dot(&w6_par);
        for t5 in cos_sin(w.dot(&(w6 - w6_par)), w.dot(&w5.cross(&w6)), c5) {
            // θ₆: R₆(θ₆) (R_{g1}ᵀ ω) = R₅(θ₅)ᵀ ω. At the wrist singularity (axis 6 parallel to
            // axes 2-4) θ₆ is free within a range; a few values stand for the family.
            let u = r1.transpose() * w;
            let t6s = match signed_angle(&w6, &u, &rotate(&w5, -t5, &w)) {
                Some(t6) => vec![t6],
                None => SINGULAR_WRIST_SAMPLES.to_vec(),
            };
            for t6 in t6s {
                // e^{[S₂]θ₂} e^{[S₃]θ₃} e^{[S₄]θ₄} = g1 e^{−[S₆]θ₆} e^{−[S₅]θ₅}: a planar 3R problem.
                let h = g1 * Se3::exp_screw(&s[5], -t6) * Se3::exp_screw(&s[4], -t5);
                let total = angle_about(&w, h.rotation().matrix());
                let p4 = axes[3].p;
                for (a2, a3) in parallel_pair(&w, &axes[1], &axes[2], &p4, &h.transform_point(&p4)) {
                    let a4 = total - a2 - a3;
                    out.push(vec![t1, sign[0] * a2, sign[1] * a3, sign[2] * a4, t5, t6]);
                }
            }
        }
    }
    out
}

fn planar_candidates(robot: &Robot, axes: &[Axis], w: &Vector3<f64>, sign: &[f64], t_sd: &Se3) -> Vec<Vec<f64>> {
    let g = *t_sd * robot.home.inverse();
    if axes.len() == 3 {
        let total = angle_about(w, g.rotation().matrix());
        let p3 = axes[2].p;
        parallel_pair(w, &axes[0], &axes[1], &p3, &g.transform_point(&p3))
            .into_iter()
            .map(|(a1, a2)| vec![sign[0] * a1, sign[1] * a2, sign[2] * (total - a1 - a2)])
            .collect()
    } else {
        let (p, x) = (robot.home.translation(), t_sd.translation());
        parallel_pair(w, &axes[0], &axes[1], p, x)
            .into_iter()
            .map(|(a1, a2)| vec![sign[0] * a1, sign[1] * a2])
            .collect()
    }
}

/// ‖ω_b‖, ‖v_b‖ of log(T_sb(θ)⁻¹ T_sd).
fn errors(robot: &Robot, q: &[f64], t_sd: &Se3) -> (f64, f64) {
    let e = (crate::fk::fk_space(&robot.home, &robot.screws_space, q).inverse() * *t_sd).log();
    (e.w.norm(), e.v.norm())
}

/// The value of joint i among θ + 2πk inside the limits, nearest 0; `None` if there is none.
fn into_limits(limits: &Limits, i: usize, x: f64, respect: bool) -> Option<f64> {
    let x = wrap_to_pi(x);
    if !respect {
        return Some(x);
    }
    [0.0, 2.0 * PI, -2.0 * PI, 4.0 * PI, -4.0 * PI]
        .iter()
        .map(|k| x + k)
        .find(|&y| (limits.normalize_one(i, y, true) - y).abs() < f64::EPSILON)
}

/// # Inverse kinematics (Chapter 6)
impl Robot {
    /// Every closed-form solution θ of T_sb(θ) = T_sd (MR §6.1), for the geometries the module
    /// [`analytic`](self) lists: up to 2 for a planar 2R or 3R arm, up to 8 for a UR-type arm.
    ///
    /// Each solution with errors above [`POLISH_THRESHOLD`] is polished by up to
    /// [`POLISH_ITERATIONS`] Newton steps, and kept only if
    /// ‖ω_b‖ and ‖v_b‖ of its error twist are within `tol` (default [`ANALYTIC_TOLERANCE`]).
    /// Angles are in (−π, π], or moved by whole turns into the joint limits when
    /// `respect_limits`; solutions that no turn brings inside are dropped then. At a singular
    /// configuration, where a family of solutions exists, one or a few members stand for it. An
    /// unreachable target gives no solutions.
    ///
    /// # Errors
    /// [`Error::Model`] for a robot of another geometry; [`Error::InvalidArgument`] for a `tol`
    /// that is not positive; [`Error::NonFinite`] for a target with NaN or infinite entries.
    ///
    /// # Example
    /// ```
    /// let ur5 = screwkit::model::load("ur5").unwrap();
    /// let q = [0.3, -1.2, 1.5, -0.5, 1.1, 0.2];
    /// let sols = ur5.ik_all(&ur5.fk(&q).unwrap(), true, 1e-9).unwrap();
    /// assert_eq!(sols.len(), 8);
    /// assert!(sols.iter().any(|s| s.iter().zip(q).all(|(a, b)| (a - b).abs() < 1e-9)));
    /// ```
    pub fn ik_all(&self, t_sd: &Se3, respect_limits: bool, tol: f64) -> Result<Vec<Vec<f64>>> {
        if !(tol.is_finite() && tol > 0.0) {
            return Err(Error::InvalidArgument {
                what: "tol",
                reason: format!("a tolerance must be positive and finite, got {tol}"),
            });
        }
        super::check_target(t_sd)?;
        let candidates = match geometry(self)? {
            Geometry::Planar { axes, w, sign } => planar_candidates(self, &axes, &w, &sign, t_sd),
            Geometry::Ur { axes, sign, p56 } => ur_candidates(self, &axes, sign, &p56, &(*t_sd * self.home.inverse())),
        };
        let limits = Limits::of(self);
        let mut out: Vec<Vec<f64>> = Vec::with_capacity(candidates.len());
        for mut q in candidates {
            let (mut ew, mut ev) = errors(self, &q, t_sd);
            if ew.max(ev) > POLISH_THRESHOLD {
                let b = &self.screws_body;
                let polished = newton::ik_body(
                    &self.home,
                    b,
                    t_sd,
                    &q,
                    POLISH_THRESHOLD,
                    POLISH_THRESHOLD,
                    POLISH_ITERATIONS,
                );
                if polished.error_omega.max(polished.error_v) < ew.max(ev) {
                    (q, ew, ev) = (polished.q, polished.error_omega, polished.error_v);
                }
            }
            // Written so that NaN errors (a candidate of NaN, from a target of 1e300) fail it.
            if !(ew <= tol && ev <= tol) {
                continue;
            }
            let Some(q) = (0..q.len())
                .map(|i| into_limits(&limits, i, q[i], respect_limits))
                .collect::<Option<Vec<f64>>>()
            else {
                continue;
            };
            let same = |other: &Vec<f64>| {
                other
                    .iter()
                    .zip(&q)
                    .all(|(a, b)| wrap_to_pi(a - b).abs() < DUPLICATE_TOLERANCE)
            };
            if !out.iter().any(same) {
                out.push(q);
            }
        }
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cos_sin_solves_its_equation() {
        for (a, b, c) in [(1.0, 0.0, 0.5), (0.3, -0.7, 0.2), (2.0, 1.0, -2.2)] {
            for phi in cos_sin(a, b, c) {
                assert!((a * phi.cos() + b * phi.sin() - c).abs() < 1e-12);
            }
        }
        assert!(cos_sin(1.0, 0.0, 1.5).is_empty());
        assert_eq!(cos_sin(0.0, 0.0, 0.0), vec![0.0]);
    }

    #[test]
    fn parallel_pair_reaches_the_point() {
        let w = Vector3::z();
        let a = Axis { w, p: Vector3::zeros() };
        let b = Axis {
            w,
            p: Vector3::new(1.0, 0.0, 0.0),
        };
        let p = Vector3::new(2.0, 0.0, 0.3);
        let x = Vector3::new(0.5, 1.2, 0.3);
        let sols = parallel_pair(&w, &a, &b, &p, &x);
        assert_eq!(sols.len(), 2);
        for (alpha, beta) in sols {
            let y = b.p + rotate(&w, beta, &(p - b.p));
            let z = a.p + rotate(&w, alpha, &(y - a.p));
            assert!((z - x).norm() < 1e-12, "{z} vs {x}");
        }
    }
}
