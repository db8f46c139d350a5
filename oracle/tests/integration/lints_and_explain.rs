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
    let p = explain(&s, Model::GL_SPEC, 1, 0);
    let text: Vec<String> = p
        .trace
        .iter()
        .map(|e| format!("command {}: {}", e.command, e.text))
        .collect();
    assert_eq!(text.len(), 2, "{text:#?}");
    assert!(
        text[0].starts_with("command 0: cleared at (1,0)"),
        "{text:#?}"
    );
    assert!(text[1].starts_with("command 2: triangle "), "{text:#?}");
    assert!(text[1].contains("covered"), "{text:#?}");
    assert!(
        text[1].contains("stored 255 -> pass; op Incr gives 255"),
        "{text:#?}"
    );
}
