//! An FBO as accumulation buffer (lecture 31, "Using FBO as Accumulation Buffer"): each of N
//! frames is rendered into an RGBA8 texture, then added into a float accumulation buffer
//! (RGB32F as the lecture has it, or RGBA32F) by a full-screen quad textured with the frame,
//! blended CONSTANT_ALPHA, ONE, FUNC_ADD with the blend colour's alpha the frame's weight 1/N;
//! at the end the accumulation buffer is blitted to the default framebuffer.
//!
//! The lecture keeps both images in one FBO and samples attachment 0 while drawing into
//! attachment 1: a rendering feedback loop (GL 4.6 §9.3.1, undefined; the oracle lints
//! FeedbackLoop). The portable variant puts the frame in its own FBO.

use glam::Vec3;

use super::kit::*;
use crate::ir::*;
use crate::scenes::geometry::{rect_z, to_clip};

/// What changes from frame to frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Motion {
    /// Motion blur: the moving box is displaced by `k * step` in frame k.
    Translate(Vec3),
    /// Depth of field: the eye moves on a circle of this radius around its position, always
    /// looking at the camera's target (the focal point).
    Aperture(f32),
}

/// The accumulation scenes' parameters.
#[derive(Debug, Clone, PartialEq)]
pub struct AccumulationScene {
    pub size: u32,
    pub frames: u32,
    pub camera: Camera,
    pub ground: [f32; 4],
    pub ground_color: [f32; 4],
    /// The box that moves (motion blur) and the ones that stay.
    pub moving: Solid,
    pub still: Vec<Solid>,
    pub motion: Motion,
    pub sky: [f32; 4],
    /// RGB32F (the lecture's) or RGBA32F.
    pub accumulation_format: Format,
}

impl Default for AccumulationScene {
    fn default() -> Self {
        AccumulationScene {
            size: 32,
            frames: 4,
            camera: Camera {
                eye: Vec3::new(0.0, -4.0, 3.0),
                target: Vec3::new(0.0, 0.0, 0.4),
                fov_y: 50f32.to_radians(),
                near: 1.0,
                far: 12.0,
            },
            ground: [-2.0, -1.5, 2.0, 2.0],
            ground_color: WHITE,
            moving: Solid::new([-1.2, -0.6, 0.2], [-0.6, 0.0, 0.8], RED),
            still: vec![
                Solid::new([0.3, 0.6, 0.0], [1.1, 1.4, 1.0], GREEN),
                Solid::new([-0.3, -0.3, 0.0], [0.3, 0.3, 0.6], YELLOW),
            ],
            motion: Motion::Translate(Vec3::new(0.5, 0.0, 0.0)),
            sky: BLUE,
            accumulation_format: Format::Rgb32f,
        }
    }
}

impl AccumulationScene {
    /// The weight of each frame, 1/N.
    pub fn weight(&self) -> f32 {
        1.0 / self.frames as f32
    }

    /// The camera of frame `k`.
    pub fn camera_of(&self, k: u32) -> Camera {
        match self.motion {
            Motion::Translate(_) => self.camera,
            Motion::Aperture(r) => {
                let a = std::f32::consts::TAU * k as f32 / self.frames as f32;
                let forward = (self.camera.target - self.camera.eye).normalize();
                let right = forward.cross(Vec3::Z).normalize();
                let up = right.cross(forward);
                Camera {
                    eye: self.camera.eye + r * (a.cos() * right + a.sin() * up),
                    ..self.camera
                }
            }
        }
    }

    /// The moving box in frame `k`.
    pub fn moving_of(&self, k: u32) -> Solid {
        match self.motion {
            Motion::Translate(step) => Solid {
                min: self.moving.min + step * k as f32,
                max: self.moving.max + step * k as f32,
                ..self.moving
            },
            Motion::Aperture(_) => self.moving,
        }
    }

    /// Frame `k` into the bound framebuffer.
    fn frame(&self, k: u32) -> Vec<Command> {
        let vp = self.camera_of(k).view_projection();
        let [x0, y0, x1, y1] = self.ground;
        let mut c = vec![
            clear_all(self.sky),
            blend_off(),
            depth_test(CompareFunc::Less, true),
            cull_back(FrontFace::Ccw),
            flat(to_clip(&rect_z(x0, y0, x1, y1, 0.0), vp), self.ground_color),
            self.moving_of(k).draw(vp),
        ];
        c.extend(self.still.iter().map(|b| b.draw(vp)));
        c
    }

    /// The frame added into the accumulation buffer with weight 1/N.
    fn accumulate(&self) -> Vec<Command> {
        vec![
            no_depth(),
            Command::Raster(RasterState::default()),
            blend_all(
                BlendEquation::Add,
                BlendFactor::ConstantAlpha,
                BlendFactor::One,
            ),
            Command::BlendColor([0.0, 0.0, 0.0, self.weight()]),
            copy_texture(0),
            blend_off(),
        ]
    }

    fn objects(&self, sc: &mut Scene) {
        let s = self.size;
        sc.textures = vec![texture(Format::Rgba8, s, s)];
        sc.renderbuffers = vec![
            renderbuffer(self.accumulation_format, s, s),
            renderbuffer(Format::Depth24Stencil8, s, s),
        ];
    }

    fn suffix(&self) -> String {
        let m = match self.motion {
            Motion::Translate(_) => "motion-blur",
            Motion::Aperture(_) => "depth-of-field",
        };
        let f = match self.accumulation_format {
            Format::Rgb32f => "rgb32f",
            Format::Rgba32f => "rgba32f",
            _ => "float",
        };
        format!("{m}-{f}")
    }

    /// The end of both variants: the accumulation buffer read back, blitted to the default
    /// framebuffer and that read back. The read framebuffer is bound with its read buffer set.
    fn display(&self) -> Vec<Command> {
        vec![
            Command::ReadBack(ReadBuffer::Color),
            Command::BindDrawFramebuffer(FramebufferRef::Default),
            Command::Clear(Clear {
                color: Some(BLACK),
                ..Clear::default()
            }),
            blit_color(self.size, self.size),
            Command::BindReadFramebuffer(FramebufferRef::Default),
            Command::ReadBack(ReadBuffer::Color),
        ]
    }

    /// The lecture's layout: frame at COLOR_ATTACHMENT0, accumulation at COLOR_ATTACHMENT1 of
    /// one FBO (a feedback loop: its verdict means nothing, the lint is the point).
    pub fn lecture_scene(&self) -> Scene {
        let mut c = vec![
            Command::BindFramebuffer(FramebufferRef::Fbo(0)),
            Command::DrawBuffers(vec![ColorBuffer::Attachment(1)]),
            Command::Clear(Clear {
                color: Some([0.0; 4]),
                ..Clear::default()
            }),
        ];
        for k in 0..self.frames {
            c.push(Command::DrawBuffers(vec![ColorBuffer::Attachment(0)]));
            c.extend(self.frame(k));
            c.push(Command::DrawBuffers(vec![ColorBuffer::Attachment(1)]));
            c.extend(self.accumulate());
        }
        c.push(Command::ReadBuffer(ColorBuffer::Attachment(1)));
        c.extend(self.display());
        let name = format!("effect-accumulation-lecture-{}", self.suffix());
        let mut sc = scene(&name, "effect-accumulation", self.size, c);
        self.objects(&mut sc);
        sc.framebuffers = vec![Framebuffer {
            attachments: vec![
                (AttachmentPoint::Color(0), tex(0, 0)),
                (AttachmentPoint::Color(1), Attachment::Renderbuffer(0)),
                (AttachmentPoint::DepthStencil, Attachment::Renderbuffer(1)),
            ],
        }];
        sc
    }

    /// Portable: the frame in FBO 0, the accumulation buffer alone in FBO 1.
    pub fn portable_scene(&self) -> Scene {
        let mut c = vec![
            Command::BindFramebuffer(FramebufferRef::Fbo(1)),
            Command::Clear(Clear {
                color: Some([0.0; 4]),
                ..Clear::default()
            }),
        ];
        for k in 0..self.frames {
            c.push(Command::BindFramebuffer(FramebufferRef::Fbo(0)));
            c.extend(self.frame(k));
            c.push(Command::BindFramebuffer(FramebufferRef::Fbo(1)));
            c.extend(self.accumulate());
        }
        c.extend(self.display());
        let name = format!("effect-accumulation-{}", self.suffix());
        let mut sc = scene(&name, "effect-accumulation", self.size, c);
        self.objects(&mut sc);
        sc.framebuffers = vec![
            Framebuffer {
                attachments: vec![
                    (AttachmentPoint::Color(0), tex(0, 0)),
                    (AttachmentPoint::DepthStencil, Attachment::Renderbuffer(1)),
                ],
            },
            Framebuffer {
                attachments: vec![(AttachmentPoint::Color(0), Attachment::Renderbuffer(0))],
            },
        ];
        sc
    }

    /// The lecture's feedback-loop scene and the portable variants: motion blur and depth of
    /// field, each with an RGB32F and an RGBA32F accumulation buffer.
    pub fn scenes(&self) -> Vec<Scene> {
        let dof = AccumulationScene {
            motion: Motion::Aperture(0.4),
            ..self.clone()
        };
        let rgba = |s: &AccumulationScene| AccumulationScene {
            accumulation_format: Format::Rgba32f,
            ..s.clone()
        };
        vec![
            self.lecture_scene(),
            self.portable_scene(),
            rgba(self).portable_scene(),
            dof.portable_scene(),
            rgba(&dof).portable_scene(),
        ]
    }
}
