//! Fragment programs on the wgpu backend: render to texture then sample it, MRT, the integer
//! depth-of-field and motion-blur programs, and a depth blit, on WgpuVulkan and WgpuGl.

use crate::wgpu_support::*;
use umbra_cases::conformance::kit;
use umbra_cases::ir::*;

fn color_tex(point: u8, texture: u32) -> (AttachmentPoint, Attachment) {
    (
        AttachmentPoint::Color(point),
        Attachment::Texture { texture, level: 0 },
    )
}

/// A full-viewport quad whose varying 0 runs from (0, 0) at the lower left to (1, 1).
fn textured_quad(program: Program) -> Command {
    Command::Draw(Draw {
        vertices: kit::full_viewport_uv(0.0),
        program,
    })
}

#[test]
fn render_to_texture_then_sample_keeps_orientation() {
    let q = [
        [1.0, 0.0, 0.0, 1.0],
        [0.0, 1.0, 0.0, 1.0],
        [0.0, 0.0, 1.0, 1.0],
        [1.0, 1.0, 1.0, 1.0],
    ];
    let mut s = kit::scene_with(
        "rtt",
        GROUP,
        4,
        4,
        vec![
            Command::BindFramebuffer(FramebufferRef::Fbo(0)),
            quad(-1.0, -1.0, 0.0, 0.0, 0.0, kit::flat_program(q[0])),
            quad(0.0, -1.0, 1.0, 0.0, 0.0, kit::flat_program(q[1])),
            quad(-1.0, 0.0, 0.0, 1.0, 0.0, kit::flat_program(q[2])),
            quad(0.0, 0.0, 1.0, 1.0, 0.0, kit::flat_program(q[3])),
            Command::BindFramebuffer(FramebufferRef::Default),
            textured_quad(Program::Outputs(vec![Source::Texture {
                texture: 0,
                level: 0,
                filter: Filter::Nearest,
                coord: 0,
            }])),
            Command::ReadBack(ReadBuffer::Color),
        ],
    );
    s.textures.push(kit::texture(Format::Rgba8, 4, 4, 1));
    s.framebuffers.push(kit::fbo(vec![color_tex(0, 0)]));
    // Quadrants of the texture in GL window order: lower-left red, lower-right green,
    // upper-left blue, upper-right white. Pixel (x, y) samples ((x + 1/2)/4, (y + 1/2)/4),
    // NEAREST texel (x, y) (GL 4.6 §8.14.2: floor(u * 4)), so the image comes back as drawn.
    expect_color(&s, |x, y| {
        let c = q[(x / 2 + 2 * (y / 2)) as usize];
        c.iter().map(|v| (*v * 255.0) as u32).collect()
    });
}

#[test]
fn mrt_writes_each_output_to_its_draw_buffer() {
    let mut s = kit::scene_with(
        "mrt",
        GROUP,
        2,
        2,
        vec![
            Command::BindFramebuffer(FramebufferRef::Fbo(0)),
            Command::DrawBuffers(vec![ColorBuffer::Attachment(0), ColorBuffer::Attachment(1)]),
            quad(
                -1.0,
                -1.0,
                1.0,
                1.0,
                0.0,
                Program::Outputs(vec![
                    Source::Constant([1.0, 0.0, 0.0, 1.0]),
                    Source::Constant([0.0, 0.0, 1.0, 1.0]),
                ]),
            ),
            Command::ReadBack(ReadBuffer::Color),
            Command::ReadBuffer(ColorBuffer::Attachment(1)),
            Command::ReadBack(ReadBuffer::Color),
            // glClearBufferfv(GL_COLOR, 1, ..) clears draw buffer 1 only.
            Command::ClearColorBuffer {
                draw_buffer: 1,
                color: [0.0, 1.0, 0.0, 1.0],
            },
            Command::ReadBack(ReadBuffer::Color),
            Command::ReadBuffer(ColorBuffer::Attachment(0)),
            Command::ReadBack(ReadBuffer::Color),
        ],
    );
    s.textures.push(kit::texture(Format::Rgba8, 2, 2, 1));
    s.textures.push(kit::texture(Format::Rgba8, 2, 2, 1));
    s.framebuffers
        .push(kit::fbo(vec![color_tex(0, 0), color_tex(1, 1)]));
    each_stack(|stack, b| {
        let out = ran(stack, b, &s);
        let rb = readbacks(&out, ReadBuffer::Color);
        // Output 0 goes to draw buffer 0 (COLOR_ATTACHMENT0), output 1 to COLOR_ATTACHMENT1.
        check_u32(stack, "attachment 0", rb[0], |_, _| vec![255, 0, 0, 255]);
        check_u32(stack, "attachment 1", rb[1], |_, _| vec![0, 0, 255, 255]);
        check_u32(stack, "attachment 1 cleared", rb[2], |_, _| {
            vec![0, 255, 0, 255]
        });
        check_u32(stack, "attachment 0 kept", rb[3], |_, _| {
            vec![255, 0, 0, 255]
        });
    });
}

/// Texture 0: 4x4 RGBA8 whose column x has R = 40x (A = 255); texture 1: `aux` (attached to
/// COLOR0, or DEPTH for a depth format) cleared by `aux_clear`; then `program` drawn over the
/// 4x4 default framebuffer.
fn effect_scene(name: &str, aux: Format, aux_clear: Command, program: Program) -> Scene {
    let mut c = vec![
        Command::BindFramebuffer(FramebufferRef::Fbo(0)),
        kit::clear(Some([0.0, 0.0, 0.0, 1.0]), None, None),
    ];
    for x in 0..4 {
        let x0 = -1.0 + x as f32 / 2.0;
        c.push(quad(
            x0,
            -1.0,
            x0 + 0.5,
            1.0,
            0.0,
            kit::flat_program([40.0 * x as f32 / 255.0, 0.0, 0.0, 1.0]),
        ));
    }
    c.push(Command::BindFramebuffer(FramebufferRef::Fbo(1)));
    c.push(aux_clear);
    c.push(Command::BindFramebuffer(FramebufferRef::Default));
    c.push(quad(-1.0, -1.0, 1.0, 1.0, 0.0, program));
    c.push(Command::ReadBack(ReadBuffer::Color));
    let mut s = kit::scene_with(name, GROUP, 4, 4, c);
    s.textures.push(kit::texture(Format::Rgba8, 4, 4, 1));
    s.textures.push(kit::texture(aux, 4, 4, 1));
    s.framebuffers.push(kit::fbo(vec![color_tex(0, 0)]));
    let point = if aux.has_depth() {
        AttachmentPoint::Depth
    } else {
        AttachmentPoint::Color(0)
    };
    s.framebuffers.push(kit::fbo(vec![(point, kit::tex(1, 0))]));
    s
}

#[test]
fn depth_of_field_box_mean() {
    let s = effect_scene(
        "dof",
        Format::Depth32f,
        kit::clear(None, Some(1.0), None),
        Program::DepthOfField(DepthOfField {
            color: 0,
            depth: 1,
            focal_depth: 0.0,
            radius_per_depth: 1.0,
            max_radius: 1,
        }),
    );
    // d = 1 everywhere: r = min(1, floor(|1 - 0| * 1)) = 1, a 3x3 box clipped to the
    // texture. Every row is alike, so R's rounded mean is that of the columns in the box:
    // x=0: {0, 40} -> 20; x=1: {0, 40, 80} -> 40; x=2: {40, 80, 120} -> 80; x=3: {80, 120}
    // -> 100 (each division exact). G = B = 0, A = 255.
    let want = [20, 40, 80, 100];
    expect_color(&s, |x, _| vec![want[x as usize], 0, 0, 255]);
}

#[test]
fn motion_blur_samples_along_velocity() {
    let s = effect_scene(
        "motion-blur",
        Format::Rgba16f,
        kit::clear(Some([2.0, 0.0, 0.0, 0.0]), None, None),
        Program::MotionBlur(MotionBlur {
            color: 0,
            velocity: 1,
            samples: 3,
        }),
    );
    // v = (2, 0), samples 3: offsets floor_div(2 (2k - 2), 4) = -1, 0, 1 for k = 0, 1, 2,
    // clamped to the texture. x=0: {0, 0, 40} -> (40 + 1) / 3 = 13; x=1: {0, 40, 80} -> 40;
    // x=2: {40, 80, 120} -> 80; x=3: {80, 120, 120} -> (320 + 1) / 3 = 107.
    let want = [13, 40, 80, 107];
    expect_color(&s, |x, _| vec![want[x as usize], 0, 0, 255]);
}

#[test]
fn depth_blit_copies_depth() {
    let mut s = kit::scene_with(
        "depth-blit",
        GROUP,
        4,
        2,
        vec![
            Command::BindFramebuffer(FramebufferRef::Fbo(0)),
            kit::viewport(8, 4),
            Command::Depth(DepthState {
                enabled: true,
                func: CompareFunc::Always,
                ..Default::default()
            }),
            kit::clear(None, Some(1.0), None),
            quad(-1.0, -1.0, 0.0, 1.0, 0.25, kit::flat_program([0.0; 4])),
            quad(0.0, -1.0, 1.0, 1.0, 0.5, kit::flat_program([0.0; 4])),
            Command::BindDrawFramebuffer(FramebufferRef::Fbo(1)),
            Command::Blit(Blit {
                src: [0, 0, 8, 4],
                dst: [4, 0, 0, 2],
                mask: BlitMask {
                    color: false,
                    depth: true,
                    stencil: false,
                },
                filter: Filter::Nearest,
            }),
            Command::BindReadFramebuffer(FramebufferRef::Fbo(1)),
            Command::ReadBack(ReadBuffer::Depth),
        ],
    );
    s.renderbuffers
        .push(kit::renderbuffer(Format::Depth32f, 8, 4));
    s.renderbuffers
        .push(kit::renderbuffer(Format::Depth32f, 4, 2));
    s.framebuffers.push(kit::fbo(vec![(
        AttachmentPoint::Depth,
        Attachment::Renderbuffer(0),
    )]));
    s.framebuffers.push(kit::fbo(vec![(
        AttachmentPoint::Depth,
        Attachment::Renderbuffer(1),
    )]));
    each_stack(|stack, b| {
        let out = ran(stack, b, &s);
        // Source: x < 4 holds 0.25, x >= 4 holds 0.5. Destination x reversed 8 -> 4:
        // u = (i + 1/2 - 4) * 8/(-4) = 7 - 2i, so i = 0, 1 read 7, 5 (0.5) and i = 2, 3 read 3,
        // 1 (0.25). D32F is copied exactly.
        let rb = readbacks(&out, ReadBuffer::Depth)[0];
        for y in 0..2 {
            for x in 0..4 {
                let want = if x < 2 { 0.5 } else { 0.25 };
                assert_eq!(
                    texel_f32(rb, x, y),
                    vec![want],
                    "{}: ({x}, {y})",
                    stack.name()
                );
            }
        }
    });
}

#[test]
fn generate_mipmap_box_filters_and_level_sampling() {
    let mut s = kit::scene_with(
        "mipmap",
        GROUP,
        1,
        1,
        vec![
            Command::BindFramebuffer(FramebufferRef::Fbo(0)),
            kit::viewport(4, 4),
            kit::clear(Some([0.0, 0.0, 0.0, 1.0]), None, None),
            // The lower-left 2x2 texels white: level 1 texel (0, 0) averages four 1s, the others
            // four 0s; level 2 averages (1, 0, 0, 0) -> 0.25 -> RNE(63.75) = 64.
            quad(-1.0, -1.0, 0.0, 0.0, 0.0, kit::flat_program([1.0; 4])),
            Command::GenerateMipmap(0),
            Command::BindFramebuffer(FramebufferRef::Fbo(1)),
            Command::ReadBack(ReadBuffer::Color),
            Command::BindFramebuffer(FramebufferRef::Default),
            textured_quad(Program::Outputs(vec![Source::Texture {
                texture: 0,
                level: 2,
                filter: Filter::Nearest,
                coord: 0,
            }])),
            Command::ReadBack(ReadBuffer::Color),
        ],
    );
    s.textures.push(kit::texture(Format::Rgba8, 4, 4, 3));
    s.framebuffers.push(kit::fbo(vec![color_tex(0, 0)]));
    s.framebuffers
        .push(kit::fbo(vec![(AttachmentPoint::Color(0), kit::tex(0, 1))]));
    each_stack(|stack, b| {
        let out = ran(stack, b, &s);
        let rb = readbacks(&out, ReadBuffer::Color);
        check_u32(stack, "level 1", rb[0], |x, y| {
            if x == 0 && y == 0 {
                vec![255; 4]
            } else {
                vec![0, 0, 0, 255]
            }
        });
        check_u32(stack, "level 2 sampled", rb[1], |_, _| {
            vec![64, 64, 64, 255]
        });
    });
}

#[test]
fn depth_texture_samples_as_red() {
    let mut s = kit::scene_with(
        "sample-depth",
        GROUP,
        2,
        2,
        vec![
            Command::BindFramebuffer(FramebufferRef::Fbo(0)),
            Command::Depth(DepthState {
                enabled: true,
                func: CompareFunc::Always,
                ..Default::default()
            }),
            kit::clear(None, Some(1.0), None),
            quad(-1.0, -1.0, 0.0, 1.0, 0.0, kit::flat_program([0.0; 4])),
            Command::BindFramebuffer(FramebufferRef::Default),
            textured_quad(Program::Outputs(vec![Source::Texture {
                texture: 0,
                level: 0,
                filter: Filter::Nearest,
                coord: 0,
            }])),
            Command::ReadBack(ReadBuffer::Color),
        ],
    );
    s.textures.push(kit::texture(Format::Depth32f, 2, 2, 1));
    s.framebuffers
        .push(kit::fbo(vec![(AttachmentPoint::Depth, kit::tex(0, 0))]));
    // Depth 0 on the left column, 1 on the right; a depth texture reads (d, 0, 0, 1).
    expect_color(&s, |x, _| vec![if x == 0 { 0 } else { 255 }, 0, 0, 255]);
}
