//! A [`Program`] as machine code for this CPU, with Cranelift: one straight-line function of
//! six pointers (five inputs, one output) with no branch, loop or call.

use super::trace::Op;
use super::{Program, ARGS};
use cranelift_codegen::ir::{types, AbiParam, InstBuilder, MemFlags, StackSlot, StackSlotData, StackSlotKind, Value};
use cranelift_codegen::settings::{self, Configurable};
use cranelift_frontend::{FunctionBuilder, FunctionBuilderContext};
use cranelift_jit::{JITBuilder, JITModule};
use cranelift_module::{Linkage, Module};

/// The compiled function: reads `inputs[a][i]`, writes `out[k]`.
type Entry = unsafe extern "C" fn(*const f64, *const f64, *const f64, *const f64, *const f64, *mut f64);

/// Compiled code, and the memory that holds it (freed with it).
pub(super) struct Code {
    /// The constants the code reads, by address.
    _table: Box<[f64]>,
    module: Option<JITModule>,
    entry: Entry,
    /// How many entries of each input the code reads, and how many outputs it writes.
    reads: [usize; ARGS],
    writes: usize,
}

impl std::fmt::Debug for Code {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Code")
            .field("reads", &self.reads)
            .field("writes", &self.writes)
            .finish_non_exhaustive()
    }
}

// SAFETY: after `finalize_definitions` the module's memory is only executed, never written, until
// `Drop` frees it; the function itself keeps no state (it reads its inputs, writes its output,
// and uses its own stack), so any thread may call it, and several at once.
#[allow(unsafe_code)]
unsafe impl Send for Code {}
#[allow(unsafe_code)]
unsafe impl Sync for Code {}

impl Drop for Code {
    fn drop(&mut self) {
        if let Some(module) = self.module.take() {
            // SAFETY: `entry` points into this memory and dies with `self`: nothing calls it after.
            #[allow(unsafe_code)]
            unsafe {
                module.free_memory();
            }
        }
    }
}

/// Operations between a value's uses past which it is read again from memory (an input from
/// its argument, a computed value from a stack slot it was stored to) rather than kept in a
/// register: Cranelift's allocator, given the whole straight-line program's long live ranges,
/// spills far more than this does.
const NEAR: usize = 32;

/// The lowering of a program into one block.
struct Lower<'a> {
    program: &'a Program,
    args: Vec<Value>,
    /// Each operation's uses, by position, in order.
    uses: Vec<Vec<u32>>,
    /// A value's register and the position of its last use there.
    held: Vec<Option<(Value, usize)>>,
    /// The stack slot a computed value is kept in for its far uses.
    slots: Vec<Option<StackSlot>>,
    /// The outputs each operation is stored to.
    stores: Vec<Vec<u32>>,
    reads: [usize; ARGS],
    writes: usize,
    /// The constants, and each constant operation's index among them.
    constants: Vec<f64>,
    constant: Vec<u32>,
    table: Value,
}

impl<'a> Lower<'a> {
    fn new(program: &'a Program, args: Vec<Value>, table: Value) -> Self {
        let n = program.ops.len();
        let mut uses = vec![Vec::new(); n];
        for (i, op) in program.ops.iter().enumerate() {
            let i = u32::try_from(i).expect("fewer than 2³² operations");
            for x in operands(op) {
                uses[x as usize].push(i);
            }
        }
        let mut stores = vec![Vec::new(); n];
        let mut writes = 0;
        for &(op, k) in &program.outputs {
            stores[op as usize].push(k);
            writes = writes.max(k as usize + 1);
        }
        let mut constants = Vec::new();
        let constant = program
            .ops
            .iter()
            .map(|op| match *op {
                Op::Const(bits) => {
                    constants.push(f64::from_bits(bits));
                    u32::try_from(constants.len() - 1).expect("fewer than 2³² constants")
                }
                _ => u32::MAX,
            })
            .collect();
        Lower {
            constants,
            constant,
            table,
            program,
            args,
            uses,
            held: vec![None; n],
            slots: vec![None; n],
            stores,
            reads: [0; ARGS],
            writes,
        }
    }

    /// Operand `i` for its use at position `at`: from its register if it was used near, else
    /// read again.
    fn get(&mut self, b: &mut FunctionBuilder, i: u32, at: usize) -> Option<Value> {
        let k = i as usize;
        if let Some((v, last)) = self.held[k] {
            if at - last <= NEAR {
                self.held[k] = Some((v, at));
                return Some(v);
            }
        }
        let v = match self.program.ops[k] {
            Op::Input(slot) => {
                let arg = usize::from(slot.arg);
                self.reads[arg] = self.reads[arg].max(slot.index as usize + 1);
                let offset = i32::try_from(slot.index as usize * 8).ok()?;
                // Inputs are only read, the output only written, and the two never overlap.
                b.ins().load(
                    types::F64,
                    MemFlags::trusted().with_readonly(),
                    self.args[usize::from(slot.arg)],
                    offset,
                )
            }
            // From the code's table, as a memory operand of the operation that uses it (an
            // immediate would take two instructions: through a general register).
            Op::Const(_) => {
                let offset = i32::try_from(self.constant[k] as usize * 8).ok()?;
                b.ins()
                    .load(types::F64, MemFlags::trusted().with_readonly(), self.table, offset)
            }
            _ => b.ins().stack_load(types::F64, self.slots[k]?, 0),
        };
        self.held[k] = Some((v, at));
        Some(v)
    }

    fn run(&mut self, b: &mut FunctionBuilder) -> Option<()> {
        for (at, op) in self.program.ops.iter().enumerate() {
            let v = match *op {
                Op::Input(_) | Op::Const(_) => {
                    if self.stores[at].is_empty() {
                        continue;
                    }
                    self.get(b, u32::try_from(at).ok()?, at)?
                }
                Op::Add(x, y) => {
                    let (x, y) = (self.get(b, x, at)?, self.get(b, y, at)?);
                    b.ins().fadd(x, y)
                }
                Op::Sub(x, y) => {
                    let (x, y) = (self.get(b, x, at)?, self.get(b, y, at)?);
                    b.ins().fsub(x, y)
                }
                Op::Mul(x, y) => {
                    let (x, y) = (self.get(b, x, at)?, self.get(b, y, at)?);
                    b.ins().fmul(x, y)
                }
                Op::Div(x, y) => {
                    let (x, y) = (self.get(b, x, at)?, self.get(b, y, at)?);
                    b.ins().fdiv(x, y)
                }
                Op::Neg(x) => {
                    let x = self.get(b, x, at)?;
                    b.ins().fneg(x)
                }
                Op::Fma(x, y, z) => {
                    let (x, y, z) = (self.get(b, x, at)?, self.get(b, y, at)?, self.get(b, z, at)?);
                    b.ins().fma(x, y, z)
                }
            };
            // A computed value is kept in a stack slot if some use is far from the one before
            // it (an input or a constant is read again from where it came).
            if !matches!(op, Op::Input(_) | Op::Const(_)) {
                let mut last = at;
                let far = self.uses[at].iter().any(|&u| {
                    let gap = u as usize - last;
                    last = u as usize;
                    gap > NEAR
                });
                if far {
                    let slot = b.create_sized_stack_slot(StackSlotData::new(StackSlotKind::ExplicitSlot, 8, 3));
                    b.ins().stack_store(v, slot, 0);
                    self.slots[at] = Some(slot);
                }
                self.held[at] = Some((v, at));
            }
            for &k in &self.stores[at] {
                let offset = i32::try_from(k as usize * 8).ok()?;
                b.ins().store(MemFlags::trusted(), v, self.args[ARGS], offset);
            }
        }
        Some(())
    }
}

/// The operations an operation reads.
fn operands(op: &Op) -> Vec<u32> {
    match *op {
        Op::Add(a, b) | Op::Sub(a, b) | Op::Mul(a, b) | Op::Div(a, b) => vec![a, b],
        Op::Neg(a) => vec![a],
        Op::Fma(a, b, c) => vec![a, b, c],
        Op::Input(_) | Op::Const(_) => Vec::new(),
    }
}

impl Code {
    /// `program` compiled; `None` where Cranelift does not support this CPU or fails.
    pub(super) fn compile(program: &Program) -> Option<Self> {
        let mut flags = settings::builder();
        // No mid-end: its elaboration reorders the straight-line program by demand, and the
        // Panda's RNEA then spilled half again as much as in the recorded order.
        flags.set("opt_level", "none").ok()?;
        // Cranelift's verifier checks the function we build: in the tests' (debug) builds; in a
        // release build it would add about a third to the first call's compile.
        flags
            .set("enable_verifier", if cfg!(debug_assertions) { "true" } else { "false" })
            .ok()?;
        let isa = cranelift_native::builder()
            .ok()?
            .finish(settings::Flags::new(flags))
            .ok()?;
        let pointer = isa.pointer_type();
        let mut module = JITModule::new(JITBuilder::with_isa(isa, cranelift_module::default_libcall_names()));
        let mut ctx = module.make_context();
        for _ in 0..=ARGS {
            ctx.func.signature.params.push(AbiParam::new(pointer));
        }
        let mut builder_ctx = FunctionBuilderContext::new();
        let table: Box<[f64]>;
        let (reads, writes) = {
            let mut b = FunctionBuilder::new(&mut ctx.func, &mut builder_ctx);
            let block = b.create_block();
            b.append_block_params_for_function_params(block);
            b.switch_to_block(block);
            b.seal_block(block);
            let args: Vec<Value> = b.block_params(block).to_vec();
            // The constants' table lives in `Code`, boxed: its address does not move.
            let mut table_values = Vec::new();
            for op in &program.ops {
                if let Op::Const(bits) = *op {
                    table_values.push(f64::from_bits(bits));
                }
            }
            table = table_values.into_boxed_slice();
            let address = i64::try_from(table.as_ptr() as usize).ok()?;
            let base = b.ins().iconst(pointer, address);
            let mut lower = Lower::new(program, args, base);
            lower.run(&mut b)?;
            debug_assert_eq!(lower.constants[..], table[..]);
            b.ins().return_(&[]);
            b.finalize();
            (lower.reads, lower.writes)
        };
        let id = module
            .declare_function("kernel", Linkage::Local, &ctx.func.signature)
            .ok()?;
        module.define_function(id, &mut ctx).ok()?;
        module.clear_context(&mut ctx);
        module.finalize_definitions().ok()?;
        let code = module.get_finalized_function(id);
        // SAFETY: the function was declared with this signature (six pointers, no result) in the
        // platform's default calling convention, which is `extern "C"`'s.
        #[allow(unsafe_code)]
        let entry = unsafe { std::mem::transmute::<*const u8, Entry>(code) };
        Some(Code {
            _table: table,
            module: Some(module),
            entry,
            reads,
            writes,
        })
    }

    /// Runs the code on `inputs` into `out`.
    ///
    /// # Panics
    /// If an input or the output is shorter than the code reads or writes.
    pub(super) fn call(&self, inputs: [&[f64]; ARGS], out: &mut [f64]) {
        for (input, &reads) in inputs.iter().zip(&self.reads) {
            assert!(input.len() >= reads, "an input shorter than the compiled kernel reads");
        }
        assert!(
            out.len() >= self.writes,
            "an output shorter than the compiled kernel writes"
        );
        let [a, b, c, d, e] = inputs.map(<[f64]>::as_ptr);
        // SAFETY: every pointer is valid for the entries the code touches (checked above), the
        // inputs are only read and the output, borrowed mutably, only written.
        #[allow(unsafe_code)]
        unsafe {
            (self.entry)(a, b, c, d, e, out.as_mut_ptr());
        }
    }
}
