//! Appendix C: robots from Denavit-Hartenberg tables.

use super::{Frame, JointKind, Robot, RobotDescription};
use crate::error::{ensure_finite, Error, Result};
use crate::rigid::{rot_x, rot_z, Se3, So3, Twist};
use nalgebra::Vector3;

/// The two DH conventions.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum DhConvention {
    /// Standard (distal) DH: T_{i−1,i} = Rot(ẑ, θ_i)·Trans(ẑ, d_i)·Trans(x̂, a_i)·Rot(x̂, α_i); joint i
    /// moves about or along ẑ_{i−1}.
    Standard,
    /// Modified (proximal, Craig's) DH, the book's App. C form:
    /// T_{i−1,i} = Rot(x̂, α_{i−1})·Trans(x̂, a_{i−1})·Trans(ẑ, d_i)·Rot(ẑ, θ_i); joint i moves about
    /// or along ẑ_i. Row i holds (a_{i−1}, α_{i−1}, d_i, θ_i).
    Modified,
}

/// One row of a DH table: (a, α, d, θ) with θ (revolute) or d (prismatic) the value at q = 0.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DhRow {
    /// Link length a (m).
    pub a: f64,
    /// Link twist α (rad).
    pub alpha: f64,
    /// Link offset d (m).
    pub d: f64,
    /// Joint angle θ (rad).
    pub theta: f64,
}

fn rot_x_trans_x(alpha: f64, a: f64) -> Se3 {
    Se3::from_parts(So3::from_matrix_unchecked(rot_x(alpha)), Vector3::new(a, 0.0, 0.0))
}

fn trans_z_rot_z(d: f64, theta: f64) -> Se3 {
    Se3::from_parts(So3::from_matrix_unchecked(rot_z(theta)), Vector3::new(0.0, 0.0, d))
}

/// The screw axis of a joint about or along the z-axis of a frame at pose `f`.
fn z_screw(f: &Se3, kind: JointKind) -> Twist {
    let z = f.rotation().matrix().column(2).into_owned();
    match kind {
        JointKind::Prismatic => Twist::new(Vector3::zeros(), z),
        _ => Twist::new(z, -z.cross(f.translation())),
    }
}

/// # Import from Denavit-Hartenberg tables (Appendix C)
impl Robot {
    /// A robot from a DH table (MR App. C), one row per joint, with `kinds` (default all
    /// revolute). The link frames {i} are the DH frames, the end-effector frame is frame {n}
    /// composed with `tool` (identity if `None`).
    ///
    /// # Errors
    /// [`Error::Model`] for an empty table or mismatched lengths, [`Error::NonFinite`] for NaN.
    ///
    /// # Example
    /// ```
    /// use screwkit::model::{DhConvention, DhRow, Robot};
    /// // Planar 2R with unit links, standard DH.
    /// let row = DhRow { a: 1.0, alpha: 0.0, d: 0.0, theta: 0.0 };
    /// let r = Robot::from_dh(&[row, row], DhConvention::Standard, None, None).unwrap();
    /// approx::assert_relative_eq!(r.fk(&[0.0, 0.0]).unwrap().translation().x, 2.0, epsilon = 1e-15);
    /// ```
    pub fn from_dh(
        rows: &[DhRow],
        convention: DhConvention,
        kinds: Option<Vec<JointKind>>,
        tool: Option<Se3>,
    ) -> Result<Robot> {
        if rows.is_empty() {
            return Err(Error::Model {
                what: "table".into(),
                reason: "a DH table needs at least one row".into(),
            });
        }
        for r in rows {
            ensure_finite("table", &[r.a, r.alpha, r.d, r.theta])?;
        }
        let kinds = kinds.unwrap_or_else(|| vec![JointKind::Revolute; rows.len()]);
        if kinds.len() != rows.len() {
            return Err(Error::Model {
                what: "joint_types".into(),
                reason: format!("expected {} entries, got {}", rows.len(), kinds.len()),
            });
        }
        let (mut frame, mut screws, mut link_frames) = (Se3::identity(), Vec::new(), Vec::new());
        for (r, &kind) in rows.iter().zip(&kinds) {
            let step = match convention {
                DhConvention::Standard => {
                    screws.push(z_screw(&frame, kind));
                    trans_z_rot_z(r.d, r.theta) * rot_x_trans_x(r.alpha, r.a)
                }
                DhConvention::Modified => rot_x_trans_x(r.alpha, r.a) * trans_z_rot_z(r.d, r.theta),
            };
            frame = frame * step;
            if convention == DhConvention::Modified {
                screws.push(z_screw(&frame, kind));
            }
            link_frames.push(step);
        }
        let tool = tool.unwrap_or_else(Se3::identity);
        link_frames.push(tool);
        let home = frame * tool;
        Robot::new(RobotDescription {
            screws,
            link_frames: Some(link_frames),
            joint_kinds: Some(kinds),
            ..RobotDescription::new("dh", home, Frame::Space)
        })
    }
}
