//! The lecture's post-processing passes over a generated scene's result: what the scene left in
//! its framebuffer is blitted into textures, and a depth-of-field or motion-blur program reads
//! them into a new colour buffer, which is read back. The colour input is the scene's colour (an
//! RGBA8 texture: every blend freedom the scene had reaches the program), the depth input its
//! depth (a texture of the same format, GL 4.6 §18.3.1 requires it for a depth blit) and the
//! velocity input a float texture drawn with flat velocities.

use proptest::prelude::*;

use super::geometry::{geometry, GenDraw, GenVertex, Shading, GRID};
use crate::ir::{
    Attachment, AttachmentPoint, BlendState, Blit, BlitMask, Clear, ColorBuffer, Command,
    DepthOfField, DepthState, Draw, Filter, Format, Framebuffer, FramebufferRef, MotionBlur,
    Program, RasterState, ReadBuffer, Rect, Renderbuffer, Scene, StencilState, Texture,
};

/// A post-processing pass, drawn after the scene's read-backs.
#[derive(Debug, Clone, PartialEq)]
pub struct Post {
    pub effect: Effect,
    /// The colour the output buffer is cleared to before the pass.
    pub background: [f32; 4],
}

/// Which program the pass draws, with what only it needs.
#[derive(Debug, Clone, PartialEq)]
pub enum Effect {
    DepthOfField {
        focal_depth: f32,
        radius_per_depth: f32,
        max_radius: u32,
        /// The depth input's clear, where the scene's framebuffer has no depth to blit.
        depth_clear: f32,
    },
    MotionBlur {
        samples: u32,
        /// RGBA16F, or (a quarter of the time) RGBA32F.
        format: Format,
        /// The velocity the input is cleared to, in pixels (x, y in R and G).
        background: [f32; 4],
        /// Triangles drawn over it with another flat velocity.
        moving: Option<(Vec<[GenVertex; 3]>, [f32; 4])>,
    },
}

/// A velocity component: a half-integer (where `floor(v + 0.5)` steps) or anywhere in ±6.
fn speed() -> impl Strategy<Value = f32> {
    prop_oneof![
        2 => (-8i32..=8).prop_map(|k| k as f32 / 2.0),
        1 => -6.0f32..=6.0,
    ]
}

fn velocity() -> impl Strategy<Value = [f32; 4]> {
    (speed(), speed()).prop_map(|(x, y)| [x, y, 0.0, 1.0])
}

fn unit() -> impl Strategy<Value = f32> {
    prop_oneof![Just(0.0f32), Just(0.5f32), Just(1.0f32), 0.0f32..=1.0]
}

/// A pass: depth of field (radius up to 2, its product through every integer) or motion blur
/// (2 to 5 samples).
pub fn post() -> impl Strategy<Value = Post> {
    let dof = (
        unit(),
        prop_oneof![Just(0.0f32), Just(5.333_332_5f32), 0.5f32..=12.0],
        0u32..=2,
        unit(),
    )
        .prop_map(|(focal_depth, radius_per_depth, max_radius, depth_clear)| {
            Effect::DepthOfField {
                focal_depth,
                radius_per_depth,
                max_radius,
                depth_clear,
            }
        });
    let blur = (
        2u32..=5,
        // RGBA32F mostly not: wgpu's GL backend cannot render it, and the scene would be
        // unsupported there as a whole.
        prop_oneof![3 => Just(Format::Rgba16f), 1 => Just(Format::Rgba32f)],
        velocity(),
        prop::option::weighted(0.6, (geometry(), velocity())),
    )
        .prop_map(|(samples, format, background, moving)| Effect::MotionBlur {
            samples,
            format,
            background,
            moving,
        });
    (
        prop_oneof![dof.boxed(), blur.boxed()],
        super::state::color(),
    )
        .prop_map(|(effect, background)| Post { effect, background })
}

/// Two triangles covering the target at depth 0.5.
fn covering(width: u32, height: u32, program: Program) -> Draw {
    let c = [(0, 0), (GRID, 0), (GRID, GRID), (0, GRID)];
    let v = |k: usize| GenVertex::new(c[k].0, c[k].1, 0.5);
    let quad = GenDraw {
        triangles: vec![[v(0), v(1), v(2)], [v(0), v(2), v(3)]],
        shading: Shading::Flat([0.0; 4]),
        crossing: false,
    };
    Draw {
        program,
        ..quad.to_ir(width, height)
    }
}

/// A new texture of `format` and the framebuffer it is attached to at `point`; their indices.
fn target_texture(
    scene: &mut Scene,
    format: Format,
    (width, height): (u32, u32),
    point: AttachmentPoint,
) -> (u32, u32) {
    scene.textures.push(Texture {
        format,
        width,
        height,
        levels: 1,
    });
    let texture = scene.textures.len() as u32 - 1;
    scene.framebuffers.push(Framebuffer {
        attachments: vec![(point, Attachment::Texture { texture, level: 0 })],
    });
    (texture, scene.framebuffers.len() as u32 - 1)
}

/// Appends `post` to `scene`, reading the framebuffer `source` (bound for drawing and reading,
/// `size`, its depth of format `depth` if it has one): the state reset to GL's initial state,
/// the inputs made, the pass drawn into a new RGBA8 buffer and read back.
pub fn assemble(
    scene: &mut Scene,
    post: &Post,
    source: FramebufferRef,
    size: (u32, u32),
    depth: Option<Format>,
) {
    let (width, height) = size;
    let full = Rect {
        x: 0,
        y: 0,
        width,
        height,
    };
    let mut c = vec![
        Command::Scissor(None),
        Command::ColorMask {
            draw_buffer: None,
            mask: [true; 4],
        },
        Command::Blend {
            draw_buffer: None,
            state: BlendState::default(),
        },
        Command::Depth(DepthState::default()),
        Command::Stencil(StencilState::default()),
        Command::Raster(RasterState::default()),
    ];
    if source != FramebufferRef::Default {
        c.push(Command::ReadBuffer(ColorBuffer::Attachment(0)));
    }
    // The colour input: the scene's colour as RGBA8 (GL 4.6 §18.3.1 converts).
    let (color, color_fbo) = target_texture(scene, Format::Rgba8, size, AttachmentPoint::Color(0));
    let copy = |mask: BlitMask| {
        Command::Blit(Blit {
            src: [0, 0, width as i32, height as i32],
            dst: [0, 0, width as i32, height as i32],
            mask,
            filter: Filter::Nearest,
        })
    };
    let color_only = BlitMask {
        color: true,
        depth: false,
        stencil: false,
    };
    c.push(Command::BindDrawFramebuffer(FramebufferRef::Fbo(color_fbo)));
    c.push(copy(color_only));
    let program = match &post.effect {
        Effect::DepthOfField {
            focal_depth,
            radius_per_depth,
            max_radius,
            depth_clear,
        } => {
            let format = depth.unwrap_or(Format::Depth24Stencil8);
            let (depth_texture, depth_fbo) =
                target_texture(scene, format, size, AttachmentPoint::DepthStencil);
            c.push(Command::BindDrawFramebuffer(FramebufferRef::Fbo(depth_fbo)));
            match depth {
                Some(_) => c.push(copy(BlitMask {
                    color: false,
                    depth: true,
                    stencil: false,
                })),
                None => c.push(Command::Clear(Clear {
                    depth: Some(*depth_clear),
                    ..Clear::default()
                })),
            }
            Program::DepthOfField(DepthOfField {
                color,
                depth: depth_texture,
                focal_depth: *focal_depth,
                radius_per_depth: *radius_per_depth,
                max_radius: *max_radius,
            })
        }
        Effect::MotionBlur {
            samples,
            format,
            background,
            moving,
        } => {
            let (velocity, velocity_fbo) =
                target_texture(scene, *format, size, AttachmentPoint::Color(0));
            c.push(Command::BindFramebuffer(FramebufferRef::Fbo(velocity_fbo)));
            c.push(Command::Viewport(full));
            c.push(Command::Clear(Clear {
                color: Some(*background),
                ..Clear::default()
            }));
            if let Some((triangles, v)) = moving {
                let draw = GenDraw {
                    triangles: triangles.clone(),
                    shading: Shading::Flat(*v),
                    crossing: false,
                };
                c.push(Command::Draw(draw.to_ir(width, height)));
            }
            Program::MotionBlur(MotionBlur {
                color,
                velocity,
                samples: *samples,
            })
        }
    };
    // The output: a new RGBA8 renderbuffer, cleared, the pass over all of it.
    scene.renderbuffers.push(Renderbuffer {
        format: Format::Rgba8,
        width,
        height,
    });
    let output = scene.renderbuffers.len() as u32 - 1;
    scene.framebuffers.push(Framebuffer {
        attachments: vec![(AttachmentPoint::Color(0), Attachment::Renderbuffer(output))],
    });
    let output_fbo = scene.framebuffers.len() as u32 - 1;
    c.push(Command::BindFramebuffer(FramebufferRef::Fbo(output_fbo)));
    c.push(Command::Viewport(full));
    c.push(Command::Clear(Clear {
        color: Some(post.background),
        ..Clear::default()
    }));
    c.push(Command::Draw(covering(width, height, program)));
    c.push(Command::ReadBack(ReadBuffer::Color));
    scene.commands.extend(c);
}
