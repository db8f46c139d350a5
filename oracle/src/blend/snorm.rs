//! SNORM8 targets on the drivers. NOT verified: modelled as the float blend path on decoded operands, then
//! the driver's SNORM conversion (convert.rs). Under GL, Mesa clamps the source and the result
//! to [0, 1] (measured: ZERO/ONE over a destination of -64 stores 0; ONE/ONE_MINUS_SRC_ALPHA of
//! 0.5 over -64 stores 31 on llvmpipe, 32 on softpipe, so the destination is read signed);
//! Vulkan clamps to [-1, 1].

use umbra_cases::ir::BlendState;

use super::factor::Operands;
use super::factor::{component, factor};
use super::gallivm::Binary32;
use crate::convert::{snorm_profile, snorm_softpipe};
use crate::model::Driver;
use umbra_cases::ir::BlendEquation;

/// Operands: source clamped to `[min, 1]`, destination `max(raw / 127, -1)` in binary32, the
/// constant clamped to `constant` when set. Mesa's GL drivers clamp the constant (a driver bug:
/// GL 4.6 §17.3.6.5 clamps it only for UNORM): to [-1, 1] on llvmpipe and zink, to [0, 1] on
/// softpipe (measured, blend-constant-beyond-one-rgba8-snorm-fbo: 1.5 acts as 1 everywhere,
/// -0.5 under CONSTANT_COLOR as 0 on softpipe only); lavapipe is not measured (wgpu cannot
/// blend SNORM) and keeps it, as Vulkan 1.3 does.
fn operands(
    min: f32,
    constant: Option<(f32, f32)>,
    channels: usize,
    src: [f64; 4],
    dst: [f64; 4],
    k: [f32; 4],
) -> Operands<Binary32> {
    let mut d = [Binary32(0.0), Binary32(0.0), Binary32(0.0), Binary32(1.0)];
    for c in 0..channels {
        d[c] = Binary32((dst[c] as f32 * (1.0 / 127.0)).max(-1.0));
    }
    Operands {
        s: src.map(|x| Binary32((x as f32).clamp(min, 1.0))),
        d,
        c: k.map(|x| Binary32(constant.map_or(x, |(lo, hi)| x.clamp(lo, hi)))),
    }
}

/// One channel, separate operations, factors clamped to [-1, 1] (§17.3.6.1).
fn channel(state: &BlendState, c: usize, o: &Operands<Binary32>) -> f32 {
    let comp = component(state, c);
    let (s, d) = (o.s[c].0, o.d[c].0);
    let fs = factor(comp.src, c, o).0.clamp(-1.0, 1.0);
    let fd = factor(comp.dst, c, o).0.clamp(-1.0, 1.0);
    match comp.equation {
        BlendEquation::Min => s.min(d),
        BlendEquation::Max => s.max(d),
        BlendEquation::Add => s * fs + d * fd,
        BlendEquation::Subtract => s * fs - d * fd,
        BlendEquation::ReverseSubtract => d * fd - s * fs,
    }
}

/// llvmpipe, zink and lavapipe. Known wrong for llvmpipe (measured): it blends SNORM8 in 8-bit
/// integers on quantized operands, and `1 - x` wraps (1 - (-87/127) gives a negative factor).
pub fn gallivm(
    driver: Driver,
    state: &BlendState,
    channels: usize,
    src: [f64; 4],
    dst: [f64; 4],
    k: [f32; 4],
) -> [f64; 4] {
    let (min, constant) = if driver == Driver::Lavapipe {
        (-1.0, None)
    } else {
        (0.0, Some((-1.0, 1.0)))
    };
    let o = operands(min, constant, channels, src, dst, k);
    let mut out = [0.0; 4];
    for (c, out) in out.iter_mut().enumerate().take(channels) {
        let v = channel(state, c, &o).clamp(-1.0, 1.0);
        *out = snorm_profile(driver, v as f64, 8);
    }
    out
}

/// softpipe.
pub fn softpipe(
    state: &BlendState,
    channels: usize,
    src: [f64; 4],
    dst: [f64; 4],
    k: [f32; 4],
) -> [f64; 4] {
    let o = operands(0.0, Some((0.0, 1.0)), channels, src, dst, k);
    let mut out = [0.0; 4];
    for (c, out) in out.iter_mut().enumerate().take(channels) {
        let v = channel(state, c, &o).clamp(-1.0, 1.0);
        *out = snorm_softpipe(v as f64, 8);
    }
    out
}
