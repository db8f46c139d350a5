//! Blits (lecture 31, "Framebuffer Blitting Example"): a scene rendered with MRT into an FBO
//! (two RGBA8 colour renderbuffers, D24S8 with object ids in the stencil), then copied to the
//! default framebuffer: attachment 1 as the lecture does (read buffer COLOR_ATTACHMENT1),
//! scaled 2x NEAREST and LINEAR, reversed, and depth and stencil. Each scene also reads the
//! FBO's source buffers back, so a test compares source and destination texel by texel.

use glam::Vec3;

use super::kit::*;
use crate::ir::*;
use crate::scenes::geometry::{rect_z, to_clip};

/// Which blit a scene ends with.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BlitKind {
    /// COLOR_ATTACHMENT1, 1:1.
    Attachment1,
    /// The lower-left quarter of attachment 0 scaled 2x.
    Scaled(Filter),
    /// Attachment 0 with both axes flipped.
    Reversed,
    /// Depth and stencil, 1:1, NEAREST.
    DepthStencil,
}

/// The blit scenes' parameters.
#[derive(Debug, Clone, PartialEq)]
pub struct BlitScene {
    pub size: u32,
    pub camera: Camera,
    pub ground: [f32; 4],
    /// Ground colours in attachments 0 and 1.
    pub ground_colors: [[f32; 4]; 2],
    /// Boxes with their attachment-1 colour; their stencil id is their index + 2 (ground: 1).
    pub boxes: Vec<(Solid, [f32; 4])>,
    pub sky: [[f32; 4]; 2],
}

impl Default for BlitScene {
    fn default() -> Self {
        BlitScene {
            size: 32,
            camera: Camera {
                eye: Vec3::new(0.5, -4.0, 3.0),
                target: Vec3::new(0.0, 0.0, 0.4),
                fov_y: 50f32.to_radians(),
                near: 1.0,
                far: 12.0,
            },
            ground: [-2.0, -1.5, 2.0, 2.0],
            ground_colors: [WHITE, BLACK],
            boxes: vec![
                (Solid::new([-1.3, -0.5, 0.0], [-0.4, 0.4, 0.9], RED), CYAN),
                (Solid::new([0.3, 0.0, 0.0], [1.2, 0.9, 1.3], GREEN), MAGENTA),
            ],
            sky: [BLUE, YELLOW],
        }
    }
}

impl BlitScene {
    /// The FBO pass: both attachments, stencil REPLACE with each object's id.
    fn render(&self) -> Vec<Command> {
        let vp = self.camera.view_projection();
        let [x0, y0, x1, y1] = self.ground;
        let id = |reference: i32| {
            stencil_both(StencilFace {
                func: CompareFunc::Always,
                reference,
                dppass: StencilOp::Replace,
                ..StencilFace::default()
            })
        };
        let mut c = mrt_pass(self.sky);
        c.extend([
            id(1),
            Command::Draw(Draw {
                vertices: to_clip(&rect_z(x0, y0, x1, y1, 0.0), vp),
                program: Program::Outputs(vec![
                    Source::Constant(self.ground_colors[0]),
                    Source::Constant(self.ground_colors[1]),
                ]),
            }),
        ]);
        for (i, (b, second)) in self.boxes.iter().enumerate() {
            c.push(id(i as i32 + 2));
            c.push(b.draw_mrt(vp, Source::Constant(*second)));
        }
        c.push(no_stencil());
        c
    }

    pub fn scene(&self, kind: BlitKind) -> Scene {
        let s = self.size as i32;
        let mut c = self.render();
        let color = BlitMask {
            color: true,
            ..BlitMask::default()
        };
        let (name, source, blit) = match kind {
            BlitKind::Attachment1 => (
                "effect-blit-attachment1",
                Some(1),
                Blit {
                    src: [0, 0, s, s],
                    dst: [0, 0, s, s],
                    mask: color,
                    filter: Filter::Nearest,
                },
            ),
            BlitKind::Scaled(filter) => (
                match filter {
                    Filter::Nearest => "effect-blit-scaled-nearest",
                    Filter::Linear => "effect-blit-scaled-linear",
                },
                Some(0),
                Blit {
                    src: [0, 0, s / 2, s / 2],
                    dst: [0, 0, s, s],
                    mask: color,
                    filter,
                },
            ),
            BlitKind::Reversed => (
                "effect-blit-reversed",
                Some(0),
                Blit {
                    src: [0, 0, s, s],
                    dst: [s, s, 0, 0],
                    mask: color,
                    filter: Filter::Nearest,
                },
            ),
            BlitKind::DepthStencil => (
                "effect-blit-depth-stencil",
                None,
                Blit {
                    src: [0, 0, s, s],
                    dst: [0, 0, s, s],
                    mask: BlitMask {
                        color: false,
                        depth: true,
                        stencil: true,
                    },
                    filter: Filter::Nearest,
                },
            ),
        };
        // The sources, read back from the FBO.
        match source {
            Some(a) => {
                c.push(Command::ReadBuffer(ColorBuffer::Attachment(a)));
                c.push(Command::ReadBack(ReadBuffer::Color));
            }
            None => {
                c.push(Command::ReadBack(ReadBuffer::Depth));
                c.push(Command::ReadBack(ReadBuffer::Stencil));
            }
        }
        c.extend([
            Command::BindDrawFramebuffer(FramebufferRef::Default),
            Command::Clear(Clear {
                color: Some(BLACK),
                depth: Some(0.5),
                stencil: Some(255),
            }),
            Command::Blit(blit),
            Command::BindReadFramebuffer(FramebufferRef::Default),
        ]);
        match source {
            Some(_) => c.push(Command::ReadBack(ReadBuffer::Color)),
            None => {
                c.push(Command::ReadBack(ReadBuffer::Depth));
                c.push(Command::ReadBack(ReadBuffer::Stencil));
            }
        }
        let mut sc = scene(name, "effect-blit", self.size, c);
        let u = self.size;
        sc.renderbuffers = vec![
            renderbuffer(Format::Rgba8, u, u),
            renderbuffer(Format::Rgba8, u, u),
            renderbuffer(Format::Depth24Stencil8, u, u),
        ];
        sc.framebuffers = vec![Framebuffer {
            attachments: vec![
                (AttachmentPoint::Color(0), Attachment::Renderbuffer(0)),
                (AttachmentPoint::Color(1), Attachment::Renderbuffer(1)),
                (AttachmentPoint::DepthStencil, Attachment::Renderbuffer(2)),
            ],
        }];
        sc
    }

    pub fn scenes(&self) -> Vec<Scene> {
        [
            BlitKind::Attachment1,
            BlitKind::Scaled(Filter::Nearest),
            BlitKind::Scaled(Filter::Linear),
            BlitKind::Reversed,
            BlitKind::DepthStencil,
        ]
        .into_iter()
        .map(|k| self.scene(k))
        .collect()
    }
}
