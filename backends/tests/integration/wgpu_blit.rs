//! Blit emulation and the pipeline cache of the wgpu backend, on WgpuVulkan and WgpuGl.
//! Expectations follow the blit mapping u = x_src0 + (i + 1/2 - x_dst0) * (x_src1 - x_src0) /
//! (x_dst1 - x_dst0) (GL 4.6 §18.3.1, Vulkan 1.3 §20.5), derived per test.

use std::time::Instant;

use umbra_backends::{Backend, Kind, Outcome};

use crate::wgpu_support::*;
use umbra_cases::conformance::kit;
use umbra_cases::ir::*;

/// A 16x4 RGBA8 source texture in FBO 0 whose texel (x, y) is (16x, 32y, 0, 255), drawn as
/// column and row strips (k/255 converts back to k exactly), and the default framebuffer
/// `w` x `h`, cleared to (0, 0, 255, 255).
fn source_scene(name: &str, w: u32, h: u32, tail: Vec<Command>) -> Scene {
    let mut c = vec![
        kit::clear(Some([0.0, 0.0, 1.0, 1.0]), None, None),
        Command::BindFramebuffer(FramebufferRef::Fbo(0)),
        // The viewport stays the default framebuffer's size until set (GL 4.6 §13.8.1).
        kit::viewport(16, 4),
        kit::clear(Some([0.0, 0.0, 0.0, 1.0]), None, None),
        Command::ColorMask {
            draw_buffer: None,
            mask: [true, false, false, false],
        },
    ];
    for x in 0..16 {
        let x0 = -1.0 + x as f32 / 8.0;
        c.push(quad(
            x0,
            -1.0,
            x0 + 0.125,
            1.0,
            0.0,
            kit::flat_program([16.0 * x as f32 / 255.0, 0.0, 0.0, 1.0]),
        ));
    }
    c.push(Command::ColorMask {
        draw_buffer: None,
        mask: [false, true, false, false],
    });
    for y in 0..4 {
        let y0 = -1.0 + y as f32 / 2.0;
        c.push(quad(
            -1.0,
            y0,
            1.0,
            y0 + 0.5,
            0.0,
            kit::flat_program([0.0, 32.0 * y as f32 / 255.0, 0.0, 1.0]),
        ));
    }
    c.push(Command::ColorMask {
        draw_buffer: None,
        mask: [true; 4],
    });
    c.push(Command::BindDrawFramebuffer(FramebufferRef::Default));
    c.extend(tail);
    let mut s = kit::scene_with(name, GROUP, w, h, c);
    s.textures.push(kit::texture(Format::Rgba8, 16, 4, 1));
    s.framebuffers.push(Framebuffer {
        attachments: vec![(AttachmentPoint::Color(0), kit::tex(0, 0))],
    });
    s
}

#[test]
fn nearest_2x_downscale_takes_source_2i_plus_1() {
    let s = source_scene(
        "blit-down",
        8,
        2,
        vec![
            kit::color_blit([0, 0, 16, 4], [0, 0, 8, 2], Filter::Nearest),
            Command::BindReadFramebuffer(FramebufferRef::Default),
            Command::ReadBack(ReadBuffer::Color),
        ],
    );
    // u = (i + 1/2) * 16/8 = 2i + 1, an integer: floor gives texel 2i + 1 (what every GL
    // driver measured takes); rows likewise v = 2j + 1.
    expect_color(&s, |x, y| vec![16 * (2 * x + 1), 32 * (2 * y + 1), 0, 255]);
}

#[test]
fn reversed_blit_flips() {
    let s = source_scene(
        "blit-reversed",
        8,
        4,
        vec![
            kit::color_blit([0, 0, 16, 4], [8, 4, 0, 0], Filter::Nearest),
            Command::BindReadFramebuffer(FramebufferRef::Default),
            Command::ReadBack(ReadBuffer::Color),
        ],
    );
    // x: u = (i + 1/2 - 8) * 16/(-8) = 15 - 2i (15, 13, ..., 1, as measured on GL);
    // y: v = (j + 1/2 - 4) * 4/(-4) = 3.5 - j, floor 3 - j.
    expect_color(&s, |x, y| vec![16 * (15 - 2 * x), 32 * (3 - y), 0, 255]);
}

#[test]
fn blit_honours_scissor_and_linear_filters() {
    let s = source_scene(
        "blit-linear",
        8,
        1,
        vec![
            Command::Scissor(Some(Rect {
                x: 0,
                y: 0,
                width: 6,
                height: 1,
            })),
            kit::color_blit([0, 0, 4, 1], [0, 0, 8, 1], Filter::Linear),
            Command::BindReadFramebuffer(FramebufferRef::Default),
            Command::ReadBack(ReadBuffer::Color),
        ],
    );
    // Source row 0, columns 0..4: R = 0, 16, 32, 48, G = 0. 2x upscale: u - 1/2 =
    // (2i - 1)/4, texel t0 = floor, weight w = frac, neighbours clamped to the read image:
    // i=0: -1/4 -> t0 = -1 (clamped: 0, 0) -> 0; i=1: 1/4 -> 0 + 16/4 = 4; i=2: 3/4 -> 12;
    // i=3: 5/4 -> 16 + 4 = 20; i=4: 7/4 -> 28; i=5: 9/4 -> 36. The scissor (x < 6) keeps
    // i = 6, 7 at the clear colour (0, 0, 255, 255). All exact in binary32 before RNE.
    let want = [0, 4, 12, 20, 28, 36];
    expect_color(&s, |x, _| {
        if x < 6 {
            vec![want[x as usize], 0, 0, 255]
        } else {
            vec![0, 0, 255, 255]
        }
    });
}

#[test]
fn pipelines_are_cached_across_scenes() {
    // A blend state no other test uses, so the first run creates its pipeline.
    let rare = BlendComponent {
        equation: BlendEquation::ReverseSubtract,
        src: BlendFactor::DstAlpha,
        dst: BlendFactor::OneMinusSrcColor,
    };
    let s = source_scene(
        "cache",
        8,
        2,
        vec![
            kit::color_blit([0, 0, 16, 4], [0, 0, 8, 2], Filter::Nearest),
            Command::Blend {
                draw_buffer: None,
                state: BlendState {
                    enabled: true,
                    color: rare,
                    alpha: rare,
                },
            },
            quad(
                -1.0,
                -1.0,
                1.0,
                1.0,
                0.0,
                kit::flat_program([0.5, 0.5, 0.5, 0.5]),
            ),
            Command::ReadBack(ReadBuffer::Color),
        ],
    );
    each_stack(|stack, b| {
        let before = b.cache_stats();
        let t0 = Instant::now();
        let first = ran(stack, b, &s);
        let cold = t0.elapsed();
        let after = b.cache_stats();
        let new = after.created - before.created;
        assert!(
            new >= 1,
            "{}: the rare blend state needs a new pipeline",
            stack.name()
        );
        let mut warm = Vec::new();
        for _ in 0..9 {
            let t = Instant::now();
            let again = ran(stack, b, &s);
            warm.push(t.elapsed());
            assert_eq!(
                again,
                first,
                "{}: the same scene gives the same output",
                stack.name()
            );
        }
        // A second run of the same scene bakes no state it has not seen.
        assert_eq!(
            b.cache_stats().created,
            after.created,
            "{}: no new pipeline",
            stack.name()
        );
        warm.sort();
        let (create, hit) = b.pipeline_costs();
        let per_new = (after.create_time - before.create_time) / new;
        eprintln!(
            "{}: {} commands; first run {cold:?} ({new} new pipelines, {per_new:?} each), warm median {:?}; all pipelines: {} created (mean {create:?}), {} cache hits (mean {hit:?})",
            stack.name(),
            s.commands.len(),
            warm[4],
            b.cache_stats().created,
            b.cache_stats().hits,
        );
    });
}

#[test]
fn linear_rgba32f_blit_is_unfused_lerp() {
    // 16 pseudo-random RGBA32F texels (exact: float targets store the output as is), blitted
    // LINEAR onto 997 pixels, so the weights take many values.
    let n = 16usize;
    let d: i64 = 997;
    let mut seed = 12345u32;
    let vals: Vec<f32> = (0..n)
        .map(|_| {
            seed = seed.wrapping_mul(1664525).wrapping_add(1013904223);
            (seed >> 8) as f32 / 16777216.0 * 3.0 - 1.0
        })
        .collect();
    let mut c = vec![
        Command::BindFramebuffer(FramebufferRef::Fbo(0)),
        kit::viewport(n as u32, 1),
    ];
    for (x, v) in vals.iter().enumerate() {
        let x0 = -1.0 + x as f32 * 2.0 / n as f32;
        c.push(quad(
            x0,
            -1.0,
            x0 + 2.0 / n as f32,
            1.0,
            0.0,
            kit::flat_program([*v, 0.0, 0.0, 1.0]),
        ));
    }
    c.extend([
        Command::BindDrawFramebuffer(FramebufferRef::Fbo(1)),
        kit::color_blit([0, 0, n as i32, 1], [0, 0, d as i32, 1], Filter::Linear),
        Command::BindReadFramebuffer(FramebufferRef::Fbo(1)),
        Command::ReadBack(ReadBuffer::Color),
    ]);
    let mut s = kit::scene_with("blit-linear-f32", GROUP, 1, 1, c);
    for w in [n as u32, d as u32] {
        s.textures.push(kit::texture(Format::Rgba32f, w, 1, 1));
    }
    for t in 0..2 {
        s.framebuffers.push(Framebuffer {
            attachments: vec![(AttachmentPoint::Color(0), kit::tex(t, 0))],
        });
    }
    each_stack(|stack, b| {
        let out = match b.run(&s) {
            Outcome::Ran(out) => out,
            // wgpu's GL backend cannot render to RGBA32F.
            Outcome::Unsupported(why) => {
                assert!(why.contains("Rgba32f"), "{}: {why}", stack.name());
                return;
            }
        };
        let Texels::Float(t) = &out.readbacks[0].image.texels else {
            panic!("{}: RGBA32F reads back as float", stack.name());
        };
        // The emulation's arithmetic (backends/src/wgpu/blit.rs, the oracle's lavapipe
        // profile): n = num - den/2, i0 = floor(n / den), w = f32(n - i0 den) / f32(den),
        // r = v0 + w (v1 - v0) in binary32 with separate multiply and add (not an FMA); texels
        // clamped to [0, 15]. Pixels where an FMA would round differently tell the two apart.
        let mut fused_differs = 0;
        for i in 0..d {
            let num = (2 * i + 1) * n as i64;
            let den = 2 * d;
            let m = num - den / 2;
            let i0 = m.div_euclid(den);
            let w = (m - i0 * den) as f32 / den as f32;
            let v0 = vals[i0.clamp(0, n as i64 - 1) as usize];
            let v1 = vals[(i0 + 1).clamp(0, n as i64 - 1) as usize];
            let want = v0 + w * (v1 - v0);
            fused_differs += (w.mul_add(v1 - v0, v0) != want) as u32;
            assert_eq!(t[i as usize * 4], want, "{}: pixel {i}", stack.name());
        }
        assert!(fused_differs > 0, "the data must tell a fused lerp apart");
    });
}

#[test]
fn stencil_blit_copies_bits_or_is_unsupported() {
    let face = |reference| StencilFace {
        func: CompareFunc::Always,
        reference,
        dppass: StencilOp::Replace,
        ..Default::default()
    };
    let mut c = vec![
        Command::BindFramebuffer(FramebufferRef::Fbo(0)),
        kit::viewport(16, 1),
    ];
    for x in 0..16 {
        let x0 = -1.0 + x as f32 / 8.0;
        c.push(Command::Stencil(StencilState {
            enabled: true,
            front: face(17 * x),
            back: face(17 * x),
        }));
        c.push(quad(
            x0,
            -1.0,
            x0 + 0.125,
            1.0,
            0.0,
            kit::flat_program([0.0; 4]),
        ));
    }
    c.extend([
        // A stencil write mask that the blit must ignore.
        Command::Stencil(StencilState {
            enabled: true,
            front: StencilFace {
                write_mask: 0x0F,
                ..face(0)
            },
            back: StencilFace {
                write_mask: 0x0F,
                ..face(0)
            },
        }),
        Command::BindDrawFramebuffer(FramebufferRef::Default),
        kit::clear(None, None, Some(0x0F)),
        Command::Blit(Blit {
            src: [0, 0, 16, 1],
            dst: [0, 0, 8, 1],
            mask: BlitMask {
                color: false,
                depth: false,
                stencil: true,
            },
            filter: Filter::Nearest,
        }),
        Command::BindReadFramebuffer(FramebufferRef::Default),
        Command::ReadBack(ReadBuffer::Stencil),
    ]);
    let mut s = kit::scene_with("blit-stencil", GROUP, 8, 1, c);
    s.renderbuffers
        .push(kit::renderbuffer(Format::Depth24Stencil8, 16, 1));
    s.framebuffers.push(Framebuffer {
        attachments: vec![(AttachmentPoint::DepthStencil, Attachment::Renderbuffer(0))],
    });
    each_stack(|stack, b| {
        let out = match b.run(&s) {
            Outcome::Ran(out) => out,
            Outcome::Unsupported(why) if stack.kind == Kind::WgpuGl => {
                assert!(why.contains("stencil blit"), "{why}");
                return;
            }
            Outcome::Unsupported(why) => panic!("{}: {why}", stack.name()),
        };
        // Source texel x holds 17x. The clear honours the write mask 0x0F: (0 & !0x0F) | 0x0F
        // = 15. The blit takes texel 2i + 1 (u = 2i + 1) and writes all eight bits:
        // 17 (2i + 1).
        check_u32(
            stack,
            "stencil",
            readbacks(&out, ReadBuffer::Stencil)[0],
            |x, _| vec![17 * (2 * x + 1)],
        );
    });
}
