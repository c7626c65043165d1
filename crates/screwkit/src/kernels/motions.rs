//! The joints' motions (cos aθ, sin aθ, dθ), computed a chunk of joints at a time.

use super::real::{build, Real};
use super::sincos::SIN_COS_REDUCED_MAX;

/// Joints are prepared this many at a time: their sines and cosines in one vectorisable loop.
pub(crate) const CHUNK: usize = 8;

/// What turns the joint values θ_i into their motions (cos a_iθ_i, sin a_iθ_i, d_iθ_i): a rotation
/// about z by a_iθ_i (a_i = 0 for a prismatic joint) and a shift d_iθ_i along z. Padded with zeros
/// to whole chunks.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct MotionScales {
    pub(crate) angle: Vec<f64>,
    pub(crate) shift: Vec<f64>,
}

impl MotionScales {
    /// From (a_i, d_i) per joint.
    pub(crate) fn new(scales: impl Iterator<Item = (f64, f64)>) -> Self {
        let (mut angle, mut shift): (Vec<f64>, Vec<f64>) = scales.unzip();
        let padded = angle.len().div_ceil(CHUNK) * CHUNK;
        angle.resize(padded, 0.0);
        shift.resize(padded, 0.0);
        MotionScales { angle, shift }
    }

    /// The number of chunks of [`CHUNK`] joints for `n` joints.
    #[inline(always)]
    pub(crate) fn chunks(n: usize) -> usize {
        n.div_ceil(CHUNK)
    }

    /// The motions (cos aθ, sin aθ, dθ) of chunk `c`'s joints, the first `len` of them used
    /// (`len = min(CHUNK, n − c·CHUNK)`). A method per chunk rather than a closure per chunk: the
    /// caller's running product stays in registers (a closure capturing it by reference kept it in
    /// memory, a store and a reload on every joint's critical path).
    #[inline(always)]
    pub(crate) fn chunk<S: Real>(&self, q: &[S], c: usize) -> [[S; 3]; CHUNK] {
        let start = c * CHUNK;
        // A full chunk as a fixed-length copy; the last, partial one lane by lane with a fixed trip
        // count (a copy of a variable length, or a loop LLVM recognises as one, is a call to memcpy).
        let mut qs = [S::splat(0.0); CHUNK];
        if let Some(full) = q.get(start..start + CHUNK) {
            qs.copy_from_slice(full);
        } else {
            for (k, x) in qs.iter_mut().enumerate() {
                *x = q.get(start + k).copied().unwrap_or(S::splat(0.0));
            }
        }
        let mut theta = [S::splat(0.0); CHUNK];
        let (mut sin, mut cos) = ([S::splat(0.0); CHUNK], [S::splat(0.0); CHUNK]);
        if S::PACKED_JOINTS {
            for k in 0..CHUNK {
                theta[k] = qs[k] * self.angle[start + k];
            }
            let mut in_range = true;
            for t in &theta {
                in_range &= t.abs_max() <= SIN_COS_REDUCED_MAX;
            }
            if in_range {
                for k in 0..CHUNK {
                    (sin[k], cos[k]) = theta[k].sin_cos_in_range();
                }
            } else {
                for k in 0..CHUNK {
                    (sin[k], cos[k]) = theta[k].sin_cos();
                }
            }
        } else {
            // Lanes of states: only the chain's joints (a vector each), and the range checked by
            // one reduction over all of them (one per joint was a horizontal reduction each).
            let len = q.len().saturating_sub(start).min(CHUNK);
            let mut worst = S::splat(0.0);
            for k in 0..len {
                theta[k] = qs[k] * self.angle[start + k];
                worst = theta[k].abs_max_lanes(worst);
            }
            if worst.abs_max() <= SIN_COS_REDUCED_MAX {
                for k in 0..len {
                    (sin[k], cos[k]) = theta[k].sin_cos_in_range();
                }
            } else {
                for k in 0..len {
                    (sin[k], cos[k]) = theta[k].sin_cos();
                }
            }
        }
        build(|k| [cos[k], sin[k], qs[k] * self.shift[start + k]])
    }

    /// The motions of every joint into `out` (at least as long as `q`).
    #[inline(always)]
    pub(crate) fn fill<S: Real>(&self, q: &[S], out: &mut [[S; 3]]) {
        for c in 0..Self::chunks(q.len()) {
            let ms = self.chunk(q, c);
            let start = c * CHUNK;
            // As in `chunk`: no copy of a variable length (a call to memmove).
            if start + CHUNK <= q.len() {
                out[start..start + CHUNK].copy_from_slice(&ms);
            } else {
                for (k, m) in ms.iter().enumerate() {
                    if start + k < q.len() {
                        out[start + k] = *m;
                    }
                }
            }
        }
    }
}
