//! Blend family: every source factor, every destination factor, every equation and separate
//! RGB/alpha state, on RGBA8 (default framebuffer and FBO), RGBA8_SNORM, RGBA16F, RGBA32F and
//! RGB32F colour renderbuffers, with the blend colour inside [0, 1] and outside it.
//!
//! Destinations are set per row by scissored clears; each column is one blend state drawn with
//! a constant source colour per band of two rows (see [`palettes`]). Float targets get sources
//! and destinations below 0 and above 1 (GL 4.6 §17.3.6: float targets do not clamp); SNORM
//! targets negative values.

use super::kit::*;
use crate::ir::*;

const W: u32 = 16;

/// Blend colours: inside [0, 1] and outside it (GL core stores it unclamped; fixed-point
/// targets clamp the factors made of it), each in a coarse form (channels 0 and 1 inside, and
/// values clamping to them outside) and a fine one.
const INSIDE_COARSE: [f32; 4] = [0.0, 1.0, 1.0, 0.0];
const INSIDE: [f32; 4] = [0.75, 0.25, 0.5, 0.5];
const OUTSIDE_COARSE: [f32; 4] = [2.0, -1.0, 1.0, -0.5];
const OUTSIDE: [f32; 4] = [1.5, -0.25, 2.0, 0.75];

/// Values suited to a target format: a source colour and two destination colours.
#[derive(Debug, Clone, Copy)]
struct Palette {
    src: [f32; 4],
    rows: [[f32; 4]; 2],
}

/// The coarse palette has channels in {0, 1} ({-1, 0, 1} for SNORM): every product and sum of
/// them is exact in a fixed-point target, so spec mode determines the result (GL 4.6 §17.3.6
/// leaves UNORM blending one LSB of freedom otherwise). The fine palette takes quarters, and for
/// float targets values below 0 and above 1.
fn palettes(format: Format) -> [Palette; 2] {
    let p = |src, rows| Palette { src, rows };
    match format.color_type() {
        Some(ChannelType::Snorm(_)) => [
            p(
                [1.0, -1.0, 0.0, 1.0],
                [[-1.0, 1.0, 1.0, 0.0], [0.0, -1.0, 1.0, -1.0]],
            ),
            p(
                [-0.5, 0.75, -1.0, 0.5],
                [[-0.5, 1.0, 0.25, -1.0], [1.0, -0.25, -0.75, 0.5]],
            ),
        ],
        Some(ChannelType::Float16 | ChannelType::Float32) => [
            p(
                [1.0, 0.0, 2.0, -1.0],
                [[0.0, 1.0, 1.0, 0.0], [-1.0, 1.0, 0.0, 2.0]],
            ),
            p(
                [1.5, -0.5, 0.25, 0.75],
                [[-0.5, 2.0, 0.25, 1.0], [1.0, 0.0, -1.5, 0.25]],
            ),
        ],
        _ => [
            p(
                [1.0, 0.0, 1.0, 1.0],
                [[0.0, 1.0, 1.0, 0.0], [1.0, 1.0, 0.0, 1.0]],
            ),
            p(
                [0.75, 0.5, 0.25, 0.5],
                [[0.25, 0.5, 0.75, 1.0], [1.0, 0.0, 0.5, 0.25]],
            ),
        ],
    }
}

/// A band: two rows sharing a palette and a blend colour.
#[derive(Debug, Clone, Copy)]
struct Band {
    y0: f32,
    palette: Palette,
    blend_color: [f32; 4],
}

/// A scene of `bands` bands (two rows each) rendering into `target`, band b using
/// (coarse, INSIDE_COARSE), (fine, INSIDE), (coarse, OUTSIDE_COARSE), (fine, OUTSIDE) in turn;
/// each band's rows are cleared to its palette's destinations.
fn start(
    name: &str,
    target: Target,
    format: Format,
    bands: usize,
) -> (Scene, Vec<Command>, Vec<Band>) {
    let h = 2 * bands as u32;
    let mut s = scene(name, "blend", W, h);
    let mut c = target.bind(&mut s, W, h);
    let [coarse, fine] = palettes(format);
    let all = [
        (coarse, INSIDE_COARSE),
        (fine, INSIDE),
        (coarse, OUTSIDE_COARSE),
        (fine, OUTSIDE),
    ];
    let mut out = Vec::new();
    for (b, &(palette, blend_color)) in all.iter().take(bands).enumerate() {
        for (i, colour) in palette.rows.into_iter().enumerate() {
            let y = (2 * b + i) as i32;
            c.push(scissor(0, y, W as i32, y + 1));
            c.push(clear(Some(colour), None, None));
        }
        out.push(Band {
            y0: 2.0 * b as f32,
            palette,
            blend_color,
        });
    }
    c.push(Command::Scissor(None));
    (s, c, out)
}

/// Draws column `x` of every band with `state`, each band under its blend colour.
fn column_in_bands(c: &mut Vec<Command>, bands: &[Band], x: usize, state: Command) {
    c.push(state);
    for b in bands {
        c.push(Command::BlendColor(b.blend_color));
        let x = x as f32;
        let h = 2 * bands.len() as u32;
        c.push(flat(
            quad(W, h, [x, b.y0, x + 1.0, b.y0 + 2.0], 0.5, Winding::Ccw),
            b.palette.src,
        ));
    }
}

fn end(mut s: Scene, mut c: Vec<Command>, target: Target) -> Scene {
    c.push(blend_off());
    c.extend(read_color(target.color_buffer()));
    s.commands = c;
    s
}

fn target_of(format: Format, default: bool) -> Target {
    if default {
        Target::Default
    } else {
        Target::Fbo {
            color: Some(format),
            ds: None,
        }
    }
}

fn name(what: &str, format: Format, default: bool) -> String {
    let place = if default { "default" } else { "fbo" };
    format!("blend-{what}-{}-{place}", format_name(format))
}

fn state(color: BlendComponent, alpha: BlendComponent) -> Command {
    Command::Blend {
        draw_buffer: None,
        state: BlendState {
            enabled: true,
            color,
            alpha,
        },
    }
}

/// 16x8, four bands (see [`start`]). Column k < 15: source factor k (RGB and alpha),
/// destination factor ONE, ADD; column 15: blending disabled.
fn src_factors(format: Format, default: bool) -> Scene {
    let target = target_of(format, default);
    let (s, mut c, bands) = start(
        &name("src-factors-dst-one-add", format, default),
        target,
        format,
        4,
    );
    for k in 0..16 {
        let comp = |src| BlendComponent {
            equation: BlendEquation::Add,
            src,
            dst: BlendFactor::One,
        };
        let st = match BlendFactor::ALL.get(k) {
            Some(&f) => state(comp(f), comp(f)),
            None => blend_off(),
        };
        column_in_bands(&mut c, &bands, k, st);
    }
    end(s, c, target)
}

/// 16x8, four bands. Column k < 14: source factor SRC_ALPHA, destination factor k (every factor
/// but SRC_ALPHA_SATURATE, which GL 3.3 allows for the source only), ADD; column 14: the
/// CONSTANT_ALPHA / ONE_MINUS_CONSTANT_ALPHA lerp; column 15: ONE_MINUS_DST_ALPHA / DST_ALPHA.
fn dst_factors(format: Format, default: bool) -> Scene {
    use BlendFactor::*;
    let target = target_of(format, default);
    let (s, mut c, bands) = start(
        &name("dst-factors-src-alpha-add", format, default),
        target,
        format,
        4,
    );
    let mut pairs: Vec<(BlendFactor, BlendFactor)> = BlendFactor::ALL[..14]
        .iter()
        .map(|&d| (SrcAlpha, d))
        .collect();
    pairs.push((ConstantAlpha, OneMinusConstantAlpha));
    pairs.push((OneMinusDstAlpha, DstAlpha));
    for (k, &(src, dst)) in pairs.iter().enumerate() {
        let comp = BlendComponent {
            equation: BlendEquation::Add,
            src,
            dst,
        };
        column_in_bands(&mut c, &bands, k, state(comp, comp));
    }
    end(s, c, target)
}

/// 16x4, two bands (coarse and fine, blend colours inside [0, 1]). Column 3e + j: equation e
/// with factor pair j of (ONE, ONE), (SRC_ALPHA, ONE_MINUS_SRC_ALPHA), (DST_COLOR,
/// CONSTANT_COLOR) (MIN and MAX ignore the factors); column 15: MIN with (ZERO, ZERO), which
/// must still be min(s, d).
fn equations(format: Format, default: bool) -> Scene {
    use BlendFactor::*;
    let target = target_of(format, default);
    let (s, mut c, bands) = start(&name("equations", format, default), target, format, 2);
    let factors = [
        (One, One),
        (SrcAlpha, OneMinusSrcAlpha),
        (DstColor, ConstantColor),
    ];
    let mut cols: Vec<(BlendEquation, BlendFactor, BlendFactor)> = Vec::new();
    for e in BlendEquation::ALL {
        for (src, dst) in factors {
            cols.push((e, src, dst));
        }
    }
    cols.push((BlendEquation::Min, Zero, Zero));
    for (k, (equation, src, dst)) in cols.into_iter().enumerate() {
        let comp = BlendComponent { equation, src, dst };
        column_in_bands(&mut c, &bands, k, state(comp, comp));
    }
    end(s, c, target)
}

/// 16x8, four bands. Column k: RGB and alpha with different equations and factors, drawn from
/// the lists by fixed strides (RGB: equation k mod 5, source factor k mod 15, destination
/// (7k + 3) mod 14; alpha: equation (k + 2) mod 5, source (4k + 3) mod 15, destination
/// (11k + 5) mod 14), so the 16 columns pair every equation and factor with different partners.
fn separate(format: Format, default: bool) -> Scene {
    let target = target_of(format, default);
    let (s, mut c, bands) = start(
        &name("separate-rgb-alpha", format, default),
        target,
        format,
        4,
    );
    let e = |i: usize| BlendEquation::ALL[i % 5];
    let src = |i: usize| BlendFactor::ALL[i % 15];
    let dst = |i: usize| BlendFactor::ALL[i % 14];
    for k in 0..16 {
        let color = BlendComponent {
            equation: e(k),
            src: src(k),
            dst: dst(7 * k + 3),
        };
        let alpha = BlendComponent {
            equation: e(k + 2),
            src: src(4 * k + 3),
            dst: dst(11 * k + 5),
        };
        column_in_bands(&mut c, &bands, k, state(color, alpha));
    }
    end(s, c, target)
}

/// 4x1 RGBA8_SNORM, destination 0.5, source 0.75, ADD of ONE and a constant factor whose
/// constant lies beyond [-1, 1]. GL 4.6 §17.3.6.5 clamps the constant only for UNORM targets;
/// on SNORM only the factors are clamped to [-1, 1] (§17.3.6.1), Vulkan clamps no constant.
/// Column 0: ONE_MINUS_CONSTANT_COLOR of (1.5, 1.25, 2, 1.5), factors (-0.5, -0.25, -1, -0.5),
/// giving (0.5, 0.625, 0.25, 0.5); column 1: ONE_MINUS_CONSTANT_ALPHA of 1.25, 0.625; column 2:
/// CONSTANT_COLOR of (-0.5, -0.25, 1.5, 2), giving (0.5, 0.625, 1, 1); column 3:
/// ONE_MINUS_CONSTANT_COLOR of (-0.5, 0.5, 1, 3), giving (1, 1, 0.75, 0.25). Every result is
/// at least 0, so the scene isolates the constant from Mesa's [0, 1] clamp of SNORM colours.
fn snorm_constant_beyond_one() -> Scene {
    let (w, h) = (4, 1);
    let target = target_of(Format::Rgba8Snorm, false);
    let mut s = scene("blend-constant-beyond-one-rgba8-snorm-fbo", "blend", w, h);
    let mut c = target.bind(&mut s, w, h);
    c.push(clear(Some([0.5; 4]), None, None));
    let columns = [
        (BlendFactor::OneMinusConstantColor, [1.5, 1.25, 2.0, 1.5]),
        (BlendFactor::OneMinusConstantAlpha, [0.0, 0.0, 0.0, 1.25]),
        (BlendFactor::ConstantColor, [-0.5, -0.25, 1.5, 2.0]),
        (BlendFactor::OneMinusConstantColor, [-0.5, 0.5, 1.0, 3.0]),
    ];
    for (x, (dst, constant)) in columns.into_iter().enumerate() {
        let comp = BlendComponent {
            equation: BlendEquation::Add,
            src: BlendFactor::One,
            dst,
        };
        c.push(state(comp, comp));
        c.push(Command::BlendColor(constant));
        c.push(flat(column(w, h, x as u32, 0.5), [0.75; 4]));
    }
    end(s, c, target)
}

/// Every scene of the family.
pub fn all() -> Vec<Scene> {
    let mut out = Vec::new();
    for (format, default) in [
        (Format::Rgba8, true),
        (Format::Rgba8, false),
        (Format::Rgba16f, false),
        (Format::Rgba32f, false),
    ] {
        out.push(src_factors(format, default));
        out.push(dst_factors(format, default));
        out.push(equations(format, default));
        out.push(separate(format, default));
    }
    // Formats GL 4.6 does not require to be renderable (spec mode leaves their completeness
    // open; the driver profiles decide): fewer variations.
    for format in [Format::Rgba8Snorm, Format::Rgb32f] {
        out.push(src_factors(format, false));
        out.push(equations(format, false));
    }
    out.push(snorm_constant_beyond_one());
    out
}
