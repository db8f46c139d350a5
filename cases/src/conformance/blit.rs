//! Blit family (glBlitFramebuffer, GL 4.6 §18.3.1): NEAREST and LINEAR, 2x down and up, a
//! non-integer ratio, reversed axes, clipped source and destination rectangles, the scissor,
//! COLOR_ATTACHMENT1 to the default framebuffer, RGBA32F to RGBA8, depth and stencil between
//! D24S8 framebuffers, and LINEAR with depth (INVALID_OPERATION).
//!
//! Sources are gradients with distinguishable texels: red set per column by a flat quad, green
//! per row by a scissored clear (each under a colour mask), alpha 1. Destinations are cleared to
//! blue first, so pixels a blit leaves alone show.

use super::kit::*;
use crate::ir::*;

const SW: u32 = 16;
const SH: u32 = 8;
const BLUE: [f32; 4] = [0.0, 0.0, 1.0, 1.0];

/// Red of column i and green of row j of the gradient: UNORM8 levels 16i + 8 and 32j + 16 (so
/// neighbours differ by far more than a conversion's one LSB); for float formats (i - 4) / 8
/// and (j - 2) / 4, which go below 0 and above 1 (exact in binary16/32).
fn gradient_values(format: Format, i: u32, j: u32) -> (f32, f32) {
    if format.is_float_color() {
        ((i as f32 - 4.0) / 8.0, (j as f32 - 2.0) / 4.0)
    } else {
        ((16 * i + 8) as f32 / 255.0, (32 * j + 16) as f32 / 255.0)
    }
}

/// Commands filling the bound draw framebuffer (`SW` x `SH`, viewport set) with the gradient.
fn gradient(format: Format) -> Vec<Command> {
    let mask = |m| Command::ColorMask {
        draw_buffer: None,
        mask: m,
    };
    let mut c = vec![clear(Some([0.0, 0.0, 0.0, 1.0]), None, None)];
    c.push(mask([true, false, false, false]));
    for i in 0..SW {
        let (r, _) = gradient_values(format, i, 0);
        c.push(flat(column(SW, SH, i, 0.5), [r, 0.0, 0.0, 1.0]));
    }
    c.push(mask([false, true, false, false]));
    for j in 0..SH {
        let (_, g) = gradient_values(format, 0, j);
        c.push(scissor(0, j as i32, SW as i32, j as i32 + 1));
        c.push(clear(Some([0.0, g, 0.0, 0.0]), None, None));
    }
    c.push(Command::Scissor(None));
    c.push(mask([true; 4]));
    c
}

/// A scene with the gradient in FBO 0 (a `format` renderbuffer) read, and the default
/// framebuffer (`dw` x `dh`, cleared blue) drawn.
fn from_gradient(name: &str, format: Format, dw: u32, dh: u32) -> (Scene, Vec<Command>) {
    let mut s = scene(name, "blit", dw, dh);
    s.renderbuffers.push(renderbuffer(format, SW, SH));
    s.framebuffers.push(fbo(vec![(
        AttachmentPoint::Color(0),
        Attachment::Renderbuffer(0),
    )]));
    let mut c = vec![
        Command::BindFramebuffer(FramebufferRef::Fbo(0)),
        viewport(SW, SH),
    ];
    c.extend(gradient(format));
    c.push(Command::BindDrawFramebuffer(FramebufferRef::Default));
    c.push(clear(Some(BLUE), None, None));
    (s, c)
}

fn filter_name(f: Filter) -> &'static str {
    match f {
        Filter::Nearest => "nearest",
        Filter::Linear => "linear",
    }
}

/// The gradient blitted from `src` to `dst` of a `dw` x `dh` default framebuffer, optionally
/// under a scissor; the default framebuffer's colour is read back.
fn simple(
    what: &str,
    filter: Filter,
    src: [i32; 4],
    dst: [i32; 4],
    dw: u32,
    dh: u32,
    cut: Option<[i32; 4]>,
) -> Scene {
    let name = format!("blit-{}-{what}", filter_name(filter));
    let (mut s, mut c) = from_gradient(&name, Format::Rgba8, dw, dh);
    if let Some([x0, y0, x1, y1]) = cut {
        c.push(scissor(x0, y0, x1, y1));
    }
    c.push(color_blit(src, dst, filter));
    c.push(Command::Scissor(None));
    c.push(Command::BindReadFramebuffer(FramebufferRef::Default));
    c.extend(read_color(ColorBuffer::Back));
    s.commands = c;
    s
}

/// A float gradient blitted into a float or RGBA8 target (FBO 1, 16x8 or 8x4), read back there.
fn float_source(
    name: &str,
    dst_format: Format,
    filter: Filter,
    dst: [i32; 4],
    dw: u32,
    dh: u32,
) -> Scene {
    let (mut s, mut c) = from_gradient(name, Format::Rgba32f, dw, dh);
    let target = if dst_format == Format::Rgba8 {
        FramebufferRef::Default
    } else {
        s.renderbuffers.push(renderbuffer(dst_format, dw, dh));
        s.framebuffers.push(fbo(vec![(
            AttachmentPoint::Color(0),
            Attachment::Renderbuffer(1),
        )]));
        FramebufferRef::Fbo(1)
    };
    c.push(Command::BindDrawFramebuffer(target));
    c.push(clear(Some(BLUE), None, None));
    c.push(color_blit([0, 0, SW as i32, SH as i32], dst, filter));
    c.push(Command::BindReadFramebuffer(target));
    c.extend(read_color(match target {
        FramebufferRef::Default => ColorBuffer::Back,
        FramebufferRef::Fbo(_) => ColorBuffer::Attachment(0),
    }));
    s.commands = c;
    s
}

/// The lecture's example: an FBO with two colour attachments written by one MRT draw per column
/// (COLOR0 bits(k), COLOR1 bits(15 - k)), glReadBuffer(GL_COLOR_ATTACHMENT1), then a 1:1
/// NEAREST blit to the default framebuffer: it shows bits(15 - k) in column k.
fn attachment1_to_default() -> Scene {
    let mut s = scene("blit-nearest-color-attachment1-to-default", "blit", SW, SH);
    s.renderbuffers.push(renderbuffer(Format::Rgba8, SW, SH));
    s.renderbuffers.push(renderbuffer(Format::Rgba8, SW, SH));
    s.framebuffers.push(fbo(vec![
        (AttachmentPoint::Color(0), Attachment::Renderbuffer(0)),
        (AttachmentPoint::Color(1), Attachment::Renderbuffer(1)),
    ]));
    let mut c = vec![
        Command::BindFramebuffer(FramebufferRef::Fbo(0)),
        Command::DrawBuffers(vec![ColorBuffer::Attachment(0), ColorBuffer::Attachment(1)]),
        clear(Some([0.0; 4]), None, None),
    ];
    for k in 0..SW {
        c.push(outputs(
            column(SW, SH, k, 0.5),
            vec![
                Source::Constant(bits(k as usize)),
                Source::Constant(bits(15 - k as usize)),
            ],
        ));
    }
    c.push(Command::ReadBuffer(ColorBuffer::Attachment(1)));
    c.push(Command::BindDrawFramebuffer(FramebufferRef::Default));
    c.push(clear(Some(BLUE), None, None));
    c.push(color_blit([0, 0, 16, 8], [0, 0, 16, 8], Filter::Nearest));
    c.push(Command::BindReadFramebuffer(FramebufferRef::Default));
    c.extend(read_color(ColorBuffer::Back));
    s.commands = c;
    s
}

/// Two D24S8 framebuffers (RGBA8 colour + D24S8 renderbuffer each). The source gets column k
/// at depth k / 16 (ALWAYS, writes on) and stencil 16k + 1 (REPLACE); the destination is cleared
/// to colour blue, depth 1 and stencil 0; then one blit with `mask` and `filter` from `src` to
/// `dst`, and the destination's `reads` are read back.
fn depth_stencil(
    name: &str,
    mask: BlitMask,
    filter: Filter,
    src: [i32; 4],
    dst: [i32; 4],
    dsize: (u32, u32),
) -> Scene {
    let mut s = scene(name, "blit", SW, SH);
    let (dw, dh) = dsize;
    s.renderbuffers = vec![
        renderbuffer(Format::Rgba8, SW, SH),
        renderbuffer(Format::Depth24Stencil8, SW, SH),
        renderbuffer(Format::Rgba8, dw, dh),
        renderbuffer(Format::Depth24Stencil8, dw, dh),
    ];
    for k in [0, 2] {
        s.framebuffers.push(fbo(vec![
            (AttachmentPoint::Color(0), Attachment::Renderbuffer(k)),
            (
                AttachmentPoint::DepthStencil,
                Attachment::Renderbuffer(k + 1),
            ),
        ]));
    }
    let mut c = vec![
        Command::BindFramebuffer(FramebufferRef::Fbo(0)),
        viewport(SW, SH),
        clear(Some([0.0; 4]), Some(1.0), Some(0)),
        depth_test(CompareFunc::Always, true),
    ];
    for k in 0..SW {
        c.push(stencil_both(StencilFace {
            reference: 16 * k as i32 + 1,
            dppass: StencilOp::Replace,
            ..StencilFace::default()
        }));
        c.push(flat(column(SW, SH, k, k as f32 / 16.0), bits(k as usize)));
    }
    c.push(Command::Stencil(StencilState::default()));
    c.push(Command::Depth(DepthState::default()));
    c.push(Command::BindDrawFramebuffer(FramebufferRef::Fbo(1)));
    c.push(clear(Some(BLUE), Some(1.0), Some(0)));
    c.push(Command::Blit(Blit {
        src,
        dst,
        mask,
        filter,
    }));
    c.push(Command::BindReadFramebuffer(FramebufferRef::Fbo(1)));
    c.extend(read_color(ColorBuffer::Attachment(0)));
    c.push(Command::ReadBack(ReadBuffer::Depth));
    c.push(Command::ReadBack(ReadBuffer::Stencil));
    s.commands = c;
    s
}

/// Every scene of the family.
pub fn all() -> Vec<Scene> {
    use Filter::*;
    let full = [0, 0, 16, 8];
    let mut out = Vec::new();
    for f in [Nearest, Linear] {
        out.push(simple("2x-down", f, full, [0, 0, 8, 4], 8, 4, None));
        out.push(simple("2x-up", f, [0, 0, 8, 4], full, 16, 8, None));
        out.push(simple(
            "16-to-6-by-8-to-3",
            f,
            full,
            [0, 0, 6, 3],
            8,
            4,
            None,
        ));
        out.push(simple(
            "reversed-x-src",
            f,
            [16, 0, 0, 8],
            full,
            16,
            8,
            None,
        ));
    }
    out.push(simple(
        "reversed-y-dst",
        Nearest,
        full,
        [0, 8, 16, 0],
        16,
        8,
        None,
    ));
    out.push(simple(
        "reversed-both-2x-down",
        Nearest,
        [16, 8, 0, 0],
        [0, 0, 8, 4],
        8,
        4,
        None,
    ));
    out.push(simple(
        "source-partly-outside",
        Nearest,
        [-4, -2, 12, 6],
        full,
        16,
        8,
        None,
    ));
    out.push(simple(
        "destination-partly-outside",
        Nearest,
        full,
        [8, 4, 24, 12],
        16,
        8,
        None,
    ));
    out.push(simple(
        "sub-rectangle-2x-up",
        Linear,
        [4, 2, 12, 6],
        full,
        16,
        8,
        None,
    ));
    out.push(simple(
        "scissored",
        Nearest,
        full,
        full,
        16,
        8,
        Some([4, 2, 12, 6]),
    ));
    out.push(attachment1_to_default());
    out.push(float_source(
        "blit-nearest-rgba32f-to-rgba8-default",
        Format::Rgba8,
        Nearest,
        full,
        16,
        8,
    ));
    out.push(float_source(
        "blit-nearest-rgba32f-2x-down-to-rgba32f",
        Format::Rgba32f,
        Nearest,
        [0, 0, 8, 4],
        8,
        4,
    ));
    out.push(float_source(
        "blit-linear-rgba32f-2x-down-to-rgba32f",
        Format::Rgba32f,
        Linear,
        [0, 0, 8, 4],
        8,
        4,
    ));
    let depth = BlitMask {
        depth: true,
        ..BlitMask::default()
    };
    let stencil = BlitMask {
        stencil: true,
        ..BlitMask::default()
    };
    let all = BlitMask {
        color: true,
        depth: true,
        stencil: true,
    };
    out.push(depth_stencil(
        "blit-nearest-depth-d24s8-reversed-x",
        depth,
        Nearest,
        [16, 0, 0, 8],
        full,
        (16, 8),
    ));
    out.push(depth_stencil(
        "blit-nearest-stencil-d24s8-2x-down",
        stencil,
        Nearest,
        full,
        [0, 0, 8, 4],
        (8, 4),
    ));
    out.push(depth_stencil(
        "blit-nearest-color-depth-stencil-d24s8",
        all,
        Nearest,
        full,
        full,
        (16, 8),
    ));
    // GL 4.6 §18.3.1: LINEAR with depth or stencil is INVALID_OPERATION and copies nothing,
    // colour included: the destination keeps blue, depth 1 and stencil 0.
    out.push(depth_stencil(
        "blit-linear-depth-invalid-operation",
        all,
        Linear,
        full,
        full,
        (16, 8),
    ));
    out
}
