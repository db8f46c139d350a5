//! Blending (GL 4.6 §17.3.6) and the colour write that ends the per-fragment pipeline.
//!
//! Spec mode: spec.rs (every value the precision rule allows). Profiles: gallivm.rs (llvmpipe,
//! zink, lavapipe), softpipe.rs; SNORM targets in snorm.rs.

pub mod factor;
pub mod gallivm;
pub mod snorm;
pub mod softpipe;
pub mod spec;

use umbra_cases::ir::{BlendFactor, BlendState, ChannelType, Format};

use crate::convert::{encode_color, snorm_gallivm, snorm_softpipe};
use crate::driver_bug::DriverBug;
use crate::model::{Driver, Model};
use crate::range::{Range, Rgba};
use crate::rule::Rules;

/// The raw value stored in a `format` texel holding `dst_raw` when a fragment of colour `src`
/// (shader output, unclamped reals) is written with `state` (blending disabled: converted as is)
/// and blend constant `constant` (as given to glBlendColor, unclamped). Colour masks are applied
/// by the caller. Channels the format lacks are 0. A profile evaluates exact inputs; an input
/// interval is evaluated at its two ends and the results joined.
pub fn output(
    model: Model,
    format: Format,
    state: &BlendState,
    src: Rgba,
    dst_raw: Rgba,
    constant: [f32; 4],
) -> (Rgba, Rules) {
    if !state.enabled {
        return encode_color(model, format, src);
    }
    let Some(ty) = format.color_type() else {
        return ([Range::exact(0.0); 4], Rules::NONE);
    };
    let Some(driver) = model.driver() else {
        return spec::output(format, ty, state, src, dst_raw, constant);
    };
    let n = format.color_channels();
    let state = &rgbx_saturate_fixup(model, n, state);
    let dst_raw = dst_raw.map(|r| within_levels(ty, r));
    // A driver's SNORM blend bug predicted as fixed: the conforming float path (snorm.rs).
    let fixed_snorm =
        model.fixes(DriverBug::GallivmSnormBlend) || model.fixes(DriverBug::SoftpipeSnormBlend);
    let at = |pick: fn(Range) -> f64| {
        let (s, d) = (src.map(pick), dst_raw.map(pick));
        match (driver, ty) {
            (Driver::Softpipe, ChannelType::Unorm(_)) => softpipe::unorm8(state, n, s, d, constant),
            (Driver::Softpipe, ChannelType::Snorm(_)) if fixed_snorm => {
                snorm::conforming(state, n, (s, d), constant, snorm_softpipe)
            }
            (Driver::Softpipe, ChannelType::Snorm(_)) => snorm::softpipe(state, n, s, d, constant),
            (Driver::Softpipe, _) => softpipe::float(state, ty, n, s, d, constant),
            (_, ChannelType::Unorm(_)) => gallivm::unorm8(state, n, s, d, constant),
            (_, ChannelType::Snorm(_)) if driver == Driver::Lavapipe || fixed_snorm => {
                snorm::conforming(state, n, (s, d), constant, snorm_gallivm)
            }
            (_, ChannelType::Snorm(_)) => snorm::gallivm_gl(state, n, s, d, constant),
            (_, _) => gallivm::float(state, ty, n, s, d, constant),
        }
    };
    // Exact inputs (the usual case in a profile) give one evaluation.
    let exact = |c: &Rgba| c.iter().all(|r| r.is_one_value());
    if exact(&src) && exact(&dst_raw) {
        return (at(|r| r.lo).map(Range::exact), Rules::NONE);
    }
    let (lo, hi) = (at(|r| r.lo), at(|r| r.hi));
    (
        std::array::from_fn(|c| Range::new(lo[c], hi[c])),
        Rules::NONE,
    )
}

/// A stored value's range narrowed to the levels a fixed-point format holds: storage never
/// written holds one of them (GL 4.6 §8.5), so a driver's blend of it stays finite and a ZERO
/// factor cancels it.
fn within_levels(ty: ChannelType, r: Range) -> Range {
    match ty {
        ChannelType::Unorm(b) => r.clamp(0.0, ((1u64 << b) - 1) as f64),
        ChannelType::Snorm(b) => {
            let half = (1u64 << (b - 1)) as f64;
            r.clamp(-half, half - 1.0)
        }
        _ => r,
    }
}

/// softpipe and zink (Mesa 22.3.6) blend a three-channel destination (RGB32F) as RGBX, with
/// SRC_ALPHA_SATURATE's RGB factor taken as ZERO: min(As, 1 - Ad) with Ad = 1 is 0 only for
/// a source alpha of at least 0, so a negative one on a float target gets 0 where GL 4.6
/// §17.3.6 gives As (measured as source and as destination factor: corpus
/// src-alpha-saturate-negative-alpha; R32F, RGBA16F and RGBA32F are blended as GL says, and
/// llvmpipe gets RGB32F right).
fn rgbx_saturate_fixup(model: Model, channels: usize, state: &BlendState) -> BlendState {
    let mut state = *state;
    if channels == 3 && model.has(DriverBug::RgbxSaturateAsZero) {
        for f in [&mut state.color.src, &mut state.color.dst] {
            if *f == BlendFactor::SrcAlphaSaturate {
                *f = BlendFactor::Zero;
            }
        }
    }
    state
}
