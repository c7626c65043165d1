//! The book's Newton-Raphson inverse kinematics (MR §6.2.2, the library's `IKinBody` and
//! `IKinSpace`), step for step.

use crate::fk::{fk_body, fk_space};
use crate::rigid::{Se3, Twist};
use crate::velocity::{jacobian_body_into, jacobian_space_into};
use nalgebra::{DVector, Matrix6xX, Vector6};

/// The book library's iteration limit for `IKinBody` and `IKinSpace`.
pub const BOOK_MAX_ITERATIONS: usize = 20;

/// Singular values below this fraction of the largest count as zero in the pseudo-inverse, as
/// numpy's `pinv` (`rcond = 1e-15`), which the book library calls.
pub const PINV_RCOND: f64 = 1e-15;

/// What the Newton-Raphson iteration ended with.
#[derive(Debug, Clone, PartialEq)]
pub struct NewtonResult {
    /// The last iterate θ.
    pub q: Vec<f64>,
    /// Whether ‖ω_b‖ ≤ ε_ω and ‖v_b‖ ≤ ε_v at θ.
    pub converged: bool,
    /// Newton steps taken (0 when θ⁰ already meets the tolerances).
    pub iterations: usize,
    /// ‖ω‖ of the error twist at θ (body twist for the body form, space twist for the space form).
    pub error_omega: f64,
    /// ‖v‖ of the error twist at θ.
    pub error_v: f64,
}

/// θ ← θ + J⁺ V, with J⁺ the Moore-Penrose pseudo-inverse by SVD, cut off as numpy's `pinv`.
fn pinv_step(j: &Matrix6xX<f64>, v: &Vector6<f64>, q: &mut [f64]) {
    let svd = j.clone().svd(true, true);
    let (Some(u), Some(v_t)) = (&svd.u, &svd.v_t) else {
        return; // nalgebra always computes both factors when asked
    };
    let cutoff = PINV_RCOND * svd.singular_values.max();
    let mut ut_v: DVector<f64> = u.transpose() * v;
    for (x, &s) in ut_v.iter_mut().zip(svd.singular_values.iter()) {
        *x = if s > cutoff { *x / s } else { 0.0 };
    }
    let step = v_t.transpose() * ut_v;
    for (qi, d) in q.iter_mut().zip(step.iter()) {
        *qi += d;
    }
}

fn error_norms(v: &Vector6<f64>) -> (f64, f64) {
    (v.fixed_rows::<3>(0).norm(), v.fixed_rows::<3>(3).norm())
}

fn iterate(
    q0: &[f64],
    eomg: f64,
    ev: f64,
    max_iterations: usize,
    n: usize,
    error: impl Fn(&[f64]) -> Vector6<f64>,
    jacobian: impl Fn(&[f64], &mut Matrix6xX<f64>),
) -> NewtonResult {
    let mut q = q0.to_vec();
    let mut j = Matrix6xX::zeros(n);
    let mut v = error(&q);
    let (mut ew, mut ev_now) = error_norms(&v);
    let mut iterations = 0;
    while (ew > eomg || ev_now > ev) && iterations < max_iterations {
        jacobian(&q, &mut j);
        pinv_step(&j, &v, &mut q);
        iterations += 1;
        v = error(&q);
        (ew, ev_now) = error_norms(&v);
    }
    NewtonResult {
        converged: ew <= eomg && ev_now <= ev,
        q,
        iterations,
        error_omega: ew,
        error_v: ev_now,
    }
}

/// Newton-Raphson in the body frame (MR §6.2.2, the book's `IKinBody`): from θ⁰, repeat
/// θ ← θ + J_b⁺(θ) V_b with \[V_b\] = log(T_sb(θ)⁻¹ T_sd), until ‖ω_b‖ ≤ `eomg` and ‖v_b‖ ≤ `ev`
/// or `max_iterations` steps (the book: [`BOOK_MAX_ITERATIONS`]).
///
/// `blist` are the body screw axes, `q0` has one entry per axis (the caller checks lengths and
/// finiteness). The logarithm is screwkit's, exact near θ = π where the book library's is not;
/// elsewhere the iterates are the book library's to rounding.
///
/// # Example
/// ```
/// use screwkit::ik::newton::{ik_body, BOOK_MAX_ITERATIONS};
/// use screwkit::rigid::{Se3, So3, Twist};
/// use nalgebra::{Matrix4, Vector3};
/// // The book library's IKinBody docstring example (MR Example 6.1's RRPR-like arm).
/// let home = Se3::from_matrix_unchecked(&Matrix4::new(
///     -1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 6.0, 0.0, 0.0, -1.0, 2.0, 0.0, 0.0, 0.0, 1.0));
/// let blist = [
///     Twist::new(Vector3::new(0.0, 0.0, -1.0), Vector3::new(2.0, 0.0, 0.0)),
///     Twist::new(Vector3::zeros(), Vector3::new(0.0, 1.0, 0.0)),
///     Twist::new(Vector3::new(0.0, 0.0, 1.0), Vector3::new(0.0, 0.0, 0.1)),
/// ];
/// let t = Se3::from_matrix_unchecked(&Matrix4::new(
///     0.0, 1.0, 0.0, -5.0, 1.0, 0.0, 0.0, 4.0, 0.0, 0.0, -1.0, 1.6858, 0.0, 0.0, 0.0, 1.0));
/// let r = ik_body(&home, &blist, &t, &[1.5, 2.5, 3.0], 0.01, 0.001, BOOK_MAX_ITERATIONS);
/// assert!(r.converged);
/// assert!((r.q[0] - 1.57073819).abs() < 1e-6 && (r.q[1] - 2.999667).abs() < 1e-6);
/// ```
#[must_use]
pub fn ik_body(
    home: &Se3,
    blist: &[Twist],
    t_sd: &Se3,
    q0: &[f64],
    eomg: f64,
    ev: f64,
    max_iterations: usize,
) -> NewtonResult {
    iterate(
        q0,
        eomg,
        ev,
        max_iterations,
        blist.len(),
        |q| (fk_body(home, blist, q).inverse() * *t_sd).log().to_vector(),
        |q, j| jacobian_body_into(blist, q, j),
    )
}

/// Newton-Raphson in the space frame (the book's `IKinSpace`): θ ← θ + J_s⁺(θ) V_s with
/// V_s = [Ad_{T_sb}] V_b. Arguments and stopping rule as [`ik_body`], with space screw axes.
///
/// # Example
/// ```
/// use screwkit::ik::newton::{ik_space, BOOK_MAX_ITERATIONS};
/// use screwkit::rigid::{Se3, Twist};
/// use nalgebra::{Matrix4, Vector3};
/// let home = Se3::from_matrix_unchecked(&Matrix4::new(
///     -1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 6.0, 0.0, 0.0, -1.0, 2.0, 0.0, 0.0, 0.0, 1.0));
/// let slist = [
///     Twist::new(Vector3::new(0.0, 0.0, 1.0), Vector3::new(4.0, 0.0, 0.0)),
///     Twist::new(Vector3::zeros(), Vector3::new(0.0, 1.0, 0.0)),
///     Twist::new(Vector3::new(0.0, 0.0, -1.0), Vector3::new(-6.0, 0.0, -0.1)),
/// ];
/// let t = Se3::from_matrix_unchecked(&Matrix4::new(
///     0.0, 1.0, 0.0, -5.0, 1.0, 0.0, 0.0, 4.0, 0.0, 0.0, -1.0, 1.6858, 0.0, 0.0, 0.0, 1.0));
/// let r = ik_space(&home, &slist, &t, &[1.5, 2.5, 3.0], 0.01, 0.001, BOOK_MAX_ITERATIONS);
/// assert!(r.converged && (r.q[2] - 3.1415342).abs() < 1e-6);
/// ```
#[must_use]
pub fn ik_space(
    home: &Se3,
    slist: &[Twist],
    t_sd: &Se3,
    q0: &[f64],
    eomg: f64,
    ev: f64,
    max_iterations: usize,
) -> NewtonResult {
    iterate(
        q0,
        eomg,
        ev,
        max_iterations,
        slist.len(),
        |q| {
            let t_sb = fk_space(home, slist, q);
            t_sb.transform_twist(&(t_sb.inverse() * *t_sd).log()).to_vector()
        },
        |q, j| jacobian_space_into(slist, q, j),
    )
}
