//! Motion blur's sample offsets (the IR's `MotionBlur`: `floor_div(v * (2k - (samples - 1)),
//! 2 * (samples - 1))`): with 4 samples the divisor is 6, not a power of two, so a shader that
//! divides through a reciprocal, truncates instead of flooring, or takes `%` of a negative
//! operand (undefined in GLSL 4.60 §5.9) lands a sample on the wrong texel. Velocity (2, -2)
//! makes exact negative multiples (-6 / 6), velocity (3, -1) quotients that floor and truncate
//! apart (-1 / 6, -9 / 6).
//!
//! The colour input's channels are bits of the texel's position (r = x & 1, g = y & 1,
//! b = (x >> 1) & 1, a = (y >> 1) & 1: exact in UNORM8), so every sample position shows in the
//! mean.

use super::kit::*;
use crate::ir::*;

const W: u32 = 8;
const H: u32 = 8;

/// The colour texel at `(x, y)`.
pub fn pattern(x: u32, y: u32) -> [f32; 4] {
    [x & 1, y & 1, (x >> 1) & 1, (y >> 1) & 1].map(|b| b as f32)
}

/// The velocity of the left half (x < 4), then of the right half.
pub const VELOCITIES: [[f32; 2]; 2] = [[2.0, -2.0], [3.0, -1.0]];

fn offsets() -> Scene {
    let mut s = scene("rtt-motion-blur-offsets-divide-by-six", "rtt", W, H);
    s.textures.push(texture(Format::Rgba8, W, H, 1));
    s.textures.push(texture(Format::Rgba16f, W, H, 1));
    s.renderbuffers.push(renderbuffer(Format::Rgba8, W, H));
    s.framebuffers.push(texture_fbo(0, 0));
    s.framebuffers.push(texture_fbo(1, 0));
    s.framebuffers.push(fbo(vec![(
        AttachmentPoint::Color(0),
        Attachment::Renderbuffer(0),
    )]));
    let [[lx, ly], [rx, ry]] = VELOCITIES;
    let mut c = draw_pattern(FramebufferRef::Fbo(0), W, H, pattern);
    c.extend([
        Command::BindFramebuffer(FramebufferRef::Fbo(1)),
        clear(Some([lx, ly, 0.0, 0.0]), None, None),
        scissor(W as i32 / 2, 0, W as i32, H as i32),
        clear(Some([rx, ry, 0.0, 0.0]), None, None),
        Command::Scissor(None),
        Command::BindFramebuffer(FramebufferRef::Fbo(2)),
        clear(Some([0.0, 0.0, 1.0, 1.0]), None, None),
        Command::Draw(Draw {
            vertices: full_viewport(0.5),
            program: Program::MotionBlur(MotionBlur {
                color: 0,
                velocity: 1,
                samples: 4,
            }),
        }),
    ]);
    c.extend(read_color(ColorBuffer::Attachment(0)));
    s.commands = c;
    s
}

/// Every scene of the family.
pub fn all() -> Vec<Scene> {
    vec![offsets()]
}
