//! Spatial inertias of rigid bodies (and sums of them) in their 10-number form, for the inner
//! loops of the dynamics algorithms.
//!
//! A rigid body's spatial inertia in any frame is G = [[A, [b]], [[b]ᵀ, m·1]] (MR eqs. 8.32, 8.42:
//! A the rotational inertia about the frame's origin, b = m·c with c the centre of mass, m the mass),
//! and sums and frame changes keep that form. Stored as (m, b, A), the congruence
//! [Ad_T]ᵀ G [Ad_T] costs a 3×3 rotation and two rank-one updates instead of 6×6 products.

use crate::rigid::{Se3, SpatialInertia};
use nalgebra::{Matrix3, Matrix6, Vector3};

/// (m, b = m·c, A) of G = [[A, [b]], [[b]ᵀ, m·1]].
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct RigidInertia {
    pub(crate) m: f64,
    pub(crate) b: Vector3<f64>,
    pub(crate) a: Matrix3<f64>,
}

impl From<&SpatialInertia> for RigidInertia {
    fn from(s: &SpatialInertia) -> Self {
        RigidInertia {
            m: s.mass,
            b: s.com * s.mass,
            a: s.inertia_about_origin(),
        }
    }
}

impl RigidInertia {
    /// The 10-number form of G, if G has the rigid-body form to
    /// [`INERTIA_TOLERANCE`](crate::rigid::INERTIA_TOLERANCE) ([`SpatialInertia::from_matrix`],
    /// the test `Robot::new` applies): the kernels then run on that rigid-body part of G.
    pub(crate) fn from_matrix(g: &Matrix6<f64>) -> Option<Self> {
        SpatialInertia::from_matrix(g).ok().map(|s| RigidInertia::from(&s))
    }

    /// [Ad_T]ᵀ G [Ad_T] for T = (R, p) (MR eq. 8.42). With P = [p]:
    /// b' = Rᵀ(b − m p) and A' = Rᵀ (A + p bᵀ + b pᵀ − 2(b·p) 1 + m((p·p) 1 − p pᵀ)) R, which is
    /// A + [b]P + Pᵀ[b]ᵀ + m PᵀP written with [x][y] = y xᵀ − (x·y) 1.
    pub(crate) fn congruence(&self, t: &Se3) -> RigidInertia {
        let r = t.rotation().matrix();
        let p = t.translation();
        let (m, b) = (self.m, self.b);
        let bp = b.dot(p);
        let pp = p.dot(p);
        let mut a2 = self.a + p * b.transpose() + b * p.transpose() - p * (m * p.transpose());
        let diag = m * pp - 2.0 * bp;
        a2[(0, 0)] += diag;
        a2[(1, 1)] += diag;
        a2[(2, 2)] += diag;
        let ra = r.transpose() * a2;
        RigidInertia {
            m,
            b: r.transpose() * (b - p * m),
            a: ra * r,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kernels::tests::rigid_matrix;
    use crate::rigid::{So3, Twist, Wrench};

    /// The wrench G V = (A ω + b × v, ω × b + m v), from the 10 numbers.
    fn times(g: &RigidInertia, v: &Twist) -> Wrench {
        Wrench::new(g.a * v.w + g.b.cross(&v.v), v.w.cross(&g.b) + v.v * g.m)
    }

    fn sample() -> Matrix6<f64> {
        // A box's inertia at its centre of mass, moved to a frame away from it.
        let g_c = Matrix6::from_diagonal(&nalgebra::Vector6::new(0.3, 0.2, 0.4, 2.0, 2.0, 2.0));
        let t = Se3::from_parts(So3::exp(&Vector3::new(0.3, -0.2, 0.9)), Vector3::new(0.4, -0.1, 0.25));
        let ad = t.adjoint();
        ad.transpose() * g_c * ad
    }

    #[test]
    fn round_trips_and_refuses_other_forms() {
        let g = sample();
        let r = RigidInertia::from_matrix(&g).unwrap();
        assert!((rigid_matrix(r) - g).amax() < 1e-15);
        let mut bad = g;
        bad[(3, 4)] = 0.1;
        bad[(4, 3)] = 0.1;
        assert!(RigidInertia::from_matrix(&bad).is_none());
    }

    #[test]
    fn congruence_and_product_match_the_6x6_forms() {
        let g = sample();
        let r = RigidInertia::from_matrix(&g).unwrap();
        let t = Se3::from_parts(So3::exp(&Vector3::new(-0.7, 0.1, 0.4)), Vector3::new(-0.3, 0.8, 0.05));
        let ad = t.adjoint();
        assert!((rigid_matrix(r.congruence(&t)) - ad.transpose() * g * ad).amax() < 1e-14);
        let v = Twist::new(Vector3::new(0.1, -0.4, 0.7), Vector3::new(1.0, 0.3, -0.2));
        let f = times(&r, &v).to_vector();
        assert!((f - g * v.to_vector()).amax() < 1e-15);
    }
}
