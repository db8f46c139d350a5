//! Depth-texture reads in a program (GL 4.6 §2.3.5.1, §2.3.4.1): a D24 texel reaches the
//! shader as `raw / (2^24 - 1)` to floating-point accuracy only, so the depth-of-field program,
//! which floors a product of it, may pick either radius where that product crosses an integer.
//!
//! The colour input is a pattern of 0s and 1s (exact in UNORM8), so the box means of different
//! radii differ; the depth input is cleared (no draw), left half 0.25 (radius decided), right
//! half 0.375: raw 6291456, whose binary32 readings 0.37500003 (the correctly rounded quotient)
//! and 0.37500006 (gallivm's `raw * fl(1 / (2^24 - 1))`) give radii 1 and 2 at
//! `radius_per_depth` 5.3333325.

use super::kit::*;
use crate::ir::*;

const W: u32 = 8;
const H: u32 = 8;

/// Where the product `0.375... * radius_per_depth` lies between two binary32 readings of raw
/// 6291456 (module docs).
pub const RADIUS_PER_DEPTH: f32 = 5.333_332_5;

/// The 0/1 colour of pattern texel `(x, y)`.
fn pattern(x: u32, y: u32) -> [f32; 4] {
    let mut c = bits(((x + 3 * y) % 15) as usize);
    c[3] = 1.0;
    c
}

/// Depth of field (radius up to 2) over the pattern and a D24S8 depth texture.
fn dof_d24_radius_boundary() -> Scene {
    let mut s = scene("rtt-dof-d24-radius-at-a-binary32-boundary", "rtt", W, H);
    s.textures.push(texture(Format::Rgba8, W, H, 1));
    s.textures.push(texture(Format::Depth24Stencil8, W, H, 1));
    s.renderbuffers.push(renderbuffer(Format::Rgba8, W, H));
    s.renderbuffers.push(renderbuffer(Format::Rgba8, W, H));
    s.framebuffers.push(texture_fbo(0, 0));
    s.framebuffers.push(fbo(vec![
        (AttachmentPoint::Color(0), Attachment::Renderbuffer(0)),
        (AttachmentPoint::DepthStencil, tex(1, 0)),
    ]));
    s.framebuffers.push(fbo(vec![(
        AttachmentPoint::Color(0),
        Attachment::Renderbuffer(1),
    )]));
    let mut c = draw_pattern(FramebufferRef::Fbo(0), W, H, pattern);
    c.extend([
        Command::BindFramebuffer(FramebufferRef::Fbo(1)),
        clear(Some([0.0; 4]), Some(0.375), Some(0)),
        scissor(0, 0, W as i32 / 2, H as i32),
        clear(None, Some(0.25), None),
        Command::Scissor(None),
        Command::BindFramebuffer(FramebufferRef::Fbo(2)),
        clear(Some([0.0, 0.0, 1.0, 1.0]), None, None),
        Command::Draw(Draw {
            vertices: full_viewport(0.5),
            program: Program::DepthOfField(DepthOfField {
                color: 0,
                depth: 1,
                focal_depth: 0.0,
                radius_per_depth: RADIUS_PER_DEPTH,
                max_radius: 2,
            }),
        }),
    ]);
    c.extend(read_color(ColorBuffer::Attachment(0)));
    s.commands = c;
    s
}

/// Every scene of the family.
pub fn all() -> Vec<Scene> {
    vec![dof_d24_radius_boundary()]
}
