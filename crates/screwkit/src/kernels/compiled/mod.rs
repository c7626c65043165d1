//! The inverse and forward dynamics specialised to one robot: the RNEA and ABA kernels recorded
//! once on the robot's chain ([`trace`]), every zero and one of its model folded in, and written
//! as x86-64 machine code by an emitter of our own ([`x86`]), once the robot's single calls are
//! many enough to repay it (`SCREWKIT_JIT_AFTER`, 1000 by default).
//!
//! A generic kernel multiplies by every entry of every joint's fixed transform and inertia; a
//! real robot's are mostly 0 and ±1 (the UR5's inertias are diagonal, its shifts have one entry
//! or two), so about half of the generic kernels' operations are products with constants that a
//! per-robot program leaves out (the UR5's RNEA keeps 550 of 1303, its ABA 1091 of 2808, a
//! fused multiply-add counted as one). Pinocchio's generated code (CppADCodeGen) does the same
//! from C compiled ahead of time; here the program is the kernel's own, recorded, so it computes
//! what the kernel computes, in its order, and gives its results bit for bit (see [`trace`] for
//! the one exception: the sign of a result that is exactly zero). ABA's check of its pivots (a
//! joint that moves no mass) compares values, which a recording cannot hold: the program outputs
//! each pivot and the diagonal it is scaled by, and the check runs on them after the call, with
//! the generic kernel's own operations ([`Worst`]).
//!
//! Only single calls use it: a batch's lanes already share each constant between states.
//! `SCREWKIT_NO_JIT=1` in the environment switches compiling off; so does a CPU without AVX, a
//! system that refuses executable memory, another architecture than x86-64 or another system than
//! a Unix, or a chain that the recording cannot take (the generic kernel then runs, as before).

mod trace;
#[cfg(all(target_arch = "x86_64", unix))]
mod x86;

#[cfg(all(target_arch = "x86_64", unix))]
use x86::Code;

/// Elsewhere nothing is compiled: a kernel that cannot be made.
#[cfg(not(all(target_arch = "x86_64", unix)))]
#[derive(Debug)]
enum Code {}

#[cfg(not(all(target_arch = "x86_64", unix)))]
impl Code {
    fn compile(_: &Program) -> Option<Self> {
        None
    }

    fn call(&self, _: [&[f64]; ARGS], _: &mut [f64]) {
        match *self {}
    }
}

pub(crate) use trace::Traced;

use super::dynamics::{AbaJoint, DynamicsChain, Pivots, Worst};
use std::sync::atomic::{AtomicU32, Ordering};
use std::sync::{Arc, OnceLock};
use trace::{record, Op, Tape};

/// The compiled function's inputs: the motions (cos, sin, shift of each joint), θ̇, θ̈, gravity
/// and the tip wrench (m, f); its one output is τ.
const ARGS: usize = 5;

/// A recorded program, its dead operations dropped.
#[derive(Debug)]
struct Program {
    ops: Vec<Op>,
    /// (operation, index into the output) for each output.
    #[cfg_attr(not(all(target_arch = "x86_64", unix)), allow(dead_code))] // read by the emitter
    outputs: Vec<(u32, u32)>,
}

impl Program {
    /// The operations that `outputs` need, renumbered in their order.
    fn of(tape: &Tape, outputs: &[u32]) -> Self {
        let mut live = vec![false; tape.ops.len()];
        for &o in outputs {
            live[o as usize] = true;
        }
        for i in (0..tape.ops.len()).rev() {
            if !live[i] {
                continue;
            }
            match tape.ops[i] {
                Op::Add(a, b) | Op::Sub(a, b) | Op::Mul(a, b) | Op::Div(a, b) => {
                    live[a as usize] = true;
                    live[b as usize] = true;
                }
                Op::Neg(a) => live[a as usize] = true,
                Op::Fma(a, b, c) | Op::Fms(a, b, c) | Op::Fnma(a, b, c) | Op::Fnms(a, b, c) => {
                    for x in [a, b, c] {
                        live[x as usize] = true;
                    }
                }
                Op::Input(_) | Op::Const(_) => {}
            }
        }
        let mut index = vec![u32::MAX; tape.ops.len()];
        let mut ops = Vec::new();
        for (i, op) in tape.ops.iter().enumerate() {
            if !live[i] {
                continue;
            }
            let r = |x: u32| index[x as usize];
            let op = match *op {
                Op::Add(a, b) => Op::Add(r(a), r(b)),
                Op::Sub(a, b) => Op::Sub(r(a), r(b)),
                Op::Mul(a, b) => Op::Mul(r(a), r(b)),
                Op::Div(a, b) => Op::Div(r(a), r(b)),
                Op::Neg(a) => Op::Neg(r(a)),
                Op::Fma(..) | Op::Fms(..) | Op::Fnma(..) | Op::Fnms(..) => {
                    let (kind, a, b, c) = op.fused().unwrap_or_default();
                    Op::of_fused(kind, r(a), r(b), r(c))
                }
                other => other,
            };
            index[i] = u32::try_from(ops.len()).expect("fewer than 2³² operations");
            ops.push(op);
        }
        let outputs = outputs
            .iter()
            .enumerate()
            .map(|(k, &o)| (index[o as usize], u32::try_from(k).expect("fewer than 2³² outputs")))
            .collect();
        Program { ops, outputs }
    }

    /// The operations that compute (not inputs or constants).
    fn arithmetic(&self) -> usize {
        self.ops
            .iter()
            .filter(|op| !matches!(op, Op::Input(_) | Op::Const(_)))
            .count()
    }
}

/// The inputs of a recording: θ̇, θ̈, gravity and the tip wrench (or zeros, without one).
fn inputs(n: usize, tip: bool) -> (Vec<Traced>, Vec<Traced>, [Traced; 3], [[Traced; 3]; 2]) {
    let vector = |arg: u8| -> Vec<Traced> {
        (0..n)
            .map(|i| Traced::input(arg, u32::try_from(i).expect("a short chain")))
            .collect()
    };
    let (dq, x) = (vector(1), vector(2));
    let g = [Traced::input(3, 0), Traced::input(3, 1), Traced::input(3, 2)];
    let f = if tip {
        [
            [Traced::input(4, 0), Traced::input(4, 1), Traced::input(4, 2)],
            [Traced::input(4, 3), Traced::input(4, 4), Traced::input(4, 5)],
        ]
    } else {
        [[Traced::constant(0.0); 3]; 2]
    };
    (dq, x, g, f)
}

/// Which kernel a program is recorded from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Kernel {
    /// The inverse dynamics: τ (n outputs).
    Rnea,
    /// The articulated-body forward dynamics: θ̈, then each joint's pivot D_i and the diagonal of
    /// I^A_i (7 outputs a joint, from the last joint to the first).
    Aba,
}

/// A recording, and for ABA the joint of each recorded pivot.
struct Recording {
    program: Program,
    pivots: Vec<usize>,
}

/// The pivots of a recorded ABA, in the order the kernel takes them.
struct RecordedPivots(Vec<(usize, Traced, [Traced; 6])>);

impl Pivots<Traced> for RecordedPivots {
    fn take(&mut self, joint: usize, d: Traced, diagonal: &[Traced; 6]) {
        self.0.push((joint, d, *diagonal));
    }
}

/// `kernel` recorded on `chain`, with a tip wrench or without one; `None` if the recording holds
/// something it cannot compile.
fn trace(chain: &DynamicsChain, kernel: Kernel, tip: bool) -> Option<Recording> {
    trace_as(chain, kernel, tip, false)
}

/// [`trace`], or with `literal` every operation of the generic kernel as it does them.
fn trace_as(chain: &DynamicsChain, kernel: Kernel, tip: bool, literal: bool) -> Option<Recording> {
    let n = chain.joints.len();
    let ((outputs, pivots), tape) = record(literal, || {
        let zero = Traced::constant(0.0);
        let (dq, x, g, f) = inputs(n, tip);
        let mut out = vec![zero; n];
        let mut motions = vec![[zero; 3]; n];
        let mut pivots = RecordedPivots(Vec::new());
        match kernel {
            Kernel::Rnea => chain.rnea(
                &vec![zero; n],
                &dq,
                &x,
                g,
                &f,
                &mut motions,
                &mut vec![[zero; 6]; n],
                &mut out,
            ),
            Kernel::Aba => chain.aba_with(
                &vec![zero; n],
                &dq,
                &x,
                g,
                &f,
                &mut motions,
                &mut vec![AbaJoint::zero(); n],
                &mut out,
                &mut pivots,
            ),
        }
        (out, pivots.0)
    });
    if tape.unsupported {
        return None;
    }
    let mut outputs: Vec<u32> = outputs.iter().map(|x| x.0).collect();
    let mut joints = Vec::with_capacity(pivots.len());
    for (joint, d, diagonal) in pivots {
        joints.push(joint);
        outputs.push(d.0);
        outputs.extend(diagonal.map(|x| x.0));
    }
    Some(Recording {
        program: Program::of(&tape, &outputs),
        pivots: joints,
    })
}

/// One compiled kernel and its operations' count.
#[derive(Debug)]
pub(crate) struct Compiled {
    code: Code,
    /// The program's arithmetic operations (a fused multiply-add is one).
    pub(crate) arithmetic: usize,
    /// ABA's: the joint of each pivot among the outputs.
    pivots: Vec<usize>,
}

/// Compiled only where the folding leaves at most this share of the generic kernel's operations:
/// a program that folds little gains little over LLVM's generic kernel (which schedules its
/// loops better than a straight line in recorded order). Measured (native harness, this
/// machine, code of [`x86`]): the UR5 (0.45 of the operations left) and the Panda (0.57) ran
/// 1.4-2x faster compiled; random chains with general rotations and dense inertias (0.79-0.89)
/// 0.9x the generic time at 6 joints, even at 12, and 1.1-2x slower from 24 on. Since the
/// aligned frames slide along their axes to zero entries of the shifts ([`super::aligned`]),
/// the UR5 keeps 0.42 and 0.45 (RNEA, ABA, example-robot-data's URDF), the Panda 0.47 and
/// 0.48, and the random chains 0.70-0.73 (their RNEA at 6 joints, 0.70, is now compiled).
const WORTH: f64 = 0.7;

/// Compiled only up to this many operations: the code is straight-line, about 6 bytes an
/// operation, and a call from Python must find it in the instruction cache (32 KB here). From
/// Python (least of 5 repeats in 4 alternated processes, ns):
///
/// | robot, kernel | operations | compiled | generic |
/// |---|---|---|---|
/// | UR5 RNEA | 672 | 239-259 | 301-318 |
/// | Panda RNEA | 897 | 262-277 | 315-326 |
/// | UR5 ABA | 1602 | 406-415 | 483-505 |
/// | Panda ABA | 2344 | 540-593 | 540-574 |
///
/// Natively all four ran faster compiled. (Cranelift's code, about 9 bytes an operation, made
/// even the Panda's RNEA 13 % slower than the generic kernel from Python.) The counts are from
/// before the negations were moved into the fused operations ([`trace`]); since: 598, 811,
/// 1478 and 2184. Since the frames slide and quarter turns are exact (example-robot-data's
/// URDFs): 550, 677, 1264 and 1655, so the Panda's ABA is compiled too, and from Python its
/// `forward_dynamics` took 578-626 ns compiled against 724-774 generic (three alternated
/// processes, a slow stretch of this machine: the UR5's 500-514 against 627-706). Since ABA
/// forms I^a before its move: ABA 1091 and 1509 (1965 for the Panda without FMA).
const MAX_OPERATIONS: usize = 2000;

impl Compiled {
    /// `kernel` compiled for `chain`, if it folds enough to be worth it ([`WORTH`]) and is short
    /// enough ([`MAX_OPERATIONS`]).
    fn of(chain: &DynamicsChain, kernel: Kernel, tip: bool) -> Option<Self> {
        let recording = trace(chain, kernel, tip)?;
        let arithmetic = recording.program.arithmetic();
        // Too long, before the literal recording (a long chain's takes milliseconds).
        if arithmetic > MAX_OPERATIONS {
            return None;
        }
        let generic = trace_as(chain, kernel, tip, true)?.program.arithmetic();
        #[allow(clippy::cast_precision_loss)] // counts far below 2⁵²
        if arithmetic as f64 > WORTH * generic as f64 {
            return None;
        }
        Self::build(&recording)
    }

    fn build(recording: &Recording) -> Option<Self> {
        Some(Compiled {
            code: Code::compile(&recording.program)?,
            arithmetic: recording.program.arithmetic(),
            pivots: recording.pivots.clone(),
        })
    }

    /// [`Compiled::build`] with code that uses only `registers` vector registers.
    #[cfg(all(test, target_arch = "x86_64", unix))]
    fn build_with(recording: &Recording, registers: u8) -> Option<Self> {
        Some(Compiled {
            code: Code::compile_with(&recording.program, registers)?,
            arithmetic: recording.program.arithmetic(),
            pivots: recording.pivots.clone(),
        })
    }

    /// The outputs for one state, the motions filled from θ first (`motions`: n entries).
    #[allow(clippy::too_many_arguments)]
    fn run(
        &self,
        chain: &DynamicsChain,
        q: &[f64],
        dq: &[f64],
        x: &[f64],
        gravity: [f64; 3],
        f_tip: &[[f64; 3]; 2],
        motions: &mut [[f64; 3]],
        out: &mut [f64],
    ) {
        <f64 as super::Real>::fill_motions(&chain.motions, q, motions);
        self.code
            .call([motions.as_flattened(), dq, x, &gravity, f_tip.as_flattened()], out);
    }

    /// ABA's outputs `out` (θ̈, then the pivots) into θ̈, and the pivots' check as
    /// [`DynamicsChain::aba`] makes it (with the same operations, so the same result).
    fn aba_result(&self, out: &[f64], ddq: &mut [f64]) -> (f64, usize) {
        let n = ddq.len();
        ddq.copy_from_slice(&out[..n]);
        let mut worst = Worst::new();
        for (&joint, p) in self.pivots.iter().zip(out[n..].chunks_exact(7)) {
            worst.take(joint, p[0], &[p[1], p[2], p[3], p[4], p[5], p[6]]);
        }
        worst.result()
    }
}

/// The outputs of a chain's compiled ABA: θ̈ (n) and 7 a joint for the pivots.
pub(crate) fn aba_outputs(n: usize) -> usize {
    8 * n
}

type Slot = Arc<OnceLock<Option<Compiled>>>;

/// A chain's compiled RNEA and ABA, each without a tip wrench and with one, shared by the
/// chain's clones; each made once the chain's single calls reach [`compile_after`].
#[derive(Debug, Clone, Default)]
pub(crate) struct Slots {
    /// By [`Kernel`], then without and with a tip wrench.
    kernels: [[Slot; 2]; 2],
    /// The chain's single RNEA and ABA calls so far, until all are compiled.
    calls: Arc<AtomicU32>,
}

impl PartialEq for Slots {
    /// Compiled code is a cache of the chain's own kernel: it never tells two chains apart.
    fn eq(&self, _: &Self) -> bool {
        true
    }
}

/// Whether compiling is on: not with `SCREWKIT_NO_JIT` set (to anything but `0`).
fn enabled() -> bool {
    static ON: OnceLock<bool> = OnceLock::new();
    *ON.get_or_init(|| std::env::var_os("SCREWKIT_NO_JIT").is_none_or(|v| v == "0"))
}

/// How many single calls a chain runs on the generic kernels before its RNEA and ABA are
/// compiled: `SCREWKIT_JIT_AFTER`, else 1000. Recording and compiling take 2-5 ms (the UR5 and
/// the Panda, from Python) and save 50-100 ns a call, so a robot called a few times should not
/// pay for it; at 1000 calls the compile costs at most about what the calls did.
fn compile_after() -> u32 {
    static AFTER: OnceLock<u32> = OnceLock::new();
    *AFTER.get_or_init(|| {
        std::env::var("SCREWKIT_JIT_AFTER")
            .ok()
            .and_then(|v| v.parse().ok())
            .unwrap_or(1000)
    })
}

impl Slots {
    /// `kernel` compiled for `chain` (with a tip wrench or not), compiling it now if it is not
    /// yet; `None` where it cannot be.
    pub(crate) fn get(&self, chain: &DynamicsChain, kernel: Kernel, tip: bool) -> Option<&Compiled> {
        if !enabled() {
            return None;
        }
        self.kernels[kernel as usize][usize::from(tip)]
            .get_or_init(|| Compiled::of(chain, kernel, tip))
            .as_ref()
    }

    /// [`Slots::get`] for a single call: `None` (the generic kernel) until the chain's calls
    /// reach [`compile_after`].
    fn for_call(&self, chain: &DynamicsChain, kernel: Kernel, tip: bool) -> Option<&Compiled> {
        if let Some(compiled) = self.kernels[kernel as usize][usize::from(tip)].get() {
            return compiled.as_ref();
        }
        if !enabled() || self.calls.fetch_add(1, Ordering::Relaxed) < compile_after() {
            return None;
        }
        self.get(chain, kernel, tip)
    }
}

impl DynamicsChain {
    /// [`DynamicsChain::rnea`] for one state, compiled where it can be; `scratch` holds n entries.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn rnea_one(
        &self,
        q: &[f64],
        dq: &[f64],
        ddq: &[f64],
        gravity: [f64; 3],
        f_tip: &[[f64; 3]; 2],
        motions: &mut [[f64; 3]],
        scratch: &mut [[f64; 6]],
        tau: &mut [f64],
    ) {
        // A zero tip wrench of either sign: the sign of a zero reaches no result that is not zero.
        let tip = *f_tip != [[0.0; 3]; 2];
        if let Some(c) = self.compiled.for_call(self, Kernel::Rnea, tip) {
            c.run(self, q, dq, ddq, gravity, f_tip, motions, tau);
        } else {
            self.rnea(q, dq, ddq, gravity, f_tip, motions, scratch, tau);
        }
    }

    /// [`DynamicsChain::aba`] for one state, compiled where it can be; `scratch` holds n entries
    /// and `out` [`aba_outputs`].
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn aba_one(
        &self,
        q: &[f64],
        dq: &[f64],
        tau: &[f64],
        gravity: [f64; 3],
        f_tip: &[[f64; 3]; 2],
        motions: &mut [[f64; 3]],
        scratch: &mut [AbaJoint<f64>],
        out: &mut [f64],
        ddq: &mut [f64],
    ) -> (f64, usize) {
        let tip = *f_tip != [[0.0; 3]; 2];
        if let Some(c) = self.compiled.for_call(self, Kernel::Aba, tip) {
            c.run(self, q, dq, tau, gravity, f_tip, motions, out);
            c.aba_result(out, ddq)
        } else {
            self.aba(q, dq, tau, gravity, f_tip, motions, scratch, ddq)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::{trace, Compiled, Kernel};
    use crate::kernels::dynamics::{AbaJoint, DynamicsChain};
    use crate::model::samples::{mixed_robot, random_chain, sliding_first_robot};
    use crate::model::{load, Robot};
    use crate::rigid::Wrench;
    use nalgebra::Vector3;

    /// Robots with revolute, prismatic, helical and unnormalised joints, long and short chains.
    fn robots() -> Vec<Robot> {
        let mut robots = vec![
            mixed_robot(),
            sliding_first_robot(),
            random_chain(1),
            random_chain(3),
            random_chain(13),
            random_chain(20),
        ];
        robots.extend(["ur5", "panda", "three_link", "planar_3r"].map(|name| load(name).unwrap()));
        robots
    }

    fn chain(robot: &Robot) -> &DynamicsChain {
        robot.dynamics.as_ref().and_then(|d| d.kernel.as_ref()).unwrap()
    }

    /// Seeded values in [−1.5, 1.5], with exact zeros and ones among them, and from trial 7 on a
    /// joint far out (beyond the short sines' range).
    fn values(n: usize, trial: usize, salt: usize) -> Vec<f64> {
        (0..n)
            .map(|i| match (i * 5 + trial * 11 + salt * 3) % 13 {
                0 => 0.0,
                1 => 1.0,
                2 if trial > 6 => 2.5e3,
                k => k as f64 * 0.23 - 1.5,
            })
            .collect()
    }

    /// Equal bit for bit, or both zero (the one difference the folding allows, see `trace`).
    fn same(a: &[f64], b: &[f64]) -> bool {
        a.len() == b.len()
            && a.iter()
                .zip(b)
                .all(|(x, y)| x.to_bits() == y.to_bits() || (*x == 0.0 && *y == 0.0))
    }

    /// The compiled RNEA and ABA, with and without a tip wrench, against the generic kernels
    /// they are recorded from: bit for bit on every robot (ABA's pivot check too), for states
    /// with zeros and ones in them, gravity in any direction or none; with the CPU's registers,
    /// and with 16 and 4 of them (every value put out to the stack and read back many times over).
    #[test]
    fn the_compiled_kernels_equal_the_generic_ones_bit_for_bit() {
        for robot in robots() {
            let k = chain(&robot);
            let n = robot.dof();
            for kernel in [Kernel::Rnea, Kernel::Aba] {
                for (tip, registers) in [(false, None), (true, None), (false, Some(16)), (true, Some(4))] {
                    // Built whether or not it is worth it, to test every kind of joint.
                    let recording = trace(k, kernel, tip).unwrap();
                    let compiled = match registers {
                        None => Compiled::build(&recording),
                        Some(r) => Compiled::build_with(&recording, r),
                    }
                    .expect("the kernel compiles");
                    assert!(compiled.arithmetic > 0);
                    for trial in 0..12 {
                        let (q, dq, x) = (values(n, trial, 0), values(n, trial, 1), values(n, trial, 2));
                        let g = [[0.0, 0.0, -9.81], [0.3, -1.2, 9.0], [0.0, 0.0, 0.0]][trial % 3];
                        let f = if tip {
                            [[0.2, -0.4, 1.0], [3.0, 0.0, -7.5]]
                        } else {
                            [[0.0; 3]; 2]
                        };
                        let mut motions = vec![[0.0; 3]; n];
                        let (mut expected, mut got) = (vec![0.0; n], vec![0.0; n]);
                        let what = format!(
                            "{} {kernel:?} tip {tip} registers {registers:?} trial {trial}",
                            robot.name()
                        );
                        match kernel {
                            Kernel::Rnea => {
                                let mut scratch = vec![[0.0; 6]; n];
                                k.rnea(&q, &dq, &x, g, &f, &mut motions, &mut scratch, &mut expected);
                                compiled.run(k, &q, &dq, &x, g, &f, &mut motions, &mut got);
                            }
                            Kernel::Aba => {
                                let mut scratch = vec![AbaJoint::zero(); n];
                                let pivots = k.aba(&q, &dq, &x, g, &f, &mut motions, &mut scratch, &mut expected);
                                let mut out = vec![0.0; super::aba_outputs(n)];
                                compiled.run(k, &q, &dq, &x, g, &f, &mut motions, &mut out);
                                assert_eq!(compiled.aba_result(&out, &mut got), pivots, "{what}");
                            }
                        }
                        assert!(same(&got, &expected), "{what}: {got:?} {expected:?}");
                    }
                }
            }
        }
    }

    /// A joint that moves no mass is found by the compiled ABA's pivot check as by the generic
    /// kernel's: the same joint, the same (zero) pivot.
    #[test]
    fn the_compiled_aba_finds_a_joint_that_moves_no_mass() {
        let link = |name: &str, mass: f64| {
            format!(
                r#"<link name="{name}"><inertial><mass value="{mass}"/><inertia ixx="{mass}" ixy="0" ixz="0" iyy="{mass}" iyz="0" izz="{mass}"/></inertial></link>"#
            )
        };
        let joint = |name: &str, parent: &str, child: &str| {
            format!(
                r#"<joint name="{name}" type="revolute"><parent link="{parent}"/><child link="{child}"/><origin xyz="0.3 0 0.1" rpy="0 1.5707963267948966 0"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>"#
            )
        };
        let xml = format!(
            r#"<robot name="massless_tip"><link name="base"/>{}{}{}{}</robot>"#,
            link("a", 2.0),
            link("b", 0.0),
            joint("j1", "base", "a"),
            joint("j2", "a", "b")
        );
        let robot = Robot::from_urdf(&xml, None, Some("b")).unwrap();
        let k = chain(&robot);
        let n = robot.dof();
        let compiled = Compiled::build(&trace(k, Kernel::Aba, false).unwrap()).unwrap();
        let (q, dq, tau) = (values(n, 1, 0), values(n, 1, 1), values(n, 1, 2));
        let g = [0.0, 0.0, -9.81];
        let f = [[0.0; 3]; 2];
        let mut motions = vec![[0.0; 3]; n];
        let (mut expected, mut got) = (vec![0.0; n], vec![0.0; n]);
        let pivots = k.aba(
            &q,
            &dq,
            &tau,
            g,
            &f,
            &mut motions,
            &mut vec![AbaJoint::zero(); n],
            &mut expected,
        );
        let mut out = vec![0.0; super::aba_outputs(n)];
        compiled.run(k, &q, &dq, &tau, g, &f, &mut motions, &mut out);
        let found = compiled.aba_result(&out, &mut got);
        assert_eq!(found, pivots);
        assert!(found.0 <= f64::EPSILON && found.1 == n - 1, "{found:?}");
    }

    /// The folding leaves out what a robot's zeros and ones make idle: on the UR5 (diagonal
    /// inertias, shifts of one or two entries) the compiled RNEA has under half the generic
    /// kernel's operations, and fewer without a tip wrench than with one.
    #[test]
    fn the_folding_leaves_out_the_models_zeros() {
        let robot = load("ur5").unwrap();
        let k = chain(&robot);
        let generic = crate::profiling::operation_counts(&robot)
            .unwrap()
            .into_iter()
            .find(|(op, _)| *op == "rnea")
            .unwrap()
            .1;
        let with_tip = trace(k, Kernel::Rnea, true).unwrap().program;
        let without = trace(k, Kernel::Rnea, false).unwrap().program;
        assert!(without.arithmetic() < with_tip.arithmetic());
        // The generic count has a fused multiply-add as two operations, the program as one: the
        // generic kernel's multiplications are at least its fused operations.
        assert!(
            (with_tip.arithmetic() as u64) < u64::midpoint(generic.additions, generic.multiplications),
            "{} {generic:?}",
            with_tip.arithmetic()
        );
        // Outputs: τ, one per joint.
        assert_eq!(with_tip.outputs.len(), robot.dof());
    }

    /// A chain's first single calls run the generic kernel; the call that reaches the count
    /// compiles it, and the calls after it run the compiled code.
    #[test]
    fn single_calls_compile_once_they_are_many() {
        let robot = load("ur5").unwrap();
        let k = chain(&robot);
        for _ in 0..super::compile_after() {
            assert!(k.compiled.for_call(k, Kernel::Rnea, false).is_none());
        }
        assert!(k.compiled.for_call(k, Kernel::Rnea, false).is_some());
        // The count is the chain's, not the variant's: the others compile on their first call.
        assert!(k.compiled.for_call(k, Kernel::Rnea, true).is_some());
        assert!(k.compiled.for_call(k, Kernel::Aba, false).is_some());
        assert!(k.compiled.for_call(k, Kernel::Rnea, false).is_some());
    }

    /// Compiled where the folding pays and the code is short: the UR5's and the Panda's RNEA and
    /// ABA, not chains of general rotations and dense inertias (which then run the generic
    /// kernels): at 7 joints their RNEA is short enough but folds too little (0.71 of the
    /// generic operations, its frames slid to zero one entry of each shift), at 24 it is also
    /// too long.
    #[test]
    fn only_chains_that_fold_enough_are_compiled() {
        for (robot, kernel, compiled) in [
            (load("ur5").unwrap(), Kernel::Rnea, true),
            (load("ur5").unwrap(), Kernel::Aba, true),
            (load("panda").unwrap(), Kernel::Rnea, true),
            // Without FMA each multiply-add is two operations: 1965 of them, still short enough.
            (load("panda").unwrap(), Kernel::Aba, true),
            (random_chain(7), Kernel::Rnea, false),
            (random_chain(24), Kernel::Rnea, false),
        ] {
            let k = chain(&robot);
            let program = trace(k, kernel, false).unwrap().program.arithmetic();
            match robot.name() {
                "chain7" => assert!(program < super::MAX_OPERATIONS, "{program}"),
                "chain24" => assert!(program > super::MAX_OPERATIONS, "{program}"),
                _ => {}
            }
            for tip in [false, true] {
                assert_eq!(
                    k.compiled.get(k, kernel, tip).is_some(),
                    compiled,
                    "{} {kernel:?}",
                    robot.name()
                );
            }
        }
    }

    /// A robot's copies share its compiled code, threads may call it at once, and robots that
    /// are dropped free theirs.
    #[test]
    fn compiled_code_is_shared_and_safe_to_call_from_threads() {
        let robot = load("ur5").unwrap();
        let n = robot.dof();
        let q = values(n, 3, 0);
        let g = Vector3::new(0.0, 0.0, -9.81);
        let expected = robot.inverse_dynamics(&q, &q, &q, &g, &Wrench::default()).unwrap();
        let first =
            std::ptr::from_ref::<Compiled>(chain(&robot).compiled.get(chain(&robot), Kernel::Rnea, false).unwrap());
        let copy = robot.clone();
        assert!(std::ptr::eq(
            first,
            chain(&copy).compiled.get(chain(&copy), Kernel::Rnea, false).unwrap()
        ));
        std::thread::scope(|s| {
            for _ in 0..4 {
                s.spawn(|| {
                    let copy = robot.clone();
                    for _ in 0..200 {
                        let tau = copy.inverse_dynamics(&q, &q, &q, &g, &Wrench::default()).unwrap();
                        assert_eq!(tau, expected);
                    }
                });
            }
        });
        for _ in 0..50 {
            let r = load("ur5").unwrap();
            assert!(chain(&r).compiled.get(chain(&r), Kernel::Rnea, true).is_some());
        }
    }
}
