//! Shared pieces of the effect scenes: cameras, coloured boxes, full-screen passes and the few
//! state commands every effect repeats. The builders the conformance families have too come from
//! their kit and are re-exported here.

use glam::{Mat4, Vec3, Vec4};

pub use crate::conformance::kit::{
    blend_all, blend_off, color_blit, depth_test, flat, outputs, renderbuffer, stencil_both, tex,
    texture_fbo,
};
use crate::conformance::kit::{clear, full_viewport_uv, scene_with, texture_lookup};
use crate::ir::*;
use crate::scenes::geometry::{cuboid, to_clip, Mesh};

/// Colours whose channels are 0 or 1: the only values GL 4.6 §2.3.5.2 converts to UNORM8
/// exactly, so that the effects' determined pixels are single values.
pub const BLACK: [f32; 4] = [0.0, 0.0, 0.0, 1.0];
pub const WHITE: [f32; 4] = [1.0, 1.0, 1.0, 1.0];
pub const RED: [f32; 4] = [1.0, 0.0, 0.0, 1.0];
pub const GREEN: [f32; 4] = [0.0, 1.0, 0.0, 1.0];
pub const BLUE: [f32; 4] = [0.0, 0.0, 1.0, 1.0];
pub const YELLOW: [f32; 4] = [1.0, 1.0, 0.0, 1.0];
pub const CYAN: [f32; 4] = [0.0, 1.0, 1.0, 1.0];
pub const MAGENTA: [f32; 4] = [1.0, 0.0, 1.0, 1.0];

/// A perspective camera in a z-up world, depth mapped to [0, 1] (glClipControl ZERO_TO_ONE).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Camera {
    pub eye: Vec3,
    pub target: Vec3,
    /// Vertical field of view in radians.
    pub fov_y: f32,
    pub near: f32,
    pub far: f32,
}

impl Camera {
    /// World to view space.
    pub fn view(&self) -> Mat4 {
        let forward = (self.target - self.eye).normalize();
        // Looking straight down, +y is up on screen; otherwise +z is.
        let up = if forward.cross(Vec3::Z).length() < 1e-6 {
            Vec3::Y
        } else {
            Vec3::Z
        };
        Mat4::look_at_rh(self.eye, self.target, up)
    }

    /// View to clip space (square framebuffers).
    pub fn projection(&self) -> Mat4 {
        Mat4::perspective_rh(self.fov_y, 1.0, self.near, self.far)
    }

    pub fn view_projection(&self) -> Mat4 {
        self.projection() * self.view()
    }
}

/// An orthographic camera looking straight down -z, spanning `[-half, half]^2` in x and y;
/// window depth is linear in height: z = top + 0.5 maps to 0 and z = -1 to 1.
pub fn top_down(half: f32, top: f32) -> Mat4 {
    let eye = Vec3::new(0.0, 0.0, top + 1.0);
    Mat4::orthographic_rh(-half, half, -half, half, 0.5, top + 2.0)
        * Mat4::look_at_rh(eye, Vec3::ZERO, Vec3::Y)
}

/// An axis-aligned box of one colour.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Solid {
    pub min: Vec3,
    pub max: Vec3,
    pub color: [f32; 4],
}

impl Solid {
    pub fn new(min: [f32; 3], max: [f32; 3], color: [f32; 4]) -> Solid {
        Solid {
            min: Vec3::from(min),
            max: Vec3::from(max),
            color,
        }
    }

    pub fn mesh(&self) -> Mesh {
        cuboid(self.min, self.max)
    }

    /// The eight corners, for projecting the box's outline.
    pub fn corners(&self) -> [Vec3; 8] {
        let (a, b) = (self.min, self.max);
        [0, 1, 2, 3, 4, 5, 6, 7].map(|i| {
            Vec3::new(
                if i & 1 == 0 { a.x } else { b.x },
                if i & 2 == 0 { a.y } else { b.y },
                if i & 4 == 0 { a.z } else { b.z },
            )
        })
    }

    /// The box drawn flat in its colour through `mvp`.
    pub fn draw(&self, mvp: Mat4) -> Command {
        flat(to_clip(&self.mesh(), mvp), self.color)
    }

    /// The box drawn through `mvp` with two outputs (MRT): its colour and `second`.
    pub fn draw_mrt(&self, mvp: Mat4, second: Source) -> Command {
        outputs(
            to_clip(&self.mesh(), mvp),
            vec![Source::Constant(self.color), second],
        )
    }
}

/// The full-screen quad at depth 0.5 with varying 0 = texture coordinates (s, t) in [0, 1]
/// (the kit's [`full_viewport_uv`]).
pub fn full_screen() -> Vec<Vertex> {
    full_viewport_uv(0.5)
}

/// The full-screen quad sampling `texture` (level 0, NEAREST: each pixel its own texel).
pub fn copy_texture(texture: u32) -> Command {
    outputs(
        full_screen(),
        vec![texture_lookup(texture, 0, Filter::Nearest)],
    )
}

/// The opening of a two-target pass into FBO 0: bind it, draw to COLOR_ATTACHMENT0 and 1,
/// clear depth (to 1) and stencil (to 0), clear each colour buffer to its own value, then the
/// LESS depth test and back-face culling of counter-clockwise geometry.
pub fn mrt_pass(colors: [[f32; 4]; 2]) -> Vec<Command> {
    vec![
        Command::BindFramebuffer(FramebufferRef::Fbo(0)),
        Command::DrawBuffers(vec![ColorBuffer::Attachment(0), ColorBuffer::Attachment(1)]),
        clear(None, Some(1.0), Some(0)),
        Command::ClearColorBuffer {
            draw_buffer: 0,
            color: colors[0],
        },
        Command::ClearColorBuffer {
            draw_buffer: 1,
            color: colors[1],
        },
        depth_test(CompareFunc::Less, true),
        cull_back(FrontFace::Ccw),
    ]
}

/// Clears colour, depth (to 1) and stencil (to 0).
pub fn clear_all(color: [f32; 4]) -> Command {
    clear(Some(color), Some(1.0), Some(0))
}

/// The depth test disabled (GL then writes no depth either).
pub fn no_depth() -> Command {
    Command::Depth(DepthState::default())
}

pub fn no_stencil() -> Command {
    Command::Stencil(StencilState::default())
}

/// Blending "over": FUNC_ADD of SRC_ALPHA and ONE_MINUS_SRC_ALPHA, for colour and alpha.
pub fn alpha_blend() -> Command {
    blend_all(
        BlendEquation::Add,
        BlendFactor::SrcAlpha,
        BlendFactor::OneMinusSrcAlpha,
    )
}

/// Back-face culling with the given front face.
pub fn cull_back(front_face: FrontFace) -> Command {
    Command::Raster(RasterState {
        cull: Some(CullFace::Back),
        front_face,
    })
}

/// A `size` x `size` scene running `commands`, no objects yet.
pub fn scene(name: &str, group: &str, size: u32, commands: Vec<Command>) -> Scene {
    scene_with(name, group, size, size, commands)
}

/// A single-level texture of `format`, `width` x `height`.
pub fn texture(format: Format, width: u32, height: u32) -> Texture {
    crate::conformance::kit::texture(format, width, height, 1)
}

/// The blit of a whole `w` x `h` colour buffer onto the same rectangle.
pub fn blit_color(w: u32, h: u32) -> Command {
    let r = [0, 0, w as i32, h as i32];
    color_blit(r, r, Filter::Nearest)
}

/// Window position of a world point under `mvp` on a `size` x `size` viewport (pixels, y up).
pub fn window(mvp: Mat4, p: Vec3, size: u32) -> Vec3 {
    let c: Vec4 = mvp * p.extend(1.0);
    let n = c.truncate() / c.w;
    Vec3::new(
        (n.x + 1.0) * size as f32 / 2.0,
        (n.y + 1.0) * size as f32 / 2.0,
        n.z,
    )
}
