//! Lints for spec-undefined usage, and the explain trace in words.

mod common_scenes;

use common_scenes::{flat, quad, scene};
use umbra_cases::ir::*;
use umbra_oracle::lint::LintKind;
use umbra_oracle::rule::Rule;
use umbra_oracle::{explain, predict, Model};

/// The lecture's accumulation example: sample the texture at COLOR_ATTACHMENT0 while drawing
/// into COLOR_ATTACHMENT1 of the same framebuffer.
fn accumulation_feedback() -> Scene {
    let mut s = scene(4, 4, vec![]);
    s.textures = vec![Texture {
        format: Format::Rgba8,
        width: 4,
        height: 4,
        levels: 1,
    }];
    s.renderbuffers = vec![Renderbuffer {
        format: Format::Rgba32f,
        width: 4,
        height: 4,
    }];
    s.framebuffers = vec![Framebuffer {
        attachments: vec![
            (
                AttachmentPoint::Color(0),
                Attachment::Texture {
                    texture: 0,
                    level: 0,
                },
            ),
            (AttachmentPoint::Color(1), Attachment::Renderbuffer(0)),
        ],
    }];
    let mut vertices = quad(4, 4, [0.0, 0.0, 4.0, 4.0], 0.5, false);
    for v in &mut vertices {
        v.varyings = vec![[
            (v.position[0] + 1.0) / 2.0,
            (v.position[1] + 1.0) / 2.0,
            0.0,
            0.0,
        ]];
    }
    s.commands = vec![
        Command::BindFramebuffer(FramebufferRef::Fbo(0)),
        Command::Clear(Clear {
            color: Some([0.5; 4]),
            ..Clear::default()
        }),
        Command::DrawBuffers(vec![ColorBuffer::None, ColorBuffer::Attachment(1)]),
        Command::Draw(Draw {
            vertices,
            program: Program::Outputs(vec![
                Source::Constant([0.0; 4]),
                Source::Texture {
                    texture: 0,
                    level: 0,
                    filter: Filter::Nearest,
                    coord: 0,
                },
            ]),
        }),
        Command::ReadBuffer(ColorBuffer::Attachment(1)),
        Command::ReadBack(ReadBuffer::Color),
    ];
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
    let s = scene(
        2,
        2,
        vec![
            Command::Clear(Clear {
                stencil: Some(255),
                ..Clear::default()
            }),
            Command::Stencil(StencilState {
                enabled: true,
                front: incr,
                back: incr,
            }),
            flat(quad(2, 2, [0.0, 0.0, 2.0, 2.0], 0.5, false), [1.0; 4]),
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
