//! Post-processing depth of field (lecture 31, "Post-processing FX"), both mappings, on boxes
//! of different heights seen straight down by an orthographic camera (so window depth is
//! linear in height and a varying can carry it exactly).
//!
//! Reverse mapping: a first pass renders colour and depth, the second runs the IR's
//! `Program::DepthOfField` (each pixel the mean of its circle of confusion). The depth comes
//! either from a Depth24Stencil8 texture attachment or from an R32F colour attachment written
//! by a varying (MRT).
//!
//! Forward mapping: each source pixel's colour spread over its circle of confusion: one quad
//! of side 2r+1 per source pixel, sampling that pixel, blended ONE-weighted by CONSTANT_ALPHA
//! = 1/(2r+1)^2 into an RGBA32F target. The radii come from the geometry (the builder knows the
//! height under each pixel centre); the source is tiny since this is one quad per pixel.

use glam::Mat4;

use super::kit::*;
use crate::ir::*;
use crate::scenes::geometry::{rect_z, to_clip, to_clip_with};

/// The depth-of-field scenes' parameters.
#[derive(Debug, Clone, PartialEq)]
pub struct DofScene {
    pub size: u32,
    /// Side of the forward mapping's source image.
    pub forward_size: u32,
    /// The view spans [-half, half]^2; heights up to `top`.
    pub half: f32,
    pub top: f32,
    pub ground: [f32; 4],
    pub ground_color: [f32; 4],
    pub boxes: Vec<Solid>,
    pub sky: [f32; 4],
    /// The height in focus.
    pub focal_height: f32,
    pub radius_per_depth: f32,
    pub max_radius: u32,
}

impl Default for DofScene {
    fn default() -> Self {
        DofScene {
            size: 32,
            forward_size: 16,
            half: 1.5,
            top: 1.5,
            ground: [-1.25, -1.25, 1.25, 1.25],
            ground_color: GREEN,
            boxes: vec![
                standing([0.1, 0.1], 0.8, [0.9, 0.9], RED),
                standing([-1.0, 0.2], 1.2, [-0.3, 1.0], YELLOW),
                standing([-0.9, -1.0], 0.4, [-0.1, -0.3], MAGENTA),
            ],
            sky: BLUE,
            focal_height: 0.8,
            radius_per_depth: 12.0,
            max_radius: 4,
        }
    }
}

/// A box standing on the ground: footprint `[x0, y0]`..`[x1, y1]`, height `h`.
fn standing([x0, y0]: [f32; 2], h: f32, [x1, y1]: [f32; 2], color: [f32; 4]) -> Solid {
    Solid::new([x0, y0, 0.0], [x1, y1, h], color)
}

impl DofScene {
    pub fn view_projection(&self) -> Mat4 {
        top_down(self.half, self.top)
    }

    /// Window depth of height `z` (see `top_down`): linear, z = top + 0.5 at 0, z = -1 at 1.
    pub fn depth_of_height(&self, z: f32) -> f32 {
        window(self.view_projection(), glam::Vec3::new(0.0, 0.0, z), 1).z
    }

    pub fn focal_depth(&self) -> f32 {
        self.depth_of_height(self.focal_height)
    }

    /// The circle of confusion's radius at window depth `d`, as `DepthOfField` computes it.
    pub fn radius(&self, d: f32) -> u32 {
        let r = ((d - self.focal_depth()).abs() * self.radius_per_depth).floor();
        (r.max(0.0) as u32).min(self.max_radius)
    }

    /// The height seen at world point (x, y), `None` for the sky.
    pub fn height_at(&self, x: f32, y: f32) -> Option<f32> {
        let inside = |x0: f32, y0: f32, x1: f32, y1: f32| x > x0 && x < x1 && y > y0 && y < y1;
        let top = self
            .boxes
            .iter()
            .filter(|b| inside(b.min.x, b.min.y, b.max.x, b.max.y))
            .map(|b| b.max.z)
            .fold(None, |m: Option<f32>, z| Some(m.map_or(z, |m| m.max(z))));
        let [x0, y0, x1, y1] = self.ground;
        top.or(inside(x0, y0, x1, y1).then_some(0.0))
    }

    /// Ground and boxes; with `depth_varying`, two outputs: colour and window depth.
    fn objects(&self, depth_varying: bool) -> Vec<Command> {
        let vp = self.view_projection();
        let [x0, y0, x1, y1] = self.ground;
        let mut meshes = vec![(rect_z(x0, y0, x1, y1, 0.0), self.ground_color)];
        meshes.extend(self.boxes.iter().map(|b| (b.mesh(), b.color)));
        meshes
            .into_iter()
            .map(|(mesh, color)| {
                if depth_varying {
                    Command::Draw(Draw {
                        vertices: to_clip_with(&mesh, vp, |p| {
                            glam::Vec4::new(self.depth_of_height(p.z), 0.0, 0.0, 1.0)
                        }),
                        program: Program::Outputs(vec![
                            Source::Constant(color),
                            Source::Varying(0),
                        ]),
                    })
                } else {
                    flat(to_clip(&mesh, vp), color)
                }
            })
            .collect()
    }

    fn program(&self) -> Program {
        Program::DepthOfField(DepthOfField {
            color: 0,
            depth: 1,
            focal_depth: self.focal_depth(),
            radius_per_depth: self.radius_per_depth,
            max_radius: self.max_radius,
        })
    }

    /// The second pass of the reverse mapping and the read-backs.
    fn reverse_pass(&self) -> Vec<Command> {
        vec![
            Command::BindFramebuffer(FramebufferRef::Default),
            clear_all(BLACK),
            no_depth(),
            Command::Raster(RasterState::default()),
            Command::Draw(Draw {
                vertices: full_screen(),
                program: self.program(),
            }),
            Command::ReadBack(ReadBuffer::Color),
        ]
    }

    /// Reverse mapping, depth from a Depth24Stencil8 texture attachment.
    pub fn reverse_depth_texture_scene(&self) -> Scene {
        let s = self.size;
        let mut c = vec![
            Command::BindFramebuffer(FramebufferRef::Fbo(0)),
            clear_all(self.sky),
            depth_test(CompareFunc::Less, true),
            cull_back(FrontFace::Ccw),
        ];
        c.extend(self.objects(false));
        c.push(Command::ReadBack(ReadBuffer::Color));
        c.push(Command::ReadBack(ReadBuffer::Depth));
        c.extend(self.reverse_pass());
        let mut sc = scene("effect-dof-reverse-depth-texture", "effect-dof", s, c);
        sc.textures = vec![
            texture(Format::Rgba8, s, s),
            texture(Format::Depth24Stencil8, s, s),
        ];
        sc.framebuffers = vec![Framebuffer {
            attachments: vec![
                (AttachmentPoint::Color(0), tex(0, 0)),
                (AttachmentPoint::DepthStencil, tex(1, 0)),
            ],
        }];
        sc
    }

    /// Reverse mapping, depth written by a varying into an R32F colour attachment (MRT).
    pub fn reverse_r32f_scene(&self) -> Scene {
        let s = self.size;
        // The sky is at the far plane, like the cleared depth buffer.
        let mut c = mrt_pass([self.sky, [1.0, 0.0, 0.0, 1.0]]);
        c.extend(self.objects(true));
        c.push(Command::ReadBuffer(ColorBuffer::Attachment(0)));
        c.push(Command::ReadBack(ReadBuffer::Color));
        c.push(Command::ReadBuffer(ColorBuffer::Attachment(1)));
        c.push(Command::ReadBack(ReadBuffer::Color));
        c.extend(self.reverse_pass());
        let mut sc = scene("effect-dof-reverse-r32f", "effect-dof", s, c);
        sc.textures = vec![texture(Format::Rgba8, s, s), texture(Format::R32f, s, s)];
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

    /// The forward mapping's radius of source pixel (i, j) of the `forward_size` image.
    pub fn forward_radius(&self, i: u32, j: u32) -> u32 {
        let n = self.forward_size as f32;
        let world = |p: u32| ((p as f32 + 0.5) / n * 2.0 - 1.0) * self.half;
        let d = match self.height_at(world(i), world(j)) {
            Some(z) => self.depth_of_height(z),
            None => 1.0,
        };
        self.radius(d)
    }

    /// Forward mapping: source FBO 0 (RGBA8 texture, D24S8), spread into FBO 1 (RGBA32F),
    /// which is read back and blitted (scaled NEAREST) to the default framebuffer.
    pub fn forward_scene(&self) -> Scene {
        let n = self.forward_size;
        let mut c = vec![
            Command::BindFramebuffer(FramebufferRef::Fbo(0)),
            Command::Viewport(Rect {
                x: 0,
                y: 0,
                width: n,
                height: n,
            }),
            clear_all(self.sky),
            depth_test(CompareFunc::Less, true),
            cull_back(FrontFace::Ccw),
        ];
        c.extend(self.objects(false));
        c.push(Command::ReadBack(ReadBuffer::Color));
        c.extend([
            Command::Raster(RasterState::default()),
            Command::BindFramebuffer(FramebufferRef::Fbo(1)),
            Command::Clear(Clear {
                color: Some([0.0; 4]),
                ..Clear::default()
            }),
            no_depth(),
            blend_all(
                BlendEquation::Add,
                BlendFactor::ConstantAlpha,
                BlendFactor::One,
            ),
        ]);
        for r in 0..=self.max_radius {
            let mut vertices = Vec::new();
            for j in 0..n {
                for i in 0..n {
                    if self.forward_radius(i, j) == r {
                        vertices.extend(spread_quad(n, i, j, r));
                    }
                }
            }
            if vertices.is_empty() {
                continue;
            }
            let side = (2 * r + 1) as f32;
            c.push(Command::BlendColor([0.0, 0.0, 0.0, 1.0 / (side * side)]));
            c.push(Command::Draw(Draw {
                vertices,
                program: Program::Outputs(vec![Source::Texture {
                    texture: 0,
                    level: 0,
                    filter: Filter::Nearest,
                    coord: 0,
                }]),
            }));
        }
        c.extend([
            blend_off(),
            Command::ReadBack(ReadBuffer::Color),
            Command::BindDrawFramebuffer(FramebufferRef::Default),
            Command::Viewport(Rect {
                x: 0,
                y: 0,
                width: self.size,
                height: self.size,
            }),
            clear_all(BLACK),
            color_blit(
                [0, 0, n as i32, n as i32],
                [0, 0, self.size as i32, self.size as i32],
                Filter::Nearest,
            ),
            Command::BindReadFramebuffer(FramebufferRef::Default),
            Command::ReadBack(ReadBuffer::Color),
        ]);
        let mut sc = scene("effect-dof-forward", "effect-dof", self.size, c);
        sc.textures = vec![texture(Format::Rgba8, n, n)];
        sc.renderbuffers = vec![
            renderbuffer(Format::Depth24Stencil8, n, n),
            renderbuffer(Format::Rgba32f, n, n),
        ];
        sc.framebuffers = vec![
            Framebuffer {
                attachments: vec![
                    (AttachmentPoint::Color(0), tex(0, 0)),
                    (AttachmentPoint::DepthStencil, Attachment::Renderbuffer(0)),
                ],
            },
            Framebuffer {
                attachments: vec![(AttachmentPoint::Color(0), Attachment::Renderbuffer(1))],
            },
        ];
        sc
    }

    pub fn scenes(&self) -> Vec<Scene> {
        vec![
            self.reverse_depth_texture_scene(),
            self.reverse_r32f_scene(),
            self.forward_scene(),
        ]
    }
}

/// The quad over window pixels [i - r, i + r + 1) x [j - r, j + r + 1) of an `n` x `n`
/// viewport (w = 1; edges on pixel boundaries, so no centre is on an edge), with varying 0 the
/// centre of source texel (i, j).
fn spread_quad(n: u32, i: u32, j: u32, r: u32) -> Vec<Vertex> {
    let clip = |p: i64| p as f32 / n as f32 * 2.0 - 1.0;
    let (x0, x1) = (clip(i as i64 - r as i64), clip(i as i64 + r as i64 + 1));
    let (y0, y1) = (clip(j as i64 - r as i64), clip(j as i64 + r as i64 + 1));
    let uv = [
        (i as f32 + 0.5) / n as f32,
        (j as f32 + 0.5) / n as f32,
        0.0,
        0.0,
    ];
    let v = |x: f32, y: f32| Vertex {
        position: [x, y, 0.5, 1.0],
        varyings: vec![uv],
    };
    vec![
        v(x0, y0),
        v(x1, y0),
        v(x1, y1),
        v(x0, y0),
        v(x1, y1),
        v(x0, y1),
    ]
}
