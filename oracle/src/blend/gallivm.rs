//! Blending on the gallivm drivers (llvmpipe, zink over lavapipe, lavapipe under wgpu), bit for
//! bit (docs/drivers.md, "Blending").

use umbra_cases::ir::{BlendEquation, BlendState, ChannelType};

use super::factor::{complementary, component, factor, FactorArith, Operands};
use crate::convert::{half, unorm_rne};

/// An 8-bit UNORM value in the integer blend path.
#[derive(Clone, Copy)]
struct Unorm8(i32);

impl FactorArith for Unorm8 {
    fn zero() -> Unorm8 {
        Unorm8(0)
    }
    fn one() -> Unorm8 {
        Unorm8(255)
    }
    fn one_minus(self) -> Unorm8 {
        Unorm8(255 - self.0)
    }
    fn min(self, o: Unorm8) -> Unorm8 {
        Unorm8(self.0.min(o.0))
    }
}

/// `round(a * b / 255)` as llvmpipe computes it: `(t + (t >> 8) + 0x80) >> 8`, `t = a * b`.
pub fn mul8(a: i32, b: i32) -> i32 {
    let t = a * b;
    (t + (t >> 8) + 0x80) >> 8
}

/// The UNORM8 integer path. Source and constant are first quantized to 8 bits,
/// `RNE(fl32(x * 255))`; one-channel targets with complementary factors and ADD take the lerp
/// `d + ((x' * (s - d) * 128 + 0x4000) >> 15)`, `x' = A + (A >> 7)`.
pub fn unorm8(
    state: &BlendState,
    channels: usize,
    src: [f64; 4],
    dst: [f64; 4],
    k: [f32; 4],
) -> [f64; 4] {
    let mut d = [Unorm8(0), Unorm8(0), Unorm8(0), Unorm8(255)];
    for c in 0..channels {
        d[c] = Unorm8(dst[c] as i32);
    }
    let o = Operands {
        s: src.map(|x| Unorm8(unorm_rne(x, 8) as i32)),
        d,
        c: k.map(|x| Unorm8(unorm_rne(x as f64, 8) as i32)),
    };
    let mut out = [0.0; 4];
    for (c, out) in out.iter_mut().enumerate().take(channels) {
        let comp = component(state, c);
        let (s, d) = (o.s[c].0, o.d[c].0);
        let fs = factor(comp.src, c, &o).0;
        let fd = factor(comp.dst, c, &o).0;
        let v = match comp.equation {
            BlendEquation::Min => s.min(d),
            BlendEquation::Max => s.max(d),
            BlendEquation::Add if channels == 1 && complementary(comp) => {
                let x = fs + (fs >> 7);
                d + ((x * (s - d) * 128 + 0x4000) >> 15)
            }
            BlendEquation::Add => (mul8(s, fs) + mul8(d, fd)).min(255),
            BlendEquation::Subtract => (mul8(s, fs) - mul8(d, fd)).max(0),
            BlendEquation::ReverseSubtract => (mul8(d, fd) - mul8(s, fs)).max(0),
        };
        *out = v as f64;
    }
    out
}

/// A binary32 value in the float blend path.
#[derive(Clone, Copy)]
pub struct Binary32(pub f32);

impl FactorArith for Binary32 {
    fn zero() -> Binary32 {
        Binary32(0.0)
    }
    fn one() -> Binary32 {
        Binary32(1.0)
    }
    fn one_minus(self) -> Binary32 {
        Binary32(1.0 - self.0)
    }
    fn min(self, o: Binary32) -> Binary32 {
        Binary32(self.0.min(o.0))
    }
}

/// One channel of the float path on already formed operands: separate `fmul`/`fadd`, except
/// equal factors, `(s ± d) * F`, and one-channel targets with complementary factors and ADD,
/// `fma(Fs, s - d, d)`.
pub fn float_channel(state: &BlendState, channels: usize, c: usize, o: &Operands<Binary32>) -> f32 {
    let comp = component(state, c);
    let (s, d) = (o.s[c].0, o.d[c].0);
    let fs = factor(comp.src, c, o).0;
    let fd = factor(comp.dst, c, o).0;
    match comp.equation {
        BlendEquation::Min => s.min(d),
        BlendEquation::Max => s.max(d),
        BlendEquation::Add if comp.src == comp.dst => (s + d) * fs,
        BlendEquation::Subtract if comp.src == comp.dst => (s - d) * fs,
        BlendEquation::ReverseSubtract if comp.src == comp.dst => (d - s) * fs,
        BlendEquation::Add if channels == 1 && complementary(comp) => fs.mul_add(s - d, d),
        BlendEquation::Add => s * fs + d * fd,
        BlendEquation::Subtract => s * fs - d * fd,
        BlendEquation::ReverseSubtract => d * fd - s * fs,
    }
}

/// Float targets (binary16 and binary32): nothing is clamped; binary16 results truncate
/// (the conversion measured in convert.rs).
pub fn float(
    state: &BlendState,
    ty: ChannelType,
    channels: usize,
    src: [f64; 4],
    dst: [f64; 4],
    k: [f32; 4],
) -> [f64; 4] {
    float_with(ty, channels, src, dst, k, |c, o| {
        float_channel(state, channels, c, o)
    })
}

/// The shared frame of the drivers' float blending: binary32 operands (missing destination
/// channels read 0, alpha 1), one result per stored channel from `channel`, binary16 results
/// truncated.
pub fn float_with(
    ty: ChannelType,
    channels: usize,
    src: [f64; 4],
    dst: [f64; 4],
    k: [f32; 4],
    channel: impl Fn(usize, &Operands<Binary32>) -> f32,
) -> [f64; 4] {
    let mut d = [Binary32(0.0), Binary32(0.0), Binary32(0.0), Binary32(1.0)];
    for (c, dc) in d.iter_mut().enumerate().take(channels) {
        *dc = Binary32(dst[c] as f32);
    }
    let o = Operands {
        s: src.map(|x| Binary32(x as f32)),
        d,
        c: k.map(Binary32),
    };
    let mut out = [0.0; 4];
    for (c, out) in out.iter_mut().enumerate().take(channels) {
        let v = channel(c, &o) as f64;
        *out = match ty {
            ChannelType::Float16 => half::round_toward_zero(v),
            _ => v,
        };
    }
    out
}
