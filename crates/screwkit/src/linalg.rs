//! General linear algebra the chapters share: an SVD that always ends, and numerical rank.
//! (Chapter 2's Pfaffian constraints and Chapter 13's Lie-algebra rank test both use them.)

use crate::error::{Error, Result};
use nalgebra::DMatrix;

/// The most sweeps [`svd`] allows before it gives up (nalgebra's own default is unbounded).
pub(crate) const SVD_MAX_ITERATIONS: usize = 1000;

/// The SVD of `m`, refusing NaN and infinities and bounded in iterations, so that it always ends.
///
/// # Errors
/// [`Error::NonFinite`] for NaN or infinities; [`Error::InvalidArgument`] if it does not converge.
pub(crate) fn svd(
    what: &'static str,
    m: &DMatrix<f64>,
    u: bool,
    v: bool,
) -> Result<nalgebra::linalg::SVD<f64, nalgebra::Dyn, nalgebra::Dyn>> {
    crate::ensure_finite(what, m.as_slice())?;
    nalgebra::linalg::SVD::try_new(m.clone(), u, v, f64::EPSILON, SVD_MAX_ITERATIONS).ok_or_else(|| {
        Error::InvalidArgument {
            what,
            reason: format!(
                "the SVD did not converge in {SVD_MAX_ITERATIONS} iterations (entries of extreme magnitude?)"
            ),
        }
    })
}

/// The numerical rank of the columns of `m`: singular values above `tol`·max(1, σ_max).
///
/// # Errors
/// [`Error::NonFinite`] (naming `what`) for NaN or infinities, on which the SVD would not end.
pub(crate) fn numerical_rank(what: &'static str, m: &DMatrix<f64>, tol: f64) -> Result<usize> {
    if m.ncols() == 0 || m.nrows() == 0 {
        return Ok(0);
    }
    let s = svd(what, m, false, false)?.singular_values;
    let max = s.iter().fold(0.0_f64, |a, &b| a.max(b));
    Ok(s.iter().filter(|&&x| x > tol * max.max(1.0)).count())
}

/// The inverse of a symmetric positive-definite n × n matrix `a` (row-major) into `inverse`, by
/// its Cholesky factor L (L Lᵀ = a), formed in `l` (n² of scratch): L⁻¹ by forward substitution
/// in place, then a⁻¹ = L⁻ᵀ L⁻¹. `false`, with `inverse` unspecified, when a pivot is not
/// positive (a not positive definite to rounding). Nothing is allocated.
pub(crate) fn spd_inverse_into(a: &[f64], n: usize, l: &mut [f64], inverse: &mut [f64]) -> bool {
    // L, row by row (the lower triangle of `l`).
    for i in 0..n {
        for j in 0..=i {
            let mut s = a[i * n + j];
            for k in 0..j {
                s -= l[i * n + k] * l[j * n + k];
            }
            if i == j {
                if s.is_nan() || s <= 0.0 {
                    return false;
                }
                l[i * n + i] = s.sqrt();
            } else {
                l[i * n + j] = s / l[j * n + j];
            }
        }
    }
    // L⁻¹ into the lower triangle of `inverse`, column by column.
    for j in 0..n {
        inverse[j * n + j] = 1.0 / l[j * n + j];
        for i in j + 1..n {
            let mut s = 0.0;
            for k in j..i {
                s -= l[i * n + k] * inverse[k * n + j];
            }
            inverse[i * n + j] = s / l[i * n + i];
        }
    }
    // a⁻¹ = L⁻ᵀ L⁻¹: entry (i, j), i ≤ j, is Σ_{k ≥ j} L⁻¹_ki L⁻¹_kj; L⁻¹ is copied to `l` first.
    l.copy_from_slice(&inverse[..n * n]);
    for i in 0..n {
        for j in i..n {
            let mut s = 0.0;
            for k in j..n {
                s += l[k * n + i] * l[k * n + j];
            }
            inverse[i * n + j] = s;
            inverse[j * n + i] = s;
        }
    }
    true
}

/// y ← −A y for the n × n matrices A and y (row-major), with n² of scratch.
pub(crate) fn negative_product_in_place(a: &[f64], y: &mut [f64], n: usize, scratch: &mut [f64]) {
    scratch.copy_from_slice(&y[..n * n]);
    for i in 0..n {
        let row = &mut y[i * n..(i + 1) * n];
        row.fill(0.0);
        for k in 0..n {
            let aik = a[i * n + k];
            for (r, x) in row.iter_mut().zip(&scratch[k * n..(k + 1) * n]) {
                *r -= aik * x;
            }
        }
    }
}

#[cfg(test)]
mod dense_tests {
    use nalgebra::DMatrix;

    #[test]
    fn the_spd_inverse_is_the_inverse_and_refuses_indefinite_matrices() {
        for n in [1, 2, 5, 9] {
            let b = DMatrix::from_fn(n, n, |i, j| ((i * 7 + j * 3) as f64 * 0.37).sin());
            let a = &b * b.transpose() + DMatrix::identity(n, n) * 0.1;
            let flat: Vec<f64> = a.transpose().iter().copied().collect();
            let (mut l, mut inv) = (vec![0.0; n * n], vec![0.0; n * n]);
            assert!(super::spd_inverse_into(&flat, n, &mut l, &mut inv));
            let inv = DMatrix::from_row_slice(n, n, &inv);
            assert!((&a * &inv - DMatrix::identity(n, n)).amax() < 1e-10, "n = {n}");
            let mut y: Vec<f64> = (0..n * n).map(|k| (k as f64).cos()).collect();
            let expected = -(&inv * DMatrix::from_row_slice(n, n, &y));
            let inv_flat: Vec<f64> = inv.transpose().iter().copied().collect();
            super::negative_product_in_place(&inv_flat, &mut y, n, &mut l);
            assert!((DMatrix::from_row_slice(n, n, &y) - expected).amax() < 1e-12);
        }
        let mut l = vec![0.0; 4];
        let mut inv = vec![0.0; 4];
        assert!(!super::spd_inverse_into(&[1.0, 2.0, 2.0, 1.0], 2, &mut l, &mut inv));
        assert!(!super::spd_inverse_into(
            &[f64::NAN, 0.0, 0.0, 1.0],
            2,
            &mut l,
            &mut inv
        ));
    }
}
