//! General linear algebra the chapters share: an SVD that always ends, and numerical rank.
//! (Chapter 2's Pfaffian constraints and Chapter 13's Lie-algebra rank test both use them.)

use crate::error::{Error, Result};
use nalgebra::DMatrix;

/// a · b + c, fused where the target has FMA (the kernels use it too).
#[allow(clippy::inline_always)] // one instruction, inside every kernel's innermost loops
#[inline(always)]
pub(crate) fn fused(a: f64, b: f64, c: f64) -> f64 {
    // Without FMA in the target, `mul_add` is a call into libm: far slower than two operations.
    #[cfg(target_feature = "fma")]
    {
        a.mul_add(b, c)
    }
    #[cfg(not(target_feature = "fma"))]
    {
        a * b + c
    }
}

/// Up to this size the dense routines run on fixed-size arrays, one copy per size, which the
/// compiler unrolls and keeps in vector registers: on the UR5 the general loops took half of the
/// forward-dynamics derivatives' time (perf, the native harness).
const FIXED_MAX: usize = 12;

/// `$f::<N>($args)` for the run-time size `$n` (1 ..= [`FIXED_MAX`]).
macro_rules! fixed {
    ($n:expr, $f:ident, $($arg:expr),*) => {
        match $n {
            1 => $f::<1>($($arg),*),
            2 => $f::<2>($($arg),*),
            3 => $f::<3>($($arg),*),
            4 => $f::<4>($($arg),*),
            5 => $f::<5>($($arg),*),
            6 => $f::<6>($($arg),*),
            7 => $f::<7>($($arg),*),
            8 => $f::<8>($($arg),*),
            9 => $f::<9>($($arg),*),
            10 => $f::<10>($($arg),*),
            11 => $f::<11>($($arg),*),
            12 => $f::<12>($($arg),*),
            _ => unreachable!("fixed sizes are 1 ..= {FIXED_MAX}"),
        }
    };
}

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

/// Σ a_k b_k in four running sums (so that the compiler can keep them in vector lanes).
fn dot(a: &[f64], b: &[f64]) -> f64 {
    let mut acc = [0.0; 4];
    let (ca, cb) = (a.chunks_exact(4), b.chunks_exact(4));
    let tail: f64 = ca.remainder().iter().zip(cb.remainder()).map(|(x, y)| x * y).sum();
    for (x, y) in ca.zip(cb) {
        for l in 0..4 {
            acc[l] = x[l].mul_add(y[l], acc[l]);
        }
    }
    (acc[0] + acc[1]) + (acc[2] + acc[3]) + tail
}

/// The inverse of a symmetric positive-definite n × n matrix `a` (row-major) into `inverse`, by
/// its Cholesky factor L (L Lᵀ = a), formed in `l` (n² of scratch): L row by row, L⁻¹ row by row
/// (each a combination of the rows above it), then a⁻¹ = L⁻ᵀ L⁻¹ as one matrix product.
/// `false`, with `inverse` unspecified, when a pivot is not positive (a not positive definite to
/// rounding, or NaN). Nothing is allocated.
pub(crate) fn spd_inverse_into(a: &[f64], n: usize, l: &mut [f64], inverse: &mut [f64]) -> bool {
    if n <= FIXED_MAX {
        return fixed!(n, spd_inverse_fixed, a, inverse);
    }
    // L in the lower triangle of `l`: l_ij = (a_ij − Σ_{k<j} l_ik l_jk) / l_jj.
    for i in 0..n {
        for j in 0..=i {
            let s = a[i * n + j] - dot(&l[i * n..i * n + j], &l[j * n..j * n + j]);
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
    // X = L⁻¹ (lower) into `inverse`: row i of X is (e_i − Σ_{k<i} l_ik row_k(X)) / l_ii.
    inverse[..n * n].fill(0.0);
    for i in 0..n {
        let (above, row) = inverse.split_at_mut(i * n);
        let row = &mut row[..n];
        row[i] = 1.0;
        for k in 0..i {
            let lik = l[i * n + k];
            for (x, y) in row[..=k].iter_mut().zip(&above[k * n..=k * n + k]) {
                *x -= lik * y;
            }
        }
        let d = 1.0 / l[i * n + i];
        for x in &mut row[..=i] {
            *x *= d;
        }
    }
    // a⁻¹ = Xᵀ X: entry (i, j) is Σ_{k ≥ max(i, j)} x_ki x_kj.
    l[..n * n].copy_from_slice(&inverse[..n * n]);
    if n < GEMM_MIN {
        for i in 0..n {
            for j in i..n {
                let s: f64 = (j..n).map(|k| l[k * n + i] * l[k * n + j]).sum();
                inverse[i * n + j] = s;
                inverse[j * n + i] = s;
            }
        }
    } else {
        // Read column-major, the row-major X is Xᵀ =: V, and a⁻¹ = V Vᵀ, one matrix product
        // (symmetric, so its layout does not matter).
        let v = nalgebra::DMatrixView::from_slice(&l[..n * n], n, n);
        let mut out = nalgebra::DMatrixViewMut::from_slice(&mut inverse[..n * n], n, n);
        out.gemm(1.0, &v, &v.transpose(), 0.0);
    }
    true
}

/// [`spd_inverse_into`] for n = N, on the stack: L, then X = L⁻¹, then a⁻¹ = Xᵀ X.
#[allow(clippy::needless_range_loop)] // indexed as the formulas are written
fn spd_inverse_fixed<const N: usize>(a: &[f64], inverse: &mut [f64]) -> bool {
    let a = &a[..N * N];
    let mut l = [[0.0; N]; N];
    for i in 0..N {
        for j in 0..=i {
            let mut s = a[i * N + j];
            for k in 0..j {
                s = fused(-l[i][k], l[j][k], s);
            }
            if i == j {
                if s.is_nan() || s <= 0.0 {
                    return false;
                }
                l[i][i] = s.sqrt();
            } else {
                l[i][j] = s / l[j][j];
            }
        }
    }
    // Row i of X: x_ii = 1 / l_ii, x_ij = −(Σ_{j≤k<i} l_ik x_kj) / l_ii.
    let mut x = [[0.0; N]; N];
    for i in 0..N {
        let d = 1.0 / l[i][i];
        for j in 0..i {
            let mut s = 0.0;
            for k in j..i {
                s = fused(l[i][k], x[k][j], s);
            }
            x[i][j] = -s * d;
        }
        x[i][i] = d;
    }
    let inverse = &mut inverse[..N * N];
    for i in 0..N {
        for j in i..N {
            let mut s = 0.0;
            for k in j..N {
                s = fused(x[k][i], x[k][j], s);
            }
            inverse[i * N + j] = s;
            inverse[j * N + i] = s;
        }
    }
    true
}

/// y ← −A y and z ← −A z (n × n, row-major), with n² of scratch: [`negative_product_in_place`]
/// twice, or once over both on fixed-size arrays for small n.
pub(crate) fn negative_products_in_place(a: &[f64], y: &mut [f64], z: &mut [f64], n: usize, scratch: &mut [f64]) {
    if n <= FIXED_MAX {
        return fixed!(n, negative_products_fixed, a, y, z);
    }
    negative_product_in_place(a, y, n, scratch);
    negative_product_in_place(a, z, n, scratch);
}

#[allow(clippy::needless_range_loop)] // indexed as the formulas are written
fn negative_products_fixed<const N: usize>(a: &[f64], y: &mut [f64], z: &mut [f64]) {
    let (a, y, z) = (&a[..N * N], &mut y[..N * N], &mut z[..N * N]);
    let mut c = [[[0.0; N]; N]; 2];
    for k in 0..N {
        c[0][k].copy_from_slice(&y[k * N..(k + 1) * N]);
        c[1][k].copy_from_slice(&z[k * N..(k + 1) * N]);
    }
    for i in 0..N {
        let (mut ry, mut rz) = ([0.0; N], [0.0; N]);
        for k in 0..N {
            let aik = a[i * N + k];
            for j in 0..N {
                ry[j] = fused(-aik, c[0][k][j], ry[j]);
                rz[j] = fused(-aik, c[1][k][j], rz[j]);
            }
        }
        y[i * N..(i + 1) * N].copy_from_slice(&ry);
        z[i * N..(i + 1) * N].copy_from_slice(&rz);
    }
}

/// From this size on, the dense products go to nalgebra's blocked matrix product; below it a
/// plain loop is faster (measured on the UR5 and the random chains of the native benchmark).
const GEMM_MIN: usize = 8;

/// y ← −A y for the n × n matrices A and y (row-major), with n² of scratch: one matrix product
/// (read column-major, the row-major buffers are the transposes, and (A y)ᵀ = yᵀ Aᵀ).
pub(crate) fn negative_product_in_place(a: &[f64], y: &mut [f64], n: usize, scratch: &mut [f64]) {
    scratch[..n * n].copy_from_slice(&y[..n * n]);
    if n < GEMM_MIN {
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
        return;
    }
    let (y_t, a_t) = (
        nalgebra::DMatrixView::from_slice(&scratch[..n * n], n, n),
        nalgebra::DMatrixView::from_slice(&a[..n * n], n, n),
    );
    let mut out = nalgebra::DMatrixViewMut::from_slice(&mut y[..n * n], n, n);
    out.gemm(-1.0, &y_t, &a_t, 0.0);
}

#[cfg(test)]
mod dense_tests {
    use nalgebra::DMatrix;

    #[test]
    fn the_spd_inverse_is_the_inverse_and_refuses_indefinite_matrices() {
        // The fixed-size routines (n ≤ 12) and the general ones.
        for n in [1, 2, 5, 9, 12, 13, 40] {
            let b = DMatrix::from_fn(n, n, |i, j| ((i * 7 + j * 3) as f64 * 0.37).sin());
            let a = &b * b.transpose() + DMatrix::identity(n, n) * 0.1;
            let flat: Vec<f64> = a.transpose().iter().copied().collect();
            let (mut l, mut inv) = (vec![0.0; n * n], vec![0.0; n * n]);
            assert!(super::spd_inverse_into(&flat, n, &mut l, &mut inv));
            let inv = DMatrix::from_row_slice(n, n, &inv);
            assert!((&a * &inv - DMatrix::identity(n, n)).amax() < 1e-10, "n = {n}");
            let mut y: Vec<f64> = (0..n * n).map(|k| (k as f64).cos()).collect();
            // Any A, not only symmetric ones.
            let a = &inv + DMatrix::from_fn(n, n, |i, j| (i as f64) - 0.5 * (j as f64));
            let expected = -(&a * DMatrix::from_row_slice(n, n, &y));
            let a_flat: Vec<f64> = a.transpose().iter().copied().collect();
            let mut z: Vec<f64> = y.iter().map(|x| 2.0 * x - 1.0).collect();
            let expected_z = -(&a * DMatrix::from_row_slice(n, n, &z));
            let mut y2 = y.clone();
            super::negative_product_in_place(&a_flat, &mut y, n, &mut l);
            assert!((DMatrix::from_row_slice(n, n, &y) - &expected).amax() < 1e-12);
            super::negative_products_in_place(&a_flat, &mut y2, &mut z, n, &mut l);
            assert!(
                (DMatrix::from_row_slice(n, n, &y2) - expected).amax() < 1e-12,
                "n = {n}"
            );
            assert!(
                (DMatrix::from_row_slice(n, n, &z) - expected_z).amax() < 1e-12,
                "n = {n}"
            );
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
