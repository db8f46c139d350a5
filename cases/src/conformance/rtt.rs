//! Render-to-texture family: render into an RGBA8 texture (level 0 and level 1), then sample it
//! with NEAREST and LINEAR at texel centres and midway, glGenerateMipmap then level 1, depth
//! textures sampled, and the lecture's accumulation in its portable form (two FBOs,
//! CONSTANT_ALPHA / ONE blending into RGBA32F).
//!
//! Sampling draws put one [`pixel_triangle`] on each pixel with its texture coordinate as a
//! constant varying, so each pixel samples exactly where the scene says.

use super::kit::*;
use crate::ir::*;

const W: u32 = 8;
const H: u32 = 4;

/// Texel colour of the rendered pattern: channels 0 and 1 only (exact in UNORM8), distinct
/// along rows and columns.
fn pattern(x: u32, y: u32) -> [f32; 4] {
    bits(((x + 5 * y) % 16) as usize)
}

/// Draws [`pattern`] into the bound `w` x `h` framebuffer, one draw per pixel.
fn draw_pattern(w: u32, h: u32, block: u32) -> Vec<Command> {
    let mut c = vec![viewport(w, h), clear(Some([0.0; 4]), None, None)];
    for y in 0..h {
        for x in 0..w {
            c.push(flat(
                pixel_triangle(w, h, x, y, 0.5, &[]),
                pattern(x / block, y / block),
            ));
        }
    }
    c
}

/// A texture-sampling draw over the `w` x `h` viewport: pixel (x, y) samples `coord(x, y)`.
fn sample(
    w: u32,
    h: u32,
    texture: u32,
    level: u32,
    filter: Filter,
    coord: impl Fn(u32, u32) -> [f32; 2],
) -> Command {
    outputs(
        per_pixel(w, h, |x, y| {
            let [u, v] = coord(x, y);
            [u, v, 0.0, 1.0]
        }),
        vec![Source::Texture {
            texture,
            level,
            filter,
            coord: 0,
        }],
    )
}

/// Texture 0 (RGBA8 8x4, `levels`) attached to FBO 0 at `level`, FBO 1 at level 0 when
/// `level` > 0 (cleared, so no level is left undefined).
fn start(name: &str, levels: u32, level: u32) -> (Scene, Vec<Command>) {
    let mut s = scene(name, "rtt", W, H);
    s.textures.push(texture(Format::Rgba8, W, H, levels));
    s.framebuffers
        .push(fbo(vec![(AttachmentPoint::Color(0), tex(0, level))]));
    let mut c = Vec::new();
    if level > 0 {
        s.framebuffers
            .push(fbo(vec![(AttachmentPoint::Color(0), tex(0, 0))]));
        c.push(Command::BindFramebuffer(FramebufferRef::Fbo(1)));
        c.push(clear(Some([0.0, 0.0, 0.0, 1.0]), None, None));
    }
    c.push(Command::BindFramebuffer(FramebufferRef::Fbo(0)));
    (s, c)
}

/// Binds the default framebuffer (8x4), clears it and returns the commands.
fn to_default() -> Vec<Command> {
    vec![
        Command::BindFramebuffer(FramebufferRef::Default),
        viewport(W, H),
        clear(Some([0.0, 0.0, 1.0, 1.0]), None, None),
    ]
}

/// Level 0 rendered, then sampled at texel centres `((x + 1/2) / 8, (y + 1/2) / 4)`: every
/// pixel reads its own texel exactly (LINEAR weights are 0 at a centre).
fn level0_centres(filter: Filter) -> Scene {
    let f = match filter {
        Filter::Nearest => "nearest",
        Filter::Linear => "linear",
    };
    let (mut s, mut c) = start(&format!("rtt-rgba8-level0-{f}-at-texel-centres"), 1, 0);
    c.extend(draw_pattern(W, H, 1));
    c.extend(to_default());
    c.push(sample(W, H, 0, 0, filter, |x, y| {
        [(x as f32 + 0.5) / W as f32, (y as f32 + 0.5) / H as f32]
    }));
    c.push(Command::ReadBack(ReadBuffer::Color));
    s.commands = c;
    s
}

/// LINEAR midway between texels: rows 0..1 at u = (x + 1) / 8 (between texels x and x + 1, the
/// last clamped to the edge), v at the row's centre: the mean of two texels, 0.5 where they
/// differ; rows 2..3 also midway in v (v = (y - 1) / 4): the mean of four.
fn linear_midway() -> Scene {
    let (mut s, mut c) = start("rtt-rgba8-level0-linear-midway", 1, 0);
    c.extend(draw_pattern(W, H, 1));
    c.extend(to_default());
    c.push(sample(W, H, 0, 0, Filter::Linear, |x, y| {
        let u = (x as f32 + 1.0) / W as f32;
        let v = if y < 2 {
            (y as f32 + 0.5) / H as f32
        } else {
            (y as f32 - 1.0) / H as f32
        };
        [u, v]
    }));
    c.push(Command::ReadBack(ReadBuffer::Color));
    s.commands = c;
    s
}

/// Level 1 (4x2) rendered through FBO 0, then sampled with textureLod(level 1) NEAREST at its
/// texel centres, each covering 2x2 pixels of the 8x4 default framebuffer.
fn level1_rendered() -> Scene {
    let (mut s, mut c) = start("rtt-rgba8-level1-rendered-nearest", 2, 1);
    c.extend(draw_pattern(W / 2, H / 2, 1));
    c.extend(to_default());
    c.push(sample(W, H, 0, 1, Filter::Nearest, |x, y| {
        [((x / 2) as f32 + 0.5) / 4.0, ((y / 2) as f32 + 0.5) / 2.0]
    }));
    c.push(Command::ReadBack(ReadBuffer::Color));
    s.commands = c;
    s
}

/// Level 0 rendered in uniform 2x2 blocks, glGenerateMipmap, then level 1 sampled NEAREST at
/// its texel centres: any box of one block averages equal texels (GL 4.6 §8.14.4 fixes no
/// filter; a filter reaching outside the block is the rule's business).
fn generate_mipmap() -> Scene {
    let (mut s, mut c) = start("rtt-rgba8-generate-mipmap-sample-level1", 2, 0);
    c.extend(draw_pattern(W, H, 2));
    c.push(Command::GenerateMipmap(0));
    c.extend(to_default());
    c.push(sample(W, H, 0, 1, Filter::Nearest, |x, y| {
        [((x / 2) as f32 + 0.5) / 4.0, ((y / 2) as f32 + 0.5) / 2.0]
    }));
    c.push(Command::ReadBack(ReadBuffer::Color));
    s.commands = c;
    s
}

/// A depth texture (`format`, 8x4) written by columns at depth k / 8 (ALWAYS), then sampled
/// NEAREST at texel centres into an RGBA32F renderbuffer: red holds the stored depth (D32F
/// exactly k / 8; D24 its conversion), green and blue 0, alpha 1.
fn depth_sampled(format: Format) -> Scene {
    let name = format!("rtt-depth-texture-{}-sampled-nearest", format_name(format));
    let mut s = scene(&name, "rtt", W, H);
    s.textures.push(texture(format, W, H, 1));
    s.renderbuffers.push(renderbuffer(Format::Rgba8, W, H));
    s.renderbuffers.push(renderbuffer(Format::Rgba32f, W, H));
    let point = if format.has_stencil() {
        AttachmentPoint::DepthStencil
    } else {
        AttachmentPoint::Depth
    };
    s.framebuffers.push(fbo(vec![
        (AttachmentPoint::Color(0), Attachment::Renderbuffer(0)),
        (point, tex(0, 0)),
    ]));
    s.framebuffers.push(fbo(vec![(
        AttachmentPoint::Color(0),
        Attachment::Renderbuffer(1),
    )]));
    let mut c = vec![
        Command::BindFramebuffer(FramebufferRef::Fbo(0)),
        viewport(W, H),
        clear(Some([0.0; 4]), Some(1.0), Some(0)),
        depth_test(CompareFunc::Always, true),
    ];
    for k in 0..W {
        c.push(flat(column(W, H, k, k as f32 / 8.0), [1.0; 4]));
    }
    c.push(Command::Depth(DepthState::default()));
    c.push(Command::BindFramebuffer(FramebufferRef::Fbo(1)));
    c.push(clear(Some([0.0, 0.0, 1.0, 1.0]), None, None));
    c.push(sample(W, H, 0, 0, Filter::Nearest, |x, y| {
        [(x as f32 + 0.5) / W as f32, (y as f32 + 0.5) / H as f32]
    }));
    c.extend(read_color(ColorBuffer::Attachment(0)));
    s.commands = c;
    s
}

/// The lecture's accumulation buffer, portable: four passes; pass p renders white over columns
/// p..p+3 into texture 0 (FBO 0, RGBA8), then draws texture 0 (NEAREST, texel centres) into the
/// RGBA32F accumulator (FBO 1, a different framebuffer: no feedback loop) with blending
/// CONSTANT_ALPHA / ONE and constant alpha 1/4. Column x is covered by the passes p with
/// p <= x < p + 4, so it ends with that count / 4 in every channel: 0.25, 0.5, 0.75, 1, 0.75,
/// 0.5, 0.25, 0 over columns 0..7.
fn accumulation() -> Scene {
    let mut s = scene("rtt-accumulation-constant-alpha-one-rgba32f", "rtt", W, H);
    s.textures.push(texture(Format::Rgba8, W, H, 1));
    s.renderbuffers.push(renderbuffer(Format::Rgba32f, W, H));
    s.framebuffers
        .push(fbo(vec![(AttachmentPoint::Color(0), tex(0, 0))]));
    s.framebuffers.push(fbo(vec![(
        AttachmentPoint::Color(0),
        Attachment::Renderbuffer(0),
    )]));
    let mut c = vec![
        Command::BindFramebuffer(FramebufferRef::Fbo(1)),
        viewport(W, H),
        clear(Some([0.0; 4]), None, None),
        Command::BlendColor([0.0, 0.0, 0.0, 0.25]),
    ];
    for p in 0..4 {
        c.push(Command::BindFramebuffer(FramebufferRef::Fbo(0)));
        c.push(clear(Some([0.0; 4]), None, None));
        c.push(flat(
            quad(
                W,
                H,
                [p as f32, 0.0, p as f32 + 4.0, H as f32],
                0.5,
                Winding::Ccw,
            ),
            [1.0; 4],
        ));
        c.push(Command::BindFramebuffer(FramebufferRef::Fbo(1)));
        c.push(blend_all(
            BlendEquation::Add,
            BlendFactor::ConstantAlpha,
            BlendFactor::One,
        ));
        c.push(sample(W, H, 0, 0, Filter::Nearest, |x, y| {
            [(x as f32 + 0.5) / W as f32, (y as f32 + 0.5) / H as f32]
        }));
        c.push(blend_off());
    }
    c.extend(read_color(ColorBuffer::Attachment(0)));
    s.commands = c;
    s
}

/// Every scene of the family.
pub fn all() -> Vec<Scene> {
    vec![
        level0_centres(Filter::Nearest),
        level0_centres(Filter::Linear),
        linear_midway(),
        level1_rendered(),
        generate_mipmap(),
        depth_sampled(Format::Depth32f),
        depth_sampled(Format::Depth24Stencil8),
        accumulation(),
    ]
}
