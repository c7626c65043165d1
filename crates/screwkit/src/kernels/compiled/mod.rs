//! The inverse dynamics specialised to one robot: the RNEA kernel recorded once on the robot's
//! chain ([`trace`]), every zero and one of its model folded in, and compiled to machine code for
//! this CPU with Cranelift ([`emit`]), once the robot's single calls are many enough to repay
//! it (`SCREWKIT_JIT_AFTER`, 1000 by default).
//!
//! A generic kernel multiplies by every entry of every joint's fixed transform and inertia; a
//! real robot's are mostly 0 and ±1 (the UR5's inertias are diagonal, its shifts have one entry
//! or two), so more than half of the generic RNEA's operations are products with constants that a
//! per-robot program leaves out (the UR5's: 598 operations left, about Pinocchio's generated
//! code's 592). Pinocchio's generated code (CppADCodeGen) does the same from C compiled ahead of
//! time; here the program is the kernel's own, recorded, so it computes what the kernel computes,
//! in its order, and gives its results bit for bit (see [`trace`] for the one exception: the
//! sign of a result that is exactly zero).
//!
//! Only single calls use it: a batch's lanes already share each constant between states. ABA was
//! tried too and left out: its compiled form ran slower than the generic kernel on the Panda (the
//! articulated inertias' 21 entries a joint spill from Cranelift's registers).
//! `SCREWKIT_NO_JIT=1` in the environment switches compiling off; so does a CPU or a chain that
//! Cranelift or the recording cannot take (the generic kernel then runs, as before).

mod emit;
mod trace;

pub(crate) use trace::Traced;

use super::dynamics::DynamicsChain;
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
                Op::Fma(a, b, c) => {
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
                Op::Fma(a, b, c) => Op::Fma(r(a), r(b), r(c)),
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

/// RNEA recorded on `chain`, with a tip wrench or without one; `None` if the recording holds
/// something it cannot compile.
fn trace(chain: &DynamicsChain, tip: bool) -> Option<Program> {
    trace_as(chain, tip, false)
}

/// [`trace`], or with `literal` every operation of the generic kernel as it does them.
fn trace_as(chain: &DynamicsChain, tip: bool, literal: bool) -> Option<Program> {
    let n = chain.joints.len();
    let (tau, tape) = record(literal, || {
        let zero = Traced::constant(0.0);
        let (dq, ddq, g, f) = inputs(n, tip);
        let mut tau = vec![zero; n];
        chain.rnea(
            &vec![zero; n],
            &dq,
            &ddq,
            g,
            &f,
            &mut vec![[zero; 3]; n],
            &mut vec![[zero; 6]; n],
            &mut tau,
        );
        tau
    });
    if tape.unsupported {
        return None;
    }
    let outputs: Vec<u32> = tau.iter().map(|x| x.0).collect();
    Some(Program::of(&tape, &outputs))
}

/// One compiled kernel and its operations' count.
#[derive(Debug)]
pub(crate) struct Compiled {
    code: emit::Code,
    /// The program's arithmetic operations (a fused multiply-add is one).
    pub(crate) arithmetic: usize,
}

/// Compiled only where the folding leaves at most this share of the generic kernel's operations:
/// an operation of Cranelift's code costs more than one of LLVM's generic kernel (more spills,
/// no scheduling), so a program that folds little runs slower. Measured (native harness, this
/// machine): the UR5 (0.45 of the operations left) and the Panda (0.57) ran faster compiled, the
/// random chains of 6 to 96 joints with general rotations (0.79-0.89) 1.2-1.5x slower.
const WORTH: f64 = 0.7;

/// Compiled only up to this many operations: the code is straight-line, about 9 bytes an
/// operation, and a call from Python finds it out of the instruction cache. From Python (median
/// of 8 alternated processes) the UR5's compiled RNEA (598 operations, about 5 KB) ran 16 %
/// faster than the generic kernel, the Panda's (998, about 9 KB) 13 % slower, though natively
/// both ran faster.
const MAX_OPERATIONS: usize = 800;

impl Compiled {
    /// The compiled RNEA of `chain`, if it folds enough to be worth it ([`WORTH`]) and is short
    /// enough ([`MAX_OPERATIONS`]).
    fn of(chain: &DynamicsChain, tip: bool) -> Option<Self> {
        let program = trace(chain, tip)?;
        let generic = trace_as(chain, tip, true)?.arithmetic();
        #[allow(clippy::cast_precision_loss)] // counts far below 2⁵²
        if program.arithmetic() as f64 > WORTH * generic as f64 || program.arithmetic() > MAX_OPERATIONS {
            return None;
        }
        Self::build(&program)
    }

    fn build(program: &Program) -> Option<Self> {
        Some(Compiled {
            code: emit::Code::compile(program)?,
            arithmetic: program.arithmetic(),
        })
    }

    /// τ for one state; `motions` is scratch of n entries.
    #[allow(clippy::too_many_arguments)]
    fn run(
        &self,
        chain: &DynamicsChain,
        q: &[f64],
        dq: &[f64],
        ddq: &[f64],
        gravity: [f64; 3],
        f_tip: &[[f64; 3]; 2],
        motions: &mut [[f64; 3]],
        tau: &mut [f64],
    ) {
        <f64 as super::Real>::fill_motions(&chain.motions, q, motions);
        self.code
            .call([motions.as_flattened(), dq, ddq, &gravity, f_tip.as_flattened()], tau);
    }
}

/// A chain's compiled RNEA, without a tip wrench and with one, shared by the chain's clones;
/// each made once the chain's single calls reach [`compile_after`].
#[derive(Debug, Clone, Default)]
pub(crate) struct Slots {
    rnea: [Arc<OnceLock<Option<Compiled>>>; 2],
    /// The chain's single RNEA calls so far, until both are compiled.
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

/// How many single calls a chain runs on the generic kernel before its RNEA is compiled:
/// `SCREWKIT_JIT_AFTER`, else 1000. Recording and compiling take 2-5 ms (the UR5 and the Panda,
/// from Python) and save 50-100 ns a call, so a robot called a few times should not pay for it;
/// at 1000 calls the compile costs at most about what the calls did.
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
    /// The RNEA compiled for `chain` (with a tip wrench or not), compiling it now if it is not
    /// yet; `None` where it cannot be.
    pub(crate) fn rnea(&self, chain: &DynamicsChain, tip: bool) -> Option<&Compiled> {
        if !enabled() {
            return None;
        }
        self.rnea[usize::from(tip)]
            .get_or_init(|| Compiled::of(chain, tip))
            .as_ref()
    }

    /// [`Slots::rnea`] for a single call: `None` (the generic kernel) until the chain's calls
    /// reach [`compile_after`].
    fn rnea_for_call(&self, chain: &DynamicsChain, tip: bool) -> Option<&Compiled> {
        if let Some(compiled) = self.rnea[usize::from(tip)].get() {
            return compiled.as_ref();
        }
        if !enabled() || self.calls.fetch_add(1, Ordering::Relaxed) < compile_after() {
            return None;
        }
        self.rnea(chain, tip)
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
        if let Some(c) = self.compiled.rnea_for_call(self, tip) {
            c.run(self, q, dq, ddq, gravity, f_tip, motions, tau);
        } else {
            self.rnea(q, dq, ddq, gravity, f_tip, motions, scratch, tau);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::{trace, Compiled};
    use crate::kernels::dynamics::DynamicsChain;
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

    /// The compiled RNEA, with and without a tip wrench, against the generic kernel it is
    /// recorded from: bit for bit on every robot, for states with zeros and ones in them, gravity
    /// in any direction or none.
    #[test]
    fn the_compiled_rnea_equals_the_generic_kernel_bit_for_bit() {
        for robot in robots() {
            let k = chain(&robot);
            let n = robot.dof();
            for tip in [false, true] {
                // Built whether or not it is worth it, to test every kind of joint.
                let compiled = Compiled::build(&trace(k, tip).unwrap()).expect("the RNEA compiles");
                assert!(compiled.arithmetic > 0);
                for trial in 0..12 {
                    let (q, dq, ddq) = (values(n, trial, 0), values(n, trial, 1), values(n, trial, 2));
                    let g = [[0.0, 0.0, -9.81], [0.3, -1.2, 9.0], [0.0, 0.0, 0.0]][trial % 3];
                    let f = if tip {
                        [[0.2, -0.4, 1.0], [3.0, 0.0, -7.5]]
                    } else {
                        [[0.0; 3]; 2]
                    };
                    let mut motions = vec![[0.0; 3]; n];
                    let mut scratch = vec![[0.0; 6]; n];
                    let (mut expected, mut got) = (vec![0.0; n], vec![0.0; n]);
                    k.rnea(&q, &dq, &ddq, g, &f, &mut motions, &mut scratch, &mut expected);
                    compiled.run(k, &q, &dq, &ddq, g, &f, &mut motions, &mut got);
                    assert!(
                        same(&got, &expected),
                        "{} tip {tip} trial {trial}: {got:?} {expected:?}",
                        robot.name()
                    );
                }
            }
        }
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
        let with_tip = trace(k, true).unwrap();
        let without = trace(k, false).unwrap();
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
            assert!(k.compiled.rnea_for_call(k, false).is_none());
        }
        assert!(k.compiled.rnea_for_call(k, false).is_some());
        // The count is the chain's, not the variant's: the other one compiles on its first call.
        assert!(k.compiled.rnea_for_call(k, true).is_some());
        assert!(k.compiled.rnea_for_call(k, false).is_some());
    }

    /// Compiled where the folding pays and the code is short: the UR5, not the Panda (998
    /// operations) nor a chain of general rotations and dense inertias (which then run the
    /// generic kernel).
    #[test]
    fn only_chains_that_fold_enough_are_compiled() {
        for (robot, compiled) in [
            (load("ur5").unwrap(), true),
            (load("panda").unwrap(), false),
            (random_chain(24), false),
        ] {
            let k = chain(&robot);
            for tip in [false, true] {
                assert_eq!(k.compiled.rnea(k, tip).is_some(), compiled, "{}", robot.name());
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
        let first = std::ptr::from_ref::<Compiled>(chain(&robot).compiled.rnea(chain(&robot), false).unwrap());
        let copy = robot.clone();
        assert!(std::ptr::eq(
            first,
            chain(&copy).compiled.rnea(chain(&copy), false).unwrap()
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
            assert!(chain(&r).compiled.rnea(chain(&r), true).is_some());
        }
    }
}
