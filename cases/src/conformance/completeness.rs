//! Completeness family (GL 4.6 §9.4): a framebuffer with no attachments, a wrong format at an
//! attachment point, depth and stencil as separate images, a later attachment replacing an earlier one, RGB32F and RGBA8_SNORM colour
//! attachments, attachments of different sizes, and what drawing, clearing and reading do with
//! an incomplete framebuffer (INVALID_FRAMEBUFFER_OPERATION, nothing written); invalid
//! glDrawBuffers / glReadBuffer. Every scene ends by reading something defined.

use super::kit::*;
use crate::ir::*;

const W: u32 = 8;
const H: u32 = 4;
const BLUE: [f32; 4] = [0.0, 0.0, 1.0, 1.0];

/// Clear the default framebuffer blue, bind FBO 0 (incomplete), try glClear, a draw and a
/// read-back there (each INVALID_FRAMEBUFFER_OPERATION, nothing written), then read the default
/// framebuffer: still blue.
fn incomplete(name: &str, attachments: Vec<(AttachmentPoint, Attachment)>, s: &mut Scene) {
    s.framebuffers.push(fbo(attachments));
    s.commands = vec![
        clear(Some(BLUE), Some(1.0), Some(0)),
        Command::BindFramebuffer(FramebufferRef::Fbo(0)),
        clear(Some([1.0, 0.0, 0.0, 1.0]), Some(0.0), Some(1)),
        flat(
            quad(W, H, [0.0, 0.0, 8.0, 4.0], 0.5, Winding::Ccw),
            [1.0, 1.0, 0.0, 1.0],
        ),
        Command::ReadBack(ReadBuffer::Color),
        Command::BindFramebuffer(FramebufferRef::Default),
        Command::ReadBack(ReadBuffer::Color),
    ];
    s.name = name.into();
}

fn no_attachments() -> Scene {
    let mut s = scene("", "completeness", W, H);
    incomplete("completeness-no-attachments-missing", vec![], &mut s);
    s
}

/// A D24S8 texture at COLOR0: FRAMEBUFFER_INCOMPLETE_ATTACHMENT.
fn depth_at_color() -> Scene {
    let mut s = scene("", "completeness", W, H);
    s.textures.push(texture(Format::Depth24Stencil8, W, H, 1));
    incomplete(
        "completeness-depth-format-at-color0",
        vec![(AttachmentPoint::Color(0), tex(0, 0))],
        &mut s,
    );
    s
}

/// An RGBA8 renderbuffer at DEPTH (beside a valid COLOR0): FRAMEBUFFER_INCOMPLETE_ATTACHMENT.
fn color_at_depth() -> Scene {
    let mut s = scene("", "completeness", W, H);
    s.renderbuffers.push(renderbuffer(Format::Rgba8, W, H));
    s.renderbuffers.push(renderbuffer(Format::Rgba8, W, H));
    incomplete(
        "completeness-color-format-at-depth",
        vec![
            (AttachmentPoint::Color(0), Attachment::Renderbuffer(0)),
            (AttachmentPoint::Depth, Attachment::Renderbuffer(1)),
        ],
        &mut s,
    );
    s
}

/// A colour attachment of `format` cleared to `value` and then drawn over columns 4..7 with
/// `drawn`; read back. RGB32F and RGBA8_SNORM are colour-renderable in GL 4.6 without being
/// required, so spec mode leaves the status open; Mesa completes both.
fn optional_format(format: Format, value: [f32; 4], drawn: [f32; 4]) -> Scene {
    let name = format!(
        "completeness-{}-color-attachment-clear-and-draw",
        format_name(format)
    );
    let mut s = scene(&name, "completeness", W, H);
    s.renderbuffers.push(renderbuffer(format, W, H));
    s.framebuffers.push(fbo(vec![(
        AttachmentPoint::Color(0),
        Attachment::Renderbuffer(0),
    )]));
    s.commands = vec![
        Command::BindFramebuffer(FramebufferRef::Fbo(0)),
        clear(Some(value), None, None),
        flat(quad(W, H, [4.0, 0.0, 8.0, 4.0], 0.5, Winding::Ccw), drawn),
        Command::ReadBack(ReadBuffer::Color),
    ];
    s
}

/// DEPTH and STENCIL attached as two different D24S8 renderbuffers: complete or
/// FRAMEBUFFER_UNSUPPORTED (GL 4.6 §9.4.2 requires only the same image to work; Mesa refuses
/// separate images). The scene clears and draws there, then reads the default framebuffer.
fn separate_depth_stencil() -> Scene {
    let mut s = scene(
        "completeness-depth-stencil-separate-images",
        "completeness",
        W,
        H,
    );
    s.renderbuffers = vec![
        renderbuffer(Format::Rgba8, W, H),
        renderbuffer(Format::Depth24Stencil8, W, H),
        renderbuffer(Format::Depth24Stencil8, W, H),
    ];
    s.framebuffers.push(fbo(vec![
        (AttachmentPoint::Color(0), Attachment::Renderbuffer(0)),
        (AttachmentPoint::Depth, Attachment::Renderbuffer(1)),
        (AttachmentPoint::Stencil, Attachment::Renderbuffer(2)),
    ]));
    s.commands = vec![
        clear(Some(BLUE), Some(1.0), Some(0)),
        Command::BindFramebuffer(FramebufferRef::Fbo(0)),
        clear(Some([1.0, 0.0, 0.0, 1.0]), Some(1.0), Some(0)),
        flat(
            quad(W, H, [0.0, 0.0, 8.0, 4.0], 0.5, Winding::Ccw),
            [1.0, 1.0, 0.0, 1.0],
        ),
        Command::BindFramebuffer(FramebufferRef::Default),
        Command::ReadBack(ReadBuffer::Color),
    ];
    s
}

/// DEPTH_STENCIL_ATTACHMENT sets the depth and the stencil point, and a point holds the last
/// image attached to it (GL 4.6 §9.2.7). DEPTH D32F (8x2) then DEPTH_STENCIL D24S8 (8x4)
/// (`depth_first`): one image at both points, complete and 8x4 (the replaced image is not
/// attached); cleared to depth 0.3 and stencil 5 and read back, the depth is the D24S8 image's
/// 24-bit value; a yellow quad at depth 0.25 under LESS then covers all of it. The other order leaves D32F at depth and D24S8 at
/// stencil, separate images (complete or FRAMEBUFFER_UNSUPPORTED; Mesa refuses them): cleared
/// and drawn there, then the default framebuffer is read.
fn depth_and_depth_stencil(depth_first: bool) -> Scene {
    let name = if depth_first {
        "completeness-depth-stencil-attached-after-depth"
    } else {
        "completeness-depth-attached-after-depth-stencil"
    };
    let mut s = scene(name, "completeness", W, H);
    s.renderbuffers = vec![
        renderbuffer(Format::Rgba8, W, H),
        renderbuffer(Format::Depth32f, W, if depth_first { H / 2 } else { H }),
        renderbuffer(Format::Depth24Stencil8, W, H),
    ];
    let depth = (AttachmentPoint::Depth, Attachment::Renderbuffer(1));
    let depth_stencil = (AttachmentPoint::DepthStencil, Attachment::Renderbuffer(2));
    let color = (AttachmentPoint::Color(0), Attachment::Renderbuffer(0));
    s.framebuffers.push(fbo(if depth_first {
        vec![color, depth, depth_stencil]
    } else {
        vec![color, depth_stencil, depth]
    }));
    s.commands = vec![
        clear(Some(BLUE), Some(1.0), Some(0)),
        Command::BindFramebuffer(FramebufferRef::Fbo(0)),
        clear(Some([1.0, 0.0, 0.0, 1.0]), Some(0.3), Some(5)),
    ];
    if depth_first {
        s.commands.extend([
            Command::ReadBack(ReadBuffer::Depth),
            Command::ReadBack(ReadBuffer::Stencil),
            Command::Depth(DepthState {
                enabled: true,
                ..DepthState::default()
            }),
            flat(
                quad(W, H, [0.0, 0.0, 8.0, 4.0], 0.25, Winding::Ccw),
                [1.0, 1.0, 0.0, 1.0],
            ),
            Command::ReadBack(ReadBuffer::Color),
        ]);
    } else {
        s.commands.extend([
            flat(
                quad(W, H, [0.0, 0.0, 8.0, 4.0], 0.5, Winding::Ccw),
                [1.0, 1.0, 0.0, 1.0],
            ),
            Command::BindFramebuffer(FramebufferRef::Default),
            Command::ReadBack(ReadBuffer::Color),
        ]);
    }
    s
}

/// COLOR0 16x8 and COLOR1 8x4 (GL 4.6 §9.4.2: the framebuffer is their intersection, 8x4).
/// Each is first cleared blue through a framebuffer of its own; then FBO 0 with both as draw
/// buffers is cleared green and drawn red over columns 4..15 with a 16x8 viewport: only the
/// 8x4 intersection changes (green on columns 0..3, red on 4..7, rows 0..3); COLOR0 keeps blue
/// elsewhere.
fn different_sizes() -> Scene {
    let mut s = scene(
        "completeness-attachment-sizes-intersection",
        "completeness",
        16,
        8,
    );
    s.renderbuffers = vec![
        renderbuffer(Format::Rgba8, 16, 8),
        renderbuffer(Format::Rgba8, 8, 4),
    ];
    let color = |i: u8, r: u32| (AttachmentPoint::Color(i), Attachment::Renderbuffer(r));
    s.framebuffers = vec![
        fbo(vec![color(0, 0), color(1, 1)]),
        fbo(vec![color(0, 0)]),
        fbo(vec![color(0, 1)]),
    ];
    let mut c = vec![viewport(16, 8)];
    for f in [1, 2] {
        c.push(Command::BindFramebuffer(FramebufferRef::Fbo(f)));
        c.push(clear(Some(BLUE), None, None));
    }
    c.push(Command::BindFramebuffer(FramebufferRef::Fbo(0)));
    c.push(Command::DrawBuffers(vec![
        ColorBuffer::Attachment(0),
        ColorBuffer::Attachment(1),
    ]));
    c.push(clear(Some([0.0, 1.0, 0.0, 1.0]), None, None));
    c.push(outputs(
        quad(16, 8, [4.0, 0.0, 16.0, 8.0], 0.5, Winding::Ccw),
        vec![Source::Constant([1.0, 0.0, 0.0, 1.0]); 2],
    ));
    c.extend(read_color(ColorBuffer::Attachment(0)));
    c.extend(read_color(ColorBuffer::Attachment(1)));
    s.commands = c;
    s
}

/// Invalid glDrawBuffers / glReadBuffer change nothing: on an FBO, BACK in the list and a
/// repeated attachment (INVALID_OPERATION or INVALID_ENUM), glReadBuffer(GL_BACK)
/// (INVALID_OPERATION); on the default framebuffer, COLOR_ATTACHMENT0 as draw and read buffer
/// (INVALID_OPERATION or INVALID_ENUM). Draws afterwards still go to COLOR0 (red) and BACK
/// (green), and the read buffers still read them.
fn invalid_buffers() -> Scene {
    let mut s = scene(
        "completeness-invalid-draw-and-read-buffers",
        "completeness",
        W,
        H,
    );
    s.renderbuffers.push(renderbuffer(Format::Rgba8, W, H));
    s.framebuffers.push(fbo(vec![(
        AttachmentPoint::Color(0),
        Attachment::Renderbuffer(0),
    )]));
    let full = || quad(W, H, [0.0, 0.0, 8.0, 4.0], 0.5, Winding::Ccw);
    s.commands = vec![
        clear(Some(BLUE), None, None),
        Command::BindFramebuffer(FramebufferRef::Fbo(0)),
        clear(Some(BLUE), None, None),
        Command::DrawBuffers(vec![ColorBuffer::Back]),
        Command::DrawBuffers(vec![ColorBuffer::Attachment(0), ColorBuffer::Attachment(0)]),
        Command::ReadBuffer(ColorBuffer::Back),
        flat(full(), [1.0, 0.0, 0.0, 1.0]),
        Command::ReadBack(ReadBuffer::Color),
        Command::BindFramebuffer(FramebufferRef::Default),
        Command::DrawBuffers(vec![ColorBuffer::Attachment(0)]),
        Command::ReadBuffer(ColorBuffer::Attachment(0)),
        flat(full(), [0.0, 1.0, 0.0, 1.0]),
        Command::ReadBack(ReadBuffer::Color),
    ];
    s
}

/// What a framebuffer that may be incomplete does to images reached otherwise. FBO 0 has
/// separate depth and stencil images (complete or FRAMEBUFFER_UNSUPPORTED, §9.4.2; Mesa
/// refuses it) and texture 0 at COLOR0; FBO 1 renders into texture 1. Textures 0 and 1 are
/// cleared red through FBO 1; FBO 0 draws green into texture 0 and is blitted into texture 1;
/// the default framebuffer then shows texture 0 on its left half and texture 1 on its right.
/// If FBO 0 is complete both halves are green, if not both stay red (Mesa): red or green.
fn maybe_incomplete_reached_otherwise() -> Scene {
    let mut s = scene(
        "completeness-maybe-incomplete-draw-and-blit-seen-through-textures",
        "completeness",
        W,
        H,
    );
    s.textures = vec![
        texture(Format::Rgba8, W, H, 1),
        texture(Format::Rgba8, W, H, 1),
    ];
    s.renderbuffers = vec![
        renderbuffer(Format::Depth32f, W, H),
        renderbuffer(Format::Stencil8, W, H),
    ];
    s.framebuffers = vec![
        fbo(vec![
            (AttachmentPoint::Color(0), tex(0, 0)),
            (AttachmentPoint::Depth, Attachment::Renderbuffer(0)),
            (AttachmentPoint::Stencil, Attachment::Renderbuffer(1)),
        ]),
        texture_fbo(1, 0),
        texture_fbo(0, 0),
    ];
    let red = [1.0, 0.0, 0.0, 1.0];
    let half = |x0: f32, t: u32| {
        // quad's vertex order: a, b, c, a, c, d from the bottom left, counter-clockwise.
        let mut v = quad(W, H, [x0, 0.0, x0 + 4.0, 4.0], 0.5, Winding::Ccw);
        for (v, uv) in v.iter_mut().zip([
            [0.0, 0.0],
            [1.0, 0.0],
            [1.0, 1.0],
            [0.0, 0.0],
            [1.0, 1.0],
            [0.0, 1.0],
        ]) {
            v.varyings = vec![[uv[0], uv[1], 0.0, 0.0]];
        }
        outputs(v, vec![texture_lookup(t, 0, Filter::Nearest)])
    };
    s.commands = vec![
        Command::BindFramebuffer(FramebufferRef::Fbo(2)),
        clear(Some(red), None, None),
        Command::BindFramebuffer(FramebufferRef::Fbo(1)),
        clear(Some(red), None, None),
        Command::BindFramebuffer(FramebufferRef::Fbo(0)),
        flat(
            quad(W, H, [0.0, 0.0, 8.0, 4.0], 0.5, Winding::Ccw),
            [0.0, 1.0, 0.0, 1.0],
        ),
        Command::BindDrawFramebuffer(FramebufferRef::Fbo(1)),
        color_blit([0, 0, 8, 4], [0, 0, 8, 4], Filter::Nearest),
        Command::BindFramebuffer(FramebufferRef::Default),
        clear(Some(BLUE), None, None),
        half(0.0, 0),
        half(4.0, 1),
        Command::ReadBack(ReadBuffer::Color),
    ];
    s
}

/// Every scene of the family.
pub fn all() -> Vec<Scene> {
    vec![
        no_attachments(),
        depth_at_color(),
        color_at_depth(),
        separate_depth_stencil(),
        depth_and_depth_stencil(true),
        depth_and_depth_stencil(false),
        optional_format(
            Format::Rgb32f,
            [1.5, -2.0, 0.25, 0.5],
            [0.5, 4.0, -1.0, 0.0],
        ),
        optional_format(
            Format::Rgba8Snorm,
            [-0.5, 1.0, -1.0, 0.25],
            [1.0, -1.0, 0.0, -1.0],
        ),
        different_sizes(),
        invalid_buffers(),
        maybe_incomplete_reached_otherwise(),
    ]
}
