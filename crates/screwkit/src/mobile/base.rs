//! Kinematic models of wheeled mobile bases (MR §13.2) and their odometry (MR §13.4).
//!
//! The chassis configuration is q = (φ, x, y) and the planar body twist V_b = (ω_bz, v_bx, v_by),
//! as in the book. A base with m wheels has the m × 3 matrix H(0) of eq. 13.5 (wheel speeds
//! u = H(0) V_b), H(φ) = H(0)·[[1, 0, 0], [0, cos φ, sin φ], [0, −sin φ, cos φ]] (u = H(φ) q̇), and
//! F = H(0)⁺, the odometry matrix (V_b = F Δθ).

use crate::error::{Error, Result};
use nalgebra::{DMatrix, DVector, Matrix3, Vector3};

/// Below this |ω| (rad, the chassis rotation of one odometry step) the exact SE(2) integration
/// uses the series sin ω/ω ≈ 1 − ω²/6 and (1 − cos ω)/ω ≈ ω/2 − ω³/24, which are then exact to
/// rounding.
pub const ODOMETRY_SERIES_THRESHOLD: f64 = 1e-6;

/// Default tolerance on singular values (relative to the largest) for the rank of H(0): an
/// omnidirectional base has rank 3.
pub const BASE_RANK_TOLERANCE: f64 = 1e-9;

/// The largest |γ| (rad) a roller angle may have: at ±π/2 the rollers turn with the wheel and the
/// wheel's drive speed is undefined (cos γ = 0 in eq. 13.5).
pub const MAX_ROLLER_ANGLE: f64 = 1.5;

/// One wheel of a base (MR Figure 13.5, eq. 13.5): where it is, which way it drives, its rollers.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Wheel {
    /// Position (x_i, y_i) of the wheel's contact point in the chassis frame {b} (m).
    pub position: [f64; 2],
    /// Driving direction β_i: the angle (rad) of the wheel's forward direction from x_b.
    pub beta: f64,
    /// Roller angle γ_i (rad) between the rollers' free-sliding direction and the driving direction
    /// (0 for an omniwheel and a conventional wheel, ±π/4 for a mecanum wheel).
    pub gamma: f64,
    /// Wheel radius r_i (m).
    pub radius: f64,
}

impl Wheel {
    /// The row h_i(0) of H(0) (MR eq. 13.5):
    /// (1/r_i)·[1, tan γ_i]·[[cos β_i, sin β_i], [−sin β_i, cos β_i]]·[[−y_i, 1, 0], [x_i, 0, 1]].
    ///
    /// # Example
    /// ```
    /// use screwkit::mobile::Wheel;
    /// // A conventional wheel at (0, 0.2) driving along x: u = (v_bx − 0.2 ω_bz)/r.
    /// let w = Wheel { position: [0.0, 0.2], beta: 0.0, gamma: 0.0, radius: 0.1 };
    /// approx::assert_relative_eq!(w.row().as_slice(), [-2.0, 10.0, 0.0].as_slice(), epsilon = 1e-12);
    /// ```
    #[must_use]
    pub fn row(&self) -> [f64; 3] {
        let [x, y] = self.position;
        let (sb, cb) = self.beta.sin_cos();
        let t = self.gamma.tan();
        // [1, tan γ]·R(−β) = [cos β − tan γ sin β, sin β + tan γ cos β]
        let (a, b) = (cb - t * sb, sb + t * cb);
        [(a * -y + b * x) / self.radius, a / self.radius, b / self.radius]
    }

    fn check(&self, i: usize) -> Result<()> {
        let what = "wheels";
        crate::ensure_finite(
            what,
            &[self.position[0], self.position[1], self.beta, self.gamma, self.radius],
        )?;
        if self.radius <= 0.0 {
            return Err(Error::InvalidArgument {
                what,
                reason: format!("wheel {i}: the radius must be positive, got {}", self.radius),
            });
        }
        if self.gamma.abs() > MAX_ROLLER_ANGLE {
            return Err(Error::InvalidArgument {
                what,
                reason: format!(
                    "wheel {i}: the roller angle γ = {} is beyond ±{MAX_ROLLER_ANGLE} rad (at ±π/2 the wheel cannot drive)",
                    self.gamma
                ),
            });
        }
        Ok(())
    }
}

/// What kind of base, and the parameters that are not in H(0).
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum BaseKind {
    /// Omniwheels or mecanum wheels: any planar twist (rank H(0) = 3).
    Omnidirectional,
    /// Two driven conventional wheels on one axle: no sideways velocity.
    DiffDrive,
    /// A car: the driven rear axle of a diff-drive plus front wheels steered by ψ, |ψ| ≤ max_steer,
    /// with `wheelbase` between the axles; the chassis frame sits mid rear axle.
    Car {
        /// Distance ℓ between the rear and the front axle (m).
        wheelbase: f64,
        /// The steering limit ψ_max (rad), below π/2.
        max_steer: f64,
    },
}

/// A wheeled base: H(0), F = H(0)⁺ and the wheels behind them (MR §13.2, §13.4).
#[derive(Debug, Clone, PartialEq)]
pub struct WheeledBase {
    kind: BaseKind,
    wheels: Vec<Wheel>,
    h0: DMatrix<f64>,
    f: DMatrix<f64>,
}

/// An argument that must be positive and finite.
pub(crate) fn positive(what: &'static str, x: f64) -> Result<()> {
    if x.is_finite() && x > 0.0 {
        Ok(())
    } else {
        Err(Error::InvalidArgument {
            what,
            reason: format!("must be positive and finite, got {x}"),
        })
    }
}

impl WheeledBase {
    fn build(kind: BaseKind, wheels: Vec<Wheel>) -> Result<Self> {
        if wheels.is_empty() {
            return Err(Error::InvalidArgument {
                what: "wheels",
                reason: "a base needs at least one wheel".to_string(),
            });
        }
        for (i, w) in wheels.iter().enumerate() {
            w.check(i)?;
        }
        let rows: Vec<f64> = wheels.iter().flat_map(Wheel::row).collect();
        let h0 = DMatrix::from_row_slice(wheels.len(), 3, &rows);
        if h0.iter().any(|x| !x.is_finite()) {
            return Err(Error::InvalidArgument {
                what: "wheels",
                reason: "H(0) overflows: positions or radii out of any physical range".to_string(),
            });
        }
        let f = crate::linalg::svd("H(0)", &h0, true, true)?
            .pseudo_inverse(f64::EPSILON)
            .map_err(|e| Error::InvalidArgument {
                what: "wheels",
                reason: format!("no pseudo-inverse of H(0): {e}"),
            })?;
        Ok(WheeledBase { kind, wheels, h0, f })
    }

    /// An omnidirectional base from its wheels (MR eq. 13.5): H(0) has one row h_i(0) per wheel
    /// and must have rank 3 (to [`BASE_RANK_TOLERANCE`]).
    ///
    /// # Errors
    /// [`Error::InvalidArgument`] for no wheels, a radius that is not positive, a roller angle
    /// beyond ±[`MAX_ROLLER_ANGLE`], or wheels that cannot produce every planar twist (rank < 3);
    /// [`Error::NonFinite`] for NaN or infinities.
    ///
    /// # Example
    /// ```
    /// use screwkit::mobile::{Wheel, WheeledBase};
    /// let r = 0.05;
    /// // Three omniwheels at 0.2 m from the centre, driving tangentially (= omni_base(r, 0.2)).
    /// let wheels: Vec<Wheel> = [0.0_f64, 4.0, 2.0].iter().map(|k| {
    ///     let beta = k * std::f64::consts::PI / 3.0;
    ///     let a = beta + std::f64::consts::FRAC_PI_2;
    ///     Wheel { position: [0.2 * a.cos(), 0.2 * a.sin()], beta, gamma: 0.0, radius: r }
    /// }).collect();
    /// let base = WheeledBase::omnidirectional(wheels).unwrap();
    /// approx::assert_relative_eq!(base.h0()[(0, 0)], -0.2 / r, epsilon = 1e-12);
    /// ```
    pub fn omnidirectional(wheels: Vec<Wheel>) -> Result<Self> {
        let base = Self::build(BaseKind::Omnidirectional, wheels)?;
        let rank = crate::linalg::numerical_rank("H(0)", &base.h0, BASE_RANK_TOLERANCE)?;
        if rank < 3 {
            return Err(Error::InvalidArgument {
                what: "wheels",
                reason: format!(
                    "H(0) has rank {rank}, not 3: these wheels cannot move the chassis in every planar direction"
                ),
            });
        }
        Ok(base)
    }

    /// Four mecanum wheels in the youBot layout (MR eq. 13.10): wheels 1-4 front-left,
    /// front-right, rear-right, rear-left at (±l, ±w), driving along x_b, rollers at
    /// γ = −π/4, π/4, −π/4, π/4; H(0) = (1/r)[[−l−w, 1, −1], [l+w, 1, 1], [l+w, 1, −1], [−l−w, 1, 1]].
    ///
    /// # Errors
    /// [`Error::InvalidArgument`] unless r, l and w are positive and finite.
    ///
    /// # Example
    /// ```
    /// let base = screwkit::mobile::WheeledBase::mecanum(0.0475, 0.235, 0.15).unwrap();
    /// approx::assert_relative_eq!(base.h0()[(0, 0)], -(0.235 + 0.15) / 0.0475, epsilon = 1e-12);
    /// ```
    pub fn mecanum(r: f64, l: f64, w: f64) -> Result<Self> {
        positive("r", r)?;
        positive("l", l)?;
        positive("w", w)?;
        let q = std::f64::consts::FRAC_PI_4;
        let wheel = |x: f64, y: f64, gamma: f64| Wheel {
            position: [x, y],
            beta: 0.0,
            gamma,
            radius: r,
        };
        Self::omnidirectional(vec![
            wheel(l, w, -q),
            wheel(l, -w, q),
            wheel(-l, -w, -q),
            wheel(-l, w, q),
        ])
    }

    /// Three omniwheels at distance d from the centre, 120° apart, driving tangentially
    /// (MR eq. 13.9): H(0) = (1/r)[[−d, 1, 0], [−d, −1/2, −sin(π/3)], [−d, −1/2, sin(π/3)]].
    ///
    /// # Errors
    /// [`Error::InvalidArgument`] unless r and d are positive and finite.
    ///
    /// # Example
    /// ```
    /// let base = screwkit::mobile::WheeledBase::omni(0.05, 0.2).unwrap();
    /// approx::assert_relative_eq!(base.h0()[(2, 2)], (std::f64::consts::PI / 3.0).sin() / 0.05, epsilon = 1e-12);
    /// ```
    pub fn omni(r: f64, d: f64) -> Result<Self> {
        positive("r", r)?;
        positive("d", d)?;
        let pi = std::f64::consts::PI;
        let wheels = [0.0, 4.0 * pi / 3.0, 2.0 * pi / 3.0]
            .iter()
            .map(|&beta| {
                let a: f64 = beta + pi / 2.0;
                Wheel {
                    position: [d * a.cos(), d * a.sin()],
                    beta,
                    gamma: 0.0,
                    radius: r,
                }
            })
            .collect();
        Self::omnidirectional(wheels)
    }

    /// A diff-drive: conventional wheels of radius r at (0, ±d), left then right (MR §13.3.1);
    /// H(0) = (1/r)[[−d, 1, 0], [d, 1, 0]], F = r[[−1/(2d), 1/(2d)], [1/2, 1/2], [0, 0]]. The
    /// no-sideslip constraint v_by = 0 is not a row of H(0); F respects it.
    ///
    /// # Errors
    /// [`Error::InvalidArgument`] unless r and d are positive and finite.
    ///
    /// # Example
    /// ```
    /// let base = screwkit::mobile::WheeledBase::diff_drive(0.1, 0.25).unwrap();
    /// approx::assert_relative_eq!(base.f()[(0, 1)], 0.1 / (2.0 * 0.25), epsilon = 1e-12);
    /// ```
    pub fn diff_drive(r: f64, d: f64) -> Result<Self> {
        positive("r", r)?;
        positive("d", d)?;
        Self::build(BaseKind::DiffDrive, Self::axle(r, d))
    }

    fn axle(r: f64, d: f64) -> Vec<Wheel> {
        let wheel = |y: f64| Wheel {
            position: [0.0, y],
            beta: 0.0,
            gamma: 0.0,
            radius: r,
        };
        vec![wheel(d), wheel(-d)]
    }

    /// A car-like robot (MR §13.3.1): rear wheels of radius r at (0, ±d) as a diff-drive (so H(0),
    /// F and odometry are the rear axle's), front wheels at distance `wheelbase` steered by
    /// |ψ| ≤ `max_steer` < π/2; [`WheeledBase::car_twist`] gives its body twist.
    ///
    /// # Errors
    /// [`Error::InvalidArgument`] unless r, d and the wheelbase are positive and
    /// 0 < max_steer < π/2.
    ///
    /// # Example
    /// ```
    /// let car = screwkit::mobile::WheeledBase::car(0.3, 0.8, 2.5, 0.6).unwrap();
    /// let v_b = car.car_twist(2.0, 0.3).unwrap();   // 2 m/s with 0.3 rad of steering
    /// approx::assert_relative_eq!(v_b[0], 2.0 * 0.3_f64.tan() / 2.5, epsilon = 1e-12);
    /// ```
    pub fn car(r: f64, d: f64, wheelbase: f64, max_steer: f64) -> Result<Self> {
        positive("r", r)?;
        positive("d", d)?;
        positive("wheelbase", wheelbase)?;
        if !(max_steer > 0.0 && max_steer < std::f64::consts::FRAC_PI_2) {
            return Err(Error::InvalidArgument {
                what: "max_steer",
                reason: format!("must be in (0, π/2), got {max_steer}"),
            });
        }
        Self::build(BaseKind::Car { wheelbase, max_steer }, Self::axle(r, d))
    }

    /// The kind of base.
    #[must_use]
    pub fn kind(&self) -> BaseKind {
        self.kind
    }

    /// The wheels, in the order of the rows of H(0).
    #[must_use]
    pub fn wheels(&self) -> &[Wheel] {
        &self.wheels
    }

    /// The number of wheels m.
    #[must_use]
    pub fn n_wheels(&self) -> usize {
        self.wheels.len()
    }

    /// H(0), m × 3: wheel speeds u = H(0) V_b (MR eq. 13.5).
    #[must_use]
    pub fn h0(&self) -> &DMatrix<f64> {
        &self.h0
    }

    /// F = H(0)⁺, 3 × m: the odometry matrix, V_b = F u (MR §13.4).
    #[must_use]
    pub fn f(&self) -> &DMatrix<f64> {
        &self.f
    }

    /// F₆ = [0; 0; F; 0], 6 × m: the body twist (ω, v) of the chassis in SE(3) from the wheel
    /// speeds (MR §13.5).
    #[must_use]
    pub fn f6(&self) -> DMatrix<f64> {
        let mut f6 = DMatrix::zeros(6, self.n_wheels());
        f6.row_mut(2).copy_from(&self.f.row(0));
        f6.row_mut(3).copy_from(&self.f.row(1));
        f6.row_mut(4).copy_from(&self.f.row(2));
        f6
    }

    /// H(φ) = H(0)·[[1, 0, 0], [0, cos φ, sin φ], [0, −sin φ, cos φ]], m × 3: u = H(φ) q̇ for
    /// q = (φ, x, y) (MR eq. 13.5).
    ///
    /// # Errors
    /// [`Error::NonFinite`] for a NaN or infinite φ.
    ///
    /// # Example
    /// ```
    /// let base = screwkit::mobile::WheeledBase::mecanum(0.0475, 0.235, 0.15).unwrap();
    /// assert_eq!(base.h(0.0).unwrap(), *base.h0());
    /// ```
    pub fn h(&self, phi: f64) -> Result<DMatrix<f64>> {
        crate::ensure_finite("phi", &[phi])?;
        let (s, c) = phi.sin_cos();
        let rot = nalgebra::Matrix3::new(1.0, 0.0, 0.0, 0.0, c, s, 0.0, -s, c);
        let rot = DMatrix::from_iterator(3, 3, rot.iter().copied());
        Ok(&self.h0 * rot)
    }

    /// The body twist V_b = (ω_bz, v_bx, v_by) = (v tan ψ / ℓ, v, 0) of a car driving its rear
    /// axle at speed v with steering angle ψ (MR §13.3.1).
    ///
    /// # Errors
    /// [`Error::InvalidArgument`] for a base that is not a car or |ψ| > max_steer;
    /// [`Error::NonFinite`] for NaN or infinities.
    ///
    /// # Example
    /// ```
    /// let car = screwkit::mobile::WheeledBase::car(0.3, 0.8, 2.5, 0.6).unwrap();
    /// assert_eq!(car.car_twist(1.0, 0.0).unwrap()[1], 1.0);
    /// assert!(car.car_twist(1.0, 0.7).is_err()); // beyond the steering limit
    /// ```
    pub fn car_twist(&self, speed: f64, steer: f64) -> Result<Vector3<f64>> {
        crate::ensure_finite("speed, steer", &[speed, steer])?;
        let BaseKind::Car { wheelbase, max_steer } = self.kind else {
            return Err(Error::InvalidArgument {
                what: "base",
                reason: "car_twist needs a car-like base".to_string(),
            });
        };
        if steer.abs() > max_steer {
            return Err(Error::InvalidArgument {
                what: "steer",
                reason: format!("|ψ| = {} is beyond the steering limit {max_steer}", steer.abs()),
            });
        }
        Ok(Vector3::new(speed * steer.tan() / wheelbase, speed, 0.0))
    }

    /// Odometry: the chassis configuration after the wheels turned by `dtheta` (m values, rad),
    /// for a constant wheel speed over the step (MR §13.4): V_b = F Δθ, integrated exactly on
    /// SE(2): Δq_b = (0, v_bx, v_by) if ω_bz = 0, else
    /// (ω_bz, (v_bx sin ω_bz + v_by(cos ω_bz − 1))/ω_bz, (v_by sin ω_bz + v_bx(1 − cos ω_bz))/ω_bz);
    /// then q ← q + Rot(φ) Δq_b.
    ///
    /// # Errors
    /// [`Error::Shape`] unless `dtheta` has m values; [`Error::NonFinite`] for NaN or infinities.
    ///
    /// # Example
    /// ```
    /// use nalgebra::Vector3;
    /// let base = screwkit::mobile::WheeledBase::mecanum(0.0475, 0.235, 0.15).unwrap();
    /// // All four wheels forward by 1 rad: the chassis moves r = 0.0475 m along x.
    /// let q = base.odometry(&Vector3::zeros(), &[1.0; 4]).unwrap();
    /// approx::assert_relative_eq!(q, Vector3::new(0.0, 0.0475, 0.0), epsilon = 1e-15);
    /// ```
    pub fn odometry(&self, q: &Vector3<f64>, dtheta: &[f64]) -> Result<Vector3<f64>> {
        if dtheta.len() != self.n_wheels() {
            return Err(Error::Shape {
                what: "dtheta",
                expected: format!("({},): one increment per wheel", self.n_wheels()),
                got: format!("({},)", dtheta.len()),
            });
        }
        crate::ensure_finite("q", q.as_slice())?;
        crate::ensure_finite("dtheta", dtheta)?;
        let v_b = &self.f * DVector::from_column_slice(dtheta);
        Ok(integrate_planar_twist(q, &Vector3::new(v_b[0], v_b[1], v_b[2])))
    }
}

/// q ⊕ V_b: the chassis configuration after following the constant body twist
/// V_b = (ω_bz, v_bx, v_by) for unit time from q = (φ, x, y), exactly (MR §13.4).
///
/// # Example
/// ```
/// use nalgebra::Vector3;
/// use screwkit::mobile::integrate_planar_twist;
/// // A quarter circle of radius 1: turning π/2 while moving forward π/2.
/// let h = std::f64::consts::FRAC_PI_2;
/// let q = integrate_planar_twist(&Vector3::zeros(), &Vector3::new(h, h, 0.0));
/// approx::assert_relative_eq!(q, Vector3::new(h, 1.0, 1.0), epsilon = 1e-15);
/// ```
#[must_use]
pub fn integrate_planar_twist(q: &Vector3<f64>, v_b: &Vector3<f64>) -> Vector3<f64> {
    let (w, vx, vy) = (v_b[0], v_b[1], v_b[2]);
    // s = sin ω / ω, k = (1 − cos ω)/ω, by series near 0.
    let (s, k) = if w.abs() < ODOMETRY_SERIES_THRESHOLD {
        (1.0 - w * w / 6.0, w / 2.0 - w * w * w / 24.0)
    } else {
        // 1 − cos ω = 2 sin²(ω/2): no cancellation at small ω.
        (w.sin() / w, 2.0 * (w / 2.0).sin().powi(2) / w)
    };
    let dq_b = Vector3::new(w, vx * s - vy * k, vy * s + vx * k);
    let (sp, cp) = q[0].sin_cos();
    let rot = Matrix3::new(1.0, 0.0, 0.0, 0.0, cp, -sp, 0.0, sp, cp);
    q + rot * dq_b
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn the_youbot_matrices_are_the_books() {
        let (r, l, w) = (0.0475, 0.235, 0.15);
        let base = WheeledBase::mecanum(r, l, w).unwrap();
        let lw = l + w;
        let h0 = DMatrix::from_row_slice(4, 3, &[-lw, 1.0, -1.0, lw, 1.0, 1.0, lw, 1.0, -1.0, -lw, 1.0, 1.0]) / r;
        assert_relative_eq!(*base.h0(), h0, epsilon = 1e-12);
        let f = DMatrix::from_row_slice(
            3,
            4,
            &[
                -1.0 / lw,
                1.0 / lw,
                1.0 / lw,
                -1.0 / lw,
                1.0,
                1.0,
                1.0,
                1.0,
                -1.0,
                1.0,
                -1.0,
                1.0,
            ],
        ) * (r / 4.0);
        assert_relative_eq!(*base.f(), f, epsilon = 1e-12);
    }

    #[test]
    fn three_omniwheels_are_the_books() {
        let (r, d) = (0.05, 0.2);
        let s = (std::f64::consts::PI / 3.0).sin();
        let h0 = DMatrix::from_row_slice(3, 3, &[-d, 1.0, 0.0, -d, -0.5, -s, -d, -0.5, s]) / r;
        assert_relative_eq!(*WheeledBase::omni(r, d).unwrap().h0(), h0, epsilon = 1e-12);
    }

    #[test]
    fn odometry_of_a_turn_in_place_and_a_circle() {
        let base = WheeledBase::diff_drive(0.1, 0.25).unwrap();
        // Left −1 rad, right +1 rad: turn in place by r·2/(2d) = 0.4 rad.
        let q = base.odometry(&Vector3::new(0.1, 1.0, 2.0), &[-1.0, 1.0]).unwrap();
        assert_relative_eq!(q, Vector3::new(0.5, 1.0, 2.0), epsilon = 1e-15);
        // Exact integration: N small steps of a constant twist = one big step.
        let (mut a, v) = (Vector3::new(0.3, -1.0, 0.5), [0.7, 1.9]);
        let b = base.odometry(&a, &v).unwrap();
        for _ in 0..1000 {
            a = base.odometry(&a, &[v[0] / 1000.0, v[1] / 1000.0]).unwrap();
        }
        assert_relative_eq!(a, b, epsilon = 1e-12);
    }

    #[test]
    fn the_series_branch_is_continuous() {
        let pi = std::f64::consts::PI;
        for w in [0.0, 1e-12, 1e-8, 0.999e-6, 1.001e-6, 1e-4, pi - 1e-6, pi] {
            let q = integrate_planar_twist(&Vector3::new(0.2, 0.0, 0.0), &Vector3::new(w, 1.0, 0.5));
            // 1 − cos ω = 2 sin²(ω/2) keeps its digits at small ω, where 1 − cos ω cancels.
            let (s, k) = if w == 0.0 {
                (1.0, 0.0)
            } else {
                (w.sin() / w, 2.0 * (w / 2.0).sin().powi(2) / w)
            };
            let dq = Vector3::new(w, s - 0.5 * k, 0.5 * s + k);
            let (sp, cp) = 0.2_f64.sin_cos();
            let expect = Vector3::new(0.2 + dq[0], cp * dq[1] - sp * dq[2], sp * dq[1] + cp * dq[2]);
            assert_relative_eq!(q, expect, epsilon = 1e-12);
        }
    }

    #[test]
    fn bad_bases_are_refused() {
        assert!(WheeledBase::mecanum(0.0, 1.0, 1.0).is_err());
        assert!(WheeledBase::omni(f64::NAN, 1.0).is_err());
        let w = Wheel {
            position: [0.0, 1.0],
            beta: 0.0,
            gamma: 0.0,
            radius: 0.1,
        };
        assert!(WheeledBase::omnidirectional(vec![w, w, w]).is_err()); // all parallel: rank 1
        assert!(WheeledBase::car(0.3, 0.8, 2.5, 2.0).is_err());
        // An H(0) that overflows is refused (an SVD of infinities would never end).
        assert!(WheeledBase::mecanum(0.05, 1e308, 0.1).is_err());
        let base = WheeledBase::diff_drive(0.1, 0.2).unwrap();
        assert!(matches!(
            base.odometry(&Vector3::zeros(), &[1.0]),
            Err(Error::Shape { .. })
        ));
        assert!(base.car_twist(1.0, 0.1).is_err());
    }
}
