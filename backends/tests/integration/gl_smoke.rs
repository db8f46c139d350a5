//! Smoke tests of the GL backend on llvmpipe, softpipe and zink. A driver is chosen by the
//! environment when libEGL loads, so each stack runs in its own child process: the test for a
//! stack re-runs the test binary with only `gl_smoke::stack_child` selected and the stack's env set.
//!
//! Expected values are derived by hand in each check. With UMBRA_REQUIRE_BACKENDS=1 a stack
//! that cannot be opened fails; otherwise it is reported and its test returns.

use std::time::Instant;

use umbra_backends::gl::GlBackend;
use umbra_backends::{Backend, Outcome, Stack};
use umbra_cases::conformance::kit;
use umbra_cases::ir::*;

use crate::gl_support::{in_child, open_in_child};

#[test]
fn llvmpipe() {
    in_child("gl_smoke::stack_child", Stack::gl_llvmpipe());
}

#[test]
fn softpipe() {
    in_child("gl_smoke::stack_child", Stack::gl_softpipe());
}

#[test]
fn zink() {
    in_child("gl_smoke::stack_child", Stack::gl_zink());
}

/// The body of a stack's test, run only in the child process that `in_child` starts.
#[test]
#[ignore = "run by the llvmpipe/softpipe/zink tests in a child process with the stack's env"]
fn stack_child() {
    let Some((stack, mut gl)) = open_in_child() else {
        return;
    };
    let name = stack.name();
    let caps = gl.capabilities().clone();
    eprintln!(
        "{name}: {} / {}; GL {}.{}, ARB_clip_control {}, ARB_draw_buffers_blend {}, \
         GL_MAX_DRAW_BUFFERS {}, not renderable {:?}",
        gl.info().renderer,
        gl.info().version,
        caps.version.0,
        caps.version.1,
        caps.clip_control,
        caps.draw_buffers_blend,
        caps.max_draw_buffers,
        caps.not_renderable
    );
    clear_color(&mut gl);
    drawn_depth(&mut gl, &stack, caps.clip_control);
    clear_depth(&mut gl);
    clear_stencil(&mut gl);
    flat_quad(&mut gl, caps.clip_control);
    float_fbo(&mut gl);
    incomplete_fbo(&mut gl);
    linear_depth_blit(&mut gl);
    if caps.clip_control {
        texture_level(&mut gl);
        post_effects(&mut gl);
    }
    timing(&mut gl, caps.clip_control);
}

fn ran(gl: &mut GlBackend, s: &Scene) -> RunOutput {
    match gl.run(s) {
        Outcome::Ran(out) => out,
        Outcome::Unsupported(why) => panic!("{}: unsupported: {why}", s.name),
    }
}

/// glClearColor(1, 0, 0, 1) on the RGBA8 default framebuffer: each channel is
/// RNE(c * 255), so every texel reads (255, 0, 0, 255); no diagnostics.
fn clear_color(gl: &mut GlBackend) {
    let s = kit::scene_with(
        "smoke",
        "smoke",
        4,
        3,
        vec![
            kit::clear(Some([1.0, 0.0, 0.0, 1.0]), None, None),
            Command::ReadBack(ReadBuffer::Color),
        ],
    );
    let out = ran(gl, &s);
    assert_eq!(out.diagnostics, vec![]);
    assert_eq!(out.readbacks.len(), 1);
    let r = &out.readbacks[0];
    assert_eq!(
        (
            r.command,
            r.format,
            r.image.width,
            r.image.height,
            r.image.channels
        ),
        (1, Format::Rgba8, 4, 3, 4)
    );
    assert_eq!(r.image.texels, Texels::Unorm([255, 0, 0, 255].repeat(12)));
}

/// glClearDepth(0.5) into D24: 0.5 * (2^24 - 1) = 8388607.5, rounded to nearest even:
/// 8388608 = 0x800000 on all three drivers. softpipe's clear rounds even though its rasterizer
/// truncates (see `drawn_depth`): measured here, the clear path packs with rounding.
fn clear_depth(gl: &mut GlBackend) {
    let s = kit::scene_with(
        "smoke",
        "smoke",
        2,
        2,
        vec![
            kit::clear(None, Some(0.5), None),
            Command::ReadBack(ReadBuffer::Depth),
        ],
    );
    let out = ran(gl, &s);
    assert_eq!(out.diagnostics, vec![]);
    let r = &out.readbacks[0];
    assert_eq!((r.format, r.image.channels), (Format::Depth24Stencil8, 1));
    assert_eq!(r.image.texels, Texels::Unorm(vec![0x80_0000; 4]));
}

/// glClearStencil(0x15A) masks the value to the 8 stencil bits: 0x5A; the scissor limits the
/// clear to x in [1, 3), y in [0, 1) of a 3x2 buffer first cleared to 7.
fn clear_stencil(gl: &mut GlBackend) {
    let s = kit::scene_with(
        "smoke",
        "smoke",
        3,
        2,
        vec![
            kit::clear(None, None, Some(7)),
            Command::Scissor(Some(Rect {
                x: 1,
                y: 0,
                width: 2,
                height: 1,
            })),
            kit::clear(None, None, Some(0x15A)),
            Command::ReadBack(ReadBuffer::Stencil),
        ],
    );
    let out = ran(gl, &s);
    assert_eq!(out.diagnostics, vec![]);
    // Rows bottom-up: row 0 is (7, 0x5A, 0x5A), row 1 untouched.
    assert_eq!(
        out.readbacks[0].image.texels,
        Texels::Stencil(vec![7, 0x5A, 0x5A, 7, 7, 7])
    );
}

fn quad(program: Program) -> Command {
    quad_at(0.0, program)
}

/// A draw covering the whole viewport at clip depth `z`.
fn quad_at(z: f32, program: Program) -> Command {
    Command::Draw(Draw {
        vertices: kit::full_viewport(z),
        program,
    })
}

/// A quad at clip z = 0.5 (w = 1) with GL_ZERO_TO_ONE gives window z = 0.5 everywhere (a
/// constant plane). Stored in D24: 0.5 * (2^24 - 1) = 8388607.5; llvmpipe and zink round to
/// nearest even (0x800000), softpipe's rasterizer truncates (0x7FFFFF), per the notes.
fn drawn_depth(gl: &mut GlBackend, stack: &Stack, clip_control: bool) {
    if !clip_control {
        return;
    }
    let s = kit::scene_with(
        "smoke",
        "smoke",
        2,
        2,
        vec![
            kit::clear(None, Some(1.0), None),
            Command::Depth(DepthState {
                enabled: true,
                func: CompareFunc::Always,
                ..DepthState::default()
            }),
            quad_at(0.5, Program::Outputs(vec![])),
            Command::ReadBack(ReadBuffer::Depth),
        ],
    );
    let out = ran(gl, &s);
    assert_eq!(out.diagnostics, vec![]);
    let expected = if *stack == Stack::gl_softpipe() {
        0x7F_FFFF
    } else {
        0x80_0000
    };
    assert_eq!(
        out.readbacks[0].image.texels,
        Texels::Unorm(vec![expected; 4])
    );
}

/// Two triangles covering clip space [-1, 1]^2 cover every pixel centre of the viewport; the
/// constant (0, 1, 0.5, 1) converts to RNE(0.5 * 255 = 127.5) = 128 for blue. Without
/// ARB_clip_control the scene must be refused, naming the extension.
fn flat_quad(gl: &mut GlBackend, clip_control: bool) {
    let s = kit::scene_with(
        "smoke",
        "smoke",
        8,
        8,
        vec![
            kit::clear(Some([0.0, 0.0, 0.0, 0.0]), None, None),
            quad(Program::Outputs(vec![Source::Constant([
                0.0, 1.0, 0.5, 1.0,
            ])])),
            Command::ReadBack(ReadBuffer::Color),
        ],
    );
    if !clip_control {
        match gl.run(&s) {
            Outcome::Unsupported(why) => assert!(why.contains("ARB_clip_control"), "{why}"),
            Outcome::Ran(_) => panic!("a draw ran without clip control"),
        }
        return;
    }
    let out = ran(gl, &s);
    assert_eq!(out.diagnostics, vec![]);
    assert_eq!(
        out.readbacks[0].image.texels,
        Texels::Unorm([0, 255, 128, 255].repeat(64))
    );
}

/// An RGBA32F texture FBO cleared to (0.25, -2.5, 1e10, 3): float colour buffers store clear
/// values unclamped and exactly (each is a binary32 value), read back as GL_FLOAT.
fn float_fbo(gl: &mut GlBackend) {
    let mut s = kit::scene_with(
        "smoke",
        "smoke",
        4,
        4,
        vec![
            Command::BindFramebuffer(FramebufferRef::Fbo(0)),
            kit::clear(Some([0.25, -2.5, 1e10, 3.0]), None, None),
            Command::ReadBack(ReadBuffer::Color),
        ],
    );
    s.textures.push(kit::texture(Format::Rgba32f, 2, 3, 1));
    s.framebuffers.push(Framebuffer {
        attachments: vec![(AttachmentPoint::Color(0), kit::tex(0, 0))],
    });
    let out = ran(gl, &s);
    assert_eq!(out.diagnostics, vec![]);
    let r = &out.readbacks[0];
    assert_eq!(
        (r.format, r.image.width, r.image.height),
        (Format::Rgba32f, 2, 3)
    );
    assert_eq!(
        r.image.texels,
        Texels::Float([0.25, -2.5, 1e10, 3.0].repeat(6))
    );
}

/// A framebuffer object with no attachment is FRAMEBUFFER_INCOMPLETE_MISSING_ATTACHMENT
/// (GL 4.6 §9.4.2) for both targets that BindFramebuffer binds; a clear on it is then
/// INVALID_FRAMEBUFFER_OPERATION (§9.4.4).
fn incomplete_fbo(gl: &mut GlBackend) {
    let mut s = kit::scene_with(
        "smoke",
        "smoke",
        2,
        2,
        vec![
            Command::BindFramebuffer(FramebufferRef::Fbo(0)),
            kit::clear(Some([1.0; 4]), None, None),
        ],
    );
    s.framebuffers.push(Framebuffer::default());
    let out = ran(gl, &s);
    assert_eq!(
        out.diagnostics,
        vec![
            (
                0,
                Diagnostic::DrawFramebufferStatus(FramebufferStatus::IncompleteMissingAttachment)
            ),
            (
                0,
                Diagnostic::ReadFramebufferStatus(FramebufferStatus::IncompleteMissingAttachment)
            ),
            (1, Diagnostic::Error(GlError::InvalidFramebufferOperation)),
        ]
    );
}

/// glBlitFramebuffer with the depth bit and GL_LINEAR is INVALID_OPERATION (GL 4.6 §18.3.1),
/// and nothing is copied: a later read still sees the cleared 0.
fn linear_depth_blit(gl: &mut GlBackend) {
    let mut s = kit::scene_with(
        "smoke",
        "smoke",
        2,
        2,
        vec![
            Command::BindFramebuffer(FramebufferRef::Fbo(0)),
            kit::clear(None, Some(1.0), None),
            Command::BindDrawFramebuffer(FramebufferRef::Default),
            kit::clear(None, Some(0.0), None),
            Command::Blit(Blit {
                src: [0, 0, 2, 2],
                dst: [0, 0, 2, 2],
                mask: BlitMask {
                    color: false,
                    depth: true,
                    stencil: false,
                },
                filter: Filter::Linear,
            }),
            Command::BindReadFramebuffer(FramebufferRef::Default),
            Command::ReadBack(ReadBuffer::Depth),
        ],
    );
    s.renderbuffers
        .push(kit::renderbuffer(Format::Depth24Stencil8, 2, 2));
    s.framebuffers.push(Framebuffer {
        attachments: vec![(AttachmentPoint::DepthStencil, Attachment::Renderbuffer(0))],
    });
    let out = ran(gl, &s);
    assert_eq!(
        out.diagnostics,
        vec![(4, Diagnostic::Error(GlError::InvalidOperation))]
    );
    assert_eq!(out.readbacks[0].image.texels, Texels::Unorm(vec![0; 4]));
}

/// Warm per-case time of a small scene (64x64: clear, a quad when the stack can draw, one
/// read-back), reported, not asserted.
fn timing(gl: &mut GlBackend, clip_control: bool) {
    let mut commands = vec![kit::clear(Some([0.0, 0.0, 0.0, 1.0]), Some(1.0), Some(0))];
    if clip_control {
        commands.push(quad(Program::Outputs(vec![Source::Constant([
            0.5, 0.25, 1.0, 1.0,
        ])])));
    }
    commands.push(Command::ReadBack(ReadBuffer::Color));
    let s = kit::scene_with("smoke", "smoke", 64, 64, commands);
    for _ in 0..5 {
        ran(gl, &s);
    }
    let mut times: Vec<f64> = (0..50)
        .map(|_| {
            let t = Instant::now();
            ran(gl, &s);
            t.elapsed().as_secs_f64() * 1e3
        })
        .collect();
    times.sort_by(f64::total_cmp);
    eprintln!(
        "{}: warm small case median {:.3} ms (min {:.3}, max {:.3})",
        gl.info().stack.name(),
        times[25],
        times[0],
        times[49]
    );
}

fn with_varying(c: Command, varying: [f32; 4]) -> Command {
    match c {
        Command::Draw(mut d) => {
            for v in &mut d.vertices {
                v.varyings = vec![varying];
            }
            Command::Draw(d)
        }
        other => other,
    }
}

/// textureLod(t, (0.5, 0.5), 1) of a 2-level 2x2 texture whose level 0 is cleared red and level
/// 1 (1x1) green reads level 1 with either filter (one texel, clamp to edge): every pixel is
/// (0, 255, 0, 255). A non-mipmapped minification filter would read level 0 (red).
fn texture_level(gl: &mut GlBackend) {
    for filter in [Filter::Nearest, Filter::Linear] {
        let mut s = kit::scene_with(
            "smoke",
            "smoke",
            2,
            2,
            vec![
                Command::BindFramebuffer(FramebufferRef::Fbo(0)),
                kit::clear(Some([1.0, 0.0, 0.0, 1.0]), None, None),
                Command::BindFramebuffer(FramebufferRef::Fbo(1)),
                kit::clear(Some([0.0, 1.0, 0.0, 1.0]), None, None),
                Command::BindFramebuffer(FramebufferRef::Default),
                with_varying(
                    quad(Program::Outputs(vec![Source::Texture {
                        texture: 0,
                        level: 1,
                        filter,
                        coord: 0,
                    }])),
                    [0.5, 0.5, 0.0, 0.0],
                ),
                Command::ReadBack(ReadBuffer::Color),
            ],
        );
        s.textures.push(kit::texture(Format::Rgba8, 2, 2, 2));
        s.framebuffers
            .extend([kit::texture_fbo(0, 0), kit::texture_fbo(0, 1)]);
        let out = ran(gl, &s);
        assert_eq!(out.diagnostics, vec![]);
        assert_eq!(
            out.readbacks[0].image.texels,
            Texels::Unorm([0, 255, 0, 255].repeat(4)),
            "{filter:?}"
        );
    }
}

/// DepthOfField and MotionBlur on a 2x1 colour texture with texel 0 = (255, 0, 0, 255) and
/// texel 1 = (0, 0, 0, 255), drawn into a 2x1 default framebuffer.
///
/// DepthOfField, depth 1.0 everywhere, focal 0, 1.5 per depth, max 4: r = min(4, floor(1.5)) = 1;
/// the box x in [p - 1, p + 1] clipped to [0, 1] is both texels for p = 0 and p = 1:
/// R = (255 + 0 + 1) / 2 = 128, A = (510 + 1) / 2 = 255 → both pixels (128, 0, 0, 255).
///
/// MotionBlur, velocity (1, 0): v = (floor(1.5), floor(0.5)) = (1, 0); 2 samples, den = 2:
/// k = 0 offset floor_div(-1, 2) = -1, k = 1 offset floor_div(1, 2) = 0. p = 0 samples x = -1
/// (clamped to 0) and 0 → (255, 0, 0, 255); p = 1 samples 0 and 1 → (128, 0, 0, 255). (A
/// truncating division would give offset 0 twice and (0, 0, 0, 255) at p = 1.)
fn post_effects(gl: &mut GlBackend) {
    let dof = Program::DepthOfField(DepthOfField {
        color: 0,
        depth: 1,
        focal_depth: 0.0,
        radius_per_depth: 1.5,
        max_radius: 4,
    });
    let blur = Program::MotionBlur(MotionBlur {
        color: 0,
        velocity: 2,
        samples: 2,
    });
    let one_texel = |x| {
        Command::Scissor(Some(Rect {
            x,
            y: 0,
            width: 1,
            height: 1,
        }))
    };
    let mut s = kit::scene_with(
        "smoke",
        "smoke",
        2,
        1,
        vec![
            Command::BindFramebuffer(FramebufferRef::Fbo(0)),
            one_texel(0),
            kit::clear(Some([1.0, 0.0, 0.0, 1.0]), None, None),
            one_texel(1),
            kit::clear(Some([0.0, 0.0, 0.0, 1.0]), None, None),
            Command::Scissor(None),
            Command::BindFramebuffer(FramebufferRef::Fbo(1)),
            kit::clear(Some([1.0, 0.0, 0.0, 0.0]), None, None),
            Command::BindFramebuffer(FramebufferRef::Fbo(2)),
            kit::clear(Some([1.0, 0.0, 0.0, 0.0]), None, None),
            Command::BindFramebuffer(FramebufferRef::Default),
            quad(dof),
            Command::ReadBack(ReadBuffer::Color),
            quad(blur),
            Command::ReadBack(ReadBuffer::Color),
        ],
    );
    for format in [Format::Rgba8, Format::R32f, Format::Rgba32f] {
        s.textures.push(Texture {
            format,
            width: 2,
            height: 1,
            levels: 1,
        });
    }
    s.framebuffers.extend([
        kit::texture_fbo(0, 0),
        kit::texture_fbo(1, 0),
        kit::texture_fbo(2, 0),
    ]);
    let out = ran(gl, &s);
    assert_eq!(out.diagnostics, vec![]);
    assert_eq!(
        out.readbacks[0].image.texels,
        Texels::Unorm([128, 0, 0, 255].repeat(2))
    );
    assert_eq!(
        out.readbacks[1].image.texels,
        Texels::Unorm(vec![255, 0, 0, 255, 128, 0, 0, 255])
    );
}
