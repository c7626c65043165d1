//! Newton-Euler inverse dynamics (MR §8.3.2) on the compiled chain.

use super::spatial6::{
    ad_joint, ad_joint_t, ad_k_t, ad_v_axis, add3, add_axis, cross, cross_c, dot_axis, inertia_times, rot_k, turn_fwd,
    Six, V3,
};
use super::DynamicsChain;
use crate::kernels::Real;

impl DynamicsChain {
    /// Newton-Euler: τ into `tau` for (θ, θ̇, θ̈), gravity g and the tip wrench; `scratch` holds n
    /// entries.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn rnea<S: Real>(
        &self,
        q: &[S],
        dq: &[S],
        ddq: &[S],
        gravity: V3<S>,
        f_tip: &Six<S>,
        motions: &mut [[S; 3]],
        scratch: &mut [[S; 6]],
        tau: &mut [S],
    ) {
        self.newton_euler::<true, S>(q, dq, ddq, gravity, f_tip, motions, scratch, tau);
    }

    /// Newton-Euler at rest (θ̇ = 0): every twist is zero, so the velocity terms drop out and
    /// each link's wrench is G V̇. τ = M(θ)θ̈ + g(θ) + Jᵀ F_tip: the gravity torques, the tip's
    /// torques, M θ̈. Equal in value to [`DynamicsChain::rnea`] with θ̇ = 0 (the terms left out
    /// are exact zeros; only the sign of a zero may differ).
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn rnea_at_rest<S: Real>(
        &self,
        q: &[S],
        ddq: &[S],
        gravity: V3<S>,
        f_tip: &Six<S>,
        motions: &mut [[S; 3]],
        scratch: &mut [[S; 6]],
        tau: &mut [S],
    ) {
        self.newton_euler::<false, S>(q, &[], ddq, gravity, f_tip, motions, scratch, tau);
    }

    /// The gravity torques g(θ) into `tau`: Newton-Euler at rest with θ̈ = 0 and no tip wrench.
    /// Every link's acceleration is then gravity's alone, (0, a_i) with a_i = R_iᵀ(−g): its angular
    /// part stays zero through the joints, so the forward pass turns one 3-vector per joint (no
    /// shift: p × Rω = 0) and each link's wrench G_i(0, a_i) is (b_i × a_i, m_i a_i). The same
    /// operations as [`DynamicsChain::rnea_at_rest`] with θ̈ = 0 and a zero tip wrench on what is
    /// not zero, so equal to it in value (only the sign of a zero may differ).
    #[inline(always)]
    pub(crate) fn gravity_torques<S: Real>(
        &self,
        q: &[S],
        gravity: V3<S>,
        motions: &mut [[S; 3]],
        scratch: &mut [[S; 6]],
        tau: &mut [S],
    ) {
        S::fill_motions(&self.motions, q, motions);
        let zero = S::splat(0.0);
        let mut a: V3<S> = [-gravity[0], -gravity[1], -gravity[2]];
        for (i, j) in self.joints.iter().enumerate() {
            let x = rot_k(j, a);
            a = if j.axis.turn { turn_fwd(&motions[i], x) } else { x };
            let m = cross_c(&j.b, a);
            scratch[i] = [
                m[0],
                m[1],
                m[2],
                a[0].maddc(j.m, zero),
                a[1].maddc(j.m, zero),
                a[2].maddc(j.m, zero),
            ];
        }
        self.backward([[zero; 3]; 2], motions, scratch, tau);
    }

    /// The passes of [`DynamicsChain::rnea`]; with `MOVING` false, θ̇ is taken as zero (and `dq`
    /// is not read).
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    fn newton_euler<const MOVING: bool, S: Real>(
        &self,
        q: &[S],
        dq: &[S],
        ddq: &[S],
        gravity: V3<S>,
        f_tip: &Six<S>,
        motions: &mut [[S; 3]],
        scratch: &mut [[S; 6]],
        tau: &mut [S],
    ) {
        S::fill_motions(&self.motions, q, motions);
        let zero = S::splat(0.0);
        let mut v: Six<S> = [[zero; 3]; 2];
        let mut a: Six<S> = [[zero; 3], [-gravity[0], -gravity[1], -gravity[2]]];
        for (i, j) in self.joints.iter().enumerate() {
            let cs = &motions[i];
            a = ad_joint(j, cs, &a);
            if MOVING {
                v = ad_joint(j, cs, &v);
                add_axis(j.axis, &mut v, dq[i]);
                let c = ad_v_axis(j.axis, &v, dq[i]);
                a = [add3(a[0], c[0]), add3(a[1], c[1])];
            }
            add_axis(j.axis, &mut a, ddq[i]);
            let ga = inertia_times(j, &a);
            scratch[i] = if MOVING {
                // G V̇ − [ad_V]ᵀ G V, with −[ad_V]ᵀ H = (ω × h_m + v × h_f, ω × h_f).
                let h = inertia_times(j, &v);
                let m = add3(add3(ga[0], cross(v[0], h[0])), cross(v[1], h[1]));
                let f = add3(ga[1], cross(v[0], h[1]));
                [m[0], m[1], m[2], f[0], f[1], f[2]]
            } else {
                [ga[0][0], ga[0][1], ga[0][2], ga[1][0], ga[1][1], ga[1][2]]
            };
        }
        self.backward(ad_k_t(&self.tip, f_tip), motions, scratch, tau);
    }

    /// Newton-Euler's backward pass: from the wrench `f` the tip link transmits, each link's own
    /// wrench (`scratch`) added and τ_i read off the joint's axis, link by link to the base.
    #[inline(always)]
    fn backward<S: Real>(&self, mut f: Six<S>, motions: &[[S; 3]], scratch: &[[S; 6]], tau: &mut [S]) {
        for (i, j) in self.joints.iter().enumerate().rev() {
            let s = &scratch[i];
            f = [add3(f[0], [s[0], s[1], s[2]]), add3(f[1], [s[3], s[4], s[5]])];
            tau[i] = dot_axis(j.axis, &f);
            if i > 0 {
                f = ad_joint_t(j, &motions[i], &f);
            }
        }
    }
}
