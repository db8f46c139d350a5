//! Blending on softpipe, bit for bit: every format blends in binary32 with separate operations
//! (sp_quad_blend.c); fixed-point targets clamp source, constant and result to [0, 1] and read
//! the destination as `raw * (1/255f)`.

use umbra_cases::ir::{BlendEquation, BlendState, ChannelType};

use super::factor::{component, factor, Operands};
use super::gallivm::Binary32;
use crate::convert::unorm_rne;

/// One channel with separate `fmul` and `fadd`.
fn channel(state: &BlendState, c: usize, o: &Operands<Binary32>) -> f32 {
    let comp = component(state, c);
    let (s, d) = (o.s[c].0, o.d[c].0);
    let fs = factor(comp.src, c, o).0;
    let fd = factor(comp.dst, c, o).0;
    match comp.equation {
        BlendEquation::Min => s.min(d),
        BlendEquation::Max => s.max(d),
        BlendEquation::Add => s * fs + d * fd,
        BlendEquation::Subtract => s * fs - d * fd,
        BlendEquation::ReverseSubtract => d * fd - s * fs,
    }
}

/// UNORM8 targets.
pub fn unorm8(
    state: &BlendState,
    channels: usize,
    src: [f64; 4],
    dst: [f64; 4],
    k: [f32; 4],
) -> [f64; 4] {
    let mut d = [0.0, 0.0, 0.0, 1.0];
    for c in 0..channels {
        d[c] = dst[c] as f32 * (1.0 / 255.0);
    }
    let held = unorm8_held(state, src, d, k);
    let mut out = [0.0; 4];
    for (c, out) in out.iter_mut().enumerate().take(channels) {
        *out = unorm_rne(held[c] as f64, 8);
    }
    out
}

/// UNORM targets as the tile cache holds them (tile_cache.rs): the blended binary32 values,
/// clamped to [0, 1], from the held destination `dst` (read as is, even outside [0, 1]).
pub fn unorm8_held(state: &BlendState, src: [f64; 4], dst: [f32; 4], k: [f32; 4]) -> [f32; 4] {
    let o = Operands {
        s: src.map(|x| Binary32((x as f32).clamp(0.0, 1.0))),
        d: dst.map(Binary32),
        c: k.map(|x| Binary32(x.clamp(0.0, 1.0))),
    };
    std::array::from_fn(|c| channel(state, c, &o).clamp(0.0, 1.0))
}

/// Float targets: nothing clamped; binary16 results truncate.
pub fn float(
    state: &BlendState,
    ty: ChannelType,
    channels: usize,
    src: [f64; 4],
    dst: [f64; 4],
    k: [f32; 4],
) -> [f64; 4] {
    super::gallivm::float_with(ty, channels, src, dst, k, |c, o| channel(state, c, o))
}
