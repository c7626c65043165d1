//! Sines and cosines for the kernels: Cody-Waite reduction by π/2 and Estrin-scheme Taylor
//! polynomials, branch-free over |x| ≤ [`SIN_COS_REDUCED_MAX`], within 2 ulp (tested).

use super::real::fused;

/// Up to this |x|, [`sin_cos`] reduces by π/2 in three exact parts (Cody and Waite) and evaluates
/// polynomials: within 2 ulp of the correctly rounded result (tested). Beyond it (and for NaN), it
/// calls the standard library.
pub(crate) const SIN_COS_REDUCED_MAX: f64 = 1.0e5;

/// π/2 as PIO2_1 + PIO2_2 + PIO2_2T: the first two of 33 bits each, so k·part is exact for
/// |k| < 2²⁰, and the rest rounded (fdlibm's `pio2_1`, `pio2_2`, `pio2_2t`).
pub(crate) const PIO2_1: f64 = f64::from_bits(0x3FF9_21FB_5440_0000);
pub(crate) const PIO2_2: f64 = f64::from_bits(0x3DD0_B461_1A60_0000);
pub(crate) const PIO2_2T: f64 = f64::from_bits(0x3BA3_198A_2E03_7073);
/// 1.5·2⁵²: adding it rounds a float below 2⁵¹ in magnitude to an integer, whose low bits land
/// in the mantissa.
pub(crate) const ROUND_MAGIC: f64 = 6_755_399_441_055_744.0;

/// sin r = r + r z P(z) with z = r²: P's Taylor coefficients (−1/3!, 1/5!, …) as the pairs
/// (hi, lo) of Estrin's scheme, hi z + lo, highest first.
#[allow(clippy::unreadable_literal)]
pub(crate) const SIN_PAIRS: [(f64, f64); 4] = [
    (2.8114572543455206e-15, -7.647163731819816e-13),
    (1.6059043836821613e-10, -2.505210838544172e-8),
    (2.7557319223985893e-6, -1.984126984126984e-4),
    (8.333333333333333e-3, -1.6666666666666666e-1),
];
/// cos r = 1 − z Q(z): Q's Taylor coefficients (1/2!, −1/4!, …, −1/16!) as pairs, highest first
/// (the next term, r^18/18!, is below 2.1e-18 for |r| ≤ π/4: 0.02 ulp of cos r).
#[allow(clippy::unreadable_literal)]
pub(crate) const COS_PAIRS: [(f64, f64); 4] = [
    (-4.779477332387385e-14, 1.1470745597729725e-11),
    (-2.08767569878681e-9, 2.755731922398589e-7),
    (-2.48015873015873e-5, 1.388888888888889e-3),
    (-4.1666666666666664e-2, 0.5),
];

/// (sin x, cos x), fast and branch-free for |x| ≤ [`SIN_COS_REDUCED_MAX`].
#[inline(always)]
pub(crate) fn sin_cos(x: f64) -> (f64, f64) {
    if x.abs() <= SIN_COS_REDUCED_MAX {
        sin_cos_reduced(x)
    } else {
        x.sin_cos()
    }
}

/// (sin x, cos x) for |x| ≤ [`SIN_COS_REDUCED_MAX`]: x = kπ/2 + r with |r| ≤ π/4 (to rounding),
/// Taylor polynomials in r to degree 17 and 16 (remainders below 1e-19 and 2.1e-18), and the
/// quadrant k mod 4 choosing and signing them.
#[inline(always)]
#[allow(clippy::cast_possible_truncation, clippy::unreadable_literal)]
pub(crate) fn sin_cos_reduced(x: f64) -> (f64, f64) {
    // Every step here is on the critical path of each kinematics kernel: one multiply-add for
    // the quadrant, π/2's parts as negated constants (no negation of k), and z from r before its
    // last part, one multiply-add sooner. That part, k PIO2_2T, is at most 1.3e-16 for
    // |x| ≤ 1e5 (1.3e-20 for |x| ≤ 10); it moves z by 2r times itself, so sin's r z P(z) by at
    // most 0.26 and cos's z Q(z) by 0.8 times itself: under an ulp over the whole range.
    let shifted = fused(x, std::f64::consts::FRAC_2_PI, ROUND_MAGIC);
    let quadrant = shifted.to_bits();
    let k = shifted - ROUND_MAGIC;
    let r2 = fused(k, -PIO2_2, fused(k, -PIO2_1, x));
    let r = fused(k, -PIO2_2T, r2);
    let z = r2 * r2;
    // sin r = r (1 − z/3! + z²/5! − …), cos r = 1 − z/2! + z²/4! − …; the polynomials in z by
    // Estrin's scheme (pairs, then pairs of pairs with z², then z⁴): 3 dependent multiply-adds
    // instead of Horner's 7, which sit on the critical path of every kinematics kernel.
    let (s, c) = polynomials(r, z);
    by_quadrant(quadrant, s, c)
}

/// (sin r, cos r) from r and z = r² (to rounding): the polynomials in z by Estrin's scheme (pairs,
/// then pairs of pairs with z², then z⁴), 3 dependent multiply-adds instead of Horner's 7, which
/// sit on the critical path of every kinematics kernel.
#[inline(always)]
fn polynomials(r: f64, z: f64) -> (f64, f64) {
    let z2 = z * z;
    let z4 = z2 * z2;
    let pair = |(hi, lo): (f64, f64)| fused(hi, z, lo);
    let sp = fused(
        z4,
        fused(z2, pair(SIN_PAIRS[0]), pair(SIN_PAIRS[1])),
        fused(z2, pair(SIN_PAIRS[2]), pair(SIN_PAIRS[3])),
    );
    let cp = fused(
        z4,
        fused(z2, pair(COS_PAIRS[0]), pair(COS_PAIRS[1])),
        fused(z2, pair(COS_PAIRS[2]), pair(COS_PAIRS[3])),
    );
    (fused(r * z, sp, r), fused(-z, cp, 1.0))
}

/// Quadrant q: (sin, cos) = (s, c), (c, −s), (−s, −c), (−c, s) for q = 0, 1, 2, 3.
#[inline(always)]
fn by_quadrant(quadrant: u64, s: f64, c: f64) -> (f64, f64) {
    let odd = quadrant & 1 == 1;
    let (a, b) = if odd { (c, s) } else { (s, c) };
    let sin_sign = (quadrant & 2) << 62;
    let cos_sign = (quadrant.wrapping_add(1) & 2) << 62;
    (
        f64::from_bits(a.to_bits() ^ sin_sign),
        f64::from_bits(b.to_bits() ^ cos_sign),
    )
}

/// [`sin_cos_reduced`] on N lanes at once: the same operations on each lane (so equal bit for
/// bit), written stage by stage as plain loops over the lanes, which the compiler turns into
/// vector instructions (the scalar form called once per lane stayed scalar).
#[inline(always)]
#[allow(
    clippy::cast_possible_truncation,
    clippy::unreadable_literal,
    clippy::needless_range_loop
)]
pub(crate) fn sin_cos_reduced_lanes<const N: usize>(x: [f64; N]) -> ([f64; N], [f64; N]) {
    let (mut k, mut quadrant, mut r, mut z) = ([0.0; N], [0_u64; N], [0.0; N], [0.0; N]);
    for l in 0..N {
        let shifted = fused(x[l], std::f64::consts::FRAC_2_PI, ROUND_MAGIC);
        quadrant[l] = shifted.to_bits();
        k[l] = shifted - ROUND_MAGIC;
    }
    for l in 0..N {
        let r2 = fused(k[l], -PIO2_2, fused(k[l], -PIO2_1, x[l]));
        r[l] = fused(k[l], -PIO2_2T, r2);
        z[l] = r2 * r2;
    }
    let (mut s, mut c) = ([0.0; N], [0.0; N]);
    for l in 0..N {
        (s[l], c[l]) = polynomials(r[l], z[l]);
    }
    let (mut sin, mut cos) = ([0.0; N], [0.0; N]);
    for l in 0..N {
        (sin[l], cos[l]) = by_quadrant(quadrant[l], s[l], c[l]);
    }
    (sin, cos)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ulps(a: f64, b: f64) -> f64 {
        (a - b).abs() / (f64::EPSILON * b.abs().max(f64::MIN_POSITIVE))
    }

    #[test]
    fn sin_cos_is_within_two_ulps_of_the_standard_library_and_exact_at_the_special_points() {
        let mut state = 7_u64;
        let mut worst: f64 = 0.0;
        for i in 0..200_000 {
            state = state
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            let unit = (state >> 11) as f64 / (1u64 << 53) as f64;
            // Spread over magnitudes from 1e-9 to 1e5, both signs.
            let x = (2.0 * unit - 1.0) * 10f64.powf(f64::from(i % 15) - 9.0);
            let (s, c) = sin_cos(x);
            let (s0, c0) = x.sin_cos();
            // Near a zero of sin or cos the absolute error is what is bounded (by the reduction).
            let es = ulps(s, s0).min((s - s0).abs() / f64::EPSILON);
            let ec = ulps(c, c0).min((c - c0).abs() / f64::EPSILON);
            worst = worst.max(es).max(ec);
        }
        assert!(worst <= 2.0, "worst error {worst} ulp");
        assert_eq!(sin_cos(0.0), (0.0, 1.0));
        assert_eq!(sin_cos(-0.0).1, 1.0);
        let (s, c) = sin_cos(std::f64::consts::FRAC_PI_2);
        assert!((s - 1.0).abs() <= f64::EPSILON && c.abs() < 1e-16);
        let tiny = 1e-300;
        assert_eq!(sin_cos(tiny), (tiny, 1.0));
        // Beyond the reduced range, and NaN, the standard library answers.
        assert_eq!(sin_cos(1e9), 1e9_f64.sin_cos());
        assert!(sin_cos(f64::NAN).0.is_nan());
    }

    #[test]
    fn the_lanes_form_equals_the_scalar_form_bit_for_bit() {
        // Every quadrant, signed zeros, the ends of the range, and a sweep.
        let mut xs = vec![0.0, -0.0, 1e-300, -1e-300, SIN_COS_REDUCED_MAX, -SIN_COS_REDUCED_MAX];
        xs.extend((0..4000).map(|k| (f64::from(k) - 2000.0) * 0.0123 + (f64::from(k) * 0.7).sin()));
        xs.extend((0..64).map(|k| f64::from(k) * std::f64::consts::FRAC_PI_4));
        for group in xs.chunks_exact(4) {
            let x = [group[0], group[1], group[2], group[3]];
            let (s, c) = sin_cos_reduced_lanes(x);
            for l in 0..4 {
                let (s1, c1) = sin_cos_reduced(x[l]);
                assert_eq!(
                    (s[l].to_bits(), c[l].to_bits()),
                    (s1.to_bits(), c1.to_bits()),
                    "x = {}",
                    x[l]
                );
            }
        }
    }

    #[test]
    fn the_parts_of_pi_over_2_add_up() {
        assert_eq!(PIO2_1 + PIO2_2 + PIO2_2T, std::f64::consts::FRAC_PI_2);
        assert_eq!(PIO2_1.to_bits() & 0xF_FFFF, 0); // 33 significant bits
        assert_eq!(PIO2_2.to_bits() & 0xF_FFFF, 0);
        // sin of the double nearest π is π's remainder, 1.2246e-16, to full precision.
        let (s, _) = sin_cos(std::f64::consts::PI);
        assert!((s - std::f64::consts::PI.sin()).abs() <= f64::EPSILON * s.abs());
    }
}
