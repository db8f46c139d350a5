//! Every fragment program against every texture format, and every other use of a texture
//! (mipmap generation, attachment, clear, read-back, blit) of every format: a scene either is
//! refused by validation or the oracle predicts it, under every model, without panicking.

use std::panic::{catch_unwind, AssertUnwindSafe};

use umbra_cases::conformance::kit;
use umbra_cases::ir::*;
use umbra_cases::validate::validate;
use umbra_oracle::lint::LintKind;
use umbra_oracle::rule::Rule;
use umbra_oracle::{predict, Model};

use crate::sweep::DRIVERS;

/// Spec mode and every driver profile.
fn models() -> Vec<Model> {
    std::iter::once(Model::GL_SPEC)
        .chain(DRIVERS.map(Model::profile))
        .collect()
}

#[test]
fn every_program_on_every_format_is_refused_or_predicted() {
    let mut panics = Vec::new();
    for (slot, program) in kit::probe_programs() {
        let slot = format!("{slot} of {program:?}");
        let mut accepted = 0;
        for format in Format::ALL {
            let s = kit::program_probe_scene(format, program.clone());
            if validate(&s).is_err() {
                continue;
            }
            accepted += 1;
            for model in models() {
                if catch_unwind(AssertUnwindSafe(|| predict(&s, model))).is_err() {
                    panics.push(format!("{slot} reading {format:?} under {model:?}"));
                }
            }
        }
        assert!(accepted > 0, "{slot}: validation refused every format");
    }
    assert!(
        panics.is_empty(),
        "validated scenes panicked the oracle:\n{}",
        panics.join("\n")
    );
}

/// Texture 0 of `format` (two levels) mipmapped, attached at `point`, cleared, drawn into,
/// read back and blitted to the default framebuffer.
fn attachment_scene(format: Format, point: AttachmentPoint) -> Scene {
    let buffers = [ReadBuffer::Color, ReadBuffer::Depth, ReadBuffer::Stencil];
    let mask = BlitMask {
        color: true,
        depth: true,
        stencil: true,
    };
    let mut commands = vec![
        Command::GenerateMipmap(0),
        Command::BindFramebuffer(FramebufferRef::Fbo(0)),
        kit::clear(Some([0.25, 0.5, 0.75, 1.0]), Some(0.5), Some(7)),
        kit::flat(kit::full_viewport(0.5), [1.0, 0.0, 0.0, 1.0]),
    ];
    commands.extend(buffers.map(Command::ReadBack));
    commands.extend([
        Command::BindDrawFramebuffer(FramebufferRef::Default),
        Command::Blit(Blit {
            src: [0, 0, 4, 4],
            dst: [0, 0, 4, 4],
            mask,
            filter: Filter::Nearest,
        }),
        Command::BindFramebuffer(FramebufferRef::Default),
    ]);
    commands.extend(buffers.map(Command::ReadBack));
    let mut s = kit::scene_with("formats", "formats", 4, 4, commands);
    s.textures = vec![kit::texture(format, 4, 4, 2)];
    s.framebuffers = vec![Framebuffer {
        attachments: vec![(
            point,
            Attachment::Texture {
                texture: 0,
                level: 0,
            },
        )],
    }];
    s
}

#[test]
fn every_format_at_every_attachment_point_is_refused_or_predicted() {
    let points = [
        AttachmentPoint::Color(0),
        AttachmentPoint::Depth,
        AttachmentPoint::Stencil,
        AttachmentPoint::DepthStencil,
    ];
    let mut panics = Vec::new();
    for format in Format::ALL {
        for point in points {
            let s = attachment_scene(format, point);
            validate(&s).unwrap_or_else(|e| panic!("{format:?} at {point:?}: {e:?}"));
            for model in models() {
                if catch_unwind(AssertUnwindSafe(|| predict(&s, model))).is_err() {
                    panics.push(format!("{format:?} at {point:?} under {model:?}"));
                }
            }
        }
    }
    assert!(
        panics.is_empty(),
        "validated scenes panicked the oracle:\n{}",
        panics.join("\n")
    );
}

/// [`kit::program_probe_scene`] with the inputs other than the probe written first: the colour
/// input cleared (its left half to another colour, so that radii differ), the depth input to
/// 0.5 and the velocity input to one pixel a frame. Only the probe is never written.
fn probe_with_written_inputs(probe: Format, program: Program) -> Scene {
    let mut s = kit::program_probe_scene(probe, program);
    s.framebuffers = vec![
        kit::texture_fbo(kit::PROBE_COLOR_INPUT, 0),
        kit::fbo(vec![(
            AttachmentPoint::Depth,
            kit::tex(kit::PROBE_DEPTH_INPUT, 0),
        )]),
        kit::texture_fbo(kit::PROBE_VELOCITY_INPUT, 0),
    ];
    let inputs = vec![
        Command::BindFramebuffer(FramebufferRef::Fbo(0)),
        kit::viewport(4, 4),
        kit::clear(Some([0.0, 0.0, 1.0, 1.0]), None, None),
        kit::scissor(0, 0, 2, 4),
        kit::clear(Some([1.0, 1.0, 0.0, 1.0]), None, None),
        Command::Scissor(None),
        Command::BindFramebuffer(FramebufferRef::Fbo(1)),
        kit::clear(None, Some(0.5), None),
        Command::BindFramebuffer(FramebufferRef::Fbo(2)),
        kit::clear(Some([1.0, 0.0, 0.0, 0.0]), None, None),
        Command::BindFramebuffer(FramebufferRef::Default),
    ];
    s.commands.splice(0..0, inputs);
    s
}

#[test]
fn a_program_reading_storage_never_written_names_it_in_its_output() {
    // GL 4.6 §8.5: the probe texture is never written, so every value is allowed; whatever
    // reads it (a lookup, the post programs' colour, depth or velocity) gives an open output
    // that names Rule::UndefinedContents, and its read-back lints the undefined read.
    let mut wrong = Vec::new();
    for (slot, program) in kit::probe_programs() {
        for format in Format::ALL {
            let s = probe_with_written_inputs(format, program.clone());
            if validate(&s).is_err() {
                continue;
            }
            for model in models() {
                let p = predict(&s, model);
                let t = p.readbacks[0].plane.texel(1, 1);
                let linted = p
                    .lints
                    .iter()
                    .any(|l| matches!(l.kind, LintKind::ReadsUndefined { .. }));
                if t.is_exact() || !t.rules.contains(Rule::UndefinedContents) || !linted {
                    wrong.push(format!("{slot} reading {format:?} under {model:?}: {t:?}"));
                }
            }
        }
    }
    assert!(wrong.is_empty(), "{}", wrong.join("\n"));
}
