//! Batches of robot states through the kernels: four or eight states at a time in SIMD lanes
//! (structure of arrays: lane k of every quantity belongs to state k), and chunks of states across
//! threads.
//!
//! The lanes run the same operations as one state does, so a batch item equals the single call
//! bit for bit. On x86-64 CPUs with AVX-512 the lanes are eight states in 512-bit registers, with
//! AVX2 four in 256-bit ones (chosen at run time); elsewhere four, which the compiler splits into
//! the instructions the target has.

use super::dynamics::{AbaJoint, DynamicsChain, CRBA_SCRATCH};
use super::kinematics::{KinematicChain, Pose};
use super::{build, splat_all, Lanes, Real};
use crate::error::{ensure_finite, massless_joint, Error, Result};
use crate::rigid::Frame;
use rayon::prelude::*;

/// States per group of the portable lanes and of the AVX2 ones.
pub(crate) const LANES: usize = 4;
/// The most states a group holds (the AVX-512 lanes).
pub(crate) const MAX_LANES: usize = 8;
type L = Lanes<LANES>;

/// The lanes of a SIMD group, [`Group::LANES`] states side by side: [`Lanes`] (the portable
/// form, which the compiler vectorises as it sees fit), or where the CPU has AVX2 one 256-bit
/// register of four, or where it has AVX-512 one 512-bit register of eight (`simd::lanes`).
pub(crate) trait Group: Real {
    /// States per group.
    const LANES: usize;
    /// Lane l is `x[l]`, for l < [`Group::LANES`].
    fn from_lanes(x: &[f64; MAX_LANES]) -> Self;
    /// `x[l]` is lane l, for l < [`Group::LANES`] (zero past them).
    fn to_lanes(self) -> [f64; MAX_LANES];
    /// Four values of each of [`Group::LANES`] rows `stride` apart into four groups: lane l of
    /// `out[i]` is `src[l * stride + i]`. A row's four values are one load, and the transpose
    /// shuffles in registers (element by element, the loads and stores were a quarter of the
    /// kinematics batches' instructions).
    fn load4(src: &[f64], stride: usize) -> [Self; 4];
    /// The inverse of [`Group::load4`]: `dst[l * stride + i]` is lane l of `v[i]`.
    fn store4(v: [Self; 4], dst: &mut [f64], stride: usize);
}

impl Group for L {
    const LANES: usize = LANES;
    #[inline(always)]
    fn from_lanes(x: &[f64; MAX_LANES]) -> Self {
        Lanes(build(|l| x[l]))
    }
    #[inline(always)]
    fn to_lanes(self) -> [f64; MAX_LANES] {
        build(|l| if l < LANES { self.0[l] } else { 0.0 })
    }
    #[inline(always)]
    fn load4(src: &[f64], stride: usize) -> [Self; 4] {
        build(|i| Lanes(build(|l| src[l * stride + i])))
    }
    #[inline(always)]
    fn store4(v: [Self; 4], dst: &mut [f64], stride: usize) {
        for (i, x) in v.iter().enumerate() {
            for (l, y) in x.0.iter().enumerate() {
                dst[l * stride + i] = *y;
            }
        }
    }
}

/// Rows per task when a batch runs across threads.
pub(crate) const TASK_ROWS: usize = 128;

/// Batches of robot states with fewer rows run on the calling thread (see `crate::batch` for the
/// whole policy).
pub const PARALLEL_MIN_ROWS: usize = 512;

/// How a batch of robot states runs: SIMD lanes across items, threads across chunks. Both on by
/// default; the switches exist to measure what each contributes (`benches/native.py`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct BatchPlan {
    /// Four items at a time in SIMD lanes (eight where the CPU has AVX-512).
    pub simd: bool,
    /// Chunks of items across rayon's threads (for batches of 512 items or more).
    pub threads: bool,
}

impl Default for BatchPlan {
    fn default() -> Self {
        BatchPlan {
            simd: true,
            threads: true,
        }
    }
}

/// Lane l of the group: component `k` of row `first + l` (the last row again past `count`).
#[inline(always)]
fn gather<G: Group>(src: &[f64], width: usize, first: usize, count: usize, k: usize) -> G {
    G::from_lanes(&build(|l| src[(first + l.min(count - 1)) * width + k]))
}

/// The per-row inputs of one batch call: flat row-major arrays of `width` values per row.
#[derive(Clone, Copy)]
pub(crate) struct Rows<'a> {
    inputs: [&'a [f64]; 3],
    width: usize,
}

impl Rows<'_> {
    /// Input `input` of rows `first..first + count` into lanes: four values of every row at a
    /// time by [`Group::load4`], the last four of a row whose width is not a multiple of four
    /// overlapping the ones before.
    #[inline(always)]
    fn lanes<G: Group>(&self, input: usize, first: usize, count: usize, out: &mut [G]) {
        let (src, width) = (self.inputs[input], self.width);
        if count < G::LANES || width < 4 {
            for (k, x) in out.iter_mut().enumerate() {
                *x = gather(src, width, first, count, k);
            }
            return;
        }
        let rows = &src[first * width..(first + G::LANES) * width];
        // Group by group, never as a copy of several: with AVX-512 a copy moves 512 bits at a
        // time, and a 512-bit load of two groups just stored as two waits for both stores to
        // retire (the store-to-load forwarding fails), a stall on every group of rows. So does a
        // load of a group gathered value by value (stored in parts): hence the overlap.
        let whole = width / 4 * 4;
        for at in (0..whole).step_by(4) {
            for (o, x) in out[at..at + 4].iter_mut().zip(G::load4(&rows[at..], width)) {
                *o = x;
            }
        }
        if whole < width {
            let t = G::load4(&rows[width - 4..], width);
            for k in whole..width {
                out[k] = t[k + 4 - width];
            }
        }
    }
    #[inline(always)]
    fn row(&self, input: usize, r: usize) -> &[f64] {
        &self.inputs[input][r * self.width..(r + 1) * self.width]
    }
}

/// Writes lane l of `values` into row l of `out`, rows of `item` values.
#[inline(always)]
fn scatter<G: Group>(values: &[G], out: &mut [f64], item: usize) {
    scatter_with(values.len(), |i| values[i], out, item, 0);
}

/// Writes lane l of `value(i)`, i < `len`, at `at + i` in row l of `out` (rows `stride` values
/// apart): four values of every row at a time by [`Group::store4`], the last four (when `len` is
/// not a multiple of four) overlapping the ones before, whose values they write again.
#[inline(always)]
fn scatter_with<G: Group>(len: usize, value: impl Fn(usize) -> G, out: &mut [f64], stride: usize, at: usize) {
    let count = out.len() / stride;
    if count == G::LANES && len >= 4 {
        let whole = len / 4 * 4;
        let last = (whole < len).then_some(len - 4);
        for b in (0..whole).step_by(4).chain(last) {
            G::store4(
                [value(b), value(b + 1), value(b + 2), value(b + 3)],
                &mut out[at + b..],
                stride,
            );
        }
        return;
    }
    for i in 0..len {
        let v = value(i).to_lanes();
        for (l, x) in v.iter().enumerate().take(count) {
            out[l * stride + at + i] = *x;
        }
    }
}

/// One chunk of rows (`out` holds their results, `item` values each) for one operation.
pub(crate) trait Chunk: Sync {
    /// Output values per row.
    fn item(&self) -> usize;
    /// Rows `first..` into `out`, in SIMD groups.
    fn lanes<G: Group>(&self, rows: Rows<'_>, first: usize, out: &mut [f64]) -> Result<()>;
    /// Rows `first..` into `out`, one at a time.
    fn scalar(&self, rows: Rows<'_>, first: usize, out: &mut [f64]) -> Result<()>;
}

/// Runs `op.lanes` eight states at a time in 512-bit registers where the CPU has AVX-512, four in
/// 256-bit ones where it has AVX2, on [`Lanes`] elsewhere.
fn lanes_dispatch(op: &impl Chunk, rows: Rows<'_>, first: usize, out: &mut [f64]) -> Result<()> {
    #[cfg(target_arch = "x86_64")]
    {
        if super::cpu::wide_path() {
            // SAFETY: `wide_path` is true only where the CPU has AVX-512F, AVX2 and FMA, which is
            // all `avx512::chunk` requires of its caller.
            #[allow(unsafe_code)]
            return unsafe { super::simd::avx512::chunk(op, rows, first, out) };
        }
        if super::cpu::vector_path() {
            // SAFETY: `vector_path` is true only where the CPU has AVX2 and FMA, which is all
            // `lanes::chunk` requires of its caller.
            #[allow(unsafe_code)]
            return unsafe { super::simd::lanes::chunk(op, rows, first, out) };
        }
    }
    op.lanes::<L>(rows, first, out)
}

/// Checks the inputs, then runs `op` over every row.
fn run(
    op: &impl Chunk,
    inputs: [(&'static str, &[f64]); 3],
    width: usize,
    out: &mut [f64],
    plan: BatchPlan,
) -> Result<()> {
    let item = op.item();
    let rows_n = out.len() / item.max(1);
    check_rows(inputs, width, out, item)?;
    for (k, (what, x)) in inputs.into_iter().enumerate() {
        // An operation of q alone passes it as all three inputs: check it once.
        if inputs[..k].iter().any(|(_, y)| std::ptr::eq(*y, x)) {
            continue;
        }
        // One pass that vectorises (no early exit); the rows only when something is not finite.
        if x.iter().fold(true, |ok, v| ok & v.is_finite()) {
            continue;
        }
        for (i, row) in x.chunks_exact(width.max(1)).enumerate() {
            ensure_finite(what, row).map_err(|e| Error::InBatch {
                index: i,
                source: Box::new(e),
            })?;
        }
    }
    let rows = Rows {
        inputs: inputs.map(|x| x.1),
        width,
    };
    let chunk = |(c, o): (usize, &mut [f64])| {
        let first = c * TASK_ROWS;
        if plan.simd {
            lanes_dispatch(op, rows, first, o)
        } else {
            op.scalar(rows, first, o)
        }
    };
    if plan.threads && rows_n >= PARALLEL_MIN_ROWS {
        out.par_chunks_mut(TASK_ROWS * item).enumerate().try_for_each(chunk)
    } else {
        // All the rows in one call, so its scratch is allocated once: per task of rows, the
        // allocations took 8% of a Jacobian batch (glibc tidies its free lists on every request
        // of 1 KiB or more).
        chunk((0, out))
    }
}

struct Fk<'a>(&'a KinematicChain);

fn write_pose(r: &[f64; 9], p: &[f64; 3], out: &mut [f64]) {
    out[..16].copy_from_slice(&[
        r[0], r[1], r[2], p[0], r[3], r[4], r[5], p[1], r[6], r[7], r[8], p[2], 0.0, 0.0, 0.0, 1.0,
    ]);
}

impl Chunk for Fk<'_> {
    fn item(&self) -> usize {
        16
    }
    #[inline(always)]
    fn lanes<G: Group>(&self, rows: Rows<'_>, first: usize, out: &mut [f64]) -> Result<()> {
        let mut q = vec![G::splat(0.0); rows.width];
        for (g, o) in out.chunks_mut(G::LANES * 16).enumerate() {
            let count = o.len() / 16;
            rows.lanes(0, first + g * G::LANES, count, &mut q);
            let t: Pose<G> = self.0.fk(&q);
            // Row i of lane l's 4×4 is lane l of (r_i0, r_i1, r_i2, p_i), the last row (0 0 0 1).
            for i in 0..3 {
                let v = [t.r[3 * i], t.r[3 * i + 1], t.r[3 * i + 2], t.p[i]];
                scatter_with(4, |k| v[k], o, 16, 4 * i);
            }
            for row in o.chunks_exact_mut(16) {
                row[12..].copy_from_slice(&[0.0, 0.0, 0.0, 1.0]);
            }
        }
        Ok(())
    }
    fn scalar(&self, rows: Rows<'_>, first: usize, out: &mut [f64]) -> Result<()> {
        for (k, o) in out.chunks_mut(16).enumerate() {
            let t = self.0.fk(rows.row(0, first + k));
            write_pose(&t.r, &t.p, o);
        }
        Ok(())
    }
}

struct Jacobian<'a>(&'a KinematicChain, Frame, usize);

impl Chunk for Jacobian<'_> {
    fn item(&self) -> usize {
        6 * self.2
    }
    #[inline(always)]
    fn lanes<G: Group>(&self, rows: Rows<'_>, first: usize, out: &mut [f64]) -> Result<()> {
        let n = self.2;
        let (mut j, mut motions) = (vec![G::splat(0.0); 6 * n], vec![[G::splat(0.0); 3]; n]);
        let mut q = vec![G::splat(0.0); n];
        for (g, o) in out.chunks_mut(G::LANES * 6 * n).enumerate() {
            let count = o.len() / (6 * n);
            rows.lanes(0, first + g * G::LANES, count, &mut q);
            // Row-major in the lanes, then out as one run of 6n values: four of them at a time
            // throughout (row by row, every row's last ones were a partial group).
            match self.1 {
                Frame::Space => self.0.jacobian_space_rows(&q, &mut j),
                Frame::Body => self.0.jacobian_body_rows(&q, &mut motions, &mut j),
            };
            scatter(&j, o, 6 * n);
        }
        Ok(())
    }
    fn scalar(&self, rows: Rows<'_>, first: usize, out: &mut [f64]) -> Result<()> {
        let n = self.2;
        let (mut j, mut motions) = (vec![0.0; 6 * n], vec![[0.0; 3]; n]);
        for (k, o) in out.chunks_mut(6 * n).enumerate() {
            let q = rows.row(0, first + k);
            match self.1 {
                Frame::Space => self.0.jacobian_space(q, &mut j),
                Frame::Body => self.0.jacobian_body(q, &mut motions, &mut j),
            };
            for (k, out_k) in o.chunks_mut(n).enumerate() {
                for (i, x) in out_k.iter_mut().enumerate() {
                    *x = j[6 * i + k];
                }
            }
        }
        Ok(())
    }
}

/// A wrench (m, f) as two 3-vectors.
pub(crate) type Six = [[f64; 3]; 2];

fn splat_six<G: Group>(f: &Six) -> [[G; 3]; 2] {
    f.map(|v| splat_all(&v))
}

/// RNEA over rows (θ, θ̇, θ̈); with `moving` false, at rest: θ̇ = 0 and its input is not read.
struct Rnea<'a>(&'a DynamicsChain, [f64; 3], Six, usize, bool);

impl Chunk for Rnea<'_> {
    fn item(&self) -> usize {
        self.3
    }
    #[inline(always)]
    fn lanes<G: Group>(&self, rows: Rows<'_>, first: usize, out: &mut [f64]) -> Result<()> {
        let (n, moving) = (self.3, self.4);
        let (g, f) = (splat_all::<G, 3>(&self.1), splat_six::<G>(&self.2));
        let (mut motions, mut scratch, mut tau) = (
            vec![[G::splat(0.0); 3]; n],
            vec![[G::splat(0.0); 6]; n],
            vec![G::splat(0.0); n],
        );
        let (mut q, mut dq, mut ddq) = (vec![G::splat(0.0); n], vec![G::splat(0.0); n], vec![G::splat(0.0); n]);
        for (k, o) in out.chunks_mut(G::LANES * n).enumerate() {
            let (r, count) = (first + k * G::LANES, o.len() / n);
            rows.lanes(0, r, count, &mut q);
            rows.lanes(2, r, count, &mut ddq);
            if moving {
                rows.lanes(1, r, count, &mut dq);
                self.0.rnea(&q, &dq, &ddq, g, &f, &mut motions, &mut scratch, &mut tau);
            } else {
                self.0
                    .rnea_at_rest(&q, &ddq, g, &f, &mut motions, &mut scratch, &mut tau);
            }
            scatter(&tau, o, n);
        }
        Ok(())
    }
    fn scalar(&self, rows: Rows<'_>, first: usize, out: &mut [f64]) -> Result<()> {
        let n = self.3;
        let (mut motions, mut scratch) = (vec![[0.0; 3]; n], vec![[0.0; 6]; n]);
        for (k, o) in out.chunks_mut(n).enumerate() {
            let r = first + k;
            let (q, dq, ddq) = (rows.row(0, r), rows.row(1, r), rows.row(2, r));
            if self.4 {
                self.0.rnea(q, dq, ddq, self.1, &self.2, &mut motions, &mut scratch, o);
            } else {
                self.0
                    .rnea_at_rest(q, ddq, self.1, &self.2, &mut motions, &mut scratch, o);
            }
        }
        Ok(())
    }
}

/// The gravity torques of the rows of θ ([`DynamicsChain::gravity_torques`]): chain, gravity, n.
struct Gravity<'a>(&'a DynamicsChain, [f64; 3], usize);

impl Chunk for Gravity<'_> {
    fn item(&self) -> usize {
        self.2
    }
    #[inline(always)]
    fn lanes<G: Group>(&self, rows: Rows<'_>, first: usize, out: &mut [f64]) -> Result<()> {
        let n = self.2;
        let g = splat_all::<G, 3>(&self.1);
        let (mut motions, mut scratch, mut tau) = (
            vec![[G::splat(0.0); 3]; n],
            vec![[G::splat(0.0); 6]; n],
            vec![G::splat(0.0); n],
        );
        let mut q = vec![G::splat(0.0); n];
        for (k, o) in out.chunks_mut(G::LANES * n).enumerate() {
            let (r, count) = (first + k * G::LANES, o.len() / n);
            rows.lanes(0, r, count, &mut q);
            self.0.gravity_torques(&q, g, &mut motions, &mut scratch, &mut tau);
            scatter(&tau, o, n);
        }
        Ok(())
    }
    fn scalar(&self, rows: Rows<'_>, first: usize, out: &mut [f64]) -> Result<()> {
        let n = self.2;
        let (mut motions, mut scratch) = (vec![[0.0; 3]; n], vec![[0.0; 6]; n]);
        for (k, o) in out.chunks_mut(n).enumerate() {
            self.0
                .gravity_torques(rows.row(0, first + k), self.1, &mut motions, &mut scratch, o);
        }
        Ok(())
    }
}

struct Crba<'a>(&'a DynamicsChain, usize);

impl Chunk for Crba<'_> {
    fn item(&self) -> usize {
        self.1 * self.1
    }
    #[inline(always)]
    fn lanes<G: Group>(&self, rows: Rows<'_>, first: usize, out: &mut [f64]) -> Result<()> {
        let n = self.1;
        let (mut motions, mut base, mut m) = (
            vec![[G::splat(0.0); 3]; n],
            vec![[G::splat(0.0); CRBA_SCRATCH]; n],
            vec![G::splat(0.0); n * n],
        );
        let mut q = vec![G::splat(0.0); n];
        for (k, o) in out.chunks_mut(G::LANES * n * n).enumerate() {
            let count = o.len() / (n * n);
            rows.lanes(0, first + k * G::LANES, count, &mut q);
            self.0.crba(&q, &mut motions, &mut base, &mut m);
            scatter(&m, o, n * n);
        }
        Ok(())
    }
    fn scalar(&self, rows: Rows<'_>, first: usize, out: &mut [f64]) -> Result<()> {
        let n = self.1;
        let (mut motions, mut base) = (vec![[0.0; 3]; n], vec![[0.0; CRBA_SCRATCH]; n]);
        for (k, o) in out.chunks_mut(n * n).enumerate() {
            self.0.crba(rows.row(0, first + k), &mut motions, &mut base, o);
        }
        Ok(())
    }
}

struct Aba<'a>(&'a DynamicsChain, [f64; 3], Six, usize);

/// The error of a joint whose articulated inertia vanishes, in row `index`.
fn massless(index: usize, joint: usize) -> Error {
    Error::InBatch {
        index,
        source: Box::new(massless_joint(joint)),
    }
}

impl Chunk for Aba<'_> {
    fn item(&self) -> usize {
        self.3
    }
    #[inline(always)]
    fn lanes<G: Group>(&self, rows: Rows<'_>, first: usize, out: &mut [f64]) -> Result<()> {
        let n = self.3;
        let (g, f) = (splat_all::<G, 3>(&self.1), splat_six::<G>(&self.2));
        let (mut motions, mut scratch, mut ddq) = (
            vec![[G::splat(0.0); 3]; n],
            vec![AbaJoint::zero(); n],
            vec![G::splat(0.0); n],
        );
        let (mut q, mut dq, mut tau) = (vec![G::splat(0.0); n], vec![G::splat(0.0); n], vec![G::splat(0.0); n]);
        for (k, o) in out.chunks_mut(G::LANES * n).enumerate() {
            let (r, count) = (first + k * G::LANES, o.len() / n);
            rows.lanes(0, r, count, &mut q);
            rows.lanes(1, r, count, &mut dq);
            rows.lanes(2, r, count, &mut tau);
            let (worst, _) = self.0.aba(&q, &dq, &tau, g, &f, &mut motions, &mut scratch, &mut ddq);
            if worst <= f64::EPSILON {
                // Find the row, and the joint, one at a time (an error there, or all rows done).
                self.scalar(rows, r, o)?;
                continue;
            }
            scatter(&ddq, o, n);
        }
        Ok(())
    }
    fn scalar(&self, rows: Rows<'_>, first: usize, out: &mut [f64]) -> Result<()> {
        let n = self.3;
        let (mut motions, mut scratch) = (vec![[0.0; 3]; n], vec![AbaJoint::zero(); n]);
        for (k, o) in out.chunks_mut(n).enumerate() {
            let r = first + k;
            let (q, dq, tau) = (rows.row(0, r), rows.row(1, r), rows.row(2, r));
            let (worst, joint) = self.0.aba(q, dq, tau, self.1, &self.2, &mut motions, &mut scratch, o);
            if worst <= f64::EPSILON {
                return Err(massless(r, joint));
            }
        }
        Ok(())
    }
}

/// Checks that three row inputs and the output agree in rows.
pub(crate) fn check_rows(inputs: [(&'static str, &[f64]); 3], width: usize, out: &[f64], item: usize) -> Result<()> {
    let rows_n = out.len() / item.max(1);
    for (what, x) in inputs {
        if x.len() != rows_n * width || out.len() != rows_n * item {
            return Err(Error::Shape {
                what,
                expected: format!("{rows_n} rows of {width} values"),
                got: format!("{} values", x.len()),
            });
        }
    }
    Ok(())
}

/// N forward kinematics T_sb (4×4 row-major each) of the rows of `q` (n each) into `out`.
pub(crate) fn fk(chain: &KinematicChain, n: usize, q: &[f64], out: &mut [f64], plan: BatchPlan) -> Result<()> {
    run(&Fk(chain), [("q", q); 3], n, out, plan)
}

/// N Jacobians (6×n row-major each) in `frame` into `out`.
pub(crate) fn jacobian(
    chain: &KinematicChain,
    n: usize,
    q: &[f64],
    frame: Frame,
    out: &mut [f64],
    plan: BatchPlan,
) -> Result<()> {
    run(&Jacobian(chain, frame, n), [("q", q); 3], n, out, plan)
}

/// The rows (θ, θ̇, θ̈) of one batch, n values each, with their names for errors.
pub(crate) type States<'a> = [(&'static str, &'a [f64]); 3];

/// N inverse dynamics τ into `out`, with gravity `g` and tip wrench `f` (m, f) for all.
pub(crate) fn rnea(
    kernel: &DynamicsChain,
    n: usize,
    states: States<'_>,
    g: [f64; 3],
    f: Six,
    out: &mut [f64],
    plan: BatchPlan,
) -> Result<()> {
    run(&Rnea(kernel, g, f, n, true), states, n, out, plan)
}

/// N inverse dynamics at rest (θ̇ = 0) of the rows (θ, θ̈) into `out`: the gravity torques, the
/// tip's torques and M θ̈, each row equal to [`DynamicsChain::rnea_at_rest`] on it.
#[allow(clippy::too_many_arguments)]
pub(crate) fn rnea_at_rest(
    kernel: &DynamicsChain,
    n: usize,
    q: (&'static str, &[f64]),
    ddq: (&'static str, &[f64]),
    g: [f64; 3],
    f: Six,
    out: &mut [f64],
    plan: BatchPlan,
) -> Result<()> {
    run(&Rnea(kernel, g, f, n, false), [q, ddq, ddq], n, out, plan)
}

/// N gravity torques g(θ) of the rows of θ into `out`, each row equal to
/// [`DynamicsChain::gravity_torques`] on it.
pub(crate) fn gravity_torques(
    kernel: &DynamicsChain,
    n: usize,
    q: &[f64],
    g: [f64; 3],
    out: &mut [f64],
    plan: BatchPlan,
) -> Result<()> {
    run(&Gravity(kernel, g, n), [("q", q); 3], n, out, plan)
}

/// N mass matrices (n×n each) into `out`.
pub(crate) fn crba(kernel: &DynamicsChain, n: usize, q: &[f64], out: &mut [f64], plan: BatchPlan) -> Result<()> {
    run(&Crba(kernel, n), [("q", q); 3], n, out, plan)
}

/// N forward dynamics θ̈ of the rows (θ, θ̇, τ) into `out`.
pub(crate) fn aba(
    kernel: &DynamicsChain,
    n: usize,
    states: States<'_>,
    g: [f64; 3],
    f: Six,
    out: &mut [f64],
    plan: BatchPlan,
) -> Result<()> {
    run(&Aba(kernel, g, f, n), states, n, out, plan)
}
