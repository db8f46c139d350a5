//! Format conversion between shader values and stored values (GL 4.6 §2.3.5, §8.24, §17.3.8).
//!
//! Spec mode: a normalized or fixed-point depth conversion may give either of the two closest
//! integers (GL 4.6 §2.3.5.2), a binary16 conversion either of the two closest binary16 values;
//! binary32 stores the shader's binary32 value. Profiles: the driver's exact rounding
//! (docs/drivers.md: depth conversion, clears, colour conversion; and the measurements named
//! below).

pub mod half;

use umbra_cases::ir::{ChannelType, Format};

use crate::driver_bug::DriverBug;
use crate::model::{Driver, Model};
use crate::range::{Range, Rgba};
use crate::rule::{Rule, Rules};

/// `2^bits - 1`, the largest UNORM value.
pub fn unorm_max(bits: u8) -> f64 {
    ((1u64 << bits) - 1) as f64
}

/// `2^(bits-1) - 1`, the largest SNORM value.
pub fn snorm_max(bits: u8) -> f64 {
    ((1u64 << (bits - 1)) - 1) as f64
}

/// `floor(x * s)` and `ceil(x * s)` of the exact real product (the f64 product is corrected by
/// its FMA residual, so an exact-looking product that is not exact still gets both neighbours).
pub fn floor_ceil_product(x: f64, s: f64) -> (f64, f64) {
    let p = x * s;
    let residual = x.mul_add(s, -p);
    let (mut lo, mut hi) = (p.floor(), p.ceil());
    if lo == p && residual < 0.0 {
        lo -= 1.0;
    }
    if hi == p && residual > 0.0 {
        hi += 1.0;
    }
    (lo, hi)
}

/// Spec: the two closest integers of `clamp(v, min, 1) * scale` for every v in `v`.
fn spec_fixed(v: Range, min: f64, scale: f64, rule: Rule) -> (Range, Rules) {
    let v = v.clamp(min, 1.0);
    let (lo, lo_up) = floor_ceil_product(v.lo, scale);
    let (hi_down, hi) = floor_ceil_product(v.hi, scale);
    let rules = if lo != lo_up || hi != hi_down {
        Rules::one(rule)
    } else {
        Rules::NONE
    };
    (Range::new(lo, hi), rules)
}

/// Round-to-nearest-even of `x` as binary32, the type every driver computes in.
fn fl32(x: f64) -> f32 {
    x as f32
}

/// `RNE(fl32(clamp(x) * scale))`: llvmpipe, zink and lavapipe (gallivm), and softpipe's
/// `float_to_ubyte`, for UNORM colour and for D24 on the gallivm drivers.
pub fn unorm_rne(x: f64, bits: u8) -> f64 {
    let c = fl32(x).clamp(0.0, 1.0);
    (c * unorm_max(bits) as f32).round_ties_even() as f64
}

/// `trunc(fl32(clamp(x) * scale))`: softpipe's depth conversion (sp_quad_depth_test.c).
pub fn unorm_trunc(x: f64, bits: u8) -> f64 {
    let c = fl32(x).clamp(0.0, 1.0);
    (c * unorm_max(bits) as f32).trunc() as f64
}

/// SNORM on the gallivm drivers (llvmpipe and zink under GL, lavapipe under Vulkan):
/// `clamp(RNE(fl32(x) * scale), -scale - 1, scale)`, x not clamped to [-1, 1] first. Measured
/// with raw read-backs (cases/corpus/measured-snorm-conversion.ron): -0.5 stores -64, -126.5/127
/// stores -126 (even), -1.004 and -2 store -128; through wgpu on lavapipe, -1.003 stores -127.
pub fn snorm_gallivm(x: f64, bits: u8) -> f64 {
    let max = snorm_max(bits) as f32;
    (fl32(x) * max).round_ties_even().clamp(-max - 1.0, max) as f64
}

/// SNORM on softpipe: the colour clamped to [-1, 1], then `util_iround`, rounding half away
/// from zero: `(int)(v + 0.5f)` or `(int)(v - 0.5f)`, `v = fl32(x * scale)` (measured, as for
/// [`snorm_gallivm`]: -126.5/127 stores -127, -2 stores -127, 1.5/127 stores 2).
pub fn snorm_softpipe(x: f64, bits: u8) -> f64 {
    let v = fl32(x).clamp(-1.0, 1.0) * snorm_max(bits) as f32;
    (v + 0.5f32.copysign(v)).trunc() as f64
}

/// A driver's SNORM conversion of a colour written with blending disabled.
pub fn snorm_profile(driver: Driver, x: f64, bits: u8) -> f64 {
    match driver {
        Driver::Llvmpipe | Driver::Zink | Driver::Lavapipe => snorm_gallivm(x, bits),
        Driver::Softpipe => snorm_softpipe(x, bits),
    }
}

/// One channel of a colour write with blending disabled.
fn encode_channel(model: Model, ty: ChannelType, v: Range) -> (Range, Rules) {
    match (model.driver(), ty) {
        (None, ChannelType::Unorm(b)) => {
            spec_fixed(v, 0.0, unorm_max(b), Rule::NormalizedConversion)
        }
        (None, ChannelType::Snorm(b)) => {
            spec_fixed(v, -1.0, snorm_max(b), Rule::NormalizedConversion)
        }
        (None, ChannelType::Float16) => {
            let (lo, _) = half::neighbours(fl32(v.lo) as f64);
            let (_, hi) = half::neighbours(fl32(v.hi) as f64);
            let lo = flush_bound(lo, true);
            let hi = flush_bound(hi, false);
            let exact = half::round_nearest_even(v.lo) == lo && lo == hi;
            let rules = if exact {
                Rules::NONE
            } else {
                Rules::one(Rule::FloatConversion)
            };
            (Range::new(lo, hi), rules)
        }
        (None, ChannelType::Float32) => spec_f32(v),
        (Some(_), ChannelType::Unorm(b)) => (v.map_monotonic(|x| unorm_rne(x, b)), Rules::NONE),
        (Some(d), ChannelType::Snorm(b)) => {
            // The gallivm conversion predicted as fixed clamps to [-1, 1] first (§17.3.8).
            let v = if model.fixes(DriverBug::GallivmSnormConversion) {
                v.clamp(-1.0, 1.0)
            } else {
                v
            };
            (v.map_monotonic(|x| snorm_profile(d, x, b)), Rules::NONE)
        }
        // Measured on llvmpipe and softpipe: binary32 to binary16 truncates (0.0176471 stores
        // 1156 * 2^-16, not 1157 * 2^-16).
        (Some(_), ChannelType::Float16) => (
            v.map_monotonic(|x| half::round_toward_zero(fl32(x) as f64)),
            Rules::NONE,
        ),
        (Some(_), ChannelType::Float32) => (v.map_monotonic(|x| fl32(x) as f64), Rules::NONE),
    }
}

/// Spec binary32: the shader's binary32 value; a denormal may be flushed to zero (GLSL 4.60
/// §4.7.1, measured on llvmpipe depth), so a denormal bound widens to zero.
fn spec_f32(v: Range) -> (Range, Rules) {
    let lo = fl32(v.lo) as f64;
    let hi = fl32(v.hi) as f64;
    let flushed = |b: f64| b != 0.0 && b.abs() < f32::MIN_POSITIVE as f64;
    let lo2 = if flushed(lo) && lo > 0.0 { 0.0 } else { lo };
    let hi2 = if flushed(hi) && hi < 0.0 { 0.0 } else { hi };
    let rules = if lo2 != lo || hi2 != hi {
        Rules::one(Rule::FloatConversion)
    } else {
        Rules::NONE
    };
    (Range::new(lo2, hi2), rules)
}

/// Binary32 depth on a driver: every Mesa driver flushes a denormal to zero (re-measured,
/// cases/corpus/measured-draw-d32f-denormal.ron: window z 1e-45 stores 0 on all five stacks,
/// softpipe included), which GLSL 4.60 §4.7.1 allows.
fn f32_depth_profile(_driver: Driver, z: f64) -> f64 {
    let f = fl32(z);
    if f.is_subnormal() {
        0.0
    } else {
        f as f64
    }
}

/// GLSL 4.60 §4.7.1: a denormalized value may be flushed to zero, so a bound in the binary16
/// denormal range widens to zero.
fn flush_bound(b: f64, lower: bool) -> f64 {
    let denormal = b != 0.0 && b.abs() < half::MIN_NORMAL;
    match (denormal, lower, b > 0.0) {
        (true, true, true) | (true, false, false) => 0.0,
        _ => b,
    }
}

/// Converts a fragment colour (reals, unclamped) to the raw stored values of `format`, as a
/// write with blending disabled does (GL 4.6 §17.3.8); channels the format lacks are 0.
/// A format without colour gives all zeros.
pub fn encode_color(model: Model, format: Format, value: Rgba) -> (Rgba, Rules) {
    let mut out = [Range::exact(0.0); 4];
    let mut rules = Rules::NONE;
    let Some(ty) = format.color_type() else {
        return (out, rules);
    };
    for c in 0..format.color_channels() {
        let (v, r) = encode_channel(model, ty, value[c]);
        out[c] = v;
        rules = rules.union(r);
    }
    (out, rules)
}

/// Converts raw stored colour values to the reals that blending and sampling see; missing
/// channels read as g = b = 0, a = 1 (GL 4.6 §15.2.1 / Table 15.1).
pub fn decode_color(format: Format, raw: Rgba) -> Rgba {
    let mut out = [
        Range::exact(0.0),
        Range::exact(0.0),
        Range::exact(0.0),
        Range::exact(1.0),
    ];
    let Some(ty) = format.color_type() else {
        return out;
    };
    for c in 0..format.color_channels() {
        out[c] = match ty {
            ChannelType::Unorm(b) => raw[c].map_monotonic(|x| x / unorm_max(b)),
            ChannelType::Snorm(b) => raw[c].map_monotonic(|x| (x / snorm_max(b)).max(-1.0)),
            ChannelType::Float16 | ChannelType::Float32 => raw[c],
        };
    }
    out
}

/// Converts window depth (already clamped to [0, 1]) to the raw stored depth of `format`.
/// A format without depth gives 0.
pub fn encode_depth(model: Model, format: Format, z: Range) -> (Range, Rules) {
    match (format.depth_type(), model.driver()) {
        (Some(ChannelType::Unorm(b)), None) => {
            spec_fixed(z, 0.0, unorm_max(b), Rule::DepthConversion)
        }
        (Some(ChannelType::Unorm(b)), Some(Driver::Softpipe)) => {
            (z.map_monotonic(|x| unorm_trunc(x, b)), Rules::NONE)
        }
        (Some(ChannelType::Unorm(b)), Some(_)) => {
            (z.map_monotonic(|x| unorm_rne(x, b)), Rules::NONE)
        }
        (Some(_), None) => spec_f32(z),
        (Some(_), Some(d)) => (z.map_monotonic(|x| f32_depth_profile(d, x)), Rules::NONE),
        (None, _) => (Range::exact(0.0), Rules::NONE),
    }
}

/// Converts a depth clear value (already clamped to [0, 1]) to the raw stored depth (GL 4.6
/// §17.4.3). The spec's rule is the same as for fragments. Every Mesa driver here packs a UNORM
/// depth clear in double precision, `round(z * (2^b - 1))`, not as its rasterizer converts
/// fragments (measured on llvmpipe, softpipe, zink and lavapipe: D24 0.0806723f clears to
/// 1353457 and D16 0.3f to 19661, where the binary32 products 1353456.5 and 19660.5
/// would round to even; softpipe's clear of 0.5 gives 0x800000 where its fragments truncate).
pub fn encode_clear_depth(model: Model, format: Format, z: Range) -> (Range, Rules) {
    match (format.depth_type(), model.driver()) {
        (Some(ChannelType::Unorm(b)), Some(_)) => (
            z.map_monotonic(|x| (x.clamp(0.0, 1.0) * unorm_max(b)).round()),
            Rules::NONE,
        ),
        _ => encode_depth(model, format, z),
    }
}

/// llvmpipe's (gallivm's) read of a D24 value as a float: `fl(raw * fl(1 / (2^24 - 1)))` in
/// binary32 (the reciprocal rounds up, so some values read one ulp high; measured: 6291456
/// samples as 0.37500006).
pub fn gallivm_d24_read(raw: f64) -> f64 {
    unorm_read_reciprocal(raw, 24)
}

/// A `bits`-bit UNORM value read as a float the way Mesa's drivers read texels: gallivm's
/// lp_build_unsigned_norm_to_float (widths up to 24) and util_format's ubyte_to_float
/// (softpipe) both compute `fl(raw * fl(1 / (2^bits - 1)))` in binary32, one ulp off
/// `raw / (2^bits - 1)` for some values (measured: RGBA8 214 and 15 filtered half-way store
/// 115 on lavapipe, where the quotients give 114.5 and round to 114).
pub fn unorm_read_reciprocal(raw: f64, bits: u8) -> f64 {
    let k = 1.0f32 / unorm_max(bits) as f32;
    ((raw as f32) * k) as f64
}

/// A raw SNORM value as every Mesa driver reads it (softpipe's util_format, gallivm's blend and
/// sampler):
/// `max(fl(raw * fl(1 / (2^(bits-1) - 1))), -1)` in binary32.
pub fn snorm_read_reciprocal(raw: f64, bits: u8) -> f64 {
    let k = 1.0f32 / snorm_max(bits) as f32;
    ((raw as f32) * k).max(-1.0) as f64
}

/// A raw UNORM depth value as a shader samples it (GL 4.6 §2.3.5.1: `c / (2^b - 1)`), held in
/// binary32. The spec fixes the conversion only to floating-point accuracy (GL 4.6 §2.3.4.1,
/// Rule::FloatPrecision); a gallivm driver computes `gallivm_d24_read` for D24 and the others
/// divide in binary32.
pub fn sample_unorm_depth(model: Model, bits: u8, raw: Range) -> (Range, Rules) {
    let max = unorm_max(bits);
    match model.driver() {
        None => {
            let v = raw.map_monotonic(|x| x / max);
            let e = crate::interpolate::FLOAT_ACCURACY * v.hi.abs();
            (v.widen(e), Rules::one(Rule::FloatPrecision))
        }
        Some(Driver::Llvmpipe | Driver::Zink | Driver::Lavapipe) if bits == 24 => {
            (raw.map_monotonic(gallivm_d24_read), Rules::NONE)
        }
        Some(_) => (
            raw.map_monotonic(|x| ((x as f32) / (max as f32)) as f64),
            Rules::NONE,
        ),
    }
}

/// Converts raw stored depth to its value in [0, 1].
pub fn decode_depth(format: Format, raw: Range) -> Range {
    match format.depth_type() {
        Some(ChannelType::Unorm(b)) => raw.map_monotonic(|x| x / unorm_max(b)),
        _ => raw,
    }
}
