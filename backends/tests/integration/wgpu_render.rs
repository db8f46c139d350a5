//! The wgpu backend on WgpuVulkan (lavapipe) and WgpuGl: clears, a flat quad, the y flip,
//! facing with culling, stencil, depth and CONSTANT_ALPHA blending. Every expectation is
//! derived by hand in a comment from GL's rules (GL 4.6 chapters 14 and 17).

use crate::wgpu_support::*;
use umbra_backends::{Backend, Kind, Outcome};
use umbra_cases::conformance::kit;
use umbra_cases::ir::*;

const RED: [f32; 4] = [1.0, 0.0, 0.0, 1.0];
const GREEN: [f32; 4] = [0.0, 1.0, 0.0, 1.0];
const BLUE: [f32; 4] = [0.0, 0.0, 1.0, 1.0];

#[test]
fn clears_honour_scissor_and_masks() {
    let s = kit::scene_with(
        "clears",
        GROUP,
        8,
        8,
        vec![
            kit::clear(Some(BLUE), None, None),
            Command::Scissor(Some(Rect {
                x: 0,
                y: 0,
                width: 4,
                height: 4,
            })),
            kit::clear(Some(RED), None, None),
            Command::Scissor(None),
            Command::ColorMask {
                draw_buffer: None,
                mask: [false, true, false, false],
            },
            kit::clear(Some([1.0; 4]), None, None),
            Command::ReadBack(ReadBuffer::Color),
        ],
    );
    each_stack(|stack, b| {
        let out = ran(stack, b, &s);
        // Blue everywhere, then red in the scissor box x < 4, y < 4 (GL: lower-left origin),
        // then only green written to 255 everywhere.
        check_u32(
            stack,
            "colour",
            readbacks(&out, ReadBuffer::Color)[0],
            |x, y| {
                if x < 4 && y < 4 {
                    vec![255, 255, 0, 255]
                } else {
                    vec![0, 255, 255, 255]
                }
            },
        );
        assert!(
            out.diagnostics.is_empty(),
            "{}: {:?}",
            stack.name(),
            out.diagnostics
        );
    });
}

#[test]
fn depth_and_stencil_clears() {
    let s = kit::scene_with(
        "ds-clears",
        GROUP,
        4,
        4,
        vec![
            kit::clear(None, Some(0.25), Some(300)),
            Command::ReadBack(ReadBuffer::Stencil),
            Command::ReadBack(ReadBuffer::Depth),
            Command::Stencil(StencilState {
                enabled: false,
                front: StencilFace {
                    write_mask: 0x0F,
                    ..Default::default()
                },
                back: StencilFace::default(),
            }),
            Command::Scissor(Some(Rect {
                x: 0,
                y: 2,
                width: 4,
                height: 2,
            })),
            kit::clear(None, Some(0.75), Some(0xFF)),
            Command::ReadBack(ReadBuffer::Stencil),
            Command::ReadBack(ReadBuffer::Depth),
        ],
    );
    each_stack(|stack, b| {
        let out = ran(stack, b, &s);
        let st = readbacks(&out, ReadBuffer::Stencil);
        // GL 4.6 §17.4.3.1: the stencil clear value is masked to its low s = 8 bits: 300 & 255 = 44.
        check_u32(stack, "stencil after clear", st[0], |_, _| vec![44]);
        // Front write mask 0x0F and the scissor y >= 2: (44 & !0x0F) | (0xFF & 0x0F) = 32 | 15 = 47.
        check_u32(stack, "masked stencil clear", st[1], |_, y| {
            vec![if y >= 2 { 47 } else { 44 }]
        });
        // D24 of 0.25: 0.25 * (2^24 - 1) = 4194303.75; both neighbours are allowed (GL 4.6
        // §2.3.5.2), every Mesa driver here rounds to nearest: 4194304.
        let d = readbacks(&out, ReadBuffer::Depth);
        check_d24(stack, "depth", d[0], |_, _| 4194304);
        // The scissored depth clear (a quad at z = 0.75): 0.75 * 16777215 = 12582911.25 ->
        // 12582911 in the scissor box y >= 2, the earlier clear below it.
        check_d24(stack, "scissored depth clear", d[1], |_, y| {
            if y >= 2 {
                12582911
            } else {
                4194304
            }
        });
    });
}

#[test]
fn flat_quad_in_lower_left_reads_back_lower_left() {
    let s = kit::scene_with(
        "y-flip",
        GROUP,
        8,
        8,
        vec![
            kit::clear(Some([0.0; 4]), None, None),
            quad(-1.0, -1.0, 0.0, 0.0, 0.0, kit::flat_program(RED)),
            Command::Viewport(Rect {
                x: 4,
                y: 4,
                width: 4,
                height: 4,
            }),
            quad(-1.0, -1.0, 1.0, 1.0, 0.0, kit::flat_program(GREEN)),
            Command::ReadBack(ReadBuffer::Color),
        ],
    );
    // NDC [-1, 0]^2 in an 8x8 viewport is window [0, 4)^2: pixel centres 0.5..3.5, rows
    // counted from the bottom. The second quad fills the viewport x, y in [4, 8).
    expect_color(&s, |x, y| {
        if x < 4 && y < 4 {
            vec![255, 0, 0, 255]
        } else if x >= 4 && y >= 4 {
            vec![0, 255, 0, 255]
        } else {
            vec![0, 0, 0, 0]
        }
    });
}

#[test]
fn facing_follows_gl_winding() {
    let draws = |front_face| {
        vec![
            kit::clear(Some([0.0; 4]), None, None),
            Command::Raster(RasterState {
                cull: Some(CullFace::Back),
                front_face,
            }),
            rect(-1.0, -1.0, 0.0, 1.0, 0.0, true, kit::flat_program(RED)),
            rect(0.0, -1.0, 1.0, 1.0, 0.0, false, kit::flat_program(GREEN)),
            Command::ReadBack(ReadBuffer::Color),
        ]
    };
    let mut commands = draws(FrontFace::Ccw);
    commands.extend(draws(FrontFace::Cw));
    let s = kit::scene_with("facing", GROUP, 8, 4, commands);
    each_stack(|stack, b| {
        let out = ran(stack, b, &s);
        let rb = readbacks(&out, ReadBuffer::Color);
        // GL_CCW: the counter-clockwise (in GL window coordinates, y up) left half is front and
        // kept, the clockwise right half is back and culled. GL_CW: the reverse.
        check_u32(stack, "CCW front", rb[0], |x, _| {
            if x < 4 {
                vec![255, 0, 0, 255]
            } else {
                vec![0; 4]
            }
        });
        check_u32(stack, "CW front", rb[1], |x, _| {
            if x >= 4 {
                vec![0, 255, 0, 255]
            } else {
                vec![0; 4]
            }
        });
    });
}

fn stencil(func: CompareFunc, reference: i32, dppass: StencilOp) -> Command {
    let face = StencilFace {
        func,
        reference,
        dppass,
        ..Default::default()
    };
    Command::Stencil(StencilState {
        enabled: true,
        front: face,
        back: face,
    })
}

#[test]
fn stencil_replace_incr_and_truncated_reference() {
    let s = kit::scene_with(
        "stencil",
        GROUP,
        8,
        8,
        vec![
            kit::clear(Some([0.0; 4]), None, Some(0)),
            stencil(CompareFunc::Always, 5, StencilOp::Replace),
            quad(-1.0, -1.0, 0.0, 1.0, 0.0, kit::flat_program(RED)),
            stencil(CompareFunc::Equal, 5, StencilOp::Incr),
            quad(-1.0, -1.0, 1.0, 1.0, 0.0, kit::flat_program(GREEN)),
            stencil(CompareFunc::Always, 300, StencilOp::Replace),
            quad(-1.0, 0.0, 1.0, 1.0, 0.0, kit::flat_program(BLUE)),
            Command::ReadBack(ReadBuffer::Stencil),
            Command::ReadBack(ReadBuffer::Color),
            // INCR saturates: 254 + 1 + 1 = 255 (INCR_WRAP would give 0).
            kit::clear(None, None, Some(254)),
            stencil(CompareFunc::Always, 0, StencilOp::Incr),
            quad(-1.0, -1.0, 1.0, 1.0, 0.0, kit::flat_program(RED)),
            quad(-1.0, -1.0, 1.0, 1.0, 0.0, kit::flat_program(RED)),
            Command::ReadBack(ReadBuffer::Stencil),
        ],
    );
    each_stack(|stack, b| {
        let out = ran(stack, b, &s);
        let st = readbacks(&out, ReadBuffer::Stencil);
        // Left half (x < 4) REPLACE 5; then EQUAL 5 passes only there and INCR makes it 6, the
        // right half fails and KEEPs 0; then the top half (y >= 4) REPLACE with reference 300,
        // which wgpu/Vulkan truncate to 300 & 255 = 44 (GL would clamp to 255).
        // Colour: top half blue, bottom-left green (EQUAL passed), bottom-right red? No: the
        // red quad covered only x < 4 and the green one passed only there, so bottom-right is
        // the clear colour.
        check_u32(
            stack,
            "colour",
            readbacks(&out, ReadBuffer::Color)[0],
            |x, y| {
                if y >= 4 {
                    vec![0, 0, 255, 255]
                } else if x < 4 {
                    vec![0, 255, 0, 255]
                } else {
                    vec![0; 4]
                }
            },
        );
        check_u32(stack, "stencil", st[0], |x, y| {
            vec![if y >= 4 {
                44
            } else if x < 4 {
                6
            } else {
                0
            }]
        });
        check_u32(stack, "INCR saturates", st[1], |_, _| vec![255]);
    });
}

#[test]
fn depth_less() {
    let mut s = kit::scene_with(
        "depth-less",
        GROUP,
        8,
        4,
        vec![
            kit::clear(Some([0.0; 4]), Some(1.0), None),
            Command::Depth(DepthState {
                enabled: true,
                func: CompareFunc::Less,
                ..Default::default()
            }),
            quad(-1.0, -1.0, 0.0, 1.0, 0.25, kit::flat_program(RED)),
            quad(-1.0, -1.0, 1.0, 1.0, 0.75, kit::flat_program(GREEN)),
            Command::ReadBack(ReadBuffer::Color),
            Command::ReadBack(ReadBuffer::Depth),
            // The same in an FBO with a DEPTH_COMPONENT32F renderbuffer (read back exactly).
            Command::BindFramebuffer(FramebufferRef::Fbo(0)),
            kit::clear(Some([0.0; 4]), Some(1.0), None),
            quad(-1.0, -1.0, 0.0, 1.0, 0.3, kit::flat_program(RED)),
            quad(-1.0, -1.0, 1.0, 1.0, 0.75, kit::flat_program(GREEN)),
            Command::ReadBack(ReadBuffer::Color),
            Command::ReadBack(ReadBuffer::Depth),
        ],
    );
    s.textures.push(kit::texture(Format::Rgba8, 8, 4, 1));
    s.renderbuffers
        .push(kit::renderbuffer(Format::Depth32f, 8, 4));
    s.framebuffers.push(Framebuffer {
        attachments: vec![
            (AttachmentPoint::Color(0), kit::tex(0, 0)),
            (AttachmentPoint::Depth, Attachment::Renderbuffer(0)),
        ],
    });
    each_stack(|stack, b| {
        let out = ran(stack, b, &s);
        let c = readbacks(&out, ReadBuffer::Color);
        let d = readbacks(&out, ReadBuffer::Depth);
        // Window z = z/w with depth range [0, 1]. Left half: 0.25 < 1 passes (red); then 0.75
        // < 0.25 fails on the left and 0.75 < 1 passes on the right (green).
        for rb in [c[0], c[1]] {
            check_u32(stack, "colour", rb, |x, _| {
                if x < 4 {
                    vec![255, 0, 0, 255]
                } else {
                    vec![0, 255, 0, 255]
                }
            });
        }
        // D24: round(0.25 * 16777215) = 4194304 (4194303.75), round(0.75 * 16777215) =
        // 12582911 (12582911.25); nearest on every Mesa driver.
        check_d24(
            stack,
            "D24",
            d[0],
            |x, _| if x < 4 { 4194304 } else { 12582911 },
        );
        // D32F stores window z as is: 0.3f and 0.75.
        for y in 0..4 {
            for x in 0..8 {
                let want = if x < 4 { 0.3f32 } else { 0.75 };
                assert_eq!(
                    texel_f32(d[1], x, y),
                    vec![want],
                    "{}: D32F ({x}, {y})",
                    stack.name()
                );
            }
        }
    });
}

fn constant_alpha_scene() -> Scene {
    let ca = BlendComponent {
        equation: BlendEquation::Add,
        src: BlendFactor::ConstantAlpha,
        dst: BlendFactor::One,
    };
    let mut s = kit::scene_with(
        "constant-alpha-rgba32f",
        GROUP,
        4,
        4,
        vec![
            Command::BindFramebuffer(FramebufferRef::Fbo(0)),
            kit::clear(Some([0.5, 0.25, 2.0, 1.0]), None, None),
            Command::Blend {
                draw_buffer: None,
                state: BlendState {
                    enabled: true,
                    color: ca,
                    alpha: ca,
                },
            },
            Command::BlendColor([0.9, 0.1, 0.7, 0.5]),
            quad(
                -1.0,
                -1.0,
                1.0,
                1.0,
                0.0,
                kit::flat_program([1.0, 2.0, 4.0, 8.0]),
            ),
            Command::ReadBack(ReadBuffer::Color),
        ],
    );
    s.textures.push(kit::texture(Format::Rgba32f, 4, 4, 1));
    s.framebuffers.push(Framebuffer {
        attachments: vec![(AttachmentPoint::Color(0), kit::tex(0, 0))],
    });
    s
}

#[test]
fn constant_alpha_blending_on_rgba32f_is_exact() {
    let s = constant_alpha_scene();
    each_stack(|stack, b| {
        let out = match b.run(&s) {
            Outcome::Ran(out) => out,
            // wgpu's GL backend: Rgba32Float is not renderable and FLOAT32_BLENDABLE is absent.
            Outcome::Unsupported(why) if stack.kind == Kind::WgpuGl => {
                assert!(
                    why.contains("Rgba32f"),
                    "{}: reason names the format: {why}",
                    stack.name()
                );
                eprintln!("{}: unsupported as expected: {why}", stack.name());
                return;
            }
            Outcome::Unsupported(why) => panic!("{}: {why}", stack.name()),
        };
        // Float targets do not clamp (GL 4.6 §17.3.6). CONSTANT_ALPHA is 0.5 for every channel:
        // (1, 2, 4, 8) * 0.5 + (0.5, 0.25, 2, 1) = (1, 1.25, 4, 5), exact in binary32. Mapping it
        // to the constant's colour would give r = 0.9 + 0.5 instead.
        let rb = readbacks(&out, ReadBuffer::Color)[0];
        for y in 0..4 {
            for x in 0..4 {
                assert_eq!(
                    texel_f32(rb, x, y),
                    vec![1.0, 1.25, 4.0, 5.0],
                    "{}: ({x}, {y})",
                    stack.name()
                );
            }
        }
    });
}

#[test]
fn constant_color_with_constant_alpha_needs_one_constant() {
    let comp = BlendComponent {
        equation: BlendEquation::Add,
        src: BlendFactor::ConstantColor,
        dst: BlendFactor::OneMinusConstantAlpha,
    };
    let mk = |c: [f32; 4]| {
        kit::scene_with(
            "constant-mix",
            GROUP,
            4,
            4,
            vec![
                Command::Blend {
                    draw_buffer: None,
                    state: BlendState {
                        enabled: true,
                        color: comp,
                        alpha: comp,
                    },
                },
                Command::BlendColor(c),
                quad(-1.0, -1.0, 1.0, 1.0, 0.0, kit::flat_program(RED)),
                Command::ReadBack(ReadBuffer::Color),
            ],
        )
    };
    each_stack(|stack, b| {
        // RGB (0.2, 0.4, 0.6) differ from alpha 0.5: no single wgpu constant serves both.
        match b.run(&mk([0.2, 0.4, 0.6, 0.5])) {
            Outcome::Unsupported(why) => assert!(why.contains("CONSTANT_ALPHA"), "{why}"),
            Outcome::Ran(_) => panic!("{}: a mixed constant ran", stack.name()),
        }
        // With RGB equal to alpha (all 0.5) the constant is the same either way: src 1 * 0.5,
        // dst 0 * 0.5: R = 0.5 -> RNE(127.5) = 128, A = 0.5 -> 128, G = B = 0.
        let out = ran(stack, b, &mk([0.5; 4]));
        check_u32(
            stack,
            "colour",
            readbacks(&out, ReadBuffer::Color)[0],
            |_, _| vec![128, 0, 0, 128],
        );
    });
}

#[test]
fn incomplete_framebuffer_reports_status_and_error() {
    let mut s = kit::scene_with(
        "incomplete",
        GROUP,
        4,
        4,
        vec![
            Command::BindFramebuffer(FramebufferRef::Fbo(0)),
            kit::clear(Some(RED), None, None),
            Command::ReadBack(ReadBuffer::Color),
        ],
    );
    // A depth format on a colour attachment point is INCOMPLETE_ATTACHMENT (GL 4.6 §9.4.1).
    s.renderbuffers
        .push(kit::renderbuffer(Format::Depth16, 4, 4));
    s.framebuffers.push(Framebuffer {
        attachments: vec![(AttachmentPoint::Color(0), Attachment::Renderbuffer(0))],
    });
    each_stack(|stack, b| {
        let out = ran(stack, b, &s);
        assert_eq!(
            out.diagnostics,
            vec![
                (
                    0,
                    Diagnostic::DrawFramebufferStatus(FramebufferStatus::IncompleteAttachment)
                ),
                (
                    0,
                    Diagnostic::ReadFramebufferStatus(FramebufferStatus::IncompleteAttachment)
                ),
                (1, Diagnostic::Error(GlError::InvalidFramebufferOperation)),
                (2, Diagnostic::Error(GlError::InvalidFramebufferOperation)),
            ],
            "{}",
            stack.name()
        );
        assert!(out.readbacks.is_empty());
    });
}

#[test]
fn rgb32f_is_unsupported_with_reason() {
    let mut s = kit::scene_with(
        "rgb32f",
        GROUP,
        4,
        4,
        vec![Command::ReadBack(ReadBuffer::Color)],
    );
    s.textures.push(kit::texture(Format::Rgb32f, 4, 4, 1));
    each_stack(|stack, b| match b.run(&s) {
        Outcome::Unsupported(why) => assert!(why.contains("RGB32F"), "{}: {why}", stack.name()),
        Outcome::Ran(_) => panic!("{}: RGB32F ran", stack.name()),
    });
}

#[test]
fn two_sided_stencil_needs_one_reference_when_both_faces_draw() {
    let front = StencilFace {
        func: CompareFunc::Always,
        reference: 1,
        dppass: StencilOp::Replace,
        ..Default::default()
    };
    let back = StencilFace {
        reference: 2,
        ..front
    };
    let tris = |c: Command| match c {
        Command::Draw(d) => d.vertices,
        _ => unreachable!("rect() is a draw"),
    };
    let mk = |both: bool| {
        // One draw: the left half counter-clockwise, and with `both` the right half clockwise.
        let mut vertices = tris(rect(
            -1.0,
            -1.0,
            0.0,
            1.0,
            0.0,
            true,
            kit::flat_program(RED),
        ));
        if both {
            vertices.extend(tris(rect(
                0.0,
                -1.0,
                1.0,
                1.0,
                0.0,
                false,
                kit::flat_program(RED),
            )));
        }
        let c = vec![
            kit::clear(None, None, Some(0)),
            Command::Stencil(StencilState {
                enabled: true,
                front,
                back,
            }),
            Command::Draw(Draw {
                vertices,
                program: kit::flat_program(RED),
            }),
            Command::ReadBack(ReadBuffer::Stencil),
        ];
        kit::scene_with("two-sided", GROUP, 4, 2, c)
    };
    each_stack(|stack, b| {
        // Only counter-clockwise (front) triangles: the front reference 1 serves; left half 1.
        let out = ran(stack, b, &mk(false));
        check_u32(
            stack,
            "front only",
            readbacks(&out, ReadBuffer::Stencil)[0],
            |x, _| vec![if x < 2 { 1 } else { 0 }],
        );
        // A draw with both faces needs references 1 and 2 at once: WebGPU has one.
        match b.run(&mk(true)) {
            Outcome::Unsupported(why) => {
                assert!(why.contains("references"), "{}: {why}", stack.name())
            }
            Outcome::Ran(_) => panic!("{}: two references ran", stack.name()),
        }
    });
}

#[test]
fn snorm_target_clears_and_draws() {
    let c = [-1.0, -0.25, 0.75, 1.0];
    let mut s = kit::scene_with(
        "snorm",
        GROUP,
        4,
        4,
        vec![
            Command::BindFramebuffer(FramebufferRef::Fbo(0)),
            kit::clear(Some(c), None, None),
            Command::ReadBack(ReadBuffer::Color),
            Command::Scissor(Some(Rect {
                x: 0,
                y: 0,
                width: 2,
                height: 4,
            })),
            quad(
                -1.0,
                -1.0,
                1.0,
                1.0,
                0.0,
                kit::flat_program([0.25, 2.0, -2.0, 0.0]),
            ),
            Command::ReadBack(ReadBuffer::Color),
        ],
    );
    s.textures.push(kit::texture(Format::Rgba8Snorm, 4, 4, 1));
    s.framebuffers.push(Framebuffer {
        attachments: vec![(AttachmentPoint::Color(0), kit::tex(0, 0))],
    });
    each_stack(|stack, b| {
        let out = match b.run(&s) {
            Outcome::Ran(out) => out,
            Outcome::Unsupported(why) => {
                assert!(why.contains("Rgba8Snorm"), "{}: {why}", stack.name());
                eprintln!("{}: {why}", stack.name());
                return;
            }
        };
        let rb = readbacks(&out, ReadBuffer::Color);
        let texel = |r: &Readback, x: u32, y: u32| -> Vec<i32> {
            let i = ((y * 4 + x) * 4) as usize;
            match &r.image.texels {
                Texels::Snorm(t) => t[i..i + 4].to_vec(),
                other => panic!("{other:?}"),
            }
        };
        // round(f * 127), clamped to [-1, 1] first (GL 4.6 §2.3.5.1, Vulkan 1.3 §3.9.4): -1 ->
        // -127, -0.25 -> -31.75 -> -32, 0.75 -> 95.25 -> 95, 1 -> 127; the draw (x < 2): 0.25 ->
        // 31.75 -> 32, 2 -> 127, -2 -> -127, 0 -> 0. Measured exception: lavapipe stores
        // clamp(RNE(fl(x * 127)), -128, 127) for a fragment output (no clamp to -1 first), so
        // -2 stores -128 there (-1.003 gives -127, -1.004 gives -128).
        let neg2 = if stack.kind == Kind::Vulkan {
            -128
        } else {
            -127
        };
        for y in 0..4 {
            for x in 0..4 {
                assert_eq!(
                    texel(rb[0], x, y),
                    vec![-127, -32, 95, 127],
                    "{}: clear",
                    stack.name()
                );
                let want = if x < 2 {
                    vec![32, 127, neg2, 0]
                } else {
                    vec![-127, -32, 95, 127]
                };
                assert_eq!(
                    texel(rb[1], x, y),
                    want,
                    "{}: draw ({x}, {y})",
                    stack.name()
                );
            }
        }
    });
}

#[test]
fn rgba16f_reads_back_widened() {
    let mut s = kit::scene_with(
        "rgba16f",
        GROUP,
        2,
        2,
        vec![
            Command::BindFramebuffer(FramebufferRef::Fbo(0)),
            kit::viewport(2, 2),
            kit::clear(Some([0.25, -2.5, 65504.0, 1.0]), None, None),
            quad(
                -1.0,
                -1.0,
                1.0,
                0.0,
                0.0,
                kit::flat_program([-0.125, 3.0, 1000.5, 0.0]),
            ),
            Command::ReadBack(ReadBuffer::Color),
        ],
    );
    s.textures.push(kit::texture(Format::Rgba16f, 2, 2, 1));
    s.framebuffers.push(Framebuffer {
        attachments: vec![(AttachmentPoint::Color(0), kit::tex(0, 0))],
    });
    each_stack(|stack, b| {
        let out = ran(stack, b, &s);
        let rb = readbacks(&out, ReadBuffer::Color)[0];
        // All values are binary16 numbers (65504 is the largest; 1000.5 lies in [512, 1024),
        // where the spacing is 0.5), so they store and widen exactly; the quad covers the
        // bottom row (y = 0).
        for y in 0..2 {
            for x in 0..2 {
                let want = if y == 0 {
                    vec![-0.125, 3.0, 1000.5, 0.0]
                } else {
                    vec![0.25, -2.5, 65504.0, 1.0]
                };
                assert_eq!(texel_f32(rb, x, y), want, "{}: ({x}, {y})", stack.name());
            }
        }
    });
}

#[test]
fn one_image_at_two_draw_buffers_is_cleared_but_not_drawn() {
    // One renderbuffer at COLOR0 and COLOR1, both draw buffers. A clear writes it through each
    // (one value: defined); a draw would make it two colour targets of one render pass, which
    // wgpu refuses, so the scene is reported unsupported instead of failing in wgpu.
    let mut s = kit::scene_with(
        "one-image-two-draw-buffers",
        GROUP,
        4,
        4,
        vec![
            Command::BindFramebuffer(FramebufferRef::Fbo(0)),
            Command::DrawBuffers(vec![ColorBuffer::Attachment(0), ColorBuffer::Attachment(1)]),
            kit::clear(Some(BLUE), None, None),
            Command::ReadBack(ReadBuffer::Color),
        ],
    );
    s.renderbuffers = vec![kit::renderbuffer(Format::Rgba8, 4, 4)];
    s.framebuffers = vec![kit::fbo(vec![
        (AttachmentPoint::Color(0), Attachment::Renderbuffer(0)),
        (AttachmentPoint::Color(1), Attachment::Renderbuffer(0)),
    ])];
    let mut drawn = s.clone();
    drawn.commands.insert(
        3,
        quad(
            -1.0,
            -1.0,
            1.0,
            1.0,
            0.5,
            Program::Outputs(vec![Source::Constant(RED), Source::Constant(GREEN)]),
        ),
    );
    each_stack(|stack, b| {
        let out = ran(stack, b, &s);
        let r = readbacks(&out, ReadBuffer::Color)[0];
        assert_eq!(texel_u32(r, 1, 1), vec![0, 0, 255, 255], "{}", stack.name());
        match b.run(&drawn) {
            Outcome::Unsupported(why) => {
                assert!(why.contains("two draw buffers"), "{}: {why}", stack.name())
            }
            Outcome::Ran(_) => panic!("{}: ran a draw wgpu refuses", stack.name()),
        }
    });
}
