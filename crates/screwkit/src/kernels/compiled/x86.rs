//! A [`Program`] as x86-64 machine code, written here: one straight-line function of six
//! pointers (five inputs, one output) with no branch, loop or call, in scalar AVX (VEX) and,
//! where the CPU has AVX-512, EVEX instructions on all 32 vector registers.
//!
//! A program is a few hundred to a few thousand operations of ten kinds, every operand an
//! earlier operation, so what a compiler backend would do for it is small: give each value a
//! register while it is used, put out the one used furthest ahead when none is free (Belady's
//! rule, the classic one for a straight line, here preferring a value that has a copy in
//! memory), and encode each operation as one instruction. A general backend with 16 registers
//! (Cranelift's for x86-64) spilled a quarter of the Panda's values; with 32 and the whole line
//! in view, few are left to spill.
//!
//! Encodings are from Intel's manual (vol. 2, §2.3 VEX and §2.7 EVEX): `vaddsd`, `vsubsd`,
//! `vmulsd`, `vdivsd`, `vf{,n}m{add,sub}{132,213,231}sd`, `vmovsd` (load and store), `vmovapd`
//! between registers, and `vxorpd` (VEX) or `vpxorq` (EVEX) with a sign mask for a negation.

use super::trace::Op;
use super::{Program, ARGS};

/// The compiled function: reads `inputs[a][i]`, writes `out[k]` (the System V convention on
/// every OS, so that the registers below are the arguments').
type Entry = unsafe extern "sysv64" fn(*const f64, *const f64, *const f64, *const f64, *const f64, *mut f64);

/// General registers: the six arguments' (System V: rdi, rsi, rdx, rcx, r8, r9), the stack's,
/// and rax for the constants' table.
const ARGUMENT: [u8; ARGS + 1] = [7, 6, 2, 1, 8, 9];
const RAX: u8 = 0;
const RSP: u8 = 4;

/// rax points this far into the table, so that one signed byte reaches more of it.
const TABLE_BIAS: i32 = 128;

/// An instruction's register-or-memory operand: a vector register, or 8 bytes at a general
/// register plus a displacement.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Rm {
    Reg(u8),
    Mem(u8, i32),
}

/// One instruction's encoding: its mandatory prefix (`pp`: 0 none, 1 0x66, 2 0xF3, 3 0xF2), its
/// opcode map (1 0F, 2 0F38), opcode, the W bit in VEX and in EVEX form, and the size EVEX
/// scales a one-byte displacement by.
#[derive(Debug, Clone, Copy)]
struct Inst {
    pp: u8,
    map: u8,
    opcode: u8,
    vex_w: bool,
    evex_w: bool,
    scale: i32,
    /// Whether the instruction has an EVEX form with these operands' meaning (AVX-512F).
    evex: bool,
}

const fn sd(opcode: u8) -> Inst {
    Inst {
        pp: 3,
        map: 1,
        opcode,
        vex_w: false,
        evex_w: true,
        scale: 8,
        evex: true,
    }
}

const fn fma(opcode: u8) -> Inst {
    Inst {
        pp: 1,
        map: 2,
        opcode,
        vex_w: true,
        evex_w: true,
        scale: 8,
        evex: true,
    }
}

const VADDSD: Inst = sd(0x58);
const VMULSD: Inst = sd(0x59);
const VSUBSD: Inst = sd(0x5C);
const VDIVSD: Inst = sd(0x5E);
const VMOVSD_LOAD: Inst = sd(0x10);
const VMOVSD_STORE: Inst = sd(0x11);
/// x1 = x1·x3 + x2.
const VFMADD132SD: Inst = fma(0x99);
/// x1 = x2·x1 + x3.
const VFMADD213SD: Inst = fma(0xA9);
/// x1 = x2·x3 + x1.
const VFMADD231SD: Inst = fma(0xB9);
const VMOVAPD: Inst = Inst {
    pp: 1,
    opcode: 0x28,
    scale: 16,
    ..sd(0)
};
/// VEX only (its EVEX form needs AVX-512DQ).
const VXORPD: Inst = Inst {
    pp: 1,
    opcode: 0x57,
    evex_w: false,
    scale: 16,
    evex: false,
    ..sd(0)
};
/// EVEX only (AVX-512F).
const VPXORQ: Inst = Inst {
    pp: 1,
    opcode: 0xEF,
    scale: 16,
    ..sd(0)
};

/// Machine code being written.
#[derive(Debug, Default)]
struct Asm {
    bytes: Vec<u8>,
    /// Whether EVEX forms may be used (AVX-512F) where VEX would also do but is longer.
    evex: bool,
}

impl Asm {
    /// `inst` with `reg` in ModRM.reg, `v` in VEX.vvvv (0 where unused) and `rm` in ModRM.rm:
    /// VEX where every register is below 16, unless EVEX is allowed and shorter (a displacement
    /// beyond a signed byte that EVEX's byte, scaled by the operand's size, reaches: one or two
    /// bytes less than VEX's four-byte displacement), else EVEX.
    fn inst(&mut self, inst: Inst, reg: u8, v: u8, rm: Rm) {
        let rm_reg = match rm {
            Rm::Reg(r) | Rm::Mem(r, _) => r,
        };
        let inv = |bit: bool| u8::from(!bit);
        let rm_high = matches!(rm, Rm::Reg(r) if r >= 16);
        let evex_shorter = self.evex
            && inst.evex
            && matches!(rm, Rm::Mem(_, d) if i8::try_from(d).is_err()
                && d % inst.scale == 0 && i8::try_from(d / inst.scale).is_ok());
        if reg < 16 && v < 16 && !rm_high && !evex_shorter {
            let (r, b) = (reg & 8 != 0, rm_reg & 8 != 0);
            let w = inst.vex_w;
            let vvvv = (!v & 15) << 3;
            if !b && inst.map == 1 && !w {
                self.bytes.extend([0xC5, inv(r) << 7 | vvvv | inst.pp]);
            } else {
                self.bytes.extend([
                    0xC4,
                    inv(r) << 7 | 1 << 6 | inv(b) << 5 | inst.map,
                    u8::from(w) << 7 | vvvv | inst.pp,
                ]);
            }
            self.bytes.push(inst.opcode);
            self.modrm(reg, rm, None);
        } else {
            let (b, x) = match rm {
                Rm::Reg(r) => (r & 8 != 0, r & 16 != 0),
                Rm::Mem(base, _) => (base & 8 != 0, false),
            };
            self.bytes.extend([
                0x62,
                inv(reg & 8 != 0) << 7 | inv(x) << 6 | inv(b) << 5 | inv(reg & 16 != 0) << 4 | inst.map,
                u8::from(inst.evex_w) << 7 | (!v & 15) << 3 | 1 << 2 | inst.pp,
                inv(v & 16 != 0) << 3,
                inst.opcode,
            ]);
            self.modrm(reg, rm, Some(inst.scale));
        }
    }

    /// ModRM, SIB and displacement; `scale` is EVEX's for a one-byte displacement (VEX: none).
    fn modrm(&mut self, reg: u8, rm: Rm, scale: Option<i32>) {
        match rm {
            Rm::Reg(r) => self.bytes.push(0xC0 | (reg & 7) << 3 | (r & 7)),
            Rm::Mem(base, disp) => {
                let short = match scale {
                    Some(n) if disp % n == 0 => i8::try_from(disp / n).ok(),
                    Some(_) => None,
                    None => i8::try_from(disp).ok(),
                };
                let mode = if disp == 0 && base & 7 != 5 {
                    0
                } else if short.is_some() {
                    1
                } else {
                    2
                };
                self.bytes.push(mode << 6 | (reg & 7) << 3 | (base & 7));
                if base & 7 == RSP {
                    self.bytes.push(0x24);
                }
                match (mode, short) {
                    (1, Some(d)) => self.bytes.push(d.to_le_bytes()[0]),
                    (2, _) => self.bytes.extend(disp.to_le_bytes()),
                    _ => {}
                }
            }
        }
    }

    /// `op rsp, imm32` (0x81 /5 sub, /0 add).
    fn rsp_imm(&mut self, sub: bool, imm: i32) {
        self.bytes.extend([0x48, 0x81, if sub { 0xEC } else { 0xC4 }]);
        self.bytes.extend(imm.to_le_bytes());
    }
}

/// Where each value is, and the registers' owners, while the program is lowered in order.
struct Lower<'a> {
    program: &'a Program,
    registers: u8,
    asm: Asm,
    /// Each operation's uses, by position, in order, and the first not yet passed.
    uses: Vec<Vec<u32>>,
    next: Vec<usize>,
    reg_of: Vec<Option<u8>>,
    owner: [Option<u32>; 32],
    /// The stack slot of a computed value put out of its register while still needed.
    slot_of: Vec<Option<u32>>,
    free_slots: Vec<u32>,
    slots: u32,
    /// Each constant operation's byte offset in the table, from rax.
    constant_at: Vec<i32>,
    mask_at: i32,
    /// The outputs each operation is stored to.
    stores: Vec<Vec<u32>>,
    reads: [usize; ARGS],
    writes: usize,
}

/// A value is loaded into a register for a use only if it is used again within this many
/// operations; otherwise the instruction reads it from memory.
const RELOAD_NEAR: u32 = 24;

impl<'a> Lower<'a> {
    fn new(program: &'a Program, registers: u8, constant_at: Vec<i32>, mask_at: i32) -> Self {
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
        Lower {
            program,
            registers,
            asm: Asm {
                bytes: Vec::new(),
                evex: registers > 16,
            },
            uses,
            next: vec![0; n],
            reg_of: vec![None; n],
            owner: [None; 32],
            slot_of: vec![None; n],
            free_slots: Vec::new(),
            slots: 0,
            constant_at,
            mask_at,
            stores,
            reads: [0; ARGS],
            writes,
        }
    }

    /// The position of value `v`'s next use not yet passed (`u32::MAX`: none).
    fn next_use(&self, v: u32) -> u32 {
        self.uses[v as usize]
            .get(self.next[v as usize])
            .copied()
            .unwrap_or(u32::MAX)
    }

    /// Where value `v` is kept outside a register.
    fn home(&mut self, v: u32) -> Option<Rm> {
        Some(match self.program.ops[v as usize] {
            Op::Input(slot) => {
                let arg = usize::from(slot.arg);
                self.reads[arg] = self.reads[arg].max(slot.index as usize + 1);
                Rm::Mem(ARGUMENT[arg], i32::try_from(slot.index).ok()?.checked_mul(8)?)
            }
            Op::Const(_) => Rm::Mem(RAX, self.constant_at[v as usize]),
            _ => Rm::Mem(RSP, i32::try_from(self.slot_of[v as usize]?).ok()?.checked_mul(8)?),
        })
    }

    /// A free register, or one put out (its value stored first if it is needed and has no
    /// copy in memory): the one whose value is used furthest ahead, not one in `locked`.
    fn take(&mut self, locked: &[u8]) -> Option<u8> {
        if let Some(r) = (0..self.registers).find(|&r| self.owner[usize::from(r)].is_none()) {
            return Some(r);
        }
        let mut best: Option<(u64, u8)> = None;
        for r in 0..self.registers {
            if locked.contains(&r) {
                continue;
            }
            let v = self.owner[usize::from(r)]?;
            // A value with a copy in memory costs no store to put out: prefer it a little.
            let clean = !self.computed(v) || self.slot_of[v as usize].is_some();
            let score = u64::from(self.next_use(v)) + if clean { 16 } else { 0 };
            if best.is_none_or(|(s, _)| score > s) {
                best = Some((score, r));
            }
        }
        let (_, r) = best?;
        let v = self.owner[usize::from(r)]?;
        if self.computed(v) && self.slot_of[v as usize].is_none() && self.next_use(v) != u32::MAX {
            let slot = self.free_slots.pop().unwrap_or_else(|| {
                self.slots += 1;
                self.slots - 1
            });
            self.slot_of[v as usize] = Some(slot);
            let home = self.home(v)?;
            self.asm.inst(VMOVSD_STORE, r, 0, home);
        }
        self.reg_of[v as usize] = None;
        self.owner[usize::from(r)] = None;
        Some(r)
    }

    fn computed(&self, v: u32) -> bool {
        !matches!(self.program.ops[v as usize], Op::Input(_) | Op::Const(_))
    }

    /// Value `v` in a register (loaded if it is not), which is then locked.
    fn ensure(&mut self, v: u32, locked: &mut Vec<u8>) -> Option<u8> {
        if let Some(r) = self.reg_of[v as usize] {
            locked.push(r);
            return Some(r);
        }
        let r = self.take(locked)?;
        let home = self.home(v)?;
        self.asm.inst(VMOVSD_LOAD, r, 0, home);
        self.own(r, v);
        locked.push(r);
        Some(r)
    }

    fn own(&mut self, r: u8, v: u32) {
        self.owner[usize::from(r)] = Some(v);
        self.reg_of[v as usize] = Some(r);
    }

    /// Value `v` as an instruction's register-or-memory operand: its register, or loaded into
    /// one if it is used again soon, else from memory.
    fn operand(&mut self, v: u32, at: u32, locked: &mut Vec<u8>) -> Option<Rm> {
        if self.reg_of[v as usize].is_some() || self.next_use(v).saturating_sub(at) <= RELOAD_NEAR {
            return self.ensure(v, locked).map(Rm::Reg);
        }
        self.home(v)
    }

    /// The two operands of a commutative product or sum, the one already in a register first
    /// (the first must be in one, the second may be read from memory).
    fn register_first(&self, a: u32, b: u32) -> (u32, u32) {
        if self.reg_of[a as usize].is_none() && self.reg_of[b as usize].is_some() {
            (b, a)
        } else {
            (a, b)
        }
    }

    /// Frees the registers (and slots) of values with no use left.
    fn release(&mut self, values: &[u32]) {
        for &v in values {
            if self.next_use(v) == u32::MAX {
                if let Some(r) = self.reg_of[v as usize].take() {
                    self.owner[usize::from(r)] = None;
                }
                if let Some(s) = self.slot_of[v as usize].take() {
                    self.free_slots.push(s);
                }
            }
        }
    }

    /// A register for the result, which may be one that an operand without further use frees.
    fn result(&mut self, dying: &[u32], locked: &[u8]) -> Option<u8> {
        for &v in dying {
            if let Some(r) = self.reg_of[v as usize] {
                self.reg_of[v as usize] = None;
                self.owner[usize::from(r)] = None;
                if let Some(s) = self.slot_of[v as usize].take() {
                    self.free_slots.push(s);
                }
                return Some(r);
            }
        }
        // Any register not read by this instruction; a locked one stays with its value.
        self.take(locked)
    }

    fn run(mut self) -> Option<(Asm, u32, [usize; ARGS], usize)> {
        for at in 0..self.program.ops.len() {
            let op = self.program.ops[at];
            let p = u32::try_from(at).ok()?;
            let args = operands(&op);
            for &x in &args {
                while self.next_use(x) <= p {
                    self.next[x as usize] += 1;
                }
            }
            let mut dying: Vec<u32> = args.iter().copied().filter(|&x| self.next_use(x) == u32::MAX).collect();
            dying.dedup();
            let mut locked: Vec<u8> = args.iter().filter_map(|&x| self.reg_of[x as usize]).collect();
            let dst = match op {
                Op::Input(_) | Op::Const(_) => {
                    if self.stores[at].is_empty() {
                        continue;
                    }
                    self.ensure(p, &mut locked)?
                }
                Op::Add(a, b) | Op::Mul(a, b) => {
                    // Commutative: the operand already in a register goes first.
                    let (a, b) = self.register_first(a, b);
                    let ra = self.ensure(a, &mut locked)?;
                    let rb = self.operand(b, p, &mut locked)?;
                    let d = self.result(&dying, &locked)?;
                    let inst = if matches!(op, Op::Add(..)) { VADDSD } else { VMULSD };
                    self.asm.inst(inst, d, ra, rb);
                    d
                }
                Op::Sub(a, b) | Op::Div(a, b) => {
                    let ra = self.ensure(a, &mut locked)?;
                    let rb = self.operand(b, p, &mut locked)?;
                    let d = self.result(&dying, &locked)?;
                    let inst = if matches!(op, Op::Sub(..)) { VSUBSD } else { VDIVSD };
                    self.asm.inst(inst, d, ra, rb);
                    d
                }
                Op::Neg(a) => {
                    let ra = self.ensure(a, &mut locked)?;
                    let d = self.result(&dying, &locked)?;
                    let inst = if d < 16 && ra < 16 { VXORPD } else { VPXORQ };
                    self.asm.inst(inst, d, ra, Rm::Mem(RAX, self.mask_at));
                    d
                }
                Op::Fma(..) | Op::Fms(..) | Op::Fnma(..) | Op::Fnms(..) => {
                    let (kind, a, b, c) = op.fused().unwrap_or_default();
                    self.fma(kind, a, b, c, p, &dying, &mut locked)?
                }
            };
            self.own(dst, p);
            for k in self.stores[at].clone() {
                let disp = i32::try_from(k).ok()?.checked_mul(8)?;
                self.asm.inst(VMOVSD_STORE, dst, 0, Rm::Mem(ARGUMENT[ARGS], disp));
            }
            self.release(&dying);
            self.release(&[p]);
        }
        Some((self.asm, self.slots, self.reads, self.writes))
    }

    /// ±a·b ± c ([`Op::fused`]'s `kind`) into a register: in the register of an operand used for
    /// the last time (the instruction overwrites one of its operands), else a fresh one.
    #[allow(clippy::too_many_arguments)]
    fn fma(&mut self, kind: u8, a: u32, b: u32, c: u32, p: u32, dying: &[u32], locked: &mut Vec<u8>) -> Option<u8> {
        // vfmadd, vfmsub, vfnmadd, vfnmsub: opcodes two apart in each form.
        let form = |base: Inst| Inst {
            opcode: base.opcode + 2 * kind,
            ..base
        };
        let (f132, f213, f231) = (form(VFMADD132SD), form(VFMADD213SD), form(VFMADD231SD));
        let dies = |v: u32| dying.contains(&v);
        let in_reg = |s: &Self, v: u32| s.reg_of[v as usize];
        // The overwritten register must hold no value needed later: its value dies here, and is
        // not also another operand of this instruction read from a different place.
        let take_over = |s: &mut Self, v: u32| {
            let r = s.reg_of[v as usize]?;
            s.reg_of[v as usize] = None;
            s.owner[usize::from(r)] = None;
            if let Some(slot) = s.slot_of[v as usize].take() {
                s.free_slots.push(slot);
            }
            Some(r)
        };
        if in_reg(self, c).is_some() && dies(c) {
            // c = a·b + c.
            let (a, b) = self.register_first(a, b);
            let ra = self.ensure(a, locked)?;
            let rb = self.operand(b, p, locked)?;
            let d = take_over(self, c)?;
            self.asm.inst(f231, d, ra, rb);
            return Some(d);
        }
        let (a, b) = if !(in_reg(self, a).is_some() && dies(a)) && in_reg(self, b).is_some() && dies(b) {
            (b, a)
        } else {
            (a, b)
        };
        if in_reg(self, a).is_some() && dies(a) {
            if in_reg(self, c).is_some() {
                // a = a·b + c, b from memory or a register.
                let rc = self.ensure(c, locked)?;
                let rb = self.operand(b, p, locked)?;
                let d = take_over(self, a)?;
                self.asm.inst(f132, d, rc, rb);
                return Some(d);
            }
            // a = b·a + c, c from memory or a register.
            let rb = self.ensure(b, locked)?;
            let rc = self.operand(c, p, locked)?;
            let d = take_over(self, a)?;
            self.asm.inst(f213, d, rb, rc);
            return Some(d);
        }
        // A fresh register takes c, then c = a·b + c there.
        let (a, b) = self.register_first(a, b);
        let ra = self.ensure(a, locked)?;
        let rb = self.operand(b, p, locked)?;
        let rc = match in_reg(self, c) {
            Some(r) => {
                locked.push(r);
                Rm::Reg(r)
            }
            None => self.home(c)?,
        };
        // Not the register of an operand that dies here: c is written to it before the product
        // reads the operands.
        let d = self.take(locked)?;
        match rc {
            Rm::Reg(r) => self.asm.inst(VMOVAPD, d, 0, Rm::Reg(r)),
            mem @ Rm::Mem(..) => self.asm.inst(VMOVSD_LOAD, d, 0, mem),
        }
        self.asm.inst(f231, d, ra, rb);
        Some(d)
    }
}

/// The operations an operation reads.
fn operands(op: &Op) -> Vec<u32> {
    match *op {
        Op::Add(a, b) | Op::Sub(a, b) | Op::Mul(a, b) | Op::Div(a, b) => vec![a, b],
        Op::Neg(a) => vec![a],
        Op::Fma(a, b, c) | Op::Fms(a, b, c) | Op::Fnma(a, b, c) | Op::Fnms(a, b, c) => vec![a, b, c],
        Op::Input(_) | Op::Const(_) => Vec::new(),
    }
}

/// Compiled code in memory of its own (code, then the constants' table), freed with it.
pub(super) struct Code {
    memory: *mut u8,
    size: usize,
    entry: Entry,
    /// How many entries of each input the code reads, and how many outputs it writes.
    reads: [usize; ARGS],
    writes: usize,
}

impl std::fmt::Debug for Code {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Code")
            .field("size", &self.size)
            .field("reads", &self.reads)
            .field("writes", &self.writes)
            .finish_non_exhaustive()
    }
}

// SAFETY: once made, the memory is only executed and read, never written, until `Drop` unmaps
// it; the function keeps no state (it reads its inputs, writes its output, and uses its own
// stack), so any thread may call it, and several at once.
#[allow(unsafe_code)]
unsafe impl Send for Code {}
#[allow(unsafe_code)]
unsafe impl Sync for Code {}

impl Drop for Code {
    fn drop(&mut self) {
        // SAFETY: `memory` is the mapping of `size` bytes made in `compile`, unmapped only here;
        // `entry` points into it and dies with `self`.
        #[allow(unsafe_code)]
        unsafe {
            libc::munmap(self.memory.cast(), self.size);
        }
    }
}

/// The vector registers this CPU gives the code: 32 with AVX-512F (unless `SCREWKIT_NO_AVX512`
/// is set), 16 with AVX (and FMA where the program fuses); `None` without.
fn registers(program: &Program) -> Option<u8> {
    let fuses = program.ops.iter().any(|op| op.fused().is_some());
    if !std::arch::is_x86_feature_detected!("avx") || fuses && !std::arch::is_x86_feature_detected!("fma") {
        return None;
    }
    Some(if std::arch::is_x86_feature_detected!("avx512f") {
        32
    } else {
        16
    })
}

impl Code {
    /// `program` compiled for this CPU; `None` where it lacks AVX or the system refuses
    /// executable memory.
    pub(super) fn compile(program: &Program) -> Option<Self> {
        Self::compile_with(program, registers(program)?)
    }

    /// [`Code::compile`] with `registers` vector registers (at least 4; more than 16 only where
    /// the CPU has AVX-512).
    pub(super) fn compile_with(program: &Program, registers: u8) -> Option<Self> {
        // The table: the sign mask (16 bytes), then each constant.
        let mut table: Vec<u64> = vec![1 << 63, 0];
        let constant_at = program
            .ops
            .iter()
            .map(|op| match *op {
                Op::Const(bits) => {
                    table.push(bits);
                    i32::try_from(8 * (table.len() - 1)).ok().map(|x| x - TABLE_BIAS)
                }
                _ => Some(0),
            })
            .collect::<Option<Vec<i32>>>()?;
        let (body, slots, reads, writes) = Lower::new(program, registers.min(32), constant_at, -TABLE_BIAS).run()?;
        let frame = i32::try_from(slots).ok()?.checked_mul(8)?;
        let mut asm = Asm::default();
        // mov rax, imm64: the table's address, patched in below.
        asm.bytes.extend([0x48, 0xB8]);
        let address_at = asm.bytes.len();
        asm.bytes.extend([0; 8]);
        if frame > 0 {
            asm.rsp_imm(true, frame);
        }
        asm.bytes.extend(&body.bytes);
        if frame > 0 {
            asm.rsp_imm(false, frame);
        }
        asm.bytes.push(0xC3);
        let table_offset = asm.bytes.len().next_multiple_of(16);
        let size = table_offset + 8 * table.len();
        // SAFETY: a fresh private anonymous mapping, written while only writable, then made
        // read-and-execute before the function is taken from it; `size` bytes, all inside it.
        #[allow(unsafe_code)]
        unsafe {
            let memory = libc::mmap(
                std::ptr::null_mut(),
                size,
                libc::PROT_READ | libc::PROT_WRITE,
                libc::MAP_PRIVATE | libc::MAP_ANONYMOUS,
                -1,
                0,
            );
            if memory == libc::MAP_FAILED {
                return None;
            }
            let memory = memory.cast::<u8>();
            let base = (memory as usize + table_offset).checked_add(usize::try_from(TABLE_BIAS).ok()?)?;
            asm.bytes[address_at..address_at + 8].copy_from_slice(&(base as u64).to_le_bytes());
            std::ptr::copy_nonoverlapping(asm.bytes.as_ptr(), memory, asm.bytes.len());
            for (k, bits) in table.iter().enumerate() {
                memory.add(table_offset + 8 * k).cast::<u64>().write_unaligned(*bits);
            }
            if libc::mprotect(memory.cast(), size, libc::PROT_READ | libc::PROT_EXEC) != 0 {
                libc::munmap(memory.cast(), size);
                return None;
            }
            let entry = std::mem::transmute::<*mut u8, Entry>(memory);
            Some(Code {
                memory,
                size,
                entry,
                reads,
                writes,
            })
        }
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
        // inputs are only read and the output, borrowed mutably, only written; the code uses
        // only the registers the System V convention lets a function clobber, and its own stack.
        #[allow(unsafe_code)]
        unsafe {
            (self.entry)(a, b, c, d, e, out.as_mut_ptr());
        }
    }
}

#[cfg(test)]
mod tests {
    use super::{Asm, Rm, VADDSD, VFMADD231SD, VMOVSD_LOAD, VMOVSD_STORE, VPXORQ, VXORPD};

    fn bytes(f: impl FnOnce(&mut Asm)) -> Vec<u8> {
        let mut asm = Asm::default();
        f(&mut asm);
        asm.bytes
    }

    /// Encodings checked against GNU as (`objdump -d` of the same instructions assembled).
    #[test]
    fn instructions_are_encoded_as_the_assembler_does() {
        use super::{VDIVSD, VFMADD132SD, VFMADD213SD, VMOVAPD, VSUBSD};
        let cases: [(super::Inst, u8, u8, Rm, &[u8]); 18] = [
            (VADDSD, 0, 1, Rm::Reg(2), &[0xc5, 0xf3, 0x58, 0xc2]),
            (VADDSD, 9, 10, Rm::Reg(11), &[0xc4, 0x41, 0x2b, 0x58, 0xcb]),
            (VMOVSD_LOAD, 3, 0, Rm::Mem(8, 16), &[0xc4, 0xc1, 0x7b, 0x10, 0x58, 0x10]),
            (VMOVSD_STORE, 1, 0, Rm::Mem(4, 8), &[0xc5, 0xfb, 0x11, 0x4c, 0x24, 0x08]),
            (
                VFMADD231SD,
                1,
                2,
                Rm::Mem(7, 0x200),
                &[0xc4, 0xe2, 0xe9, 0xb9, 0x8f, 0x00, 0x02, 0x00, 0x00],
            ),
            (VADDSD, 16, 17, Rm::Reg(18), &[0x62, 0xa1, 0xf7, 0x00, 0x58, 0xc2]),
            (
                VADDSD,
                20,
                3,
                Rm::Mem(0, 64),
                &[0x62, 0xe1, 0xe7, 0x08, 0x58, 0x60, 0x08],
            ),
            (VFMADD231SD, 31, 30, Rm::Reg(29), &[0x62, 0x02, 0x8d, 0x00, 0xb9, 0xfd]),
            (VXORPD, 1, 2, Rm::Mem(0, -128), &[0xc5, 0xe9, 0x57, 0x48, 0x80]),
            (
                VPXORQ,
                17,
                2,
                Rm::Mem(0, -128),
                &[0x62, 0xe1, 0xed, 0x08, 0xef, 0x48, 0xf8],
            ),
            (
                VFMADD132SD,
                17,
                2,
                Rm::Mem(9, 8),
                &[0x62, 0xc2, 0xed, 0x08, 0x99, 0x49, 0x01],
            ),
            (
                VFMADD213SD,
                5,
                25,
                Rm::Mem(4, 1024),
                &[0x62, 0xf2, 0xb5, 0x00, 0xa9, 0xac, 0x24, 0x00, 0x04, 0x00, 0x00],
            ),
            (VMOVAPD, 20, 0, Rm::Reg(3), &[0x62, 0xe1, 0xfd, 0x08, 0x28, 0xe3]),
            (VMOVAPD, 3, 0, Rm::Reg(20), &[0x62, 0xb1, 0xfd, 0x08, 0x28, 0xdc]),
            (
                VMOVSD_LOAD,
                21,
                0,
                Rm::Mem(4, 80),
                &[0x62, 0xe1, 0xff, 0x08, 0x10, 0x6c, 0x24, 0x0a],
            ),
            (
                VMOVSD_STORE,
                30,
                0,
                Rm::Mem(9, 48),
                &[0x62, 0x41, 0xff, 0x08, 0x11, 0x71, 0x06],
            ),
            (VDIVSD, 1, 12, Rm::Reg(27), &[0x62, 0x91, 0x9f, 0x08, 0x5e, 0xcb]),
            (
                VSUBSD,
                28,
                12,
                Rm::Mem(6, 12),
                &[0x62, 0x61, 0x9f, 0x08, 0x5c, 0xa6, 0x0c, 0x00, 0x00, 0x00],
            ),
        ];
        for (k, (inst, reg, v, rm, expected)) in cases.into_iter().enumerate() {
            assert_eq!(bytes(|a| a.inst(inst, reg, v, rm)), expected, "case {k}");
        }
        // The signed forms, two opcodes apart: vfnmadd231sd, vfmsub213sd, vfnmsub132sd.
        let signed = |base: super::Inst, kind: u8| super::Inst {
            opcode: base.opcode + 2 * kind,
            ..base
        };
        assert_eq!(
            bytes(|a| a.inst(signed(VFMADD231SD, 2), 1, 2, Rm::Reg(3))),
            [0xc4, 0xe2, 0xe9, 0xbd, 0xcb]
        );
        assert_eq!(
            bytes(|a| a.inst(signed(VFMADD213SD, 1), 17, 2, Rm::Mem(0, 8))),
            [0x62, 0xe2, 0xed, 0x08, 0xab, 0x48, 0x01]
        );
        assert_eq!(
            bytes(|a| a.inst(signed(VFMADD132SD, 3), 4, 5, Rm::Reg(20))),
            [0x62, 0xb2, 0xd5, 0x08, 0x9f, 0xe4]
        );
    }

    /// With AVX-512, EVEX where its byte displacement, scaled by the operand's size, makes it
    /// shorter than VEX with four bytes; VEX where it does not (0x400 is 128 times 8, beyond the
    /// byte). Checked against GNU as's `{evex}` forms.
    #[test]
    fn evex_is_chosen_where_it_is_shorter() {
        let evex = |f: &dyn Fn(&mut Asm)| {
            let mut asm = Asm {
                bytes: Vec::new(),
                evex: true,
            };
            f(&mut asm);
            asm.bytes
        };
        assert_eq!(
            evex(&|a| a.inst(VFMADD231SD, 1, 2, Rm::Mem(7, 0x200))),
            [0x62, 0xf2, 0xed, 0x08, 0xb9, 0x4f, 0x40]
        );
        assert_eq!(
            evex(&|a| a.inst(VMOVSD_STORE, 3, 0, Rm::Mem(4, 0x3f8))),
            [0x62, 0xf1, 0xff, 0x08, 0x11, 0x5c, 0x24, 0x7f]
        );
        assert_eq!(
            evex(&|a| a.inst(VMOVSD_STORE, 3, 0, Rm::Mem(4, 0x400))),
            [0xc5, 0xfb, 0x11, 0x9c, 0x24, 0x00, 0x04, 0x00, 0x00]
        );
        assert_eq!(evex(&|a| a.inst(VADDSD, 0, 1, Rm::Reg(2))), [0xc5, 0xf3, 0x58, 0xc2]);
    }
}
