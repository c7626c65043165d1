//! The immutable robot description and its scratch workspace (MR §4.1, §8.3).

use super::warning::{Doubt, LoadedBecause, ModelWarning};
use super::JointKind;
use crate::error::{ensure_finite, Error, Result};
use crate::rigid::inertia::{assess, Verdict};
pub use crate::rigid::Frame;
use crate::rigid::{InertiaDefect, Se3, SpatialInertia, Twist, INERTIA_ROUNDING_TOLERANCE, INERTIA_TOLERANCE};
use nalgebra::{Matrix3, Matrix6};
use std::cmp::Ordering;

/// Tolerance on ‖ω‖ = 1 (revolute) or ‖v‖ = 1 with ω = 0 (prismatic) for a joint's screw axis,
/// and on the product of the link frames reproducing M.
pub const MODEL_TOLERANCE: f64 = 1e-6;

/// An open chain of n one-degree-of-freedom joints, described as in the book (MR §4.1.1, §8.3):
/// the home pose M of the end-effector, the joint screw axes S_i (space) and B_i (body), and, for
/// link poses and dynamics, the link frames M_{i-1,i} and the spatial inertias G_i.
///
/// Immutable once built; algorithms take `&Robot` and a per-thread [`Workspace`](crate::model::Workspace), so one robot
/// serves many threads.
#[derive(Debug, Clone, PartialEq)]
pub struct Robot {
    pub(crate) name: String,
    pub(crate) joint_names: Vec<String>,
    pub(crate) joint_kinds: Vec<JointKind>,
    pub(crate) lower: Vec<f64>,
    pub(crate) upper: Vec<f64>,
    pub(crate) velocity_limits: Vec<f64>,
    pub(crate) effort_limits: Vec<f64>,
    pub(crate) home: Se3,
    pub(crate) screws_space: Vec<Twist>,
    pub(crate) screws_body: Vec<Twist>,
    pub(crate) link_frames: Option<Vec<Se3>>,
    pub(crate) link_names: Vec<String>,
    pub(crate) inertias: Option<Vec<Matrix6<f64>>>,
    /// What the dynamics algorithms need, present when the robot has link frames and inertias.
    pub(crate) dynamics: Option<DynamicsModel>,
    /// The chain in joint-aligned frames for the kinematics kernels (`None` without joints).
    pub(crate) kinematic_chain: Option<crate::kernels::kinematics::KinematicChain>,
    /// What was accepted with a warning, in the order found.
    pub(crate) warnings: Vec<ModelWarning>,
}

/// The book's Newton-Euler quantities (MR §8.3.2), precomputed once: the screw axes A_i of the
/// joints in their link frames {i}, and the inverses of the link frames.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct DynamicsModel {
    /// A_i = [Ad_{M_i⁻¹}] S_i with M_i = M_{0,1}⋯M_{i−1,i} (MR §8.3.2).
    pub(crate) a: Vec<Twist>,
    /// M_{i−1,i}⁻¹ for i = 1, …, n + 1.
    pub(crate) m_inv: Vec<Se3>,
    /// G_i.
    pub(crate) g: Vec<Matrix6<f64>>,
    /// The chain compiled for the dynamics kernels (in joint-aligned frames), when every G_i has
    /// the rigid-body form: they do unless built from arbitrary 6×6 matrices, which then take the
    /// book-form recursions of `crate::dynamics`.
    pub(crate) kernel: Option<crate::kernels::dynamics::DynamicsChain>,
}

impl DynamicsModel {
    /// The Newton-Euler quantities of a chain with link frames and inertias.
    fn of(frames: &[Se3], g: &[Matrix6<f64>], screws_space: &[Twist]) -> Self {
        let mut m_i = Se3::identity();
        let a: Vec<Twist> = frames
            .iter()
            .zip(screws_space)
            .map(|(f, s)| {
                m_i = m_i * *f;
                m_i.inverse().transform_twist(s)
            })
            .collect();
        let m_inv: Vec<Se3> = frames.iter().map(Se3::inverse).collect();
        let kernel = crate::kernels::dynamics::DynamicsChain::compile(&a, &m_inv, g);
        DynamicsModel {
            a,
            m_inv,
            g: g.to_vec(),
            kernel,
        }
    }
}

/// Everything [`Robot::new`] needs; `None` fields take the defaults documented on each.
#[derive(Debug, Clone, PartialEq)]
pub struct RobotDescription {
    /// A name for printing.
    pub name: String,
    /// The home pose M of the end-effector in {s}.
    pub home: Se3,
    /// The n joint screw axes, in the frame `frame` says.
    pub screws: Vec<Twist>,
    /// Whether `screws` are space (S_i) or body (B_i) axes.
    pub frame: Frame,
    /// The n + 1 link frames M_{0,1}, M_{1,2}, …, M_{n,n+1} (frame {n+1} is the end-effector);
    /// their product must be M. Needed by link poses and dynamics.
    pub link_frames: Option<Vec<Se3>>,
    /// The n spatial inertias G_i, each in its link frame {i}. Needed by dynamics. Each must be of
    /// the rigid-body form (see [`SpatialInertia`] and `allow_general_inertias`).
    pub inertias: Option<Vec<Matrix6<f64>>>,
    /// Joint kinds; default: read from each screw (ω ≠ 0: revolute, else prismatic).
    pub joint_kinds: Option<Vec<JointKind>>,
    /// Lower joint limits; default −∞.
    pub lower: Option<Vec<f64>>,
    /// Upper joint limits; default +∞.
    pub upper: Option<Vec<f64>>,
    /// The largest joint speeds |θ̇_i| (rad/s or m/s, URDF `<limit velocity>`), each ≥ 0; default +∞.
    pub velocity_limits: Option<Vec<f64>>,
    /// The largest joint efforts |τ_i| (N·m or N, URDF `<limit effort>`), each ≥ 0; default +∞.
    pub effort_limits: Option<Vec<f64>>,
    /// Joint names; default `joint1`, `joint2`, ….
    pub joint_names: Option<Vec<String>>,
    /// Link names for the frames {1}, …, {n+1}; default `link1`, …, `link{n}`, `end_effector`.
    pub link_names: Option<Vec<String>>,
    /// Accept screw axes that are not normalised (the book library's examples have one, with
    /// ‖ω‖ = √2): a revolute axis then only needs ‖ω‖ > [`MODEL_TOLERANCE`], a prismatic one ω = 0
    /// and v ≠ 0.
    pub allow_unnormalized: bool,
    /// Accept spatial inertias that are not of the rigid-body form (the book library's `Glist`
    /// takes any 6×6 matrix): such a G_i then only needs to be symmetric and positive
    /// semi-definite (to [`INERTIA_TOLERANCE`]), and the dynamics take the book-form recursions
    /// instead of the compiled kernels (several times slower). Default `false`: refused.
    pub allow_general_inertias: bool,
}

fn model_err(what: impl Into<String>, reason: impl Into<String>) -> Error {
    Error::Model {
        what: what.into(),
        reason: reason.into(),
    }
}

fn check_len<T>(what: &str, v: &[T], n: usize) -> Result<()> {
    if v.len() == n {
        Ok(())
    } else {
        Err(model_err(
            what,
            format!("expected {n} entries (one per joint or frame), got {}", v.len()),
        ))
    }
}

/// # Construction
impl Robot {
    /// Builds and validates a robot from the book's description.
    ///
    /// Each G_i is stored as given, and judged under the policy documented on
    /// [`SpatialInertia`]: what is loaded with a warning is listed by [`Robot::warnings`].
    ///
    /// # Errors
    /// [`Error::Model`] when lengths disagree, a screw axis is not normalised for its joint kind
    /// (to [`MODEL_TOLERANCE`]), a limit pair has lower > upper or is NaN, the link frames do not
    /// compose to M, or for an inertia G_i that is:
    /// - not of the rigid-body form [[I_c + m\[c\]ᵀ\[c\], m\[c\]], [m\[c\]ᵀ, m·1]] with m ≥ 0 (to
    ///   [`INERTIA_TOLERANCE`], [`SpatialInertia::from_matrix`]), unless
    ///   [`RobotDescription::allow_general_inertias`] is set: then only a G_i that is not symmetric
    ///   or not positive semi-definite is refused;
    /// - of that form but with I_c clearly not positive semi-definite: its smallest principal
    ///   moment λ1 < −[`INERTIA_TOLERANCE`]·s, s the largest entry of G_i's upper-left block (every
    ///   G_i moves with its joint, so a bad one makes the dynamics wrong).
    ///
    /// Not refused, but listed in [`Robot::warnings`]: λ1 negative beyond rounding
    /// ([`INERTIA_ROUNDING_TOLERANCE`]) but within [`INERTIA_TOLERANCE`]·s, and principal moments
    /// that fail the triangle inequality λ1 + λ2 ≥ λ3 by more than [`INERTIA_TOLERANCE`]·s.
    ///
    /// [`Error::NonFinite`] for NaN or infinite entries of the screws, inertias, home pose or link
    /// frames; [`Error::Model`] for screws that overflow when expressed in the other frame, or a
    /// model whose forward kinematics at q = 0 do not reproduce M (overflow or cancellation).
    ///
    /// # Example
    /// ```
    /// use screwkit::model::{Frame, Robot, RobotDescription};
    /// use screwkit::rigid::{Se3, So3, Twist};
    /// use nalgebra::Vector3;
    /// // A planar 2R arm with unit links along x (MR Example 4.1 in two joints).
    /// let home = Se3::from_parts(So3::identity(), Vector3::new(2.0, 0.0, 0.0));
    /// let z = Vector3::z();
    /// let robot = Robot::new(RobotDescription {
    ///     screws: vec![Twist::new(z, Vector3::zeros()), Twist::new(z, Vector3::new(0.0, -1.0, 0.0))],
    ///     ..RobotDescription::new("2R", home, Frame::Space)
    /// }).unwrap();
    /// assert_eq!(robot.dof(), 2);
    /// ```
    pub fn new(d: RobotDescription) -> Result<Robot> {
        let n = d.screws.len();
        if n == 0 {
            return Err(model_err("screws", "a robot needs at least one joint"));
        }
        for s in &d.screws {
            ensure_finite("screws", s.to_vector().as_slice())?;
        }
        // An `Se3` built without validation (`Se3::exp` of NaN, `from_matrix_unchecked`) can hold
        // NaN; the product check of the link frames would not see it (NaN > tol is false).
        ensure_finite("home", d.home.to_matrix().as_slice())?;
        for f in d.link_frames.iter().flatten() {
            ensure_finite("link_frames", f.to_matrix().as_slice())?;
        }
        let m_inv = d.home.inverse();
        let (screws_space, screws_body): (Vec<Twist>, Vec<Twist>) = match d.frame {
            Frame::Space => d.screws.iter().map(|s| (*s, m_inv.transform_twist(s))).unzip(),
            Frame::Body => d.screws.iter().map(|b| (d.home.transform_twist(b), *b)).unzip(),
        };
        check_screws_overflow(&screws_space, &screws_body)?;
        let joint_kinds = match d.joint_kinds {
            Some(k) => {
                check_len("joint_types", &k, n)?;
                k
            }
            None => screws_space
                .iter()
                .map(|s| {
                    if s.w.norm() > 0.5 {
                        JointKind::Revolute
                    } else {
                        JointKind::Prismatic
                    }
                })
                .collect(),
        };
        for (i, (s, kind)) in screws_space.iter().zip(&joint_kinds).enumerate() {
            check_screw(i, s, *kind, d.allow_unnormalized)?;
        }
        let lower = d.lower.unwrap_or_else(|| vec![f64::NEG_INFINITY; n]);
        let upper = d.upper.unwrap_or_else(|| vec![f64::INFINITY; n]);
        check_len("lower", &lower, n)?;
        check_len("upper", &upper, n)?;
        check_limits(&lower, &upper)?;
        let velocity_limits = magnitude_limits("velocity_limits", d.velocity_limits, n)?;
        let effort_limits = magnitude_limits("effort_limits", d.effort_limits, n)?;
        let joint_names = d
            .joint_names
            .unwrap_or_else(|| (1..=n).map(|i| format!("joint{i}")).collect());
        check_len("names", &joint_names, n)?;
        let link_names = d.link_names.unwrap_or_else(|| {
            (1..=n)
                .map(|i| format!("link{i}"))
                .chain(std::iter::once("end_effector".to_string()))
                .collect()
        });
        check_len("link_names", &link_names, n + 1)?;
        if let Some(frames) = &d.link_frames {
            check_len("link_frames", frames, n + 1)?;
            check_link_frames(frames, &d.home)?;
        }
        let mut warnings = Vec::new();
        if let Some(g) = &d.inertias {
            check_len("inertias", g, n)?;
            for (i, gi) in g.iter().enumerate() {
                check_inertia(i, gi, &link_names[i], d.allow_general_inertias, &mut warnings)?;
            }
        }
        let dynamics = match (&d.link_frames, &d.inertias) {
            (Some(frames), Some(g)) => Some(DynamicsModel::of(frames, g, &screws_space)),
            _ => None,
        };
        let robot = Robot {
            dynamics,
            kinematic_chain: crate::kernels::kinematics::KinematicChain::of_links(
                &screws_space,
                &d.home,
                d.link_frames.as_deref(),
            ),
            name: d.name,
            joint_names,
            joint_kinds,
            lower,
            upper,
            velocity_limits,
            effort_limits,
            home: d.home,
            screws_space,
            screws_body,
            link_frames: d.link_frames,
            link_names,
            inertias: d.inertias,
            warnings,
        };
        check_home_reachable(&robot)?;
        Ok(robot)
    }
}

/// Lengths near the largest float (1e308) can be finite in M and in every screw and still
/// overflow, or cancel catastrophically, in the compiled chain: the forward kinematics at q = 0
/// must give M, finitely and to [`MODEL_TOLERANCE`] (relative to the size of M).
fn check_home_reachable(robot: &Robot) -> Result<()> {
    let home = robot.fk(&vec![0.0; robot.dof()])?.to_matrix();
    let m = robot.home.to_matrix();
    let err = (home - m).amax();
    if home.iter().all(|x| x.is_finite()) && err <= MODEL_TOLERANCE * (1.0 + m.amax()) {
        Ok(())
    } else {
        Err(model_err(
            "home",
            format!(
                "the forward kinematics at q = 0 do not reproduce M (largest difference {err:.3e}): the screw axes \
                 or lengths are too large for floating point (near 1e308)"
            ),
        ))
    }
}

fn check_screw(i: usize, s: &Twist, kind: JointKind, allow_unnormalized: bool) -> Result<()> {
    let (wn, vn) = (s.w.norm(), s.v.norm());
    let ok = match (kind, allow_unnormalized) {
        (JointKind::Revolute | JointKind::Continuous, false) => (wn - 1.0).abs() <= MODEL_TOLERANCE,
        (JointKind::Prismatic, false) => wn <= MODEL_TOLERANCE && (vn - 1.0).abs() <= MODEL_TOLERANCE,
        // ‖ω‖ of 1e-16 is no axis: the compiled chain divides by it, and fk(0) missed M by 5e-7.
        (JointKind::Revolute | JointKind::Continuous, true) => wn > MODEL_TOLERANCE,
        (JointKind::Prismatic, true) => wn == 0.0 && vn > 0.0,
    };
    if ok {
        return Ok(());
    }
    Err(model_err(
        format!("screw axis {}", i + 1),
        format!(
            "not a normalised {} screw axis (‖ω‖ = {wn:.9}, ‖v‖ = {vn:.9}; a revolute axis has \
             ‖ω‖ = 1, a prismatic one ω = 0 and ‖v‖ = 1)",
            kind.name()
        ),
    ))
}

/// Limits on |θ̇_i| or |τ_i|: n entries, each ≥ 0 (+∞ for none, the default).
fn magnitude_limits(what: &str, v: Option<Vec<f64>>, n: usize) -> Result<Vec<f64>> {
    let v = v.unwrap_or_else(|| vec![f64::INFINITY; n]);
    check_len(what, &v, n)?;
    match v.iter().find(|x| x.is_nan() || **x < 0.0) {
        Some(x) => Err(model_err(
            what,
            format!("each limit must be ≥ 0 (+∞ for none), got {x}"),
        )),
        None => Ok(v),
    }
}

fn check_limits(lower: &[f64], upper: &[f64]) -> Result<()> {
    for (i, (&lo, &hi)) in lower.iter().zip(upper).enumerate() {
        let ordered = matches!(lo.partial_cmp(&hi), Some(Ordering::Less | Ordering::Equal));
        if !ordered || lo == f64::INFINITY || hi == f64::NEG_INFINITY {
            return Err(model_err(
                format!("limits of joint {}", i + 1),
                format!("need lower ≤ upper, got [{lo}, {hi}]"),
            ));
        }
    }
    Ok(())
}

/// Finite screws and a finite M can still overflow into the other frame (entries near 1e300:
/// [Ad_M⁻¹] S has products of them).
fn check_screws_overflow(space: &[Twist], body: &[Twist]) -> Result<()> {
    for (i, (s, b)) in space.iter().zip(body).enumerate() {
        if !s.to_vector().iter().chain(b.to_vector().iter()).all(|x| x.is_finite()) {
            return Err(model_err(
                "screws",
                format!(
                    "screw axis {} overflows when expressed in the other frame (space or body): the home pose or \
                     the axis is too large",
                    i + 1
                ),
            ));
        }
    }
    Ok(())
}

fn check_link_frames(frames: &[Se3], home: &Se3) -> Result<()> {
    let product = frames.iter().fold(Se3::identity(), |acc, f| acc * *f);
    let err = (product.to_matrix() - home.to_matrix()).amax();
    if err > MODEL_TOLERANCE * (1.0 + home.translation().amax()) {
        return Err(model_err(
            "link_frames",
            format!("their product M_01·M_12·…·M_n,n+1 must be M (largest difference {err:.3e})"),
        ));
    }
    Ok(())
}

/// G_i under the [policy](SpatialInertia#policy): refused, or accepted with warnings added to
/// `warnings`.
fn check_inertia(
    i: usize,
    g: &Matrix6<f64>,
    link: &str,
    allow_general: bool,
    warnings: &mut Vec<ModelWarning>,
) -> Result<()> {
    let what = || format!("inertia G_{}", i + 1);
    ensure_finite("inertias", g.as_slice())?;
    let body = match SpatialInertia::from_matrix(g) {
        Ok(body) => body,
        Err(_) if allow_general => return check_general_inertia(&what(), g),
        Err(e) => {
            let reason = match e {
                Error::InvalidArgument { reason, .. } => reason,
                other => other.to_string(),
            };
            return Err(model_err(
                what(),
                format!(
                    "not the spatial inertia of a rigid body ({reason}); set \
                     allow_general_inertias to accept any symmetric positive semi-definite 6×6"
                ),
            ));
        }
    };
    let a: Matrix3<f64> = g.fixed_view::<3, 3>(0, 0).into();
    match assess(&body.i_c, a.amax()) {
        Verdict::Valid => Ok(()),
        Verdict::Suspicious(defects) => {
            warnings.extend(defects.into_iter().map(|defect| ModelWarning {
                link: link.to_owned(),
                what: what(),
                loaded_because: match defect {
                    InertiaDefect::TriangleInequality { .. } => LoadedBecause::NotEnforced,
                    _ => LoadedBecause::WithinRounding,
                },
                defect: Doubt::Inertia(defect),
            }));
            Ok(())
        }
        Verdict::Invalid(defect) => Err(model_err(
            what(),
            format!(
                "the rotational inertia about the centre of mass of link {link:?} is {defect}, \
                 beyond the tolerance {INERTIA_TOLERANCE:e}·s"
            ),
        )),
    }
}

/// A G_i not of the rigid-body form, accepted with `allow_general_inertias`: symmetric and
/// positive semi-definite, both to [`INERTIA_TOLERANCE`] relative to its largest entry s (and
/// [`INERTIA_ROUNDING_TOLERANCE`] absolute).
fn check_general_inertia(what: &str, g: &Matrix6<f64>) -> Result<()> {
    let scale = g.amax();
    let allowed = INERTIA_TOLERANCE * scale + INERTIA_ROUNDING_TOLERANCE;
    if (g - g.transpose()).amax() > allowed {
        return Err(model_err(what, "a spatial inertia must be symmetric"));
    }
    // G + δ·1 has a Cholesky factor exactly when every eigenvalue of G exceeds −δ: a cheap test
    // (a 6×6 eigendecomposition costs ten times as much), with the eigenvalues computed only to
    // say by how much a refused G fails.
    let sym = (g + g.transpose()) * 0.5;
    if (sym + Matrix6::identity() * allowed).cholesky().is_some() {
        return Ok(());
    }
    let min = sym.symmetric_eigenvalues().min();
    Err(model_err(
        what,
        format!("not positive semi-definite (smallest eigenvalue {min:.3e})"),
    ))
}

impl RobotDescription {
    /// A description with the given name, home pose and screw frame, no joints yet and every
    /// optional field `None`.
    #[must_use]
    pub fn new(name: &str, home: Se3, frame: Frame) -> Self {
        RobotDescription {
            name: name.to_string(),
            home,
            screws: Vec::new(),
            frame,
            link_frames: None,
            inertias: None,
            joint_kinds: None,
            lower: None,
            upper: None,
            velocity_limits: None,
            effort_limits: None,
            joint_names: None,
            link_names: None,
            allow_unnormalized: false,
            allow_general_inertias: false,
        }
    }
}

/// # Description
impl Robot {
    /// The number of joints n.
    #[must_use]
    pub fn dof(&self) -> usize {
        self.screws_space.len()
    }

    /// The robot's name.
    #[must_use]
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The home pose M of the end-effector.
    #[must_use]
    pub fn home(&self) -> &Se3 {
        &self.home
    }

    /// The space screw axes S_1, …, S_n.
    #[must_use]
    pub fn screws_space(&self) -> &[Twist] {
        &self.screws_space
    }

    /// The body screw axes B_i = [Ad_M⁻¹] S_i.
    #[must_use]
    pub fn screws_body(&self) -> &[Twist] {
        &self.screws_body
    }

    /// The link frames M_{i-1,i}, i = 1, …, n + 1, if the robot has them.
    #[must_use]
    pub fn link_frames(&self) -> Option<&[Se3]> {
        self.link_frames.as_deref()
    }

    /// The spatial inertias G_i, if the robot has them.
    #[must_use]
    pub fn inertias(&self) -> Option<&[Matrix6<f64>]> {
        self.inertias.as_deref()
    }

    /// What [`Robot::new`] (and for a URDF, the importer) accepted with a warning, in the order
    /// found; empty for a model without doubt. See the policy on [`SpatialInertia`].
    #[must_use]
    pub fn warnings(&self) -> &[ModelWarning] {
        &self.warnings
    }

    /// The joint kinds.
    #[must_use]
    pub fn joint_kinds(&self) -> &[JointKind] {
        &self.joint_kinds
    }

    /// The joint names.
    #[must_use]
    pub fn joint_names(&self) -> &[String] {
        &self.joint_names
    }

    /// The names of the link frames {1}, …, {n+1}.
    #[must_use]
    pub fn link_names(&self) -> &[String] {
        &self.link_names
    }

    /// Lower joint limits (−∞ where there is none).
    #[must_use]
    pub fn lower(&self) -> &[f64] {
        &self.lower
    }

    /// Upper joint limits (+∞ where there is none).
    #[must_use]
    pub fn upper(&self) -> &[f64] {
        &self.upper
    }

    /// The largest joint speeds |θ̇_i| (+∞ where there is none).
    #[must_use]
    pub fn velocity_limits(&self) -> &[f64] {
        &self.velocity_limits
    }

    /// The largest joint efforts |τ_i| (+∞ where there is none).
    #[must_use]
    pub fn effort_limits(&self) -> &[f64] {
        &self.effort_limits
    }

    /// Checks a joint vector: n finite entries.
    ///
    /// # Errors
    /// [`Error::Shape`] or [`Error::NonFinite`].
    pub fn check_joints(&self, what: &'static str, q: &[f64]) -> Result<()> {
        if q.len() != self.dof() {
            return Err(Error::Shape {
                what,
                expected: format!("({},)", self.dof()),
                got: format!("({},)", q.len()),
            });
        }
        ensure_finite(what, q)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rigid::So3;
    use nalgebra::{Vector3, Vector6};

    /// A 2R arm about z with unit links, its link frames at the joints, and these inertias.
    fn arm(inertias: Vec<Matrix6<f64>>, allow_general_inertias: bool) -> Result<Robot> {
        let x = |d: f64| Se3::from_parts(So3::identity(), Vector3::new(d, 0.0, 0.0));
        let z = Vector3::z();
        Robot::new(RobotDescription {
            screws: vec![
                Twist::new(z, Vector3::zeros()),
                Twist::new(z, Vector3::new(0.0, -1.0, 0.0)),
            ],
            link_frames: Some(vec![Se3::identity(), x(1.0), x(1.0)]),
            inertias: Some(inertias),
            allow_general_inertias,
            ..RobotDescription::new("2R", x(2.0), Frame::Space)
        })
    }

    fn diag(d: [f64; 6]) -> Matrix6<f64> {
        Matrix6::from_diagonal(&Vector6::from(d))
    }

    fn ok() -> Matrix6<f64> {
        SpatialInertia {
            mass: 2.0,
            com: Vector3::new(0.5, 0.1, 0.0),
            i_c: Matrix3::from_diagonal(&Vector3::new(0.01, 0.02, 0.025)),
        }
        .matrix()
    }

    fn model_reason(r: Result<Robot>) -> (String, String) {
        match r {
            Err(Error::Model { what, reason }) => (what, reason),
            other => panic!("expected Error::Model, got {other:?}"),
        }
    }

    #[test]
    fn rigid_inertias_load_without_warnings_on_the_fast_path() {
        // a point mass, a massless body (G = 0), a massless flywheel and a general rigid body
        let point = diag([0.0, 0.0, 0.0, 1.0, 1.0, 1.0]);
        let flywheel = diag([0.1, 0.1, 0.2, 0.0, 0.0, 0.0]);
        for g in [point, Matrix6::zeros(), flywheel, ok()] {
            let r = arm(vec![ok(), g], false).unwrap();
            assert!(r.warnings().is_empty(), "{:?}", r.warnings());
            assert!(r.dynamics.as_ref().unwrap().kernel.is_some());
        }
        for name in crate::model::names() {
            let r = crate::model::load(name).unwrap();
            assert!(r.warnings().is_empty(), "{name}: {:?}", r.warnings());
        }
    }

    #[test]
    fn a_matrix_not_of_rigid_body_form_is_refused_unless_allowed() {
        // symmetric and positive definite, but the mass block is not m·1
        let general = diag([0.1, 0.1, 0.1, 1.0, 2.0, 3.0]);
        let (what, reason) = model_reason(arm(vec![ok(), general], false));
        assert_eq!(what, "inertia G_2");
        assert!(
            reason.contains("not the spatial inertia of a rigid body") && reason.contains("allow_general_inertias"),
            "{reason}"
        );
        // the book library's drop-in may pass it: the book-form recursions serve it
        let r = arm(vec![ok(), general], true).unwrap();
        assert!(r.warnings().is_empty());
        assert!(r.dynamics.as_ref().unwrap().kernel.is_none());
        // but not an asymmetric or indefinite one
        let mut asymmetric = general;
        asymmetric[(0, 1)] = 0.5;
        assert!(model_reason(arm(vec![ok(), asymmetric], true)).1.contains("symmetric"));
        let (_, reason) = model_reason(arm(vec![ok(), diag([0.1, 0.1, 0.1, 1.0, -2.0, 3.0])], true));
        assert!(
            reason.contains("not positive semi-definite (smallest eigenvalue -2.000e0)"),
            "{reason}"
        );
        // and a negative mass is no rigid body
        let (_, reason) = model_reason(arm(vec![ok(), diag([0.1, 0.1, 0.1, -1.0, -1.0, -1.0])], false));
        assert!(reason.contains("must not be negative"), "{reason}");
    }

    #[test]
    fn a_clearly_bad_rotational_inertia_is_refused() {
        // rigid form, but I_c about the centre of mass has λ1 = −0.02 (Romeo's `body` has −0.021)
        let bad = SpatialInertia {
            mass: 1.0,
            com: Vector3::new(0.1, 0.0, 0.0),
            i_c: Matrix3::from_diagonal(&Vector3::new(-0.02, 0.05, 0.1)),
        };
        let (what, reason) = model_reason(arm(vec![bad.matrix(), ok()], false));
        assert_eq!(what, "inertia G_1");
        assert!(
            reason.contains(r#"link "link1""#)
                && reason.contains("not positive semi-definite")
                && reason.contains("λ1 = -2.000000e-2"),
            "{reason}"
        );
        // with allow_general_inertias too: it is of the rigid-body form, judged as one
        assert!(arm(vec![bad.matrix(), ok()], true).is_err());
    }

    #[test]
    fn rounding_and_the_triangle_inequality_are_warnings() {
        let i_c = |l1: f64, l3: f64| SpatialInertia {
            mass: 1.0,
            com: Vector3::new(0.0, 0.2, 0.0),
            i_c: Matrix3::from_diagonal(&Vector3::new(l1, 1.0, l3)),
        };
        // λ1 = −3.5e-8 on a scale of ~1: positive semi-definite to the input's rounding
        let r = arm(vec![ok(), i_c(-3.5e-8, 1.0).matrix()], false).unwrap();
        let [w] = r.warnings() else {
            panic!("{:?}", r.warnings())
        };
        assert_eq!((w.link.as_str(), w.what.as_str()), ("link2", "inertia G_2"));
        assert_eq!(w.loaded_because, LoadedBecause::WithinRounding);
        assert!(matches!(
            w.defect,
            Doubt::Inertia(InertiaDefect::NotPositiveSemiDefinite { .. })
        ));
        assert!(w.to_string().contains("within the rounding"), "{w}");
        // λ1 + λ2 = 1.1 < λ3 = 1.5
        let r = arm(vec![i_c(0.1, 1.5).matrix(), ok()], false).unwrap();
        let [w] = r.warnings() else {
            panic!("{:?}", r.warnings())
        };
        assert_eq!(
            (w.link.as_str(), w.loaded_because),
            ("link1", LoadedBecause::NotEnforced)
        );
        let Doubt::Inertia(InertiaDefect::TriangleInequality { shortfall, .. }) = w.defect else {
            panic!("{w}")
        };
        assert!((shortfall - 0.4).abs() < 1e-12, "{w}");
        // both at once give two warnings; rounding of arithmetic none
        let r = arm(vec![i_c(-3.5e-8, 1.5).matrix(), i_c(-1e-15, 1.0).matrix()], false).unwrap();
        assert_eq!(r.warnings().len(), 2, "{:?}", r.warnings());
    }
}
