//! SNORM8 targets on the drivers, measured with raw read-backs (the GL backend turns off
//! CLAMP_READ_COLOR, whose initial FIXED_ONLY clamps SNORM read-backs to [0, 1]; the
//! measurements before that read clamped values; docs/drivers.md, "SNORM").
//!
//! - softpipe: the source and the blend constant clamped to [0, 1] (the source also with
//!   blending off when several colour buffers are drawn, [`softpipe_unblended`]), the
//!   destination read signed, factors not clamped (ONE_MINUS_DST_ALPHA over alpha -106/127 is
//!   1.83), the result clamped
//!   to [0, 1], then softpipe's SNORM conversion (convert.rs). §17.3.6.1 clamps SNORM factors
//!   and results to [-1, 1] and §17.3.6.5 leaves the constant unclamped: driver bugs, which
//!   the spec judges. Checked by `umbra bench --blend --blend-format rgba8-snorm --stacks
//!   gl-softpipe`.
//! - llvmpipe and zink: SNORM8 integers throughout ([`gallivm_gl`]; Mesa's lp_bld_blend.c):
//!   no source clamp, the constant saturated by its conversion (1.5 acts as 1), products
//!   rounded as `(t + (t >> 7) ± 64) >> 7`, an inverse factor read unsigned (so its range is
//!   [0, 2], unclamped), and under an inverse RGB factor every lane's factor read so, the alpha
//!   lane's included (CONSTANT_ALPHA of -0.5 acts as about 1.5); a sum below -1 stores -128.
//!   Checked by `umbra bench --blend --blend-format rgba8-snorm --stacks gl-llvmpipe`.
//! - lavapipe (Vulkan): the float path with source, destination, factors and result clamped to
//!   [-1, 1] and the constant kept, as Vulkan 1.3 specifies; not measured (wgpu cannot blend
//!   SNORM).

use umbra_cases::ir::{BlendEquation, BlendFactor, BlendState, ChannelType, Format};

use super::factor::{component, factor, FactorArith, Operands};
use super::gallivm::Binary32;
use crate::convert::{snorm_read_reciprocal, snorm_softpipe};
use crate::range::Rgba;

/// A raw SNORM8 destination as the blend reads it, `max(fl(raw * fl(1/127)), -1)` in binary32
/// (missing channels 0, alpha 1).
fn destination(channels: usize, dst: [f64; 4]) -> [f32; 4] {
    let mut d = [0.0, 0.0, 0.0, 1.0];
    for c in 0..channels {
        d[c] = snorm_read_reciprocal(dst[c], 8) as f32;
    }
    d
}

/// Operands: source clamped to `[min, 1]`, the destination `dst` as read, the constant clamped
/// to `constant` when set: softpipe clamps it to [0, 1] (a driver bug: GL 4.6 §17.3.6.5 clamps
/// it only for UNORM; measured, blend-constant-beyond-one-rgba8-snorm-fbo); lavapipe keeps it,
/// as Vulkan 1.3 does.
fn operands(
    min: f32,
    constant: Option<(f32, f32)>,
    src: [f64; 4],
    dst: [f32; 4],
    k: [f32; 4],
) -> Operands<Binary32> {
    Operands {
        s: src.map(|x| Binary32((x as f32).clamp(min, 1.0))),
        d: dst.map(Binary32),
        c: k.map(|x| Binary32(constant.map_or(x, |(lo, hi)| x.clamp(lo, hi)))),
    }
}

/// One channel, separate operations; factors clamped to [-1, 1] (§17.3.6.1) when
/// `clamp_factors`.
fn channel(state: &BlendState, c: usize, o: &Operands<Binary32>, clamp_factors: bool) -> f32 {
    let comp = component(state, c);
    let (s, d) = (o.s[c].0, o.d[c].0);
    let clamp = |f: f32| if clamp_factors { f.clamp(-1.0, 1.0) } else { f };
    let fs = clamp(factor(comp.src, c, o).0);
    let fd = clamp(factor(comp.dst, c, o).0);
    match comp.equation {
        BlendEquation::Min => s.min(d),
        BlendEquation::Max => s.max(d),
        BlendEquation::Add => s * fs + d * fd,
        BlendEquation::Subtract => s * fs - d * fd,
        BlendEquation::ReverseSubtract => d * fd - s * fs,
    }
}

/// An SNORM8 value in gallivm's integer blend path: its bits, which a multiply reads signed, or
/// unsigned on the side of an inverse factor.
#[derive(Clone, Copy)]
struct Snorm8(u8);

impl Snorm8 {
    /// The float to SNORM8 conversion of source and constant: `RNE(x * 127)`, saturated.
    fn of(x: f32) -> Snorm8 {
        Snorm8((x * 127.0).round_ties_even().clamp(-128.0, 127.0) as i8 as u8)
    }

    fn signed(self) -> i32 {
        self.0 as i8 as i32
    }

    fn unsigned(self) -> i32 {
        self.0 as i32
    }
}

impl FactorArith for Snorm8 {
    fn zero() -> Snorm8 {
        Snorm8(0)
    }
    fn one() -> Snorm8 {
        Snorm8(127)
    }
    /// `127 - x` in 8 bits, wrapping: 1 - (-0.5) is 191, which reads as 1.5 unsigned and as -65
    /// signed.
    fn one_minus(self) -> Snorm8 {
        Snorm8(127u8.wrapping_sub(self.0))
    }
    fn min(self, o: Snorm8) -> Snorm8 {
        if self.signed() <= o.signed() {
            self
        } else {
            o
        }
    }
}

/// `a * b / 127` as gallivm's wide multiply rounds it: `(t + (t >> 7) ± 64) >> 7`, `t = a * b`,
/// the half signed like `t + (t >> 7)`, arithmetic shifts.
fn mul_norm(a: i32, b: i32) -> i32 {
    let t = a * b;
    let t = t + (t >> 7);
    (t + if t < 0 { -64 } else { 64 }) >> 7
}

/// The blend factors gallivm treats as inverse (`1 - x`, range [0, 2] on SNORM).
fn is_inverse(f: BlendFactor) -> bool {
    use BlendFactor::*;
    matches!(
        f,
        OneMinusSrcColor
            | OneMinusSrcAlpha
            | OneMinusDstColor
            | OneMinusDstAlpha
            | OneMinusConstantColor
            | OneMinusConstantAlpha
    )
}

/// `equation(a, b)` on wide integers, unsaturated.
fn apply(equation: BlendEquation, a: i32, b: i32) -> i32 {
    match equation {
        BlendEquation::Add => a + b,
        BlendEquation::Subtract => a - b,
        BlendEquation::ReverseSubtract => b - a,
        BlendEquation::Min => a.min(b),
        BlendEquation::Max => a.max(b),
    }
}

/// llvmpipe and zink under GL (Mesa's lp_bld_blend.c, measured by the SNORM blend sweep): SNORM8
/// integers throughout. MIN and MAX take factors ONE. A channel's path is decided by the RGB
/// factors (the alpha ones when RGB and alpha equations differ): with an inverse factor on
/// either side, that side's source or destination is raised to -127 and its factor read
/// unsigned, every product is kept wide and the result saturated once; otherwise each product
/// is saturated to 8 bits (a factor ONE for RGB and alpha alike, SRC_ALPHA_SATURATE counting as
/// ONE on alpha, leaves its operand as is) and the equation saturates. The result is stored as
/// it is, -128 included.
pub fn gallivm_gl(
    state: &BlendState,
    channels: usize,
    src: [f64; 4],
    dst: [f64; 4],
    k: [f32; 4],
) -> [f64; 4] {
    let ones = |c: &umbra_cases::ir::BlendComponent| match c.equation {
        BlendEquation::Min | BlendEquation::Max => umbra_cases::ir::BlendComponent {
            src: BlendFactor::One,
            dst: BlendFactor::One,
            ..*c
        },
        _ => *c,
    };
    let (color, alpha) = (ones(&state.color), ones(&state.alpha));
    let mut d = [Snorm8(0), Snorm8(0), Snorm8(0), Snorm8(127)];
    for c in 0..channels {
        d[c] = Snorm8(dst[c] as i32 as i8 as u8);
    }
    let o = Operands {
        s: src.map(|x| Snorm8::of(x as f32)),
        d,
        c: k.map(Snorm8::of),
    };
    let value = |f: BlendFactor, c: usize| match f {
        // The complement of a negative destination alpha is taken of 0 (lp_bld_blend_aos.c).
        BlendFactor::SrcAlphaSaturate if c < 3 => {
            o.s[3].min(Snorm8(127u8.wrapping_sub(o.d[3].signed().max(0) as u8)))
        }
        f => factor(f, c, &o),
    };
    let mut out = [0.0; 4];
    for (c, out) in out.iter_mut().enumerate().take(channels) {
        let lane = if c == 3 { alpha } else { color };
        let path = if c == 3 && alpha.equation != color.equation {
            alpha
        } else {
            color
        };
        let (s, dv) = (o.s[c].signed(), o.d[c].signed());
        let (fs, fd) = (value(lane.src, c), value(lane.dst, c));
        let v =
            if is_inverse(path.src) || is_inverse(path.dst) {
                let term = |x: i32, f: Snorm8, inverse: bool| {
                    if inverse {
                        mul_norm(x.max(-127), f.unsigned())
                    } else {
                        mul_norm(x, f.signed())
                    }
                };
                let st = term(s, fs, is_inverse(path.src));
                let dt = term(dv, fd, is_inverse(path.dst));
                apply(path.equation, st, dt)
            } else {
                // The factor vector is the constant one, and nothing is multiplied, when RGB's
                // factor is ONE and alpha's ONE or SRC_ALPHA_SATURATE (one on alpha).
                let term =
                |x: i32, f: Snorm8, side: fn(&umbra_cases::ir::BlendComponent) -> BlendFactor| {
                    let alpha_one =
                        matches!(side(&alpha), BlendFactor::One | BlendFactor::SrcAlphaSaturate);
                    if side(&color) == BlendFactor::One && alpha_one {
                        x
                    } else {
                        mul_norm(x, f.signed()).clamp(-128, 127)
                    }
                };
                let st = term(s, fs, |c| c.src);
                let dt = term(dv, fd, |c| c.dst);
                apply(path.equation, st, dt)
            };
        *out = v.clamp(-128, 127) as f64;
    }
    out
}

/// The float blend GL 4.6 §17.3.6.1 and Vulkan 1.3 specify on SNORM, from a destination `dst`
/// as read: source, destination, factors and result clamped to [-1, 1], the constant kept
/// (§17.3.6.5). lavapipe's, and the others' with their SNORM blend bug predicted as fixed.
pub fn conforming_held(state: &BlendState, src: [f64; 4], dst: [f32; 4], k: [f32; 4]) -> [f32; 4] {
    let o = operands(-1.0, None, src, dst, k);
    std::array::from_fn(|c| channel(state, c, &o, true).clamp(-1.0, 1.0))
}

/// A driver's SNORM8 conversion of a blended value (convert.rs).
pub type Conversion = fn(f64, u8) -> f64;

/// [`conforming_held`] stored through the driver's SNORM `conversion`: lavapipe's blend
/// (gallivm's conversion), and the others' with their SNORM blend bug predicted as fixed.
pub fn conforming(
    state: &BlendState,
    channels: usize,
    (src, dst): ([f64; 4], [f64; 4]),
    k: [f32; 4],
    conversion: Conversion,
) -> [f64; 4] {
    let v = conforming_held(state, src, destination(channels, dst), k);
    let mut out = [0.0; 4];
    for (c, out) in out.iter_mut().enumerate().take(channels) {
        *out = conversion(v[c] as f64, 8);
    }
    out
}

/// softpipe's source for a write with blending off to one of several colour buffers: its blend
/// path clamps a normalized buffer's source to [0, 1] (measured: -0.5 into RGBA8_SNORM next to
/// an RGBA16F, RGBA8 or RGBA8_SNORM buffer stores 0; alone, -64;
/// cases/corpus/softpipe-snorm-blend-clamps-to-unorm.ron). Other formats are unchanged: a
/// float buffer is not clamped and UNORM is clamped by its conversion anyway.
pub fn softpipe_unblended(format: Format, src: Rgba) -> Rgba {
    if !matches!(format.color_type(), Some(ChannelType::Snorm(_))) {
        return src;
    }
    src.map(|r| r.clamp(0.0, 1.0))
}

/// softpipe's SNORM8 blend as its tile cache holds it (tile_cache.rs): the blended binary32
/// value, clamped to [0, 1], from the held destination `dst` (read as is, unclamped).
pub fn softpipe_held(state: &BlendState, src: [f64; 4], dst: [f32; 4], k: [f32; 4]) -> [f32; 4] {
    let o = operands(0.0, Some((0.0, 1.0)), src, dst, k);
    std::array::from_fn(|c| channel(state, c, &o, false).clamp(0.0, 1.0))
}

/// softpipe.
pub fn softpipe(
    state: &BlendState,
    channels: usize,
    src: [f64; 4],
    dst: [f64; 4],
    k: [f32; 4],
) -> [f64; 4] {
    let held = softpipe_held(state, src, destination(channels, dst), k);
    let mut out = [0.0; 4];
    for (c, out) in out.iter_mut().enumerate().take(channels) {
        *out = snorm_softpipe(held[c] as f64, 8);
    }
    out
}
