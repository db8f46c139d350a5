//! LINEAR blits at the edges of what they read (GL 4.6 §18.3.1).
//!
//! - Attachments of different sizes: the region taken from the read framebuffer is "the
//!   intersection of the source buffers being transferred" (for colour, the read buffer alone),
//!   and LINEAR sampling outside the bounds of a source buffer is CLAMP_TO_EDGE; a second,
//!   smaller colour attachment bounds neither. The read buffer is a 4x4 R8 texture written
//!   through a framebuffer of its own (so its texels beyond the 2x2 intersection are defined),
//!   read through a framebuffer whose COLOR1 is a 2x2 R32F texture.
//! - An RGBA8_SNORM source halved onto one row, so every sample point lies exactly between
//!   two rows (weights 1/2), converted to the RGBA8 default framebuffer.
//!
//! Texels are set by scissored clears of exact values (k/255, k/127); the destination is
//! cleared blue before the blit, so pixels a blit leaves alone show.

use super::kit::*;
use crate::ir::*;

/// The default framebuffer's size.
const DW: u32 = 16;
const DH: u32 = 4;
const BLUE: [f32; 4] = [0.0, 0.0, 1.0, 1.0];

/// The R8 level of texel `(x, y)` of the 4x4 source: 16 (4y + x) + 8.
pub fn r8_level(x: u32, y: u32) -> u32 {
    16 * (4 * y + x) + 8
}

/// The RGBA8_SNORM levels of texel `(x, y)` of the 4x4 source, all positive (Mesa stores 0 for
/// a negative clear value, a known bug this scene does not look for).
pub fn snorm_levels(x: u32, y: u32) -> [i32; 4] {
    let (x, y) = (x as i32, y as i32);
    [
        10 + 30 * x + 7 * y,
        100 - 20 * x + 9 * y,
        3 + 40 * y,
        127 - 11 * x - 13 * y,
    ]
}

/// Scissored clears giving each texel of the bound 4x4 framebuffer `color(x, y)`.
fn per_texel_clears(color: impl Fn(u32, u32) -> [f32; 4]) -> Vec<Command> {
    per_texel_clears_of(4, color)
}

/// Scissored clears giving each texel of the bound `n` x `n` framebuffer `color(x, y)`.
fn per_texel_clears_of(n: u32, color: impl Fn(u32, u32) -> [f32; 4]) -> Vec<Command> {
    let mut c = Vec::new();
    for y in 0..n {
        for x in 0..n {
            c.push(scissor(x as i32, y as i32, x as i32 + 1, y as i32 + 1));
            c.push(clear(Some(color(x, y)), None, None));
        }
    }
    c.push(Command::Scissor(None));
    c
}

/// The default framebuffer bound for drawing and cleared blue, after the source is written (a
/// clear of another framebuffer also flushes gl-zink's pending scissored clears of the source,
/// which a blit straight after them reads as 0: not what these scenes look for).
fn blue_default() -> [Command; 2] {
    [
        Command::BindDrawFramebuffer(FramebufferRef::Default),
        clear(Some(BLUE), None, None),
    ]
}

/// The R8 texture 0 (4x4) written through framebuffer 0 (it alone), then bound for reading
/// through framebuffer 1 (it at COLOR0, the 2x2 R32F texture 1 at COLOR1: a 2x2 framebuffer);
/// the default framebuffer is bound for drawing, cleared blue.
fn mixed_size(name: &str) -> (Scene, Vec<Command>) {
    let mut s = scene(name, "blit", DW, DH);
    s.textures.push(texture(Format::R8, 4, 4, 1));
    s.textures.push(texture(Format::R32f, 2, 2, 1));
    s.framebuffers.push(texture_fbo(0, 0));
    s.framebuffers.push(fbo(vec![
        (AttachmentPoint::Color(0), tex(0, 0)),
        (AttachmentPoint::Color(1), tex(1, 0)),
    ]));
    let mut c = vec![Command::BindFramebuffer(FramebufferRef::Fbo(0))];
    c.extend(per_texel_clears(|x, y| {
        [r8_level(x, y) as f32 / 255.0, 0.0, 0.0, 1.0]
    }));
    c.extend(blue_default());
    c.push(Command::BindReadFramebuffer(FramebufferRef::Fbo(1)));
    (s, c)
}

/// A LINEAR colour blit from the mixed-size read framebuffer, `src` to `dst`; the default
/// framebuffer is read back.
fn mixed_size_blit(name: &str, src: [i32; 4], dst: [i32; 4]) -> Scene {
    let (mut s, mut c) = mixed_size(name);
    c.extend([
        color_blit(src, dst, Filter::Linear),
        Command::BindFramebuffer(FramebufferRef::Default),
        Command::ReadBack(ReadBuffer::Color),
    ]);
    s.commands = c;
    s
}

/// The SNORM source (texture 0, RGBA8_SNORM 4x4, its own framebuffer) blitted LINEAR from
/// `[0, 0, 4, 4]` to `[0, 0, 7, 1]` of the default framebuffer: sample rows at v = 2, between
/// rows 1 and 2.
fn snorm_between_rows() -> Scene {
    let mut s = scene("blit-linear-snorm-between-rows", "blit", DW, DH);
    s.textures.push(texture(Format::Rgba8Snorm, 4, 4, 1));
    s.framebuffers.push(texture_fbo(0, 0));
    let mut c = vec![Command::BindFramebuffer(FramebufferRef::Fbo(0))];
    c.extend(per_texel_clears(|x, y| {
        snorm_levels(x, y).map(|k| k as f32 / 127.0)
    }));
    c.extend(blue_default());
    c.extend([
        Command::BindReadFramebuffer(FramebufferRef::Fbo(0)),
        color_blit([0, 0, 4, 4], [0, 0, 7, 1], Filter::Linear),
        Command::BindFramebuffer(FramebufferRef::Default),
        Command::ReadBack(ReadBuffer::Color),
    ]);
    s.commands = c;
    s
}

/// The colour of texel `(x, y)` of the float source: a checkerboard of red (1, 0, 0) and a
/// colour with every channel between 0 and 1.
pub fn checker(x: u32, y: u32) -> [f32; 4] {
    if (x + y).is_multiple_of(2) {
        [1.0, 0.0, 0.0, 1.0]
    } else {
        [0.25 + 0.125 * x as f32, 0.5, 0.75, 1.0]
    }
}

/// An RGBA32F 8x8 [`checker`] (texture 0) blitted LINEAR from `[0, 2, 5, 7]` to `[2, 0, 12, 5]`
/// of an RGBA32F 16x16 (texture 1, cleared blue first), which is read back. x is scaled 2x;
/// y is not, so each row is read at its texel centre, where the exact weight of the next row
/// is 0 (seed 5's gen-5-175: llvmpipe and zink compute the coordinate in floating point and
/// mix in about 2e-7 of it; spec mode said exactly 0).
fn float_exact_centre() -> Scene {
    let mut s = scene(
        "blit-linear-float-unscaled-axis-in-floating-point",
        "blit",
        DW,
        DH,
    );
    s.textures.push(texture(Format::Rgba32f, 8, 8, 1));
    s.textures.push(texture(Format::Rgba32f, 16, 16, 1));
    s.framebuffers.push(texture_fbo(0, 0));
    s.framebuffers.push(texture_fbo(1, 0));
    let mut c = vec![Command::BindFramebuffer(FramebufferRef::Fbo(0))];
    c.extend(per_texel_clears_of(8, checker));
    c.extend([
        Command::BindDrawFramebuffer(FramebufferRef::Fbo(1)),
        clear(Some(BLUE), None, None),
        color_blit([0, 2, 5, 7], [2, 0, 12, 5], Filter::Linear),
        Command::BindFramebuffer(FramebufferRef::Fbo(1)),
        Command::ReadBack(ReadBuffer::Color),
    ]);
    s.commands = c;
    s
}

/// Every scene of the family.
pub fn all() -> Vec<Scene> {
    vec![
        // Inside the 2x2 intersection, scaled 2x2 -> 7x3: the footprint of the last column and
        // row reaches texels 2 of the read buffer, beyond the intersection but inside the
        // buffer (CLAMP_TO_EDGE does not apply; the rectangle clamp is optional).
        mixed_size_blit(
            "blit-linear-mixed-size-attachments",
            [0, 0, 2, 2],
            [0, 0, 7, 3],
        ),
        // Columns 0..2 of all four rows, 2x4 -> 7x4: rows 2 and 3 lie beyond the intersection
        // but inside the read buffer, so those pixels are written too (y unscaled, so Mesa's
        // clip of the source rectangle leaves them exactly as they were: its bug, modelled).
        mixed_size_blit(
            "blit-linear-mixed-size-attachments-past-intersection",
            [0, 0, 2, 4],
            [0, 0, 7, 4],
        ),
        snorm_between_rows(),
        float_exact_centre(),
    ]
}
