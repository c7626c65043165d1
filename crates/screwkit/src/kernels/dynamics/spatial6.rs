//! The kernels' spatial arithmetic: 6-vectors as two 3-vectors, products with a joint's fixed
//! transform and its turn about z, the symmetric 6×6 inertias, and the turns of K_i.

use super::Joint;
use crate::kernels::kinematics::{Axis, Pose};
use crate::kernels::{build, splat_all, Real};

/// A 3-vector of the kernels' numbers.
pub(super) type V3<S> = [S; 3];

#[inline(always)]
pub(super) fn cross<S: Real>(a: V3<S>, b: V3<S>) -> V3<S> {
    [
        a[1].madd(b[2], -(a[2] * b[1])),
        a[2].madd(b[0], -(a[0] * b[2])),
        a[0].madd(b[1], -(a[1] * b[0])),
    ]
}

#[inline(always)]
pub(super) fn cross_c<S: Real>(p: &V3<f64>, b: V3<S>) -> V3<S> {
    [
        b[2].maddc(p[1], -(b[1] * p[2])),
        b[0].maddc(p[2], -(b[2] * p[0])),
        b[1].maddc(p[0], -(b[0] * p[1])),
    ]
}

#[inline(always)]
pub(super) fn add3<S: Real>(a: V3<S>, b: V3<S>) -> V3<S> {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

#[inline(always)]
pub(super) fn sub3<S: Real>(a: V3<S>, b: V3<S>) -> V3<S> {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

/// R x for a constant R.
#[inline(always)]
pub(super) fn rot<S: Real>(r: &[f64; 9], x: V3<S>) -> V3<S> {
    build(|i| x[2].maddc(r[3 * i + 2], x[1].maddc(r[3 * i + 1], x[0] * r[3 * i])))
}

/// Rᵀ x for a constant R.
#[inline(always)]
pub(super) fn rot_t<S: Real>(r: &[f64; 9], x: V3<S>) -> V3<S> {
    build(|j| x[2].maddc(r[6 + j], x[1].maddc(r[3 + j], x[0] * r[j])))
}

/// Twists and wrenches as (angular, linear).
pub(super) type Six<S> = [V3<S>; 2];

/// A wrench as the kernels' numbers.
pub(crate) fn six_of(f: &crate::rigid::Wrench) -> Six<f64> {
    [[f.m.x, f.m.y, f.m.z], [f.f.x, f.f.y, f.f.z]]
}

/// A rotation that takes each coordinate axis to plus or minus another, as URDF frames turned by
/// quarter turns do: row i of R is s_i e_{c_i}, so R x = (s_i x_{c_i})_i, three sign flips in
/// place of nine products.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Perm {
    /// Which of the six orders of (x₀, x₁, x₂) the rows pick: c = ORDERS[order].
    order: u8,
    signs: [f64; 3],
}

const ORDERS: [[usize; 3]; 6] = [[0, 1, 2], [0, 2, 1], [1, 0, 2], [1, 2, 0], [2, 0, 1], [2, 1, 0]];

/// The largest distance of an entry from 0 or ±1 taken as rounding (cos(π/2) is 6e-17).
const PERM_TOLERANCE: f64 = 1e-14;

impl Perm {
    /// R as a signed permutation, if every entry is within [`PERM_TOLERANCE`] of 0 or ±1 with
    /// one ±1 per row and column; `None` otherwise.
    pub(super) fn of(r: &[f64; 9]) -> Option<Self> {
        let mut cols = [0; 3];
        let mut signs = [0.0; 3];
        for i in 0..3 {
            let row = &r[3 * i..3 * i + 3];
            let ones: Vec<usize> = (0..3)
                .filter(|&c| (row[c].abs() - 1.0).abs() <= PERM_TOLERANCE)
                .collect();
            let zeros = (0..3).filter(|&c| row[c].abs() <= PERM_TOLERANCE).count();
            if ones.len() != 1 || zeros != 2 {
                return None;
            }
            cols[i] = ones[0];
            signs[i] = row[ones[0]].signum();
        }
        let order = ORDERS.iter().position(|o| *o == cols)?;
        Some(Perm {
            order: u8::try_from(order).ok()?,
            signs,
        })
    }

    /// Rᵀ as a signed permutation: (Rᵀ)_{c_i, i} = s_i.
    pub(super) fn transposed(&self) -> Self {
        let cols = ORDERS[usize::from(self.order)];
        let (mut inv, mut signs) = ([0; 3], [0.0; 3]);
        for i in 0..3 {
            inv[cols[i]] = i;
            signs[cols[i]] = self.signs[i];
        }
        let order = ORDERS
            .iter()
            .position(|o| *o == inv)
            .expect("the inverse of an order is an order");
        Perm {
            order: u8::try_from(order).expect("one of six"),
            signs,
        }
    }

    /// R x.
    #[inline(always)]
    pub(super) fn apply<S: Real>(&self, x: V3<S>) -> V3<S> {
        let y = match self.order {
            0 => x,
            1 => [x[0], x[2], x[1]],
            2 => [x[1], x[0], x[2]],
            3 => [x[1], x[2], x[0]],
            4 => [x[2], x[0], x[1]],
            _ => [x[2], x[1], x[0]],
        };
        [y[0] * self.signs[0], y[1] * self.signs[1], y[2] * self.signs[2]]
    }
}

/// K_i's rotation times x (three sign flips when it is a signed permutation).
#[inline(always)]
pub(super) fn rot_k<S: Real>(j: &Joint, x: V3<S>) -> V3<S> {
    match &j.perm {
        Some((p, _)) => p.apply(x),
        None => rot(&j.k.r, x),
    }
}

/// K_i's rotation, transposed, times x.
#[inline(always)]
pub(super) fn rot_k_t<S: Real>(j: &Joint, x: V3<S>) -> V3<S> {
    match &j.perm {
        Some((_, t)) => t.apply(x),
        None => rot_t(&j.k.r, x),
    }
}

/// [Ad_K]ᵀ F = (Rᵀ(m − p × f), Rᵀ f).
#[inline(always)]
pub(super) fn ad_k_t<S: Real>(k: &Pose<f64>, f: &Six<S>) -> Six<S> {
    [rot_t(&k.r, sub3(f[0], cross_c(&k.p, f[1]))), rot_t(&k.r, f[1])]
}

/// R_z(−θ) x.
#[inline(always)]
pub(super) fn turn_fwd<S: Real>(cs: &[S; 3], x: V3<S>) -> V3<S> {
    [x[0].madd(cs[0], x[1] * cs[1]), x[1].madd(cs[0], -(x[0] * cs[1])), x[2]]
}

/// R_z(θ) x.
#[inline(always)]
pub(super) fn turn_back<S: Real>(cs: &[S; 3], x: V3<S>) -> V3<S> {
    [x[0].madd(cs[0], -(x[1] * cs[1])), x[1].madd(cs[0], x[0] * cs[1]), x[2]]
}

/// [Ad_{T_i}] V with T_i = T_z K_i.
#[inline(always)]
pub(super) fn ad_joint<S: Real>(j: &Joint, cs: &[S; 3], v: &Six<S>) -> Six<S> {
    // [Ad_K] V = (R ω, p × Rω + R v)
    let w = rot_k(j, v[0]);
    let x = [w, add3(rot_k(j, v[1]), cross_c(&j.k.p, w))];
    let (w, mut u) = if j.axis.turn {
        (turn_fwd(cs, x[0]), turn_fwd(cs, x[1]))
    } else {
        (x[0], x[1])
    };
    if j.axis.pitch != 0.0 || !j.axis.turn {
        // + dẑ × ω
        u[0] -= cs[2] * w[1];
        u[1] += cs[2] * w[0];
    }
    [w, u]
}

/// [Ad_{T_i}]ᵀ F with T_i = T_z K_i.
#[inline(always)]
pub(super) fn ad_joint_t<S: Real>(j: &Joint, cs: &[S; 3], f: &Six<S>) -> Six<S> {
    let mut m = f[0];
    if j.axis.pitch != 0.0 || !j.axis.turn {
        // m − dẑ × f
        m[0] += cs[2] * f[1][1];
        m[1] -= cs[2] * f[1][0];
    }
    let x = if j.axis.turn {
        [turn_back(cs, m), turn_back(cs, f[1])]
    } else {
        [m, f[1]]
    };
    // [Ad_K]ᵀ F = (Rᵀ(m − p × f), Rᵀ f)
    [rot_k_t(j, sub3(x[0], cross_c(&j.k.p, x[1]))), rot_k_t(j, x[1])]
}

/// Fᵀ V as a sum of pairs (a shorter chain than one running sum).
#[inline(always)]
pub(super) fn dot6<S: Real>(f: &Six<S>, v: &Six<S>) -> S {
    let w = f[0][1].madd(v[0][1], f[0][0] * v[0][0]);
    let l = f[1][1].madd(v[1][1], f[1][0] * v[1][0]);
    f[0][2].madd(v[0][2], f[1][2].madd(v[1][2], w + l))
}

/// Fᵀ c for a c whose z components are 0 (see [`Sym6::times_planar`]).
#[inline(always)]
pub(super) fn dot6_planar<S: Real>(f: &Six<S>, c: &Six<S>) -> S {
    f[0][1].madd(c[0][1], f[0][0] * c[0][0]) + f[1][1].madd(c[1][1], f[1][0] * c[1][0])
}

/// Fᵀ Z.
#[inline(always)]
pub(super) fn dot_axis<S: Real>(axis: Axis, f: &Six<S>) -> S {
    if axis.turn {
        f[1][2].maddc(axis.pitch, f[0][2]) * axis.scale
    } else {
        f[1][2] * axis.scale
    }
}

/// Z θ̇ added to V, and [ad_V] Z θ̇ (V already including it).
#[inline(always)]
pub(super) fn add_axis<S: Real>(axis: Axis, v: &mut Six<S>, x: S) {
    let sx = x * axis.scale;
    if axis.turn {
        v[0][2] += sx;
        if axis.pitch != 0.0 {
            v[1][2] = sx.maddc(axis.pitch, v[1][2]);
        }
    } else {
        v[1][2] += sx;
    }
}

/// [ad_V] Z θ̇ = (ω × Z_ω, ω × Z_v + v × Z_ω) θ̇, with ω × ẑ = (ω_y, −ω_x, 0).
#[inline(always)]
pub(super) fn ad_v_axis<S: Real>(axis: Axis, v: &Six<S>, x: S) -> Six<S> {
    let sx = x * axis.scale;
    let zero = S::splat(0.0);
    let wz = [v[0][1] * sx, -(v[0][0] * sx), zero];
    if axis.turn {
        let mut lin = [v[1][1] * sx, -(v[1][0] * sx), zero];
        if axis.pitch != 0.0 {
            lin[0] = wz[0].maddc(axis.pitch, lin[0]);
            lin[1] = wz[1].maddc(axis.pitch, lin[1]);
        }
        [wz, lin]
    } else {
        [[zero; 3], wz]
    }
}

/// A constant symmetric 3×3 (xx, xy, xz, yy, yz, zz) times x.
#[inline(always)]
pub(super) fn symc_times<S: Real>(a: &[f64; 6], x: V3<S>) -> V3<S> {
    [
        x[2].maddc(a[2], x[1].maddc(a[1], x[0] * a[0])),
        x[2].maddc(a[4], x[1].maddc(a[3], x[0] * a[1])),
        x[2].maddc(a[5], x[1].maddc(a[4], x[0] * a[2])),
    ]
}

/// G V = (A ω + b × v, m v − b × ω) for the joint's own (constant) inertia.
#[inline(always)]
pub(super) fn inertia_times<S: Real>(j: &Joint, v: &Six<S>) -> Six<S> {
    let bv = cross_c(&j.b, v[1]);
    let bw = cross_c(&j.b, v[0]);
    let aw = symc_times(&j.a, v[0]);
    [
        add3(aw, bv),
        [
            v[1][0].maddc(j.m, -bw[0]),
            v[1][1].maddc(j.m, -bw[1]),
            v[1][2].maddc(j.m, -bw[2]),
        ],
    ]
}

/// A symmetric 6×6 [[A, B], [Bᵀ, C]] (A, C symmetric, B row-major), acting on (ω, v).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Sym6<S> {
    pub(super) a: [S; 6],
    pub(super) b: [S; 9],
    pub(super) c: [S; 6],
}

impl<S: Real> Sym6<S> {
    pub(super) fn of(j: &Joint) -> Self {
        let zero = S::splat(0.0);
        let (bx, by, bz) = (S::splat(j.b[0]), S::splat(j.b[1]), S::splat(j.b[2]));
        let m = S::splat(j.m);
        // B = [b]
        Sym6 {
            a: splat_all(&j.a),
            b: [zero, -bz, by, bz, zero, -bx, -by, bx, zero],
            c: [m, zero, zero, m, zero, m],
        }
    }

    /// X c for a c whose z components are 0, as [ad_V] Z θ̇ (ω × ẑ and v × ẑ lie in the xy-plane
    /// of the joint's frame): the products with its two z components, which are 0, left out.
    #[inline(always)]
    pub(super) fn times_planar(&self, x: &Six<S>) -> Six<S> {
        let (a, b, c) = (&self.a, &self.b, &self.c);
        let sym = |m: &[S; 6], y: &V3<S>| {
            [
                m[1].madd(y[1], m[0] * y[0]),
                m[3].madd(y[1], m[1] * y[0]),
                m[4].madd(y[1], m[2] * y[0]),
            ]
        };
        let bv: V3<S> = build(|i| b[3 * i + 1].madd(x[1][1], b[3 * i] * x[1][0]));
        let btw: V3<S> = build(|j| b[3 + j].madd(x[0][1], b[j] * x[0][0]));
        [add3(sym(a, &x[0]), bv), add3(btw, sym(c, &x[1]))]
    }

    /// X Z for a joint axis.
    #[inline(always)]
    pub(super) fn times_axis(&self, axis: Axis) -> Six<S> {
        let (a, b, c) = (&self.a, &self.b, &self.c);
        let sc = axis.scale;
        if axis.turn {
            // (A ẑ + h B ẑ, Bᵀ ẑ + h C ẑ) s
            let h = axis.pitch;
            if h == 0.0 {
                [[a[2] * sc, a[4] * sc, a[5] * sc], [b[6] * sc, b[7] * sc, b[8] * sc]]
            } else {
                [
                    [
                        b[2].maddc(h, a[2]) * sc,
                        b[5].maddc(h, a[4]) * sc,
                        b[8].maddc(h, a[5]) * sc,
                    ],
                    [
                        c[2].maddc(h, b[6]) * sc,
                        c[4].maddc(h, b[7]) * sc,
                        c[5].maddc(h, b[8]) * sc,
                    ],
                ]
            }
        } else {
            [[b[2] * sc, b[5] * sc, b[8] * sc], [c[2] * sc, c[4] * sc, c[5] * sc]]
        }
    }

    /// X − U Uᵀ / D.
    #[inline(always)]
    #[allow(clippy::needless_range_loop)] // B's rows and columns index U's two halves
    pub(super) fn minus_outer(&mut self, u: &Six<S>, inv_d: S) {
        let (w, l) = (&u[0], &u[1]);
        let ws = [w[0] * inv_d, w[1] * inv_d, w[2] * inv_d];
        let ls = [l[0] * inv_d, l[1] * inv_d, l[2] * inv_d];
        minus_sym_outer(&mut self.a, w, &ws);
        minus_sym_outer(&mut self.c, l, &ls);
        for i in 0..3 {
            for k in 0..3 {
                self.b[3 * i + k] -= ws[i] * l[k];
            }
        }
    }

    /// Exact zeros in the row and column of a revolute or prismatic joint's axis (ω_z or v_z),
    /// where X Z = 0 (X = I^A − U Uᵀ/D: X Z = U − U (Zᵀ U)/D = 0), which rounding leaves a few
    /// ulps off; a helical axis is no coordinate, and X is left as it is.
    #[inline(always)]
    pub(super) fn zero_axis(&mut self, axis: Axis) {
        let zero = S::splat(0.0);
        if !axis.turn {
            for k in [2, 5, 8] {
                self.b[k] = zero;
            }
            for k in [2, 4, 5] {
                self.c[k] = zero;
            }
        } else if axis.pitch == 0.0 {
            for k in [2, 4, 5] {
                self.a[k] = zero;
            }
            for k in [6, 7, 8] {
                self.b[k] = zero;
            }
        }
    }

    #[inline(always)]
    pub(super) fn add(&mut self, o: &Self) {
        for k in 0..6 {
            self.a[k] += o.a[k];
            self.c[k] += o.c[k];
        }
        for k in 0..9 {
            self.b[k] += o.b[k];
        }
    }

    /// The shift of the congruence, T = (1, p): A' = A + B[p] + (B[p])ᵀ + [p]ᵀC[p],
    /// B' = B + [p]ᵀC, C' = C; as A' = A + B'[p] + (B[p])ᵀ.
    #[inline(always)]
    pub(super) fn shifted(&self, p: &V3<S>) -> Self {
        let (a, b, c) = (&self.a, &self.b, &self.c);
        let full_c = [c[0], c[1], c[2], c[1], c[3], c[4], c[2], c[4], c[5]];
        // B' columns: B col j − p × (C col j)
        let mut b2 = *b;
        for j in 0..3 {
            let pc = cross(*p, [full_c[j], full_c[3 + j], full_c[6 + j]]);
            for i in 0..3 {
                b2[3 * i + j] -= pc[i];
            }
        }
        // rows of B[p] and B'[p]: (row × p)
        let (bp0, bp1, bp2) = (row_x(b, 0, p), row_x(b, 1, p), row_x(b, 2, p));
        let (b2p0, b2p1, b2p2) = (row_x(&b2, 0, p), row_x(&b2, 1, p), row_x(&b2, 2, p));
        Sym6 {
            a: [
                a[0] + b2p0[0] + bp0[0],
                a[1] + b2p0[1] + bp1[0],
                a[2] + b2p0[2] + bp2[0],
                a[3] + b2p1[1] + bp1[1],
                a[4] + b2p1[2] + bp2[1],
                a[5] + b2p2[2] + bp2[2],
            ],
            b: b2,
            c: *c,
        }
    }

    /// Q X Qᵀ on every block for Q a rotation by (cos, sin) = (c, s) in the (y, z) plane with
    /// `X_PLANE` (about x), else in the (x, y) plane (about z).
    #[inline(always)]
    pub(super) fn turned<const X_PLANE: bool>(&self, c: S, s: S) -> Self {
        // The plane's axes, as B's rows and columns.
        let (p, q) = if X_PLANE { (1, 2) } else { (0, 1) };
        let (c2, s2) = (c.madd(c, -(s * s)), (c * s) * 2.0);
        // Q B Qᵀ: rows p and q, then columns p and q.
        let mut b = self.b;
        for k in 0..3 {
            let (bp, bq) = (b[3 * p + k], b[3 * q + k]);
            b[3 * p + k] = c.madd(bp, -(s * bq));
            b[3 * q + k] = s.madd(bp, c * bq);
        }
        for i in 0..3 {
            let (bp, bq) = (b[3 * i + p], b[3 * i + q]);
            b[3 * i + p] = c.madd(bp, -(s * bq));
            b[3 * i + q] = s.madd(bp, c * bq);
        }
        Sym6 {
            a: sym_turned::<X_PLANE, S>(&self.a, c, s, c2, s2),
            b,
            c: sym_turned::<X_PLANE, S>(&self.c, c, s, c2, s2),
        }
    }

    /// [Ad_{T_i}]ᵀ X [Ad_{T_i}] for T_i = T_z(θ) K_i, with K_i's rotation as three turns about
    /// coordinate axes (see [`KTurns`]): the first merges with the joint's own turn about z, so
    /// the congruence is three cheap turns and one or two shifts where a general rotation would
    /// take Rᵀ · R on every block (about 2.5x the operations).
    #[inline(always)]
    pub(super) fn congruence_joint(&self, j: &Joint, cs: &[S; 3]) -> Self {
        let zero = S::splat(0.0);
        let axis = j.axis;
        let t = &j.turns;
        let x = if axis.pitch != 0.0 || !axis.turn {
            self.shifted(&[zero, zero, cs[2]])
        } else {
            *self
        };
        // T_z's turn R_z(−φ) then R_z(a): (cos, sin) of φ − a for the turn Q = R_z(φ − a).
        let (ca, sa) = t.z_first;
        let mut x = if axis.turn {
            x.turned::<false>(cs[0].maddc(ca, cs[1] * sa), cs[1].maddc(ca, -(cs[0] * sa)))
        } else if t.z_first_turns {
            x.turned::<false>(S::splat(ca), S::splat(-sa))
        } else {
            x
        };
        if let Some(p) = &t.shift {
            x = x.shifted(&splat_all(p));
        }
        if let Some((c, s)) = t.x {
            x = x.turned::<true>(S::splat(c), S::splat(s));
        }
        if let Some((c, s)) = t.z_last {
            x = x.turned::<false>(S::splat(c), S::splat(s));
        }
        x
    }
}

/// Q A Qᵀ for a symmetric A (xx, xy, xz, yy, yz, zz) and Q a turn by (cos, sin) = (c, s), as in
/// [`Sym6::turned`]; (c2, s2) are the double angle's.
#[inline(always)]
pub(super) fn sym_turned<const X_PLANE: bool, S: Real>(a: &[S; 6], c: S, s: S, c2: S, s2: S) -> [S; 6] {
    // The plane's axes p, q and the fixed one f, as indices into (xx, xy, xz, yy, yz, zz).
    let (pp, pq, qq, fp, fq) = if X_PLANE { (3, 4, 5, 1, 2) } else { (0, 1, 3, 2, 4) };
    let u = (a[pp] + a[qq]) * 0.5;
    let w = (a[pp] - a[qq]) * 0.5;
    let mut out = *a;
    out[pp] = c2.madd(w, u) - s2 * a[pq];
    out[pq] = s2.madd(w, c2 * a[pq]);
    out[qq] = u - c2.madd(w, -(s2 * a[pq]));
    out[fp] = c.madd(a[fp], -(s * a[fq]));
    out[fq] = s.madd(a[fp], c * a[fq]);
    out
}

/// K = (R, p) as T(p) R_z(a) R_x(b) R_z(c) = R_z(a) T(R_z(a)ᵀ p) R_x(b) R_z(c) (Euler angles
/// z-x-z), for [`Sym6::congruence_joint`]: each turn's congruence Q · Qᵀ with Q = R_z(−a),
/// R_x(−b), R_z(−c) in turn.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct KTurns {
    /// (cos a, sin a), and whether a ≠ 0.
    pub(super) z_first: (f64, f64),
    pub(super) z_first_turns: bool,
    /// R_z(a)ᵀ p, absent for p = 0.
    pub(super) shift: Option<V3<f64>>,
    /// (cos b, −sin b), absent for b = 0.
    pub(super) x: Option<(f64, f64)>,
    /// (cos c, −sin c), absent for c = 0.
    pub(super) z_last: Option<(f64, f64)>,
}

/// R = R_z(a) R_x(b) R_z(c) as the (cos, sin) of a, b and c, each turn taken from what is left of
/// R after the ones before it, so that their product is R to rounding however close b is to 0 or
/// π (where a is taken as 0).
pub(super) fn z_x_z(r: &[f64; 9]) -> [(f64, f64); 3] {
    let unit = |c: f64, s: f64| {
        let h = c.hypot(s);
        if h > 0.0 {
            (c / h, s / h)
        } else {
            (1.0, 0.0)
        }
    };
    // R's third column is s_b (sin a, −cos a, ·).
    let (ca, sa) = unit(-r[5], r[2]);
    // M = R_z(a)ᵀ R = R_x(b) R_z(c): its third column is (0, −sin b, cos b).
    let m = |i: usize, j: usize| match i {
        0 => ca * r[j] + sa * r[3 + j],
        1 => -sa * r[j] + ca * r[3 + j],
        _ => r[6 + j],
    };
    let (cb, sb) = unit(m(2, 2), -m(1, 2));
    // N = R_x(b)ᵀ M = R_z(c): its first column is (cos c, sin c, 0).
    let n = |i: usize, j: usize| match i {
        0 => m(0, j),
        1 => cb * m(1, j) + sb * m(2, j),
        _ => -sb * m(1, j) + cb * m(2, j),
    };
    [(ca, sa), (cb, sb), unit(n(0, 0), n(1, 0))]
}

impl KTurns {
    /// K's factors, from its translation and its rotation's [`z_x_z`] angles; `last` is false
    /// where the link frame before K was turned to take R_z(c) (see [`DynamicsChain::of`]).
    #[allow(clippy::float_cmp)] // a turn or shift that is exactly the identity is skipped
    pub(super) fn of_angles(p: &V3<f64>, [(ca, sa), (cb, sb), (cc, sc)]: [(f64, f64); 3], last: bool) -> Self {
        let turns = |c: f64, s: f64| s != 0.0 || c != 1.0;
        let turn = |c: f64, s: f64| turns(c, s).then_some((c, -s));
        KTurns {
            z_first: (ca, sa),
            z_first_turns: turns(ca, sa),
            shift: (*p != [0.0; 3]).then_some([ca * p[0] + sa * p[1], -sa * p[0] + ca * p[1], p[2]]),
            x: turn(cb, sb),
            z_last: if last { turn(cc, sc) } else { None },
        }
    }

    /// The same factors with the first turn's (cos, sin) replaced.
    #[allow(clippy::float_cmp)]
    pub(super) fn with_first(self, (c, s): (f64, f64)) -> Self {
        KTurns {
            z_first: (c, s),
            z_first_turns: s != 0.0 || c != 1.0,
            ..self
        }
    }
}

/// x −= p psᵀ on the six entries of a symmetric 3×3 (a, b, c, d, e, f: the upper triangle by
/// rows). A function marked to inline, not a closure: on the lanes of a batch, LLVM left the
/// closure out of line, compiled without the caller's AVX2, so each of its lane operations was
/// a call.
#[inline(always)]
fn minus_sym_outer<S: Real>(x: &mut [S; 6], p: &V3<S>, ps: &V3<S>) {
    x[0] -= p[0] * ps[0];
    x[1] -= p[0] * ps[1];
    x[2] -= p[0] * ps[2];
    x[3] -= p[1] * ps[1];
    x[4] -= p[1] * ps[2];
    x[5] -= p[2] * ps[2];
}

/// Row i of the row-major 3×3 `m`, crossed with p (inlined, as [`minus_sym_outer`]).
#[inline(always)]
fn row_x<S: Real>(m: &[S; 9], i: usize, p: &V3<S>) -> V3<S> {
    cross([m[3 * i], m[3 * i + 1], m[3 * i + 2]], *p)
}

#[cfg(test)]
mod tests {
    use super::{rot, rot_t, Perm, ORDERS};

    /// Every signed permutation: R x and Rᵀ x by sign flips equal the products with R.
    #[test]
    fn signed_permutations_turn_as_their_matrices() {
        let x = [0.3, -1.7, 2.9];
        for order in ORDERS {
            for signs in 0..8 {
                let mut r = [0.0; 9];
                for i in 0..3 {
                    r[3 * i + order[i]] = if signs >> i & 1 == 1 { -1.0 } else { 1.0 };
                }
                let p = Perm::of(&r).expect("a signed permutation");
                assert_eq!(p.apply(x), rot(&r, x), "{r:?}");
                assert_eq!(p.transposed().apply(x), rot_t(&r, x), "{r:?}");
                // within rounding of one (a quarter turn's cosine, 6e-17), still one
                let near = r.map(|v| if v == 0.0 { 6e-17 } else { v * (1.0 - 1.1e-16) });
                assert_eq!(Perm::of(&near), Some(p), "{near:?}");
            }
        }
        let c = std::f64::consts::FRAC_1_SQRT_2;
        assert_eq!(Perm::of(&[c, -c, 0.0, c, c, 0.0, 0.0, 0.0, 1.0]), None);
        assert_eq!(Perm::of(&[1.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0]), None);
        assert_eq!(Perm::of(&[1.0, 1e-12, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]), None);
    }
}
