//! Lints for spec-undefined usage, and the explain trace in words.

use umbra_cases::conformance::kit::*;
use umbra_cases::ir::*;
use umbra_oracle::lint::LintKind;
use umbra_oracle::rule::Rule;
use umbra_oracle::{explain, predict, Model};

/// The lecture's accumulation example: sample the texture at COLOR_ATTACHMENT0 while drawing
/// into COLOR_ATTACHMENT1 of the same framebuffer.
fn accumulation_feedback() -> Scene {
    let mut s = test_scene(
        4,
        4,
        vec![
            Command::BindFramebuffer(FramebufferRef::Fbo(0)),
            clear(Some([0.5; 4]), None, None),
            Command::DrawBuffers(vec![ColorBuffer::None, ColorBuffer::Attachment(1)]),
            outputs(
                full_viewport_uv(0.5),
                vec![
                    Source::Constant([0.0; 4]),
                    texture_lookup(0, 0, Filter::Nearest),
                ],
            ),
            Command::ReadBuffer(ColorBuffer::Attachment(1)),
            Command::ReadBack(ReadBuffer::Color),
        ],
    );
    s.textures = vec![texture(Format::Rgba8, 4, 4, 1)];
    s.renderbuffers = vec![renderbuffer(Format::Rgba32f, 4, 4)];
    s.framebuffers = vec![fbo(vec![
        (AttachmentPoint::Color(0), tex(0, 0)),
        (AttachmentPoint::Color(1), Attachment::Renderbuffer(0)),
    ])];
    s
}

#[test]
fn sampling_an_attached_texture_is_a_feedback_loop_even_when_not_drawn_to() {
    let p = predict(&accumulation_feedback(), Model::GL_SPEC);
    assert!(
        p.lints.iter().any(|l| l.command == 3
            && l.kind
                == LintKind::FeedbackLoop {
                    texture: 0,
                    level: 0
                }),
        "{:?}",
        p.lints
    );
    let t = p.readbacks[0].plane.texel(1, 1);
    assert!(
        t.rules.contains(Rule::FeedbackLoop),
        "the written values are undefined: {t:?}"
    );
}

/// The explain trace of `scene` at `(x, y)`, one string per event.
fn trace_at(scene: &Scene, x: u32, y: u32) -> Vec<String> {
    explain(scene, Model::GL_SPEC, x, y)
        .trace
        .iter()
        .map(|e| format!("command {}: {}", e.command, e.text))
        .collect()
}

#[test]
fn explain_tells_the_story_of_a_pixel_in_words() {
    // Stencil 255, INCR saturates: the trace says what the test and the op did.
    let incr = StencilFace {
        dppass: StencilOp::Incr,
        ..StencilFace::default()
    };
    let s = test_scene(
        2,
        2,
        vec![
            clear(None, None, Some(255)),
            stencil_both(incr),
            flat(full_viewport(0.5), [1.0; 4]),
            Command::ReadBack(ReadBuffer::Stencil),
        ],
    );
    let text = trace_at(&s, 1, 0);
    assert_eq!(text.len(), 3, "{text:#?}");
    assert!(
        text[0].starts_with("command 0: clear at (1,0), scissor off: inside"),
        "{text:#?}"
    );
    assert!(
        text[0].contains("stencil 255 into default depth/stencil"),
        "{text:#?}"
    );
    assert!(text[1].starts_with("command 2: triangle "), "{text:#?}");
    assert!(text[1].contains("covered"), "{text:#?}");
    assert!(
        text[1].contains("vs stored 255 -> pass; dppass Incr write mask 0xffffffff: 255 -> 255"),
        "{text:#?}"
    );
    assert!(
        text[2].starts_with("command 3: read back Stencil of Default: default depth/stencil"),
        "{text:#?}"
    );
}

/// The minimized zink bug: each draw blends with the constant current at it (GL 4.6
/// §17.3.6.2); the trace names the factors and the constant of each draw.
#[test]
fn explain_names_the_blend_factors_and_constant_of_each_draw() {
    let s =
        umbra_cases::conformance::kit::corpus_scene("zink-blend-color-change-between-draws.ron");
    let text = trace_at(&s, 1, 0);
    let draw = text
        .iter()
        .find(|t| t.contains("triangle"))
        .unwrap_or_else(|| panic!("no fragment at (1,0): {text:#?}"));
    assert!(
        draw.contains(
            "blend on: rgb Add(Zero, ConstantColor), alpha Add(Zero, ConstantColor), \
             constant (0.25, 0.75, 1, 1)"
        ),
        "{draw}"
    );
    let first = trace_at(&s, 0, 0);
    assert!(
        first
            .iter()
            .any(|t| t.contains("constant (0.5, 0.5, 0.5, 0.5)")),
        "{first:#?}"
    );
}

/// A constant beyond [0, 1] is clamped on a UNORM destination (GL 4.6 §17.3.6.5): the trace
/// shows it as set and as used.
#[test]
fn explain_shows_the_blend_constant_as_set_and_as_used() {
    let s = test_scene(
        1,
        1,
        vec![
            blend_all(
                BlendEquation::Add,
                BlendFactor::ConstantColor,
                BlendFactor::Zero,
            ),
            Command::BlendColor([1.5, -0.5, 0.25, 1.0]),
            flat(full_viewport(0.5), [1.0; 4]),
            Command::ReadBack(ReadBuffer::Color),
        ],
    );
    let text = trace_at(&s, 0, 0).join("\n");
    assert!(
        text.contains("constant (1.5, -0.5, 0.25, 1) used as (1, 0, 0.25, 1)"),
        "{text}"
    );
}

/// The stencil line names the face, func, reference, value and write masks, the op that
/// applied and the stored value before and after.
#[test]
fn explain_names_the_stencil_reference_and_masks() {
    let face = StencilFace {
        func: CompareFunc::Less,
        reference: 3,
        value_mask: 0x0f,
        write_mask: 0xf0,
        dppass: StencilOp::Replace,
        ..StencilFace::default()
    };
    let s = test_scene(
        1,
        1,
        vec![
            clear(None, None, Some(0x17)),
            stencil_both(face),
            flat(full_viewport(0.5), [1.0; 4]),
            Command::ReadBack(ReadBuffer::Stencil),
        ],
    );
    let text = trace_at(&s, 0, 0).join("\n");
    // (3 & 0xf) < (0x17 & 0xf): pass; REPLACE through 0xf0 keeps the low bits: 0x07.
    assert!(
        text.contains(
            "stencil: front = back func Less ref 3 mask 0xf vs stored 23 -> pass; \
             dppass Replace write mask 0xf0: 23 -> 7"
        ),
        "{text}"
    );
}

/// A draw through a colour mask names the mask and the draw buffer's image and format; a
/// clear names its value, mask and the scissor.
#[test]
fn explain_names_the_colour_mask_and_the_clear_state() {
    let s = test_scene(
        2,
        2,
        vec![
            scissor(0, 0, 1, 1),
            Command::ColorMask {
                draw_buffer: None,
                mask: [true, false, true, false],
            },
            clear(Some([0.0, 1.0, 0.0, 1.0]), None, None),
            flat(full_viewport(0.5), [1.0; 4]),
            Command::ReadBack(ReadBuffer::Color),
        ],
    );
    let text = trace_at(&s, 0, 0).join("\n");
    assert!(
        text.contains("clear at (0,0), scissor box (0, 0) 1x1: inside"),
        "{text}"
    );
    assert!(
        text.contains(
            "colour (0, 1, 0, 1) into draw buffer 0 = default colour (Rgba8), write mask r-b-"
        ),
        "{text}"
    );
    assert!(
        text.contains("draw buffer 0 = default colour (Rgba8): blend off; write mask r-b-"),
        "{text}"
    );
    // Outside the scissor box nothing reaches the pixel but the read-back.
    let outside = trace_at(&s, 1, 1);
    assert_eq!(outside.len(), 1, "{outside:#?}");
}

/// A blit names its filter, rectangles, formats and the source texel it read.
#[test]
fn explain_names_the_blit_and_its_source() {
    let mut s = test_scene(
        4,
        4,
        vec![
            Command::BindFramebuffer(FramebufferRef::Fbo(0)),
            clear(Some([0.5, 0.0, 0.0, 1.0]), None, None),
            Command::BindDrawFramebuffer(FramebufferRef::Default),
            color_blit([0, 0, 2, 2], [0, 0, 4, 4], Filter::Linear),
            Command::BindReadFramebuffer(FramebufferRef::Default),
            Command::ReadBack(ReadBuffer::Color),
        ],
    );
    s.textures = vec![texture(Format::Rgba8Snorm, 2, 2, 1)];
    s.framebuffers = vec![texture_fbo(0, 0)];
    let text = trace_at(&s, 3, 3).join("\n");
    assert!(
        text.contains(
            "blit Linear Color from texture 0 level 0 (Rgba8Snorm) [0, 0, 2, 2] to default \
             colour (Rgba8) [0, 0, 4, 4], scissor off, scaled"
        ),
        "{text}"
    );
    assert!(text.contains("source texel (1,1) holds"), "{text}");
}

#[test]
fn a_stencil_reference_outside_the_stencil_bits_is_linted_at_either_end() {
    // GL 4.6 §17.3.3: the reference is clamped to [0, 2^s - 1]; Vulkan keeps its low s bits.
    // With 8 bits, 0 and 255 are in range, -1 and 256 are not (either face).
    let lints = |front: i32, back: i32| {
        let face = |reference| StencilFace {
            reference,
            ..StencilFace::default()
        };
        let scene = test_scene(
            4,
            4,
            vec![
                Command::Stencil(StencilState {
                    enabled: true,
                    front: face(front),
                    back: face(back),
                }),
                flat(full_viewport(0.5), [1.0; 4]),
            ],
        );
        predict(&scene, Model::GL_SPEC)
            .lints
            .into_iter()
            .filter_map(|l| match l.kind {
                LintKind::StencilReferenceOutOfRange { reference, bits } => {
                    Some((l.command, reference, bits))
                }
                _ => None,
            })
            .collect::<Vec<_>>()
    };
    assert_eq!(lints(0, 255), []);
    assert_eq!(lints(255, 0), []);
    assert_eq!(lints(-1, 0), [(1, -1, 8)]);
    assert_eq!(lints(0, 256), [(1, 256, 8)]);
}

#[test]
fn explaining_within_limits_traces_what_explaining_without_them_does() {
    // The limited forms run the same traced prediction when nothing is over its limit.
    use umbra_oracle::{explain_pixels, explain_pixels_within, explain_within, Limits};
    let scene = accumulation_feedback();
    let model = Model::GL_SPEC;
    let one = explain(&scene, model, 1, 2);
    assert!(!one.trace.is_empty());
    let within = explain_within(&scene, model, 1, 2, Limits::NONE).expect("no limit");
    assert_eq!(within.trace, one.trace);
    assert_eq!(within.lints, one.lints);
    let pixels = [(3, 0), (1, 2), (3, 0)];
    let several = explain_pixels(&scene, model, &pixels);
    let within = explain_pixels_within(&scene, model, &pixels, Limits::NONE).expect("no limit");
    assert!(several.trace.len() > one.trace.len());
    assert_eq!(within.trace, several.trace);
}

#[test]
fn every_lint_kind_has_a_name_of_its_own() {
    // The console groups a scene's lints by this name: two kinds sharing one would be merged.
    let kinds = [
        LintKind::FeedbackLoop {
            texture: 0,
            level: 0,
        },
        LintKind::IncompleteFramebuffer {
            detail: String::new(),
        },
        LintKind::DepthEqualNotInvariant { pixels: 1 },
        LintKind::StencilReferenceOutOfRange {
            reference: 300,
            bits: 8,
        },
        LintKind::ReadsUndefined {
            what: String::new(),
        },
        LintKind::Unmodelled {
            what: String::new(),
        },
        LintKind::BlitOverlap {
            src: [0; 4],
            dst: [0; 4],
        },
    ];
    let names: Vec<&str> = kinds.iter().map(LintKind::name).collect();
    for (k, name) in names.iter().enumerate() {
        assert!(!name.is_empty(), "{:?}", kinds[k]);
        assert!(!names[..k].contains(name), "{name} twice");
    }
    assert_eq!(names[0], "feedback loop");
}

#[test]
fn an_exact_prediction_as_output_keeps_each_format_s_texel_type() {
    // A profile's RGBA8 colour and stencil come back as the integers a stack returns for them
    // (UNORM raw values, stencil indices), RGBA8_SNORM as signed ones.
    let mut s = test_scene(
        1,
        1,
        vec![
            clear(Some([1.0, 0.0, 0.0, 1.0]), Some(0.5), Some(3)),
            Command::ReadBack(ReadBuffer::Color),
            Command::ReadBack(ReadBuffer::Stencil),
            Command::BindFramebuffer(FramebufferRef::Fbo(0)),
            clear(Some([-1.0, 0.0, 0.0, 1.0]), None, None),
            Command::ReadBack(ReadBuffer::Color),
        ],
    );
    s.renderbuffers = vec![renderbuffer(Format::Rgba8Snorm, 1, 1)];
    s.framebuffers = vec![fbo(vec![(
        AttachmentPoint::Color(0),
        Attachment::Renderbuffer(0),
    )])];
    let out = predict(&s, Model::profile(umbra_oracle::Driver::Llvmpipe))
        .as_run_output()
        .expect("a profile's prediction is exact");
    let texels: Vec<&Texels> = out.readbacks.iter().map(|r| &r.image.texels).collect();
    assert_eq!(texels[0], &Texels::Unorm(vec![255, 0, 0, 255]));
    assert_eq!(texels[1], &Texels::Stencil(vec![3]));
    assert_eq!(texels[2], &Texels::Snorm(vec![-127, 0, 0, 127]));
}
