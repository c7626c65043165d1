//! Lie brackets of vector fields and the Lie algebra rank test for driftless systems (MR §13.3.2).
//!
//! Vector fields are closures `q ↦ g(q)`; their derivatives are taken by central finite differences
//! along the direction of the other field, so a bracket costs four evaluations of the fields
//! (plus the two at `q`) whatever the dimension.
//!
//! # Accuracy
//! A central difference with step h has truncation error O(h²) and rounding error O(ε/h), with
//! ε = 2⁻⁵² the machine epsilon. A bracket nested d times differentiates d times, so its rounding
//! error grows as ε/hᵈ; the step [`bracket_step`] = ε^{1/(d+2)}·max(1, ‖q‖∞) balances the two and
//! leaves a relative error of about ε^{2/(d+2)}: ≈ 5e-11 for [g₁, g₂], ≈ 1.5e-8 for
//! [g₁, [g₁, g₂]], ≈ 5e-7 at depth 3 (for fields whose derivatives are of order one).

use crate::error::{Error, Result};
use crate::linalg::numerical_rank;
use nalgebra::{DMatrix, DVector};

/// A vector field on ℝⁿ, g: q ↦ g(q) (the callable may fail, e.g. when it is a Python function).
pub trait VectorField: Fn(&[f64]) -> Result<DVector<f64>> {}
impl<F: Fn(&[f64]) -> Result<DVector<f64>>> VectorField for F {}

/// Default relative tolerance on singular values for [`lie_algebra_rank`]: a direction counts
/// when its singular value exceeds this times the largest one (or times 1, if that is smaller).
/// Chosen above the finite-difference error of depth-3 brackets (≈ 5e-7).
pub const LIE_RANK_TOLERANCE: f64 = 1e-5;

/// The deepest bracket [`lie_algebra_rank`] evaluates: beyond it finite differences of finite
/// differences lose more digits than [`LIE_RANK_TOLERANCE`] allows.
pub const LIE_MAX_DEPTH: usize = 3;

/// The finite-difference step for a bracket nested `depth` times (depth 1 is [g₁, g₂]) at a point
/// whose largest coordinate is `scale`: ε^{1/(depth+2)}·max(1, scale), the step that balances
/// truncation and rounding errors (see the module docs).
///
/// # Example
/// ```
/// let h = screwkit::mobile::bracket_step(1, 0.0);
/// assert!((h - f64::EPSILON.cbrt()).abs() < 1e-18);
/// ```
#[must_use]
pub fn bracket_step(depth: usize, scale: f64) -> f64 {
    let d = i32::try_from(depth.max(1)).unwrap_or(i32::MAX);
    f64::EPSILON.powf(1.0 / f64::from(d + 2)) * scale.max(1.0)
}

fn evaluate(what: &'static str, g: &dyn VectorField, q: &[f64]) -> Result<DVector<f64>> {
    let v = g(q)?;
    if v.len() != q.len() {
        return Err(Error::Shape {
            what,
            expected: format!(
                "({},): a vector field on the {}-dimensional configuration space",
                q.len(),
                q.len()
            ),
            got: format!("({},)", v.len()),
        });
    }
    crate::ensure_finite(what, v.as_slice())?;
    Ok(v)
}

fn check_point(q: &[f64]) -> Result<()> {
    if q.is_empty() {
        return Err(Error::Shape {
            what: "q",
            expected: "(n,) with n ≥ 1".to_string(),
            got: "(0,)".to_string(),
        });
    }
    crate::ensure_finite("q", q)
}

/// (∂g/∂q)·d at q by a central difference along d: ‖d‖·(g(q + hd̂) − g(q − hd̂))/(2h).
fn directional(
    what: &'static str,
    g: &dyn Fn(&[f64]) -> Result<DVector<f64>>,
    q: &[f64],
    d: &DVector<f64>,
    h: f64,
) -> Result<DVector<f64>> {
    let norm = d.norm();
    if norm == 0.0 {
        return Ok(DVector::zeros(q.len()));
    }
    let plus: Vec<f64> = q.iter().zip(d.iter()).map(|(x, di)| x + h * di / norm).collect();
    let minus: Vec<f64> = q.iter().zip(d.iter()).map(|(x, di)| x - h * di / norm).collect();
    let (gp, gm) = (g(&plus)?, g(&minus)?);
    if gp.len() != q.len() || gm.len() != q.len() {
        return Err(Error::Shape {
            what,
            expected: format!("({},)", q.len()),
            got: format!("({},)", gp.len().max(gm.len())),
        });
    }
    Ok((gp - gm) * (norm / (2.0 * h)))
}

/// [a, b](q) = (∂b/∂q) a(q) − (∂a/∂q) b(q) with step h, from the fields and their values at q.
fn bracket_with(
    a: &dyn Fn(&[f64]) -> Result<DVector<f64>>,
    b: &dyn Fn(&[f64]) -> Result<DVector<f64>>,
    q: &[f64],
    h: f64,
) -> Result<DVector<f64>> {
    let (va, vb) = (a(q)?, b(q)?);
    if va.len() != q.len() || vb.len() != q.len() {
        return Err(Error::Shape {
            what: "vector field",
            expected: format!("({},)", q.len()),
            got: format!("({},)", if va.len() == q.len() { vb.len() } else { va.len() }),
        });
    }
    Ok(directional("vector field", b, q, &va, h)? - directional("vector field", a, q, &vb, h)?)
}

/// The Lie bracket \[g₁, g₂\](q) = (∂g₂/∂q) g₁ − (∂g₁/∂q) g₂ (MR §13.3.2) of two vector
/// fields on ℝⁿ at q, with derivatives by central finite differences of step `step`
/// (relative to max(1, ‖q‖∞); pass [`bracket_step`]`(1, 0.0)` ≈ 6.1e-6 for a relative error of
/// about 1e-10).
///
/// Shapes: q (n,), each field returns (n,), the result (n,).
///
/// # Errors
/// [`Error::Shape`] for an empty q or a field that does not return n values;
/// [`Error::NonFinite`] for NaN in q or a field's value; [`Error::InvalidArgument`] for a step that
/// is not positive and finite; any error a field returns.
///
/// # Example
/// ```
/// use nalgebra::DVector;
/// use screwkit::mobile::{bracket_step, lie_bracket};
/// // The unicycle, q = (φ, x, y): driving g₁ = (0, cos φ, sin φ), turning g₂ = (1, 0, 0).
/// let g1 = |q: &[f64]| Ok(DVector::from_vec(vec![0.0, q[0].cos(), q[0].sin()]));
/// let g2 = |_: &[f64]| Ok(DVector::from_vec(vec![1.0, 0.0, 0.0]));
/// let b = lie_bracket(&g1, &g2, &[0.3, 1.0, 2.0], bracket_step(1, 0.0)).unwrap();
/// // [g₁, g₂] = (0, sin φ, −cos φ): sideways, the direction neither field has.
/// approx::assert_relative_eq!(b, DVector::from_vec(vec![0.0, 0.3_f64.sin(), -0.3_f64.cos()]), epsilon = 1e-9);
/// ```
pub fn lie_bracket(g1: &dyn VectorField, g2: &dyn VectorField, q: &[f64], step: f64) -> Result<DVector<f64>> {
    check_point(q)?;
    if !(step.is_finite() && step > 0.0) {
        return Err(Error::InvalidArgument {
            what: "step",
            reason: format!("the finite-difference step must be positive and finite, got {step}"),
        });
    }
    let scale = q.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    let a = |x: &[f64]| evaluate("g1", g1, x);
    let b = |x: &[f64]| evaluate("g2", g2, x);
    bracket_with(&a, &b, q, step * scale.max(1.0))
}

/// The result of [`lie_algebra_rank`]: the dimension of the Lie algebra spanned at q.
#[derive(Debug, Clone, PartialEq)]
pub struct LieRank {
    /// The dimension n of the configuration space.
    pub n: usize,
    /// The rank of the fields and their brackets up to the depth reached.
    pub rank: usize,
    /// The rank after the fields alone (index 0), then after brackets of depth 1, 2, ….
    pub rank_by_depth: Vec<usize>,
    /// The fields and brackets that added a direction, evaluated at q, as columns (n × rank), in
    /// the order fields, depth 1, ….
    pub vectors: DMatrix<f64>,
}

impl LieRank {
    /// Whether the rank is n: the driftless system q̇ = G(q)u is small-time locally controllable
    /// at q (Chow's theorem, MR §13.3.2).
    #[must_use]
    pub fn controllable(&self) -> bool {
        self.rank == self.n
    }
}

/// Appends `v` to `columns` if it raises their numerical rank; says whether it did.
fn adds_direction(columns: &mut Vec<DVector<f64>>, v: DVector<f64>, rank: &mut usize, tol: f64) -> Result<bool> {
    columns.push(v);
    let r = numerical_rank("Lie bracket", &DMatrix::from_columns(columns), tol)?;
    if r > *rank {
        *rank = r;
        Ok(true)
    } else {
        columns.pop();
        Ok(false)
    }
}

/// Evaluates the bracket word [g_{w₀}, [g_{w₁}, … g_{w_last}]] at q with step h.
fn eval_word(fields: &[&dyn VectorField], word: &[usize], q: &[f64], h: f64) -> Result<DVector<f64>> {
    if word.len() == 1 {
        return evaluate("vector field", fields[word[0]], q);
    }
    let head = |x: &[f64]| evaluate("vector field", fields[word[0]], x);
    let tail = |x: &[f64]| eval_word(fields, &word[1..], x, h);
    bracket_with(&head, &tail, q, h)
}

/// The Lie algebra rank test for the driftless system q̇ = Σ gᵢ(q)uᵢ (MR §13.3.2): the rank at q of
/// the fields gᵢ and their iterated brackets [gᵢ, gⱼ], [gᵢ, [gⱼ, g_k]], … up to `max_depth`
/// nested brackets (at most [`LIE_MAX_DEPTH`]), stopping as soon as the rank is n or a depth adds
/// nothing (then no deeper bracket can). Rank n means
/// the system is small-time locally controllable at q (Chow's theorem).
///
/// Only brackets that add a new direction at q are bracketed again: if h = Σ cₖ hₖ near q then
/// [g, h] = Σ cₖ[g, hₖ] + (L_g cₖ) hₖ adds nothing new. This is exact where the rank of the
/// brackets is constant near q (a generic q), and keeps the work at most (fields × n) brackets per
/// depth.
///
/// Brackets of depth d use the step [`bracket_step`]`(d, ‖q‖∞)`; see the module docs for the
/// accuracy. `tol` is relative to the largest singular value ([`LIE_RANK_TOLERANCE`] by default).
///
/// # Errors
/// [`Error::InvalidArgument`] for no fields, `max_depth` above [`LIE_MAX_DEPTH`] or a bad `tol`;
/// the errors of [`lie_bracket`].
///
/// # Example
/// ```
/// use nalgebra::DVector;
/// use screwkit::mobile::{lie_algebra_rank, VectorField, LIE_RANK_TOLERANCE};
/// let drive = |q: &[f64]| Ok(DVector::from_vec(vec![0.0, q[0].cos(), q[0].sin()]));
/// let turn = |_: &[f64]| Ok(DVector::from_vec(vec![1.0, 0.0, 0.0]));
/// let fields: [&dyn VectorField; 2] = [&drive, &turn];
/// let r = lie_algebra_rank(&fields, &[0.0, 0.0, 0.0], 2, LIE_RANK_TOLERANCE).unwrap();
/// assert!(r.controllable());
/// assert_eq!(r.rank_by_depth, vec![2, 3]);
/// ```
pub fn lie_algebra_rank(fields: &[&dyn VectorField], q: &[f64], max_depth: usize, tol: f64) -> Result<LieRank> {
    check_point(q)?;
    if fields.is_empty() {
        return Err(Error::InvalidArgument {
            what: "fields",
            reason: "at least one vector field is needed".to_string(),
        });
    }
    if max_depth > LIE_MAX_DEPTH {
        return Err(Error::InvalidArgument {
            what: "depth",
            reason: format!(
                "at most {LIE_MAX_DEPTH} nested brackets (finite differences lose accuracy beyond), got {max_depth}"
            ),
        });
    }
    if !(tol.is_finite() && tol >= 0.0) {
        return Err(Error::InvalidArgument {
            what: "tol",
            reason: format!("must be finite and non-negative, got {tol}"),
        });
    }
    let n = q.len();
    let scale = q.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    let mut columns: Vec<DVector<f64>> = Vec::new();
    let mut rank = 0;
    // The words of the previous depth that added a direction; only they are bracketed further.
    let mut tails: Vec<Vec<usize>> = Vec::new();
    for i in 0..fields.len() {
        let v = eval_word(fields, &[i], q, 1.0)?;
        if adds_direction(&mut columns, v, &mut rank, tol)? {
            tails.push(vec![i]);
        }
    }
    let mut rank_by_depth = vec![rank];
    for depth in 1..=max_depth {
        if rank == n || tails.is_empty() {
            break;
        }
        let h = bracket_step(depth, scale);
        let mut next = Vec::new();
        'heads: for i in 0..fields.len() {
            for w in &tails {
                if w.len() == 1 && w[0] == i {
                    continue; // [gᵢ, gᵢ] = 0
                }
                let mut word = vec![i];
                word.extend_from_slice(w);
                let v = eval_word(fields, &word, q, h)?;
                if adds_direction(&mut columns, v, &mut rank, tol)? {
                    next.push(word);
                }
                if rank == n {
                    break 'heads;
                }
            }
        }
        tails = next;
        rank_by_depth.push(rank);
    }
    Ok(LieRank {
        n,
        rank,
        rank_by_depth,
        // from_columns needs at least one column: fields that all vanish at q give none.
        vectors: if columns.is_empty() {
            DMatrix::zeros(n, 0)
        } else {
            DMatrix::from_columns(&columns)
        },
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn v(x: &[f64]) -> DVector<f64> {
        DVector::from_column_slice(x)
    }

    #[test]
    fn the_unicycle_bracket_is_exact_to_1e_9() {
        let g1 = |q: &[f64]| Ok(v(&[0.0, q[0].cos(), q[0].sin()]));
        let g2 = |_: &[f64]| Ok(v(&[1.0, 0.0, 0.0]));
        for phi in [0.0, 0.7, -2.0, 3.0] {
            let b = lie_bracket(&g1, &g2, &[phi, 5.0, -3.0], bracket_step(1, 0.0)).unwrap();
            assert_relative_eq!(b, v(&[0.0, phi.sin(), -phi.cos()]), epsilon = 1e-9);
        }
    }

    #[test]
    fn a_bracket_is_antisymmetric_and_linear_fields_give_the_commutator() {
        // Linear fields g(q) = A q: [g₁, g₂] = (A₂A₁ − A₁A₂) q.
        let a1 = DMatrix::from_row_slice(3, 3, &[0.0, 1.0, 2.0, -1.0, 0.5, 0.0, 3.0, 0.0, 1.0]);
        let a2 = DMatrix::from_row_slice(3, 3, &[1.0, 0.0, 0.0, 2.0, -1.0, 1.0, 0.0, 4.0, 0.0]);
        let g1 = |q: &[f64]| Ok(&a1 * v(q));
        let g2 = |q: &[f64]| Ok(&a2 * v(q));
        let q = [0.3, -1.2, 2.0];
        let b12 = lie_bracket(&g1, &g2, &q, bracket_step(1, 0.0)).unwrap();
        let b21 = lie_bracket(&g2, &g1, &q, bracket_step(1, 0.0)).unwrap();
        assert_relative_eq!(b12, (&a2 * &a1 - &a1 * &a2) * v(&q), epsilon = 1e-8);
        assert_relative_eq!(b12, -b21, epsilon = 1e-12);
    }

    #[test]
    fn the_car_needs_depth_two() {
        // q = (φ, x, y, ψ): drive g₁ = (tan ψ / ℓ, cos φ, sin φ, 0), steer g₂ = (0, 0, 0, 1).
        let l = 2.5;
        let g1 = move |q: &[f64]| Ok(v(&[q[3].tan() / l, q[0].cos(), q[0].sin(), 0.0]));
        let g2 = |_: &[f64]| Ok(v(&[0.0, 0.0, 0.0, 1.0]));
        let fields: [&dyn VectorField; 2] = [&g1, &g2];
        let r = lie_algebra_rank(&fields, &[0.4, 1.0, 2.0, 0.2], 3, LIE_RANK_TOLERANCE).unwrap();
        assert_eq!(r.rank_by_depth, vec![2, 3, 4]);
        assert!(r.controllable());
    }

    #[test]
    fn bad_input_is_refused() {
        let g = |q: &[f64]| Ok(v(&q[..1]));
        assert!(matches!(
            lie_bracket(&g, &g, &[1.0, 2.0], 1e-6),
            Err(Error::Shape { .. })
        ));
        let f = |q: &[f64]| Ok(v(q));
        assert!(matches!(
            lie_bracket(&f, &f, &[f64::NAN], 1e-6),
            Err(Error::NonFinite { .. })
        ));
        assert!(matches!(
            lie_bracket(&f, &f, &[1.0], 0.0),
            Err(Error::InvalidArgument { .. })
        ));
        let fields: [&dyn VectorField; 1] = [&f];
        assert!(lie_algebra_rank(&fields, &[1.0], 9, 1e-5).is_err());
        assert!(lie_algebra_rank(&[], &[1.0], 1, 1e-5).is_err());
        // Fields that vanish at q span nothing (and no bracket is taken).
        let r = lie_algebra_rank(&fields, &[0.0], 2, 1e-5).unwrap();
        assert_eq!((r.rank, r.vectors.shape()), (0, (1, 0)));
    }
}
