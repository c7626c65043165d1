//! The book library's description of an open chain: the lists Mlist, Glist and Slist (MR §8.3).

use super::{Frame, Robot, RobotDescription};
use crate::error::Result;
use crate::rigid::{Se3, Twist};
use nalgebra::Matrix6;

/// # Construction from the book's lists
impl Robot {
    /// A robot from the three lists the book's dynamics functions take (MR §8.3.2, its library's
    /// `InverseDynamics(…, Mlist, Glist, Slist)`): the n + 1 link frames M_{i−1,i} (frame {i} of
    /// link i, at its centre of mass, in frame {i−1}; M_{n,n+1} places the end-effector in {n}),
    /// the n spatial inertias G_i, each in its frame {i} (MR eq. 8.32), and the n space screw
    /// axes S_i. The home pose is their product M = M_{0,1} M_{1,2} ⋯ M_{n,n+1} (MR §4.1.1, the
    /// end-effector at θ = 0).
    ///
    /// The screw axes need not be normalised, as in the book's library (one of its examples has
    /// ‖ω‖ = √2), and the G_i need only be symmetric positive semi-definite, as that library takes
    /// any Glist (`RobotDescription::allow_general_inertias`: a G not of rigid-body form runs the
    /// book-form recursions). The robot is named "book" and its joints take their kinds from the
    /// screws.
    ///
    /// # Errors
    /// As [`Robot::new`]: [`Error::Model`](crate::Error::Model) when there are not n + 1 link
    /// frames and n inertias for n ≥ 1 screws, or an inertia is not symmetric positive
    /// semi-definite; [`Error::NonFinite`](crate::Error::NonFinite) for NaN or infinite screw
    /// entries.
    ///
    /// # Example
    /// ```
    /// use nalgebra::{Matrix6, Vector3, Vector6};
    /// use screwkit::model::Robot;
    /// use screwkit::rigid::{Se3, So3, Twist, Wrench};
    /// // A pendulum: one revolute joint about z at the origin, a 1 kg point mass 1 m along x.
    /// let at = |x: f64| Se3::from_parts(So3::identity(), Vector3::new(x, 0.0, 0.0));
    /// let g = Matrix6::from_diagonal(&Vector6::new(0.0, 0.0, 0.0, 1.0, 1.0, 1.0));
    /// let s = Twist::new(Vector3::z(), Vector3::zeros());
    /// let robot = Robot::from_book_lists(vec![at(1.0), at(0.5)], vec![g], vec![s]).unwrap();
    /// assert_eq!(robot.home().translation().x, 1.5); // M = M_01 M_12
    /// // Holding the mass still, sideways: τ = m ℓ θ̈ = 1 · 1² · 2 about z.
    /// let gravity = Vector3::zeros();
    /// let tau = robot.inverse_dynamics(&[0.0], &[0.0], &[2.0], &gravity, &Wrench::default()).unwrap();
    /// approx::assert_relative_eq!(tau[0], 2.0, epsilon = 1e-12);
    /// ```
    pub fn from_book_lists(link_frames: Vec<Se3>, inertias: Vec<Matrix6<f64>>, screws: Vec<Twist>) -> Result<Robot> {
        let home = link_frames.iter().fold(Se3::identity(), |a, f| a * *f);
        Robot::new(RobotDescription {
            screws,
            link_frames: Some(link_frames),
            inertias: Some(inertias),
            allow_unnormalized: true,
            allow_general_inertias: true,
            ..RobotDescription::new("book", home, Frame::Space)
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::load;
    use crate::rigid::Wrench;
    use approx::assert_relative_eq;
    use nalgebra::{Matrix4, Vector3};

    /// The book library's dynamics example (the built-in "three_link"), rebuilt from its lists.
    fn book_example() -> (Robot, Robot) {
        let builtin = load("three_link").unwrap();
        let frames = builtin.link_frames().unwrap().to_vec();
        let inertias = builtin.inertias().unwrap().to_vec();
        let screws = builtin.screws_space().to_vec();
        (Robot::from_book_lists(frames, inertias, screws).unwrap(), builtin)
    }

    #[test]
    fn the_home_pose_is_the_product_of_the_link_frames() {
        let (robot, builtin) = book_example();
        // The product of the 4×4 matrices, multiplied out independently.
        let m: Matrix4<f64> = builtin
            .link_frames()
            .unwrap()
            .iter()
            .map(Se3::to_matrix)
            .fold(Matrix4::identity(), |a, f| a * f);
        assert_relative_eq!(robot.home().to_matrix(), m, epsilon = 1e-15);
        assert_relative_eq!(robot.fk(&[0.0; 3]).unwrap().to_matrix(), m, epsilon = 1e-15);
        assert_eq!(robot.name(), "book");
    }

    #[test]
    fn reproduces_the_book_librarys_inverse_dynamics_example() {
        // modern_robotics 1.1.1, InverseDynamics's docstring example, as printed there.
        let (robot, _) = book_example();
        let f_tip = Wrench::from_vector(&nalgebra::Vector6::repeat(1.0));
        let tau = robot
            .inverse_dynamics(
                &[0.1, 0.1, 0.1],
                &[0.1, 0.2, 0.3],
                &[2.0, 1.5, 1.0],
                &Vector3::new(0.0, 0.0, -9.8),
                &f_tip,
            )
            .unwrap();
        for (t, want) in tau.iter().zip([74.696_161_55, -33.067_660_16, -3.230_573_14]) {
            assert_relative_eq!(*t, want, epsilon = 1e-7);
        }
    }

    #[test]
    fn refuses_lists_of_the_wrong_lengths() {
        let (_, builtin) = book_example();
        let frames = builtin.link_frames().unwrap().to_vec();
        let inertias = builtin.inertias().unwrap().to_vec();
        let screws = builtin.screws_space().to_vec();
        assert!(Robot::from_book_lists(frames[..3].to_vec(), inertias.clone(), screws.clone()).is_err());
        assert!(Robot::from_book_lists(frames, inertias[..2].to_vec(), screws).is_err());
    }
}
