//! Blits where a framebuffer is not its attachments' size, and blits within one buffer.
//!
//! - A framebuffer whose attachments differ in size is their intersection (GL 4.6 §9.4.2) for
//!   rendering: the destination beyond the draw framebuffer's intersection is undefined after
//!   the blit, a rendering command (§2.4). The source region is the intersection of the source
//!   buffers being transferred (§18.3.1): a colour blit reads its read buffer's whole image,
//!   whatever size the depth attachment is (Mesa clips at the framebuffer's size: a known bug).
//! - A blit from a buffer to itself whose rectangles overlap has an undefined result (§18.3.1).
//!
//! Sources are an 8x8 RGBA8 texture holding a 0/1 pattern (exact in UNORM8); destinations are
//! cleared blue first, so pixels a blit leaves alone show.

use super::kit::*;
use crate::ir::*;

const W: u32 = 8;
const H: u32 = 8;
const BLUE: [f32; 4] = [0.0, 0.0, 1.0, 1.0];

/// The 0/1 colour of pattern texel `(x, y)`.
fn pattern(x: u32, y: u32) -> [f32; 4] {
    let mut c = bits(((5 * x + 3 * y) % 7) as usize + 1);
    c[3] = 1.0;
    c
}

/// A scene whose texture 0 (RGBA8, 8x8, framebuffer 0 alone) holds the pattern; the default
/// framebuffer (8x8) is cleared blue. The commands leave framebuffer 0 bound.
fn with_pattern(name: &str) -> (Scene, Vec<Command>) {
    let mut s = scene(name, "blit", W, H);
    s.textures.push(texture(Format::Rgba8, W, H, 1));
    s.framebuffers.push(texture_fbo(0, 0));
    let mut c = vec![clear(Some(BLUE), Some(1.0), Some(0))];
    c.extend(draw_pattern(FramebufferRef::Fbo(0), W, H, pattern));
    (s, c)
}

/// Framebuffer `i` of `s`: texture 0's level 0 at COLOR0 beside a 4x4 D24S8 renderbuffer, so
/// the framebuffer is 4x4 (GL 4.6 §9.4.2).
fn with_small_depth(s: &mut Scene, color_texture: u32) -> u32 {
    s.renderbuffers
        .push(renderbuffer(Format::Depth24Stencil8, W / 2, H / 2));
    let r = s.renderbuffers.len() as u32 - 1;
    s.framebuffers.push(fbo(vec![
        (AttachmentPoint::Color(0), tex(color_texture, 0)),
        (AttachmentPoint::DepthStencil, Attachment::Renderbuffer(r)),
    ]));
    s.framebuffers.len() as u32 - 1
}

/// The pattern blitted (NEAREST, `src` to `dst`) from a 4x4 read framebuffer whose colour is
/// 8x8 to the default framebuffer: outside the lower-left 4x4 the colour is still read.
fn read_framebuffer_smaller(what: &str, src: [i32; 4], dst: [i32; 4]) -> Scene {
    let (mut s, mut c) = with_pattern(&format!(
        "blit-read-framebuffer-smaller-than-its-color-{what}"
    ));
    let small = with_small_depth(&mut s, 0);
    c.extend([
        Command::BindReadFramebuffer(FramebufferRef::Fbo(small)),
        Command::BindDrawFramebuffer(FramebufferRef::Default),
        color_blit(src, dst, Filter::Nearest),
        Command::BindFramebuffer(FramebufferRef::Default),
        Command::ReadBack(ReadBuffer::Color),
    ]);
    s.commands = c;
    s
}

/// The pattern blitted 1:1 into texture 1 (8x8, cleared blue) through a draw framebuffer that
/// is 4x4; texture 1 is read back through a framebuffer of its own size.
fn draw_framebuffer_smaller() -> Scene {
    let (mut s, mut c) = with_pattern("blit-draw-framebuffer-smaller-than-its-color");
    s.textures.push(texture(Format::Rgba8, W, H, 1));
    s.framebuffers.push(texture_fbo(1, 0));
    let whole = s.framebuffers.len() as u32 - 1;
    let small = with_small_depth(&mut s, 1);
    c.extend([
        Command::BindFramebuffer(FramebufferRef::Fbo(whole)),
        clear(Some(BLUE), None, None),
        Command::BindReadFramebuffer(FramebufferRef::Fbo(0)),
        Command::BindDrawFramebuffer(FramebufferRef::Fbo(small)),
        color_blit([0, 0, 8, 8], [0, 0, 8, 8], Filter::Nearest),
        Command::BindFramebuffer(FramebufferRef::Fbo(whole)),
    ]);
    c.extend(read_color(ColorBuffer::Attachment(0)));
    s.commands = c;
    s
}

/// The pattern blitted within its own buffer from `src` to the overlapping `dst`; the pixels
/// outside `dst` keep the pattern.
fn overlapping(what: &str, src: [i32; 4], dst: [i32; 4], filter: Filter) -> Scene {
    let (mut s, mut c) = with_pattern(&format!("blit-overlapping-itself-{what}"));
    c.push(color_blit(src, dst, filter));
    c.extend(read_color(ColorBuffer::Attachment(0)));
    s.commands = c;
    s
}

/// The pattern blitted within texture 0 (shifted right 2) through draw buffers 0 and 1 of a
/// framebuffer whose COLOR1 is texture 1 (cleared blue): draw buffer 0 writes texture 1 from the
/// untouched source, draw buffer 1 overlaps. The blit's whole result is undefined (§18.3.1), so
/// texture 1's destination is too, although it overlaps nothing.
fn overlapping_through_two_draw_buffers() -> Scene {
    let (mut s, mut c) = with_pattern("blit-overlapping-itself-every-draw-buffer-undefined");
    s.textures.push(texture(Format::Rgba8, W, H, 1));
    s.framebuffers.push(texture_fbo(1, 0));
    let other = s.framebuffers.len() as u32 - 1;
    s.framebuffers.push(fbo(vec![
        (AttachmentPoint::Color(0), tex(0, 0)),
        (AttachmentPoint::Color(1), tex(1, 0)),
    ]));
    let both = s.framebuffers.len() as u32 - 1;
    c.extend([
        Command::BindFramebuffer(FramebufferRef::Fbo(other)),
        clear(Some(BLUE), None, None),
        Command::BindFramebuffer(FramebufferRef::Fbo(both)),
        Command::ReadBuffer(ColorBuffer::Attachment(0)),
        Command::DrawBuffers(vec![ColorBuffer::Attachment(1), ColorBuffer::Attachment(0)]),
        color_blit([0, 0, 6, 8], [2, 0, 8, 8], Filter::Nearest),
    ]);
    c.extend(read_color(ColorBuffer::Attachment(1)));
    s.commands = c;
    s
}

/// Every scene of the family.
pub fn all() -> Vec<Scene> {
    vec![
        read_framebuffer_smaller("1to1", [0, 0, 8, 8], [0, 0, 8, 8]),
        read_framebuffer_smaller("x-reversed", [8, 0, 0, 8], [0, 0, 8, 8]),
        draw_framebuffer_smaller(),
        overlapping("shift-right-2", [0, 0, 6, 8], [2, 0, 8, 8], Filter::Nearest),
        overlapping(
            "scaled-2x-linear",
            [0, 0, 4, 4],
            [0, 0, 8, 8],
            Filter::Linear,
        ),
        overlapping_through_two_draw_buffers(),
    ]
}
