//! Planar reflections (lecture 31, "Rendering Planar Reflections"), both methods, in a room
//! whose back wall holds a mirror in the plane z = 0, seen head-on by the camera.
//!
//! (a) Stencil: the mirror into the stencil buffer; the model scaled (1, 1, -1) (`mirror_z`)
//! with clockwise front faces (the reflection flips winding) masked by the stencil; the mirror
//! blended semi-transparently; the model unreflected.
//! (b) Render to texture: the model seen from the reflected camera (view * mirror_z) into an
//! FBO (RGBA8 texture + D24S8 renderbuffer), then the mirror textured with it, its texture
//! coordinates the mirror's projected screen position. The camera looks along -z, so every
//! point of the mirror has the same clip w and the perspective-correct varying equals the
//! screen position: each mirror pixel reads its own texel.
//!
//! Both scenes read the colour buffer back twice: before the tint (where the two methods must
//! agree exactly) and at the end.

use glam::{Mat4, Vec3};

use super::kit::*;
use crate::ir::*;
use crate::scenes::geometry::{mirror_z, quad, rect_z, to_clip, Mesh};

/// The reflection scenes' parameters.
#[derive(Debug, Clone, PartialEq)]
pub struct ReflectionScene {
    pub size: u32,
    pub camera: Camera,
    /// The mirror rectangle [x0, y0, x1, y1] in the plane z = 0, facing +z.
    pub mirror: [f32; 4],
    /// The floor: y = `floor_y`, x in [-half, half], z in [0, depth].
    pub floor_y: f32,
    pub floor_half: f32,
    pub floor_depth: f32,
    pub floor_color: [f32; 4],
    pub boxes: Vec<Solid>,
    pub background: [f32; 4],
    /// The mirror's tint, blended with SRC_ALPHA, ONE_MINUS_SRC_ALPHA.
    pub tint: [f32; 4],
}

impl Default for ReflectionScene {
    fn default() -> Self {
        ReflectionScene {
            size: 64,
            camera: Camera {
                eye: Vec3::new(0.0, 0.2, 4.0),
                target: Vec3::new(0.0, 0.2, 0.0),
                fov_y: 60f32.to_radians(),
                near: 1.0,
                far: 10.0,
            },
            mirror: [-1.2, -1.0, 1.2, 1.2],
            floor_y: -1.0,
            floor_half: 1.2,
            floor_depth: 1.8,
            floor_color: WHITE,
            boxes: vec![
                Solid::new([-0.95, -1.0, 0.5], [-0.3, -0.1, 1.2], RED),
                Solid::new([0.2, -1.0, 0.3], [0.85, 0.3, 0.9], GREEN),
                Solid::new([-0.2, -0.3, 1.2], [0.2, 0.1, 1.5], YELLOW),
            ],
            background: BLUE,
            tint: [0.0, 1.0, 1.0, 0.5],
        }
    }
}

impl ReflectionScene {
    pub fn view_projection(&self) -> Mat4 {
        self.camera.view_projection()
    }

    /// The reflected camera: the model seen through `mirror_z` (both methods use this matrix,
    /// so the reflected geometry is the same vertices in both).
    pub fn reflected_view_projection(&self) -> Mat4 {
        self.view_projection() * mirror_z()
    }

    pub fn mirror_mesh(&self) -> Mesh {
        let [x0, y0, x1, y1] = self.mirror;
        rect_z(x0, y0, x1, y1, 0.0)
    }

    fn floor_mesh(&self) -> Mesh {
        let (h, y, d) = (self.floor_half, self.floor_y, self.floor_depth);
        // Counter-clockwise seen from +y.
        quad(
            Vec3::new(-h, y, d),
            Vec3::new(h, y, d),
            Vec3::new(h, y, 0.0),
            Vec3::new(-h, y, 0.0),
        )
    }

    /// The model (floor and boxes) through `mvp`.
    fn model(&self, mvp: Mat4) -> Vec<Command> {
        let mut c = vec![flat(to_clip(&self.floor_mesh(), mvp), self.floor_color)];
        c.extend(self.boxes.iter().map(|b| b.draw(mvp)));
        c
    }

    fn mirror_flat(&self, color: [f32; 4]) -> Command {
        flat(to_clip(&self.mirror_mesh(), self.view_projection()), color)
    }

    /// The mirror with varying 0 = its screen position in [0, 1]^2, per vertex.
    fn mirror_textured(&self, texture: u32) -> Command {
        let mvp = self.view_projection();
        let vertices = to_clip(&self.mirror_mesh(), mvp)
            .into_iter()
            .map(|mut v| {
                let [x, y, _, w] = v.position;
                v.varyings = vec![[(x / w + 1.0) / 2.0, (y / w + 1.0) / 2.0, 0.0, 0.0]];
                v
            })
            .collect();
        Command::Draw(Draw {
            vertices,
            program: Program::Outputs(vec![Source::Texture {
                texture,
                level: 0,
                filter: Filter::Nearest,
                coord: 0,
            }]),
        })
    }

    /// Steps 3 and 4 of both methods: the tinted mirror, then the model unreflected.
    fn tint_and_model(&self) -> Vec<Command> {
        let mut c = vec![
            no_stencil(),
            Command::Raster(RasterState::default()),
            depth_test(CompareFunc::Less, true),
            alpha_blend(),
            self.mirror_flat(self.tint),
            blend_off(),
            cull_back(FrontFace::Ccw),
        ];
        c.extend(self.model(self.view_projection()));
        c.push(Command::ReadBack(ReadBuffer::Color));
        c
    }

    /// Method (a): stencil mask and the scaled model.
    pub fn stencil_scene(&self) -> Scene {
        let mut c = vec![
            clear_all(self.background),
            // 1. The mirror into the stencil buffer only: no colour, no depth.
            stencil_both(StencilFace {
                func: CompareFunc::Always,
                reference: 1,
                dppass: StencilOp::Replace,
                ..StencilFace::default()
            }),
            Command::ColorMask {
                draw_buffer: None,
                mask: [false; 4],
            },
            Command::Depth(DepthState {
                enabled: true,
                write: false,
                ..DepthState::default()
            }),
            self.mirror_flat(WHITE),
            Command::ColorMask {
                draw_buffer: None,
                mask: [true; 4],
            },
            // 2. The reflected model where the stencil is 1; the reflection flips winding.
            stencil_both(StencilFace {
                func: CompareFunc::Equal,
                reference: 1,
                ..StencilFace::default()
            }),
            depth_test(CompareFunc::Less, true),
            cull_back(FrontFace::Cw),
        ];
        c.extend(self.model(self.reflected_view_projection()));
        c.push(Command::ReadBack(ReadBuffer::Color));
        c.push(Command::ReadBack(ReadBuffer::Stencil));
        c.extend(self.tint_and_model());
        scene(
            "effect-reflection-stencil",
            "effect-reflection",
            self.size,
            c,
        )
    }

    /// Method (b): the reflected camera into a texture, the mirror textured with it.
    pub fn texture_scene(&self) -> Scene {
        let s = self.size;
        let mut c = vec![
            Command::BindFramebuffer(FramebufferRef::Fbo(0)),
            clear_all(self.background),
            depth_test(CompareFunc::Less, true),
            cull_back(FrontFace::Cw),
        ];
        c.extend(self.model(self.reflected_view_projection()));
        c.extend([
            Command::BindFramebuffer(FramebufferRef::Default),
            clear_all(self.background),
            Command::Raster(RasterState::default()),
            no_depth(),
            self.mirror_textured(0),
            Command::ReadBack(ReadBuffer::Color),
        ]);
        c.extend(self.tint_and_model());
        let mut sc = scene("effect-reflection-texture", "effect-reflection", s, c);
        sc.textures = vec![texture(Format::Rgba8, s, s)];
        sc.renderbuffers = vec![renderbuffer(Format::Depth24Stencil8, s, s)];
        sc.framebuffers = vec![Framebuffer {
            attachments: vec![
                (AttachmentPoint::Color(0), tex(0, 0)),
                (AttachmentPoint::DepthStencil, Attachment::Renderbuffer(0)),
            ],
        }];
        sc
    }

    pub fn scenes(&self) -> Vec<Scene> {
        vec![self.stencil_scene(), self.texture_scene()]
    }
}
