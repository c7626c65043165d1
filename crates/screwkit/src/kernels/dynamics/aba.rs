//! The articulated-body forward dynamics (MR §8.5) on the compiled chain.

use super::spatial6::{
    ad_joint, ad_joint_t, ad_k_t, ad_v_axis, add3, add_axis, cross, dot6, dot6_planar, dot_axis, inertia_times, Six,
    Sym6, V3,
};
use super::DynamicsChain;
use crate::kernels::{build, Real};

/// The scratch of one joint for the articulated-body algorithm.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct AbaJoint<S> {
    c: Six<S>,
    p: Six<S>,
    ia: Sym6<S>,
    /// [Ad_{T_i}]ᵀ U_i.
    ut: Six<S>,
    inv_d: S,
    uu: S,
}

impl<S: Real> AbaJoint<S> {
    pub(crate) fn zero() -> Self {
        let z = S::splat(0.0);
        AbaJoint {
            c: [[z; 3]; 2],
            p: [[z; 3]; 2],
            ia: Sym6 {
                a: [z; 6],
                b: [z; 9],
                c: [z; 6],
            },
            ut: [[z; 3]; 2],
            inv_d: z,
            uu: z,
        }
    }
}

/// Where the articulated-body algorithm reports each joint's pivot D_i = Z_iᵀ I^A_i Z_i with the
/// diagonal of I^A_i, from the last joint to the first.
pub(crate) trait Pivots<S> {
    fn take(&mut self, joint: usize, d: S, diagonal: &[S; 6]);
}

/// The smallest |D_i| / scale_i over the pivots taken (scale_i: the largest |entry| of I^A_i's
/// diagonal, at least 1), and its joint.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Worst {
    value: f64,
    scale: f64,
    joint: usize,
}

impl Worst {
    pub(crate) fn new() -> Self {
        Worst {
            value: f64::INFINITY,
            scale: 1.0,
            joint: 0,
        }
    }

    /// (the smallest |D_i| / scale_i, its joint).
    pub(crate) fn result(self) -> (f64, usize) {
        (self.value / self.scale, self.joint)
    }
}

impl<S: Real> Pivots<S> for Worst {
    #[inline(always)]
    fn take(&mut self, joint: usize, d: S, diagonal: &[S; 6]) {
        // The diagonal of a positive semi-definite matrix bounds all its entries. Folded lane by
        // lane, then one reduction over the lanes (not one per entry).
        let largest = diagonal.iter().fold(S::splat(0.0), |m, x| x.abs_max_lanes(m));
        let scale = 1.0_f64.max(largest.abs_max());
        // |D_i| / scale_i < |D_w| / scale_w, without a division on each joint.
        let d_min = d.abs_min();
        if d_min * self.scale < self.value * scale {
            (self.value, self.scale, self.joint) = (d_min, scale, joint);
        }
    }
}

impl DynamicsChain {
    /// The articulated-body algorithm: θ̈ into `ddq` for (θ, θ̇, τ), gravity and the tip wrench.
    /// Returns the smallest |D_i| / scale over the joints (D_i = Z_iᵀ I^A_i Z_i, which must not
    /// vanish) and that joint's index, so the caller can refuse a joint that moves no mass.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn aba<S: Real>(
        &self,
        q: &[S],
        dq: &[S],
        tau: &[S],
        gravity: V3<S>,
        f_tip: &Six<S>,
        motions: &mut [[S; 3]],
        scratch: &mut [AbaJoint<S>],
        ddq: &mut [S],
    ) -> (f64, usize) {
        let mut worst = Worst::new();
        self.aba_with(q, dq, tau, gravity, f_tip, motions, scratch, ddq, &mut worst);
        worst.result()
    }

    /// [`DynamicsChain::aba`], each joint's pivot given to `pivots`.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn aba_with<S: Real>(
        &self,
        q: &[S],
        dq: &[S],
        tau: &[S],
        gravity: V3<S>,
        f_tip: &Six<S>,
        motions: &mut [[S; 3]],
        scratch: &mut [AbaJoint<S>],
        ddq: &mut [S],
        pivots: &mut impl Pivots<S>,
    ) {
        let n = self.joints.len();
        S::fill_motions(&self.motions, q, motions);
        let zero = S::splat(0.0);
        let mut v: Six<S> = [[zero; 3]; 2];
        for (i, j) in self.joints.iter().enumerate() {
            v = ad_joint(j, &motions[i], &v);
            add_axis(j.axis, &mut v, dq[i]);
            let h = inertia_times(j, &v);
            let s = &mut scratch[i];
            // z components 0: see `Sym6::times_planar`.
            s.c = ad_v_axis(j.axis, &v, dq[i]);
            s.p = [add3(cross(v[0], h[0]), cross(v[1], h[1])), cross(v[0], h[1])];
            s.ia = Sym6::of(j);
        }
        let tip = ad_k_t(&self.tip, f_tip);
        let last = &mut scratch[n - 1].p;
        *last = [add3(last[0], tip[0]), add3(last[1], tip[1])];
        for i in (0..n).rev() {
            let j = &self.joints[i];
            let (head, tail) = scratch.split_at_mut(i);
            let s = &mut tail[0];
            let u = s.ia.times_axis(j.axis);
            let d = dot_axis(j.axis, &u);
            let ia = &s.ia;
            pivots.take(i, d, &[ia.a[0], ia.a[3], ia.a[5], ia.c[0], ia.c[3], ia.c[5]]);
            let inv_d = S::splat(1.0) / d;
            // U moved to the parent, for both passes.
            let ut = ad_joint_t(j, &motions[i], &u);
            let uu = tau[i] - dot_axis(j.axis, &s.p);
            // u − Uᵀc, so that the last pass has θ̈ = (u − Uᵀc − (Ad_Tᵀ U)ᵀ a_parent) / D.
            s.uu = uu - dot6_planar(&u, &s.c);
            s.ut = ut;
            s.inv_d = inv_d;
            if i > 0 {
                // I^a = I^A − U Uᵀ/D and p^a = p + I^a c + U u/D = p + I^A c + U (u − Uᵀc)/D,
                // moved to the parent. I^a before the move, not the move's rank-one terms taken
                // off after it: I^a's row and column on the axis are zeros, exact once set, so
                // that a compiled kernel drops their products from the move (the UR5's ABA keeps
                // 1091 operations, not 1264; the Panda's 1509, not 1655).
                let mut ia = s.ia;
                ia.minus_outer(&u, inv_d);
                ia.zero_axis(j.axis);
                let moved = ia.congruence_joint(j, &motions[i]);
                let iac = s.ia.times_planar(&s.c);
                let pm = ad_joint_t(j, &motions[i], &[add3(s.p[0], iac[0]), add3(s.p[1], iac[1])]);
                let k = s.uu * inv_d;
                let parent = &mut head[i - 1];
                parent.ia.add(&moved);
                parent.p = build(|r| build(|e| ut[r][e].madd(k, parent.p[r][e] + pm[r][e])));
            }
        }
        let mut a: Six<S> = [[zero; 3], [-gravity[0], -gravity[1], -gravity[2]]];
        for (i, j) in self.joints.iter().enumerate() {
            let s = &scratch[i];
            let x = (s.uu - dot6(&s.ut, &a)) * s.inv_d;
            let moved = ad_joint(j, &motions[i], &a);
            a = [add3(moved[0], s.c[0]), add3(moved[1], s.c[1])];
            ddq[i] = x;
            add_axis(j.axis, &mut a, x);
        }
    }
}
