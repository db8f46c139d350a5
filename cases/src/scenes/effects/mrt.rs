//! MRT in false colour (lecture 31, "Render Target in Shader"): one pass writes several
//! quantities to several attachments: albedo (RGBA8), "temperature" shown in false colour by
//! a LINEAR lookup into a 4x1 ramp texture (RGBA8), the object id in a false-colour palette
//! (RGBA8) and eye-space depth (R32F, raw). The three false-colour attachments and the ramp
//! (as a legend) are then blitted 1:1 (the ramp scaled) into the quadrants of the default
//! framebuffer.

use glam::{Mat4, Vec3, Vec4};

use super::kit::*;
use crate::ir::*;
use crate::scenes::geometry::{rect_z, Mesh};

/// An object with its temperatures: `(at x = -1, at x = +1)`, linear in between (as a ramp
/// coordinate in [0, 1]).
#[derive(Debug, Clone, PartialEq)]
pub struct Hot {
    pub mesh: Mesh,
    pub albedo: [f32; 4],
    pub temperature: (f32, f32),
}

/// The MRT scene's parameters.
#[derive(Debug, Clone, PartialEq)]
pub struct MrtScene {
    /// The default framebuffer; the MRT framebuffer is half of it.
    pub size: u32,
    pub camera: Camera,
    pub objects: Vec<Hot>,
    /// The colour ramp, cold to hot.
    pub ramp: [[f32; 4]; 4],
    /// False colours of object ids 0, 1, 2, ...; the background is black.
    pub palette: Vec<[f32; 4]>,
    pub sky: [f32; 4],
}

impl Default for MrtScene {
    fn default() -> Self {
        let b = |min: [f32; 3], max: [f32; 3]| Solid::new(min, max, WHITE).mesh();
        MrtScene {
            size: 64,
            camera: Camera {
                eye: Vec3::new(0.0, -4.0, 3.0),
                target: Vec3::new(0.0, 0.0, 0.3),
                fov_y: 50f32.to_radians(),
                near: 1.0,
                far: 12.0,
            },
            objects: vec![
                Hot {
                    mesh: rect_z(-2.0, -1.5, 2.0, 2.0, 0.0),
                    albedo: WHITE,
                    temperature: (0.0, 1.0),
                },
                Hot {
                    mesh: b([-1.4, -0.4, 0.0], [-0.5, 0.5, 0.9]),
                    albedo: RED,
                    temperature: (0.05, 0.05),
                },
                Hot {
                    mesh: b([0.5, -0.2, 0.0], [1.4, 0.7, 0.9]),
                    albedo: GREEN,
                    temperature: (0.95, 0.95),
                },
            ],
            ramp: [BLUE, CYAN, YELLOW, RED],
            palette: vec![MAGENTA, CYAN, YELLOW, WHITE],
            sky: BLUE,
        }
    }
}

impl MrtScene {
    pub fn half(&self) -> u32 {
        self.size / 2
    }

    pub fn view_projection(&self) -> Mat4 {
        self.camera.view_projection()
    }

    /// Vertices with varying 0 = (temperature, 1/2) and varying 1 = (eye depth, 0, 0, 1).
    fn vertices(&self, o: &Hot) -> Vec<Vertex> {
        let mvp = self.view_projection();
        let view = self.camera.view();
        let (t0, t1) = o.temperature;
        o.mesh
            .iter()
            .flat_map(|t| t.iter())
            .map(|p| {
                let s = ((p.x + 1.0) / 2.0).clamp(0.0, 1.0);
                let eye = -(view * p.extend(1.0)).z;
                Vertex {
                    position: (mvp * p.extend(1.0)).to_array(),
                    varyings: vec![
                        [t0 + (t1 - t0) * s, 0.5, 0.0, 0.0],
                        Vec4::new(eye, 0.0, 0.0, 1.0).to_array(),
                    ],
                }
            })
            .collect()
    }

    pub fn scene(&self) -> Scene {
        let (s, h) = (self.size, self.half());
        let mut c = vec![Command::BindFramebuffer(FramebufferRef::Fbo(1))];
        // The ramp texture, one scissored clear per texel.
        for (i, color) in self.ramp.iter().enumerate() {
            c.push(Command::Scissor(Some(Rect {
                x: i as i32,
                y: 0,
                width: 1,
                height: 1,
            })));
            c.push(Command::ClearColorBuffer {
                draw_buffer: 0,
                color: *color,
            });
        }
        c.extend([
            Command::Scissor(None),
            Command::BindFramebuffer(FramebufferRef::Fbo(0)),
            Command::Viewport(Rect {
                x: 0,
                y: 0,
                width: h,
                height: h,
            }),
            Command::DrawBuffers((0..4).map(ColorBuffer::Attachment).collect()),
            Command::Clear(Clear {
                depth: Some(1.0),
                stencil: Some(0),
                ..Clear::default()
            }),
            Command::ClearColorBuffer {
                draw_buffer: 0,
                color: self.sky,
            },
            Command::ClearColorBuffer {
                draw_buffer: 1,
                color: BLACK,
            },
            Command::ClearColorBuffer {
                draw_buffer: 2,
                color: BLACK,
            },
            Command::ClearColorBuffer {
                draw_buffer: 3,
                color: [self.camera.far, 0.0, 0.0, 1.0],
            },
            depth_test(CompareFunc::Less, true),
            cull_back(FrontFace::Ccw),
        ]);
        for (id, o) in self.objects.iter().enumerate() {
            c.push(Command::Draw(Draw {
                vertices: self.vertices(o),
                program: Program::Outputs(vec![
                    Source::Constant(o.albedo),
                    Source::Texture {
                        texture: 0,
                        level: 0,
                        filter: Filter::Linear,
                        coord: 0,
                    },
                    Source::Constant(self.palette[id % self.palette.len()]),
                    Source::Varying(1),
                ]),
            }));
        }
        c.push(Command::ReadBuffer(ColorBuffer::Attachment(3)));
        c.push(Command::ReadBack(ReadBuffer::Color));
        // Display: quadrants albedo (lower left), temperature (lower right), id (upper left),
        // the ramp as a legend (upper right).
        c.extend([
            Command::BindDrawFramebuffer(FramebufferRef::Default),
            Command::Viewport(Rect {
                x: 0,
                y: 0,
                width: s,
                height: s,
            }),
            clear_all(BLACK),
        ]);
        let hi = h as i32;
        for (a, [x, y]) in [(0u8, [0, 0]), (1, [hi, 0]), (2, [0, hi])] {
            c.push(Command::ReadBuffer(ColorBuffer::Attachment(a)));
            c.push(color_blit(
                [0, 0, hi, hi],
                [x, y, x + hi, y + hi],
                Filter::Nearest,
            ));
        }
        c.extend([
            Command::BindReadFramebuffer(FramebufferRef::Fbo(1)),
            color_blit([0, 0, 4, 1], [hi, hi, 2 * hi, 2 * hi], Filter::Nearest),
            Command::BindReadFramebuffer(FramebufferRef::Default),
            Command::ReadBack(ReadBuffer::Color),
        ]);
        let mut sc = scene("effect-mrt-false-colour", "effect-mrt-false-colour", s, c);
        sc.textures = vec![texture(Format::Rgba8, 4, 1)];
        sc.renderbuffers = vec![
            renderbuffer(Format::Rgba8, h, h),
            renderbuffer(Format::Rgba8, h, h),
            renderbuffer(Format::Rgba8, h, h),
            renderbuffer(Format::R32f, h, h),
            renderbuffer(Format::Depth24Stencil8, h, h),
        ];
        sc.framebuffers = vec![
            Framebuffer {
                attachments: vec![
                    (AttachmentPoint::Color(0), Attachment::Renderbuffer(0)),
                    (AttachmentPoint::Color(1), Attachment::Renderbuffer(1)),
                    (AttachmentPoint::Color(2), Attachment::Renderbuffer(2)),
                    (AttachmentPoint::Color(3), Attachment::Renderbuffer(3)),
                    (AttachmentPoint::DepthStencil, Attachment::Renderbuffer(4)),
                ],
            },
            texture_fbo(0, 0),
        ];
        sc
    }

    pub fn scenes(&self) -> Vec<Scene> {
        vec![self.scene()]
    }
}
