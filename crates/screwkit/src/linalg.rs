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
