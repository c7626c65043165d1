//! The public paths of the one spatial-inertia type (issue 17): the old names still work and
//! name the same items.

use nalgebra::{Matrix3, Matrix6, Vector3, Vector6};
use screwkit::dynamics::inertia::{self, check_rotational_inertia, check_spatial_inertia};
use screwkit::model::{self, BodyInertia, Frame, Robot, RobotDescription};
use screwkit::rigid::{self, Se3, SpatialInertia, Twist};

#[test]
fn the_old_names_are_the_new_type() {
    let body: BodyInertia = model::SpatialInertia::zero();
    let same: inertia::SpatialInertia = body;
    assert_eq!(same, SpatialInertia::zero());
    assert_eq!(inertia::INERTIA_TOLERANCE, rigid::INERTIA_TOLERANCE);
    assert_eq!(model::INERTIA_ROUNDING_TOLERANCE, inertia::INERTIA_ROUNDING_TOLERANCE);
    let g = SpatialInertia {
        mass: 2.0,
        com: Vector3::new(0.1, -0.2, 0.3),
        i_c: Matrix3::from_diagonal(&Vector3::new(0.02, 0.03, 0.04)),
    };
    assert!(check_spatial_inertia(&g.matrix(), inertia::INERTIA_TOLERANCE).is_ok());
    assert!(check_rotational_inertia(&g.i_c, inertia::INERTIA_TOLERANCE).is_ok());
    assert_eq!(
        inertia::spatial_inertia(2.0, &g.i_c).unwrap(),
        SpatialInertia {
            com: Vector3::zeros(),
            ..g
        }
        .matrix()
    );
}

#[test]
fn general_inertias_need_the_flag() {
    let general = Matrix6::from_diagonal(&Vector6::new(0.1, 0.1, 0.1, 1.0, 2.0, 3.0));
    let describe = |allow_general_inertias| RobotDescription {
        screws: vec![Twist::new(Vector3::z(), Vector3::zeros())],
        link_frames: Some(vec![Se3::identity(), Se3::identity()]),
        inertias: Some(vec![general]),
        allow_general_inertias,
        ..RobotDescription::new("general", Se3::identity(), Frame::Space)
    };
    assert!(matches!(
        Robot::new(describe(false)),
        Err(screwkit::Error::Model { .. })
    ));
    let robot = Robot::new(describe(true)).unwrap();
    assert!(robot.warnings().is_empty());
    assert_eq!(robot.inertias().unwrap()[0], general);
    // and the book-form path serves it
    let tau = robot
        .inverse_dynamics(
            &[0.0],
            &[0.0],
            &[1.0],
            &Vector3::zeros(),
            &screwkit::rigid::Wrench::default(),
        )
        .unwrap();
    assert!((tau[0] - 0.1).abs() < 1e-15, "{tau:?}");
}
