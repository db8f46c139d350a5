//! Motion blur from a velocity buffer (lecture 31, "Post-processing FX"): one pass writes
//! colour (location 0, RGBA8) and screen-space velocity in pixels per frame (location 1, a
//! float texture; a constant per object) as MRT; the second runs the IR's `Program::MotionBlur`,
//! averaging samples along each pixel's velocity.

use glam::Vec3;

use super::kit::*;
use crate::ir::*;
use crate::scenes::geometry::{rect_z, to_clip};

/// An object and its screen-space velocity (pixels per frame, x right, y up).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Moving {
    pub solid: Solid,
    pub velocity: [f32; 2],
}

/// The motion-blur scenes' parameters.
#[derive(Debug, Clone, PartialEq)]
pub struct MotionBlurScene {
    pub size: u32,
    pub camera: Camera,
    pub ground: [f32; 4],
    pub ground_color: [f32; 4],
    pub objects: Vec<Moving>,
    pub sky: [f32; 4],
    pub samples: u32,
    /// RGBA16F or RGBA32F.
    pub velocity_format: Format,
}

impl Default for MotionBlurScene {
    fn default() -> Self {
        MotionBlurScene {
            size: 64,
            camera: Camera {
                eye: Vec3::new(0.0, -4.0, 3.5),
                target: Vec3::new(0.0, 0.2, 0.3),
                fov_y: 50f32.to_radians(),
                near: 1.0,
                far: 12.0,
            },
            ground: [-2.0, -1.5, 2.0, 2.0],
            ground_color: WHITE,
            objects: vec![
                Moving {
                    solid: Solid::new([-1.4, -0.5, 0.0], [-0.6, 0.3, 0.8], RED),
                    velocity: [8.0, 0.0],
                },
                Moving {
                    solid: Solid::new([0.4, 0.2, 0.3], [1.2, 1.0, 1.1], YELLOW),
                    velocity: [-4.0, 6.0],
                },
            ],
            sky: BLUE,
            samples: 5,
            velocity_format: Format::Rgba16f,
        }
    }
}

impl MotionBlurScene {
    pub fn scene(&self) -> Scene {
        let s = self.size;
        let vp = self.camera.view_projection();
        let [x0, y0, x1, y1] = self.ground;
        let still = Source::Constant([0.0; 4]);
        let mut c = mrt_pass([self.sky, [0.0; 4]]);
        c.extend([Command::Draw(Draw {
            vertices: to_clip(&rect_z(x0, y0, x1, y1, 0.0), vp),
            program: Program::Outputs(vec![Source::Constant(self.ground_color), still]),
        })]);
        for o in &self.objects {
            let [vx, vy] = o.velocity;
            c.push(o.solid.draw_mrt(vp, Source::Constant([vx, vy, 0.0, 0.0])));
        }
        c.extend([
            Command::ReadBuffer(ColorBuffer::Attachment(0)),
            Command::ReadBack(ReadBuffer::Color),
            Command::ReadBuffer(ColorBuffer::Attachment(1)),
            Command::ReadBack(ReadBuffer::Color),
            Command::BindFramebuffer(FramebufferRef::Default),
            clear_all(BLACK),
            no_depth(),
            Command::Raster(RasterState::default()),
            Command::Draw(Draw {
                vertices: full_screen(),
                program: Program::MotionBlur(MotionBlur {
                    color: 0,
                    velocity: 1,
                    samples: self.samples,
                }),
            }),
            Command::ReadBack(ReadBuffer::Color),
        ]);
        let name = match self.velocity_format {
            Format::Rgba16f => "effect-motion-blur-rgba16f",
            _ => "effect-motion-blur-rgba32f",
        };
        let mut sc = scene(name, "effect-motion-blur", s, c);
        sc.textures = vec![
            texture(Format::Rgba8, s, s),
            texture(self.velocity_format, s, s),
        ];
        sc.renderbuffers = vec![renderbuffer(Format::Depth24Stencil8, s, s)];
        sc.framebuffers = vec![Framebuffer {
            attachments: vec![
                (AttachmentPoint::Color(0), tex(0, 0)),
                (AttachmentPoint::Color(1), tex(1, 0)),
                (AttachmentPoint::DepthStencil, Attachment::Renderbuffer(0)),
            ],
        }];
        sc
    }

    pub fn scenes(&self) -> Vec<Scene> {
        let f32 = MotionBlurScene {
            velocity_format: Format::Rgba32f,
            ..self.clone()
        };
        vec![self.scene(), f32.scene()]
    }
}
