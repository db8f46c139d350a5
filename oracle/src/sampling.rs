//! Texture sampling (GL 4.6 §8.14-§8.15): textureLod with NEAREST or LINEAR, CLAMP_TO_EDGE, and
//! texelFetch.
//!
//! Spec mode. NEAREST takes texel `floor(u * W)` (§8.14.2, eq. 8.9 with CLAMP_TO_EDGE); when the
//! coordinate interval reaches a texel boundary either neighbour may be chosen
//! (Rule::TexelSelection). LINEAR takes `i0 = floor(u * W - 1/2)`, `alpha = frac(u * W - 1/2)`
//! (§8.14.2, eq. 8.10-8.11); the weights carry an implementation's sub-texel precision: Vulkan
//! requires `subTexelPrecisionBits >= 4` (Vulkan 1.3 Table 53, "Required Limits"), GL states no
//! bound and we use Vulkan's, so a weight may be either neighbour of alpha on the 1/16 grid, and
//! a fixed-point result may be quantized to the format's own grid (llvmpipe filters UNORM8 in 8
//! bits). Both widenings are Rule::TexelSelection.
//!
//! Profiles. llvmpipe, zink and lavapipe (gallivm) filter UNORM8 in 8 bits:
//! `s = iround(fl(u * W) * 256) - 128`, `i0 = s >> 8`, `w = s & 255`, `lerp(w, a, b) = a + ((w * (b - a) + 128) >> 8)`,
//! x then y (lp_bld_sample_aos.c; measured on blits, see blit.rs). Every other case, and softpipe
//! always, filters in binary32 with separate operations: `t = fl(fl(u * W) - 0.5)`, `i0 =
//! floor(t)`, `a = fl(t - i0)`, `lerp = fl(v0 + fl(a * fl(v1 - v0)))`, x then y.

use umbra_cases::ir::{ChannelType, Filter, Format};

use crate::convert::{decode_color, decode_depth, snorm_read_reciprocal, unorm_read_reciprocal};
use crate::model::{Driver, Model};
use crate::range::{Range, Rgba};
use crate::rule::{Rule, Rules};
use crate::store::{Aspect, Plane, Texel};

/// The least sub-texel precision an implementation may have (Vulkan `subTexelPrecisionBits`).
pub const MIN_SUBTEXEL_BITS: u32 = 4;

/// `textureLod(level, coord, _)` on the colour or depth plane `level`: the value as reals
/// (colour decoded; depth as (d, 0, 0, 1)).
pub fn sample(model: Model, level: &Plane, coord: [Range; 2], filter: Filter) -> (Rgba, Rules) {
    match (model.driver(), filter) {
        (None, Filter::Nearest) => spec_nearest(level, coord),
        (None, Filter::Linear) => spec_linear(level, coord),
        (Some(d), Filter::Nearest) => {
            let x = nearest_index(coord[0].lo, level.width);
            let y = nearest_index(coord[1].lo, level.height);
            let t = clamped_texel(level, x, y);
            (decode_profile(d, level, t.hull()), t.rules)
        }
        (Some(d), Filter::Linear) => profile_linear(d, level, [coord[0].lo, coord[1].lo]),
    }
}

/// `texelFetch(level, (x, y))` with the coordinates clamped to the plane, as reals, and the
/// rules of the texel read.
pub fn fetch_rules(level: &Plane, x: i64, y: i64) -> (Rgba, Rules) {
    let t = clamped_texel(level, x, y);
    (decode(level, t.hull()), t.rules)
}

/// `texelFetch(level, (x, y))` (coordinates clamped) as the binary32 value a shader holds:
/// spec mode admits what [`as_binary32`] admits of a normalized texel (a D24 depth
/// `raw / (2^24 - 1)` to about 1 part in 10^5, GL 4.6 §2.3.5.1 and §2.3.4.1); a profile reads it
/// as its driver does ([`decode_profile`]).
pub fn fetch_in_shader(model: Model, level: &Plane, x: i64, y: i64) -> (Rgba, Rules) {
    let t = clamped_texel(level, x, y);
    match model.driver() {
        Some(d) => (decode_profile(d, level, t.hull()), t.rules),
        None => {
            let (v, r) = as_binary32(level, decode(level, t.hull()), false);
            (v, r.union(t.rules))
        }
    }
}

/// Texel `(x, y)` with the coordinates clamped to the plane (CLAMP_TO_EDGE).
fn clamped_texel(plane: &Plane, x: i64, y: i64) -> &Texel {
    let x = x.clamp(0, plane.width as i64 - 1) as u32;
    let y = y.clamp(0, plane.height as i64 - 1) as u32;
    plane.texel(x, y)
}

/// Texel `(x, y)` (clamped) as raw values (`raw`) or decoded, with its rules.
pub fn read(plane: &Plane, x: i64, y: i64, raw: bool) -> (Rgba, Rules) {
    let t = clamped_texel(plane, x, y);
    let v = if raw {
        t.hull()
    } else {
        decode(plane, t.hull())
    };
    (v, t.rules)
}

/// Raw stored values of `plane` as the reals a driver's shader reads.
pub fn decode_profile(driver: Driver, plane: &Plane, raw: Rgba) -> Rgba {
    let gallivm = driver.is_gallivm();
    let read = |bits: u8| move |r: Range| r.map_monotonic(|v| unorm_read_reciprocal(v, bits));
    match (
        plane.aspect,
        plane.format.color_type(),
        plane.format.depth_type(),
    ) {
        (Aspect::Depth, _, Some(ChannelType::Unorm(24))) if gallivm => {
            let (zero, one) = (Range::exact(0.0), Range::exact(1.0));
            [read(24)(raw[0]), zero, zero, one]
        }
        // Every profile: gallivm and softpipe's util_format (ubyte_to_float) alike.
        (Aspect::Color, Some(ChannelType::Unorm(b)), _) => {
            let mut v = decode(plane, raw);
            for c in 0..plane.format.color_channels() {
                v[c] = read(b)(raw[c]);
            }
            v
        }
        // Every profile: `max(fl(raw * fl(1/127)), -1)` in binary32, softpipe's util_format
        // and gallivm's sampler alike (cases/corpus/measured-sample-snorm8.ron).
        (Aspect::Color, Some(ChannelType::Snorm(8)), _) => {
            let mut v = decode(plane, raw);
            for c in 0..plane.format.color_channels() {
                v[c] = raw[c].map_monotonic(|x| snorm_read_reciprocal(x, 8));
            }
            v
        }
        _ => decode(plane, raw),
    }
}

/// Raw stored values of `plane` as the reals a shader reads.
pub fn decode(plane: &Plane, raw: Rgba) -> Rgba {
    let zero = Range::exact(0.0);
    let one = Range::exact(1.0);
    match plane.aspect {
        Aspect::Color => decode_color(plane.format, raw),
        Aspect::Depth => [decode_depth(plane.format, raw[0]), zero, zero, one],
        Aspect::Stencil => [raw[0], zero, zero, one],
    }
}

/// Profile NEAREST texel index: `floor(fl(u * W))`, clamped.
fn nearest_index(u: f64, size: u32) -> i64 {
    ((u as f32) * size as f32).floor() as i64
}

/// Spec NEAREST: every texel whose cell the coordinate interval reaches, boundaries included.
fn spec_nearest(level: &Plane, coord: [Range; 2]) -> (Rgba, Rules) {
    let xs = nearest_span(coord[0], level.width);
    let ys = nearest_span(coord[1], level.height);
    let mut rules = Rules::NONE;
    let mut out: Option<Rgba> = None;
    for y in ys.0..=ys.1 {
        for x in xs.0..=xs.1 {
            let (v, r) = fetch_rules(level, x, y);
            rules = rules.union(r);
            out = Some(match out {
                None => v,
                Some(h) => hull4(h, v),
            });
        }
    }
    if xs.0 != xs.1 || ys.0 != ys.1 {
        rules = rules.with(Rule::TexelSelection);
    }
    let (v, r) = as_binary32(level, out.unwrap_or([Range::ANY; 4]), false);
    (v, rules.union(r))
}

/// The shader holds a sample as binary32: bounds widen to the enclosing binary32 values, and
/// a `filtered` value of a float format (or depth), or a normalized value `c / (2^b - 1)` that
/// binary32 does not hold (UNORM colour or UNORM depth, GL 4.6 §2.3.5.1), to GL's "about 1
/// part in 10^5" (GL 4.6 §2.3.4.1: the conversion is a floating-point division; gallivm
/// multiplies by a rounded reciprocal, so a D24 texel 6291456 reads 0.37500006), all
/// Rule::FloatPrecision. Read-backs of sampled depth widen the same way
/// (convert::sample_unorm_depth).
pub(crate) fn as_binary32(level: &Plane, v: Rgba, filtered: bool) -> (Rgba, Rules) {
    let unorm_depth = level.aspect == Aspect::Depth
        && matches!(level.format.depth_type(), Some(ChannelType::Unorm(_)));
    let normalized = quantum(level).is_some() || unorm_depth;
    let float = filtered && quantum(level).is_none();
    let mut rules = Rules::NONE;
    let out = v.map(|r| {
        let unrepresentable = |x: f64| x.is_finite() && x as f32 as f64 != x;
        // An exact result (a weight of 0 or 1, or equal taps) is computed exactly in binary32.
        let e = if (float && !r.is_exact())
            || (normalized && (unrepresentable(r.lo) || unrepresentable(r.hi)))
        {
            crate::interpolate::FLOAT_ACCURACY * r.lo.abs().max(r.hi.abs())
        } else {
            0.0
        };
        let w = Range::new(f32_down(r.lo - e), f32_up(r.hi + e));
        if w != r {
            rules = rules.with(Rule::FloatPrecision);
        }
        w
    });
    (out, rules)
}

/// The largest binary32 value `<= x`.
fn f32_down(x: f64) -> f64 {
    let f = x as f32;
    if f as f64 > x {
        f.next_down() as f64
    } else {
        f as f64
    }
}

/// The smallest binary32 value `>= x`.
fn f32_up(x: f64) -> f64 {
    let f = x as f32;
    if (f as f64) < x {
        f.next_up() as f64
    } else {
        f as f64
    }
}

/// Texel indices `[first, last]` (clamped) that NEAREST may select for `u` in `r`: a product
/// `u * W` exactly on an integer `k` may select `k - 1` or `k`.
fn nearest_span(r: Range, size: u32) -> (i64, i64) {
    let last = size as i64 - 1;
    let lo_p = r.lo * size as f64;
    let hi_p = r.hi * size as f64;
    let mut lo = clamp_index(lo_p.floor(), last);
    let hi = clamp_index(hi_p.floor(), last);
    if lo_p == lo_p.floor() {
        lo = (lo - 1).max(0);
    }
    (lo.min(hi), hi)
}

fn clamp_index(v: f64, last: i64) -> i64 {
    if v.is_nan() {
        return 0;
    }
    v.clamp(-1.0, last as f64 + 1.0).clamp(0.0, last as f64) as i64
}

/// One LINEAR cell on one axis: the left texel index and the weights of the right texel.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cell {
    pub i0: i64,
    pub alpha: Range,
}

/// Spec LINEAR cells for `u` in `r` on an axis of `size` texels: alpha is widened to the
/// enclosing points of the `2^-MIN_SUBTEXEL_BITS` grid.
pub fn linear_cells(r: Range, size: u32) -> Vec<Cell> {
    let t = Range::new(r.lo * size as f64 - 0.5, r.hi * size as f64 - 0.5);
    let last = size as i64 - 1;
    if t.lo.is_nan() || t.hi.is_nan() {
        // A NaN coordinate: any cell, any weight.
        return (-1..=last)
            .map(|i0| Cell {
                i0,
                alpha: Range::new(0.0, 1.0),
            })
            .collect();
    }
    // GL 4.6 §8.14.2 with CLAMP_TO_EDGE: both texels of a cell left of -1 clamp to texel 0,
    // which cell -1 reads at weight 0; right of `last`, both are texel `last`, as at cell
    // `last`. So the coordinate is clamped to [-1, last] in texels, at most `size + 1` cells.
    let edge = |v: f64| v.clamp(-1.0, last as f64);
    let t = Range::new(edge(t.lo), edge(t.hi));
    let (first_k, last_k) = (t.lo.floor(), t.hi.floor());
    let grid = (1u32 << MIN_SUBTEXEL_BITS) as f64;
    (first_k as i64..=last_k as i64)
        .map(|k| {
            let a = Range::new((t.lo - k as f64).max(0.0), (t.hi - k as f64).min(1.0));
            let a = Range::new((a.lo * grid).floor() / grid, (a.hi * grid).ceil() / grid);
            Cell { i0: k, alpha: a }
        })
        .collect()
}

/// Bilinear filter of ranged texels `t[row][col]` (row 0 at `j0`) with ranged weights, x then
/// y. Each lerp is monotone in its texels and linear in its weight, so its extremes lie at the
/// weight's bounds with the texels' own bounds. With `raw` (the texels are a fixed-point
/// format's raw integers) every stage's result is widened to the enclosing integers: an
/// implementation may round each stage to the format's precision.
pub fn bilinear(t: [[Rgba; 2]; 2], ax: Range, ay: Range, raw: bool) -> Rgba {
    let q = |r: Range| if raw { outward_to_integers(r) } else { r };
    std::array::from_fn(|c| {
        let r0 = q(lerp_range(ax, t[0][0][c], t[0][1][c]));
        let r1 = q(lerp_range(ax, t[1][0][c], t[1][1][c]));
        q(lerp_range(ay, r0, r1))
    })
}

/// `(1 - a) * v0 + a * v1` over every `a` in `alpha` and value in `v0`, `v1`.
fn lerp_range(alpha: Range, v0: Range, v1: Range) -> Range {
    let at = |a: f64, x0: f64, x1: f64| weighted(1.0 - a, x0) + weighted(a, x1);
    let lo = at(alpha.lo, v0.lo, v1.lo).min(at(alpha.hi, v0.lo, v1.lo));
    let hi = at(alpha.lo, v0.hi, v1.hi).max(at(alpha.hi, v0.hi, v1.hi));
    Range { lo, hi }
}

/// `w * v` with a zero weight ignoring an unbounded texel.
fn weighted(w: f64, v: f64) -> f64 {
    if w == 0.0 {
        0.0
    } else {
        w * v
    }
}

/// Spec LINEAR: the hull over every cell pair of the bilinear filter, quantized outward to the
/// format's grid for fixed-point formats.
fn spec_linear(level: &Plane, coord: [Range; 2]) -> (Rgba, Rules) {
    // Fixed-point formats filter their raw integers (decoding is linear), so the grid is 1.
    let raw = quantum(level).is_some();
    let xs = linear_cells(coord[0], level.width);
    let ys = linear_cells(coord[1], level.height);
    let mut rules = Rules::NONE;
    let mut out: Option<Rgba> = None;
    for cy in &ys {
        for cx in &xs {
            let mut t = [[[Range::exact(0.0); 4]; 2]; 2];
            for (r, row) in t.iter_mut().enumerate() {
                for (c, v) in row.iter_mut().enumerate() {
                    let (val, rl) = read(level, cx.i0 + c as i64, cy.i0 + r as i64, raw);
                    rules = rules.union(rl);
                    *v = val;
                }
            }
            let v = bilinear(t, cx.alpha, cy.alpha, raw);
            out = Some(out.map_or(v, |h| hull4(h, v)));
        }
    }
    let v = out.unwrap_or([Range::ANY; 4]);
    let v = if raw { decode(level, v) } else { v };
    let (v, r) = as_binary32(level, v, true);
    rules = rules.union(r);
    let widened = xs.len() > 1
        || ys.len() > 1
        || xs.iter().chain(&ys).any(|c| !c.alpha.is_exact())
        || quantum(level).is_some();
    if widened && !v.iter().all(|r| r.is_exact()) {
        rules = rules.with(Rule::TexelSelection);
    }
    (v, rules)
}

/// The grid of a fixed-point colour plane's decoded values, as its largest raw value.
pub fn quantum(plane: &Plane) -> Option<f64> {
    if plane.aspect != Aspect::Color {
        return None;
    }
    fixed_grid(plane.format)
}

/// The largest raw value of a fixed-point colour format (its grid is `1 / max`).
fn fixed_grid(format: Format) -> Option<f64> {
    match format.color_type()? {
        ChannelType::Unorm(b) => Some(crate::convert::unorm_max(b)),
        ChannelType::Snorm(b) => Some(crate::convert::snorm_max(b)),
        ChannelType::Float16 | ChannelType::Float32 => None,
    }
}

/// `r` widened to the integers that enclose it; an unbounded end is kept.
fn outward_to_integers(r: Range) -> Range {
    if !r.lo.is_finite() || !r.hi.is_finite() {
        return r;
    }
    Range::new(r.lo.floor(), r.hi.ceil())
}

/// Per-channel hull.
pub fn hull4(a: Rgba, b: Rgba) -> Rgba {
    std::array::from_fn(|c| a[c].hull(b[c]))
}

/// True when `driver` filters this plane with the 8-bit gallivm path.
fn uses_8bit_path(driver: Driver, plane: &Plane) -> bool {
    driver != Driver::Softpipe
        && plane.aspect == Aspect::Color
        && plane.format.color_type() == Some(ChannelType::Unorm(8))
}

/// llvmpipe's 8-bit coordinate: `(i0, w)` from `s = iround(p * 256) - 128`, `p` the coordinate
/// in texels (`fl(u * W)` when sampling; the exact blit coordinate in blit.rs).
pub fn gallivm_cell(p256_rounded: i64) -> (i64, i64) {
    let s = p256_rounded - 128;
    (s >> 8, s & 255)
}

/// llvmpipe's 8-bit lerp: `a + ((w * (b - a) + 128) >> 8)` (pmulhrsw, lp_bld_arit.c).
pub fn lerp8(w: i64, a: i64, b: i64) -> i64 {
    a + ((w * (b - a) + 128) >> 8)
}

/// Raw texel values as integers (profile texels are exact).
fn raw_int(plane: &Plane, x: i64, y: i64) -> [i64; 4] {
    clamped_texel(plane, x, y).hull().map(|r| r.lo as i64)
}

/// The 8-bit bilinear filter on raw UNORM8 texels at cells `(i0, wx)`, `(j0, wy)`: raw result.
pub fn bilinear8(plane: &Plane, (i0, wx): (i64, i64), (j0, wy): (i64, i64)) -> [i64; 4] {
    let t00 = raw_int(plane, i0, j0);
    let t10 = raw_int(plane, i0 + 1, j0);
    let t01 = raw_int(plane, i0, j0 + 1);
    let t11 = raw_int(plane, i0 + 1, j0 + 1);
    std::array::from_fn(|c| {
        let r0 = lerp8(wx, t00[c], t10[c]);
        let r1 = lerp8(wx, t01[c], t11[c]);
        lerp8(wy, r0, r1)
    })
}

/// The binary32 bilinear filter at cells `(i0, ax)`, `(j0, ay)` of texels as `driver` decodes
/// them: each lerp `v0 + a (v1 - v0)`, its multiply-add `fused` (one rounding) in gallivm's
/// sampler (LLVM fuses it: measured on llvmpipe, zink and lavapipe, sampled and blitted), two
/// roundings in softpipe and in umbra's emulated blit shader.
pub fn bilinear_f32(
    driver: Driver,
    plane: &Plane,
    (i0, ax): (i64, f32),
    (j0, ay): (i64, f32),
    fused: bool,
) -> Rgba {
    let v = |x, y| {
        decode_profile(driver, plane, clamped_texel(plane, x, y).hull()).map(|r| r.lo as f32)
    };
    let (t00, t10, t01, t11) = (v(i0, j0), v(i0 + 1, j0), v(i0, j0 + 1), v(i0 + 1, j0 + 1));
    let lerp = |a: f32, v0: f32, v1: f32| {
        if fused {
            a.mul_add(v1 - v0, v0)
        } else {
            v0 + a * (v1 - v0)
        }
    };
    std::array::from_fn(|c| {
        let r0 = lerp(ax, t00[c], t10[c]);
        let r1 = lerp(ax, t01[c], t11[c]);
        Range::exact(lerp(ay, r0, r1) as f64)
    })
}

/// Binary32 LINEAR cell: `t = fl(p - 0.5)`, `i0 = floor(t)`, `a = fl(t - i0)`.
pub fn f32_cell(p: f32) -> (i64, f32) {
    let t = p - 0.5;
    let i0 = t.floor();
    (i0 as i64, t - i0)
}

fn profile_linear(driver: Driver, level: &Plane, coord: [f64; 2]) -> (Rgba, Rules) {
    let px = (coord[0] as f32) * level.width as f32;
    let py = (coord[1] as f32) * level.height as f32;
    if uses_8bit_path(driver, level) {
        let round = |p: f32| ((p as f64) * 256.0).round_ties_even() as i64;
        let (cx, cy) = (gallivm_cell(round(px)), gallivm_cell(round(py)));
        if let Some(unknown) = unknown_block(level, cx.0, cy.0) {
            return unknown;
        }
        let raw = bilinear8(level, cx, cy).map(|v| Range::exact(v as f64));
        (decode(level, raw), Rules::NONE)
    } else {
        let (cx, cy) = (f32_cell(px), f32_cell(py));
        if let Some(unknown) = unknown_block(level, cx.0, cy.0) {
            return unknown;
        }
        (
            bilinear_f32(driver, level, cx, cy, driver.is_gallivm()),
            Rules::NONE,
        )
    }
}

/// A profile filters known values only: when a texel of the 2x2 block at cell `(i0, j0)`
/// (clamped to the image) holds more than one value, storage never written (GL 4.6 §8.5) for
/// one, the filtered value is every value, with the block's rules.
pub fn unknown_block(plane: &Plane, i0: i64, j0: i64) -> Option<(Rgba, Rules)> {
    let mut rules = Rules::NONE;
    let mut known = true;
    for (i, j) in [(i0, j0), (i0 + 1, j0), (i0, j0 + 1), (i0 + 1, j0 + 1)] {
        let t = clamped_texel(plane, i, j);
        known &= t.is_exact();
        rules = rules.union(t.rules);
    }
    (!known).then_some(([Range::ANY; 4], rules))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn binary32_bounds_enclose_a_real_by_its_neighbours() {
        // 0.7 rounds down to 0.69999999 in binary32, 0.1 up to 0.10000000149.
        assert_eq!(f32_down(0.7), 0.7f32 as f64);
        assert_eq!(f32_up(0.7), 0.7f32.next_up() as f64);
        assert_eq!(f32_down(0.1), 0.1f32.next_down() as f64);
        assert_eq!(f32_up(0.1), 0.1f32 as f64);
        // A binary32 value is its own bound both ways.
        for x in [0.5, -0.75, 0.0] {
            assert_eq!((f32_down(x), f32_up(x)), (x, x));
        }
    }
}
