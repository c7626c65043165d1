//! Chapter 4: forward kinematics by the product of exponentials (MR §4.1).

use crate::error::{Error, Result};
use crate::model::Robot;
use crate::rigid::{Se3, Twist};

/// The space form of the product of exponentials for any screw list (MR eq. 4.14):
/// T = e^{\[S₁\]θ₁} ⋯ e^{\[Sₙ\]θₙ} M. `screws` and `q` have the same length (the caller checks).
#[must_use]
pub fn fk_space(home: &Se3, screws: &[Twist], q: &[f64]) -> Se3 {
    screws
        .iter()
        .zip(q)
        .fold(Se3::identity(), |t, (s, &qi)| t * Se3::exp_screw(s, qi))
        * *home
}

/// The body form (MR eq. 4.16): T = M e^{\[B₁\]θ₁} ⋯ e^{\[Bₙ\]θₙ}.
#[must_use]
pub fn fk_body(home: &Se3, screws: &[Twist], q: &[f64]) -> Se3 {
    screws
        .iter()
        .zip(q)
        .fold(*home, |t, (b, &qi)| t * Se3::exp_screw(b, qi))
}

/// # Forward kinematics (Chapter 4)
impl Robot {
    /// The end-effector pose T_sb(θ) by the space form of the product of exponentials
    /// (MR eq. 4.14): T = e^{\[S₁\]θ₁} ⋯ e^{\[Sₙ\]θₙ} M.
    ///
    /// # Errors
    /// [`Error::Shape`] unless `q` has n entries; [`Error::NonFinite`] for NaN or infinities.
    /// Joint limits are not checked.
    ///
    /// # Example
    /// ```
    /// use screwkit::model::{Frame, Robot, RobotDescription};
    /// use screwkit::rigid::{Se3, So3, Twist};
    /// use nalgebra::Vector3;
    /// let home = Se3::from_parts(So3::identity(), Vector3::new(2.0, 0.0, 0.0));
    /// let z = Vector3::z();
    /// let robot = Robot::new(RobotDescription {
    ///     screws: vec![Twist::new(z, Vector3::zeros()), Twist::new(z, Vector3::new(0.0, -1.0, 0.0))],
    ///     ..RobotDescription::new("2R", home, Frame::Space)
    /// }).unwrap();
    /// // Both joints at 90°: the tip is at (−1, 1).
    /// let t = robot.fk(&[std::f64::consts::FRAC_PI_2; 2]).unwrap();
    /// approx::assert_relative_eq!(*t.translation(), Vector3::new(-1.0, 1.0, 0.0), epsilon = 1e-15);
    /// ```
    pub fn fk(&self, q: &[f64]) -> Result<Se3> {
        self.check_joints("q", q)?;
        // In joint-aligned frames when the robot has joints (crate::kernels::kinematics): the same
        // product, a rotation about z and a constant 3×3 product per joint.
        Ok(match &self.kinematic_chain {
            Some(chain) => crate::kernels::kinematics::se3_of_columns(&chain.fk_one(q)),
            None => fk_space(&self.home, &self.screws_space, q),
        })
    }

    /// The end-effector pose by the body form (MR eq. 4.16): T = M e^{\[B₁\]θ₁} ⋯ e^{\[Bₙ\]θₙ}.
    /// Equal to [`Robot::fk`] up to rounding.
    ///
    /// # Errors
    /// As [`Robot::fk`].
    pub fn fk_body(&self, q: &[f64]) -> Result<Se3> {
        self.check_joints("q", q)?;
        Ok(fk_body(&self.home, &self.screws_body, q))
    }

    /// The poses T_{s,i} of every link frame {1}, …, {n+1} (the last is the end-effector):
    /// T_{s,i} = e^{\[S₁\]θ₁} ⋯ e^{\[S_i\]θ_i} M_i with M_i = M_{0,1} ⋯ M_{i-1,i} (MR §8.3.1).
    ///
    /// # Errors
    /// As [`Robot::fk`], and [`Error::Model`] if the robot has no link frames.
    pub fn link_poses(&self, q: &[f64]) -> Result<Vec<Se3>> {
        let mut out = Vec::with_capacity(self.dof() + 1);
        self.link_poses_each(q, |_, t| out.push(*t))?;
        Ok(out)
    }

    /// Calls `f(i, T_{s,i+1})` for each link frame in turn, as [`Robot::link_poses`] lists them,
    /// without allocating.
    ///
    /// # Errors
    /// As [`Robot::link_poses`].
    pub fn link_poses_each(&self, q: &[f64], mut f: impl FnMut(usize, &Se3)) -> Result<()> {
        self.check_joints("q", q)?;
        let Some(frames) = &self.link_frames else {
            return Err(Error::Model {
                what: "link_frames".into(),
                reason: "link poses need the link frames M_{i-1,i}; build the robot with them".into(),
            });
        };
        // On the chain in joint-aligned frames when it has the link frames (crate::kernels).
        if let Some(chain) = self.kinematic_chain.as_ref().filter(|c| c.has_links()) {
            chain.link_poses(q, f);
            return Ok(());
        }
        let (mut motion, mut m_i) = (Se3::identity(), Se3::identity());
        for (i, frame) in frames.iter().enumerate() {
            m_i = m_i * *frame;
            if let (Some(s), Some(&qi)) = (self.screws_space.get(i), q.get(i)) {
                motion = motion * Se3::exp_screw(s, qi);
            }
            f(i, &(motion * m_i));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use crate::model::samples::{mixed_robot, random_chain, sliding_first_robot};
    use crate::model::{load, Robot};
    use crate::rigid::Se3;

    /// The book's product for T_{s,i} (MR §8.3.1), the reference for the chain's walk.
    fn book_form(r: &Robot, q: &[f64]) -> Vec<Se3> {
        let frames = r.link_frames().unwrap();
        let (mut motion, mut m_i, mut out) = (Se3::identity(), Se3::identity(), Vec::new());
        for (i, f) in frames.iter().enumerate() {
            m_i = m_i * *f;
            if let (Some(s), Some(&qi)) = (r.screws_space().get(i), q.get(i)) {
                motion = motion * Se3::exp_screw(s, qi);
            }
            out.push(motion * m_i);
        }
        out
    }

    #[test]
    fn link_poses_on_the_aligned_chain_are_the_books_product() {
        let mut robots: Vec<Robot> = ["ur5", "three_link", "planar_3r"]
            .iter()
            .map(|n| load(n).unwrap())
            .collect();
        robots.extend([mixed_robot(), sliding_first_robot(), random_chain(1), random_chain(9)]);
        for r in robots {
            let q: Vec<f64> = (0..r.dof()).map(|k| (0.9 * k as f64 + 0.3).sin() * 1.7).collect();
            let got = r.link_poses(&q).unwrap();
            let want = book_form(&r, &q);
            assert_eq!(got.len(), r.dof() + 1);
            for (i, (a, b)) in got.iter().zip(&want).enumerate() {
                let err = (a.to_matrix() - b.to_matrix()).amax();
                assert!(err < 1e-12, "{} link {i}: {err:e}", r.name());
            }
        }
    }
}
