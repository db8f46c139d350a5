//! Building blocks shared by the conformance families: scenes, pixel-aligned quads, per-pixel
//! quads carrying constant varyings, and one-line state commands.
//!
//! Positions are given in window pixels of a `w` x `h` viewport and converted to clip space with
//! w = 1 (`x_clip = 2 x / w - 1`). With power-of-two viewports and pixel positions on the 1/256
//! grid every stack computes the same snapped window coordinates.

use crate::ir::*;

/// Winding of a quad as seen in window coordinates (GL: y up).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Winding {
    /// Counter-clockwise: front-facing under the default glFrontFace(GL_CCW).
    Ccw,
    /// Clockwise: back-facing under the default glFrontFace(GL_CCW).
    Cw,
}

/// An empty scene of `group` with a `w` x `h` default framebuffer.
pub fn scene(name: &str, group: &str, w: u32, h: u32) -> Scene {
    scene_with(name, group, w, h, vec![])
}

/// A scene of `group` with a `w` x `h` default framebuffer that runs `commands`; no objects yet.
pub fn scene_with(name: &str, group: &str, w: u32, h: u32, commands: Vec<Command>) -> Scene {
    Scene {
        name: name.into(),
        group: group.into(),
        default_framebuffer: DefaultFramebuffer {
            width: w,
            height: h,
        },
        textures: vec![],
        renderbuffers: vec![],
        framebuffers: vec![],
        commands,
    }
}

/// The scene of `cases/corpus/<file>`, for tests that replay a measured or minimized scene.
/// Panics, naming the file, when it does not load: the corpus is part of the repository.
pub fn corpus_scene(file: &str) -> Scene {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("corpus")
        .join(file);
    crate::load::load_file(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// [`scene_with`] named and grouped "test", for tests that only look at what it produces.
pub fn test_scene(w: u32, h: u32, commands: Vec<Command>) -> Scene {
    scene_with("test", "test", w, h, commands)
}

/// Clip-space vertex at window pixel position `(x, y)` of a `w` x `h` viewport, depth `z`.
pub fn vertex(w: u32, h: u32, x: f32, y: f32, z: f32, varyings: Vec<[f32; 4]>) -> Vertex {
    Vertex {
        position: [x / w as f32 * 2.0 - 1.0, y / h as f32 * 2.0 - 1.0, z, 1.0],
        varyings,
    }
}

/// Two triangles covering window pixels `[x0, x1) x [y0, y1)` at depth `z`, each vertex carrying
/// `varyings`.
pub fn quad_with(
    w: u32,
    h: u32,
    [x0, y0, x1, y1]: [f32; 4],
    z: f32,
    winding: Winding,
    varyings: &[[f32; 4]],
) -> Vec<Vertex> {
    let v = |x, y| vertex(w, h, x, y, z, varyings.to_vec());
    let (a, b, c, d) = (v(x0, y0), v(x1, y0), v(x1, y1), v(x0, y1));
    match winding {
        Winding::Ccw => vec![a.clone(), b, c.clone(), a, c, d],
        Winding::Cw => vec![a.clone(), c.clone(), b, a, d, c],
    }
}

/// [`quad_with`] without varyings.
pub fn quad(w: u32, h: u32, rect: [f32; 4], z: f32, winding: Winding) -> Vec<Vertex> {
    quad_with(w, h, rect, z, winding, &[])
}

/// The counter-clockwise quad covering the whole viewport at depth `z`: clip-space corners at
/// x, y = -1 and 1, whatever the viewport's size.
pub fn full_viewport(z: f32) -> Vec<Vertex> {
    quad(1, 1, [0.0, 0.0, 1.0, 1.0], z, Winding::Ccw)
}

/// [`full_viewport`] with varying 0 = texture coordinates (s, t) in [0, 1]: at pixel centre `x`
/// of a `W`-wide target, s = (x + 1/2) / W, the centre of texel x.
pub fn full_viewport_uv(z: f32) -> Vec<Vertex> {
    let mut vertices = full_viewport(z);
    for v in &mut vertices {
        let [x, y, ..] = v.position;
        v.varyings = vec![[(x + 1.0) / 2.0, (y + 1.0) / 2.0, 0.0, 0.0]];
    }
    vertices
}

/// A counter-clockwise quad over pixel column `x` of a `w` x `h` viewport, full height.
pub fn column(w: u32, h: u32, x: u32, z: f32) -> Vec<Vertex> {
    quad(
        w,
        h,
        [x as f32, 0.0, x as f32 + 1.0, h as f32],
        z,
        Winding::Ccw,
    )
}

/// A counter-clockwise quad over pixel row `y` of a `w` x `h` viewport, full width.
pub fn row(w: u32, h: u32, y: u32, z: f32) -> Vec<Vertex> {
    quad(
        w,
        h,
        [0.0, y as f32, w as f32, y as f32 + 1.0],
        z,
        Winding::Ccw,
    )
}

/// One counter-clockwise triangle that covers the centre of pixel `(x, y)` and no other centre,
/// none on its edges: corners `(x, y)`, `(x + 1.75, y)`, `(x, y + 1.75)` (a centre at offsets
/// `(dx, dy)` is inside when `dx + dy < 1.75`: only `(0.5, 0.5)`). A 1x1 quad would put its
/// diagonal through the centre, a fill-rule tie.
pub fn pixel_triangle(
    w: u32,
    h: u32,
    x: u32,
    y: u32,
    z: f32,
    varyings: &[[f32; 4]],
) -> Vec<Vertex> {
    let (x, y) = (x as f32, y as f32);
    vec![
        vertex(w, h, x, y, z, varyings.to_vec()),
        vertex(w, h, x + 1.75, y, z, varyings.to_vec()),
        vertex(w, h, x, y + 1.75, z, varyings.to_vec()),
    ]
}

/// Binds `fb`, sets a `w` x `h` viewport, clears its colour to 0 and draws [`per_pixel`]'s
/// pattern `f` there with a varying program: texel `(x, y)` holds `f(x, y)`.
pub fn draw_pattern(
    fb: FramebufferRef,
    w: u32,
    h: u32,
    f: impl Fn(u32, u32) -> [f32; 4],
) -> Vec<Command> {
    vec![
        Command::BindFramebuffer(fb),
        viewport(w, h),
        clear(Some([0.0; 4]), None, None),
        Command::Draw(Draw {
            vertices: per_pixel(w, h, f),
            program: Program::Outputs(vec![Source::Varying(0)]),
        }),
    ]
}

/// One [`pixel_triangle`] per pixel of a `w` x `h` viewport, pixel `(x, y)` carrying the
/// constant varying `f(x, y)` on all its vertices (so its interpolated value is that constant).
pub fn per_pixel(w: u32, h: u32, f: impl Fn(u32, u32) -> [f32; 4]) -> Vec<Vertex> {
    let mut out = Vec::new();
    for y in 0..h {
        for x in 0..w {
            out.extend(pixel_triangle(w, h, x, y, 0.0, &[f(x, y)]));
        }
    }
    out
}

/// A colour whose channels are the bits of `k` (red bit 0 .. alpha bit 3): 0 and 1 are the only
/// values every conversion to a normalized format maps exactly (GL 4.6 §2.3.5.2 lets any other
/// value round either way).
pub fn bits(k: usize) -> [f32; 4] {
    [0, 1, 2, 3].map(|b| ((k >> b) & 1) as f32)
}

/// The program with one constant output, `color`.
pub fn flat_program(color: [f32; 4]) -> Program {
    Program::Outputs(vec![Source::Constant(color)])
}

/// A draw of `vertices` with one constant output.
pub fn flat(vertices: Vec<Vertex>, color: [f32; 4]) -> Command {
    Command::Draw(Draw {
        vertices,
        program: flat_program(color),
    })
}

/// A lookup of level `level` of texture `texture` with `filter` at varying 0.
pub fn texture_lookup(texture: u32, level: u32, filter: Filter) -> Source {
    Source::Texture {
        texture,
        level,
        filter,
        coord: 0,
    }
}

/// A draw of `vertices` with the given outputs.
pub fn outputs(vertices: Vec<Vertex>, sources: Vec<Source>) -> Command {
    Command::Draw(Draw {
        vertices,
        program: Program::Outputs(sources),
    })
}

/// glClear of colour, depth and stencil (each `None` left alone).
pub fn clear(color: Option<[f32; 4]>, depth: Option<f32>, stencil: Option<i32>) -> Command {
    Command::Clear(Clear {
        color,
        depth,
        stencil,
    })
}

/// glScissor over `[x0, x1) x [y0, y1)` (enabled).
pub fn scissor(x0: i32, y0: i32, x1: i32, y1: i32) -> Command {
    Command::Scissor(Some(Rect {
        x: x0,
        y: y0,
        width: (x1 - x0) as u32,
        height: (y1 - y0) as u32,
    }))
}

/// glViewport(0, 0, w, h).
pub fn viewport(w: u32, h: u32) -> Command {
    Command::Viewport(Rect {
        x: 0,
        y: 0,
        width: w,
        height: h,
    })
}

/// The stencil test enabled with the same state on both faces.
pub fn stencil_both(face: StencilFace) -> Command {
    Command::Stencil(StencilState {
        enabled: true,
        front: face,
        back: face,
    })
}

/// The depth test enabled with `func` and the depth write mask `write`.
pub fn depth_test(func: CompareFunc, write: bool) -> Command {
    Command::Depth(DepthState {
        enabled: true,
        func,
        write,
        ..DepthState::default()
    })
}

/// Blending of every draw buffer with the same equation and factors for RGB and alpha.
pub fn blend_all(equation: BlendEquation, src: BlendFactor, dst: BlendFactor) -> Command {
    let c = BlendComponent { equation, src, dst };
    Command::Blend {
        draw_buffer: None,
        state: BlendState {
            enabled: true,
            color: c,
            alpha: c,
        },
    }
}

/// Blending disabled on every draw buffer.
pub fn blend_off() -> Command {
    Command::Blend {
        draw_buffer: None,
        state: BlendState::default(),
    }
}

/// glBlitFramebuffer of the colour buffers from `src` to `dst` (`[x0, y0, x1, y1]` each).
pub fn color_blit(src: [i32; 4], dst: [i32; 4], filter: Filter) -> Command {
    Command::Blit(Blit {
        src,
        dst,
        mask: BlitMask {
            color: true,
            ..BlitMask::default()
        },
        filter,
    })
}

/// Read-back commands for the colour buffer selected by `buffer`.
pub fn read_color(buffer: ColorBuffer) -> [Command; 2] {
    [
        Command::ReadBuffer(buffer),
        Command::ReadBack(ReadBuffer::Color),
    ]
}

/// A texture attachment of level `level` of texture `texture`.
pub fn tex(texture: u32, level: u32) -> Attachment {
    Attachment::Texture { texture, level }
}

/// A framebuffer with the given attachments.
pub fn fbo(attachments: Vec<(AttachmentPoint, Attachment)>) -> Framebuffer {
    Framebuffer { attachments }
}

/// A framebuffer rendering into level `level` of texture `texture` (at COLOR_ATTACHMENT0).
pub fn texture_fbo(texture: u32, level: u32) -> Framebuffer {
    fbo(vec![(AttachmentPoint::Color(0), tex(texture, level))])
}

/// A renderbuffer of `format`, `w` x `h`.
pub fn renderbuffer(format: Format, w: u32, h: u32) -> Renderbuffer {
    Renderbuffer {
        format,
        width: w,
        height: h,
    }
}

/// A texture of `format`, `w` x `h`, with `levels` mip levels.
pub fn texture(format: Format, w: u32, h: u32, levels: u32) -> Texture {
    Texture {
        format,
        width: w,
        height: h,
        levels,
    }
}

/// A kebab-case name for a format, for scene names.
pub fn format_name(f: Format) -> &'static str {
    match f {
        Format::Rgba8 => "rgba8",
        Format::Rgba8Snorm => "rgba8-snorm",
        Format::R8 => "r8",
        Format::Rgba16f => "rgba16f",
        Format::Rgba32f => "rgba32f",
        Format::Rgb32f => "rgb32f",
        Format::R32f => "r32f",
        Format::Depth16 => "d16",
        Format::Depth24Stencil8 => "d24s8",
        Format::Depth32f => "d32f",
        Format::Depth32fStencil8 => "d32fs8",
        Format::Stencil8 => "s8",
    }
}

/// A kebab-case name for a comparison function.
pub fn func_name(f: CompareFunc) -> &'static str {
    match f {
        CompareFunc::Never => "never",
        CompareFunc::Less => "less",
        CompareFunc::Equal => "equal",
        CompareFunc::LessEqual => "lequal",
        CompareFunc::Greater => "greater",
        CompareFunc::NotEqual => "notequal",
        CompareFunc::GreaterEqual => "gequal",
        CompareFunc::Always => "always",
    }
}

/// Where a family's scene renders: the default framebuffer or a framebuffer object.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Target {
    Default,
    /// An FBO with an RGBA8 renderbuffer at COLOR0 (when `color` is set, that format) and the
    /// depth/stencil image `ds` (format, attachment point, as a texture rather than a
    /// renderbuffer).
    Fbo {
        color: Option<Format>,
        ds: Option<(Format, AttachmentPoint, bool)>,
    },
}

impl Target {
    /// Creates the target's objects in `s` (sized `w` x `h`) and returns the commands binding it.
    pub fn bind(self, s: &mut Scene, w: u32, h: u32) -> Vec<Command> {
        let Target::Fbo { color, ds } = self else {
            return vec![Command::BindFramebuffer(FramebufferRef::Default)];
        };
        let mut attachments = Vec::new();
        if let Some(format) = color {
            s.renderbuffers.push(renderbuffer(format, w, h));
            let r = s.renderbuffers.len() as u32 - 1;
            attachments.push((AttachmentPoint::Color(0), Attachment::Renderbuffer(r)));
        }
        if let Some((format, point, as_texture)) = ds {
            let a = if as_texture {
                s.textures.push(texture(format, w, h, 1));
                tex(s.textures.len() as u32 - 1, 0)
            } else {
                s.renderbuffers.push(renderbuffer(format, w, h));
                Attachment::Renderbuffer(s.renderbuffers.len() as u32 - 1)
            };
            attachments.push((point, a));
        }
        s.framebuffers.push(fbo(attachments));
        let i = s.framebuffers.len() as u32 - 1;
        vec![
            Command::BindFramebuffer(FramebufferRef::Fbo(i)),
            viewport(w, h),
        ]
    }

    /// The colour buffer name a read-back of this target selects.
    pub fn color_buffer(self) -> ColorBuffer {
        match self {
            Target::Default => ColorBuffer::Back,
            Target::Fbo { .. } => ColorBuffer::Attachment(0),
        }
    }

    /// An FBO with an RGBA8 colour renderbuffer and a depth/stencil image.
    pub fn with_ds(format: Format, point: AttachmentPoint, as_texture: bool) -> Target {
        Target::Fbo {
            color: Some(Format::Rgba8),
            ds: Some((format, point, as_texture)),
        }
    }
}

/// The texture [`program_probe_scene`] probes: texture 0, of the format under test.
pub const PROBE: u32 = 0;
/// Inputs of [`program_probe_scene`] that every program accepts in their slots: RGBA8 colour,
/// D32F depth and RGBA32F velocity (textures 1 to 3).
pub const PROBE_COLOR_INPUT: u32 = 1;
pub const PROBE_DEPTH_INPUT: u32 = 2;
pub const PROBE_VELOCITY_INPUT: u32 = 3;

/// Every texture slot a program reads, as (the slot's field below `program`, a program reading
/// [`PROBE`] there and valid inputs in its other slots).
pub fn probe_programs() -> Vec<(&'static str, Program)> {
    let lookup = |filter| {
        Program::Outputs(vec![Source::Texture {
            texture: PROBE,
            level: 0,
            filter,
            coord: 0,
        }])
    };
    let dof = |color, depth| {
        Program::DepthOfField(DepthOfField {
            color,
            depth,
            focal_depth: 0.5,
            radius_per_depth: 4.0,
            max_radius: 2,
        })
    };
    let blur = |color, velocity| {
        Program::MotionBlur(MotionBlur {
            color,
            velocity,
            samples: 3,
        })
    };
    vec![
        ("Outputs[0]", lookup(Filter::Nearest)),
        ("Outputs[0]", lookup(Filter::Linear)),
        ("color", dof(PROBE, PROBE_DEPTH_INPUT)),
        ("depth", dof(PROBE_COLOR_INPUT, PROBE)),
        ("color", blur(PROBE, PROBE_VELOCITY_INPUT)),
        ("velocity", blur(PROBE_COLOR_INPUT, PROBE)),
    ]
}

/// A 4x4 scene with 4x4 one-level textures (`probe`, RGBA8, D32F, RGBA32F): every buffer
/// cleared, `program` drawn over the viewport (command 1), the colour read back.
pub fn program_probe_scene(probe: Format, program: Program) -> Scene {
    let draw = Command::Draw(Draw {
        vertices: full_viewport_uv(0.5),
        program,
    });
    let mut s = scene_with(
        "formats",
        "formats",
        4,
        4,
        vec![
            clear(Some([0.25, 0.5, 0.75, 1.0]), Some(0.5), Some(7)),
            draw,
            Command::ReadBack(ReadBuffer::Color),
        ],
    );
    s.textures = [probe, Format::Rgba8, Format::Depth32f, Format::Rgba32f]
        .map(|f| texture(f, 4, 4, 1))
        .to_vec();
    s
}
