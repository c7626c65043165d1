//! Chapter 2: configuration space of mechanisms — the joint catalogue, Grübler's formula for the
//! degrees of freedom (MR §2.2), and Pfaffian velocity constraints A(q) q̇ = 0, holonomic or not
//! (MR §2.4).

use crate::error::{Error, Result};
use crate::linalg::numerical_rank;
use crate::mobile::{lie_algebra_rank, LieRank, VectorField};
use nalgebra::{DMatrix, DVector};

/// Planar (m = 3) or spatial (m = 6) mechanisms: the degrees of freedom of one free rigid body.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Space {
    /// Bodies moving in a plane: m = 3.
    Planar,
    /// Bodies moving in space: m = 6.
    Spatial,
}

impl Space {
    /// m, the freedoms of a rigid body: 3 in the plane, 6 in space.
    #[must_use]
    pub fn m(self) -> usize {
        match self {
            Space::Planar => 3,
            Space::Spatial => 6,
        }
    }
}

/// The joints of MR Table 2.1, with their freedoms f and the constraints c = m − f they impose.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum JointType {
    /// Revolute (R): 1 freedom.
    Revolute,
    /// Prismatic (P): 1 freedom.
    Prismatic,
    /// Helical (H): 1 freedom, spatial only.
    Helical,
    /// Cylindrical (C): 2 freedoms, spatial only.
    Cylindrical,
    /// Universal (U): 2 freedoms, spatial only.
    Universal,
    /// Spherical (S): 3 freedoms, spatial only.
    Spherical,
}

impl JointType {
    /// Every joint of the catalogue, in the order R, P, H, C, U, S.
    pub const ALL: [JointType; 6] = [
        JointType::Revolute,
        JointType::Prismatic,
        JointType::Helical,
        JointType::Cylindrical,
        JointType::Universal,
        JointType::Spherical,
    ];

    /// The joint for its letter (R, P, H, C, U, S; either case).
    ///
    /// # Errors
    /// [`Error::InvalidArgument`] for any other letter.
    ///
    /// # Example
    /// ```
    /// use screwkit::mechanisms::JointType;
    /// assert_eq!(JointType::from_letter('u').unwrap(), JointType::Universal);
    /// ```
    pub fn from_letter(letter: char) -> Result<Self> {
        Ok(match letter.to_ascii_uppercase() {
            'R' => JointType::Revolute,
            'P' => JointType::Prismatic,
            'H' => JointType::Helical,
            'C' => JointType::Cylindrical,
            'U' => JointType::Universal,
            'S' => JointType::Spherical,
            _ => {
                return Err(Error::InvalidArgument {
                    what: "joints",
                    reason: format!("unknown joint letter {letter:?}: expected one of R, P, H, C, U, S"),
                })
            }
        })
    }

    /// The joint's letter.
    #[must_use]
    pub fn letter(self) -> char {
        match self {
            JointType::Revolute => 'R',
            JointType::Prismatic => 'P',
            JointType::Helical => 'H',
            JointType::Cylindrical => 'C',
            JointType::Universal => 'U',
            JointType::Spherical => 'S',
        }
    }

    /// The freedoms f of the joint (MR Table 2.1).
    #[must_use]
    pub fn freedoms(self) -> usize {
        match self {
            JointType::Revolute | JointType::Prismatic | JointType::Helical => 1,
            JointType::Cylindrical | JointType::Universal => 2,
            JointType::Spherical => 3,
        }
    }

    /// The constraints c = m − f between the two bodies it joins (MR Table 2.1); `None` in the
    /// plane for H, C, U and S, which have no planar version.
    ///
    /// # Example
    /// ```
    /// use screwkit::mechanisms::{JointType, Space};
    /// assert_eq!(JointType::Revolute.constraints(Space::Planar), Some(2));
    /// assert_eq!(JointType::Spherical.constraints(Space::Spatial), Some(3));
    /// assert_eq!(JointType::Spherical.constraints(Space::Planar), None);
    /// ```
    #[must_use]
    pub fn constraints(self, space: Space) -> Option<usize> {
        match (space, self) {
            (Space::Planar, JointType::Revolute | JointType::Prismatic) => Some(2),
            (Space::Planar, _) => None,
            (Space::Spatial, j) => Some(6 - j.freedoms()),
        }
    }
}

/// The result of Grübler's formula. It is the mechanism's true degrees of freedom only when the
/// joint constraints are independent; dependent constraints (an overconstrained mechanism, or a
/// special geometry such as parallel links of equal length) give a true dof above `dof`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Mobility {
    /// dof = m(N − 1 − J) + Σ fᵢ; negative for a structure with redundant constraints.
    pub dof: i64,
    /// m: 3 (planar) or 6 (spatial).
    pub m: usize,
    /// N, the links, counting the ground.
    pub n_links: usize,
    /// J, the joints.
    pub n_joints: usize,
    /// Σ fᵢ, the joints' freedoms.
    pub freedoms: usize,
}

/// Grübler's formula (MR eq. 2.4): dof = m(N − 1 − J) + Σᵢ fᵢ for N links (counting the ground) and
/// J joints of fᵢ freedoms, m = 3 planar or 6 spatial. Valid only when the constraints the joints
/// impose are independent (see [`Mobility`]).
///
/// Each fᵢ must be between 1 and m − 1: a joint with no freedom welds two links into one, and one
/// with m freedoms constrains nothing.
///
/// # Errors
/// [`Error::InvalidArgument`] for N = 0 or a freedom out of range.
///
/// # Example
/// ```
/// use screwkit::mechanisms::{dof, Space};
/// // A four-bar linkage: four links (with the ground), four revolute joints.
/// assert_eq!(dof(4, &[1, 1, 1, 1], Space::Planar).unwrap().dof, 1);
/// ```
pub fn dof(n_links: usize, freedoms: &[usize], space: Space) -> Result<Mobility> {
    let m = space.m();
    if n_links == 0 {
        return Err(Error::InvalidArgument {
            what: "n_links",
            reason: "N counts the ground, so it is at least 1".to_string(),
        });
    }
    if let Some((i, f)) = freedoms.iter().enumerate().find(|(_, &f)| f == 0 || f >= m) {
        return Err(Error::InvalidArgument {
            what: "joints",
            reason: format!(
                "joint {i} has {f} freedoms; a {space:?} joint has 1 to {} of them",
                m - 1
            ),
        });
    }
    let count = |x: usize| i64::try_from(x).unwrap_or(i64::MAX / 8);
    let sum: usize = freedoms.iter().sum();
    Ok(Mobility {
        dof: count(m) * (count(n_links) - 1 - count(freedoms.len())) + count(sum),
        m,
        n_links,
        n_joints: freedoms.len(),
        freedoms: sum,
    })
}

/// Grübler's formula for joints of the catalogue (MR Table 2.1 and eq. 2.4).
///
/// # Errors
/// [`Error::InvalidArgument`] for N = 0 or a spatial-only joint (H, C, U, S) in a planar
/// mechanism.
///
/// # Example
/// ```
/// use screwkit::mechanisms::{dof_of_joints, JointType, Space};
/// // The Stewart-Gough platform: 14 links, 6 UPS legs (MR Example 2.5).
/// let legs: Vec<JointType> = "UPS".repeat(6).chars().map(|c| JointType::from_letter(c).unwrap()).collect();
/// assert_eq!(dof_of_joints(14, &legs, Space::Spatial).unwrap().dof, 6);
/// ```
pub fn dof_of_joints(n_links: usize, joints: &[JointType], space: Space) -> Result<Mobility> {
    if let Some((i, j)) = joints.iter().enumerate().find(|(_, j)| j.constraints(space).is_none()) {
        return Err(Error::InvalidArgument {
            what: "joints",
            reason: format!(
                "joint {i} ({}) has no planar version; only R and P joints are planar",
                j.letter()
            ),
        });
    }
    let freedoms: Vec<usize> = joints.iter().map(|j| j.freedoms()).collect();
    dof(n_links, &freedoms, space)
}

/// The classification of Pfaffian constraints A(q) q̇ = 0 at a configuration (MR §2.4).
#[derive(Debug, Clone, PartialEq)]
pub struct PfaffianClass {
    /// The dimension n of the configuration space.
    pub n: usize,
    /// The number k of independent constraints: the rank of A(q).
    pub constraints: usize,
    /// How many of them are holonomic (integrable to constraints on q): n minus the dimension of
    /// the Lie algebra generated by the null-space vector fields.
    pub holonomic: usize,
    /// How many are nonholonomic (constraints on velocities only): `constraints − holonomic`.
    pub nonholonomic: usize,
    /// The rank test of the null-space fields and their brackets (empty when k = n).
    pub lie: Option<LieRank>,
}

/// Unit vectors spanning the row space of `a` (n × r), the right singular vectors of its r largest
/// singular values.
fn row_space(a: &DMatrix<f64>, r: usize) -> Result<DMatrix<f64>> {
    let n = a.ncols();
    // Zero rows make the thin SVD return all n right singular vectors.
    let mut padded = DMatrix::zeros(a.nrows().max(n), n);
    padded.rows_mut(0, a.nrows()).copy_from(a);
    let svd = crate::linalg::svd("A", &padded, false, true)?;
    let Some(v_t) = svd.v_t else {
        return Ok(DMatrix::zeros(n, r)); // not reached: v_t was asked for
    };
    let mut order: Vec<usize> = (0..svd.singular_values.len()).collect();
    order.sort_by(|&i, &j| svd.singular_values[j].total_cmp(&svd.singular_values[i]));
    Ok(
        DMatrix::from_columns(&order.iter().map(|&i| v_t.row(i).transpose()).collect::<Vec<_>>())
            .columns(0, r)
            .into_owned(),
    )
}

/// Tells holonomic from nonholonomic Pfaffian constraints A(q) q̇ = 0 at q (MR §2.4, §13.3.2).
///
/// The velocities the constraints allow near q are spanned by the smooth vector fields
/// gⱼ(q') = (I − A(q')⁺A(q')) nⱼ, nⱼ a basis of the null space of A(q); the constraints are all
/// holonomic exactly when these fields are closed under the Lie bracket (Frobenius), and the
/// number of holonomic ones is n minus the rank of the Lie algebra they generate, found by
/// [`lie_algebra_rank`] up to `max_depth` nested brackets (finite differences; see
/// [`crate::mobile::lie_bracket`] for the accuracy). Ranks use the relative tolerance `tol`.
/// The answer holds near q, where the rank of A is constant.
///
/// # Errors
/// [`Error::Shape`] unless A(q) has n = q.len() columns; [`Error::NonFinite`] for NaN in q or
/// A; the errors of [`lie_algebra_rank`].
///
/// # Example
/// ```
/// use nalgebra::DMatrix;
/// use screwkit::mechanisms::classify_pfaffian;
/// use screwkit::mobile::LIE_RANK_TOLERANCE;
/// // The rolling coin / unicycle, q = (φ, x, y): no sideways velocity, ẋ sin φ − ẏ cos φ = 0.
/// let a = |q: &[f64]| Ok(DMatrix::from_row_slice(1, 3, &[0.0, q[0].sin(), -q[0].cos()]));
/// let c = classify_pfaffian(&a, &[0.3, 0.0, 0.0], 2, LIE_RANK_TOLERANCE).unwrap();
/// assert_eq!((c.constraints, c.holonomic, c.nonholonomic), (1, 0, 1));
/// ```
pub fn classify_pfaffian(
    a: &dyn Fn(&[f64]) -> Result<DMatrix<f64>>,
    q: &[f64],
    max_depth: usize,
    tol: f64,
) -> Result<PfaffianClass> {
    let n = q.len();
    if n == 0 {
        return Err(Error::Shape {
            what: "q",
            expected: "(n,) with n ≥ 1".to_string(),
            got: "(0,)".to_string(),
        });
    }
    crate::ensure_finite("q", q)?;
    if !(tol.is_finite() && tol >= 0.0) {
        return Err(Error::InvalidArgument {
            what: "tol",
            reason: format!("must be finite and non-negative, got {tol}"),
        });
    }
    let eval = |x: &[f64]| -> Result<DMatrix<f64>> {
        let m = a(x)?;
        if m.ncols() != n {
            return Err(Error::Shape {
                what: "A",
                expected: format!("(k, {n}): one column per coordinate of q"),
                got: format!("({}, {})", m.nrows(), m.ncols()),
            });
        }
        crate::ensure_finite("A", m.as_slice())?;
        Ok(m)
    };
    let a0 = eval(q)?;
    let r = numerical_rank("A", &a0.transpose(), tol)?;
    if r == n {
        return Ok(PfaffianClass {
            n,
            constraints: r,
            holonomic: n,
            nonholonomic: 0,
            lie: None,
        });
    }
    let basis = row_space(&a0, n)?;
    let nulls: Vec<DVector<f64>> = (r..n).map(|j| basis.column(j).into_owned()).collect();
    let eval = &eval;
    let fields: Vec<Box<dyn VectorField + '_>> = nulls
        .into_iter()
        .map(|nj| {
            let f = move |x: &[f64]| -> Result<DVector<f64>> {
                let rows = row_space(&eval(x)?, r)?;
                Ok(&nj - &rows * (rows.transpose() * &nj))
            };
            Box::new(f) as Box<dyn VectorField + '_>
        })
        .collect();
    let refs: Vec<&dyn VectorField> = fields.iter().map(AsRef::as_ref).collect();
    let lie = lie_algebra_rank(&refs, q, max_depth, tol)?;
    let holonomic = n - lie.rank;
    Ok(PfaffianClass {
        n,
        constraints: r,
        holonomic,
        nonholonomic: r.saturating_sub(holonomic),
        lie: Some(lie),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mobile::LIE_RANK_TOLERANCE;

    fn letters(s: &str) -> Vec<JointType> {
        s.chars().map(|c| JointType::from_letter(c).unwrap()).collect()
    }

    #[test]
    fn the_books_examples() {
        let planar = |n, j: &str| dof_of_joints(n, &letters(j), Space::Planar).unwrap().dof;
        let spatial = |n, j: &str| dof_of_joints(n, &letters(j), Space::Spatial).unwrap().dof;
        assert_eq!(planar(4, "RRRR"), 1); // four-bar
        assert_eq!(planar(4, "RRRP"), 1); // slider-crank
        assert_eq!(planar(5, "RRRRR"), 2); // five-bar
        assert_eq!(spatial(14, &"UPS".repeat(6)), 6); // Stewart-Gough, 6×UPS
        assert_eq!(spatial(14, &"SPS".repeat(6)), 12); // 6×SPS: six legs spin freely
        assert_eq!(spatial(17, &"RRRSSSS".repeat(3)), 15); // Delta
                                                           // Overconstrained: a parallelogram with a fifth link, and the four-bar counted as spatial.
        assert_eq!(planar(5, "RRRRRR"), 0);
        assert_eq!(spatial(4, "RRRR"), -2);
    }

    #[test]
    fn bad_joints_are_refused() {
        assert!(dof(0, &[], Space::Planar).is_err());
        assert!(dof(3, &[3], Space::Planar).is_err());
        assert!(dof(3, &[0], Space::Spatial).is_err());
        assert!(dof_of_joints(3, &letters("RS"), Space::Planar).is_err());
        assert!(JointType::from_letter('X').is_err());
    }

    #[test]
    fn a_holonomic_and_a_nonholonomic_constraint_together() {
        // q = (φ, x, y, z): rolling without sideslip (nonholonomic) and ż = 0 (holonomic).
        let a = |q: &[f64]| {
            Ok(DMatrix::from_row_slice(
                2,
                4,
                &[0.0, q[0].sin(), -q[0].cos(), 0.0, 0.0, 0.0, 0.0, 1.0],
            ))
        };
        let c = classify_pfaffian(&a, &[0.4, 1.0, -1.0, 0.5], 3, LIE_RANK_TOLERANCE).unwrap();
        assert_eq!((c.constraints, c.holonomic, c.nonholonomic), (2, 1, 1));
        // Staying on a sphere: x ẋ + y ẏ + z ż = 0 is holonomic.
        let s = |q: &[f64]| Ok(DMatrix::from_row_slice(1, 3, q));
        let c = classify_pfaffian(&s, &[0.3, -0.5, 0.8], 3, LIE_RANK_TOLERANCE).unwrap();
        assert_eq!((c.constraints, c.holonomic, c.nonholonomic), (1, 1, 0));
    }
}
