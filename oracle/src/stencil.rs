//! The stencil test and stencil operations (GL 4.6 §17.3.3; Vulkan 1.3 §27.10).

use umbra_cases::ir::{CompareFunc, StencilFace, StencilOp};

use crate::model::Api;

/// The reference as the test uses it: GL 4.6 §17.3.3 clamps it to [0, 2^s - 1]; Vulkan 1.3
/// §27.10 (and WebGPU) use its low s bits.
pub fn effective_reference(api: Api, reference: i32, bits: u8) -> u32 {
    let max = (1u32 << bits) - 1;
    match api {
        Api::Gl => reference.clamp(0, max as i32) as u32,
        Api::Vulkan => reference as u32 & max,
    }
}

/// GL 4.6 §17.3.3: `(ref & mask) func (stored & mask)`, the reference on the left.
pub fn compare(func: CompareFunc, reference: u32, stored: u32, mask: u32) -> bool {
    compare_values(func, reference & mask, stored & mask)
}

/// A comparison function applied as `a func b`.
pub fn compare_values<T: PartialOrd>(func: CompareFunc, a: T, b: T) -> bool {
    match func {
        CompareFunc::Never => false,
        CompareFunc::Less => a < b,
        CompareFunc::Equal => a == b,
        CompareFunc::LessEqual => a <= b,
        CompareFunc::Greater => a > b,
        CompareFunc::NotEqual => a != b,
        CompareFunc::GreaterEqual => a >= b,
        CompareFunc::Always => true,
    }
}

/// GL 4.6 §17.3.3, Table 17.2: the new value of a `bits`-bit stencil index under `op`.
pub fn apply_op(op: StencilOp, stored: u32, reference: u32, bits: u8) -> u32 {
    let max = (1u32 << bits) - 1;
    match op {
        StencilOp::Keep => stored,
        StencilOp::Zero => 0,
        StencilOp::Replace => reference,
        StencilOp::Incr => (stored + 1).min(max),
        StencilOp::Decr => stored.saturating_sub(1),
        StencilOp::Invert => !stored & max,
        StencilOp::IncrWrap => (stored + 1) & max,
        StencilOp::DecrWrap => stored.wrapping_sub(1) & max,
    }
}

/// GL 4.6 §17.3.3: only the bits set in the write mask change: `(old & !m) | (new & m)`.
pub fn write(old: u32, new: u32, write_mask: u32, bits: u8) -> u32 {
    let m = write_mask & ((1u32 << bits) - 1);
    (old & !m) | (new & m)
}

/// Which op applies, by the outcome of the stencil and depth tests (GL 4.6 §17.3.3).
pub fn op_for(face: &StencilFace, stencil_pass: bool, depth_pass: bool) -> StencilOp {
    if !stencil_pass {
        face.sfail
    } else if !depth_pass {
        face.dpfail
    } else {
        face.dppass
    }
}
