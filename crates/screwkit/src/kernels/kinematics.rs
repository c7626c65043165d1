//! Forward kinematics and the space and body Jacobians (MR eqs. 4.14, 5.11, 5.18) on the chain in
//! joint-aligned frames.
//!
//! With a frame N_i at home on joint i's axis, its z-axis along the axis, e^{[S_i]θ} =
//! N_i E_i(θ) N_i⁻¹, where E_i(θ) = e^{[Z_i]θ} is a rotation about z by sθ with a shift shθ along z
//! (revolute or helical, Z = s(ẑ, hẑ)) or a shift sθ along z (prismatic, Z = s(0, ẑ)). The product
//! of exponentials becomes T_sb = N_1 E_1 C_1 E_2 C_2 ⋯ E_n C_n with the fixed C_i = N_i⁻¹ N_{i+1}
//! (C_n = N_n⁻¹ M): a rotation about z and a constant 3×3 product per joint.
//!
//! The space Jacobian's column i is Z_i moved by T_{s,i'} = N_1 E_1 C_1 ⋯ E_{i−1} C_{i−1};
//! the body Jacobian's is Z_i moved by (E_i Q_i)⁻¹ with Q_i = C_i E_{i+1} ⋯ E_n C_n, and
//! E_i commutes with Z_i, so only Q_i matters, built from the tip inward.

use super::{build, splat_all, MotionScales, Real, CHUNK};
use crate::rigid::{Se3, So3, Twist};
use nalgebra::{Matrix3, Vector3};

/// A rigid transform as numbers: R row-major, then p.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Pose<S> {
    pub(crate) r: [S; 9],
    pub(crate) p: [S; 3],
}

impl Pose<f64> {
    pub(crate) fn of(t: &Se3) -> Self {
        let m = t.rotation().matrix();
        Pose {
            r: build(|k| m[(k / 3, k % 3)]),
            p: [t.translation().x, t.translation().y, t.translation().z],
        }
    }
}

/// T as an [`Se3`] from its columns.
pub(crate) fn se3_of_columns(x: &Columns<f64>) -> Se3 {
    Se3::from_parts(
        So3::from_matrix_unchecked(Matrix3::new(
            x[0][0], x[1][0], x[2][0], x[0][1], x[1][1], x[2][1], x[0][2], x[1][2], x[2][2],
        )),
        Vector3::new(x[3][0], x[3][1], x[3][2]),
    )
}

/// A rigid transform as the three rows of [R p], four numbers each: products of these are rows
/// times rows, four lanes at a time, which the compiler vectorises without shuffles.
pub(crate) type Affine<S> = [[S; 4]; 3];

pub(crate) fn affine_of(t: &Pose<f64>) -> Affine<f64> {
    build(|i| [t.r[3 * i], t.r[3 * i + 1], t.r[3 * i + 2], t.p[i]])
}

#[inline(always)]
fn splat_affine<S: Real>(a: &Affine<f64>) -> Affine<S> {
    build(|i| splat_all(&a[i]))
}

#[inline(always)]
fn pose_of<S: Real>(a: &Affine<S>) -> Pose<S> {
    Pose {
        r: build(|k| a[k / 3][k % 3]),
        p: build(|i| a[i][3]),
    }
}

/// A rigid transform as four columns (R's three, then p), each padded to four numbers: a product
/// x · C with a constant C is columns times constants, four lanes at a time, with no shuffles.
pub(crate) type Columns<S> = [[S; 4]; 4];

#[inline(always)]
pub(crate) fn columns_of<S: Real>(a: &Affine<f64>) -> Columns<S> {
    build(|j| build(|i| if i < 3 { S::splat(a[i][j]) } else { S::splat(0.0) }))
}

#[inline(always)]
fn pose_of_columns<S: Real>(x: &Columns<S>) -> Pose<S> {
    Pose {
        r: build(|k| x[k % 3][k / 3]),
        p: build(|i| x[3][i]),
    }
}

/// x · C for variable columns x and a constant C (as rows of [R p]).
#[inline(always)]
pub(crate) fn columns_times_const<S: Real>(x: &Columns<S>, c: &Affine<f64>) -> Columns<S> {
    build(|j| {
        let mut acc = if j == 3 { x[3] } else { [S::splat(0.0); 4] };
        for k in 0..3 {
            for (a, xk) in acc.iter_mut().zip(&x[k]).take(S::COLUMN_ROWS) {
                *a = xk.maddc(c[k][j], *a);
            }
        }
        acc
    })
}

/// x · E(θ) on columns: R's first two turn by aθ, p moves by dθ along the third.
#[inline(always)]
#[allow(clippy::needless_range_loop)] // columns 0, 1 (and 2, 3) together
pub(crate) fn columns_times_motion<S: Real>(axis: Axis, x: &mut Columns<S>, m: &[S; 3]) {
    let (c, s, t) = (m[0], m[1], m[2]);
    if axis.turn {
        let (a, b) = (x[0], x[1]);
        for i in 0..S::COLUMN_ROWS {
            x[0][i] = a[i].madd(c, b[i] * s);
            x[1][i] = b[i].madd(c, -(a[i] * s));
        }
    }
    if !axis.turn || axis.pitch != 0.0 {
        for i in 0..S::COLUMN_ROWS {
            x[3][i] = x[2][i].madd(t, x[3][i]);
        }
    }
}

/// x · E(θ) · C in one step, for the motion m = (cos aθ, sin aθ, dθ) and a constant C: column j
/// is x_0 α_j + x_1 β_j + x_2 C_2j (+ x_3, and C_23 + dθ for C_23, in column 3), with
/// α_j = C_0j cos − C_1j sin and β_j = C_0j sin + C_1j cos. The coefficients depend on θ alone, so
/// they are off the chain of products, whose every step is then three dependent multiply-adds
/// (a rotation, then the product, took five). A joint that does not turn has cos = 1, sin = 0; one
/// that does not slide has dθ = 0: one form for every joint, without branches.
#[inline(always)]
pub(crate) fn columns_times_joint<S: Real>(x: &Columns<S>, c: &Affine<f64>, m: &[S; 3]) -> Columns<S> {
    // Functions marked to inline, not `build` closures: on lanes of states the closure was too
    // large for LLVM to inline, so it ran out of line without the caller's AVX2 (a call per
    // column). (A loop over the columns with the last one's case inside unrolled worse.)
    let [cs, sn, t] = *m;
    let d = t + S::splat(c[2][3]);
    let x2 = x[2];
    [
        joint_column(
            x,
            c,
            cs,
            sn,
            0,
            &[x2[0] * c[2][0], x2[1] * c[2][0], x2[2] * c[2][0], x2[3] * c[2][0]],
        ),
        joint_column(
            x,
            c,
            cs,
            sn,
            1,
            &[x2[0] * c[2][1], x2[1] * c[2][1], x2[2] * c[2][1], x2[3] * c[2][1]],
        ),
        joint_column(
            x,
            c,
            cs,
            sn,
            2,
            &[x2[0] * c[2][2], x2[1] * c[2][2], x2[2] * c[2][2], x2[3] * c[2][2]],
        ),
        joint_column(
            x,
            c,
            cs,
            sn,
            3,
            &[
                x2[0].madd(d, x[3][0]),
                x2[1].madd(d, x[3][1]),
                x2[2].madd(d, x[3][2]),
                x2[3].madd(d, x[3][3]),
            ],
        ),
    ]
}

/// Column j of [`columns_times_joint`], given its last term `acc`: `S::COLUMN_ROWS` entries, the
/// rest zero.
#[inline(always)]
fn joint_column<S: Real>(x: &Columns<S>, c: &Affine<f64>, cs: S, sn: S, j: usize, acc: &[S; 4]) -> [S; 4] {
    let alpha = cs.maddc(c[0][j], -(sn * c[1][j]));
    let beta = sn.maddc(c[0][j], cs * c[1][j]);
    let entry = |r: usize| x[0][r].madd(alpha, x[1][r].madd(beta, acc[r]));
    let last = if S::COLUMN_ROWS == 4 { entry(3) } else { S::splat(0.0) };
    [entry(0), entry(1), entry(2), last]
}

/// C · E(θ) · y in one step on rows (the body Jacobian's form of [`columns_times_joint`]): row i
/// is α_i y_0 + β_i y_1 + C_i2 y_2 + (0, 0, 0, p_i + C_i2 dθ), with α_i = C_i0 cos + C_i1 sin and
/// β_i = C_i1 cos − C_i0 sin.
#[inline(always)]
fn const_times_joint_rows<S: Real>(c: &Affine<f64>, y: &Affine<S>, m: &[S; 3]) -> Affine<S> {
    // Plain loops, as in `columns_times_joint`.
    let [cs, sn, t] = *m;
    let z = S::splat(0.0);
    let mut out: Affine<S> = [[z; 4]; 3];
    for (i, row) in out.iter_mut().enumerate() {
        let alpha = cs.maddc(c[i][0], sn * c[i][1]);
        let beta = cs.maddc(c[i][1], -(sn * c[i][0]));
        let last = [z, z, z, t.maddc(c[i][2], S::splat(c[i][3]))];
        for (k, x) in row.iter_mut().enumerate() {
            *x = y[0][k].madd(alpha, y[1][k].madd(beta, y[2][k].maddc(c[i][2], last[k])));
        }
    }
    out
}

/// How a joint moves in its aligned frame: Z = s(ẑ, hẑ) (turn) or s(0, ẑ) (slide).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Axis {
    pub(crate) turn: bool,
    pub(crate) scale: f64,
    pub(crate) pitch: f64,
}

impl Axis {
    /// Z as a twist.
    pub(crate) fn twist(self) -> Twist {
        if self.turn {
            Twist::new(Vector3::z() * self.scale, Vector3::z() * (self.scale * self.pitch))
        } else {
            Twist::new(Vector3::zeros(), Vector3::z() * self.scale)
        }
    }
}

/// The chain for forward kinematics and Jacobians: N_1, and per joint Z_i and C_i.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct KinematicChain {
    pub(super) base: Affine<f64>,
    pub(super) axes: Vec<Axis>,
    pub(super) c: Vec<Affine<f64>>,
    /// E_i(θ) = (R_z(a_iθ), d_iθ ẑ).
    pub(super) motions: MotionScales,
    /// L_i = N_i⁻¹ M_i, the link frame {i} in joint i's aligned frame, when the robot has link
    /// frames (empty otherwise).
    pub(super) links: Vec<Affine<f64>>,
}

/// A frame at `origin` whose z-axis is the unit vector `u`.
pub(crate) fn frame_along(u: &Vector3<f64>, origin: Vector3<f64>) -> Se3 {
    let helper = if u.x.abs() < 0.9 { Vector3::x() } else { Vector3::y() };
    let x = (helper - u * u.dot(&helper)).normalize();
    let y = u.cross(&x);
    Se3::from_parts(So3::from_matrix_unchecked(Matrix3::from_columns(&[x, y, *u])), origin)
}

/// The aligned frame of a screw S (in any frame), and how the joint moves in it; `None` for S = 0.
pub(crate) fn align_screw(s: &Twist) -> Option<(Se3, Axis)> {
    let wn = s.w.norm();
    if wn > 0.0 {
        let (u, v) = (s.w / wn, s.v / wn);
        // v = −u × p + h u: the axis passes through p = u × v, the pitch is h = u · v.
        let axis = Axis {
            turn: true,
            scale: wn,
            pitch: u.dot(&v),
        };
        Some((frame_along(&u, u.cross(&v)), axis))
    } else {
        let vn = s.v.norm();
        (vn > 0.0).then(|| {
            let axis = Axis {
                turn: false,
                scale: vn,
                pitch: 0.0,
            };
            (frame_along(&(s.v / vn), Vector3::zeros()), axis)
        })
    }
}

impl KinematicChain {
    /// The chain of space screws S_i and home pose M; `None` without joints or for a zero screw.
    pub(crate) fn of(screws_space: &[Twist], home: &Se3) -> Option<Self> {
        let aligned: Vec<(Se3, Axis)> = screws_space.iter().map(align_screw).collect::<Option<_>>()?;
        let first = aligned.first()?.0;
        let c = aligned
            .iter()
            .enumerate()
            .map(|(i, (n, _))| {
                let next = aligned.get(i + 1).map_or(*home, |x| x.0);
                affine_of(&Pose::of(&(n.inverse() * next)))
            })
            .collect();
        let axes: Vec<Axis> = aligned.iter().map(|x| x.1).collect();
        let motions = MotionScales::new(axes.iter().map(|a| {
            if a.turn {
                (a.scale, a.scale * a.pitch)
            } else {
                (0.0, a.scale)
            }
        }));
        Some(KinematicChain {
            base: affine_of(&Pose::of(&first)),
            axes,
            c,
            motions,
            links: Vec::new(),
        })
    }

    /// The chain with the link frames M_{i−1,i} (n + 1 of them) for [`KinematicChain::link_poses`].
    pub(crate) fn of_links(screws_space: &[Twist], home: &Se3, link_frames: Option<&[Se3]>) -> Option<Self> {
        let mut chain = Self::of(screws_space, home)?;
        if let Some(frames) = link_frames {
            // L_{n+1} = N_n⁻¹ M_{n+1}: the tip {n+1} rides on the last joint too.
            let last = screws_space.len().saturating_sub(1);
            let mut m_i = Se3::identity();
            chain.links = frames
                .iter()
                .enumerate()
                .map(|(i, f)| {
                    m_i = m_i * *f;
                    let s = &screws_space[i.min(last)];
                    let (n_i, _) = align_screw(s).unwrap_or_else(|| unreachable!("`of` refuses zero screws"));
                    affine_of(&Pose::of(&(n_i.inverse() * m_i)))
                })
                .collect();
        }
        Some(chain)
    }

    /// Whether [`KinematicChain::link_poses`] can run (the chain was built with link frames).
    pub(crate) fn has_links(&self) -> bool {
        !self.links.is_empty()
    }

    /// T_{s,i}(θ) = e^{[S_1]θ_1} ⋯ e^{[S_i]θ_i} M_i for the links i = 1, …, n + 1 (the last is
    /// the tip {n+1}, M_{n+1} the product of every link frame), each given to `f` as `f(i − 1,
    /// T)`: one walk down the chain, the link frame being x E_i L_i where the walk goes on with
    /// x E_i C_i.
    pub(crate) fn link_poses(&self, q: &[f64], mut f: impl FnMut(usize, &Se3)) {
        let mut x: Columns<f64> = columns_of(&self.base);
        let n = self.axes.len();
        for chunk in 0..MotionScales::chunks(n) {
            let ms = self.motions.chunk(q, chunk);
            let start = chunk * CHUNK;
            for (k, m) in ms.iter().enumerate().take(n - start) {
                let i = start + k;
                f(i, &se3_of_columns(&columns_times_joint(&x, &self.links[i], m)));
                if i + 1 == n {
                    f(n, &se3_of_columns(&columns_times_joint(&x, &self.links[n], m)));
                }
                x = columns_times_joint(&x, &self.c[i], m);
            }
        }
    }

    /// T_sb(θ), as columns.
    #[inline(always)]
    pub(crate) fn fk_columns<S: Real>(&self, q: &[S]) -> Columns<S> {
        self.walk::<false, false, S>(q, &mut [])
    }

    /// T_sb as columns, and with `SPACE` the space Jacobian into `j` (not touched otherwise;
    /// column-major, or with `ROWS` row-major): one walk down the chain for both.
    #[inline(always)]
    fn walk<const SPACE: bool, const ROWS: bool, S: Real>(&self, q: &[S], j: &mut [S]) -> Columns<S> {
        let mut x: Columns<S> = columns_of(&self.base);
        let n = self.axes.len();
        // (The vector form, `kernels::simd`, computes each chunk's sines one chunk ahead; here, on
        // lanes of states, that copy of a chunk costs more than it saves.)
        for chunk in 0..MotionScales::chunks(n) {
            let ms = self.motions.chunk(q, chunk);
            let start = chunk * CHUNK;
            for (k, m) in ms.iter().enumerate().take(n - start) {
                let i = start + k;
                if SPACE && ROWS {
                    let mut col = [S::splat(0.0); 6];
                    Self::moved_axis(self.axes[i], &x, &mut col);
                    put_row_major(j, n, i, col);
                } else if SPACE {
                    Self::moved_axis(self.axes[i], &x, &mut j[6 * i..6 * i + 6]);
                }
                x = columns_times_joint(&x, &self.c[i], m);
            }
        }
        x
    }

    /// T_sb(θ).
    #[inline(always)]
    pub(crate) fn fk<S: Real>(&self, q: &[S]) -> Pose<S> {
        pose_of_columns(&self.fk_columns(q))
    }

    /// Column i of a Jacobian from the transform T that moves Z_i into its frame: Ad_T Z_i.
    #[inline(always)]
    fn moved_axis<S: Real>(axis: Axis, t: &Columns<S>, out: &mut [S]) {
        // Ad_T (ω, v) = (Rω, p × Rω + Rv), with ω = sẑ (or 0) and v = shẑ (or sẑ): Rẑ is R's
        // third column.
        let z = [t[2][0], t[2][1], t[2][2]];
        let p = [t[3][0], t[3][1], t[3][2]];
        let sc = axis.scale;
        if axis.turn {
            let pz = [
                p[1].madd(z[2], -(p[2] * z[1])),
                p[2].madd(z[0], -(p[0] * z[2])),
                p[0].madd(z[1], -(p[1] * z[0])),
            ];
            for k in 0..3 {
                out[k] = z[k] * sc;
                out[3 + k] = z[k].maddc(axis.pitch, pz[k]) * sc;
            }
        } else {
            for k in 0..3 {
                out[k] = S::splat(0.0);
                out[3 + k] = z[k] * sc;
            }
        }
    }

    /// The space Jacobian (6×n, column-major into `j`), and T_sb.
    #[inline(always)]
    pub(crate) fn jacobian_space<S: Real>(&self, q: &[S], j: &mut [S]) -> Pose<S> {
        pose_of_columns(&self.walk::<true, false, S>(q, j))
    }

    /// The space Jacobian (6×n, row-major into `j`), and T_sb.
    #[inline(always)]
    pub(crate) fn jacobian_space_rows<S: Real>(&self, q: &[S], j: &mut [S]) -> Pose<S> {
        pose_of_columns(&self.walk::<true, true, S>(q, j))
    }

    /// The body Jacobian (6×n, column-major into `j`), and T_sb; `motions` holds n entries.
    #[inline(always)]
    pub(crate) fn jacobian_body<S: Real>(&self, q: &[S], motions: &mut [[S; 3]], j: &mut [S]) -> Pose<S> {
        self.body::<false, S>(q, motions, j)
    }

    /// The body Jacobian (6×n, row-major into `j`), and T_sb; `motions` holds n entries.
    #[inline(always)]
    pub(crate) fn jacobian_body_rows<S: Real>(&self, q: &[S], motions: &mut [[S; 3]], j: &mut [S]) -> Pose<S> {
        self.body::<true, S>(q, motions, j)
    }

    /// The body Jacobian into `j`, column-major or with `ROWS` row-major, and T_sb.
    #[inline(always)]
    fn body<const ROWS: bool, S: Real>(&self, q: &[S], motions: &mut [[S; 3]], j: &mut [S]) -> Pose<S> {
        let n = self.axes.len();
        S::fill_motions(&self.motions, q, motions);
        let mut y: Affine<S> = splat_affine(&self.c[n - 1]);
        for i in (0..n).rev() {
            let axis = self.axes[i];
            if ROWS {
                let mut col = [S::splat(0.0); 6];
                Self::body_column(axis, &y, &mut col);
                put_row_major(j, n, i, col);
            } else {
                Self::body_column(axis, &y, &mut j[6 * i..6 * i + 6]);
            }
            y = const_times_joint_rows(if i > 0 { &self.c[i - 1] } else { &self.base }, &y, &motions[i]);
        }
        pose_of(&y)
    }

    /// Column i of the body Jacobian into `col`: Ad_{Q_i⁻¹} Z_i = (Rᵀ ω, Rᵀ(v − p × ω)) for
    /// Q_i = (R, p), as rows `y`.
    #[inline(always)]
    fn body_column<S: Real>(axis: Axis, y: &Affine<S>, col: &mut [S]) {
        let sc = axis.scale;
        if axis.turn {
            // Rᵀ ẑ is R's third row; v − p × ω = s(−p_y, p_x, h).
            let u = [-y[1][3], y[0][3]];
            for k in 0..3 {
                col[k] = y[2][k] * sc;
                col[3 + k] = y[2][k].maddc(axis.pitch, u[1].madd(y[1][k], u[0] * y[0][k])) * sc;
            }
        } else {
            for k in 0..3 {
                col[k] = S::splat(0.0);
                col[3 + k] = y[2][k] * sc;
            }
        }
    }
}

/// Column i of a 6×n Jacobian into `j` row-major (the batches' layout, so that the lanes go out
/// as one run of 6n values).
#[inline(always)]
fn put_row_major<S: Real>(j: &mut [S], n: usize, i: usize, col: [S; 6]) {
    for (k, x) in col.into_iter().enumerate() {
        j[k * n + i] = x;
    }
}
