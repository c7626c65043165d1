//! Batches of robot states through the kernels: four states at a time in SIMD lanes (structure of
//! arrays: lane k of every quantity belongs to state k), and chunks of states across threads.
//!
//! The lanes run the same operations as one state does, so a batch item equals the single call
//! bit for bit. On x86-64 CPUs with AVX2 the lanes run in 256-bit registers (chosen at run time);
//! elsewhere the compiler splits them into the instructions the target has.

use super::dynamics::{six_of, AbaJoint, DynamicsChain, CRBA_SCRATCH};
use super::kinematics::{KinematicChain, Pose};
use super::{build, splat_all, Lanes, Real};
use crate::error::{ensure_finite, Error, Result};
use crate::model::{Frame, Robot};
use crate::rigid::Wrench;
use nalgebra::Vector3;
use rayon::prelude::*;

/// States per SIMD group.
const LANES: usize = 4;
type L = Lanes<LANES>;

/// Rows per task when a batch runs across threads.
const TASK_ROWS: usize = 128;

/// Batches with fewer rows run on the calling thread.
const PARALLEL_MIN_ROWS: usize = 512;

/// How a batch runs: SIMD lanes across items, threads across chunks. Both on by default; the
/// switches exist to measure what each contributes (`benches/native.py`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct BatchPlan {
    /// Four items at a time in SIMD lanes.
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
fn gather(src: &[f64], width: usize, first: usize, count: usize, k: usize) -> L {
    Lanes(build(|l| src[(first + l.min(count - 1)) * width + k]))
}

/// The per-row inputs of one batch call: flat row-major arrays of `width` values per row.
#[derive(Clone, Copy)]
struct Rows<'a> {
    inputs: [&'a [f64]; 3],
    width: usize,
}

impl Rows<'_> {
    /// Input `input` of rows `first..first + count` into lanes.
    #[inline(always)]
    fn lanes(&self, input: usize, first: usize, count: usize, out: &mut [L]) {
        for (k, x) in out.iter_mut().enumerate() {
            *x = gather(self.inputs[input], self.width, first, count, k);
        }
    }
    #[inline(always)]
    fn row(&self, input: usize, r: usize) -> &[f64] {
        &self.inputs[input][r * self.width..(r + 1) * self.width]
    }
}

/// Writes lane l of `values` into row l of `out`.
#[inline(always)]
fn scatter(values: &[L], out: &mut [f64], item: usize) {
    for (l, row) in out.chunks_mut(item).enumerate() {
        for (x, v) in row.iter_mut().zip(values) {
            *x = v.0[l];
        }
    }
}

/// One chunk of rows (`out` holds their results, `item` values each) for one operation.
trait Chunk: Sync {
    /// Output values per row.
    fn item(&self) -> usize;
    /// Rows `first..` into `out`, in SIMD groups.
    fn lanes(&self, rows: Rows<'_>, first: usize, out: &mut [f64]) -> Result<()>;
    /// Rows `first..` into `out`, one at a time.
    fn scalar(&self, rows: Rows<'_>, first: usize, out: &mut [f64]) -> Result<()>;
}

/// Runs `op.lanes` compiled for AVX2 where the CPU has it.
fn lanes_dispatch(op: &impl Chunk, rows: Rows<'_>, first: usize, out: &mut [f64]) -> Result<()> {
    #[cfg(target_arch = "x86_64")]
    {
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: the CPU has AVX2, checked on the line above, which is all `with_avx2`
            // requires of its caller.
            #[allow(unsafe_code)]
            return unsafe { with_avx2(op, rows, first, out) };
        }
    }
    op.lanes(rows, first, out)
}

/// `op.lanes` with AVX2 enabled: the kernels are `#[inline(always)]`, so they compile into this
/// function with 256-bit lanes.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn with_avx2(op: &impl Chunk, rows: Rows<'_>, first: usize, out: &mut [f64]) -> Result<()> {
    op.lanes(rows, first, out)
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
        out.chunks_mut(TASK_ROWS * item).enumerate().try_for_each(chunk)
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
    fn lanes(&self, rows: Rows<'_>, first: usize, out: &mut [f64]) -> Result<()> {
        let mut q = vec![L::splat(0.0); rows.width];
        for (g, o) in out.chunks_mut(LANES * 16).enumerate() {
            let count = o.len() / 16;
            rows.lanes(0, first + g * LANES, count, &mut q);
            let t: Pose<L> = self.0.fk(&q);
            for (l, row) in o.chunks_mut(16).enumerate() {
                write_pose(&build(|k| t.r[k].0[l]), &build(|k| t.p[k].0[l]), row);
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
    fn lanes(&self, rows: Rows<'_>, first: usize, out: &mut [f64]) -> Result<()> {
        let n = self.2;
        let (mut j, mut motions) = (vec![L::splat(0.0); 6 * n], vec![[L::splat(0.0); 3]; n]);
        let mut q = vec![L::splat(0.0); n];
        for (g, o) in out.chunks_mut(LANES * 6 * n).enumerate() {
            let count = o.len() / (6 * n);
            rows.lanes(0, first + g * LANES, count, &mut q);
            match self.1 {
                Frame::Space => self.0.jacobian_space(&q, &mut j),
                Frame::Body => self.0.jacobian_body(&q, &mut motions, &mut j),
            };
            // Row-major 6×n out of column-major j (by iterators: the index checks leave the
            // inner loop).
            for (l, row) in o.chunks_mut(6 * n).enumerate() {
                for (k, out_k) in row.chunks_exact_mut(n).enumerate() {
                    for (x, column) in out_k.iter_mut().zip(j.chunks_exact(6)) {
                        *x = column[k].0[l];
                    }
                }
            }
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

type Six = [[f64; 3]; 2];

fn splat_six(f: &Six) -> [[L; 3]; 2] {
    f.map(|v| splat_all(&v))
}

struct Rnea<'a>(&'a DynamicsChain, [f64; 3], Six, usize);

impl Chunk for Rnea<'_> {
    fn item(&self) -> usize {
        self.3
    }
    #[inline(always)]
    fn lanes(&self, rows: Rows<'_>, first: usize, out: &mut [f64]) -> Result<()> {
        let n = self.3;
        let (g, f) = (splat_all(&self.1), splat_six(&self.2));
        let (mut motions, mut scratch, mut tau) = (
            vec![[L::splat(0.0); 3]; n],
            vec![[L::splat(0.0); 6]; n],
            vec![L::splat(0.0); n],
        );
        let (mut q, mut dq, mut ddq) = (vec![L::splat(0.0); n], vec![L::splat(0.0); n], vec![L::splat(0.0); n]);
        for (k, o) in out.chunks_mut(LANES * n).enumerate() {
            let (r, count) = (first + k * LANES, o.len() / n);
            rows.lanes(0, r, count, &mut q);
            rows.lanes(1, r, count, &mut dq);
            rows.lanes(2, r, count, &mut ddq);
            self.0.rnea(&q, &dq, &ddq, g, &f, &mut motions, &mut scratch, &mut tau);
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
            self.0.rnea(q, dq, ddq, self.1, &self.2, &mut motions, &mut scratch, o);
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
    fn lanes(&self, rows: Rows<'_>, first: usize, out: &mut [f64]) -> Result<()> {
        let n = self.1;
        let (mut motions, mut base, mut m) = (
            vec![[L::splat(0.0); 3]; n],
            vec![[L::splat(0.0); CRBA_SCRATCH]; n],
            vec![L::splat(0.0); n * n],
        );
        let mut q = vec![L::splat(0.0); n];
        for (k, o) in out.chunks_mut(LANES * n * n).enumerate() {
            let count = o.len() / (n * n);
            rows.lanes(0, first + k * LANES, count, &mut q);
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
        source: Box::new(crate::dynamics::massless_joint(joint)),
    }
}

impl Chunk for Aba<'_> {
    fn item(&self) -> usize {
        self.3
    }
    #[inline(always)]
    fn lanes(&self, rows: Rows<'_>, first: usize, out: &mut [f64]) -> Result<()> {
        let n = self.3;
        let (g, f) = (splat_all(&self.1), splat_six(&self.2));
        let (mut motions, mut scratch, mut ddq) = (
            vec![[L::splat(0.0); 3]; n],
            vec![AbaJoint::zero(); n],
            vec![L::splat(0.0); n],
        );
        let (mut q, mut dq, mut tau) = (vec![L::splat(0.0); n], vec![L::splat(0.0); n], vec![L::splat(0.0); n]);
        for (k, o) in out.chunks_mut(LANES * n).enumerate() {
            let (r, count) = (first + k * LANES, o.len() / n);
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

/// Rows one at a time through `f` (a Robot method with its workspace), across threads as `plan`
/// says: for robots the kernels do not cover (inertias without the rigid-body form).
fn per_row(
    robot: &Robot,
    inputs: [&[f64]; 3],
    out: &mut [f64],
    item: usize,
    plan: BatchPlan,
    f: impl Fn(&mut crate::model::Workspace, [&[f64]; 3], &mut [f64]) -> Result<()> + Sync,
) -> Result<()> {
    let n = robot.dof();
    let chunk = |(c, o): (usize, &mut [f64])| {
        let mut ws = robot.workspace();
        for (k, row) in o.chunks_mut(item).enumerate() {
            let r = c * TASK_ROWS + k;
            f(&mut ws, inputs.map(|x| &x[r * n..(r + 1) * n]), row).map_err(|e| Error::InBatch {
                index: r,
                source: Box::new(e),
            })?;
        }
        Ok(())
    };
    if plan.threads && out.len() / item >= PARALLEL_MIN_ROWS {
        out.par_chunks_mut(TASK_ROWS * item).enumerate().try_for_each(chunk)
    } else {
        out.chunks_mut(TASK_ROWS * item).enumerate().try_for_each(chunk)
    }
}

/// Checks that three row inputs and the output agree in rows.
fn check_rows(inputs: [(&'static str, &[f64]); 3], width: usize, out: &[f64], item: usize) -> Result<()> {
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

/// # Batches through the compiled kernels
///
/// N states side by side (row-major, N rows of n), results row-major per item, computed four at
/// a time in SIMD lanes and across threads as `plan` says. Item k equals the single call on row k
/// bit for bit.
impl Robot {
    /// N forward kinematics T_sb (4×4 row-major each, 16 values) into `out`.
    ///
    /// # Errors
    /// [`Error::Shape`] for buffers of other lengths; [`Error::InBatch`] around
    /// [`Error::NonFinite`] for a row with NaN or infinities.
    ///
    /// # Example
    /// ```
    /// use screwkit::kernels::BatchPlan;
    /// let r = screwkit::model::load("ur5").unwrap();
    /// let q = [0.1, -0.5, 0.9, 0.0, 1.2, -0.3, 0.0, 0.2, 0.0, 0.0, 0.0, 0.0];
    /// let mut out = vec![0.0; 32];
    /// r.fk_batch(&q, &mut out, BatchPlan::default()).unwrap();
    /// let one = r.fk(&q[..6]).unwrap().to_matrix();
    /// assert_eq!(out[3], one[(0, 3)]);
    /// ```
    pub fn fk_batch(&self, q: &[f64], out: &mut [f64], plan: BatchPlan) -> Result<()> {
        let chain = self.kinematic_chain.as_ref().ok_or_else(no_joints)?;
        run(&Fk(chain), [("q", q); 3], self.dof(), out, plan)
    }

    /// N Jacobians (6×n row-major each) in the given frame into `out`.
    ///
    /// # Errors
    /// As [`Robot::fk_batch`].
    pub fn jacobian_batch(&self, q: &[f64], frame: Frame, out: &mut [f64], plan: BatchPlan) -> Result<()> {
        let chain = self.kinematic_chain.as_ref().ok_or_else(no_joints)?;
        run(
            &Jacobian(chain, frame, self.dof()),
            [("q", q); 3],
            self.dof(),
            out,
            plan,
        )
    }

    /// N inverse dynamics τ (n each) into `out`, one gravity and tip wrench for all (MR §8.3.2).
    ///
    /// # Errors
    /// As [`Robot::fk_batch`]; [`Error::Model`] for a robot without link frames and inertias.
    /// (Robots whose inertias lack the rigid-body form run row by row through the general path.)
    ///
    /// # Example
    /// ```
    /// use screwkit::kernels::BatchPlan;
    /// use screwkit::rigid::Wrench;
    /// use nalgebra::Vector3;
    /// let r = screwkit::model::load("ur5").unwrap();
    /// let q: Vec<f64> = (0..60).map(|k| (k as f64 * 0.37).sin()).collect(); // 10 states
    /// let (dq, ddq) = (vec![0.1; 60], vec![-0.2; 60]);
    /// let g = Vector3::new(0.0, 0.0, -9.81);
    /// let mut tau = vec![0.0; 60];
    /// r.inverse_dynamics_batch(&q, &dq, &ddq, &g, &Wrench::default(), &mut tau, BatchPlan::default()).unwrap();
    /// let one = r.inverse_dynamics(&q[54..], &dq[54..], &ddq[54..], &g, &Wrench::default()).unwrap();
    /// assert_eq!(&tau[54..], one.as_slice()); // item 9 is its single call, bit for bit
    /// ```
    #[allow(clippy::too_many_arguments)]
    pub fn inverse_dynamics_batch(
        &self,
        q: &[f64],
        dq: &[f64],
        ddq: &[f64],
        gravity: &Vector3<f64>,
        f_tip: &Wrench,
        out: &mut [f64],
        plan: BatchPlan,
    ) -> Result<()> {
        let n = self.dof();
        let Some((kernel, g, f)) = self.batch_dynamics(gravity, f_tip)? else {
            check_rows([("q", q), ("dq", dq), ("ddq", ddq)], n, out, n)?;
            return per_row(self, [q, dq, ddq], out, n, plan, |ws, x, o| {
                self.inverse_dynamics_into(ws, x[0], x[1], x[2], gravity, f_tip, o)
            });
        };
        run(
            &Rnea(kernel, g, f, n),
            [("q", q), ("dq", dq), ("ddq", ddq)],
            n,
            out,
            plan,
        )
    }

    /// N mass matrices (n×n each) into `out`.
    ///
    /// # Errors
    /// As [`Robot::inverse_dynamics_batch`].
    pub fn mass_matrix_batch(&self, q: &[f64], out: &mut [f64], plan: BatchPlan) -> Result<()> {
        let n = self.dof();
        let Some((kernel, _, _)) = self.batch_dynamics(&Vector3::zeros(), &Wrench::default())? else {
            check_rows([("q", q); 3], n, out, n * n)?;
            return per_row(self, [q; 3], out, n * n, plan, |ws, x, o| {
                self.mass_matrix_into(ws, x[0], o)
            });
        };
        run(&Crba(kernel, n), [("q", q); 3], n, out, plan)
    }

    /// N forward dynamics θ̈ (n each) into `out`, one gravity and tip wrench for all.
    ///
    /// # Errors
    /// As [`Robot::inverse_dynamics_batch`], and [`Error::InBatch`] around [`Error::Model`] for a
    /// row where a joint moves no mass.
    #[allow(clippy::too_many_arguments)]
    pub fn forward_dynamics_batch(
        &self,
        q: &[f64],
        dq: &[f64],
        tau: &[f64],
        gravity: &Vector3<f64>,
        f_tip: &Wrench,
        out: &mut [f64],
        plan: BatchPlan,
    ) -> Result<()> {
        let n = self.dof();
        let Some((kernel, g, f)) = self.batch_dynamics(gravity, f_tip)? else {
            check_rows([("q", q), ("dq", dq), ("tau", tau)], n, out, n)?;
            return per_row(self, [q, dq, tau], out, n, plan, |ws, x, o| {
                self.forward_dynamics_into(ws, x[0], x[1], x[2], gravity, f_tip, o)
            });
        };
        run(
            &Aba(kernel, g, f, n),
            [("q", q), ("dq", dq), ("tau", tau)],
            n,
            out,
            plan,
        )
    }

    /// The dynamics kernel with gravity and the tip wrench as numbers; `None` for a robot the
    /// kernels do not cover (its rows then go one at a time through the general path).
    #[allow(clippy::type_complexity)]
    fn batch_dynamics(
        &self,
        gravity: &Vector3<f64>,
        f_tip: &Wrench,
    ) -> Result<Option<(&DynamicsChain, [f64; 3], Six)>> {
        ensure_finite("gravity", gravity.as_slice())?;
        ensure_finite("f_tip", f_tip.to_vector().as_slice())?;
        let d = self.dynamics_model()?;
        Ok(d.kernel
            .as_ref()
            .map(|k| (k, [gravity.x, gravity.y, gravity.z], six_of(f_tip))))
    }
}

fn no_joints() -> Error {
    Error::Model {
        what: "joints".into(),
        reason: "a robot without joints has nothing to batch".into(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kernels::kinematics::tests::{mixed_robot, random_chain};
    use crate::model::load;

    fn rows(n: usize, count: usize, seed: f64) -> Vec<f64> {
        (0..n * count)
            .map(|k| ((k as f64) * 0.731 + seed).sin() * 2.0)
            .collect()
    }

    #[test]
    fn every_plan_gives_each_item_its_single_call_bit_for_bit() {
        let robots = [load("ur5").unwrap(), mixed_robot(), random_chain(11)];
        let g = Vector3::new(0.2, -0.1, -9.81);
        let f = Wrench::new(Vector3::new(0.3, 0.1, -0.2), Vector3::new(1.0, -2.0, 0.5));
        for r in &robots {
            let n = r.dof();
            // Not a multiple of the lanes, more than one task, and over the threshold for threads.
            let count = 4 * TASK_ROWS + 7;
            let (q, dq, x) = (rows(n, count, 0.1), rows(n, count, 0.7), rows(n, count, 1.3));
            let mut ws = r.workspace();
            for plan in [
                BatchPlan::default(),
                BatchPlan {
                    simd: false,
                    threads: true,
                },
                BatchPlan {
                    simd: true,
                    threads: false,
                },
            ] {
                let mut out = vec![0.0; count * 16];
                r.fk_batch(&q, &mut out, plan).unwrap();
                let mut jac = vec![0.0; count * 6 * n];
                r.jacobian_batch(&q, Frame::Body, &mut jac, plan).unwrap();
                let mut tau = vec![0.0; count * n];
                r.inverse_dynamics_batch(&q, &dq, &x, &g, &f, &mut tau, plan).unwrap();
                let mut mm = vec![0.0; count * n * n];
                r.mass_matrix_batch(&q, &mut mm, plan).unwrap();
                let mut ddq = vec![0.0; count * n];
                r.forward_dynamics_batch(&q, &dq, &x, &g, &f, &mut ddq, plan).unwrap();
                for k in [0, 1, 5, count - 1] {
                    let row = |v: &[f64]| v[k * n..(k + 1) * n].to_vec();
                    let t = r.fk(&row(&q)).unwrap().to_matrix();
                    assert_eq!(out[k * 16 + 7], t[(1, 3)], "{} {plan:?}", r.name);
                    let j = r.jacobian(&row(&q), Frame::Body).unwrap();
                    assert_eq!(jac[k * 6 * n + n + 1], j[(1, 1)]);
                    let mut one = vec![0.0; n];
                    r.inverse_dynamics_into(&mut ws, &row(&q), &row(&dq), &row(&x), &g, &f, &mut one)
                        .unwrap();
                    assert_eq!(&tau[k * n..(k + 1) * n], one.as_slice());
                    let m = r.mass_matrix(&row(&q)).unwrap();
                    assert_eq!(&mm[k * n * n..(k + 1) * n * n], m.as_slice());
                    r.forward_dynamics_into(&mut ws, &row(&q), &row(&dq), &row(&x), &g, &f, &mut one)
                        .unwrap();
                    assert_eq!(&ddq[k * n..(k + 1) * n], one.as_slice());
                }
            }
        }
    }

    #[test]
    fn robots_outside_the_kernels_run_row_by_row() {
        let mut r = load("ur5").unwrap();
        r.dynamics.as_mut().unwrap().kernel = None;
        let q = rows(6, 600, 0.3);
        let (mut a, mut b) = (vec![0.0; 600 * 36], vec![0.0; 600 * 36]);
        r.mass_matrix_batch(&q, &mut a, BatchPlan::default()).unwrap();
        load("ur5")
            .unwrap()
            .mass_matrix_batch(&q, &mut b, BatchPlan::default())
            .unwrap();
        let worst = a.iter().zip(&b).fold(0.0_f64, |m, (x, y)| m.max((x - y).abs()));
        assert!(worst < 1e-12, "{worst}");
        let mut tau = vec![0.0; 600 * 6];
        let g = Vector3::new(0.0, 0.0, -9.81);
        let mut bad = q.clone();
        bad[599 * 6] = f64::INFINITY;
        let e = r.inverse_dynamics_batch(&bad, &q, &q, &g, &Wrench::default(), &mut tau, BatchPlan::default());
        assert!(matches!(e, Err(Error::InBatch { index: 599, .. })), "{e:?}");
    }

    #[test]
    fn bad_rows_are_reported_with_their_index() {
        let r = load("ur5").unwrap();
        let mut q = rows(6, 20, 0.0);
        q[13 * 6 + 2] = f64::NAN;
        let mut out = vec![0.0; 20 * 16];
        let e = r.fk_batch(&q, &mut out, BatchPlan::default()).unwrap_err();
        assert!(matches!(e, Error::InBatch { index: 13, .. }), "{e}");
        let e = r.fk_batch(&q[..10], &mut out, BatchPlan::default()).unwrap_err();
        assert!(matches!(e, Error::Shape { .. }), "{e}");
        let panda = load("panda").unwrap(); // no inertias
        let e = panda
            .mass_matrix_batch(&[0.0; 7], &mut [0.0; 49], BatchPlan::default())
            .unwrap_err();
        assert!(matches!(e, Error::Model { .. }), "{e}");
    }
}
